//! [`export_fmi3!`](crate::export_fmi3): the unmangled `extern "C"` functions of FMI 3.0 for
//! one model, each delegating to its generic counterpart in [`crate::abi`].

/// Exports every function of `fmi3Functions.h` ([`crate::ffi::FUNCTION_NAMES`]) for the
/// [`crate::Model`] given, as `#[no_mangle] pub unsafe extern "C" fn`s of the crate the macro is
/// used in. Use it once per cdylib, in its ABI module, next to `fmi2::export_fmi2!`: the one
/// binary then serves both FMUs (the FMI 2.0 and the FMI 3.0 names do not overlap).
///
/// ```ignore
/// fmi3::export_fmi3!(crate::fmi::instance::TsdBridge);
/// ```
///
/// Each export has the type [`crate::ffi`] declares for it (`fmi3DoStep: DoStepFn`, checked at
/// compile time). No panic crosses the ABI (the generic functions catch them).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::__fmi3_functions!(all(); $model);
    };
}

/// The functions of [`export_fmi3!`](crate::export_fmi3) without `#[no_mangle]`, for linking
/// more than one model into one binary (fuzz drivers).
#[macro_export]
macro_rules! fmi3_functions {
    ($model:ty) => {
        $crate::__fmi3_functions!(any(); $model);
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_functions {
    ($unmangled:meta; $model:ty) => {
        /// `fmi3GetVersion`: `"3.0"`.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code)]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            $crate::abi::fmi3GetVersion()
        }
        const _: $crate::ffi::GetVersionFn = fmi3GetVersion;

        /// `fmi3InstantiateCoSimulation`, for this crate's model.
        ///
        /// # Safety
        /// The FMI 3.0 contract for every pointer argument.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            instance_name: $crate::ffi::FmiString,
            instantiation_token: $crate::ffi::FmiString,
            resource_path: $crate::ffi::FmiString,
            visible: $crate::ffi::Boolean,
            logging_on: $crate::ffi::Boolean,
            event_mode_used: $crate::ffi::Boolean,
            early_return_allowed: $crate::ffi::Boolean,
            required_intermediate_variables: *const $crate::ffi::ValueReference,
            n_required_intermediate_variables: usize,
            instance_environment: $crate::ffi::InstanceEnvironment,
            log_message: Option<$crate::ffi::LogMessageCallback>,
            intermediate_update: Option<$crate::ffi::IntermediateUpdateCallback>,
        ) -> $crate::ffi::Instance {
            // SAFETY: the caller's FMI 3.0 contract is the generic function's.
            unsafe {
                $crate::abi::fmi3InstantiateCoSimulation::<$model>(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    required_intermediate_variables,
                    n_required_intermediate_variables,
                    instance_environment,
                    log_message,
                    intermediate_update,
                )
            }
        }
        const _: $crate::ffi::InstantiateCoSimulationFn = fmi3InstantiateCoSimulation;

        /// `fmi3InstantiateModelExchange`: refused (Co-Simulation only), NULL.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code)]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            instance_name: $crate::ffi::FmiString,
            instantiation_token: $crate::ffi::FmiString,
            resource_path: $crate::ffi::FmiString,
            visible: $crate::ffi::Boolean,
            logging_on: $crate::ffi::Boolean,
            instance_environment: $crate::ffi::InstanceEnvironment,
            log_message: Option<$crate::ffi::LogMessageCallback>,
        ) -> $crate::ffi::Instance {
            $crate::abi::fmi3InstantiateModelExchange::<$model>(
                instance_name,
                instantiation_token,
                resource_path,
                visible,
                logging_on,
                instance_environment,
                log_message,
            )
        }
        const _: $crate::ffi::InstantiateModelExchangeFn = fmi3InstantiateModelExchange;

        /// `fmi3InstantiateScheduledExecution`: refused (Co-Simulation only), NULL.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            instance_name: $crate::ffi::FmiString,
            instantiation_token: $crate::ffi::FmiString,
            resource_path: $crate::ffi::FmiString,
            visible: $crate::ffi::Boolean,
            logging_on: $crate::ffi::Boolean,
            instance_environment: $crate::ffi::InstanceEnvironment,
            log_message: Option<$crate::ffi::LogMessageCallback>,
            clock_update: Option<$crate::ffi::ClockUpdateCallback>,
            lock_preemption: Option<$crate::ffi::PreemptionCallback>,
            unlock_preemption: Option<$crate::ffi::PreemptionCallback>,
        ) -> $crate::ffi::Instance {
            $crate::abi::fmi3InstantiateScheduledExecution::<$model>(
                instance_name,
                instantiation_token,
                resource_path,
                visible,
                logging_on,
                instance_environment,
                log_message,
                clock_update,
                lock_preemption,
                unlock_preemption,
            )
        }
        const _: $crate::ffi::InstantiateScheduledExecutionFn = fmi3InstantiateScheduledExecution;

        /// `fmi3FreeInstance`.
        ///
        /// # Safety
        /// `c` is NULL or an instance of this model, not used afterwards.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code)]
        pub unsafe extern "C" fn fmi3FreeInstance(c: $crate::ffi::Instance) {
            // SAFETY: the caller's FMI 3.0 contract is the generic function's.
            unsafe { $crate::abi::fmi3FreeInstance::<$model>(c) }
        }
        const _: $crate::ffi::FreeInstanceFn = fmi3FreeInstance;

        $crate::__fmi3_status_functions! { $unmangled; $model;
            fmi3SetDebugLogging(c: $crate::ffi::Instance, logging_on: $crate::ffi::Boolean, n_categories: usize, categories: *const $crate::ffi::FmiString) => $crate::ffi::SetDebugLoggingFn;
            fmi3EnterInitializationMode(c: $crate::ffi::Instance, tolerance_defined: $crate::ffi::Boolean, tolerance: $crate::ffi::Float64, start_time: $crate::ffi::Float64, stop_time_defined: $crate::ffi::Boolean, stop_time: $crate::ffi::Float64) => $crate::ffi::EnterInitializationModeFn;
            fmi3ExitInitializationMode(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3EnterEventMode(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3Terminate(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3Reset(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3EnterConfigurationMode(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3ExitConfigurationMode(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3EvaluateDiscreteStates(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3EnterContinuousTimeMode(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3EnterStepMode(c: $crate::ffi::Instance) => $crate::ffi::InstanceFn;
            fmi3GetFloat32(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut f32, n_values: usize) => $crate::ffi::GetFn<f32>;
            fmi3GetFloat64(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut f64, n_values: usize) => $crate::ffi::GetFn<f64>;
            fmi3GetInt8(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut i8, n_values: usize) => $crate::ffi::GetFn<i8>;
            fmi3GetUInt8(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut u8, n_values: usize) => $crate::ffi::GetFn<u8>;
            fmi3GetInt16(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut i16, n_values: usize) => $crate::ffi::GetFn<i16>;
            fmi3GetUInt16(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut u16, n_values: usize) => $crate::ffi::GetFn<u16>;
            fmi3GetInt32(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut i32, n_values: usize) => $crate::ffi::GetFn<i32>;
            fmi3GetUInt32(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut u32, n_values: usize) => $crate::ffi::GetFn<u32>;
            fmi3GetInt64(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut i64, n_values: usize) => $crate::ffi::GetFn<i64>;
            fmi3GetUInt64(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut u64, n_values: usize) => $crate::ffi::GetFn<u64>;
            fmi3GetBoolean(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut $crate::ffi::Boolean, n_values: usize) => $crate::ffi::GetFn<$crate::ffi::Boolean>;
            fmi3GetString(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut $crate::ffi::FmiString, n_values: usize) => $crate::ffi::GetFn<$crate::ffi::FmiString>;
            fmi3SetFloat32(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const f32, n_values: usize) => $crate::ffi::SetFn<f32>;
            fmi3SetFloat64(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const f64, n_values: usize) => $crate::ffi::SetFn<f64>;
            fmi3SetInt8(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const i8, n_values: usize) => $crate::ffi::SetFn<i8>;
            fmi3SetUInt8(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const u8, n_values: usize) => $crate::ffi::SetFn<u8>;
            fmi3SetInt16(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const i16, n_values: usize) => $crate::ffi::SetFn<i16>;
            fmi3SetUInt16(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const u16, n_values: usize) => $crate::ffi::SetFn<u16>;
            fmi3SetInt32(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const i32, n_values: usize) => $crate::ffi::SetFn<i32>;
            fmi3SetUInt32(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const u32, n_values: usize) => $crate::ffi::SetFn<u32>;
            fmi3SetInt64(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const i64, n_values: usize) => $crate::ffi::SetFn<i64>;
            fmi3SetUInt64(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const u64, n_values: usize) => $crate::ffi::SetFn<u64>;
            fmi3SetBoolean(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const $crate::ffi::Boolean, n_values: usize) => $crate::ffi::SetFn<$crate::ffi::Boolean>;
            fmi3SetString(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const $crate::ffi::FmiString, n_values: usize) => $crate::ffi::SetFn<$crate::ffi::FmiString>;
            fmi3GetBinary(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, value_sizes: *mut usize, values: *mut $crate::ffi::Binary, n_values: usize) => $crate::ffi::GetBinaryFn;
            fmi3SetBinary(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, value_sizes: *const usize, values: *const $crate::ffi::Binary, n_values: usize) => $crate::ffi::SetBinaryFn;
            fmi3GetClock(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *mut $crate::ffi::Clock) => $crate::ffi::GetClockFn;
            fmi3SetClock(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const $crate::ffi::Clock) => $crate::ffi::SetClockFn;
            fmi3GetNumberOfVariableDependencies(c: $crate::ffi::Instance, vr: $crate::ffi::ValueReference, n: *mut usize) => $crate::ffi::GetNumberOfVariableDependenciesFn;
            fmi3GetVariableDependencies(c: $crate::ffi::Instance, dependent: $crate::ffi::ValueReference, a: *mut usize, b: *mut $crate::ffi::ValueReference, d: *mut usize, e: *mut $crate::ffi::DependencyKind, n: usize) => $crate::ffi::GetVariableDependenciesFn;
            fmi3GetFMUState(c: $crate::ffi::Instance, state: *mut $crate::ffi::FmuState) => $crate::ffi::GetFmuStateFn;
            fmi3SetFMUState(c: $crate::ffi::Instance, state: $crate::ffi::FmuState) => $crate::ffi::SetFmuStateFn;
            fmi3FreeFMUState(c: $crate::ffi::Instance, state: *mut $crate::ffi::FmuState) => $crate::ffi::FreeFmuStateFn;
            fmi3SerializedFMUStateSize(c: $crate::ffi::Instance, state: $crate::ffi::FmuState, size: *mut usize) => $crate::ffi::SerializedFmuStateSizeFn;
            fmi3SerializeFMUState(c: $crate::ffi::Instance, state: $crate::ffi::FmuState, serialized: *mut $crate::ffi::Byte, size: usize) => $crate::ffi::SerializeFmuStateFn;
            fmi3DeserializeFMUState(c: $crate::ffi::Instance, serialized: *const $crate::ffi::Byte, size: usize, state: *mut $crate::ffi::FmuState) => $crate::ffi::DeserializeFmuStateFn;
            fmi3GetDirectionalDerivative(c: $crate::ffi::Instance, unknowns: *const $crate::ffi::ValueReference, n_unknowns: usize, knowns: *const $crate::ffi::ValueReference, n_knowns: usize, seed: *const $crate::ffi::Float64, n_seed: usize, sensitivity: *mut $crate::ffi::Float64, n_sensitivity: usize) => $crate::ffi::DerivativeFn;
            fmi3GetAdjointDerivative(c: $crate::ffi::Instance, unknowns: *const $crate::ffi::ValueReference, n_unknowns: usize, knowns: *const $crate::ffi::ValueReference, n_knowns: usize, seed: *const $crate::ffi::Float64, n_seed: usize, sensitivity: *mut $crate::ffi::Float64, n_sensitivity: usize) => $crate::ffi::DerivativeFn;
            fmi3GetIntervalDecimal(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, intervals: *mut $crate::ffi::Float64, qualifiers: *mut $crate::ffi::IntervalQualifier) => $crate::ffi::GetIntervalDecimalFn;
            fmi3GetIntervalFraction(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, counters: *mut u64, resolutions: *mut u64, qualifiers: *mut $crate::ffi::IntervalQualifier) => $crate::ffi::GetIntervalFractionFn;
            fmi3GetShiftDecimal(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, shifts: *mut $crate::ffi::Float64) => $crate::ffi::GetShiftDecimalFn;
            fmi3GetShiftFraction(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, counters: *mut u64, resolutions: *mut u64) => $crate::ffi::GetShiftFractionFn;
            fmi3SetIntervalDecimal(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const $crate::ffi::Float64) => $crate::ffi::SetDecimalFn;
            fmi3SetShiftDecimal(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, values: *const $crate::ffi::Float64) => $crate::ffi::SetDecimalFn;
            fmi3SetIntervalFraction(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, counters: *const u64, resolutions: *const u64) => $crate::ffi::SetFractionFn;
            fmi3SetShiftFraction(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, counters: *const u64, resolutions: *const u64) => $crate::ffi::SetFractionFn;
            fmi3UpdateDiscreteStates(c: $crate::ffi::Instance, a: *mut $crate::ffi::Boolean, b: *mut $crate::ffi::Boolean, d: *mut $crate::ffi::Boolean, e: *mut $crate::ffi::Boolean, f: *mut $crate::ffi::Boolean, t: *mut $crate::ffi::Float64) => $crate::ffi::UpdateDiscreteStatesFn;
            fmi3CompletedIntegratorStep(c: $crate::ffi::Instance, no_set: $crate::ffi::Boolean, enter_event_mode: *mut $crate::ffi::Boolean, terminate: *mut $crate::ffi::Boolean) => $crate::ffi::CompletedIntegratorStepFn;
            fmi3SetTime(c: $crate::ffi::Instance, time: $crate::ffi::Float64) => $crate::ffi::SetTimeFn;
            fmi3SetContinuousStates(c: $crate::ffi::Instance, states: *const $crate::ffi::Float64, n: usize) => $crate::ffi::SetContinuousStatesFn;
            fmi3GetContinuousStateDerivatives(c: $crate::ffi::Instance, values: *mut $crate::ffi::Float64, n: usize) => $crate::ffi::GetFloat64ArrayFn;
            fmi3GetEventIndicators(c: $crate::ffi::Instance, values: *mut $crate::ffi::Float64, n: usize) => $crate::ffi::GetFloat64ArrayFn;
            fmi3GetContinuousStates(c: $crate::ffi::Instance, values: *mut $crate::ffi::Float64, n: usize) => $crate::ffi::GetFloat64ArrayFn;
            fmi3GetNominalsOfContinuousStates(c: $crate::ffi::Instance, values: *mut $crate::ffi::Float64, n: usize) => $crate::ffi::GetFloat64ArrayFn;
            fmi3GetNumberOfEventIndicators(c: $crate::ffi::Instance, n: *mut usize) => $crate::ffi::GetCountFn;
            fmi3GetNumberOfContinuousStates(c: $crate::ffi::Instance, n: *mut usize) => $crate::ffi::GetCountFn;
            fmi3GetOutputDerivatives(c: $crate::ffi::Instance, vr: *const $crate::ffi::ValueReference, nvr: usize, orders: *const i32, values: *mut $crate::ffi::Float64, n_values: usize) => $crate::ffi::GetOutputDerivativesFn;
            fmi3DoStep(c: $crate::ffi::Instance, current_communication_point: $crate::ffi::Float64, communication_step_size: $crate::ffi::Float64, no_set_fmu_state_prior_to_current_point: $crate::ffi::Boolean, event_handling_needed: *mut $crate::ffi::Boolean, terminate_simulation: *mut $crate::ffi::Boolean, early_return: *mut $crate::ffi::Boolean, last_successful_time: *mut $crate::ffi::Float64) => $crate::ffi::DoStepFn;
            fmi3ActivateModelPartition(c: $crate::ffi::Instance, clock: $crate::ffi::ValueReference, activation_time: $crate::ffi::Float64) => $crate::ffi::ActivateModelPartitionFn;
        }
    };
}

/// The functions that return an `fmi3Status` (used by `__fmi3_functions!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_status_functions {
    ($unmangled:meta; $model:ty; $($name:ident($($arg:ident: $ty:ty),* $(,)?) => $fn_type:ty;)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "` of FMI 3.0, for this crate's model.")]
            ///
            /// # Safety
            /// The FMI 3.0 contract for every pointer argument.
            #[cfg_attr($unmangled, no_mangle)]
            #[allow(unsafe_code, clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $crate::ffi::StatusCode {
                // SAFETY: the caller's FMI 3.0 contract is the generic function's.
                unsafe { $crate::abi::$name::<$model>($($arg),*) }
            }
            const _: $fn_type = $name;
        )*
    };
}
