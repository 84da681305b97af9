//! A small FMI 2.0 Co-Simulation importer: unzip the `.fmu` to a temporary directory, load
//! `binaries/linux64/<modelIdentifier>.so` with libloading, and drive instances through the
//! standard's C functions (fmi2Functions.h types: `fmi2Component = void*`, `fmi2ValueReference =
//! unsigned int`, `fmi2Real = double`, `fmi2Integer = int`, `fmi2Boolean = int`, `fmi2Status` an
//! `int` enum).
//!
//! Logging: the FMU's logger callback is variadic; stable Rust cannot define one, so a 20-line C
//! shim (`csrc/fmi2_logger.c`, compiled by build.rs with the `cc` crate) formats the message with
//! `vsnprintf` and passes the finished line to `log_sink`. Messages are kept per instance (the
//! last ones are attached to errors) and echoed to stderr when `echo_log` is set.
//!
//! This is the only module of the harness with `unsafe` code.
#![allow(unsafe_code)]

pub mod model_description;

pub use model_description::{ModelDescription, ModelDescriptionError, VarType, Variable};

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// fmi2Status values.
pub const FMI2_OK: c_int = 0;
pub const FMI2_WARNING: c_int = 1;
const FMI2_TRUE: c_int = 1;
const FMI2_FALSE: c_int = 0;
const FMI2_COSIMULATION: c_int = 1;

fn status_name(status: c_int) -> &'static str {
    match status {
        0 => "fmi2OK",
        1 => "fmi2Warning",
        2 => "fmi2Discard",
        3 => "fmi2Error",
        4 => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "an unknown fmi2Status",
    }
}

/// An error from loading an FMU or from one of its functions.
#[derive(Debug)]
pub enum FmiError {
    /// The .fmu archive or its files could not be read.
    Archive(String),
    ModelDescription(ModelDescriptionError),
    /// The shared library or one of the 34 fmi2 symbols could not be loaded.
    Load(String),
    /// A function returned a status other than fmi2OK / fmi2Warning.
    Call {
        function: &'static str,
        status: c_int,
        /// The instance's last log messages (the FMU's explanation).
        log: Vec<String>,
    },
    /// A value handed to the importer cannot be passed to C (e.g. a string with a NUL byte).
    Argument(String),
}

impl fmt::Display for FmiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FmiError::Archive(m) | FmiError::Load(m) | FmiError::Argument(m) => f.write_str(m),
            FmiError::ModelDescription(e) => write!(f, "{e}"),
            FmiError::Call {
                function,
                status,
                log,
            } => {
                write!(f, "{function} returned {}", status_name(*status))?;
                if let Some(last) = log.last() {
                    write!(f, ": {last}")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for FmiError {}

impl From<ModelDescriptionError> for FmiError {
    fn from(e: ModelDescriptionError) -> Self {
        FmiError::ModelDescription(e)
    }
}

// ---------------------------------------------------------------------------------------------
// C types of fmi2FunctionTypes.h

type Fmi2Component = *mut c_void;
type LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
struct CallbackFunctions {
    logger: LoggerFn,
    allocate_memory: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    free_memory: unsafe extern "C" fn(*mut c_void),
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

extern "C" {
    /// The C shim of csrc/fmi2_logger.c.
    fn tsd_harness_fmi2_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        format: *const c_char,
        ...
    );
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

type SinkFn = extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// `tsd_log_env` of the C shim: the sink and its context.
#[repr(C)]
struct LogEnv {
    sink: SinkFn,
    context: *const LogState,
}

/// Log messages of one instance.
struct LogState {
    echo: bool,
    lines: Mutex<Vec<String>>,
}

/// Keeps at most this many messages per instance.
const MAX_LOG_LINES: usize = 64;

fn c_str_or<'a>(p: *const c_char, fallback: &'a str) -> std::borrow::Cow<'a, str> {
    if p.is_null() {
        std::borrow::Cow::Borrowed(fallback)
    } else {
        // SAFETY: the FMU passes NUL-terminated strings (FMI 2.0, 2.1.5); the shim's buffer is
        // NUL-terminated by vsnprintf.
        unsafe { CStr::from_ptr(p) }.to_string_lossy()
    }
}

/// Receives every formatted log line. Never unwinds into C.
extern "C" fn log_sink(
    context: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if context.is_null() {
            return;
        }
        // SAFETY: context is the `LogState` owned by the `Instance` whose FMU calls us; it
        // outlives the component (freed after fmi2FreeInstance).
        let state = unsafe { &*(context as *const LogState) };
        let line = format!(
            "[{}] {} {}: {}",
            c_str_or(instance, "?"),
            status_name(status),
            c_str_or(category, "-"),
            c_str_or(message, "")
        );
        if state.echo {
            eprintln!("{line}");
        }
        if let Ok(mut lines) = state.lines.lock() {
            if lines.len() == MAX_LOG_LINES {
                lines.remove(0);
            }
            lines.push(line);
        }
    });
}

