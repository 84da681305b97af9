//! A whole campaign run: the groups of a shard, the journal that survives kills, the rows
//! sorted in bounded memory, the shard line and the final file, written atomically.

use super::sorted_rows::{SortedRows, ROW_BUDGET_BYTES};
use super::{csv_header, csv_row, progress_bar, Grid, GroupResult, Keep, Workers};
use crate::atomic;
use crate::clean::CleanCrossings;
use crate::engine::{Engine, EngineRequest};
use crate::error::HarnessError;
use crate::journal;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Mutex;

/// Piece `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// One `tsd campaign` run.
#[derive(Clone, Debug)]
pub struct CampaignJob {
    pub grid: Grid,
    pub engine: EngineRequest,
    /// The output CSV (stdout when absent); with it, the journal `OUT.journal`.
    pub out: Option<PathBuf>,
    /// Only this piece of the grid.
    pub shard: Option<Shard>,
    /// Worker threads.
    pub threads: usize,
    /// No progress bar.
    pub quiet: bool,
    /// Discard the journal of an interrupted run and start again.
    pub restart: bool,
}

/// `tsd campaign`. With `--out` the run keeps a journal (`OUT.journal`, see
/// [`crate::journal`]): each finished unit's rows are appended durably, a rerun of the same
/// command computes only the units it lacks, and the final file is written atomically. With
/// `--shard K/N` the output starts with the shard line `tsd merge` checks.
///
/// Memory is bounded whatever the grid: units are made lazily ([`super::Batches`]), rows go
/// to a [`SortedRows`] of [`ROW_BUDGET_BYTES`] that spills sorted runs to `OUT.spill/` (a
/// temporary directory without `--out`) and merges them into the output in index order. What
/// grows with the grid is the set of groups a resumed journal holds: one bit per group.
pub fn run_campaign(a: &CampaignJob) -> Result<(), HarnessError> {
    run_campaign_with_budget(a, ROW_BUDGET_BYTES).map(|_| ())
}

/// What a run's sorter held (read by the tests).
#[derive(Clone, Copy, Debug)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) struct Held {
    /// The most bytes of rows in memory at once.
    pub peak_bytes: usize,
    /// Sorted runs spilled to disk.
    pub spills: usize,
}

/// [`run_campaign`] holding at most `budget` bytes of rows in memory.
pub(crate) fn run_campaign_with_budget(
    a: &CampaignJob,
    budget: usize,
) -> Result<Held, HarnessError> {
    let grid = &a.grid;
    grid.validate()?;
    // The unit (its condition) of each condition's groups: O(conditions), not per group.
    let unit_condition: Vec<usize> = (0..grid.conditions.len())
        .map(|c| grid.unit_of(c * grid.runs) / grid.runs)
        .collect();
    let in_shard = |g: usize| {
        a.shard.is_none_or(|s| {
            let (c, run) = grid.group_coordinates(g);
            (unit_condition[c] * grid.runs + run) % s.count == s.index - 1
        })
    };
    let shard_groups = shard_group_count(grid, &unit_condition, a.shard);
    let identity = journal::Identity::of(grid);
    let shard = a
        .shard
        .map_or("all".to_owned(), |s| format!("{}/{}", s.index, s.count));
    let levels = grid.damage.len();
    let spill_dir = match &a.out {
        Some(out) => atomic::with_suffix(out, ".spill"),
        None => std::env::temp_dir().join(format!(
            "tsd-campaign-{}-{}.spill",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos())
        )),
    };
    let mut sorter = SortedRows::with_budget(spill_dir, budget);
    let mut done = DoneGroups::new(grid.groups());
    // The journal first: an unwritable --out fails before any crossing is computed. Its rows
    // go to the sorter as they are read.
    let journal = match &a.out {
        Some(out) => {
            let mut resumed = |g: usize, rows: Vec<String>| -> Result<(), HarnessError> {
                if g >= grid.groups() || !in_shard(g) || done.contains(g) {
                    return Ok(());
                }
                done.insert(g)?;
                rows.iter().try_for_each(|r| sorter.push(r))
            };
            let j =
                journal::Journal::open(out, &identity, &shard, levels, a.restart, &mut resumed)?;
            // The journal's lock makes OUT.spill this run's own.
            sorter.remove_leftover();
            Some(Mutex::new(j))
        }
        None => None,
    };
    if let (Some(out), true) = (&a.out, done.count > 0) {
        eprintln!(
            "tsd campaign: resuming from {}: {} of {} groups done",
            journal::journal_path(out).display(),
            done.count,
            shard_groups
        );
    }
    let todo = shard_groups - done.count;
    let sorter = Mutex::new(sorter);
    if todo > 0 {
        let engine = Engine::load(&a.engine.resolve()?)?;
        let bar = progress_bar(
            todo.saturating_mul(grid.crossings_per_group()),
            a.quiet,
            "campaign",
        );
        let finished = |unit: Vec<GroupResult>| -> Result<(), HarnessError> {
            let rows: Vec<(usize, Vec<String>)> = unit
                .iter()
                .map(|g| (g.group, g.rows.iter().map(csv_row).collect()))
                .collect();
            if let Some(j) = &journal {
                let refs: Vec<(usize, &[String])> =
                    rows.iter().map(|(g, r)| (*g, r.as_slice())).collect();
                j.lock().unwrap_or_else(|p| p.into_inner()).append(&refs)?;
            }
            let mut sorter = sorter.lock().unwrap_or_else(|p| p.into_inner());
            rows.iter()
                .flat_map(|(_, r)| r)
                .try_for_each(|r| sorter.push(r))
        };
        let clean = CleanCrossings::default();
        let workers = Workers {
            engine: &engine,
            threads: a.threads,
            clean: &clean,
            progress: &bar,
        };
        workers.run_each(
            grid,
            &|g| in_shard(g) && !done.contains(g),
            &|_| Keep::Nothing,
            &finished,
        )?;
        bar.finish_and_clear();
    }
    let sorter = sorter.into_inner().unwrap_or_else(|p| p.into_inner());
    let held = Held {
        peak_bytes: sorter.peak_held_bytes(),
        spills: sorter.spills(),
    };
    let head = {
        let mut text = String::new();
        if a.shard.is_some() {
            text.push_str(&journal::shard_line(
                &identity,
                grid.seed,
                &shard,
                shard_groups * levels,
                grid.groups() * levels,
            ));
            text.push('\n');
        }
        text.push_str(csv_header());
        text.push('\n');
        text
    };
    let write = |w: &mut dyn Write, fail: &dyn Fn(std::io::Error) -> HarnessError| {
        w.write_all(head.as_bytes()).map_err(fail)?;
        sorter.write_sorted(w, fail)
    };
    match (journal, &a.out) {
        (Some(j), Some(out)) => {
            let fail = |e: std::io::Error| {
                HarnessError::Runtime(format!("{}: cannot write: {e}", out.display()))
            };
            j.into_inner()
                .unwrap_or_else(|p| p.into_inner())
                .finish(out, |w| write(w, &fail))?
        }
        _ => {
            let fail =
                |e: std::io::Error| HarnessError::Runtime(format!("cannot write to stdout: {e}"));
            let mut w = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
            write(&mut w, &fail)?;
            w.flush().map_err(fail)?;
        }
    }
    Ok(held)
}

