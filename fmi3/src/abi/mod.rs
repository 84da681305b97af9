//! The FMI 3.0 functions generic over the [`Model`], what each `extern "C"` export of
//! [`crate::export_fmi3!`] calls, named as the C functions (`fmi3DoStep::<M>`).
//!
//! Everything around the model is the `fmi2` layer's, shared by both ABIs: the instance
//! ([`fmi2::Instance`], called through [`Standard::Fmi3`]), the guard of every call
//! ([`fmi2::abi::call`]: NULL instance, phase mask, `catch_unwind` (a panic is fmi3Fatal),
//! the `"<function>: <reason>"` log and the error-state transition), the phase masks
//! ([`fmi2::state_machine::mask`]: FMI 3.0 Co-Simulation without event mode keeps FMI 2.0's
//! table, Step Mode being StepComplete), the FMU-state handles and the serialized-state frame
//! (with the instantiation token in the GUID's place). This module adds what FMI 3.0 does
//! differently: the instantiation arguments, the experiment given to
//! fmi3EnterInitializationMode, the typed get/set of the FMI 3.0 types with their `nValues`,
//! the independent variable `time`, and fmi3DoStep's out-arguments.
//!
//! The array forms: every variable of these FMUs is a scalar, so `nValues` must equal
//! `nValueReferences`.
//!
//! The safety contract of every `unsafe fn` is FMI 3.0's: a non-NULL `fmi3Instance` is a live
//! instance of the same `M` from fmi3InstantiateCoSimulation, used by one thread at a time;
//! arrays hold the given number of elements; strings are NUL-terminated.
#![allow(unsafe_code, non_snake_case, clippy::too_many_arguments)]

mod values;

pub use values::*;

use crate::ffi::*;
use crate::model::Model;
use fmi2::abi::{call, create_instance, instance, out, put_state, slice, slice_mut, text};
use fmi2::logger::{Category, Logger, Sink};
use fmi2::state_machine::{mask, Standard};
use fmi2::{CallError, CallResult, Instance as Inst, Status};
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

fn not_provided(reason: &str) -> CallResult {
    Err(CallError::error(format!(
        "not provided by this FMU ({reason})"
    )))
}

/// A call of a function this FMU does not provide: fmi3Error with `reason` logged.
///
/// # Safety
/// `c` is NULL or a live instance.
unsafe fn refuse<M: Model>(c: Instance, function: &'static str, reason: &str) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, function, mask::ANY_BUT_FATAL, |_| {
        not_provided(reason)
    }) as StatusCode
}

// ---------------------------------------------------------------- inquire, instantiate

pub fn fmi3GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SetDebugLogging<M: Model>(
    c: Instance,
    logging_on: Boolean,
    n_categories: usize,
    categories: *const FmiString,
) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi3SetDebugLogging",
        mask::SET_DEBUG_LOGGING,
        |inst| {
            // SAFETY: FMI contract.
            let cats = unsafe { slice(categories, n_categories, "categories")? };
            let mut names = Vec::with_capacity(cats.len());
            for (i, p) in cats.iter().enumerate() {
                // SAFETY: FMI contract.
                names.push(unsafe { text(*p, &format!("categories[{i}]"))? });
            }
            inst.set_debug_logging(logging_on, &names)
        },
    ) as StatusCode
}

