//! A model exported with `fmi2::export_fmi2!` in a crate that denies `unsafe`, driven through
//! its `extern "C"` functions: warnings, model log categories, Booleans, Strings, FMU states,
//! and the statuses and messages the layer gives.
#![deny(unsafe_code)]

use fmi2::ffi::*;
use fmi2::{CallError, CallResult, Category, Context, Model, Phase, StateReader, StateWriter};
use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;

/// vr 0 Integer input `n`; vr 1 Real output `sum` (gain * n summed over the steps); vr 2
/// Integer output `steps`; vr 3 Real parameter `gain`; vr 4 String parameter `label`; vr 5
/// Boolean parameter `verbose`.
#[derive(Clone, Debug, PartialEq)]
struct Probe {
    n: i32,
    sum: f64,
    steps: i32,
    gain: f64,
    label: String,
    verbose: bool,
}

const GUID: &str = "{probe}";

impl Default for Probe {
    fn default() -> Self {
        Probe {
            n: 0,
            sum: 0.0,
            steps: 0,
            gain: 1.0,
            label: "probe".into(),
            verbose: false,
        }
    }
}

fn unknown(vr: u32, ty: &str) -> CallError {
    CallError::error(format!("value reference {vr} is not a {ty} variable"))
}

impl Model for Probe {
    const MODEL_IDENTIFIER: &'static str = "Probe";
    const STATE_MAGIC: [u8; 8] = *b"PROBEST1";
    const LOG_CATEGORIES: &'static [(&'static str, &'static str)] =
        &[("logProbe", "One message per step")];
    type Snapshot = Probe;

    fn guid() -> &'static str {
        GUID
    }
    fn instantiate(_: &mut Context) -> CallResult<Self> {
        Ok(Probe::default())
    }
    fn reset(&mut self, _: &mut Context) -> CallResult {
        *self = Probe::default();
        Ok(())
    }
    fn get_real(&mut self, _: &mut Context, vrs: &[u32], v: &mut [f64]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            *v = match vr {
                1 => self.sum,
                3 => self.gain,
                _ => return Err(unknown(*vr, "Real")),
            };
        }
        Ok(())
    }
    fn get_integer(&mut self, _: &mut Context, vrs: &[u32], v: &mut [i32]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            *v = match vr {
                0 => self.n,
                2 => self.steps,
                _ => return Err(unknown(*vr, "Integer")),
            };
        }
        Ok(())
    }
    fn get_boolean(&mut self, _: &mut Context, vrs: &[u32], v: &mut [bool]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            *v = match vr {
                5 => self.verbose,
                _ => return Err(unknown(*vr, "Boolean")),
            };
        }
        Ok(())
    }
    fn get_string(&mut self, _: &mut Context, vrs: &[u32]) -> CallResult<Vec<String>> {
        vrs.iter()
            .map(|vr| match vr {
                4 => Ok(self.label.clone()),
                _ => Err(unknown(*vr, "String")),
            })
            .collect()
    }
    fn set_real(&mut self, ctx: &mut Context, vrs: &[u32], v: &[f64]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            match vr {
                3 if ctx.phase == Phase::Instantiated => self.gain = *v,
                _ => return Err(unknown(*vr, "settable Real")),
            }
        }
        Ok(())
    }
    fn set_integer(&mut self, ctx: &mut Context, vrs: &[u32], v: &[i32]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            if *vr != 0 {
                return Err(unknown(*vr, "Integer input"));
            }
            if *v < 0 {
                ctx.warn(format!("n = {v} is negative, 0 is used"));
            }
            self.n = (*v).max(0);
        }
        Ok(())
    }
    fn set_boolean(&mut self, _: &mut Context, vrs: &[u32], v: &[bool]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            match vr {
                5 => self.verbose = *v,
                _ => return Err(unknown(*vr, "Boolean")),
            }
        }
        Ok(())
    }
    fn set_string(&mut self, _: &mut Context, vrs: &[u32], v: &[&str]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            match vr {
                4 => self.label = v.to_string(),
                _ => return Err(unknown(*vr, "String")),
            }
        }
        Ok(())
    }
    fn do_step(&mut self, ctx: &mut Context, current: f64, h: f64) -> CallResult {
        self.sum += self.gain * self.n as f64;
        self.steps += 1;
        ctx.logger.log(
            Status::Ok,
            Category::Model(0),
            &format!("step {} from {current} s over {h} s", self.steps),
        );
        Ok(())
    }
    fn terminated(&self) -> bool {
        self.steps >= 3
    }
    fn snapshot(&self) -> Probe {
        self.clone()
    }
    fn restore(&mut self, s: Probe) {
        *self = s;
    }
    fn encode_state(s: &Probe, w: &mut StateWriter) {
        w.i32(s.n);
        w.f64(s.sum);
        w.i32(s.steps);
        w.f64(s.gain);
        w.str(&s.label);
        w.u8(s.verbose as u8);
    }
    fn decode_state(&self, _: &mut Context, r: &mut StateReader) -> Result<Probe, String> {
        Ok(Probe {
            n: r.i32("n")?,
            sum: r.f64("sum")?,
            steps: r.i32("steps")?,
            gain: r.f64("gain")?,
            label: r.str("label")?.to_string(),
            verbose: r.flag("verbose")?,
        })
    }
}

