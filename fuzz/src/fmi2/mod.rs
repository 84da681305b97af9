//! A generic FMI 2.0 Co-Simulation importer for fuzzing an FMU linked in-process.
//!
//! An FMU target provides its [`Functions`] (its 34 functions, `fmi2::import_functions!`)
//! and a [`Spec`] (GUID, variables, log categories, and the parameters the driver pins to cheap
//! values so that every input runs in milliseconds). [`run_program`] then interprets the
//! fuzzer's bytes as a random call sequence and checks the oracle:
//!
//! - no crash, no panic inside the FMU (it would return fmi2Fatal: that is a failure here; the
//!   libFuzzer panic hook also aborts on a caught panic);
//! - every fmi2Error/fmi2Warning is answered by a logger call with that status and the error
//!   (warning) category, naming the function, while that category is switched on; fmi2OK logs
//!   no error;
//! - fmi2Discard comes back only from fmi2Get*Status (a status kind the FMU cannot give),
//!   with its reason logged; fmi2Pending never (no asynchronous steps);
//! - after fmi2Reset, a short legal run gives bit for bit the outputs of a fresh instance.
//!
//! Work is bounded: pinned parameters (mesh size, lengths, speed, dt) keep a crossing short,
//! steps that would simulate are capped to a per-input budget of model time, and a program
//! stops after [`MAX_CALLS`] calls.

use crate::Input;
pub use fmi2::description::{BaseType, Causality};
use fmi2::ffi::{Component, FmiString, Status, StatusCode, ValueReference};
use std::cell::RefCell;
use std::ffi::{c_int, c_void, CStr, CString};

/// Calls per program.
pub const MAX_CALLS: usize = 48;

/// The 34 functions of one FMU (the layer's table, `fmi2::import::Functions`), filled by
/// `fmi2::import_functions!` from the FMU's functions linked into this binary.
pub use ::fmi2::import::Functions;

/// One variable of the model description.
#[derive(Clone, Debug)]
pub struct Var {
    pub vr: ValueReference,
    pub name: &'static str,
    pub ty: BaseType,
    pub causality: Causality,
    /// The start value (Real and Integer parameters/inputs; 0 otherwise): random values are
    /// drawn around it.
    pub start: f64,
}

/// A parameter the driver pins: set to `value` after every fmi2Instantiate / fmi2Reset, and a
/// fuzzed value inside `valid` is moved into `cheap` (outside `valid` it passes unchanged, so
/// the FMU's range errors are still exercised).
#[derive(Clone, Copy, Debug)]
pub struct Pin {
    pub vr: ValueReference,
    pub value: f64,
    pub cheap: (f64, f64),
    pub valid: (f64, f64),
}

/// What the driver knows about one FMU.
pub struct Spec {
    pub guid: CString,
    pub variables: Vec<Var>,
    pub pins: Vec<Pin>,
    /// String parameters set after every fmi2Instantiate / fmi2Reset (fuzzed values still
    /// reach them).
    pub string_pins: Vec<(ValueReference, CString)>,
    /// Log category names (modelDescription `<LogCategories>`).
    pub categories: Vec<&'static str>,
    /// The categories of fmi2Error and fmi2Warning messages, and the one that switches on all.
    pub error_category: &'static str,
    pub warning_category: &'static str,
    pub all_category: Option<&'static str>,
    /// Interesting String values (per FMU: its keywords, a valid file, bad ones).
    pub strings: Vec<CString>,
    /// `fmuResourceLocation` values to try (`None` = NULL).
    pub resource_locations: Vec<Option<CString>>,
    /// Model time one input may simulate in total, s.
    pub time_budget: f64,
    /// The reference run after fmi2Reset: step size and number of steps.
    pub reference_step: f64,
    pub reference_steps: usize,
    /// Whether a String value may be sent (e.g. no arbitrary file paths: "file:/dev/zero").
    pub string_allowed: fn(&str) -> bool,
}

impl Spec {
    fn of(&self, ty: BaseType) -> Vec<&Var> {
        self.variables.iter().filter(|v| v.ty == ty).collect()
    }
    fn pin(&self, vr: ValueReference) -> Option<&Pin> {
        self.pins.iter().find(|p| p.vr == vr)
    }
}

// ------------------------------------------------------------------------------ logger

/// One logger call.
#[derive(Clone, Debug)]
pub struct Entry {
    pub status: c_int,
    pub category: String,
    pub message: String,
}

thread_local! {
    static LOG: RefCell<Vec<Entry>> = const { RefCell::new(Vec::new()) };
}

/// The `componentEnvironment` the driver passes; the logger checks it comes back.
static ENVIRONMENT: u8 = 0;

fn environment() -> *mut c_void {
    &ENVIRONMENT as *const u8 as *mut c_void
}

