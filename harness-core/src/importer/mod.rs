//! A small FMI 2.0 Co-Simulation importer: unzip the `.fmu` to a temporary directory, load
//! `binaries/linux64/<modelIdentifier>.so` with libloading, and drive instances through the
//! standard's C functions, declared once in the FMI layer (`fmi2::ffi`: the types and one
//! function-pointer type per function, the same the FMUs export).
//!
//! Logging: the FMU's logger callback is variadic; stable Rust cannot define one, so a 20-line C
//! shim (`csrc/fmi2_logger.c`, compiled by build.rs with the `cc` crate) formats the message with
//! `vsnprintf` and passes the finished line to `log_sink`. Messages are kept per instance (the
//! last ones are attached to errors) and echoed to stderr when `echo_log` is set.
//!
//! Statuses: fmi2OK is success; fmi2Warning is success too, but the call and the FMU's last
//! message are kept on the instance ([`Instance::warnings`]) for the caller to report; any other
//! status is an [`ImportError::Call`].
//!
//! This is the only module of the harness with `unsafe` code.
#![allow(unsafe_code)]

pub mod model_description;

pub use model_description::{BaseType, ModelDescription, ModelDescriptionError, ScalarVariable};

use fmi2::ffi::{
    self, CallbackFunctions, Component, Status, StatusCode, FMI2_CO_SIMULATION, FMI2_FALSE,
    FMI2_TRUE,
};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The standard's name of a returned status code.
fn status_name(status: StatusCode) -> &'static str {
    Status::from_c(status).map_or("an unknown fmi2Status", Status::name)
}

/// The last log line of a call, after ": " (nothing if the FMU logged none).
fn last_line(log: &[String]) -> String {
    log.last().map(|l| format!(": {l}")).unwrap_or_default()
}

/// An error of the importer: loading an FMU, or one of its functions failing.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The .fmu archive or its files could not be read.
    #[error("{0}")]
    Archive(String),
    #[error(transparent)]
    ModelDescription(#[from] ModelDescriptionError),
    /// The shared library or one of the fmi2 symbols could not be loaded.
    #[error("{0}")]
    Load(String),
    /// A function returned a status other than fmi2OK / fmi2Warning.
    #[error("{function} returned {}{}", status_name(*status), last_line(log))]
    Call {
        function: &'static str,
        status: StatusCode,
        /// The instance's last log messages (the FMU's explanation).
        log: Vec<String>,
    },
    /// A value handed to the importer cannot be passed to C (e.g. a string with a NUL byte).
    #[error("{0}")]
    Argument(String),
}

