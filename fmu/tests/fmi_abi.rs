//! The FMU through its C ABI, loaded with libloading as an importer would.
#[path = "fmi_importer.rs"]
mod importer;

use fmu::model::{Noise, Params, RoadKind, Simulation};
use importer::*;
use std::ffi::{c_char, CString};

/// Sets the FMI parameters that stand for `p` (only those the tests vary).
fn configure(inst: &Instance, damage: f64, seed: i32, road: &str, snr: f64) {
    assert_eq!(inst.set_real("damage", damage), OK);
    assert_eq!(inst.set_integer("seed", seed), OK);
    assert_eq!(inst.set_string("road", road), OK);
    assert_eq!(inst.set_real("snr", snr), OK);
}

fn params(damage: f64, seed: u64, road: RoadKind, snr: f64) -> Params {
    Params {
        damage,
        seed,
        road,
        noise: if snr == 0.0 {
            Noise::None
        } else {
            Noise::SnrDb(snr)
        },
        ..Params::default()
    }
}

fn start<'a>(api: &'a Api, damage: f64, seed: i32, road: &str, snr: f64) -> Instance<'a> {
    let inst = Instance::new(api);
    configure(&inst, damage, seed, road, snr);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK, "{}", inst.last_error());
    inst
}

#[test]
fn exports_all_34_functions_and_the_standard_strings() {
    let path = library_path();
    // SAFETY: our own library.
    let lib = unsafe { libloading::Library::new(&path) }.unwrap();
    for name in fmu::fmi::abi::EXPORTED {
        // SAFETY: only looked up.
        let sym: Result<libloading::Symbol<*const ()>, _> = unsafe { lib.get(name.as_bytes()) };
        assert!(sym.is_ok(), "{name} not exported");
    }
    let api = load();
    // SAFETY: static strings.
    unsafe {
        assert_eq!(
            std::ffi::CStr::from_ptr((api.get_version)())
                .to_str()
                .unwrap(),
            "2.0"
        );
        assert_eq!(
            std::ffi::CStr::from_ptr((api.get_types_platform)())
                .to_str()
                .unwrap(),
            "default"
        );
    }
}

#[test]
fn a_whole_crossing_through_the_abi_equals_the_model_bit_for_bit() {
    let api = load();
    let out = outputs();
    let inst = start(&api, 0.3, 7, "iso", 75.0);
    assert_eq!(
        inst.get_real("vehicle_speed"),
        20.0,
        "the input follows speed"
    );
    let reference = Simulation::run(params(0.3, 7, RoadKind::Iso, 75.0)).unwrap();
    assert_eq!(inst.sample(&out), model_sample(&reference[0]), "t = 0");
    let samples = inst.run(reference.len() - 1, 1e-3, &out);
    for (k, (s, r)) in samples.iter().zip(&reference[1..]).enumerate() {
        assert_eq!(s, &model_sample(r), "step {}", k + 1);
    }
    assert_eq!(reference.len(), 6201, "0 ..= 6.2 s at 1 ms");
    assert!((inst.time() - 6.2).abs() < 1e-9, "{}", inst.time());
    assert_eq!(inst.terminate(), OK);
    // Parameters read back after the run.
    assert_eq!(inst.get_real("damage"), 0.3);
    assert_eq!(inst.get_integer("sensors"), 5);
    assert_eq!(inst.get_string("road"), "iso");
    assert_eq!(inst.get_string("integrator"), "wilson");
}

#[test]
fn two_instances_on_two_threads_give_the_sequential_bits() {
    let api = load();
    let out = outputs();
    let job = |damage: f64, seed: i32| {
        let inst = start(&api, damage, seed, "iso", 60.0);
        inst.run(3000, 1e-3, &out)
    };
    let sequential = [job(0.1, 3), job(0.5, 4)];
    let parallel = std::thread::scope(|s| {
        let a = s.spawn(|| job(0.1, 3));
        let b = s.spawn(|| job(0.5, 4));
        [a.join().unwrap(), b.join().unwrap()]
    });
    assert_eq!(sequential, parallel);
    assert_ne!(parallel[0], parallel[1]);
}

