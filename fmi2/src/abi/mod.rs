//! The 34 FMI 2.0 common and Co-Simulation functions, generic over the [`Model`]: what each
//! `extern "C"` export of [`crate::export_fmi2!`] calls. Named as the C functions they
//! implement (`fmi2DoStep::<M>`).
//!
//! Every entry point: rejects a NULL instance (fmi2Error, nothing to log to), checks the phase
//! mask, turns pointer + length into slices after checking for NULL, runs the safe
//! [`Instance`] method inside `catch_unwind` (a panic becomes fmi2Fatal and the `Fatal` phase),
//! logs a failure as `"<function>: <reason>"` under its status category and applies what the
//! status does to the phase ([`super::state_machine::StateMachine::failed`]: fmi2Error moves
//! into the error state).
//!
//! One of the two ABI modules allowed to use `unsafe` (with [`crate::ffi`]). Every function
//! that takes a pointer is an `unsafe fn`: its safety contract is the FMI 2.0 one (a non-NULL
//! `fmi2Component` is a live instance of the same `M` from fmi2Instantiate, used by one thread
//! at a time; array arguments hold the given number of elements; strings are NUL-terminated).
#![allow(unsafe_code)]

mod values;

pub use values::*;

use crate::error::{CallError, CallResult};
use crate::ffi::*;
use crate::instance::Instance;
use crate::logger::{Category, Logger};
use crate::model::Model;
use crate::state::Stored;
use crate::state_machine::mask;
use crate::uri::resource_dir_from_uri;
use std::any::Any;
use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// The instance behind `c` (`None` for NULL).
///
/// # Safety
/// `c` is NULL or a live instance from fmi2Instantiate, used by one thread at a time and not
/// otherwise borrowed for `'a`.
pub unsafe fn instance<'a, M: Model>(c: Component) -> Option<&'a mut Instance<M>> {
    // SAFETY: the caller's contract.
    unsafe { (c as *mut Instance<M>).as_mut() }
}

/// Runs `body` on `inst` with the phase check, panic guard, log and phase transition; no
/// instance (a NULL fmi2Component) is fmi2Error with nothing to log to.
/// A call that succeeded with warnings ([`crate::Context::warn`]) returns fmi2Warning, each
/// logged as `"<function>: <warning>"`.
pub fn call<M: Model>(
    inst: Option<&mut Instance<M>>,
    function: &'static str,
    allowed: u32,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Status {
    let Some(inst) = inst else {
        return Status::Error;
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        inst.take_warnings();
        if inst.logger().is_on(Category::All) {
            inst.logger().log(Status::Ok, Category::All, function);
        }
        inst.check_phase(allowed)?;
        body(inst)
    }));
    match outcome {
        Ok(Ok(())) => {
            let warnings = inst.take_warnings();
            for w in &warnings {
                inst.logger().log(
                    Status::Warning,
                    Category::StatusWarning,
                    &format!("{function}: {w}"),
                );
            }
            if warnings.is_empty() {
                Status::Ok
            } else {
                Status::Warning
            }
        }
        Ok(Err(e)) => {
            inst.take_warnings();
            let message = format!("{function}: {}", e.message);
            inst.state_machine_mut().failed(e.status, &message);
            inst.logger()
                .log(e.status, Category::of(e.status), &message);
            e.status
        }
        Err(payload) => {
            let message = format!(
                "{function}: internal error (panic: {}); the instance can only be freed",
                panic_message(payload.as_ref())
            );
            inst.state_machine_mut().failed(Status::Fatal, &message);
            inst.logger()
                .log(Status::Fatal, Category::StatusFatal, &message);
            Status::Fatal
        }
    }
}

