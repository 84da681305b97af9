//! The FMU through its C ABI, loaded with libloading as an importer would: crossings,
//! states, reset, steps, logging, resources. Refusals and errors: `fmi_abi_errors.rs`.
#[path = "fmi_importer.rs"]
mod importer;

use fmu::model::{Noise, Params, RoadKind, Simulation};
use importer::*;
use std::ffi::{c_char, CString};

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
    let other = new_instance(&api);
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
    // Instantiated again: no steps (refused: the error state, left by another fmi2Reset), a
    // new experiment, parameters back at their start values.
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    assert_eq!(inst.reset(), OK);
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
    let quiet = new_instance(&api);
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
    assert_eq!(
        unsafe { (api.set_debug_logging)(quiet.component(), 1, 1, &p) },
        OK
    );
    assert_eq!(quiet.reset(), OK);
    let last = quiet.messages().pop().unwrap();
    assert_eq!(
        (last.category.as_str(), last.text.as_str()),
        ("logEvents", "fmi2Reset: back to Instantiated")
    );
    // Everything off: not even errors.
    // SAFETY: nCategories 0, categories unused.
    assert_eq!(
        unsafe { (api.set_debug_logging)(quiet.component(), 0, 0, std::ptr::null()) },
        OK
    );
    let n = quiet.messages().len();
    assert_eq!(quiet.do_step(0.0, 1e-3), ERROR);
    assert_eq!(quiet.messages().len(), n);
    // Unknown or NULL categories.
    let bad = CString::new("logNothing").unwrap();
    let p = bad.as_ptr();
    assert_eq!(
        unsafe { (api.set_debug_logging)(quiet.component(), 1, 1, &p) },
        ERROR
    );
    let null: *const c_char = std::ptr::null();
    assert_eq!(
        unsafe { (api.set_debug_logging)(quiet.component(), 1, 1, &null) },
        ERROR
    );
    assert_eq!(
        unsafe { (api.set_debug_logging)(quiet.component(), 1, 2, std::ptr::null()) },
        ERROR
    );

    let loud = try_instance(&api, fmu::fmi::model_description::guid(), None, true).unwrap();
    assert_eq!(loud.setup(None), OK);
    assert!(loud
        .messages()
        .iter()
        .any(|m| m.category == "logAll" && m.text == "fmi2SetupExperiment"));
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
        let inst =
            try_instance(&api, fmu::fmi::model_description::guid(), Some(&uri), false).unwrap();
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
    let inst = new_instance(&api);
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

/// FMI 2.0 puts no condition on fmi2SetupExperiment's tolerance: any value is accepted and
/// ignored (fixed-step integrator), and logged under logAll.
#[test]
fn setup_experiment_accepts_and_ignores_any_tolerance() {
    let api = load();
    let out = outputs();
    let reference = start(&api, 0.3, 2, "iso", 0.0).run(200, 1e-3, &out);
    for tolerance in [1e-6, 0.0, -1.0, f64::NAN, f64::INFINITY] {
        let inst = try_instance(&api, fmu::fmi::model_description::guid(), None, true).unwrap();
        configure(&inst, 0.3, 2, "iso", 0.0);
        // SAFETY: valid instance.
        let s = unsafe { (api.setup_experiment)(inst.component(), 1, tolerance, 0.0, 1, 1.0) };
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
    let quiet = new_instance(&api);
    assert_eq!(
        unsafe { (api.setup_experiment)(quiet.component(), 1, -1.0, 0.0, 0, 0.0) },
        OK
    );
    assert!(quiet.messages().is_empty(), "{:?}", quiet.messages());
}
