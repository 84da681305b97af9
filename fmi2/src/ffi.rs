//! The C ABI of the FMI 2.0 standard headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`),
//! declared once for the whole workspace: the types, [`Status`], the constants,
//! [`CallbackFunctions`] and the callback types (the exporter's view), and one function-pointer
//! type per exported function, [`DoStepFn`] etc. (the importer's view: what `dlsym` returns,
//! cast to the standard's signature).
//!
//! Enumerations that arrive *from* the other side are plain `c_int` here, so a value outside
//! the enumeration is an error message, not undefined behaviour. One of the two ABI modules
//! allowed to use `unsafe` (with [`crate::abi`]): it also makes the one call into the
//! importer, `call_logger`.
#![allow(unsafe_code)]

use std::ffi::{c_char, c_int, c_uint, c_void, CStr};

/// `fmi2Component`: the instance pointer handed out by `fmi2Instantiate`.
pub type Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's opaque pointer, passed back to its logger.
pub type ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque snapshot handed out by `fmi2GetFMUstate`.
pub type FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type ValueReference = c_uint;
/// `fmi2Real`.
pub type Real = f64;
/// `fmi2Integer`.
pub type Integer = c_int;
/// `fmi2Boolean` (`fmi2True` = 1, `fmi2False` = 0).
pub type Boolean = c_int;
/// `fmi2String`.
pub type FmiString = *const c_char;
/// `fmi2Byte`.
pub type Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Boolean = 0;

/// `fmi2Status`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Status {
    /// The status as the `c_int` an importer's logger receives.
    pub fn from_c(status: c_int) -> Option<Status> {
        [
            Status::Ok,
            Status::Warning,
            Status::Discard,
            Status::Error,
            Status::Fatal,
            Status::Pending,
        ]
        .into_iter()
        .find(|s| *s as c_int == status)
    }

    /// The standard's name, e.g. `"fmi2Warning"`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2Type` `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type` `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` `fmi2DoStepStatus`.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
/// `fmi2StatusKind` `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: c_int = 1;
/// `fmi2StatusKind` `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2StatusKind` `fmi2Terminated`.
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2CallbackLogger`: `(env, instanceName, status, category, message, ...)`, the message
/// being a printf format. The FMUs of this layer always pass the format `"%s"` and one string
/// argument (`call_logger`).
pub type CallbackLogger =
    unsafe extern "C" fn(ComponentEnvironment, FmiString, c_int, FmiString, FmiString, ...);
/// `fmi2CallbackAllocateMemory`: `(nobj, size)`, like `calloc`.
pub type CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`.
pub type CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
/// `fmi2StepFinished`: `(env, status)`, for asynchronous steps.
pub type StepFinished = unsafe extern "C" fn(ComponentEnvironment, c_int);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    /// `logger` (NULL: the FMU logs nothing).
    pub logger: Option<CallbackLogger>,
    pub allocate_memory: Option<CallbackAllocateMemory>,
    pub free_memory: Option<CallbackFreeMemory>,
    pub step_finished: Option<StepFinished>,
    pub component_environment: ComponentEnvironment,
}

/// `fmi2GetTypesPlatform()`.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// `fmi2GetVersion()`.
pub const VERSION: &std::ffi::CStr = c"2.0";

/// Calls the importer's logger with the format `"%s"` and `message` as its one argument (a
/// message is never used as a format string).
pub(crate) fn call_logger(
    callback: CallbackLogger,
    environment: ComponentEnvironment,
    instance_name: &CStr,
    status: Status,
    category: &CStr,
    message: &CStr,
) {
    // SAFETY: the importer gave this callback and environment in fmi2Instantiate for the
    // lifetime of the instance (FMI 2.0 contract); every string passed is NUL-terminated and
    // outlives the call, and "%s" consumes exactly the one string argument given.
    unsafe {
        callback(
            environment,
            instance_name.as_ptr(),
            status as c_int,
            category.as_ptr(),
            c"%s".as_ptr(),
            message.as_ptr(),
        )
    }
}

// ---------------------------------------------------------------- the importer's view
//
// One type per function of `fmi2FunctionTypes.h`. The exports of [`crate::export_fmi2!`] have
// exactly these types (the macro checks it at compile time), so an importer in Rust, in
// process or through `dlsym`, calls them through the same declaration. A returned `fmi2Status`
// is a [`StatusCode`], a plain `c_int`: it comes from the other side, and a value outside the
// enumeration must be an error ([`Status::from_c`]), not undefined behaviour.

/// `fmi2Status` as it crosses the ABI: [`Status`]`::X as c_int`.
pub type StatusCode = c_int;

/// `fmi2GetTypesPlatformTYPE`.
pub type GetTypesPlatformFn = unsafe extern "C" fn() -> *const c_char;
/// `fmi2GetVersionTYPE`.
pub type GetVersionFn = unsafe extern "C" fn() -> *const c_char;
/// `fmi2SetDebugLoggingTYPE`: `(c, loggingOn, nCategories, categories)`.
pub type SetDebugLoggingFn =
    unsafe extern "C" fn(Component, Boolean, usize, *const FmiString) -> StatusCode;
/// `fmi2InstantiateTYPE`: `(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions,
/// visible, loggingOn)`.
pub type InstantiateFn = unsafe extern "C" fn(
    FmiString,
    c_int,
    FmiString,
    FmiString,
    *const CallbackFunctions,
    Boolean,
    Boolean,
) -> Component;
/// `fmi2FreeInstanceTYPE`.
pub type FreeInstanceFn = unsafe extern "C" fn(Component);
/// `fmi2SetupExperimentTYPE`: `(c, toleranceDefined, tolerance, startTime, stopTimeDefined,
/// stopTime)`.
pub type SetupExperimentFn =
    unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> StatusCode;
