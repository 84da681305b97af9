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
use fmi2::ffi::{
    self, Boolean, Byte, CallbackFunctions, Component, FmiString, FmuState, Status, StatusCode,
    ValueReference, FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_TRUE,
};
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

// ------------------------------------------------------------------------------ driver

/// Which log categories are on, mirroring fmi2SetDebugLogging (status categories start on).
struct Logging {
    on: Vec<bool>,
}

struct Driver<'a> {
    api: &'a Functions,
    spec: &'a Spec,
    c: Component,
    logging: Logging,
    /// The FMU's time as the driver last knew it.
    t: f64,
    /// Model time left to simulate in this input.
    budget: f64,
    states: Vec<FmuState>,
    freed: Vec<FmuState>,
    serialized: Vec<Vec<u8>>,
    calls: usize,
}

/// `TSD_FUZZ_TRACE=1`: print every call, its status and what it logged (for reproducers).
fn trace() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("TSD_FUZZ_TRACE").is_some())
}

fn status_name(s: Status) -> &'static str {
    s.name()
}

impl<'a> Driver<'a> {
    fn category_on(&self, name: &str) -> bool {
        let on = |n: &str| {
            self.spec
                .categories
                .iter()
                .position(|c| *c == n)
                .is_some_and(|i| self.logging.on[i])
        };
        on(name) || self.spec.all_category.is_some_and(on)
    }

    /// The oracle for one call's status and the messages logged during it.
    fn check(&mut self, function: &str, mark: usize, status: Status) -> Status {
        self.calls += 1;
        let logged = log_since(mark);
        if trace() {
            eprintln!("{function} -> {} {logged:?}", status_name(status));
        }
        let with = |st: Status, cat: &str| {
            logged.iter().any(|e| {
                e.status == st as c_int && e.category == cat && e.message.starts_with(function)
            })
        };
        match status {
            Status::Ok => {
                if let Some(e) = logged.iter().find(|e| e.status >= Status::Error as c_int) {
                    panic!("{function} returned fmi2OK but logged {e:?}");
                }
            }
            Status::Warning => {
                if self.category_on(self.spec.warning_category) {
                    assert!(
                        with(Status::Warning, self.spec.warning_category),
                        "{function} returned fmi2Warning without a logged reason: {logged:?}"
                    );
                }
            }
            Status::Error => {
                if self.category_on(self.spec.error_category) {
                    assert!(
                        with(Status::Error, self.spec.error_category),
                        "{function} returned fmi2Error without a logged reason: {logged:?}"
                    );
                }
            }
            // FMI 2.0 section 2.1.3: a status kind the slave cannot give is answered with
            // fmi2Discard (and its reason logged).
            Status::Discard if function.starts_with("fmi2Get") && function.ends_with("Status") => {
                if self.category_on("logStatusDiscard") {
                    assert!(
                        with(Status::Discard, "logStatusDiscard"),
                        "{function} returned fmi2Discard without a logged reason: {logged:?}"
                    );
                }
            }
            other => panic!(
                "{function} returned {} (log: {logged:?})",
                status_name(other)
            ),
        }
        status
    }

    /// Runs one call under the oracle; the code it returns must be an fmi2Status.
    fn call(
        &mut self,
        function: &str,
        f: impl FnOnce(&Functions, Component) -> StatusCode,
    ) -> Status {
        let mark = log_len();
        let code = f(self.api, self.c);
        let status = Status::from_c(code)
            .unwrap_or_else(|| panic!("{function} returned {code}, not an fmi2Status"));
        self.check(function, mark, status)
    }

    fn vrs(&self, input: &mut Input, ty: BaseType) -> Vec<ValueReference> {
        let n = input.below(5);
        let vars = self.spec.of(ty);
        (0..n)
            .map(|_| match input.u8() % 8 {
                // any variable, unknown value references
                0 => input.u32() % (self.spec.variables.len() as u32 + 3),
                1 => input.u32(),
                _ if !vars.is_empty() => input.pick(&vars).vr,
                _ => input.u8() as u32,
            })
            .collect()
    }

    fn var(&self, vr: ValueReference) -> Option<&Var> {
        self.spec.variables.iter().find(|v| v.vr == vr)
    }

