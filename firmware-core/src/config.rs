//! Processing configuration ([`Config`]), its validation ([`ConfigError`]) and the integer
//! constants derived from it once at start-up ([`Derived`]).
#![forbid(unsafe_code)]

use crate::butterworth::coefficients;
use crate::INDICATOR_FRAC_BITS;
use core::fmt;

/// Everything the processing needs to know about the sensors and the vehicle. SI units unless
/// the name says otherwise. `#[repr(C)]`: the C API uses this very struct (`TsdConfig`).
///
/// Build one with [`Config::five_sensor`] / [`Config::three_sensor`] (the paper's layouts),
/// change fields, and let [`Config::validate`] (called by `Processor::new`) check them.
///
/// ```rust
/// use firmware_core::{Config, ConfigField};
///
/// let mut c = Config::three_sensor(); // A, B, C at +2, 0, -2 m
/// assert_eq!((c.sensor_count, c.sensor_spacing_m), (3, 2.0));
/// // The curvature shift is one spacing: 2 m = 2e6 odometer counts of 1 um.
/// assert_eq!(c.derive().unwrap().curvature_shift_counts, 2_000_000);
///
/// c.sensor_spacing_m = 0.0;
/// let e = c.validate().unwrap_err();
/// assert_eq!(e.field, ConfigField::SensorSpacing);
/// assert_eq!(e.to_string(), "sensor_spacing_m = 0: must be in [0.1, 10] m");
/// ```
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Number of sensors: 3 (A, B, C: curvature, section 3) or 5 (A..E: curvature on A, B, C
    /// and kurtosis on A..E, section 5). Front sensor first in [`crate::Frame::h_counts`].
    pub sensor_count: u32,
    /// Distance between neighbouring sensors, m, in [0.1, 10] (paper: 2 m for 3 sensors, 1 m
    /// for 5). The curvature shift is one spacing, the kurtosis shift two.
    pub sensor_spacing_m: f64,
    /// Frame rate, Hz. Must equal the rate the compiled-in Butterworth table was designed for
    /// ([`coefficients::SAMPLE_RATE_HZ`], 1000 Hz; regenerate with `cargo xtask coeffs`).
    pub sample_rate_hz: f64,
    /// Sensor reading resolution, m per count, in [1e-9, 1e-3] (default 1e-6).
    pub sensor_resolution_m: f64,
    /// Measured-pitch resolution, rad per count, in [1e-12, 1e-3] (default 1e-8).
    pub pitch_resolution_rad: f64,
    /// Odometer resolution, m per count, in [1e-9, 1e-2] (default 1e-6).
    pub odometer_resolution_m: f64,
    /// Smallest valid sensor reading, m, in [0, reading_max_m).
    pub reading_min_m: f64,
    /// Largest valid sensor reading, m (readings outside are "out of range"), at most
    /// `2^28` counts (so every sum of readings fits 32 bits).
    pub reading_max_m: f64,
    /// Largest valid |measured pitch|, rad, in [1e-9, 0.5], and `spacing * pitch_max` must stay
    /// below the indicator full scale (2^17 counts).
    pub pitch_max_rad: f64,
    /// Highest speed, m/s, in [1e-3, 100]: an odometer step larger than
    /// `speed_max_m_s / sample_rate_hz` per elapsed frame is a glitch (buffers restart).
    pub speed_max_m_s: f64,
    /// Longest run of missing frames (sequence gap or invalid frames) bridged by interpolation,
    /// in [0, 1000]; a longer gap restarts the buffers and filters.
    pub max_gap_frames: u32,
    /// How the time shift is found: a [`ShiftMode`] value, 0 = [`ShiftMode::Distance`]
    /// (default, the paper's "adjustment" for acceleration and braking) or 1 =
    /// [`ShiftMode::FixedFrames`] (a constant number of frames, correct only at
    /// `nominal_speed_m_s`).
    pub shift_mode: u32,
    /// Speed the fixed-frame shift is sized for, m/s, in [1, 100] (default 20, the paper's
    /// speed). Used only with [`ShiftMode::FixedFrames`].
    pub nominal_speed_m_s: f64,
}

