//! The groups of a grid on worker threads: units (a group, or a 5-sensor group with its
//! 3-sensor partners) taken from a shared counter, results put back in index order.

use super::{Condition, Grid, GroupResult, Keep, Row, INDICATORS};
use crate::clean::CleanCrossings;
use crate::engine::{self, Engine};
use crate::error::HarnessError;
use crate::processing::{self, compare_with, Comparison, PositionSeries, Trace};
use firmware_core::Indicator;
use fmu::model::Noise;
use fmu::model::Params;
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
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
        let layout_has = |ind: Indicator| {
            ind != Indicator::Kurtosis || params.sensors == fmu::model::SensorLayout::Five
        };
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
    /// [`run_groups_with`] on these workers and this cache.
    ///
    /// Units that share their noiseless crossings (the same run of conditions that differ
    /// only in their noise: a detection-limit map's noise cells, the paper's noise blocks)
    /// are computed one after another by one worker, so the cache holds a crossing while they
    /// need it and two workers do not simulate it at once; the results come back in the
    /// order of `groups` whatever the order of computation.
    pub fn run(
        &self,
        grid: &Grid,
        groups: &[usize],
        keep: &(dyn Fn(usize) -> Keep + Sync),
        finished: &(dyn Fn(&[GroupResult]) -> Result<(), HarnessError> + Sync),
    ) -> Result<Vec<GroupResult>, HarnessError> {
        let Workers {
            engine,
            threads,
            clean,
            progress,
        } = *self;
        let delay = processing::filter_group_delay_samples().round() as usize;
        // Units of work in the order of their first group; a 3-sensor group joins its
        // 5-sensor partner's unit if the partner is requested too (else it is simulated on
        // its own: the same bits, twice the cost).
        let mut units: Vec<Vec<(usize, usize)>> = Vec::new();
        let mut unit_slot: std::collections::HashMap<usize, usize> =
            std::collections::HashMap::new();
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
        let batches = physics_batches(grid, &units);
        let next = AtomicUsize::new(0);
        let abort = AtomicBool::new(false);
        let first_error: Mutex<Option<HarnessError>> = Mutex::new(None);
        let results: Mutex<Vec<(usize, GroupResult)>> =
            Mutex::new(Vec::with_capacity(groups.len()));
        let workers = threads.max(1).min(batches.len().max(1));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(workers)
            .build()
            .map_err(|e| HarnessError::Runtime(format!("cannot start {workers} threads: {e}")))?;
        pool.scope(|s| {
            for w in 0..workers {
                let (next, abort, first_error, results, units, batches) =
                    (&next, &abort, &first_error, &results, &units, &batches);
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
                        let b = next.fetch_add(1, Ordering::SeqCst);
                        let Some(batch) = batches.get(b) else { break };
                        for &u in batch {
                            if abort.load(Ordering::SeqCst) {
                                return;
                            }
                            let unit = &units[u];
                            let members: Vec<usize> = unit.iter().map(|&(_, g)| g).collect();
                            match compute_unit(
                                &mut runner,
                                clean,
                                grid,
                                &members,
                                delay,
                                keep,
                                progress,
                            )
                            .and_then(|rs| finished(&rs).map(|()| rs))
                            {
                                Ok(rs) => results
                                    .lock()
                                    .unwrap_or_else(|p| p.into_inner())
                                    .extend(unit.iter().map(|&(i, _)| i).zip(rs)),
                                Err(e) => return fail(e),
                            }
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
}

/// The units (indices into `units`, each led by its first group) in batches of one run of
/// the conditions that are equal but for their noise: the crossings of a batch share their
/// noiseless physics. Batches are in the order of their first unit, units in a batch in
/// their own order.
fn physics_batches(grid: &Grid, units: &[Vec<(usize, usize)>]) -> Vec<Vec<usize>> {
    let noiseless = |c: &Condition| Condition {
        noise: Noise::None,
        ..*c
    };
    // Per condition, the first condition equal to it but for the noise.
    let class: Vec<usize> = grid
        .conditions
        .iter()
        .enumerate()
        .map(|(c, cond)| {
            grid.conditions
                .iter()
                .position(|o| noiseless(o) == noiseless(cond))
                .unwrap_or(c)
        })
        .collect();
    let mut batches: Vec<Vec<usize>> = Vec::new();
    let mut slot: std::collections::HashMap<(usize, usize), usize> =
        std::collections::HashMap::new();
    for (u, unit) in units.iter().enumerate() {
        let Some(&(_, lead)) = unit.first() else {
            continue;
        };
        let (c, run) = grid.group_coordinates(lead);
        let b = *slot.entry((class[c], run)).or_insert_with(|| {
            batches.push(Vec::new());
            batches.len() - 1
        });
        batches[b].push(u);
    }
    batches
}

/// Worker threads: `--threads` or all cores.
pub fn thread_count(requested: Option<usize>) -> usize {
    requested.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The units of one run that differ only in their noise form one batch (they share their
    /// noiseless crossings); other conditions and runs are batches of their own.
    #[test]
    fn units_that_share_their_physics_are_batched() {
        let cond = |speed: f64, noise: Noise| Condition {
            speed,
            noise,
            ..Condition::default()
        };
        let grid = Grid {
            base: Params::default(),
            conditions: vec![
                cond(20.0, Noise::Std(1e-6)),
                cond(20.0, Noise::Std(5e-6)),
                cond(10.0, Noise::Std(1e-6)),
            ],
            damage: vec![0.0, 0.1],
            runs: 2,
            seed: 1,
        };
        let units: Vec<Vec<(usize, usize)>> = (0..grid.groups()).map(|g| vec![(g, g)]).collect();
        // groups: condition * runs + run
        assert_eq!(
            physics_batches(&grid, &units),
            vec![vec![0, 2], vec![1, 3], vec![4], vec![5]]
        );
    }
}
