//! `fmi2::import` on a model linked into the test binary (`fmi2_functions!` +
//! `import_functions!`): typed calls, warnings kept, errors with the FMU's message, FMU states
//! round-tripped, and the states an instance still holds freed when it is dropped.
#![cfg(feature = "import")]

use fmi2::import::{Functions, ImportError, Instantiation};
use fmi2::{no_variables_of_type, CallError, CallResult, Context, Model, StateReader, StateWriter};
use std::sync::atomic::Ordering;

/// vr 0 Real output `x` (x += rate * h per step); vr 1 Real parameter `rate`.
#[derive(Clone, Debug, Default)]
struct Counter {
    x: f64,
    rate: f64,
}

impl Model for Counter {
    const MODEL_IDENTIFIER: &'static str = "Counter";
    const STATE_MAGIC: [u8; 8] = *b"COUNTER1";
    type Snapshot = (f64, f64);

    fn guid() -> &'static str {
        "{counter}"
    }
    fn instantiate(_: &mut Context) -> CallResult<Self> {
        Ok(Counter { x: 0.0, rate: 1.0 })
    }
    fn reset(&mut self, _: &mut Context) -> CallResult {
        *self = Counter { x: 0.0, rate: 1.0 };
        Ok(())
    }
    fn get_real(&mut self, _: &mut Context, vrs: &[u32], v: &mut [f64]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            *v = match vr {
                0 => self.x,
                1 => self.rate,
                _ => return Err(CallError::error(format!("no Real variable {vr}"))),
            };
        }
        Ok(())
    }
    fn get_integer(&mut self, _: &mut Context, vrs: &[u32], _: &mut [i32]) -> CallResult {
        no_variables_of_type(vrs, "Integer")
    }
    fn set_real(&mut self, ctx: &mut Context, vrs: &[u32], v: &[f64]) -> CallResult {
        for (vr, v) in vrs.iter().zip(v) {
            match vr {
                1 if *v < 0.0 => {
                    ctx.warn(format!("rate = {v} is negative, 0 is used"));
                    self.rate = 0.0;
                }
                1 => self.rate = *v,
                _ => return Err(CallError::error(format!("no settable Real {vr}"))),
            }
        }
        Ok(())
    }
    fn set_integer(&mut self, _: &mut Context, vrs: &[u32], _: &[i32]) -> CallResult {
        no_variables_of_type(vrs, "Integer")
    }
    fn do_step(&mut self, _: &mut Context, _: f64, h: f64) -> CallResult {
        self.x += self.rate * h;
        Ok(())
    }
    fn snapshot(&self) -> (f64, f64) {
        (self.x, self.rate)
    }
    fn restore(&mut self, (x, rate): (f64, f64)) {
        (self.x, self.rate) = (x, rate);
    }
    fn encode_state(s: &(f64, f64), w: &mut StateWriter) {
        w.f64(s.0);
        w.f64(s.1);
    }
    fn decode_state(&self, _: &mut Context, r: &mut StateReader) -> Result<(f64, f64), String> {
        Ok((r.f64("x")?, r.f64("rate")?))
    }
}

#[allow(unsafe_code)]
mod abi {
    fmi2::fmi2_functions!(super::Counter);

    /// fmi2FreeFMUstate calls so far.
    pub static FREED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

    /// fmi2FreeFMUstate, counted.
    ///
    /// # Safety
    /// That of fmi2FreeFMUstate.
    pub unsafe extern "C" fn counted_free(
        c: fmi2::ffi::Component,
        state: *mut fmi2::ffi::FmuState,
    ) -> fmi2::ffi::StatusCode {
        FREED.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        // SAFETY: the caller's contract.
        unsafe { fmi2FreeFMUstate(c, state) }
    }
}

const FUNCTIONS: Functions = fmi2::import_functions!(abi);

#[test]
fn typed_calls_warnings_errors_and_states() {
    let mut inst = FUNCTIONS
        .instantiate(&Instantiation::new("counter", "{counter}"))
        .unwrap();
    inst.set_real(&[1], &[-2.0]).unwrap();
    assert_eq!(inst.warnings().len(), 1);
    let w = &inst.warnings()[0];
    assert!(
        w.starts_with("fmi2SetReal returned fmi2Warning: [counter] fmi2Warning ")
            && w.ends_with("rate = -2 is negative, 0 is used"),
        "{w}"
    );
    inst.set_real(&[1], &[0.5]).unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    for k in 0..4 {
        inst.do_step(k as f64 * 0.25, 0.25).unwrap();
    }
    let mut x = [0.0];
    inst.get_real(&[0], &mut x).unwrap();
    assert_eq!(x, [0.5]);

    let state = inst.get_fmu_state().unwrap(); // freed by the drop of `inst`
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    inst.do_step(1.0, 1.0).unwrap();
    let restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&restored).unwrap();
    inst.get_real(&[0], &mut x).unwrap();
    assert_eq!(x, [0.5]);
    inst.free_fmu_state(restored).unwrap();

    let e = inst.do_step(7.0, 0.25).unwrap_err();
    assert!(
        matches!(
            e,
            ImportError::Call {
                function: "fmi2DoStep",
                status: 3,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().starts_with(
            "fmi2DoStep returned fmi2Error: [counter] fmi2Error logStatusError: fmi2DoStep: "
        ),
        "{e}"
    );
    let e = inst.get_real(&[0, 1], &mut x).unwrap_err().to_string();
    assert_eq!(e, "fmi2GetReal: 2 value references but 1 values");
}

#[test]
fn dropping_an_instance_frees_the_states_it_holds() {
    let functions = Functions {
        free_fmu_state: abi::counted_free,
        ..FUNCTIONS
    };
    let mut inst = functions
        .instantiate(&Instantiation::new("counter", "{counter}"))
        .unwrap();
    let kept = inst.get_fmu_state().unwrap();
    let freed = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&kept).unwrap();
    let _restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.free_fmu_state(freed).unwrap();
    assert_eq!(abi::FREED.load(Ordering::SeqCst), 1);
    drop(inst);
    assert_eq!(
        abi::FREED.load(Ordering::SeqCst),
        3,
        "the two states still held"
    );
    let _ = kept;
}

#[test]
fn a_refused_instantiation_is_an_error_with_the_fmu_message() {
    let e = FUNCTIONS
        .instantiate(&Instantiation::new("counter", "{other}"))
        .err()
        .unwrap();
    let text = e.to_string();
    assert!(
        text.starts_with("fmi2Instantiate returned fmi2Error: [counter] fmi2Error"),
        "{text}"
    );
    assert!(text.contains("fmuGUID"), "{text}");
}