macro_rules! fmi_api {
    ($( $field:ident : $sym:literal => fn($($arg:ty),*) -> $ret:ty; )*) => {
        /// The fmi2 functions of the loaded binary.
        struct Api { $( $field: unsafe extern "C" fn($($arg),*) -> $ret, )* }
        impl Api {
            /// Resolves every function, failing with the first missing symbol's name.
            fn load(lib: &libloading::Library) -> Result<Api, FmiError> {
                Ok(Api { $( $field: {
                    // SAFETY: the symbol type is the one fmi2FunctionTypes.h declares.
                    let sym: libloading::Symbol<unsafe extern "C" fn($($arg),*) -> $ret> =
                        unsafe { lib.get(concat!($sym, "\0").as_bytes()) }
                        .map_err(|e| FmiError::Load(format!("missing symbol {}: {e}", $sym)))?;
                    *sym
                }, )* })
            }
        }
    };
}

fmi_api! {
    get_version: "fmi2GetVersion" => fn() -> *const c_char;
    instantiate: "fmi2Instantiate" => fn(*const c_char, c_int, *const c_char, *const c_char,
        *const CallbackFunctions, c_int, c_int) -> Fmi2Component;
    free_instance: "fmi2FreeInstance" => fn(Fmi2Component) -> ();
    setup_experiment: "fmi2SetupExperiment" => fn(Fmi2Component, c_int, f64, f64, c_int, f64)
        -> c_int;
    enter_initialization_mode: "fmi2EnterInitializationMode" => fn(Fmi2Component) -> c_int;
    exit_initialization_mode: "fmi2ExitInitializationMode" => fn(Fmi2Component) -> c_int;
    terminate: "fmi2Terminate" => fn(Fmi2Component) -> c_int;
    reset: "fmi2Reset" => fn(Fmi2Component) -> c_int;
    get_real: "fmi2GetReal" => fn(Fmi2Component, *const u32, usize, *mut f64) -> c_int;
    get_integer: "fmi2GetInteger" => fn(Fmi2Component, *const u32, usize, *mut c_int) -> c_int;
    get_boolean: "fmi2GetBoolean" => fn(Fmi2Component, *const u32, usize, *mut c_int) -> c_int;
    get_string: "fmi2GetString" => fn(Fmi2Component, *const u32, usize, *mut *const c_char)
        -> c_int;
    set_real: "fmi2SetReal" => fn(Fmi2Component, *const u32, usize, *const f64) -> c_int;
    set_integer: "fmi2SetInteger" => fn(Fmi2Component, *const u32, usize, *const c_int) -> c_int;
    set_boolean: "fmi2SetBoolean" => fn(Fmi2Component, *const u32, usize, *const c_int) -> c_int;
    set_string: "fmi2SetString" => fn(Fmi2Component, *const u32, usize, *const *const c_char)
        -> c_int;
    do_step: "fmi2DoStep" => fn(Fmi2Component, f64, f64, c_int) -> c_int;
}

/// An unpacked, loaded FMU. Instances borrow it; it is `Sync`, so worker threads can each
/// instantiate their own.
pub struct Fmu {
    api: Api,
    /// Keeps the shared library loaded while `api` is used; dropped before the directory.
    _library: libloading::Library,
    model_description: ModelDescription,
    resource_uri: String,
    fmi_version: String,
    path: PathBuf,
    _unpacked: tempfile::TempDir,
}

/// `file:///abs/path` with every byte outside RFC 3986's unreserved set and `/` percent-escaped.
fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for &b in path.to_string_lossy().as_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

