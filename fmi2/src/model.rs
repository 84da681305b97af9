//! What a model implements to become an FMU: the [`Model`] trait, and the [`Context`] the layer
//! hands to every call.

use crate::error::{CallError, CallResult};
use crate::logger::{Category, Logger};
use crate::state::{StateReader, StateWriter};
use crate::state_machine::{Phase, Standard};
use std::path::Path;

/// fmi2SetupExperiment values, checked by the layer (start finite, stop finite and after the
/// start).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    /// `startTime`, s.
    pub start_time: f64,
    /// `stopTime` if the importer defined it, s.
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

/// What a model sees of its instance during one call: the phase, the logger, the resources
/// directory, the experiment and the communication time. Warnings given with [`Context::warn`]
/// make the call return fmi2Warning (logged under `logStatusWarning`) after it succeeded.
pub struct Context<'a> {
    /// The phase the call is made in (the layer has checked it against the function's mask).
    pub phase: Phase,
    /// The instance's logger (`ctx.logger.log(Status::Ok, Category::Events, "...")`).
    pub logger: &'a Logger,
    /// The unpacked `resources/` directory, if the importer gave a usable location.
    pub resources: Option<&'a Path>,
    /// The experiment (defaults until fmi2SetupExperiment).
    pub experiment: Experiment,
    /// Communication time, s: the end of the last successful step (the start time before the
    /// first). In [`Model::do_step`] it is the step's start, `currentCommunicationPoint`.
    pub time: f64,
    /// The FMI version the instance is called through (the function names of messages).
    pub standard: Standard,
    pub(crate) warnings: Vec<String>,
}

impl<'a> Context<'a> {
    /// A context outside any instance (unit tests of a model, tools): phase `phase`, a silent
    /// logger, no resources, the default experiment, time 0.
    pub fn detached(phase: Phase, logger: &'a Logger) -> Context<'a> {
        Context {
            phase,
            logger,
            resources: None,
            experiment: Experiment::default(),
            time: 0.0,
            standard: Standard::Fmi2,
            warnings: Vec::new(),
        }
    }

    /// The call succeeds with fmi2Warning; `message` is logged as `"<function>: <message>"`
    /// under `logStatusWarning` (several warnings: one message each).
    pub fn warn(&mut self, message: impl Into<String>) {
        self.warnings.push(message.into());
    }

    /// The warnings given so far in this call.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Logs `message` under logAll if that is on (the message is only built then).
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.logger.is_on(Category::All) {
            self.logger
                .log(crate::ffi::Status::Ok, Category::All, &message());
        }
    }
}

