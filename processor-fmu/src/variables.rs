//! The FMU's variable table, the one source of names, types, causalities, units, ranges,
//! descriptions and start values (from [`Parameters::default`]). Value reference = row index.
//!
//! - Parameters (fixed): every firmware-core [`Config`](firmware_core::Config) field under its Rust name
//!   ([`ConfigField::name`]), ranges from [`ConfigField::bounds`] (declared `min`/`max`,
//!   checked by fmi2Set*; cross-field validity, [`Config::validate`](firmware_core::Config::validate), at
//!   fmi2ExitInitializationMode). `sensor_count` and `max_gap_frames` are Integers,
//!   `shift_mode` a String (`distance` | `fixed_frames`), the others Reals. Then `filter`
//!   (String `q31` | `f32`) and `indicators` (String, comma-separated indicator names).
//! - Inputs (Integer, discrete): `h1_counts` .. `h5_counts`, `pitch_counts`,
//!   `odometer_counts`: the bridge FMU's Integer outputs, name for name.
//! - Outputs (discrete): per indicator `<name>_raw` and `<name>_filtered` (Real, m;
//!   [`Indicator::raw_name`] / [`Indicator::filtered_name`]), `status` (Integer, the
//!   [`status`] bits), `frame_count` (Integer), `travelled` (Real, m); and the constant
//!   `filter_group_delay` (Real, s).

use crate::parameters::{ParamError, Parameters};
use crate::run::Run;
use firmware_core::config::Bounds;
use firmware_core::{butterworth, status, ConfigField, Indicator, Output};
use fmi2::description::BaseType;
use std::sync::OnceLock;

/// What a variable is to an importer: its FMI causality and the variability that goes with it
/// here ([`crate::fmi::scalar_variables`] maps each to the layer's `Causality`, `Variability`
/// and `Initial`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VariableKind {
    /// `parameter`, `fixed`.
    Parameter,
    /// `input`, `discrete`.
    Input,
    /// `output`, `discrete` (changes only at communication points).
    Output,
    /// `output`, `constant` (`initial="exact"`, the value is the start value).
    ConstantOutput,
}

/// What an output reads: the run's last output and frame count, and the parameters.
pub struct OutputView<'a> {
    /// The last frame's output (all 0 before the first step).
    pub output: &'a Output,
    /// Frames pushed so far.
    pub frames: u32,
    /// The parameters.
    pub params: &'a Parameters,
}

/// How a variable is read and written.
#[derive(Clone, Copy)]
pub enum Access {
    /// A Real [`Config`](firmware_core::Config) field.
    RealField(ConfigField),
    /// A u32 [`Config`](firmware_core::Config) field as an Integer.
    IntField(ConfigField),
    /// A String parameter.
    Text {
        /// Current text.
        get: fn(&Parameters) -> String,
        /// Parses and stores.
        set: fn(&mut Parameters, &str) -> Result<(), ParamError>,
    },
    /// Input slot (index into [`crate::run::Inputs`]).
    Input(usize),
    /// A Real output.
    RealOutput(fn(&OutputView) -> f64),
    /// An Integer output.
    IntOutput(fn(&OutputView) -> i32),
    /// A constant Real output.
    Constant(fn() -> f64),
}

/// One row.
#[derive(Clone, Copy)]
pub struct Variable {
    /// Name.
    pub name: &'static str,
    /// Unit, one of [`UNITS`] (Reals only).
    pub unit: Option<&'static str>,
    /// Description (the allowed values are appended by [`Variable::full_description`]).
    pub description: &'static str,
    /// Read / write.
    pub access: Access,
}

