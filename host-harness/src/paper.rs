//! `tsd paper`: the paper's sections 3–5 end to end through the product path (FMU → frames →
//! firmware-core), written to `DIR/report.md` with a PNG and a CSV per figure and Table 2.
//!
//! Crossings:
//! - Sections 3–4 (Fig. 3–5, 7, 8): three sensors, no noise, the centre track of the carpet,
//!   one crossing per damage level 0, 0.1 … 0.5.
//! - Sections 4.1 and 5 (Fig. 10–15, Table 2): a Monte Carlo grid ([`crate::campaign`]) of
//!   SNR 75 dB crossings on a track drawn per crossing, per run a healthy reference and one
//!   crossing per damage level, in two layouts that are one TSD: the 3-sensor TSD is the
//!   5-sensor TSD's sensors A, C, E, so each crossing is simulated once and processed as both
//!   (the model gives a sensor the same noise in either layout; [`crate::campaign`]):
//!   section 4.1's curvature without pitch (Fig. 10–12, its Table 2 rows) on the 3-sensor TSD
//!   (A, B, C at +2, 0, -2 m, as Fig. 8), section 5's kurtosis (Fig. 14, 15, its Table 2
//!   rows) on the 5-sensor TSD (A..E). The first `--runs` (15) runs are the paper's repeated
//!   crossings (Fig. 12, 15, the normal-assumption Table 2); all `--mc-runs` (1000) runs of
//!   each layout give the empirical failure probabilities with confidence intervals.
//!
//! Everything is a function of `--seed`: the same seed gives the same report, figures and
//! tables bit for bit, whatever the thread count.

use crate::campaign::{self, Condition, Grid, GroupResult, Keep, INDICATORS};
use crate::cli::PaperArgs;
use crate::engine::{self, Channels, Engine, EngineChoice, HarnessError};
use crate::plot::{self, Figure, Mark, Panel, Series as PlotSeries};
use crate::processing::{self, difference_curve, Stage, Trace};
use crate::stats;
use firmware_core::Indicator;
use fmu::model::{Params, RoadKind, SensorLayout, Simulation};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// Damage levels of the paper (crack depth / beam depth).
pub const LEVELS: [f64; 6] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];

/// The paper's Table 2 (probability of a failed diagnosis between adjacent levels, for the
/// time-shifted kurtosis of Fig. 15, 15 runs, normal assumption).
pub const PAPER_TABLE2: [(&str, f64); 4] = [
    ("10% - 20%", 0.0668),
    ("20% - 30%", 0.00289),
    ("30% - 40%", 0.00695),
    ("40% - 50%", 0.01255),
];

/// Paper SNR, dB (section 4.1).
pub const PAPER_SNR_DB: f64 = 75.0;

/// Study settings.
#[derive(Clone, Debug)]
pub struct Study {
    /// Runs per level for Fig. 12 / 15 and the normal-assumption table (paper: 15).
    pub runs: usize,
    /// Runs per level of the Monte Carlo (>= runs; the first `runs` are shared).
    pub mc_runs: usize,
    pub seed: u64,
    /// Noise of the Monte Carlo crossings, dB (paper: 75).
    pub snr_db: f64,
    pub threads: usize,
    pub quiet: bool,
}

impl Study {
    pub fn from_args(a: &PaperArgs) -> Study {
        let runs = a.runs.unwrap_or(if a.quick { 3 } else { 15 });
        let mc_runs = a.mc_runs.unwrap_or(if a.quick { 8 } else { 1000 });
        Study {
            runs,
            mc_runs,
            seed: a.seed,
            snr_db: a.snr,
            threads: campaign::thread_count(a.threads),
            quiet: a.quiet,
        }
    }

    /// Runs simulated per level and layout.
    pub fn total_runs(&self) -> usize {
        self.runs.max(self.mc_runs)
    }

    /// The study's road: the paper's ISO class-A carpet, one carpet for the whole study.
    pub fn base_params(&self) -> Params {
        Params {
            road: RoadKind::Iso,
            // The FMU's seeds are Integers in [0, 2^31 - 1] (tsd campaign does the same).
            road_seed: self.seed & 0x7FFF_FFFF,
            ..Params::default()
        }
    }

    /// The Monte Carlo grid of sections 4.1 and 5.
    pub fn grid(&self) -> Grid {
        let mut base = self.base_params();
        base.track = None;
        Grid {
            base,
            // Section 4.1 (Fig. 10-12, the curvature's Table 2 rows) reads three sensors at
            // +2, 0, -2 m, as Fig. 8 does; section 5's kurtosis needs five (A..E). The three
            // are the five's A, C, E: run r and level l are one crossing read by both.
            conditions: [CURVATURE_LAYOUT, KURTOSIS_LAYOUT]
                .into_iter()
                .map(|sensors| Condition {
                    sensors,
                    speed: Params::default().speed,
                    snr: Some(self.snr_db),
                })
                .collect(),
            damage: LEVELS.to_vec(),
            runs: self.total_runs(),
            seed: self.seed,
        }
    }

    /// Section 3's noiseless single-track crossing at `damage`.
    pub fn clean_params(&self, damage: f64) -> Params {
        let mut p = self.base_params();
        p.sensors = SensorLayout::Three;
        p.track = Some(p.carpet_tracks / 2);
        p.damage = damage;
        p
    }
}

/// Sensor layout of section 4.1's curvature without pitch (A, B, C at +2, 0, -2 m).
pub const CURVATURE_LAYOUT: SensorLayout = SensorLayout::Three;
/// Sensor layout of section 5's kurtosis (A..E at +2, +1, 0, -1, -2 m).
pub const KURTOSIS_LAYOUT: SensorLayout = SensorLayout::Five;
/// Condition index of each layout in [`Study::grid`].
pub const CURVATURE_CONDITION: usize = 0;
pub const KURTOSIS_CONDITION: usize = 1;