fn logger<M: Model>(
    callback: Option<LogMessageCallback>,
    environment: InstanceEnvironment,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|callback| {
        Box::new(
            move |status: Status, category: &std::ffi::CStr, message: &std::ffi::CStr| {
                call_logger(callback, environment, status, category, message)
            },
        ) as Sink
    });
    Logger::with_sink(sink, logging_on, M::LOG_CATEGORIES)
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3InstantiateCoSimulation<M: Model>(
    instance_name: FmiString,
    instantiation_token: FmiString,
    resource_path: FmiString,
    _visible: Boolean,
    logging_on: Boolean,
    event_mode_used: Boolean,
    _early_return_allowed: Boolean,
    _required_intermediate_variables: *const ValueReference,
    n_required_intermediate_variables: usize,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
    _intermediate_update: Option<IntermediateUpdateCallback>,
) -> Instance {
    let result = catch_unwind(AssertUnwindSafe(|| -> Instance {
        let logger = logger::<M>(log_message, environment, logging_on);
        let fail = |msg: String| -> Instance {
            logger.log(
                Status::Error,
                Category::StatusError,
                &format!("fmi3InstantiateCoSimulation: {msg}"),
            );
            std::ptr::null_mut()
        };
        // SAFETY: FMI contract.
        match unsafe { text(instance_name, "instanceName") } {
            Ok("") => return fail("instanceName is empty".into()),
            Err(e) => return fail(e.message),
            Ok(_) => {}
        }
        let token = M::instantiation_token();
        // SAFETY: FMI contract.
        match unsafe { text(instantiation_token, "instantiationToken") } {
            Err(e) => return fail(e.message),
            Ok(t) if t != token => {
                return fail(format!(
                    "instantiationToken = \"{t}\" does not match the token of this {} binary, \
                     {token} (mixed FMU files?)",
                    M::MODEL_IDENTIFIER
                ))
            }
            Ok(_) => {}
        }
        if event_mode_used {
            return fail(format!(
                "eventModeUsed = true, but {} has no event mode (hasEventMode = false)",
                M::MODEL_IDENTIFIER
            ));
        }
        if n_required_intermediate_variables != 0 {
            return fail(format!(
                "nRequiredIntermediateVariables = {n_required_intermediate_variables}, but \
                 this FMU provides no intermediate updates"
            ));
        }
        let resources = if resource_path.is_null() {
            None
        } else {
            // SAFETY: FMI contract.
            match unsafe { text(resource_path, "resourcePath") } {
                Ok("") => None,
                Ok(p) => Some(PathBuf::from(p)),
                Err(e) => {
                    logger.log(
                        Status::Warning,
                        Category::StatusWarning,
                        &format!(
                            "fmi3InstantiateCoSimulation: {}; files in the FMU's resources/ \
                             cannot be found",
                            e.message
                        ),
                    );
                    None
                }
            }
        };
        create_instance(
            "fmi3InstantiateCoSimulation",
            logger,
            resources,
            |logger, resources| Inst::<M>::for_standard(logger, resources, Standard::Fmi3, token),
            || self::logger::<M>(log_message, environment, logging_on),
        )
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// An instantiation of an interface type this FMU does not have: NULL, logged.
fn refuse_instantiation<M: Model>(
    function: &str,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
) -> Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        logger::<M>(log_message, environment, false).log(
            Status::Error,
            Category::StatusError,
            &format!(
                "{function}: {} is a Co-Simulation FMU only",
                M::MODEL_IDENTIFIER
            ),
        )
    }));
    std::ptr::null_mut()
}

pub fn fmi3InstantiateModelExchange<M: Model>(
    _instance_name: FmiString,
    _instantiation_token: FmiString,
    _resource_path: FmiString,
    _visible: Boolean,
    _logging_on: Boolean,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
) -> Instance {
    refuse_instantiation::<M>("fmi3InstantiateModelExchange", environment, log_message)
}

pub fn fmi3InstantiateScheduledExecution<M: Model>(
    _instance_name: FmiString,
    _instantiation_token: FmiString,
    _resource_path: FmiString,
    _visible: Boolean,
    _logging_on: Boolean,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
    _clock_update: Option<ClockUpdateCallback>,
    _lock_preemption: Option<PreemptionCallback>,
    _unlock_preemption: Option<PreemptionCallback>,
) -> Instance {
    refuse_instantiation::<M>(
        "fmi3InstantiateScheduledExecution",
        environment,
        log_message,
    )
}

/// Frees the instance and every FMU state it handed out that the importer has not freed.
///
/// # Safety
/// `c` is NULL or an instance from fmi3InstantiateCoSimulation, not used afterwards.
pub unsafe fn fmi3FreeInstance<M: Model>(c: Instance) {
    if c.is_null() {
        return;
    }
    // SAFETY: FMI contract: c came from Box::into_raw in fmi3InstantiateCoSimulation.
    let inst = unsafe { Box::from_raw(c as *mut Inst<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
}

// ---------------------------------------------------------------- phases

/// The experiment (as fmi2SetupExperiment checks it), then Initialization Mode.
///
/// # Safety
/// `c` is NULL or a live instance.
pub unsafe fn fmi3EnterInitializationMode<M: Model>(
    c: Instance,
    tolerance_defined: Boolean,
    tolerance: Float64,
    start_time: Float64,
    stop_time_defined: Boolean,
    stop_time: Float64,
) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi3EnterInitializationMode",
        mask::ENTER_INITIALIZATION_MODE,
        |inst| {
            inst.setup_experiment(
                tolerance_defined.then_some(tolerance),
                start_time,
                stop_time_defined.then_some(stop_time),
            )?;
            inst.enter_initialization_mode()
        },
    ) as StatusCode
}

