//! [`Reader`]: a recording read in one streaming pass: the header, the measured period, each
//! row's cells and time checked, the coarse odometer smoothed over a sliding window.

use super::*;

/// A row as read, before its time is checked.
#[derive(Clone, Copy, Debug)]
struct Raw {
    row: usize,
    time_s: f64,
    distance_m: f64,
    h_m: [f64; MAX_SENSORS],
    pitch_rad: f64,
}

/// The streaming reader of a recording: the header and [`LOOKAHEAD_ROWS`] rows when made,
/// then one sample per [`Iterator::next`]. Its memory does not depend on the file's length
/// (the bound: the module's documentation). After an error it yields nothing more.
pub struct Reader<R> {
    input: R,
    info: Info,
    names: Vec<String>,
    cols: Columns,
    delimiter: u8,
    decimal_comma: bool,
    max_gap_frames: u32,
    /// Rows read (the header is row 1).
    row: usize,
    blank: Option<usize>,
    line: Vec<u8>,
    cells: Vec<f64>,
    scratch: String,
    ahead: VecDeque<Raw>,
    previous_distance: Option<f64>,
    /// Time and sequence number of the last sample timed.
    previous: Option<(f64, u32)>,
    /// The smoothing window: samples timed, `centre` the next to yield.
    window: VecDeque<Sample>,
    centre: usize,
    eof: bool,
    failed: bool,
    stats: Stats,
}

impl Reader<std::io::BufReader<std::fs::File>> {
    /// A reader of the file `path` (named by its path in errors).
    pub fn open(path: &Path) -> Result<Self, HarnessError> {
        let file = std::fs::File::open(path)
            .map_err(|e| HarnessError::Usage(format!("{}: cannot read: {e}", path.display())))?;
        Reader::new(
            &path.display().to_string(),
            std::io::BufReader::with_capacity(1 << 16, file),
        )
    }
}

impl<R: BufRead> Reader<R> {
    /// Reads the header and the rows that fix the sample period; `source` names the input in
    /// errors. Accepts gaps up to [`default_max_gap_frames`] missing samples.
    pub fn new(source: &str, input: R) -> Result<Self, HarnessError> {
        let mut r = Reader {
            input,
            info: Info {
                source: source.to_string(),
                sensors: 0,
                pitch: false,
                period_s: 0.0,
                ignored_columns: Vec::new(),
                odometer: None,
            },
            names: Vec::new(),
            cols: Columns::default(),
            delimiter: b',',
            decimal_comma: false,
            max_gap_frames: default_max_gap_frames(),
            row: 0,
            blank: None,
            line: Vec::new(),
            cells: Vec::new(),
            scratch: String::new(),
            ahead: VecDeque::with_capacity(LOOKAHEAD_ROWS),
            previous_distance: None,
            previous: None,
            window: VecDeque::new(),
            centre: 0,
            eof: false,
            failed: false,
            stats: Stats::default(),
        };
        r.start().map_err(|m| r.bad(m))?;
        Ok(r)
    }

    /// Accept gaps of up to `n` missing samples in a row (the firmware's `max_gap_frames`).
    pub fn max_gap_frames(mut self, n: u32) -> Self {
        self.max_gap_frames = n;
        self
    }

    /// What the header and the first rows say.
    pub fn info(&self) -> &Info {
        &self.info
    }

    /// What has been yielded so far.
    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    /// The bytes the reader's buffers hold (their capacities), bounded as the module's
    /// documentation says.
    pub fn buffer_bytes(&self) -> usize {
        self.line.capacity()
            + self.scratch.capacity()
            + self.cells.capacity() * std::mem::size_of::<f64>()
            + self.ahead.capacity() * std::mem::size_of::<Raw>()
            + self.window.capacity() * std::mem::size_of::<Sample>()
            + self.names.iter().map(String::capacity).sum::<usize>()
            + self.names.capacity() * std::mem::size_of::<String>()
    }

    fn bad(&self, msg: impl Into<Message>) -> HarnessError {
        HarnessError::input(Message::text_first(format!("{}: ", self.info.source)).then(msg.into()))
    }

