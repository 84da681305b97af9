//! The FMU's variable table: the one source of truth for every FMI variable (name, value
//! reference, type, causality, unit, description, start value, and how it reads and writes the
//! model). `modelDescription.xml` is generated from it ([`super::model_description`], through
//! the layer's descriptors, [`scalar_variables`]); start
//! values are read from `Params::default()` (the paper scenario), never written twice.
//!
//! Value references are the row index in [`VARIABLES`]. Names follow the product vocabulary:
//! a parameter is named as its `Params` field (arrays get a 1-based suffix: `axle_mass1` is the
//! front axle), an output as its `tsd simulate` CSV column.
//!
//! Parameters that are not a plain `Params` field:
//! - `road` (String): `smooth`, `iso` or `file:PATH`. A relative PATH is resolved inside the
//!   FMU's `resources/` directory, an absolute one is used as it is.
//! - `road_class` (String): `paper` (Gd(n0) = 8e-6 m^3, the default) or an ISO class `A`…`E`.
//! - `sensors` (Integer): 3 or 5. `track` (Integer): -1 draws the track from the normal
//!   distribution of transverse position (seeded by `seed`), 0… fixes it.
//! - `integrator` (String): `wilson` or `newmark`.
//! - Noise: `snr` (Real, dB, eq. 13) and `noise_std` (Real, m); 0 switches each off, at most one
//!   of them may be non-zero (the CLI's `--snr` / `--noise-std`).
//! - Seeds (`seed`, `road_seed`) are Integers in [0, 2^31 - 1].
//!
//! Ranges: every range `Params::validate` enforces comes from [`crate::model::ranges`]; a
//! variable's [`Allowed`] is declared as `min`/`max` in `modelDescription.xml` (an exclusive
//! bound is written out in the description) and checked by `fmi2Set*`, where the value alone
//! decides. Cross-field conditions stay at `fmi2ExitInitializationMode`.

use crate::model::spellings::RoadSpellingError;
use crate::model::{
    ranges, readable, Integrator, Noise, Outputs, ParamError, Params, Range, RoadClass, RoadKind,
    SensorLayout,
};
use fmi2::allowed::Allowed;
use fmi2::description::{Initial, Unit, Variability};
use fmi2::variables::Value;
use frame_channels::CHANNELS;
use std::path::Path;
use std::sync::LazyLock;

pub use fmi2::description::{BaseType, Causality};

/// What the FMU's parameters look like to an importer: the FMI-side values, some of which are
/// combined when the model's [`Params`] are built ([`ParameterValues::to_params`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterValues {
    /// Every plain parameter lives here directly.
    pub params: Params,
    /// `road` as given (`smooth`, `iso`, `file:PATH`); resolved by [`ParameterValues::to_params`].
    pub road: String,
    /// `snr` in dB; 0 = off.
    pub snr: f64,
    /// `noise_std` in m; 0 = off.
    pub noise_std: f64,
    /// `vehicle_speed` if the importer set it; otherwise the input follows `speed`.
    pub vehicle_speed: Option<f64>,
}

impl Default for ParameterValues {
    /// The start values: the paper scenario, `Params::default()`.
    fn default() -> Self {
        ParameterValues::from_params(&Params::default())
    }
}

impl ParameterValues {
    /// The FMI values that stand for `params` (the inverse of [`ParameterValues::to_params`] for a road
    /// given by an absolute path); an importer sets every parameter from this.
    pub fn from_params(params: &Params) -> ParameterValues {
        let road = params.road.spelling();
        let (snr, noise_std) = match params.noise {
            Noise::None => (0.0, 0.0),
            Noise::SnrDb(db) => (db, 0.0),
            Noise::Std(s) => (0.0, s),
        };
        ParameterValues {
            params: params.clone(),
            road,
            snr,
            noise_std,
            vehicle_speed: None,
        }
    }

    /// The current value of the `vehicle_speed` input, m/s.
    pub fn vehicle_speed(&self) -> f64 {
        self.vehicle_speed.unwrap_or(self.params.speed)
    }

