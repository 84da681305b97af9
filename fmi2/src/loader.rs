//! An FMU's shared library loaded with libloading and called as an importer calls it, with
//! the C types of [`crate::ffi`]: what the FMUs' own C-ABI tests and benchmarks share (feature
//! `loader`). One of the ABI modules allowed to use `unsafe`.
//!
//! The logger: `fmi2CallbackLogger` is variadic and stable Rust cannot define a variadic
//! function, but this layer always calls it with the format `"%s"` and exactly one string
//! argument, which on the x86-64 and AArch64 Linux ABIs arrives exactly like a sixth fixed
//! argument. So [`callbacks`] hands out a six-argument function as the logger; it is only
//! sound for FMUs built on this layer.
#![allow(unsafe_code)]

use crate::ffi::{self, CallbackFunctions, CallbackLogger};
use libloading::Library;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// One logged message: status, category, text.
#[derive(Clone, Debug)]
pub struct Message {
    pub status: ffi::StatusCode,
    pub category: String,
    pub text: String,
}

/// An instance's message log, the logger's component environment.
pub type Log = Mutex<Vec<Message>>;

unsafe extern "C" fn logger(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the &Log given to `callbacks`, alive for the instance; the strings are
    // the FMU's NUL-terminated C strings.
    unsafe {
        let log = &*(env as *const Log);
        assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
        log.lock().unwrap().push(Message {
            status,
            category: CStr::from_ptr(category).to_string_lossy().into_owned(),
            text: CStr::from_ptr(message).to_string_lossy().into_owned(),
        });
    }
}

/// The callbacks of an instance whose messages go to `log` (which must outlive it): the
/// logger above, no memory functions, no step-finished callback.
pub fn callbacks(log: &Log) -> CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    // SAFETY: the layer calls the logger with exactly the six arguments `logger` takes (see
    // the module docs).
    let logger = unsafe { std::mem::transmute::<Fixed, CallbackLogger>(logger) };
    CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut c_void,
    }
}

macro_rules! api {
    ($($field:ident : $sym:literal : $ty:ident;)*) => {
        /// The loaded library and its 34 functions (the types of [`crate::ffi`]).
        pub struct Api {
            _lib: Library,
            $(pub $field: ffi::$ty,)*
        }
        impl Api {
            /// Loads the shared library at `path` and every fmi2 function from it.
            ///
            /// # Panics
            /// If the library or a function is missing (this is test support).
            pub fn load(path: &Path) -> Api {
                // SAFETY: an FMU built on this layer: its initialisers are Rust's, and the
                // symbols have these C signatures (the export macro checks them).
                unsafe {
                    let lib = Library::new(path)
                        .unwrap_or_else(|e| panic!("load {}: {e}", path.display()));
                    Api {
                        $($field: *lib.get::<ffi::$ty>($sym).unwrap_or_else(|e| panic!("{}: {e}", stringify!($sym))),)*
                        _lib: lib,
                    }
                }
            }
        }
    };
}

api! {
    get_types_platform: b"fmi2GetTypesPlatform": GetTypesPlatformFn;
    get_version: b"fmi2GetVersion": GetVersionFn;
    set_debug_logging: b"fmi2SetDebugLogging": SetDebugLoggingFn;
    instantiate: b"fmi2Instantiate": InstantiateFn;
    free_instance: b"fmi2FreeInstance": FreeInstanceFn;
    setup_experiment: b"fmi2SetupExperiment": SetupExperimentFn;
    enter_initialization_mode: b"fmi2EnterInitializationMode": EnterInitializationModeFn;
    exit_initialization_mode: b"fmi2ExitInitializationMode": ExitInitializationModeFn;
    terminate: b"fmi2Terminate": TerminateFn;
    reset: b"fmi2Reset": ResetFn;
    get_real: b"fmi2GetReal": GetRealFn;
    get_integer: b"fmi2GetInteger": GetIntegerFn;
    get_boolean: b"fmi2GetBoolean": GetBooleanFn;
    get_string: b"fmi2GetString": GetStringFn;
    set_real: b"fmi2SetReal": SetRealFn;
    set_integer: b"fmi2SetInteger": SetIntegerFn;
    set_boolean: b"fmi2SetBoolean": SetBooleanFn;
    set_string: b"fmi2SetString": SetStringFn;
    get_fmu_state: b"fmi2GetFMUstate": GetFmuStateFn;
    set_fmu_state: b"fmi2SetFMUstate": SetFmuStateFn;
    free_fmu_state: b"fmi2FreeFMUstate": FreeFmuStateFn;
    serialized_fmu_state_size: b"fmi2SerializedFMUstateSize": SerializedFmuStateSizeFn;
    serialize_fmu_state: b"fmi2SerializeFMUstate": SerializeFmuStateFn;
    deserialize_fmu_state: b"fmi2DeSerializeFMUstate": DeSerializeFmuStateFn;
    get_directional_derivative: b"fmi2GetDirectionalDerivative": GetDirectionalDerivativeFn;
    set_real_input_derivatives: b"fmi2SetRealInputDerivatives": SetRealInputDerivativesFn;
    get_real_output_derivatives: b"fmi2GetRealOutputDerivatives": GetRealOutputDerivativesFn;
    do_step: b"fmi2DoStep": DoStepFn;
    cancel_step: b"fmi2CancelStep": CancelStepFn;
    get_status: b"fmi2GetStatus": GetStatusFn;
    get_real_status: b"fmi2GetRealStatus": GetRealStatusFn;
    get_integer_status: b"fmi2GetIntegerStatus": GetIntegerStatusFn;
    get_boolean_status: b"fmi2GetBooleanStatus": GetBooleanStatusFn;
    get_string_status: b"fmi2GetStringStatus": GetStringStatusFn;
}

/// The cdylib `lib<stem>.so` cargo built for the running test or bench binary: `cargo test`
/// refreshes `deps/lib<stem>.so` but not always the uplifted copy one level up, so the newer
/// of the two.
///
/// # Panics
/// If neither exists.
pub fn cdylib_next_to_exe(stem: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    let deps = exe.parent().expect("deps dir");
    let name = format!("lib{stem}.so");
    [
        deps.join(&name),
        deps.parent().expect("profile dir").join(&name),
    ]
    .into_iter()
    .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
    .max()
    .map(|(_, p)| p)
    .unwrap_or_else(|| panic!("{name} not found next to {}", exe.display()))
}
