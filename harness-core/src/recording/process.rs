//! A recording through firmware-core's [`Processor`], frame by frame, exactly as the vehicle
//! would: readings become counts with the configuration's resolutions
//! (`round(value / resolution)`, half away from zero, the model's own
//! [`fmu::model::sensors::counts`]; the odometer modulo 2^32,
//! [`fmu::model::sensors::wrapping_counts`]), sample k is frame `seq` (a gap in the recording
//! is a run of dropped frames). [`Run`] does it one sample at a time, in constant memory.

use super::format::{rounded, Info, Recording, Sample, Stats, TIME};
use crate::error::{HarnessError, Message};
use crate::processed::{indicator_output, STATUS};
use crate::processing::{firmware_config, Stage};
use firmware_core::butterworth::coefficients::SAMPLE_RATE_HZ;
use firmware_core::frame::MAX_SENSORS;
use firmware_core::{status, Config, FilterVariant, Frame, Indicator, Output, Processor};
use fmu::model::sensors::{counts, wrapping_counts};
use fmu::model::{readable, Params};
use std::fmt::Write as _;

/// Largest relative difference between a recording's measured sample rate and the rate of
/// firmware-core's filter table (1000 Hz) that is processed as that rate: the firmware counts
/// frames, not seconds, so a logger clock this far off only stretches the time axis.
pub const RATE_TOLERANCE: f64 = 1e-3;

/// A filtered indicator counts for summary.md's largest value only from this many
/// consecutive valid frames on (the filter's start-up transient is over;
/// [`super::compare::FILTER_SETTLE_FRAMES`]).
pub const SETTLE_FRAMES: u64 = super::compare::FILTER_SETTLE_FRAMES as u64;

/// The frames the `recording` test image of `cargo xtask qemu-recording` holds: its log is at
/// most [`firmware_core::golden::RECORDING_IMAGE_LOG_BYTES`].
pub const RECORDING_IMAGE_FRAMES: usize = (firmware_core::golden::RECORDING_IMAGE_LOG_BYTES
    - firmware_core::golden::HEADER_BYTES)
    / firmware_core::golden::RECORD_BYTES;

/// The firmware options a recording is processed with (everything else is
/// [`Config::for_sensors`]'s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirmwareOptions {
    /// Distance between neighbouring sensors, m.
    pub sensor_spacing_m: f64,
    /// m per sensor count.
    pub sensor_resolution_m: f64,
    /// rad per pitch count.
    pub pitch_resolution_rad: f64,
    /// m per odometer count.
    pub odometer_resolution_m: f64,
    /// Highest speed, m/s (a larger odometer step restarts the buffers).
    pub speed_max_m_s: f64,
    /// Longest run of missing frames bridged by interpolation.
    pub max_gap_frames: u32,
    /// The recording's odometer calibration: `distance_m` times this is the travel the
    /// firmware counts (1: as recorded; [`ODOMETER_SCALE_RANGE`]).
    pub odometer_scale: f64,
}

/// The range of [`FirmwareOptions::odometer_scale`] (the simulated odometer's range).
pub const ODOMETER_SCALE_RANGE: [f64; 2] = super::ODOMETER_SCALE_RANGE;

impl FirmwareOptions {
    /// The defaults of the harness (the paper's resolutions, [`firmware_config`] of the
    /// default crossing) for sensors `sensor_spacing_m` apart.
    pub fn with_spacing(sensor_spacing_m: f64) -> FirmwareOptions {
        let c = firmware_config(&Params::default());
        FirmwareOptions {
            sensor_spacing_m,
            sensor_resolution_m: c.sensor_resolution_m,
            pitch_resolution_rad: c.pitch_resolution_rad,
            odometer_resolution_m: c.odometer_resolution_m,
            speed_max_m_s: c.speed_max_m_s,
            max_gap_frames: c.max_gap_frames,
            odometer_scale: 1.0,
        }
    }

