//! `tsd paper`: the paper's sections 3–5 end to end through the product path (FMU → frames →
//! firmware-core), written to `DIR/report.md` with a PNG and a CSV per figure and Table 2,
//! reconciled with the paper and followed by what the paper could not give.
//!
//! Crossings:
//! - Sections 3–4 (Fig. 3–5, 7, 8): three sensors, no noise, the centre track of the carpet,
//!   one crossing per damage level 0, 0.1 … 0.5.
//! - The quasi-static control: smooth road, 0.5 m/s, no noise, per damage level; where the
//!   indicators' (damaged − healthy) peaks without any dynamics.
//! - Sections 4.1 and 5 (Fig. 10–15, Table 2): a Monte Carlo grid ([`harness_core::campaign`]) of
//!   crossings on a track drawn per crossing, per run a healthy reference and one crossing per
//!   damage level, at each of the paper's two noise statements ([`study::NoiseBlock`]: eq. 13
//!   at 75 dB and 5 um), read by two layouts that are one TSD (the 3-sensor TSD is the
//!   5-sensor TSD's A, C, E): section 4.1's curvature without pitch on the 3-sensor TSD,
//!   section 5's kurtosis on the 5-sensor TSD. The first `--runs` (15) runs are the paper's
//!   repeated crossings (Fig. 12, 15, the normal-assumption Table 2); all `--mc-runs` (1000)
//!   give the empirical failure probabilities with confidence intervals.
//!
//! Everything is a function of `--seed`: the same seed gives the same report, figures and
//! tables bit for bit, whatever the thread count.
//!
//! Rooms: [`study`] (the study as data), [`statistics`] (Table 2, location), [`figures`],
//! [`markdown`] (the text), this module (orchestration and files).

pub mod figures;
pub mod markdown;
pub mod statistics;
pub mod study;
mod verdict;

/// The noise options of `tsd paper` (the studies' common noise statements).
pub use crate::common::noise::{NoiseBlock, PAPER_NOISE_STD_M, PAPER_SNR_DB};
pub use statistics::{LocationRow, TableRow};
pub use study::{Study, MC_RUNS, RUNS};

use crate::common::levels::{level_name, LEVELS};
use crate::common::parallel::{on_runners, parallel_map};
use crate::common::position::{position_panel, search_window};
use crate::common::studied::{CURVATURE, KURTOSIS, STUDIED};
use firmware_core::Indicator;
use fmu::model::Simulation;
use harness_core::campaign::{self, Keep};
use harness_core::clean::CleanCrossings;
use harness_core::engine::{self, Engine, EngineRequest, HarnessError, RecordedOutputs};
use harness_core::processing::{self, Stage, Trace};
use report::csv;
use report::plot::{self, Figure};
use report::stats;
use report::stats::{median, quartiles};
use statistics::{matrix_with_floor, mean_difference_curves, peak_position, table_rows};
use std::path::Path;
use std::time::Instant;

/// The results of one noise block.
pub struct BlockOutcome {
    pub block: NoiseBlock,
    /// Table 2 rows, both indicators.
    pub table: Vec<TableRow>,
    /// Per indicator (and the curvature with pitch for contrast): mean and sd of the RMS of
    /// (damaged − healthy) per level over the first `runs` runs.
    pub rms_summary: Vec<(String, Vec<(f64, f64)>)>,
    /// Noise standard deviation per channel (sensors 1..5 in m, pitch in rad) on the first
    /// noisy 5-sensor crossing of the block (model in-process, for the report only).
    pub noise_sigma: Vec<f64>,
}

/// The standard deviation of one reading of the paper's D (eq. 13) on the healthy
/// single-track crossing, sensor A.
#[derive(Clone, Debug, PartialEq)]
pub struct SignalReading {
    pub name: &'static str,
    pub std_m: f64,
}