/// An FMI 2.0 Co-Simulation model. The layer ([`crate::Instance`], [`crate::abi`],
/// [`crate::export_fmi2!`]) does everything generic around it: NULL checks, pointer-to-slice
/// conversions, the phase masks of the standard's state machine, `catch_unwind`, logging each
/// failure as `"<function>: <reason>"`, the error-state transitions, the GUID and `fmuType`
/// check at fmi2Instantiate, the experiment and the communication time (fmi2SetupExperiment,
/// the checks of fmi2DoStep's arguments), the string buffer of fmi2GetString, FMU-state handles
/// (each stores the phase, experiment and time with [`Model::Snapshot`]), the framing of
/// serialized states (magic, GUID, phase, experiment, time, checksum) and the status queries.
///
/// The model does its variables and its step. Value references, types and ranges are the
/// model's business: an unknown value reference, a variable of another type or a value out of
/// range is a [`CallError::error`] naming the variable. A vector fmi2Set* should be atomic
/// (check every value before storing any). A model that writes its rows into a
/// [`crate::variables::Table`] gets all of this from [`crate::variables`]. Every method gets a [`Context`]; a method that
/// returns `Err` leaves the phase to the layer (fmi2Error moves the instance into the error
/// state).
///
/// A minimal model (one Integer input `n` (vr 0), one Real output `twice` (vr 1), one Real
/// parameter `gain` (vr 2)), driven through the generic entry functions as an importer would
/// drive its exports:
///
/// ```
/// use fmi2::{CallError, CallResult, Context, Model, StateReader, StateWriter};
///
/// #[derive(Default)]
/// struct Doubler { n: i32, gain: f64, out: f64 }
///
/// impl Model for Doubler {
///     const MODEL_IDENTIFIER: &'static str = "Doubler";
///     const STATE_MAGIC: [u8; 8] = *b"DOUBLER1";
///     type Snapshot = (i32, f64, f64);
///     fn guid() -> &'static str { "{00000000-0000-0000-0000-000000000001}" }
///     fn instantiate(_: &mut Context) -> CallResult<Self> { Ok(Doubler { gain: 2.0, ..Doubler::default() }) }
///     fn reset(&mut self, _: &mut Context) -> CallResult { *self = Doubler { gain: 2.0, ..Doubler::default() }; Ok(()) }
///     fn get_real(&mut self, _: &mut Context, vr: &[u32], v: &mut [f64]) -> CallResult {
///         for (vr, v) in vr.iter().zip(v) {
///             *v = match vr { 1 => self.out, 2 => self.gain, _ => return Err(CallError::error(format!("no Real {vr}"))) };
///         }
///         Ok(())
///     }
///     fn get_integer(&mut self, _: &mut Context, vr: &[u32], v: &mut [i32]) -> CallResult {
///         for (vr, v) in vr.iter().zip(v) {
///             if *vr != 0 { return Err(CallError::error(format!("no Integer {vr}"))); }
///             *v = self.n;
///         }
///         Ok(())
///     }
///     fn set_real(&mut self, ctx: &mut Context, vr: &[u32], v: &[f64]) -> CallResult {
///         match (vr, v) {
///             ([2], [g]) if ctx.phase == fmi2::Phase::Instantiated => { self.gain = *g; Ok(()) }
///             _ => Err(CallError::error("only gain, before initialization")),
///         }
///     }
///     fn set_integer(&mut self, _: &mut Context, vr: &[u32], v: &[i32]) -> CallResult {
///         if vr.iter().any(|vr| *vr != 0) { return Err(CallError::error("only n is an Integer input")); }
///         if let Some(n) = v.last() { self.n = *n; }
///         Ok(())
///     }
///     fn do_step(&mut self, _: &mut Context, _t: f64, _h: f64) -> CallResult {
///         self.out = self.gain * self.n as f64;
///         Ok(())
///     }
///     fn snapshot(&self) -> Self::Snapshot { (self.n, self.gain, self.out) }
///     fn restore(&mut self, s: Self::Snapshot) { (self.n, self.gain, self.out) = s; }
///     fn encode_state(s: &Self::Snapshot, w: &mut StateWriter) { w.i32(s.0); w.f64(s.1); w.f64(s.2); }
///     fn decode_state(&self, _: &mut Context, r: &mut StateReader) -> Result<Self::Snapshot, String> {
///         Ok((r.i32("n")?, r.f64("gain")?, r.f64("out")?))
///     }
/// }
///
/// use fmi2::abi::*;
/// use fmi2::ffi::{CallbackFunctions, Status, FMI2_CO_SIMULATION, FMI2_FALSE};
/// let functions = CallbackFunctions { logger: None, allocate_memory: None, free_memory: None,
///     step_finished: None, component_environment: std::ptr::null_mut() };
/// // SAFETY: every pointer is valid for the call, the instance is used by this thread only.
/// unsafe {
///     let c = fmi2Instantiate::<Doubler>(c"d".as_ptr(), FMI2_CO_SIMULATION,
///         c"{00000000-0000-0000-0000-000000000001}".as_ptr(), std::ptr::null(), &functions,
///         FMI2_FALSE, FMI2_FALSE);
///     assert!(!c.is_null());
///     assert_eq!(fmi2SetReal::<Doubler>(c, &2, 1, &3.0), Status::Ok);
///     assert_eq!(fmi2SetupExperiment::<Doubler>(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
///     assert_eq!(fmi2EnterInitializationMode::<Doubler>(c), Status::Ok);
///     assert_eq!(fmi2ExitInitializationMode::<Doubler>(c), Status::Ok);
///     assert_eq!(fmi2SetInteger::<Doubler>(c, &0, 1, &7), Status::Ok);
///     assert_eq!(fmi2DoStep::<Doubler>(c, 0.0, 0.5, 1), Status::Ok);
///     let mut out = 0.0;
///     assert_eq!(fmi2GetReal::<Doubler>(c, &1, 1, &mut out), Status::Ok);
///     assert_eq!(out, 21.0);
///     // A step that does not start where the last one ended is refused: the error state.
///     assert_eq!(fmi2DoStep::<Doubler>(c, 0.0, 0.5, 1), Status::Error);
///     assert_eq!(fmi2DoStep::<Doubler>(c, 0.5, 0.5, 1), Status::Error, "only Reset leaves it");
///     fmi2FreeInstance::<Doubler>(c);
/// }
/// ```
///
/// In the model's cdylib crate, one line exports the 34 `fmi2*` functions for it:
/// `fmi2::export_fmi2!(Doubler);`.
pub trait Model: Sized {
    /// `modelIdentifier`: the shared library's base name, named in messages.
    const MODEL_IDENTIFIER: &'static str;
    /// First 8 bytes of this model's serialized FMU states (`fmi2SerializeFMUstate`).
    const STATE_MAGIC: [u8; 8];
    /// The model's own log categories (name, description), after the generic ones; log into
    /// them with [`Category::Model`]`(index)`. Also write them into `modelDescription.xml`
    /// ([`crate::description::ModelInfo::log_categories`]).
    const LOG_CATEGORIES: &'static [(&'static str, &'static str)] = &[];