    /// The firmware configuration for `sensors` sensors `spacing_factor` spacings apart
    /// sampled as `info` says, checked by firmware-core ([`Config::validate`]). A measured
    /// rate within [`RATE_TOLERANCE`] of the filter table's is processed as the table's rate.
    pub fn config(
        &self,
        info: &Info,
        sensors: usize,
        spacing_factor: f64,
    ) -> Result<Config, HarnessError> {
        check_rate(info)?;
        super::check_odometer_scale(self.odometer_scale).map_err(|m| {
            HarnessError::Input(
                Message::text_first(format!("{}: ", info.source))
                    .then_field("odometer_scale")
                    .text(format!(" {m}")),
            )
        })?;
        let mut c = Config::for_sensors(
            sensors as u32,
            self.sensor_spacing_m * spacing_factor,
            1.0 / SAMPLE_RATE_HZ,
            self.sensor_resolution_m,
            self.pitch_resolution_rad,
            self.odometer_resolution_m,
            self.speed_max_m_s,
        );
        c.max_gap_frames = self.max_gap_frames;
        c.validate().map_err(|e| {
            HarnessError::Input(
                Message::text_first(format!(
                    "{}: the firmware cannot process it: {} = {}: {} (spacing from ",
                    info.source,
                    e.field.name(),
                    fmu::model::readable(e.value),
                    e.allowed,
                ))
                .then_field("sensor_spacing")
                .text(", the rest from the firmware options)"),
            )
        })?;
        Ok(c)
    }
}

/// The recording's measured sample rate, Hz, if within [`RATE_TOLERANCE`] of the filter
/// table's [`SAMPLE_RATE_HZ`]; otherwise the error naming both.
pub fn check_rate(info: &Info) -> Result<f64, HarnessError> {
    let measured = 1.0 / info.period_s;
    if (measured / SAMPLE_RATE_HZ - 1.0).abs() <= RATE_TOLERANCE {
        return Ok(measured);
    }
    Err(HarnessError::Usage(format!(
        "{}: column {TIME}: the sample rate is {} Hz (a step of {} ms over the first rows); \
         firmware-core's filter is designed for {} Hz and accepts rates within ±{} % of it \
         ({} to {} Hz)",
        info.source,
        rounded(measured),
        rounded(info.period_s * 1e3),
        SAMPLE_RATE_HZ,
        RATE_TOLERANCE * 100.0,
        rounded(SAMPLE_RATE_HZ * (1.0 - RATE_TOLERANCE)),
        rounded(SAMPLE_RATE_HZ * (1.0 + RATE_TOLERANCE)),
    )))
}

/// Sample `s` as a frame: the readings of the sensors in `slots` (indices into the
/// recording's sensors, front first) in counts of `config`'s resolutions, frame number
/// `s.seq`. Without a pitch column the pitch counts are 0.
pub fn frame(s: &Sample, config: &Config, slots: &[usize]) -> Frame {
    let mut h_counts = [0; MAX_SENSORS];
    for (i, &k) in slots.iter().enumerate() {
        h_counts[i] = counts(s.h_m[k], config.sensor_resolution_m);
    }
    Frame {
        seq: s.seq,
        h_counts,
        pitch_counts: counts(s.pitch_rad, config.pitch_resolution_rad),
        odometer_counts: wrapping_counts(s.distance_m, config.odometer_resolution_m),
    }
}

/// The frames of a recording ([`frame`] of each sample).
pub fn frames(rec: &Recording, config: &Config, slots: &[usize]) -> Vec<Frame> {
    (0..rec.len())
        .map(|k| frame(&rec.sample(k), config, slots))
        .collect()
}

/// Every frame pushed through a fresh [`Processor`] of `config`.
pub fn run(config: &Config, frames: &[Frame]) -> Result<Vec<Output>, HarnessError> {
    let mut p = Processor::new(config)
        .map_err(|e| HarnessError::Usage(format!("the firmware configuration: {e}")))?;
    Ok(frames.iter().map(|f| p.push(f)).collect())
}

/// The indicators a recording has: the curvatures with 3 or 5 sensors (without a pitch
/// column only the one that does not use the pitch), the kurtosis with 5.
pub fn indicators(rec: &Recording) -> Vec<Indicator> {
    indicators_of(&rec.info())
}

/// [`indicators`] of a recording a reader reads ([`Indicator::available`]).
pub fn indicators_of(info: &Info) -> Vec<Indicator> {
    Indicator::ALL
        .into_iter()
        .filter(|i| i.available(info.sensors, info.pitch))
        .collect()
}

