//! The speed adjustment of the paper's section 3 ("In the event of an acceleration or
//! deceleration of the TSD, an adjustment will be made to ensure that the subtraction process
//! continues to remove the influence of the road profile"), measured: firmware-core's
//! distance-indexed shift (the adjustment, its default) against the naive fixed-frame shift
//! (`ShiftMode::FixedFrames`, sized for the speed the TSD enters the bridge with), on crossings
//! that brake 20 -> 14 m/s or accelerate 14 -> 20 m/s at constant rate while the TSD is over
//! the bridge ([`SpeedProfile::over_the_bridge`], through the FMU's `vehicle_speed` input),
//! and at a constant 20 m/s for reference. Both shifts are computed by firmware-core; every
//! crossing goes through one processor per mode and layout.
//!
//! - **Road leakage**: RMS over the bridge of the difference of the filtered indicator between
//!   two noiseless crossings of the healthy bridge with the same speed profile, one on the
//!   carpet's centre track and one on the track [`LEAKAGE_TRACK_OFFSET`] tracks (0.2 m, the
//!   paper scenario's `track_sigma`) to the side. The vehicle motion along the road is the
//!   same, so a shift that cancels the road leaves only the small change of the bridge's
//!   response to the other road's axle forces; what the shift lets through of the two
//!   different road profiles adds to it. This is the term that reaches the damage indicator,
//!   whose healthy reference is a crossing on another track.
//! - **Detection of 10 % damage**: per run a healthy and a 10 % crossing at SNR
//!   [`SNR_DB`] dB on tracks drawn per crossing (as the paper's sections 4.1 and 5), RMS of
//!   (damaged - healthy) filtered indicator against the noise floor healthy run r vs healthy
//!   run r + 1; detected when every damaged RMS is above every floor RMS, with the paper's
//!   normal-assumption failure probability P(floor > damaged).
//!
//! Curvature without pitch reads the 3-sensor TSD (A, B, C at +2, 0, -2 m), the kurtosis the
//! 5-sensor TSD (A..E), each crossing simulated once as the 5-sensor TSD.

use crate::common::noise::PAPER_SNR_DB;
use crate::common::parallel::on_runners;
use crate::common::position::position_panel;
use crate::common::scenario::paper_road;
use crate::common::studied::{Studied, STUDIED};
use firmware_core::{Processor, ShiftMode};
use fmu::model::{Noise, Outputs, Params, SensorLayout};
use harness_core::campaign::crossing_seed;
use harness_core::engine::{Engine, HarnessError, RecordedOutputs, Runner, SpeedProfile};
use harness_core::processing::{self, difference_curve, firmware_config, frame_of, Trace};
use report::fmt::{probability_3dp, um_fixed};
use report::plot::{Figure, Mark, Series as PlotSeries};
use report::stats;
use std::fmt::Write as _;

/// Noise of the detection crossings, dB (the paper's SNR).
pub const SNR_DB: f64 = PAPER_SNR_DB;
/// Damage level whose detection is checked (crack depth / beam depth).
pub const DAMAGE: f64 = 0.1;
/// Runs per profile for the detection (the paper's 15 repeated crossings).
pub const RUNS: usize = 15;
/// The leakage pair's second track, tracks from the centre (0.1 m carpet spacing).
pub const LEAKAGE_TRACK_OFFSET: usize = 2;

/// The shift modes compared, in result order.
pub const MODES: [ShiftMode; 2] = [ShiftMode::Distance, ShiftMode::FixedFrames];

/// One speed profile of the study.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    pub name: &'static str,
    pub start_speed: f64,
    pub end_speed: f64,
}

/// Braking, accelerating, and the constant-speed reference.
pub const CASES: [Case; 3] = [
    Case {
        name: "braking 20 -> 14 m/s",
        start_speed: 20.0,
        end_speed: 14.0,
    },
    Case {
        name: "accelerating 14 -> 20 m/s",
        start_speed: 14.0,
        end_speed: 20.0,
    },
    Case {
        name: "constant 20 m/s",
        start_speed: 20.0,
        end_speed: 20.0,
    },
];

