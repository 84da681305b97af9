//! One FMU instance in safe Rust, generic over its [`Model`]: the logger, the resources
//! directory, the phase, the experiment and communication time, the string buffer of
//! fmi2GetString, the FMU-state handles, and the model. [`crate::abi`] turns C pointers into the
//! slices used here and guards every call.

use crate::error::{CallError, CallResult};
use crate::ffi::{FmuState, Status};
use crate::fmu_states::FmuStates;
use crate::logger::{c_string, Category, Logger};
use crate::model::{Context, Experiment, Model};
use crate::state::{self, Stored};
use crate::state_machine::{Phase, Standard, StateMachine};
use std::ffi::CString;
use std::path::PathBuf;

/// Communication points closer than this to the FMU's time are taken as equal to it, s
/// (importers compute points as `n * h` or by summing steps; both differ by round-off only).
/// Far from t = 0 the tolerance grows with the time ([`time_tolerance`]).
pub const TIME_TOLERANCE: f64 = 1e-9;

/// The tolerance of a comparison of times near `t`, s: [`TIME_TOLERANCE`], or 64 ulps of `t`
/// where that is more (beyond 7e4 s: a point computed as `n * h` and one summed over a few
/// steps then still compare equal).
///
/// ```
/// assert_eq!(fmi2::instance::time_tolerance(1.0), fmi2::TIME_TOLERANCE);
/// assert!(fmi2::instance::time_tolerance(1e6) > 1e-9);
/// ```
pub fn time_tolerance(t: f64) -> f64 {
    TIME_TOLERANCE.max(64.0 * f64::EPSILON * t.abs())
}

/// The longest communication step fmi2DoStep accepts, s: a longer one is taken as an importer
/// error rather than a request to compute for hours (1e5 s is 1e8 steps at 1 ms).
pub const MAX_COMMUNICATION_STEP: f64 = 1e5;

/// One instance of model `M`.
pub struct Instance<M: Model> {
    logger: Logger,
    resources: Option<PathBuf>,
    state: StateMachine,
    experiment: Experiment,
    time: f64,
    /// Owns the strings returned by fmi2GetString until the next call.
    string_buffer: Vec<CString>,
    /// The FMU states handed out and not yet freed (kept across fmi2Reset, freed with the
    /// instance).
    fmu_states: FmuStates<Stored<M::Snapshot>>,
    /// Warnings of the call in progress ([`Context::warn`]).
    warnings: Vec<String>,
    /// The FMI version the instance is called through.
    standard: Standard,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) its serialized states carry.
    token: &'static str,
    model: M,
}

impl<M: Model> Instance<M> {
    /// A new FMI 2.0 instance in phase `Instantiated` ([`Model::instantiate`]).
    pub fn new(logger: Logger, resources: Option<PathBuf>) -> CallResult<Instance<M>> {
        Instance::for_standard(logger, resources, Standard::Fmi2, M::guid())
    }

    /// A new instance called through `standard`, its serialized states framed with `token`
    /// (the FMI 3.0 instantiation token).
    pub fn for_standard(
        logger: Logger,
        resources: Option<PathBuf>,
        standard: Standard,
        token: &'static str,
    ) -> CallResult<Instance<M>> {
        let mut ctx = Context {
            phase: Phase::Instantiated,
            logger: &logger,
            resources: resources.as_deref(),
            experiment: Experiment::default(),
            time: 0.0,
            standard,
            warnings: Vec::new(),
        };
        let model = M::instantiate(&mut ctx)?;
        let warnings = ctx.warnings;
        Ok(Instance {
            logger,
            resources,
            state: StateMachine::for_standard(Phase::Instantiated, standard),
            experiment: Experiment::default(),
            time: 0.0,
            string_buffer: Vec::new(),
            fmu_states: FmuStates::default(),
            warnings,
            standard,
            token,
            model,
        })
    }