/// Refuses a frame log for a recording not processed with firmware-core's default
/// configuration for its sensor count (the log holds no configuration).
pub fn check_frame_log(info: &Info, options: &FirmwareOptions) -> Result<Config, HarnessError> {
    let config = options.config(info, info.sensors, 1.0)?;
    let fixed = if info.sensors == 3 {
        Config::three_sensor()
    } else {
        Config::five_sensor()
    };
    if config != fixed {
        // (the field that sets it, ours, the log's)
        let fields = [
            (
                "sensor_spacing",
                config.sensor_spacing_m,
                fixed.sensor_spacing_m,
            ),
            (
                "sensor_resolution",
                config.sensor_resolution_m,
                fixed.sensor_resolution_m,
            ),
            (
                "pitch_resolution",
                config.pitch_resolution_rad,
                fixed.pitch_resolution_rad,
            ),
            (
                "odometer_resolution",
                config.odometer_resolution_m,
                fixed.odometer_resolution_m,
            ),
            ("speed_max", config.speed_max_m_s, fixed.speed_max_m_s),
            (
                "max_gap_frames",
                config.max_gap_frames as f64,
                fixed.max_gap_frames as f64,
            ),
        ];
        let mut m = Message::text_first(format!("{}: ", info.source))
            .then_field("frames")
            .text(format!(
                ": the frame log holds no configuration and is replayed with firmware-core's \
                 {}-sensor default; this recording's differs: ",
                info.sensors
            ));
        let differ: Vec<_> = fields.iter().filter(|(_, a, b)| a != b).collect();
        if differ.is_empty() {
            m = m.text("in a derived field");
        }
        for (i, (name, a, b)) in differ.into_iter().enumerate() {
            if i > 0 {
                m = m.text(", ");
            }
            m = m.then_field(*name).text(format!(
                " {} (the log needs {})",
                rounded(*a),
                rounded(*b)
            ));
        }
        return Err(HarnessError::Input(m));
    }
    Ok(config)
}

/// A frame log being collected, refused beyond [`RECORDING_IMAGE_FRAMES`] frames.
pub struct FrameLog {
    sensors: usize,
    frames: Vec<Frame>,
}

impl FrameLog {
    /// An empty log of `info`'s recording, which must be processed with firmware-core's
    /// default configuration ([`check_frame_log`]).
    pub fn new(info: &Info, options: &FirmwareOptions) -> Result<FrameLog, HarnessError> {
        check_frame_log(info, options)?;
        Ok(FrameLog {
            sensors: info.sensors,
            frames: Vec::new(),
        })
    }

    /// Adds a frame; refuses the one beyond what the QEMU image holds.
    pub fn push(&mut self, source: &str, frame: Frame) -> Result<(), HarnessError> {
        if self.frames.len() == RECORDING_IMAGE_FRAMES {
            return Err(HarnessError::Input(
                Message::text_first(format!("{source}: "))
                    .then_field("frames")
                    .text(format!(
                        ": more than {RECORDING_IMAGE_FRAMES} frames ({} s at {} Hz): the \
                         recording test image of `{}` holds at most {} MiB of frame log; cut \
                         the recording",
                        RECORDING_IMAGE_FRAMES as f64 / SAMPLE_RATE_HZ,
                        SAMPLE_RATE_HZ,
                        crate::user_commands::QEMU_RECORDING,
                        firmware_core::golden::RECORDING_IMAGE_LOG_BYTES >> 20
                    )),
            ));
        }
        self.frames.push(frame);
        Ok(())
    }

    /// The log's bytes (the golden-vector format).
    pub fn encode(&self) -> Vec<u8> {
        firmware_core::golden::encode(self.sensors as u32, &self.frames)
    }
}