    /// The model parameters these FMI values stand for. `resources` is the FMU's unpacked
    /// `resources/` directory (for relative `file:` roads).
    pub fn to_params(&self, resources: Option<&Path>) -> Result<Params, ParamError> {
        let mut params = self.params.clone();
        params.road = parse_road(&self.road, resources)?;
        params.noise = match (self.snr, self.noise_std) {
            (snr, std) if snr != 0.0 && std != 0.0 => {
                return Err(ParamError {
                    name: "snr",
                    value: format!("{} (with noise_std = {})", readable(snr), readable(std)),
                    allowed: "snr and noise_std are alternatives: set at most one of them \
                              non-zero"
                        .into(),
                })
            }
            (snr, _) if snr != 0.0 => Noise::SnrDb(snr),
            (_, std) if std != 0.0 => Noise::Std(std),
            _ => Noise::None,
        };
        Ok(params)
    }
}

const ROAD_ALLOWED: &str = "must be \"smooth\", \"iso\" or \"file:PATH\" (PATH relative to the \
                            FMU's resources/ or absolute)";

fn parse_road(text: &str, resources: Option<&Path>) -> Result<RoadKind, ParamError> {
    RoadKind::parse(text, resources).map_err(|e| ParamError {
        name: "road",
        value: format!("\"{text}\""),
        allowed: match e {
            RoadSpellingError::Unknown => ROAD_ALLOWED.into(),
            RoadSpellingError::RelativeWithoutBase => {
                "a relative profile path needs the FMU's resource location, and \
                 fmi2Instantiate got none (give an absolute path)"
                    .into()
            }
        },
    })
}

/// `track`: -1 draws the track, 0.. fixes it (its upper bound depends on the road: checked at
/// initialization).
const TRACK: Range = Range::new("track", -1.0, false, f64::INFINITY, false);

/// The values a row accepts: a model range ([`crate::model::ranges`]) as the layer's
/// [`Allowed`], which declares it as `min`/`max` and checks it before the row's setter.
pub const fn within(range: Range) -> Allowed {
    Allowed::new(range.lo, range.lo_open, range.hi, range.hi_open)
}

/// The sentence a ranged variable's description ends with: "Allowed: 0 < span <= 10000."
/// (for `snr` and `noise_std`: "Allowed: snr = 0 (off) or 0 < snr <= 300.").
fn sentence(allowed: &Allowed, name: &str) -> String {
    let condition = allowed.condition(name);
    if allowed.zero_is_off {
        format!("Allowed: {name} = 0 (off) or {condition}.")
    } else {
        format!("Allowed: {condition}.")
    }
}

/// A row of the bridge's table.
pub type Variable = fmi2::variables::Variable<ParameterValues, Outputs>;
/// How a row of the bridge's table reads and writes.
pub type Access = fmi2::variables::Access<ParameterValues, Outputs>;
/// The bridge's table.
pub type Table = fmi2::variables::Table<ParameterValues, Outputs>;

impl From<ParamError> for String {
    fn from(e: ParamError) -> String {
        e.to_string()
    }
}

/// The description with the allowed values appended (XML, documentation).
fn full_description(name: &str, description: &str, allowed: Option<Allowed>) -> String {
    match &allowed {
        Some(a) => format!("{description}. {}", sentence(a, name)),
        None => description.to_string(),
    }
}

/// A count or seed the table has checked against its range (whose lower bound is >= 0).
fn non_negative(v: i32) -> u64 {
    u64::try_from(v).unwrap_or(0)
}

/// A fixed parameter (`initial="exact"`).
fn parameter(
    name: &'static str,
    unit: Option<&'static str>,
    description: &str,
    allowed: Option<Allowed>,
    access: Access,
) -> Variable {
    Variable::new(
        name,
        Causality::Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        access,
    )
    .described(full_description(name, description, allowed))
    .with_unit(unit)
    .with_allowed(allowed)
}

