//! The built `libfmu.so` loaded with `fmi2::import`, exactly as an importer loads
//! `binaries/linux64/TsdBridge.so`, and the raw calls the ABI tests compare statuses of.
//! Shared by the `fmi_*` tests and the `fmi_dostep` benchmark (`#[path]`-included); on its own
//! it has no tests.
#![allow(dead_code, unused_imports, clippy::not_unsafe_ptr_arg_deref)]

use fmi2::ffi::{self, ValueReference as Vr};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::PathBuf;

/// An `fmi2Status` as the functions return it.
pub type Status = ffi::StatusCode;
pub const OK: Status = ffi::Status::Ok as Status;
pub const WARNING: Status = ffi::Status::Warning as Status;
pub const DISCARD: Status = ffi::Status::Discard as Status;
pub const ERROR: Status = ffi::Status::Error as Status;
pub const FATAL: Status = ffi::Status::Fatal as Status;
pub const CO_SIMULATION: c_int = ffi::FMI2_CO_SIMULATION;

pub use fmi2::import::{ImportError, ImportedInstance, Instantiation, Library, Message};

/// Path of the cdylib cargo built for this test or bench binary.
pub fn library_path() -> PathBuf {
    fmi2::import::cdylib_next_to_exe("fmu")
}

pub fn load() -> Library {
    Library::open(&library_path()).expect("load libfmu.so")
}

pub fn vr(name: &str) -> Vr {
    fmu::fmi::variables::value_reference(name).unwrap_or_else(|| panic!("no variable {name}"))
}

/// fmi2Instantiate with `guid`; `resources` is passed as given.
pub fn try_instance<'a>(
    library: &'a Library,
    guid: &str,
    resources: Option<&str>,
    logging_on: bool,
) -> Result<ImportedInstance<'a>, ImportError> {
    library.instantiate(&Instantiation {
        resource_location: resources,
        logging_on,
        ..Instantiation::new("test", guid)
    })
}

/// fmi2Instantiate with the FMU's GUID, no resources, logging off.
pub fn new_instance(library: &Library) -> ImportedInstance<'_> {
    try_instance(library, fmu::fmi::model_description::guid(), None, false).expect("instantiate")
}

/// The calls the ABI tests make on an [`ImportedInstance`], through its raw function table: each
/// returns the FMU's status code as it is (variables by name).
///
/// Several share a name with a typed `ImportedInstance` method (`do_step`, `set_real`, ...): these take
/// `&self`, the typed ones `&mut self`, so on an instance held immutably (as the tests hold
/// them) method lookup finds these first.
pub trait Raw {
    fn last_error(&self) -> String;
    fn setup(&self, stop: Option<f64>) -> Status;
    fn enter_init(&self) -> Status;
    fn exit_init(&self) -> Status;
    fn do_step(&self, t: f64, h: f64) -> Status;
    fn reset(&self) -> Status;
    fn terminate(&self) -> Status;
    fn set_real(&self, name: &str, v: f64) -> Status;
    fn set_integer(&self, name: &str, v: i32) -> Status;
    /// One vector fmi2SetReal.
    fn set_reals(&self, names: &[&str], values: &[f64]) -> Status;
    /// One vector fmi2SetInteger.
    fn set_integers(&self, names: &[&str], values: &[i32]) -> Status;
    /// One vector fmi2SetString.
    fn set_strings(&self, names: &[&str], values: &[&str]) -> Status;
    fn set_string(&self, name: &str, v: &str) -> Status;
    fn get_real(&self, name: &str) -> f64;
    fn get_integer(&self, name: &str) -> i32;
    fn get_string(&self, name: &str) -> String;
    /// Current time from fmi2GetRealStatus(fmi2LastSuccessfulTime).
    fn time(&self) -> f64;
    /// Every output, Reals as bits and Integers, in table order (for bit-exact comparisons).
    fn sample(&self, outputs: &Outputs) -> Vec<u64>;
    /// Steps `n` times by `h` from the current time, sampling after each step.
    fn run(&self, n: usize, h: f64, outputs: &Outputs) -> Vec<Vec<u64>>;
    fn get_state(&self) -> *mut c_void;
    fn set_state(&self, st: *mut c_void) -> Status;
    fn free_state(&self, st: *mut c_void);
    fn serialize(&self, st: *mut c_void) -> Vec<u8>;
    fn deserialize(&self, bytes: &[u8]) -> Result<*mut c_void, String>;
}