#[test]
fn state_round_trip_in_memory_and_serialized_is_bit_identical() {
    let api = load();
    let out = outputs();
    let inst = start(&api, 0.2, 11, "iso", 75.0);
    inst.run(2000, 1e-3, &out);
    let state = inst.get_state();
    let first = inst.run(1000, 1e-3, &out);
    assert_eq!(inst.set_state(state), OK);
    assert_eq!(inst.time(), 2.0);
    assert_eq!(inst.run(1000, 1e-3, &out), first, "fmi2SetFMUstate");

    let bytes = inst.serialize(state);
    // A second state reuses the slot it is given (FMI 2.0 allows fmi2GetFMUstate to overwrite).
    let restored = inst.deserialize(&bytes).unwrap();
    assert_eq!(inst.set_state(restored), OK);
    assert_eq!(inst.run(1000, 1e-3, &out), first, "serialize/deserialize");
    assert_eq!(
        inst.serialize(restored),
        bytes,
        "serialization is deterministic"
    );

    // Into a fresh instance of the same FMU (which has never been initialized).
    let other = Instance::new(&api);
    let st = other.deserialize(&bytes).unwrap();
    assert_eq!(other.set_state(st), OK, "{}", other.last_error());
    assert_eq!(other.get_real("damage"), 0.2);
    assert_eq!(other.run(1000, 1e-3, &out), first, "other instance");
    other.free_state(st);

    inst.free_state(state);
    inst.free_state(restored);
}

#[test]
fn reset_returns_to_the_just_instantiated_state() {
    let api = load();
    let out = outputs();
    let fresh = start(&api, 0.0, 1, "iso", 0.0).run(500, 1e-3, &out);
    let inst = start(&api, 0.4, 9, "smooth", 30.0);
    inst.run(700, 1e-3, &out);
    assert_eq!(inst.reset(), OK);
    // Instantiated again: no getters, a new experiment, parameters back at their start values.
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.get_real("damage"), 0.0);
    assert_eq!(inst.get_string("road"), "iso");
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.run(500, 1e-3, &out), fresh);
}

#[test]
fn any_step_size_ends_exactly_at_the_requested_time() {
    let api = load();
    let inst = start(&api, 0.0, 1, "smooth", 0.0);
    let mut t = 0.0;
    for h in [0.0037, 0.3, 1e-5, 0.25, 0.04629] {
        assert_eq!(inst.do_step(t, h), OK, "{}", inst.last_error());
        t += h;
        assert_eq!(inst.time(), t);
        // The position integrates the constant speed: x = -100 + 20 t.
        assert!((inst.get_real("x_front") - (-100.0 + 20.0 * t)).abs() < 1e-9);
    }
    // A point not on the dt grid, then back on it: the midspan deflection stays close to the
    // fixed-step run (the partial steps only change the discretisation).
    let fixed = start(&api, 0.0, 1, "smooth", 0.0);
    let steps = (t / 1e-3).round() as usize;
    assert_eq!(steps, 600);
    for k in 0..steps {
        assert_eq!(fixed.do_step(k as f64 * 1e-3, 1e-3), OK);
    }
    assert!((fixed.time() - t).abs() < 1e-9);
    let (a, b) = (inst.get_real("bounce"), fixed.get_real("bounce"));
    assert!((a - b).abs() < 1e-6 * b.abs().max(1e-6), "{a} vs {b}");
}

#[test]
fn vehicle_speed_input_changes_the_position_integration() {
    let api = load();
    let inst = start(&api, 0.0, 1, "smooth", 0.0);
    let mut x = -100.0_f64;
    for k in 0..1000 {
        let v = 20.0 + 0.005 * k as f64; // a ramp, held over each step
        assert_eq!(inst.set_real("vehicle_speed", v), OK);
        assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3), OK);
        x += v * 1e-3;
    }
    assert_eq!(inst.get_real("x_front"), x);
    assert_eq!(inst.get_real("vehicle_speed"), 20.0 + 0.005 * 999.0);
    assert_eq!(inst.set_real("vehicle_speed", 0.0), ERROR);
    assert!(
        inst.last_error().contains("vehicle_speed"),
        "{}",
        inst.last_error()
    );
    assert!(
        inst.last_error().contains("(0, 100]"),
        "{}",
        inst.last_error()
    );
}

