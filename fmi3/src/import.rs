//! An FMI 3.0 Co-Simulation importer (feature `import`): a `.fmu` unzipped to a temporary
//! directory, its `modelDescription.xml` read ([`ModelDescription`]) and
//! `binaries/x86_64-linux/<modelIdentifier>.so` loaded ([`Fmu`]); or any shared library
//! ([`Library`]). The functions are held as [`Functions`] of [`crate::ffi`]'s types, the same
//! declarations the exports are checked against, and [`ImportedInstance`] drives one instance
//! (freeing the states it holds, then itself, on drop).
//!
//! Statuses: fmi3OK is success; fmi3Warning is success too, kept in
//! [`ImportedInstance::warnings`]; any other status is an [`ImportError::Call`] carrying the
//! FMU's last log message.
#![allow(unsafe_code)]

use crate::ffi::{self, StatusCode, FMI3_OK, FMI3_WARNING};
use std::cell::RefCell;
use std::ffi::{c_char, CStr, CString};
use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("{0}")]
    Archive(String),
    #[error("modelDescription.xml: {0}")]
    ModelDescription(String),
    #[error("{0}")]
    Load(String),
    #[error("{function} returned {}{}", ffi::status_name(*status).unwrap_or("an unknown fmi3Status"), last_line(log))]
    Call {
        function: &'static str,
        status: StatusCode,
        log: Vec<String>,
    },
    #[error("{0}")]
    Argument(String),
}

fn last_line(log: &[String]) -> String {
    log.last().map(|l| format!(": {l}")).unwrap_or_default()
}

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
    let mut z = name.as_bytes().to_vec();
    z.push(0);
    // SAFETY: the caller's contract.
    let found = unsafe { library.get::<T>(&z) };
    found
        .map(|s| *s)
        .map_err(|e| ImportError::Load(format!("missing symbol {name}: {e}")))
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
        // SAFETY: loading a shared library runs its initialisers; an FMU binary is trusted code
        // chosen by the user, as in any FMI importer.
        let library = unsafe { libloading::Library::new(path) }
            .map_err(|e| ImportError::Load(format!("cannot load {}: {e}", path.display())))?;
        // SAFETY: an FMU binary's fmi3* symbols have the standard's signatures.
        let functions = unsafe { Functions::from_library(&library) }?;
        let version = functions.version();
        if version != "3.0" {
            return Err(ImportError::Load(format!(
                "{}: fmi3GetVersion returned \"{version}\", expected \"3.0\"",
                path.display()
            )));
        }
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

/// One variable of an FMI 3.0 model description, as the importer needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    /// The element name: `Float64`, `Int32`, `UInt32`, `String`, ...
    pub type_name: String,
    pub causality: String,
    pub start: Option<String>,
}

/// What the importer reads of an FMI 3.0 `modelDescription.xml`.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    pub model_identifier: String,
    pub instantiation_token: String,
    pub variables: Vec<Variable>,
}