/// # Safety
/// Called by the FMU with NUL-terminated strings; a `"%s"` format has one string argument.
unsafe extern "C" fn logger(
    env: *mut c_void,
    instance_name: FmiString,
    status: c_int,
    category: FmiString,
    message: FmiString,
    mut args: ...
) {
    assert_eq!(
        env,
        environment(),
        "logger: componentEnvironment not passed back"
    );
    let text = |p: FmiString| -> String {
        assert!(!p.is_null(), "logger got a NULL string");
        // SAFETY: the FMU passes NUL-terminated strings.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    };
    let _ = text(instance_name);
    let format = text(message);
    let message = if format == "%s" {
        // SAFETY: format "%s" takes one string argument.
        text(unsafe { args.next_arg::<FmiString>() })
    } else {
        assert!(
            !format.contains('%'),
            "logger: message with a format directive other than \"%s\": {format}"
        );
        format
    };
    let entry = Entry {
        status,
        category: text(category),
        message,
    };
    LOG.with(|l| l.borrow_mut().push(entry));
}

fn log_len() -> usize {
    LOG.with(|l| l.borrow().len())
}

fn log_since(mark: usize) -> Vec<Entry> {
    LOG.with(|l| l.borrow()[mark..].to_vec())
}

/// Forgets the logged messages (a target reusing one [`Session`] calls it per input).
pub fn clear_log() {
    LOG.with(|l| l.borrow_mut().clear());
}

mod driver;
mod reference;

use driver::*;
use reference::*;

/// Interprets `data` as a random program on one instance and checks the oracle (module doc).
pub fn run_program(api: &Functions, spec: &Spec, data: &[u8]) {
    clear_log();
    let reference = fresh_reference(api, spec);
    let mut input = Input::new(data);
    // SAFETY: the standard strings are static NUL-terminated strings.
    unsafe {
        assert_eq!(CStr::from_ptr((api.get_version)()).to_bytes(), b"2.0");
        let _ = CStr::from_ptr((api.get_types_platform)()).to_bytes();
    }
    if input.u8() % 8 == 0 {
        bad_instantiate(api, spec, &mut input);
    }
    let resources = input.pick(&spec.resource_locations).clone();
    let logging_on = input.u8() % 4 == 0;
    let mark = log_len();
    let c = instantiate(api, spec, resources.as_ref(), logging_on);
    assert!(
        !c.is_null(),
        "fmi2Instantiate failed: {:?}",
        log_since(mark)
    );
    let mut d = Driver {
        api,
        spec,
        c,
        logging: Logging {
            on: spec
                .categories
                .iter()
                .map(|n| {
                    logging_on
                        || *n == spec.error_category
                        || *n == spec.warning_category
                        || n.contains("Fatal")
                })
                .collect(),
        },
        t: 0.0,
        budget: spec.time_budget,
        states: Vec::new(),
        freed: Vec::new(),
        serialized: Vec::new(),
        calls: 0,
    };
    d.apply_pins();
    while !input.is_empty() && d.calls < MAX_CALLS {
        d.step(&mut input);
    }
    // Reset, then a legal run must equal a fresh instance's.
    if d.call("fmi2Reset", |api, c| unsafe { (api.reset)(c) }) == Status::Ok {
        let bits = reference_run(api, spec, c);
        assert!(
            bits == reference,
            "after fmi2Reset the run differs from a fresh instance's"
        );
    }
    // The instance frees the states not freed by the importer.
    // SAFETY: instantiated above, not used afterwards.
    unsafe { (api.free_instance)(c) };
    if input.u8() % 2 == 0 {
        // A NULL instance is an error for every function taking one, with nowhere to log.
        // SAFETY: NULL is allowed.
        unsafe {
            assert_eq!(
                (api.reset)(std::ptr::null_mut()),
                Status::Error as StatusCode
            );
            (api.free_instance)(std::ptr::null_mut());
        }
    }
}

/// One instance under the oracle, for targets that drive their own call sequence (pins are
/// applied; freed on drop).
pub struct Session<'a> {
    d: Driver<'a>,
}

impl<'a> Session<'a> {
    pub fn open(api: &'a Functions, spec: &'a Spec) -> Session<'a> {
        clear_log();
        let c = instantiate(api, spec, None, false);
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", log_since(0));
        let mut d = Driver {
            api,
            spec,
            c,
            logging: Logging {
                on: spec
                    .categories
                    .iter()
                    .map(|n| *n == spec.error_category || *n == spec.warning_category)
                    .collect(),
            },
            t: 0.0,
            budget: spec.time_budget,
            states: Vec::new(),
            freed: Vec::new(),
            serialized: Vec::new(),
            calls: 0,
        };
        d.apply_pins();
        Session { d }
    }

    /// One call, checked by the oracle (module doc).
    pub fn call(
        &mut self,
        function: &str,
        f: impl FnOnce(&Functions, Component) -> StatusCode,
    ) -> Status {
        self.d.call(function, f)
    }

    /// The FMU's time by fmi2GetRealStatus(fmi2LastSuccessfulTime), if it answers.
    pub fn time(&mut self) -> Option<f64> {
        self.d.t = f64::NAN;
        self.d.refresh_time();
        Some(self.d.t).filter(|t| !t.is_nan())
    }
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        // SAFETY: instantiated by `open`, not used afterwards.
        unsafe { (self.d.api.free_instance)(self.d.c) };
    }
}
