//! The built `libprocessor_fmu.so` loaded with libloading, as an importer loads
//! `binaries/linux64/TsdProcessor.so`: the functions the C ABI test and the benchmark call,
//! with the standard's C signatures. Shared by `tests/c_abi.rs` and `benches/dostep.rs`.
#![allow(dead_code)]

use fmi2::ffi::{self, CallbackFunctions, CallbackLogger, Component};
use libloading::Library;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::PathBuf;
use std::sync::Mutex;

/// An `fmi2Status` as the functions return it.
pub type Status = ffi::StatusCode;
pub const OK: Status = ffi::Status::Ok as Status;
pub const ERROR: Status = ffi::Status::Error as Status;

/// The logger. fmi2CallbackLogger is variadic; the layer always calls it with the format
/// "%s" and one string argument, which on x86-64 Linux arrives as this sixth fixed argument.
unsafe extern "C" fn logger(
    env: *mut c_void,
    _instance: *const c_char,
    _status: c_int,
    _category: *const c_char,
    _format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the instance's &Mutex<Vec<String>>; message is the FMU's C string.
    unsafe {
        let log = &*(env as *const Mutex<Vec<String>>);
        log.lock()
            .unwrap()
            .push(CStr::from_ptr(message).to_string_lossy().into_owned());
    }
}

/// [`logger`] as the variadic `fmi2CallbackLogger` (see its comment).
fn callback_logger() -> CallbackLogger {
    type Fixed = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    // SAFETY: the FMU calls it with exactly the six arguments `logger` takes.
    unsafe { std::mem::transmute::<Fixed, CallbackLogger>(logger) }
}

