//! `tsd process`: one recording through firmware-core as it is read, its indicators, figures
//! and summary, in memory that does not depend on the recording's length.

use super::{note_ignored_columns, write_figure};
use firmware_core::{FilterVariant, Indicator};
use harness_core::recording::format::Reader;
use harness_core::recording::process::{self, FirmwareOptions, FrameLog, Run};
use harness_core::recording::OutDir;
use harness_core::HarnessError;
use report::plot::{Figure, Mark, Panel, Series};
use std::io::Write as _;
use std::path::PathBuf;

/// The most points a figure's series keeps (twice the buckets of [`Envelope`]).
pub const FIGURE_POINTS: usize = 4000;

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

/// The files `tsd process` writes into its directory (a previous run's are replaced or
/// removed).
pub fn owns(name: &str) -> bool {
    name == "indicators.csv"
        || name == "summary.md"
        || Indicator::ALL.iter().any(|i| {
            name.strip_prefix(i.name())
                .is_some_and(|rest| rest == ".png" || rest == ".csv")
        })
}

/// A series decimated to at most [`FIGURE_POINTS`] points as it grows: consecutive points
/// are gathered into buckets of a power-of-two size and each bucket keeps its lowest and its
/// highest point, so peaks survive.
#[derive(Clone, Debug, Default)]
pub struct Envelope {
    buckets: Vec<Bucket>,
    size: u64,
    current: Option<Bucket>,
}

#[derive(Clone, Copy, Debug)]
struct Bucket {
    low: (f64, f64),
    high: (f64, f64),
    n: u64,
}

impl Bucket {
    fn merge(self, b: Bucket) -> Bucket {
        Bucket {
            low: if b.low.1 < self.low.1 {
                b.low
            } else {
                self.low
            },
            high: if b.high.1 > self.high.1 {
                b.high
            } else {
                self.high
            },
            n: self.n + b.n,
        }
    }
}

impl Envelope {
    /// Adds the point (`x`, `y`).
    pub fn push(&mut self, x: f64, y: f64) {
        let p = Bucket {
            low: (x, y),
            high: (x, y),
            n: 1,
        };
        let size = self.size.max(1);
        let b = self.current.map_or(p, |c| c.merge(p));
        if b.n < size {
            self.current = Some(b);
            return;
        }
        self.current = None;
        self.buckets.push(b);
        if self.buckets.len() == FIGURE_POINTS / 2 {
            self.buckets = self
                .buckets
                .chunks(2)
                .map(|c| c.iter().skip(1).fold(c[0], |a, &b| a.merge(b)))
                .collect();
            self.size = size * 2;
        }
    }

    /// The points kept, in order.
    pub fn points(&self) -> Vec<(f64, f64)> {
        let mut v = Vec::with_capacity(2 * (self.buckets.len() + 1));
        for b in self.buckets.iter().chain(&self.current) {
            let (a, c) = if b.low.0 <= b.high.0 {
                (b.low, b.high)
            } else {
                (b.high, b.low)
            };
            v.push(a);
            if c != a {
                v.push(c);
            }
        }
        v
    }
}

/// Processes one recording as it is read: `indicators.csv` (streamed), one figure per
/// indicator (`<indicator>.png` + the CSV of its decimated series), `summary.md`, and the
/// frame log if asked. Returns the summary. Nothing is left in `--out` on an error.
pub fn process(job: &ProcessJob) -> Result<String, HarnessError> {
    let mut reader = Reader::open(&job.recording)?.max_gap_frames(job.options.max_gap_frames);
    let info = reader.info().clone();
    note_ignored_columns(&info.source, &info.ignored_columns);
    let mut run = Run::new(&info, &job.options, job.filter)?;
    let mut log = match &job.frames {
        Some(_) => Some(FrameLog::new(&info, &job.options)?),
        None => None,
    };
    let out = OutDir::create_owning(&job.out, "out", owns)?;
    let mut csv = out.create_file("indicators.csv")?;
    let io = |e: std::io::Error| {
        HarnessError::Runtime(format!(
            "{}: cannot write: {e}",
            job.out.join("indicators.csv").display()
        ))
    };
    writeln!(csv, "{}", process::indicators_header(&run.indicators)).map_err(io)?;
    let mut series: Vec<(Envelope, Envelope)> = vec![Default::default(); run.indicators.len()];
    let mut line = String::new();
    for sample in reader.by_ref() {
        let s = sample?;
        let frame = run.frame(&s);
        if let Some(log) = log.as_mut() {
            log.push(&info.source, frame)?;
        }
        let o = run.push_frame(&s, &frame);
        line.clear();
        process::indicators_row(&mut line, &s, &o, &run.indicators, job.filter);
        csv.write_all(line.as_bytes()).map_err(io)?;
        for (&i, (raw, filtered)) in run.indicators.iter().zip(&mut series) {
            if o.is_valid(i) {
                raw.push(s.distance_m, o.raw_m(i));
                filtered.push(s.distance_m, o.filtered_m(i, job.filter));
            }
        }
    }
    csv.flush().map_err(io)?;
    drop(csv);
    out.publish("indicators.csv")?;
    for (&i, (raw, filtered)) in run.indicators.iter().zip(&series) {
        let mut panel = Panel::new(
            &format!("{} ({} filter)", i.name(), job.filter.name()),
            "distance_m of sensor 1 (m)",
            "indicator (um)",
            1e6,
        );
        for (name, e) in [("raw", raw), ("filtered", filtered)] {
            panel.series.push(Series {
                name: name.into(),
                points: e.points(),
                mark: Mark::Line,
            });
        }
        let fig = Figure {
            stem: i.name().to_string(),
            title: format!("{}: {}", info.source, i.name()),
            panels: vec![panel],
        };
        write_figure(&out, &fig)?;
    }
    let summary = run.summary(&info, reader.stats());
    if let (Some(path), Some(log)) = (&job.frames, &log) {
        harness_core::atomic::write_bytes_atomically(path, &log.encode())?;
    }
    out.write("summary.md", &summary)?;
    out.finish()?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_is_bounded_and_keeps_the_extremes() {
        let mut e = Envelope::default();
        let n = 1_000_003;
        for k in 0..n {
            let y = if k == 777_777 {
                5.0
            } else {
                (k as f64 * 1e-3).sin()
            };
            e.push(k as f64, y);
        }
        let p = e.points();
        assert!(p.len() <= FIGURE_POINTS + 2, "{}", p.len());
        assert!(p.len() > FIGURE_POINTS / 4, "{}", p.len());
        assert!(p.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(p.contains(&(777_777.0, 5.0)));
        let low = p.iter().map(|q| q.1).fold(f64::INFINITY, f64::min);
        assert!(low < -0.99999, "{low}");
        // Few points are kept as they are.
        let mut e = Envelope::default();
        for k in 0..10 {
            e.push(k as f64, k as f64);
        }
        assert_eq!(e.points().len(), 10);
    }

    #[test]
    fn owns_only_its_files() {
        for n in [
            "indicators.csv",
            "summary.md",
            "kurtosis.png",
            "curvature_no_pitch.csv",
        ] {
            assert!(owns(n), "{n}");
        }
        for n in ["compare.json", "notes.md", "kurtosis.png.bak", "INCOMPLETE"] {
            assert!(!owns(n), "{n}");
        }
    }
}