impl ModelDescription {
    /// Reads `xml`: an FMI 3.0 Co-Simulation description.
    pub fn parse(xml: &str) -> Result<ModelDescription, ImportError> {
        let bad = |m: String| ImportError::ModelDescription(m);
        let doc = roxmltree::Document::parse(xml).map_err(|e| bad(format!("not XML: {e}")))?;
        let root = doc.root_element();
        match root.attribute("fmiVersion") {
            Some("3.0") => {}
            v => return Err(bad(format!("fmiVersion = {v:?}, expected \"3.0\""))),
        }
        let instantiation_token = root
            .attribute("instantiationToken")
            .ok_or_else(|| bad("no instantiationToken".into()))?
            .to_string();
        let cs = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .ok_or_else(|| bad("no <CoSimulation>: not a Co-Simulation FMU".into()))?;
        let model_identifier = cs
            .attribute("modelIdentifier")
            .ok_or_else(|| bad("<CoSimulation> has no modelIdentifier".into()))?
            .to_string();
        let mut variables = Vec::new();
        if let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) {
            for v in mv.children().filter(|n| n.is_element()) {
                let name = v
                    .attribute("name")
                    .ok_or_else(|| bad("a variable without name".into()))?;
                let vr = v
                    .attribute("valueReference")
                    .and_then(|s| s.parse().ok())
                    .ok_or_else(|| bad(format!("variable {name}: no valid valueReference")))?;
                let start = v.attribute("start").map(str::to_string).or_else(|| {
                    v.children()
                        .find(|n| n.has_tag_name("Start"))
                        .and_then(|n| n.attribute("value"))
                        .map(str::to_string)
                });
                variables.push(Variable {
                    name: name.to_string(),
                    value_reference: vr,
                    type_name: v.tag_name().name().to_string(),
                    causality: v.attribute("causality").unwrap_or("local").to_string(),
                    start,
                });
            }
        }
        Ok(ModelDescription {
            model_identifier,
            instantiation_token,
            variables,
        })
    }

    /// The variable `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The value reference of `name`, which must be of type `type_name`.
    pub fn require(&self, name: &str, type_name: &str) -> Result<u32, ImportError> {
        match self.variable(name) {
            Some(v) if v.type_name == type_name => Ok(v.value_reference),
            Some(v) => Err(ImportError::Argument(format!(
                "{name} is a {}, not a {type_name}",
                v.type_name
            ))),
            None => Err(ImportError::Argument(format!("no variable named {name}"))),
        }
    }
}

/// An unpacked FMI 3.0 FMU with its x86_64-linux binary loaded.
pub struct Fmu {
    // Dropped before the directory it was loaded from.
    library: Library,
    model_description: ModelDescription,
    resource_path: String,
    _unpacked: Option<tempfile::TempDir>,
}

impl Fmu {
    /// Unzips `path` to a temporary directory (removed on drop) and loads it.
    pub fn load(path: &Path) -> Result<Fmu, ImportError> {
        let archive_error = |what: &str, e: &dyn fmt::Display| {
            ImportError::Archive(format!("{}: {what}: {e}", path.display()))
        };
        let file = std::fs::File::open(path).map_err(|e| archive_error("cannot open", &e))?;
        let mut zip =
            zip::ZipArchive::new(file).map_err(|e| archive_error("not a zip archive", &e))?;
        let unpacked = tempfile::Builder::new()
            .prefix("tsd-fmu3-")
            .tempdir()
            .map_err(|e| archive_error("cannot create a temporary directory", &e))?;
        zip.extract(unpacked.path())
            .map_err(|e| archive_error("cannot unzip", &e))?;
        let mut fmu = Fmu::load_unpacked(unpacked.path())?;
        fmu._unpacked = Some(unpacked);
        Ok(fmu)
    }

    /// Loads an FMU unpacked in `dir`.
    pub fn load_unpacked(dir: &Path) -> Result<Fmu, ImportError> {
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).map_err(|e| {
            ImportError::Archive(format!(
                "{}: cannot read modelDescription.xml: {e}",
                dir.display()
            ))
        })?;
        let model_description = ModelDescription::parse(&xml)?;
        let binary = dir
            .join("binaries/x86_64-linux")
            .join(format!("{}.so", model_description.model_identifier));
        if !binary.is_file() {
            return Err(ImportError::Load(format!(
                "{}: no binaries/x86_64-linux/{}.so",
                dir.display(),
                model_description.model_identifier
            )));
        }
        let library = Library::open(&binary)?;
        let mut resource_path = dir.join("resources").display().to_string();
        resource_path.push('/');
        Ok(Fmu {
            library,
            model_description,
            resource_path,
            _unpacked: None,
        })
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.model_description
    }

    pub fn functions(&self) -> &Functions {
        self.library.functions()
    }

    /// The `resourcePath` given at instantiation (the unpacked `resources/`, with a trailing
    /// `/`).
    pub fn resource_path(&self) -> &str {
        &self.resource_path
    }

    /// A Co-Simulation instance with this FMU's token and resources.
    pub fn instantiate(
        &self,
        name: &str,
        logging_on: bool,
    ) -> Result<ImportedInstance<'_>, ImportError> {
        instantiate(
            self.functions(),
            name,
            &self.model_description.instantiation_token,
            Some(&self.resource_path),
            logging_on,
        )
    }
}

