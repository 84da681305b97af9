//! The driver: one instance, the fuzzer's bytes turned into calls, each checked against the oracle.

use super::*;
use fmi2::ffi::{
    self, Boolean, Byte, Component, FmiString, FmuState, Status, StatusCode, ValueReference,
    FMI2_FALSE, FMI2_TRUE,
};
use std::ffi::{c_int, CStr, CString};

/// Which log categories are on, mirroring fmi2SetDebugLogging (status categories start on).
pub(super) struct Logging {
    pub(super) on: Vec<bool>,
}

pub(super) struct Driver<'a> {
    pub(super) api: &'a Functions,
    pub(super) spec: &'a Spec,
    pub(super) c: Component,
    pub(super) logging: Logging,
    /// The FMU's time as the driver last knew it.
    pub(super) t: f64,
    /// Model time left to simulate in this input.
    pub(super) budget: f64,
    pub(super) states: Vec<FmuState>,
    pub(super) freed: Vec<FmuState>,
    pub(super) serialized: Vec<Vec<u8>>,
    pub(super) calls: usize,
}

/// `TSD_FUZZ_TRACE=1`: print every call, its status and what it logged (for reproducers).
pub(super) fn trace() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("TSD_FUZZ_TRACE").is_some())
}

pub(super) fn status_name(s: Status) -> &'static str {
    s.name()
}

impl<'a> Driver<'a> {
    pub(super) fn category_on(&self, name: &str) -> bool {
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
    pub(super) fn check(&mut self, function: &str, mark: usize, status: Status) -> Status {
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
    pub(super) fn call(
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

    pub(super) fn vrs(&self, input: &mut Input, ty: BaseType) -> Vec<ValueReference> {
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

    pub(super) fn var(&self, vr: ValueReference) -> Option<&Var> {
        self.spec.variables.iter().find(|v| v.vr == vr)
    }

    pub(super) fn real_value(&self, input: &mut Input, vr: ValueReference) -> f64 {
        let start = self.var(vr).map_or(1.0, |v| v.start);
        let v = input.real(start);
        match self.spec.pin(vr) {
            Some(p) if v >= p.valid.0 && v <= p.valid.1 => v.clamp(p.cheap.0, p.cheap.1),
            _ => v,
        }
    }

    pub(super) fn integer_value(&self, input: &mut Input, vr: ValueReference) -> i32 {
        let start = self.var(vr).map_or(1.0, |v| v.start) as i32;
        let v = input.integer(start);
        match self.spec.pin(vr) {
            Some(p) if v as f64 >= p.valid.0 && v as f64 <= p.valid.1 => {
                (v as f64).clamp(p.cheap.0, p.cheap.1) as i32
            }
            _ => v,
        }
    }

    pub(super) fn string_value(&self, input: &mut Input) -> Option<CString> {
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
    pub(super) fn ptr<T>(input: &mut Input, buf: &mut [T]) -> *mut T {
        if input.u8() % 16 == 0 {
            std::ptr::null_mut()
        } else {
            buf.as_mut_ptr()
        }
    }

    /// A state handle: an issued one, a freed one, NULL or a forged address (handles are only
    /// compared by the FMU, never dereferenced).
    pub(super) fn state(&self, input: &mut Input) -> FmuState {
        match input.u8() % 8 {
            0 => std::ptr::null_mut(),
            1 => self.freed.last().copied().unwrap_or(std::ptr::null_mut()),
            2 => (input.u16() as usize * 8) as FmuState,
            3 => &ENVIRONMENT as *const u8 as FmuState,
            _ if !self.states.is_empty() => *input.pick(&self.states),
            _ => std::ptr::null_mut(),
        }
    }

    pub(super) fn apply_pins(&mut self) {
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

    pub(super) fn set_debug_logging(&mut self, input: &mut Input) {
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

    pub(super) fn do_step(&mut self, input: &mut Input) {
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

    pub(super) fn refresh_time(&mut self) {
        let mut t = f64::NAN;
        // SAFETY: a live instance and a valid out-pointer.
        let s = self.call("fmi2GetRealStatus", |api, c| unsafe {
            (api.get_real_status)(c, ffi::FMI2_LAST_SUCCESSFUL_TIME, &mut t)
        });
        if s == Status::Ok {
            self.t = t;
        }
    }

    pub(super) fn deserialize(&mut self, input: &mut Input) {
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
    pub(super) fn step(&mut self, input: &mut Input) {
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
