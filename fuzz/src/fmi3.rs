//! The FMI 3.0 twin of the [`crate::fmi2`] driver: the fuzzer's bytes as a random program of
//! fmi3* calls on one instance of an FMU linked in-process (its functions as
//! `fmi3::import::Functions`, [`fmi3::import_functions!`]), with the same FMU's [`Spec`] (its
//! variables, pins and strings) and the FMI 3.0 type of every value reference.
//!
//! Oracle:
//! - no crash, no panic inside the FMU (fmi3Fatal is a failure here);
//! - every status is fmi3OK, fmi3Warning or fmi3Error (these FMUs never discard);
//! - every fmi3Error is answered by a log message with that status, in `logStatusError`,
//!   naming the function (the driver never switches that category off);
//! - a legal run after fmi3Reset gives bit for bit the Float64 outputs of a fresh instance's.
//!
//! Work is bounded as in the FMI 2.0 driver (pins, a model-time budget, [`MAX_CALLS`]).

use crate::fmi2::Spec;
use crate::Input;
use fmi3::ffi::{
    FmuState, Instance, InstanceEnvironment, StatusCode, FMI3_ERROR, FMI3_OK, FMI3_WARNING,
};
use fmi3::import::Functions;
use fmi3::model::Type;
use std::cell::RefCell;
use std::ffi::{c_char, CStr, CString};

/// Calls per program.
pub const MAX_CALLS: usize = 48;

/// What the FMI 3.0 driver adds to a [`Spec`]: the instantiation token and every value
/// reference's FMI 3.0 type (including `time`).
pub struct Spec3 {
    pub token: CString,
    pub types: Vec<(u32, Type)>,
}

thread_local! {
    static LOG: RefCell<Vec<(StatusCode, String, String)>> = const { RefCell::new(Vec::new()) };
}

static ENVIRONMENT: u8 = 0;

fn environment() -> InstanceEnvironment {
    &ENVIRONMENT as *const u8 as InstanceEnvironment
}

