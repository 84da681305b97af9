//! One FMU instance of the bridge model: the variable accesses and the step logic on
//! [`crate::model::Simulation`], in safe Rust. The generic FMI parts are elsewhere: the phases
//! and what a failed call does ([`super::state_machine`]), the logger ([`super::logger`]), the
//! FMU-state handles ([`super::fmu_states`]); [`super::abi`] turns C pointers into the slices
//! used here.
//!
//! A vector fmi2Set* is atomic: every value is checked (type, phase, range) on a copy of the
//! configuration, and only if all pass does the copy replace it.

use super::error::{FmiError, FmiResult};
use super::ffi::Status;
use super::fmu_states::FmuStates;
use super::logger::{c_string, Category, Logger};
use super::state_machine::{Phase, StateMachine};
use super::variables::{variable, Access, Config, Variable, VARIABLES};
use crate::model::road::ProfileCache;
use crate::model::{ModelError, Simulation};
use std::ffi::CString;
use std::path::PathBuf;

/// fmi2SetupExperiment values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            start_time: 0.0,
            stop_time: None,
        }
    }
}

/// Communication points closer than this to the FMU's time are taken as equal to it, s
/// (importers compute points as `n * h` or by summing steps; both differ by round-off only).
pub const TIME_TOLERANCE: f64 = 1e-9;

/// Everything an FMU state snapshot holds (`fmi2GetFMUstate`).
#[derive(Clone)]
pub struct Snapshot {
    pub phase: Phase,
    pub config: Config,
    pub experiment: Experiment,
    pub time: f64,
    pub simulation: Option<Simulation>,
}

impl From<crate::model::ParamError> for FmiError {
    fn from(e: crate::model::ParamError) -> Self {
        FmiError::error(e.to_string())
    }
}

impl From<ModelError> for FmiError {
    fn from(e: ModelError) -> Self {
        FmiError::error(e.to_string())
    }
}

/// One instance.
pub struct Instance {
    pub logger: Logger,
    /// The unpacked `resources/` directory, if the importer gave a usable location.
    pub resources: Option<PathBuf>,
    /// The phase (and, in the error state, its cause).
    pub state: StateMachine,
    pub config: Config,
    pub experiment: Experiment,
    /// Communication time (the importer's clock), s.
    pub time: f64,
    /// Built lazily in initialization mode (outputs are initial unknowns) and at
    /// fmi2ExitInitializationMode; rebuilt when a parameter changes before that.
    pub simulation: Option<Simulation>,
    /// Road profiles built by this instance's crossings, kept across fmi2Reset (an importer
    /// running many crossings on one carpet generates each track once; same results).
    pub profiles: ProfileCache,
    /// Owns the strings returned by fmi2GetString until the next call.
    pub string_buffer: Vec<CString>,
    /// The FMU states handed out and not yet freed (kept across fmi2Reset, freed with the
    /// instance).
    pub fmu_states: FmuStates<Snapshot>,
}

impl Instance {
    pub fn new(logger: Logger, resources: Option<PathBuf>) -> Instance {
        Instance {
            logger,
            resources,
            state: StateMachine::default(),
            config: Config::default(),
            experiment: Experiment::default(),
            time: 0.0,
            simulation: None,
            profiles: ProfileCache::default(),
            string_buffer: Vec::new(),
            fmu_states: FmuStates::default(),
        }
    }

    pub fn phase(&self) -> Phase {
        self.state.phase()
    }

