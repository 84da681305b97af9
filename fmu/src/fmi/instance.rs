//! One FMU instance: the FMI 2.0 Co-Simulation state machine, the variable accesses and the
//! step logic, in safe Rust. [`super::abi`] turns C pointers into the slices used here.
//!
//! State machine as in the Modelica Reference-FMUs: every function names the set of phases it is
//! allowed in ([`mask`]); a call outside its mask is an error. A call rejected for its phase or
//! its arguments has no effect beyond the values of a vector call written before the bad one,
//! and leaves the phase as it was (as the Reference-FMUs do). A step that fails inside the model
//! puts the instance into `Error` (then only getters, the FMU state functions, fmi2Reset and
//! fmi2FreeInstance are allowed); fmi2Fatal (a caught panic) into `Fatal` (only
//! fmi2FreeInstance).

use super::ffi::{CallbackLogger, ComponentEnvironment, FmuState, Status};
use super::model_description::LOG_CATEGORIES;
use super::variables::{check_real, variable, Access, Config, Variable, VARIABLES};
use crate::model::road::ProfileCache;
use crate::model::{ModelError, Simulation};
use std::collections::HashMap;
use std::ffi::CString;
use std::path::PathBuf;

/// FMI 2.0 Co-Simulation phases, one bit each so a function's allowed phases are a mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Phase {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepFailed = 1 << 3,
    StepCanceled = 1 << 4,
    Terminated = 1 << 5,
    Error = 1 << 6,
    Fatal = 1 << 7,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::StepFailed => "StepFailed",
            Phase::StepCanceled => "StepCanceled",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }
    pub fn from_bits(bits: u32) -> Option<Phase> {
        [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::StepCanceled,
            Phase::Terminated,
            Phase::Error,
            Phase::Fatal,
        ]
        .into_iter()
        .find(|p| *p as u32 == bits)
    }
}

/// Allowed phases per function (FMI 2.0 standard, table of section 4.2.4).
pub mod mask {
    use super::Phase::*;
    const fn m(p: super::Phase) -> u32 {
        p as u32
    }
    pub const ANY_BUT_FATAL: u32 = m(Instantiated)
        | m(InitializationMode)
        | m(StepComplete)
        | m(StepFailed)
        | m(StepCanceled)
        | m(Terminated)
        | m(Error);
    pub const SET_DEBUG_LOGGING: u32 = ANY_BUT_FATAL;
    pub const SETUP_EXPERIMENT: u32 = m(Instantiated);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(Instantiated);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(InitializationMode);
    pub const TERMINATE: u32 = m(StepComplete) | m(StepFailed);
    pub const RESET: u32 = ANY_BUT_FATAL;
    pub const GET: u32 = m(InitializationMode)
        | m(StepComplete)
        | m(StepFailed)
        | m(StepCanceled)
        | m(Terminated)
        | m(Error);
    pub const SET: u32 = m(Instantiated) | m(InitializationMode) | m(StepComplete);
    /// As the Reference-FMUs: wherever fmi2FreeInstance is allowed, Error included.
    pub const GET_FMU_STATE: u32 = ANY_BUT_FATAL;
    pub const SET_FMU_STATE: u32 = ANY_BUT_FATAL;
    pub const FREE_FMU_STATE: u32 = ANY_BUT_FATAL;
    pub const SERIALIZE: u32 = ANY_BUT_FATAL;
    pub const DO_STEP: u32 = m(StepComplete);
    pub const GET_STATUS: u32 = m(StepComplete) | m(StepFailed) | m(StepCanceled) | m(Terminated);
}

/// Log categories (index into [`LOG_CATEGORIES`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusError = 2,
    StatusFatal = 3,
    All = 4,
}

/// The importer's logger and which categories are switched on.
pub struct Logger {
    callback: Option<CallbackLogger>,
    environment: ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    pub fn new(
        callback: Option<CallbackLogger>,
        environment: ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        let mut enabled = [logging_on; LOG_CATEGORIES.len()];
        enabled[Category::StatusWarning as usize] = true;
        enabled[Category::StatusError as usize] = true;
        enabled[Category::StatusFatal as usize] = true;
        Logger {
            callback,
            environment,
            instance_name: c_string(instance_name),
            enabled,
        }
    }

    pub fn is_on(&self, category: Category) -> bool {
        self.callback.is_some()
            && (self.enabled[category as usize] || self.enabled[Category::All as usize])
    }

