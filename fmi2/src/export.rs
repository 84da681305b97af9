//! [`export_fmi2!`](crate::export_fmi2): the 34 unmangled `extern "C"` functions of one model,
//! each delegating to its generic counterpart in [`crate::abi`].

/// Exports the 34 FMI 2.0 common and Co-Simulation functions (`fmi2GetTypesPlatform` …
/// `fmi2GetStringStatus`, [`crate::ffi::FUNCTION_NAMES`]) for the [`crate::Model`] given, as
/// `#[no_mangle] pub unsafe extern "C" fn`s of the crate the macro is used in (its cdylib is the
/// FMU's binary). Use it once per cdylib, in its ABI module:
///
/// ```ignore
/// fmi2::export_fmi2!(crate::fmi::instance::Bridge);
/// ```
///
/// Every function but the two that take no pointer is `unsafe`: its contract is the FMI 2.0
/// one (see [`crate::abi`]). No panic crosses the ABI (the generic functions catch them). Each
/// export has the type [`crate::ffi`] declares for it (`fmi2DoStep: DoStepFn`, checked at
/// compile time); statuses cross as [`crate::ffi::StatusCode`].
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__fmi2_functions!(all(); $model);
    };
}

/// The 34 functions of [`export_fmi2!`](crate::export_fmi2) with the same names, types and
/// contracts but not `#[no_mangle]`: a module of them is an FMU's function table for linking
/// more than one model into one binary (in-process importers, fuzz drivers), where the
/// unmangled exports of two FMUs would clash.
///
/// ```ignore
/// mod processor_functions {
///     fmi2::fmi2_functions!(processor_fmu::fmi::TsdProcessor);
/// }
/// let do_step: fmi2::ffi::DoStepFn = processor_functions::fmi2DoStep;
/// ```
#[macro_export]
macro_rules! fmi2_functions {
    ($model:ty) => {
        $crate::__fmi2_functions!(any(); $model);
    };
}

