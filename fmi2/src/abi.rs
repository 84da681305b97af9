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
        logger.log(
            Status::Ok,
            Category::Events,
            &format!(
                "fmi2Instantiate: instance created (resources: {})",
                resources
                    .as_ref()
                    .map_or("none".to_string(), |p| p.display().to_string())
            ),
        );
        match Instance::<M>::new(logger, resources) {
            Ok(mut inst) => {
                // fmi2Instantiate has no status to return: a model's warnings are only logged.
                for w in inst.take_warnings() {
                    inst.logger().log(
                        Status::Warning,
                        Category::StatusWarning,
                        &format!("fmi2Instantiate: {w}"),
                    );
                }
                Box::into_raw(Box::new(inst)) as Component
            }
            Err(e) => {
                // The logger moved into the failed instance: report through a new one.
                let logger = Logger::new(
                    functions.logger,
                    functions.component_environment,
                    name.as_deref().unwrap_or("?"),
                    logging_on != FMI2_FALSE,
                    M::LOG_CATEGORIES,
                );
                logger.log(
                    e.status,
                    Category::of(e.status),
                    &format!("fmi2Instantiate: {}", e.message),
                );
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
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
pub unsafe fn fmi2GetReal<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetReal", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_real(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetInteger<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Integer,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetInteger", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_integer(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetBoolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetBoolean", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let mut flags = vec![false; nvr];
        inst.get_boolean(vr, &mut flags)?;
        for (v, f) in value.iter_mut().zip(flags) {
            *v = if f { FMI2_TRUE } else { FMI2_FALSE };
        }
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument. The strings returned stay valid until the
/// next call on this instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetString<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetString", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_string(vr)?;
        for (v, s) in value.iter_mut().zip(inst.strings()) {
            *v = s.as_ptr();
        }
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetReal<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetReal", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_real(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetInteger<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Integer,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetInteger", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_integer(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetBoolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetBoolean", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let flags: Vec<bool> = value.iter().map(|v| *v != FMI2_FALSE).collect();
        inst.set_boolean(vr, &flags)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetString<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetString", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let mut texts = Vec::with_capacity(nvr);
        for (i, p) in value.iter().enumerate() {
            // SAFETY: FMI contract.
            texts.push(unsafe { text(*p, &format!("value[{i}]"))? });
        }
        inst.set_string(vr, &texts)
    })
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
mod tests {
    use super::*;
    use crate::model::Context;
    use crate::state::{StateReader, StateWriter};
    use crate::state_machine::Phase;

    /// A model with one Real output (vr 0): the time of its last step.
    struct Clock {
        t: f64,
    }

    impl Model for Clock {
        const MODEL_IDENTIFIER: &'static str = "Clock";
        const STATE_MAGIC: [u8; 8] = *b"CLOCKST1";
        type Snapshot = f64;
        fn guid() -> &'static str {
            "{clock}"
        }
        fn instantiate(_: &mut Context) -> CallResult<Self> {
            Ok(Clock { t: 0.0 })
        }
        fn reset(&mut self, _: &mut Context) -> CallResult {
            self.t = 0.0;
            Ok(())
        }
        fn get_real(&mut self, _: &mut Context, vrs: &[u32], v: &mut [f64]) -> CallResult {
            match vrs {
                [] => Ok(()),
                [0] => {
                    v[0] = self.t;
                    Ok(())
                }
                _ => Err(CallError::error("only vr 0")),
            }
        }
        fn get_integer(&mut self, _: &mut Context, vrs: &[u32], _: &mut [i32]) -> CallResult {
            crate::model::no_variables_of_type(vrs, "Integer")
        }
        fn set_real(&mut self, _: &mut Context, vrs: &[u32], _: &[f64]) -> CallResult {
            crate::model::no_variables_of_type(vrs, "settable Real")
        }
        fn set_integer(&mut self, _: &mut Context, vrs: &[u32], _: &[i32]) -> CallResult {
            crate::model::no_variables_of_type(vrs, "Integer")
        }
        fn do_step(&mut self, ctx: &mut Context, current: f64, h: f64) -> CallResult {
            assert_eq!(ctx.time, current);
            self.t = current + h;
            Ok(())
        }
        fn snapshot(&self) -> f64 {
            self.t
        }
        fn restore(&mut self, t: f64) {
            self.t = t;
        }
        fn encode_state(t: &f64, out: &mut StateWriter) {
            out.f64(*t);
        }
        fn decode_state(&self, _: &mut Context, r: &mut StateReader) -> Result<f64, String> {
            r.f64("t")
        }
    }

    fn new_instance() -> Component {
        let functions = CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        // SAFETY: valid strings and functions for the call.
        let c = unsafe {
            fmi2Instantiate::<Clock>(
                c"t".as_ptr(),
                FMI2_CO_SIMULATION,
                c"{clock}".as_ptr(),
                std::ptr::null(),
                &functions,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(!c.is_null());
        c
    }

    fn phase(c: Component) -> Phase {
        // SAFETY: c is a live instance of Clock.
        unsafe { &*(c as *const Instance<Clock>) }.phase()
    }

    #[test]
    fn a_panic_inside_becomes_fatal_and_locks_the_instance() {
        let inst = new_instance();
        // SAFETY: inst is the live instance created above; NULL is allowed.
        unsafe {
            let status = call(
                instance::<Clock>(inst),
                "fmi2Test",
                mask::ANY_BUT_FATAL,
                |_| panic!("boom"),
            );
            assert_eq!(status, Status::Fatal);
            assert_eq!(
                fmi2Reset::<Clock>(inst),
                Status::Error,
                "only FreeInstance after Fatal"
            );
            assert_eq!(phase(inst), Phase::Fatal);
            fmi2FreeInstance::<Clock>(inst);
            assert_eq!(fmi2Reset::<Clock>(std::ptr::null_mut()), Status::Error);
        }
    }

    #[test]
    fn a_wrong_guid_is_refused() {
        let functions = CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        // SAFETY: valid strings and functions for the call.
        let c = unsafe {
            fmi2Instantiate::<Clock>(
                c"t".as_ptr(),
                FMI2_CO_SIMULATION,
                c"{other}".as_ptr(),
                std::ptr::null(),
                &functions,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(c.is_null());
    }

    /// As the standard's table: fmi2GetFMUstate is allowed in the error state (its values for
    /// diagnostics), not after fmi2Fatal, and such a state round-trips through the bytes with
    /// its phase, experiment and time.
    #[test]
    fn fmu_states_can_be_taken_in_the_error_phase_but_not_after_fatal() {
        let c = new_instance();
        // SAFETY: c is a live instance, the out-pointers are valid.
        unsafe {
            assert_eq!(
                fmi2SetupExperiment::<Clock>(c, FMI2_FALSE, 0.0, 0.5, FMI2_TRUE, 10.0),
                Status::Ok
            );
            assert_eq!(fmi2EnterInitializationMode::<Clock>(c), Status::Ok);
            assert_eq!(fmi2ExitInitializationMode::<Clock>(c), Status::Ok);
            assert_eq!(fmi2DoStep::<Clock>(c, 0.5, 0.75, FMI2_TRUE), Status::Ok);
            // A step from the wrong time: fmi2Error, the error state.
            assert_eq!(fmi2DoStep::<Clock>(c, 0.0, 0.75, FMI2_TRUE), Status::Error);
            assert_eq!(phase(c), Phase::Error);
            let mut st: FmuState = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate::<Clock>(c, &mut st), Status::Ok);
            assert!(!st.is_null());
            let mut n = 0usize;
            assert_eq!(
                fmi2SerializedFMUstateSize::<Clock>(c, st, &mut n),
                Status::Ok
            );
            assert_eq!(n, 8 + 7 + 4 + 8 + 9 + 8 + 8 + 8, "header, t, checksum");
            let mut bytes = vec![0 as Byte; n];
            assert_eq!(
                fmi2SerializeFMUstate::<Clock>(c, st, bytes.as_mut_ptr(), n),
                Status::Ok
            );
            assert_eq!(fmi2Reset::<Clock>(c), Status::Ok);
            assert_eq!(phase(c), Phase::Instantiated);
            let mut back: FmuState = std::ptr::null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate::<Clock>(c, bytes.as_ptr(), n, &mut back),
                Status::Ok
            );
            assert_eq!(fmi2SetFMUstate::<Clock>(c, back), Status::Ok);
            assert_eq!(phase(c), Phase::Error, "the state's phase is restored");
            let inst = &*(c as *const Instance<Clock>);
            assert_eq!((inst.time(), inst.model().t), (1.25, 1.25));
            assert_eq!(inst.experiment().stop_time, Some(10.0));
            assert_eq!(fmi2FreeFMUstate::<Clock>(c, &mut back), Status::Ok);
            assert!(back.is_null());
            assert_eq!(
                (*(c as *const Instance<Clock>)).fmu_states().len(),
                1,
                "st is held"
            );

            // A flipped byte is refused by the checksum.
            bytes[20] ^= 1;
            let mut bad: FmuState = std::ptr::null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate::<Clock>(c, bytes.as_ptr(), n, &mut bad),
                Status::Error
            );
            assert!(bad.is_null());

            // After fmi2Fatal only fmi2FreeInstance; it also frees `st`.
            (*(c as *mut Instance<Clock>))
                .state_machine_mut()
                .failed(Status::Fatal, "fmi2Test: panic");
            let mut none: FmuState = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate::<Clock>(c, &mut none), Status::Error);
            assert!(none.is_null());
            assert_eq!(fmi2FreeFMUstate::<Clock>(c, &mut st), Status::Error);
            fmi2FreeInstance::<Clock>(c);
        }
    }
}
