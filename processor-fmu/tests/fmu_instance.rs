//! The FMU instance, driven in-process through the layer's `fmi2::Instance` as the C ABI
//! drives it: bit identity with `firmware_core::Processor::push` (both layouts, both filter
//! variants, k-frame steps), FMU state serialize -> deserialize -> continue, and the error
//! of every bad parameter.
mod common;

use common::*;
use firmware_core::FilterVariant;
use fmi2::{Instance, Logger};
use processor_fmu::fmi::TsdProcessorFmu;
use processor_fmu::parameters::Parameters;
use processor_fmu::variables::{config_field, value_reference, variables, Access, INPUT_NAMES};

fn vr(name: &str) -> u32 {
    value_reference(name).unwrap_or_else(|| panic!("no variable {name}"))
}

/// An initialized instance with `params` set through fmi2Set*.
fn instance(params: &Parameters) -> Instance<TsdProcessorFmu> {
    let mut inst = Instance::<TsdProcessorFmu>::new(Logger::silent(), None).unwrap();
    let c = &params.config;
    inst.set_integer(
        &[vr("sensor_count"), vr("max_gap_frames")],
        &[c.sensor_count as i32, c.max_gap_frames as i32],
    )
    .unwrap();
    inst.set_real(&[vr("sensor_spacing_m")], &[c.sensor_spacing_m])
        .unwrap();
    inst.set_string(&[vr("filter")], &[params.filter.name()])
        .unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// Output value references and names, in [`expected`]'s order.
fn output_vrs(params: &Parameters) -> Vec<(u32, &'static str)> {
    expected(params, &Default::default(), 0)
        .into_iter()
        .map(|(n, _)| (vr(n), n))
        .collect()
}

/// Reads every output (Integers as f64).
fn outputs(inst: &mut Instance<TsdProcessorFmu>, vrs: &[(u32, &str)]) -> Vec<f64> {
    vrs.iter()
        .map(|&(vr, name)| {
            if name == "status" || name == "frame_count" {
                let mut v = [0];
                inst.get_integer(&[vr], &mut v).unwrap();
                v[0] as f64
            } else {
                let mut v = [0.0];
                inst.get_real(&[vr], &mut v).unwrap();
                v[0]
            }
        })
        .collect()
}

/// Drives `inst` over `steps` of `stream` from time `t`, checking every output after every
/// step against `reference` (bit for bit); returns the time reached.
fn drive(
    inst: &mut Instance<TsdProcessorFmu>,
    params: &Parameters,
    stream: &[firmware_core::Frame],
    steps: &[(usize, u64)],
    reference: &[firmware_core::Output],
    mut frames: u32,
    mut t: f64,
) -> f64 {
    let in_vrs: Vec<u32> = INPUT_NAMES.iter().map(|n| vr(n)).collect();
    let out_vrs = output_vrs(params);
    for (&(n, k), want) in steps.iter().zip(reference) {
        inst.set_integer(&in_vrs, &inputs_of(&stream[n])).unwrap();
        let h = k as f64 * 1e-3;
        inst.do_step(t, h).unwrap();
        t += h;
        frames += k as u32;
        let got = outputs(inst, &out_vrs);
        for ((name, w), g) in expected(params, want, frames).into_iter().zip(got) {
            assert_eq!(
                g.to_bits(),
                w.to_bits(),
                "{name} after frame {} ({:?}, {} sensors): {g} vs {w}",
                frames - 1,
                params.filter,
                params.config.sensor_count
            );
        }
    }
    t
}

#[test]
fn outputs_are_bit_identical_to_processor_push() {
    for sensors in [3, 5] {
        let stream = stream(sensors as usize, 3000);
        for filter in FilterVariant::ALL {
            let params = parameters(sensors, filter);
            for steps in [
                (0..stream.len()).map(|n| (n, 1)).collect::<Vec<_>>(),
                steps(stream.len()),
            ] {
                let reference = reference(&params, &stream, &steps);
                // The run is not trivial: indicators valid, filtered values non-zero,
                // frames rejected.
                assert!(reference.iter().any(|o| o.status & 1 != 0));
                assert!(reference.iter().any(|o| o.status & 16 != 0));
                assert!(reference.iter().any(|o| o.filtered_fixed_q14[0] != 0));
                let mut inst = instance(&params);
                drive(&mut inst, &params, &stream, &steps, &reference, 0, 0.0);
            }
        }
    }
}

#[test]
fn before_the_first_step_every_output_is_zero_and_the_delay_is_constant() {
    let params = Parameters::default();
    let mut inst = instance(&params);
    let vrs = output_vrs(&params);
    assert!(outputs(&mut inst, &vrs).iter().all(|v| *v == 0.0));
    let mut delay = [0.0];
    inst.get_real(&[vr("filter_group_delay")], &mut delay)
        .unwrap();
    assert_eq!(
        delay[0],
        firmware_core::butterworth::group_delay_samples() / 1000.0
    );
}

#[test]
fn a_serialized_state_continues_bit_for_bit() {
    let params = parameters(5, FilterVariant::F32);
    let stream = stream(5, 2500);
    let steps = steps(stream.len());
    let reference = reference(&params, &stream, &steps);
    let cut = steps.iter().position(|&(n, _)| n >= 1050).unwrap();
    let mut inst = instance(&params);
    let t = drive(
        &mut inst,
        &params,
        &stream,
        &steps[..cut],
        &reference[..cut],
        0,
        0.0,
    );
    let frames = steps[cut].0 as u32;
    // Serialize, deserialize into a fresh instance with other parameters, restore.
    let handle = {
        let s = inst.snapshot();
        inst.fmu_states_mut().insert(s)
    };
    let bytes = inst.serialize(handle).unwrap();
    let mut other = instance(&parameters(3, FilterVariant::Q31));
    let stored = other.deserialize(&bytes).unwrap();
    other.restore(stored);
    drive(
        &mut other,
        &params,
        &stream,
        &steps[cut..],
        &reference[cut..],
        frames,
        t,
    );
    // A corrupted byte is refused.
    let mut bad = bytes.clone();
    bad[bytes.len() / 2] ^= 0x40;
    assert!(other.deserialize(&bad).is_err());
}

#[test]
fn every_bad_parameter_is_an_error_naming_it_and_its_range() {
    let mut inst = Instance::<TsdProcessorFmu>::new(Logger::silent(), None).unwrap();
    for (vr, var) in variables().iter().enumerate() {
        let vr = vr as u32;
        match (var.access, config_field(var)) {
            (Access::Real { .. }, Some(f)) => {
                let b = f.bounds();
                for bad in [b.min - b.min.abs() * 1e-3 - 1e-300, b.max * 1.001, f64::NAN] {
                    let e = inst.set_real(&[vr], &[bad]).unwrap_err();
                    assert!(
                        e.message.starts_with(&format!("{} = ", var.name)),
                        "{}",
                        e.message
                    );
                    assert!(e.message.contains(&format!("{}", b.max)), "{}", e.message);
                }
            }
            (Access::Integer { .. }, Some(f)) => {
                let b = f.bounds();
                for bad in [-1, b.max as i32 + 1] {
                    let e = inst.set_integer(&[vr], &[bad]).unwrap_err();
                    assert!(
                        e.message.starts_with(&format!("{} = {bad}", var.name)),
                        "{}",
                        e.message
                    );
                }
            }
            (Access::String { .. }, _) => {
                let e = inst.set_string(&[vr], &["nonsense"]).unwrap_err();
                assert!(
                    e.message
                        .starts_with(&format!("{} = \"nonsense\": must be", var.name)),
                    "{}",
                    e.message
                );
            }
            _ => {}
        }
    }
    let e = inst.set_integer(&[vr("sensor_count")], &[4]).unwrap_err();
    assert_eq!(e.message, "sensor_count = 4: must be 3 or 5");
    // A vector set is atomic: the good value before the bad one is not kept.
    assert!(inst
        .set_real(&[vr("sensor_spacing_m"), vr("pitch_max_rad")], &[2.0, 9.0])
        .is_err());
    let mut v = [0.0];
    inst.get_real(&[vr("sensor_spacing_m")], &mut v).unwrap();
    assert_eq!(v[0], 1.0);
    // Type, output and unknown value reference errors.
    let e = inst.set_real(&[vr("sensor_count")], &[3.0]).unwrap_err();
    assert!(
        e.message
            .contains("(sensor_count) is an Integer variable, fmi2SetReal"),
        "{}",
        e.message
    );
    let e = inst.set_real(&[vr("curvature_raw")], &[0.0]).unwrap_err();
    assert!(
        e.message.contains("(curvature_raw) is an output"),
        "{}",
        e.message
    );
    assert!(inst
        .set_real(&[999], &[0.0])
        .unwrap_err()
        .message
        .contains("unknown value reference 999"));
    // Cross-field validity at fmi2ExitInitializationMode: firmware-core's message.
    inst.set_real(&[vr("sensor_spacing_m")], &[10.0]).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let e = inst.exit_initialization_mode().unwrap_err();
    assert_eq!(
        e.message,
        "pitch_max_rad = 0.05: sensor_spacing_m * pitch_max_rad must be below 2^17 sensor counts"
    );
}

#[test]
fn a_step_that_is_not_whole_frames_is_an_error_naming_h_and_the_period() {
    let mut inst = instance(&Parameters::default());
    let e = inst.do_step(0.0, 0.0015).unwrap_err();
    assert!(e.message.contains("h = 0.0015 s"), "{}", e.message);
    assert!(e.message.contains("0.001 s"), "{}", e.message);
    // Parameters are fixed now, inputs are not.
    let e = inst
        .set_real(&[vr("sensor_spacing_m")], &[2.0])
        .unwrap_err();
    assert!(e.message.contains("fixed parameter"), "{}", e.message);
    inst.set_integer(&[vr("h1_counts")], &[5]).unwrap();
}
