//! `tsd process` and `tsd compare` as whole jobs: harness-core's recording processing and
//! comparison ([`harness_core::recording`]) plus their figures. Every file is complete when
//! it appears: each is written atomically (figures through a scratch directory), the summary
//! (`summary.md`, `compare.md`) last.

use firmware_core::FilterVariant;
use harness_core::recording::compare::{self, CrossingVerdict, Geometry};
use harness_core::recording::process::{self, FirmwareOptions};
use harness_core::recording::{OutDir, Recording};
use harness_core::HarnessError;
use rayon::prelude::*;
use report::plot::{self, Figure, Mark, Panel, Series};
use std::path::PathBuf;

/// `tsd process`.
#[derive(Clone, Debug)]
pub struct ProcessJob {
    pub recording: PathBuf,
    pub options: FirmwareOptions,
    pub filter: FilterVariant,
    /// Where to write the frame log ([`process::frame_log`]), if asked.
    pub frames: Option<PathBuf>,
    pub out: PathBuf,
}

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

fn write_figure(out: &OutDir, fig: &Figure) -> Result<(), HarnessError> {
    plot::write_figure(fig, out.scratch()).map_err(HarnessError::Runtime)?;
    out.publish(&format!("{}.png", fig.stem))?;
    out.publish(&format!("{}.csv", fig.stem))
}

fn note_ignored(rec: &Recording) {
    if !rec.ignored_columns.is_empty() {
        eprintln!(
            "note: {}: ignored columns {}",
            rec.source,
            rec.ignored_columns.join(", ")
        );
    }
}

/// Processes one recording: `indicators.csv`, one figure per indicator
/// (`<indicator>.png` + its CSV), `summary.md`, and the frame log if asked. Returns the
/// summary.
pub fn process(job: &ProcessJob) -> Result<String, HarnessError> {
    let rec = Recording::read(&job.recording)?;
    note_ignored(&rec);
    let p = process::process(&rec, &job.options, job.filter)?;
    let log = match &job.frames {
        Some(path) => Some((path, process::frame_log(&rec, &job.options)?)),
        None => None,
    };
    let out = OutDir::create(&job.out, "--out")?;
    if let Some((path, bytes)) = log {
        harness_core::journal::write_bytes_atomically(path, &bytes)?;
    }
    out.write("indicators.csv", &process::indicators_csv(&rec, &p))?;
    for &i in &p.indicators {
        let mut panel = Panel::new(
            &format!("{} ({} filter)", i.name(), p.filter.name()),
            "distance_m of sensor 1 (m)",
            "indicator (um)",
            1e6,
        );
        let valid = |f: &dyn Fn(&firmware_core::Output) -> f64| -> Vec<(f64, f64)> {
            p.outputs
                .iter()
                .enumerate()
                .filter(|(_, o)| o.is_valid(i))
                .map(|(k, o)| (rec.distance_m[k], f(o)))
                .collect()
        };
        panel.series.push(Series {
            name: "raw".into(),
            points: valid(&|o| o.raw_m(i)),
            mark: Mark::Line,
        });
        panel.series.push(Series {
            name: "filtered".into(),
            points: valid(&|o| o.filtered_m(i, p.filter)),
            mark: Mark::Line,
        });
        let fig = Figure {
            stem: i.name().to_string(),
            title: format!("{}: {}", rec.source, i.name()),
            panels: vec![panel],
        };
        write_figure(&out, &fig)?;
    }
    let summary = process::summary(&rec, &p);
    out.write("summary.md", &summary)?;
    out.finish()?;
    Ok(summary)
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
