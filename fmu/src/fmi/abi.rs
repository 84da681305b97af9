//! The 34 FMI 2.0 common and Co-Simulation functions, `extern "C"`, unmangled.
//!
//! Every entry point: rejects a NULL instance (fmi2Error, nothing to log to), checks the phase
//! mask, turns pointer + length into slices after checking for NULL, runs the safe
//! [`Instance`] method inside `catch_unwind` (a panic becomes fmi2Fatal and the `Fatal` phase),
//! logs a failure as `"<function>: <reason>"` under its status category and applies what the
//! status does to the phase ([`super::state_machine::StateMachine::failed`]: fmi2Error moves
//! into the error state).
//!
//! One of the two ABI modules allowed to use `unsafe` (with [`super::ffi`]). Every export that
//! takes a pointer is an `unsafe extern "C" fn`: its safety contract is the FMI 2.0 one (a
//! non-NULL `fmi2Component` is a live instance from fmi2Instantiate, used by one thread at a
//! time; array arguments hold the given number of elements; strings are NUL-terminated).
#![allow(unsafe_code)]

use super::error::{FmiError, FmiResult};
use super::ffi::*;
use super::instance::{Instance, Snapshot};
use super::logger::{Category, Logger};
use super::model_description::guid;
use super::state_bytes;
use super::state_machine::mask;
use super::uri::resource_dir_from_uri;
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
unsafe fn instance<'a>(c: Component) -> Option<&'a mut Instance> {
    // SAFETY: the caller's contract.
    unsafe { (c as *mut Instance).as_mut() }
}

/// Runs `body` on `inst` with the phase check, panic guard, log and phase transition; no
/// instance (a NULL fmi2Component) is fmi2Error with nothing to log to.
fn call(
    inst: Option<&mut Instance>,
    function: &'static str,
    allowed: u32,
    body: impl FnOnce(&mut Instance) -> FmiResult,
) -> Status {
    let Some(inst) = inst else {
        return Status::Error;
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        if inst.logger.is_on(Category::All) {
            inst.logger.log(Status::Ok, Category::All, function);
        }
        inst.check_phase(allowed)?;
        body(inst)
    }));
    match outcome {
        Ok(Ok(())) => Status::Ok,
        Ok(Err(e)) => {
            let message = format!("{function}: {}", e.message);
            inst.state.failed(e.status, &message);
            inst.logger.log(e.status, Category::of(e.status), &message);
            e.status
        }
        Err(payload) => {
            let message = format!(
                "{function}: internal error (panic: {}); the instance can only be freed",
                panic_message(payload.as_ref())
            );
            inst.state.failed(Status::Fatal, &message);
            inst.logger
                .log(Status::Fatal, Category::StatusFatal, &message);
            Status::Fatal
        }
    }
}