impl Raw for ImportedInstance<'_> {
    fn last_error(&self) -> String {
        self.messages()
            .iter()
            .rev()
            .find(|m| m.status >= ERROR)
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    fn setup(&self, stop: Option<f64>) -> Status {
        // SAFETY: valid instance.
        unsafe {
            (self.functions().setup_experiment)(
                self.component(),
                0,
                0.0,
                0.0,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    fn enter_init(&self) -> Status {
        unsafe { (self.functions().enter_initialization_mode)(self.component()) }
    }
    fn exit_init(&self) -> Status {
        unsafe { (self.functions().exit_initialization_mode)(self.component()) }
    }
    fn do_step(&self, t: f64, h: f64) -> Status {
        unsafe { (self.functions().do_step)(self.component(), t, h, 1) }
    }
    fn reset(&self) -> Status {
        unsafe { (self.functions().reset)(self.component()) }
    }
    fn terminate(&self) -> Status {
        unsafe { (self.functions().terminate)(self.component()) }
    }
    fn set_real(&self, name: &str, v: f64) -> Status {
        let r = vr(name);
        unsafe { (self.functions().set_real)(self.component(), &r, 1, &v) }
    }
    fn set_integer(&self, name: &str, v: i32) -> Status {
        let r = vr(name);
        unsafe { (self.functions().set_integer)(self.component(), &r, 1, &v) }
    }
    fn set_reals(&self, names: &[&str], values: &[f64]) -> Status {
        let vrs: Vec<Vr> = names.iter().map(|n| vr(n)).collect();
        unsafe {
            (self.functions().set_real)(self.component(), vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    fn set_integers(&self, names: &[&str], values: &[i32]) -> Status {
        let vrs: Vec<Vr> = names.iter().map(|n| vr(n)).collect();
        unsafe {
            (self.functions().set_integer)(
                self.component(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
            )
        }
    }
    fn set_strings(&self, names: &[&str], values: &[&str]) -> Status {
        let vrs: Vec<Vr> = names.iter().map(|n| vr(n)).collect();
        let texts: Vec<CString> = values.iter().map(|v| CString::new(*v).unwrap()).collect();
        let ptrs: Vec<*const c_char> = texts.iter().map(|t| t.as_ptr()).collect();
        unsafe {
            (self.functions().set_string)(self.component(), vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        }
    }
    fn set_string(&self, name: &str, v: &str) -> Status {
        let r = vr(name);
        let s = CString::new(v).unwrap();
        let p = s.as_ptr();
        unsafe { (self.functions().set_string)(self.component(), &r, 1, &p) }
    }
    fn get_real(&self, name: &str) -> f64 {
        let r = vr(name);
        let mut v = f64::NAN;
        let s = unsafe { (self.functions().get_real)(self.component(), &r, 1, &mut v) };
        assert_eq!(s, OK, "fmi2GetReal({name}): {}", self.last_error());
        v
    }
    fn get_integer(&self, name: &str) -> i32 {
        let r = vr(name);
        let mut v = 0;
        let s = unsafe { (self.functions().get_integer)(self.component(), &r, 1, &mut v) };
        assert_eq!(s, OK, "fmi2GetInteger({name}): {}", self.last_error());
        v
    }
    fn get_string(&self, name: &str) -> String {
        let r = vr(name);
        let mut p = std::ptr::null();
        let s = unsafe { (self.functions().get_string)(self.component(), &r, 1, &mut p) };
        assert_eq!(s, OK, "fmi2GetString({name}): {}", self.last_error());
        unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
    }
    fn time(&self) -> f64 {
        let mut t = f64::NAN;
        let s = unsafe { (self.functions().get_real_status)(self.component(), 2, &mut t) };
        assert_eq!(s, OK, "{}", self.last_error());
        t
    }
    fn sample(&self, outputs: &Outputs) -> Vec<u64> {
        let mut reals = vec![0.0; outputs.real.len()];
        let mut ints = vec![0; outputs.int.len()];
        unsafe {
            assert_eq!(
                (self.functions().get_real)(
                    self.component(),
                    outputs.real.as_ptr(),
                    reals.len(),
                    reals.as_mut_ptr()
                ),
                OK
            );
            assert_eq!(
                (self.functions().get_integer)(
                    self.component(),
                    outputs.int.as_ptr(),
                    ints.len(),
                    ints.as_mut_ptr()
                ),
                OK
            );
        }
        reals
            .iter()
            .map(|v| v.to_bits())
            .chain(ints.iter().map(|i| *i as u32 as u64))
            .collect()
    }
    fn run(&self, n: usize, h: f64, outputs: &Outputs) -> Vec<Vec<u64>> {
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
    fn get_state(&self) -> *mut c_void {
        let mut st = std::ptr::null_mut();
        assert_eq!(
            unsafe { (self.functions().get_fmu_state)(self.component(), &mut st) },
            OK,
            "{}",
            self.last_error()
        );
        st
    }
    fn set_state(&self, st: *mut c_void) -> Status {
        unsafe { (self.functions().set_fmu_state)(self.component(), st) }
    }
    fn free_state(&self, mut st: *mut c_void) {
        assert_eq!(
            unsafe { (self.functions().free_fmu_state)(self.component(), &mut st) },
            OK
        );
        assert!(st.is_null());
    }
    fn serialize(&self, st: *mut c_void) -> Vec<u8> {
        let mut n = 0usize;
        unsafe {
            assert_eq!(
                (self.functions().serialized_fmu_state_size)(self.component(), st, &mut n),
                OK
            );
            let mut buf = vec![0u8; n];
            assert_eq!(
                (self.functions().serialize_fmu_state)(
                    self.component(),
                    st,
                    buf.as_mut_ptr() as *mut c_char,
                    n
                ),
                OK
            );
            buf
        }
    }
    fn deserialize(&self, bytes: &[u8]) -> Result<*mut c_void, String> {
        let mut st = std::ptr::null_mut();
        let s = unsafe {
            (self.functions().deserialize_fmu_state)(
                self.component(),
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

/// Sets the FMI parameters that stand for `p` (only those the tests vary).
pub fn configure(inst: &ImportedInstance, damage: f64, seed: i32, road: &str, snr: f64) {
    assert_eq!(inst.set_real("damage", damage), OK);
    assert_eq!(inst.set_integer("seed", seed), OK);
    assert_eq!(inst.set_string("road", road), OK);
    assert_eq!(inst.set_real("snr", snr), OK);
}

/// A new instance with these parameters, set up and initialized.
pub fn start<'a>(
    api: &'a Library,
    damage: f64,
    seed: i32,
    road: &str,
    snr: f64,
) -> ImportedInstance<'a> {
    let inst = new_instance(api);
    configure(&inst, damage, seed, road, snr);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK, "{}", inst.last_error());
    inst
}