    /// Sends `message` with the fixed format `"%s"` (the message is never a format string).
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.is_on(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let message = c_string(message);
        let category = c_string(LOG_CATEGORIES[category as usize].0);
        // SAFETY: the importer gave this callback and environment in fmi2Instantiate for the
        // lifetime of the instance; every string passed is NUL-terminated and outlives the call.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status as std::ffi::c_int,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    }

    /// fmi2SetDebugLogging: `categories` empty = all of them.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        for name in categories {
            let i = LOG_CATEGORIES
                .iter()
                .position(|(n, _)| n == name)
                .ok_or_else(|| {
                    format!(
                        "unknown log category \"{name}\" (allowed: {})",
                        LOG_CATEGORIES
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })?;
            self.enabled[i] = on;
        }
        Ok(())
    }
}

/// A C string without interior NULs (they become U+FFFD).
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{fffd}")).expect("NULs were replaced")
}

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

/// The FMU states one instance has handed out (fmi2GetFMUstate, fmi2DeSerializeFMUstate),
/// keyed by the address given to the importer.
///
/// An importer's `fmi2FMUstate` is only ever compared with these keys, never dereferenced, so
/// a pointer that is NULL, forged, already freed or issued by another instance is an error,
/// not undefined behaviour. Dropping the instance (fmi2FreeInstance) frees the states still
/// held. (A freed address may be reused by a later state of the same instance; the stale
/// pointer then names that live state, which is importer misuse but memory-safe.)
#[derive(Default)]
pub struct FmuStates {
    by_address: HashMap<usize, Box<Snapshot>>,
}

impl FmuStates {
    /// Stores `snapshot` in a new state and returns its handle.
    pub fn insert(&mut self, snapshot: Snapshot) -> FmuState {
        let boxed = Box::new(snapshot);
        let handle = &*boxed as *const Snapshot as FmuState;
        self.by_address.insert(handle as usize, boxed);
        handle
    }

    fn unknown(handle: FmuState, what: &str) -> FmiError {
        FmiError::error(format!(
            "{what} = {handle:p} is not an FMU state of this instance (never issued by it, \
             already freed, or issued by another instance)"
        ))
    }

    /// The snapshot behind `handle`, if this instance issued it and it is not freed.
    pub fn get(&self, handle: FmuState, what: &str) -> FmiResult<&Snapshot> {
        if handle.is_null() {
            return Err(FmiError::error(format!("{what} is NULL")));
        }
        self.by_address
            .get(&(handle as usize))
            .map(|b| &**b)
            .ok_or_else(|| Self::unknown(handle, what))
    }

    /// Overwrites the snapshot behind `handle` (fmi2GetFMUstate with a non-NULL `*FMUstate`).
    pub fn replace(&mut self, handle: FmuState, what: &str, snapshot: Snapshot) -> FmiResult {
        if handle.is_null() {
            return Err(FmiError::error(format!("{what} is NULL")));
        }
        let slot = self
            .by_address
            .get_mut(&(handle as usize))
            .ok_or_else(|| Self::unknown(handle, what))?;
        **slot = snapshot;
        Ok(())
    }

    /// Frees the state behind `handle`; a second free of the same handle is an error.
    pub fn remove(&mut self, handle: FmuState, what: &str) -> FmiResult {
        self.by_address
            .remove(&(handle as usize))
            .map(drop)
            .ok_or_else(|| Self::unknown(handle, what))
    }

    /// Number of states not yet freed.
    pub fn len(&self) -> usize {
        self.by_address.len()
    }

    pub fn is_empty(&self) -> bool {
        self.by_address.is_empty()
    }
}

/// An error for the importer: its status, and the message (the function name is prepended by
/// the caller).
#[derive(Debug)]
pub struct FmiError {
    pub status: Status,
    pub message: String,
}

impl FmiError {
    pub fn error(message: impl Into<String>) -> FmiError {
        FmiError {
            status: Status::Error,
            message: message.into(),
        }
    }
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

pub type FmiResult<T = ()> = Result<T, FmiError>;

/// One instance.
pub struct Instance {
    pub logger: Logger,
    /// The unpacked `resources/` directory, if the importer gave a usable location.
    pub resources: Option<PathBuf>,
    pub phase: Phase,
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
    pub fmu_states: FmuStates,
}

impl Instance {
    pub fn new(logger: Logger, resources: Option<PathBuf>) -> Instance {
        Instance {
            logger,
            resources,
            phase: Phase::Instantiated,
            config: Config::default(),
            experiment: Experiment::default(),
            time: 0.0,
            simulation: None,
            profiles: ProfileCache::default(),
            string_buffer: Vec::new(),
            fmu_states: FmuStates::default(),
        }
    }