/// `ptr[0..n]` as a slice; NULL is an error unless `n` is 0.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` valid `T` that outlive the call.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> FmiResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(FmiError::error(format!("{what} is NULL (n = {n})")))
    } else {
        // SAFETY: the caller's contract.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`slice`], writable.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> FmiResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(FmiError::error(format!("{what} is NULL (n = {n})")))
    } else {
        // SAFETY: the caller's contract.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// A non-NULL `p` must point to a NUL-terminated string.
unsafe fn text<'a>(p: *const c_char, what: &str) -> FmiResult<&'a str> {
    if p.is_null() {
        return Err(FmiError::error(format!("{what} is NULL")));
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| FmiError::error(format!("{what} is not UTF-8")))
}

/// # Safety
/// A non-NULL `p` must be writable.
unsafe fn out<'a, T>(p: *mut T, what: &str) -> FmiResult<&'a mut T> {
    if p.is_null() {
        Err(FmiError::error(format!("{what} is NULL")))
    } else {
        // SAFETY: the caller's contract.
        Ok(unsafe { &mut *p })
    }
}

/// A status query this FMU cannot answer: fmi2Discard for a valid `fmi2StatusKind` (the
/// standard's answer when "the slave is not able to return the required status
/// information"), fmi2Error for a value outside the enumeration.
fn no_status(kind: c_int, reason: &str) -> FmiResult {
    if (FMI2_DO_STEP_STATUS..=FMI2_TERMINATED).contains(&kind) {
        Err(FmiError::discard(format!("status kind {kind}: {reason}")))
    } else {
        Err(FmiError::error(format!(
            "status kind {kind} is not an fmi2StatusKind (0..={FMI2_TERMINATED})"
        )))
    }
}

fn not_provided(reason: &str) -> FmiResult {
    Err(FmiError::error(format!(
        "not provided by this FMU ({reason})"
    )))
}

// ---------------------------------------------------------------- FMU states

/// Stores `snapshot` in `*slot`: a new state if `*slot` is NULL, else the state there is
/// overwritten (FMI 2.0 allows it), which must be one this instance issued.
///
/// # Safety
/// A non-NULL `slot` must be writable. `*slot` is only compared, never dereferenced.
unsafe fn put_state(inst: &mut Instance, slot: *mut FmuState, snapshot: Snapshot) -> FmiResult {
    // SAFETY: the caller's contract.
    let slot = unsafe { out(slot, "FMUstate")? };
    if slot.is_null() {
        *slot = inst.fmu_states.insert(snapshot);
        Ok(())
    } else {
        inst.fmu_states.replace(*slot, "*FMUstate", snapshot)
    }
}

// ---------------------------------------------------------------- common functions

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Component,
    logging_on: Boolean,
    n_categories: usize,
    categories: *const FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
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
            inst.logger
                .set_debug_logging(logging_on != FMI2_FALSE, &names)
                .map_err(FmiError::error)
        },
    )
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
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
                "fmuType = {fmu_type}: TsdBridge is a Co-Simulation FMU only \
                 (fmi2CoSimulation = {FMI2_CO_SIMULATION})"
            ));
        }
        // SAFETY: FMI contract.
        match unsafe { text(fmu_guid, "fmuGUID") } {
            Err(e) => return fail(e.message),
            Ok(g) if g != guid() => {
                return fail(format!(
                    "fmuGUID = \"{g}\" does not match this binary's GUID {} (mixed FMU files?)",
                    guid()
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
                            "fmi2Instantiate: fmuResourceLocation {e}; relative road files \
                             cannot be found"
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
        Box::into_raw(Box::new(Instance::new(logger, resources))) as Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// Frees the instance and every FMU state it handed out that the importer has not freed.
///
/// # Safety
/// `c` is NULL or an instance from fmi2Instantiate, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: FMI contract: c came from Box::into_raw in fmi2Instantiate.
    let inst = unsafe { Box::from_raw(c as *mut Instance) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: Real,
    start_time: Real,
    stop_time_defined: Boolean,
    stop_time: Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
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
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(
        inst,
        "fmi2EnterInitializationMode",
        mask::ENTER_INITIALIZATION_MODE,
        |inst| inst.enter_initialization_mode(),
    )
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(
        inst,
        "fmi2ExitInitializationMode",
        mask::EXIT_INITIALIZATION_MODE,
        |inst| inst.exit_initialization_mode(),
    )
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2Terminate", mask::TERMINATE, |inst| {
        inst.terminate()
    })
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2Reset", mask::RESET, |inst| {
        inst.reset()?;
        inst.logger.log(
            Status::Ok,
            Category::Events,
            "fmi2Reset: back to Instantiated",
        );
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetReal", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_real(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Integer,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetInteger", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_integer(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetBoolean", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, _) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.no_booleans(vr, "fmi2GetBoolean")
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument. The strings returned stay valid until the
/// next call on this instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetString", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_string(vr)?;
        for (v, s) in value.iter_mut().zip(&inst.string_buffer) {
            *v = s.as_ptr();
        }
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2SetReal", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_real(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Integer,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2SetInteger", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_integer(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2SetBoolean", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, _) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.no_booleans(vr, "fmi2SetBoolean")
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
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
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut FmuState) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetFMUstate", mask::GET_FMU_STATE, |inst| {
        let snapshot = inst.snapshot();
        // SAFETY: FMI contract.
        unsafe { put_state(inst, state, snapshot) }
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: FmuState) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2SetFMUstate", mask::SET_FMU_STATE, |inst| {
        let snapshot = inst.fmu_states.get(state, "FMUstate")?.clone();
        inst.restore(snapshot);
        inst.logger.log(
            Status::Ok,
            Category::Events,
            &format!("fmi2SetFMUstate: restored t = {} s", inst.time),
        );
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut FmuState) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2FreeFMUstate", mask::FREE_FMU_STATE, |inst| {
        // SAFETY: FMI contract.
        let slot = unsafe { out(state, "FMUstate")? };
        if slot.is_null() {
            return Ok(());
        }
        inst.fmu_states.remove(*slot, "*FMUstate")?;
        *slot = std::ptr::null_mut();
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Component,
    state: FmuState,
    size: *mut usize,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(
        inst,
        "fmi2SerializedFMUstateSize",
        mask::SERIALIZE,
        |inst| {
            let snapshot = inst.fmu_states.get(state, "FMUstate")?;
            // SAFETY: FMI contract.
            let size = unsafe { out(size, "size")? };
            *size = state_bytes::encode(snapshot).len();
            Ok(())
        },
    )
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    state: FmuState,
    serialized: *mut Byte,
    size: usize,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2SerializeFMUstate", mask::SERIALIZE, |inst| {
        let bytes = state_bytes::encode(inst.fmu_states.get(state, "FMUstate")?);
        if size != bytes.len() {
            return Err(FmiError::error(format!(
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
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    serialized: *const Byte,
    size: usize,
    state: *mut FmuState,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2DeSerializeFMUstate", mask::SERIALIZE, |inst| {
        // SAFETY: FMI contract.
        let bytes = unsafe { slice(serialized as *const u8, size, "serializedState")? };
        let snapshot =
            state_bytes::decode(bytes, inst.resources.as_deref(), inst.simulation.as_ref())
                .map_err(|e| FmiError::error(format!("malformed state: {e}")))?;
        // SAFETY: FMI contract.
        unsafe { put_state(inst, state, snapshot) }
    })
}

/// # Safety
/// Pointers are not used.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Component,
    _v_unknown_ref: *const ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const ValueReference,
    _n_known: usize,
    _dv_known: *const Real,
    _dv_unknown: *mut Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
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
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const Integer,
    _value: *const Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(
        inst,
        "fmi2SetRealInputDerivatives",
        mask::SET_REAL_INPUT_DERIVATIVES,
        |_| not_provided("canInterpolateInputs = false: inputs are held over a step"),
    )
}

/// # Safety
/// Pointers are not used.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const Integer,
    _value: *mut Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(
        inst,
        "fmi2GetRealOutputDerivatives",
        mask::GET_REAL_OUTPUT_DERIVATIVES,
        |_| not_provided("maxOutputDerivativeOrder = 0"),
    )
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Component,
    current_communication_point: Real,
    communication_step_size: Real,
    _no_set_fmu_state_prior_to_current_point: Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2DoStep", mask::DO_STEP, |inst| {
        if inst.logger.is_on(Category::All) {
            inst.logger.log(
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
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2CancelStep", mask::CANCEL_STEP, |_| {
        not_provided("canRunAsynchronuously = false: fmi2DoStep never returns fmi2Pending")
    })
}

/// # Safety
/// FMI 2.0 contract: `c` is NULL or a live instance; `value` is not used.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: Component, kind: c_int, _value: *mut c_int) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetStatus", mask::GET_STATUS, |_| {
        no_status(
            kind,
            "fmi2DoStep never returns fmi2Pending, there is no asynchronous status",
        )
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut Real) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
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
        *unsafe { out(value, "value")? } = inst.time;
        Ok(())
    })
}

