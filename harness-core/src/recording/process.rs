//! A recording through firmware-core's [`Processor`], frame by frame, exactly as the vehicle
//! would: readings become counts with the configuration's resolutions
//! (`round(value / resolution)`, half away from zero, the model's own
//! [`fmu::model::sensors::counts`]; the odometer modulo 2^32,
//! [`fmu::model::sensors::wrapping_counts`]), sample k is frame k.

use super::format::{Info, Recording, Sample};
use crate::error::HarnessError;
use crate::processed::{indicator_output, STATUS};
use crate::processing::{firmware_config, Stage};
use firmware_core::frame::MAX_SENSORS;
use firmware_core::{status, Config, FilterVariant, Frame, Indicator, Output, Processor};
use fmu::model::sensors::{counts, wrapping_counts};
use fmu::model::Params;
use std::fmt::Write as _;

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
}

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
        }
    }

    /// The firmware configuration for `sensors` sensors `spacing_factor` spacings apart
    /// sampled as `info` says, checked by firmware-core ([`Config::validate`]).
    pub fn config(
        &self,
        info: &Info,
        sensors: usize,
        spacing_factor: f64,
    ) -> Result<Config, HarnessError> {
        let mut c = Config::for_sensors(
            sensors as u32,
            self.sensor_spacing_m * spacing_factor,
            info.period_s,
            self.sensor_resolution_m,
            self.pitch_resolution_rad,
            self.odometer_resolution_m,
            self.speed_max_m_s,
        );
        c.max_gap_frames = self.max_gap_frames;
        c.validate().map_err(|e| {
            HarnessError::Usage(format!(
                "{}: the firmware cannot process it: {} = {}: {} (sample rate from {}, \
                 spacing from --sensor-spacing, the rest from the firmware options)",
                info.source,
                e.field.name(),
                fmu::model::readable(e.value),
                e.allowed,
                super::format::TIME
            ))
        })?;
        Ok(c)
    }
}

/// The frames of a recording: sample k → frame k, the readings of the sensors in `slots`
/// (indices into the recording's sensors, front first) in counts of `config`'s resolutions.
/// Without a pitch column the pitch counts are 0.
pub fn frames(rec: &Recording, config: &Config, slots: &[usize]) -> Vec<Frame> {
    (0..rec.len())
        .map(|k| frame(&rec.sample(k), config, slots))
        .collect()
}

/// The frame of one sample: the readings of the sensors in `slots` in counts of `config`'s
/// resolutions, the sample's `seq`.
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

/// Every frame pushed through a fresh [`Processor`] of `config`.
pub fn run(config: &Config, frames: &[Frame]) -> Result<Vec<Output>, HarnessError> {
    let mut p = Processor::new(config)
        .map_err(|e| HarnessError::Usage(format!("the firmware configuration: {e}")))?;
    Ok(frames.iter().map(|f| p.push(f)).collect())
}

/// The indicators a recording has: the curvatures with 3 or 5 sensors (without a pitch
/// column only the one that does not use the pitch), the kurtosis with 5.
pub fn indicators(rec: &Recording) -> Vec<Indicator> {
    Indicator::ALL
        .into_iter()
        .filter(|&i| match i {
            Indicator::Curvature => true,
            Indicator::CurvatureNoPitch => rec.pitch_rad.is_some(),
            Indicator::Kurtosis => rec.sensors == 5,
        })
        .collect()
}