#[test]
fn logging_honours_logging_on_and_set_debug_logging() {
    let api = load();
    let quiet = Instance::new(&api);
    assert_eq!(quiet.setup(None), OK);
    assert_eq!(quiet.reset(), OK);
    assert!(quiet.messages().is_empty(), "{:?}", quiet.messages());
    // Errors are sent even with loggingOn = false, naming the function and the reason.
    assert_eq!(quiet.do_step(0.0, 1e-3), ERROR);
    let m = quiet.messages();
    assert_eq!(m.len(), 1);
    assert_eq!(m[0].category, "logStatusError");
    assert_eq!(m[0].status, ERROR);
    assert!(
        m[0].text
            .starts_with("fmi2DoStep: not allowed in phase Instantiated"),
        "{}",
        m[0].text
    );

    let cat = CString::new("logEvents").unwrap();
    let p = cat.as_ptr();
    // SAFETY: valid instance and one category string.
    assert_eq!(unsafe { (api.set_debug_logging)(quiet.c, 1, 1, &p) }, OK);
    assert_eq!(quiet.reset(), OK);
    let last = quiet.messages().pop().unwrap();
    assert_eq!(
        (last.category.as_str(), last.text.as_str()),
        ("logEvents", "fmi2Reset: back to Instantiated")
    );
    // Everything off: not even errors.
    // SAFETY: nCategories 0, categories unused.
    assert_eq!(
        unsafe { (api.set_debug_logging)(quiet.c, 0, 0, std::ptr::null()) },
        OK
    );
    let n = quiet.messages().len();
    assert_eq!(quiet.do_step(0.0, 1e-3), ERROR);
    assert_eq!(quiet.messages().len(), n);
    // Unknown or NULL categories.
    let bad = CString::new("logNothing").unwrap();
    let p = bad.as_ptr();
    assert_eq!(unsafe { (api.set_debug_logging)(quiet.c, 1, 1, &p) }, ERROR);
    let null: *const c_char = std::ptr::null();
    assert_eq!(
        unsafe { (api.set_debug_logging)(quiet.c, 1, 1, &null) },
        ERROR
    );
    assert_eq!(
        unsafe { (api.set_debug_logging)(quiet.c, 1, 2, std::ptr::null()) },
        ERROR
    );

    let loud = Instance::try_new(&api, fmu::fmi::model_description::guid(), None, true).unwrap();
    assert_eq!(loud.setup(None), OK);
    assert!(loud
        .messages()
        .iter()
        .any(|m| m.category == "logAll" && m.text == "fmi2SetupExperiment"));
}

