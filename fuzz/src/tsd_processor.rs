//! TsdProcessor.fmu (the `processor-fmu` crate, linked as an rlib next to `fmu`) for the FMI
//! fuzz targets: its [`Functions`] (the layer's functions for its model, mangled: the fuzz
//! crate links both FMU crates without their `export` feature) and its [`Spec`] from the
//! model description's variables.

use crate::fmi2::{Functions, Spec, Var};
use std::ffi::CString;

/// The 34 functions of the processor's model (`fmi2::fmi2_functions!`).
mod functions {
    fmi2::fmi2_functions!(processor_fmu::fmi::TsdProcessorFmu);
}

/// The processor's functions.
pub fn api() -> Functions {
    ::fmi2::import_functions!(functions)
}

/// The FMI 3.0 functions of the processor's model (`fmi3::fmi3_functions!`).
mod functions3 {
    fmi3::fmi3_functions!(processor_fmu::fmi::TsdProcessorFmu);
}

/// The processor's FMI 3.0 functions.
pub fn api3() -> ::fmi3::import::Functions {
    ::fmi3::import_functions!(functions3)
}

/// The FMI 3.0 instantiation token and every value reference's FMI 3.0 type (`time` last).
pub fn spec3() -> crate::fmi3::Spec3 {
    use processor_fmu::fmi::TsdProcessorFmu;
    let time = ::fmi3::model::time_value_reference::<TsdProcessorFmu>();
    crate::fmi3::Spec3 {
        token: CString::new(
            processor_fmu::fmi::fmi3_description()
                .instantiation_token
                .as_str(),
        )
        .expect("no NUL"),
        types: (0..=time)
            .map(|vr| {
                (
                    vr,
                    ::fmi3::model::variable::<TsdProcessorFmu>(vr)
                        .expect("a row")
                        .0,
                )
            })
            .collect(),
    }
}

/// The spec: every variable of the model description (value reference = row). Nothing needs
/// pinning: a frame costs about 100 ns, and the sample rate is fixed (1 kHz), so the time
/// budget bounds the frames an input pushes.
pub fn spec() -> Spec {
    let description = processor_fmu::fmi::description();
    let table = processor_fmu::variables::variables();
    let variables = processor_fmu::fmi::scalar_variables()
        .into_iter()
        .zip(table)
        .map(|(v, row)| Var {
            vr: v.value_reference,
            name: row.name,
            ty: v.base_type,
            causality: v.causality,
            start: v.start.and_then(|s| s.parse().ok()).unwrap_or(0.0),
        })
        .collect();
    let text = |s: &str| CString::new(s).unwrap();
    let strings = [
        "q31",
        "f32",
        "Q31",
        "f64",
        "distance",
        "fixed_frames",
        "fixed",
        "curvature",
        "kurtosis",
        "curvature,curvature_no_pitch,kurtosis",
        "kurtosis,kurtosis",
        "curvature,",
        ",",
        "",
        "none",
    ]
    .iter()
    .map(|s| text(s))
    .chain([CString::new(vec![0xff, 0xfe]).unwrap()])
    .collect();
    let dir = std::env::temp_dir();
    Spec {
        guid: text(&description.guid),
        variables,
        pins: Vec::new(),
        string_pins: Vec::new(),
        categories: fmi2::logger::all_categories(&[])
            .iter()
            .map(|(n, _)| *n)
            .collect(),
        error_category: "logStatusError",
        warning_category: "logStatusWarning",
        all_category: Some("logAll"),
        strings,
        resource_locations: vec![
            None,
            Some(text(&format!("file://{}/", dir.display()))),
            Some(text("http://example.org/resources/")),
            Some(text("file:///%zz/")),
            Some(text("")),
        ],
        time_budget: 2.0,
        reference_step: 1e-3,
        reference_steps: 20,
        string_allowed: |_| true,
    }
}