unsafe extern "C" fn logger(
    env: InstanceEnvironment,
    status: StatusCode,
    category: *const c_char,
    message: *const c_char,
) {
    assert_eq!(
        env,
        environment(),
        "logMessage: instanceEnvironment not passed back"
    );
    let text = |p: *const c_char| {
        assert!(!p.is_null(), "logMessage got a NULL string");
        // SAFETY: the FMU passes NUL-terminated strings.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    };
    let entry = (status, text(category), text(message));
    LOG.with(|l| l.borrow_mut().push(entry));
}

fn log_len() -> usize {
    LOG.with(|l| l.borrow().len())
}

fn instantiate(api: &Functions, spec3: &Spec3) -> Instance {
    // SAFETY: valid strings; the environment and logger outlive the instance.
    let c = unsafe {
        (api.instantiate_co_simulation)(
            c"fuzz3".as_ptr(),
            spec3.token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            environment(),
            Some(logger),
            None,
        )
    };
    assert!(!c.is_null(), "fmi3InstantiateCoSimulation failed");
    c
}

/// Runs `f`, checks the status against the oracle and the log.
fn checked(function: &str, f: impl FnOnce() -> StatusCode) -> StatusCode {
    let mark = log_len();
    let s = f();
    assert!(
        [FMI3_OK, FMI3_WARNING, FMI3_ERROR].contains(&s),
        "{function} returned status {s}"
    );
    if s == FMI3_ERROR {
        let logged = LOG.with(|l| {
            l.borrow()[mark..].iter().any(|(st, cat, msg)| {
                *st == FMI3_ERROR && cat == "logStatusError" && msg.starts_with(function)
            })
        });
        assert!(logged, "{function}: fmi3Error without its log message");
    }
    s
}

fn pins(api: &Functions, c: Instance, spec: &Spec) {
    for p in &spec.pins {
        let ty = spec.variables.iter().find(|v| v.vr == p.vr).map(|v| v.ty);
        // SAFETY: live instance, one value.
        unsafe {
            match ty {
                Some(crate::fmi2::BaseType::Integer) => {
                    (api.set_int32)(c, &p.vr, 1, &(p.value as i32), 1);
                }
                _ => {
                    (api.set_float64)(c, &p.vr, 1, &p.value, 1);
                }
            }
        }
    }
    for (vr, s) in &spec.string_pins {
        let p = s.as_ptr();
        // SAFETY: live instance, one value.
        unsafe { (api.set_string)(c, vr, 1, &p, 1) };
    }
}

/// Float64 outputs after `steps` steps of `h` from a just-reset or new instance.
fn reference_run(api: &Functions, c: Instance, spec: &Spec, spec3: &Spec3) -> Vec<u64> {
    pins(api, c, spec);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(
            (api.enter_initialization_mode)(c, false, 0.0, 0.0, false, 0.0),
            FMI3_OK
        );
        assert_eq!((api.exit_initialization_mode)(c), FMI3_OK);
    }
    let (mut e, mut t, mut r, mut l) = (false, false, false, 0.0);
    for k in 0..spec.reference_steps {
        let at = k as f64 * spec.reference_step;
        // SAFETY: live instance, valid out-pointers.
        let s = unsafe {
            (api.do_step)(
                c,
                at,
                spec.reference_step,
                true,
                &mut e,
                &mut t,
                &mut r,
                &mut l,
            )
        };
        assert_eq!(s, FMI3_OK, "reference step {k}");
    }
    let vrs: Vec<u32> = spec3
        .types
        .iter()
        .filter(|(_, t)| *t == Type::Float64)
        .map(|(vr, _)| *vr)
        .filter(|vr| {
            spec.variables
                .iter()
                .any(|v| v.vr == *vr && v.causality == crate::fmi2::Causality::Output)
        })
        .collect();
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: live instance, arrays of the counts given.
    let s = unsafe { (api.get_float64)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
    assert_eq!(s, FMI3_OK);
    out.iter().map(|v| v.to_bits()).collect()
}

/// Interprets `data` as a random program on one FMI 3.0 instance (module doc).
pub fn run_program(api: &Functions, spec: &Spec, spec3: &Spec3, data: &[u8]) {
    LOG.with(|l| l.borrow_mut().clear());
    let mut input = Input::new(data);
    let c = instantiate(api, spec3);
    pins(api, c, spec);
    let all_vrs: Vec<u32> = spec3.types.iter().map(|(vr, _)| *vr).collect();
    let mut time = 0.0f64;
    let mut budget = spec.time_budget;
    let mut states: Vec<FmuState> = Vec::new();
    let mut last_bytes: Vec<u8> = Vec::new();
    for _ in 0..MAX_CALLS {
        if input.is_empty() {
            break;
        }
        let vr = if input.bool() {
            *input.pick(&all_vrs)
        } else {
            input.u32() % (all_vrs.len() as u32 + 2)
        };
        let ty = spec3.types.iter().find(|(v, _)| *v == vr).map(|(_, t)| *t);
        let start = spec
            .variables
            .iter()
            .find(|v| v.vr == vr)
            .map_or(0.0, |v| v.start);
        // SAFETY (every call below): `c` is live, every array holds the count given, every
        // out-pointer is valid.
        match input.below(14) {
            0 => {
                let stop = input.bool().then(|| input.real(1.0));
                checked("fmi3EnterInitializationMode", || unsafe {
                    (api.enter_initialization_mode)(
                        c,
                        input.bool(),
                        input.real(1e-6),
                        0.0,
                        stop.is_some(),
                        stop.unwrap_or(0.0),
                    )
                });
                time = 0.0;
            }
            1 => {
                checked("fmi3ExitInitializationMode", || unsafe {
                    (api.exit_initialization_mode)(c)
                });
            }
            2 => {
                let h = *input.pick(&[1e-3, 2e-3, 5e-3, 0.0, -1e-3, 1e-2]);
                let at = if input.below(8) == 0 {
                    time + 0.5
                } else {
                    time
                };
                if h > 0.0 && h > budget {
                    continue;
                }
                let (mut e, mut t, mut r, mut l) = (false, false, false, 0.0);
                let s = checked("fmi3DoStep", || unsafe {
                    (api.do_step)(c, at, h, true, &mut e, &mut t, &mut r, &mut l)
                });
                if s == FMI3_OK {
                    assert!(!e && !r, "event handling or early return requested");
                    assert_eq!(l, at + h, "lastSuccessfulTime");
                    time = l;
                    budget -= h;
                }
            }
            3 => {
                let n = input.below(3) + 1;
                let vrs = vec![vr; n];
                let n_values = if input.below(8) == 0 { n + 1 } else { n };
                match ty {
                    Some(Type::Int32) => {
                        let mut v = vec![0i32; n_values];
                        checked("fmi3GetInt32", || unsafe {
                            (api.get_int32)(c, vrs.as_ptr(), n, v.as_mut_ptr(), n_values)
                        });
                    }
                    Some(Type::UInt32) => {
                        let mut v = vec![0u32; n_values];
                        checked("fmi3GetUInt32", || unsafe {
                            (api.get_uint32)(c, vrs.as_ptr(), n, v.as_mut_ptr(), n_values)
                        });
                    }
                    Some(Type::String) => {
                        let mut v = vec![std::ptr::null(); n_values];
                        checked("fmi3GetString", || unsafe {
                            (api.get_string)(c, vrs.as_ptr(), n, v.as_mut_ptr(), n_values)
                        });
                    }
                    _ => {
                        let mut v = vec![0.0; n_values];
                        checked("fmi3GetFloat64", || unsafe {
                            (api.get_float64)(c, vrs.as_ptr(), n, v.as_mut_ptr(), n_values)
                        });
                    }
                }
            }
            4 => {
                let pinned = spec.pins.iter().find(|p| p.vr == vr);
                match ty {
                    Some(Type::Int32) => {
                        let mut v = input.integer(start as i32);
                        if let Some(p) = pinned {
                            v = v.clamp(p.cheap.0 as i32, p.cheap.1 as i32);
                        }
                        checked("fmi3SetInt32", || unsafe {
                            (api.set_int32)(c, &vr, 1, &v, 1)
                        });
                    }
                    Some(Type::UInt32) => {
                        let v = input.u32();
                        checked("fmi3SetUInt32", || unsafe {
                            (api.set_uint32)(c, &vr, 1, &v, 1)
                        });
                    }
                    Some(Type::String) => {
                        let s = input.pick(&spec.strings).clone();
                        if (spec.string_allowed)(s.to_str().unwrap_or("")) {
                            let p = s.as_ptr();
                            checked("fmi3SetString", || unsafe {
                                (api.set_string)(c, &vr, 1, &p, 1)
                            });
                        }
                    }
                    _ => {
                        let mut v = input.real(start);
                        if let Some(p) = pinned {
                            if v >= p.valid.0 && v <= p.valid.1 {
                                v = v.clamp(p.cheap.0, p.cheap.1);
                            }
                        }
                        checked("fmi3SetFloat64", || unsafe {
                            (api.set_float64)(c, &vr, 1, &v, 1)
                        });
                    }
                }
            }
            5 => {
                let mut s: FmuState = std::ptr::null_mut();
                if checked("fmi3GetFMUState", || unsafe {
                    (api.get_fmu_state)(c, &mut s)
                }) == FMI3_OK
                {
                    states.push(s);
                }
            }
            6 => {
                let s = if states.is_empty() || input.below(8) == 0 {
                    &ENVIRONMENT as *const u8 as FmuState
                } else {
                    *input.pick(&states)
                };
                if checked("fmi3SetFMUState", || unsafe { (api.set_fmu_state)(c, s) }) == FMI3_OK {
                    time = f64::NAN;
                    let mut t = [0.0];
                    let tv = (spec3.types.len() - 1) as u32;
                    if unsafe { (api.get_float64)(c, &tv, 1, t.as_mut_ptr(), 1) } == FMI3_OK {
                        time = t[0];
                    }
                }
            }
            7 => {
                if let Some(i) = (!states.is_empty()).then(|| input.below(states.len())) {
                    let mut s = states.swap_remove(i);
                    checked("fmi3FreeFMUState", || unsafe {
                        (api.free_fmu_state)(c, &mut s)
                    });
                }
            }
            8 => {
                if let Some(&s) = states.last() {
                    let mut size = 0usize;
                    if checked("fmi3SerializedFMUStateSize", || unsafe {
                        (api.serialized_fmu_state_size)(c, s, &mut size)
                    }) == FMI3_OK
                    {
                        let mut bytes = vec![0u8; size];
                        let st = checked("fmi3SerializeFMUState", || unsafe {
                            (api.serialize_fmu_state)(c, s, bytes.as_mut_ptr(), size)
                        });
                        assert_eq!(st, FMI3_OK);
                        last_bytes = bytes;
                    }
                }
            }
            9 => {
                let mut bytes = last_bytes.clone();
                if !bytes.is_empty() && input.bool() {
                    let i = input.below(bytes.len());
                    bytes[i] ^= input.u8() | 1;
                }
                if input.below(4) == 0 {
                    bytes = input.bytes(256).to_vec();
                }
                let mut s: FmuState = std::ptr::null_mut();
                if checked("fmi3DeserializeFMUState", || unsafe {
                    (api.deserialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut s)
                }) == FMI3_OK
                {
                    states.push(s);
                }
            }
            10 => {
                if checked("fmi3Reset", || unsafe { (api.reset)(c) }) == FMI3_OK {
                    pins(api, c, spec);
                    time = 0.0;
                }
            }
            11 => {
                checked("fmi3Terminate", || unsafe { (api.terminate)(c) });
            }
            12 => {
                if input.bool() {
                    checked("fmi3EnterEventMode", || unsafe {
                        (api.enter_event_mode)(c)
                    });
                } else {
                    checked("fmi3EnterStepMode", || unsafe { (api.enter_step_mode)(c) });
                }
            }
            _ => {
                let names: Vec<CString> = (0..input.below(3))
                    .map(|_| {
                        CString::new(*input.pick(&["logEvents", "logAll", "logNothing"]))
                            .expect("no NUL")
                    })
                    .collect();
                let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
                let on = input.bool();
                if !ptrs.is_empty() {
                    checked("fmi3SetDebugLogging", || unsafe {
                        (api.set_debug_logging)(c, on, ptrs.len(), ptrs.as_ptr())
                    });
                }
            }
        }
    }
    // After fmi3Reset, a legal run equals a fresh instance's.
    // SAFETY: live instance.
    assert_eq!(unsafe { (api.reset)(c) }, FMI3_OK, "fmi3Reset");
    let after = reference_run(api, c, spec, spec3);
    let fresh = instantiate(api, spec3);
    let expected = reference_run(api, fresh, spec, spec3);
    assert_eq!(
        after, expected,
        "a run after fmi3Reset differs from a fresh instance's"
    );
    // SAFETY: both instances are live and not used afterwards; the states were issued by `c`.
    unsafe {
        for mut s in states {
            (api.free_fmu_state)(c, &mut s);
        }
        (api.free_instance)(fresh);
        (api.free_instance)(c);
    }
}

/// The FMI 3.0 twin of [`crate::state_bytes::run`]: fmi3DeserializeFMUState of arbitrary bytes
/// (mode bit 0 writes the token over bytes 8..46, bit 1 recomputes the checksum); an accepted
/// state is restored, stepped three times by 1 ms, serialized again and read back, every call
/// under the oracle of [`run_program`].
pub fn run_state_bytes(
    api: &'static Functions,
    spec: &'static Spec,
    spec3: &'static Spec3,
    data: &[u8],
    cheap: fn(&[u8]) -> bool,
) {
    let Some(bytes) = crate::state_bytes::state_of(data, spec3.token.as_bytes()) else {
        return;
    };
    if !cheap(&bytes) {
        return;
    }
    thread_local! {
        static INSTANCE: RefCell<Option<usize>> = const { RefCell::new(None) };
    }
    let c = INSTANCE.with(|cell| {
        *cell.borrow_mut().get_or_insert_with(|| {
            let c = instantiate(api, spec3);
            pins(api, c, spec);
            c as usize
        })
    }) as Instance;
    LOG.with(|l| l.borrow_mut().clear());
    let mut state: FmuState = std::ptr::null_mut();
    // SAFETY (every call below): `c` is live, arrays hold the counts given, out-pointers valid.
    if checked("fmi3DeserializeFMUState", || unsafe {
        (api.deserialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut state)
    }) != FMI3_OK
    {
        return;
    }
    assert!(!state.is_null(), "accepted state without a handle");
    let restored = checked("fmi3SetFMUState", || unsafe {
        (api.set_fmu_state)(c, state)
    });
    assert_eq!(restored, FMI3_OK, "an accepted state cannot be restored");
    let tv = (spec3.types.len() - 1) as u32;
    let mut t = [0.0];
    let mut now = if unsafe { (api.get_float64)(c, &tv, 1, t.as_mut_ptr(), 1) } == FMI3_OK {
        t[0]
    } else {
        0.0
    };
    let (mut e, mut term, mut r, mut l) = (false, false, false, 0.0);
    for _ in 0..3 {
        if checked("fmi3DoStep", || unsafe {
            (api.do_step)(c, now, 1e-3, true, &mut e, &mut term, &mut r, &mut l)
        }) != FMI3_OK
        {
            break;
        }
        now = l;
    }
    let mut size = 0usize;
    if checked("fmi3SerializedFMUStateSize", || unsafe {
        (api.serialized_fmu_state_size)(c, state, &mut size)
    }) == FMI3_OK
    {
        let mut again = vec![0u8; size];
        let st = checked("fmi3SerializeFMUState", || unsafe {
            (api.serialize_fmu_state)(c, state, again.as_mut_ptr(), size)
        });
        assert_eq!(st, FMI3_OK);
        let mut back: FmuState = std::ptr::null_mut();
        let st = checked("fmi3DeserializeFMUState", || unsafe {
            (api.deserialize_fmu_state)(c, again.as_ptr(), size, &mut back)
        });
        assert_eq!(st, FMI3_OK, "the re-serialized state is rejected");
        let freed = checked("fmi3FreeFMUState", || unsafe {
            (api.free_fmu_state)(c, &mut back)
        });
        assert_eq!(freed, FMI3_OK);
    }
    let freed = checked("fmi3FreeFMUState", || unsafe {
        (api.free_fmu_state)(c, &mut state)
    });
    assert_eq!(freed, FMI3_OK);
}