fn real_parameter(
    name: &'static str,
    unit: Option<&'static str>,
    description: &str,
    allowed: Allowed,
    get: fn(&ParameterValues) -> f64,
    set: fn(&mut ParameterValues, f64) -> Result<(), String>,
) -> Variable {
    parameter(
        name,
        unit,
        description,
        Some(allowed),
        Access::Real { get, set },
    )
}

fn int_param(
    name: &'static str,
    description: &str,
    allowed: Option<Allowed>,
    get: fn(&ParameterValues) -> i32,
    set: fn(&mut ParameterValues, i32) -> Result<(), String>,
) -> Variable {
    parameter(
        name,
        None,
        description,
        allowed,
        Access::Integer { get, set },
    )
}

fn string_param(
    name: &'static str,
    description: &str,
    get: fn(&ParameterValues) -> String,
    set: fn(&mut ParameterValues, &str) -> Result<(), String>,
) -> Variable {
    parameter(name, None, description, None, Access::String { get, set })
}

/// An output (`initial="calculated"`; Reals continuous, Integers discrete).
fn output(
    name: &'static str,
    unit: Option<&'static str>,
    description: &str,
    access: Access,
) -> Variable {
    let variability = match access {
        Access::RealOutput(_) => Variability::Continuous,
        _ => Variability::Discrete,
    };
    Variable::new(
        name,
        Causality::Output,
        variability,
        Some(Initial::Calculated),
        access,
    )
    .described(description)
    .with_unit(unit)
}

/// Units used by the table, with their SI base-unit exponents (kg, m, s, rad).
pub const UNITS: &[Unit] = &[
    Unit::si("m", 0, 1, 0, 0),
    Unit::si("m2", 0, 2, 0, 0),
    Unit::si("m4", 0, 4, 0, 0),
    Unit::si("s", 0, 0, 1, 0),
    Unit::si("m/s", 0, 1, -1, 0),
    Unit::si("m/s2", 0, 1, -2, 0),
    Unit::si("rad", 0, 0, 0, 1),
    Unit::si("kg", 1, 0, 0, 0),
    Unit::si("kg/m3", 1, -3, 0, 0),
    Unit::si("kg.m2", 1, 2, 0, 0),
    Unit::si("N", 1, 1, -2, 0),
    Unit::si("N/m", 1, 0, -2, 0),
    Unit::si("N.s/m", 1, 0, -1, 0),
    Unit::si("Pa", 1, -1, -2, 0),
    Unit::si("dB", 0, 0, 0, 0),
];

macro_rules! real_param {
    ($name:literal, $unit:expr, $desc:literal, $field:ident $([$i:literal])?, $range:ident) => {
        real_parameter(
            $name,
            $unit,
            $desc,
            within(ranges::$range),
            |c| c.params.$field $([$i])?,
            |c, v| {
                c.params.$field $([$i])? = v;
                Ok(())
            },
        )
    };
}

macro_rules! real_out {
    ($name:literal, $unit:literal, $desc:literal, $($field:tt)+) => {
        output($name, Some($unit), $desc, Access::RealOutput(|o| o.$($field)+))
    };
}

macro_rules! int_out {
    ($name:expr, $desc:literal, $($field:tt)+) => {
        output($name, None, $desc, Access::IntegerOutput(|o| o.$($field)+))
    };
}

const M: Option<&str> = Some("m");
const KG: Option<&str> = Some("kg");

/// Every variable, in value-reference order (vr = index); start values from
/// `ParameterValues::default()`.
pub static VARIABLES: LazyLock<Table> = LazyLock::new(|| {
    Table::new(rows(), &ParameterValues::default(), UNITS).numbers_written_by(readable)
});

/// The allowed values of the variable `vr` of a parameter or input (`None`: the row's own
/// check), as the table checks them and the XML declares them.
pub fn allowed(vr: u32) -> Option<Allowed> {
    VARIABLES.get(vr as usize).and_then(|v| v.allowed)
}

