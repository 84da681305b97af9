//! TsdBridge through FMI 3.0: the built `libfmu.so` (the binary of both FMUs) loaded with
//! `fmi3::import`, as an importer loads `binaries/x86_64-linux/TsdBridge.so`. A crossing equals
//! the FMI 2.0 ABI's bit for bit; every refusal of the FMI 2.0 ABI tests has its FMI 3.0 twin
//! (calls in the wrong state, bad value references, out-of-range values, foreign and corrupt
//! states), each a status and a message, never a crash.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use fmi3::ffi::{FMI3_ERROR, FMI3_OK};
use fmi3::import::{instantiate, ImportError, ImportedInstance, Library};
use fmu::fmi::model_description::fmi3_description;
use fmu::fmi::variables::{BaseType, Causality, VARIABLES};
use std::ffi::CString;

fn load() -> Library {
    Library::open(&fmi3::import::cdylib_next_to_exe("fmu")).expect("load libfmu.so")
}

fn token() -> &'static str {
    &fmi3_description().instantiation_token
}

fn vr(name: &str) -> u32 {
    fmu::fmi::variables::value_reference(name).unwrap_or_else(|| panic!("no variable {name}"))
}

fn new_instance(lib: &Library) -> ImportedInstance<'_> {
    instantiate(lib.functions(), "test", token(), None, false).expect("instantiate")
}

/// The message of a refused call, which must start with `function`.
fn refused<T: std::fmt::Debug>(r: Result<T, ImportError>, function: &str, needle: &str) {
    let e = r.expect_err("must be refused").to_string();
    assert!(
        e.starts_with(&format!("{function} returned fmi3Error")) && e.contains(needle),
        "{e}"
    );
}

/// Every output's value now: (Float64 bits, Int32, UInt32) in table order.
fn sample(inst: &mut ImportedInstance) -> Vec<u64> {
    let mut out = Vec::new();
    for (i, row) in VARIABLES.iter().enumerate() {
        if row.causality() != Causality::Output {
            continue;
        }
        let vr = [i as u32];
        match (row.var_type(), row.unsigned) {
            (BaseType::Real, _) => {
                let mut v = [0.0];
                inst.get_float64(&vr, &mut v).unwrap();
                out.push(v[0].to_bits());
            }
            (BaseType::Integer, false) => {
                let mut v = [0];
                inst.get_int32(&vr, &mut v).unwrap();
                out.push(v[0] as u32 as u64);
            }
            (BaseType::Integer, true) => {
                let mut v = [0];
                inst.get_uint32(&vr, &mut v).unwrap();
                out.push(v[0] as u64);
            }
            _ => unreachable!("outputs are Real or Integer"),
        }
    }
    out
}

/// The same outputs through the FMI 2.0 ABI of the same binary.
fn sample2(inst: &mut fmi2::import::ImportedInstance) -> Vec<u64> {
    let mut out = Vec::new();
    for (i, row) in VARIABLES.iter().enumerate() {
        if row.causality() != Causality::Output {
            continue;
        }
        let vr = [i as u32];
        match row.var_type() {
            BaseType::Real => {
                let mut v = [0.0];
                inst.get_real(&vr, &mut v).unwrap();
                out.push(v[0].to_bits());
            }
            _ => {
                let mut v = [0];
                inst.get_integer(&vr, &mut v).unwrap();
                out.push(v[0] as u32 as u64);
            }
        }
    }
    out
}

#[test]
fn exports_every_fmi3_function_and_both_abis_from_one_binary() {
    let lib = load();
    assert_eq!(lib.functions().version(), "3.0");
    assert_eq!(fmi3::ffi::FUNCTION_NAMES.len(), 75);
    let fmi2 = fmi2::import::Library::open(&fmi2::import::cdylib_next_to_exe("fmu")).unwrap();
    assert_eq!(fmi2.version(), "2.0");
    assert_ne!(token(), fmu::fmi::model_description::guid());
}

