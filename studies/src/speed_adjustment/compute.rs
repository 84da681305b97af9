//! The study's crossings (one simulation per job, four processors each) and the rows of its
//! table.

use super::*;
use crate::common::parallel::on_runners;
use crate::common::studied::STUDIED;
use firmware_core::Processor;
use fmu::model::{Noise, Outputs};
use harness_core::campaign::crossing_seed;
use harness_core::engine::{Engine, HarnessError, RecordedOutputs, Runner};
use harness_core::processing::{self, frame_of};
use report::stats;

/// Simulates one 5-sensor crossing with `profile` and feeds it to four firmware processors:
/// the 3-sensor (A, C, E) and 5-sensor TSD, each with the distance-indexed and the fixed-frame
/// shift (sized for the profile's start speed).
pub fn process(
    runner: &mut Runner<'_>,
    params: &Params,
    profile: &SpeedProfile,
) -> Result<Traces, HarnessError> {
    let five = Params {
        sensors: SensorLayout::Five,
        ..profile.params(params)
    };
    let three = Params {
        sensors: SensorLayout::Three,
        ..five.clone()
    };
    let mut procs = Vec::new();
    for p in [&three, &five] {
        for mode in MODES {
            let c = mode_config(p, mode, profile.start_speed);
            procs.push(Processor::new(&c).map_err(processing::cannot_process)?);
        }
    }
    let empty = |p: &Params| Trace {
        params: p.clone(),
        x_front: Vec::new(),
        firmware: Vec::new(),
        outputs: Vec::new(),
    };
    let mut traces = [[empty(&three), empty(&three)], [empty(&five), empty(&five)]];
    let mut seq = 0u32;
    runner.run_profile(
        &five,
        profile,
        RecordedOutputs::Firmware,
        &mut |o: &Outputs| {
            let subset = o.three_sensor_subset();
            for (layout, sample) in [(0, subset.as_ref()), (1, Some(o))] {
                let Some(sample) = sample else { continue };
                for mode in 0..2 {
                    let t = &mut traces[layout][mode];
                    t.firmware
                        .push(procs[2 * layout + mode].push(&frame_of(seq, sample)));
                    t.x_front.push(sample.x_front);
                }
            }
            seq = seq.wrapping_add(1);
        },
    )?;
    Ok(traces)
}

pub(super) fn layout_index(layout: SensorLayout) -> usize {
    match layout {
        SensorLayout::Three => 0,
        SensorLayout::Five => 1,
    }
}

/// What one simulated crossing is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Role {
    /// Noiseless, healthy, fixed track (0: centre, 1: offset).
    Leakage(usize),
    /// SNR noise, drawn track, run r.
    Healthy(usize),
    Damaged(usize),
}

fn crossing_params(base: &Params, seed: u64, role: Role) -> Params {
    let centre = base.carpet_tracks / 2;
    match role {
        Role::Leakage(which) => Params {
            track: Some(centre + which * LEAKAGE_TRACK_OFFSET),
            noise: Noise::None,
            ..base.clone()
        },
        Role::Healthy(run) | Role::Damaged(run) => {
            let damaged = matches!(role, Role::Damaged(_));
            Params {
                track: None,
                noise: Noise::SnrDb(SNR_DB),
                damage: if damaged { DAMAGE } else { 0.0 },
                seed: crossing_seed(seed, run, damaged as usize),
                ..base.clone()
            }
        }
    }
}

/// Every crossing of the study, by case and role.
pub(super) struct Crossings {
    jobs: Vec<(usize, Role)>,
    traces: Vec<Traces>,
}

impl Crossings {
    /// Runs the leakage pair and `runs` healthy and damaged crossings of every case.
    fn run(
        engine: &Engine,
        base: &Params,
        seed: u64,
        runs: usize,
        threads: usize,
    ) -> Result<Crossings, HarnessError> {
        let mut jobs = Vec::new();
        for c in 0..CASES.len() {
            jobs.push((c, Role::Leakage(0)));
            jobs.push((c, Role::Leakage(1)));
            for r in 0..runs {
                jobs.push((c, Role::Healthy(r)));
                jobs.push((c, Role::Damaged(r)));
            }
        }
        let traces = on_runners(
            engine,
            "tsd-speed-adjustment",
            threads,
            &jobs,
            |runner, &(c, role)| {
                let p = crossing_params(base, seed, role);
                process(runner, &p, &CASES[c].profile(base))
            },
        )?;
        Ok(Crossings { jobs, traces })
    }