/// `ptr[0..n]` as a slice; NULL is an error unless `n` is 0.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` valid `T` that outlive the call.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(CallError::error(format!("{what} is NULL (n = {n})")))
    } else {
        // SAFETY: the caller's contract.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`slice()`], writable.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(CallError::error(format!("{what} is NULL (n = {n})")))
    } else {
        // SAFETY: the caller's contract.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// A non-NULL `p` must point to a NUL-terminated string.
pub unsafe fn text<'a>(p: *const c_char, what: &str) -> CallResult<&'a str> {
    if p.is_null() {
        return Err(CallError::error(format!("{what} is NULL")));
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| CallError::error(format!("{what} is not UTF-8")))
}

/// # Safety
/// A non-NULL `p` must be writable.
pub unsafe fn out<'a, T>(p: *mut T, what: &str) -> CallResult<&'a mut T> {
    if p.is_null() {
        Err(CallError::error(format!("{what} is NULL")))
    } else {
        // SAFETY: the caller's contract.
        Ok(unsafe { &mut *p })
    }
}

/// A status query this FMU cannot answer: fmi2Discard for a valid `fmi2StatusKind` (the
/// standard's answer when "the slave is not able to return the required status
/// information"), fmi2Error for a value outside the enumeration.
fn no_status(kind: c_int, reason: &str) -> CallResult {
    if (FMI2_DO_STEP_STATUS..=FMI2_TERMINATED).contains(&kind) {
        Err(CallError::discard(format!("status kind {kind}: {reason}")))
    } else {
        Err(CallError::error(format!(
            "status kind {kind} is not an fmi2StatusKind (0..={FMI2_TERMINATED})"
        )))
    }
}

fn not_provided(reason: &str) -> CallResult {
    Err(CallError::error(format!(
        "not provided by this FMU ({reason})"
    )))
}

// ---------------------------------------------------------------- FMU states

/// Stores `snapshot` in `*slot`: a new state if `*slot` is NULL, else the state there is
/// overwritten (FMI 2.0 allows it), which must be one this instance issued.
///
/// # Safety
/// A non-NULL `slot` must be writable. `*slot` is only compared, never dereferenced.
pub unsafe fn put_state<M: Model>(
    inst: &mut Instance<M>,
    slot: *mut FmuState,
    snapshot: Stored<M::Snapshot>,
) -> CallResult {
    // SAFETY: the caller's contract.
    let slot = unsafe { out(slot, "FMUstate")? };
    if slot.is_null() {
        *slot = inst.fmu_states_mut().insert(snapshot);
        Ok(())
    } else {
        inst.fmu_states_mut().replace(*slot, "*FMUstate", snapshot)
    }
}

// ---------------------------------------------------------------- common functions

#[allow(non_snake_case)]
pub fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

#[allow(non_snake_case)]
pub fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: Component,
    logging_on: Boolean,
    n_categories: usize,
    categories: *const FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi2SetDebugLogging",
        mask::SET_DEBUG_LOGGING,
        |inst| {
            // SAFETY: FMI contract.
            let cats = unsafe { slice(categories, n_categories, "categories")? };
            let mut names = Vec::with_capacity(cats.len());
            for (i, p) in cats.iter().enumerate() {
                // SAFETY: FMI contract.
                names.push(unsafe { text(*p, &format!("categories[{i}]"))? });
            }
            inst.set_debug_logging(logging_on != FMI2_FALSE, &names)
        },
    )
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2Instantiate<M: Model>(
    instance_name: FmiString,
    fmu_type: c_int,
    fmu_guid: FmiString,
    fmu_resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    let result = catch_unwind(AssertUnwindSafe(|| -> Component {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL, FMI contract.
        let functions = unsafe { *functions };
        // SAFETY: FMI contract.
        let name = unsafe { text(instance_name, "instanceName") };
        let logger = Logger::new(
            functions.logger,
            functions.component_environment,
            name.as_deref().unwrap_or("?"),
            logging_on != FMI2_FALSE,
            M::LOG_CATEGORIES,
        );
        let fail = |msg: String| -> Component {
            logger.log(
                Status::Error,
                Category::StatusError,
                &format!("fmi2Instantiate: {msg}"),
            );
            std::ptr::null_mut()
        };
        match name {
            Ok("") => return fail("instanceName is empty".into()),
            Err(e) => return fail(e.message),
            Ok(_) => {}
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return fail(format!(
                "fmuType = {fmu_type}: {} is a Co-Simulation FMU only \
                 (fmi2CoSimulation = {FMI2_CO_SIMULATION})",
                M::MODEL_IDENTIFIER
            ));
        }
        // SAFETY: FMI contract.
        match unsafe { text(fmu_guid, "fmuGUID") } {
            Err(e) => return fail(e.message),
            Ok(g) if g != M::guid() => {
                return fail(format!(
                    "fmuGUID = \"{g}\" does not match the GUID of this {} binary, {} (mixed \
                     FMU files?)",
                    M::MODEL_IDENTIFIER,
                    M::guid()
                ))
            }
            Ok(_) => {}
        }
        let resources = if fmu_resource_location.is_null() {
            None
        } else {
            // SAFETY: FMI contract.
            match unsafe { text(fmu_resource_location, "fmuResourceLocation") }
                .map_err(|e| e.message)
                .and_then(resource_dir_from_uri)
            {
                Ok(p) => Some(p),
                Err(e) => {
                    logger.log(
                        Status::Warning,
                        Category::StatusWarning,
                        &format!(
                            "fmi2Instantiate: fmuResourceLocation {e}; files in the FMU's \
                             resources/ cannot be found"
                        ),
                    );
                    None
                }
            }
        };
        create_instance(
            "fmi2Instantiate",
            logger,
            resources,
            Instance::<M>::new,
            || {
                Logger::new(
                    functions.logger,
                    functions.component_environment,
                    name.as_deref().unwrap_or("?"),
                    logging_on != FMI2_FALSE,
                    M::LOG_CATEGORIES,
                )
            },
        )
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// The end of an instantiation both standards share, once the arguments are checked: logs
/// "instance created (resources: …)" under logEvents, builds the instance with `build`, logs
/// the model's warnings (an instantiation has no status to return them with) and returns it
/// boxed. A refusal is logged through `fresh_logger()` (the first logger moved into the failed
/// instance) and gives NULL. `function` (`fmi2Instantiate`, `fmi3InstantiateCoSimulation`)
/// opens every message.
pub fn create_instance<M: Model>(
    function: &str,
    logger: Logger,
    resources: Option<std::path::PathBuf>,
    build: impl FnOnce(Logger, Option<std::path::PathBuf>) -> CallResult<Instance<M>>,
    fresh_logger: impl FnOnce() -> Logger,
) -> *mut std::ffi::c_void {
    logger.log(
        Status::Ok,
        Category::Events,
        &format!(
            "{function}: instance created (resources: {})",
            resources
                .as_ref()
                .map_or("none".to_string(), |p| p.display().to_string())
        ),
    );
    match build(logger, resources) {
        Ok(mut inst) => {
            for w in inst.take_warnings() {
                inst.logger().log(
                    Status::Warning,
                    Category::StatusWarning,
                    &format!("{function}: {w}"),
                );
            }
            Box::into_raw(Box::new(inst)) as *mut std::ffi::c_void
        }
        Err(e) => {
            fresh_logger().log(
                e.status,
                Category::of(e.status),
                &format!("{function}: {}", e.message),
            );
            std::ptr::null_mut()
        }
    }
}

/// Frees the instance and every FMU state it handed out that the importer has not freed.
///
/// # Safety
/// `c` is NULL or an instance from fmi2Instantiate, not used afterwards.
#[allow(non_snake_case)]
pub unsafe fn fmi2FreeInstance<M: Model>(c: Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: FMI contract: c came from Box::into_raw in fmi2Instantiate.
    let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: Real,
    start_time: Real,
    stop_time_defined: Boolean,
    stop_time: Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi2SetupExperiment",
        mask::SETUP_EXPERIMENT,
        |inst| {
            inst.setup_experiment(
                (tolerance_defined != FMI2_FALSE).then_some(tolerance),
                start_time,
                (stop_time_defined != FMI2_FALSE).then_some(stop_time),
            )
        },
    )
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi2EnterInitializationMode",
        mask::ENTER_INITIALIZATION_MODE,
        |inst| inst.enter_initialization_mode(),
    )
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi2ExitInitializationMode",
        mask::EXIT_INITIALIZATION_MODE,
        |inst| inst.exit_initialization_mode(),
    )
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2Terminate<M: Model>(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2Terminate", mask::TERMINATE, |inst| {
        inst.terminate()
    })
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2Reset<M: Model>(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2Reset", mask::RESET, |inst| inst.reset())
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetFMUstate<M: Model>(c: Component, state: *mut FmuState) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetFMUstate", mask::GET_FMU_STATE, |inst| {
        let snapshot = inst.snapshot();
        // SAFETY: FMI contract.
        unsafe { put_state(inst, state, snapshot) }
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetFMUstate<M: Model>(c: Component, state: FmuState) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetFMUstate", mask::SET_FMU_STATE, |inst| {
        let snapshot = inst.fmu_states().get(state, "FMUstate")?.clone();
        inst.restore(snapshot);
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2FreeFMUstate<M: Model>(c: Component, state: *mut FmuState) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2FreeFMUstate", mask::FREE_FMU_STATE, |inst| {
        // SAFETY: FMI contract.
        let slot = unsafe { out(state, "FMUstate")? };
        if slot.is_null() {
            return Ok(());
        }
        inst.fmu_states_mut().remove(*slot, "*FMUstate")?;
        *slot = std::ptr::null_mut();
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: Component,
    state: FmuState,
    size: *mut usize,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi2SerializedFMUstateSize",
        mask::SERIALIZE,
        |inst| {
            let bytes = inst.serialize(state)?;
            // SAFETY: FMI contract.
            let size = unsafe { out(size, "size")? };
            *size = bytes.len();
            Ok(())
        },
    )
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: Component,
    state: FmuState,
    serialized: *mut Byte,
    size: usize,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SerializeFMUstate", mask::SERIALIZE, |inst| {
        let bytes = inst.serialize(state)?;
        if size != bytes.len() {
            return Err(CallError::error(format!(
                "size = {size}, but the state takes {} bytes (fmi2SerializedFMUstateSize)",
                bytes.len()
            )));
        }
        // SAFETY: FMI contract.
        let dst = unsafe { slice_mut(serialized as *mut u8, size, "serializedState")? };
        dst.copy_from_slice(&bytes);
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: Component,
    serialized: *const Byte,
    size: usize,
    state: *mut FmuState,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2DeSerializeFMUstate", mask::SERIALIZE, |inst| {
        // SAFETY: FMI contract.
        let bytes = unsafe { slice(serialized as *const u8, size, "serializedState")? };
        let snapshot = inst.deserialize(bytes)?;
        // SAFETY: FMI contract.
        unsafe { put_state(inst, state, snapshot) }
    })
}