    /// Fails unless the current phase is in `allowed` (a mask of [`Phase`] bits).
    pub fn check_phase(&self, allowed: u32) -> FmiResult {
        self.state.check(allowed).map_err(FmiError::error)
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult {
        // FMI 2.0 puts no condition on the tolerance; the integrator has a fixed step, so any
        // value (even <= 0 or NaN) is accepted and ignored.
        if let Some(t) = tolerance {
            if self.logger.is_on(Category::All) {
                self.logger.log(
                    Status::Ok,
                    Category::All,
                    &format!(
                        "tolerance = {t} ignored (fixed-step integrator; accuracy is set by dt)"
                    ),
                );
            }
        }
        if !start_time.is_finite() {
            return Err(FmiError::error(format!(
                "startTime = {start_time}: must be finite"
            )));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop > start_time) {
                return Err(FmiError::error(format!(
                    "stopTime = {stop}: must be finite and > startTime = {start_time}"
                )));
            }
        }
        self.experiment = Experiment {
            start_time,
            stop_time,
        };
        self.time = start_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        self.state.enter(Phase::InitializationMode);
        Ok(())
    }

    /// The simulation, built from the current parameters if it is not yet.
    fn simulation(&mut self) -> FmiResult<&mut Simulation> {
        if self.simulation.is_none() {
            let params = self.config.to_params(self.resources.as_deref())?;
            let mut sim = Simulation::new_cached(params, &mut self.profiles)?;
            if let Some(v) = self.config.vehicle_speed {
                sim.set_speed(v)?;
            }
            self.simulation = Some(sim);
        }
        Ok(self.simulation.as_mut().expect("built above"))
    }

    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        self.simulation()?;
        self.state.enter(Phase::StepComplete);
        self.logger.log(
            Status::Ok,
            Category::Events,
            &format!(
                "initialized at t = {} s (stop time {})",
                self.time,
                self.experiment
                    .stop_time
                    .map_or("not set".to_string(), |s| format!("{s} s"))
            ),
        );
        Ok(())
    }

    pub fn terminate(&mut self) -> FmiResult {
        self.state.enter(Phase::Terminated);
        Ok(())
    }

    /// Back to the state right after fmi2Instantiate (logging settings are kept).
    pub fn reset(&mut self) -> FmiResult {
        self.state.enter(Phase::Instantiated);
        self.config = Config::default();
        self.experiment = Experiment::default();
        self.time = 0.0;
        self.simulation = None;
        self.string_buffer.clear();
        Ok(())
    }

    fn row(vr: u32) -> FmiResult<&'static Variable> {
        variable(vr).ok_or_else(|| {
            FmiError::error(format!(
                "unknown value reference {vr} (valid: 0..={})",
                VARIABLES.len() - 1
            ))
        })
    }

    fn wrong_type(vr: u32, name: &str, ty: &str, function: &str) -> FmiError {
        FmiError::error(format!(
            "value reference {vr} ({name}) is a {ty} variable, {function} cannot access it"
        ))
    }

    /// The loop every fmi2Get* / fmi2Set* shares: looks up each value reference (unknown ones
    /// are an error) and hands it, its row and its value to `access`, which returns `None` if
    /// the variable is not of `function`'s type; that becomes the error naming the variable,
    /// its type and `function`.
    fn each_variable<T>(
        vrs: &[u32],
        values: impl IntoIterator<Item = T>,
        function: &str,
        mut access: impl FnMut(u32, &'static Variable, T) -> Option<FmiResult>,
    ) -> FmiResult {
        for (&vr, value) in vrs.iter().zip(values) {
            let var = Self::row(vr)?;
            match access(vr, var, value) {
                Some(result) => result?,
                None => {
                    return Err(Self::wrong_type(
                        vr,
                        var.name,
                        var.var_type().name(),
                        function,
                    ))
                }
            }
        }
        Ok(())
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> FmiResult {
        Self::each_variable(vrs, values, "fmi2GetReal", |_, var, value| {
            *value = match var.access {
                Access::RealParam { get, .. } => get(&self.config),
                Access::SpeedInput => self.config.vehicle_speed(),
                Access::RealOutput(get) => match self.simulation() {
                    Ok(sim) => get(sim.outputs()),
                    Err(e) => return Some(Err(e)),
                },
                _ => return None,
            };
            Some(Ok(()))
        })
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> FmiResult {
        Self::each_variable(vrs, values, "fmi2GetInteger", |_, var, value| {
            *value = match var.access {
                Access::IntParam { get, .. } => get(&self.config),
                Access::IntOutput(get) => match self.simulation() {
                    Ok(sim) => get(sim.outputs()),
                    Err(e) => return Some(Err(e)),
                },
                _ => return None,
            };
            Some(Ok(()))
        })
    }

    /// Fills `string_buffer`; the caller hands out its pointers.
    pub fn get_string(&mut self, vrs: &[u32]) -> FmiResult {
        let mut out = Vec::with_capacity(vrs.len());
        Self::each_variable(vrs, vrs, "fmi2GetString", |_, var, _| match var.access {
            Access::StringParam { get, .. } => {
                out.push(c_string(&get(&self.config)));
                Some(Ok(()))
            }
            _ => None,
        })?;
        self.string_buffer = out;
        Ok(())
    }

    /// There are no Boolean variables: any value reference is an error.
    pub fn no_booleans(&self, vrs: &[u32], function: &str) -> FmiResult {
        match vrs.first() {
            None => Ok(()),
            Some(vr) => {
                let var = Self::row(*vr)?;
                Err(Self::wrong_type(
                    *vr,
                    var.name,
                    var.var_type().name(),
                    function,
                ))
            }
        }
    }

    /// A fixed parameter can only be written before initialization ends.
    fn parameter_settable(phase: Phase, name: &str) -> FmiResult {
        match phase {
            Phase::Instantiated | Phase::InitializationMode => Ok(()),
            _ => Err(FmiError::error(format!(
                "{name} is a fixed parameter: it can only be set before \
                 fmi2ExitInitializationMode"
            ))),
        }
    }

    /// Under logAll, one message per value an importer sets.
    fn trace_set(logger: &Logger, name: &str, value: &dyn std::fmt::Display) {
        if logger.is_on(Category::All) {
            logger.log(Status::Ok, Category::All, &format!("set {name} = {value}"));
        }
    }

    /// The error for setting output `var`.
    fn output_not_settable(vr: u32, var: &Variable) -> Option<FmiResult> {
        Some(Err(FmiError::error(format!(
            "value reference {vr} ({}) is an output: it cannot be set",
            var.name
        ))))
    }

    /// The vector fmi2Set* all three share: `stage` checks one value and writes it into the
    /// staged copy (`None`: not of `function`'s type); if every value passes, the copy becomes
    /// the configuration, else nothing changes.
    fn set_all<T: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        function: &str,
        mut stage: impl FnMut(&mut Staged, Phase, u32, &'static Variable, T) -> Option<FmiResult>,
    ) -> FmiResult {
        let mut staged = Staged {
            config: self.config.clone(),
            parameters_changed: false,
            speed: None,
        };
        let phase = self.phase();
        let logger = &self.logger;
        Self::each_variable(vrs, values.iter().copied(), function, |vr, var, value| {
            let result = stage(&mut staged, phase, vr, var, value);
            if result.as_ref().is_some_and(|r| r.is_ok()) {
                Self::trace_set(logger, var.name, &Traced(var, &staged.config));
            }
            result
        })?;
        if staged.parameters_changed {
            // A changed parameter invalidates a simulation built for initial unknowns.
            self.simulation = None;
        }
        self.config = staged.config;
        if let (Some(speed), Some(sim)) = (staged.speed, self.simulation.as_mut()) {
            sim.set_speed(speed)?;
        }
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        self.set_all(
            vrs,
            values,
            "fmi2SetReal",
            |staged, phase, vr, var, value| match var.access {
                Access::RealParam { set, .. } => Some((|| {
                    let v = var.check(value)?;
                    Self::parameter_settable(phase, var.name)?;
                    set(&mut staged.config, v);
                    staged.parameters_changed = true;
                    Ok(())
                })()),
                Access::SpeedInput => Some((|| {
                    let v = var.check(value)?;
                    staged.config.vehicle_speed = Some(v);
                    staged.speed = Some(v);
                    Ok(())
                })()),
                Access::RealOutput(_) => Self::output_not_settable(vr, var),
                _ => None,
            },
        )
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        self.set_all(
            vrs,
            values,
            "fmi2SetInteger",
            |staged, phase, vr, var, value| match var.access {
                Access::IntParam { set, .. } => Some((|| {
                    var.check(value as f64)?;
                    Self::parameter_settable(phase, var.name)?;
                    set(&mut staged.config, value)?;
                    staged.parameters_changed = true;
                    Ok(())
                })()),
                Access::IntOutput(_) => Self::output_not_settable(vr, var),
                _ => None,
            },
        )
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> FmiResult {
        self.set_all(
            vrs,
            values,
            "fmi2SetString",
            |staged, phase, _, var, value| match var.access {
                Access::StringParam { set, .. } => Some((|| {
                    Self::parameter_settable(phase, var.name)?;
                    set(&mut staged.config, value)?;
                    staged.parameters_changed = true;
                    Ok(())
                })()),
                _ => None,
            },
        )
    }

    pub fn do_step(&mut self, current: f64, h: f64) -> FmiResult {
        // A longer step would keep the caller waiting for hours (1e5 s is 1e8 steps at 1 ms).
        const MAX_COMMUNICATION_STEP: f64 = 1e5;
        if !(h > 0.0 && h <= MAX_COMMUNICATION_STEP) {
            return Err(FmiError::error(format!(
                "communicationStepSize = {h}: must be in (0, {MAX_COMMUNICATION_STEP}] s"
            )));
        }
        if !current.is_finite() || (current - self.time).abs() > TIME_TOLERANCE {
            return Err(FmiError::error(format!(
                "currentCommunicationPoint = {current} s, but the FMU is at t = {} s",
                self.time
            )));
        }
        let target = current + h;
        if let Some(stop) = self.experiment.stop_time {
            if target > stop + TIME_TOLERANCE {
                return Err(FmiError::error(format!(
                    "the step ends at {target} s, past the stop time {stop} s given to \
                     fmi2SetupExperiment"
                )));
            }
        }
        let start = self.experiment.start_time;
        let sim = self.simulation()?;
        sim.advance_to(target - start)?;
        self.time = target;
        Ok(())
    }

    /// Whether the crossing has reached its end time (the rear axle left the bridge plus
    /// `extra_time`): the value of fmi2GetBooleanStatus(fmi2Terminated).
    pub fn crossing_done(&self) -> bool {
        self.simulation
            .as_ref()
            .is_some_and(|s| s.time() >= s.params().end_time())
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            phase: self.state.phase(),
            config: self.config.clone(),
            experiment: self.experiment,
            time: self.time,
            simulation: self.simulation.clone(),
        }
    }

    /// Makes `s` the current state (fmi2SetFMUstate passes a copy of a stored snapshot).
    pub fn restore(&mut self, s: Snapshot) {
        self.state.enter(s.phase);
        self.config = s.config;
        self.experiment = s.experiment;
        self.time = s.time;
        self.simulation = s.simulation;
    }
}

/// A vector fmi2Set* in progress: the configuration with the values accepted so far.
struct Staged {
    config: Config,
    parameters_changed: bool,
    /// The `vehicle_speed` to hand to a running simulation.
    speed: Option<f64>,
}

/// A variable's value in `config`, for the logAll trace.
struct Traced<'a>(&'a Variable, &'a Config);

impl std::fmt::Display for Traced<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0.access {
            Access::RealParam { get, .. } => write!(f, "{}", get(self.1)),
            Access::SpeedInput => write!(f, "{}", self.1.vehicle_speed()),
            Access::IntParam { get, .. } => write!(f, "{}", get(self.1)),
            Access::StringParam { get, .. } => write!(f, "\"{}\"", get(self.1)),
            _ => Ok(()),
        }
    }
}