/// How the first half of an indicator is matched with the second (`Config::shift_mode`).
/// `#[repr(C)]`: the C API's `TsdShiftMode` values of `TsdConfig::shift_mode`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShiftMode {
    /// Distance-indexed: the first half is read back at exactly `distance - shift` from the
    /// odometer ([`crate::shift`]), so the road cancels at any speed, accelerating or braking.
    Distance = 0,
    /// Naive fixed-sample shift: the first half from a constant number of frames earlier,
    /// `round(spacing * sample_rate_hz / nominal_speed_m_s)` (twice the spacing for the
    /// kurtosis). Equals [`ShiftMode::Distance`] at constant `nominal_speed_m_s` when that is
    /// a whole number of frames; at any other speed the two halves see different road points
    /// and the road leaks into the indicator.
    FixedFrames = 1,
}

impl ShiftMode {
    /// The mode's name as configuration text: `distance` or `fixed_frames`.
    pub const fn name(self) -> &'static str {
        match self {
            ShiftMode::Distance => "distance",
            ShiftMode::FixedFrames => "fixed_frames",
        }
    }
    /// The mode called `name` ([`ShiftMode::name`]).
    pub fn from_name(name: &str) -> Option<ShiftMode> {
        [ShiftMode::Distance, ShiftMode::FixedFrames]
            .into_iter()
            .find(|m| m.name() == name)
    }
    /// The mode encoded as `v` (a `Config::shift_mode` value), `None` if `v` is none.
    pub const fn from_u32(v: u32) -> Option<ShiftMode> {
        match v {
            0 => Some(ShiftMode::Distance),
            1 => Some(ShiftMode::FixedFrames),
            _ => None,
        }
    }
}

impl Config {
    /// Paper section 5: sensors A..E at +2, +1, 0, -1, -2 m (spacing 1 m), 1 kHz, 1 um / 1e-8 rad
    /// / 1 um resolutions, readings valid in [0, 1] m, |pitch| <= 0.05 rad, up to 40 m/s,
    /// distance-indexed shift.
    pub const fn five_sensor() -> Config {
        Config {
            sensor_count: 5,
            sensor_spacing_m: 1.0,
            sample_rate_hz: 1000.0,
            sensor_resolution_m: 1e-6,
            pitch_resolution_rad: 1e-8,
            odometer_resolution_m: 1e-6,
            reading_min_m: 0.0,
            reading_max_m: 1.0,
            pitch_max_rad: 0.05,
            speed_max_m_s: 40.0,
            max_gap_frames: 10,
            shift_mode: ShiftMode::Distance as u32,
            nominal_speed_m_s: 20.0,
        }
    }
    /// Paper section 3: sensors A, B, C at +2, 0, -2 m (spacing 2 m), otherwise as
    /// [`Config::five_sensor`].
    pub const fn three_sensor() -> Config {
        let mut c = Config::five_sensor();
        c.sensor_count = 3;
        c.sensor_spacing_m = 2.0;
        c
    }

