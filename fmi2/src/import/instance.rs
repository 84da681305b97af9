//! [`ImportedInstance`]: one FMU instance driven through its [`Functions`], freed (with the FMU
//! states it still holds) on drop.
#![allow(unsafe_code)]

use super::log::{self, c_str_or, LogEnv, LogState, Message, MAX_LOG_LINES};
use super::{outcome, Fmu, Functions, ImportError};
use crate::ffi::{
    self, CallbackFunctions, Component, StatusCode, FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_TRUE,
};
use std::ffi::{c_char, c_int, c_void, CString};

/// The arguments of `fmi2Instantiate` (always Co-Simulation).
#[derive(Clone, Copy, Debug)]
pub struct Instantiation<'s> {
    pub name: &'s str,
    pub guid: &'s str,
    /// `fmuResourceLocation` (`None`: NULL).
    pub resource_location: Option<&'s str>,
    pub visible: bool,
    pub logging_on: bool,
    /// Echo each logged message to stderr.
    pub echo_log: bool,
}

impl<'s> Instantiation<'s> {
    /// `name` and `guid`; no resources, not visible, logging off, no echo.
    pub fn new(name: &'s str, guid: &'s str) -> Instantiation<'s> {
        Instantiation {
            name,
            guid,
            resource_location: None,
            visible: false,
            logging_on: false,
            echo_log: false,
        }
    }
}

/// An FMU state of an [`ImportedInstance`] (`fmi2FMUstate`); the instance frees it on drop unless
/// [`ImportedInstance::free_fmu_state`] did.
#[derive(Debug, PartialEq, Eq)]
pub struct State(ffi::FmuState);

impl State {
    /// The FMU's handle (for raw calls).
    pub fn handle(&self) -> ffi::FmuState {
        self.0
    }
}

fn cstring(s: &str, what: &str) -> Result<CString, ImportError> {
    CString::new(s).map_err(|_| ImportError::Argument(format!("{what} contains a NUL byte")))
}

impl Functions {
    /// `fmi2Instantiate` a co-simulation instance of these functions.
    ///
    /// ```no_run
    /// let library = fmi2::import::Library::open("libfmu.so".as_ref())?;
    /// let how = fmi2::import::Instantiation::new("test", "{guid}");
    /// let instance = library.instantiate(&how)?;
    /// # Ok::<(), fmi2::import::ImportError>(())
    /// ```
    pub fn instantiate(
        &self,
        how: &Instantiation<'_>,
    ) -> Result<ImportedInstance<'_>, ImportError> {
        let log_state = Box::new(LogState::new(how.echo_log));
        let log_env = Box::new(LogEnv::new(&log_state));
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(log::fmi2_import_logger),
            allocate_memory: Some(log::calloc),
            free_memory: Some(log::free),
            step_finished: None,
            component_environment: &*log_env as *const LogEnv as *mut c_void,
        });
        let name = cstring(how.name, "the instance name")?;
        let guid = cstring(how.guid, "the GUID")?;
        let resources = how
            .resource_location
            .map(|r| cstring(r, "the resource location"))
            .transpose()?;
        let flag = |b: bool| if b { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: every pointer is valid and NUL-terminated (or NULL for no resources);
        // `callbacks` and the log state it points to are boxed and owned by the returned
        // ImportedInstance, so they outlive the component.
        let component = unsafe {
            (self.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                resources.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                &*callbacks,
                flag(how.visible),
                flag(how.logging_on),
            )
        };
        if component.is_null() {
            return Err(ImportError::Call {
                function: "fmi2Instantiate",
                status: ffi::Status::Error as StatusCode,
                log: log_state.lines(),
            });
        }
        Ok(ImportedInstance {
            functions: self,
            fmu: None,
            component,
            states: Vec::new(),
            _callbacks: callbacks,
            _log_env: log_env,
            log_state,
            warnings: Vec::new(),
        })
    }
}

