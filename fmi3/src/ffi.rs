//! The FMI 3.0 C ABI of `fmi3PlatformTypes.h` / `fmi3FunctionTypes.h`, declared once: the
//! types, the status values, the callbacks, and one function-pointer type per function (the
//! importer's view; the exports of [`crate::export_fmi3!`] are checked against them at compile
//! time). A returned `fmi3Status` crosses as a [`StatusCode`] (`c_int`): a value from the other
//! side outside the enumeration is an error, not undefined behaviour.
//!
//! `fmi3Boolean` and `fmi3Clock` are C's `bool`, Rust's `bool` (same size and values).
#![allow(unsafe_code)]

use std::ffi::{c_char, c_int, c_void};

/// `fmi3Instance`.
pub type Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's pointer, passed back to its callbacks.
pub type InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`.
pub type FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type ValueReference = u32;
/// `fmi3Float64`.
pub type Float64 = f64;
/// `fmi3Boolean`.
pub type Boolean = bool;
/// `fmi3String`.
pub type FmiString = *const c_char;
/// `fmi3Byte`.
pub type Byte = u8;
/// `fmi3Binary`.
pub type Binary = *const u8;
/// `fmi3Clock`.
pub type Clock = bool;
/// `fmi3Status` as it crosses the ABI.
pub type StatusCode = c_int;
/// `fmi3DependencyKind`.
pub type DependencyKind = c_int;
/// `fmi3IntervalQualifier`.
pub type IntervalQualifier = c_int;

/// `fmi3OK`, ... (the values of [`fmi2::Status`], which this layer returns; FMI 3.0 has no
/// `Pending`).
pub const FMI3_OK: StatusCode = 0;
pub const FMI3_WARNING: StatusCode = 1;
pub const FMI3_DISCARD: StatusCode = 2;
pub const FMI3_ERROR: StatusCode = 3;
pub const FMI3_FATAL: StatusCode = 4;

/// The standard's name of a status code (`"fmi3Warning"`), `None` outside the enumeration.
pub fn status_name(code: StatusCode) -> Option<&'static str> {
    Some(match code {
        FMI3_OK => "fmi3OK",
        FMI3_WARNING => "fmi3Warning",
        FMI3_DISCARD => "fmi3Discard",
        FMI3_ERROR => "fmi3Error",
        FMI3_FATAL => "fmi3Fatal",
        _ => return None,
    })
}

/// `fmi3GetVersion()`.
pub const VERSION: &std::ffi::CStr = c"3.0";

/// `fmi3LogMessageCallback`: `(instanceEnvironment, status, category, message)`.
pub type LogMessageCallback =
    unsafe extern "C" fn(InstanceEnvironment, StatusCode, FmiString, FmiString);
/// `fmi3IntermediateUpdateCallback` (never called: no intermediate updates).
pub type IntermediateUpdateCallback = unsafe extern "C" fn(
    InstanceEnvironment,
    Float64,
    Boolean,
    Boolean,
    Boolean,
    Boolean,
    *mut Boolean,
    *mut Float64,
);
/// `fmi3ClockUpdateCallback` (Scheduled Execution, not provided).
pub type ClockUpdateCallback = unsafe extern "C" fn(InstanceEnvironment);
/// `fmi3LockPreemptionCallback` / `fmi3UnlockPreemptionCallback`.
pub type PreemptionCallback = unsafe extern "C" fn();

/// Calls the importer's log callback with `message` (FMI 3.0 messages are plain text, no
/// format).
pub(crate) fn call_logger(
    callback: LogMessageCallback,
    environment: InstanceEnvironment,
    status: fmi2::Status,
    category: &std::ffi::CStr,
    message: &std::ffi::CStr,
) {
    // SAFETY: the importer gave this callback and environment at instantiation for the
    // lifetime of the instance (FMI 3.0 contract); both strings are NUL-terminated and outlive
    // the call.
    unsafe {
        callback(
            environment,
            status as c_int,
            category.as_ptr(),
            message.as_ptr(),
        )
    }
}

type Vr = *const ValueReference;

/// `fmi3GetVersionTYPE`.
pub type GetVersionFn = unsafe extern "C" fn() -> *const c_char;
/// `fmi3SetDebugLoggingTYPE`: `(instance, loggingOn, nCategories, categories)`.
pub type SetDebugLoggingFn =
    unsafe extern "C" fn(Instance, Boolean, usize, *const FmiString) -> StatusCode;
/// `fmi3InstantiateModelExchangeTYPE`: `(instanceName, instantiationToken, resourcePath,
/// visible, loggingOn, instanceEnvironment, logMessage)`.
pub type InstantiateModelExchangeFn = unsafe extern "C" fn(
    FmiString,
    FmiString,
    FmiString,
    Boolean,
    Boolean,
    InstanceEnvironment,
    Option<LogMessageCallback>,
) -> Instance;
/// `fmi3InstantiateCoSimulationTYPE`: `(instanceName, instantiationToken, resourcePath,
/// visible, loggingOn, eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables,
/// nRequiredIntermediateVariables, instanceEnvironment, logMessage, intermediateUpdate)`.
pub type InstantiateCoSimulationFn = unsafe extern "C" fn(
    FmiString,
    FmiString,
    FmiString,
    Boolean,
    Boolean,
    Boolean,
    Boolean,
    Vr,
    usize,
    InstanceEnvironment,
    Option<LogMessageCallback>,
    Option<IntermediateUpdateCallback>,
) -> Instance;
/// `fmi3InstantiateScheduledExecutionTYPE`.
pub type InstantiateScheduledExecutionFn = unsafe extern "C" fn(
    FmiString,
    FmiString,
    FmiString,
    Boolean,
    Boolean,
    InstanceEnvironment,
    Option<LogMessageCallback>,
    Option<ClockUpdateCallback>,
    Option<PreemptionCallback>,
    Option<PreemptionCallback>,
) -> Instance;
/// `fmi3FreeInstanceTYPE`.
pub type FreeInstanceFn = unsafe extern "C" fn(Instance);
/// `fmi3EnterInitializationModeTYPE`: `(instance, toleranceDefined, tolerance, startTime,
/// stopTimeDefined, stopTime)`.
pub type EnterInitializationModeFn =
    unsafe extern "C" fn(Instance, Boolean, Float64, Float64, Boolean, Float64) -> StatusCode;
/// `fmi3ExitInitializationModeTYPE`, `fmi3EnterEventModeTYPE`, `fmi3TerminateTYPE`,
/// `fmi3ResetTYPE`, `fmi3EnterConfigurationModeTYPE`, `fmi3ExitConfigurationModeTYPE`,
/// `fmi3EvaluateDiscreteStatesTYPE`, `fmi3EnterContinuousTimeModeTYPE`, `fmi3EnterStepModeTYPE`:
/// `(instance)`.
pub type InstanceFn = unsafe extern "C" fn(Instance) -> StatusCode;
/// `fmi3Get<T>TYPE`: `(instance, valueReferences, nValueReferences, values, nValues)`.
pub type GetFn<T> = unsafe extern "C" fn(Instance, Vr, usize, *mut T, usize) -> StatusCode;
/// `fmi3Set<T>TYPE`: `(instance, valueReferences, nValueReferences, values, nValues)`.
pub type SetFn<T> = unsafe extern "C" fn(Instance, Vr, usize, *const T, usize) -> StatusCode;
/// `fmi3GetBinaryTYPE`: `(instance, vrs, nvr, valueSizes, values, nValues)`.
pub type GetBinaryFn =
    unsafe extern "C" fn(Instance, Vr, usize, *mut usize, *mut Binary, usize) -> StatusCode;
/// `fmi3SetBinaryTYPE`.
pub type SetBinaryFn =
    unsafe extern "C" fn(Instance, Vr, usize, *const usize, *const Binary, usize) -> StatusCode;
/// `fmi3GetClockTYPE`: `(instance, vrs, nvr, values)`.
pub type GetClockFn = unsafe extern "C" fn(Instance, Vr, usize, *mut Clock) -> StatusCode;
/// `fmi3SetClockTYPE`.
pub type SetClockFn = unsafe extern "C" fn(Instance, Vr, usize, *const Clock) -> StatusCode;
/// `fmi3GetNumberOfVariableDependenciesTYPE`: `(instance, valueReference, nDependencies)`.
pub type GetNumberOfVariableDependenciesFn =
    unsafe extern "C" fn(Instance, ValueReference, *mut usize) -> StatusCode;
/// `fmi3GetVariableDependenciesTYPE`: `(instance, dependent, elementIndicesOfDependent,
/// independents, elementIndicesOfIndependents, dependencyKinds, nDependencies)`.
pub type GetVariableDependenciesFn = unsafe extern "C" fn(
    Instance,
    ValueReference,
    *mut usize,
    *mut ValueReference,
    *mut usize,
    *mut DependencyKind,
    usize,
) -> StatusCode;
/// `fmi3GetFMUStateTYPE`.
pub type GetFmuStateFn = unsafe extern "C" fn(Instance, *mut FmuState) -> StatusCode;
/// `fmi3SetFMUStateTYPE`.
pub type SetFmuStateFn = unsafe extern "C" fn(Instance, FmuState) -> StatusCode;
/// `fmi3FreeFMUStateTYPE`.
pub type FreeFmuStateFn = unsafe extern "C" fn(Instance, *mut FmuState) -> StatusCode;
/// `fmi3SerializedFMUStateSizeTYPE`.
pub type SerializedFmuStateSizeFn =
    unsafe extern "C" fn(Instance, FmuState, *mut usize) -> StatusCode;
/// `fmi3SerializeFMUStateTYPE`.
pub type SerializeFmuStateFn =
    unsafe extern "C" fn(Instance, FmuState, *mut Byte, usize) -> StatusCode;
/// `fmi3DeserializeFMUStateTYPE`.
pub type DeserializeFmuStateFn =
    unsafe extern "C" fn(Instance, *const Byte, usize, *mut FmuState) -> StatusCode;
/// `fmi3GetDirectionalDerivativeTYPE` / `fmi3GetAdjointDerivativeTYPE`: `(instance, unknowns,
/// nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity)`.
pub type DerivativeFn = unsafe extern "C" fn(
    Instance,
    Vr,
    usize,
    Vr,
    usize,
    *const Float64,
    usize,
    *mut Float64,
    usize,
) -> StatusCode;
/// `fmi3GetIntervalDecimalTYPE`: `(instance, vrs, nvr, intervals, qualifiers)`.
pub type GetIntervalDecimalFn =
    unsafe extern "C" fn(Instance, Vr, usize, *mut Float64, *mut IntervalQualifier) -> StatusCode;
/// `fmi3GetIntervalFractionTYPE`: `(instance, vrs, nvr, counters, resolutions, qualifiers)`.
pub type GetIntervalFractionFn = unsafe extern "C" fn(
    Instance,
    Vr,
    usize,
    *mut u64,
    *mut u64,
    *mut IntervalQualifier,
) -> StatusCode;
/// `fmi3GetShiftDecimalTYPE`: `(instance, vrs, nvr, shifts)`.
pub type GetShiftDecimalFn = unsafe extern "C" fn(Instance, Vr, usize, *mut Float64) -> StatusCode;
/// `fmi3GetShiftFractionTYPE`: `(instance, vrs, nvr, counters, resolutions)`.
pub type GetShiftFractionFn =
    unsafe extern "C" fn(Instance, Vr, usize, *mut u64, *mut u64) -> StatusCode;
/// `fmi3SetIntervalDecimalTYPE` / `fmi3SetShiftDecimalTYPE`: `(instance, vrs, nvr, values)`.
pub type SetDecimalFn = unsafe extern "C" fn(Instance, Vr, usize, *const Float64) -> StatusCode;
/// `fmi3SetIntervalFractionTYPE` / `fmi3SetShiftFractionTYPE`: `(instance, vrs, nvr, counters,
/// resolutions)`.
pub type SetFractionFn =
    unsafe extern "C" fn(Instance, Vr, usize, *const u64, *const u64) -> StatusCode;
/// `fmi3UpdateDiscreteStatesTYPE`: `(instance, discreteStatesNeedUpdate, terminateSimulation,
/// nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined,
/// nextEventTime)`.
pub type UpdateDiscreteStatesFn = unsafe extern "C" fn(
    Instance,
    *mut Boolean,
    *mut Boolean,
    *mut Boolean,
    *mut Boolean,
    *mut Boolean,
    *mut Float64,
) -> StatusCode;
/// `fmi3CompletedIntegratorStepTYPE`: `(instance, noSetFMUStatePriorToCurrentPoint,
/// enterEventMode, terminateSimulation)`.
pub type CompletedIntegratorStepFn =
    unsafe extern "C" fn(Instance, Boolean, *mut Boolean, *mut Boolean) -> StatusCode;
/// `fmi3SetTimeTYPE`.
pub type SetTimeFn = unsafe extern "C" fn(Instance, Float64) -> StatusCode;
/// `fmi3SetContinuousStatesTYPE`: `(instance, continuousStates, nContinuousStates)`.
pub type SetContinuousStatesFn =
    unsafe extern "C" fn(Instance, *const Float64, usize) -> StatusCode;
/// `fmi3GetContinuousStateDerivativesTYPE`, `fmi3GetEventIndicatorsTYPE`,
/// `fmi3GetContinuousStatesTYPE`, `fmi3GetNominalsOfContinuousStatesTYPE`: `(instance, values,
/// n)`.
pub type GetFloat64ArrayFn = unsafe extern "C" fn(Instance, *mut Float64, usize) -> StatusCode;
/// `fmi3GetNumberOfEventIndicatorsTYPE` / `fmi3GetNumberOfContinuousStatesTYPE`.
pub type GetCountFn = unsafe extern "C" fn(Instance, *mut usize) -> StatusCode;
/// `fmi3GetOutputDerivativesTYPE`: `(instance, vrs, nvr, orders, values, nValues)`.
pub type GetOutputDerivativesFn =
    unsafe extern "C" fn(Instance, Vr, usize, *const i32, *mut Float64, usize) -> StatusCode;
/// `fmi3DoStepTYPE`: `(instance, currentCommunicationPoint, communicationStepSize,
/// noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded, terminateSimulation, earlyReturn,
/// lastSuccessfulTime)`.
pub type DoStepFn = unsafe extern "C" fn(
    Instance,
    Float64,
    Float64,
    Boolean,
    *mut Boolean,
    *mut Boolean,
    *mut Boolean,
    *mut Float64,
) -> StatusCode;
/// `fmi3ActivateModelPartitionTYPE`: `(instance, clockReference, activationTime)`.
pub type ActivateModelPartitionFn =
    unsafe extern "C" fn(Instance, ValueReference, Float64) -> StatusCode;

/// Every function of `fmi3Functions.h`, the ones [`crate::export_fmi3!`] exports.
pub const FUNCTION_NAMES: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
