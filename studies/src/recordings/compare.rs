//! `tsd compare`: crossings judged against healthy baselines, the verdicts and figures.

use super::{note_ignored, write_figure};
use firmware_core::FilterVariant;
use harness_core::recording::compare::{self, CrossingVerdict, Geometry};
use harness_core::recording::process::FirmwareOptions;
use harness_core::recording::{OutDir, Recording};
use harness_core::HarnessError;
use rayon::prelude::*;
use report::plot::{self, Figure, Mark, Panel, Series};
use std::path::PathBuf;

/// `tsd compare`.
#[derive(Clone, Debug)]
pub struct CompareJob {
    pub baselines: Vec<PathBuf>,
    pub crossings: Vec<PathBuf>,
    pub options: FirmwareOptions,
    /// The filter arithmetic of the compared indicators.
    pub filter: FilterVariant,
    /// The largest speed difference to a baseline used, m/s
    /// ([`compare::DEFAULT_SPEED_TOLERANCE_M_S`] by default).
    pub speed_tolerance_m_s: f64,
    pub geometry: Geometry,
    pub out: PathBuf,
}

/// Compares crossings with baselines: `compare.json`, one figure per crossing
/// (`compare-<k>.png`: the difference against position with the baseline band, one panel per
/// indicator), `compare.md`. Returns the verdicts; a crossing not judged (no baselines
/// driven like it) gets one line on stderr.
pub fn compare(job: &CompareJob) -> Result<Vec<CrossingVerdict>, HarnessError> {
    job.geometry.validate()?;
    compare::check_counts(job.baselines.len(), job.crossings.len())?;
    compare::check_speed_tolerance(job.speed_tolerance_m_s)?;
    // Each recording is read and processed on its own, in parallel; the first error in file
    // order is reported.
    let curves = |paths: &[PathBuf]| -> Result<Vec<compare::Curves>, HarnessError> {
        let results: Vec<Result<compare::Curves, HarnessError>> = paths
            .par_iter()
            .map(|path| {
                let rec = Recording::read(path)?;
                note_ignored(&rec);
                compare::curves(&rec, &job.options, &job.geometry, job.filter)
            })
            .collect();
        results.into_iter().collect()
    };
    let baselines = curves(&job.baselines)?;
    let crossings = curves(&job.crossings)?;
    let verdicts = compare::compare(
        &baselines,
        &crossings,
        job.options.sensor_spacing_m,
        &job.geometry,
        job.speed_tolerance_m_s,
    )?;
    let out = OutDir::create(&job.out, "--out")?;
    let x = compare::grid(job.geometry.bridge_length_m);
    for (k, c) in verdicts.iter().enumerate() {
        let panels = c
            .indicators
            .iter()
            .map(|v| {
                let verdict = match (v.threshold_m, v.damage_detected) {
                    (Some(t), Some(d)) => format!(
                        "threshold {:.3} um, damage {}",
                        t * 1e6,
                        if d { "detected" } else { "not detected" }
                    ),
                    _ => "not judged (no baseline at its speed)".into(),
                };
                let mut panel = Panel::new(
                    &format!(
                        "{} ({} filter): RMS {:.3} um, {verdict}",
                        v.indicator.name(),
                        job.filter.name(),
                        v.rms_m * 1e6,
                    ),
                    "position on the bridge (m)",
                    "crossing - baseline mean (um)",
                    1e6,
                );
                let pts = |f: &dyn Fn(usize) -> f64| {
                    x.iter().enumerate().map(|(j, &p)| (p, f(j))).collect()
                };
                panel.series = vec![
                    Series {
                        name: "crossing - baseline mean".into(),
                        points: pts(&|j| v.difference_m[j]),
                        mark: Mark::Line,
                    },
                    Series {
                        name: "baseline band (largest |baseline - others|)".into(),
                        points: pts(&|j| v.band_m[j]),
                        mark: Mark::Dashed,
                    },
                    Series {
                        name: String::new(),
                        points: pts(&|j| -v.band_m[j]),
                        mark: Mark::Dashed,
                    },
                ];
                panel.colours = vec![0, 1, 1];
                panel.vlines = vec![plot::VLine::labelled(v.peak_position_m, "peak")];
                panel
            })
            .collect();
        let fig = Figure {
            stem: format!("compare-{}", k + 1),
            title: format!(
                "{} ({}) against {} baselines",
                c.source,
                c.speed,
                c.baselines_used.len()
            ),
            panels,
        };
        write_figure(&out, &fig)?;
    }
    out.write(
        "compare.json",
        &compare::json(&verdicts, &baselines, job.speed_tolerance_m_s),
    )?;
    out.write(
        "compare.md",
        &compare::markdown(
            &verdicts,
            &baselines,
            &job.geometry,
            job.speed_tolerance_m_s,
        ),
    )?;
    out.finish()?;
    for c in &verdicts {
        if let Some(why) = &c.not_judged {
            eprintln!("warning: {why}");
        }
    }
    Ok(verdicts)
}
