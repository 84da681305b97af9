//! The paper study's computation, one function per part of the report: the single-track
//! crossings of sections 3-4 (Fig. 3-5, 7, 8 and the Fig. 7 contrast), the quasi-static
//! control, the Monte Carlo grid of sections 4.1 and 5, each noise block's Table 2, RMS and
//! damage location (Fig. 10-12, 14, 15), the noise readings of eq. 13, and the side studies.

use super::figures;
use super::outcome::{BlockOutcome, Outcome, SignalReading};
use super::statistics::{
    matrix_with_floor, mean_difference_curves, peak_position, table_rows, LocationRow, TableRow,
};
use super::Study;
use crate::common::levels::{level_name, LEVELS};
use crate::common::parallel::on_runners;
use crate::common::position::{position_panel, search_window};
use crate::common::studied::{CURVATURE, KURTOSIS, STUDIED};
use firmware_core::Indicator;
use fmu::model::Simulation;
use harness_core::campaign::{self, Grid, GroupResult, Keep};
use harness_core::clean::CleanCrossings;
use harness_core::engine::{self, Engine, HarnessError, RecordedOutputs};
use harness_core::processing::{self, Stage, Trace};
use indicatif::ProgressBar;
use report::plot::Figure;
use report::stats::{self, median, quartiles};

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
    let clean = single_track_crossings(engine, study, &bar)?;
    let (qs_five, qs_three) = quasi_static_crossings(engine, study, &bar)?;
    let (results, monte_carlo_counts) = monte_carlo(engine, study, &grid, &bar)?;
    bar.finish_and_clear();

    let mut figures = single_track_figures(&clean, delay);
    let same_track_contrast = same_track_contrast(&clean);
    // Location: the quasi-static control first, then each noise block.
    let mut location = quasi_static_location(&qs_three, &qs_five, delay)?;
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
    for b in 0..study.blocks.len() {
        let block = noise_block(study, &grid, &results, b, &clean, delay)?;
        figures.extend(block.figures);
        location.extend(block.location);
        blocks.push(block.outcome);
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
    Ok(Outcome {
        blocks,
        location,
        figures,
        delay_samples,
        signal_readings: signal_readings(&clean[0]),
        same_track_contrast,
        monte_carlo_csv: monte_carlo_csv(&results),
        monte_carlo_counts,
        road_text,
        sensitivity,
        speed,
        limits,
    })
}

/// Sections 3-4: the noiseless single-track crossing of every level, all outputs kept.
fn single_track_crossings(
    engine: &Engine,
    study: &Study,
    bar: &ProgressBar,
) -> Result<Vec<Trace>, HarnessError> {
    let params: Vec<_> = LEVELS.iter().map(|&d| study.clean_params(d)).collect();
    on_runners(engine, "tsd-paper", study.threads, &params, |r, p| {
        let t = processing::process_crossing(r, p, RecordedOutputs::All);
        bar.inc(1);
        t
    })
}

/// The quasi-static control of every level, read by both layouts: (5-sensor, 3-sensor).
fn quasi_static_crossings(
    engine: &Engine,
    study: &Study,
    bar: &ProgressBar,
) -> Result<(Vec<Trace>, Vec<Trace>), HarnessError> {
    let params: Vec<_> = LEVELS
        .iter()
        .map(|&d| study.quasi_static_params(d))
        .collect();
    let both = on_runners(engine, "tsd-paper", study.threads, &params, |r, p| {
        let t = processing::process_crossing_both_layouts(r, p, RecordedOutputs::Firmware);
        bar.inc(1);
        t
    })?;
    Ok(both.into_iter().unzip())
}

