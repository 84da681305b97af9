//! The FMU through its C ABI: what it refuses and how (bad arguments, unknown value
//! references, the error state, malformed or foreign FMU states), each call answered with a
//! status and a message, never a crash.
#[path = "fmi_importer.rs"]
mod importer;

use importer::*;
use std::ffi::{c_char, CString};

#[test]
fn instantiate_rejects_bad_arguments_with_a_message() {
    let api = load();
    let err = try_instance(&api, "{00000000-0000-0000-0000-000000000000}", None, false)
        .err()
        .expect("wrong GUID must fail");
    assert!(err.to_string().contains("fmuGUID"), "{err}");
    // Model Exchange is not provided.
    let log = std::sync::Mutex::new(Vec::<Message>::new());
    let name = CString::new("x").unwrap();
    let guid = CString::new(fmu::fmi::model_description::guid()).unwrap();
    // SAFETY: deliberately bad arguments; no pointers but the strings are dereferenced.
    unsafe {
        assert!((api.instantiate)(
            name.as_ptr(),
            0,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
        assert!((api.instantiate)(
            std::ptr::null(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
    }
    drop(log);
    // A malformed resource location is a warning; the instance works without resources.
    let inst = try_instance(
        &api,
        fmu::fmi::model_description::guid(),
        Some("http://x/y"),
        false,
    )
    .unwrap();
    assert!(inst.messages()[0].text.contains("fmuResourceLocation"));
    assert_eq!(inst.messages()[0].status, WARNING);
}

#[test]
fn null_instance_and_null_pointers_are_errors() {
    let api = load();
    let null = std::ptr::null_mut();
    let mut v = 0.0;
    let r = 0u32;
    // SAFETY: the FMU must reject NULL without touching the other pointers.
    unsafe {
        assert_eq!((api.setup_experiment)(null, 0, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!((api.do_step)(null, 0.0, 1e-3, 0), ERROR);
        assert_eq!((api.get_real)(null, &r, 1, &mut v), ERROR);
        assert_eq!((api.reset)(null), ERROR);
        (api.free_instance)(null);
    }
    // Each NULL where a pointer is needed is fmi2Error naming the argument; fmi2Reset and
    // re-initialization make the instance usable again after each.
    let inst = start(&api, 0.0, 1, "smooth", 0.0);
    let nullstr: *const c_char = std::ptr::null();
    let road = vr("road");
    type Call<'a> = Box<dyn Fn() -> i32 + 'a>;
    let cases: Vec<(&str, Call)> = vec![
        (
            "vr is NULL",
            Box::new(|| unsafe { (api.get_real)(inst.component(), std::ptr::null(), 1, &mut 0.0) }),
        ),
        (
            "value is NULL",
            Box::new(|| unsafe { (api.get_real)(inst.component(), &r, 1, std::ptr::null_mut()) }),
        ),
        (
            "value is NULL",
            Box::new(|| unsafe { (api.set_string)(inst.component(), &road, 1, std::ptr::null()) }),
        ),
        (
            "value[0] is NULL",
            Box::new(|| unsafe { (api.set_string)(inst.component(), &road, 1, &nullstr) }),
        ),
        (
            "FMUstate is NULL",
            Box::new(|| unsafe { (api.get_fmu_state)(inst.component(), std::ptr::null_mut()) }),
        ),
        (
            "FMUstate is NULL",
            Box::new(|| unsafe { (api.set_fmu_state)(inst.component(), std::ptr::null_mut()) }),
        ),
        (
            "FMUstate is NULL",
            Box::new(|| unsafe {
                (api.serialized_fmu_state_size)(inst.component(), std::ptr::null_mut(), &mut 0)
            }),
        ),
        (
            "value is NULL",
            Box::new(|| unsafe {
                (api.get_real_status)(inst.component(), 2, std::ptr::null_mut())
            }),
        ),
    ];
    for (needle, call) in cases {
        assert_eq!(call(), ERROR, "{needle}");
        assert!(
            inst.last_error().contains(needle),
            "{needle}: {}",
            inst.last_error()
        );
        assert_eq!(inst.do_step(0.0, 1e-3), ERROR, "{needle}: the error state");
        assert_eq!(inst.reset(), OK);
        configure(&inst, 0.0, 1, "smooth", 0.0);
        assert_eq!(inst.setup(None), OK);
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.exit_init(), OK);
    }
    unsafe {
        // Zero-length vectors need no pointers; freeing a NULL state is a no-op.
        assert_eq!(
            (api.get_real)(inst.component(), std::ptr::null(), 0, std::ptr::null_mut()),
            OK
        );
        let mut st = std::ptr::null_mut();
        assert_eq!(
            (api.free_fmu_state)(inst.component(), &mut st),
            OK,
            "freeing NULL is a no-op"
        );
    }
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
}

/// Asserts that the call was refused (`status`) with a message starting with `prefix` and
/// containing `needle`, that the instance is then in the error state (a further call is
/// refused, naming the function, the state and that cause) and returns it to `Instantiated`
/// with fmi2Reset.
fn refused_then_reset(inst: &ImportedInstance, status: i32, prefix: &str, needle: &str) {
    assert_eq!(status, ERROR, "{prefix} {needle}");
    let e = inst.last_error();
    assert!(e.starts_with(prefix) && e.contains(needle), "{e}");
    assert_eq!(inst.setup(None), ERROR);
    let refusal = inst.last_error();
    assert!(
        refusal.starts_with("fmi2SetupExperiment: not allowed in phase Error")
            && refusal.contains(&e),
        "{refusal}"
    );
    assert_eq!(inst.reset(), OK);
}

#[test]
fn unknown_value_references_wrong_types_and_bad_values_are_errors() {
    let api = load();
    let inst = new_instance(&api);
    let n = fmu::fmi::variables::VARIABLES.len() as u32;
    let v = 1.0;
    let s = unsafe { (api.set_real)(inst.component(), &n, 1, &v) };
    let unknown = format!("unknown value reference {n}");
    refused_then_reset(&inst, s, "fmi2SetReal: ", &unknown);
    let seed = vr("seed");
    let s = unsafe { (api.set_real)(inst.component(), &seed, 1, &v) };
    refused_then_reset(&inst, s, "fmi2SetReal: ", "(seed) is an Integer variable");
    let b = 1;
    let s = unsafe { (api.set_boolean)(inst.component(), &seed, 1, &b) };
    refused_then_reset(
        &inst,
        s,
        "fmi2SetBoolean: ",
        "(seed) is an Integer variable",
    );
    let s = inst.set_real("x_front", 1.0);
    refused_then_reset(&inst, s, "fmi2SetReal: ", "is an output");
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let s = inst.set_real("damage", bad);
        refused_then_reset(&inst, s, "fmi2SetReal: damage = ", "must be in [0, 1)");
    }
    for (name, value, needle) in [
        ("sensors", 4, "must be 3 or 5"),
        ("seed", -5, "must be in [0, 2147483647]"),
        ("track", -3, "must be >= -1"),
        ("elements", -1, "must be in [1, 1000]"),
    ] {
        let s = inst.set_integer(name, value);
        refused_then_reset(&inst, s, &format!("fmi2SetInteger: {name} = "), needle);
    }
    for (name, value) in [
        ("road", "gravel"),
        ("road", "file:"),
        ("road_class", "Z"),
        ("integrator", "euler"),
    ] {
        let s = inst.set_string(name, value);
        refused_then_reset(&inst, s, &format!("fmi2SetString: {name} = "), "must be");
    }
    // A value outside its own range is refused at fmi2SetReal, naming the variable and range.
    let s = inst.set_real("damage", 1.5);
    refused_then_reset(&inst, s, "fmi2SetReal: ", "damage = 1.5: must be in [0, 1)");
    // Cross-field conditions are checked when the model is built.
    assert_eq!(inst.set_real("crack_position", 25.0), OK);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    let s = inst.exit_init();
    refused_then_reset(
        &inst,
        s,
        "fmi2ExitInitializationMode: ",
        "crack_position = 25: must be in [0, 20]",
    );
    assert_eq!(inst.set_real("snr", 75.0), OK);
    assert_eq!(inst.set_real("noise_std", 5e-6), OK);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    let s = inst.exit_init();
    refused_then_reset(
        &inst,
        s,
        "fmi2ExitInitializationMode: ",
        "snr and noise_std",
    );
    // Settable in initialization mode, then fixed parameters are frozen.
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.set_real("damage", 0.5), OK);
    assert_eq!(inst.exit_init(), OK, "{}", inst.last_error());
    let s = inst.set_real("damage", 0.1);
    refused_then_reset(&inst, s, "fmi2SetReal: ", "fixed parameter");
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(
        inst.get_real("damage"),
        0.0,
        "fmi2Reset restored the start value"
    );
}

/// Functions this FMU does not provide are fmi2Error saying why (and the error state); status
/// queries it cannot answer are fmi2Discard, which leaves the phase alone.
#[test]
fn unsupported_functions_are_errors_and_unanswerable_status_queries_discards() {
    let api = load();
    let inst = start(&api, 0.0, 1, "smooth", 0.0);
    let recover = |inst: &ImportedInstance| {
        assert_eq!(inst.do_step(0.0, 1e-3), ERROR, "error state");
        assert_eq!(inst.reset(), OK);
        assert_eq!(inst.setup(None), OK);
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.exit_init(), OK);
    };
    unsafe {
        let s = (api.get_directional_derivative)(
            inst.component(),
            std::ptr::null(),
            0,
            std::ptr::null(),
            0,
            std::ptr::null(),
            std::ptr::null_mut(),
        );
        assert_eq!(s, ERROR);
        assert!(inst.last_error().contains("providesDirectionalDerivative"));
        recover(&inst);
        assert_eq!((api.cancel_step)(inst.component()), ERROR);
        assert!(
            inst.last_error()
                .starts_with("fmi2CancelStep: not allowed in phase StepComplete"),
            "{}",
            inst.last_error()
        );
        recover(&inst);
        let s = (api.set_real_input_derivatives)(
            inst.component(),
            std::ptr::null(),
            0,
            std::ptr::null(),
            std::ptr::null(),
        );
        assert_eq!(s, ERROR);
        assert!(inst.last_error().contains("canInterpolateInputs"));
        recover(&inst);
        let s = (api.get_real_output_derivatives)(
            inst.component(),
            std::ptr::null(),
            0,
            std::ptr::null(),
            std::ptr::null_mut(),
        );
        assert_eq!(s, ERROR);
        assert!(inst.last_error().contains("maxOutputDerivativeOrder"));
        recover(&inst);
        let mut s = 0;
        let mut p = std::ptr::null();
        let mut t = 0.0;
        assert_eq!((api.get_status)(inst.component(), 0, &mut s), DISCARD);
        assert_eq!(
            (api.get_integer_status)(inst.component(), 0, &mut s),
            DISCARD
        );
        assert_eq!(
            (api.get_string_status)(inst.component(), 1, &mut p),
            DISCARD
        );
        assert_eq!((api.get_real_status)(inst.component(), 3, &mut t), DISCARD);
        assert_eq!(
            (api.get_boolean_status)(inst.component(), 2, &mut s),
            DISCARD
        );
        let discards: Vec<_> = inst
            .messages()
            .into_iter()
            .filter(|m| m.status == DISCARD)
            .collect();
        assert_eq!(discards.len(), 5);
        assert!(
            discards[0].category == "logStatusDiscard"
                && discards[0].text.starts_with("fmi2GetStatus: status kind 0"),
            "{discards:?}"
        );
        assert_eq!((api.get_boolean_status)(inst.component(), 3, &mut s), OK);
        assert_eq!(s, 0, "the crossing has not ended");
        // A value outside fmi2StatusKind is a bad argument.
        assert_eq!((api.get_boolean_status)(inst.component(), 7, &mut s), ERROR);
        assert!(inst.last_error().contains("not an fmi2StatusKind"));
        recover(&inst);
    }
    assert_eq!(
        inst.do_step(0.0, 1e-3),
        OK,
        "after the discards and recoveries"
    );
}

/// After an fmi2Error only the standard's error-state calls are accepted; every other call is
/// fmi2Error with a logged reason naming the function and the state. fmi2Reset gives an
/// instance that runs exactly as a fresh one; fmi2SetFMUstate of a state taken before the error
/// continues exactly where it was.
#[test]
fn after_an_error_only_the_error_state_calls_are_accepted_and_reset_gives_a_fresh_instance() {
    let api = load();
    let out = outputs();
    let fresh = start(&api, 0.3, 7, "iso", 75.0).run(300, 1e-3, &out);
    let uninterrupted = {
        let i = start(&api, 0.3, 7, "iso", 75.0);
        i.run(400, 1e-3, &out)
    };

    let inst = start(&api, 0.3, 7, "iso", 75.0);
    inst.run(100, 1e-3, &out);
    let before = inst.get_state();
    // A step from the wrong time: fmi2Error, the error state.
    assert_eq!(inst.do_step(5.0, 1e-3), ERROR);
    let cause = inst.last_error();
    assert!(
        cause.starts_with("fmi2DoStep: currentCommunicationPoint = 5"),
        "{cause}"
    );
    let n_messages = inst.messages().len();
    // Refused: fmi2Error, logged under logStatusError naming the function, the state, the cause.
    let mut b = 0;
    let mut t = 0.0;
    let refused: [(&str, i32); 7] = [
        ("fmi2DoStep", inst.do_step(0.1, 1e-3)),
        ("fmi2Terminate", inst.terminate()),
        ("fmi2SetReal", inst.set_real("vehicle_speed", 25.0)),
        ("fmi2SetupExperiment", inst.setup(None)),
        ("fmi2EnterInitializationMode", inst.enter_init()),
        ("fmi2GetRealStatus", unsafe {
            (api.get_real_status)(inst.component(), 2, &mut t)
        }),
        ("fmi2GetBooleanStatus", unsafe {
            (api.get_boolean_status)(inst.component(), 3, &mut b)
        }),
    ];
    let log = inst.messages();
    assert_eq!(
        log.len(),
        n_messages + refused.len(),
        "one message per refusal"
    );
    for ((function, status), m) in refused.iter().zip(&log[n_messages..]) {
        assert_eq!(*status, ERROR, "{function}");
        assert_eq!((m.status, m.category.as_str()), (ERROR, "logStatusError"));
        assert!(
            m.text
                .starts_with(&format!("{function}: not allowed in phase Error"))
                && m.text.contains(&cause)
                && m.text
                    .contains("fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance"),
            "{}",
            m.text
        );
    }
    // Accepted in the error state: getters (diagnostics), FMU states, logging settings.
    assert_eq!(
        inst.get_real("vehicle_speed"),
        20.0,
        "the refused set changed nothing"
    );
    inst.sample(&out);
    let in_error = inst.get_state();
    inst.serialize(in_error);
    inst.free_state(in_error);
    assert_eq!(
        unsafe { (api.set_debug_logging)(inst.component(), 1, 0, std::ptr::null()) },
        OK
    );
    // Back to the state before the error: continues exactly as the uninterrupted run.
    assert_eq!(inst.set_state(before), OK, "{}", inst.last_error());
    assert_eq!(inst.run(300, 1e-3, &out), uninterrupted[100..]);
    // Into the error state again, then fmi2Reset: a fresh instance.
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    assert_eq!(inst.reset(), OK);
    configure(&inst, 0.3, 7, "iso", 75.0);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK, "{}", inst.last_error());
    assert_eq!(inst.run(300, 1e-3, &out), fresh);
    assert_eq!(inst.terminate(), OK);
    inst.free_state(before);
}

/// A vector fmi2Set* with one bad entry changes nothing (all values are checked first).
#[test]
fn a_vector_set_with_one_bad_value_changes_nothing() {
    let api = load();
    let inst = new_instance(&api);
    let in_error = |inst: &ImportedInstance| {
        assert_eq!(inst.setup(None), ERROR, "the error state");
    };
    // Instantiated: parameters; the bad entry last, and first.
    assert_eq!(inst.set_reals(&["damage", "span"], &[0.3, 9999.0]), OK);
    assert_eq!(inst.set_reals(&["damage", "span"], &[0.5, -1.0]), ERROR);
    assert!(inst
        .last_error()
        .contains("span = -1: must be in (0, 10000]"));
    in_error(&inst);
    assert_eq!(
        (inst.get_real("damage"), inst.get_real("span")),
        (0.3, 9999.0)
    );
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_reals(&["span", "damage"], &[f64::NAN, 0.5]), ERROR);
    assert_eq!(
        inst.set_reals(&["damage"], &[0.5]),
        ERROR,
        "refused in Error"
    );
    assert_eq!(inst.get_real("damage"), 0.0);
    assert_eq!(inst.reset(), OK);
    // Unknown value reference and wrong type after good entries.
    let vrs = [vr("damage"), fmu::fmi::variables::VARIABLES.len() as u32];
    assert_eq!(
        unsafe { (api.set_real)(inst.component(), vrs.as_ptr(), 2, [0.2, 1.0].as_ptr()) },
        ERROR
    );
    assert_eq!(inst.get_real("damage"), 0.0);
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_reals(&["damage", "seed"], &[0.2, 3.0]), ERROR);
    assert_eq!(inst.get_real("damage"), 0.0);
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_integers(&["seed", "sensors"], &[5, 4]), ERROR);
    assert_eq!(inst.get_integer("seed"), 1);
    assert_eq!(inst.get_integer("sensors"), 5);
    assert_eq!(inst.reset(), OK);
    assert_eq!(
        inst.set_strings(&["road", "integrator"], &["smooth", "euler"]),
        ERROR
    );
    assert_eq!(inst.get_string("road"), "iso");
    assert_eq!(inst.get_string("integrator"), "wilson");
    assert_eq!(inst.reset(), OK);
    // StepComplete: the input with a (now fixed) parameter is refused as a whole; the running
    // crossing keeps its speed.
    assert_eq!(inst.set_string("road", "smooth"), OK);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    let before = inst.get_state();
    assert_eq!(
        inst.set_reals(&["vehicle_speed", "damage"], &[25.0, 0.1]),
        ERROR
    );
    assert!(inst.last_error().contains("damage is a fixed parameter"));
    assert_eq!(inst.get_real("vehicle_speed"), 20.0);
    assert_eq!(inst.set_state(before), OK);
    assert_eq!(inst.do_step(0.0, 0.1), OK);
    assert!((inst.get_real("x_front") - (-100.0 + 20.0 * 0.1)).abs() < 1e-12);
    assert_eq!(
        inst.set_reals(&["vehicle_speed", "vehicle_speed"], &[30.0, 25.0]),
        OK
    );
    assert_eq!(inst.get_real("vehicle_speed"), 25.0, "the last value wins");
    inst.free_state(before);
}

