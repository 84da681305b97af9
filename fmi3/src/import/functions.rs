//! The FMI 3.0 functions as a table, from a shared library or linked statically.
#![allow(unsafe_code)]

use super::ImportError;
use crate::ffi::{self};
use std::ffi::CStr;
use std::path::{Path, PathBuf};

/// The functions an importer of these Co-Simulation FMUs calls; [`Functions::from_library`]
/// also checks that every other function of [`ffi::FUNCTION_NAMES`] is exported.
#[derive(Clone, Copy, Debug)]
pub struct Functions {
    pub get_version: ffi::GetVersionFn,
    pub set_debug_logging: ffi::SetDebugLoggingFn,
    pub instantiate_co_simulation: ffi::InstantiateCoSimulationFn,
    pub instantiate_model_exchange: ffi::InstantiateModelExchangeFn,
    pub free_instance: ffi::FreeInstanceFn,
    pub enter_initialization_mode: ffi::EnterInitializationModeFn,
    pub exit_initialization_mode: ffi::InstanceFn,
    pub enter_event_mode: ffi::InstanceFn,
    pub enter_step_mode: ffi::InstanceFn,
    pub terminate: ffi::InstanceFn,
    pub reset: ffi::InstanceFn,
    pub get_float64: ffi::GetFn<f64>,
    pub get_int32: ffi::GetFn<i32>,
    pub get_uint32: ffi::GetFn<u32>,
    pub get_boolean: ffi::GetFn<bool>,
    pub get_string: ffi::GetFn<ffi::FmiString>,
    pub get_float32: ffi::GetFn<f32>,
    pub set_float64: ffi::SetFn<f64>,
    pub set_int32: ffi::SetFn<i32>,
    pub set_uint32: ffi::SetFn<u32>,
    pub set_boolean: ffi::SetFn<bool>,
    pub set_string: ffi::SetFn<ffi::FmiString>,
    pub get_fmu_state: ffi::GetFmuStateFn,
    pub set_fmu_state: ffi::SetFmuStateFn,
    pub free_fmu_state: ffi::FreeFmuStateFn,
    pub serialized_fmu_state_size: ffi::SerializedFmuStateSizeFn,
    pub serialize_fmu_state: ffi::SerializeFmuStateFn,
    pub deserialize_fmu_state: ffi::DeserializeFmuStateFn,
    pub do_step: ffi::DoStepFn,
}

/// # Safety
/// `T` is the type of the symbol `name`.
unsafe fn symbol<T: Copy>(library: &libloading::Library, name: &str) -> Result<T, ImportError> {
    // SAFETY: the caller's contract.
    unsafe { fmi2::import::symbol(library, name) }.map_err(ImportError::Load)
}

impl Functions {
    /// The functions of `library`.
    ///
    /// # Safety
    /// Each `fmi3*` symbol of `library` has the type [`crate::ffi`] declares for it.
    pub unsafe fn from_library(library: &libloading::Library) -> Result<Functions, ImportError> {
        for name in ffi::FUNCTION_NAMES {
            // SAFETY: only looked up, never called through this type.
            unsafe { symbol::<*const ()>(library, name)? };
        }
        // SAFETY: the caller's contract.
        unsafe {
            Ok(Functions {
                get_version: symbol(library, "fmi3GetVersion")?,
                set_debug_logging: symbol(library, "fmi3SetDebugLogging")?,
                instantiate_co_simulation: symbol(library, "fmi3InstantiateCoSimulation")?,
                instantiate_model_exchange: symbol(library, "fmi3InstantiateModelExchange")?,
                free_instance: symbol(library, "fmi3FreeInstance")?,
                enter_initialization_mode: symbol(library, "fmi3EnterInitializationMode")?,
                exit_initialization_mode: symbol(library, "fmi3ExitInitializationMode")?,
                enter_event_mode: symbol(library, "fmi3EnterEventMode")?,
                enter_step_mode: symbol(library, "fmi3EnterStepMode")?,
                terminate: symbol(library, "fmi3Terminate")?,
                reset: symbol(library, "fmi3Reset")?,
                get_float64: symbol(library, "fmi3GetFloat64")?,
                get_int32: symbol(library, "fmi3GetInt32")?,
                get_uint32: symbol(library, "fmi3GetUInt32")?,
                get_boolean: symbol(library, "fmi3GetBoolean")?,
                get_string: symbol(library, "fmi3GetString")?,
                get_float32: symbol(library, "fmi3GetFloat32")?,
                set_float64: symbol(library, "fmi3SetFloat64")?,
                set_int32: symbol(library, "fmi3SetInt32")?,
                set_uint32: symbol(library, "fmi3SetUInt32")?,
                set_boolean: symbol(library, "fmi3SetBoolean")?,
                set_string: symbol(library, "fmi3SetString")?,
                get_fmu_state: symbol(library, "fmi3GetFMUState")?,
                set_fmu_state: symbol(library, "fmi3SetFMUState")?,
                free_fmu_state: symbol(library, "fmi3FreeFMUState")?,
                serialized_fmu_state_size: symbol(library, "fmi3SerializedFMUStateSize")?,
                serialize_fmu_state: symbol(library, "fmi3SerializeFMUState")?,
                deserialize_fmu_state: symbol(library, "fmi3DeserializeFMUState")?,
                do_step: symbol(library, "fmi3DoStep")?,
            })
        }
    }