#[test]
fn instantiate_rejects_bad_arguments_with_a_message() {
    let api = load();
    let err = Instance::try_new(&api, "{00000000-0000-0000-0000-000000000000}", None, false)
        .err()
        .expect("wrong GUID must fail");
    assert!(err[0].text.contains("fmuGUID"), "{:?}", err);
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
    let inst = Instance::try_new(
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
    let inst = start(&api, 0.0, 1, "smooth", 0.0);
    unsafe {
        assert_eq!((api.get_real)(inst.c, std::ptr::null(), 1, &mut v), ERROR);
        assert_eq!((api.get_real)(inst.c, &r, 1, std::ptr::null_mut()), ERROR);
        assert_eq!(
            (api.get_real)(inst.c, std::ptr::null(), 0, std::ptr::null_mut()),
            OK
        );
        assert_eq!(
            (api.set_string)(inst.c, &vr("road"), 1, std::ptr::null()),
            ERROR
        );
        let nullstr: *const c_char = std::ptr::null();
        assert_eq!((api.set_string)(inst.c, &vr("road"), 1, &nullstr), ERROR);
        assert_eq!((api.get_fmu_state)(inst.c, std::ptr::null_mut()), ERROR);
        assert_eq!((api.set_fmu_state)(inst.c, std::ptr::null_mut()), ERROR);
        let mut st = std::ptr::null_mut();
        assert_eq!(
            (api.free_fmu_state)(inst.c, &mut st),
            OK,
            "freeing NULL is a no-op"
        );
        let mut size = 0usize;
        assert_eq!(
            (api.serialized_fmu_state_size)(inst.c, std::ptr::null_mut(), &mut size),
            ERROR
        );
        assert_eq!(
            (api.get_real_status)(inst.c, 2, std::ptr::null_mut()),
            ERROR
        );
    }
    assert!(
        inst.last_error().contains("value is NULL"),
        "{}",
        inst.last_error()
    );
    // The instance is still usable.
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
}

#[test]
fn unknown_value_references_wrong_types_and_bad_values_are_errors() {
    let api = load();
    let inst = Instance::new(&api);
    let n = fmu::fmi::variables::VARIABLES.len() as u32;
    let v = 1.0;
    unsafe {
        assert_eq!((api.set_real)(inst.c, &n, 1, &v), ERROR);
    }
    assert!(
        inst.last_error()
            .contains(&format!("unknown value reference {n}")),
        "{}",
        inst.last_error()
    );
    let seed = vr("seed");
    unsafe { assert_eq!((api.set_real)(inst.c, &seed, 1, &v), ERROR) };
    assert!(
        inst.last_error().contains("(seed) is a Integer variable"),
        "{}",
        inst.last_error()
    );
    let b = 1;
    unsafe { assert_eq!((api.set_boolean)(inst.c, &seed, 1, &b), ERROR) };
    assert_eq!(inst.set_real("x_front", 1.0), ERROR);
    assert!(inst.last_error().contains("is an output"));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(inst.set_real("damage", bad), ERROR);
        assert!(inst.last_error().contains("damage") && inst.last_error().contains("finite"));
    }
    for (name, value, needle) in [
        ("sensors", 4, "must be 3 or 5"),
        ("seed", -5, "[0, 2147483647]"),
        ("track", -3, "-1 (draw)"),
        ("elements", -1, "non-negative"),
    ] {
        assert_eq!(inst.set_integer(name, value), ERROR);
        assert!(
            inst.last_error().contains(name) && inst.last_error().contains(needle),
            "{}",
            inst.last_error()
        );
    }
    for (name, value) in [
        ("road", "gravel"),
        ("road", "file:"),
        ("road_class", "Z"),
        ("integrator", "euler"),
    ] {
        assert_eq!(inst.set_string(name, value), ERROR);
        assert!(
            inst.last_error()
                .starts_with(&format!("fmi2SetString: {name} = ")),
            "{}",
            inst.last_error()
        );
    }
    // Out-of-range values are caught when the model is built, naming the variable and range.
    assert_eq!(inst.set_real("damage", 1.5), OK);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), ERROR);
    assert!(
        inst.last_error()
            .contains("damage = 1.5: must be in [0, 1)"),
        "{}",
        inst.last_error()
    );
    // Fixable in initialization mode, then fixed parameters are frozen.
    assert_eq!(inst.set_real("damage", 0.5), OK);
    assert_eq!(inst.set_real("snr", 75.0), OK);
    assert_eq!(inst.set_real("noise_std", 5e-6), OK);
    assert_eq!(inst.exit_init(), ERROR);
    assert!(
        inst.last_error().contains("snr and noise_std"),
        "{}",
        inst.last_error()
    );
    assert_eq!(inst.set_real("snr", 0.0), OK);
    assert_eq!(inst.exit_init(), OK, "{}", inst.last_error());
    assert_eq!(inst.set_real("damage", 0.1), ERROR);
    assert!(inst.last_error().contains("fixed parameter"));
    // Unsupported functions say so.
    unsafe {
        assert_eq!(
            (api.get_directional_derivative)(
                inst.c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut()
            ),
            ERROR
        );
        assert!(inst.last_error().contains("providesDirectionalDerivative"));
        assert_eq!((api.cancel_step)(inst.c), ERROR);
        assert_eq!(
            (api.set_real_input_derivatives)(
                inst.c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null()
            ),
            ERROR
        );
        assert_eq!(
            (api.get_real_output_derivatives)(
                inst.c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut()
            ),
            ERROR
        );
        let mut s = 0;
        assert_eq!((api.get_status)(inst.c, 0, &mut s), ERROR);
        assert_eq!((api.get_integer_status)(inst.c, 0, &mut s), ERROR);
        let mut p = std::ptr::null();
        assert_eq!((api.get_string_status)(inst.c, 1, &mut p), ERROR);
        assert_eq!((api.get_boolean_status)(inst.c, 3, &mut s), OK);
        assert_eq!(s, 0, "the crossing has not ended");
    }
    assert_eq!(
        inst.do_step(0.0, 1e-3),
        OK,
        "still usable after rejected calls"
    );
}

