//! One FMI 3.0 Co-Simulation instance: its log, its calls, freed (with its states) on drop.
#![allow(unsafe_code)]

use super::ImportError;
use super::{last_line, Functions};
use crate::ffi::{self, StatusCode, FMI3_OK, FMI3_WARNING};
use std::cell::RefCell;
use std::ffi::{c_char, CStr, CString};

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