/// The recording's frames as firmware-core's frame log (the golden-vector format,
/// [`firmware_core::golden`]), the input the Cortex-M test image replays
/// (`cargo xtask qemu-recording`). The format holds no configuration: it is read with
/// `Config::five_sensor()` / `Config::three_sensor()`, so the recording's configuration (its
/// `--sensor-spacing` and the firmware options) must be that one; and it holds at most
/// [`RECORDING_IMAGE_FRAMES`] frames.
pub fn frame_log(rec: &Recording, options: &FirmwareOptions) -> Result<Vec<u8>, HarnessError> {
    let info = rec.info();
    let mut log = FrameLog::new(&info, options)?;
    let run = Run::new(&info, options, FilterVariant::Q31)?;
    for k in 0..rec.len() {
        log.push(&rec.source, run.frame(&rec.sample(k)))?;
    }
    Ok(log.encode())
}

/// A processed recording: the firmware's output for every frame.
#[derive(Clone, Debug)]
pub struct Processed {
    pub config: Config,
    pub filter: FilterVariant,
    pub indicators: Vec<Indicator>,
    pub outputs: Vec<Output>,
}

/// Processes `rec` with all its sensors (as the vehicle's firmware does).
pub fn process(
    rec: &Recording,
    options: &FirmwareOptions,
    filter: FilterVariant,
) -> Result<Processed, HarnessError> {
    let mut run = Run::new(&rec.info(), options, filter)?;
    let outputs = (0..rec.len()).map(|k| run.push(&rec.sample(k))).collect();
    Ok(Processed {
        config: run.config,
        filter,
        indicators: run.indicators,
        outputs,
    })
}

/// The status flags summary.md counts, with their names.
pub const STATUS_FLAGS: [(&str, u32); 7] = [
    ("CURVATURE_VALID", status::CURVATURE_VALID),
    ("KURTOSIS_VALID", status::KURTOSIS_VALID),
    ("WARMING_UP", status::WARMING_UP),
    ("DROPPED", status::DROPPED),
    ("INVALID_INPUT", status::INVALID_INPUT),
    ("RESTARTED", status::RESTARTED),
    ("SATURATED", status::SATURATED),
];

/// What summary.md says of one indicator, gathered frame by frame.
#[derive(Clone, Copy, Debug, Default)]
struct IndicatorTally {
    valid: u64,
    /// Consecutive valid frames up to the last one.
    run: u64,
    /// The largest |filtered| from the [`SETTLE_FRAMES`]th consecutive valid frame on and
    /// its distance_m.
    settled: Option<(f64, f64)>,
    /// The largest |filtered| of all valid frames and its distance_m.
    any: Option<(f64, f64)>,
}

/// What summary.md says, gathered frame by frame (constant memory).
#[derive(Clone, Debug)]
pub struct Tally {
    flags: [u64; STATUS_FLAGS.len()],
    indicators: Vec<(Indicator, IndicatorTally)>,
}

impl Tally {
    /// An empty tally of `indicators`.
    pub fn new(indicators: &[Indicator]) -> Tally {
        Tally {
            flags: [0; STATUS_FLAGS.len()],
            indicators: indicators
                .iter()
                .map(|&i| (i, IndicatorTally::default()))
                .collect(),
        }
    }

    /// Adds the output `o` of the frame of sample `s`.
    pub fn add(&mut self, s: &Sample, o: &Output, filter: FilterVariant) {
        for (n, (_, bit)) in self.flags.iter_mut().zip(STATUS_FLAGS) {
            *n += u64::from(o.status & bit != 0);
        }
        let restarted = o.status & status::RESTARTED != 0;
        for (i, t) in &mut self.indicators {
            if !o.is_valid(*i) || restarted {
                t.run = 0;
                if !o.is_valid(*i) {
                    continue;
                }
            }
            t.valid += 1;
            t.run += 1;
            let v = o.filtered_m(*i, filter).abs();
            let larger = |best: Option<(f64, f64)>| best.is_none_or(|(b, _)| v > b);
            if larger(t.any) {
                t.any = Some((v, s.distance_m));
            }
            if t.run >= SETTLE_FRAMES && larger(t.settled) {
                t.settled = Some((v, s.distance_m));
            }
        }
    }
}

/// One recording through a [`Processor`], one sample at a time: the frames, the outputs and
/// the [`Tally`] for summary.md.
pub struct Run {
    pub config: Config,
    pub filter: FilterVariant,
    pub indicators: Vec<Indicator>,
    processor: Processor,
    slots: Vec<usize>,
    odometer_scale: f64,
    tally: Tally,
}

