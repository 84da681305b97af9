//! Instantiation and the reference runs a reset instance must reproduce.

use super::*;
use fmi2::ffi::{
    self, Boolean, CallbackFunctions, Component, FmiString, Status, ValueReference,
    FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_TRUE,
};
use std::ffi::{c_int, CString};

/// The values a short legal run produces: every Real/Integer output after each step, and
/// every parameter read back at the end (bits, so NaN compares).
pub(super) fn reference_run(api: &Functions, spec: &Spec, c: Component) -> Vec<u64> {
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

pub(super) fn callbacks() -> CallbackFunctions {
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

pub(super) fn instantiate(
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
pub(super) fn bad_instantiate(api: &Functions, spec: &Spec, input: &mut Input) {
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
pub(super) fn fresh_reference(api: &Functions, spec: &Spec) -> Vec<u64> {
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
