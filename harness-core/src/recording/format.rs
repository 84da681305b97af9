//! The recording format: CSV with a header row, SI units, one row per sample.
//!
//! | column | meaning |
//! |---|---|
//! | `time_s` | sample time, s (fixed rate, read from the file) |
//! | `distance_m` | odometer of sensor 1 (the foremost), m, non-decreasing |
//! | `h1_m` … `hN_m` | each sensor's distance to the road surface, m, sensor 1 foremost; N = 3 or 5 |
//! | `pitch_rad` | measured body pitch, rad, nose-up positive (optional; only `curvature_no_pitch` uses it) |
//!
//! Column order is free; other columns are ignored (and listed in
//! [`Recording::ignored_columns`]). The header is row 1 and frame k is row k + 2: only the end
//! of the file may have empty rows. The step between consecutive
//! `time_s` values must stay within [`JITTER_TOLERANCE`] of the median step; a larger step is a
//! gap. Every error is one line naming the file, the row (the header is row 1), the column,
//! the value and what is allowed.

use crate::error::HarnessError;
use firmware_core::frame::MAX_SENSORS;
use fmu::model::Outputs;
use std::fmt::Write as _;

/// The time column.
pub const TIME: &str = "time_s";
/// The odometer of sensor 1.
pub const DISTANCE: &str = "distance_m";
/// The measured pitch (optional).
pub const PITCH: &str = "pitch_rad";
/// The sensor counts a recording may have.
pub const SENSOR_COUNTS: [usize; 2] = [3, 5];
/// Largest allowed relative deviation of one time step from the recording's median step.
pub const JITTER_TOLERANCE: f64 = 0.1;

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

/// What a reader knows of a recording before its samples: enough to configure the firmware.
#[derive(Clone, Debug, PartialEq)]
pub struct Info {
    /// Where it came from (the file name), for messages.
    pub source: String,
    /// Number of sensors, 3 or 5.
    pub sensors: usize,
    /// Whether the file has the pitch column.
    pub pitch: bool,
    /// The sample period, s.
    pub period_s: f64,
    /// Columns of the file that are not part of the format.
    pub ignored_columns: Vec<String>,
}

/// One sample of a recording, as a reader yields it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The frame's sequence number (the sample's index; a gap skips numbers).
    pub seq: u32,
    /// Sample time, s.
    pub time_s: f64,
    /// Odometer of sensor 1, m.
    pub distance_m: f64,
    /// Sensor readings, m, sensor 1 first; slots >= the sensor count are 0.
    pub h_m: [f64; MAX_SENSORS],
    /// Measured pitch, rad (0 without the column).
    pub pitch_rad: f64,
}