impl Case {
    pub fn profile(&self, params: &Params) -> SpeedProfile {
        SpeedProfile::over_the_bridge(params, self.start_speed, self.end_speed)
    }
}

/// One (profile, indicator) row: per mode ([`MODES`] order) the road leakage and the
/// detection figures; all RMS in m.
#[derive(Clone, Debug)]
pub struct SpeedRow {
    pub case: Case,
    /// The indicator and the layout it is read on.
    pub studied: &'static Studied,
    /// Acceleration over the bridge, m/s^2.
    pub acceleration: f64,
    pub leakage: [f64; 2],
    /// Mean RMS of (10 % - healthy) over the runs.
    pub damaged_mean: [f64; 2],
    /// Smallest RMS of (10 % - healthy) over the runs.
    pub damaged_min: [f64; 2],
    /// Mean and largest RMS of (healthy r + 1 - healthy r).
    pub floor_mean: [f64; 2],
    pub floor_max: [f64; 2],
    /// P(floor > damaged) under the normal assumption (stats::failed_diagnosis_normal).
    pub p_fail: [f64; 2],
}

impl SpeedRow {
    /// Every damaged run above every floor run.
    pub fn detected(&self, mode: usize) -> bool {
        self.damaged_min[mode] > self.floor_max[mode]
    }
}

/// What [`compute`] returns for the report.
pub struct SpeedAdjustment {
    pub rows: Vec<SpeedRow>,
    /// Leakage curves per accelerating profile and the detection curves (x = position on the
    /// bridge).
    pub figures: Vec<Figure>,
    /// Markdown table of [`SpeedAdjustment::rows`].
    pub table: String,
    /// One paragraph summarising the numbers.
    pub paragraph: String,
}

/// The study's road and bridge: the paper's ISO class-A carpet ([`paper_road`]) of `seed`,
/// the 5-sensor TSD.
pub fn base_params(seed: u64) -> Params {
    Params {
        sensors: SensorLayout::Five,
        ..paper_road(seed)
    }
}

/// One crossing's traces: `[layout][mode]`, layout 0 = 3-sensor, 1 = 5-sensor.
pub type Traces = [[Trace; 2]; 2];

/// The firmware configuration of `params` with the shift mode `mode`, the fixed shift sized
/// for `nominal_speed` (m/s).
pub fn mode_config(params: &Params, mode: ShiftMode, nominal_speed: f64) -> firmware_core::Config {
    let mut c = firmware_config(params);
    c.shift_mode = mode as u32;
    c.nominal_speed_m_s = nominal_speed;
    c
}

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
            procs.push(Processor::new(&c).map_err(|e| {
                HarnessError::Usage(format!("the firmware cannot process this crossing: {e}"))
            })?);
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

fn layout_index(layout: SensorLayout) -> usize {
    match layout {
        SensorLayout::Three => 0,
        SensorLayout::Five => 1,
    }
}

