//! The built `libprocessor_fmu.so` loaded with `fmi2::import`, as an importer loads
//! `binaries/linux64/TsdProcessor.so`, and the raw calls the C ABI test and the benchmark make
//! (the standard's C signatures, statuses as returned). Shared by `tests/c_abi.rs` and
//! `benches/dostep.rs`.
#![allow(dead_code, unused_imports)]

use fmi2::ffi;
use std::ffi::{c_char, CString};

/// An `fmi2Status` as the functions return it.
pub type Status = ffi::StatusCode;
pub const OK: Status = ffi::Status::Ok as Status;
pub const ERROR: Status = ffi::Status::Error as Status;

pub use fmi2::import::{ImportedInstance, Instantiation, Library};

/// Loads the cdylib cargo built next to this test or bench binary.
pub fn load() -> Library {
    Library::open(&fmi2::import::cdylib_next_to_exe("processor_fmu")).expect("load the cdylib")
}

/// fmi2Instantiate (Co-Simulation, logging off, no resources) with the FMU's GUID.
pub fn new_instance(library: &Library) -> ImportedInstance<'_> {
    let guid = processor_fmu::fmi::description().guid.as_str();
    library
        .instantiate(&Instantiation::new("test", guid))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The raw calls on an [`ImportedInstance`] (its function table), statuses as the FMU returns them.
///
/// Several share a name with a typed `ImportedInstance` method (`do_step`, `set_real`, ...): these take
/// `&self`, the typed ones `&mut self`, so on an instance held immutably (as the tests hold
/// them) method lookup finds these first.
pub trait Raw {
    fn set_integer(&self, vrs: &[u32], values: &[i32]) -> Status;
    fn set_real(&self, vrs: &[u32], values: &[f64]) -> Status;
    fn set_string(&self, vr: u32, value: &str) -> Status;
    fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Status;
    fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Status;
    /// fmi2SetupExperiment (t = 0, no stop time) and initialization.
    fn initialize(&self) -> Status;
    fn do_step(&self, t: f64, h: f64) -> Status;
    /// fmi2GetFMUstate + fmi2SerializeFMUstate + fmi2FreeFMUstate.
    fn serialize(&self) -> Vec<u8>;
    /// fmi2DeSerializeFMUstate + fmi2SetFMUstate + fmi2FreeFMUstate.
    fn deserialize(&self, bytes: &[u8]) -> Status;
    /// The last logged message.
    fn last_message(&self) -> String;
}

impl Raw for ImportedInstance<'_> {
    fn set_integer(&self, vrs: &[u32], values: &[i32]) -> Status {
        // SAFETY: valid instance, equal lengths.
        unsafe {
            (self.functions().set_integer)(
                self.component(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
            )
        }
    }
    fn set_real(&self, vrs: &[u32], values: &[f64]) -> Status {
        // SAFETY: as above.
        unsafe {
            (self.functions().set_real)(self.component(), vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    fn set_string(&self, vr: u32, value: &str) -> Status {
        let v = CString::new(value).unwrap();
        let p = v.as_ptr();
        // SAFETY: as above; the string lives through the call.
        unsafe { (self.functions().set_string)(self.component(), &vr, 1, &p) }
    }
    fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Status {
        // SAFETY: as above.
        unsafe {
            (self.functions().get_real)(
                self.component(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        }
    }
    fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Status {
        // SAFETY: as above.
        unsafe {
            (self.functions().get_integer)(
                self.component(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        }
    }
    fn initialize(&self) -> Status {
        // SAFETY: valid instance.
        unsafe {
            let s = (self.functions().setup_experiment)(self.component(), 0, 0.0, 0.0, 0, 0.0);
            if s != OK {
                return s;
            }
            let s = (self.functions().enter_initialization_mode)(self.component());
            if s != OK {
                return s;
            }
            (self.functions().exit_initialization_mode)(self.component())
        }
    }
    fn do_step(&self, t: f64, h: f64) -> Status {
        // SAFETY: valid instance.
        unsafe { (self.functions().do_step)(self.component(), t, h, 1) }
    }
    fn serialize(&self) -> Vec<u8> {
        // SAFETY: valid instance; the buffer has the size the FMU reported.
        unsafe {
            let mut s = std::ptr::null_mut();
            assert_eq!(
                (self.functions().get_fmu_state)(self.component(), &mut s),
                OK
            );
            let mut n = 0;
            assert_eq!(
                (self.functions().serialized_fmu_state_size)(self.component(), s, &mut n),
                OK
            );
            let mut bytes = vec![0u8; n];
            assert_eq!(
                (self.functions().serialize_fmu_state)(
                    self.component(),
                    s,
                    bytes.as_mut_ptr() as *mut c_char,
                    n
                ),
                OK
            );
            assert_eq!(
                (self.functions().free_fmu_state)(self.component(), &mut s),
                OK
            );
            bytes
        }
    }
    fn deserialize(&self, bytes: &[u8]) -> Status {
        // SAFETY: valid instance and buffer.
        unsafe {
            let mut s = std::ptr::null_mut();
            let st = (self.functions().deserialize_fmu_state)(
                self.component(),
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut s,
            );
            if st != OK {
                return st;
            }
            let st = (self.functions().set_fmu_state)(self.component(), s);
            (self.functions().free_fmu_state)(self.component(), &mut s);
            st
        }
    }
    fn last_message(&self) -> String {
        self.messages()
            .last()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }
}