/// The attributes of one `<ScalarVariable>` of the generated modelDescription.xml (name,
/// description and the type element's min / max).
fn declared(xml: &str, name: &str) -> (String, Option<f64>, Option<f64>) {
    let at = xml
        .find(&format!("<ScalarVariable name=\"{name}\" "))
        .unwrap_or_else(|| panic!("{name} not declared"));
    let block = &xml[at..at + xml[at..].find("</ScalarVariable>").unwrap()];
    let attr = |key: &str| -> Option<String> {
        let k = format!(" {key}=\"");
        let i = block.find(&k)? + k.len();
        Some(block[i..i + block[i..].find('"')?].to_string())
    };
    let description = attr("description").unwrap().replace("&lt;", "<");
    let num = |key| attr(key).map(|v| v.parse::<f64>().unwrap());
    (description, num("min"), num("max"))
}

/// Every range `Params::validate` enforces is declared as min/max (exclusive bounds written in
/// the description), and a value just outside each is refused at fmi2Set* naming the variable
/// and the range, while the bound itself (or just inside an exclusive one) is accepted.
#[test]
fn declared_min_max_are_the_validate_ranges_and_values_just_outside_are_refused_at_set() {
    use fmu::fmi::variables::{allowed, Access, BaseType, VARIABLES};
    use fmu::model::ranges;
    let xml = fmu::fmi::model_description::xml();
    let api = load();
    let inst = new_instance(&api);
    let mut covered = std::collections::BTreeSet::new();
    let mut refused = 0;
    for (vr, var) in VARIABLES.iter().enumerate() {
        let (description, min, max) = declared(xml, var.name);
        let Some(allowed) = allowed(vr as u32) else {
            assert_eq!((min, max), (None, None), "{}", var.name);
            continue;
        };
        let r = ranges::Range::new(
            var.name,
            allowed.lo,
            allowed.lo_open,
            allowed.hi,
            allowed.hi_open,
        );
        // The Rust range table is what validate uses: the variable's range is one of its
        // entries (arrays: axle_mass1 -> axle_mass), but for track's sentinel.
        if var.name != "track" {
            let base = var.name.trim_end_matches(['1', '2']);
            let named = |e: &ranges::Range| {
                e.name == var.name
                    || e.name == base
                    || (var.name, e.name) == ("vehicle_speed", "speed")
            };
            let entry = ranges::ALL
                .iter()
                .find(|e| named(e))
                .unwrap_or_else(|| panic!("{} has no entry in model::ranges", var.name));
            assert_eq!(
                (entry.lo, entry.lo_open, entry.hi, entry.hi_open),
                (r.lo, r.lo_open, r.hi, r.hi_open),
                "{} checked with another range than {}'s",
                var.name,
                entry.name
            );
            covered.insert(entry.name);
        }
        assert_eq!(min, Some(r.lo), "{} min", var.name);
        assert_eq!(max, r.hi.is_finite().then_some(r.hi), "{} max", var.name);
        let condition = r.condition(var.name);
        assert!(
            description.contains(&condition),
            "{}: {description}",
            var.name
        );
        // Just outside / on or just inside each bound.
        let integer = var.var_type() == BaseType::Integer;
        let mut probes = vec![];
        let step_down = |v: f64| if integer { v - 1.0 } else { v.next_down() };
        let step_up = |v: f64| if integer { v + 1.0 } else { v.next_up() };
        let (lo_out, lo_in) = if r.lo_open {
            (r.lo, step_up(r.lo))
        } else {
            (step_down(r.lo), r.lo)
        };
        if !(allowed.zero_is_off && lo_out == 0.0) {
            probes.push((lo_out, false));
        }
        probes.push((lo_in, true));
        if r.hi.is_finite() {
            let (hi_in, hi_out) = if r.hi_open {
                (step_down(r.hi), r.hi)
            } else {
                (r.hi, step_up(r.hi))
            };
            probes.push((hi_in, true));
            if !(integer && hi_out > i32::MAX as f64) {
                probes.push((hi_out, false));
            }
        }
        for (value, ok) in probes {
            let status = match var.access {
                Access::Integer { .. } => inst.set_integer(var.name, value as i32),
                _ => inst.set_real(var.name, value),
            };
            if ok {
                assert_eq!(status, OK, "{} = {value}: {}", var.name, inst.last_error());
            } else {
                assert_eq!(status, ERROR, "{} = {value}", var.name);
                let e = inst.last_error();
                let shown = if integer {
                    format!("{}", value as i32)
                } else {
                    fmu::model::readable(value)
                };
                assert!(
                    e.contains(&format!("{} = {shown}: ", var.name)) && e.contains(&r.interval()),
                    "{e}"
                );
                refused += 1;
                assert_eq!(inst.reset(), OK);
            }
        }
    }
    let all: std::collections::BTreeSet<_> = ranges::ALL.iter().map(|r| r.name).collect();
    assert_eq!(
        covered, all,
        "every validate range is declared by a variable"
    );
    assert!(refused > 70, "{refused}");
}