#[rustfmt::skip]
fn rows() -> Vec<Variable> {
    vec![

        // --- bridge (paper section 2.1) ---
        real_param!("span", M, "Span of the simply supported beam", span, SPAN),
        int_param(
            "elements",
            "Number of Hermite beam elements",
            Some(within(ranges::ELEMENTS)),
            |c| c.params.elements as i32,
            |c, v| {
                c.params.elements = non_negative(v) as usize;
                Ok(())
            },
        ),
        real_param!("youngs_modulus", Some("Pa"), "Young's modulus E of the beam", youngs_modulus, YOUNGS_MODULUS),
        real_param!("density", Some("kg/m3"), "Density rho of the beam", density, DENSITY),
        real_param!("area", Some("m2"), "Cross-section area A of the beam", area, AREA),
        real_param!("inertia", Some("m4"), "Second moment of area I0 of the healthy section", inertia, INERTIA),
        real_param!("depth", M, "Section depth d (Sinha crack zone lc = 1.5 d)", depth, DEPTH),
        real_param!("damping_ratio", None, "Rayleigh damping ratio on the first two beam modes (eq. 4)", damping_ratio, DAMPING_RATIO),
        // --- damage ---
        real_param!("damage", None, "Sinha crack: crack depth / beam depth, 0 = healthy", damage, DAMAGE),
        real_param!("crack_position", M, "Crack position from the left support, at most span (checked at initialization)", crack_position, CRACK_POSITION),
        // --- vehicle (section 2.2, Table 1) ---
        real_param!("body_mass", KG, "Sprung (body) mass m_s", body_mass, BODY_MASS),
        real_param!("pitch_inertia", Some("kg.m2"), "Pitch moment of inertia of the body about its CG (not given by the paper)", pitch_inertia, PITCH_INERTIA),
        real_param!("axle_mass1", KG, "Front unsprung mass m_u1", axle_mass[0], AXLE_MASS),
        real_param!("axle_mass2", KG, "Rear unsprung mass m_u2", axle_mass[1], AXLE_MASS),
        real_param!("suspension_stiffness1", Some("N/m"), "Front suspension stiffness k_s1", suspension_stiffness[0], SUSPENSION_STIFFNESS),
        real_param!("suspension_stiffness2", Some("N/m"), "Rear suspension stiffness k_s2", suspension_stiffness[1], SUSPENSION_STIFFNESS),
        real_param!("suspension_damping1", Some("N.s/m"), "Front suspension damping c_s1", suspension_damping[0], SUSPENSION_DAMPING),
        real_param!("suspension_damping2", Some("N.s/m"), "Rear suspension damping c_s2", suspension_damping[1], SUSPENSION_DAMPING),
        real_param!("tyre_stiffness1", Some("N/m"), "Front tyre stiffness k_t1", tyre_stiffness[0], TYRE_STIFFNESS),
        real_param!("tyre_stiffness2", Some("N/m"), "Rear tyre stiffness k_t2", tyre_stiffness[1], TYRE_STIFFNESS),
        real_param!("axle_spacing", M, "Axle spacing; the CG is in the middle", axle_spacing, AXLE_SPACING),
        real_param!("speed", Some("m/s"), "Vehicle speed; the start value of the vehicle_speed input", speed, SPEED),
        real_param!("approach_length", M, "Distance of the front axle before the left support at t = 0", approach_length, APPROACH_LENGTH),
        real_param!("gravity", Some("m/s2"), "Gravitational acceleration", gravity, GRAVITY),
        // --- road (sections 2.3, 4.1) ---
        string_param(
            "road",
            "Road profile: smooth | iso | file:PATH (CSV x,elevation[,elevation2...]; a relative PATH is inside the FMU's resources/, else absolute)",
            |c| c.road.clone(),
            |c, v| {
                // Checked now for the form; the path is resolved and read at initialization.
                parse_road(v, Some(Path::new("/")))?;
                c.road = v.to_string();
                Ok(())
            },
        ),
        string_param(
            "road_class",
            "ISO 8608 roughness: paper (Gd(n0) = 8e-6 m3, the paper's class A) | A | B | C | D | E (class geometric means)",
            |c| c.params.road_class.name().to_string(),
            |c, v| {
                c.params.road_class = RoadClass::from_name(v).ok_or_else(|| ParamError {
                    name: "road_class",
                    value: format!("\"{v}\""),
                    allowed: format!("must be one of {}", RoadClass::NAMES.join(", ")),
                })?;
                Ok(())
            },
        ),
        real_param!("tyre_patch", M, "Tyre-patch moving-average length (0 disables)", tyre_patch, TYRE_PATCH),
        int_param(
            "road_seed",
            "Seed of the random road carpet",
            Some(within(ranges::ROAD_SEED)),
            |c| c.params.road_seed as i32,
            |c, v| {
                c.params.road_seed = non_negative(v);
                Ok(())
            },
        ),
        int_param(
            "carpet_tracks",
            "Number of transversely correlated carpet tracks",
            Some(within(ranges::CARPET_TRACKS)),
            |c| c.params.carpet_tracks as i32,
            |c, v| {
                c.params.carpet_tracks = non_negative(v) as usize;
                Ok(())
            },
        ),
        real_param!("carpet_spacing", M, "Transverse distance between neighbouring carpet tracks", carpet_spacing, CARPET_SPACING),
        real_param!("track_sigma", M, "Standard deviation of the transverse position (track drawn per crossing)", track_sigma, TRACK_SIGMA),
        int_param(
            "track",
            "Carpet track: -1 draws it from the normal distribution (seed), 0..carpet_tracks-1 fixes it (centre = carpet_tracks / 2)",
            Some(within(TRACK)),
            |c| c.params.track.map_or(-1, |t| t as i32),
            |c, v| {
                c.params.track = usize::try_from(v).ok();
                Ok(())
            },
        ),
        // --- sensors (section 3) ---
        int_param(
            "sensors",
            "TSD sensor layout: 3 (at +2, 0, -2 m from the CG) or 5 (at +2, +1, 0, -1, -2 m)",
            None,
            |c| c.params.sensors.count() as i32,
            |c, v| {
                c.params.sensors = match SensorLayout::from_count(v.into()) {
                    Some(layout) => layout,
                    None => {
                        return Err(ParamError {
                            name: "sensors",
                            value: v.to_string(),
                            allowed: format!("must be {}", SensorLayout::COUNTS),
                        }
                        .into())
                    }
                };
                Ok(())
            },
        ),
        real_param!("standoff", M, "Sensor height above the road at rest (h in eq. 8-10)", standoff, STANDOFF),
        real_param!("sensor_resolution", M, "Sensor resolution: one count of h*_counts = round(h* / sensor_resolution)", sensor_resolution, SENSOR_RESOLUTION),
        real_param!("pitch_resolution", Some("rad"), "Measured-pitch resolution: one count of pitch_counts = round(pitch_measured / pitch_resolution)", pitch_resolution, PITCH_RESOLUTION),
        real_param!("odometer_resolution", M, "Odometer resolution: one count of odometer_counts", odometer_resolution, ODOMETER_RESOLUTION),
        // --- noise (eq. 12-13) ---
        real_parameter(
            "snr",
            Some("dB"),
            "Signal-to-noise ratio of the added white noise (eq. 13, paper: 75); 0 = off; exclusive with noise_std",
            within(ranges::SNR).or_off(),
            |c| c.snr,
            |c, v| {
                c.snr = v;
                Ok(())
            },
        ),
        real_parameter(
            "noise_std",
            M,
            "Absolute standard deviation of the added white noise on the sensor readings (pitch: noise_std / axle_spacing rad); 0 = off; exclusive with snr",
            within(ranges::NOISE_STD).or_off(),
            |c| c.noise_std,
            |c, v| {
                c.noise_std = v;
                Ok(())
            },
        ),
        int_param(
            "seed",
            "Seed of the crossing (track draw and noise streams)",
            Some(within(ranges::SEED)),
            |c| c.params.seed as i32,
            |c, v| {
                c.params.seed = non_negative(v);
                Ok(())
            },
        ),
        // --- integration (section 2.4) ---
        string_param(
            "integrator",
            "Time integration of the coupled system (eq. 7): wilson (Wilson-theta) | newmark (average acceleration)",
            |c| c.params.integrator.name().into(),
            |c, v| {
                c.params.integrator = match Integrator::from_name(v) {
                    Some(i) => i,
                    None => {
                        return Err(ParamError {
                            name: "integrator",
                            value: format!("\"{v}\""),
                            allowed: "must be \"wilson\" or \"newmark\"".into(),
                        }
                        .into())
                    }
                };
                Ok(())
            },
        ),
        real_param!("dt", Some("s"), "Internal time step of the integrator (paper: 1 ms); communication steps need not be multiples of it", dt, DT),
        real_param!("wilson_theta", None, "Wilson theta (paper: 1.420815)", wilson_theta, WILSON_THETA),
        real_param!("extra_time", Some("s"), "Time simulated after the rear axle leaves the bridge (sets the default stop time)", extra_time, EXTRA_TIME),
        // --- input ---
        Variable::new(
            "vehicle_speed",
            Causality::Input,
            Variability::Continuous,
            None,
            Access::Real {
                get: |c: &ParameterValues| c.vehicle_speed(),
                set: |c: &mut ParameterValues, v| {
                    c.vehicle_speed = Some(v);
                    Ok(())
                },
            },
        )
        .described(full_description(
            "vehicle_speed",
            "Vehicle speed, may change at every communication point; the position integrates it. Follows the speed parameter unless set",
            Some(within(ranges::SPEED)),
        ))
        .with_unit(Some("m/s"))
        .with_allowed(Some(within(ranges::SPEED))),
        // --- outputs: the tsd simulate CSV columns ---
        real_out!("x_front", "m", "Front-axle position from the bridge's left support (negative on the approach)", x_front),
        real_out!("bounce", "m", "Body bounce at the CG, up-positive", bounce),
        real_out!("pitch", "rad", "Body pitch, positive nose-up", pitch),
        real_out!("axle1", "m", "Front axle hop, up-positive", axle[0]),
        real_out!("axle2", "m", "Rear axle hop, up-positive", axle[1]),
        real_out!("force1", "N", "Front tyre contact force, total, compression positive", force[0]),
        real_out!("force2", "N", "Rear tyre contact force, total, compression positive", force[1]),
        real_out!("w_mid", "m", "Midspan bridge displacement, up-positive", w_mid),
        real_out!("h1", "m", "Reading of sensor 1 (front): distance from the sensor to the surface under it (eq. 8-10), with noise", h[0]),
        real_out!("h2", "m", "Reading of sensor 2", h[1]),
        real_out!("h3", "m", "Reading of sensor 3", h[2]),
        real_out!("h4", "m", "Reading of sensor 4 (not used when sensors = 3)", h[3]),
        real_out!("h5", "m", "Reading of sensor 5 (not used when sensors = 3)", h[4]),
        real_out!("road1", "m", "Road height under sensor 1, up-positive", road[0]),
        real_out!("road2", "m", "Road height under sensor 2", road[1]),
        real_out!("road3", "m", "Road height under sensor 3", road[2]),
        real_out!("road4", "m", "Road height under sensor 4 (not used when sensors = 3)", road[3]),
        real_out!("road5", "m", "Road height under sensor 5 (not used when sensors = 3)", road[4]),
        real_out!("bridge1", "m", "Bridge displacement under sensor 1, up-positive (0 off the bridge)", bridge[0]),
        real_out!("bridge2", "m", "Bridge displacement under sensor 2", bridge[1]),
        real_out!("bridge3", "m", "Bridge displacement under sensor 3", bridge[2]),
        real_out!("bridge4", "m", "Bridge displacement under sensor 4 (not used when sensors = 3)", bridge[3]),
        real_out!("bridge5", "m", "Bridge displacement under sensor 5 (not used when sensors = 3)", bridge[4]),
        int_out!(CHANNELS[0], "round(h1 / sensor_resolution), saturating: what the firmware consumes", h_counts[0]),
        int_out!(CHANNELS[1], "round(h2 / sensor_resolution)", h_counts[1]),
        int_out!(CHANNELS[2], "round(h3 / sensor_resolution)", h_counts[2]),
        int_out!(CHANNELS[3], "round(h4 / sensor_resolution) (not used when sensors = 3)", h_counts[3]),
        int_out!(CHANNELS[4], "round(h5 / sensor_resolution) (not used when sensors = 3)", h_counts[4]),
        real_out!("pitch_measured", "rad", "Measured pitch: pitch plus its measurement noise", pitch_measured),
        int_out!(CHANNELS[5], "round(pitch_measured / pitch_resolution), saturating", pitch_counts),
        int_out!(CHANNELS[6], "round((x_front - x_front(0)) / odometer_resolution), wrapping modulo 2^32", odometer_counts).unsigned(),
    ]
}

