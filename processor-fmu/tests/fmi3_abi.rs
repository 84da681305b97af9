//! TsdProcessor through FMI 3.0: the built shared library (the binary of both FMUs) loaded
//! with `fmi3::import`. Outputs bit-identical to `Processor::push` with mixed k-frame steps and
//! the odometer as a UInt32, a state serialized half-way continues identically, and the FMI 2.0
//! C-ABI test's refusals have their FMI 3.0 twins.
mod common;

use common::*;
use firmware_core::FilterVariant;
use fmi3::import::{instantiate, ImportError, ImportedInstance, Library};
use processor_fmu::fmi::fmi3_description;
use processor_fmu::variables::{value_reference, INPUT_NAMES};

fn vr(name: &str) -> u32 {
    value_reference(name).unwrap_or_else(|| panic!("no variable {name}"))
}

fn load() -> Library {
    Library::open(&fmi3::import::cdylib_next_to_exe("processor_fmu")).expect("load the cdylib")
}

fn new_instance(lib: &Library) -> ImportedInstance<'_> {
    instantiate(
        lib.functions(),
        "test",
        &fmi3_description().instantiation_token,
        None,
        false,
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn refused<T: std::fmt::Debug>(r: Result<T, ImportError>, function: &str, needle: &str) {
    let e = r.expect_err("must be refused").to_string();
    assert!(
        e.starts_with(&format!("{function} returned fmi3Error")) && e.contains(needle),
        "{e}"
    );
}

/// Sets the frame's inputs: six Int32 channels and the UInt32 odometer.
fn set_inputs(inst: &mut ImportedInstance, inputs: [i32; 7]) {
    let int_vrs: Vec<u32> = INPUT_NAMES[..6].iter().map(|n| vr(n)).collect();
    inst.set_int32(&int_vrs, &inputs[..6]).unwrap();
    inst.set_uint32(&[vr(INPUT_NAMES[6])], &[inputs[6] as u32])
        .unwrap();
}

#[test]
fn fmi3_outputs_are_bit_identical_and_a_state_resumes() {
    let lib = load();
    let params = parameters(5, FilterVariant::Q31);
    let stream = stream(5, 2500);
    let steps = steps(stream.len());
    let reference = reference(&params, &stream, &steps);
    let mut inst = new_instance(&lib);
    inst.enter_initialization_mode(0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    let names: Vec<&str> = expected(&params, &Default::default(), 0)
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    let (t, mut frames) = (&mut 0.0f64, 0u32);
    let mut saved = None;
    let mut k_index = 0;
    let mut rewound = false;
    while k_index < steps.len() {
        let (n, k) = steps[k_index];
        if n >= 1200 && saved.is_none() {
            let s = inst.get_fmu_state().unwrap();
            saved = Some((inst.serialize_fmu_state(&s).unwrap(), *t, frames, k_index));
        }
        set_inputs(&mut inst, inputs_of(&stream[n]));
        inst.do_step(*t, k as f64 * 1e-3).unwrap();
        *t += k as f64 * 1e-3;
        frames += k as u32;
        for (name, w) in expected(&params, &reference[k_index], frames) {
            let got = if name == "status" || name == "frame_count" {
                let mut v = [0];
                inst.get_int32(&[vr(name)], &mut v).unwrap();
                v[0] as f64
            } else {
                let mut v = [0.0];
                inst.get_float64(&[vr(name)], &mut v).unwrap();
                v[0]
            };
            assert_eq!(got.to_bits(), w.to_bits(), "{name} at step {k_index}");
        }
        k_index += 1;
        if k_index == steps.len() && !rewound {
            let (bytes, t0, f0, i0) = saved.clone().expect("saved at frame 1200");
            let s = inst.deserialize_fmu_state(&bytes).unwrap();
            inst.set_fmu_state(&s).unwrap();
            (*t, frames, k_index) = (t0, f0, i0);
            rewound = true;
        }
    }
    assert!(rewound && names.contains(&"kurtosis_filtered"));
}

#[test]
fn the_odometer_is_a_uint32_with_the_fmi2_integer_bits() {
    let lib = load();
    let mut inst = new_instance(&lib);
    let odo = vr("odometer_counts");
    inst.set_uint32(&[odo], &[u32::MAX]).unwrap();
    inst.enter_initialization_mode(0.0, None).unwrap();
    let mut v = [0u32];
    inst.get_uint32(&[odo], &mut v).unwrap();
    assert_eq!(v[0], u32::MAX);
    let mut i = [0i32];
    refused(
        inst.get_int32(&[odo], &mut i),
        "fmi3GetInt32",
        "(odometer_counts) is a UInt32 variable",
    );
    assert!(fmi3_description()
        .xml
        .contains("<UInt32 name=\"odometer_counts\""));
    assert!(fmi3_description().xml.contains("<Int32 name=\"h1_counts\""));
}

#[test]
fn fmi3_errors_are_logged_and_enter_the_error_state() {
    let lib = load();
    let mut inst = new_instance(&lib);
    refused(
        inst.set_float64(&[vr("sensor_spacing_m")], &[20.0]),
        "fmi3SetFloat64",
        "sensor_spacing_m = 20: must be in [0.1, 10] m",
    );
    inst.reset().unwrap();
    refused(
        inst.set_int32(&[vr("sensor_count")], &[4]),
        "fmi3SetInt32",
        "sensor_count = 4: must be 3 or 5",
    );
    inst.reset().unwrap();
    refused(
        inst.set_string(&[vr("filter")], &["float"]),
        "fmi3SetString",
        "filter = \"float\"",
    );
    inst.reset().unwrap();
    inst.enter_initialization_mode(0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    refused(inst.do_step(0.0, 2.5e-3), "fmi3DoStep", "h = 0.0025 s");
    refused(inst.do_step(0.0, 1e-3), "fmi3DoStep", "phase Error");
    inst.reset().unwrap();
    inst.enter_initialization_mode(0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 1e-3).unwrap();
    refused(
        inst.set_int32(&[vr("sensor_count")], &[3]),
        "fmi3SetInt32",
        "sensor_count is a fixed parameter",
    );
    // Another FMU's state (the bridge's frame, or corrupt bytes) is refused.
    inst.reset().unwrap();
    refused(
        inst.deserialize_fmu_state(b"TSDBRDG1 not a processor state"),
        "fmi3DeserializeFMUState",
        "not a TsdProcessor FMU state",
    );
}