#[test]
fn do_step_rejects_wrong_time_bad_step_and_steps_past_the_stop_time() {
    let api = load();
    let inst = Instance::new(&api);
    assert_eq!(inst.set_string("road", "smooth"), OK);
    assert_eq!(inst.setup(Some(0.01)), OK);
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR, "before initialization");
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.setup(None), ERROR, "setup after initialization");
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
    }
    for k in 0..10 {
        assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3), OK);
    }
    assert_eq!(inst.do_step(0.01, 1e-3), ERROR);
    assert_eq!(inst.terminate(), OK);
    assert_eq!(inst.do_step(0.01, 1e-3), ERROR);
    assert!(inst.last_error().contains("phase Terminated"));
}

#[test]
fn malformed_serialized_states_are_errors_not_crashes() {
    let api = load();
    let inst = start(&api, 0.1, 2, "smooth", 0.0);
    assert_eq!(inst.do_step(0.0, 0.01), OK);
    let st = inst.get_state();
    let good = inst.serialize(st);
    inst.free_state(st);
    assert!(inst
        .deserialize(&[])
        .unwrap_err()
        .contains("malformed state"));
    assert!(inst
        .deserialize(b"garbage garbage garbage")
        .unwrap_err()
        .contains("bad magic"));
    for n in (0..good.len()).step_by(37).chain([good.len() - 1]) {
        assert!(
            inst.deserialize(&good[..n]).is_err(),
            "prefix of {n} bytes accepted"
        );
    }
    let mut longer = good.clone();
    longer.push(0);
    let e = inst.deserialize(&longer).unwrap_err();
    assert!(e.contains("checksum"), "{e}");
    // Every flipped byte is rejected before any value reaches the model.
    for i in 0..good.len() {
        let mut bad = good.clone();
        bad[i] ^= 0x5a;
        let e = inst.deserialize(&bad).unwrap_err();
        assert!(
            e.contains("checksum") || e.contains("magic"),
            "byte {i}: {e}"
        );
    }
    // A stale pointer tag is caught too (the state box is checked before use).
    let mut zeros = [0u64; 64];
    assert_eq!(inst.set_state(zeros.as_mut_ptr() as *mut _), ERROR);
    assert!(inst.last_error().contains("not an FMU state"));
    // The instance still steps.
    assert_eq!(inst.do_step(0.01, 0.01), OK);
}