/// The recording's frames as firmware-core's frame log (the golden-vector format,
/// [`firmware_core::golden`]), the input the Cortex-M test image replays
/// (`cargo xtask qemu-recording`). The format holds no configuration: it is read with
/// `Config::five_sensor()` / `Config::three_sensor()`, so the recording's configuration (its
/// sample rate, `--sensor-spacing` and the firmware options) must be that one.
pub fn frame_log(rec: &Recording, options: &FirmwareOptions) -> Result<Vec<u8>, HarnessError> {
    let config = options.config(&rec.info(), rec.sensors, 1.0)?;
    let fixed = if rec.sensors == 3 {
        Config::three_sensor()
    } else {
        Config::five_sensor()
    };
    if config != fixed {
        // (the option or column that sets the field, ours, the log's)
        let fields = [
            (
                "--sensor-spacing",
                config.sensor_spacing_m,
                fixed.sensor_spacing_m,
            ),
            (
                "--sensor-resolution",
                config.sensor_resolution_m,
                fixed.sensor_resolution_m,
            ),
            (
                "--pitch-resolution",
                config.pitch_resolution_rad,
                fixed.pitch_resolution_rad,
            ),
            (
                "--odometer-resolution",
                config.odometer_resolution_m,
                fixed.odometer_resolution_m,
            ),
            ("--speed-max", config.speed_max_m_s, fixed.speed_max_m_s),
            (
                "--max-gap-frames",
                config.max_gap_frames as f64,
                fixed.max_gap_frames as f64,
            ),
            (
                "the sample rate of time_s, Hz",
                config.sample_rate_hz,
                fixed.sample_rate_hz,
            ),
        ];
        let differ: Vec<String> = fields
            .iter()
            .filter(|(_, a, b)| a != b)
            .map(|(name, a, b)| format!("{name} {a} (the log needs {b})"))
            .collect();
        return Err(HarnessError::Usage(format!(
            "{}: --frames: the frame log holds no configuration and is replayed with \
             firmware-core's {}-sensor default; this recording's differs: {}",
            rec.source,
            rec.sensors,
            if differ.is_empty() {
                "in a derived field".to_string()
            } else {
                differ.join(", ")
            }
        )));
    }
    let slots: Vec<usize> = (0..rec.sensors).collect();
    Ok(firmware_core::golden::encode(
        rec.sensors as u32,
        &frames(rec, &config, &slots),
    ))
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
    let config = options.config(&rec.info(), rec.sensors, 1.0)?;
    let slots: Vec<usize> = (0..rec.sensors).collect();
    let outputs = run(&config, &frames(rec, &config, &slots))?;
    Ok(Processed {
        config,
        filter,
        indicators: indicators(rec),
        outputs,
    })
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

/// `indicators.csv`: one row per frame (floats in their shortest round-trip form, `ryu`).
pub fn indicators_csv(rec: &Recording, p: &Processed) -> String {
    // At most 24 bytes a float (`-1.2345678901234567e-100,`), 12 for the status.
    let row = (2 + 2 * p.indicators.len()) * 24 + 12;
    let mut s = String::with_capacity((rec.len() + 1) * row);
    s.push_str(&indicators_header(&p.indicators));
    s.push('\n');
    let mut buf = ryu::Buffer::new();
    for (k, out) in p.outputs.iter().enumerate() {
        s.push_str(buf.format(rec.time_s[k]));
        s.push(',');
        s.push_str(buf.format(rec.distance_m[k]));
        for &i in &p.indicators {
            s.push(',');
            s.push_str(buf.format(out.raw_m(i)));
            s.push(',');
            s.push_str(buf.format(out.filtered_m(i, p.filter)));
        }
        let _ = writeln!(s, ",{}", out.status);
    }
    s
}

/// `summary.md`: the recording, the configuration, the status flags and each filtered
/// indicator's largest magnitude.
pub fn summary(rec: &Recording, p: &Processed) -> String {
    let n = rec.len();
    let mut s = format!("# {}\n\n", rec.source);
    let _ = writeln!(
        s,
        "{n} frames, {} sensors {} m apart, {:.1} Hz, {:.3} s, distance_m {:.3} to {:.3} m; \
         filter {}{}.\n",
        rec.sensors,
        p.config.sensor_spacing_m,
        1.0 / rec.period_s,
        rec.time_s[n - 1] - rec.time_s[0],
        rec.distance_m[0],
        rec.distance_m[n - 1],
        p.filter.name(),
        if rec.pitch_rad.is_some() {
            ""
        } else {
            "; no pitch_rad column (pitch 0, curvature_no_pitch not reported)"
        }
    );
    if !rec.ignored_columns.is_empty() {
        let _ = writeln!(s, "Ignored columns: {}.\n", rec.ignored_columns.join(", "));
    }
    s.push_str("| status flag | frames |\n|---|---|\n");
    for (name, bit) in [
        ("CURVATURE_VALID", status::CURVATURE_VALID),
        ("KURTOSIS_VALID", status::KURTOSIS_VALID),
        ("WARMING_UP", status::WARMING_UP),
        ("DROPPED", status::DROPPED),
        ("INVALID_INPUT", status::INVALID_INPUT),
        ("RESTARTED", status::RESTARTED),
        ("SATURATED", status::SATURATED),
    ] {
        let c = p.outputs.iter().filter(|o| o.status & bit != 0).count();
        let _ = writeln!(s, "| {name} | {c} |");
    }
    s.push_str("\n| indicator | valid frames | max abs filtered, um | at distance_m, m |\n");
    s.push_str("|---|---|---|---|\n");
    for &i in &p.indicators {
        let mut best = (0.0f64, f64::NAN);
        let mut valid = 0;
        for (k, o) in p.outputs.iter().enumerate() {
            if o.is_valid(i) {
                valid += 1;
                let v = o.filtered_m(i, p.filter).abs();
                if v > best.0 {
                    best = (v, rec.distance_m[k]);
                }
            }
        }
        let _ = writeln!(
            s,
            "| {} | {valid} | {:.3} | {:.3} |",
            i.name(),
            best.0 * 1e6,
            best.1
        );
    }
    s
}
