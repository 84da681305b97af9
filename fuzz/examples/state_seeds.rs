//! Writes the state seeds: serialized FMU states from real runs (mode byte 3: the fuzz target
//! refreshes GUID and checksum), of TsdBridge in `seeds/state_bytes/*.bin` and of
//! TsdProcessor in `seeds/processor_state_bytes/*.bin`. Run from fuzz/:
//! `cargo +nightly run --example state_seeds` (again whenever a state format changes).
use ::fmi2::ffi::{Byte, FmiString, FmuState, Status, FMI2_TRUE};
use tsd_fuzz::{fmi2, tsd_bridge, tsd_processor};

fn ok(st: Status) {
    assert_eq!(st, Status::Ok);
}

fn main() {
    let (api, spec) = (tsd_bridge::api(), tsd_bridge::spec());
    for (name, road, steps) in [
        ("instantiated", "smooth", None),
        ("smooth_20_steps", "smooth", Some(20)),
        ("iso_50_steps", "iso", Some(50)),
    ] {
        let mut s = fmi2::Session::open(&api, &spec);
        let road_vr = fmu::fmi::variables::value_reference("road").unwrap();
        let text = std::ffi::CString::new(road).unwrap();
        let p: FmiString = text.as_ptr();
        ok(s.call("fmi2SetString", |a, c| unsafe {
            (a.set_string)(c, &road_vr, 1, &p)
        }));
        run(&mut s, steps, |_, _| {});
        write(&mut s, "seeds/state_bytes", name);
    }
    // The processor: readings of 5 mm + a ramp, odometer 20 m/s, after 0, 30 and 300 frames
    // (the last past the buffers' fill, so the filters hold non-zero state).
    let (api, spec) = (tsd_processor::api(), tsd_processor::spec());
    let vr = |name: &str| {
        processor_fmu::variables::variables()
            .iter()
            .position(|v| v.name == name)
            .unwrap() as u32
    };
    let inputs: Vec<u32> = [
        "h1_counts",
        "h2_counts",
        "h3_counts",
        "h4_counts",
        "h5_counts",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    let odometer = vr("odometer_counts");
    for (name, steps) in [
        ("instantiated", None),
        ("30_frames", Some(30)),
        ("300_frames", Some(300)),
    ] {
        let mut s = fmi2::Session::open(&api, &spec);
        run(&mut s, steps, |s, k| {
            let h: Vec<i32> = (0..inputs.len())
                .map(|i| 5000 + (k * (i + 1)) as i32)
                .collect();
            ok(s.call("fmi2SetInteger", |a, c| unsafe {
                (a.set_integer)(c, inputs.as_ptr(), h.len(), h.as_ptr())
            }));
            let travelled = (k as i32) * 20_000;
            ok(s.call("fmi2SetInteger", |a, c| unsafe {
                (a.set_integer)(c, &odometer, 1, &travelled)
            }));
        });
        write(&mut s, "seeds/processor_state_bytes", name);
    }
}

/// Initializes and takes `steps` steps of 1 ms, calling `inputs(s, k)` before step k.
fn run(s: &mut fmi2::Session, steps: Option<usize>, inputs: impl Fn(&mut fmi2::Session, usize)) {
    if let Some(n) = steps {
        ok(s.call("fmi2SetupExperiment", |a, c| unsafe {
            (a.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0)
        }));
        ok(s.call("fmi2EnterInitializationMode", |a, c| unsafe {
            (a.enter_initialization_mode)(c)
        }));
        ok(s.call("fmi2ExitInitializationMode", |a, c| unsafe {
            (a.exit_initialization_mode)(c)
        }));
        for k in 0..n {
            inputs(s, k);
            let t = k as f64 * 1e-3;
            ok(s.call("fmi2DoStep", |a, c| unsafe {
                (a.do_step)(c, t, 1e-3, FMI2_TRUE)
            }));
        }
    }
}

/// Serializes the current state into `dir/name.bin` (mode byte 3 first).
fn write(s: &mut fmi2::Session, dir: &str, name: &str) {
    let dir = std::path::Path::new(dir);
    std::fs::create_dir_all(dir).unwrap();
    let mut state: FmuState = std::ptr::null_mut();
    ok(s.call("fmi2GetFMUstate", |a, c| unsafe {
        (a.get_fmu_state)(c, &mut state)
    }));
    let mut size = 0;
    ok(s.call("fmi2SerializedFMUstateSize", |a, c| unsafe {
        (a.serialized_fmu_state_size)(c, state, &mut size)
    }));
    let mut bytes = vec![3u8; size + 1];
    ok(s.call("fmi2SerializeFMUstate", |a, c| unsafe {
        (a.serialize_fmu_state)(c, state, bytes[1..].as_mut_ptr() as *mut Byte, size)
    }));
    std::fs::write(dir.join(format!("{name}.bin")), &bytes).unwrap();
    println!("{}/{name}: {size} bytes", dir.display());
}