mod abi {
    #![allow(unsafe_code)]
    fmi2::export_fmi2!(super::Probe);
}

/// The importer's side: a logger that records, and the calls (unsafe, like any importer's).
#[allow(unsafe_code)]
mod importer {
    use super::*;

    pub type Log = Mutex<Vec<(c_int, String, String)>>;

    /// A returned status code as [`Status`] (anything else fails the test).
    fn status(code: StatusCode) -> Status {
        Status::from_c(code).unwrap_or_else(|| panic!("{code} is not an fmi2Status"))
    }

    type Record = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );

    /// The FMU calls the logger with the format "%s" and one string argument, which on the
    /// x86-64 and AArch64 ABIs arrives as this sixth fixed argument.
    unsafe extern "C" fn record(
        env: *mut c_void,
        _instance: *const c_char,
        status: c_int,
        category: *const c_char,
        _format: *const c_char,
        message: *const c_char,
    ) {
        // SAFETY: env is the &Log given at instantiation; the strings are the FMU's.
        unsafe {
            let log = &*(env as *const Log);
            log.lock().unwrap().push((
                status,
                CStr::from_ptr(category).to_string_lossy().into_owned(),
                CStr::from_ptr(message).to_string_lossy().into_owned(),
            ));
        }
    }

    pub fn instantiate(log: &Log, guid: &CStr) -> Component {
        let functions = CallbackFunctions {
            // SAFETY: called with exactly these six arguments (see `record`).
            logger: Some(unsafe { std::mem::transmute::<Record, CallbackLogger>(record) }),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: log as *const Log as *mut c_void,
        };
        // SAFETY: valid strings and functions; `log` outlives the instance in every test.
        unsafe {
            super::abi::fmi2Instantiate(
                c"p".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &functions,
                FMI2_FALSE,
                FMI2_TRUE,
            )
        }
    }

    pub fn set_integer(c: Component, vr: u32, v: i32) -> Status {
        // SAFETY: valid pointers for one element.
        unsafe { status(super::abi::fmi2SetInteger(c, &vr, 1, &v)) }
    }
    pub fn set_boolean(c: Component, vr: u32, v: bool) -> Status {
        let v = if v { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: valid pointers for one element.
        unsafe { status(super::abi::fmi2SetBoolean(c, &vr, 1, &v)) }
    }
    pub fn get_boolean(c: Component, vr: u32) -> (Status, Boolean) {
        let mut v = -1;
        // SAFETY: valid pointers for one element.
        let s = unsafe { status(super::abi::fmi2GetBoolean(c, &vr, 1, &mut v)) };
        (s, v)
    }
    pub fn set_string(c: Component, vr: u32, v: &CStr) -> Status {
        let p = v.as_ptr();
        // SAFETY: valid pointers for one element.
        unsafe { status(super::abi::fmi2SetString(c, &vr, 1, &p)) }
    }
    pub fn get_string(c: Component, vr: u32) -> (Status, String) {
        let mut p: FmiString = std::ptr::null();
        // SAFETY: valid pointers; the string is valid until the next call.
        unsafe {
            let s = status(super::abi::fmi2GetString(c, &vr, 1, &mut p));
            let text = if p.is_null() {
                String::new()
            } else {
                CStr::from_ptr(p).to_string_lossy().into_owned()
            };
            (s, text)
        }
    }
    pub fn get_real(c: Component, vr: u32) -> (Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: valid pointers for one element.
        let s = unsafe { status(super::abi::fmi2GetReal(c, &vr, 1, &mut v)) };
        (s, v)
    }
    pub fn initialize(c: Component) {
        // SAFETY: c is live.
        unsafe {
            assert_eq!(
                status(super::abi::fmi2SetupExperiment(
                    c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0
                )),
                Status::Ok
            );
            assert_eq!(
                status(super::abi::fmi2EnterInitializationMode(c)),
                Status::Ok
            );
            assert_eq!(
                status(super::abi::fmi2ExitInitializationMode(c)),
                Status::Ok
            );
        }
    }
    pub fn do_step(c: Component, t: f64, h: f64) -> Status {
        // SAFETY: c is live.
        unsafe { status(super::abi::fmi2DoStep(c, t, h, FMI2_TRUE)) }
    }
    pub fn terminated(c: Component) -> (Status, Boolean) {
        let mut v = -1;
        // SAFETY: c is live, v writable.
        let s = unsafe { status(super::abi::fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut v)) };
        (s, v)
    }
    pub fn last_time(c: Component) -> (Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: c is live, v writable.
        let s = unsafe {
            status(super::abi::fmi2GetRealStatus(
                c,
                FMI2_LAST_SUCCESSFUL_TIME,
                &mut v,
            ))
        };
        (s, v)
    }
    pub fn serialize(c: Component) -> Vec<Byte> {
        let mut st: FmuState = std::ptr::null_mut();
        let mut n = 0;
        // SAFETY: c is live, out-pointers valid.
        unsafe {
            assert_eq!(status(super::abi::fmi2GetFMUstate(c, &mut st)), Status::Ok);
            assert_eq!(
                status(super::abi::fmi2SerializedFMUstateSize(c, st, &mut n)),
                Status::Ok
            );
            let mut bytes = vec![0; n];
            assert_eq!(
                status(super::abi::fmi2SerializeFMUstate(
                    c,
                    st,
                    bytes.as_mut_ptr(),
                    n
                )),
                Status::Ok
            );
            assert_eq!(status(super::abi::fmi2FreeFMUstate(c, &mut st)), Status::Ok);
            bytes
        }
    }
    pub fn deserialize_and_set(c: Component, bytes: &[Byte]) -> Status {
        let mut st: FmuState = std::ptr::null_mut();
        // SAFETY: c is live, bytes valid.
        unsafe {
            let s = status(super::abi::fmi2DeSerializeFMUstate(
                c,
                bytes.as_ptr(),
                bytes.len(),
                &mut st,
            ));
            if s != Status::Ok {
                return s;
            }
            let s = status(super::abi::fmi2SetFMUstate(c, st));
            assert_eq!(status(super::abi::fmi2FreeFMUstate(c, &mut st)), Status::Ok);
            s
        }
    }
    pub fn reset(c: Component) -> Status {
        // SAFETY: c is live.
        unsafe { status(super::abi::fmi2Reset(c)) }
    }
    pub fn set_debug_logging(c: Component, on: bool, categories: &[&CStr]) -> Status {
        let ptrs: Vec<FmiString> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: c is live, the pointers valid.
        unsafe {
            status(super::abi::fmi2SetDebugLogging(
                c,
                on as Boolean,
                ptrs.len(),
                ptrs.as_ptr(),
            ))
        }
    }
    pub fn free(c: Component) {
        // SAFETY: c is live and not used afterwards.
        unsafe { super::abi::fmi2FreeInstance(c) }
    }
}