    fn real_value(&self, input: &mut Input, vr: ValueReference) -> f64 {
        let start = self.var(vr).map_or(1.0, |v| v.start);
        let v = input.real(start);
        match self.spec.pin(vr) {
            Some(p) if v >= p.valid.0 && v <= p.valid.1 => v.clamp(p.cheap.0, p.cheap.1),
            _ => v,
        }
    }

    fn integer_value(&self, input: &mut Input, vr: ValueReference) -> i32 {
        let start = self.var(vr).map_or(1.0, |v| v.start) as i32;
        let v = input.integer(start);
        match self.spec.pin(vr) {
            Some(p) if v as f64 >= p.valid.0 && v as f64 <= p.valid.1 => {
                (v as f64).clamp(p.cheap.0, p.cheap.1) as i32
            }
            _ => v,
        }
    }

    fn string_value(&self, input: &mut Input) -> Option<CString> {
        match input.u8() % 8 {
            0 => None,
            1 => {
                let raw: Vec<u8> = input
                    .bytes(12)
                    .iter()
                    .copied()
                    .filter(|&b| b != 0)
                    .collect();
                let ok = std::str::from_utf8(&raw).map_or(true, |s| (self.spec.string_allowed)(s));
                Some(CString::new(if ok { raw } else { b"x".to_vec() }).unwrap())
            }
            _ => Some(input.pick(&self.spec.strings).clone()),
        }
    }

    /// A pointer for `n` values: usually `buf`, sometimes NULL (an error when `n` > 0).
    fn ptr<T>(input: &mut Input, buf: &mut [T]) -> *mut T {
        if input.u8() % 16 == 0 {
            std::ptr::null_mut()
        } else {
            buf.as_mut_ptr()
        }
    }

    /// A state handle: an issued one, a freed one, NULL or a forged address (handles are only
    /// compared by the FMU, never dereferenced).
    fn state(&self, input: &mut Input) -> FmuState {
        match input.u8() % 8 {
            0 => std::ptr::null_mut(),
            1 => self.freed.last().copied().unwrap_or(std::ptr::null_mut()),
            2 => (input.u16() as usize * 8) as FmuState,
            3 => &ENVIRONMENT as *const u8 as FmuState,
            _ if !self.states.is_empty() => *input.pick(&self.states),
            _ => std::ptr::null_mut(),
        }
    }

    fn apply_pins(&mut self) {
        for p in self.spec.pins.clone() {
            let var = self.var(p.vr).expect("pinned variable exists").clone();
            let status = match var.ty {
                BaseType::Real => self.call("fmi2SetReal", |api, c| unsafe {
                    (api.set_real)(c, &p.vr, 1, &p.value)
                }),
                BaseType::Integer => {
                    let v = p.value as i32;
                    self.call("fmi2SetInteger", |api, c| unsafe {
                        (api.set_integer)(c, &p.vr, 1, &v)
                    })
                }
                _ => panic!("pins are Real or Integer"),
            };
            assert_eq!(status, Status::Ok, "pinning {} = {}", var.name, p.value);
        }
        for (vr, text) in &self.spec.string_pins {
            let p = text.as_ptr();
            let status = self.call("fmi2SetString", |api, c| unsafe {
                (api.set_string)(c, vr, 1, &p)
            });
            assert_eq!(status, Status::Ok, "pinning {vr} = {text:?}");
        }
    }