/// Sections 4.1 and 5: the Monte Carlo grid, traces kept for the first `runs` runs; its
/// results and (distinct noiseless crossings, crossings processed).
fn monte_carlo(
    engine: &Engine,
    study: &Study,
    grid: &Grid,
    bar: &ProgressBar,
) -> Result<(Vec<GroupResult>, (u64, u64)), HarnessError> {
    let groups: Vec<usize> = (0..grid.groups()).collect();
    let keep = |g: usize| {
        if grid.group_coordinates(g).1 < study.runs {
            Keep::Traces
        } else {
            Keep::Nothing
        }
    };
    let clean = CleanCrossings::default();
    let workers = campaign::Workers {
        engine,
        threads: study.threads,
        clean: &clean,
        progress: bar,
    };
    let results = workers.run(grid, &groups, &keep, &|_| Ok(()))?;
    Ok((results, (clean.distinct(), clean.counts().1)))
}

/// Fig. 3, 4, 5, 7 and 8 from the single-track crossings.
fn single_track_figures(clean: &[Trace], delay: usize) -> Vec<Figure> {
    vec![
        figures::per_sensor_figure(
            "fig03_sensor_readings",
            "Fig. 3: sensor readings h (distance sensor to surface) for six damage levels",
            "reading h (mm)",
            1e3,
            clean,
            |t, j, k| t.outputs[k].h[j],
        ),
        figures::bounce_pitch_figure(clean),
        figures::per_sensor_figure(
            "fig05_bridge_under_sensors",
            "Fig. 5: bridge displacement under each sensor (up-positive)",
            "bridge displacement (mm)",
            1e3,
            clean,
            |t, j, k| t.outputs[k].bridge[j],
        ),
        figures::indicator_figure(
            "fig07_curvature",
            "Fig. 7: time-shifted curvature with pitch (eq. 11), no noise, single track",
            clean,
            Indicator::Curvature,
            Stage::Raw,
            delay,
        ),
        figures::indicator_figure(
            "fig08_curvature_no_pitch",
            "Fig. 8: time-shifted curvature with the measured pitch removed, no noise",
            clean,
            Indicator::CurvatureNoPitch,
            Stage::Raw,
            delay,
        ),
    ]
}

/// Fig. 7's contrast: per damaged level (damage, RMS over the bridge of (damaged − healthy)
/// raw curvature with pitch, RMS of the healthy signal), m.
fn same_track_contrast(clean: &[Trace]) -> Vec<(f64, f64, f64)> {
    let healthy_signal = figures::raw_rms_on_bridge(&clean[0], Indicator::Curvature);
    clean[1..]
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
        .collect()
}

