//! The 34 functions of an FMU as an importer holds them: [`Functions`], filled from a shared
//! library ([`Library`]) or from functions linked into the binary
//! ([`import_functions!`](crate::import_functions)).
#![allow(unsafe_code)]

use super::ImportError;
use crate::ffi;
use std::path::{Path, PathBuf};

/// The 34 FMI 2.0 common and Co-Simulation functions of one FMU, with the types of
/// [`crate::ffi`] (in the order of [`ffi::FUNCTION_NAMES`]). Calling one is `unsafe` (the FMI 2.0
/// contract); [`super::ImportedInstance`] makes the safe calls, and the raw table stays reachable
/// ([`super::ImportedInstance::functions`]) for tests that call out of order or pass NULL on purpose.
#[derive(Clone, Copy, Debug)]
pub struct Functions {
    /// `fmi2GetTypesPlatform`.
    pub get_types_platform: ffi::GetTypesPlatformFn,
    /// `fmi2GetVersion`.
    pub get_version: ffi::GetVersionFn,
    /// `fmi2SetDebugLogging`.
    pub set_debug_logging: ffi::SetDebugLoggingFn,
    /// `fmi2Instantiate`.
    pub instantiate: ffi::InstantiateFn,
    /// `fmi2FreeInstance`.
    pub free_instance: ffi::FreeInstanceFn,
    /// `fmi2SetupExperiment`.
    pub setup_experiment: ffi::SetupExperimentFn,
    /// `fmi2EnterInitializationMode`.
    pub enter_initialization_mode: ffi::EnterInitializationModeFn,
    /// `fmi2ExitInitializationMode`.
    pub exit_initialization_mode: ffi::ExitInitializationModeFn,
    /// `fmi2Terminate`.
    pub terminate: ffi::TerminateFn,
    /// `fmi2Reset`.
    pub reset: ffi::ResetFn,
    /// `fmi2GetReal`.
    pub get_real: ffi::GetRealFn,
    /// `fmi2GetInteger`.
    pub get_integer: ffi::GetIntegerFn,
    /// `fmi2GetBoolean`.
    pub get_boolean: ffi::GetBooleanFn,
    /// `fmi2GetString`.
    pub get_string: ffi::GetStringFn,
    /// `fmi2SetReal`.
    pub set_real: ffi::SetRealFn,
    /// `fmi2SetInteger`.
    pub set_integer: ffi::SetIntegerFn,
    /// `fmi2SetBoolean`.
    pub set_boolean: ffi::SetBooleanFn,
    /// `fmi2SetString`.
    pub set_string: ffi::SetStringFn,
    /// `fmi2GetFMUstate`.
    pub get_fmu_state: ffi::GetFmuStateFn,
    /// `fmi2SetFMUstate`.
    pub set_fmu_state: ffi::SetFmuStateFn,
    /// `fmi2FreeFMUstate`.
    pub free_fmu_state: ffi::FreeFmuStateFn,
    /// `fmi2SerializedFMUstateSize`.
    pub serialized_fmu_state_size: ffi::SerializedFmuStateSizeFn,
    /// `fmi2SerializeFMUstate`.
    pub serialize_fmu_state: ffi::SerializeFmuStateFn,
    /// `fmi2DeSerializeFMUstate`.
    pub deserialize_fmu_state: ffi::DeSerializeFmuStateFn,
    /// `fmi2GetDirectionalDerivative`.
    pub get_directional_derivative: ffi::GetDirectionalDerivativeFn,
    /// `fmi2SetRealInputDerivatives`.
    pub set_real_input_derivatives: ffi::SetRealInputDerivativesFn,
    /// `fmi2GetRealOutputDerivatives`.
    pub get_real_output_derivatives: ffi::GetRealOutputDerivativesFn,
    /// `fmi2DoStep`.
    pub do_step: ffi::DoStepFn,
    /// `fmi2CancelStep`.
    pub cancel_step: ffi::CancelStepFn,
    /// `fmi2GetStatus`.
    pub get_status: ffi::GetStatusFn,
    /// `fmi2GetRealStatus`.
    pub get_real_status: ffi::GetRealStatusFn,
    /// `fmi2GetIntegerStatus`.
    pub get_integer_status: ffi::GetIntegerStatusFn,
    /// `fmi2GetBooleanStatus`.
    pub get_boolean_status: ffi::GetBooleanStatusFn,
    /// `fmi2GetStringStatus`.
    pub get_string_status: ffi::GetStringStatusFn,
}