#[test]
fn the_paper_crossing_through_fmi3_equals_fmi2_bit_for_bit() {
    let lib3 = load();
    let lib2 = fmi2::import::Library::open(&fmi2::import::cdylib_next_to_exe("fmu")).unwrap();
    let mut a = new_instance(&lib3);
    let mut b = lib2
        .instantiate(&fmi2::import::Instantiation::new(
            "test",
            fmu::fmi::model_description::guid(),
        ))
        .unwrap();
    // Noise on: the seed's streams must agree as well.
    a.set_float64(&[vr("snr")], &[75.0]).unwrap();
    b.set_real(&[vr("snr")], &[75.0]).unwrap();
    a.set_int32(&[vr("seed")], &[7]).unwrap();
    b.set_integer(&[vr("seed")], &[7]).unwrap();
    a.enter_initialization_mode(0.0, Some(6.2)).unwrap();
    b.setup_experiment(0.0, Some(6.2)).unwrap();
    b.enter_initialization_mode().unwrap();
    a.exit_initialization_mode().unwrap();
    b.exit_initialization_mode().unwrap();
    assert_eq!(sample(&mut a), sample2(&mut b), "t = 0");
    let time = fmi3::model::time_value_reference::<fmu::fmi::instance::TsdBridge>();
    assert_eq!(time, VARIABLES.len() as u32);
    let mut odometer_max = 0u32;
    for k in 0..6200 {
        let t = k as f64 * 1e-3;
        let step = a.do_step(t, 1e-3).unwrap();
        b.do_step(t, 1e-3).unwrap();
        assert!(!step.event_handling_needed && !step.early_return);
        assert_eq!(step.last_successful_time, t + 1e-3);
        assert_eq!(step.terminate_simulation, k == 6199, "step {k}");
        let s = sample(&mut a);
        assert_eq!(s, sample2(&mut b), "step {}", k + 1);
        let mut odo = [0u32];
        a.get_uint32(&[vr("odometer_counts")], &mut odo).unwrap();
        odometer_max = odometer_max.max(odo[0]);
        let mut t_now = [0.0];
        a.get_float64(&[time], &mut t_now).unwrap();
        assert_eq!(t_now[0], t + 1e-3);
    }
    // 124 m at 1 µm per count.
    assert_eq!(odometer_max, 124_000_000);
    a.terminate().unwrap();
    let mut damage = [f64::NAN];
    a.get_float64(&[vr("damage")], &mut damage).unwrap();
    assert_eq!(damage[0], 0.0);
    assert_eq!(a.get_string(&[vr("road")]).unwrap(), ["iso"]);
}

#[test]
fn a_state_saved_half_way_and_restored_ends_bit_identical() {
    let lib = load();
    let mut a = new_instance(&lib);
    a.set_float64(&[vr("damage")], &[0.3]).unwrap();
    a.enter_initialization_mode(0.0, None).unwrap();
    a.exit_initialization_mode().unwrap();
    for k in 0..3000 {
        a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let half = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&half).unwrap();
    for k in 3000..6200 {
        a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let end = sample(&mut a);
    // In memory.
    a.set_fmu_state(&half).unwrap();
    for k in 3000..6200 {
        a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    assert_eq!(sample(&mut a), end);
    // Serialized, into a fresh instance.
    let mut b = new_instance(&lib);
    let s = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&s).unwrap();
    for k in 3000..6200 {
        b.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    assert_eq!(sample(&mut b), end);
}

#[test]
fn instantiation_refuses_a_wrong_token_event_mode_and_model_exchange() {
    let lib = load();
    let e = instantiate(lib.functions(), "x", "{0}", None, false)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("instantiationToken = \"{0}\" does not match"),
        "{e}"
    );
    // The FMI 2.0 GUID is another FMU's token.
    let e = instantiate(
        lib.functions(),
        "x",
        fmu::fmi::model_description::guid(),
        None,
        false,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("does not match"), "{e}");
    let e = instantiate(lib.functions(), "", token(), None, false)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("instanceName is empty"), "{e}");
    let name = CString::new("x").unwrap();
    let tok = CString::new(token()).unwrap();
    let f = lib.functions();
    // SAFETY: valid strings; the callbacks are NULL (nothing is logged).
    unsafe {
        let c = (f.instantiate_co_simulation)(
            name.as_ptr(),
            tok.as_ptr(),
            std::ptr::null(),
            false,
            false,
            true,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            None,
        );
        assert!(c.is_null(), "eventModeUsed is refused");
        let c = (f.instantiate_model_exchange)(
            name.as_ptr(),
            tok.as_ptr(),
            std::ptr::null(),
            false,
            false,
            std::ptr::null_mut(),
            None,
        );
        assert!(c.is_null(), "Model Exchange is not provided");
        // A NULL instance is an error, never a crash.
        assert_eq!((f.reset)(std::ptr::null_mut()), FMI3_ERROR);
        let (mut e, mut t, mut r, mut l) = (false, false, false, 0.0);
        assert_eq!(
            (f.do_step)(
                std::ptr::null_mut(),
                0.0,
                1e-3,
                false,
                &mut e,
                &mut t,
                &mut r,
                &mut l
            ),
            FMI3_ERROR
        );
        (f.free_instance)(std::ptr::null_mut());
    }
}

