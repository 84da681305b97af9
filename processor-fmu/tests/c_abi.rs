//! TsdProcessor through the C ABI of the built shared library, as an importer drives it:
//! outputs bit-identical to `Processor::push` with mixed k-frame steps, an FMU state
//! serialized and read back continues identically, errors are logged naming the variable /
//! the step and put the instance in the error state.
mod abi;
mod common;

use abi::{load, new_instance, Raw, ERROR, OK};
use common::*;
use firmware_core::FilterVariant;
use processor_fmu::variables::{value_reference, INPUT_NAMES};

fn vr(name: &str) -> u32 {
    value_reference(name).unwrap_or_else(|| panic!("no variable {name}"))
}

#[test]
fn c_abi_outputs_are_bit_identical_and_states_resume() {
    let api = load();
    let params = parameters(5, FilterVariant::Q31);
    let stream = stream(5, 2500);
    let steps = steps(stream.len());
    let reference = reference(&params, &stream, &steps);
    let inst = new_instance(&api);
    assert_eq!(inst.initialize(), OK);
    let in_vrs: Vec<u32> = INPUT_NAMES.iter().map(|n| vr(n)).collect();
    let names: Vec<&str> = expected(&params, &Default::default(), 0)
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    let (int_names, real_names): (Vec<&str>, Vec<&str>) = names
        .iter()
        .partition(|n| **n == "status" || **n == "frame_count");
    let int_vrs: Vec<u32> = int_names.iter().map(|n| vr(n)).collect();
    let real_vrs: Vec<u32> = real_names.iter().map(|n| vr(n)).collect();
    let (mut t, mut frames) = (0.0, 0u32);
    let mut saved = None;
    let mut k_index = 0;
    let mut rewound = false;
    while k_index < steps.len() {
        let (n, k) = steps[k_index];
        if n >= 1200 && saved.is_none() {
            saved = Some((inst.serialize(), t, frames, k_index));
        }
        assert_eq!(inst.set_integer(&in_vrs, &inputs_of(&stream[n])), OK);
        assert_eq!(inst.do_step(t, k as f64 * 1e-3), OK);
        t += k as f64 * 1e-3;
        frames += k as u32;
        let mut reals = vec![0.0; real_vrs.len()];
        let mut ints = vec![0; int_vrs.len()];
        assert_eq!(inst.get_real(&real_vrs, &mut reals), OK);
        assert_eq!(inst.get_integer(&int_vrs, &mut ints), OK);
        let want = expected(&params, &reference[k_index], frames);
        for (name, w) in want {
            let got = match real_names.iter().position(|n| *n == name) {
                Some(i) => reals[i],
                None => ints[int_names.iter().position(|n| *n == name).unwrap()] as f64,
            };
            assert_eq!(got.to_bits(), w.to_bits(), "{name} at step {k_index}");
        }
        k_index += 1;
        // Once, after the run: rewind to the serialized state and run the rest again.
        if k_index == steps.len() && !rewound {
            let (bytes, t0, f0, i0) = saved.clone().expect("saved at frame 1200");
            assert_eq!(inst.deserialize(&bytes), OK, "{}", inst.last_message());
            (t, frames, k_index) = (t0, f0, i0);
            rewound = true;
        }
    }
}

#[test]
fn c_abi_errors_are_logged_and_enter_the_error_state() {
    let api = load();
    let inst = new_instance(&api);
    assert_eq!(inst.set_real(&[vr("sensor_spacing_m")], &[20.0]), ERROR);
    let m = inst.last_message();
    assert!(
        m.contains("fmi2SetReal") && m.contains("sensor_spacing_m = 20: must be in [0.1, 10] m"),
        "{m}"
    );
    let inst = new_instance(&api);
    assert_eq!(inst.set_string(vr("filter"), "float"), ERROR);
    assert!(
        inst.last_message().contains("filter = \"float\""),
        "{}",
        inst.last_message()
    );

    let inst = new_instance(&api);
    assert_eq!(inst.initialize(), OK);
    assert_eq!(inst.do_step(0.0, 2.5e-3), ERROR);
    let m = inst.last_message();
    assert!(
        m.contains("fmi2DoStep") && m.contains("h = 0.0025 s"),
        "{m}"
    );
    // The error state: only reset (or a state) leaves it.
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    // SAFETY: valid instance.
    assert_eq!(unsafe { (api.reset)(inst.component()) }, OK);
    assert_eq!(inst.initialize(), OK);
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
}