    fn set_debug_logging(&mut self, input: &mut Input) {
        let on = input.bool();
        let n = input.below(4);
        let mut names: Vec<Option<CString>> = (0..n)
            .map(|_| match input.u8() % 8 {
                0 => None,
                1 => Some(CString::new("logNothing").unwrap()),
                _ => Some(CString::new(*input.pick(&self.spec.categories)).unwrap()),
            })
            .collect();
        if input.u8() % 4 == 0 {
            names.clear();
        }
        let ptrs: Vec<FmiString> = names
            .iter()
            .map(|s| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()))
            .collect();
        let null_array = input.u8() % 16 == 0 && !ptrs.is_empty();
        // What the FMU switches if the call succeeds: every category when none are named,
        // else the named ones. A rejected call (a NULL array or name, an unknown name, the
        // fatal state) changes nothing (`fmi2::logger::Logger::set_debug_logging` validates
        // every name first), so its own error is logged under the categories as they were.
        let mut after = self.logging.on.clone();
        if names.is_empty() {
            after.iter_mut().for_each(|b| *b = on);
        }
        for name in names.iter().flatten() {
            if let Some(i) = self
                .spec
                .categories
                .iter()
                .position(|c| c.as_bytes() == name.as_bytes())
            {
                after[i] = on;
            }
        }
        let status = self.call("fmi2SetDebugLogging", |api, c| unsafe {
            (api.set_debug_logging)(
                c,
                if on { FMI2_TRUE } else { FMI2_FALSE },
                ptrs.len(),
                if null_array {
                    std::ptr::null()
                } else {
                    ptrs.as_ptr()
                },
            )
        });
        if status == Status::Ok {
            self.logging.on = after;
        }
    }

    fn do_step(&mut self, input: &mut Input) {
        let current = match input.u8() % 10 {
            0 => input.real(self.t),
            1 => self.t + 1e-10,
            2 => self.t + 1.0,
            _ => self.t,
        };
        let mut h = match input.u8() % 12 {
            0 => input.real(1e-3),
            1 => 0.0,
            2 => -1e-3,
            3 => f64::NAN,
            4 => 1e5 + 1.0,
            5 => 2.5e-4,
            6 => 0.01,
            _ => 1e-3,
        };
        // A step the FMU may accept simulates `h` of model time: cap it to the budget.
        if h > 0.0 && h <= 1e5 {
            if self.budget <= 0.0 {
                return;
            }
            h = h.min(self.budget);
            self.budget -= h;
        }
        let no_prior = input.bool() as Boolean;
        let status = self.call("fmi2DoStep", |api, c| unsafe {
            (api.do_step)(c, current, h, no_prior)
        });
        if status == Status::Ok {
            self.t = current + h;
        }
    }

    fn refresh_time(&mut self) {
        let mut t = f64::NAN;
        // SAFETY: a live instance and a valid out-pointer.
        let s = self.call("fmi2GetRealStatus", |api, c| unsafe {
            (api.get_real_status)(c, ffi::FMI2_LAST_SUCCESSFUL_TIME, &mut t)
        });
        if s == Status::Ok {
            self.t = t;
        }
    }

    fn deserialize(&mut self, input: &mut Input) {
        let mut bytes = match input.u8() % 4 {
            0 => input.bytes(64).to_vec(),
            _ if !self.serialized.is_empty() => input.pick(&self.serialized).clone(),
            _ => Vec::new(),
        };
        match input.u8() % 6 {
            0 if !bytes.is_empty() => {
                let n = input.below(bytes.len());
                bytes.truncate(n);
            }
            1 if !bytes.is_empty() => {
                let i = input.below(bytes.len());
                bytes[i] ^= 1 << (input.u8() % 8);
            }
            2 => bytes.push(input.u8()),
            _ => {}
        }
        let null_data = input.u8() % 16 == 0;
        let mut slot = if input.u8() % 4 == 0 {
            self.state(input)
        } else {
            std::ptr::null_mut()
        };
        let null_slot = input.u8() % 16 == 0;
        let status = self.call("fmi2DeSerializeFMUstate", |api, c| unsafe {
            (api.deserialize_fmu_state)(
                c,
                if null_data {
                    std::ptr::null()
                } else {
                    bytes.as_ptr() as *const Byte
                },
                bytes.len(),
                if null_slot {
                    std::ptr::null_mut()
                } else {
                    &mut slot
                },
            )
        });
        if status == Status::Ok && !self.states.contains(&slot) {
            self.states.push(slot);
        }
    }

    /// One random call.
    fn step(&mut self, input: &mut Input) {
        match input.u8() % 30 {
            0 => {
                let tol_def = input.bool() as Boolean;
                let tol = input.real(1e-6);
                let start = if input.bool() { 0.0 } else { input.real(1.0) };
                let stop_def = input.bool() as Boolean;
                let stop = start + input.real(1.0);
                let s = self.call("fmi2SetupExperiment", |api, c| unsafe {
                    (api.setup_experiment)(c, tol_def, tol, start, stop_def, stop)
                });
                if s == Status::Ok {
                    self.t = start;
                }
            }
            1 => {
                self.call("fmi2EnterInitializationMode", |api, c| unsafe {
                    (api.enter_initialization_mode)(c)
                });
            }
            2 | 3 => {
                self.call("fmi2ExitInitializationMode", |api, c| unsafe {
                    (api.exit_initialization_mode)(c)
                });
            }
            4 => {
                self.call("fmi2Terminate", |api, c| unsafe { (api.terminate)(c) });
            }
            5 => {
                if self.call("fmi2Reset", |api, c| unsafe { (api.reset)(c) }) == Status::Ok {
                    self.t = 0.0;
                    self.apply_pins();
                }
            }
            6 | 7 => {
                let vr = self.vrs(input, BaseType::Real);
                let mut v = vec![0.0; vr.len()];
                let (pv, pr) = (Self::ptr(input, &mut v), vr.as_ptr());
                let s = self.call("fmi2GetReal", |api, c| unsafe {
                    (api.get_real)(c, pr, vr.len(), pv)
                });
                if s == Status::Ok {
                    // Outputs and parameters read back are numbers an importer can use.
                    for (r, x) in vr.iter().zip(&v) {
                        assert!(!x.is_nan(), "fmi2GetReal({r}) = NaN");
                    }
                }
            }
            8 => {
                let vr = self.vrs(input, BaseType::Integer);
                let mut v = vec![0; vr.len()];
                let pv = Self::ptr(input, &mut v);
                self.call("fmi2GetInteger", |api, c| unsafe {
                    (api.get_integer)(c, vr.as_ptr(), vr.len(), pv)
                });
            }
            9 => {
                let vr = self.vrs(input, BaseType::Boolean);
                let mut v = vec![0; vr.len()];
                let pv = Self::ptr(input, &mut v);
                self.call("fmi2GetBoolean", |api, c| unsafe {
                    (api.get_boolean)(c, vr.as_ptr(), vr.len(), pv)
                });
            }
            10 => {
                let vr = self.vrs(input, BaseType::String);
                let mut v: Vec<FmiString> = vec![std::ptr::null(); vr.len()];
                let pv = Self::ptr(input, &mut v);
                let s = self.call("fmi2GetString", |api, c| unsafe {
                    (api.get_string)(c, vr.as_ptr(), vr.len(), pv)
                });
                if s == Status::Ok {
                    for p in &v {
                        assert!(!p.is_null(), "fmi2GetString gave a NULL string");
                        // SAFETY: valid until the next call on the instance.
                        let _ = unsafe { CStr::from_ptr(*p) }.to_bytes().len();
                    }
                }
            }
            11..=13 => {
                let vr = self.vrs(input, BaseType::Real);
                let mut v: Vec<f64> = vr.iter().map(|&r| self.real_value(input, r)).collect();
                let pv = Self::ptr(input, &mut v);
                self.call("fmi2SetReal", |api, c| unsafe {
                    (api.set_real)(c, vr.as_ptr(), vr.len(), pv)
                });
            }
            14 => {
                let vr = self.vrs(input, BaseType::Integer);
                let mut v: Vec<i32> = vr.iter().map(|&r| self.integer_value(input, r)).collect();
                let pv = Self::ptr(input, &mut v);
                self.call("fmi2SetInteger", |api, c| unsafe {
                    (api.set_integer)(c, vr.as_ptr(), vr.len(), pv)
                });
            }
            15 => {
                let vr = self.vrs(input, BaseType::Boolean);
                let mut v: Vec<Boolean> = vr.iter().map(|_| input.u8() as Boolean % 3).collect();
                let pv = Self::ptr(input, &mut v);
                self.call("fmi2SetBoolean", |api, c| unsafe {
                    (api.set_boolean)(c, vr.as_ptr(), vr.len(), pv)
                });
            }
            16 => {
                let vr = self.vrs(input, BaseType::String);
                let texts: Vec<Option<CString>> =
                    vr.iter().map(|_| self.string_value(input)).collect();
                let mut v: Vec<FmiString> = texts
                    .iter()
                    .map(|s| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()))
                    .collect();
                let pv = Self::ptr(input, &mut v);
                self.call("fmi2SetString", |api, c| unsafe {
                    (api.set_string)(c, vr.as_ptr(), vr.len(), pv)
                });
            }
            17 | 18 => self.do_step(input),
            19 => {
                let mut slot = if input.u8() % 4 == 0 {
                    self.state(input)
                } else {
                    std::ptr::null_mut()
                };
                let null = input.u8() % 16 == 0;
                let s = self.call("fmi2GetFMUstate", |api, c| unsafe {
                    (api.get_fmu_state)(
                        c,
                        if null {
                            std::ptr::null_mut()
                        } else {
                            &mut slot
                        },
                    )
                });
                if s == Status::Ok && !self.states.contains(&slot) {
                    self.states.push(slot);
                }
            }
            20 => {
                let st = self.state(input);
                if self.call("fmi2SetFMUstate", |api, c| unsafe {
                    (api.set_fmu_state)(c, st)
                }) == Status::Ok
                {
                    self.refresh_time();
                }
            }
            21 => {
                let mut slot = self.state(input);
                let before = slot;
                let null = input.u8() % 16 == 0;
                let s = self.call("fmi2FreeFMUstate", |api, c| unsafe {
                    (api.free_fmu_state)(
                        c,
                        if null {
                            std::ptr::null_mut()
                        } else {
                            &mut slot
                        },
                    )
                });
                if s == Status::Ok && !null && !before.is_null() {
                    assert!(slot.is_null(), "fmi2FreeFMUstate did not clear *FMUstate");
                    self.states.retain(|h| *h != before);
                    self.freed.push(before);
                }
            }
            22 => {
                let st = self.state(input);
                let mut size = 0usize;
                let null = input.u8() % 16 == 0;
                let s = self.call("fmi2SerializedFMUstateSize", |api, c| unsafe {
                    (api.serialized_fmu_state_size)(
                        c,
                        st,
                        if null {
                            std::ptr::null_mut()
                        } else {
                            &mut size
                        },
                    )
                });
                if s == Status::Ok && !null {
                    let wrong = input.u8() % 8 == 0;
                    let n = if wrong {
                        size.wrapping_add(input.u8() as usize)
                            .wrapping_sub(128)
                            .min(1 << 20)
                    } else {
                        size
                    };
                    let mut buf = vec![0u8; n];
                    let null_buf = input.u8() % 16 == 0;
                    let s = self.call("fmi2SerializeFMUstate", |api, c| unsafe {
                        (api.serialize_fmu_state)(
                            c,
                            st,
                            if null_buf {
                                std::ptr::null_mut()
                            } else {
                                buf.as_mut_ptr() as *mut Byte
                            },
                            n,
                        )
                    });
                    if s == Status::Ok && self.serialized.len() < 4 {
                        self.serialized.push(buf);
                    }
                }
            }
            23 => self.deserialize(input),
            24 => {
                let kind = input.integer(2);
                let mut v = 0.0;
                let null = input.u8() % 16 == 0;
                self.call("fmi2GetRealStatus", |api, c| unsafe {
                    (api.get_real_status)(c, kind, if null { std::ptr::null_mut() } else { &mut v })
                });
            }
            25 => {
                let kind = input.integer(3);
                let mut v = 0;
                let null = input.u8() % 16 == 0;
                let s = self.call("fmi2GetBooleanStatus", |api, c| unsafe {
                    (api.get_boolean_status)(
                        c,
                        kind,
                        if null { std::ptr::null_mut() } else { &mut v },
                    )
                });
                if s == Status::Ok {
                    assert!(
                        v == FMI2_TRUE || v == FMI2_FALSE,
                        "fmi2GetBooleanStatus = {v}"
                    );
                }
            }
            26 => {
                let kind = input.integer(0);
                let (mut i, mut s, mut st) = (0, 0, std::ptr::null());
                match input.u8() % 3 {
                    0 => self.call("fmi2GetStatus", |api, c| unsafe {
                        (api.get_status)(c, kind, &mut i)
                    }),
                    1 => self.call("fmi2GetIntegerStatus", |api, c| unsafe {
                        (api.get_integer_status)(c, kind, &mut s)
                    }),
                    _ => self.call("fmi2GetStringStatus", |api, c| unsafe {
                        (api.get_string_status)(c, kind, &mut st)
                    }),
                };
            }
            27 => self.set_debug_logging(input),
            28 => {
                let vr = self.vrs(input, BaseType::Real);
                let mut v = vec![0.0; vr.len()];
                let order = vec![1; vr.len()];
                match input.u8() % 4 {
                    0 => self.call("fmi2GetDirectionalDerivative", |api, c| unsafe {
                        (api.get_directional_derivative)(
                            c,
                            vr.as_ptr(),
                            vr.len(),
                            vr.as_ptr(),
                            vr.len(),
                            v.as_ptr(),
                            v.as_mut_ptr(),
                        )
                    }),
                    1 => self.call("fmi2SetRealInputDerivatives", |api, c| unsafe {
                        (api.set_real_input_derivatives)(
                            c,
                            vr.as_ptr(),
                            vr.len(),
                            order.as_ptr(),
                            v.as_ptr(),
                        )
                    }),
                    2 => self.call("fmi2GetRealOutputDerivatives", |api, c| unsafe {
                        (api.get_real_output_derivatives)(
                            c,
                            vr.as_ptr(),
                            vr.len(),
                            order.as_ptr(),
                            v.as_mut_ptr(),
                        )
                    }),
                    _ => self.call("fmi2CancelStep", |api, c| unsafe { (api.cancel_step)(c) }),
                };
            }
            _ => {
                // A legal prefix, so that programs reach stepping often.
                self.call("fmi2EnterInitializationMode", |api, c| unsafe {
                    (api.enter_initialization_mode)(c)
                });
                self.call("fmi2ExitInitializationMode", |api, c| unsafe {
                    (api.exit_initialization_mode)(c)
                });
            }
        }
    }
}