/// Everything the report needs.
pub struct Outcome {
    pub blocks: Vec<BlockOutcome>,
    pub location: Vec<LocationRow>,
    pub figures: Vec<Figure>,
    pub delay_samples: f64,
    /// std(D) for several readings of "the original signal" (eq. 13).
    pub signal_readings: Vec<SignalReading>,
    /// Fig. 7 contrast: per damaged level, RMS over the bridge of (damaged − healthy) raw
    /// curvature with pitch on the same noiseless track, and of the healthy signal itself, m.
    pub same_track_contrast: Vec<(f64, f64, f64)>,
    /// The Monte Carlo's (distinct noiseless crossings, crossings processed from them; each
    /// read by both layouts).
    pub monte_carlo_counts: (u64, u64),
    /// Every Monte Carlo crossing as a `tsd campaign` CSV (the same grid and seeds as
    /// `tsd campaign --runs N --seed S` with the study's conditions, so the same bytes).
    pub monte_carlo_csv: String,
    /// Fig. 2 / Fig. 9's paragraph (Gd(n0) estimate, carpet coherence).
    pub road_text: String,
    /// Table 2's spread over study seeds and its sensitivity to the open choices.
    pub sensitivity: crate::sensitivity::Sensitivity,
    /// The speed adjustment: distance-indexed vs fixed-frame shift while braking / accelerating.
    pub speed: crate::speed_adjustment::SpeedAdjustment,
    /// The detection limits of [`Study::detectability`] (the verdict cites them).
    pub limits: Option<crate::detectability::Limits>,
}