#[test]
fn do_step_rejects_wrong_time_bad_step_and_steps_past_the_stop_time() {
    let api = load();
    let inst = new_instance(&api);
    assert_eq!(inst.set_string("road", "smooth"), OK);
    assert_eq!(inst.setup(Some(0.01)), OK);
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR, "before initialization");
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_string("road", "smooth"), OK);
    assert_eq!(inst.setup(Some(0.01)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    // Each refused call leaves the instance in the error state; the FMU state taken before
    // brings it back.
    let before = inst.get_state();
    assert_eq!(inst.setup(None), ERROR, "setup after initialization");
    assert_eq!(inst.set_state(before), OK);
    for (t, h, needle) in [
        (0.5, 1e-3, "currentCommunicationPoint = 0.5"),
        (f64::NAN, 1e-3, "currentCommunicationPoint = NaN"),
        (0.0, 0.0, "communicationStepSize = 0"),
        (0.0, -1e-3, "communicationStepSize = -0.001"),
        (0.0, f64::NAN, "communicationStepSize = NaN"),
        (0.0, f64::INFINITY, "communicationStepSize = inf"),
        // Finite but effectively endless (1e303 internal steps): refused, not run.
        (0.0, 1e300, "communicationStepSize = 1000000000000000000000"),
        (0.0, 0.02, "past the stop time 0.01"),
    ] {
        assert_eq!(inst.do_step(t, h), ERROR);
        assert!(
            inst.last_error().contains(needle),
            "{t} {h}: {}",
            inst.last_error()
        );
        assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
        assert!(inst.last_error().contains("phase Error"));
        assert_eq!(inst.set_state(before), OK);
    }
    inst.free_state(before);
    for k in 0..10 {
        assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3), OK);
    }
    let at_stop = inst.get_state();
    assert_eq!(inst.do_step(0.01, 1e-3), ERROR);
    assert!(inst.last_error().contains("past the stop time"));
    assert_eq!(inst.terminate(), ERROR, "not after an fmi2Error");
    assert!(inst.last_error().contains("phase Error"));
    assert_eq!(inst.set_state(at_stop), OK);
    assert_eq!(inst.terminate(), OK);
    assert_eq!(inst.do_step(0.01, 1e-3), ERROR);
    assert!(inst.last_error().contains("phase Terminated"));
    inst.free_state(at_stop);
}