/// What one simulated crossing is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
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
    let mut jobs = Vec::new();
    for c in 0..CASES.len() {
        jobs.push((c, Role::Leakage(0)));
        jobs.push((c, Role::Leakage(1)));
        for r in 0..runs {
            jobs.push((c, Role::Healthy(r)));
            jobs.push((c, Role::Damaged(r)));
        }
    }
    let traces: Vec<Traces> = on_runners(
        engine,
        "tsd-speed-adjustment",
        threads,
        &jobs,
        |runner, &(c, role)| {
            let p = crossing_params(&base, seed, role);
            process(runner, &p, &CASES[c].profile(&base))
        },
    )?;
    let find = |c: usize, role: Role| -> &Traces {
        let i = jobs.iter().position(|&j| j == (c, role)).expect("job");
        &traces[i]
    };
    let mut rows = Vec::new();
    let mut figures = Vec::new();
    for (c, case) in CASES.iter().enumerate() {
        let profile = case.profile(&base);
        let mut leak_panels = Vec::new();
        for st in &STUDIED {
            let (indicator, l) = (st.indicator, layout_index(st.layout));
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
            let mut panel = position_panel(
                &format!(
                    "{}: filtered, track +{:.1} m minus centre track, healthy, no noise",
                    st.name,
                    LEAKAGE_TRACK_OFFSET as f64 * base.carpet_spacing
                ),
                "indicator difference (um)",
                1e6,
                &base,
            );
            for (m, &mode) in MODES.iter().enumerate() {
                let (a, b) = (
                    &find(c, Role::Leakage(0))[l][m],
                    &find(c, Role::Leakage(1))[l][m],
                );
                row.leakage[m] = processing::compare(b, a, indicator, delay)?.rms;
                let curve = difference_curve(b, a, indicator, delay);
                panel.series.push(PlotSeries {
                    name: mode_name(mode).into(),
                    points: curve.x.into_iter().zip(curve.value).collect(),
                    mark: Mark::Line,
                });
                let mut damaged = Vec::with_capacity(runs);
                let mut floor = Vec::with_capacity(runs);
                for r in 0..runs {
                    let h = &find(c, Role::Healthy(r))[l][m];
                    let d = &find(c, Role::Damaged(r))[l][m];
                    let next = &find(c, Role::Healthy((r + 1) % runs))[l][m];
                    damaged.push(processing::compare(d, h, indicator, delay)?.rms);
                    floor.push(processing::compare(next, h, indicator, delay)?.rms);
                }
                row.damaged_mean[m] = stats::mean_sd(&damaged).0;
                row.damaged_min[m] = damaged.iter().copied().fold(f64::INFINITY, f64::min);
                row.floor_mean[m] = stats::mean_sd(&floor).0;
                row.floor_max[m] = floor.iter().copied().fold(0.0, f64::max);
                row.p_fail[m] = stats::failed_diagnosis_normal(&floor, &damaged);
            }
            leak_panels.push(panel);
            rows.push(row);
        }
        if case.start_speed != case.end_speed {
            let stem = case.name.split_whitespace().next().unwrap_or("case");
            figures.push(Figure {
                stem: format!("fig_speed_{stem}_leakage"),
                title: format!(
                    "Road leakage, {} over the bridge ({:+.2} m/s^2): distance-indexed vs fixed \
                     {:.0} m/s frame shift",
                    case.name,
                    profile.acceleration(),
                    case.start_speed
                ),
                panels: leak_panels,
            });
        }
    }
    // Detection while braking: run 0's (10 % - healthy) and (healthy 1 - healthy 0) curves, a
    // panel per indicator and shift mode, each on its own scale (the fixed frame shift's are
    // hundreds of times the distance-indexed shift's).
    let mut panels = Vec::new();
    for st in &STUDIED {
        let (indicator, l) = (st.indicator, layout_index(st.layout));
        for (m, &mode) in MODES.iter().enumerate() {
            let mut panel = position_panel(
                &format!(
                    "{}, {}, {}: run 0, SNR {SNR_DB} dB, drawn tracks",
                    st.name,
                    mode_name(mode),
                    CASES[0].name
                ),
                "filtered difference (um)",
                1e6,
                &base,
            );
            let h = &find(0, Role::Healthy(0))[l][m];
            for (what, other) in [
                ("10 % - healthy", &find(0, Role::Damaged(0))[l][m]),
                (
                    "healthy run 1 - healthy",
                    &find(0, Role::Healthy(1 % runs))[l][m],
                ),
            ] {
                let curve = difference_curve(other, h, indicator, delay);
                panel.series.push(PlotSeries {
                    name: what.to_owned(),
                    points: curve.x.into_iter().zip(curve.value).collect(),
                    mark: Mark::Line,
                });
            }
            panels.push(panel);
        }
    }
    figures.push(Figure {
        stem: "fig_speed_braking_detection".into(),
        title: format!(
            "{:.0} % damage while braking 20 -> 14 m/s: distance-indexed vs fixed frame shift",
            DAMAGE * 100.0
        ),
        panels,
    });
    let table = table(&rows);
    let paragraph = paragraph(&rows, runs);
    Ok(SpeedAdjustment {
        rows,
        figures,
        table,
        paragraph,
    })
}