    /// The FMI version the instance is called through.
    pub fn standard(&self) -> Standard {
        self.standard
    }

    pub fn phase(&self) -> Phase {
        self.state.phase()
    }

    /// The phase and, in `Error`, its cause.
    pub fn state_machine(&self) -> &StateMachine {
        &self.state
    }

    pub fn state_machine_mut(&mut self) -> &mut StateMachine {
        &mut self.state
    }

    /// Communication time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn experiment(&self) -> Experiment {
        self.experiment
    }

    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn model_mut(&mut self) -> &mut M {
        &mut self.model
    }

    /// The strings of the last successful fmi2GetString.
    pub fn strings(&self) -> &[CString] {
        &self.string_buffer
    }

    /// The FMU-state handles this instance issued and not yet freed.
    pub fn fmu_states(&self) -> &FmuStates<Stored<M::Snapshot>> {
        &self.fmu_states
    }

    pub fn fmu_states_mut(&mut self) -> &mut FmuStates<Stored<M::Snapshot>> {
        &mut self.fmu_states
    }

    /// Takes the warnings the call in progress gave (the layer logs them).
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// Runs `f` on the model with this instance's [`Context`]; keeps its warnings.
    fn with_model<T>(
        &mut self,
        f: impl FnOnce(&mut M, &mut Context) -> CallResult<T>,
    ) -> CallResult<T> {
        let mut ctx = Context {
            phase: self.state.phase(),
            logger: &self.logger,
            resources: self.resources.as_deref(),
            experiment: self.experiment,
            time: self.time,
            standard: self.standard,
            warnings: Vec::new(),
        };
        let result = f(&mut self.model, &mut ctx);
        self.warnings.extend(ctx.warnings);
        result
    }

    /// Fails unless the current phase is in `allowed` (a mask of [`Phase`] bits).
    pub fn check_phase(&self, allowed: u32) -> CallResult {
        self.state.check(allowed).map_err(CallError::error)
    }

    /// fmi2SetDebugLogging: `categories` empty = all of them.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        self.logger
            .set_debug_logging(on, categories)
            .map_err(CallError::error)
    }

    /// fmi2SetupExperiment: the start time must be finite, a stop time finite and after it.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> CallResult {
        if !start_time.is_finite() {
            return Err(CallError::error(format!(
                "startTime = {start_time}: must be finite"
            )));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop > start_time) {
                return Err(CallError::error(format!(
                    "stopTime = {stop}: must be finite and > startTime = {start_time}"
                )));
            }
        }
        self.with_model(|m, ctx| m.setup_experiment(ctx, tolerance))?;
        self.experiment = Experiment {
            start_time,
            stop_time,
        };
        self.time = start_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.with_model(|m, ctx| m.enter_initialization_mode(ctx))?;
        self.state.enter(Phase::InitializationMode);
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.with_model(|m, ctx| m.exit_initialization_mode(ctx))?;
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

    pub fn terminate(&mut self) -> CallResult {
        self.with_model(|m, ctx| m.terminate(ctx))?;
        self.state.enter(Phase::Terminated);
        Ok(())
    }

    /// Back to the state right after fmi2Instantiate (logging settings and FMU states are
    /// kept).
    pub fn reset(&mut self) -> CallResult {
        self.state.enter(Phase::Instantiated);
        self.experiment = Experiment::default();
        self.time = 0.0;
        self.string_buffer.clear();
        self.with_model(|m, ctx| m.reset(ctx))?;
        self.logger.log(
            Status::Ok,
            Category::Events,
            &format!("{}Reset: back to Instantiated", self.standard.prefix()),
        );
        Ok(())
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        self.with_model(|m, ctx| m.get_real(ctx, vrs, values))
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        self.with_model(|m, ctx| m.get_integer(ctx, vrs, values))
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> CallResult {
        self.with_model(|m, ctx| m.get_boolean(ctx, vrs, values))
    }

    /// Fills the string buffer ([`Instance::strings`]); the caller hands out its pointers.
    pub fn get_string(&mut self, vrs: &[u32]) -> CallResult {
        let texts = self.with_model(|m, ctx| m.get_string(ctx, vrs))?;
        if texts.len() != vrs.len() {
            return Err(CallError::error(format!(
                "internal error: {} values for {} value references",
                texts.len(),
                vrs.len()
            )));
        }
        self.string_buffer = texts.iter().map(|t| c_string(t)).collect();
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        self.with_model(|m, ctx| m.set_real(ctx, vrs, values))
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        self.with_model(|m, ctx| m.set_integer(ctx, vrs, values))
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        self.with_model(|m, ctx| m.set_boolean(ctx, vrs, values))
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult {
        self.with_model(|m, ctx| m.set_string(ctx, vrs, values))
    }

    /// fmi2DoStep: checks the step size, that the step starts at the FMU's time and ends
    /// before the stop time, runs [`Model::do_step`] and moves the time to the step's end.
    pub fn do_step(&mut self, current: f64, h: f64) -> CallResult {
        if !(h > 0.0 && h <= MAX_COMMUNICATION_STEP) {
            return Err(CallError::error(format!(
                "communicationStepSize = {h}: must be in (0, {MAX_COMMUNICATION_STEP}] s"
            )));
        }
        if !current.is_finite() || (current - self.time).abs() > time_tolerance(self.time) {
            return Err(CallError::error(format!(
                "currentCommunicationPoint = {current} s, but the FMU is at t = {} s",
                self.time
            )));
        }
        let target = current + h;
        if let Some(stop) = self.experiment.stop_time {
            if target > stop + time_tolerance(stop) {
                return Err(CallError::error(format!(
                    "the step ends at {target} s, past the stop time {stop} s given to {}",
                    self.standard.experiment_function()
                )));
            }
        }
        self.with_model(|m, ctx| m.do_step(ctx, current, h))?;
        self.time = target;
        Ok(())
    }

    /// fmi2GetBooleanStatus(fmi2Terminated).
    pub fn terminated(&self) -> bool {
        self.model.terminated()
    }

    /// What fmi2GetFMUstate stores.
    pub fn snapshot(&self) -> Stored<M::Snapshot> {
        Stored {
            phase: self.state.phase(),
            experiment: self.experiment,
            time: self.time,
            model: self.model.snapshot(),
        }
    }

    /// Makes `s` the current state (fmi2SetFMUstate passes a copy of a stored one).
    pub fn restore(&mut self, s: Stored<M::Snapshot>) {
        self.state.enter(s.phase);
        self.experiment = s.experiment;
        self.time = s.time;
        self.model.restore(s.model);
        self.logger.log(
            Status::Ok,
            Category::Events,
            &format!(
                "{}: restored t = {} s",
                self.standard.set_fmu_state(),
                self.time
            ),
        );
    }

    /// The serialized bytes of the FMU state behind `handle`.
    pub fn serialize(&self, handle: FmuState) -> CallResult<Vec<u8>> {
        Ok(state::encode_with::<M>(
            self.fmu_states.get(handle, "FMUstate")?,
            self.token,
        ))
    }

    /// Reads serialized bytes into a state (not yet stored under a handle).
    pub fn deserialize(&mut self, bytes: &[u8]) -> CallResult<Stored<M::Snapshot>> {
        let mut ctx = Context {
            phase: self.state.phase(),
            logger: &self.logger,
            resources: self.resources.as_deref(),
            experiment: self.experiment,
            time: self.time,
            standard: self.standard,
            warnings: Vec::new(),
        };
        let result = state::decode_with::<M>(bytes, &self.model, &mut ctx, self.token)
            .map_err(|e| CallError::error(format!("malformed state: {e}")));
        self.warnings.extend(ctx.warnings);
        result
    }
}