#[test]
fn road_files_from_percent_escaped_resource_locations_and_absolute_paths() {
    let api = load();
    let dir = std::env::temp_dir().join(format!("tsd fmi res {}", std::process::id()));
    std::fs::create_dir_all(dir.join("profiles")).unwrap();
    let mut csv = String::from("x,elevation\n");
    for i in 0..=300 {
        let x = -150.0 + i as f64;
        csv.push_str(&format!("{x},{}\n", 1e-3 * (x / 7.0).sin()));
    }
    std::fs::write(dir.join("profiles/bumpy.csv"), &csv).unwrap();
    std::fs::write(dir.join("profiles/broken.csv"), "x,elevation\n0,0\n1,abc\n").unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    let with_res = |road: &str| {
        let inst = Instance::try_new(&api, fmu::fmi::model_description::guid(), Some(&uri), false)
            .unwrap();
        assert_eq!(inst.set_string("road", road), OK);
        assert_eq!(inst.setup(None), OK);
        assert_eq!(inst.enter_init(), OK);
        let s = inst.exit_init();
        (s, inst)
    };
    let (s, inst) = with_res("file:profiles/bumpy.csv");
    assert_eq!(s, OK, "{}", inst.last_error());
    let road1 = inst.get_real("road1");
    let abs = format!("file:{}", dir.join("profiles/bumpy.csv").display());
    let (s, inst2) = with_res(&abs);
    assert_eq!(s, OK);
    assert_eq!(inst2.get_real("road1"), road1);
    assert!(road1.abs() <= 1e-3 && road1 != 0.0, "{road1}");

    let (s, inst) = with_res("file:profiles/missing.csv");
    assert_eq!(s, ERROR);
    assert!(
        inst.last_error().contains("missing.csv"),
        "{}",
        inst.last_error()
    );
    let (s, inst) = with_res("file:profiles/broken.csv");
    assert_eq!(s, ERROR);
    assert!(
        inst.last_error().contains("broken.csv") && inst.last_error().contains("line 3"),
        "{}",
        inst.last_error()
    );
    // Without a resource location, a relative path is an error that says so.
    let inst = Instance::new(&api);
    assert_eq!(inst.set_string("road", "file:profiles/bumpy.csv"), OK);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), ERROR);
    assert!(
        inst.last_error().contains("resource location"),
        "{}",
        inst.last_error()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// FMU states are tracked per instance by address: the importer's pointer is never
/// dereferenced, so double frees, freed or foreign pointers are fmi2Error with a message.
#[test]
fn freed_and_foreign_fmu_states_are_errors_not_undefined_behaviour() {
    let api = load();
    let out = outputs();
    let a = start(&api, 0.1, 5, "iso", 0.0);
    let b = start(&api, 0.1, 5, "iso", 0.0);
    a.run(100, 1e-3, &out);
    let kept = a.get_state();
    let freed = a.get_state();
    assert_ne!(kept, freed);

    // Double free: the first one nulls the slot, a copy of the old pointer is rejected.
    let mut slot = freed;
    // SAFETY: valid instance and slot; the pointer is only compared by the FMU.
    assert_eq!(unsafe { (api.free_fmu_state)(a.c, &mut slot) }, OK);
    assert!(slot.is_null());
    let mut again = freed;
    assert_eq!(unsafe { (api.free_fmu_state)(a.c, &mut again) }, ERROR);
    assert_eq!(again, freed, "a rejected free leaves the slot alone");
    let e = a.last_error();
    assert!(
        e.starts_with("fmi2FreeFMUstate: *FMUstate = 0x")
            && e.contains("not an FMU state of this instance"),
        "{e}"
    );
    // The freed pointer is unusable everywhere else too.
    assert_eq!(a.set_state(freed), ERROR);
    assert!(a.last_error().starts_with("fmi2SetFMUstate: FMUstate = 0x"));
    let mut n = 0usize;
    assert_eq!(
        unsafe { (api.serialized_fmu_state_size)(a.c, freed, &mut n) },
        ERROR
    );
    let mut buf = [0 as c_char; 16];
    assert_eq!(
        unsafe { (api.serialize_fmu_state)(a.c, freed, buf.as_mut_ptr(), buf.len()) },
        ERROR
    );
    // fmi2GetFMUstate into a slot holding a freed pointer does not write through it.
    let mut stale = freed;
    assert_eq!(unsafe { (api.get_fmu_state)(a.c, &mut stale) }, ERROR);
    assert!(a.last_error().contains("not an FMU state of this instance"));

    // A state of instance A is not one of instance B (serialize it to move it across).
    let t_b = b.time();
    assert_eq!(b.set_state(kept), ERROR);
    assert!(b.last_error().contains("not an FMU state of this instance"));
    assert_eq!(b.time(), t_b, "a rejected fmi2SetFMUstate changes nothing");
    assert_eq!(
        unsafe { (api.serialized_fmu_state_size)(b.c, kept, &mut n) },
        ERROR
    );
    let mut foreign = kept;
    assert_eq!(unsafe { (api.get_fmu_state)(b.c, &mut foreign) }, ERROR);
    assert_eq!(unsafe { (api.free_fmu_state)(b.c, &mut foreign) }, ERROR);
    assert_eq!(foreign, kept);

    // A's state is untouched by all of the above: it still restores A at t = 0.1 s.
    let ahead = a.run(50, 1e-3, &out);
    assert_eq!(a.set_state(kept), OK, "{}", a.last_error());
    assert!((a.time() - 0.1).abs() < 1e-12, "{}", a.time());
    assert_eq!(a.run(50, 1e-3, &out), ahead);
    // Moving it to B through the bytes is the supported way.
    let moved = b.deserialize(&a.serialize(kept)).unwrap();
    assert_eq!(b.set_state(moved), OK);
    assert_eq!(b.run(50, 1e-3, &out), ahead);
    a.free_state(kept);
    b.free_state(moved);
}

/// fmi2FreeInstance frees the states the importer did not free (run this test under
/// `valgrind --leak-check=full` to see no definite leak and no invalid access).
#[test]
fn freeing_an_instance_with_outstanding_fmu_states_frees_them() {
    let api = load();
    let out = outputs();
    for _ in 0..3 {
        let inst = start(&api, 0.2, 8, "iso", 60.0);
        inst.run(20, 1e-3, &out);
        let s1 = inst.get_state();
        let bytes = inst.serialize(s1);
        inst.run(20, 1e-3, &out);
        let _s2 = inst.get_state();
        let _s3 = inst.deserialize(&bytes).unwrap();
        // A state freed before the instance is not freed twice by fmi2FreeInstance.
        inst.free_state(s1);
        // fmi2Reset keeps the states: one taken before it still restores the running crossing.
        let s4 = inst.get_state();
        assert_eq!(inst.reset(), OK);
        assert_eq!(inst.set_state(s4), OK, "{}", inst.last_error());
        assert!((inst.time() - 0.04).abs() < 1e-12, "{}", inst.time());
        drop(inst); // fmi2FreeInstance with _s2, _s3 and s4 outstanding
    }
}

/// FMI 2.0 puts no condition on fmi2SetupExperiment's tolerance: any value is accepted and
/// ignored (fixed-step integrator), and logged under logAll.
#[test]
fn setup_experiment_accepts_and_ignores_any_tolerance() {
    let api = load();
    let out = outputs();
    let reference = start(&api, 0.3, 2, "iso", 0.0).run(200, 1e-3, &out);
    for tolerance in [1e-6, 0.0, -1.0, f64::NAN, f64::INFINITY] {
        let inst =
            Instance::try_new(&api, fmu::fmi::model_description::guid(), None, true).unwrap();
        configure(&inst, 0.3, 2, "iso", 0.0);
        // SAFETY: valid instance.
        let s = unsafe { (api.setup_experiment)(inst.c, 1, tolerance, 0.0, 1, 1.0) };
        assert_eq!(s, OK, "tolerance {tolerance}: {}", inst.last_error());
        let logged = format!("tolerance = {tolerance} ignored");
        assert!(
            inst.messages()
                .iter()
                .any(|m| m.category == "logAll" && m.text.starts_with(&logged)),
            "{:?}",
            inst.messages()
        );
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.exit_init(), OK);
        assert_eq!(
            inst.run(200, 1e-3, &out),
            reference,
            "tolerance {tolerance}"
        );
    }
    // Without logging nothing is said about it.
    let quiet = Instance::new(&api);
    assert_eq!(
        unsafe { (api.setup_experiment)(quiet.c, 1, -1.0, 0.0, 0, 0.0) },
        OK
    );
    assert!(quiet.messages().is_empty(), "{:?}", quiet.messages());
}