#[test]
fn calls_in_the_wrong_state_are_errors_and_only_reset_or_a_state_leave_the_error_state() {
    let lib = load();
    let mut a = new_instance(&lib);
    refused(
        a.do_step(0.0, 1e-3),
        "fmi3DoStep",
        "not allowed in phase Instantiated (illegal call sequence; allowed in: StepMode)",
    );
    refused(
        a.exit_initialization_mode(),
        "fmi3ExitInitializationMode",
        "phase Error",
    );
    let e = a.terminate().unwrap_err().to_string();
    assert!(
        e.contains("only fmi3Reset, fmi3SetFMUState or fmi3FreeInstance leave it")
            && e.contains("\"fmi3DoStep: not allowed in phase Instantiated"),
        "the first cause is named: {e}"
    );
    a.reset().unwrap();
    a.enter_initialization_mode(0.0, Some(1.0)).unwrap();
    refused(
        a.enter_initialization_mode(0.0, None),
        "fmi3EnterInitializationMode",
        "not allowed in phase InitializationMode",
    );
    a.reset().unwrap();
    a.enter_initialization_mode(0.0, Some(0.5)).unwrap();
    a.exit_initialization_mode().unwrap();
    let good = a.get_fmu_state().unwrap();
    refused(
        a.set_float64(&[vr("damage")], &[0.1]),
        "fmi3SetFloat64",
        "damage is a fixed parameter: it can only be set before fmi3ExitInitializationMode",
    );
    refused(a.do_step(0.0, 1e-3), "fmi3DoStep", "phase Error");
    a.set_fmu_state(&good).unwrap();
    a.do_step(0.0, 1e-3).unwrap();
    refused(
        a.do_step(0.5, 1e-3),
        "fmi3DoStep",
        "currentCommunicationPoint = 0.5 s, but the FMU is at t = 0.001 s",
    );
    a.set_fmu_state(&good).unwrap();
    refused(
        a.do_step(0.0, 0.6),
        "fmi3DoStep",
        "past the stop time 0.5 s given to fmi3EnterInitializationMode",
    );
    a.set_fmu_state(&good).unwrap();
    refused(
        a.do_step(0.0, 0.0),
        "fmi3DoStep",
        "communicationStepSize = 0",
    );
    a.set_fmu_state(&good).unwrap();
    // Functions of other interface types and capabilities are refused with the reason.
    let f = a.functions();
    // SAFETY: a live instance.
    assert_eq!(unsafe { (f.enter_event_mode)(a.instance()) }, FMI3_ERROR);
    assert!(a.log().last().unwrap().contains("hasEventMode = false"));
    a.set_fmu_state(&good).unwrap();
    // SAFETY: a live instance.
    assert_eq!(unsafe { (f.enter_step_mode)(a.instance()) }, FMI3_ERROR);
    a.reset().unwrap();
    a.enter_initialization_mode(0.0, None).unwrap();
    a.exit_initialization_mode().unwrap();
    a.do_step(0.0, 1e-3).unwrap();
    a.terminate().unwrap();
    refused(a.do_step(1e-3, 1e-3), "fmi3DoStep", "phase Terminated");
}