/// The table as the layer's scalar-variable descriptors, in value-reference order.
pub fn scalar_variables() -> Vec<fmi2::description::ScalarVariable> {
    VARIABLES.scalar_variables()
}

/// The row for a value reference.
pub fn variable(vr: u32) -> Option<&'static Variable> {
    VARIABLES.get(vr as usize)
}

/// The value reference of a name (tests and tools).
pub fn value_reference(name: &str) -> Option<u32> {
    VARIABLES.value_reference(name)
}

/// Every parameter's FMI name and value for `params`, in table order: what an importer sets
/// to run the crossing `params` describes.
///
/// ```
/// use fmi2::variables::Value;
/// use fmu::model::Params;
/// let values = fmu::fmi::parameter_values(&Params { damage: 0.3, ..Params::default() });
/// assert_eq!(values[0], ("span", Value::Real(Params::default().span)));
/// assert!(values.contains(&("damage", Value::Real(0.3))));
/// assert!(values.contains(&("sensors", Value::Integer(5))));
/// assert!(values.iter().any(|(name, v)| *name == "road" && matches!(v, Value::String(_))));
/// ```
pub fn parameter_values(params: &Params) -> Vec<(&'static str, Value)> {
    VARIABLES.parameter_values(&ParameterValues::from_params(params))
}