    /// The paper's configuration for a TSD with `sensor_count` sensors (3: A, B, C; 5:
    /// A..E) `sensor_spacing_m` apart, sampled every `frame_period_s`, with the given sensor,
    /// pitch and odometer resolutions and speeds up to `speed_max_m_s`; everything else as
    /// [`Config::five_sensor`]. The frame rate is `1 / frame_period_s` rounded to a
    /// micro-hertz (so that 1 / 0.001 is the filter table's exact 1000 Hz); the measurable
    /// pitch is the default 0.05 rad, or less if a half's pitch term would not fit 90 % of the
    /// indicator full scale (sensors finer than 1 um). The harness and the processor FMU's
    /// defaults are this configuration.
    ///
    /// ```rust
    /// use firmware_core::Config;
    ///
    /// let c = Config::for_sensors(5, 1.0, 1e-3, 1e-6, 1e-8, 1e-6, 100.0);
    /// assert_eq!(c, Config { speed_max_m_s: 100.0, ..Config::five_sensor() });
    /// let three = Config::for_sensors(3, 2.0, 1e-3, 1e-6, 1e-8, 1e-6, 40.0);
    /// assert_eq!(three, Config::three_sensor());
    /// assert!(Config::for_sensors(5, 1.0, 1e-3, 1e-8, 1e-8, 1e-6, 100.0).pitch_max_rad < 0.05);
    /// ```
    pub fn for_sensors(
        sensor_count: u32,
        sensor_spacing_m: f64,
        frame_period_s: f64,
        sensor_resolution_m: f64,
        pitch_resolution_rad: f64,
        odometer_resolution_m: f64,
        speed_max_m_s: f64,
    ) -> Config {
        let fits =
            0.9 * crate::INDICATOR_LIMIT_COUNTS as f64 * sensor_resolution_m / sensor_spacing_m;
        let default = Config::five_sensor();
        Config {
            sensor_count,
            sensor_spacing_m,
            sample_rate_hz: libm::round(1.0 / frame_period_s * 1e6) / 1e6,
            sensor_resolution_m,
            pitch_resolution_rad,
            odometer_resolution_m,
            // Written so that a NaN bound keeps the default.
            pitch_max_rad: if fits < default.pitch_max_rad {
                fits
            } else {
                default.pitch_max_rad
            },
            speed_max_m_s,
            ..default
        }
    }

    /// The value of `field` as f64 (its integer fields are u32, so exact).
    ///
    /// ```rust
    /// use firmware_core::config::{Config, ConfigField};
    ///
    /// let mut c = Config::five_sensor();
    /// assert_eq!(c.field_value(ConfigField::SensorSpacing), 1.0);
    /// c.set_field_value(ConfigField::SensorCount, 3.0);
    /// c.set_field_value(ConfigField::SensorSpacing, 2.0);
    /// assert_eq!(c, Config::three_sensor());
    /// ```
    pub fn field_value(&self, field: ConfigField) -> f64 {
        use ConfigField as F;
        match field {
            F::SensorCount => self.sensor_count as f64,
            F::SensorSpacing => self.sensor_spacing_m,
            F::SampleRate => self.sample_rate_hz,
            F::SensorResolution => self.sensor_resolution_m,
            F::PitchResolution => self.pitch_resolution_rad,
            F::OdometerResolution => self.odometer_resolution_m,
            F::ReadingMin => self.reading_min_m,
            F::ReadingMax => self.reading_max_m,
            F::PitchMax => self.pitch_max_rad,
            F::SpeedMax => self.speed_max_m_s,
            F::MaxGapFrames => self.max_gap_frames as f64,
            F::ShiftMode => self.shift_mode as f64,
            F::NominalSpeed => self.nominal_speed_m_s,
        }
    }

    /// Writes `v` into `field`; the u32 fields take `v as u32` (rounded towards zero,
    /// saturating; NaN gives 0).
    pub fn set_field_value(&mut self, field: ConfigField, v: f64) {
        use ConfigField as F;
        match field {
            F::SensorCount => self.sensor_count = v as u32,
            F::SensorSpacing => self.sensor_spacing_m = v,
            F::SampleRate => self.sample_rate_hz = v,
            F::SensorResolution => self.sensor_resolution_m = v,
            F::PitchResolution => self.pitch_resolution_rad = v,
            F::OdometerResolution => self.odometer_resolution_m = v,
            F::ReadingMin => self.reading_min_m = v,
            F::ReadingMax => self.reading_max_m = v,
            F::PitchMax => self.pitch_max_rad = v,
            F::SpeedMax => self.speed_max_m_s = v,
            F::MaxGapFrames => self.max_gap_frames = v as u32,
            F::ShiftMode => self.shift_mode = v as u32,
            F::NominalSpeed => self.nominal_speed_m_s = v,
        }
    }

