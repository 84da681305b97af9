//! The groups of a grid on worker threads: units (a group, or a 5-sensor group with its
//! 3-sensor partners) taken in physics batches from a shared lazy schedule
//! ([`super::schedule`]), results handed on as each unit finishes (or put back in the order
//! the caller asked for them).

use super::schedule::Batches;
use super::{Grid, GroupResult, Keep, Row, INDICATORS};
use crate::clean::CleanCrossings;
use crate::engine::{self, Engine};
use crate::error::HarnessError;
use crate::processing::{self, compare_with, Comparison, PositionSeries, Trace};
use firmware_core::Indicator;
use fmu::model::Params;
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// The traces of `groups` (a unit, in that order) for the reference (`level` None) or a
/// level: one crossing, processed as each group's layout.
fn unit_traces(
    runner: &mut engine::Runner<'_>,
    clean: &CleanCrossings,
    grid: &Grid,
    groups: &[usize],
    level: Option<usize>,
) -> Result<Vec<Trace>, HarnessError> {
    let params = grid.crossing_params(groups[0], level);
    if groups.len() == 1 {
        return Ok(vec![processing::process_crossing_clean(
            runner, clean, &params,
        )?]);
    }
    let (five, three) = processing::process_crossing_both_layouts_clean(runner, clean, &params)?;
    let mut traces = vec![five];
    // The last partner takes the 3-sensor trace itself.
    if let Some((&last, rest)) = groups[1..].split_last() {
        for &g in rest {
            let mut t = three.clone();
            t.params = grid.crossing_params(g, level);
            traces.push(t);
        }
        let mut t = three;
        t.params = grid.crossing_params(last, level);
        traces.push(t);
    }
    Ok(traces)
}

/// A group's healthy reference crossing as its comparisons need it: its parameters, its
/// motion and, per indicator ([`INDICATORS`]), its filtered series on the bridge; its trace
/// too where the group keeps traces.
struct Reference {
    params: Params,
    x_front: Vec<f64>,
    series: Vec<PositionSeries>,
    trace: Option<Trace>,
}

impl Reference {
    fn of_trace(trace: Trace, delay: usize) -> Reference {
        let series = INDICATORS
            .iter()
            .map(|&ind| {
                trace
                    .series(ind, processing::Stage::Filtered, delay)
                    .within(0.0, trace.params.span)
            })
            .collect();
        Reference {
            params: trace.params.clone(),
            x_front: trace.x_front.clone(),
            series,
            trace: Some(trace),
        }
    }
}

/// The references of `groups` (a unit, in that order) without their traces: each series
/// built as the crossing is processed ([`processing::FilteredSeries`]), the same samples as
/// [`Reference::of_trace`] without keeping the outputs.
fn stream_references(
    runner: &mut engine::Runner<'_>,
    clean: &CleanCrossings,
    grid: &Grid,
    groups: &[usize],
    delay: usize,
) -> Result<Vec<Reference>, HarnessError> {
    let builders = |params: &Params| -> Vec<processing::FilteredSeries> {
        INDICATORS
            .iter()
            .map(|&ind| processing::FilteredSeries::new(params, ind, delay, 0.0, params.span))
            .collect()
    };
    let push =
        |b: &mut [processing::FilteredSeries], k: usize, out: &firmware_core::Output, x: &[f64]| {
            for s in b.iter_mut() {
                s.push(k, out, x);
            }
        };
    let finish = |b: Vec<processing::FilteredSeries>| -> Vec<PositionSeries> {
        b.into_iter().map(|s| s.finish()).collect()
    };
    let params = grid.crossing_params(groups[0], None);
    let mut five = builders(&params);
    if groups.len() == 1 {
        let x_front = processing::stream_crossing_clean(runner, clean, &params, &mut |k, o, x| {
            push(&mut five, k, o, x)
        })?;
        return Ok(vec![Reference {
            params,
            x_front,
            series: finish(five),
            trace: None,
        }]);
    }
    let three_params = grid.crossing_params(groups[1], None);
    let mut three = builders(&three_params);
    let x_front = processing::stream_both_layouts_clean(
        runner,
        clean,
        &params,
        &mut |k, o, x| push(&mut five, k, o, x),
        &mut |k, o, x| push(&mut three, k, o, x),
    )?;
    let three = finish(three);
    let mut references = vec![Reference {
        params,
        x_front: x_front.clone(),
        series: finish(five),
        trace: None,
    }];
    for &g in &groups[1..] {
        references.push(Reference {
            params: grid.crossing_params(g, None),
            x_front: x_front.clone(),
            series: three.clone(),
            trace: None,
        });
    }
    Ok(references)
}