/// Processes the crossings of `params` on `threads` workers (one engine runner each).
fn crossings<T: Send>(
    engine: &Engine,
    threads: usize,
    params: &[fmu::model::Params],
    bar: &indicatif::ProgressBar,
    process: impl Fn(&mut engine::Runner<'_>, &fmu::model::Params) -> Result<T, HarnessError> + Sync,
) -> Result<Vec<T>, HarnessError> {
    on_runners(engine, "tsd-paper", threads, params, |runner, p| {
        let t = process(runner, p);
        bar.inc(1);
        t
    })
}

/// std(D) of the healthy single-track crossing's sensor A under each reading of eq. 13's
/// "original signal".
fn signal_readings(t: &Trace) -> Vec<SignalReading> {
    let n = t.outputs.len();
    let x: Vec<f64> = (0..n)
        .map(|k| t.params.cg_position(t.x_front[k]) + t.params.sensors.offsets()[0])
        .collect();
    let std_of = |f: &dyn Fn(usize) -> Option<f64>| {
        let v: Vec<f64> = (0..n).filter_map(f).collect();
        fmu::model::noise::variance(v.iter().copied()).sqrt()
    };
    let on_bridge = |k: usize| (0.0..=t.params.span).contains(&x[k]);
    vec![
        SignalReading {
            name: "the reading h_A over the whole record (the model's var(D))",
            std_m: std_of(&|k| Some(t.outputs[k].h[0])),
        },
        SignalReading {
            name: "h_A while sensor A is on the bridge",
            std_m: std_of(&|k| on_bridge(k).then(|| t.outputs[k].h[0])),
        },
        SignalReading {
            name: "h_A on the approach only",
            std_m: std_of(&|k| (x[k] < 0.0).then(|| t.outputs[k].h[0])),
        },
        SignalReading {
            name: "the road under A only (whole record)",
            std_m: std_of(&|k| Some(t.outputs[k].road[0])),
        },
        SignalReading {
            name: "the bridge displacement under A only (on the bridge)",
            std_m: std_of(&|k| on_bridge(k).then(|| t.outputs[k].bridge[0])),
        },
    ]
}

/// Runs the whole study (no files written).
pub fn compute(engine: &Engine, study: &Study) -> Result<Outcome, HarnessError> {
    // Read first: a missing or broken detection-limit directory fails before the work.
    let limits = study
        .detectability
        .as_deref()
        .map(crate::detectability::Limits::read)
        .transpose()?;
    let grid = study.grid();
    grid.validate()?;
    for &d in &LEVELS {
        engine::validate(&study.clean_params(d))?;
        engine::validate(&study.quasi_static_params(d))?;
    }
    let delay_samples = processing::filter_group_delay_samples();
    let delay = delay_samples.round() as usize;
    let bar = campaign::progress_bar(
        2 * LEVELS.len() + grid.groups() * grid.crossings_per_group(),
        study.quiet,
        "paper",
    );
    // Sections 3-4: noiseless, single track, all outputs.
    let clean_params: Vec<_> = LEVELS.iter().map(|&d| study.clean_params(d)).collect();
    let clean: Vec<Trace> = crossings(engine, study.threads, &clean_params, &bar, |r, p| {
        processing::process_crossing(r, p, RecordedOutputs::All)
    })?;
    // The quasi-static control, read by both layouts.
    let qs_params: Vec<_> = LEVELS
        .iter()
        .map(|&d| study.quasi_static_params(d))
        .collect();
    let quasi_static: Vec<(Trace, Trace)> =
        crossings(engine, study.threads, &qs_params, &bar, |r, p| {
            processing::process_crossing_both_layouts(r, p, RecordedOutputs::Firmware)
        })?;
    let qs_five: Vec<Trace> = quasi_static.iter().map(|(f, _)| f.clone()).collect();
    let qs_three: Vec<Trace> = quasi_static.into_iter().map(|(_, t)| t).collect();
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
    let clean_mc = CleanCrossings::default();
    let workers = campaign::Workers {
        engine,
        threads: study.threads,
        clean: &clean_mc,
        progress: &bar,
    };
    let results = workers.run(&grid, &groups, &keep, &|_| Ok(()))?;
    let monte_carlo_counts = (clean_mc.distinct(), clean_mc.counts().1);
    drop(clean_mc);
    bar.finish_and_clear();

    let mut figures = vec![
        figures::per_sensor_figure(
            "fig03_sensor_readings",
            "Fig. 3: sensor readings h (distance sensor to surface) for six damage levels",
            "reading h (mm)",
            1e3,
            &clean,
            |t, j, k| t.outputs[k].h[j],
        ),
        figures::bounce_pitch_figure(&clean),
        figures::per_sensor_figure(
            "fig05_bridge_under_sensors",
            "Fig. 5: bridge displacement under each sensor (up-positive)",
            "bridge displacement (mm)",
            1e3,
            &clean,
            |t, j, k| t.outputs[k].bridge[j],
        ),
        figures::indicator_figure(
            "fig07_curvature",
            "Fig. 7: time-shifted curvature with pitch (eq. 11), no noise, single track",
            &clean,
            Indicator::Curvature,
            Stage::Raw,
            delay,
        ),
        figures::indicator_figure(
            "fig08_curvature_no_pitch",
            "Fig. 8: time-shifted curvature with the measured pitch removed, no noise",
            &clean,
            Indicator::CurvatureNoPitch,
            Stage::Raw,
            delay,
        ),
    ];
    let healthy_signal = figures::raw_rms_on_bridge(&clean[0], Indicator::Curvature);
    let same_track_contrast: Vec<(f64, f64, f64)> = clean[1..]
        .iter()
        .map(|t| {
            let raw_diff = {
                let h = clean[0].series(Indicator::Curvature, Stage::Raw, 0);
                let s = t.series(Indicator::Curvature, Stage::Raw, 0);
                stats::rms(
                    s.x.iter()
                        .zip(s.value.iter().zip(&h.value))
                        .filter(|(x, _)| (0.0..=t.params.span).contains(*x))
                        .map(|(_, (a, b))| a - b),
                )
            };
            (t.params.damage, raw_diff, healthy_signal)
        })
        .collect();

    // Location: the quasi-static control first, then each noise block.
    let mut location = Vec::new();
    for (si, traces) in [(CURVATURE, &qs_three), (KURTOSIS, &qs_five)] {
        let s = &STUDIED[si];
        for t in &traces[1..] {
            let cmp = processing::compare(t, &traces[0], s.indicator, delay)?;
            location.push(LocationRow {
                source: "quasi-static".into(),
                indicator: s.key,
                damage: t.params.damage,
                true_x: t.params.crack_position,
                mean_curve_peak: cmp.peak_x,
                median_peak_runs: f64::NAN,
                median_peak_mc: f64::NAN,
                iqr_mc: (f64::NAN, f64::NAN),
            });
        }
    }
    figures.push(figures::quasi_static_figure(
        &[
            (
                STUDIED[CURVATURE].title,
                Indicator::CurvatureNoPitch,
                &qs_three,
            ),
            (STUDIED[KURTOSIS].title, Indicator::Kurtosis, &qs_five),
        ],
        delay,
    ));

    let mut blocks = Vec::new();
    for (b, block) in study.blocks.iter().enumerate() {
        let run0 = |studied: usize| -> Vec<Trace> {
            let cond = study.condition(b, studied);
            results
                .iter()
                .find(|g| grid.group_coordinates(g.group) == (cond, 0))
                .and_then(|g| g.traces.as_ref())
                .map(|(_, levels)| levels.clone())
                .unwrap_or_default()
        };
        let noisy = run0(CURVATURE);
        if !noisy.is_empty() {
            figures.push(figures::indicator_figure(
                &format!("fig10_curvature_noise_raw_{}", block.key),
                &format!(
                    "Fig. 10 ({}): time-shifted curvature without pitch, 3-sensor TSD, random \
                     track, raw",
                    block.label
                ),
                &noisy,
                Indicator::CurvatureNoPitch,
                Stage::Raw,
                delay,
            ));
            figures.push(figures::indicator_figure(
                &format!("fig11_curvature_noise_filtered_{}", block.key),
                &format!(
                    "Fig. 11 ({}): the same after the Butterworth low-pass",
                    block.label
                ),
                &noisy,
                Indicator::CurvatureNoPitch,
                Stage::Filtered,
                delay,
            ));
        }
        let noisy = run0(KURTOSIS);
        if !noisy.is_empty() {
            figures.push(figures::indicator_figure(
                &format!("fig14_kurtosis_filtered_{}", block.key),
                &format!(
                    "Fig. 14 ({}): time-shifted kurtosis (eq. 14), 5-sensor TSD, random track, \
                     filtered",
                    block.label
                ),
                &noisy,
                Indicator::Kurtosis,
                Stage::Filtered,
                delay,
            ));
        }
        let mut table = Vec::new();
        let mut rms_summary = Vec::new();
        for (si, s) in STUDIED.iter().enumerate() {
            let cond = study.condition(b, si);
            let m = matrix_with_floor(&grid, &results, s.indicator, cond, runs, delay)?;
            figures.push(figures::rms_figure(
                &format!("fig{}_rms_{}_{}", s.rms_figure, s.key, block.key),
                &format!(
                    "Fig. {} ({}): RMS of (damaged - healthy) filtered {}",
                    s.rms_figure, block.label, s.title
                ),
                &m,
                runs,
            ));
            table.extend(table_rows((block.key, &block.label), s, &m, runs));
            let curves = mean_difference_curves(&results, &grid, s.indicator, cond, runs, delay);
            let mut panel = position_panel(
                &format!("{}: mean over {runs} runs", block.label),
                "mean (damaged - healthy) filtered (um)",
                1e6,
                &grid.base,
            );
            search_window(
                &mut panel,
                &grid.base,
                processing::indicator_half_span(s.layout, s.indicator),
            );
            for (level, &d) in LEVELS.iter().enumerate().skip(1) {
                let Some(curve) = curves.iter().find(|c| c.name == level_name(d)) else {
                    continue;
                };
                let margin = processing::indicator_half_span(s.layout, s.indicator);
                location.push(LocationRow {
                    source: block.label.clone(),
                    indicator: s.key,
                    damage: d,
                    true_x: grid.base.crack_position,
                    mean_curve_peak: peak_position(curve, margin, grid.base.span - margin),
                    median_peak_runs: median(&m.peak[level][..runs]),
                    median_peak_mc: median(&m.peak[level]),
                    iqr_mc: quartiles(&m.peak[level]),
                });
                panel.series.push(curve.clone());
            }
            figures.push(Figure {
                stem: format!("fig_location_{}_{}", s.key, block.key),
                title: format!("Damage location ({}) from the {}", block.label, s.title),
                panels: vec![panel],
            });
            rms_summary.push((
                s.title.to_owned(),
                m.rms.iter().map(|r| stats::mean_sd(&r[..runs])).collect(),
            ));
        }
        // The curvature with pitch (Fig. 7's indicator) for contrast: pitch hides the damage.
        let with_pitch = matrix_with_floor(
            &grid,
            &results,
            Indicator::Curvature,
            study.condition(b, CURVATURE),
            runs,
            delay,
        )?;
        if b == 0 {
            figures.push(figures::curvature_contrast_figure(
                &clean,
                &with_pitch,
                runs,
            ));
        }
        rms_summary.push((
            "time-shifted curvature with pitch (3-sensor TSD, A, B, C)".to_owned(),
            with_pitch
                .rms
                .iter()
                .map(|r| stats::mean_sd(&r[..runs]))
                .collect(),
        ));
        let first_noisy = grid.crossing_params(study.condition(b, KURTOSIS) * grid.runs, Some(1));
        let noise_sigma = Simulation::new(first_noisy)
            .map(|sim| sim.noise_sigma().to_vec())
            .unwrap_or_default();
        blocks.push(BlockOutcome {
            block: block.clone(),
            table,
            rms_summary,
            noise_sigma,
        });
    }
    // Fig. 2 and Fig. 9: the road and the carpet of the study.
    let (road_figures, road_text) = crate::road_figures::figures(study.seed)?;
    figures.extend(road_figures);
    // How firm Table 2 is, and the speed adjustment (their own crossings).
    let sensitivity = crate::sensitivity::compute(engine, study.seed, study.threads, study.quick)?;
    let speed = if study.quick {
        crate::speed_adjustment::compute_runs(engine, study.seed, 2, study.threads)?
    } else {
        crate::speed_adjustment::compute(engine, study.seed, study.threads)?
    };
    figures.extend(speed.figures.iter().cloned());
    let mut monte_carlo_csv = String::from(campaign::CSV_HEADER);
    monte_carlo_csv.push('\n');
    for row in results.iter().flat_map(|g| &g.rows) {
        monte_carlo_csv.push_str(&campaign::csv_row(row));
        monte_carlo_csv.push('\n');
    }
    Ok(Outcome {
        blocks,
        location,
        figures,
        delay_samples,
        signal_readings: signal_readings(&clean[0]),
        same_track_contrast,
        monte_carlo_csv,
        monte_carlo_counts,
        road_text,
        sensitivity,
        speed,
        limits,
    })
}

/// `tsd paper`: the study computed on `engine` and its outputs written into `out` (created).
pub fn run(study: &Study, engine: &EngineRequest, out: &Path) -> Result<(), HarnessError> {
    let started = Instant::now();
    std::fs::create_dir_all(out)
        .map_err(|e| HarnessError::Usage(format!("--out {}: cannot create: {e}", out.display())))?;
    plot::ensure_font().map_err(HarnessError::Runtime)?;
    let engine = Engine::load(&engine.resolve()?)?;
    let outcome = compute(&engine, study)?;
    let simulated = started.elapsed();
    write_outputs(out, study, &engine.describe(), &outcome, study.threads)?;
    if !study.quiet {
        eprintln!(
            "tsd paper: {} crossings simulated and processed in {:.2} s, figures and report in \
             {:.2} s; wrote {}",
            2 * LEVELS.len() + study.grid().groups() * study.grid().crossings_per_group(),
            simulated.as_secs_f64(),
            (started.elapsed() - simulated).as_secs_f64(),
            out.join("report.md").display()
        );
    }
    Ok(())
}

/// Writes report.md, table2.csv, location.csv, montecarlo.csv and every figure (PNG + CSV)
/// into `dir`.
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
    let table: Vec<TableRow> = o.blocks.iter().flat_map(|b| b.table.clone()).collect();
    write(
        "table2.csv",
        &csv::write(&statistics::TABLE2_COLUMNS, &table),
    )?;
    write(
        "location.csv",
        &csv::write(&statistics::LOCATION_COLUMNS, &o.location),
    )?;
    write("montecarlo.csv", &o.monte_carlo_csv)?;
    for (name, text) in crate::sensitivity::csv_files(&o.sensitivity) {
        write(name, &text)?;
    }
    parallel_map(
        threads,
        &o.figures,
        || (),
        |_, f| {
            plot::write_figure(f, dir)
                .map(|_| ())
                .map_err(HarnessError::Runtime)
        },
    )?;
    write("report.md", &markdown::report(study, engine_desc, o))
}
