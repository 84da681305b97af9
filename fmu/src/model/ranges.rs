//! The range machinery of the parameters: [`Range`] (an interval, its checks and its text in
//! messages and in the FMU's variable descriptions), [`ParamError`], [`readable`] numbers, and
//! the ranges themselves, one constant per parameter.
//!
//! The ranges [`Params::validate`] enforces, one constant per parameter; the FMU declares them
//! as `min`/`max` and checks them at `fmi2Set*` (`fmu::fmi::variables`). Physical ranges: wide
//! enough for any real bridge and vehicle, narrow enough that the FE matrices stay well
//! conditioned (1e-300 would pass a mere "positive" check and then break the eigen-solver /
//! factorisation). Cross-field conditions (`crack_position <= span`, `track < carpet_tracks`,
//! one noise kind) are checked by `validate` alone.

#[cfg(doc)]
use super::params::Params;

/// A number as messages show it: the shortest text that reads back as `v`, plain for the
/// magnitudes people write plainly (`0.3`, `20`, `10000`, the integer `2147483647`), with an
/// exponent otherwise (`1e-6`, `3.5e10`, `1e300`, `2.2250738585072014e-308`), so no message
/// carries a 300-digit number.
///
/// ```
/// use fmu::model::readable;
///
/// assert_eq!(readable(0.3), "0.3");
/// assert_eq!(readable(-5.0), "-5");
/// assert_eq!(readable(2147483647.0), "2147483647");
/// assert_eq!(readable(1e-6), "1e-6");
/// assert_eq!(readable(35e9), "3.5e10");
/// assert_eq!(readable(1e300), "1e300");
/// assert_eq!(readable(f64::MIN_POSITIVE), "2.2250738585072014e-308");
/// assert_eq!(readable(f64::NEG_INFINITY), "-inf");
/// ```
pub fn readable(v: f64) -> String {
    let a = v.abs();
    let plain = format!("{v}");
    let integer = v.fract() == 0.0 && a < 9.007_199_254_740_992e15;
    if !v.is_finite() || v == 0.0 || (1e-4..1e6).contains(&a) {
        return plain;
    }
    // An integer is plain unless it is round (six or more trailing zeros: 1e9, 35e9).
    if integer && !plain.ends_with("000000") {
        return plain;
    }
    format!("{v:e}")
}

/// A parameter outside its allowed range. Displays as one line naming it and the range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{name} = {value}: {allowed}")]
pub struct ParamError {
    /// Field name (= FMI variable name; CLI option with dashes).
    pub name: &'static str,
    /// The offending value as given.
    pub value: String,
    /// The allowed range, e.g. "must be in [0, 1)".
    pub allowed: String,
}

impl ParamError {
    pub(crate) fn new(
        name: &'static str,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        ParamError {
            name,
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// An allowed interval `lo <(=) value <(=) hi`; an infinite `hi` means no upper bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Parameter name (the `Params` field; for an array field, each element).
    pub name: &'static str,
    pub lo: f64,
    /// `lo` itself is not allowed.
    pub lo_open: bool,
    pub hi: f64,
    /// `hi` itself is not allowed.
    pub hi_open: bool,
}

impl Range {
    pub const fn new(name: &'static str, lo: f64, lo_open: bool, hi: f64, hi_open: bool) -> Range {
        Range {
            name,
            lo,
            lo_open,
            hi,
            hi_open,
        }
    }
    /// `[lo, hi]`.
    pub const fn closed(name: &'static str, lo: f64, hi: f64) -> Range {
        Range::new(name, lo, false, hi, false)
    }
    /// `(lo, hi]`.
    pub const fn above(name: &'static str, lo: f64, hi: f64) -> Range {
        Range::new(name, lo, true, hi, false)
    }

    /// Whether `v` is inside (NaN never is).
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        let below = if self.hi_open {
            v < self.hi
        } else {
            v <= self.hi
        };
        above && below
    }

