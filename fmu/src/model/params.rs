//! Every parameter of the model, in SI units, with the paper scenario as the default.
//!
//! Field names are the product's one vocabulary: the CLI option is the field name with
//! underscores turned into dashes (`--crack-position`), the FMI parameter is the field name.

use std::path::PathBuf;

/// Road surface under the wheels and sensors.
#[derive(Clone, Debug, PartialEq)]
pub enum RoadKind {
    /// Perfectly smooth road (height 0 everywhere).
    Smooth,
    /// ISO 8608 random carpet (inverse FFT, random phases), PSD level from [`RoadClass`].
    Iso,
    /// Measured profile from a CSV file: columns `x,elevation[,elevation2…]`, x in m from the
    /// bridge's left support (negative on the approach), elevations in m (one column a track).
    File(PathBuf),
}

/// ISO 8608 roughness level Gd(n0) at n0 = 0.1 cycle/m, waviness w = 2.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoadClass {
    /// The paper's class 'A' profile, Gd(n0) = 8e-6 m^3.
    Paper,
    A,
    B,
    C,
    D,
    E,
}

impl RoadClass {
    /// Gd(n0) in m^3 (m^2 / (cycle/m)): the paper's 8e-6, or the ISO class geometric mean.
    pub fn gd_n0(self) -> f64 {
        match self {
            RoadClass::Paper => 8e-6,
            RoadClass::A => 16e-6,
            RoadClass::B => 64e-6,
            RoadClass::C => 256e-6,
            RoadClass::D => 1024e-6,
            RoadClass::E => 4096e-6,
        }
    }
    /// Lower and upper bound of the class band for Gd(n0) in m^3 (ISO 8608 Table). For
    /// `Paper` the band of class A is returned.
    pub fn gd_band(self) -> (f64, f64) {
        let g = match self {
            RoadClass::Paper => RoadClass::A.gd_n0(),
            c => c.gd_n0(),
        };
        let lo = if matches!(self, RoadClass::A | RoadClass::Paper) {
            0.0
        } else {
            g / 2.0
        };
        (lo, 2.0 * g)
    }
    pub const NAMES: [&'static str; 6] = ["paper", "A", "B", "C", "D", "E"];
    pub fn name(self) -> &'static str {
        match self {
            RoadClass::Paper => "paper",
            RoadClass::A => "A",
            RoadClass::B => "B",
            RoadClass::C => "C",
            RoadClass::D => "D",
            RoadClass::E => "E",
        }
    }
    pub fn from_name(s: &str) -> Option<Self> {
        Some(match s {
            "paper" => RoadClass::Paper,
            "A" | "a" => RoadClass::A,
            "B" | "b" => RoadClass::B,
            "C" | "c" => RoadClass::C,
            "D" | "d" => RoadClass::D,
            "E" | "e" => RoadClass::E,
            _ => return None,
        })
    }
}

/// TSD sensor layout. Offsets from the CG in m, positive forward, front sensor first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SensorLayout {
    /// Sensors A, B, C at +2, 0, -2 m (section 3).
    Three,
    /// Sensors A…E at +2, +1, 0, -1, -2 m (section 5).
    Five,
}

impl SensorLayout {
    pub fn count(self) -> usize {
        match self {
            SensorLayout::Three => 3,
            SensorLayout::Five => 5,
        }
    }
    /// Sensor offsets from the CG (m, forward positive), front first.
    pub fn offsets(self) -> &'static [f64] {
        match self {
            SensorLayout::Three => &[2.0, 0.0, -2.0],
            SensorLayout::Five => &[2.0, 1.0, 0.0, -1.0, -2.0],
        }
    }
    /// Where each sensor sits in the 5-sensor layout (0 = A … 4 = E): the 3-sensor TSD's A, B,
    /// C are at the 5-sensor TSD's A, C, E. Keys each sensor's noise stream, so a sensor gets
    /// the same noise in either layout: a 3-sensor crossing is, bit for bit, sensors A, C, E of
    /// the 5-sensor crossing with the same other parameters (the sensors do not touch the
    /// dynamics).
    pub fn slots_in_five(self) -> &'static [usize] {
        match self {
            SensorLayout::Three => &[0, 2, 4],
            SensorLayout::Five => &[0, 1, 2, 3, 4],
        }
    }
    /// Distance between neighbouring sensors (m), from [`SensorLayout::offsets`] (equally
    /// spaced).
    pub fn spacing(self) -> f64 {
        let o = self.offsets();
        o[0] - o[1]
    }
}