/// One recorded crossing.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// Where it came from (the file name), for messages.
    pub source: String,
    /// Number of sensors, 3 or 5.
    pub sensors: usize,
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Odometer of sensor 1, m.
    pub distance_m: Vec<f64>,
    /// Sensor readings, m, sensor 1 first; slots >= `sensors` are 0.
    pub h_m: Vec<[f64; MAX_SENSORS]>,
    /// Measured pitch, rad, if the file has the column.
    pub pitch_rad: Option<Vec<f64>>,
    /// The median time step, s.
    pub period_s: f64,
    /// Columns of the file that are not part of the format.
    pub ignored_columns: Vec<String>,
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
        }
    }

    /// Sample `k`.
    pub fn sample(&self, k: usize) -> Sample {
        Sample {
            seq: k as u32,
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

    /// Reads and parses the recording file `path`.
    pub fn read(path: &std::path::Path) -> Result<Recording, HarnessError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| HarnessError::Usage(format!("{}: cannot read: {e}", path.display())))?;
        Recording::parse(&path.display().to_string(), &text)
    }

    /// Parses the text of a recording; `source` names it in errors.
    pub fn parse(source: &str, text: &str) -> Result<Recording, HarnessError> {
        let bad = |msg: String| HarnessError::Usage(format!("{source}: {msg}"));
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
        let expected = format!("expected a header row {}", header_pattern());
        let (header_row, header_line) = match lines.next() {
            Some((r, l)) if !l.trim().is_empty() => (r, l),
            _ => return Err(bad(format!("empty file: {expected} in row 1"))),
        };
        let names: Vec<&str> = header_line.split(',').map(str::trim).collect();
        let cols = Columns::find(&names).map_err(|m| bad(format!("row {header_row}: {m}")))?;

        let mut rec = Recording {
            source: source.to_string(),
            sensors: cols.sensors.len(),
            time_s: Vec::new(),
            distance_m: Vec::new(),
            h_m: Vec::new(),
            pitch_rad: cols.pitch.map(|_| Vec::new()),
            period_s: 0.0,
            ignored_columns: cols.ignored.iter().map(|&c| names[c].to_string()).collect(),
        };
        let mut cells: Vec<f64> = vec![0.0; names.len()];
        let mut rows = Vec::new();
        let mut blank = None;
        for (row, line) in lines {
            if line.trim().is_empty() {
                blank = blank.or(Some(row));
                continue;
            }
            if let Some(b) = blank {
                return Err(bad(format!(
                    "row {b} is empty and row {row} has data: only the end of the file may \
                     have empty rows (frame k is row k + 2)"
                )));
            }
            let mut n = 0;
            for (c, cell) in line.split(',').enumerate() {
                if c >= names.len() {
                    n = c + 1;
                    continue;
                }
                n = c + 1;
                if cols.ignored.contains(&c) {
                    continue;
                }
                let cell = cell.trim();
                let v: f64 = cell.parse().map_err(|_| {
                    bad(format!(
                        "row {row}, column {} ({}): {cell:?} is not a number",
                        c + 1,
                        names[c]
                    ))
                })?;
                if !v.is_finite() {
                    return Err(bad(format!(
                        "row {row}, column {} ({}): {cell} is not allowed: values must be finite",
                        c + 1,
                        names[c]
                    )));
                }
                cells[c] = v;
            }
            if n != names.len() {
                return Err(bad(format!(
                    "row {row}: {n} cells, the header (row {header_row}) has {}",
                    names.len()
                )));
            }
            let distance = cells[cols.distance];
            if let Some(&previous) = rec.distance_m.last() {
                if distance < previous {
                    return Err(bad(format!(
                        "row {row}, column {} ({DISTANCE}): {distance} is less than the row \
                         before ({previous}): the odometer must not decrease",
                        cols.distance + 1
                    )));
                }
            }
            rec.time_s.push(cells[cols.time]);
            rec.distance_m.push(distance);
            let mut h = [0.0; MAX_SENSORS];
            for (k, &c) in cols.sensors.iter().enumerate() {
                h[k] = cells[c];
            }
            rec.h_m.push(h);
            if let (Some(p), Some(c)) = (rec.pitch_rad.as_mut(), cols.pitch) {
                p.push(cells[c]);
            }
            rows.push(row);
        }
        if rec.time_s.len() < 2 {
            return Err(bad(format!(
                "{} data rows: a recording needs at least 2 (and enough travel for the time \
                 shift)",
                rec.time_s.len()
            )));
        }
        rec.period_s = check_time(&rec.time_s, &rows, cols.time + 1).map_err(bad)?;
        Ok(rec)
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
            median_step(&time_s)
        } else {
            0.0
        };
        Recording {
            source: source.to_string(),
            sensors,
            time_s,
            distance_m: samples.iter().map(|o| o.x_front - x0).collect(),
            h_m: samples.iter().map(|o| o.h).collect(),
            pitch_rad: Some(samples.iter().map(|o| o.pitch_measured).collect()),
            period_s,
            ignored_columns: Vec::new(),
        }
    }
}

fn header_pattern() -> String {
    format!("{TIME},{DISTANCE},h1_m..hN_m (N = 3 or 5)[,{PITCH}]")
}

/// Where the format's columns are in a file.
struct Columns {
    time: usize,
    distance: usize,
    sensors: Vec<usize>,
    pitch: Option<usize>,
    ignored: Vec<usize>,
}

impl Columns {
    fn find(names: &[&str]) -> Result<Columns, String> {
        for (i, n) in names.iter().enumerate() {
            if let Some(j) = names[..i].iter().position(|m| m == n) {
                return Err(format!(
                    "column {} ({n}) duplicates column {}: each column may appear once",
                    i + 1,
                    j + 1
                ));
            }
        }
        let at = |name: &str| names.iter().position(|n| *n == name);
        let need =
            |name: &str| at(name).ok_or_else(|| format!("no column {name}: {}", header_pattern()));
        let time = need(TIME)?;
        let distance = need(DISTANCE)?;
        let mut sensors = Vec::new();
        while let Some(c) = at(&sensor_column(sensors.len() + 1)) {
            sensors.push(c);
        }
        // A sensor column after a missing one (h1_m, h3_m) or beyond 5 is a numbering error.
        let sensor_like = |n: &str| {
            n.strip_prefix('h')
                .and_then(|r| r.strip_suffix("_m"))
                .is_some_and(|k| k.parse::<usize>().is_ok())
        };
        if let Some(stray) = names
            .iter()
            .enumerate()
            .find(|(i, n)| sensor_like(n) && !sensors.contains(i))
        {
            return Err(format!(
                "column {} ({}): sensors must be numbered h1_m..hN_m without a gap, N = 3 or 5 \
                 (found h1_m..h{}_m)",
                stray.0 + 1,
                stray.1,
                sensors.len()
            ));
        }
        if !SENSOR_COUNTS.contains(&sensors.len()) {
            return Err(format!(
                "{} sensor columns (h1_m..h{}_m): allowed 3 or 5",
                sensors.len(),
                sensors.len()
            ));
        }
        let pitch = at(PITCH);
        let used: Vec<usize> = [time, distance]
            .into_iter()
            .chain(sensors.iter().copied())
            .chain(pitch)
            .collect();
        let ignored = (0..names.len()).filter(|c| !used.contains(c)).collect();
        Ok(Columns {
            time,
            distance,
            sensors,
            pitch,
            ignored,
        })
    }
}