    /// Checks every field; the error names the first offending field and its allowed range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.derive().map(|_| ())
    }

    /// Validates and computes the integer constants used per frame. (Comparisons are written
    /// `!(v >= lo && v <= hi)` on purpose: NaN fails them.)
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn derive(&self) -> Result<Derived, ConfigError> {
        use ConfigField as F;
        if self.sensor_count != 3 && self.sensor_count != 5 {
            return Err(ConfigError::new(
                F::SensorCount,
                self.sensor_count as f64,
                "must be 3 or 5",
            ));
        }
        check_range(
            F::SensorSpacing,
            self.sensor_spacing_m,
            "must be in [0.1, 10] m",
        )?;
        let rate = coefficients::SAMPLE_RATE_HZ;
        if !(self.sample_rate_hz == rate) {
            return Err(ConfigError::new(
                F::SampleRate,
                self.sample_rate_hz,
                "must equal the compiled-in filter table's rate (1000 Hz); regenerate the table with `cargo xtask coeffs`",
            ));
        }
        check_range(
            F::SensorResolution,
            self.sensor_resolution_m,
            "must be in [1e-9, 1e-3] m",
        )?;
        check_range(
            F::PitchResolution,
            self.pitch_resolution_rad,
            "must be in [1e-12, 1e-3] rad",
        )?;
        check_range(
            F::OdometerResolution,
            self.odometer_resolution_m,
            "must be in [1e-9, 1e-2] m",
        )?;
        let max_counts = (1u32 << 30) as f64;
        let reading_max = self.reading_max_m / self.sensor_resolution_m;
        if !(1.0..=READING_MAX_COUNTS).contains(&reading_max) {
            return Err(ConfigError::new(
                F::ReadingMax,
                self.reading_max_m,
                "must be in [1, 2^28] sensor counts (reading_max_m / sensor_resolution_m)",
            ));
        }
        if !(self.reading_min_m >= 0.0 && self.reading_min_m < self.reading_max_m) {
            return Err(ConfigError::new(
                F::ReadingMin,
                self.reading_min_m,
                "must be in [0, reading_max_m) m",
            ));
        }
        check_range(
            F::PitchMax,
            self.pitch_max_rad,
            "must be in [1e-9, 0.5] rad",
        )?;
        let pitch_term_max = self.sensor_spacing_m * self.pitch_max_rad / self.sensor_resolution_m;
        if !(pitch_term_max < crate::INDICATOR_LIMIT_COUNTS as f64) {
            return Err(ConfigError::new(
                F::PitchMax,
                self.pitch_max_rad,
                "sensor_spacing_m * pitch_max_rad must be below 2^17 sensor counts",
            ));
        }
        if !(self.pitch_max_rad / self.pitch_resolution_rad <= max_counts) {
            return Err(ConfigError::new(
                F::PitchMax,
                self.pitch_max_rad,
                "must be at most 2^30 pitch counts (pitch_max_rad / pitch_resolution_rad)",
            ));
        }
        check_range(
            F::SpeedMax,
            self.speed_max_m_s,
            "must be in [1e-3, 100] m/s",
        )?;
        if !(self.max_gap_frames as f64 <= F::MaxGapFrames.bounds().max) {
            return Err(ConfigError::new(
                F::MaxGapFrames,
                self.max_gap_frames as f64,
                "must be in [0, 1000] frames",
            ));
        }
        // Shift distances in odometer counts; must fit the ring arithmetic (< 2^30).
        let spacing_counts = libm::round(self.sensor_spacing_m / self.odometer_resolution_m);
        if !(spacing_counts >= 1.0 && 2.0 * spacing_counts <= max_counts) {
            return Err(ConfigError::new(
                F::OdometerResolution,
                self.odometer_resolution_m,
                "two sensor spacings must be between 1 and 2^30 odometer counts",
            ));
        }
        let step =
            libm::ceil(self.speed_max_m_s / self.sample_rate_hz / self.odometer_resolution_m);
        if !(step * (self.max_gap_frames as f64 + 1.0) <= max_counts) {
            return Err(ConfigError::new(
                F::SpeedMax,
                self.speed_max_m_s,
                "speed_max_m_s / sample_rate_hz * (max_gap_frames + 1) must be at most 2^30 odometer counts",
            ));
        }
        let shift_mode = match ShiftMode::from_u32(self.shift_mode) {
            Some(m) => m,
            None => {
                return Err(ConfigError::new(
                    F::ShiftMode,
                    self.shift_mode as f64,
                    "must be 0 (distance-indexed) or 1 (fixed frames)",
                ))
            }
        };
        // Fixed-frame shifts: one and two spacings at the nominal speed, whole frames (at
        // least 1; at most 2 * 10 m * 1000 Hz / 1 m/s = 20000 frames, far inside the ring).
        let (curvature_shift_frames, kurtosis_shift_frames) = match shift_mode {
            ShiftMode::Distance => (0, 0),
            ShiftMode::FixedFrames => {
                check_range(
                    F::NominalSpeed,
                    self.nominal_speed_m_s,
                    "must be in [1, 100] m/s",
                )?;
                let frames = |spacings: f64| {
                    let n = libm::round(
                        spacings * self.sensor_spacing_m * self.sample_rate_hz
                            / self.nominal_speed_m_s,
                    );
                    if n < 1.0 {
                        1
                    } else {
                        n as u32
                    }
                };
                (frames(1.0), frames(2.0))
            }
        };
        // Pitch term of one half in Q14 counts = (pitch_counts * multiplier) >> pitch_shift with
        // the largest shift that keeps the multiplier below 2^31 (a 32 x 32 -> 64 multiply).
        let ratio = self.sensor_spacing_m * self.pitch_resolution_rad / self.sensor_resolution_m;
        let mut pitch_shift = 32u32;
        let mut mult = ratio * (1u64 << (INDICATOR_FRAC_BITS + pitch_shift)) as f64;
        while mult >= (1u64 << 31) as f64 - 1.0 && pitch_shift > 1 {
            pitch_shift -= 1;
            mult = ratio * (1u64 << (INDICATOR_FRAC_BITS + pitch_shift)) as f64;
        }
        if !(mult < (1u64 << 31) as f64 - 1.0) {
            return Err(ConfigError::new(
                F::PitchResolution,
                self.pitch_resolution_rad,
                "sensor_spacing_m * pitch_resolution_rad / sensor_resolution_m must be below 2^15",
            ));
        }
        let shift = spacing_counts as u32;
        Ok(Derived {
            five_sensors: self.sensor_count == 5,
            curvature_shift_counts: shift,
            kurtosis_shift_counts: 2 * shift,
            shift_mode,
            curvature_shift_frames,
            kurtosis_shift_frames,
            reading_min_counts: libm::ceil(self.reading_min_m / self.sensor_resolution_m) as i32,
            reading_max_counts: libm::floor(reading_max) as i32,
            pitch_max_counts: libm::floor(self.pitch_max_rad / self.pitch_resolution_rad) as i32,
            pitch_multiplier: libm::round(mult) as i32,
            pitch_shift,
            max_step_counts: step as u32,
            max_gap_frames: self.max_gap_frames,
            indicator_lsb_m: self.sensor_resolution_m / (1u32 << INDICATOR_FRAC_BITS) as f64,
            odometer_resolution_m: self.odometer_resolution_m,
        })
    }
}