/// # Safety
/// Pointers are not used.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Component,
    kind: c_int,
    _value: *mut Integer,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetIntegerStatus", mask::GET_STATUS, |_| {
        no_status(kind, "FMI 2.0 defines no Integer status")
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Component,
    kind: c_int,
    value: *mut Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetBooleanStatus", mask::GET_STATUS, |inst| {
        if kind != FMI2_TERMINATED {
            return no_status(
                kind,
                &format!("only fmi2Terminated ({FMI2_TERMINATED}) has a Boolean value"),
            );
        }
        // SAFETY: FMI contract.
        *unsafe { out(value, "value")? } = if inst.crossing_done() {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        };
        Ok(())
    })
}

/// # Safety
/// Pointers are not used.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Component,
    kind: c_int,
    _value: *mut FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance(c) };
    call(inst, "fmi2GetStringStatus", mask::GET_STATUS, |_| {
        no_status(
            kind,
            "there is no pending step, hence no fmi2PendingStatus text",
        )
    })
}

/// Number of exported functions (the 34 of FMI 2.0 common + Co-Simulation), for tests.
pub const EXPORTED: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::state_machine::Phase;

    #[test]
    fn a_panic_inside_becomes_fatal_and_locks_the_instance() {
        let logger = Logger::new(None, std::ptr::null_mut(), "t", false);
        let inst = Box::into_raw(Box::new(Instance::new(logger, None))) as Component;
        // SAFETY: inst is the live instance boxed above; NULL is allowed.
        unsafe {
            let status = call(instance(inst), "fmi2Test", mask::ANY_BUT_FATAL, |_| {
                panic!("boom")
            });
            assert_eq!(status, Status::Fatal);
            assert_eq!(
                fmi2Reset(inst),
                Status::Error,
                "only FreeInstance after Fatal"
            );
            assert_eq!((*(inst as *const Instance)).phase(), Phase::Fatal);
            fmi2FreeInstance(inst);
            assert_eq!(fmi2Reset(std::ptr::null_mut()), Status::Error);
        }
    }

    /// As the standard's table: fmi2GetFMUstate is allowed in the error state (its values for
    /// diagnostics), not after fmi2Fatal, and such a state round-trips through the bytes.
    #[test]
    fn fmu_states_can_be_taken_in_the_error_phase_but_not_after_fatal() {
        let logger = Logger::new(None, std::ptr::null_mut(), "t", false);
        let mut inst = Box::new(Instance::new(logger, None));
        inst.state
            .failed(Status::Error, "fmi2DoStep: failed inside the model");
        inst.time = 1.25;
        let c = Box::into_raw(inst) as Component;
        let phase = |c: Component| {
            // SAFETY: c is the live instance boxed above.
            unsafe { &*(c as *const Instance) }.phase()
        };
        assert_eq!(phase(c), Phase::Error);
        let mut st: FmuState = std::ptr::null_mut();
        // SAFETY: c is a live instance, the out-pointers are valid.
        unsafe {
            assert_eq!(fmi2GetFMUstate(c, &mut st), Status::Ok);
            assert!(!st.is_null());
            let mut n = 0usize;
            assert_eq!(fmi2SerializedFMUstateSize(c, st, &mut n), Status::Ok);
            let mut bytes = vec![0 as Byte; n];
            assert_eq!(
                fmi2SerializeFMUstate(c, st, bytes.as_mut_ptr(), n),
                Status::Ok
            );
            assert_eq!(fmi2Reset(c), Status::Ok);
            assert_eq!(phase(c), Phase::Instantiated);
            let mut back: FmuState = std::ptr::null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate(c, bytes.as_ptr(), n, &mut back),
                Status::Ok
            );
            assert_eq!(fmi2SetFMUstate(c, back), Status::Ok);
            assert_eq!(phase(c), Phase::Error, "the state's phase is restored");
            assert_eq!((*(c as *const Instance)).time, 1.25);
            assert_eq!(fmi2FreeFMUstate(c, &mut back), Status::Ok);
            assert!(back.is_null());
            assert_eq!((*(c as *const Instance)).fmu_states.len(), 1, "st is held");

            // After fmi2Fatal only fmi2FreeInstance; it also frees `st`.
            (*(c as *mut Instance))
                .state
                .failed(Status::Fatal, "fmi2Test: panic");
            let mut none: FmuState = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut none), Status::Error);
            assert!(none.is_null());
            assert_eq!(fmi2FreeFMUstate(c, &mut st), Status::Error);
            fmi2FreeInstance(c);
        }
    }
}
