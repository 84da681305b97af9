//! TsdBridge.fmu (the `fmu` crate, linked as an rlib) for the FMI fuzz targets: its
//! [`Functions`] (the layer's functions for its model, as for the processor), its [`Spec`] built from the variable table, and the cost filter of the
//! state-bytes target.

use crate::fmi2::{Functions, Pin, Spec, Var};
use fmu::fmi::model_description::{guid, LOG_CATEGORIES};
use fmu::fmi::variables::{self, Access, VARIABLES};
use std::ffi::CString;
use std::path::PathBuf;

/// The 34 functions of the bridge's model (`fmi2::fmi2_functions!`, the functions
/// `TsdBridge.so` exports).
mod functions {
    fmi2::fmi2_functions!(fmu::fmi::instance::TsdBridge);
}

/// The bridge's functions.
pub fn api() -> Functions {
    ::fmi2::import_functions!(functions)
}

/// The FMI 3.0 functions of the bridge's model (`fmi3::fmi3_functions!`).
mod functions3 {
    fmi3::fmi3_functions!(fmu::fmi::instance::TsdBridge);
}

/// The bridge's FMI 3.0 functions (the same model's).
pub fn api3() -> ::fmi3::import::Functions {
    ::fmi3::import_functions!(functions3)
}

/// The FMI 3.0 instantiation token and every value reference's FMI 3.0 type (`time` last).
pub fn spec3() -> crate::fmi3::Spec3 {
    use fmu::fmi::instance::TsdBridge;
    let time = ::fmi3::model::time_value_reference::<TsdBridge>();
    crate::fmi3::Spec3 {
        token: CString::new(
            fmu::fmi::model_description::fmi3_description()
                .instantiation_token
                .as_str(),
        )
        .expect("no NUL"),
        types: (0..=time)
            .map(|vr| {
                (
                    vr,
                    ::fmi3::model::variable::<TsdBridge>(vr).expect("a row").0,
                )
            })
            .collect(),
    }
}

fn vr(name: &str) -> u32 {
    variables::value_reference(name).unwrap_or_else(|| panic!("no variable {name}"))
}

/// A directory with a valid road file, `road.csv` (two tracks, x from -20 to 40 m).
fn resource_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tsd-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut csv = String::from("x,left,right\n");
    for k in 0..=120 {
        let x = -20.0 + 0.5 * k as f64;
        csv.push_str(&format!(
            "{x},{},{}\n",
            1e-3 * (x * 0.7).sin(),
            -1e-3 * x.cos()
        ));
    }
    std::fs::write(dir.join("road.csv"), csv).expect("road file");
    dir
}

/// The spec: every variable of the table; the mesh size, the lengths, the speed and `dt` are
/// pinned so that a whole crossing is 0.2 s of model time (`(1 + 4 + 5) m / 50 m/s`) on a
/// 2-element beam, and the road starts smooth.
pub fn spec() -> Spec {
    let variables = VARIABLES
        .iter()
        .enumerate()
        .map(|(i, v)| Var {
            vr: i as u32,
            name: v.name,
            ty: v.var_type(),
            causality: v.causality(),
            start: v.start.as_ref().and_then(|s| s.parse().ok()).unwrap_or(0.0),
        })
        .collect();
    let pos = f64::MIN_POSITIVE;
    let pin = |name: &str, value: f64, cheap: (f64, f64), valid: (f64, f64)| Pin {
        vr: vr(name),
        value,
        cheap,
        valid,
    };
    let pins = vec![
        pin("elements", 2.0, (1.0, 4.0), (1.0, 1000.0)),
        pin("span", 5.0, (1.0, 10.0), (pos, 1e4)),
        pin("crack_position", 2.5, (0.0, 10.0), (0.0, 1e4)),
        pin("axle_spacing", 4.0, (0.5, 4.0), (pos, 100.0)),
        pin("speed", 50.0, (20.0, 100.0), (pos, 100.0)),
        pin("approach_length", 1.0, (0.0, 5.0), (0.0, 1e4)),
        pin("extra_time", 0.0, (0.0, 0.1), (0.0, 1e4)),
        pin("dt", 1e-3, (5e-4, 0.1), (1e-6, 0.1)),
        pin("carpet_tracks", 11.0, (1.0, 21.0), (1.0, 101.0)),
    ];
    let dir = resource_dir();
    let file = |s: &str| CString::new(s).unwrap();
    let strings = vec![
        file("smooth"),
        file("iso"),
        file(&format!("file:{}", dir.join("road.csv").display())),
        file("file:road.csv"),
        file("file:missing.csv"),
        file("file:"),
        file("file:/nonexistent/road.csv"),
        file("gravel"),
        file(""),
        file("paper"),
        file("A"),
        file("e"),
        file("Z"),
        file("wilson"),
        file("newmark"),
        CString::new(vec![0xff, 0xfe]).unwrap(),
    ];
    let resource_locations = vec![
        None,
        Some(file(&format!("file://{}/", dir.display()))),
        Some(file(&format!("file:{}", dir.display()))),
        Some(file("http://example.org/resources/")),
        Some(file("file://host/resources/")),
        Some(file("file:///nonexistent%20dir/")),
        Some(file("file:///%zz/")),
        Some(file("")),
    ];
    Spec {
        guid: CString::new(guid()).unwrap(),
        variables,
        pins,
        // The ISO road costs most of an instance's set-up; "iso" is still among the strings.
        string_pins: vec![(vr("road"), CString::new("smooth").unwrap())],
        categories: LOG_CATEGORIES.iter().map(|(n, _)| *n).collect(),
        error_category: "logStatusError",
        warning_category: "logStatusWarning",
        all_category: Some("logAll"),
        strings,
        resource_locations,
        time_budget: 0.25,
        reference_step: 1e-3,
        reference_steps: 3,
        string_allowed: |s| !s.contains("file:"),
    }
}