/// The two indicators of the study and the grid condition each comes from.
#[derive(Clone, Copy, Debug)]
pub struct Studied {
    pub indicator: Indicator,
    /// Condition index in [`Study::grid`].
    pub condition: usize,
    pub title: &'static str,
    pub key: &'static str,
}

pub const STUDIED: [Studied; 2] = [
    Studied {
        indicator: Indicator::CurvatureNoPitch,
        condition: CURVATURE_CONDITION,
        title: "time-shifted curvature without pitch (3-sensor TSD, A, B, C at 2 m spacing)",
        key: "curvature_no_pitch",
    },
    Studied {
        indicator: Indicator::Kurtosis,
        condition: KURTOSIS_CONDITION,
        title: "time-shifted kurtosis (5-sensor TSD, A to E at 1 m spacing)",
        key: "kurtosis",
    },
];

fn indicator_slot(ind: Indicator) -> usize {
    INDICATORS.iter().position(|&i| i == ind).unwrap_or(0)
}

/// RMS (m) and peak position (m) per level and run for one studied indicator.
pub struct Matrix {
    pub rms: Vec<Vec<f64>>,
    pub peak: Vec<Vec<f64>>,
}

fn matrix(
    grid: &Grid,
    results: &[GroupResult],
    indicator: Indicator,
    condition: usize,
    runs: usize,
    delay: usize,
) -> Result<Matrix, HarnessError> {
    let slot = indicator_slot(indicator);
    let mut rms = vec![vec![f64::NAN; grid.runs]; grid.damage.len()];
    let mut peak = rms.clone();
    let mut healthy: Vec<&Trace> = Vec::new();
    for g in results {
        let (c, run) = grid.group_coordinates(g.group);
        if c != condition {
            continue;
        }
        for row in &g.rows {
            if let Some(cmp) = row.comparison[slot] {
                rms[row.level][run] = cmp.rms;
                peak[row.level][run] = cmp.peak_x;
            }
        }
        if run < runs {
            if let Some((reference, _)) = &g.traces {
                healthy.push(reference);
            }
        }
    }
    // Level 0: the noise floor, healthy run r against healthy run r + 1 (paper runs only).
    if let Some(zero) = grid.damage.iter().position(|&d| d == 0.0) {
        if healthy.len() >= 2 {
            for r in 0..healthy.len() {
                let cmp = processing::compare(
                    healthy[r],
                    healthy[(r + 1) % healthy.len()],
                    indicator,
                    delay,
                )?;
                rms[zero][r] = cmp.rms;
                peak[zero][r] = cmp.peak_x;
            }
        }
    }
    Ok(Matrix { rms, peak })
}

/// One row of Table 2.
#[derive(Clone, Debug, PartialEq)]
pub struct TableRow {
    pub indicator: &'static str,
    pub lower: usize,
    pub label: String,
    pub paper: Option<f64>,
    pub p_normal_runs: f64,
    pub runs: usize,
    pub p_normal_mc: f64,
    /// Independent pairs (lower level run r, higher level run r + 1) with X_lower >= X_higher.
    pub failures: usize,
    pub pairs: usize,
    pub ci: (f64, f64),
}

fn table_rows(s: &Studied, m: &Matrix, runs: usize) -> Vec<TableRow> {
    let mut rows = Vec::new();
    // Adjacent damaged levels (the healthy level has no Monte Carlo comparison).
    for lower in 1..LEVELS.len() - 1 {
        let (lo, hi) = (&m.rms[lower], &m.rms[lower + 1]);
        let n = lo.len();
        // Pair run r of the lower level with run r + 1 of the higher one: different
        // references and crossings, so the pairs are independent draws of (X_lo, X_hi).
        let pairs = if n >= 2 { n } else { 0 };
        let failures = (0..pairs).filter(|&r| lo[r] >= hi[(r + 1) % n]).count();
        let label = format!(
            "{:.0}% - {:.0}%",
            LEVELS[lower] * 100.0,
            LEVELS[lower + 1] * 100.0
        );
        rows.push(TableRow {
            indicator: s.key,
            lower,
            paper: PAPER_TABLE2
                .iter()
                .find(|(l, _)| *l == label)
                .map(|(_, p)| *p),
            label,
            p_normal_runs: stats::failed_diagnosis_normal(&lo[..runs], &hi[..runs]),
            runs,
            p_normal_mc: stats::failed_diagnosis_normal(lo, hi),
            failures,
            pairs,
            ci: stats::wilson_interval(failures, pairs, stats::Z95),
        });
    }
    rows
}