impl Fmu {
    /// Unzips `path` to a temporary directory and loads its linux64 binary.
    pub fn load(path: &Path) -> Result<Fmu, FmiError> {
        let archive_error = |what: &str, e: &dyn fmt::Display| {
            FmiError::Archive(format!("{}: {what}: {e}", path.display()))
        };
        let file = std::fs::File::open(path).map_err(|e| archive_error("cannot open", &e))?;
        let mut zip =
            zip::ZipArchive::new(file).map_err(|e| archive_error("not a zip archive", &e))?;
        let unpacked = tempfile::Builder::new()
            .prefix("tsd-fmu-")
            .tempdir()
            .map_err(|e| archive_error("cannot create a temporary directory", &e))?;
        zip.extract(unpacked.path())
            .map_err(|e| archive_error("cannot unzip", &e))?;
        let mut xml = String::new();
        std::fs::File::open(unpacked.path().join("modelDescription.xml"))
            .and_then(|mut f| f.read_to_string(&mut xml))
            .map_err(|e| archive_error("cannot read modelDescription.xml", &e))?;
        let model_description = ModelDescription::parse(&xml)?;
        let binary = unpacked
            .path()
            .join("binaries/linux64")
            .join(format!("{}.so", model_description.model_identifier));
        if !binary.is_file() {
            return Err(FmiError::Load(format!(
                "{}: no binaries/linux64/{}.so in the archive",
                path.display(),
                model_description.model_identifier
            )));
        }
        // SAFETY: loading a shared library runs its initialisers; an FMU binary is trusted code
        // chosen by the user, exactly as in any FMI importer.
        let library = unsafe { libloading::Library::new(&binary) }
            .map_err(|e| FmiError::Load(format!("cannot load {}: {e}", binary.display())))?;
        let api = Api::load(&library)?;
        // SAFETY: fmi2GetVersion takes no argument and returns a static string.
        let fmi_version = c_str_or(unsafe { (api.get_version)() }, "").into_owned();
        if fmi_version != "2.0" {
            return Err(FmiError::Load(format!(
                "{}: fmi2GetVersion returned \"{fmi_version}\", expected \"2.0\"",
                binary.display()
            )));
        }
        let resource_uri = file_uri(&unpacked.path().join("resources"));
        Ok(Fmu {
            api,
            _library: library,
            model_description,
            resource_uri,
            fmi_version,
            path: path.to_path_buf(),
            _unpacked: unpacked,
        })
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.model_description
    }

    /// `fmi2GetVersion` of the binary.
    pub fn fmi_version(&self) -> &str {
        &self.fmi_version
    }

    /// The .fmu file this was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `file:///…/resources` as passed to fmi2Instantiate.
    pub fn resource_uri(&self) -> &str {
        &self.resource_uri
    }

    /// `fmi2Instantiate` a co-simulation instance (not visible; `logging_on` passed as given;
    /// log lines echoed to stderr when `echo_log`).
    pub fn instantiate(
        &self,
        instance_name: &str,
        logging_on: bool,
        echo_log: bool,
    ) -> Result<Instance<'_>, FmiError> {
        let log_state = Box::new(LogState {
            echo: echo_log,
            lines: Mutex::new(Vec::new()),
        });
        let log_env = Box::new(LogEnv {
            sink: log_sink,
            context: &*log_state,
        });
        let callbacks = Box::new(CallbackFunctions {
            logger: tsd_harness_fmi2_logger,
            allocate_memory: calloc,
            free_memory: free,
            step_finished: None,
            component_environment: &*log_env as *const LogEnv as *mut c_void,
        });
        let cstr = |s: &str, what: &str| {
            CString::new(s).map_err(|_| FmiError::Argument(format!("{what} contains a NUL byte")))
        };
        let name = cstr(instance_name, "the instance name")?;
        let guid = cstr(&self.model_description.guid, "the GUID")?;
        let resources = cstr(&self.resource_uri, "the resource location")?;
        // SAFETY: every pointer is valid and NUL-terminated; `callbacks` and the log state it
        // points to are boxed and owned by the returned Instance, so they outlive the component.
        let component = unsafe {
            (self.api.instantiate)(
                name.as_ptr(),
                FMI2_COSIMULATION,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                FMI2_FALSE,
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        if component.is_null() {
            let log = log_state
                .lines
                .lock()
                .map(|l| l.clone())
                .unwrap_or_default();
            return Err(FmiError::Call {
                function: "fmi2Instantiate",
                status: 3,
                log,
            });
        }
        Ok(Instance {
            fmu: self,
            component,
            _callbacks: callbacks,
            _log_env: log_env,
            log_state,
        })
    }
}

/// One FMU instance. Freed (fmi2FreeInstance) on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    component: Fmi2Component,
    // Referenced by the component until it is freed; declared after `component` only for
    // readability: Drop frees the component first.
    _callbacks: Box<CallbackFunctions>,
    _log_env: Box<LogEnv>,
    log_state: Box<LogState>,
}