macro_rules! api {
    ($($field:ident : $sym:literal : $ty:ident;)*) => {
        /// The loaded library and its functions (the types of `fmi2::ffi`).
        pub struct Api {
            _lib: Library,
            $(pub $field: ffi::$ty,)*
        }
        impl Api {
            fn from(lib: Library) -> Api {
                // SAFETY: the symbols have these C signatures (fmi2FunctionTypes.h).
                unsafe {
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
    instantiate: b"fmi2Instantiate": InstantiateFn;
    free_instance: b"fmi2FreeInstance": FreeInstanceFn;
    setup_experiment: b"fmi2SetupExperiment": SetupExperimentFn;
    enter_initialization_mode: b"fmi2EnterInitializationMode": EnterInitializationModeFn;
    exit_initialization_mode: b"fmi2ExitInitializationMode": ExitInitializationModeFn;
    get_real: b"fmi2GetReal": GetRealFn;
    get_integer: b"fmi2GetInteger": GetIntegerFn;
    set_real: b"fmi2SetReal": SetRealFn;
    set_integer: b"fmi2SetInteger": SetIntegerFn;
    set_string: b"fmi2SetString": SetStringFn;
    get_fmu_state: b"fmi2GetFMUstate": GetFmuStateFn;
    set_fmu_state: b"fmi2SetFMUstate": SetFmuStateFn;
    free_fmu_state: b"fmi2FreeFMUstate": FreeFmuStateFn;
    serialized_fmu_state_size: b"fmi2SerializedFMUstateSize": SerializedFmuStateSizeFn;
    serialize_fmu_state: b"fmi2SerializeFMUstate": SerializeFmuStateFn;
    deserialize_fmu_state: b"fmi2DeSerializeFMUstate": DeSerializeFmuStateFn;
    do_step: b"fmi2DoStep": DoStepFn;
    reset: b"fmi2Reset": ResetFn;
}

/// The cdylib cargo built next to this test or bench binary (the newer of `deps/` and the
/// profile directory).
fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    let deps = exe.parent().expect("deps dir");
    [
        deps.join("libprocessor_fmu.so"),
        deps.parent()
            .expect("profile dir")
            .join("libprocessor_fmu.so"),
    ]
    .into_iter()
    .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
    .max()
    .map(|(_, p)| p)
    .unwrap_or_else(|| panic!("libprocessor_fmu.so not found next to {}", exe.display()))
}

/// Loads the library.
pub fn load() -> Api {
    // SAFETY: our own cdylib; its initialisers are Rust's.
    Api::from(unsafe { Library::new(library_path()) }.expect("load libprocessor_fmu.so"))
}

/// One instance with its message log.
pub struct Instance<'a> {
    pub api: &'a Api,
    pub c: Component,
    pub log: Box<Mutex<Vec<String>>>,
    _callbacks: Box<CallbackFunctions>,
}

impl<'a> Instance<'a> {
    /// fmi2Instantiate (Co-Simulation, logging on) with the FMU's GUID.
    pub fn new(api: &'a Api) -> Instance<'a> {
        let log = Box::new(Mutex::new(Vec::new()));
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(callback_logger()),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Mutex<Vec<String>> as *mut c_void,
        });
        let guid = CString::new(processor_fmu::fmi::description().guid.as_str()).unwrap();
        // SAFETY: FMI contract; callbacks and log outlive the instance.
        let c = unsafe {
            (api.instantiate)(
                c"test".as_ptr(),
                ffi::FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate: {:?}", log.lock().unwrap());
        Instance {
            api,
            c,
            log,
            _callbacks: callbacks,
        }
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> Status {
        // SAFETY: valid instance, equal lengths.
        unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Status {
        // SAFETY: as above.
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_string(&self, vr: u32, value: &str) -> Status {
        let v = CString::new(value).unwrap();
        let p = v.as_ptr();
        // SAFETY: as above; the string lives through the call.
        unsafe { (self.api.set_string)(self.c, &vr, 1, &p) }
    }
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Status {
        // SAFETY: as above.
        unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }
    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Status {
        // SAFETY: as above.
        unsafe { (self.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }
    /// fmi2SetupExperiment (t = 0, no stop time) and initialization.
    pub fn initialize(&self) -> Status {
        // SAFETY: valid instance.
        unsafe {
            let s = (self.api.setup_experiment)(self.c, 0, 0.0, 0.0, 0, 0.0);
            if s != OK {
                return s;
            }
            let s = (self.api.enter_initialization_mode)(self.c);
            if s != OK {
                return s;
            }
            (self.api.exit_initialization_mode)(self.c)
        }
    }
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        // SAFETY: valid instance.
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }
    /// fmi2GetFMUstate + fmi2SerializeFMUstate + fmi2FreeFMUstate.
    pub fn serialize(&self) -> Vec<u8> {
        // SAFETY: valid instance; the buffer has the size the FMU reported.
        unsafe {
            let mut s = std::ptr::null_mut();
            assert_eq!((self.api.get_fmu_state)(self.c, &mut s), OK);
            let mut n = 0;
            assert_eq!((self.api.serialized_fmu_state_size)(self.c, s, &mut n), OK);
            let mut bytes = vec![0u8; n];
            assert_eq!(
                (self.api.serialize_fmu_state)(self.c, s, bytes.as_mut_ptr() as *mut c_char, n),
                OK
            );
            assert_eq!((self.api.free_fmu_state)(self.c, &mut s), OK);
            bytes
        }
    }
    /// fmi2DeSerializeFMUstate + fmi2SetFMUstate + fmi2FreeFMUstate.
    pub fn deserialize(&self, bytes: &[u8]) -> Status {
        // SAFETY: valid instance and buffer.
        unsafe {
            let mut s = std::ptr::null_mut();
            let st = (self.api.deserialize_fmu_state)(
                self.c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut s,
            );
            if st != OK {
                return st;
            }
            let st = (self.api.set_fmu_state)(self.c, s);
            (self.api.free_fmu_state)(self.c, &mut s);
            st
        }
    }
    /// The last logged message.
    pub fn last_message(&self) -> String {
        self.log.lock().unwrap().last().cloned().unwrap_or_default()
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is not used after this.
        unsafe { (self.api.free_instance)(self.c) }
    }
}