impl Default for Config {
    /// The 5-sensor layout, [`Config::five_sensor`].
    fn default() -> Self {
        Config::five_sensor()
    }
}

/// Integer constants derived from a valid [`Config`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derived {
    /// 5-sensor layout (kurtosis available).
    pub five_sensors: bool,
    /// Curvature shift (one spacing), odometer counts.
    pub curvature_shift_counts: u32,
    /// Kurtosis shift (two spacings), odometer counts.
    pub kurtosis_shift_counts: u32,
    /// See [`Config::shift_mode`].
    pub shift_mode: ShiftMode,
    /// Curvature shift in frames ([`ShiftMode::FixedFrames`]; 0 in distance mode).
    pub curvature_shift_frames: u32,
    /// Kurtosis shift in frames ([`ShiftMode::FixedFrames`]; 0 in distance mode).
    pub kurtosis_shift_frames: u32,
    /// Valid sensor readings, counts (inclusive).
    pub reading_min_counts: i32,
    /// Valid sensor readings, counts (inclusive).
    pub reading_max_counts: i32,
    /// Largest valid |pitch|, pitch counts.
    pub pitch_max_counts: i32,
    /// `spacing * pitch_resolution / sensor_resolution * 2^(14 + pitch_shift)`, rounded, < 2^31.
    pub pitch_multiplier: i32,
    /// Right shift after multiplying pitch counts by `pitch_multiplier` (1..=32).
    pub pitch_shift: u32,
    /// Largest odometer step per elapsed frame, counts.
    pub max_step_counts: u32,
    /// See [`Config::max_gap_frames`].
    pub max_gap_frames: u32,
    /// Metres per indicator LSB (`sensor_resolution_m / 2^14`).
    pub indicator_lsb_m: f64,
    /// Metres per odometer count.
    pub odometer_resolution_m: f64,
}