    /// What an FMU state holds of the model (the layer adds the phase, experiment and time).
    type Snapshot: Clone;

    /// The GUID of the `modelDescription.xml` this binary belongs to; fmi2Instantiate refuses
    /// another.
    fn guid() -> &'static str;

    /// A new instance (fmi2Instantiate, after the layer checked `fmuType` and the GUID).
    fn instantiate(ctx: &mut Context) -> CallResult<Self>;

    /// fmi2SetupExperiment after the layer checked and stored the times; `tolerance` if the
    /// importer defined one. Default: accepted and ignored.
    fn setup_experiment(&mut self, ctx: &mut Context, tolerance: Option<f64>) -> CallResult {
        let _ = (ctx, tolerance);
        Ok(())
    }

    /// fmi2EnterInitializationMode (the layer then enters `InitializationMode`).
    fn enter_initialization_mode(&mut self, ctx: &mut Context) -> CallResult {
        let _ = ctx;
        Ok(())
    }

    /// fmi2ExitInitializationMode: the last chance to refuse the parameters (cross-field
    /// conditions); the layer then enters `StepComplete`.
    fn exit_initialization_mode(&mut self, ctx: &mut Context) -> CallResult {
        let _ = ctx;
        Ok(())
    }

    /// fmi2Terminate (the layer then enters `Terminated`).
    fn terminate(&mut self, ctx: &mut Context) -> CallResult {
        let _ = ctx;
        Ok(())
    }

    /// fmi2Reset: back to the state right after fmi2Instantiate (the layer resets the phase,
    /// experiment, time and string buffer; the logging settings and FMU states are kept).
    fn reset(&mut self, ctx: &mut Context) -> CallResult;

    /// fmi2GetReal: `values[i]` = the value of `vrs[i]` (the slices have equal length).
    fn get_real(&mut self, ctx: &mut Context, vrs: &[u32], values: &mut [f64]) -> CallResult;

