//! The FMU's variable table, the one source of names, types, causalities, units, ranges,
//! descriptions and start values (from [`Settings::default`]), as rows of the layer's
//! [`fmi2::variables`] machinery. Value reference = row index.
//!
//! - Parameters (fixed): every firmware-core [`Config`](firmware_core::Config) field under its Rust name
//!   ([`ConfigField::name`]), ranges from [`ConfigField::bounds`] ([`field_allowed`]: declared
//!   `min`/`max`, checked by the layer's table at fmi2Set*; cross-field validity, [`Config::validate`](firmware_core::Config::validate), at
//!   fmi2ExitInitializationMode). `sensor_count` and `max_gap_frames` are Integers,
//!   `shift_mode` a String (`distance` | `fixed_frames`), the others Reals. Then `filter`
//!   (String `q31` | `f32`) and `indicators` (String, comma-separated indicator names).
//!   `nominal_speed_m_s` is used only with `shift_mode = fixed_frames`, but its declared
//!   `min`/`max` are checked by fmi2Set* whatever the shift mode: FMI 2.0 allows no value
//!   outside a variable's declared range, and the setter cannot know the shift mode that
//!   will be set after it (firmware-core's own `Config::validate` checks it only when used).
//! - Inputs (Integer, discrete): [`INPUT_NAMES`], the frame's channels
//!   ([`frame_channels::CHANNELS`]): the bridge FMU's Integer outputs, name for name.
//! - Outputs (discrete): per indicator `<name>_raw` and `<name>_filtered` (Real, m;
//!   [`Indicator::raw_name`] / [`Indicator::filtered_name`]), `status` (Integer, the
//!   [`status`] bits), `frame_count` (Integer), `travelled` (Real, m); and the constant
//!   `filter_group_delay` (Real, s).

use crate::model::{ProcessorModel, Settings};
use crate::parameters::ParameterError;
use firmware_core::{butterworth, status, ConfigField, Indicator};
use fmi2::allowed::Allowed;
use fmi2::description::{format_real, Causality, Initial, Unit, Variability};
use std::sync::{LazyLock, OnceLock};

/// A row of the processor's table.
pub type Variable = fmi2::variables::Variable<Settings, ProcessorModel>;
/// How a row reads and writes.
pub type Access = fmi2::variables::Access<Settings, ProcessorModel>;
/// The processor's table.
pub type Table = fmi2::variables::Table<Settings, ProcessorModel>;

/// Units the table uses, with their SI base-unit exponents (the model description's unit
/// definitions).
pub const UNITS: &[Unit] = &[
    Unit::si("m", 0, 1, 0, 0),
    Unit::si("s", 0, 0, 1, 0),
    Unit::si("rad", 0, 0, 0, 1),
    Unit::si("Hz", 0, 0, -1, 0),
    Unit::si("m/s", 0, 1, -1, 0),
];

/// The values of a numeric [`Config`](firmware_core::Config) field: its
/// [`ConfigField::bounds`] (for `sensor_count` the two layouts in them), declared as the row's
/// `min`/`max` and checked by the layer's table before the setter.
pub fn field_allowed(f: ConfigField) -> Allowed {
    const SENSOR_COUNTS: [f64; 2] = [
        ConfigField::SensorCount.bounds().min,
        ConfigField::SensorCount.bounds().max,
    ];
    match f {
        ConfigField::SensorCount => Allowed::one_of(&SENSOR_COUNTS),
        _ => Allowed::closed(f.bounds().min, f.bounds().max),
    }
}

fn set_field(s: &mut Settings, f: ConfigField, v: f64) -> Result<(), String> {
    s.params.config.set_field_value(f, v);
    Ok(())
}

/// The numeric field a row stands for (`None`: not a numeric Config field).
pub fn config_field(var: &Variable) -> Option<ConfigField> {
    ConfigField::ALL
        .into_iter()
        .find(|f| f.name() == var.name && f.name() != ConfigField::ShiftMode.name())
}

macro_rules! field_access {
    (real $f:ident) => {
        Access::Real {
            get: |s| s.params.config.field_value(ConfigField::$f),
            set: |s, v| set_field(s, ConfigField::$f, v),
        }
    };
    (int $f:ident) => {
        Access::Integer {
            get: |s| s.params.config.field_value(ConfigField::$f) as i32,
            set: |s, v| set_field(s, ConfigField::$f, v.into()),
        }
    };
}

/// How a [`Config`](firmware_core::Config) field is read and written.
fn field_access(f: ConfigField) -> Access {
    use ConfigField as F;
    match f {
        F::SensorCount => field_access!(int SensorCount),
        F::MaxGapFrames => field_access!(int MaxGapFrames),
        F::ShiftMode => Access::String {
            get: |s| s.params.shift_mode_name(),
            set: |s, t| Ok(s.params.set_shift_mode(t)?),
        },
        F::SensorSpacing => field_access!(real SensorSpacing),
        F::SampleRate => field_access!(real SampleRate),
        F::SensorResolution => field_access!(real SensorResolution),
        F::PitchResolution => field_access!(real PitchResolution),
        F::OdometerResolution => field_access!(real OdometerResolution),
        F::ReadingMin => field_access!(real ReadingMin),
        F::ReadingMax => field_access!(real ReadingMax),
        F::PitchMax => field_access!(real PitchMax),
        F::SpeedMax => field_access!(real SpeedMax),
        F::NominalSpeed => field_access!(real NominalSpeed),
    }
}