/// The number of groups of shard `shard` (all without one), from the unit condition of each
/// condition (`unit_condition`): per condition, the runs whose unit `u * runs + run` has
/// `unit % N == K - 1`, counted without visiting them.
fn shard_group_count(grid: &Grid, unit_condition: &[usize], shard: Option<Shard>) -> usize {
    let Some(s) = shard else {
        return grid.groups();
    };
    let runs = grid.runs;
    unit_condition
        .iter()
        .map(|&u| {
            let base = (u * runs) % s.count;
            let first = (s.index - 1 + s.count - base) % s.count;
            if first < runs {
                (runs - 1 - first) / s.count + 1
            } else {
                0
            }
        })
        .sum()
}

/// The groups a resumed journal holds: one bit per group of the grid, allocated with the
/// first one (a run without a journal to resume holds none).
struct DoneGroups {
    groups: usize,
    bits: Vec<u64>,
    count: usize,
}

impl DoneGroups {
    fn new(groups: usize) -> DoneGroups {
        DoneGroups {
            groups,
            bits: Vec::new(),
            count: 0,
        }
    }

    fn contains(&self, g: usize) -> bool {
        self.bits
            .get(g / 64)
            .is_some_and(|w| w >> (g % 64) & 1 == 1)
    }

    fn insert(&mut self, g: usize) -> Result<(), HarnessError> {
        if self.bits.is_empty() {
            let words = self.groups.div_ceil(64);
            self.bits.try_reserve_exact(words).map_err(|_| {
                HarnessError::Runtime(format!(
                    "cannot hold which of the {} groups are done ({} bytes)",
                    self.groups,
                    words.saturating_mul(8)
                ))
            })?;
            self.bits.resize(words, 0);
        }
        self.bits[g / 64] |= 1 << (g % 64);
        self.count += 1;
        Ok(())
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::{Batches, Condition};
    use fmu::model::{Noise, Params, SensorLayout};

    fn grid(runs: usize) -> Grid {
        Grid {
            base: Params::default(),
            conditions: [SensorLayout::Three, SensorLayout::Five]
                .map(|sensors| Condition {
                    sensors,
                    noise: Noise::SnrDb(75.0),
                    ..Condition::default()
                })
                .to_vec(),
            damage: vec![0.0, 0.3],
            runs,
            seed: 3,
        }
    }

    fn job(out: Option<PathBuf>, shard: Option<Shard>) -> CampaignJob {
        CampaignJob {
            grid: grid(5),
            engine: EngineRequest {
                fmu: None,
                in_process: true,
            },
            out,
            shard,
            threads: 2,
            quiet: true,
            restart: false,
        }
    }

    /// Every file in `dir`, by name.
    fn files(dir: &std::path::Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// A shard's groups are counted per condition, without visiting them: the count of the
    /// groups whose unit is in the shard, for small grids and at once for 10^7 runs (a grid
    /// `tsd campaign` runs in bounded memory: nothing of it is refused up front).
    #[test]
    fn shard_groups_are_counted_without_visiting_them() {
        for runs in [1, 2, 5, 7] {
            let mut g = grid(runs);
            g.conditions.push(Condition::default());
            g.conditions[2].speed = 15.0;
            let units: Vec<usize> = (0..g.conditions.len())
                .map(|c| g.unit_of(c * g.runs) / g.runs)
                .collect();
            for count in 1..=4 {
                for index in 1..=count {
                    let s = Shard { index, count };
                    let brute = (0..g.groups())
                        .filter(|&x| g.unit_of(x) % count == index - 1)
                        .count();
                    assert_eq!(
                        shard_group_count(&g, &units, Some(s)),
                        brute,
                        "{runs} {s:?}"
                    );
                }
            }
            assert_eq!(shard_group_count(&g, &units, None), g.groups());
        }
        let big = grid(10_000_000);
        let units = [1, 1];
        let s = |index| Some(Shard { index, count: 3 });
        let total: usize = (1..=3).map(|k| shard_group_count(&big, &units, s(k))).sum();
        assert_eq!(total, 20_000_000);
    }

    /// A row budget of a few rows (many spills) writes the bytes of the default budget, whole
    /// and as a shard, holds at most its budget and leaves no spill behind.
    #[test]
    fn a_tiny_row_budget_writes_the_same_bytes() {
        let dir = std::env::temp_dir().join(format!("tsd-job-budget-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for shard in [None, Some(Shard { index: 1, count: 2 })] {
            let (a, b) = (dir.join("default.csv"), dir.join("tiny.csv"));
            let whole =
                run_campaign_with_budget(&job(Some(a.clone()), shard), ROW_BUDGET_BYTES).unwrap();
            assert_eq!(whole.spills, 0);
            let budget = 400; // two to four rows
            let tiny = run_campaign_with_budget(&job(Some(b.clone()), shard), budget).unwrap();
            assert!(tiny.spills >= 2, "{shard:?} {tiny:?}");
            assert!(tiny.peak_bytes <= budget, "{tiny:?}");
            let (a, b) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
            assert!(a == b, "the budget changed the output");
            let lines = a.iter().filter(|&&c| c == b'\n').count();
            assert_eq!(lines, if shard.is_some() { 2 + 8 } else { 1 + 20 });
            assert_eq!(files(&dir), ["default.csv", "tiny.csv"]);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A journal holding some units (as a killed run leaves it) and a rerun with a tiny budget
    /// give the uninterrupted run's bytes; the rerun computes only what the journal lacks.
    #[test]
    fn a_resumed_journal_gives_the_uninterrupted_bytes() {
        let dir = std::env::temp_dir().join(format!("tsd-job-resume-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let whole = dir.join("whole.csv");
        run_campaign(&job(Some(whole.clone()), None)).unwrap();
        let text = std::fs::read_to_string(&whole).unwrap();
        let rows: Vec<&str> = text.lines().skip(1).collect();
        // The journal of a run killed after three units (the last, first and third).
        let out = dir.join("resumed.csv");
        let j = job(Some(out.clone()), None);
        let levels = j.grid.damage.len();
        let all = |_: usize| true;
        let units: Vec<Vec<usize>> = Batches::new(&j.grid, &all).flatten().collect();
        let mut journal = journal::Journal::open(
            &out,
            &journal::Identity::of(&j.grid),
            "all",
            levels,
            false,
            &mut |_, _| Ok(()),
        )
        .unwrap();
        for u in [&units[4], &units[0], &units[2]] {
            let lines: Vec<(usize, Vec<String>)> = u
                .iter()
                .map(|&g| {
                    let r = (0..levels).map(|l| rows[g * levels + l].to_owned());
                    (g, r.collect())
                })
                .collect();
            let refs: Vec<(usize, &[String])> =
                lines.iter().map(|(g, r)| (*g, r.as_slice())).collect();
            journal.append(&refs).unwrap();
        }
        drop(journal);
        // A spill directory left by the killed run is replaced.
        std::fs::create_dir(dir.join("resumed.csv.spill")).unwrap();
        std::fs::write(dir.join("resumed.csv.spill").join("run-0"), "7,x\n").unwrap();
        let held = run_campaign_with_budget(&j, 400).unwrap();
        assert!(held.spills >= 2, "{held:?}");
        assert!(
            std::fs::read_to_string(&out).unwrap() == text,
            "resumed != whole"
        );
        assert_eq!(files(&dir), ["resumed.csv", "whole.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
