//! [`Simulation`]: one TSD crossing, stepped in time (the API of the FMI layer and `tsd`).

use super::beam::{Beam, PointMap};
use super::coupling::{CoupledIntegrator, DynState};
use super::half_car::HalfCar;
use super::noise::{self, NoiseChannels, CHANNELS, TRACK_STREAM};
use super::noise_adder::{clean_variances, finish, snr_sigma, std_sigma, NoiseAdder};
use super::params::{check_speed, Noise, Params};
use super::pre_run_cache::PreRunCache;
use super::ranges::ParamError;
use super::road::{self, Profile, ProfileCache};
use super::sensors::{wrapping_counts, Outputs, Quantizers, MAX_SENSORS};
use std::path::PathBuf;
use std::sync::Arc;

mod dynamic_state;

pub use dynamic_state::DynamicState;

/// Why a simulation could not be built or driven.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter outside its range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A malformed road profile file (`line` is 1-based; 0 for the whole file).
    #[error("road file {}{}: {message}", .path.display(), at_line(*.line))]
    RoadFile {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// Bad state bytes or an impossible request (e.g. advancing backwards in time).
    #[error("state: {0}")]
    State(String),
}

/// `", line N"` for a 1-based line, nothing for 0 (the whole file).
fn at_line(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(", line {line}")
    }
}

/// One TSD crossing of the cracked beam. `Clone + Send`; no global state, no threads.
///
/// Stepped one `dt` at a time (what the FMU's `fmi2DoStep` does), or run whole with
/// [`Simulation::run`]. On a smooth road the vehicle starts in static equilibrium, so nothing
/// moves until the front axle reaches the bridge:
///
/// ```rust
/// use fmu::model::{Params, RoadKind, Simulation};
///
/// let p = Params { road: RoadKind::Smooth, approach_length: 1.0, ..Params::default() };
/// let mut sim = Simulation::new(p).unwrap();
/// for _ in 0..40 {
///     sim.step(); // 40 ms at 20 m/s: the front axle is 0.2 m before the bridge
/// }
/// let o = sim.outputs();
/// assert!((sim.time() - 0.04).abs() < 1e-12);
/// assert!((o.x_front - -0.2).abs() < 1e-12);
/// assert_eq!((o.w_mid, o.bounce, o.pitch), (0.0, 0.0, 0.0));
/// assert_eq!(o.h_counts, [500_000; 5]); // 0.5 m standoff in 1 um counts
/// ```
///
/// Parameters outside their range are refused with one line naming the parameter:
///
/// ```rust
/// use fmu::model::{Params, Simulation};
///
/// let e = Simulation::new(Params { damage: 1.0, ..Params::default() }).unwrap_err();
/// assert!(e.to_string().starts_with("damage = 1"), "{e}");
/// ```
#[derive(Clone, Debug)]
pub struct Simulation {
    params: Params,
    engine: CoupledIntegrator,
    road: Arc<Profile>,
    track: Option<usize>,
    state: DynState,
    x_front: f64,
    x_front0: f64,
    speed: f64,
    t_origin: f64,
    steps_since_origin: u64,
    noise: NoiseChannels,
    outputs: Outputs,
    /// Derived from `params` once: the quantizers of the counts and the beam's midspan
    /// interpolation (for `w_mid`).
    quantizers: Quantizers,
    midspan: PointMap,
}

impl Simulation {
    /// Validates `params`, builds beam, crack, vehicle and road, puts the vehicle in static
    /// equilibrium at t = 0 and, for `Noise::SnrDb`, runs the same crossing without noise first
    /// to get var(D) of every channel (eq. 13).
    pub fn new(params: Params) -> Result<Simulation, ModelError> {
        Self::new_cached(params, &mut ProfileCache::default())
    }

    /// [`Simulation::new`] taking the road profile from `profiles` if it was built before
    /// (for runs of many crossings on one carpet; the same results, see [`ProfileCache`]).
    pub fn new_cached(
        params: Params,
        profiles: &mut ProfileCache,
    ) -> Result<Simulation, ModelError> {
        Self::new_with(params, profiles, &mut PreRunCache::default())
    }

