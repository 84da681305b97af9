//! The built `libprocessor_fmu.so` loaded with `fmi2::loader`, as an importer loads
//! `binaries/linux64/TsdProcessor.so`: the functions the C ABI test and the benchmark call,
//! with the standard's C signatures. Shared by `tests/c_abi.rs` and `benches/dostep.rs`.
#![allow(dead_code)]

use fmi2::ffi::{self, CallbackFunctions, Component};
use std::ffi::{c_char, CString};
use std::sync::Mutex;

/// An `fmi2Status` as the functions return it.
pub type Status = ffi::StatusCode;
pub const OK: Status = ffi::Status::Ok as Status;
pub const ERROR: Status = ffi::Status::Error as Status;

pub use fmi2::loader::Api;

/// Loads the cdylib cargo built next to this test or bench binary.
pub fn load() -> Api {
    Api::load(&fmi2::loader::cdylib_next_to_exe("processor_fmu"))
}

/// One instance with its message log.
pub struct Instance<'a> {
    pub api: &'a Api,
    pub c: Component,
    pub log: Box<fmi2::loader::Log>,
    _callbacks: Box<CallbackFunctions>,
}

impl<'a> Instance<'a> {
    /// fmi2Instantiate (Co-Simulation, logging on) with the FMU's GUID.
    pub fn new(api: &'a Api) -> Instance<'a> {
        let log = Box::new(Mutex::new(Vec::new()));
        let callbacks = Box::new(fmi2::loader::callbacks(&log));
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
        self.log
            .lock()
            .unwrap()
            .last()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is not used after this.
        unsafe { (self.api.free_instance)(self.c) }
    }
}