/// The log an instance's callback appends to (the instance environment points at it).
type Log = RefCell<Vec<String>>;

unsafe extern "C" fn log_message(
    environment: ffi::InstanceEnvironment,
    status: StatusCode,
    category: ffi::FmiString,
    message: ffi::FmiString,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: non-NULL, NUL-terminated (FMI contract).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: the environment is the instance's boxed log, alive while the instance is.
    if let Some(log) = unsafe { (environment as *const Log).as_ref() } {
        let line = format!(
            "{} {}: {}",
            ffi::status_name(status).unwrap_or("?"),
            text(category),
            text(message)
        );
        if std::env::var_os("FMI3_ECHO_LOG").is_some() {
            eprintln!("{line}");
        }
        log.borrow_mut().push(line);
    }
}

/// fmi3InstantiateCoSimulation of `functions` (no event mode, no early return); the log is
/// kept on the instance.
pub fn instantiate<'a>(
    functions: &'a Functions,
    name: &str,
    token: &str,
    resource_path: Option<&str>,
    logging_on: bool,
) -> Result<ImportedInstance<'a>, ImportError> {
    let c = |s: &str| CString::new(s).map_err(|_| ImportError::Argument(format!("{s:?} has NUL")));
    let (name, token) = (c(name)?, c(token)?);
    let resources = resource_path.map(c).transpose()?;
    let log: Box<Log> = Box::default();
    // SAFETY: every string outlives the call; the environment is the boxed log, which the
    // instance owns and frees after the FMU instance.
    let instance = unsafe {
        (functions.instantiate_co_simulation)(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
            false,
            logging_on,
            false,
            false,
            std::ptr::null(),
            0,
            &*log as *const Log as ffi::InstanceEnvironment,
            Some(log_message),
            None,
        )
    };
    if instance.is_null() {
        return Err(ImportError::Call {
            function: "fmi3InstantiateCoSimulation",
            status: ffi::FMI3_ERROR,
            log: log.take(),
        });
    }
    Ok(ImportedInstance {
        functions,
        instance,
        log,
        warnings: Vec::new(),
        states: Vec::new(),
    })
}

/// An FMU state an [`ImportedInstance`] holds (freed with it unless freed before).
#[derive(Debug, PartialEq, Eq)]
pub struct State(ffi::FmuState);

impl State {
    pub fn handle(&self) -> ffi::FmuState {
        self.0
    }
}

/// What fmi3DoStep returned besides its status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// One FMI 3.0 Co-Simulation instance; frees the states it holds, then itself, on drop.
pub struct ImportedInstance<'a> {
    functions: &'a Functions,
    instance: ffi::Instance,
    log: Box<Log>,
    warnings: Vec<String>,
    states: Vec<ffi::FmuState>,
}

impl Drop for ImportedInstance<'_> {
    fn drop(&mut self) {
        for mut s in std::mem::take(&mut self.states) {
            // SAFETY: a live instance and a state it issued.
            unsafe { (self.functions.free_fmu_state)(self.instance, &mut s) };
        }
        // SAFETY: the instance is live and not used afterwards.
        unsafe { (self.functions.free_instance)(self.instance) };
    }
}