/// The values a short legal run produces: every Real/Integer output after each step, and
/// every parameter read back at the end (bits, so NaN compares).
fn reference_run(api: &Functions, spec: &Spec, c: Component) -> Vec<u64> {
    let mut d = Driver {
        api,
        spec,
        c,
        logging: Logging {
            on: vec![true; spec.categories.len()],
        },
        t: 0.0,
        budget: f64::INFINITY,
        states: Vec::new(),
        freed: Vec::new(),
        serialized: Vec::new(),
        calls: 0,
    };
    d.apply_pins();
    let ok = |s: Status, what: &str| assert_eq!(s, Status::Ok, "reference run: {what}");
    ok(
        d.call("fmi2SetupExperiment", |a, c| unsafe {
            (a.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0)
        }),
        "setup",
    );
    ok(
        d.call("fmi2EnterInitializationMode", |a, c| unsafe {
            (a.enter_initialization_mode)(c)
        }),
        "enter",
    );
    ok(
        d.call("fmi2ExitInitializationMode", |a, c| unsafe {
            (a.exit_initialization_mode)(c)
        }),
        "exit",
    );
    let pick = |ty: BaseType, causality: Causality| -> Vec<ValueReference> {
        spec.variables
            .iter()
            .filter(|v| v.ty == ty && v.causality == causality)
            .map(|v| v.vr)
            .collect()
    };
    let (real_out, int_out) = (
        pick(BaseType::Real, Causality::Output),
        pick(BaseType::Integer, Causality::Output),
    );
    let mut bits = Vec::new();
    let h = spec.reference_step;
    for k in 0..spec.reference_steps {
        let t = k as f64 * h;
        ok(
            d.call("fmi2DoStep", |a, c| unsafe {
                (a.do_step)(c, t, h, FMI2_TRUE)
            }),
            "step",
        );
        let mut r = vec![0.0; real_out.len()];
        let mut i = vec![0; int_out.len()];
        ok(
            d.call("fmi2GetReal", |a, c| unsafe {
                (a.get_real)(c, real_out.as_ptr(), r.len(), r.as_mut_ptr())
            }),
            "outputs",
        );
        ok(
            d.call("fmi2GetInteger", |a, c| unsafe {
                (a.get_integer)(c, int_out.as_ptr(), i.len(), i.as_mut_ptr())
            }),
            "outputs",
        );
        bits.extend(r.iter().map(|x| x.to_bits()));
        bits.extend(i.iter().map(|&x| x as u64));
    }
    let (real_par, int_par) = (
        pick(BaseType::Real, Causality::Parameter),
        pick(BaseType::Integer, Causality::Parameter),
    );
    let mut r = vec![0.0; real_par.len()];
    let mut i = vec![0; int_par.len()];
    ok(
        d.call("fmi2GetReal", |a, c| unsafe {
            (a.get_real)(c, real_par.as_ptr(), r.len(), r.as_mut_ptr())
        }),
        "parameters",
    );
    ok(
        d.call("fmi2GetInteger", |a, c| unsafe {
            (a.get_integer)(c, int_par.as_ptr(), i.len(), i.as_mut_ptr())
        }),
        "parameters",
    );
    bits.extend(r.iter().map(|x| x.to_bits()));
    bits.extend(i.iter().map(|&x| x as u64));
    bits
}

