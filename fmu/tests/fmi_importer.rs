//! A minimal FMI 2.0 importer over the built `libfmu.so`, loaded with libloading exactly as an
//! importer loads `binaries/linux64/TsdBridge.so`. Shared by the `fmi_*` tests and the
//! `fmi_dostep` benchmark (`#[path]`-included); on its own it has no tests.
#![allow(dead_code, clippy::not_unsafe_ptr_arg_deref)]

use fmi2::ffi::{self, CallbackFunctions, CallbackLogger, Component, ValueReference as Vr};
use libloading::Library;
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

/// One logged message: status, category, text.
#[derive(Clone, Debug)]
pub struct Message {
    pub status: Status,
    pub category: String,
    pub text: String,
}

/// The logger. fmi2CallbackLogger is variadic; stable Rust cannot define a variadic function,
/// but the FMU always calls it with the format "%s" and exactly one string argument, which on
/// the x86-64 and AArch64 Linux ABIs arrives exactly like this sixth fixed argument.
unsafe extern "C" fn logger(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the &Mutex<Vec<Message>> given at instantiation; strings are from the FMU.
    unsafe {
        let log = &*(env as *const Mutex<Vec<Message>>);
        assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
        log.lock().unwrap().push(Message {
            status,
            category: CStr::from_ptr(category).to_string_lossy().into_owned(),
            text: CStr::from_ptr(message).to_string_lossy().into_owned(),
        });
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
            fn load(lib: Library) -> Api {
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
    get_types_platform: b"fmi2GetTypesPlatform": GetTypesPlatformFn;
    get_version: b"fmi2GetVersion": GetVersionFn;
    set_debug_logging: b"fmi2SetDebugLogging": SetDebugLoggingFn;
    instantiate: b"fmi2Instantiate": InstantiateFn;
    free_instance: b"fmi2FreeInstance": FreeInstanceFn;
    setup_experiment: b"fmi2SetupExperiment": SetupExperimentFn;
    enter_initialization_mode: b"fmi2EnterInitializationMode": EnterInitializationModeFn;
    exit_initialization_mode: b"fmi2ExitInitializationMode": ExitInitializationModeFn;
    terminate: b"fmi2Terminate": TerminateFn;
    reset: b"fmi2Reset": ResetFn;
    get_real: b"fmi2GetReal": GetRealFn;
    get_integer: b"fmi2GetInteger": GetIntegerFn;
    get_boolean: b"fmi2GetBoolean": GetBooleanFn;
    get_string: b"fmi2GetString": GetStringFn;
    set_real: b"fmi2SetReal": SetRealFn;
    set_integer: b"fmi2SetInteger": SetIntegerFn;
    set_boolean: b"fmi2SetBoolean": SetBooleanFn;
    set_string: b"fmi2SetString": SetStringFn;
    get_fmu_state: b"fmi2GetFMUstate": GetFmuStateFn;
    set_fmu_state: b"fmi2SetFMUstate": SetFmuStateFn;
    free_fmu_state: b"fmi2FreeFMUstate": FreeFmuStateFn;
    serialized_fmu_state_size: b"fmi2SerializedFMUstateSize": SerializedFmuStateSizeFn;
    serialize_fmu_state: b"fmi2SerializeFMUstate": SerializeFmuStateFn;
    deserialize_fmu_state: b"fmi2DeSerializeFMUstate": DeSerializeFmuStateFn;
    get_directional_derivative: b"fmi2GetDirectionalDerivative": GetDirectionalDerivativeFn;
    set_real_input_derivatives: b"fmi2SetRealInputDerivatives": SetRealInputDerivativesFn;
    get_real_output_derivatives: b"fmi2GetRealOutputDerivatives": GetRealOutputDerivativesFn;
    do_step: b"fmi2DoStep": DoStepFn;
    cancel_step: b"fmi2CancelStep": CancelStepFn;
    get_status: b"fmi2GetStatus": GetStatusFn;
    get_real_status: b"fmi2GetRealStatus": GetRealStatusFn;
    get_integer_status: b"fmi2GetIntegerStatus": GetIntegerStatusFn;
    get_boolean_status: b"fmi2GetBooleanStatus": GetBooleanStatusFn;
    get_string_status: b"fmi2GetStringStatus": GetStringStatusFn;
}

/// Path of the cdylib cargo built for this test or bench binary. `cargo test` refreshes
/// `deps/libfmu.so` but not always the uplifted copy one level up: take the newer.
pub fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    let deps = exe.parent().expect("deps dir");
    [
        deps.join("libfmu.so"),
        deps.parent().expect("profile dir").join("libfmu.so"),
    ]
    .into_iter()
    .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
    .max()
    .map(|(_, p)| p)
    .unwrap_or_else(|| panic!("libfmu.so not found next to {}", exe.display()))
}

pub fn load() -> Api {
    // SAFETY: loading our own cdylib; its initialisers are Rust's, which are sound.
    Api::load(unsafe { Library::new(library_path()) }.expect("load libfmu.so"))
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
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(callback_logger()),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Mutex<Vec<Message>> as *mut c_void,
        });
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