#[test]
fn bad_value_references_types_counts_and_values_are_errors() {
    let lib = load();
    let mut a = new_instance(&lib);
    let n = VARIABLES.len() as u32;
    refused(
        a.set_float64(&[n + 1], &[1.0]),
        "fmi3SetFloat64",
        &format!("unknown value reference {} (valid: 0..={n})", n + 1),
    );
    a.reset().unwrap();
    refused(
        a.set_float64(&[n], &[1.0]),
        "fmi3SetFloat64",
        "(time) is the independent variable: it cannot be set",
    );
    a.reset().unwrap();
    refused(
        a.set_float64(&[vr("seed")], &[1.0]),
        "fmi3SetFloat64",
        "(seed) is an Int32 variable, fmi3SetFloat64 cannot access it",
    );
    a.reset().unwrap();
    a.enter_initialization_mode(0.0, None).unwrap();
    let mut u = [0u32];
    refused(
        a.get_uint32(&[vr("h1_counts")], &mut u),
        "fmi3GetUInt32",
        "(h1_counts) is an Int32 variable",
    );
    a.reset().unwrap();
    a.enter_initialization_mode(0.0, None).unwrap();
    let mut i = [0i32];
    refused(
        a.get_int32(&[vr("odometer_counts")], &mut i),
        "fmi3GetInt32",
        "(odometer_counts) is a UInt32 variable",
    );
    a.reset().unwrap();
    refused(
        a.set_float64(&[vr("x_front")], &[1.0]),
        "fmi3SetFloat64",
        "is an output: it cannot be set",
    );
    a.reset().unwrap();
    // Types the FMU has no variable of.
    a.enter_initialization_mode(0.0, None).unwrap();
    let f = a.functions();
    let one = [vr("damage")];
    let mut x = [0f32];
    // SAFETY: a live instance, valid arrays of the counts given.
    let s = unsafe { (f.get_float32)(a.instance(), one.as_ptr(), 1, x.as_mut_ptr(), 1) };
    assert_eq!(s, FMI3_ERROR);
    assert!(
        a.log()
            .last()
            .unwrap()
            .contains("(damage) is a Float64 variable, fmi3GetFloat32 cannot access it"),
        "{:?}",
        a.log()
    );
    a.reset().unwrap();
    // nValues must equal nValueReferences (every variable is a scalar).
    let v = [0.3, 0.4];
    // SAFETY: as above; nValues = 2 for one value reference.
    let s = unsafe { (f.set_float64)(a.instance(), one.as_ptr(), 1, v.as_ptr(), 2) };
    assert_eq!(s, FMI3_ERROR);
    assert!(a.log().last().unwrap().contains("nValues = 2"));
    a.reset().unwrap();
    // SAFETY: NULL values with one value reference.
    let s = unsafe { (f.set_float64)(a.instance(), one.as_ptr(), 1, std::ptr::null(), 1) };
    assert_eq!(s, FMI3_ERROR);
    assert!(a.log().last().unwrap().contains("values is NULL"));
    a.reset().unwrap();
    // Out-of-range values: the model's own checks and messages.
    for (name, value, needle) in [
        ("damage", 1.5, "damage = 1.5: must be in [0, 1)"),
        ("damage", f64::NAN, "damage = NaN: must be in [0, 1)"),
        ("speed", -1.0, "speed = -1"),
    ] {
        refused(
            a.set_float64(&[vr(name)], &[value]),
            "fmi3SetFloat64",
            needle,
        );
        a.reset().unwrap();
    }
    for (name, value, needle) in [
        ("sensors", 4, "sensors = 4: must be 3 or 5"),
        ("seed", -5, "must be in [0, 2147483647]"),
    ] {
        refused(a.set_int32(&[vr(name)], &[value]), "fmi3SetInt32", needle);
        a.reset().unwrap();
    }
    refused(
        a.set_string(&[vr("road")], &["gravel"]),
        "fmi3SetString",
        "road = \"gravel\"",
    );
    a.reset().unwrap();
    // A vector set with one bad value changes nothing.
    refused(
        a.set_float64(&[vr("damage"), vr("crack_position")], &[0.3, -1.0]),
        "fmi3SetFloat64",
        "crack_position",
    );
    a.reset().unwrap();
    a.enter_initialization_mode(0.0, None).unwrap();
    let mut d = [f64::NAN];
    a.get_float64(&[vr("damage")], &mut d).unwrap();
    assert_eq!(d[0], 0.0);
    // Cross-field conditions at fmi3ExitInitializationMode.
    a.reset().unwrap();
    a.set_float64(&[vr("snr"), vr("noise_std")], &[75.0, 5e-6])
        .unwrap();
    a.enter_initialization_mode(0.0, None).unwrap();
    refused(
        a.exit_initialization_mode(),
        "fmi3ExitInitializationMode",
        "snr and noise_std",
    );
}