use importer::*;

#[test]
#[allow(unsafe_code)]
fn the_macro_exports_the_standard_strings() {
    // SAFETY: static strings.
    unsafe {
        assert_eq!(CStr::from_ptr(abi::fmi2GetVersion()), c"2.0");
        assert_eq!(CStr::from_ptr(abi::fmi2GetTypesPlatform()), c"default");
    }
}

#[test]
fn a_wrong_guid_is_refused_naming_the_model() {
    let log = Log::default();
    let c = instantiate(&log, c"{other}");
    assert!(c.is_null());
    let log = log.into_inner().unwrap();
    let (status, category, text) = log.last().unwrap();
    assert_eq!(
        (*status, category.as_str()),
        (Status::Error as c_int, "logStatusError")
    );
    assert!(
        text.starts_with("fmi2Instantiate: fmuGUID = \"{other}\"") && text.contains("Probe"),
        "{text}"
    );
}

#[test]
fn a_warning_is_returned_and_logged_and_the_value_still_set() {
    let log = Log::default();
    let c = instantiate(&log, c"{probe}");
    initialize(c);
    assert_eq!(set_integer(c, 0, -3), Status::Warning);
    assert!(log
        .lock()
        .unwrap()
        .iter()
        .any(|(s, cat, text)| *s == Status::Warning as c_int
            && cat == "logStatusWarning"
            && text == "fmi2SetInteger: n = -3 is negative, 0 is used"));
    assert_eq!(
        set_integer(c, 0, 2),
        Status::Ok,
        "the next call is OK again"
    );
    assert_eq!(
        do_step(c, 0.0, 0.5),
        Status::Ok,
        "a warning keeps the phase"
    );
    assert_eq!(get_real(c, 1), (Status::Ok, 2.0));
    free(c);
}

