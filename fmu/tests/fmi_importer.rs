//! A minimal FMI 2.0 importer over the built `libfmu.so`, loaded with libloading exactly as an
//! importer loads `binaries/linux64/TsdBridge.so`. Shared by the `fmi_*` tests and the
//! `fmi_dostep` benchmark (`#[path]`-included); on its own it has no tests.
#![allow(dead_code, clippy::not_unsafe_ptr_arg_deref)]

use fmi2::ffi::{self, CallbackFunctions, Component, ValueReference as Vr};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::PathBuf;
use std::sync::Mutex;

/// An `fmi2Status` as the functions return it.
pub type Status = ffi::StatusCode;
pub const OK: Status = ffi::Status::Ok as Status;
pub const WARNING: Status = ffi::Status::Warning as Status;
pub const DISCARD: Status = ffi::Status::Discard as Status;
pub const ERROR: Status = ffi::Status::Error as Status;
pub const FATAL: Status = ffi::Status::Fatal as Status;
pub const CO_SIMULATION: c_int = ffi::FMI2_CO_SIMULATION;

pub use fmi2::loader::{Api, Message};

/// Path of the cdylib cargo built for this test or bench binary.
pub fn library_path() -> PathBuf {
    fmi2::loader::cdylib_next_to_exe("fmu")
}

pub fn load() -> Api {
    Api::load(&library_path())
}

pub fn vr(name: &str) -> Vr {
    fmu::fmi::variables::value_reference(name).unwrap_or_else(|| panic!("no variable {name}"))
}

/// One instance with its own message log.
pub struct Instance<'a> {
    pub api: &'a Api,
    pub c: Component,
    pub log: Box<Mutex<Vec<Message>>>,
    _callbacks: Box<CallbackFunctions>,
}

// The instance is used by one thread at a time, as FMI requires.
unsafe impl Send for Instance<'_> {}