/// Per indicator ([`INDICATORS`]), the comparison of a crossing of `params`' layout with
/// its reference, from its outputs as they are made ([`processing::Comparer`]).
struct Comparers<'a>(Vec<(usize, processing::Comparer<'a>)>);

impl<'a> Comparers<'a> {
    fn new(params: &'a Params, series: &'a [PositionSeries]) -> Comparers<'a> {
        let layout_has = |ind: Indicator| ind.available(params.sensors.count(), true);
        Comparers(
            INDICATORS
                .iter()
                .enumerate()
                .filter(|&(_, &ind)| layout_has(ind))
                .map(|(slot, &ind)| (slot, processing::Comparer::new(params, &series[slot], ind)))
                .collect(),
        )
    }

    #[inline]
    fn push(&mut self, k: usize, out: &firmware_core::Output) {
        for (_, c) in &mut self.0 {
            c.push(k, out);
        }
    }

    fn finish(self) -> Result<[Option<Comparison>; 3], HarnessError> {
        let mut out = [None; 3];
        for (slot, c) in self.0 {
            out[slot] = Some(c.finish()?);
        }
        Ok(out)
    }
}

/// Computes the groups of one unit: `groups` is one group, or a 5-sensor group followed by
/// the 3-sensor groups whose partner it is. With partners every crossing is simulated once as
/// the 5-sensor TSD and also processed as the 3-sensor TSD. The references are kept; a
/// level's crossings are kept only if a group keeps its traces, else each is compared with
/// its reference as it is processed.
fn compute_unit(
    runner: &mut engine::Runner<'_>,
    clean: &CleanCrossings,
    grid: &Grid,
    groups: &[usize],
    delay: usize,
    keep: &dyn Fn(usize) -> Keep,
    progress: &ProgressBar,
) -> Result<Vec<GroupResult>, HarnessError> {
    let keeps: Vec<Keep> = groups.iter().map(|&g| keep(g)).collect();
    let keep_any = keeps.contains(&Keep::Traces);
    let references = if keep_any {
        unit_traces(runner, clean, grid, groups, None)?
            .into_iter()
            .map(|t| Reference::of_trace(t, delay))
            .collect()
    } else {
        stream_references(runner, clean, grid, groups, delay)?
    };
    progress.inc(groups.len() as u64);
    // [level][group of the unit]: the comparisons, and the traces kept.
    let levels = grid.damage.len();
    let mut comparisons: Vec<Vec<[Option<Comparison>; 3]>> = Vec::with_capacity(levels);
    let mut kept: Vec<Vec<Trace>> = vec![Vec::new(); groups.len()];
    for level in 0..levels {
        // The reference level is the reference crossing itself.
        if grid.is_reference_level(level) {
            comparisons.push(vec![[None; 3]; groups.len()]);
            for (j, reference) in references.iter().enumerate() {
                if let (Keep::Traces, Some(t)) = (keeps[j], &reference.trace) {
                    kept[j].push(t.clone());
                }
            }
            continue;
        }
        let mut level_comparisons = Vec::with_capacity(groups.len());
        if keep_any {
            let traces = unit_traces(runner, clean, grid, groups, Some(level))?;
            for (j, trace) in traces.into_iter().enumerate() {
                let mut slots = [None; 3];
                for (slot, &ind) in INDICATORS.iter().enumerate() {
                    if trace.has(ind) {
                        let reference = &references[j];
                        let reference_trace = reference.trace.as_ref().ok_or_else(|| {
                            HarnessError::Runtime("a kept unit's reference has no trace".into())
                        })?;
                        slots[slot] = Some(compare_with(
                            &trace,
                            reference_trace,
                            &reference.series[slot],
                            ind,
                        )?);
                    }
                }
                level_comparisons.push(slots);
                if keeps[j] == Keep::Traces {
                    kept[j].push(trace);
                }
            }
        } else {
            let params: Vec<Params> = groups
                .iter()
                .map(|&g| grid.crossing_params(g, Some(level)))
                .collect();
            let mut comparers: Vec<Comparers<'_>> = params
                .iter()
                .zip(&references)
                .map(|(p, reference)| Comparers::new(p, &reference.series))
                .collect();
            let x_front = if groups.len() == 1 {
                processing::stream_crossing_clean(runner, clean, &params[0], &mut |k, out, _| {
                    comparers[0].push(k, out)
                })?
            } else {
                let (five, threes) = comparers.split_at_mut(1);
                processing::stream_both_layouts_clean(
                    runner,
                    clean,
                    &params[0],
                    &mut |k, out, _| five[0].push(k, out),
                    &mut |k, out, _| {
                        for c in threes.iter_mut() {
                            c.push(k, out);
                        }
                    },
                )?
            };
            for ((c, reference), p) in comparers.into_iter().zip(&references).zip(&params) {
                processing::same_motion(&x_front, &reference.x_front)?;
                processing::same_geometry(p, &reference.params)?;
                level_comparisons.push(c.finish()?);
            }
        }
        progress.inc(groups.len() as u64);
        comparisons.push(level_comparisons);
    }
    let mut results = Vec::with_capacity(groups.len());
    for (j, ((&group, reference), traces)) in groups.iter().zip(references).zip(kept).enumerate() {
        let (c, run) = grid.group_coordinates(group);
        let reference_seed = grid.crossing_params(group, None).seed;
        let rows = (0..levels)
            .map(|level| Row {
                index: group * levels + level,
                condition: grid.conditions[c],
                run,
                level,
                damage: grid.damage[level],
                seed: grid.crossing_params(group, Some(level)).seed,
                reference_seed,
                comparison: comparisons[level][j],
            })
            .collect();
        results.push(GroupResult {
            group,
            rows,
            traces: match (keeps[j], reference.trace) {
                (Keep::Traces, Some(t)) => Some((t, traces)),
                _ => None,
            },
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
    // Each distinct noiseless crossing simulated once for the whole call (bounded memory).
    let clean = CleanCrossings::default();
    let workers = Workers {
        engine,
        threads,
        clean: &clean,
        progress,
    };
    workers.run(grid, groups, keep, finished)
}

/// Where a campaign's groups run: the engine, the number of worker threads, the cache of
/// noiseless crossings (shared by several grids of one study when their physics overlap,
/// e.g. the noise blocks of one carpet) and the progress bar.
#[derive(Clone, Copy)]
pub struct Workers<'a> {
    pub engine: &'a Engine,
    pub threads: usize,
    pub clean: &'a CleanCrossings,
    pub progress: &'a ProgressBar,
}

impl Workers<'_> {
    /// [`run_groups_with`] on these workers and this cache: `groups` in any order (a group
    /// given twice is computed once); results in the order of `groups`.
    pub fn run(
        &self,
        grid: &Grid,
        groups: &[usize],
        keep: &(dyn Fn(usize) -> Keep + Sync),
        finished: &(dyn Fn(&[GroupResult]) -> Result<(), HarnessError> + Sync),
    ) -> Result<Vec<GroupResult>, HarnessError> {
        // Where each group's result goes: its first position in `groups`.
        let mut first: HashMap<usize, usize> = HashMap::with_capacity(groups.len());
        for (i, &g) in groups.iter().enumerate() {
            first.entry(g).or_insert(i);
        }
        let slots: Mutex<Vec<Option<GroupResult>>> = Mutex::new(vec![None; groups.len()]);
        let store = |unit: Vec<GroupResult>| -> Result<(), HarnessError> {
            finished(&unit)?;
            let mut slots = slots.lock().unwrap_or_else(|p| p.into_inner());
            for r in unit {
                let i = first[&r.group];
                slots[i] = Some(r);
            }
            Ok(())
        };
        self.run_each(grid, &|g| first.contains_key(&g), keep, &store)?;
        let mut slots = slots.into_inner().unwrap_or_else(|p| p.into_inner());
        let mut results = Vec::with_capacity(groups.len());
        for (i, &g) in groups.iter().enumerate() {
            let r = match slots[i].take() {
                Some(r) => r,
                None => results
                    .get(first[&g])
                    .cloned()
                    .ok_or_else(|| HarnessError::Runtime(format!("group {g} was not computed")))?,
            };
            results.push(r);
        }
        Ok(results)
    }

    /// Computes the groups of `grid` that `requested` accepts and hands each unit's results to
    /// `finished` as soon as it is computed (on the worker's thread, in no particular order;
    /// an error stops the run and is returned). Units come lazily from the grid's conditions
    /// ([`Batches`]): memory does not grow with the number of groups.
    ///
    /// Units that share their noiseless crossings (the same run of conditions that differ
    /// only in their noise: a detection-limit map's noise cells, the paper's noise blocks)
    /// are computed one after another by one worker, so the cache holds a crossing while they
    /// need it and two workers do not simulate it at once. A group's result does not depend
    /// on which worker computes it or when.
    pub fn run_each(
        &self,
        grid: &Grid,
        requested: &(dyn Fn(usize) -> bool + Sync),
        keep: &(dyn Fn(usize) -> Keep + Sync),
        finished: &(dyn Fn(Vec<GroupResult>) -> Result<(), HarnessError> + Sync),
    ) -> Result<(), HarnessError> {
        let Workers {
            engine,
            threads,
            clean,
            progress,
        } = *self;
        let delay = processing::filter_group_delay_samples().round() as usize;
        let batches = Batches::new(grid, requested);
        let workers = threads.max(1).min(batches.max_len().max(1));
        let batches = Mutex::new(batches);
        let abort = AtomicBool::new(false);
        let first_error: Mutex<Option<HarnessError>> = Mutex::new(None);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(workers)
            .build()
            .map_err(|e| HarnessError::Runtime(format!("cannot start {workers} threads: {e}")))?;
        pool.scope(|s| {
            for w in 0..workers {
                let (batches, abort, first_error) = (&batches, &abort, &first_error);
                s.spawn(move |_| {
                    let fail = |e: HarnessError| {
                        abort.store(true, Ordering::SeqCst);
                        let mut slot = first_error.lock().unwrap_or_else(|p| p.into_inner());
                        slot.get_or_insert(e);
                    };
                    let next = || batches.lock().unwrap_or_else(|p| p.into_inner()).next();
                    // The runner is started with the worker's first batch (none without one).
                    let mut runner = None;
                    while !abort.load(Ordering::SeqCst) {
                        let Some(batch) = next() else { break };
                        let runner = match &mut runner {
                            Some(r) => r,
                            None => match engine.runner(&format!("tsd-worker-{w}")) {
                                Ok(r) => runner.insert(r),
                                Err(e) => return fail(e),
                            },
                        };
                        for members in batch {
                            if abort.load(Ordering::SeqCst) {
                                return;
                            }
                            if let Err(e) =
                                compute_unit(runner, clean, grid, &members, delay, keep, progress)
                                    .and_then(finished)
                            {
                                return fail(e);
                            }
                        }
                    }
                });
            }
        });
        match first_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// Worker threads: `--threads` or all cores.
pub fn thread_count(requested: Option<usize>) -> usize {
    requested.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    })
}
