//! The recording format: CSV with a header row, SI units, one row per sample.
//!
//! | column | meaning |
//! |---|---|
//! | `time_s` | sample time, s (a fixed rate, measured from the file) |
//! | `distance_m` | odometer of sensor 1 (the foremost), m, non-decreasing |
//! | `h1_m` … `hN_m` | each sensor's distance to the road surface, m, sensor 1 foremost; N = 3 or 5 |
//! | `pitch_rad` | measured body pitch, rad, nose-up positive (optional; only `curvature_no_pitch` uses it) |
//!
//! Column order is free; other columns are ignored (and listed in [`Info::ignored_columns`]).
//! The header is row 1 and frame k is at the earliest row k + 2: only the end of the file may
//! have empty rows. Spreadsheet exports are read as well: a UTF-8 byte-order mark, `;` or tab
//! as the delimiter (then a decimal comma is allowed), and names or numbers in double quotes.
//!
//! **Time.** The sample period is measured over the first [`LOOKAHEAD_ROWS`] rows (the median
//! step, then the mean over the whole periods those rows span). Each step between consecutive
//! rows must be within [`JITTER_TOLERANCE`] periods of a whole number k ≥ 1 of periods; the
//! k − 1 missing samples of a step k > 1 are the firmware's dropped frames ([`Sample::seq`]
//! skips them), at most `max_gap_frames` in a row ([`Reader::max_gap_frames`]).
//!
//! **Odometer.** An odometer whose readings (relative to the first) over the first rows are all
//! whole multiples of one of [`ODOMETER_STEPS_M`] (1 mm or coarser), in steps that are not all
//! equal, is smoothed: each
//! `distance_m` becomes the value at that sample of a linear fit of distance against the frame
//! number over the samples within [`SMOOTHING_TRAVEL_M`] of travel on either side (at least
//! 1, at most [`MAX_SMOOTHING_HALF_WINDOW`] samples), kept non-decreasing ([`Info::odometer`]).
//!
//! **Memory.** A [`Reader`] holds one row (at most [`MAX_ROW_BYTES`]), the parsed cells of a
//! row, [`LOOKAHEAD_ROWS`] rows read ahead and at most 2 [`MAX_SMOOTHING_HALF_WINDOW`] + 1
//! samples of the smoothing window: under 1 MiB whatever the file's length
//! ([`Reader::buffer_bytes`]).
//!
//! Every error is one line naming the file, the row (the header is row 1), the column, the
//! value and what is allowed.

use crate::error::{HarnessError, Message};
use firmware_core::frame::MAX_SENSORS;
use fmu::model::{readable, Outputs};
use std::collections::VecDeque;
use std::fmt::Write as _;
use std::io::BufRead;
use std::path::Path;

mod columns;
mod reader;

use columns::{header_pattern, Columns};
pub use reader::Reader;

/// The time column.
pub const TIME: &str = "time_s";
/// The odometer of sensor 1.
pub const DISTANCE: &str = "distance_m";
/// The measured pitch (optional).
pub const PITCH: &str = "pitch_rad";
/// The sensor counts a recording may have.
pub const SENSOR_COUNTS: [usize; 2] = [3, 5];
/// Largest allowed deviation of one time step from a whole number of sample periods, in
/// periods.
pub const JITTER_TOLERANCE: f64 = 0.25;
/// Rows read ahead, before the first sample, to measure the sample period and the odometer's
/// resolution.
pub const LOOKAHEAD_ROWS: usize = 1000;
/// The longest row, bytes.
pub const MAX_ROW_BYTES: usize = 64 * 1024;
/// Odometer resolutions recognised as coarse (then smoothed), m, coarsest first.
pub const ODOMETER_STEPS_M: [f64; 7] = [0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001];
/// A coarse odometer is recognised only over at least this many of its steps of travel and
/// [`ODOMETER_MIN_ROWS`] rows read ahead.
pub const ODOMETER_MIN_STEPS: f64 = 20.0;
/// See [`ODOMETER_MIN_STEPS`].
pub const ODOMETER_MIN_ROWS: usize = 100;
/// Travel on either side of a sample over which a coarse odometer is fitted, m.
pub const SMOOTHING_TRAVEL_M: f64 = 2.0;
/// The most samples on either side of a sample in the fit of a coarse odometer.
pub const MAX_SMOOTHING_HALF_WINDOW: usize = 500;