/// One FMU instance. On drop: fmi2FreeFMUstate of every [`State`] it still holds, then
/// fmi2FreeInstance.
pub struct ImportedInstance<'a> {
    functions: &'a Functions,
    pub(super) fmu: Option<&'a Fmu>,
    component: Component,
    /// The states issued and not freed.
    states: Vec<ffi::FmuState>,
    // Referenced by the component until it is freed (Drop frees the component first).
    _callbacks: Box<CallbackFunctions>,
    _log_env: Box<LogEnv>,
    log_state: Box<LogState>,
    /// The calls that returned fmi2Warning, with the FMU's last message (at most the last 64).
    warnings: Vec<String>,
}

// SAFETY: an instance is used by one thread at a time (&mut self for every call); FMI 2.0 lets
// an importer move it to another thread as long as calls are not concurrent. The FMUs of this
// workspace declare canBeInstantiatedOnlyOncePerProcess="false" and keep no global state.
unsafe impl Send for ImportedInstance<'_> {}

impl Drop for ImportedInstance<'_> {
    fn drop(&mut self) {
        for mut state in std::mem::take(&mut self.states) {
            // SAFETY: a state this component issued and that was not freed.
            unsafe { (self.functions.free_fmu_state)(self.component, &mut state) };
        }
        // SAFETY: the component came from fmi2Instantiate of these functions, freed once.
        unsafe { (self.functions.free_instance)(self.component) };
    }
}