    /// fmi2GetInteger.
    fn get_integer(&mut self, ctx: &mut Context, vrs: &[u32], values: &mut [i32]) -> CallResult;

    /// fmi2GetBoolean (`true` is written as fmi2True). Default: the model has no Boolean
    /// variables, any value reference is an error.
    fn get_boolean(&mut self, ctx: &mut Context, vrs: &[u32], values: &mut [bool]) -> CallResult {
        let _ = (ctx, values);
        no_variables_of_type(vrs, "Boolean")
    }

    /// fmi2GetString: the values of `vrs`, in order (the layer keeps them alive for the
    /// importer until the next call). Default: no String variables.
    fn get_string(&mut self, ctx: &mut Context, vrs: &[u32]) -> CallResult<Vec<String>> {
        let _ = ctx;
        no_variables_of_type(vrs, "String").map(|()| Vec::new())
    }

    /// fmi2SetReal (phases Instantiated, InitializationMode, StepComplete: which variable may
    /// be set in [`Context::phase`] is the model's check).
    fn set_real(&mut self, ctx: &mut Context, vrs: &[u32], values: &[f64]) -> CallResult;

    /// fmi2SetInteger.
    fn set_integer(&mut self, ctx: &mut Context, vrs: &[u32], values: &[i32]) -> CallResult;

    /// fmi2SetBoolean (any non-zero fmi2Boolean is `true`). Default: no Boolean variables.
    fn set_boolean(&mut self, ctx: &mut Context, vrs: &[u32], values: &[bool]) -> CallResult {
        let _ = (ctx, values);
        no_variables_of_type(vrs, "Boolean")
    }

    /// fmi2SetString. Default: no String variables.
    fn set_string(&mut self, ctx: &mut Context, vrs: &[u32], values: &[&str]) -> CallResult {
        let _ = (ctx, values);
        no_variables_of_type(vrs, "String")
    }

    /// fmi2DoStep from `current` (= [`Context::time`] within [`crate::TIME_TOLERANCE`]) over
    /// `h` s. The layer has checked `0 < h <= MAX_COMMUNICATION_STEP`, the start point and the
    /// stop time; on success (or a warning) it sets the time to `current + h`.
    fn do_step(&mut self, ctx: &mut Context, current: f64, h: f64) -> CallResult;

    /// fmi2GetBooleanStatus(fmi2Terminated): whether the model wants the simulation to end.
    /// Default: never.
    fn terminated(&self) -> bool {
        false
    }

    /// The model's part of an FMU state (fmi2GetFMUstate).
    fn snapshot(&self) -> Self::Snapshot;

    /// Makes `snapshot` the model's state (fmi2SetFMUstate; the layer restores the phase,
    /// experiment and time stored with it).
    fn restore(&mut self, snapshot: Self::Snapshot);

    /// Writes `snapshot` (fmi2SerializeFMUstate); the layer writes the header before and the
    /// checksum after it.
    fn encode_state(snapshot: &Self::Snapshot, out: &mut StateWriter);

    /// Reads what [`Model::encode_state`] wrote (fmi2DeSerializeFMUstate). Nothing is trusted:
    /// every value is checked as fmi2Set* would, errors name the offset and what is wrong.
    /// `self` is the instance's current model (to reuse what is costly to rebuild); `ctx` has
    /// the current resources and logger, and the experiment and time *read from the state*
    /// (with `ctx.phase` the state's phase). The layer refuses trailing bytes afterwards.
    fn decode_state(
        &self,
        ctx: &mut Context,
        input: &mut StateReader,
    ) -> Result<Self::Snapshot, String>;
}

/// The error for `vrs` of a model with no variables of base type `ty` (`Ok` for none).
pub fn no_variables_of_type(vrs: &[u32], ty: &str) -> CallResult {
    match vrs.first() {
        None => Ok(()),
        Some(vr) => Err(CallError::error(format!(
            "value reference {vr}: this FMU has no {ty} variables"
        ))),
    }
}