impl Run {
    /// A fresh processor for `info`'s recording with all its sensors.
    pub fn new(
        info: &Info,
        options: &FirmwareOptions,
        filter: FilterVariant,
    ) -> Result<Run, HarnessError> {
        let config = options.config(info, info.sensors, 1.0)?;
        let processor = Processor::new(&config)
            .map_err(|e| HarnessError::Usage(format!("the firmware configuration: {e}")))?;
        let indicators = indicators_of(info);
        Ok(Run {
            config,
            filter,
            tally: Tally::new(&indicators),
            indicators,
            processor,
            slots: (0..info.sensors).collect(),
            odometer_scale: options.odometer_scale,
        })
    }

    /// The frame of `s` (its distance times [`FirmwareOptions::odometer_scale`]).
    pub fn frame(&self, s: &Sample) -> Frame {
        let scaled = Sample {
            distance_m: s.distance_m * self.odometer_scale,
            ..*s
        };
        frame(&scaled, &self.config, &self.slots)
    }

    /// Pushes the frame of `s`; returns the firmware's output.
    pub fn push(&mut self, s: &Sample) -> Output {
        let f = self.frame(s);
        self.push_frame(s, &f)
    }

    /// Pushes `f`, the frame of `s`.
    pub fn push_frame(&mut self, s: &Sample, f: &Frame) -> Output {
        let o = self.processor.push(f);
        self.tally.add(s, &o, self.filter);
        o
    }

    /// `summary.md` of what has been pushed: `info` and the reader's `stats`.
    pub fn summary(&self, info: &Info, stats: &Stats) -> String {
        render_summary(info, stats, &self.config, self.filter, &self.tally)
    }
}

/// The columns of `indicators.csv`: `time_s`, `distance_m`, `<indicator>_raw`,
/// `<indicator>_filtered` (TsdProcessor.fmu's names) for each indicator, `status`.
pub fn indicators_header(indicators: &[Indicator]) -> String {
    let mut s = format!("{},{}", super::format::TIME, super::format::DISTANCE);
    for &i in indicators {
        for stage in [Stage::Raw, Stage::Filtered] {
            s.push(',');
            s.push_str(indicator_output(i, stage));
        }
    }
    s.push(',');
    s.push_str(STATUS);
    s
}

/// Appends the `indicators.csv` row of sample `s` and its output `out` to `line`.
pub fn indicators_row(
    line: &mut String,
    s: &Sample,
    out: &Output,
    indicators: &[Indicator],
    filter: FilterVariant,
) {
    let mut buf = ryu::Buffer::new();
    line.push_str(buf.format(s.time_s));
    line.push(',');
    line.push_str(buf.format(s.distance_m));
    for &i in indicators {
        line.push(',');
        line.push_str(buf.format(out.raw_m(i)));
        line.push(',');
        line.push_str(buf.format(out.filtered_m(i, filter)));
    }
    let _ = writeln!(line, ",{}", out.status);
}

/// `indicators.csv`: one row per frame (floats in their shortest round-trip form, `ryu`).
pub fn indicators_csv(rec: &Recording, p: &Processed) -> String {
    // At most 24 bytes a float (`-1.2345678901234567e-100,`), 12 for the status.
    let row = (2 + 2 * p.indicators.len()) * 24 + 12;
    let mut s = String::with_capacity((rec.len() + 1) * row);
    s.push_str(&indicators_header(&p.indicators));
    s.push('\n');
    for (k, out) in p.outputs.iter().enumerate() {
        indicators_row(&mut s, &rec.sample(k), out, &p.indicators, p.filter);
    }
    s
}

/// `summary.md`: the recording, the configuration, the status flags and each filtered
/// indicator's largest magnitude once the filter has settled.
pub fn summary(rec: &Recording, p: &Processed) -> String {
    let mut tally = Tally::new(&p.indicators);
    let mut stats = Stats::default();
    for (k, o) in p.outputs.iter().enumerate() {
        let s = rec.sample(k);
        tally.add(&s, o, p.filter);
        stats.samples += 1;
        stats.first = stats.first.or(Some(s));
        stats.last = Some(s);
        if k > 0 {
            let missing = u64::from(s.seq - rec.seq[k - 1] - 1);
            stats.dropped_frames += missing;
            stats.gaps += u64::from(missing > 0);
        }
    }
    render_summary(&rec.info(), &stats, &p.config, p.filter, &tally)
}