fn callbacks() -> CallbackFunctions {
    // SAFETY: the logger has the standard's signature; the variadic part is read as one
    // string for "%s", as the type documents.
    let logger: ffi::CallbackLogger = logger;
    CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: environment(),
    }
}

fn instantiate(
    api: &Functions,
    spec: &Spec,
    resources: Option<&CString>,
    logging_on: bool,
) -> Component {
    let functions = callbacks();
    let name = c"fuzz";
    // SAFETY: valid strings and callbacks that outlive the instance (they are static).
    unsafe {
        (api.instantiate)(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            spec.guid.as_ptr(),
            resources.map_or(std::ptr::null(), |r| r.as_ptr()),
            &functions,
            FMI2_FALSE,
            logging_on as Boolean,
        )
    }
}

/// Instantiate calls that must fail (NULL, with an error logged when a logger was given).
fn bad_instantiate(api: &Functions, spec: &Spec, input: &mut Input) {
    let functions = callbacks();
    let silent = CallbackFunctions {
        logger: None,
        ..functions
    };
    let guid = spec.guid.as_ptr();
    let x = c"x".as_ptr();
    let bad_type = *input.pick(&[0, 2, -1, c_int::MIN, c_int::MAX]);
    let mark = log_len();
    let (name, ty, g, f, logs): (FmiString, c_int, FmiString, *const CallbackFunctions, bool) =
        match input.u8() % 7 {
            0 => (std::ptr::null(), FMI2_CO_SIMULATION, guid, &functions, true),
            1 => (c"".as_ptr(), FMI2_CO_SIMULATION, guid, &functions, true),
            2 => (x, bad_type, guid, &functions, true),
            3 => (
                x,
                FMI2_CO_SIMULATION,
                c"{not-the-guid}".as_ptr(),
                &functions,
                true,
            ),
            4 => (x, FMI2_CO_SIMULATION, std::ptr::null(), &functions, true),
            5 => (x, FMI2_CO_SIMULATION, guid, std::ptr::null(), false),
            _ => (x, FMI2_CO_SIMULATION, c"{x}".as_ptr(), &silent, false),
        };
    // SAFETY: every pointer is NULL or valid.
    let c = unsafe { (api.instantiate)(name, ty, g, std::ptr::null(), f, FMI2_FALSE, FMI2_FALSE) };
    if !c.is_null() {
        // SAFETY: just instantiated.
        unsafe { (api.free_instance)(c) };
        panic!("fmi2Instantiate accepted bad arguments (type {ty})");
    }
    if logs {
        let logged = log_since(mark);
        assert!(
            logged
                .iter()
                .any(|e| e.status == Status::Error as c_int
                    && e.message.starts_with("fmi2Instantiate")),
            "fmi2Instantiate failed without a logged reason: {logged:?}"
        );
    }
}

/// The fresh instance's [`reference_run`] (computed once per process).
fn fresh_reference(api: &Functions, spec: &Spec) -> Vec<u64> {
    thread_local! {
        static FRESH: RefCell<Option<Vec<u64>>> = const { RefCell::new(None) };
    }
    FRESH.with(|f| {
        f.borrow_mut()
            .get_or_insert_with(|| {
                let c = instantiate(api, spec, None, false);
                assert!(!c.is_null(), "fresh instance");
                let bits = reference_run(api, spec, c);
                // SAFETY: instantiated above.
                unsafe { (api.free_instance)(c) };
                bits
            })
            .clone()
    })
}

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