/// Median of the finite values.
fn median(xs: &[f64]) -> f64 {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Mean over runs of the (damaged − healthy) filtered curves, per level, on the common grid.
fn mean_difference_curves(
    results: &[GroupResult],
    grid: &Grid,
    s: &Studied,
    runs: usize,
    delay: usize,
) -> Vec<PlotSeries> {
    // Per level: positions, summed differences, number of runs summed.
    type Sum = Option<(Vec<f64>, Vec<f64>, usize)>;
    let mut sums: Vec<Sum> = vec![None; LEVELS.len()];
    for g in results {
        let (c, run) = grid.group_coordinates(g.group);
        if c != s.condition || run >= runs {
            continue;
        }
        let Some((reference, traces)) = &g.traces else {
            continue;
        };
        for (level, t) in traces.iter().enumerate() {
            let d = difference_curve(t, reference, s.indicator, delay);
            match &mut sums[level] {
                None => sums[level] = Some((d.x, d.value, 1)),
                Some((x, v, n)) if *x == d.x => {
                    for (a, b) in v.iter_mut().zip(&d.value) {
                        *a += b;
                    }
                    *n += 1;
                }
                Some(_) => {}
            }
        }
    }
    sums.into_iter()
        .enumerate()
        .filter_map(|(level, s)| {
            s.map(|(x, v, n)| PlotSeries {
                name: level_name(LEVELS[level]),
                points: x
                    .into_iter()
                    .zip(v.into_iter().map(|v| v / n as f64))
                    .collect(),
                mark: Mark::Line,
            })
        })
        .collect()
}

fn level_name(d: f64) -> String {
    if d == 0.0 {
        "healthy".into()
    } else {
        format!("{:.0}% damage", d * 100.0)
    }
}

fn peak_position(series: &PlotSeries, lo: f64, hi: f64) -> f64 {
    series
        .points
        .iter()
        .filter(|(x, _)| (lo..=hi).contains(x))
        .fold((f64::NAN, -1.0), |(bx, by), &(x, y)| {
            if y.abs() > by {
                (x, y.abs())
            } else {
                (bx, by)
            }
        })
        .0
}

// ---- figures -------------------------------------------------------------------------------

const X_LABEL: &str = "position on the bridge (m from the left support)";
const WINDOW: (f64, f64) = (-4.0, 24.0);

fn windowed(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    points
        .filter(|(x, _)| (WINDOW.0..=WINDOW.1).contains(x))
        .collect()
}

fn reference_lines(p: &Params) -> Vec<f64> {
    vec![0.0, p.span, p.crack_position]
}

/// A panel against position on the bridge: the common window, supports and crack marked.
fn position_panel(title: &str, y_label: &str, y_scale: f64, p: &Params) -> Panel {
    let mut panel = Panel::new(title, X_LABEL, y_label, y_scale);
    panel.vlines = reference_lines(p);
    panel.x_range = Some(WINDOW);
    panel
}

/// Position of sensor `j` at sample `k` (the model's CG position and layout offsets).
fn sensor_x(t: &Trace, j: usize, k: usize) -> f64 {
    t.params.cg_position(t.x_front[k]) + t.params.sensors.offsets()[j]
}

const SENSOR_NAMES: [&str; 5] = ["A", "B", "C", "D", "E"];

fn per_sensor_figure(
    stem: &str,
    title: &str,
    y_label: &str,
    y_scale: f64,
    clean: &[Trace],
    value: fn(&Trace, usize, usize) -> f64,
) -> Figure {
    let n = clean[0].params.sensors.count();
    let panels = (0..n)
        .map(|j| {
            let mut panel = position_panel(
                &format!(
                    "sensor {} (offset {:+} m); dashed: supports, crack",
                    SENSOR_NAMES[j],
                    clean[0].params.sensors.offsets()[j]
                ),
                y_label,
                y_scale,
                &clean[0].params,
            );
            for t in clean {
                panel.series.push(PlotSeries {
                    name: level_name(t.params.damage),
                    points: windowed(
                        (0..t.x_front.len()).map(|k| (sensor_x(t, j, k), value(t, j, k))),
                    ),
                    mark: Mark::Line,
                });
            }
            panel
        })
        .collect();
    Figure {
        stem: stem.into(),
        title: title.into(),
        panels,
    }
}

fn indicator_figure(
    stem: &str,
    title: &str,
    traces: &[Trace],
    indicator: Indicator,
    stage: Stage,
    delay: usize,
) -> Figure {
    let mut panel = position_panel(
        match stage {
            Stage::Raw => "raw; dashed: supports, crack",
            Stage::Filtered => {
                "Butterworth 9th order 20 Hz, group delay compensated; dashed: supports, crack"
            }
        },
        "indicator (um)",
        1e6,
        &traces[0].params,
    );
    for t in traces {
        let s = t.series(indicator, stage, delay);
        panel.series.push(PlotSeries {
            name: level_name(t.params.damage),
            points: windowed(s.x.into_iter().zip(s.value)),
            mark: Mark::Line,
        });
    }
    Figure {
        stem: stem.into(),
        title: title.into(),
        panels: vec![panel],
    }
}

fn rms_figure(stem: &str, title: &str, m: &Matrix, runs: usize) -> Figure {
    let mut panel = Panel::new(
        &format!("{runs} runs per level; healthy: run r against run r + 1 (noise floor)"),
        "run",
        "RMS of (damaged - healthy) filtered indicator (um)",
        1e6,
    );
    for (level, row) in m.rms.iter().enumerate() {
        panel.series.push(PlotSeries {
            name: level_name(LEVELS[level]),
            points: (0..runs).map(|r| ((r + 1) as f64, row[r])).collect(),
            mark: Mark::Points,
        });
    }
    Figure {
        stem: stem.into(),
        title: title.into(),
        panels: vec![panel],
    }
}

// ---- the study -----------------------------------------------------------------------------

/// Everything the report needs.
pub struct Outcome {
    pub table: Vec<TableRow>,
    pub location: Vec<LocationRow>,
    pub rms_summary: Vec<(String, Vec<(f64, f64)>)>,
    pub figures: Vec<Figure>,
    pub delay_samples: f64,
    /// Noise standard deviation per channel (sensors 1..5 in m, pitch in rad) that SNR 75 dB
    /// gives on the first noisy 5-sensor crossing (model in-process, for the report only).
    pub noise_sigma: Vec<f64>,
    /// Every Monte Carlo crossing as a `tsd campaign` CSV (the same grid and seeds as
    /// `tsd campaign --runs N --seed S`, so the same bytes).
    pub monte_carlo_csv: String,
}

/// Damage location per level.
#[derive(Clone, Debug, PartialEq)]
pub struct LocationRow {
    pub indicator: &'static str,
    pub damage: f64,
    pub true_x: f64,
    /// Peak of the mean difference curve over the paper runs.
    pub mean_curve_peak: f64,
    /// Median of the per-run peaks over the paper runs.
    pub median_peak_runs: f64,
    /// Median and quartile spread over all Monte Carlo runs.
    pub median_peak_mc: f64,
    pub iqr_mc: (f64, f64),
}

fn quartiles(xs: &[f64]) -> (f64, f64) {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    (q(0.25), q(0.75))
}

/// Runs the whole study (no files written).
pub fn compute(engine: &Engine, study: &Study) -> Result<Outcome, HarnessError> {
    let grid = study.grid();
    grid.validate()?;
    for &d in &LEVELS {
        engine::validate(&study.clean_params(d))?;
    }
    let delay_samples = processing::filter_group_delay_samples();
    let delay = delay_samples.round() as usize;
    let bar = campaign::progress_bar(
        LEVELS.len() + grid.groups() * grid.crossings_per_group(),
        study.quiet,
        "paper",
    );
    // Sections 3-4: noiseless, single track, all outputs.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(study.threads)
        .build()
        .map_err(|e| HarnessError::Runtime(e.to_string()))?;
    let clean: Vec<Trace> = pool.install(|| {
        LEVELS
            .par_iter()
            .map_init(
                || engine.runner("tsd-paper-clean"),
                |runner, &d| {
                    let runner = runner
                        .as_mut()
                        .map_err(|e| HarnessError::Runtime(e.to_string()))?;
                    let t =
                        processing::process_crossing(runner, &study.clean_params(d), Channels::All);
                    bar.inc(1);
                    t
                },
            )
            .collect::<Result<Vec<_>, _>>()
    })?;
    // Sections 4.1 and 5: the Monte Carlo grid; traces kept for the paper runs.
    let groups: Vec<usize> = (0..grid.groups()).collect();
    let runs = study.runs;
    let keep = |g: usize| {
        if grid.group_coordinates(g).1 < runs {
            Keep::Traces
        } else {
            Keep::Nothing
        }
    };
    let results = campaign::run_groups(engine, &grid, &groups, study.threads, &keep, &bar)?;
    bar.finish_and_clear();

    let mut figures = vec![
        per_sensor_figure(
            "fig03_sensor_readings",
            "Fig. 3: sensor readings h (distance sensor to surface) for six damage levels",
            "reading h (mm)",
            1e3,
            &clean,
            |t, j, k| t.outputs[k].h[j],
        ),
        per_sensor_figure(
            "fig04_bounce_pitch",
            "Fig. 4: bounce and pitch part of the readings, bounce + e * pitch",
            "bounce + e * pitch (mm)",
            1e3,
            &clean,
            // A point at offset e on the body moves up by bounce + e * pitch (model convention).
            |t, j, k| t.outputs[k].bounce + t.params.sensors.offsets()[j] * t.outputs[k].pitch,
        ),
        per_sensor_figure(
            "fig05_bridge_under_sensors",
            "Fig. 5: bridge displacement under each sensor (up-positive)",
            "bridge displacement (mm)",
            1e3,
            &clean,
            |t, j, k| t.outputs[k].bridge[j],
        ),
        indicator_figure(
            "fig07_curvature",
            "Fig. 7: time-shifted curvature with pitch (eq. 11), no noise, single track",
            &clean,
            Indicator::Curvature,
            Stage::Raw,
            delay,
        ),
        indicator_figure(
            "fig08_curvature_no_pitch",
            "Fig. 8: time-shifted curvature with the measured pitch removed, no noise",
            &clean,
            Indicator::CurvatureNoPitch,
            Stage::Raw,
            delay,
        ),
    ];
    // Run 0 of each condition, for Fig. 10, 11 and 14.
    let run0 = |cond: usize| -> Vec<Trace> {
        results
            .iter()
            .find(|g| grid.group_coordinates(g.group) == (cond, 0))
            .and_then(|g| g.traces.as_ref())
            .map(|(_, levels)| levels.clone())
            .unwrap_or_default()
    };
    let noisy = run0(CURVATURE_CONDITION);
    if !noisy.is_empty() {
        figures.push(indicator_figure(
            "fig10_curvature_noise_raw",
            &format!(
                "Fig. 10: time-shifted curvature without pitch, 3-sensor TSD, SNR {} dB, random \
                 track, raw",
                study.snr_db
            ),
            &noisy,
            Indicator::CurvatureNoPitch,
            Stage::Raw,
            delay,
        ));
        figures.push(indicator_figure(
            "fig11_curvature_noise_filtered",
            "Fig. 11: the same after the Butterworth low-pass",
            &noisy,
            Indicator::CurvatureNoPitch,
            Stage::Filtered,
            delay,
        ));
    }
    let noisy = run0(KURTOSIS_CONDITION);
    if !noisy.is_empty() {
        figures.push(indicator_figure(
            "fig14_kurtosis_filtered",
            &format!(
                "Fig. 14: time-shifted kurtosis (eq. 14), 5-sensor TSD, SNR {} dB, random track, \
                 filtered",
                study.snr_db
            ),
            &noisy,
            Indicator::Kurtosis,
            Stage::Filtered,
            delay,
        ));
    }
    let mut table = Vec::new();
    let mut location = Vec::new();
    let mut rms_summary = Vec::new();
    for s in &STUDIED {
        let m = matrix(&grid, &results, s.indicator, s.condition, runs, delay)?;
        let fig = if s.indicator == Indicator::Kurtosis {
            15
        } else {
            12
        };
        figures.push(rms_figure(
            &format!("fig{fig}_rms_{}", s.key),
            &format!(
                "Fig. {fig}: RMS of (damaged - healthy) filtered {}",
                s.title
            ),
            &m,
            runs,
        ));
        table.extend(table_rows(s, &m, runs));
        let curves = mean_difference_curves(&results, &grid, s, runs, delay);
        let mut panel = position_panel(
            &format!(
                "mean over {runs} runs; dashed: supports and the true crack at {} m",
                grid.base.crack_position
            ),
            "mean (damaged - healthy) filtered (um)",
            1e6,
            &grid.base,
        );
        for (level, &d) in LEVELS.iter().enumerate().skip(1) {
            let Some(curve) = curves.iter().find(|c| c.name == level_name(d)) else {
                continue;
            };
            location.push(LocationRow {
                indicator: s.key,
                damage: d,
                true_x: grid.base.crack_position,
                mean_curve_peak: {
                    let layout = grid.conditions[s.condition].sensors;
                    let margin = processing::indicator_half_span(layout, s.indicator);
                    peak_position(curve, margin, grid.base.span - margin)
                },
                median_peak_runs: median(&m.peak[level][..runs]),
                median_peak_mc: median(&m.peak[level]),
                iqr_mc: quartiles(&m.peak[level]),
            });
            panel.series.push(curve.clone());
        }
        figures.push(Figure {
            stem: format!("fig_location_{}", s.key),
            title: format!("Damage location from the {}", s.title),
            panels: vec![panel],
        });
        rms_summary.push((
            s.title.to_owned(),
            m.rms.iter().map(|r| stats::mean_sd(&r[..runs])).collect(),
        ));
    }
    // The curvature with pitch (Fig. 7's indicator) for contrast: pitch hides the damage.
    let with_pitch = matrix(
        &grid,
        &results,
        Indicator::Curvature,
        CURVATURE_CONDITION,
        runs,
        delay,
    )?;
    rms_summary.push((
        "time-shifted curvature with pitch (3-sensor TSD, A, B, C)".to_owned(),
        with_pitch
            .rms
            .iter()
            .map(|r| stats::mean_sd(&r[..runs]))
            .collect(),
    ));
    // What SNR 75 dB means in metres for this model (the paper: "noise of 5 microns").
    let noise_sigma =
        Simulation::new(grid.crossing_params(KURTOSIS_CONDITION * grid.runs, Some(1)))
            .map(|sim| sim.noise_sigma().to_vec())
            .unwrap_or_default();
    let mut monte_carlo_csv = String::from(campaign::CSV_HEADER);
    monte_carlo_csv.push('\n');
    for row in results.iter().flat_map(|g| &g.rows) {
        monte_carlo_csv.push_str(&campaign::csv_row(row));
        monte_carlo_csv.push('\n');
    }
    Ok(Outcome {
        table,
        location,
        rms_summary,
        figures,
        delay_samples,
        noise_sigma,
        monte_carlo_csv,
    })
}

fn fmt_p(p: f64) -> String {
    if p == 0.0 {
        "0".into()
    } else if p < 1e-4 {
        format!("{p:.2e}")
    } else {
        format!("{p:.5}")
    }
}

/// table2.csv
pub fn table_csv(rows: &[TableRow]) -> String {
    let mut s = String::from(
        "indicator,levels,paper,runs,p_normal_runs,mc_runs,p_normal_mc,mc_failures,mc_pairs,p_empirical,ci95_low,ci95_high\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{:?},{},{:?},{},{},{:?},{:?},{:?}",
            r.indicator,
            r.label,
            r.paper.map_or(String::new(), |p| format!("{p:?}")),
            r.runs,
            r.p_normal_runs,
            r.pairs,
            r.p_normal_mc,
            r.failures,
            r.pairs,
            if r.pairs > 0 {
                r.failures as f64 / r.pairs as f64
            } else {
                f64::NAN
            },
            r.ci.0,
            r.ci.1
        );
    }
    s
}