/// Measurement noise added per eq. 12–13 to every sensor reading and to the measured pitch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Noise {
    None,
    /// Signal-to-noise ratio in dB, eq. 13, var(D) being the variance of that channel's
    /// noiseless record of the same crossing.
    SnrDb(f64),
    /// Absolute standard deviation in m (sensor readings) — the pitch channel gets
    /// `std / axle_spacing` rad.
    Std(f64),
}

/// Time integration scheme of the coupled system (eq. 7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Wilson-θ, θ = [`Params::wilson_theta`] (paper: 1.420815).
    Wilson,
    /// Newmark average acceleration (γ = 1/2, β = 1/4).
    Newmark,
}

/// All model parameters (SI). `Params::default()` is the paper scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    // --- bridge (section 2.1) ---
    /// Span of the simply supported beam, m.
    pub span: f64,
    /// Number of Hermite beam elements.
    pub elements: usize,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Density rho, kg/m^3.
    pub density: f64,
    /// Cross-section area A, m^2.
    pub area: f64,
    /// Second moment of area of the healthy section I0, m^4.
    pub inertia: f64,
    /// Section depth d, m (sets the Sinha crack zone, lc = 1.5 d).
    pub depth: f64,
    /// Rayleigh damping ratio on the first two modes of the simulated beam (eq. 4).
    pub damping_ratio: f64,
    // --- damage (Sinha crack) ---
    /// Crack depth / beam depth, 0 = healthy, in [0, 1).
    pub damage: f64,
    /// Crack position from the left support, m.
    pub crack_position: f64,
    // --- vehicle (section 2.2, Table 1) ---
    /// Sprung (body) mass m_s, kg.
    pub body_mass: f64,
    /// Pitch moment of inertia of the body about its CG, kg m^2 (not given by the paper).
    pub pitch_inertia: f64,
    /// Unsprung masses m_u1 (front), m_u2 (rear), kg.
    pub axle_mass: [f64; 2],
    /// Suspension stiffnesses k_s1, k_s2, N/m.
    pub suspension_stiffness: [f64; 2],
    /// Suspension damping c_s1, c_s2, N s/m.
    pub suspension_damping: [f64; 2],
    /// Tyre stiffnesses k_t1, k_t2, N/m.
    pub tyre_stiffness: [f64; 2],
    /// Axle spacing, m; the CG is in the middle.
    pub axle_spacing: f64,
    /// Vehicle speed, m/s (the FMU's `vehicle_speed` input starts at this value).
    pub speed: f64,
    /// Distance of the front axle before the left support at t = 0, m.
    pub approach_length: f64,
    /// Gravitational acceleration, m/s^2.
    pub gravity: f64,
    // --- road (section 2.3, 4.1) ---
    pub road: RoadKind,
    pub road_class: RoadClass,
    /// Tyre-patch moving-average length, m (0 disables). Applied to every profile.
    pub tyre_patch: f64,
    /// Seed of the road carpet (the same carpet for every crossing of a study).
    pub road_seed: u64,
    /// Number of transversely correlated carpet tracks.
    pub carpet_tracks: usize,
    /// Transverse distance between neighbouring carpet tracks, m.
    pub carpet_spacing: f64,
    /// Standard deviation of the vehicle's transverse position, m (track drawn per crossing).
    pub track_sigma: f64,
    /// Fixed track index (0-based, centre = carpet_tracks / 2; for a road file the elevation
    /// column, 0 = first); `None` draws it from N(0, track_sigma²) with `seed`.
    pub track: Option<usize>,
    // --- sensors (section 3) ---
    pub sensors: SensorLayout,
    /// Sensor height above the road at rest, m.
    pub standoff: f64,
    /// Sensor resolution, m per count: `Outputs::h_counts = round(h / sensor_resolution)`
    /// (the float readings `Outputs::h` are not quantised). Paper: 1 um, "nearest micron".
    pub sensor_resolution: f64,
    /// Resolution of the measured-pitch channel, rad per count.
    pub pitch_resolution: f64,
    /// Resolution of the odometer output, m per count.
    pub odometer_resolution: f64,
    // --- noise (eq. 12–13) ---
    pub noise: Noise,
    /// Seed of the crossing: track draw and noise streams.
    pub seed: u64,
    // --- integration (section 2.4) ---
    pub integrator: Integrator,
    /// Time step, s (paper: 1 ms, the 1 kHz scanning rate).
    pub dt: f64,
    /// Wilson θ (paper: 1.420815).
    pub wilson_theta: f64,
    /// Extra time simulated after the rear axle leaves the bridge, s.
    pub extra_time: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            span: 20.0,
            elements: 20,
            youngs_modulus: 35e9,
            density: 2446.0,
            area: 4.0,
            inertia: 0.3333,
            depth: 1.0,
            damping_ratio: 0.03,
            damage: 0.0,
            crack_position: 13.5,
            body_mass: 18_000.0,
            pitch_inertia: 24_000.0,
            axle_mass: [700.0, 700.0],
            suspension_stiffness: [400_000.0, 400_000.0],
            suspension_damping: [10_000.0, 10_000.0],
            tyre_stiffness: [1.75e6, 1.75e6],
            axle_spacing: 4.0,
            speed: 20.0,
            approach_length: 100.0,
            gravity: 9.81,
            road: RoadKind::Iso,
            road_class: RoadClass::Paper,
            tyre_patch: 0.24,
            road_seed: 1,
            carpet_tracks: 11,
            carpet_spacing: 0.1,
            track_sigma: 0.2,
            track: None,
            sensors: SensorLayout::Five,
            standoff: 0.5,
            sensor_resolution: 1e-6,
            pitch_resolution: 1e-8,
            odometer_resolution: 1e-6,
            noise: Noise::None,
            seed: 1,
            integrator: Integrator::Wilson,
            dt: 1e-3,
            wilson_theta: 1.420815,
            extra_time: 0.0,
        }
    }
}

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
    fn new(name: &'static str, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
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

/// The ranges [`Params::validate`] enforces, one constant per parameter; the FMU declares them
/// as `min`/`max` and checks them at `fmi2Set*` (`fmu::fmi::variables`). Physical ranges: wide
/// enough for any real bridge and vehicle, narrow enough that the FE matrices stay well
/// conditioned (1e-300 would pass a mere "positive" check and then break the eigen-solver /
/// factorisation). Cross-field conditions (`crack_position <= span`, `track < carpet_tracks`,
/// one noise kind) are checked by `validate` alone.
pub mod ranges {
    use super::Range;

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

    /// The range [`super::Params::validate`] checks the field `name` against (for `snr` the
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
}

/// Most steps of the noiseless pre-run that sizes an SNR noise ([`Noise::SnrDb`]): a crossing
/// with an SNR may have at most this many steps ([`Params::steps`]; 161 times the paper's
/// 6 200-step crossing, 1000 s at 1 ms). The pre-run keeps the sensor and pitch channels of
/// every sample, 48 bytes a step, so at most 48 MB; a longer crossing can use `noise_std`.
pub const MAX_PRE_RUN_STEPS: usize = 1_000_000;

/// Longest crossing [`Params::validate`] accepts, s ([`Params::end_time`]).
pub const MAX_END_TIME: f64 = 1e6;

/// Shortest beam element [`Params::validate`] accepts, m (`span / elements`): below it the
/// element matrices' powers of the length (up to the fourth) underflow and the mass matrix is
/// no longer positive definite.
pub const MIN_ELEMENT_LENGTH: f64 = 1e-3;

/// Allowed speed range (m/s), also for the FMU input `vehicle_speed`.
pub const SPEED_RANGE: (f64, f64) = (ranges::SPEED.lo, ranges::SPEED.hi);

/// Checks a vehicle speed: (0, 100] m/s; `name` is used in the error.
pub fn check_speed(name: &'static str, speed: f64) -> Result<(), ParamError> {
    ranges::SPEED.check_as(name, speed)
}

impl Params {
    /// Checks every parameter against [`ranges`] and the cross-field conditions; the error
    /// names the first offending one and its allowed range. (A road file is checked when the
    /// simulation is built.)
    pub fn validate(&self) -> Result<(), ParamError> {
        use ranges::*;
        SPAN.check(self.span)?;
        ELEMENTS.check_count(self.elements as u64)?;
        YOUNGS_MODULUS.check(self.youngs_modulus)?;
        DENSITY.check(self.density)?;
        AREA.check(self.area)?;
        INERTIA.check(self.inertia)?;
        DEPTH.check(self.depth)?;
        DAMPING_RATIO.check(self.damping_ratio)?;
        DAMAGE.check(self.damage)?;
        CRACK_POSITION.check(self.crack_position)?;
        Range::closed("crack_position", 0.0, self.span).check(self.crack_position)?;
        BODY_MASS.check(self.body_mass)?;
        PITCH_INERTIA.check(self.pitch_inertia)?;
        for (range, values) in [
            (AXLE_MASS, self.axle_mass),
            (SUSPENSION_STIFFNESS, self.suspension_stiffness),
            (SUSPENSION_DAMPING, self.suspension_damping),
            (TYRE_STIFFNESS, self.tyre_stiffness),
        ] {
            for v in values {
                range.check(v).map_err(|mut e| {
                    let shown: Vec<String> = values.iter().map(|&v| readable(v)).collect();
                    e.value = format!("[{}]", shown.join(", "));
                    e.allowed = format!("each {}", e.allowed);
                    e
                })?;
            }
        }
        AXLE_SPACING.check(self.axle_spacing)?;
        SPEED.check(self.speed)?;
        APPROACH_LENGTH.check(self.approach_length)?;
        GRAVITY.check(self.gravity)?;
        TYRE_PATCH.check(self.tyre_patch)?;
        CARPET_TRACKS.check_count(self.carpet_tracks as u64)?;
        CARPET_SPACING.check(self.carpet_spacing)?;
        TRACK_SIGMA.check(self.track_sigma)?;
        if let (Some(t), RoadKind::Iso) = (self.track, &self.road) {
            if t >= self.carpet_tracks {
                return Err(ParamError::new(
                    "track",
                    t,
                    format!(
                        "must be in [0, {}] (carpet_tracks - 1)",
                        self.carpet_tracks - 1
                    ),
                ));
            }
        }
        STANDOFF.check(self.standoff)?;
        SENSOR_RESOLUTION.check(self.sensor_resolution)?;
        PITCH_RESOLUTION.check(self.pitch_resolution)?;
        ODOMETER_RESOLUTION.check(self.odometer_resolution)?;
        match self.noise {
            Noise::None => {}
            Noise::SnrDb(s) => {
                SNR.check(s)?;
                SNR_USABLE.check(s)?;
            }
            Noise::Std(s) => NOISE_STD.check(s)?,
        }
        SEED.check_count(self.seed)?;
        ROAD_SEED.check_count(self.road_seed)?;
        DT.check(self.dt)?;
        WILSON_THETA.check(self.wilson_theta)?;
        EXTRA_TIME.check(self.extra_time)?;
        // Cross-field: a speed just above 0 (e.g. 5e-324 m/s) passes its own range but makes
        // the crossing last for ever (the planned road length would overflow).
        let end_time = self.end_time();
        let bounded = end_time <= MAX_END_TIME; // false for NaN too
        if !bounded {
            return Err(ParamError::new(
                "speed",
                readable(self.speed),
                format!(
                    "the crossing would last (approach_length + axle_spacing + span) / speed + \
                     extra_time = {} s; at most {} s",
                    readable(end_time),
                    readable(MAX_END_TIME)
                ),
            ));
        }
        // Cross-field: a span just above 0 (e.g. 2.2e-322 m) passes its own range but makes
        // the element matrices underflow (found by fuzzing the FMU state bytes).
        let element_length = self.span / self.elements as f64;
        let long_enough = element_length >= MIN_ELEMENT_LENGTH; // false for NaN too
        if !long_enough {
            return Err(ParamError::new(
                "span",
                readable(self.span),
                format!(
                    "span / elements = {} m per element; each element must be at least {} m \
                     long",
                    readable(element_length),
                    readable(MIN_ELEMENT_LENGTH)
                ),
            ));
        }
        // Cross-field: the SNR's noiseless pre-run has a cost limit (the fuzzer found that any
        // snr > 0 started one with no bound).
        if let Noise::SnrDb(snr) = self.noise {
            let steps = self.steps();
            if steps > MAX_PRE_RUN_STEPS {
                return Err(ParamError::new(
                    "snr",
                    readable(snr),
                    format!(
                        "an SNR noise is sized by a noiseless pre-run of the whole crossing: \
                         ((approach_length + axle_spacing + span) / speed + extra_time) / dt = \
                         {steps} steps here; at most {MAX_PRE_RUN_STEPS} (use noise_std, a \
                         larger dt or a shorter crossing)"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The parameters of the noiseless physics of this crossing, with `track` the track it
    /// runs on ([`crate::model::Simulation::track`]): no noise, the seed 0 and the track
    /// fixed. The seed enters a crossing only through the noise streams and the track draw
    /// (`track: None`), so two crossings whose keys are equal have the same noiseless record
    /// (for a road file: as long as the file is the same). The key of the SNR pre-run cache and
    /// of the harness's clean-crossing cache.
    pub fn noiseless_physics(&self, track: Option<usize>) -> Params {
        Params {
            noise: Noise::None,
            seed: 0,
            track: match self.road {
                RoadKind::Smooth => None,
                _ => track,
            },
            ..self.clone()
        }
    }

    /// The track [`crate::model::Simulation::track`] will be, without building the
    /// simulation, for an ISO road (`track` fixed, or drawn from `seed`'s track stream); None
    /// for a smooth road or a road file (its number of tracks is in the file).
    pub fn iso_track(&self) -> Option<usize> {
        use crate::model::{noise, road};
        match (&self.road, self.track) {
            (RoadKind::Iso, Some(t)) => Some(t),
            (RoadKind::Iso, None) => Some(road::draw_track(
                &mut noise::crossing_rng(self.seed, noise::TRACK_STREAM),
                self.carpet_tracks,
                self.carpet_spacing,
                self.track_sigma,
            )),
            _ => None,
        }
    }

    /// Position of the body's CG (m from the left support) for the front axle at `x_front`:
    /// the CG is midway between the axles.
    pub fn cg_position(&self, x_front: f64) -> f64 {
        x_front - self.axle_spacing / 2.0
    }

    /// Time (s) at which the rear axle leaves the bridge at the constant `speed`, plus
    /// `extra_time`: `(approach_length + axle_spacing + span) / speed + extra_time`.
    pub fn end_time(&self) -> f64 {
        (self.approach_length + self.axle_spacing + self.span) / self.speed + self.extra_time
    }

    /// Number of nominal steps of a whole crossing: the first grid point at or after
    /// [`Params::end_time`] (tolerance 1e-9 dt).
    pub fn steps(&self) -> usize {
        (self.end_time() / self.dt - 1e-9).ceil().max(0.0) as usize
    }
}