impl<'a> Instance<'a> {
    /// fmi2Instantiate with the FMU's GUID; `resources` is passed as given.
    pub fn try_new(
        api: &'a Api,
        guid: &str,
        resources: Option<&str>,
        logging_on: bool,
    ) -> Result<Instance<'a>, Vec<Message>> {
        let log = Box::new(Mutex::new(Vec::new()));
        let callbacks = Box::new(fmi2::loader::callbacks(&log));
        let name = CString::new("test").unwrap();
        let guid = CString::new(guid).unwrap();
        let res = resources.map(|r| CString::new(r).unwrap());
        // SAFETY: FMI contract; all pointers live through the call (callbacks and log for the
        // instance's lifetime).
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                &*callbacks,
                0,
                logging_on as c_int,
            )
        };
        if c.is_null() {
            return Err(log.into_inner().unwrap());
        }
        Ok(Instance {
            api,
            c,
            log,
            _callbacks: callbacks,
        })
    }

    pub fn new(api: &'a Api) -> Instance<'a> {
        Self::try_new(api, fmu::fmi::model_description::guid(), None, false).expect("instantiate")
    }

    pub fn messages(&self) -> Vec<Message> {
        self.log.lock().unwrap().clone()
    }
    pub fn last_error(&self) -> String {
        self.messages()
            .iter()
            .rev()
            .find(|m| m.status >= ERROR)
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    pub fn setup(&self, stop: Option<f64>) -> Status {
        // SAFETY: valid instance.
        unsafe {
            (self.api.setup_experiment)(
                self.c,
                0,
                0.0,
                0.0,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&self) -> Status {
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    pub fn exit_init(&self) -> Status {
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }
    pub fn reset(&self) -> Status {
        unsafe { (self.api.reset)(self.c) }
    }
    pub fn terminate(&self) -> Status {
        unsafe { (self.api.terminate)(self.c) }
    }
    pub fn set_real(&self, name: &str, v: f64) -> Status {
        let r = vr(name);
        unsafe { (self.api.set_real)(self.c, &r, 1, &v) }
    }
    pub fn set_integer(&self, name: &str, v: i32) -> Status {
        let r = vr(name);
        unsafe { (self.api.set_integer)(self.c, &r, 1, &v) }
    }
    /// One vector fmi2SetReal.
    pub fn set_reals(&self, names: &[&str], values: &[f64]) -> Status {
        let vrs: Vec<Vr> = names.iter().map(|n| vr(n)).collect();
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    /// One vector fmi2SetInteger.
    pub fn set_integers(&self, names: &[&str], values: &[i32]) -> Status {
        let vrs: Vec<Vr> = names.iter().map(|n| vr(n)).collect();
        unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    /// One vector fmi2SetString.
    pub fn set_strings(&self, names: &[&str], values: &[&str]) -> Status {
        let vrs: Vec<Vr> = names.iter().map(|n| vr(n)).collect();
        let texts: Vec<CString> = values.iter().map(|v| CString::new(*v).unwrap()).collect();
        let ptrs: Vec<*const c_char> = texts.iter().map(|t| t.as_ptr()).collect();
        unsafe { (self.api.set_string)(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) }
    }
    pub fn set_string(&self, name: &str, v: &str) -> Status {
        let r = vr(name);
        let s = CString::new(v).unwrap();
        let p = s.as_ptr();
        unsafe { (self.api.set_string)(self.c, &r, 1, &p) }
    }
    pub fn get_real(&self, name: &str) -> f64 {
        let r = vr(name);
        let mut v = f64::NAN;
        let s = unsafe { (self.api.get_real)(self.c, &r, 1, &mut v) };
        assert_eq!(s, OK, "fmi2GetReal({name}): {}", self.last_error());
        v
    }
    pub fn get_integer(&self, name: &str) -> i32 {
        let r = vr(name);
        let mut v = 0;
        let s = unsafe { (self.api.get_integer)(self.c, &r, 1, &mut v) };
        assert_eq!(s, OK, "fmi2GetInteger({name}): {}", self.last_error());
        v
    }
    pub fn get_string(&self, name: &str) -> String {
        let r = vr(name);
        let mut p = std::ptr::null();
        let s = unsafe { (self.api.get_string)(self.c, &r, 1, &mut p) };
        assert_eq!(s, OK, "fmi2GetString({name}): {}", self.last_error());
        unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
    }
    /// Current time from fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn time(&self) -> f64 {
        let mut t = f64::NAN;
        let s = unsafe { (self.api.get_real_status)(self.c, 2, &mut t) };
        assert_eq!(s, OK, "{}", self.last_error());
        t
    }
    /// Every output, Reals as bits and Integers, in table order (for bit-exact comparisons).
    pub fn sample(&self, outputs: &Outputs) -> Vec<u64> {
        let mut reals = vec![0.0; outputs.real.len()];
        let mut ints = vec![0; outputs.int.len()];
        unsafe {
            assert_eq!(
                (self.api.get_real)(
                    self.c,
                    outputs.real.as_ptr(),
                    reals.len(),
                    reals.as_mut_ptr()
                ),
                OK
            );
            assert_eq!(
                (self.api.get_integer)(self.c, outputs.int.as_ptr(), ints.len(), ints.as_mut_ptr()),
                OK
            );
        }
        reals
            .iter()
            .map(|v| v.to_bits())
            .chain(ints.iter().map(|i| *i as u32 as u64))
            .collect()
    }
    /// Steps `n` times by `h` from the current time, sampling after each step.
    pub fn run(&self, n: usize, h: f64, outputs: &Outputs) -> Vec<Vec<u64>> {
        let t0 = self.time();
        (1..=n)
            .map(|k| {
                let t = t0 + (k - 1) as f64 * h;
                let s = self.do_step(t, h);
                assert_eq!(s, OK, "fmi2DoStep at {t}: {}", self.last_error());
                self.sample(outputs)
            })
            .collect()
    }
    pub fn get_state(&self) -> *mut c_void {
        let mut st = std::ptr::null_mut();
        assert_eq!(
            unsafe { (self.api.get_fmu_state)(self.c, &mut st) },
            OK,
            "{}",
            self.last_error()
        );
        st
    }
    pub fn set_state(&self, st: *mut c_void) -> Status {
        unsafe { (self.api.set_fmu_state)(self.c, st) }
    }
    pub fn free_state(&self, mut st: *mut c_void) {
        assert_eq!(unsafe { (self.api.free_fmu_state)(self.c, &mut st) }, OK);
        assert!(st.is_null());
    }
    pub fn serialize(&self, st: *mut c_void) -> Vec<u8> {
        let mut n = 0usize;
        unsafe {
            assert_eq!((self.api.serialized_fmu_state_size)(self.c, st, &mut n), OK);
            let mut buf = vec![0u8; n];
            assert_eq!(
                (self.api.serialize_fmu_state)(self.c, st, buf.as_mut_ptr() as *mut c_char, n),
                OK
            );
            buf
        }
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<*mut c_void, String> {
        let mut st = std::ptr::null_mut();
        let s = unsafe {
            (self.api.deserialize_fmu_state)(
                self.c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut st,
            )
        };
        if s == OK {
            Ok(st)
        } else {
            Err(self.last_error())
        }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: c came from fmi2Instantiate and is freed once.
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// Value references of all outputs, Real and Integer.
pub struct Outputs {
    pub real: Vec<Vr>,
    pub int: Vec<Vr>,
    pub names: Vec<&'static str>,
}

pub fn outputs() -> Outputs {
    use fmu::fmi::variables::{BaseType, Causality, VARIABLES};
    let mut o = Outputs {
        real: vec![],
        int: vec![],
        names: vec![],
    };
    for (i, v) in VARIABLES.iter().enumerate() {
        if v.causality() == Causality::Output && v.var_type() == BaseType::Real {
            o.real.push(i as Vr);
            o.names.push(v.name);
        }
    }
    for (i, v) in VARIABLES.iter().enumerate() {
        if v.causality() == Causality::Output && v.var_type() == BaseType::Integer {
            o.int.push(i as Vr);
            o.names.push(v.name);
        }
    }
    o
}

/// The same sample as [`Instance::sample`], read from the model directly.
pub fn model_sample(o: &fmu::model::Outputs) -> Vec<u64> {
    let r = [
        o.x_front, o.bounce, o.pitch, o.axle[0], o.axle[1], o.force[0], o.force[1], o.w_mid,
    ];
    r.iter()
        .chain(&o.h)
        .chain(&o.road)
        .chain(&o.bridge)
        .chain([&o.pitch_measured])
        .map(|v| v.to_bits())
        .chain(
            o.h_counts
                .iter()
                .chain([&o.pitch_counts, &o.odometer_counts])
                .map(|i| *i as u32 as u64),
        )
        .collect()
}