/// # Safety
/// Pointers are not used.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(
    c: Component,
    _v_unknown_ref: *const ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const ValueReference,
    _n_known: usize,
    _dv_known: *const Real,
    _dv_unknown: *mut Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi2GetDirectionalDerivative",
        mask::GET_DIRECTIONAL_DERIVATIVE,
        |_| not_provided("providesDirectionalDerivative = false"),
    )
}

// ---------------------------------------------------------------- co-simulation functions

/// # Safety
/// Pointers are not used.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const Integer,
    _value: *const Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi2SetRealInputDerivatives",
        mask::SET_REAL_INPUT_DERIVATIVES,
        |_| not_provided("canInterpolateInputs = false: inputs are held over a step"),
    )
}

/// # Safety
/// Pointers are not used.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const Integer,
    _value: *mut Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(
        inst,
        "fmi2GetRealOutputDerivatives",
        mask::GET_REAL_OUTPUT_DERIVATIVES,
        |_| not_provided("maxOutputDerivativeOrder = 0"),
    )
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2DoStep<M: Model>(
    c: Component,
    current_communication_point: Real,
    communication_step_size: Real,
    _no_set_fmu_state_prior_to_current_point: Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2DoStep", mask::DO_STEP, |inst| {
        if inst.logger().is_on(Category::All) {
            inst.logger().log(
                Status::Ok,
                Category::All,
                &format!(
                    "fmi2DoStep(currentCommunicationPoint = {current_communication_point}, \
                     communicationStepSize = {communication_step_size})"
                ),
            );
        }
        inst.do_step(current_communication_point, communication_step_size)
    })
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2CancelStep<M: Model>(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2CancelStep", mask::CANCEL_STEP, |_| {
        not_provided("canRunAsynchronuously = false: fmi2DoStep never returns fmi2Pending")
    })
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance; `value` is not used.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetStatus<M: Model>(c: Component, kind: c_int, _value: *mut c_int) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetStatus", mask::GET_STATUS, |_| {
        no_status(
            kind,
            "fmi2DoStep never returns fmi2Pending, there is no asynchronous status",
        )
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetRealStatus<M: Model>(c: Component, kind: c_int, value: *mut Real) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetRealStatus", mask::GET_STATUS, |inst| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return no_status(
                kind,
                &format!(
                    "only fmi2LastSuccessfulTime ({FMI2_LAST_SUCCESSFUL_TIME}) has a Real value"
                ),
            );
        }
        // SAFETY: FMI contract.
        *unsafe { out(value, "value")? } = inst.time();
        Ok(())
    })
}

/// # Safety
/// Pointers are not used.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetIntegerStatus<M: Model>(
    c: Component,
    kind: c_int,
    _value: *mut Integer,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetIntegerStatus", mask::GET_STATUS, |_| {
        no_status(kind, "FMI 2.0 defines no Integer status")
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: Component,
    kind: c_int,
    value: *mut Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetBooleanStatus", mask::GET_STATUS, |inst| {
        if kind != FMI2_TERMINATED {
            return no_status(
                kind,
                &format!("only fmi2Terminated ({FMI2_TERMINATED}) has a Boolean value"),
            );
        }
        // SAFETY: FMI contract.
        *unsafe { out(value, "value")? } = if inst.terminated() {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        };
        Ok(())
    })
}

/// # Safety
/// Pointers are not used.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetStringStatus<M: Model>(
    c: Component,
    kind: c_int,
    _value: *mut FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetStringStatus", mask::GET_STATUS, |_| {
        no_status(
            kind,
            "there is no pending step, hence no fmi2PendingStatus text",
        )
    })
}

#[cfg(test)]
mod tests;