    /// The next line without its end (`\n`, `\r\n`); false at the end of the input.
    fn next_line(&mut self) -> Result<bool, String> {
        self.line.clear();
        let n = <&mut R as std::io::Read>::take(&mut self.input, MAX_ROW_BYTES as u64 + 2)
            .read_until(b'\n', &mut self.line)
            .map_err(|e| format!("cannot read: {e}"))?;
        if n == 0 {
            return Ok(false);
        }
        self.row += 1;
        if self.line.last() == Some(&b'\n') {
            self.line.pop();
        }
        if self.line.last() == Some(&b'\r') {
            self.line.pop();
        }
        if self.line.len() > MAX_ROW_BYTES {
            return Err(format!(
                "row {}: longer than {MAX_ROW_BYTES} bytes: not a recording's row",
                self.row
            ));
        }
        Ok(true)
    }

    fn start(&mut self) -> Result<(), String> {
        let expected = format!("expected a header row {}", header_pattern());
        if !self.next_line()? || self.line.iter().all(u8::is_ascii_whitespace) {
            return Err(format!("empty file: {expected} in row 1"));
        }
        let mut header = &self.line[..];
        if let Some(rest) = header.strip_prefix(b"\xEF\xBB\xBF") {
            header = rest;
        }
        let header = std::str::from_utf8(header)
            .map_err(|_| format!("row 1: not UTF-8 text: {expected}"))?;
        let count = |c: char| header.matches(c).count();
        self.delimiter = [b';', b'\t']
            .into_iter()
            .filter(|&d| count(d as char) > count(','))
            .max_by_key(|&d| count(d as char))
            .unwrap_or(b',');
        self.decimal_comma = self.delimiter != b',';
        self.names = header
            .split(self.delimiter as char)
            .map(|n| unquote(n.trim()).trim().to_string())
            .collect();
        self.cols = Columns::find(&self.names).map_err(|m| format!("row 1: {m}"))?;
        self.info.sensors = self.cols.sensors.len();
        self.info.pitch = self.cols.pitch.is_some();
        self.info.ignored_columns = self
            .cols
            .ignored
            .iter()
            .map(|&c| self.names[c].clone())
            .collect();
        self.cells = vec![0.0; self.names.len()];
        while self.ahead.len() < LOOKAHEAD_ROWS {
            match self.read_raw()? {
                Some(raw) => self.ahead.push_back(raw),
                None => break,
            }
        }
        if self.ahead.len() < 2 {
            return Err(format!(
                "{} data rows: a recording needs at least 2 (and enough travel for the time \
                 shift)",
                self.ahead.len()
            ));
        }
        self.info.period_s = self.measure_period()?;
        self.info.odometer = self.find_coarse_odometer();
        let h = self.half_window();
        self.window = VecDeque::with_capacity(2 * h + 2);
        Ok(())
    }

    /// The median step of the rows read ahead, refined to their time over the whole periods
    /// they span.
    fn measure_period(&self) -> Result<f64, String> {
        let t: Vec<f64> = self.ahead.iter().map(|r| r.time_s).collect();
        let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        if median <= 0.0 {
            return Err(format!(
                "column {} ({TIME}): the median step of rows 2 to {} is {} s: time must increase",
                self.cols.time + 1,
                self.ahead.back().map_or(0, |r| r.row),
                rounded(median)
            ));
        }
        // The steps within the jitter tolerance of whole periods, over those periods.
        let (mut time, mut periods) = (0.0, 0.0);
        for w in t.windows(2) {
            let n = (w[1] - w[0]) / median;
            if n.round() >= 1.0 && (n - n.round()).abs() <= JITTER_TOLERANCE {
                time += w[1] - w[0];
                periods += n.round();
            }
        }
        let period = time / periods;
        Ok(if period.is_finite() && period > 0.0 {
            period
        } else {
            median
        })
    }