#[test]
fn booleans_strings_and_model_log_categories() {
    let log = Log::default();
    let c = instantiate(&log, c"{probe}");
    assert_eq!(set_boolean(c, 5, true), Status::Ok);
    assert_eq!(set_string(c, 4, c"left lane"), Status::Ok);
    initialize(c);
    assert_eq!(get_boolean(c, 5), (Status::Ok, FMI2_TRUE));
    assert_eq!(get_string(c, 4), (Status::Ok, "left lane".into()));
    assert_eq!(
        set_debug_logging(c, false, &[c"logProbe"]),
        Status::Ok,
        "a model category is known by name"
    );
    assert_eq!(set_debug_logging(c, false, &[c"logAll"]), Status::Ok);
    assert_eq!(do_step(c, 0.0, 0.25), Status::Ok);
    assert!(!log
        .lock()
        .unwrap()
        .iter()
        .any(|(_, cat, _)| cat == "logProbe"));
    assert_eq!(set_debug_logging(c, true, &[c"logProbe"]), Status::Ok);
    assert_eq!(do_step(c, 0.25, 0.25), Status::Ok);
    assert!(log
        .lock()
        .unwrap()
        .iter()
        .any(|(_, cat, text)| cat == "logProbe" && text == "step 2 from 0.25 s over 0.25 s"));
    assert_eq!(set_debug_logging(c, true, &[c"logNope"]), Status::Error);
    free(c);
}

#[test]
fn status_queries_states_and_reset() {
    let log = Log::default();
    let c = instantiate(&log, c"{probe}");
    initialize(c);
    assert_eq!(set_integer(c, 0, 4), Status::Ok);
    assert_eq!(do_step(c, 0.0, 0.5), Status::Ok);
    let saved = serialize(c);
    for t in [0.5, 1.0] {
        assert_eq!(do_step(c, t, 0.5), Status::Ok);
    }
    assert_eq!(terminated(c), (Status::Ok, FMI2_TRUE), "3 steps");
    assert_eq!(last_time(c), (Status::Ok, 1.5));
    assert_eq!(get_real(c, 1), (Status::Ok, 12.0));
    assert_eq!(deserialize_and_set(c, &saved), Status::Ok);
    assert_eq!(
        last_time(c),
        (Status::Ok, 0.5),
        "the time comes with the state"
    );
    assert_eq!(terminated(c), (Status::Ok, FMI2_FALSE));
    assert_eq!(get_real(c, 1), (Status::Ok, 4.0));
    let mut other = saved.clone();
    other[0] = b'X' as Byte;
    assert_eq!(deserialize_and_set(c, &other), Status::Error);
    assert!(log
        .lock()
        .unwrap()
        .iter()
        .any(|(_, _, text)| text.contains("not a Probe FMU state")));
    assert_eq!(reset(c), Status::Ok);
    initialize(c);
    assert_eq!(get_real(c, 1), (Status::Ok, 0.0));
    assert_eq!(last_time(c), (Status::Ok, 0.0));
    free(c);
}