impl From<ParameterError> for String {
    fn from(e: ParameterError) -> String {
        e.to_string()
    }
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

/// The constant `filter_group_delay`, s: firmware-core's DC group delay of the cascade
/// divided by the table's sample rate (computed once: it runs the cascade 8000 steps).
pub fn filter_group_delay_s() -> f64 {
    static DELAY: OnceLock<f64> = OnceLock::new();
    *DELAY.get_or_init(|| {
        butterworth::group_delay_samples() / butterworth::coefficients::SAMPLE_RATE_HZ
    })
}

const INPUT_DESCRIPTIONS: [&str; crate::run::INPUTS] = [
    "Reading of sensor 1 (front, A), sensor counts (connect the bridge FMU's h1_counts)",
    "Reading of sensor 2 (B), sensor counts",
    "Reading of sensor 3 (C), sensor counts",
    "Reading of sensor 4 (D), sensor counts; ignored when sensor_count = 3",
    "Reading of sensor 5 (E), sensor counts; ignored when sensor_count = 3",
    "Measured pitch, pitch counts, positive nose-up",
    "Cumulative odometer, counts: the wrapping u32 as two's complement (the bridge FMU's odometer_counts, bits unchanged)",
];

fn parameter(name: &'static str, description: &str, access: Access) -> Variable {
    Variable::new(name, Causality::Parameter, Variability::Fixed, None, access)
        .described(description)
}

fn output(
    name: &'static str,
    unit: Option<&'static str>,
    description: &str,
    access: Access,
) -> Variable {
    Variable::new(
        name,
        Causality::Output,
        Variability::Discrete,
        Some(Initial::Calculated),
        access,
    )
    .described(description)
    .with_unit(unit)
}

macro_rules! indicator_outputs {
    ($i:expr, $raw_desc:literal, $filt_desc:literal) => {
        [
            output(
                $i.raw_name(),
                Some("m"),
                $raw_desc,
                Access::RealOutput(|m| m.last_output().raw_m($i)),
            ),
            output(
                $i.filtered_name(),
                Some("m"),
                $filt_desc,
                Access::RealOutput(|m| m.last_output().filtered_m($i, m.settings.params.filter)),
            ),
        ]
    };
}

/// Names of the inputs, in [`crate::run::Inputs`] order: the frame's channels, the bridge
/// FMU's Integer outputs.
pub const INPUT_NAMES: [&str; crate::run::INPUTS] = frame_channels::CHANNELS;

macro_rules! input {
    ($slot:literal) => {
        Variable::new(
            INPUT_NAMES[$slot],
            Causality::Input,
            Variability::Discrete,
            None,
            Access::Integer {
                get: |s| s.inputs.0[$slot],
                set: |s, v| {
                    s.inputs.0[$slot] = v;
                    Ok(())
                },
            },
        )
        .described(INPUT_DESCRIPTIONS[$slot])
    };
}

fn build() -> Vec<Variable> {
    let mut v = Vec::new();
    for f in ConfigField::ALL {
        let (unit, description) = field_text(f);
        let row = parameter(f.name(), description, field_access(f)).with_unit(unit);
        v.push(match f {
            ConfigField::ShiftMode => row,
            _ => {
                let allowed = field_allowed(f);
                let requirement = allowed.requirement(unit, format_real);
                row.described(format!("{description}. Allowed: {requirement}."))
                    .with_allowed(Some(allowed))
            }
        });
    }
    v.push(parameter(
        "filter",
        "Which Butterworth arithmetic the *_filtered outputs carry (only that one runs): q31 (fixed point, Q31 coefficients) | f32",
        Access::String {
            get: |s| s.params.filter.name().into(),
            set: |s, t| Ok(s.params.set_filter(t)?),
        },
    ));
    v.push(parameter(
        "indicators",
        "Indicators computed, comma-separated: curvature, curvature_no_pitch, kurtosis (kurtosis needs 5 sensors); an indicator left out outputs 0 (and its valid bit stays clear when neither curvature is listed, or kurtosis is not)",
        Access::String {
            get: |s| s.params.indicators_text(),
            set: |s, t| Ok(s.params.set_indicators(t)?),
        },
    ));
    v.extend([
        input!(0),
        input!(1),
        input!(2),
        input!(3),
        input!(4),
        input!(5),
        input!(6).unsigned(),
    ]);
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
    v.push(output(
        "status",
        None,
        status_description(),
        Access::IntegerOutput(|m| m.last_output().status as i32),
    ));
    v.push(output(
        "frame_count",
        None,
        "Frames processed so far (wrapping modulo 2^32, as two's complement)",
        Access::IntegerOutput(|m| m.frames() as i32),
    ));
    v.push(output(
        "travelled",
        Some("m"),
        "Distance travelled since the last restart of the buffers",
        Access::RealOutput(|m| m.last_output().travelled_m()),
    ));
    let mut delay = Variable::new(
        "filter_group_delay",
        Causality::Output,
        Variability::Constant,
        Some(Initial::Exact),
        Access::RealOutput(|_| filter_group_delay_s()),
    )
    .described("DC group delay of the Butterworth cascade (45.77 frames at 1 kHz): a filtered output refers to the input this much earlier")
    .with_unit(Some("s"));
    delay.start = Some(format!("{}", filter_group_delay_s()));
    v.push(delay);
    v
}

/// Every variable, value reference = index.
pub static VARIABLES: LazyLock<Table> =
    LazyLock::new(|| Table::new(build(), &Settings::default(), UNITS));

/// Every variable, value reference = index.
pub fn variables() -> &'static Table {
    &VARIABLES
}

