//! Every parameter of the model, in SI units, with the paper scenario as the default.
//!
//! Field names are the product's one vocabulary: the CLI option is the field name with
//! underscores turned into dashes (`--crack-position`), the FMI parameter is the field name.

use super::ranges::{self, ParamError};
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