/// One symbol of `library`, as the function-pointer type `T`; the error names it. Both
/// standards' tables are looked up with it.
///
/// # Safety
/// The symbol `name` (with or without its terminating NUL) must have type `T`.
pub unsafe fn symbol<T: Copy>(library: &libloading::Library, name: &str) -> Result<T, String> {
    let name = name.trim_end_matches('\0');
    let mut z = name.as_bytes().to_vec();
    z.push(0);
    // SAFETY: the caller's contract.
    let found = unsafe { library.get::<T>(&z) };
    found
        .map(|s| *s)
        .map_err(|e| format!("missing symbol {name}: {e}"))
}

/// Loads the shared library at `path`; the error names it.
///
/// # Safety
/// Loading a shared library runs its initialisers: an FMU binary is trusted code chosen by the
/// user, as in any FMI importer.
pub unsafe fn load_library(path: &Path) -> Result<libloading::Library, String> {
    // SAFETY: the caller's contract.
    unsafe { libloading::Library::new(path) }
        .map_err(|e| format!("cannot load {}: {e}", path.display()))
}

/// The refusal of a library whose `function` (its GetVersion) answered `got`, not
/// `expected`.
pub fn check_version(path: &Path, function: &str, got: &str, expected: &str) -> Result<(), String> {
    if got == expected {
        return Ok(());
    }
    Err(format!(
        "{}: {function} returned \"{got}\", expected \"{expected}\"",
        path.display()
    ))
}

/// [`symbol`] with the importer's error.
///
/// # Safety
/// As [`symbol`].
unsafe fn lookup<T: Copy>(library: &libloading::Library, name: &str) -> Result<T, ImportError> {
    // SAFETY: the caller's contract.
    unsafe { symbol(library, name) }.map_err(ImportError::Load)
}

impl Functions {
    /// Looks up every function in `library`, failing with the first missing one.
    ///
    /// # Safety
    /// Each `fmi2*` symbol of `library` must have the FMI 2.0 signature
    /// (`fmi2FunctionTypes.h`), and `library` must stay loaded while the table is used.
    pub unsafe fn from_library(library: &libloading::Library) -> Result<Functions, ImportError> {
        // SAFETY: the caller's contract: each symbol has the type ffi declares for it.
        unsafe {
            Ok(Functions {
                get_types_platform: lookup(library, "fmi2GetTypesPlatform\0")?,
                get_version: lookup(library, "fmi2GetVersion\0")?,
                set_debug_logging: lookup(library, "fmi2SetDebugLogging\0")?,
                instantiate: lookup(library, "fmi2Instantiate\0")?,
                free_instance: lookup(library, "fmi2FreeInstance\0")?,
                setup_experiment: lookup(library, "fmi2SetupExperiment\0")?,
                enter_initialization_mode: lookup(library, "fmi2EnterInitializationMode\0")?,
                exit_initialization_mode: lookup(library, "fmi2ExitInitializationMode\0")?,
                terminate: lookup(library, "fmi2Terminate\0")?,
                reset: lookup(library, "fmi2Reset\0")?,
                get_real: lookup(library, "fmi2GetReal\0")?,
                get_integer: lookup(library, "fmi2GetInteger\0")?,
                get_boolean: lookup(library, "fmi2GetBoolean\0")?,
                get_string: lookup(library, "fmi2GetString\0")?,
                set_real: lookup(library, "fmi2SetReal\0")?,
                set_integer: lookup(library, "fmi2SetInteger\0")?,
                set_boolean: lookup(library, "fmi2SetBoolean\0")?,
                set_string: lookup(library, "fmi2SetString\0")?,
                get_fmu_state: lookup(library, "fmi2GetFMUstate\0")?,
                set_fmu_state: lookup(library, "fmi2SetFMUstate\0")?,
                free_fmu_state: lookup(library, "fmi2FreeFMUstate\0")?,
                serialized_fmu_state_size: lookup(library, "fmi2SerializedFMUstateSize\0")?,
                serialize_fmu_state: lookup(library, "fmi2SerializeFMUstate\0")?,
                deserialize_fmu_state: lookup(library, "fmi2DeSerializeFMUstate\0")?,
                get_directional_derivative: lookup(library, "fmi2GetDirectionalDerivative\0")?,
                set_real_input_derivatives: lookup(library, "fmi2SetRealInputDerivatives\0")?,
                get_real_output_derivatives: lookup(library, "fmi2GetRealOutputDerivatives\0")?,
                do_step: lookup(library, "fmi2DoStep\0")?,
                cancel_step: lookup(library, "fmi2CancelStep\0")?,
                get_status: lookup(library, "fmi2GetStatus\0")?,
                get_real_status: lookup(library, "fmi2GetRealStatus\0")?,
                get_integer_status: lookup(library, "fmi2GetIntegerStatus\0")?,
                get_boolean_status: lookup(library, "fmi2GetBooleanStatus\0")?,
                get_string_status: lookup(library, "fmi2GetStringStatus\0")?,
            })
        }
    }
}