    fn find_coarse_odometer(&self) -> Option<CoarseOdometer> {
        let d0 = self.ahead.front()?.distance_m;
        let first = self.ahead.front()?.time_s;
        let last = self.ahead.back()?;
        let travel = last.distance_m - d0;
        let frames = ((last.time_s - first) / self.info.period_s).round();
        let q = ODOMETER_STEPS_M.into_iter().find(|&q| {
            self.ahead.len() >= ODOMETER_MIN_ROWS
                && travel >= ODOMETER_MIN_STEPS * q
                && self.ahead.iter().all(|r| {
                    let n = (r.distance_m - d0) / q;
                    (n - n.round()).abs() <= 1e-6
                })
        })?;
        // Equal steps (a constant speed that is a whole number of steps per sample) are exact:
        // nothing to smooth.
        let step = |r: (&Raw, &Raw)| ((r.1.distance_m - r.0.distance_m) / q).round();
        let mut steps = self.ahead.iter().zip(self.ahead.iter().skip(1)).map(step);
        let first_step = steps.next()?;
        if steps.all(|s| s == first_step) {
            return None;
        }
        let per_frame = travel / frames.max(1.0);
        let half = (SMOOTHING_TRAVEL_M / per_frame).ceil();
        Some(CoarseOdometer {
            resolution_m: q,
            half_window: if half.is_finite() {
                (half as usize).clamp(1, MAX_SMOOTHING_HALF_WINDOW)
            } else {
                MAX_SMOOTHING_HALF_WINDOW
            },
        })
    }

    fn half_window(&self) -> usize {
        self.info.odometer.map_or(0, |o| o.half_window)
    }

    /// The next data row, parsed and checked, without its time check.
    fn read_raw(&mut self) -> Result<Option<Raw>, String> {
        loop {
            if !self.next_line()? {
                return Ok(None);
            }
            if self.line.iter().all(u8::is_ascii_whitespace) {
                self.blank = self.blank.or(Some(self.row));
                continue;
            }
            if let Some(b) = self.blank {
                return Err(format!(
                    "row {b} is empty and row {} has data: only the end of the file may have \
                     empty rows (frame k is row k + 2)",
                    self.row
                ));
            }
            break;
        }
        let row = self.row;
        let ncols = self.names.len();
        let mut n = 0;
        for (c, cell) in self.line.split(|&b| b == self.delimiter).enumerate() {
            n = c + 1;
            if c >= ncols || self.cols.ignored.contains(&c) {
                continue;
            }
            let v = number(cell, self.decimal_comma, &mut self.scratch).ok_or_else(|| {
                let shown: String = String::from_utf8_lossy(cell).chars().take(40).collect();
                format!(
                    "row {row}, column {} ({}): {:?} is not a number",
                    c + 1,
                    self.names[c],
                    shown.trim()
                )
            })?;
            if !v.is_finite() {
                return Err(format!(
                    "row {row}, column {} ({}): {} is not allowed: values must be finite",
                    c + 1,
                    self.names[c],
                    String::from_utf8_lossy(cell).trim()
                ));
            }
            self.cells[c] = v;
        }
        if n != ncols {
            return Err(format!(
                "row {row}: {n} cells, the header (row 1) has {ncols}{}",
                if n == 1 && ncols > 1 {
                    format!(" (the header's delimiter is {:?})", self.delimiter as char)
                } else {
                    String::new()
                }
            ));
        }
        let distance = self.cells[self.cols.distance];
        if let Some(previous) = self.previous_distance {
            if distance < previous {
                return Err(format!(
                    "row {row}, column {} ({DISTANCE}): {} is less than the row before ({}): \
                     the odometer must not decrease",
                    self.cols.distance + 1,
                    readable(distance),
                    readable(previous)
                ));
            }
        }
        self.previous_distance = Some(distance);
        let mut h_m = [0.0; MAX_SENSORS];
        for (k, &c) in self.cols.sensors.iter().enumerate() {
            h_m[k] = self.cells[c];
        }
        Ok(Some(Raw {
            row,
            time_s: self.cells[self.cols.time],
            distance_m: distance,
            h_m,
            pitch_rad: self.cols.pitch.map_or(0.0, |c| self.cells[c]),
        }))
    }