/// Checks `v` against `field`'s [`ConfigField::bounds`].
fn check_range(field: ConfigField, v: f64, allowed: &'static str) -> Result<(), ConfigError> {
    let Bounds { min, max } = field.bounds();
    // Written so that NaN fails.
    if v >= min && v <= max {
        Ok(())
    } else {
        Err(ConfigError::new(field, v, allowed))
    }
}

/// Largest `reading_max_m / sensor_resolution_m`, sensor counts (`2^28`: every sum of
/// readings the indicators form fits 32 bits).
pub const READING_MAX_COUNTS: f64 = (1u32 << 28) as f64;

/// The closed interval a [`Config`] field must lie in on its own, as [`Config::derive`]
/// checks it. Conditions involving other fields come on top (the field's docs; the error
/// names the field): a value inside its bounds can still be rejected, one outside never
/// passes. An importer (the processor FMU) declares these as the fields' `min` / `max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest allowed value (inclusive).
    pub min: f64,
    /// Largest allowed value (inclusive).
    pub max: f64,
}

/// The [`Config`] field an error is about. `#[repr(C)]`: the C API returns `-(field + 1)`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigField {
    /// [`Config::sensor_count`]
    SensorCount = 0,
    /// [`Config::sensor_spacing_m`]
    SensorSpacing = 1,
    /// [`Config::sample_rate_hz`]
    SampleRate = 2,
    /// [`Config::sensor_resolution_m`]
    SensorResolution = 3,
    /// [`Config::pitch_resolution_rad`]
    PitchResolution = 4,
    /// [`Config::odometer_resolution_m`]
    OdometerResolution = 5,
    /// [`Config::reading_min_m`]
    ReadingMin = 6,
    /// [`Config::reading_max_m`]
    ReadingMax = 7,
    /// [`Config::pitch_max_rad`]
    PitchMax = 8,
    /// [`Config::speed_max_m_s`]
    SpeedMax = 9,
    /// [`Config::max_gap_frames`]
    MaxGapFrames = 10,
    /// [`Config::shift_mode`]
    ShiftMode = 11,
    /// [`Config::nominal_speed_m_s`]
    NominalSpeed = 12,
}