    /// `fmi3GetVersion()`, copied ("" for NULL).
    pub fn version(&self) -> String {
        // SAFETY: fmi3GetVersion takes no argument and returns a static string or NULL.
        let p = unsafe { (self.get_version)() };
        if p.is_null() {
            return String::new();
        }
        // SAFETY: non-NULL, NUL-terminated (FMI contract).
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// The [`Functions`] of a module of functions written by [`crate::export_fmi3!`] or
/// [`crate::fmi3_functions!`], linked into this binary (fuzz drivers, in-process importers):
/// `fmi3::import_functions!(my_fmu::abi)`.
#[macro_export]
macro_rules! import_functions {
    ($m:path) => {{
        use $m as m;
        $crate::import::Functions {
            get_version: m::fmi3GetVersion,
            set_debug_logging: m::fmi3SetDebugLogging,
            instantiate_co_simulation: m::fmi3InstantiateCoSimulation,
            instantiate_model_exchange: m::fmi3InstantiateModelExchange,
            free_instance: m::fmi3FreeInstance,
            enter_initialization_mode: m::fmi3EnterInitializationMode,
            exit_initialization_mode: m::fmi3ExitInitializationMode,
            enter_event_mode: m::fmi3EnterEventMode,
            enter_step_mode: m::fmi3EnterStepMode,
            terminate: m::fmi3Terminate,
            reset: m::fmi3Reset,
            get_float64: m::fmi3GetFloat64,
            get_int32: m::fmi3GetInt32,
            get_uint32: m::fmi3GetUInt32,
            get_boolean: m::fmi3GetBoolean,
            get_string: m::fmi3GetString,
            get_float32: m::fmi3GetFloat32,
            set_float64: m::fmi3SetFloat64,
            set_int32: m::fmi3SetInt32,
            set_uint32: m::fmi3SetUInt32,
            set_boolean: m::fmi3SetBoolean,
            set_string: m::fmi3SetString,
            get_fmu_state: m::fmi3GetFMUState,
            set_fmu_state: m::fmi3SetFMUState,
            free_fmu_state: m::fmi3FreeFMUState,
            serialized_fmu_state_size: m::fmi3SerializedFMUStateSize,
            serialize_fmu_state: m::fmi3SerializeFMUState,
            deserialize_fmu_state: m::fmi3DeserializeFMUState,
            do_step: m::fmi3DoStep,
        }
    }};
}

/// A shared library and its [`Functions`].
pub struct Library {
    functions: Functions,
    path: PathBuf,
    // Keeps the code of `functions` loaded.
    _library: libloading::Library,
}

impl Library {
    /// Loads the shared library at `path` and its functions; checks that fmi3GetVersion
    /// returns "3.0".
    pub fn open(path: &Path) -> Result<Library, ImportError> {
        // SAFETY: an FMU binary is trusted code chosen by the user.
        let library = unsafe { fmi2::import::load_library(path) }.map_err(ImportError::Load)?;
        // SAFETY: an FMU binary's fmi3* symbols have the standard's signatures.
        let functions = unsafe { Functions::from_library(&library) }?;
        fmi2::import::check_version(path, "fmi3GetVersion", &functions.version(), "3.0")
            .map_err(ImportError::Load)?;
        Ok(Library {
            functions,
            path: path.to_path_buf(),
            _library: library,
        })
    }

    pub fn functions(&self) -> &Functions {
        &self.functions
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}