fn median_step(t: &[f64]) -> f64 {
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    steps[steps.len() / 2]
}

/// Checks the time steps (each within [`JITTER_TOLERANCE`] of the median step) and returns
/// the median step.
fn check_time(t: &[f64], rows: &[usize], column: usize) -> Result<f64, String> {
    let period = median_step(t);
    if period <= 0.0 {
        return Err(format!(
            "column {column} ({TIME}): the median time step is {period} s: time must increase"
        ));
    }
    for (k, w) in t.windows(2).enumerate() {
        let step = w[1] - w[0];
        if (step - period).abs() > JITTER_TOLERANCE * period {
            let what = if step > 1.5 * period {
                "a gap (missing samples)"
            } else {
                "jitter beyond the tolerance"
            };
            return Err(format!(
                "row {}, column {column} ({TIME}): {} is {step:e} s after the row before; the \
                 recording's step is {period:e} s and each step must be within {}% of it: {what}",
                rows[k + 1],
                w[1],
                JITTER_TOLERANCE * 100.0
            ));
        }
    }
    Ok(period)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(text: &str) -> Recording {
        Recording::parse("r.csv", text).unwrap()
    }
    fn err(text: &str) -> String {
        match Recording::parse("r.csv", text) {
            Err(HarnessError::Usage(m)) => m,
            other => panic!("expected a usage error, got {other:?}"),
        }
    }
    const GOOD: &str = "time_s,distance_m,h1_m,h2_m,h3_m,pitch_rad\n\
                        0,0,0.5,0.5,0.5,0\n0.001,0.02,0.5,0.501,0.5,1e-4\n0.002,0.04,0.5,0.5,0.5,0\n";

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
        let cases: &[(&str, &[&str])] = &[
            ("", &["r.csv: empty file", "time_s,distance_m,h1_m"]),
            (
                "\ntime_s,distance_m,h1_m,h2_m,h3_m\n",
                &["r.csv: empty file", "row 1"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,1,1,1\n\n0.001,0,1,1,1\n",
                &["row 3 is empty and row 4 has data"],
            ),
            (
                "time_s,h1_m,h2_m,h3_m\n0,1,1,1\n",
                &["row 1", "no column distance_m"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m,h2_m\n",
                &["row 1", "column 6 (h2_m) duplicates column 4"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m,h4_m\n",
                &["4 sensor columns", "allowed 3 or 5"],
            ),
            (
                "time_s,distance_m,h1_m,h3_m\n",
                &["column 4 (h3_m)", "without a gap"],
            ),
            ("time_s,distance_m,h1_m,h2_m,h3_m\n", &["0 data rows"]),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,0.5,x,0.5\n",
                &["row 2, column 4 (h2_m): \"x\" is not a number"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,0.5,0.5,NaN\n",
                &["row 2, column 5 (h3_m): NaN", "finite"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,0.5,0.5,inf\n",
                &["row 2, column 5 (h3_m): inf", "finite"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,0.5,0.5\n",
                &["row 2: 4 cells, the header (row 1) has 5"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,1,1,1,1\n0.001,0.9,1,1,1\n",
                &["row 3, column 2 (distance_m): 0.9 is less than the row before (1)"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,1,1,1\n0.001,0,1,1,1\n0.002,0,1,1,1\n\
                 0.004,0,1,1,1\n",
                &["row 5, column 1 (time_s)", "a gap"],
            ),
            (
                "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,1,1,1\n0.001,0,1,1,1\n0.002,0,1,1,1\n\
                 0.00315,0,1,1,1\n",
                &["row 5", "within 10% of it", "jitter"],
            ),
        ];
        for (text, needles) in cases {
            let m = err(text);
            assert!(!m.contains('\n'), "{m}");
            for n in *needles {
                assert!(m.contains(n), "{m:?} lacks {n:?}");
            }
        }
    }

    #[test]
    fn jitter_within_the_tolerance_is_accepted() {
        let r = ok(
            "time_s,distance_m,h1_m,h2_m,h3_m\n0,0,1,1,1\n0.00109,0,1,1,1\n\
                    0.002,0,1,1,1\n0.003,0,1,1,1\n",
        );
        assert!((r.period_s - 0.001).abs() < 1e-15, "{}", r.period_s);
    }
}