/// Offset of the parameter count in a serialized state (fmu/src/fmi/state_bytes.rs: magic 8,
/// GUID 38, phase 4, start time 8, stop flag + time 9, time 8, vehicle_speed flag + value 9).
const PARAMETERS_AT: usize = 8 + 38 + 4 + 8 + 9 + 8 + 9;

/// Whether the parameters inside serialized `state` are cheap enough for a fuzz input: the
/// FMU rebuilds the simulation from them. Skipped (known, reported): meshes over 64 elements
/// (eigen-solve time grows as n^3), roads longer than 200 m, more than 21 carpet tracks (75
/// tracks on 85 m took 9 s under ASan), a `dt` below 1e-5 s, a `road` file
/// other than the seed's (`file:/dev/zero` would never end), and an SNR (any value > 0, even
/// 4e-323 dB) whose noiseless pre-run (`end_time / dt` steps, unbounded for a slow `speed` or a
/// long `extra_time`) times the elements exceeds 50 000 element-steps.
pub fn cheap_enough(state: &[u8]) -> bool {
    let mut config = variables::ParameterValues::default();
    let mut at = PARAMETERS_AT + 4;
    let take = |at: &mut usize, n: usize| -> Option<&[u8]> {
        let s = state.get(*at..*at + n)?;
        *at += n;
        Some(s)
    };
    for var in VARIABLES
        .iter()
        .filter(|v| v.causality() == variables::Causality::Parameter)
    {
        let Some(&[tag]) = take(&mut at, 1) else {
            return true; // truncated: rejected by the FMU before any model is built
        };
        match (var.access, tag) {
            (Access::Real { set, .. }, 0) => match take(&mut at, 8) {
                Some(b) => {
                    let _ = set(&mut config, f64::from_le_bytes(b.try_into().unwrap()));
                }
                None => return true,
            },
            (Access::Integer { set, .. }, 1) => match take(&mut at, 4) {
                Some(b) => {
                    let _ = set(&mut config, i32::from_le_bytes(b.try_into().unwrap()));
                }
                None => return true,
            },
            (Access::String { set, .. }, 2) => {
                let Some(len) = take(&mut at, 4) else {
                    return true;
                };
                let len = u32::from_le_bytes(len.try_into().unwrap()) as usize;
                let Some(text) = take(&mut at, len) else {
                    return true;
                };
                let Ok(text) = std::str::from_utf8(text) else {
                    return true;
                };
                if text.starts_with("file:") && !text.ends_with("/road.csv") {
                    return false;
                }
                let _ = set(&mut config, text);
            }
            _ => return true,
        }
    }
    let p = &config.params;
    let length = p.approach_length + p.axle_spacing + p.span;
    let snr_steps = if config.snr != 0.0 { p.steps() } else { 0 };
    p.elements <= 64
        && length <= 200.0
        && p.carpet_tracks <= 21
        && p.dt >= 1e-5
        && snr_steps.saturating_mul(p.elements) <= 50_000
}