    /// Fails unless the current phase is in `allowed`.
    pub fn check_phase(&self, allowed: u32) -> FmiResult {
        if self.phase as u32 & allowed != 0 {
            Ok(())
        } else {
            Err(FmiError::error(format!(
                "not allowed in phase {} (illegal call sequence)",
                self.phase.name()
            )))
        }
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
        self.phase = Phase::InitializationMode;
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
        self.phase = Phase::StepComplete;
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
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// Back to the state right after fmi2Instantiate (logging settings are kept).
    pub fn reset(&mut self) -> FmiResult {
        self.phase = Phase::Instantiated;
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

    /// Common check before a parameter is written: only before initialization ends.
    fn parameter_settable(&mut self, name: &str) -> FmiResult {
        match self.phase {
            Phase::Instantiated | Phase::InitializationMode => {
                // A changed parameter invalidates a simulation built for initial unknowns.
                self.simulation = None;
                Ok(())
            }
            _ => Err(FmiError::error(format!(
                "{name} is a fixed parameter: it can only be set before \
                 fmi2ExitInitializationMode"
            ))),
        }
    }

    /// Under logAll, one message per value an importer sets.
    fn trace_set(&self, name: &str, value: &dyn std::fmt::Display) {
        if self.logger.is_on(Category::All) {
            self.logger
                .log(Status::Ok, Category::All, &format!("set {name} = {value}"));
        }
    }

    /// The error for setting output `var`.
    fn output_not_settable(vr: u32, var: &Variable) -> Option<FmiResult> {
        Some(Err(FmiError::error(format!(
            "value reference {vr} ({}) is an output: it cannot be set",
            var.name
        ))))
    }

    /// A Real parameter: finite, and settable in this phase.
    fn set_real_parameter(
        &mut self,
        var: &Variable,
        set: fn(&mut Config, f64),
        value: f64,
    ) -> FmiResult {
        let v = check_real(var, value)?;
        self.parameter_settable(var.name)?;
        set(&mut self.config, v);
        Ok(())
    }

    /// The `vehicle_speed` input: checked, passed to a running simulation, kept for the next.
    fn set_vehicle_speed(&mut self, name: &'static str, speed: f64) -> FmiResult {
        crate::model::check_speed(name, speed)?;
        if let Some(sim) = self.simulation.as_mut() {
            sim.set_speed(speed)?;
        }
        self.config.vehicle_speed = Some(speed);
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        Self::each_variable(vrs, values, "fmi2SetReal", |vr, var, &value| {
            self.trace_set(var.name, &value);
            match var.access {
                Access::RealParam { set, .. } => Some(self.set_real_parameter(var, set, value)),
                Access::SpeedInput => Some(self.set_vehicle_speed(var.name, value)),
                Access::RealOutput(_) => Self::output_not_settable(vr, var),
                _ => None,
            }
        })
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        Self::each_variable(vrs, values, "fmi2SetInteger", |vr, var, &value| {
            self.trace_set(var.name, &value);
            match var.access {
                Access::IntParam { set, .. } => Some(
                    self.parameter_settable(var.name)
                        .and_then(|()| Ok(set(&mut self.config, value)?)),
                ),
                Access::IntOutput(_) => Self::output_not_settable(vr, var),
                _ => None,
            }
        })
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> FmiResult {
        Self::each_variable(vrs, values, "fmi2SetString", |_, var, &value| {
            self.trace_set(var.name, &format!("\"{value}\""));
            match var.access {
                Access::StringParam { set, .. } => Some(
                    self.parameter_settable(var.name)
                        .and_then(|()| Ok(set(&mut self.config, value)?)),
                ),
                _ => None,
            }
        })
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
        if let Err(e) = sim.advance_to(target - start) {
            self.phase = Phase::Error;
            return Err(e.into());
        }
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
            phase: self.phase,
            config: self.config.clone(),
            experiment: self.experiment,
            time: self.time,
            simulation: self.simulation.clone(),
        }
    }

    /// Makes `s` the current state (fmi2SetFMUstate passes a copy of a stored snapshot).
    pub fn restore(&mut self, s: Snapshot) {
        self.phase = s.phase;
        self.config = s.config;
        self.experiment = s.experiment;
        self.time = s.time;
        self.simulation = s.simulation;
    }
}
