//! Writes the state_bytes seeds: serialized FMU states of TsdBridge from real runs (mode byte
//! 3: the fuzz target refreshes GUID and checksum), `seeds/state_bytes/*.bin`. Run from fuzz/:
//! `cargo +nightly run --example state_seeds` (again whenever the state format changes).
use ::fmi2::ffi::{Byte, FmiString, FmuState, Status, FMI2_TRUE};
use tsd_fuzz::{fmi2, tsd_bridge};

fn main() {
    let (api, spec) = (tsd_bridge::api(), tsd_bridge::spec());
    let dir = std::path::Path::new("seeds/state_bytes");
    std::fs::create_dir_all(dir).unwrap();
    for (name, road, steps) in [
        ("instantiated", "smooth", None),
        ("smooth_20_steps", "smooth", Some(20)),
        ("iso_50_steps", "iso", Some(50)),
    ] {
        let mut s = fmi2::Session::open(&api, &spec);
        let road_vr = fmu::fmi::variables::value_reference("road").unwrap();
        let text = std::ffi::CString::new(road).unwrap();
        let p: FmiString = text.as_ptr();
        let ok = |st: Status| assert_eq!(st, Status::Ok);
        ok(s.call("fmi2SetString", |a, c| unsafe {
            (a.set_string)(c, &road_vr, 1, &p)
        }));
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
                let t = k as f64 * 1e-3;
                ok(s.call("fmi2DoStep", |a, c| unsafe {
                    (a.do_step)(c, t, 1e-3, FMI2_TRUE)
                }));
            }
        }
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
        println!("{name}: {size} bytes");
    }
}