/// The 34 functions for [`export_fmi2!`](crate::export_fmi2) (`$unmangled` = `all()`) and
/// [`fmi2_functions!`](crate::fmi2_functions) (`any()`): `#[cfg_attr($unmangled, no_mangle)]`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_functions {
    ($unmangled:meta; $model:ty) => {
        /// `fmi2GetTypesPlatform`: `"default"`.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::abi::fmi2GetTypesPlatform()
        }

        /// `fmi2GetVersion`: `"2.0"`.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::abi::fmi2GetVersion()
        }

        /// `fmi2Instantiate` of FMI 2.0, for this crate's model.
        ///
        /// # Safety
        /// The FMI 2.0 contract for every pointer argument.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: $crate::ffi::FmiString,
            fmu_type: ::std::ffi::c_int,
            fmu_guid: $crate::ffi::FmiString,
            fmu_resource_location: $crate::ffi::FmiString,
            functions: *const $crate::ffi::CallbackFunctions,
            visible: $crate::ffi::Boolean,
            logging_on: $crate::ffi::Boolean,
        ) -> $crate::ffi::Component {
            // SAFETY: the caller's FMI 2.0 contract is the generic function's.
            unsafe {
                $crate::abi::fmi2Instantiate::<$model>(
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    fmu_resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }
        }

        /// `fmi2FreeInstance` of FMI 2.0, for this crate's model.
        ///
        /// # Safety
        /// `c` is NULL or an instance from fmi2Instantiate, not used afterwards.
        #[cfg_attr($unmangled, no_mangle)]
        #[allow(unsafe_code)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::ffi::Component) {
            // SAFETY: the caller's FMI 2.0 contract is the generic function's.
            unsafe { $crate::abi::fmi2FreeInstance::<$model>(c) }
        }

        const _: () = {
            // The exports have the types the importers use.
            let _: $crate::ffi::GetTypesPlatformFn = fmi2GetTypesPlatform;
            let _: $crate::ffi::GetVersionFn = fmi2GetVersion;
            let _: $crate::ffi::InstantiateFn = fmi2Instantiate;
            let _: $crate::ffi::FreeInstanceFn = fmi2FreeInstance;
        };

        $crate::__fmi2_status_functions! { $unmangled; $model;
            fmi2SetDebugLogging(c: $crate::ffi::Component, logging_on: $crate::ffi::Boolean,
                n_categories: usize, categories: *const $crate::ffi::FmiString) => SetDebugLoggingFn;
            fmi2SetupExperiment(c: $crate::ffi::Component, tolerance_defined: $crate::ffi::Boolean,
                tolerance: $crate::ffi::Real, start_time: $crate::ffi::Real,
                stop_time_defined: $crate::ffi::Boolean, stop_time: $crate::ffi::Real) => SetupExperimentFn;
            fmi2EnterInitializationMode(c: $crate::ffi::Component) => EnterInitializationModeFn;
            fmi2ExitInitializationMode(c: $crate::ffi::Component) => ExitInitializationModeFn;
            fmi2Terminate(c: $crate::ffi::Component) => TerminateFn;
            fmi2Reset(c: $crate::ffi::Component) => ResetFn;
            fmi2GetReal(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, value: *mut $crate::ffi::Real) => GetRealFn;
            fmi2GetInteger(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, value: *mut $crate::ffi::Integer) => GetIntegerFn;
            fmi2GetBoolean(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, value: *mut $crate::ffi::Boolean) => GetBooleanFn;
            fmi2GetString(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, value: *mut $crate::ffi::FmiString) => GetStringFn;
            fmi2SetReal(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, value: *const $crate::ffi::Real) => SetRealFn;
            fmi2SetInteger(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, value: *const $crate::ffi::Integer) => SetIntegerFn;
            fmi2SetBoolean(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, value: *const $crate::ffi::Boolean) => SetBooleanFn;
            fmi2SetString(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, value: *const $crate::ffi::FmiString) => SetStringFn;
            fmi2GetFMUstate(c: $crate::ffi::Component, state: *mut $crate::ffi::FmuState) => GetFmuStateFn;
            fmi2SetFMUstate(c: $crate::ffi::Component, state: $crate::ffi::FmuState) => SetFmuStateFn;
            fmi2FreeFMUstate(c: $crate::ffi::Component, state: *mut $crate::ffi::FmuState) => FreeFmuStateFn;
            fmi2SerializedFMUstateSize(c: $crate::ffi::Component, state: $crate::ffi::FmuState,
                size: *mut usize) => SerializedFmuStateSizeFn;
            fmi2SerializeFMUstate(c: $crate::ffi::Component, state: $crate::ffi::FmuState,
                serialized: *mut $crate::ffi::Byte, size: usize) => SerializeFmuStateFn;
            fmi2DeSerializeFMUstate(c: $crate::ffi::Component, serialized: *const $crate::ffi::Byte,
                size: usize, state: *mut $crate::ffi::FmuState) => DeSerializeFmuStateFn;
            fmi2GetDirectionalDerivative(c: $crate::ffi::Component,
                v_unknown_ref: *const $crate::ffi::ValueReference, n_unknown: usize,
                v_known_ref: *const $crate::ffi::ValueReference, n_known: usize,
                dv_known: *const $crate::ffi::Real, dv_unknown: *mut $crate::ffi::Real) => GetDirectionalDerivativeFn;
            fmi2SetRealInputDerivatives(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, order: *const $crate::ffi::Integer, value: *const $crate::ffi::Real) => SetRealInputDerivativesFn;
            fmi2GetRealOutputDerivatives(c: $crate::ffi::Component, vr: *const $crate::ffi::ValueReference,
                nvr: usize, order: *const $crate::ffi::Integer, value: *mut $crate::ffi::Real) => GetRealOutputDerivativesFn;
            fmi2DoStep(c: $crate::ffi::Component, current_communication_point: $crate::ffi::Real,
                communication_step_size: $crate::ffi::Real,
                no_set_fmu_state_prior_to_current_point: $crate::ffi::Boolean) => DoStepFn;
            fmi2CancelStep(c: $crate::ffi::Component) => CancelStepFn;
            fmi2GetStatus(c: $crate::ffi::Component, kind: ::std::ffi::c_int,
                value: *mut ::std::ffi::c_int) => GetStatusFn;
            fmi2GetRealStatus(c: $crate::ffi::Component, kind: ::std::ffi::c_int,
                value: *mut $crate::ffi::Real) => GetRealStatusFn;
            fmi2GetIntegerStatus(c: $crate::ffi::Component, kind: ::std::ffi::c_int,
                value: *mut $crate::ffi::Integer) => GetIntegerStatusFn;
            fmi2GetBooleanStatus(c: $crate::ffi::Component, kind: ::std::ffi::c_int,
                value: *mut $crate::ffi::Boolean) => GetBooleanStatusFn;
            fmi2GetStringStatus(c: $crate::ffi::Component, kind: ::std::ffi::c_int,
                value: *mut $crate::ffi::FmiString) => GetStringStatusFn;
        }
    };
}

/// The 30 functions that return an `fmi2Status` (used by `__fmi2_functions!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_status_functions {
    ($unmangled:meta; $model:ty; $($name:ident($($arg:ident: $ty:ty),* $(,)?) => $fn_type:ident;)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "` of FMI 2.0, for this crate's model.")]
            ///
            /// # Safety
            /// The FMI 2.0 contract for every pointer argument.
            #[cfg_attr($unmangled, no_mangle)]
            #[allow(unsafe_code)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $crate::ffi::StatusCode {
                // SAFETY: the caller's FMI 2.0 contract is the generic function's.
                unsafe { $crate::abi::$name::<$model>($($arg),*) as $crate::ffi::StatusCode }
            }
            const _: $crate::ffi::$fn_type = $name;
        )*
    };
}