impl<'a> ImportedInstance<'a> {
    /// The FMU this instance was instantiated from by [`Fmu::instantiate`].
    pub fn fmu(&self) -> Option<&'a Fmu> {
        self.fmu
    }

    /// The raw function table (for calls the safe methods do not make, e.g. out of order or
    /// with NULL pointers, with [`ImportedInstance::component`]).
    pub fn functions(&self) -> &'a Functions {
        self.functions
    }

    /// The `fmi2Component` (valid until the instance is dropped).
    pub fn component(&self) -> Component {
        self.component
    }

    /// Every message the FMU logged so far (at most the last 1024).
    pub fn messages(&self) -> Vec<Message> {
        self.log_state.messages()
    }

    /// The instance's log lines so far, `"[<instance>] <status> <category>: <message>"` (at
    /// most the last 64).
    pub fn log(&self) -> Vec<String> {
        self.log_state.lines()
    }

    /// The calls so far that returned fmi2Warning: `"<function> returned fmi2Warning: <the
    /// FMU's last message>"`, oldest first (at most the last 64).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// [`ImportedInstance::warnings`], emptied.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// fmi2OK and fmi2Warning (kept in [`ImportedInstance::warnings`]) are success.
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

    /// `fmi2SetDebugLogging(logging_on, categories)`.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<(), ImportError> {
        let owned = categories
            .iter()
            .map(|c| cstring(c, "a log category"))
            .collect::<Result<Vec<_>, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let on = if logging_on { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: valid component; ptrs holds categories.len() strings that outlive the call.
        let s = unsafe {
            (self.functions.set_debug_logging)(self.component, on, ptrs.len(), ptrs.as_ptr())
        };
        self.check("fmi2SetDebugLogging", s)
    }

    /// `fmi2SetupExperiment(no tolerance, start, stop if given)`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ImportError> {
        let stop_defined = if stop.is_some() {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        };
        // SAFETY: valid component; scalar arguments.
        let s = unsafe {
            (self.functions.setup_experiment)(
                self.component,
                FMI2_FALSE,
                0.0,
                start,
                stop_defined,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), ImportError> {
        // SAFETY: valid component.
        let s = unsafe { (self.functions.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), ImportError> {
        // SAFETY: valid component.
        let s = unsafe { (self.functions.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", s)
    }

    pub fn terminate(&mut self) -> Result<(), ImportError> {
        // SAFETY: valid component.
        let s = unsafe { (self.functions.terminate)(self.component) };
        self.check("fmi2Terminate", s)
    }

    /// `fmi2Reset`: back to the just-instantiated state, parameters at their start values.
    pub fn reset(&mut self) -> Result<(), ImportError> {
        // SAFETY: valid component.
        let s = unsafe { (self.functions.reset)(self.component) };
        self.check("fmi2Reset", s)
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ImportError> {
        // SAFETY: valid component; scalar arguments.
        let s = unsafe { (self.functions.do_step)(self.component, t, h, FMI2_TRUE) };
        self.check("fmi2DoStep", s)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), ImportError> {
        Self::check_len("fmi2GetReal", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.functions.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetReal", s)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), ImportError> {
        Self::check_len("fmi2GetInteger", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements; fmi2Integer is C int = i32.
        let s = unsafe {
            let values = values.as_mut_ptr();
            (self.functions.get_integer)(self.component, vrs.as_ptr(), vrs.len(), values)
        };
        self.check("fmi2GetInteger", s)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), ImportError> {
        Self::check_len("fmi2GetBoolean", vrs.len(), values.len())?;
        let mut raw = vec![FMI2_FALSE; vrs.len()];
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.functions.get_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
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
            (self.functions.get_string)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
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
            (self.functions.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", s)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ImportError> {
        Self::check_len("fmi2SetInteger", vrs.len(), values.len())?;
        // SAFETY: both buffers hold vrs.len() elements.
        let s = unsafe {
            (self.functions.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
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
            (self.functions.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr())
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
            (self.functions.set_string)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        };
        self.check("fmi2SetString", s)
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_fmu_state(&mut self) -> Result<State, ImportError> {
        let mut state: ffi::FmuState = std::ptr::null_mut();
        // SAFETY: valid component; a NULL state asks for a new one.
        let s = unsafe { (self.functions.get_fmu_state)(self.component, &mut state) };
        self.check("fmi2GetFMUstate", s)?;
        self.states.push(state);
        Ok(State(state))
    }

    /// `fmi2SetFMUstate`.
    pub fn set_fmu_state(&mut self, state: &State) -> Result<(), ImportError> {
        // SAFETY: valid component; the FMU checks the handle.
        let s = unsafe { (self.functions.set_fmu_state)(self.component, state.0) };
        self.check("fmi2SetFMUstate", s)
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, state: State) -> Result<(), ImportError> {
        let mut handle = state.0;
        // SAFETY: valid component; the FMU checks the handle.
        let s = unsafe { (self.functions.free_fmu_state)(self.component, &mut handle) };
        self.check("fmi2FreeFMUstate", s)?;
        self.states.retain(|&h| h != state.0);
        Ok(())
    }

    /// `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate`: the state's bytes.
    pub fn serialize_fmu_state(&mut self, state: &State) -> Result<Vec<u8>, ImportError> {
        let mut size = 0usize;
        // SAFETY: valid component; the FMU checks the handle.
        let s = unsafe {
            (self.functions.serialized_fmu_state_size)(self.component, state.0, &mut size)
        };
        self.check("fmi2SerializedFMUstateSize", s)?;
        let mut bytes = vec![0u8; size];
        // SAFETY: the buffer holds the `size` bytes the FMU asked for.
        let s = unsafe {
            let buffer = bytes.as_mut_ptr() as *mut ffi::Byte;
            (self.functions.serialize_fmu_state)(self.component, state.0, buffer, size)
        };
        self.check("fmi2SerializeFMUstate", s)?;
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<State, ImportError> {
        let mut state: ffi::FmuState = std::ptr::null_mut();
        // SAFETY: valid component; the buffer holds bytes.len() bytes.
        let s = unsafe {
            let buffer = bytes.as_ptr() as *const ffi::Byte;
            (self.functions.deserialize_fmu_state)(self.component, buffer, bytes.len(), &mut state)
        };
        self.check("fmi2DeSerializeFMUstate", s)?;
        self.states.push(state);
        Ok(State(state))
    }
}