    /// [`Simulation::new_cached`] also taking var(D) of an SNR's noiseless pre-run from
    /// `pre_runs` if a crossing of the same noiseless physics ran it before
    /// ([`Params::noiseless_physics`]: everything but the noise and the seed, the track the
    /// seed drew included); the same results, see [`PreRunCache`].
    pub fn new_with(
        params: Params,
        profiles: &mut ProfileCache,
        pre_runs: &mut PreRunCache,
    ) -> Result<Simulation, ModelError> {
        let mut sim = Self::noiseless(params, profiles)?;
        let sigma = match sim.params.noise {
            Noise::None => None,
            Noise::Std(s) => Some(std_sigma(&sim.params, s)),
            Noise::SnrDb(db) => {
                let key = format!("{:?}", sim.params.noiseless_physics(sim.track));
                let variances = match pre_runs.get(&key, &sim.road) {
                    Some(v) => v,
                    None => {
                        let mut pre = sim.clone();
                        let mut record = Vec::with_capacity(sim.params.steps() + 1);
                        record.push(sim.outputs.noise_channels());
                        for _ in 0..sim.params.steps() {
                            pre.step();
                            record.push(pre.outputs.noise_channels());
                        }
                        let v = clean_variances(&record, sim.params.sensors.count());
                        pre_runs.insert(key, Arc::clone(&sim.road), v);
                        v
                    }
                };
                Some(snr_sigma(&variances, sim.params.sensors.count(), db)?)
            }
        };
        if let Some(sigma) = sigma {
            sim.noise = NoiseChannels::new(sim.params.seed, sim.params.sensors, sigma, true);
            let clean = sim.outputs;
            sim.outputs = finish(&sim.quantizers, clean, &mut sim.noise);
        }
        Ok(sim)
    }

    /// The simulation without noise (its outputs are the clean signals D).
    fn noiseless(params: Params, profiles: &mut ProfileCache) -> Result<Simulation, ModelError> {
        params.validate()?;
        let beam = Arc::new(Beam::new(&params)?);
        let car = HalfCar::new(&params);
        let mut track_rng = noise::crossing_rng(params.seed, TRACK_STREAM);
        let (road, track) = road::build_cached(&params, &mut track_rng, profiles)?;
        let engine =
            CoupledIntegrator::new(beam, car, params.integrator, params.wilson_theta, params.dt);
        let x_front0 = -params.approach_length;
        let xw = engine.wheel_positions(x_front0);
        let r = [road.height(xw[0]), road.height(xw[1])];
        let state = engine.rest_state(engine.car.static_equilibrium(r));
        let quantizers = Quantizers::of(&params);
        let midspan = engine.beam.point(0.5 * engine.beam.span);
        let mut sim = Simulation {
            speed: params.speed,
            noise: NoiseChannels::new(params.seed, params.sensors, [0.0; CHANNELS], false),
            params,
            engine,
            road,
            track,
            state,
            x_front: x_front0,
            x_front0,
            t_origin: 0.0,
            steps_since_origin: 0,
            outputs: Outputs::default(),
            quantizers,
            midspan,
        };
        sim.outputs = finish(&sim.quantizers, sim.clean_outputs(), &mut sim.noise);
        Ok(sim)
    }

    /// Whole crossing 0 ..= end_time on the nominal grid (the first grid point at or after
    /// `end_time` is the last sample), t = 0 included. Bit-identical to stepping a
    /// [`Simulation::new`], but runs the dynamics only once when the noise is given as an SNR.
    ///
    /// The healthy bridge on a smooth road at 20 m/s: the midspan deflection peaks at
    /// -2.78 mm when the CG is near midspan, 2 % above the static deflection `P L^3 / 48 E I`
    /// = 2.7190 mm of the whole vehicle weight `P` at midspan (`docs/facts.md`). The paper's
    /// 100 m approach is shortened to 10 m here: on a smooth road the vehicle is at rest in
    /// static equilibrium until it reaches the bridge, so the crossing is the same, 4.5 s
    /// earlier (the minimum is at 5.62 s with the full approach).
    ///
    /// ```rust
    /// use fmu::model::{Params, RoadKind, Simulation};
    ///
    /// let p = Params { road: RoadKind::Smooth, approach_length: 10.0, ..Params::default() };
    /// let weight = (p.body_mass + p.axle_mass[0] + p.axle_mass[1]) * p.gravity; // 190 314 N
    /// let static_mid = weight * p.span.powi(3) / (48.0 * p.youngs_modulus * p.inertia);
    /// assert!((static_mid - 2.7190e-3).abs() < 5e-8);
    ///
    /// let out = Simulation::run(p).unwrap();
    /// assert_eq!(out.len(), 1701); // (10 + 4 + 20) m / 20 m/s = 1.7 s at 1 ms, t = 0 included
    /// let min = out.iter().min_by(|a, b| a.w_mid.total_cmp(&b.w_mid)).unwrap();
    /// assert!((min.w_mid - -2.78e-3).abs() < 0.01e-3, "{}", min.w_mid);
    /// assert!((min.t - 1.12).abs() < 0.02, "{}", min.t);
    /// assert!((-min.w_mid / static_mid - 1.02).abs() < 0.01); // dynamic amplification
    /// ```
    pub fn run(params: Params) -> Result<Vec<Outputs>, ModelError> {
        let mut sim = Self::noiseless(params, &mut ProfileCache::default())?;
        let steps = sim.params.steps();
        let mut record = Vec::with_capacity(steps + 1);
        record.push(sim.outputs);
        for _ in 0..steps {
            sim.step();
            record.push(sim.outputs);
        }
        if sim.params.noise == Noise::None {
            return Ok(record);
        }
        let clean: Vec<[f64; CHANNELS]> = record.iter().map(Outputs::noise_channels).collect();
        let mut noise = NoiseAdder::new(&sim.params, &clean)?;
        for o in record.iter_mut() {
            *o = noise.apply(*o);
        }
        Ok(record)
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.t_origin + self.steps_since_origin as f64 * self.params.dt
    }

