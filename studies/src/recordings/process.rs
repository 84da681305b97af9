//! `tsd process`: one recording through firmware-core, its indicators, figures and summary.

use super::{note_ignored, write_figure};
use firmware_core::FilterVariant;
use harness_core::recording::process::{self, FirmwareOptions};
use harness_core::recording::{OutDir, Recording};
use harness_core::HarnessError;
use report::plot::{Figure, Mark, Panel, Series};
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
