//! The guard and the FMU-state functions through the generic entry points.

use super::*;
use crate::model::Context;
use crate::state::{StateReader, StateWriter};
use crate::state_machine::Phase;

/// A model with one Real output (vr 0): the time of its last step.
struct Clock {
    t: f64,
}

impl Model for Clock {
    const MODEL_IDENTIFIER: &'static str = "Clock";
    const STATE_MAGIC: [u8; 8] = *b"CLOCKST1";
    type Snapshot = f64;
    fn guid() -> &'static str {
        "{clock}"
    }
    fn instantiate(_: &mut Context) -> CallResult<Self> {
        Ok(Clock { t: 0.0 })
    }
    fn reset(&mut self, _: &mut Context) -> CallResult {
        self.t = 0.0;
        Ok(())
    }
    fn get_real(&mut self, _: &mut Context, vrs: &[u32], v: &mut [f64]) -> CallResult {
        match vrs {
            [] => Ok(()),
            [0] => {
                v[0] = self.t;
                Ok(())
            }
            _ => Err(CallError::error("only vr 0")),
        }
    }
    fn get_integer(&mut self, _: &mut Context, vrs: &[u32], _: &mut [i32]) -> CallResult {
        crate::model::no_variables_of_type(vrs, "Integer")
    }
    fn set_real(&mut self, _: &mut Context, vrs: &[u32], _: &[f64]) -> CallResult {
        crate::model::no_variables_of_type(vrs, "settable Real")
    }
    fn set_integer(&mut self, _: &mut Context, vrs: &[u32], _: &[i32]) -> CallResult {
        crate::model::no_variables_of_type(vrs, "Integer")
    }
    fn do_step(&mut self, ctx: &mut Context, current: f64, h: f64) -> CallResult {
        assert_eq!(ctx.time, current);
        self.t = current + h;
        Ok(())
    }
    fn snapshot(&self) -> f64 {
        self.t
    }
    fn restore(&mut self, t: f64) {
        self.t = t;
    }
    fn encode_state(t: &f64, out: &mut StateWriter) {
        out.f64(*t);
    }
    fn decode_state(&self, _: &mut Context, r: &mut StateReader) -> Result<f64, String> {
        r.f64("t")
    }
}

fn new_instance() -> Component {
    let functions = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    // SAFETY: valid strings and functions for the call.
    let c = unsafe {
        fmi2Instantiate::<Clock>(
            c"t".as_ptr(),
            FMI2_CO_SIMULATION,
            c"{clock}".as_ptr(),
            std::ptr::null(),
            &functions,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    assert!(!c.is_null());
    c
}

fn phase(c: Component) -> Phase {
    // SAFETY: c is a live instance of Clock.
    unsafe { &*(c as *const Instance<Clock>) }.phase()
}

#[test]
fn a_panic_inside_becomes_fatal_and_locks_the_instance() {
    let inst = new_instance();
    // SAFETY: inst is the live instance created above; NULL is allowed.
    unsafe {
        let status = call(
            instance::<Clock>(inst),
            "fmi2Test",
            mask::ANY_BUT_FATAL,
            |_| panic!("boom"),
        );
        assert_eq!(status, Status::Fatal);
        assert_eq!(
            fmi2Reset::<Clock>(inst),
            Status::Error,
            "only FreeInstance after Fatal"
        );
        assert_eq!(phase(inst), Phase::Fatal);
        fmi2FreeInstance::<Clock>(inst);
        assert_eq!(fmi2Reset::<Clock>(std::ptr::null_mut()), Status::Error);
    }
}

#[test]
fn a_wrong_guid_is_refused() {
    let functions = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    // SAFETY: valid strings and functions for the call.
    let c = unsafe {
        fmi2Instantiate::<Clock>(
            c"t".as_ptr(),
            FMI2_CO_SIMULATION,
            c"{other}".as_ptr(),
            std::ptr::null(),
            &functions,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    assert!(c.is_null());
}

/// As the standard's table: fmi2GetFMUstate is allowed in the error state (its values for
/// diagnostics), not after fmi2Fatal, and such a state round-trips through the bytes with
/// its phase, experiment and time.
#[test]
fn fmu_states_can_be_taken_in_the_error_phase_but_not_after_fatal() {
    let c = new_instance();
    // SAFETY: c is a live instance, the out-pointers are valid.
    unsafe {
        assert_eq!(
            fmi2SetupExperiment::<Clock>(c, FMI2_FALSE, 0.0, 0.5, FMI2_TRUE, 10.0),
            Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode::<Clock>(c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode::<Clock>(c), Status::Ok);
        assert_eq!(fmi2DoStep::<Clock>(c, 0.5, 0.75, FMI2_TRUE), Status::Ok);
        // A step from the wrong time: fmi2Error, the error state.
        assert_eq!(fmi2DoStep::<Clock>(c, 0.0, 0.75, FMI2_TRUE), Status::Error);
        assert_eq!(phase(c), Phase::Error);
        let mut st: FmuState = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate::<Clock>(c, &mut st), Status::Ok);
        assert!(!st.is_null());
        let mut n = 0usize;
        assert_eq!(
            fmi2SerializedFMUstateSize::<Clock>(c, st, &mut n),
            Status::Ok
        );
        assert_eq!(n, 8 + 7 + 4 + 8 + 9 + 8 + 8 + 8, "header, t, checksum");
        let mut bytes = vec![0 as Byte; n];
        assert_eq!(
            fmi2SerializeFMUstate::<Clock>(c, st, bytes.as_mut_ptr(), n),
            Status::Ok
        );
        assert_eq!(fmi2Reset::<Clock>(c), Status::Ok);
        assert_eq!(phase(c), Phase::Instantiated);
        let mut back: FmuState = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate::<Clock>(c, bytes.as_ptr(), n, &mut back),
            Status::Ok
        );
        assert_eq!(fmi2SetFMUstate::<Clock>(c, back), Status::Ok);
        assert_eq!(phase(c), Phase::Error, "the state's phase is restored");
        let inst = &*(c as *const Instance<Clock>);
        assert_eq!((inst.time(), inst.model().t), (1.25, 1.25));
        assert_eq!(inst.experiment().stop_time, Some(10.0));
        assert_eq!(fmi2FreeFMUstate::<Clock>(c, &mut back), Status::Ok);
        assert!(back.is_null());
        assert_eq!(
            (*(c as *const Instance<Clock>)).fmu_states().len(),
            1,
            "st is held"
        );

        // A flipped byte is refused by the checksum.
        bytes[20] ^= 1;
        let mut bad: FmuState = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate::<Clock>(c, bytes.as_ptr(), n, &mut bad),
            Status::Error
        );
        assert!(bad.is_null());

        // After fmi2Fatal only fmi2FreeInstance; it also frees `st`.
        (*(c as *mut Instance<Clock>))
            .state_machine_mut()
            .failed(Status::Fatal, "fmi2Test: panic");
        let mut none: FmuState = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate::<Clock>(c, &mut none), Status::Error);
        assert!(none.is_null());
        assert_eq!(fmi2FreeFMUstate::<Clock>(c, &mut st), Status::Error);
        fmi2FreeInstance::<Clock>(c);
    }
}