/// The quasi-static control's location rows: where each damaged level's (damaged − healthy)
/// peaks, curvature (3-sensor) then kurtosis (5-sensor).
fn quasi_static_location(
    qs_three: &[Trace],
    qs_five: &[Trace],
    delay: usize,
) -> Result<Vec<LocationRow>, HarnessError> {
    let mut location = Vec::new();
    for (si, traces) in [(CURVATURE, qs_three), (KURTOSIS, qs_five)] {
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
    Ok(location)
}

/// One noise block: its outcome, its figures (in the order they are made) and its location
/// rows.
struct Block {
    outcome: BlockOutcome,
    figures: Vec<Figure>,
    location: Vec<LocationRow>,
}

/// Noise block `b`: run 0's figures (Fig. 10, 11, 14), per studied indicator Table 2, the
/// RMS figure (Fig. 12 / 15) and the damage location, the curvature with pitch for contrast
/// and the noise sigma of its first noisy crossing.
fn noise_block(
    study: &Study,
    grid: &Grid,
    results: &[GroupResult],
    b: usize,
    clean: &[Trace],
    delay: usize,
) -> Result<Block, HarnessError> {
    let block = &study.blocks[b];
    let runs = study.runs;
    let mut figures = run0_figures(study, grid, results, b, delay);
    let mut location = Vec::new();
    let mut table = Vec::new();
    let mut rms_summary = Vec::new();
    for si in 0..STUDIED.len() {
        let s = studied_in_block(study, grid, results, b, si, delay)?;
        figures.extend(s.figures);
        location.extend(s.location);
        table.extend(s.table);
        rms_summary.push(s.rms_summary);
    }
    // The curvature with pitch (Fig. 7's indicator) for contrast: pitch hides the damage.
    let with_pitch = matrix_with_floor(
        grid,
        results,
        Indicator::Curvature,
        study.condition(b, CURVATURE),
        runs,
        delay,
    )?;
    if b == 0 {
        figures.push(figures::curvature_contrast_figure(clean, &with_pitch, runs));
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
    Ok(Block {
        outcome: BlockOutcome {
            block: block.clone(),
            table,
            rms_summary,
            noise_sigma,
        },
        figures,
        location,
    })
}

/// Fig. 10 and 11 (curvature without pitch, raw and filtered) and Fig. 14 (kurtosis,
/// filtered) of run 0 of noise block `b`, each if its traces were kept.
fn run0_figures(
    study: &Study,
    grid: &Grid,
    results: &[GroupResult],
    b: usize,
    delay: usize,
) -> Vec<Figure> {
    let block = &study.blocks[b];
    let run0 = |studied: usize| -> Vec<Trace> {
        let cond = study.condition(b, studied);
        results
            .iter()
            .find(|g| grid.group_coordinates(g.group) == (cond, 0))
            .and_then(|g| g.traces.as_ref())
            .map(|(_, levels)| levels.clone())
            .unwrap_or_default()
    };
    let mut figures = Vec::new();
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
    figures
}

/// One studied indicator in one noise block.
struct StudiedInBlock {
    table: Vec<TableRow>,
    /// Its title and the mean and sd of its RMS per level over the first `runs` runs, m.
    rms_summary: (String, Vec<(f64, f64)>),
    /// The RMS figure (Fig. 12 / 15), then the damage-location figure.
    figures: [Figure; 2],
    location: Vec<LocationRow>,
}

/// Studied indicator `si` in noise block `b`: its Table 2 rows, RMS figure, mean difference
/// curves and location rows.
fn studied_in_block(
    study: &Study,
    grid: &Grid,
    results: &[GroupResult],
    b: usize,
    si: usize,
    delay: usize,
) -> Result<StudiedInBlock, HarnessError> {
    let (block, s, runs) = (&study.blocks[b], &STUDIED[si], study.runs);
    let cond = study.condition(b, si);
    let m = matrix_with_floor(grid, results, s.indicator, cond, runs, delay)?;
    let rms_figure = figures::rms_figure(
        &format!("fig{}_rms_{}_{}", s.rms_figure, s.key, block.key),
        &format!(
            "Fig. {} ({}): RMS of (damaged - healthy) filtered {}",
            s.rms_figure, block.label, s.title
        ),
        &m,
        runs,
    );
    let table = table_rows((block.key, &block.label), s, &m, runs);
    let curves = mean_difference_curves(results, grid, s.indicator, cond, runs, delay);
    let mut panel = position_panel(
        &format!("{}: mean over {runs} runs", block.label),
        "mean (damaged - healthy) filtered (um)",
        1e6,
        &grid.base,
    );
    let margin = processing::indicator_half_span(s.layout, s.indicator);
    search_window(&mut panel, &grid.base, margin);
    let mut location = Vec::new();
    for (level, &d) in LEVELS.iter().enumerate().skip(1) {
        let Some(curve) = curves.iter().find(|c| c.name == level_name(d)) else {
            continue;
        };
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
    let location_figure = Figure {
        stem: format!("fig_location_{}_{}", s.key, block.key),
        title: format!("Damage location ({}) from the {}", block.label, s.title),
        panels: vec![panel],
    };
    Ok(StudiedInBlock {
        table,
        rms_summary: (
            s.title.to_owned(),
            m.rms.iter().map(|r| stats::mean_sd(&r[..runs])).collect(),
        ),
        figures: [rms_figure, location_figure],
        location,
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

/// Every Monte Carlo crossing as a `tsd campaign` CSV.
fn monte_carlo_csv(results: &[GroupResult]) -> String {
    let mut csv = String::from(campaign::csv_header());
    csv.push('\n');
    for row in results.iter().flat_map(|g| &g.rows) {
        csv.push_str(&campaign::csv_row(row));
        csv.push('\n');
    }
    csv
}
