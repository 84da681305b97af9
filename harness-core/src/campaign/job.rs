//! A whole campaign run: the groups of a shard, the journal that survives kills, the shard
//! line and the final file, written atomically.

use super::{csv_row, progress_bar, run_groups_with, Grid, GroupResult, Keep, CSV_HEADER};
use crate::engine::{Engine, EngineRequest};
use crate::error::HarnessError;
use crate::journal;
use crate::output::write_output;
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
pub fn run_campaign(a: &CampaignJob) -> Result<(), HarnessError> {
    let grid = &a.grid;
    grid.validate()?;
    let groups: Vec<usize> = (0..grid.groups())
        .filter(|&g| {
            a.shard
                .is_none_or(|s| grid.unit_of(g) % s.count == s.index - 1)
        })
        .collect();
    let identity = journal::Identity::of(grid);
    let shard = a
        .shard
        .map_or("all".to_owned(), |s| format!("{}/{}", s.index, s.count));
    let levels = grid.damage.len();
    // Every row is held until the output is written (in index order): refused up front,
    // before the journal, if they cannot be.
    if let Some(available) = available_memory_bytes() {
        check_memory(groups.len(), levels, available)?;
    }
    // The journal first: an unwritable --out fails before any crossing is computed.
    let (journal, mut done) = match &a.out {
        Some(out) => {
            let (j, done) = journal::Journal::open(out, &identity, &shard, levels, a.restart)?;
            (Some(Mutex::new(j)), done)
        }
        None => (None, journal::DoneRows::new()),
    };
    done.retain(|g, _| groups.binary_search(g).is_ok());
    if let (Some(out), false) = (&a.out, done.is_empty()) {
        eprintln!(
            "tsd campaign: resuming from {}: {} of {} groups done",
            journal::journal_path(out).display(),
            done.len(),
            groups.len()
        );
    }
    let todo: Vec<usize> = groups
        .iter()
        .copied()
        .filter(|g| !done.contains_key(g))
        .collect();
    if !todo.is_empty() {
        let engine = Engine::load(&a.engine.resolve()?)?;
        let bar = progress_bar(todo.len() * grid.crossings_per_group(), a.quiet, "campaign");
        let record = |unit: &[GroupResult]| -> Result<(), HarnessError> {
            let Some(j) = &journal else { return Ok(()) };
            let rows: Vec<(usize, Vec<String>)> = unit
                .iter()
                .map(|g| (g.group, g.rows.iter().map(csv_row).collect()))
                .collect();
            let refs: Vec<(usize, &[String])> =
                rows.iter().map(|(g, r)| (*g, r.as_slice())).collect();
            j.lock().unwrap_or_else(|p| p.into_inner()).append(&refs)
        };
        let results = run_groups_with(
            &engine,
            grid,
            &todo,
            a.threads,
            &|_| Keep::Nothing,
            &bar,
            &record,
        )?;
        bar.finish_and_clear();
        for g in results {
            done.insert(g.group, g.rows.iter().map(csv_row).collect());
        }
    }
    let mut text = String::new();
    if a.shard.is_some() {
        text.push_str(&journal::shard_line(
            &identity,
            grid.seed,
            &shard,
            groups.len() * levels,
            grid.groups() * levels,
        ));
        text.push('\n');
    }
    text.push_str(CSV_HEADER);
    text.push('\n');
    for rows in done.values() {
        for r in rows {
            text.push_str(r);
            text.push('\n');
        }
    }
    match (journal, &a.out) {
        (Some(j), Some(out)) => j
            .into_inner()
            .unwrap_or_else(|p| p.into_inner())
            .finish(out, &text),
        _ => write_output(None, &text),
    }
}

/// Bytes a run holds per group until it writes its output: the group's scheduling entry and
/// result, and per crossing its row and CSV line (about 0.3 kB).
fn held_bytes_per_group(levels: usize) -> usize {
    std::mem::size_of::<(usize, GroupResult)>()
        + 128
        + levels * (std::mem::size_of::<super::Row>() + 300)
}

/// Refuses, before any crossing, a run whose rows cannot be held until the output is written
/// (they are kept to write it in index order): one line naming the number of crossings, the
/// memory they need and what is available, and the way out (shards).
fn check_memory(groups: usize, levels: usize, available: u64) -> Result<(), HarnessError> {
    let need = (groups as u64).saturating_mul(held_bytes_per_group(levels) as u64);
    if need > available / 10 * 8 {
        return Err(HarnessError::Usage(format!(
            "{} crossings: their rows need about {:.1} GB until the output is written and {:.1} GB \
             of memory is available; split the grid with --shard K/N and `tsd merge` the pieces",
            groups * levels,
            need as f64 / 1e9,
            available as f64 / 1e9
        )));
    }
    Ok(())
}

/// `MemAvailable` of /proc/meminfo, bytes (None where there is none).
fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_whose_rows_cannot_be_held_is_refused_up_front() {
        // 10^7 runs of one condition and 6 levels against 8 GB.
        let e = check_memory(10_000_000, 6, 8 << 30).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let m = e.to_string();
        assert!(
            m.starts_with("60000000 crossings: their rows need about"),
            "{m}"
        );
        assert!(m.contains("--shard K/N") && !m.contains('\n'), "{m}");
        // The paper's Monte Carlo fits easily.
        check_memory(4000, 6, 8 << 30).unwrap();
    }
}