/// The Integer output `name` (`h1_counts`, `odometer_counts`, ...) of `outputs`, as the FMU
/// reports it (`None`: no Integer output of that name).
///
/// ```
/// use fmu::model::Outputs;
/// let o = Outputs { h_counts: [7, 0, 0, 0, 0], odometer_counts: -3, ..Outputs::default() };
/// assert_eq!(fmu::fmi::integer_output("h1_counts", &o), Some(7));
/// assert_eq!(fmu::fmi::integer_output("odometer_counts", &o), Some(-3));
/// assert_eq!(fmu::fmi::integer_output("h1", &o), None, "a Real output");
/// ```
pub fn integer_output(name: &str, outputs: &Outputs) -> Option<i32> {
    VARIABLES.integer_output(name, outputs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str) -> &'static Variable {
        VARIABLES.by_name(name).unwrap()
    }

    #[test]
    fn units_are_declared_once_and_the_frame_channels_are_integer_outputs() {
        // Table::new checks names and units; building it is the test.
        assert_eq!(VARIABLES.len(), 76);
        for name in frame_channels::CHANNELS {
            assert!(
                matches!(row(name).access, Access::IntegerOutput(_)),
                "{name}"
            );
        }
    }

    #[test]
    fn setters_round_trip_through_getters() {
        let mut c = ParameterValues::default();
        for var in VARIABLES.iter() {
            match var.access {
                Access::Real { get, set } => {
                    set(&mut c, 0.125)
                        .unwrap_or_else(|_| set(&mut c, get(&ParameterValues::default())).unwrap());
                    let v = get(&c);
                    set(&mut c, v).unwrap();
                    assert_eq!(get(&c), v, "{}", var.name);
                }
                Access::Integer { get, set } => {
                    let v = if var.name == "sensors" { 3 } else { 7 };
                    set(&mut c, v).unwrap();
                    assert_eq!(get(&c), v, "{}", var.name);
                }
                Access::String { get, set } => {
                    let v = match var.name {
                        "road" => "file:profiles/a.csv",
                        "road_class" => "C",
                        _ => "newmark",
                    };
                    set(&mut c, v).unwrap();
                    assert_eq!(get(&c), v, "{}", var.name);
                }
                _ => {}
            }
        }
    }

    #[test]
    fn from_params_inverts_to_params() {
        for params in [
            Params::default(),
            Params {
                road: RoadKind::File("/abs/p.csv".into()),
                noise: Noise::Std(2e-6),
                track: Some(3),
                ..Params::default()
            },
            Params {
                road: RoadKind::Smooth,
                noise: Noise::SnrDb(75.0),
                ..Params::default()
            },
        ] {
            assert_eq!(
                ParameterValues::from_params(&params)
                    .to_params(None)
                    .unwrap(),
                params
            );
        }
    }

    #[test]
    fn composite_parameters_map_to_params() {
        let res = Path::new("/fmu/resources");
        let mut c = ParameterValues::default();
        assert_eq!(c.to_params(Some(res)).unwrap(), Params::default());
        c.road = "file:p/x.csv".into();
        c.snr = 75.0;
        let p = c.to_params(Some(res)).unwrap();
        assert_eq!(p.road, RoadKind::File("/fmu/resources/p/x.csv".into()));
        assert_eq!(p.noise, Noise::SnrDb(75.0));
        c.road = "file:/abs/x.csv".into();
        assert_eq!(
            c.to_params(None).unwrap().road,
            RoadKind::File("/abs/x.csv".into())
        );
        c.road = "file:rel.csv".into();
        assert_eq!(c.to_params(None).unwrap_err().name, "road");
        c.road = "smooth".into();
        c.noise_std = 5e-6;
        assert_eq!(c.to_params(None).unwrap_err().name, "snr");
        c.snr = 0.0;
        assert_eq!(c.to_params(None).unwrap().noise, Noise::Std(5e-6));
    }

    #[test]
    fn bad_values_name_the_variable_and_the_range_with_its_unit() {
        let mut c = ParameterValues::default();
        let set_int = |c: &mut ParameterValues, name: &str, v: i32| match row(name).access {
            Access::Integer { set, .. } => set(c, v),
            _ => unreachable!(),
        };
        assert_eq!(
            set_int(&mut c, "sensors", 4).unwrap_err(),
            "sensors = 4: must be 3 or 5"
        );
        let check = |name: &str, v: f64| VARIABLES.check(row(name), v).unwrap_err();
        assert_eq!(check("seed", -1.0), "seed = -1: must be in [0, 2147483647]");
        assert_eq!(check("track", -2.0), "track = -2: must be >= -1");
        assert_eq!(
            check("elements", -2.0),
            "elements = -2: must be in [1, 1000]"
        );
        assert_eq!(check("span", 0.0), "span = 0: must be in (0, 10000] m");
        assert_eq!(check("damage", f64::NAN), "damage = NaN: must be in [0, 1)");
        assert_eq!(
            check("youngs_modulus", 1e14),
            "youngs_modulus = 1e14: must be in [1e6, 1e13] Pa"
        );
        assert_eq!(
            check("snr", -3.0),
            "snr = -3: must be 0 (off) or in (0, 300] dB"
        );
        assert!(VARIABLES.check(row("snr"), 0.0).is_ok(), "0 = off");
        assert_eq!(
            check("vehicle_speed", 0.0),
            "vehicle_speed = 0: must be in (0, 100] m/s"
        );
    }
}