fn location_csv(rows: &[LocationRow]) -> String {
    let mut s = String::from(
        "indicator,damage,true_x,mean_curve_peak_x,median_peak_x_runs,median_peak_x_mc,q25_peak_x_mc,q75_peak_x_mc\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            r.indicator,
            r.damage,
            r.true_x,
            r.mean_curve_peak,
            r.median_peak_runs,
            r.median_peak_mc,
            r.iqr_mc.0,
            r.iqr_mc.1
        );
    }
    s
}

/// The computed findings at the top of the report.
fn summary(s: &mut String, study: &Study, o: &Outcome) {
    for (name, ms) in &o.rms_summary {
        let means: Vec<f64> = ms.iter().map(|m| m.0).collect();
        let rising = means.windows(2).all(|w| w[1] > w[0]);
        let _ = writeln!(
            s,
            "- {name}: mean RMS of (damaged - healthy) over {} runs from {:.2} um (healthy, \
             noise floor) to {:.2} um (50 %); {}.",
            study.runs,
            means.first().copied().unwrap_or(f64::NAN) * 1e6,
            means.last().copied().unwrap_or(f64::NAN) * 1e6,
            if rising {
                "it rises with every damage step"
            } else {
                "it does **not** rise monotonically with damage"
            }
        );
    }
    for st in &STUDIED {
        let rows: Vec<&TableRow> = o.table.iter().filter(|r| r.indicator == st.key).collect();
        let worst_normal = rows.iter().map(|r| r.p_normal_runs).fold(0.0, f64::max);
        let failures: usize = rows.iter().map(|r| r.failures).sum();
        let worst_upper = rows.iter().map(|r| r.ci.1).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "- {}: failed-diagnosis probability between adjacent levels at most {} (normal, {} \
             runs; the paper's Table 2: up to 0.0668); empirically {} failures in {} independent \
             pairs, upper 95 % bound {}.",
            st.title,
            fmt_p(worst_normal),
            study.runs,
            failures,
            rows.iter().map(|r| r.pairs).sum::<usize>(),
            fmt_p(worst_upper)
        );
        let locs: Vec<&LocationRow> = o
            .location
            .iter()
            .filter(|r| r.indicator == st.key)
            .collect();
        if let (Some(lo), Some(hi)) = (
            locs.iter().map(|r| r.median_peak_mc).reduce(f64::min),
            locs.iter().map(|r| r.median_peak_mc).reduce(f64::max),
        ) {
            let err = locs
                .iter()
                .map(|r| (r.median_peak_mc - r.true_x).abs())
                .fold(0.0, f64::max);
            let _ = writeln!(
                s,
                "  Damage location (median peak over all runs, 10-50 %): {lo:.2} to {hi:.2} m \
                 for the crack at {} m (largest error {err:.2} m).",
                locs[0].true_x
            );
        }
    }
    if let (Some(h), Some(p)) = (o.noise_sigma.first(), o.noise_sigma.last()) {
        let _ = writeln!(
            s,
            "- Noise: SNR {} dB gives sigma = {:.2} um on sensor A's reading and {:.3e} rad on \
             the measured pitch of a typical crossing; var(D) is each channel's noiseless record \
             of the same crossing (eq. 13). The paper quotes about 5 um at SNR 75 dB for its \
             profile; here 5 um would be SNR {:.1} dB (`--snr`).\n",
            study.snr_db,
            h * 1e6,
            p,
            study.snr_db - 20.0 * (5e-6 / h).log10()
        );
    }
}