extern "C" {
    /// The C shim of csrc/fmi2_logger.c.
    fn tsd_harness_fmi2_logger(
        env: ffi::ComponentEnvironment,
        instance: ffi::FmiString,
        status: c_int,
        category: ffi::FmiString,
        format: ffi::FmiString,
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
    ($( $field:ident : $sym:literal => $ty:ident; )*) => {
        /// The fmi2 functions of the loaded binary.
        struct Api { $( $field: ffi::$ty, )* }
        impl Api {
            /// Resolves every function, failing with the first missing symbol's name.
            fn load(lib: &libloading::Library) -> Result<Api, ImportError> {
                Ok(Api { $( $field: {
                    // SAFETY: the symbol type is the one fmi2FunctionTypes.h declares.
                    let sym: libloading::Symbol<ffi::$ty> =
                        unsafe { lib.get(concat!($sym, "\0").as_bytes()) }
                        .map_err(|e| ImportError::Load(format!("missing symbol {}: {e}", $sym)))?;
                    *sym
                }, )* })
            }
        }
    };
}

fmi_api! {
    get_version: "fmi2GetVersion" => GetVersionFn;
    instantiate: "fmi2Instantiate" => InstantiateFn;
    free_instance: "fmi2FreeInstance" => FreeInstanceFn;
    setup_experiment: "fmi2SetupExperiment" => SetupExperimentFn;
    enter_initialization_mode: "fmi2EnterInitializationMode" => EnterInitializationModeFn;
    exit_initialization_mode: "fmi2ExitInitializationMode" => ExitInitializationModeFn;
    terminate: "fmi2Terminate" => TerminateFn;
    reset: "fmi2Reset" => ResetFn;
    get_real: "fmi2GetReal" => GetRealFn;
    get_integer: "fmi2GetInteger" => GetIntegerFn;
    get_boolean: "fmi2GetBoolean" => GetBooleanFn;
    get_string: "fmi2GetString" => GetStringFn;
    set_real: "fmi2SetReal" => SetRealFn;
    set_integer: "fmi2SetInteger" => SetIntegerFn;
    set_boolean: "fmi2SetBoolean" => SetBooleanFn;
    set_string: "fmi2SetString" => SetStringFn;
    do_step: "fmi2DoStep" => DoStepFn;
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
    pub fn load(path: &Path) -> Result<Fmu, ImportError> {
        let archive_error = |what: &str, e: &dyn fmt::Display| {
            ImportError::Archive(format!("{}: {what}: {e}", path.display()))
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
            return Err(ImportError::Load(format!(
                "{}: no binaries/linux64/{}.so in the archive",
                path.display(),
                model_description.model_identifier
            )));
        }
        // SAFETY: loading a shared library runs its initialisers; an FMU binary is trusted code
        // chosen by the user, exactly as in any FMI importer.
        let library = unsafe { libloading::Library::new(&binary) }
            .map_err(|e| ImportError::Load(format!("cannot load {}: {e}", binary.display())))?;
        let api = Api::load(&library)?;
        // SAFETY: fmi2GetVersion takes no argument and returns a static string.
        let fmi_version = c_str_or(unsafe { (api.get_version)() }, "").into_owned();
        if fmi_version != "2.0" {
            return Err(ImportError::Load(format!(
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
    ) -> Result<Instance<'_>, ImportError> {
        let log_state = Box::new(LogState {
            echo: echo_log,
            lines: Mutex::new(Vec::new()),
        });
        let log_env = Box::new(LogEnv {
            sink: log_sink,
            context: &*log_state,
        });
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(tsd_harness_fmi2_logger),
            allocate_memory: Some(calloc),
            free_memory: Some(free),
            step_finished: None,
            component_environment: &*log_env as *const LogEnv as *mut c_void,
        });
        let cstr = |s: &str, what: &str| {
            CString::new(s)
                .map_err(|_| ImportError::Argument(format!("{what} contains a NUL byte")))
        };
        let name = cstr(instance_name, "the instance name")?;
        let guid = cstr(&self.model_description.guid, "the GUID")?;
        let resources = cstr(&self.resource_uri, "the resource location")?;
        // SAFETY: every pointer is valid and NUL-terminated; `callbacks` and the log state it
        // points to are boxed and owned by the returned Instance, so they outlive the component.
        let component = unsafe {
            (self.api.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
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
            return Err(ImportError::Call {
                function: "fmi2Instantiate",
                status: Status::Error as StatusCode,
                log,
            });
        }
        Ok(Instance {
            fmu: self,
            component,
            _callbacks: callbacks,
            _log_env: log_env,
            log_state,
            warnings: Vec::new(),
        })
    }
}

/// What `status` returned by `function` means: fmi2OK `Ok(None)`, fmi2Warning `Ok(Some(the
/// warning))`, anything else the error; `log` gives the instance's messages.
fn outcome(
    function: &'static str,
    status: StatusCode,
    log: impl FnOnce() -> Vec<String>,
) -> Result<Option<String>, ImportError> {
    match Status::from_c(status) {
        Some(Status::Ok) => Ok(None),
        Some(Status::Warning) => Ok(Some(format!(
            "{function} returned fmi2Warning{}",
            last_line(&log())
        ))),
        _ => Err(ImportError::Call {
            function,
            status,
            log: log(),
        }),
    }
}

/// One FMU instance. Freed (fmi2FreeInstance) on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    component: Component,
    // Referenced by the component until it is freed; declared after `component` only for
    // readability: Drop frees the component first.
    _callbacks: Box<CallbackFunctions>,
    _log_env: Box<LogEnv>,
    log_state: Box<LogState>,
    /// The calls that returned fmi2Warning, with the FMU's last message (at most the last 64).
    warnings: Vec<String>,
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

    /// The calls so far that returned fmi2Warning: `"<function> returned fmi2Warning: <the
    /// FMU's last message>"`, oldest first (at most the last 64).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// [`Instance::warnings`], emptied.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// fmi2OK and fmi2Warning (kept in [`Instance::warnings`]) are success.
    fn check(&mut self, function: &'static str, status: StatusCode) -> Result<(), ImportError> {
        if let Some(warning) = outcome(function, status, || self.log())? {
            if self.warnings.len() == MAX_LOG_LINES {
                self.warnings.remove(0);
            }
            self.warnings.push(warning);
        }
        Ok(())
    }

    fn check_len(function: &'static str, vrs: usize, values: usize) -> Result<(), ImportError> {
        if vrs == values {
            Ok(())
        } else {
            Err(ImportError::Argument(format!(
                "{function}: {vrs} value references but {values} values"
            )))
        }
    }

    /// `fmi2SetupExperiment(no tolerance, start, stop if given)`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ImportError> {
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

    pub fn enter_initialization_mode(&mut self) -> Result<(), ImportError> {
        // SAFETY: valid component.
        let s = unsafe { (self.fmu.api.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), ImportError> {
        // SAFETY: valid component.
        let s = unsafe { (self.fmu.api.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", s)
    }

    pub fn terminate(&mut self) -> Result<(), ImportError> {
        // SAFETY: valid component.
        let s = unsafe { (self.fmu.api.terminate)(self.component) };
        self.check("fmi2Terminate", s)
    }

    /// `fmi2Reset`: back to the just-instantiated state, parameters at their start values.
    pub fn reset(&mut self) -> Result<(), ImportError> {
        // SAFETY: valid component.
        let s = unsafe { (self.fmu.api.reset)(self.component) };
        self.check("fmi2Reset", s)
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ImportError> {
        // SAFETY: valid component; scalar arguments.
        let s = unsafe { (self.fmu.api.do_step)(self.component, t, h, FMI2_TRUE) };
        self.check("fmi2DoStep", s)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), ImportError> {
        Self::check_len("fmi2GetReal", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetReal", s)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), ImportError> {
        Self::check_len("fmi2GetInteger", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements; fmi2Integer is C int = i32.
        let s = unsafe {
            (self.fmu.api.get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetInteger", s)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), ImportError> {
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
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, ImportError> {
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

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ImportError> {
        Self::check_len("fmi2SetReal", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", s)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ImportError> {
        Self::check_len("fmi2SetInteger", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetInteger", s)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ImportError> {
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

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), ImportError> {
        Self::check_len("fmi2SetString", vrs.len(), values.len())?;
        let owned = values
            .iter()
            .map(|v| {
                CString::new(*v)
                    .map_err(|_| ImportError::Argument(format!("string value {v:?} contains NUL")))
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
    fn warnings_are_kept_errors_carry_the_last_message() {
        let log = || vec!["[i] fmi2Warning logStatusWarning: fmi2DoStep: n clamped".to_string()];
        assert_eq!(outcome("fmi2DoStep", 0, log).unwrap(), None);
        assert_eq!(
            outcome("fmi2DoStep", 1, log).unwrap().as_deref(),
            Some("fmi2DoStep returned fmi2Warning: [i] fmi2Warning logStatusWarning: fmi2DoStep: n clamped")
        );
        let e = outcome("fmi2SetReal", 3, log).unwrap_err().to_string();
        assert!(e.starts_with("fmi2SetReal returned fmi2Error: [i]"), "{e}");
        let e = outcome("fmi2SetReal", 9, Vec::new).unwrap_err().to_string();
        assert_eq!(e, "fmi2SetReal returned an unknown fmi2Status");
        let e = outcome("fmi2GetReal", 2, Vec::new).unwrap_err().to_string();
        assert_eq!(e, "fmi2GetReal returned fmi2Discard");
    }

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