    /// The interval as written in messages: `[0, 1)`, `(0, 10000]`, `[1e-6, 0.1]`, `>= -1`
    /// (bounds shown by [`readable`]).
    pub fn interval(&self) -> String {
        let lo = if self.lo_open { "(" } else { "[" };
        if self.hi.is_infinite() {
            format!(
                "{} {}",
                if self.lo_open { ">" } else { ">=" },
                readable(self.lo)
            )
        } else {
            let hi = if self.hi_open { ")" } else { "]" };
            format!("{lo}{}, {}{hi}", readable(self.lo), readable(self.hi))
        }
    }

    /// The condition in words for `name`: `0 < span <= 10000` (exclusive bounds are `<`).
    /// The text of the FMU's variable descriptions (`modelDescription.xml`, whose GUID it is
    /// part of), bounds written out in full.
    pub fn condition(&self, name: &str) -> String {
        let lo = if self.lo_open { "<" } else { "<=" };
        if self.hi.is_infinite() {
            format!("{} {lo} {name}", self.lo)
        } else {
            let hi = if self.hi_open { "<" } else { "<=" };
            format!("{} {lo} {name} {hi} {}", self.lo, self.hi)
        }
    }

    /// "must be in [lo, hi]" (or "must be >= lo" without an upper bound).
    pub fn allowed(&self) -> String {
        if self.hi.is_infinite() {
            format!("must be {}", self.interval())
        } else {
            format!("must be in {}", self.interval())
        }
    }

    /// Checks `v`, the error naming `name` (a variable such as `axle_mass1` for this range).
    pub fn check_as(&self, name: &'static str, v: f64) -> Result<(), ParamError> {
        if self.contains(v) {
            Ok(())
        } else {
            Err(ParamError::new(name, readable(v), self.allowed()))
        }
    }

    /// Checks `v` under this range's own name.
    pub fn check(&self, v: f64) -> Result<(), ParamError> {
        self.check_as(self.name, v)
    }

    /// Checks a count or seed (shown as the integer it is).
    pub fn check_count(&self, v: u64) -> Result<(), ParamError> {
        if self.contains(v as f64) {
            Ok(())
        } else {
            Err(ParamError::new(self.name, v, self.allowed()))
        }
    }
}