/// A layout's sensor offsets from the CG, m, as "+2, 0, -2".
fn offsets_text(layout: SensorLayout) -> String {
    layout
        .offsets()
        .iter()
        .map(|&e| {
            if e == 0.0 {
                "0".to_owned()
            } else {
                format!("{e:+}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// report.md
pub fn report(study: &Study, engine_desc: &str, o: &Outcome) -> String {
    let p = study.base_params();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Drive-by damage detection with a TSD: reproduction of sections 3-5\n"
    );
    let _ = writeln!(
        s,
        "Every crossing was simulated by {engine_desc}, driven through the FMI 2.0 C ABI at the \
         sensor rate; each step's Integer outputs (sensor counts, measured-pitch counts, \
         odometer counts) were fed as frames to firmware-core's `Processor` (the on-vehicle \
         code), whose raw and Butterworth-filtered (fixed-point path) indicators are shown. \
         The harness computes no indicator, shift or filter itself; it compares crossings \
         (differences, RMS, peak positions) and makes the statistics.\n"
    );
    let _ = writeln!(s, "## Scenario\n");
    let _ = writeln!(
        s,
        "- Bridge: {} m simply supported beam, {} elements, E = {} GPa, rho = {} kg/m3, \
         I = {} m4, {} % Rayleigh damping; Sinha crack at {} m, damage 0, 10 … 50 %.",
        p.span,
        p.elements,
        p.youngs_modulus / 1e9,
        p.density,
        p.inertia,
        p.damping_ratio * 100.0,
        p.crack_position
    );
    let _ = writeln!(
        s,
        "- Vehicle: half-car of Table 1 at {} m/s, axles {} m apart, front axle {} m before \
         the bridge at t = 0; sensors read at 1 kHz to {} um.",
        p.speed,
        p.axle_spacing,
        p.approach_length,
        p.sensor_resolution * 1e6
    );
    let _ = writeln!(
        s,
        "- Road: ISO 8608 carpet, Gd(n0) = {:?} m3 (the paper's class A), {} tracks {} m apart, \
         tyre patch {} m, carpet seed {}. Sections 3-4 use the centre track and no noise; \
         sections 4.1 and 5 draw the track per crossing (sigma {} m) and add noise at SNR \
         {} dB (eq. 12-13) to every reading and to the measured pitch. Sections 3-4 \
         use the 3-sensor TSD (A, B, C at {curv} m, as in Fig. 8); so does section 4.1 \
         (Fig. 10-12 and the curvature's Table 2 rows, {} m spacing). Section 5's kurtosis \
         (Fig. 14, 15 and its Table 2 rows) needs the 5-sensor TSD (A to E at {kurt} m). The \
         3-sensor TSD is the 5-sensor TSD's sensors A, C, E: each Monte Carlo crossing is \
         simulated once and read by both (same track, same bridge and vehicle response, and the \
         same noise on those three sensors), so the two indicators see the same draws.",
        p.road_class.gd_n0(),
        p.carpet_tracks,
        p.carpet_spacing,
        p.tyre_patch,
        p.road_seed,
        p.track_sigma,
        study.snr_db,
        CURVATURE_LAYOUT.spacing(),
        curv = offsets_text(CURVATURE_LAYOUT),
        kurt = offsets_text(KURTOSIS_LAYOUT),
    );
    let _ = writeln!(
        s,
        "- Study seed {}: crossing seeds are derived from it, the run and the damage level \
         (`tsd campaign` uses the same derivation). {} runs per level for Fig. 12 / 15 (the \
         paper's 15){}.",
        study.seed,
        study.runs,
        if study.total_runs() > study.runs {
            format!(
                ", {} runs per level for the Monte Carlo (its first {} are those)",
                study.total_runs(),
                study.runs
            )
        } else {
            ", no larger Monte Carlo (`--mc-runs 0`)".to_owned()
        }
    );
    let _ = writeln!(
        s,
        "- Reproduce with `cargo xtask paper --out DIR --seed {}{}{}{}`.\n",
        study.seed,
        if study.snr_db == PAPER_SNR_DB {
            String::new()
        } else {
            format!(" --snr {}", study.snr_db)
        },
        if study.runs == 15 {
            String::new()
        } else {
            format!(" --runs {}", study.runs)
        },
        if study.mc_runs == 1000 {
            String::new()
        } else {
            format!(" --mc-runs {}", study.mc_runs)
        }
    );
    let _ = writeln!(s, "## Summary\n");
    summary(&mut s, study, o);
    let _ = writeln!(s, "## Position axis and filter delay\n");
    let _ = writeln!(
        s,
        "Every x-axis is position on the bridge, m from the left support. Sensor readings are \
         plotted at the sensor's own position. An indicator sample is plotted at the midpoint \
         of the road points it compares: at the current frame they lie under the sensors of \
         its second half (B and C for the curvatures, C to E for the kurtosis). The \
         Butterworth filter is causal, so its output lags its input by its group delay. The \
         delay at low frequency (the indicator's content is a few Hz, well below the 20 Hz \
         cut-off, where the group delay of this filter is nearly flat) is the first moment of \
         the impulse response, sum(n h[n]) / sum(h[n]), measured by passing an impulse \
         through firmware-core's own compiled-in cascade: **{:.2} samples** ({:.3} s, {:.2} m \
         at {} m/s). Each filtered sample is therefore plotted at the position of the frame \
         {} samples earlier (a shift by samples, so it also holds when the speed changes). \
         The on-vehicle code stays causal; the compensation is applied only when results \
         are placed on the bridge.\n",
        o.delay_samples,
        o.delay_samples * p.dt,
        o.delay_samples * p.dt * p.speed,
        p.speed,
        o.delay_samples.round()
    );
    let _ = writeln!(s, "## Figures\n");
    for f in &o.figures {
        let _ = writeln!(s, "### {}\n\n![{}]({}.png)\n\nData: [`{}.csv`]({}.csv) (columns panel, series, x, y in SI units)\n", f.title, f.stem, f.stem, f.stem, f.stem);
    }
    let _ = writeln!(
        s,
        "## RMS of (damaged - healthy), first {} runs\n",
        study.runs
    );
    let _ = writeln!(
        s,
        "| indicator | {} |",
        LEVELS
            .iter()
            .map(|d| format!("{:.0}%", d * 100.0))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(s, "|---|{}", "---|".repeat(LEVELS.len()));
    for (name, ms) in &o.rms_summary {
        let cells: Vec<String> = ms
            .iter()
            .map(|(m, sd)| format!("{:.3} ± {:.3} um", m * 1e6, sd * 1e6))
            .collect();
        let _ = writeln!(s, "| {name} | {} |", cells.join(" | "));
    }
    let _ = writeln!(
        s,
        "\n(0 %: healthy run r against healthy run r + 1, the noise floor. The curvature with \
         pitch is shown for contrast: the pitch term hides the damage, as in the paper's \
         Fig. 7.)\n"
    );
    let _ = writeln!(s, "## Table 2: probability of a failed diagnosis\n");
    let _ = writeln!(
        s,
        "A diagnosis between a damage level and the next fails when the lower level's RMS \
         indicator is not below the higher one's (Z = X_lower - X_higher > 0). *Normal*: the \
         paper's method, X of each level independent and normal with the sample mean and \
         standard deviation, P = Phi((mu_lo - mu_hi) / sqrt(s_lo^2 + s_hi^2)). *Empirical*: \
         the fraction of independent pairs (run r of the lower level, run r + 1 of the \
         higher, so no crossing or reference is shared) with X_lower >= X_higher, with a 95 % \
         Wilson score interval. The paper's values are for the kurtosis of its Fig. 15 (15 \
         runs); they are repeated next to the curvature for comparison.\n"
    );
    for st in &STUDIED {
        let _ = writeln!(s, "### {}\n", st.title);
        let _ = writeln!(
            s,
            "| damage levels | paper | normal, {} runs | normal, {} runs | empirical, {} pairs: failures | empirical P [95 % CI] |",
            study.runs,
            study.total_runs(),
            study.total_runs()
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|");
        for r in o.table.iter().filter(|r| r.indicator == st.key) {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} [{}, {}] |",
                r.label,
                r.paper.map_or("(not in the paper)".into(), fmt_p),
                fmt_p(r.p_normal_runs),
                fmt_p(r.p_normal_mc),
                r.failures,
                if r.pairs > 0 {
                    fmt_p(r.failures as f64 / r.pairs as f64)
                } else {
                    "-".into()
                },
                fmt_p(r.ci.0),
                fmt_p(r.ci.1)
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "Data: [`table2.csv`](table2.csv); every crossing of the Monte Carlo: \
         [`montecarlo.csv`](montecarlo.csv) (the `tsd campaign` format, both layouts; `tsd \
         campaign --sensors {},{} --runs {} --seed {}{}` writes the same file).\n",
        CURVATURE_LAYOUT.count(),
        KURTOSIS_LAYOUT.count(),
        study.total_runs(),
        study.seed,
        if study.snr_db == PAPER_SNR_DB {
            String::new()
        } else {
            format!(" --snr {}", study.snr_db)
        }
    );
    let _ = writeln!(s, "## Damage location\n");
    let _ = writeln!(
        s,
        "Estimated as the position where |damaged - healthy| filtered indicator peaks on the \
         bridge (delay-compensated axis), searched where the points the indicator compares \
         all lie on the beam ({} m from the supports for the curvature, {} m for the \
         kurtosis): from the mean difference curve of the first {} runs, the median of \
         the per-run peaks of those runs, and the median and quartiles over all {} Monte \
         Carlo runs. True crack position: {} m. The difference has two parts: a local one \
         where the compared points straddle the crack, and a global one, because the cracked \
         beam is softer and its lower natural frequency shifts the phase of its vibration \
         more and more as the crossing goes on. Where the global part dominates, the peak is \
         found late on the bridge, not at the crack (see the location figures).\n",
        processing::indicator_half_span(CURVATURE_LAYOUT, Indicator::CurvatureNoPitch),
        processing::indicator_half_span(KURTOSIS_LAYOUT, Indicator::Kurtosis),
        study.runs,
        study.total_runs(),
        p.crack_position
    );
    let _ = writeln!(s, "| indicator | damage | true (m) | mean-curve peak (m) | median, {} runs (m) | median [q25, q75], {} runs (m) |", study.runs, study.total_runs());
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for r in &o.location {
        let _ = writeln!(
            s,
            "| {} | {:.0}% | {} | {:.2} | {:.2} | {:.2} [{:.2}, {:.2}] |",
            r.indicator,
            r.damage * 100.0,
            r.true_x,
            r.mean_curve_peak,
            r.median_peak_runs,
            r.median_peak_mc,
            r.iqr_mc.0,
            r.iqr_mc.1
        );
    }
    let _ = writeln!(s, "\nData: [`location.csv`](location.csv).");
    s
}

/// `tsd paper`.
pub fn run(a: &PaperArgs) -> Result<(), HarnessError> {
    let study = Study::from_args(a);
    let started = Instant::now();
    std::fs::create_dir_all(&a.out).map_err(|e| {
        HarnessError::Usage(format!("--out {}: cannot create: {e}", a.out.display()))
    })?;
    plot::ensure_font().map_err(HarnessError::Runtime)?;
    let engine = Engine::load(&EngineChoice::from_cli(
        a.engine.fmu.clone(),
        a.engine.in_process,
    ))?;
    let outcome = compute(&engine, &study)?;
    let simulated = started.elapsed();
    write_outputs(&a.out, &study, &engine.describe(), &outcome, study.threads)?;
    if !a.quiet {
        eprintln!(
            "tsd paper: {} crossings simulated and processed in {:.2} s, figures and report in \
             {:.2} s; wrote {}",
            LEVELS.len() + study.grid().groups() * study.grid().crossings_per_group(),
            simulated.as_secs_f64(),
            (started.elapsed() - simulated).as_secs_f64(),
            a.out.join("report.md").display()
        );
    }
    Ok(())
}

/// Writes report.md, table2.csv, location.csv and every figure (PNG + CSV) into `dir`.
pub fn write_outputs(
    dir: &Path,
    study: &Study,
    engine_desc: &str,
    o: &Outcome,
    threads: usize,
) -> Result<(), HarnessError> {
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text)
            .map_err(|e| HarnessError::Runtime(format!("{}: {e}", dir.join(name).display())))
    };
    write("table2.csv", &table_csv(&o.table))?;
    write("location.csv", &location_csv(&o.location))?;
    write("montecarlo.csv", &o.monte_carlo_csv)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| HarnessError::Runtime(e.to_string()))?;
    pool.install(|| {
        o.figures
            .par_iter()
            .map(|f| plot::write_figure(f, dir).map(|_| ()))
            .collect::<Result<Vec<()>, String>>()
    })
    .map_err(HarnessError::Runtime)?;
    write("report.md", &report(study, engine_desc, o))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> Study {
        Study {
            runs: 15,
            mc_runs: 1000,
            seed: 2017,
            snr_db: PAPER_SNR_DB,
            threads: 1,
            quiet: true,
        }
    }

    #[test]
    fn curvature_reads_three_sensors_2_m_apart_and_kurtosis_five() {
        let grid = study().grid();
        let layout = |ind: Indicator| {
            let s = STUDIED.iter().find(|s| s.indicator == ind).unwrap();
            grid.conditions[s.condition].sensors
        };
        assert_eq!(
            layout(Indicator::CurvatureNoPitch).offsets(),
            &[2.0, 0.0, -2.0]
        );
        assert_eq!(
            layout(Indicator::Kurtosis).offsets(),
            &[2.0, 1.0, 0.0, -1.0, -2.0]
        );
        for c in &grid.conditions {
            assert_eq!(c.snr, Some(75.0));
        }
    }

    #[test]
    fn both_layouts_draw_the_same_track_and_noise_seeds() {
        let grid = study().grid();
        for run in [0, 14, 999] {
            for level in [None, Some(0), Some(3), Some(5)] {
                let curvature = grid.crossing_params(CURVATURE_CONDITION * grid.runs + run, level);
                let kurtosis = grid.crossing_params(KURTOSIS_CONDITION * grid.runs + run, level);
                assert_eq!(curvature.seed, kurtosis.seed, "run {run}, level {level:?}");
                assert_eq!(curvature.damage, kurtosis.damage);
                assert_ne!(curvature.sensors, kurtosis.sensors);
            }
        }
    }

    #[test]
    fn offsets_are_written_with_signs() {
        assert_eq!(offsets_text(SensorLayout::Three), "+2, 0, -2");
        assert_eq!(offsets_text(SensorLayout::Five), "+2, +1, 0, -1, -2");
    }
}