/// The row of a value reference.
pub fn variable(vr: u32) -> Option<&'static Variable> {
    VARIABLES.get(vr as usize)
}

/// The value reference of a name.
pub fn value_reference(name: &str) -> Option<u32> {
    VARIABLES.value_reference(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_units_declared_and_the_contract_names_present() {
        // Table::new checks unique names and declared units on Reals.
        let names: Vec<&str> = VARIABLES.iter().map(|v| v.name).collect();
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
        let mut s = Settings::default();
        let check = |name: &str, v: f64| VARIABLES.check(VARIABLES.by_name(name).unwrap(), v);
        for var in VARIABLES.iter() {
            let Some(f) = config_field(var) else { continue };
            let b = f.bounds();
            assert_eq!(
                (var.min, var.max),
                (Some(b.min), Some(b.max)),
                "{}",
                var.name
            );
            assert!(check(var.name, b.min).is_ok());
            assert!(check(var.name, b.max).is_ok());
            let mut bad = vec![b.min - b.min.abs() * 1e-6 - 1e-300, b.max * (1.0 + 1e-6)];
            match var.access {
                Access::Real { get, set } => {
                    set(&mut s, b.max).unwrap();
                    assert_eq!(get(&s), b.max, "{}", var.name);
                    bad.push(f64::NAN);
                }
                Access::Integer { set, .. } => set(&mut s, b.max as i32).unwrap(),
                _ => unreachable!("{}", var.name),
            }
            for bad in bad {
                let e = check(var.name, bad).unwrap_err();
                assert!(e.starts_with(&format!("{} = ", var.name)), "{e}");
                assert!(e.contains(&format!("{}", b.max)), "{e}");
            }
        }
        assert_eq!(
            check("sensor_count", 4.0).unwrap_err(),
            "sensor_count = 4: must be 3 or 5"
        );
        assert_eq!(
            check("sensor_spacing_m", 0.0).unwrap_err(),
            "sensor_spacing_m = 0: must be in [0.1, 10] m"
        );
        assert_eq!(
            check("sample_rate_hz", 999.0).unwrap_err(),
            "sample_rate_hz = 999: must be 1000 Hz"
        );
    }

    /// `nominal_speed_m_s` is refused outside its declared range even when the shift mode
    /// (distance) does not use it; firmware-core's validation, which knows the mode, accepts
    /// such a configuration.
    #[test]
    fn nominal_speed_is_checked_at_set_whatever_the_shift_mode() {
        let mut s = Settings::default();
        assert_eq!(s.params.shift_mode_name(), "distance");
        let row = VARIABLES.by_name("nominal_speed_m_s").unwrap();
        assert_eq!(
            VARIABLES.check(row, 0.5).unwrap_err(),
            "nominal_speed_m_s = 0.5: must be in [1, 100] m/s"
        );
        s.params.config.nominal_speed_m_s = 0.5;
        assert!(s.params.validate().is_ok(), "unused in distance mode");
        s.params.set_shift_mode("fixed_frames").unwrap();
        assert_eq!(
            s.params.validate().unwrap_err().to_string(),
            "nominal_speed_m_s = 0.5: must be in [1, 100] m/s"
        );
    }

    #[test]
    fn start_values_are_the_default_parameters() {
        let start = |n: &str| VARIABLES.by_name(n).unwrap().start.clone();
        assert_eq!(start("sensor_count").unwrap(), "5");
        assert_eq!(start("speed_max_m_s").unwrap(), "100");
        assert_eq!(start("sensor_resolution_m").unwrap(), "0.000001");
        assert_eq!(start("shift_mode").unwrap(), "distance");
        assert_eq!(start("filter").unwrap(), "q31");
        assert_eq!(
            start("indicators").unwrap(),
            "curvature,curvature_no_pitch,kurtosis"
        );
        assert_eq!(start("odometer_counts").unwrap(), "0");
        assert_eq!(start("status"), None);
        let delay: f64 = start("filter_group_delay").unwrap().parse().unwrap();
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