/// The column of sensor `k` (1-based): `h1_m`, `h2_m`, ….
pub fn sensor_column(k: usize) -> String {
    format!("h{k}_m")
}

/// The header of a recording with `sensors` sensors, with or without the pitch column.
pub fn header(sensors: usize, pitch: bool) -> String {
    let mut s = format!("{TIME},{DISTANCE}");
    for k in 1..=sensors {
        s.push(',');
        s.push_str(&sensor_column(k));
    }
    if pitch {
        s.push(',');
        s.push_str(PITCH);
    }
    s
}

/// `v` rounded to 6 significant digits, written as [`readable`] writes numbers (for messages).
pub fn rounded(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return readable(v);
    }
    readable(format!("{v:.5e}").parse().unwrap_or(v))
}

/// A time for messages: to 1 ns (a file's `0.013` may parse to 0.013000000000000001).
fn time_text(t: f64) -> String {
    readable((t * 1e9).round() / 1e9)
}

/// The longest run of missing samples a [`Reader`] accepts unless told otherwise:
/// firmware-core's default `max_gap_frames`.
pub fn default_max_gap_frames() -> u32 {
    firmware_core::Config::five_sensor().max_gap_frames
}

/// A coarse odometer found in a recording and how it is smoothed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseOdometer {
    /// The resolution found (one of [`ODOMETER_STEPS_M`]), m.
    pub resolution_m: f64,
    /// Samples on either side of a sample in its linear fit.
    pub half_window: usize,
}

/// What a reader knows of a recording before its samples: enough to configure the firmware.
#[derive(Clone, Debug, PartialEq)]
pub struct Info {
    /// Where it came from (the file name), for messages.
    pub source: String,
    /// Number of sensors, 3 or 5.
    pub sensors: usize,
    /// Whether the file has the pitch column.
    pub pitch: bool,
    /// The sample period measured over the first rows, s.
    pub period_s: f64,
    /// Columns of the file that are not part of the format.
    pub ignored_columns: Vec<String>,
    /// The odometer, if coarse and therefore smoothed.
    pub odometer: Option<CoarseOdometer>,
}

/// One sample of a recording, as a reader yields it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The frame's sequence number (the sample's index; a gap skips numbers).
    pub seq: u32,
    /// Sample time, s.
    pub time_s: f64,
    /// Odometer of sensor 1, m (smoothed if [`Info::odometer`] says so).
    pub distance_m: f64,
    /// Sensor readings, m, sensor 1 first; slots >= the sensor count are 0.
    pub h_m: [f64; MAX_SENSORS],
    /// Measured pitch, rad (0 without the column).
    pub pitch_rad: f64,
}

/// What a [`Reader`] has yielded so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    /// Samples yielded.
    pub samples: u64,
    /// Missing samples (frames the firmware sees as dropped).
    pub dropped_frames: u64,
    /// Steps with missing samples.
    pub gaps: u64,
    /// The first sample.
    pub first: Option<Sample>,
    /// The last sample.
    pub last: Option<Sample>,
}

impl Stats {
    /// The sample period over all samples yielded (time over frames), s.
    pub fn period_s(&self) -> Option<f64> {
        match (self.first, self.last) {
            (Some(a), Some(b)) if b.seq > a.seq => {
                Some((b.time_s - a.time_s) / f64::from(b.seq - a.seq))
            }
            _ => None,
        }
    }
}

/// One recorded crossing, whole in memory (small files and tests; a long recording is read
/// with a [`Reader`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// Where it came from (the file name), for messages.
    pub source: String,
    /// Number of sensors, 3 or 5.
    pub sensors: usize,
    /// Each sample's frame number ([`Sample::seq`]).
    pub seq: Vec<u32>,
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Odometer of sensor 1, m.
    pub distance_m: Vec<f64>,
    /// Sensor readings, m, sensor 1 first; slots >= `sensors` are 0.
    pub h_m: Vec<[f64; MAX_SENSORS]>,
    /// Measured pitch, rad, if the file has the column.
    pub pitch_rad: Option<Vec<f64>>,
    /// The sample period measured over the first rows, s ([`Info::period_s`]).
    pub period_s: f64,
    /// Columns of the file that are not part of the format.
    pub ignored_columns: Vec<String>,
    /// The odometer, if coarse and therefore smoothed ([`Info::odometer`]).
    pub odometer: Option<CoarseOdometer>,
}