fn mode_name(m: ShiftMode) -> &'static str {
    match m {
        ShiftMode::Distance => "distance-indexed shift",
        ShiftMode::FixedFrames => "fixed frame shift",
    }
}

/// The markdown table of the rows (um; "distance / fixed" per cell).
pub fn table(rows: &[SpeedRow]) -> String {
    let mut s = String::from(
        "| profile | indicator | road leakage (um) distance / fixed | 10 % RMS mean (um) \
         distance / fixed | noise floor mean / max (um) distance | noise floor mean / max \
         (um) fixed | P(fail) distance / fixed | 10 % detected distance / fixed |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let yes = |m: usize| if r.detected(m) { "yes" } else { "no" };
        let _ = writeln!(
            s,
            "| {} ({:+.2} m/s²) | {} | {} / {} | {} / {} | {} / {} | {} / {} | {} / {} | {} / {} |",
            r.case.name,
            r.acceleration,
            r.studied.name,
            um_fixed(r.leakage[0], 3),
            um_fixed(r.leakage[1], 3),
            um_fixed(r.damaged_mean[0], 3),
            um_fixed(r.damaged_mean[1], 3),
            um_fixed(r.floor_mean[0], 3),
            um_fixed(r.floor_max[0], 3),
            um_fixed(r.floor_mean[1], 3),
            um_fixed(r.floor_max[1], 3),
            probability_3dp(r.p_fail[0]),
            probability_3dp(r.p_fail[1]),
            yes(0),
            yes(1),
        );
    }
    s
}

fn paragraph(rows: &[SpeedRow], runs: usize) -> String {
    let changing: Vec<&SpeedRow> = rows
        .iter()
        .filter(|r| r.case.start_speed != r.case.end_speed)
        .collect();
    let max = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0, f64::max) * 1e6;
    let leak_d = max(&mut changing.iter().map(|r| r.leakage[0]));
    let leak_f = changing
        .iter()
        .map(|r| r.leakage[1])
        .fold(f64::INFINITY, f64::min)
        * 1e6;
    let constant = max(&mut rows
        .iter()
        .filter(|r| r.case.start_speed == r.case.end_speed)
        .map(|r| r.leakage[0]));
    let detected = |m: usize| changing.iter().filter(|r| r.detected(m)).count();
    let n = changing.len();
    format!(
        "The paper's speed adjustment is firmware-core's distance-indexed shift: the first half of \
         each indicator is read back at exactly one (two) sensor spacing(s) of odometer distance, \
         so the two halves see the same road points whatever the speed. Braking 20 -> 14 m/s or \
         accelerating 14 -> 20 m/s over the bridge, the road leakage (filtered indicator, \
         centre track against a track 0.2 m aside, healthy, no noise) stays at most {leak_d:.3} um \
         with it (constant 20 m/s: {constant:.3} um, the change of the bridge's response to the \
         other track's axle forces), while a naive shift by a fixed number of frames, sized for \
         the entry speed, lets through at least {leak_f:.3} um. With {runs} runs at SNR {SNR_DB} dB \
         per profile, 10 % damage stays detected (every damaged RMS above every noise-floor RMS) \
         in {} of {n} speed-changing cases with the distance-indexed shift and in {} of {n} with \
         the fixed frame shift.",
        detected(0),
        detected(1),
    )
}