pub const SPAN: Range = Range::above("span", 0.0, 1e4);
pub const ELEMENTS: Range = Range::closed("elements", 1.0, 1000.0);
pub const YOUNGS_MODULUS: Range = Range::closed("youngs_modulus", 1e6, 1e13);
pub const DENSITY: Range = Range::closed("density", 1.0, 1e5);
pub const AREA: Range = Range::closed("area", 1e-4, 1e3);
pub const INERTIA: Range = Range::closed("inertia", 1e-8, 1e4);
pub const DEPTH: Range = Range::closed("depth", 1e-3, 100.0);
pub const DAMPING_RATIO: Range = Range::new("damping_ratio", 0.0, false, 1.0, true);
pub const DAMAGE: Range = Range::new("damage", 0.0, false, 1.0, true);
/// Also at most `span` (cross-field); statically at most the largest span.
pub const CRACK_POSITION: Range = Range::closed("crack_position", 0.0, SPAN.hi);
pub const BODY_MASS: Range = Range::closed("body_mass", 1.0, 1e7);
pub const PITCH_INERTIA: Range = Range::closed("pitch_inertia", 1.0, 1e9);
pub const AXLE_MASS: Range = Range::closed("axle_mass", 1.0, 1e5);
pub const SUSPENSION_STIFFNESS: Range = Range::closed("suspension_stiffness", 1.0, 1e10);
pub const SUSPENSION_DAMPING: Range = Range::closed("suspension_damping", 0.0, 1e9);
pub const TYRE_STIFFNESS: Range = Range::closed("tyre_stiffness", 1e3, 1e11);
pub const AXLE_SPACING: Range = Range::above("axle_spacing", 0.0, 100.0);
/// Also the FMU input `vehicle_speed`.
pub const SPEED: Range = Range::above("speed", 0.0, 100.0);
pub const APPROACH_LENGTH: Range = Range::closed("approach_length", 0.0, 1e4);
pub const GRAVITY: Range = Range::closed("gravity", 0.0, 100.0);
pub const TYRE_PATCH: Range = Range::closed("tyre_patch", 0.0, 10.0);
pub const CARPET_TRACKS: Range = Range::closed("carpet_tracks", 1.0, 101.0);
pub const CARPET_SPACING: Range = Range::above("carpet_spacing", 0.0, 10.0);
pub const TRACK_SIGMA: Range = Range::closed("track_sigma", 0.0, 100.0);
pub const STANDOFF: Range = Range::closed("standoff", -1e3, 1e3);
pub const SENSOR_RESOLUTION: Range = Range::above("sensor_resolution", 0.0, 1.0);
pub const PITCH_RESOLUTION: Range = Range::above("pitch_resolution", 0.0, 1.0);
pub const ODOMETER_RESOLUTION: Range = Range::above("odometer_resolution", 0.0, 1e3);
/// `Noise::SnrDb`; 0 dB is refused: the FMU's `snr = 0` means "no noise".
pub const SNR: Range = Range::above("snr", 0.0, 300.0);
/// The SNRs a crossing accepts, checked by `Params::validate` (at the FMU's
/// initialisation): 1 ..= 300 dB. [`SNR`] is what the FMU declares and checks at
/// `fmi2SetReal` (its `min`/`max` in modelDescription.xml, kept so the XML and its GUID do
/// not change); below 1 dB (the fuzzer's snr = 4e-323) the noise is as large as the signal
/// and the value is a typo, not a measurement.
pub const SNR_USABLE: Range = Range::closed("snr", 1.0, 300.0);
/// `Noise::Std`, m.
pub const NOISE_STD: Range = Range::closed("noise_std", 0.0, 1.0);
/// Seeds travel as FMI Integers (i32): kept in its non-negative range so the FMU and the
/// in-process model see the same seed.
pub const SEED: Range = Range::closed("seed", 0.0, i32::MAX as f64);
pub const ROAD_SEED: Range = Range::closed("road_seed", 0.0, i32::MAX as f64);
pub const DT: Range = Range::closed("dt", 1e-6, 0.1);
pub const WILSON_THETA: Range = Range::closed("wilson_theta", 1.37, 3.0);
pub const EXTRA_TIME: Range = Range::closed("extra_time", 0.0, 1e4);

/// The range [`Params::validate`] checks the field `name` against (for `snr` the
/// usable one, [`SNR_USABLE`]; an array field's range holds for each element).
///
/// ```
/// use fmu::model::ranges;
///
/// assert_eq!(ranges::of("damage").unwrap().interval(), "[0, 1)");
/// assert_eq!(ranges::of("snr").unwrap().interval(), "[1, 300]");
/// assert!(ranges::of("road").is_none());
/// ```
pub fn of(name: &str) -> Option<Range> {
    if name == SNR_USABLE.name {
        return Some(SNR_USABLE);
    }
    ALL.iter().copied().find(|r| r.name == name)
}

/// Every range above (tests, tools).
pub const ALL: &[Range] = &[
    SPAN,
    ELEMENTS,
    YOUNGS_MODULUS,
    DENSITY,
    AREA,
    INERTIA,
    DEPTH,
    DAMPING_RATIO,
    DAMAGE,
    CRACK_POSITION,
    BODY_MASS,
    PITCH_INERTIA,
    AXLE_MASS,
    SUSPENSION_STIFFNESS,
    SUSPENSION_DAMPING,
    TYRE_STIFFNESS,
    AXLE_SPACING,
    SPEED,
    APPROACH_LENGTH,
    GRAVITY,
    TYRE_PATCH,
    CARPET_TRACKS,
    CARPET_SPACING,
    TRACK_SIGMA,
    STANDOFF,
    SENSOR_RESOLUTION,
    PITCH_RESOLUTION,
    ODOMETER_RESOLUTION,
    SNR,
    NOISE_STD,
    SEED,
    ROAD_SEED,
    DT,
    WILSON_THETA,
    EXTRA_TIME,
];