    /// The next row with its time checked and its frame number.
    fn timed(&mut self) -> Result<Option<Sample>, Message> {
        let raw = match self.ahead.pop_front() {
            Some(r) => r,
            None => match self.read_raw()? {
                Some(r) => r,
                None => return Ok(None),
            },
        };
        let seq = match self.previous {
            None => 0,
            Some((t, seq)) => {
                let period = self.info.period_s;
                let step = raw.time_s - t;
                let periods = step / period;
                let k = periods.round();
                let column = self.cols.time + 1;
                let at = || {
                    format!(
                        "row {}, column {column} ({TIME}): {} is {} ms after the row before",
                        raw.row,
                        time_text(raw.time_s),
                        rounded(step * 1e3)
                    )
                };
                if step <= 0.0 {
                    return Err(Message::from(format!(
                        "row {}, column {column} ({TIME}): {} is not after the row before ({}): \
                         time must increase",
                        raw.row,
                        time_text(raw.time_s),
                        time_text(t)
                    )));
                }
                if k < 1.0 || (periods - k).abs() > JITTER_TOLERANCE {
                    return Err(Message::from(format!(
                        "{}, {} sample periods of {} ms: each step must be within {} periods \
                         of a whole number of periods (jitter beyond the tolerance)",
                        at(),
                        rounded(periods),
                        rounded(period * 1e3),
                        JITTER_TOLERANCE
                    )));
                }
                let missing = k - 1.0;
                if missing > f64::from(self.max_gap_frames) {
                    return Err(Message::text_first(format!(
                        "{}: a gap of {} missing samples at {} ms; the firmware bridges at most ",
                        at(),
                        missing,
                        rounded(period * 1e3),
                    ))
                    .then_field("max_gap_frames")
                    .text(format!(" {} in a row", self.max_gap_frames)));
                }
                let next = f64::from(seq) + k;
                if next > f64::from(u32::MAX) {
                    return Err(Message::from(format!(
                        "{}: frame {next} is beyond the firmware's 32-bit frame numbers",
                        at()
                    )));
                }
                if k > 1.0 {
                    self.stats.gaps += 1;
                    self.stats.dropped_frames += missing as u64;
                }
                next as u32
            }
        };
        self.previous = Some((raw.time_s, seq));
        Ok(Some(Sample {
            seq,
            time_s: raw.time_s,
            distance_m: raw.distance_m,
            h_m: raw.h_m,
            pitch_rad: raw.pitch_rad,
        }))
    }

    /// The sample at the window's centre, its distance smoothed if the odometer is coarse.
    fn emit(&mut self) -> Sample {
        let h = self.half_window();
        let mut s = self.window[self.centre];
        if h > 0 {
            // A least-squares line through (seq - seq_c, d - d_c), evaluated at 0.
            let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
            let n = self.window.len() as f64;
            for w in &self.window {
                let x = f64::from(w.seq) - f64::from(s.seq);
                let y = w.distance_m - s.distance_m;
                sx += x;
                sy += y;
                sxx += x * x;
                sxy += x * y;
            }
            let var = sxx - sx * sx / n;
            let fit = if var > 0.0 {
                let slope = (sxy - sx * sy / n) / var;
                sy / n - slope * sx / n
            } else {
                sy / n
            };
            s.distance_m += fit;
            if let Some(last) = self.stats.last {
                s.distance_m = s.distance_m.max(last.distance_m);
            }
        }
        self.stats.samples += 1;
        self.stats.first = self.stats.first.or(Some(s));
        self.stats.last = Some(s);
        self.centre += 1;
        while self.centre > h {
            self.window.pop_front();
            self.centre -= 1;
        }
        s
    }
}

impl<R: BufRead> Iterator for Reader<R> {
    type Item = Result<Sample, HarnessError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        let h = self.half_window();
        loop {
            if self.centre < self.window.len() && (self.eof || self.window.len() > self.centre + h)
            {
                return Some(Ok(self.emit()));
            }
            if self.eof {
                return None;
            }
            match self.timed() {
                Ok(Some(s)) => self.window.push_back(s),
                Ok(None) => self.eof = true,
                Err(m) => {
                    self.failed = true;
                    return Some(Err(self.bad(m)));
                }
            }
        }
    }
}

/// `s` without one pair of enclosing double quotes.
fn unquote(s: &str) -> &str {
    s.strip_prefix('"')
        .and_then(|r| r.strip_suffix('"'))
        .unwrap_or(s)
}

/// The number in `cell` (trimmed, unquoted; with `decimal_comma` a `,` is the decimal point).
fn number(cell: &[u8], decimal_comma: bool, scratch: &mut String) -> Option<f64> {
    let text = std::str::from_utf8(cell).ok()?.trim();
    let text = unquote(text).trim();
    if decimal_comma && text.contains(',') {
        scratch.clear();
        scratch.extend(text.chars().map(|c| if c == ',' { '.' } else { c }));
        return scratch.parse().ok();
    }
    text.parse().ok()
}