// SAFETY: the TsdBridge FMU declares canBeInstantiatedOnlyOncePerProcess="false" and keeps no
// global mutable state; an instance is used by one thread at a time (&mut self), and moving it
// to another thread is allowed by FMI 2.0 as long as calls are not concurrent.
unsafe impl Send for Instance<'_> {}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component came from fmi2Instantiate of this library and is freed once.
        unsafe { (self.fmu.api.free_instance)(self.component) };
    }
}

impl<'a> Instance<'a> {
    pub fn fmu(&self) -> &'a Fmu {
        self.fmu
    }

    /// The instance's log lines so far (at most the last 64).
    pub fn log(&self) -> Vec<String> {
        self.log_state
            .lines
            .lock()
            .map(|l| l.clone())
            .unwrap_or_default()
    }

    fn check(&self, function: &'static str, status: c_int) -> Result<(), FmiError> {
        if status == FMI2_OK || status == FMI2_WARNING {
            Ok(())
        } else {
            Err(FmiError::Call {
                function,
                status,
                log: self.log(),
            })
        }
    }

    fn check_len(function: &'static str, vrs: usize, values: usize) -> Result<(), FmiError> {
        if vrs == values {
            Ok(())
        } else {
            Err(FmiError::Argument(format!(
                "{function}: {vrs} value references but {values} values"
            )))
        }
    }

    /// `fmi2SetupExperiment(no tolerance, start, stop if given)`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmiError> {
        // SAFETY: valid component; scalar arguments.
        let s = unsafe {
            (self.fmu.api.setup_experiment)(
                self.component,
                FMI2_FALSE,
                0.0,
                start,
                if stop.is_some() {
                    FMI2_TRUE
                } else {
                    FMI2_FALSE
                },
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), FmiError> {
        // SAFETY: valid component.
        let s = unsafe { (self.fmu.api.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), FmiError> {
        // SAFETY: valid component.
        let s = unsafe { (self.fmu.api.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", s)
    }

    pub fn terminate(&mut self) -> Result<(), FmiError> {
        // SAFETY: valid component.
        let s = unsafe { (self.fmu.api.terminate)(self.component) };
        self.check("fmi2Terminate", s)
    }

    /// `fmi2Reset`: back to the just-instantiated state, parameters at their start values.
    pub fn reset(&mut self) -> Result<(), FmiError> {
        // SAFETY: valid component.
        let s = unsafe { (self.fmu.api.reset)(self.component) };
        self.check("fmi2Reset", s)
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmiError> {
        // SAFETY: valid component; scalar arguments.
        let s = unsafe { (self.fmu.api.do_step)(self.component, t, h, FMI2_TRUE) };
        self.check("fmi2DoStep", s)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), FmiError> {
        Self::check_len("fmi2GetReal", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetReal", s)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), FmiError> {
        Self::check_len("fmi2GetInteger", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements; fmi2Integer is C int = i32.
        let s = unsafe {
            (self.fmu.api.get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetInteger", s)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), FmiError> {
        Self::check_len("fmi2GetBoolean", vrs.len(), values.len())?;
        let mut raw = vec![FMI2_FALSE; vrs.len()];
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.get_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
        };
        self.check("fmi2GetBoolean", s)?;
        for (v, r) in values.iter_mut().zip(raw) {
            *v = r != FMI2_FALSE;
        }
        Ok(())
    }

    /// `fmi2GetString`, copied out immediately (the FMU's pointers are only valid until the
    /// next call).
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, FmiError> {
        let mut raw: Vec<*const c_char> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.get_string)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
        };
        self.check("fmi2GetString", s)?;
        Ok(raw
            .into_iter()
            .map(|p| c_str_or(p, "").into_owned())
            .collect())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        Self::check_len("fmi2SetReal", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", s)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmiError> {
        Self::check_len("fmi2SetInteger", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetInteger", s)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), FmiError> {
        Self::check_len("fmi2SetBoolean", vrs.len(), values.len())?;
        let raw: Vec<c_int> = values
            .iter()
            .map(|&b| if b { FMI2_TRUE } else { FMI2_FALSE })
            .collect();
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        };
        self.check("fmi2SetBoolean", s)
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), FmiError> {
        Self::check_len("fmi2SetString", vrs.len(), values.len())?;
        let owned = values
            .iter()
            .map(|v| {
                CString::new(*v)
                    .map_err(|_| FmiError::Argument(format!("string value {v:?} contains NUL")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both buffers hold vrs.len() elements; the CStrings outlive the call.
        let s = unsafe {
            (self.fmu.api.set_string)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        };
        self.check("fmi2SetString", s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uri_escapes_like_fmpy_expects() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résources")),
            "file:///tmp/a%20b/r%C3%A9sources"
        );
        assert_eq!(file_uri(Path::new("/x/y_z-1.2~")), "file:///x/y_z-1.2~");
    }

    #[test]
    fn logger_shim_formats_varargs() {
        let state = LogState {
            echo: false,
            lines: Mutex::new(Vec::new()),
        };
        let env = LogEnv {
            sink: log_sink,
            context: &state,
        };
        // SAFETY: a valid LogEnv and a format whose conversions match the arguments.
        unsafe {
            tsd_harness_fmi2_logger(
                &env as *const LogEnv as *mut c_void,
                c"inst".as_ptr(),
                3,
                c"logStatusError".as_ptr(),
                c"damage = %g: %s".as_ptr(),
                1.5f64,
                c"must be in [0, 1)".as_ptr(),
            )
        };
        assert_eq!(
            *state.lines.lock().unwrap(),
            ["[inst] fmi2Error logStatusError: damage = 1.5: must be in [0, 1)"]
        );
    }

    fn zip_with(files: &[(&str, &str)]) -> tempfile::NamedTempFile {
        use std::io::Write;
        let f = tempfile::Builder::new().suffix(".fmu").tempfile().unwrap();
        let mut zip = zip::ZipWriter::new(f.reopen().unwrap());
        for (name, text) in files {
            zip.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            zip.write_all(text.as_bytes()).unwrap();
        }
        zip.finish().unwrap();
        f
    }

    #[test]
    fn broken_archives_are_clear_errors() {
        let not_zip = tempfile::NamedTempFile::new().unwrap();
        std::fs::write(not_zip.path(), "hello").unwrap();
        let e = Fmu::load(not_zip.path()).err().unwrap().to_string();
        assert!(e.contains("not a zip archive"), "{e}");

        let no_md = zip_with(&[("documentation/index.html", "<p/>")]);
        let e = Fmu::load(no_md.path()).err().unwrap().to_string();
        assert!(e.contains("modelDescription.xml"), "{e}");

        let md = r#"<fmiModelDescription fmiVersion="2.0" modelName="X" guid="{1}">
            <CoSimulation modelIdentifier="X"/></fmiModelDescription>"#;
        let no_binary = zip_with(&[("modelDescription.xml", md)]);
        let e = Fmu::load(no_binary.path()).err().unwrap().to_string();
        assert!(e.contains("no binaries/linux64/X.so"), "{e}");

        let not_elf = zip_with(&[
            ("modelDescription.xml", md),
            ("binaries/linux64/X.so", "junk"),
        ]);
        let e = Fmu::load(not_elf.path()).err().unwrap().to_string();
        assert!(e.contains("cannot load"), "{e}");
    }

    #[test]
    fn missing_file_is_a_clear_error() {
        let e = Fmu::load(Path::new("/nonexistent/TsdBridge.fmu"))
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("/nonexistent/TsdBridge.fmu") && e.contains("cannot open"),
            "{e}"
        );
    }
}