/// `import_functions!(path::to::module)`: the [`Functions`] of the 34 `fmi2*` functions of that
/// module, e.g. those [`fmi2_functions!`](crate::fmi2_functions) writes for a model linked into
/// the binary (or an [`export_fmi2!`](crate::export_fmi2) module); a constant expression.
///
/// ```ignore
/// mod processor {
///     fmi2::fmi2_functions!(processor_fmu::fmi::TsdProcessor);
/// }
/// const PROCESSOR: fmi2::import::Functions = fmi2::import_functions!(processor);
/// ```
#[macro_export]
macro_rules! import_functions {
    ($m:path) => {{
        use $m as m;
        $crate::import::Functions {
            get_types_platform: m::fmi2GetTypesPlatform,
            get_version: m::fmi2GetVersion,
            set_debug_logging: m::fmi2SetDebugLogging,
            instantiate: m::fmi2Instantiate,
            free_instance: m::fmi2FreeInstance,
            setup_experiment: m::fmi2SetupExperiment,
            enter_initialization_mode: m::fmi2EnterInitializationMode,
            exit_initialization_mode: m::fmi2ExitInitializationMode,
            terminate: m::fmi2Terminate,
            reset: m::fmi2Reset,
            get_real: m::fmi2GetReal,
            get_integer: m::fmi2GetInteger,
            get_boolean: m::fmi2GetBoolean,
            get_string: m::fmi2GetString,
            set_real: m::fmi2SetReal,
            set_integer: m::fmi2SetInteger,
            set_boolean: m::fmi2SetBoolean,
            set_string: m::fmi2SetString,
            get_fmu_state: m::fmi2GetFMUstate,
            set_fmu_state: m::fmi2SetFMUstate,
            free_fmu_state: m::fmi2FreeFMUstate,
            serialized_fmu_state_size: m::fmi2SerializedFMUstateSize,
            serialize_fmu_state: m::fmi2SerializeFMUstate,
            deserialize_fmu_state: m::fmi2DeSerializeFMUstate,
            get_directional_derivative: m::fmi2GetDirectionalDerivative,
            set_real_input_derivatives: m::fmi2SetRealInputDerivatives,
            get_real_output_derivatives: m::fmi2GetRealOutputDerivatives,
            do_step: m::fmi2DoStep,
            cancel_step: m::fmi2CancelStep,
            get_status: m::fmi2GetStatus,
            get_real_status: m::fmi2GetRealStatus,
            get_integer_status: m::fmi2GetIntegerStatus,
            get_boolean_status: m::fmi2GetBooleanStatus,
            get_string_status: m::fmi2GetStringStatus,
        }
    }};
}

/// A shared library loaded with libloading and its [`Functions`] (dereferences to them).
pub struct Library {
    functions: Functions,
    path: PathBuf,
    // Keeps the code of `functions` loaded.
    _library: libloading::Library,
}

impl Library {
    /// Loads the shared library at `path` and its 34 functions; checks that fmi2GetVersion
    /// returns "2.0".
    pub fn open(path: &Path) -> Result<Library, ImportError> {
        // SAFETY: an FMU binary is trusted code chosen by the user.
        let library = unsafe { load_library(path) }.map_err(ImportError::Load)?;
        // SAFETY: an FMU binary's fmi2* symbols have the standard's signatures; `library` is
        // kept next to the table.
        let functions = unsafe { Functions::from_library(&library) }?;
        check_version(path, "fmi2GetVersion", &functions.version(), "2.0")
            .map_err(ImportError::Load)?;
        Ok(Library {
            functions,
            path: path.to_path_buf(),
            _library: library,
        })
    }

    /// The functions (also reached through `Deref`).
    pub fn functions(&self) -> &Functions {
        &self.functions
    }

    /// The file this was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl std::ops::Deref for Library {
    type Target = Functions;
    fn deref(&self) -> &Functions {
        &self.functions
    }
}

impl Functions {
    /// `fmi2GetVersion()`, copied ("" for NULL).
    pub fn version(&self) -> String {
        // SAFETY: fmi2GetVersion takes no argument and returns a static string or NULL.
        super::log::c_str_or(unsafe { (self.get_version)() }, "").into_owned()
    }

    /// `fmi2GetTypesPlatform()`, copied ("" for NULL).
    pub fn types_platform(&self) -> String {
        // SAFETY: as for fmi2GetVersion.
        super::log::c_str_or(unsafe { (self.get_types_platform)() }, "").into_owned()
    }
}

/// The cdylib `lib<stem>.so` cargo built for the running test or bench binary (the FMUs' own
/// C-ABI tests): `cargo test` refreshes `deps/lib<stem>.so` but not always the uplifted copy
/// one level up, so the newer of the two.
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