    /// The sample at [`Simulation::time`].
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Current vehicle speed, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Vehicle speed from now on (the FMU input `vehicle_speed`), allowed (0, 100] m/s. The
    /// position integrates it; noise sigmas and the road are not recomputed.
    pub fn set_speed(&mut self, speed: f64) -> Result<(), ParamError> {
        check_speed("vehicle_speed", speed)?;
        self.speed = speed;
        Ok(())
    }

    /// Advances one nominal step `dt`.
    pub fn step(&mut self) {
        self.step_by(self.params.dt);
        self.steps_since_origin += 1;
        self.outputs.t = self.time();
    }

    fn step_by(&mut self, dt: f64) {
        self.engine
            .step(&mut self.state, self.x_front, self.speed, dt, &self.road);
        self.x_front += self.speed * dt;
        let clean = self.clean_outputs();
        self.outputs = finish(&self.quantizers, clean, &mut self.noise);
    }

    /// Advances to time `t`: full `dt` steps, then one shorter step if `t` is not on the grid
    /// (tolerance 1e-9 dt), ending exactly at `t`; later steps continue with `dt` from there.
    pub fn advance_to(&mut self, t: f64) -> Result<(), ModelError> {
        let dt = self.params.dt;
        let tol = 1e-9 * dt;
        let now = self.time();
        if !t.is_finite() || t < now - tol {
            return Err(ModelError::State(format!(
                "cannot advance to t = {t} s: must be finite and not before the current time {now} s"
            )));
        }
        loop {
            let remaining = t - self.time();
            if remaining <= tol {
                break;
            }
            if remaining >= dt - tol {
                self.step();
            } else {
                self.step_by(remaining);
                break;
            }
        }
        self.t_origin = t;
        self.steps_since_origin = 0;
        self.outputs.t = t;
        Ok(())
    }

    /// Track of the carpet (or road file column) this crossing runs on; None on a smooth road.
    pub fn track(&self) -> Option<usize> {
        self.track
    }

    /// Filtered road height (m) of this crossing's track at `x` (m from the left support).
    pub fn road_height_at(&self, x: f64) -> f64 {
        self.road.height(x)
    }

    /// Current beam displacement (m, up-positive) at `x` (0 off the bridge).
    pub fn bridge_displacement_at(&self, x: f64) -> f64 {
        self.engine.beam.displacement_at(&self.state.beam_u, x)
    }

    /// The FE beam (matrices, Rayleigh coefficients, natural frequencies).
    pub fn beam(&self) -> &Beam {
        &self.engine.beam
    }

    /// The half-car (matrices, static axle loads).
    pub fn vehicle(&self) -> &HalfCar {
        &self.engine.car
    }

    /// Noise standard deviation E_noise per channel: sensors 1..=5 (m), then pitch (rad).
    pub fn noise_sigma(&self) -> [f64; CHANNELS] {
        self.noise.sigma
    }

    /// Sensor positions (m from the left support) for the front axle at `x_front`.
    pub fn sensor_positions(&self, x_front: f64) -> Vec<f64> {
        let x_cg = self.params.cg_position(x_front);
        self.params
            .sensors
            .offsets()
            .iter()
            .map(|e| x_cg + e)
            .collect()
    }

    fn clean_outputs(&self) -> Outputs {
        let p = &self.params;
        let s = &self.state;
        let beam = &self.engine.beam;
        let (bounce, pitch) = (s.vehicle_u[0], s.vehicle_u[1]);
        let mut o = Outputs {
            t: self.time(),
            x_front: self.x_front,
            bounce,
            pitch,
            axle: [s.vehicle_u[2], s.vehicle_u[3]],
            force: self.engine.contact_forces(s, self.x_front, &self.road),
            w_mid: self.midspan.dot(&s.beam_u),
            pitch_measured: pitch,
            n_sensors: p.sensors.count(),
            ..Outputs::default()
        };
        let x_cg = p.cg_position(self.x_front);
        for (k, &e) in p.sensors.offsets().iter().enumerate() {
            let x = x_cg + e;
            o.road[k] = self.road.height(x);
            // The beam is exactly at rest until a wheel reaches it.
            o.bridge[k] = if s.beam_active {
                beam.displacement_at(&s.beam_u, x)
            } else {
                0.0
            };
            o.h[k] = p.standoff + bounce + e * pitch - o.road[k] - o.bridge[k];
        }
        o.odometer_counts = wrapping_counts(self.x_front - self.x_front0, p.odometer_resolution);
        o
    }
}

// Compile-time check of the contract: Simulation is Send.
const _: fn() = || {
    fn send<T: Send + Clone>() {}
    send::<Simulation>();
};

#[allow(dead_code)]
const _SENSORS: usize = MAX_SENSORS;