impl Recording {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True if there is no sample (never for a parsed recording).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// What a reader of the file would know before the samples.
    pub fn info(&self) -> Info {
        Info {
            source: self.source.clone(),
            sensors: self.sensors,
            pitch: self.pitch_rad.is_some(),
            period_s: self.period_s,
            ignored_columns: self.ignored_columns.clone(),
            odometer: self.odometer,
        }
    }

    /// Sample `k`.
    pub fn sample(&self, k: usize) -> Sample {
        Sample {
            seq: self.seq[k],
            time_s: self.time_s[k],
            distance_m: self.distance_m[k],
            h_m: self.h_m[k],
            pitch_rad: self.pitch_rad.as_ref().map_or(0.0, |p| p[k]),
        }
    }

    /// The samples in order, as a streaming reader yields them.
    pub fn samples(&self) -> impl Iterator<Item = Result<Sample, HarnessError>> + '_ {
        (0..self.len()).map(|k| Ok(self.sample(k)))
    }

    /// Every sample of `reader`.
    pub fn collect<R: BufRead>(reader: Reader<R>) -> Result<Recording, HarnessError> {
        let info = reader.info().clone();
        let mut rec = Recording {
            source: info.source,
            sensors: info.sensors,
            seq: Vec::new(),
            time_s: Vec::new(),
            distance_m: Vec::new(),
            h_m: Vec::new(),
            pitch_rad: info.pitch.then(Vec::new),
            period_s: info.period_s,
            ignored_columns: info.ignored_columns,
            odometer: info.odometer,
        };
        for s in reader {
            let s = s?;
            rec.seq.push(s.seq);
            rec.time_s.push(s.time_s);
            rec.distance_m.push(s.distance_m);
            rec.h_m.push(s.h_m);
            if let Some(p) = rec.pitch_rad.as_mut() {
                p.push(s.pitch_rad);
            }
        }
        Ok(rec)
    }

    /// Reads and parses the recording file `path`.
    pub fn read(path: &Path) -> Result<Recording, HarnessError> {
        Recording::collect(Reader::open(path)?)
    }

    /// Parses the text of a recording; `source` names it in errors.
    pub fn parse(source: &str, text: &str) -> Result<Recording, HarnessError> {
        Recording::collect(Reader::new(source, text.as_bytes())?)
    }

    /// The recording as CSV text (header and rows; floats round-trip).
    pub fn to_csv(&self) -> String {
        let mut s = header(self.sensors, self.pitch_rad.is_some());
        s.push('\n');
        for k in 0..self.len() {
            let _ = write!(s, "{:?},{:?}", self.time_s[k], self.distance_m[k]);
            for h in &self.h_m[k][..self.sensors] {
                let _ = write!(s, ",{h:?}");
            }
            if let Some(p) = &self.pitch_rad {
                let _ = write!(s, ",{:?}", p[k]);
            }
            s.push('\n');
        }
        s
    }

    /// The recording a simulated crossing's samples make: `time_s` = `t`, `distance_m` = the
    /// front axle's (and so sensor 1's) travel since the first sample, `hK_m` = the sensor
    /// readings (`Outputs::h`, with noise, not quantised), `pitch_rad` = `pitch_measured`.
    /// Its frames ([`crate::recording::process::frames`] with the crossing's resolutions) are
    /// the frames the simulation gives the firmware.
    pub fn of_samples(source: &str, samples: &[Outputs]) -> Recording {
        let x0 = samples.first().map_or(0.0, |o| o.x_front);
        let sensors = samples.first().map_or(0, |o| o.n_sensors);
        let time_s: Vec<f64> = samples.iter().map(|o| o.t).collect();
        let period_s = if time_s.len() > 1 {
            (time_s[time_s.len() - 1] - time_s[0]) / (time_s.len() - 1) as f64
        } else {
            0.0
        };
        Recording {
            source: source.to_string(),
            sensors,
            seq: (0..samples.len() as u32).collect(),
            time_s,
            distance_m: samples.iter().map(|o| o.x_front - x0).collect(),
            h_m: samples.iter().map(|o| o.h).collect(),
            pitch_rad: Some(samples.iter().map(|o| o.pitch_measured).collect()),
            period_s,
            ignored_columns: Vec::new(),
            odometer: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(text: &str) -> Recording {
        Recording::parse("r.csv", text).unwrap()
    }
    /// The usage error, its fields written as `tsd` options.
    fn err(text: &str) -> String {
        match Recording::parse("r.csv", text) {
            Err(e @ (HarnessError::Usage(_) | HarnessError::Input(_))) => {
                e.render(&|f| format!("--{}", f.replace('_', "-")))
            }
            other => panic!("expected a usage error, got {other:?}"),
        }
    }
    const GOOD: &str = "time_s,distance_m,h1_m,h2_m,h3_m,pitch_rad\n\
                        0,0,0.5,0.5,0.5,0\n0.001,0.02,0.5,0.501,0.5,1e-4\n0.002,0.04,0.5,0.5,0.5,0\n";

    /// No number in `m` is written with more than 7 significant digits.
    fn assert_rounded(m: &str) {
        let mut run = 0;
        for c in m.chars() {
            run = if c.is_ascii_digit() { run + 1 } else { 0 };
            assert!(run <= 7, "{m}");
        }
    }

    #[test]
    fn parses_columns_in_any_order_and_ignores_extras() {
        let r = ok("speed,h2_m,time_s,h1_m,distance_m,h3_m\n\
                    20,0.4,0,0.3,1,0.5\n20,0.4,0.001,0.3,1.02,0.5\n");
        assert_eq!(r.sensors, 3);
        assert_eq!(r.h_m[1][..3], [0.3, 0.4, 0.5]);
        assert_eq!(r.distance_m, [1.0, 1.02]);
        assert_eq!(r.pitch_rad, None);
        assert_eq!(r.ignored_columns, ["speed"]);
        assert_eq!(r.period_s, 0.001);
        assert_eq!(r.seq, [0, 1]);
    }

    #[test]
    fn round_trips_through_csv() {
        let r = ok(GOOD);
        assert_eq!(r.pitch_rad.as_deref(), Some(&[0.0, 1e-4, 0.0][..]));
        assert_eq!(ok(&r.to_csv()), r);
        assert_eq!(r.to_csv().lines().next().unwrap(), header(3, true));
    }

    #[test]
    fn each_bad_input_names_file_row_column_and_rule() {
        let h = "time_s,distance_m,h1_m,h2_m,h3_m\n";
        let rows = |times: &[&str]| -> String {
            let mut s = h.to_string();
            for t in times {
                s.push_str(&format!("{t},0,1,1,1\n"));
            }
            s
        };
        let cases: Vec<(String, &[&str])> = vec![
            ("".into(), &["r.csv: empty file", "time_s,distance_m,h1_m"]),
            (format!("\n{h}"), &["r.csv: empty file", "row 1"]),
            (
                format!("{h}0,0,1,1,1\n\n0.001,0,1,1,1\n"),
                &["row 3 is empty and row 4 has data"],
            ),
            (
                "time_s,h1_m,h2_m,h3_m\n0,1,1,1\n".into(),
                &[
                    "row 1",
                    "no column distance_m",
                    "found 4 columns (\"time_s\", \"h1_m\", \"h2_m\", \"h3_m\")",
                ],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m,h2_m\n".into(),
                &["row 1", "column 6 (h2_m) duplicates column 4"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m,h4_m\n".into(),
                &["4 sensor columns", "allowed 3 or 5"],
            ),
            (
                "time_s,distance_m,h1_m,h3_m\n".into(),
                &["column 4 (h3_m)", "without a gap"],
            ),
            (h.into(), &["0 data rows"]),
            (
                format!("{h}0,0,0.5,x,0.5\n"),
                &["row 2, column 4 (h2_m): \"x\" is not a number"],
            ),
            (
                format!("{h}0,0,0.5,0.5,NaN\n"),
                &["row 2, column 5 (h3_m): NaN", "finite"],
            ),
            (
                format!("{h}0,0,0.5,0.5,inf\n"),
                &["row 2, column 5 (h3_m): inf", "finite"],
            ),
            (
                format!("{h}0,0,0.5,0.5\n"),
                &["row 2: 4 cells, the header (row 1) has 5"],
            ),
            (
                format!("{h}0,1,1,1,1\n0.001,0.9,1,1,1\n"),
                &["row 3, column 2 (distance_m): 0.9 is less than the row before (1)"],
            ),
            (
                rows(&[
                    "0", "0.001", "0.002", "0.003", "0.004", "0.005", "0.006", "0.019",
                ]),
                &[
                    "row 9, column 1 (time_s): 0.019 is 13 ms after the row before",
                    "a gap of 12 missing samples",
                    "--max-gap-frames 10",
                ],
            ),
            (
                rows(&[
                    "0", "0.001", "0.002", "0.003", "0.004", "0.005", "0.006", "0.0074",
                ]),
                &[
                    "row 9, column 1 (time_s): 0.0074 is 1.4 ms after the row before",
                    "1.4 sample periods of 1 ms",
                    "within 0.25 periods",
                    "jitter",
                ],
            ),
            (
                rows(&["0", "0.001", "0.002", "0.002"]),
                &["row 5, column 1 (time_s): 0.002 is not after the row before"],
            ),
            (
                rows(&["0", "0", "0"]),
                &["column 1 (time_s): the median step of rows 2 to 4 is 0 s"],
            ),
            (
                format!("{h}0,0,1,1,{}\n", "1".repeat(MAX_ROW_BYTES)),
                &["row 2: longer than 65536 bytes"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,1,1,\u{e9}\n".into(),
                &["row 2, column 5 (h3_m): \"\u{e9}\" is not a number"],
            ),
        ];
        for (text, needles) in &cases {
            let m = err(text);
            assert!(!m.contains('\n'), "{m}");
            assert!(m.starts_with("r.csv: "), "{m}");
            assert_rounded(&m);
            for n in *needles {
                assert!(m.contains(n), "{m:?} lacks {n:?}");
            }
        }
        // Not UTF-8.
        let bytes = b"time_s,distance_m,h1_m,h2_m,h3_m\n0,0,1,1,\xff\n0.001,0,1,1,1\n";
        let e = Reader::new("r.csv", &bytes[..])
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("row 2, column 5 (h3_m)"), "{e}");
    }

    /// A recording of `n` rows at the times `t(k)`, distance 20 m/s · k ms.
    fn timed(n: usize, t: impl Fn(usize) -> String) -> String {
        let mut s = String::from("time_s,distance_m,h1_m,h2_m,h3_m\n");
        for k in 0..n {
            let _ = writeln!(s, "{},{},0.5,0.5,0.5", t(k), 0.02 * k as f64);
        }
        s
    }

    #[test]
    fn real_logger_clocks_give_consecutive_frames() {
        // (what, time of row k, the measured rate it must give, Hz, to 1e-6 relative)
        type Clock = Box<dyn Fn(usize) -> String>;
        let clocks: [(&str, Clock, f64); 4] = [
            (
                "10 ppm fast",
                Box::new(|k| format!("{:?}", k as f64 * 1e-3 / (1.0 + 1e-5))),
                1000.01,
            ),
            (
                "1 ppm slow",
                Box::new(|k| format!("{:?}", k as f64 * 1e-3 / (1.0 - 1e-6))),
                999.999,
            ),
            (
                "from 86 000 s",
                Box::new(|k| format!("{:?}", 86_000.0 + k as f64 * 1e-3)),
                1000.0,
            ),
            (
                "UNIX epoch, %.6f",
                Box::new(|k| format!("{:.6}", 1_766_570_000.0 + k as f64 * 1e-3)),
                1000.0,
            ),
        ];
        for (what, t, rate) in &clocks {
            let r = ok(&timed(5000, t));
            assert!(
                r.seq.iter().enumerate().all(|(k, &s)| s as usize == k),
                "{what}"
            );
            let measured = 1.0 / r.period_s;
            assert!((measured / rate - 1.0).abs() < 2e-6, "{what}: {measured}");
        }
    }

    #[test]
    fn jitter_of_20_us_is_accepted_and_ignored() {
        // σ = 20 µs: Gaussian by Box-Muller from a fixed LCG.
        let mut state = 12345u64;
        let mut uniform = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let jitter: Vec<f64> = (0..100_000)
            .map(|_| {
                let (a, b) = (uniform(), uniform());
                20e-6 * (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
            })
            .collect();
        let sd = (jitter.iter().map(|j| j * j).sum::<f64>() / jitter.len() as f64).sqrt();
        assert!((sd / 20e-6 - 1.0).abs() < 0.02, "{sd}");
        let r = ok(&timed(jitter.len(), |k| {
            format!("{:?}", k as f64 * 1e-3 + jitter[k])
        }));
        assert_eq!(r.seq.last(), Some(&99_999));
        assert!((r.period_s - 1e-3).abs() < 1e-7, "{}", r.period_s);
    }

    #[test]
    fn gaps_are_dropped_frames_up_to_the_limit() {
        // Rows 0..10, then 3 missing samples, then 4 more; and a 1-sample gap later.
        let times: Vec<usize> = (0..10).chain(13..17).chain(18..20).collect();
        let text = timed(times.len(), |k| format!("{:?}", times[k] as f64 * 1e-3));
        let r = ok(&text);
        assert_eq!(r.seq, times.iter().map(|&t| t as u32).collect::<Vec<_>>());
        let reader = Reader::new("r.csv", text.as_bytes())
            .unwrap()
            .max_gap_frames(3);
        let mut reader = reader;
        assert!(reader.by_ref().all(|s| s.is_ok()));
        assert_eq!((reader.stats().gaps, reader.stats().dropped_frames), (2, 4));
        let e = Reader::new("r.csv", text.as_bytes())
            .unwrap()
            .max_gap_frames(2)
            .find_map(Result::err)
            .unwrap()
            .to_string();
        assert!(
            e.contains(
                "row 12, column 1 (time_s): 0.013 is 4 ms after the row before: a gap of 3 \
                        missing samples at 1 ms; the firmware bridges at most `max_gap_frames` 2"
            ),
            "{e}"
        );
    }

    #[test]
    fn spreadsheet_exports_read_as_the_plain_file() {
        let plain =
            "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,0.5,0.25,0.125\n0.001,0.02,0.5,0.25,0.125\n";
        let want = ok(plain);
        for text in [
            "\u{feff}time_s,distance_m,h1_m,h2_m,h3_m\r\n0,0,0.5,0.25,0.125\r\n0.001,0.02,0.5,0.25,0.125\r\n",
            "\"time_s\",\"distance_m\",\"h1_m\",\"h2_m\",\"h3_m\"\n0,0,0.5,0.25,0.125\n\"0.001\",0.02,0.5,0.25,0.125\n",
            "time_s;distance_m;h1_m;h2_m;h3_m\n0;0;0,5;0,25;0,125\n0,001;0,02;0,5;0,25;0,125\n",
            "\u{feff}\"time_s\";\"distance_m\";\"h1_m\";\"h2_m\";\"h3_m\"\n0;0;0.5;0.25;0.125\n0.001;0.02;0.5;0.25;0.125\n",
            "time_s\tdistance_m\th1_m\th2_m\th3_m\n0\t0\t0,5\t0,25\t0,125\n0,001\t0,02\t0.5\t0.25\t0.125\n",
        ] {
            assert_eq!(ok(text), want, "{text:?}");
        }
        // A `;` file with a decimal comma in a cell that is not a number names the cell.
        let e = err("time_s;distance_m;h1_m;h2_m;h3_m\n0;0;0,5;0,2,5;0\n");
        assert!(
            e.contains("row 2, column 4 (h2_m): \"0,2,5\" is not a number"),
            "{e}"
        );
    }

    #[test]
    fn a_coarse_odometer_is_found_and_smoothed() {
        // 1 cm steps at 20.3 m/s: the smoothed odometer is within 1 mm of the true travel,
        // non-decreasing, and a fine one is left alone.
        let n = 20_000;
        let truth = |k: usize| 5.0 + 20.3 * k as f64 * 1e-3;
        let mut text = String::from("time_s,distance_m,h1_m,h2_m,h3_m\n");
        for k in 0..n {
            let d = (truth(k) / 0.01).round() * 0.01;
            let _ = writeln!(text, "{:?},{d:.2},0.5,0.5,0.5", k as f64 * 1e-3);
        }
        let r = ok(&text);
        let o = r.odometer.expect("a coarse odometer");
        assert_eq!(o.resolution_m, 0.01);
        assert_eq!(o.half_window, 99);
        assert!(r.distance_m.windows(2).all(|w| w[0] <= w[1]));
        let err: Vec<f64> = (0..n).map(|k| r.distance_m[k] - truth(k)).collect();
        // Within the fit's half window of either end the window is one-sided.
        let h = o.half_window;
        let worst = |e: &[f64]| e.iter().fold(0.0f64, |a, e| a.max(e.abs()));
        let rms = (err[h..n - h].iter().map(|e| e * e).sum::<f64>() / (n - 2 * h) as f64).sqrt();
        assert!(worst(&err[h..n - h]) < 1e-3, "{}", worst(&err[h..n - h]));
        assert!(worst(&err) < 0.005, "{}", worst(&err));
        assert!(rms < 6e-4, "{rms}");
        // (The raw quantisation error is 1/sqrt(12) cm = 2.9 mm RMS.) Equal steps are exact,
        // and one reading off the 1 mm grid in the first rows is not coarse.
        let fine = timed(2000, |k| format!("{:?}", k as f64 * 1e-3));
        assert_eq!(ok(&fine).odometer, None);
        let text = text.replacen("0.001,5.02,", "0.001,5.0200001,", 1);
        assert_eq!(ok(&text).odometer, None);
    }

    /// A recording of `rows` rows generated as it is read (1 kHz, 20.3 m/s, a 1 cm odometer).
    struct Generated {
        rows: usize,
        next: usize,
        line: Vec<u8>,
        at: usize,
    }

    impl std::io::Read for Generated {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            if self.at == self.line.len() {
                if self.next > self.rows {
                    return Ok(0);
                }
                self.line.clear();
                if self.next == 0 {
                    self.line
                        .extend_from_slice(b"time_s,distance_m,h1_m,h2_m,h3_m,h4_m,h5_m\n");
                } else {
                    let k = (self.next - 1) as f64;
                    let d = (k * 0.0203 / 0.01).round() * 0.01;
                    use std::io::Write as _;
                    let _ = writeln!(&mut self.line, "{},{d:.2},0.5,0.5,0.5,0.5,0.5", k * 1e-3);
                }
                self.next += 1;
                self.at = 0;
            }
            let n = buf.len().min(self.line.len() - self.at);
            buf[..n].copy_from_slice(&self.line[self.at..self.at + n]);
            self.at += n;
            Ok(n)
        }
    }

    #[test]
    fn memory_does_not_grow_with_the_length() {
        let rows = 2_000_000;
        let input = std::io::BufReader::new(Generated {
            rows,
            next: 0,
            line: Vec::new(),
            at: 0,
        });
        let mut r = Reader::new("g.csv", input).unwrap();
        assert!(
            r.info().odometer.is_some(),
            "the window buffer is exercised too"
        );
        let mut n = 0usize;
        let mut early = 0;
        while let Some(s) = r.next() {
            s.unwrap();
            n += 1;
            if n == 2 * LOOKAHEAD_ROWS {
                early = r.buffer_bytes();
            }
        }
        assert_eq!(n, rows);
        assert_eq!(r.buffer_bytes(), early);
        assert_eq!(r.stats().last.map(|s| s.seq), Some(rows as u32 - 1));
        assert!(r.buffer_bytes() < 1 << 20, "{}", r.buffer_bytes());
    }
}