/// `fmi2EnterInitializationModeTYPE`.
pub type EnterInitializationModeFn = unsafe extern "C" fn(Component) -> StatusCode;
/// `fmi2ExitInitializationModeTYPE`.
pub type ExitInitializationModeFn = unsafe extern "C" fn(Component) -> StatusCode;
/// `fmi2TerminateTYPE`.
pub type TerminateFn = unsafe extern "C" fn(Component) -> StatusCode;
/// `fmi2ResetTYPE`.
pub type ResetFn = unsafe extern "C" fn(Component) -> StatusCode;
/// `fmi2GetRealTYPE`: `(c, vr, nvr, value)`.
pub type GetRealFn =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Real) -> StatusCode;
/// `fmi2GetIntegerTYPE`.
pub type GetIntegerFn =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Integer) -> StatusCode;
/// `fmi2GetBooleanTYPE`.
pub type GetBooleanFn =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Boolean) -> StatusCode;
/// `fmi2GetStringTYPE`.
pub type GetStringFn =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut FmiString) -> StatusCode;
/// `fmi2SetRealTYPE`.
pub type SetRealFn =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const Real) -> StatusCode;
/// `fmi2SetIntegerTYPE`.
pub type SetIntegerFn =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer) -> StatusCode;
/// `fmi2SetBooleanTYPE`.
pub type SetBooleanFn =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const Boolean) -> StatusCode;
/// `fmi2SetStringTYPE`.
pub type SetStringFn =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiString) -> StatusCode;
/// `fmi2GetFMUstateTYPE`.
pub type GetFmuStateFn = unsafe extern "C" fn(Component, *mut FmuState) -> StatusCode;
/// `fmi2SetFMUstateTYPE`.
pub type SetFmuStateFn = unsafe extern "C" fn(Component, FmuState) -> StatusCode;
/// `fmi2FreeFMUstateTYPE`.
pub type FreeFmuStateFn = unsafe extern "C" fn(Component, *mut FmuState) -> StatusCode;
/// `fmi2SerializedFMUstateSizeTYPE`.
pub type SerializedFmuStateSizeFn =
    unsafe extern "C" fn(Component, FmuState, *mut usize) -> StatusCode;
/// `fmi2SerializeFMUstateTYPE`.
pub type SerializeFmuStateFn =
    unsafe extern "C" fn(Component, FmuState, *mut Byte, usize) -> StatusCode;
/// `fmi2DeSerializeFMUstateTYPE`.
pub type DeSerializeFmuStateFn =
    unsafe extern "C" fn(Component, *const Byte, usize, *mut FmuState) -> StatusCode;
/// `fmi2GetDirectionalDerivativeTYPE`: `(c, vUnknown_ref, nUnknown, vKnown_ref, nKnown,
/// dvKnown, dvUnknown)`.
pub type GetDirectionalDerivativeFn = unsafe extern "C" fn(
    Component,
    *const ValueReference,
    usize,
    *const ValueReference,
    usize,
    *const Real,
    *mut Real,
) -> StatusCode;
/// `fmi2SetRealInputDerivativesTYPE`: `(c, vr, nvr, order, value)`.
pub type SetRealInputDerivativesFn = unsafe extern "C" fn(
    Component,
    *const ValueReference,
    usize,
    *const Integer,
    *const Real,
) -> StatusCode;
/// `fmi2GetRealOutputDerivativesTYPE`: `(c, vr, nvr, order, value)`.
pub type GetRealOutputDerivativesFn = unsafe extern "C" fn(
    Component,
    *const ValueReference,
    usize,
    *const Integer,
    *mut Real,
) -> StatusCode;
/// `fmi2DoStepTYPE`: `(c, currentCommunicationPoint, communicationStepSize,
/// noSetFMUStatePriorToCurrentPoint)`.
pub type DoStepFn = unsafe extern "C" fn(Component, Real, Real, Boolean) -> StatusCode;
/// `fmi2CancelStepTYPE`.
pub type CancelStepFn = unsafe extern "C" fn(Component) -> StatusCode;
/// `fmi2GetStatusTYPE`: `(c, fmi2StatusKind, value)`; `value` is an `fmi2Status`.
pub type GetStatusFn = unsafe extern "C" fn(Component, c_int, *mut c_int) -> StatusCode;
/// `fmi2GetRealStatusTYPE`.
pub type GetRealStatusFn = unsafe extern "C" fn(Component, c_int, *mut Real) -> StatusCode;
/// `fmi2GetIntegerStatusTYPE`.
pub type GetIntegerStatusFn = unsafe extern "C" fn(Component, c_int, *mut Integer) -> StatusCode;
/// `fmi2GetBooleanStatusTYPE`.
pub type GetBooleanStatusFn = unsafe extern "C" fn(Component, c_int, *mut Boolean) -> StatusCode;
/// `fmi2GetStringStatusTYPE`.
pub type GetStringStatusFn = unsafe extern "C" fn(Component, c_int, *mut FmiString) -> StatusCode;

/// The names of the 34 functions of FMI 2.0 common + Co-Simulation, as exported by
/// [`crate::export_fmi2!`] and looked up by an importer.
pub const FUNCTION_NAMES: [&str; 34] = [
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