/// Initialization Mode to Step Mode (no event mode).
///
/// # Safety
/// `c` is NULL or a live instance.
pub unsafe fn fmi3ExitInitializationMode<M: Model>(c: Instance) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi3ExitInitializationMode",
        mask::EXIT_INITIALIZATION_MODE,
        |inst| inst.exit_initialization_mode(),
    ) as StatusCode
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe fn fmi3Terminate<M: Model>(c: Instance) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi3Terminate", mask::TERMINATE, |inst| {
        inst.terminate()
    }) as StatusCode
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe fn fmi3Reset<M: Model>(c: Instance) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi3Reset", mask::RESET, |inst| inst.reset()) as StatusCode
}

// ---------------------------------------------------------------- FMU states

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetFMUState<M: Model>(c: Instance, state: *mut FmuState) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi3GetFMUState", mask::GET_FMU_STATE, |inst| {
        let snapshot = inst.snapshot();
        // SAFETY: FMI contract.
        unsafe { put_state(inst, state, snapshot) }
    }) as StatusCode
}

/// # Safety
/// FMI 3.0 contract; `state` is only compared with the handles issued.
pub unsafe fn fmi3SetFMUState<M: Model>(c: Instance, state: FmuState) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi3SetFMUState", mask::SET_FMU_STATE, |inst| {
        let snapshot = inst.fmu_states().get(state, "FMUState")?.clone();
        inst.restore(snapshot);
        Ok(())
    }) as StatusCode
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3FreeFMUState<M: Model>(c: Instance, state: *mut FmuState) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi3FreeFMUState", mask::FREE_FMU_STATE, |inst| {
        // SAFETY: FMI contract.
        let slot = unsafe { out(state, "FMUState")? };
        if slot.is_null() {
            return Ok(());
        }
        inst.fmu_states_mut().remove(*slot, "*FMUState")?;
        *slot = std::ptr::null_mut();
        Ok(())
    }) as StatusCode
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SerializedFMUStateSize<M: Model>(
    c: Instance,
    state: FmuState,
    size: *mut usize,
) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi3SerializedFMUStateSize",
        mask::SERIALIZE,
        |inst| {
            let bytes = inst.serialize(state)?;
            // SAFETY: FMI contract.
            *unsafe { out(size, "size")? } = bytes.len();
            Ok(())
        },
    ) as StatusCode
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SerializeFMUState<M: Model>(
    c: Instance,
    state: FmuState,
    serialized: *mut Byte,
    size: usize,
) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi3SerializeFMUState", mask::SERIALIZE, |inst| {
        let bytes = inst.serialize(state)?;
        if size != bytes.len() {
            return Err(CallError::error(format!(
                "size = {size}, but the state takes {} bytes (fmi3SerializedFMUStateSize)",
                bytes.len()
            )));
        }
        // SAFETY: FMI contract.
        let dst = unsafe { slice_mut(serialized, size, "serializedState")? };
        dst.copy_from_slice(&bytes);
        Ok(())
    }) as StatusCode
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3DeserializeFMUState<M: Model>(
    c: Instance,
    serialized: *const Byte,
    size: usize,
    state: *mut FmuState,
) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi3DeserializeFMUState", mask::SERIALIZE, |inst| {
        // SAFETY: FMI contract.
        let bytes = unsafe { slice(serialized, size, "serializedState")? };
        let snapshot = inst.deserialize(bytes)?;
        // SAFETY: FMI contract.
        unsafe { put_state(inst, state, snapshot) }
    }) as StatusCode
}

// ---------------------------------------------------------------- Co-Simulation