fn render_summary(
    info: &Info,
    stats: &Stats,
    config: &Config,
    filter: FilterVariant,
    tally: &Tally,
) -> String {
    let mut s = format!("# {}\n\n", info.source);
    let (first, last) = match (stats.first, stats.last) {
        (Some(a), Some(b)) => (a, b),
        _ => return s + "No samples.\n",
    };
    let _ = writeln!(
        s,
        "{} samples ({} frames), {} sensors {} m apart, {:.3} s, distance_m {:.3} to {:.3} m; \
         filter {}{}.\n",
        stats.samples,
        u64::from(last.seq - first.seq) + 1,
        info.sensors,
        config.sensor_spacing_m,
        last.time_s - first.time_s,
        first.distance_m,
        last.distance_m,
        filter.name(),
        if info.pitch {
            ""
        } else {
            "; no pitch_rad column (pitch 0, curvature_no_pitch not reported)"
        }
    );
    let measured = stats.period_s().map_or(1.0 / info.period_s, |p| 1.0 / p);
    let _ = writeln!(
        s,
        "Sample rate: {} Hz measured over the whole file ({} Hz over the first rows), within \
         ±{} % of the filter table's {} Hz, so processed as {} Hz: the firmware counts \
         frames, not seconds.\n",
        rounded(measured),
        rounded(1.0 / info.period_s),
        RATE_TOLERANCE * 100.0,
        SAMPLE_RATE_HZ,
        config.sample_rate_hz
    );
    if stats.gaps > 0 {
        let _ = writeln!(
            s,
            "Gaps: {} with {} missing samples in all, each at most {} (the firmware's \
             max_gap_frames); the firmware sees them as dropped frames.\n",
            stats.gaps, stats.dropped_frames, config.max_gap_frames
        );
    }
    if let Some(o) = info.odometer {
        let _ = writeln!(
            s,
            "Odometer: distance_m in steps of {} m; smoothed by a linear fit against the frame \
             number over {} samples on either side.\n",
            readable(o.resolution_m),
            o.half_window
        );
    }
    if !info.ignored_columns.is_empty() {
        let _ = writeln!(s, "Ignored columns: {}.\n", info.ignored_columns.join(", "));
    }
    s.push_str("| status flag | frames |\n|---|---|\n");
    for ((name, _), n) in STATUS_FLAGS.iter().zip(tally.flags) {
        let _ = writeln!(s, "| {name} | {n} |");
    }
    s.push_str(
        "\nRESTARTED marks a frame on which the firmware's buffers start again; the first \
         frame always does (there is nothing before it), so 1 means no restart after it.\n",
    );
    let _ = writeln!(
        s,
        "\n| indicator | valid frames | max abs filtered after settling, µm | at distance_m, \
         m |\n|---|---|---|---|"
    );
    for (i, t) in &tally.indicators {
        let (v, at) = match t.settled {
            Some((v, at)) => (format!("{:.3}", v * 1e6), format!("{at:.3}")),
            None => ("–".into(), "–".into()),
        };
        let _ = writeln!(s, "| {} | {} | {v} | {at} |", i.name(), t.valid);
    }
    let _ = writeln!(
        s,
        "\nAfter settling: from the {SETTLE_FRAMES}th consecutive valid frame of an indicator \
         on (a restart starts the count again), so the filter's start-up transient is not \
         reported as the largest value. A largest value is not where a bridge is damaged: \
         on a bridge the indicators are largest where an axle drives onto or off the span \
         (for the paper's TSD the kurtosis peaks as the rear axle, 4 m behind sensor 1, \
         enters); a damage is what differs from healthy crossings of the same bridge \
         (`tsd compare`)."
    );
    for (i, t) in &tally.indicators {
        if let (Some((a, at)), Some((b, _))) = (t.any, t.settled) {
            if a > b {
                let _ = writeln!(
                    s,
                    "{}: {:.3} µm at distance_m {at:.3} m during settling.",
                    i.name(),
                    a * 1e6
                );
            }
        }
    }
    s
}