impl ConfigField {
    /// The interval the field must lie in on its own ([`Bounds`]), in the field's unit.
    /// `sensor_count` must moreover be 3 or 5; `reading_min_m` and `reading_max_m` are
    /// bounded here by what any allowed `sensor_resolution_m` permits (`reading_max_m` from
    /// one count at the finest resolution to [`READING_MAX_COUNTS`] at the coarsest);
    /// `nominal_speed_m_s` is checked only with [`ShiftMode::FixedFrames`].
    ///
    /// ```rust
    /// use firmware_core::config::{Bounds, ConfigField};
    ///
    /// assert_eq!(ConfigField::SensorSpacing.bounds(), Bounds { min: 0.1, max: 10.0 });
    /// assert_eq!(ConfigField::SampleRate.bounds(), Bounds { min: 1000.0, max: 1000.0 });
    /// ```
    pub const fn bounds(self) -> Bounds {
        const SENSOR_RESOLUTION: (f64, f64) = (1e-9, 1e-3);
        let (min, max) = match self {
            ConfigField::SensorCount => (3.0, 5.0),
            ConfigField::SensorSpacing => (0.1, 10.0),
            ConfigField::SampleRate => (coefficients::SAMPLE_RATE_HZ, coefficients::SAMPLE_RATE_HZ),
            ConfigField::SensorResolution => SENSOR_RESOLUTION,
            ConfigField::PitchResolution => (1e-12, 1e-3),
            ConfigField::OdometerResolution => (1e-9, 1e-2),
            ConfigField::ReadingMin => (0.0, READING_MAX_COUNTS * SENSOR_RESOLUTION.1),
            ConfigField::ReadingMax => (
                SENSOR_RESOLUTION.0,
                READING_MAX_COUNTS * SENSOR_RESOLUTION.1,
            ),
            ConfigField::PitchMax => (1e-9, 0.5),
            ConfigField::SpeedMax => (1e-3, 100.0),
            ConfigField::MaxGapFrames => (0.0, 1000.0),
            ConfigField::ShiftMode => (0.0, 1.0),
            ConfigField::NominalSpeed => (1.0, 100.0),
        };
        Bounds { min, max }
    }

    /// All fields, in declaration order.
    pub const ALL: [ConfigField; 13] = [
        ConfigField::SensorCount,
        ConfigField::SensorSpacing,
        ConfigField::SampleRate,
        ConfigField::SensorResolution,
        ConfigField::PitchResolution,
        ConfigField::OdometerResolution,
        ConfigField::ReadingMin,
        ConfigField::ReadingMax,
        ConfigField::PitchMax,
        ConfigField::SpeedMax,
        ConfigField::MaxGapFrames,
        ConfigField::ShiftMode,
        ConfigField::NominalSpeed,
    ];
    /// The field's name in [`Config`] (and in the C struct).
    pub const fn name(self) -> &'static str {
        match self {
            ConfigField::SensorCount => "sensor_count",
            ConfigField::SensorSpacing => "sensor_spacing_m",
            ConfigField::SampleRate => "sample_rate_hz",
            ConfigField::SensorResolution => "sensor_resolution_m",
            ConfigField::PitchResolution => "pitch_resolution_rad",
            ConfigField::OdometerResolution => "odometer_resolution_m",
            ConfigField::ReadingMin => "reading_min_m",
            ConfigField::ReadingMax => "reading_max_m",
            ConfigField::PitchMax => "pitch_max_rad",
            ConfigField::SpeedMax => "speed_max_m_s",
            ConfigField::MaxGapFrames => "max_gap_frames",
            ConfigField::ShiftMode => "shift_mode",
            ConfigField::NominalSpeed => "nominal_speed_m_s",
        }
    }
}

/// A [`Config`] field outside its allowed range. Displays as one line:
/// `sensor_spacing_m = 0: must be in [0.1, 10] m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConfigError {
    /// The offending field.
    pub field: ConfigField,
    /// Its value as given.
    pub value: f64,
    /// The allowed range.
    pub allowed: &'static str,
}

impl ConfigError {
    const fn new(field: ConfigField, value: f64, allowed: &'static str) -> Self {
        ConfigError {
            field,
            value,
            allowed,
        }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} = {}: {}",
            self.field.name(),
            self.value,
            self.allowed
        )
    }
}

impl core::error::Error for ConfigError {}