impl<'a> ImportedInstance<'a> {
    /// The functions the instance is called through (for raw calls).
    pub fn functions(&self) -> &'a Functions {
        self.functions
    }

    /// The `fmi3Instance` (for raw calls).
    pub fn instance(&self) -> ffi::Instance {
        self.instance
    }

    /// Every message the FMU logged so far, as `"<status> <category>: <message>"`.
    pub fn log(&self) -> Vec<String> {
        self.log.borrow().clone()
    }

    /// The calls that returned fmi3Warning, with the FMU's last message.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// `status` of `function` as a result.
    pub fn check(&mut self, function: &'static str, status: StatusCode) -> Result<(), ImportError> {
        match status {
            FMI3_OK => Ok(()),
            FMI3_WARNING => {
                let line = format!(
                    "{function} returned fmi3Warning{}",
                    last_line(&self.log.borrow())
                );
                self.warnings.push(line);
                Ok(())
            }
            status => Err(ImportError::Call {
                function,
                status,
                log: self.log(),
            }),
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), ImportError> {
        let names: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("no NUL"))
            .collect();
        let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
        // SAFETY: a live instance; the names outlive the call.
        let s = unsafe {
            (self.functions.set_debug_logging)(self.instance, on, ptrs.len(), ptrs.as_ptr())
        };
        self.check("fmi3SetDebugLogging", s)
    }

    /// fmi3EnterInitializationMode with no tolerance.
    pub fn enter_initialization_mode(
        &mut self,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), ImportError> {
        // SAFETY: a live instance.
        let s = unsafe {
            (self.functions.enter_initialization_mode)(
                self.instance,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", s)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), ImportError> {
        // SAFETY: a live instance.
        let s = unsafe { (self.functions.exit_initialization_mode)(self.instance) };
        self.check("fmi3ExitInitializationMode", s)
    }

    pub fn terminate(&mut self) -> Result<(), ImportError> {
        // SAFETY: a live instance.
        let s = unsafe { (self.functions.terminate)(self.instance) };
        self.check("fmi3Terminate", s)
    }

    pub fn reset(&mut self) -> Result<(), ImportError> {
        // SAFETY: a live instance.
        let s = unsafe { (self.functions.reset)(self.instance) };
        self.check("fmi3Reset", s)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Step, ImportError> {
        let mut step = Step {
            event_handling_needed: true,
            terminate_simulation: true,
            early_return: true,
            last_successful_time: f64::NAN,
        };
        // SAFETY: a live instance; every out-pointer is valid.
        let s = unsafe {
            (self.functions.do_step)(
                self.instance,
                t,
                h,
                true,
                &mut step.event_handling_needed,
                &mut step.terminate_simulation,
                &mut step.early_return,
                &mut step.last_successful_time,
            )
        };
        self.check("fmi3DoStep", s).map(|()| step)
    }

    fn lengths(vrs: usize, values: usize) -> Result<(), ImportError> {
        if vrs == values {
            Ok(())
        } else {
            Err(ImportError::Argument(format!(
                "{vrs} value references, {values} values"
            )))
        }
    }

    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), ImportError> {
        Self::lengths(vrs.len(), values.len())?;
        // SAFETY: a live instance; the slices hold the counts given.
        let s = unsafe {
            (self.functions.get_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check("fmi3GetFloat64", s)
    }

    pub fn get_int32(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), ImportError> {
        Self::lengths(vrs.len(), values.len())?;
        // SAFETY: as get_float64.
        let s = unsafe {
            (self.functions.get_int32)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check("fmi3GetInt32", s)
    }

    pub fn get_uint32(&mut self, vrs: &[u32], values: &mut [u32]) -> Result<(), ImportError> {
        Self::lengths(vrs.len(), values.len())?;
        // SAFETY: as get_float64.
        let s = unsafe {
            (self.functions.get_uint32)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check("fmi3GetUInt32", s)
    }

    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, ImportError> {
        let mut ptrs = vec![std::ptr::null(); vrs.len()];
        // SAFETY: as get_float64.
        let s = unsafe {
            (self.functions.get_string)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_mut_ptr(),
                ptrs.len(),
            )
        };
        self.check("fmi3GetString", s)?;
        Ok(ptrs
            .iter()
            .map(|p| {
                if p.is_null() {
                    String::new()
                } else {
                    // SAFETY: valid until the next call on the instance (FMI contract).
                    unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned()
                }
            })
            .collect())
    }

    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ImportError> {
        Self::lengths(vrs.len(), values.len())?;
        // SAFETY: as get_float64.
        let s = unsafe {
            (self.functions.set_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check("fmi3SetFloat64", s)
    }

    pub fn set_int32(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ImportError> {
        Self::lengths(vrs.len(), values.len())?;
        // SAFETY: as get_float64.
        let s = unsafe {
            (self.functions.set_int32)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check("fmi3SetInt32", s)
    }

    pub fn set_uint32(&mut self, vrs: &[u32], values: &[u32]) -> Result<(), ImportError> {
        Self::lengths(vrs.len(), values.len())?;
        // SAFETY: as get_float64.
        let s = unsafe {
            (self.functions.set_uint32)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check("fmi3SetUInt32", s)
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), ImportError> {
        Self::lengths(vrs.len(), values.len())?;
        let texts: Vec<CString> = values
            .iter()
            .map(|v| CString::new(*v).map_err(|_| ImportError::Argument(format!("{v:?} has NUL"))))
            .collect::<Result<_, _>>()?;
        let ptrs: Vec<*const c_char> = texts.iter().map(|t| t.as_ptr()).collect();
        // SAFETY: as get_float64; the strings outlive the call.
        let s = unsafe {
            (self.functions.set_string)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_ptr(),
                ptrs.len(),
            )
        };
        self.check("fmi3SetString", s)
    }

    pub fn get_fmu_state(&mut self) -> Result<State, ImportError> {
        let mut state = std::ptr::null_mut();
        // SAFETY: a live instance, a writable slot holding NULL (a new state).
        let s = unsafe { (self.functions.get_fmu_state)(self.instance, &mut state) };
        self.check("fmi3GetFMUState", s)?;
        self.states.push(state);
        Ok(State(state))
    }

    pub fn set_fmu_state(&mut self, state: &State) -> Result<(), ImportError> {
        // SAFETY: a live instance; the handle is only compared by the FMU.
        let s = unsafe { (self.functions.set_fmu_state)(self.instance, state.0) };
        self.check("fmi3SetFMUState", s)
    }

    pub fn free_fmu_state(&mut self, state: State) -> Result<(), ImportError> {
        let mut handle = state.0;
        // SAFETY: a live instance, a writable slot.
        let s = unsafe { (self.functions.free_fmu_state)(self.instance, &mut handle) };
        self.states.retain(|h| *h != state.0);
        self.check("fmi3FreeFMUState", s)
    }

    pub fn serialize_fmu_state(&mut self, state: &State) -> Result<Vec<u8>, ImportError> {
        let mut size = 0usize;
        // SAFETY: a live instance, a writable size.
        let s = unsafe {
            (self.functions.serialized_fmu_state_size)(self.instance, state.0, &mut size)
        };
        self.check("fmi3SerializedFMUStateSize", s)?;
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` holds `size` bytes.
        let s = unsafe {
            (self.functions.serialize_fmu_state)(self.instance, state.0, bytes.as_mut_ptr(), size)
        };
        self.check("fmi3SerializeFMUState", s)?;
        Ok(bytes)
    }

    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<State, ImportError> {
        let mut state = std::ptr::null_mut();
        // SAFETY: a live instance; `bytes` holds its length; a writable slot holding NULL.
        let s = unsafe {
            (self.functions.deserialize_fmu_state)(
                self.instance,
                bytes.as_ptr(),
                bytes.len(),
                &mut state,
            )
        };
        self.check("fmi3DeserializeFMUState", s)?;
        self.states.push(state);
        Ok(State(state))
    }
}

pub use fmi2::import::cdylib_next_to_exe;