/// Units the table uses: (name, SI exponents as written in the XML).
pub const UNITS: &[(&str, &str)] = &[
    ("m", r#"m="1""#),
    ("s", r#"s="1""#),
    ("rad", r#"rad="1""#),
    ("Hz", r#"s="-1""#),
    ("m/s", r#"m="1" s="-1""#),
];

impl Variable {
    /// Base type (Real, Integer or String).
    pub fn var_type(&self) -> BaseType {
        match self.access {
            Access::RealField(_) | Access::RealOutput(_) | Access::Constant(_) => BaseType::Real,
            Access::IntField(_) | Access::Input(_) | Access::IntOutput(_) => BaseType::Integer,
            Access::Text { .. } => BaseType::String,
        }
    }

    /// Parameter, input, output or constant output.
    pub fn kind(&self) -> VariableKind {
        match self.access {
            Access::RealField(_) | Access::IntField(_) | Access::Text { .. } => {
                VariableKind::Parameter
            }
            Access::Input(_) => VariableKind::Input,
            Access::RealOutput(_) | Access::IntOutput(_) => VariableKind::Output,
            Access::Constant(_) => VariableKind::ConstantOutput,
        }
    }

    /// The single-value range of a numeric parameter (declared `min` / `max`).
    pub fn bounds(&self) -> Option<Bounds> {
        match self.access {
            Access::RealField(f) | Access::IntField(f) => Some(f.bounds()),
            _ => None,
        }
    }

    /// The description with the allowed values appended.
    pub fn full_description(&self) -> String {
        match self.bounds() {
            Some(_) => format!("{}. Allowed: {}.", self.description, self.allowed()),
            None => self.description.to_string(),
        }
    }

    /// The allowed values of a numeric parameter, as error messages give them.
    pub fn allowed(&self) -> String {
        match (self.access, self.bounds()) {
            (Access::IntField(ConfigField::SensorCount), _) => "must be 3 or 5".into(),
            (_, Some(b)) if b.min == b.max => {
                format!("must be {}{}", b.min, unit_suffix(self.unit))
            }
            (_, Some(b)) => format!(
                "must be in [{}, {}]{}",
                b.min,
                b.max,
                unit_suffix(self.unit)
            ),
            _ => String::new(),
        }
    }

    /// Checks a value of a numeric parameter on its own (finite, inside [`Variable::bounds`],
    /// `sensor_count` 3 or 5); the error names the variable and range.
    pub fn check(&self, v: f64) -> Result<(), ParamError> {
        let ok = match (self.access, self.bounds()) {
            (Access::IntField(ConfigField::SensorCount), _) => v == 3.0 || v == 5.0,
            (_, Some(b)) => v >= b.min && v <= b.max, // NaN fails
            _ => v.is_finite(),
        };
        if ok {
            Ok(())
        } else {
            Err(ParamError {
                name: self.name,
                value: format!("{v}"),
                allowed: self.allowed(),
            })
        }
    }

    /// The start value as written in the XML (`None` for discrete outputs).
    pub fn start(&self) -> Option<String> {
        let p = Parameters::default();
        match self.access {
            Access::RealField(f) => Some(format!("{}", p.config.field_value(f))),
            Access::IntField(f) => Some(format!("{}", p.config.field_value(f) as i32)),
            Access::Text { get, .. } => Some(get(&p)),
            Access::Input(_) => Some("0".into()),
            Access::Constant(value) => Some(format!("{}", value())),
            Access::RealOutput(_) | Access::IntOutput(_) => None,
        }
    }
}

fn unit_suffix(unit: Option<&str>) -> String {
    unit.map_or(String::new(), |u| format!(" {u}"))
}

/// Unit and description of a [`Config`](firmware_core::Config) field.
fn field_text(f: ConfigField) -> (Option<&'static str>, &'static str) {
    use ConfigField as F;
    match f {
        F::SensorCount => (None, "Number of sensors: 3 (A, B, C; curvature) or 5 (A..E; curvature on A, B, C and kurtosis); h4_counts, h5_counts are ignored with 3"),
        F::SensorSpacing => (Some("m"), "Distance between neighbouring sensors; the curvature shift is one spacing, the kurtosis shift two"),
        F::SampleRate => (Some("Hz"), "Frame rate: one frame per 1 / sample_rate_hz; must equal the compiled-in Butterworth table's rate"),
        F::SensorResolution => (Some("m"), "Sensor reading resolution: metres per count of h*_counts"),
        F::PitchResolution => (Some("rad"), "Measured-pitch resolution: radians per count of pitch_counts"),
        F::OdometerResolution => (Some("m"), "Odometer resolution: metres per count of odometer_counts"),
        F::ReadingMin => (Some("m"), "Smallest valid sensor reading (below reading_max_m); a frame with a reading outside [reading_min_m, reading_max_m] is rejected (status bit 4)"),
        F::ReadingMax => (Some("m"), "Largest valid sensor reading; reading_max_m / sensor_resolution_m must be in [1, 2^28] counts"),
        F::PitchMax => (Some("rad"), "Largest valid |measured pitch|; sensor_spacing_m * pitch_max_rad must be below 2^17 sensor counts and pitch_max_rad at most 2^30 pitch counts"),
        F::SpeedMax => (Some("m/s"), "Highest speed: a larger odometer step per frame is a glitch and restarts the buffers"),
        F::MaxGapFrames => (None, "Longest run of missing or invalid frames bridged by interpolation; a longer gap restarts the buffers and filters"),
        F::ShiftMode => (None, "Time shift: distance (read back at exactly one spacing travelled, the paper's adjustment) | fixed_frames (a constant number of frames sized for nominal_speed_m_s)"),
        F::NominalSpeed => (Some("m/s"), "Speed the fixed-frame shift is sized for (used only with shift_mode = fixed_frames)"),
    }
}

/// Status bits, as the `status` output's description lists them.
pub const STATUS_BITS: [(u32, &str); 7] = [
    (status::CURVATURE_VALID, "curvature and curvature_no_pitch computed this frame"),
    (status::KURTOSIS_VALID, "kurtosis computed this frame (5 sensors)"),
    (status::WARMING_UP, "a shift buffer does not reach back far enough yet"),
    (status::DROPPED, "frames were missing before this one (gap or invalid frames)"),
    (status::INVALID_INPUT, "this frame was rejected (reading or pitch out of range, or sequence not after the previous one); outputs hold"),
    (status::RESTARTED, "buffers and filters restarted at this frame"),
    (status::SATURATED, "a value was clamped to the full scale"),
];

fn status_description() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let bits: Vec<String> = STATUS_BITS
            .iter()
            .map(|(bit, text)| format!("bit {} ({bit}): {text}", bit.trailing_zeros()))
            .collect();
        format!(
            "firmware-core status flags of the last frame (0 before the first step): {}",
            bits.join("; ")
        )
    })
}

fn raw(v: &OutputView, i: Indicator) -> f64 {
    v.output.raw_m(i)
}

fn filtered(v: &OutputView, i: Indicator) -> f64 {
    v.output.filtered_m(i, v.params.filter)
}

/// The constant `filter_group_delay`, s: firmware-core's DC group delay of the cascade
/// divided by the table's sample rate (computed once: it runs the cascade 8000 steps).
pub fn filter_group_delay_s() -> f64 {
    static DELAY: OnceLock<f64> = OnceLock::new();
    *DELAY.get_or_init(|| {
        butterworth::group_delay_samples() / butterworth::coefficients::SAMPLE_RATE_HZ
    })
}

/// Names of the inputs, in [`crate::run::Inputs`] order: the bridge FMU's Integer outputs.
pub const INPUT_NAMES: [&str; crate::run::INPUTS] = [
    "h1_counts",
    "h2_counts",
    "h3_counts",
    "h4_counts",
    "h5_counts",
    "pitch_counts",
    "odometer_counts",
];

const INPUT_DESCRIPTIONS: [&str; crate::run::INPUTS] = [
    "Reading of sensor 1 (front, A), sensor counts (connect the bridge FMU's h1_counts)",
    "Reading of sensor 2 (B), sensor counts",
    "Reading of sensor 3 (C), sensor counts",
    "Reading of sensor 4 (D), sensor counts; ignored when sensor_count = 3",
    "Reading of sensor 5 (E), sensor counts; ignored when sensor_count = 3",
    "Measured pitch, pitch counts, positive nose-up",
    "Cumulative odometer, counts: the wrapping u32 as two's complement (the bridge FMU's odometer_counts, bits unchanged)",
];

macro_rules! indicator_outputs {
    ($i:expr, $raw_desc:literal, $filt_desc:literal) => {
        [
            Variable {
                name: $i.raw_name(),
                unit: Some("m"),
                description: $raw_desc,
                access: Access::RealOutput(|v| raw(v, $i)),
            },
            Variable {
                name: $i.filtered_name(),
                unit: Some("m"),
                description: $filt_desc,
                access: Access::RealOutput(|v| filtered(v, $i)),
            },
        ]
    };
}

fn build() -> Vec<Variable> {
    let mut v = Vec::new();
    for f in ConfigField::ALL {
        let (unit, description) = field_text(f);
        let access = match f {
            ConfigField::SensorCount | ConfigField::MaxGapFrames => Access::IntField(f),
            ConfigField::ShiftMode => Access::Text {
                get: |p| p.shift_mode_name(),
                set: |p, t| p.set_shift_mode(t),
            },
            _ => Access::RealField(f),
        };
        v.push(Variable {
            name: f.name(),
            unit,
            description,
            access,
        });
    }
    v.push(Variable {
        name: "filter",
        unit: None,
        description: "Which Butterworth arithmetic the *_filtered outputs carry (only that one runs): q31 (fixed point, Q31 coefficients) | f32",
        access: Access::Text {
            get: |p| p.filter.name().into(),
            set: |p, t| p.set_filter(t),
        },
    });
    v.push(Variable {
        name: "indicators",
        unit: None,
        description: "Indicators computed, comma-separated: curvature, curvature_no_pitch, kurtosis (kurtosis needs 5 sensors); an indicator left out outputs 0 (and its valid bit stays clear when neither curvature is listed, or kurtosis is not)",
        access: Access::Text {
            get: |p| p.indicators_text(),
            set: |p, t| p.set_indicators(t),
        },
    });
    for (slot, (name, description)) in INPUT_NAMES.iter().zip(INPUT_DESCRIPTIONS).enumerate() {
        v.push(Variable {
            name,
            unit: None,
            description,
            access: Access::Input(slot),
        });
    }
    v.extend(indicator_outputs!(
        Indicator::Curvature,
        "Raw time-shifted curvature, eq. 11 (sensors A, B, C)",
        "Curvature, Butterworth-filtered (the variant given by filter)"
    ));
    v.extend(indicator_outputs!(
        Indicator::CurvatureNoPitch,
        "Raw time-shifted curvature with the measured pitch removed",
        "Curvature without pitch, Butterworth-filtered (the variant given by filter)"
    ));
    v.extend(indicator_outputs!(
        Indicator::Kurtosis,
        "Raw time-shifted kurtosis, eq. 14 (sensors A..E; 0 with 3 sensors)",
        "Kurtosis, Butterworth-filtered (the variant given by filter)"
    ));
    v.push(Variable {
        name: "status",
        unit: None,
        description: status_description(),
        access: Access::IntOutput(|v| v.output.status as i32),
    });
    v.push(Variable {
        name: "frame_count",
        unit: None,
        description: "Frames processed so far (wrapping modulo 2^32, as two's complement)",
        access: Access::IntOutput(|v| v.frames as i32),
    });
    v.push(Variable {
        name: "travelled",
        unit: Some("m"),
        description: "Distance travelled since the last restart of the buffers",
        access: Access::RealOutput(|v| v.output.travelled_m()),
    });
    v.push(Variable {
        name: "filter_group_delay",
        unit: Some("s"),
        description: "DC group delay of the Butterworth cascade (45.77 frames at 1 kHz): a filtered output refers to the input this much earlier",
        access: Access::Constant(filter_group_delay_s),
    });
    v
}

/// Every variable, value reference = index.
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// The row of a value reference.
pub fn variable(vr: u32) -> Option<&'static Variable> {
    variables().get(vr as usize)
}

/// The value reference of a name.
pub fn value_reference(name: &str) -> Option<u32> {
    variables()
        .iter()
        .position(|v| v.name == name)
        .map(|i| i as u32)
}

/// Reads output `var` of a run (`None` before the run exists reads as all 0).
pub fn read_output(var: &Variable, run: Option<&Run>, params: &Parameters) -> Option<f64> {
    let zero = Output::default();
    let view = OutputView {
        output: run.map_or(&zero, |r| r.output()),
        frames: run.map_or(0, |r| r.frames()),
        params,
    };
    match var.access {
        Access::RealOutput(get) => Some(get(&view)),
        Access::IntOutput(get) => Some(get(&view) as f64),
        Access::Constant(value) => Some(value()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_units_declared_and_the_contract_names_present() {
        let t = variables();
        for (i, a) in t.iter().enumerate() {
            for b in &t[i + 1..] {
                assert_ne!(a.name, b.name);
            }
            if let Some(u) = a.unit {
                assert!(UNITS.iter().any(|(n, _)| *n == u), "{} unit {u}", a.name);
                assert_eq!(a.var_type(), BaseType::Real, "{}", a.name);
            }
        }
        let names: Vec<&str> = t.iter().map(|v| v.name).collect();
        for n in [
            "sensor_count",
            "sensor_spacing_m",
            "sample_rate_hz",
            "sensor_resolution_m",
            "pitch_resolution_rad",
            "odometer_resolution_m",
            "reading_min_m",
            "reading_max_m",
            "pitch_max_rad",
            "speed_max_m_s",
            "max_gap_frames",
            "shift_mode",
            "nominal_speed_m_s",
            "filter",
            "indicators",
            "h1_counts",
            "h2_counts",
            "h3_counts",
            "h4_counts",
            "h5_counts",
            "pitch_counts",
            "odometer_counts",
            "curvature_raw",
            "curvature_filtered",
            "curvature_no_pitch_raw",
            "curvature_no_pitch_filtered",
            "kurtosis_raw",
            "kurtosis_filtered",
            "status",
            "frame_count",
            "travelled",
            "filter_group_delay",
        ] {
            assert!(names.contains(&n), "{n}");
        }
        assert_eq!(names.len(), 32);
    }

    #[test]
    fn setters_round_trip_and_ranges_name_the_variable() {
        let mut p = Parameters::default();
        for var in variables() {
            match var.access {
                Access::RealField(f) => {
                    let b = f.bounds();
                    assert!(var.check(b.min).is_ok() && var.check(b.max).is_ok());
                    p.config.set_field_value(f, b.max);
                    assert_eq!(p.config.field_value(f), b.max, "{}", var.name);
                    for bad in [
                        b.min - b.min.abs() * 1e-6 - 1e-300,
                        b.max * (1.0 + 1e-6),
                        f64::NAN,
                    ] {
                        let e = var.check(bad).unwrap_err();
                        assert_eq!(e.name, var.name);
                        assert!(e.to_string().starts_with(var.name), "{e}");
                        assert!(e.allowed.contains(&format!("{}", b.max)), "{e}");
                    }
                }
                Access::IntField(f) => {
                    assert!(var.check(-1.0).is_err());
                    assert!(var.check(f.bounds().max + 1.0).is_err());
                    assert!(var.check(f.bounds().max).is_ok());
                }
                _ => {}
            }
        }
        let count = &variables()[value_reference("sensor_count").unwrap() as usize];
        assert_eq!(
            count.check(4.0).unwrap_err().to_string(),
            "sensor_count = 4: must be 3 or 5"
        );
        let spacing = &variables()[value_reference("sensor_spacing_m").unwrap() as usize];
        assert_eq!(
            spacing.check(0.0).unwrap_err().to_string(),
            "sensor_spacing_m = 0: must be in [0.1, 10] m"
        );
        let rate = &variables()[value_reference("sample_rate_hz").unwrap() as usize];
        assert_eq!(
            rate.check(999.0).unwrap_err().to_string(),
            "sample_rate_hz = 999: must be 1000 Hz"
        );
    }

    #[test]
    fn start_values_are_the_default_parameters() {
        let var = |n: &str| &variables()[value_reference(n).unwrap() as usize];
        assert_eq!(var("sensor_count").start().unwrap(), "5");
        assert_eq!(var("speed_max_m_s").start().unwrap(), "100");
        assert_eq!(var("sensor_resolution_m").start().unwrap(), "0.000001");
        assert_eq!(var("shift_mode").start().unwrap(), "distance");
        assert_eq!(var("filter").start().unwrap(), "q31");
        assert_eq!(
            var("indicators").start().unwrap(),
            "curvature,curvature_no_pitch,kurtosis"
        );
        assert_eq!(var("odometer_counts").start().unwrap(), "0");
        assert_eq!(var("status").start(), None);
        let delay: f64 = var("filter_group_delay").start().unwrap().parse().unwrap();
        assert!((delay - 0.04577).abs() < 5e-6, "{delay}");
    }

    #[test]
    fn the_status_description_lists_every_bit() {
        let d = status_description();
        for (k, (bit, _)) in STATUS_BITS.iter().enumerate() {
            assert_eq!(*bit, 1 << k);
            assert!(d.contains(&format!("bit {k} ({bit})")), "{d}");
        }
    }
}