    /// The traces of case `c`'s crossing `role`, of `studied`'s layout, by mode.
    pub(super) fn get(&self, c: usize, role: Role, studied: &Studied) -> &[Trace; 2] {
        let i = self.jobs.iter().position(|&j| j == (c, role)).expect("job");
        &self.traces[i][layout_index(studied.layout)]
    }
}

/// The study with [`RUNS`] runs: see the module docs. The same seed gives the same numbers
/// whatever `threads`.
pub fn compute(
    engine: &Engine,
    seed: u64,
    threads: usize,
) -> Result<SpeedAdjustment, HarnessError> {
    compute_runs(engine, seed, RUNS, threads)
}

/// [`compute`] with `runs` detection runs per profile (at least 2).
pub fn compute_runs(
    engine: &Engine,
    seed: u64,
    runs: usize,
    threads: usize,
) -> Result<SpeedAdjustment, HarnessError> {
    if runs < 2 {
        return Err(HarnessError::Usage(format!(
            "speed adjustment runs = {runs}: must be at least 2 (the noise floor pairs runs)"
        )));
    }
    let base = base_params(seed);
    let delay = processing::filter_group_delay_samples().round() as usize;
    let crossings = Crossings::run(engine, &base, seed, runs, threads)?;
    let rows = rows(&crossings, &base, runs, delay)?;
    let mut figures: Vec<Figure> = CASES
        .iter()
        .enumerate()
        .filter(|(_, case)| case.start_speed != case.end_speed)
        .map(|(c, case)| figures::leakage(&crossings, c, case, &base, delay))
        .collect();
    figures.push(figures::braking_detection(&crossings, &base, runs, delay));
    let table = markdown::table(&rows);
    let paragraph = markdown::paragraph(&rows, runs);
    Ok(SpeedAdjustment {
        rows,
        figures,
        table,
        paragraph,
    })
}

/// One row per case and studied indicator: per mode the road leakage (the leakage pair's
/// RMS difference) and the detection of [`DAMAGE`] over `runs` runs.
fn rows(
    crossings: &Crossings,
    base: &Params,
    runs: usize,
    delay: usize,
) -> Result<Vec<SpeedRow>, HarnessError> {
    let mut rows = Vec::new();
    for (c, case) in CASES.iter().enumerate() {
        let profile = case.profile(base);
        for st in &STUDIED {
            let indicator = st.indicator;
            let mut row = SpeedRow {
                case: *case,
                studied: st,
                acceleration: profile.acceleration(),
                leakage: [0.0; 2],
                damaged_mean: [0.0; 2],
                damaged_min: [0.0; 2],
                floor_mean: [0.0; 2],
                floor_max: [0.0; 2],
                p_fail: [0.0; 2],
            };
            for m in 0..MODES.len() {
                let (a, b) = (
                    &crossings.get(c, Role::Leakage(0), st)[m],
                    &crossings.get(c, Role::Leakage(1), st)[m],
                );
                row.leakage[m] = processing::compare(b, a, indicator, delay)?.rms;
                let mut damaged = Vec::with_capacity(runs);
                let mut floor = Vec::with_capacity(runs);
                for r in 0..runs {
                    let h = &crossings.get(c, Role::Healthy(r), st)[m];
                    let d = &crossings.get(c, Role::Damaged(r), st)[m];
                    let next = &crossings.get(c, Role::Healthy((r + 1) % runs), st)[m];
                    damaged.push(processing::compare(d, h, indicator, delay)?.rms);
                    floor.push(processing::compare(next, h, indicator, delay)?.rms);
                }
                row.damaged_mean[m] = stats::mean_sd(&damaged).0;
                row.damaged_min[m] = damaged.iter().copied().fold(f64::INFINITY, f64::min);
                row.floor_mean[m] = stats::mean_sd(&floor).0;
                row.floor_max[m] = floor.iter().copied().fold(0.0, f64::max);
                row.p_fail[m] = stats::failed_diagnosis_normal(&floor, &damaged);
            }
            rows.push(row);
        }
    }
    Ok(rows)
}
