//! The groups of a grid on worker threads: units (a group, or a 5-sensor group with its
//! 3-sensor partners) taken from a shared counter, results put back in index order.

use super::{Grid, GroupResult, Keep, Row, INDICATORS};
use crate::clean::CleanCrossings;
use crate::engine::{self, Engine};
use crate::error::HarnessError;
use crate::processing::{self, compare_with, Trace};
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Computes the groups of one unit: `groups` is one group, or a 5-sensor group followed by
/// the 3-sensor groups whose partner it is. With partners every crossing is simulated once as
/// the 5-sensor TSD and also processed as the 3-sensor TSD.
fn compute_unit(
    runner: &mut engine::Runner<'_>,
    clean: &CleanCrossings,
    grid: &Grid,
    groups: &[usize],
    delay: usize,
    keep: &dyn Fn(usize) -> Keep,
    progress: &ProgressBar,
) -> Result<Vec<GroupResult>, HarnessError> {
    let lead = groups[0];
    // Traces of `groups` (in that order) for the reference (`None`) or a level.
    let mut crossing = |level: Option<usize>| -> Result<Vec<Trace>, HarnessError> {
        let params = grid.crossing_params(lead, level);
        let traces = if groups.len() == 1 {
            vec![processing::process_crossing_clean(runner, clean, &params)?]
        } else {
            let (five, three) =
                processing::process_crossing_both_layouts_clean(runner, clean, &params)?;
            let mut traces = vec![five];
            for &g in &groups[1..] {
                let mut t = three.clone();
                t.params = grid.crossing_params(g, level);
                traces.push(t);
            }
            traces
        };
        progress.inc(traces.len() as u64);
        Ok(traces)
    };
    let references = crossing(None)?;
    let mut levels: Vec<Option<Vec<Trace>>> = Vec::with_capacity(grid.damage.len());
    for level in 0..grid.damage.len() {
        // The reference level is the reference crossing itself.
        levels.push(if grid.is_reference_level(level) {
            None
        } else {
            Some(crossing(Some(level))?)
        });
    }
    let mut results = Vec::with_capacity(groups.len());
    for (j, (&group, reference)) in groups.iter().zip(references).enumerate() {
        let (c, run) = grid.group_coordinates(group);
        let keep = keep(group);
        let reference_seed = grid.crossing_params(group, None).seed;
        let reference_series: Vec<processing::PositionSeries> = INDICATORS
            .iter()
            .map(|&ind| reference.series(ind, processing::Stage::Filtered, delay))
            .collect();
        let mut rows = Vec::with_capacity(grid.damage.len());
        let mut traces = Vec::new();
        for (level, level_traces) in levels.iter().enumerate() {
            let mut comparison = [None; 3];
            match level_traces {
                None => {
                    if keep == Keep::Traces {
                        traces.push(reference.clone());
                    }
                }
                Some(level_traces) => {
                    let trace = &level_traces[j];
                    for ((slot, &ind), r) in comparison
                        .iter_mut()
                        .zip(&INDICATORS)
                        .zip(&reference_series)
                    {
                        if trace.has(ind) {
                            *slot = Some(compare_with(trace, &reference, r, ind, delay)?);
                        }
                    }
                    if keep == Keep::Traces {
                        traces.push(trace.clone());
                    }
                }
            }
            rows.push(Row {
                index: group * grid.damage.len() + level,
                condition: grid.conditions[c],
                run,
                level,
                damage: grid.damage[level],
                seed: grid.crossing_params(group, Some(level)).seed,
                reference_seed,
                comparison,
            });
        }
        results.push(GroupResult {
            group,
            rows,
            traces: (keep == Keep::Traces).then_some((reference, traces)),
        });
    }
    Ok(results)
}