#[test]
fn foreign_corrupt_and_freed_states_are_errors() {
    let lib3 = load();
    let lib2 = fmi2::import::Library::open(&fmi2::import::cdylib_next_to_exe("fmu")).unwrap();
    let mut a = new_instance(&lib3);
    a.enter_initialization_mode(0.0, None).unwrap();
    a.exit_initialization_mode().unwrap();
    a.do_step(0.0, 0.01).unwrap();
    let st = a.get_fmu_state().unwrap();
    let good = a.serialize_fmu_state(&st).unwrap();
    // An FMI 2.0 state of the same model is another FMU's: its GUID is not the token.
    let mut b = lib2
        .instantiate(&fmi2::import::Instantiation::new(
            "two",
            fmu::fmi::model_description::guid(),
        ))
        .unwrap();
    b.setup_experiment(0.0, None).unwrap();
    b.enter_initialization_mode().unwrap();
    b.exit_initialization_mode().unwrap();
    let s2 = b.get_fmu_state().unwrap();
    let fmi2_bytes = b.serialize_fmu_state(&s2).unwrap();
    refused(
        a.deserialize_fmu_state(&fmi2_bytes),
        "fmi3DeserializeFMUState",
        "saved by another FMU or version",
    );
    a.set_fmu_state(&st).unwrap();
    // And the FMI 3.0 bytes are refused by the FMI 2.0 instance.
    let e = b.deserialize_fmu_state(&good).unwrap_err().to_string();
    assert!(e.contains("saved by another FMU or version"), "{e}");
    // Corrupt bytes: every flipped byte is caught before the model sees it.
    for i in (0..good.len()).step_by(97) {
        let mut bad = good.clone();
        bad[i] ^= 0x5a;
        let e = a.deserialize_fmu_state(&bad).unwrap_err().to_string();
        assert!(
            e.contains("checksum") || e.contains("magic"),
            "byte {i}: {e}"
        );
        a.set_fmu_state(&st).unwrap();
    }
    refused(
        a.deserialize_fmu_state(&good[..good.len() / 2]),
        "fmi3DeserializeFMUState",
        "malformed state",
    );
    a.set_fmu_state(&st).unwrap();
    // A handle the instance did not issue, or freed, is an error.
    let f = a.functions();
    let mut forged = [0u64; 8];
    // SAFETY: the handle is only compared with the issued ones.
    let s = unsafe { (f.set_fmu_state)(a.instance(), forged.as_mut_ptr().cast()) };
    assert_eq!(s, FMI3_ERROR);
    a.reset().unwrap();
    let handle = st.handle();
    a.free_fmu_state(st).unwrap();
    // SAFETY: as above.
    let s = unsafe { (f.set_fmu_state)(a.instance(), handle) };
    assert_eq!(s, FMI3_ERROR);
    // The good bytes bring the instance back.
    a.reset().unwrap();
    let st = a.deserialize_fmu_state(&good).unwrap();
    a.set_fmu_state(&st).unwrap();
    let f = a.functions();
    let (mut e, mut t, mut r, mut l) = (false, false, false, 0.0);
    // SAFETY: a live instance, valid out-pointers.
    let s = unsafe {
        (f.do_step)(
            a.instance(),
            0.01,
            0.01,
            false,
            &mut e,
            &mut t,
            &mut r,
            &mut l,
        )
    };
    assert_eq!(s, FMI3_OK);
    assert_eq!(l, 0.02);
}

#[test]
fn log_categories_are_switched_by_name() {
    let lib = load();
    let mut a = instantiate(lib.functions(), "log", token(), None, true).unwrap();
    assert!(a.log()[0].contains("fmi3InstantiateCoSimulation: instance created"));
    a.set_debug_logging(false, &["logEvents", "logAll"])
        .unwrap();
    let n = a.log().len();
    a.enter_initialization_mode(0.0, None).unwrap();
    a.exit_initialization_mode().unwrap();
    assert_eq!(a.log().len(), n, "logEvents is off");
    a.reset().unwrap();
    a.set_debug_logging(true, &["logEvents"]).unwrap();
    a.enter_initialization_mode(0.0, None).unwrap();
    a.exit_initialization_mode().unwrap();
    assert!(a.log().last().unwrap().contains("initialized at t = 0 s"));
    refused(
        a.set_debug_logging(true, &["logNothing"]),
        "fmi3SetDebugLogging",
        "unknown log category \"logNothing\"",
    );
}