/// The step of fmi2DoStep (same checks); `terminateSimulation` is the model's
/// [`fmi2::Model::terminated`], no event handling, no early return.
///
/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3DoStep<M: Model>(
    c: Instance,
    current_communication_point: Float64,
    communication_step_size: Float64,
    _no_set_fmu_state_prior_to_current_point: Boolean,
    event_handling_needed: *mut Boolean,
    terminate_simulation: *mut Boolean,
    early_return: *mut Boolean,
    last_successful_time: *mut Float64,
) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi3DoStep", mask::DO_STEP, |inst| {
        // SAFETY: FMI contract.
        let (event, terminate, early, last) = unsafe {
            (
                out(event_handling_needed, "eventHandlingNeeded")?,
                out(terminate_simulation, "terminateSimulation")?,
                out(early_return, "earlyReturn")?,
                out(last_successful_time, "lastSuccessfulTime")?,
            )
        };
        if inst.logger().is_on(Category::All) {
            inst.logger().log(
                Status::Ok,
                Category::All,
                &format!(
                    "fmi3DoStep(currentCommunicationPoint = {current_communication_point}, \
                     communicationStepSize = {communication_step_size})"
                ),
            );
        }
        *event = false;
        *early = false;
        let result = inst.do_step(current_communication_point, communication_step_size);
        *last = inst.time();
        *terminate = result.is_ok() && inst.terminated();
        result
    }) as StatusCode
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe fn fmi3EnterStepMode<M: Model>(c: Instance) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        refuse::<M>(
            c,
            "fmi3EnterStepMode",
            "no event mode: fmi3ExitInitializationMode enters Step Mode",
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetOutputDerivatives<M: Model>(
    c: Instance,
    _vr: *const ValueReference,
    _nvr: usize,
    _orders: *const i32,
    _values: *mut Float64,
    _n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        refuse::<M>(
            c,
            "fmi3GetOutputDerivatives",
            "maxOutputDerivativeOrder = 0",
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetNumberOfVariableDependencies<M: Model>(
    c: Instance,
    _vr: ValueReference,
    _n: *mut usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        refuse::<M>(
            c,
            "fmi3GetNumberOfVariableDependencies",
            "modelDescription.xml declares no dependencies",
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetVariableDependencies<M: Model>(
    c: Instance,
    _dependent: ValueReference,
    _element_indices_of_dependent: *mut usize,
    _independents: *mut ValueReference,
    _element_indices_of_independents: *mut usize,
    _dependency_kinds: *mut DependencyKind,
    _n: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        refuse::<M>(
            c,
            "fmi3GetVariableDependencies",
            "modelDescription.xml declares no dependencies",
        )
    }
}

/// The functions of interface types and capabilities these FMUs do not have: fmi3Error with
/// the reason logged. `(name, reason, argument types after the instance)`.
macro_rules! refused {
    ($($name:ident, $reason:literal, ($($arg:ty),*);)*) => {$(
        /// # Safety
        /// `c` is NULL or a live instance; the other arguments are not read.
        pub unsafe fn $name<M: Model>(c: Instance, $(_: $arg),*) -> StatusCode {
            // SAFETY: the caller's contract.
            unsafe { refuse::<M>(c, stringify!($name), $reason) }
        }
    )*};
}

refused! {
    fmi3EnterEventMode, "hasEventMode = false", ();
    fmi3GetDirectionalDerivative, "providesDirectionalDerivatives = false",
        (*const ValueReference, usize, *const ValueReference, usize, *const Float64, usize, *mut Float64, usize);
    fmi3GetAdjointDerivative, "providesAdjointDerivatives = false",
        (*const ValueReference, usize, *const ValueReference, usize, *const Float64, usize, *mut Float64, usize);
    fmi3EnterConfigurationMode, "there are no structural parameters", ();
    fmi3ExitConfigurationMode, "there are no structural parameters", ();
    fmi3GetIntervalDecimal, "there are no clocks", (*const ValueReference, usize, *mut Float64, *mut IntervalQualifier);
    fmi3GetIntervalFraction, "there are no clocks", (*const ValueReference, usize, *mut u64, *mut u64, *mut IntervalQualifier);
    fmi3GetShiftDecimal, "there are no clocks", (*const ValueReference, usize, *mut Float64);
    fmi3GetShiftFraction, "there are no clocks", (*const ValueReference, usize, *mut u64, *mut u64);
    fmi3SetIntervalDecimal, "there are no clocks", (*const ValueReference, usize, *const Float64);
    fmi3SetIntervalFraction, "there are no clocks", (*const ValueReference, usize, *const u64, *const u64);
    fmi3SetShiftDecimal, "there are no clocks", (*const ValueReference, usize, *const Float64);
    fmi3SetShiftFraction, "there are no clocks", (*const ValueReference, usize, *const u64, *const u64);
    fmi3EvaluateDiscreteStates, "hasEventMode = false", ();
    fmi3UpdateDiscreteStates, "hasEventMode = false",
        (*mut Boolean, *mut Boolean, *mut Boolean, *mut Boolean, *mut Boolean, *mut Float64);
    fmi3EnterContinuousTimeMode, "Co-Simulation only", ();
    fmi3CompletedIntegratorStep, "Co-Simulation only", (Boolean, *mut Boolean, *mut Boolean);
    fmi3SetTime, "Co-Simulation only", (Float64);
    fmi3SetContinuousStates, "Co-Simulation only", (*const Float64, usize);
    fmi3GetContinuousStateDerivatives, "Co-Simulation only", (*mut Float64, usize);
    fmi3GetEventIndicators, "Co-Simulation only", (*mut Float64, usize);
    fmi3GetContinuousStates, "Co-Simulation only", (*mut Float64, usize);
    fmi3GetNominalsOfContinuousStates, "Co-Simulation only", (*mut Float64, usize);
    fmi3GetNumberOfEventIndicators, "Co-Simulation only", (*mut usize);
    fmi3GetNumberOfContinuousStates, "Co-Simulation only", (*mut usize);
    fmi3ActivateModelPartition, "Scheduled Execution is not provided", (ValueReference, Float64);
}