/// A progress bar over crossings (hidden with `quiet` or when stderr is not a terminal).
pub fn progress_bar(total: usize, quiet: bool, label: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{msg:>12} [{elapsed_precise}] {bar:40.cyan/blue} {pos}/{len} crossings ({eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(label.to_owned());
    bar
}

/// Runs `groups` of `grid` on `threads` workers (one engine runner each). Results come back
/// in the order of `groups`. `keep(group)` says which groups keep their traces.
pub fn run_groups(
    engine: &Engine,
    grid: &Grid,
    groups: &[usize],
    threads: usize,
    keep: &(dyn Fn(usize) -> Keep + Sync),
    progress: &ProgressBar,
) -> Result<Vec<GroupResult>, HarnessError> {
    run_groups_with(engine, grid, groups, threads, keep, progress, &|_| Ok(()))
}

/// [`run_groups`], calling `finished` with the results of each unit as soon as it is computed
/// (on the worker's thread; an error stops the run and is returned).
pub fn run_groups_with(
    engine: &Engine,
    grid: &Grid,
    groups: &[usize],
    threads: usize,
    keep: &(dyn Fn(usize) -> Keep + Sync),
    progress: &ProgressBar,
    finished: &(dyn Fn(&[GroupResult]) -> Result<(), HarnessError> + Sync),
) -> Result<Vec<GroupResult>, HarnessError> {
    let delay = processing::filter_group_delay_samples().round() as usize;
    // Units of work in the order of their first group; a 3-sensor group joins its 5-sensor
    // partner's unit if the partner is requested too (else it is simulated on its own: the
    // same bits, twice the cost).
    let mut units: Vec<Vec<(usize, usize)>> = Vec::new();
    let mut unit_slot: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    for (i, &g) in groups.iter().enumerate() {
        let u = *unit_slot.entry(grid.unit_of(g)).or_insert_with(|| {
            units.push(Vec::new());
            units.len() - 1
        });
        units[u].push((i, g));
    }
    // The 5-sensor group leads its unit.
    for unit in &mut units {
        unit.sort_by_key(|&(_, g)| grid.five_sensor_partner(g).is_some());
    }
    // Each distinct noiseless crossing simulated once for the whole call (bounded memory).
    let clean = CleanCrossings::default();
    let clean = &clean;
    let next = AtomicUsize::new(0);
    let abort = AtomicBool::new(false);
    let first_error: Mutex<Option<HarnessError>> = Mutex::new(None);
    let results: Mutex<Vec<(usize, GroupResult)>> = Mutex::new(Vec::with_capacity(groups.len()));
    let workers = threads.max(1).min(units.len().max(1));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers)
        .build()
        .map_err(|e| HarnessError::Runtime(format!("cannot start {workers} threads: {e}")))?;
    pool.scope(|s| {
        for w in 0..workers {
            let (next, abort, first_error, results, units) =
                (&next, &abort, &first_error, &results, &units);
            s.spawn(move |_| {
                let fail = |e: HarnessError| {
                    abort.store(true, Ordering::SeqCst);
                    let mut slot = first_error.lock().unwrap_or_else(|p| p.into_inner());
                    slot.get_or_insert(e);
                };
                let mut runner = match engine.runner(&format!("tsd-worker-{w}")) {
                    Ok(r) => r,
                    Err(e) => return fail(e),
                };
                while !abort.load(Ordering::SeqCst) {
                    let u = next.fetch_add(1, Ordering::SeqCst);
                    let Some(unit) = units.get(u) else { break };
                    let members: Vec<usize> = unit.iter().map(|&(_, g)| g).collect();
                    match compute_unit(&mut runner, clean, grid, &members, delay, keep, progress)
                        .and_then(|rs| finished(&rs).map(|()| rs))
                    {
                        Ok(rs) => results
                            .lock()
                            .unwrap_or_else(|p| p.into_inner())
                            .extend(unit.iter().map(|&(i, _)| i).zip(rs)),
                        Err(e) => return fail(e),
                    }
                }
            });
        }
    });
    if let Some(e) = first_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    let mut results = results.into_inner().unwrap_or_else(|p| p.into_inner());
    results.sort_by_key(|(i, _)| *i);
    Ok(results.into_iter().map(|(_, r)| r).collect())
}

/// Worker threads: `--threads` or all cores.
pub fn thread_count(requested: Option<usize>) -> usize {
    requested.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    })
}
