//! `modelDescription.xml` and `documentation/index.html` of TsdBridge: the bridge's
//! [`ModelInfo`] and its variable table ([`super::variables::scalar_variables`]) written by the
//! layer's [`fmi2::description`]. `cargo xtask fmu` writes both into the FMU and keeps the
//! committed `modelDescription/modelDescription.xml` equal to [`xml()`] (a test checks it).
//!
//! The GUID is derived from the content ([`fmi2::description::Description`]): stable across
//! builds, changed whenever any variable, unit, start value or flag changes.

use super::variables::{scalar_variables, UNITS};
use crate::model::Params;
use fmi2::description::{
    self, escape, Capabilities, DefaultExperiment, Description, ModelInfo, ScalarVariable,
};
use fmi2::logger::all_categories;
use std::fmt::Write;
use std::sync::OnceLock;

/// `modelIdentifier` (= the shared library's base name inside the FMU).
pub const MODEL_IDENTIFIER: &str = "TsdBridge";

/// The log categories of TsdBridge: the layer's generic ones (the bridge adds none).
pub use fmi2::logger::LOG_CATEGORIES;

/// Everything of the model description but the variables.
pub fn info() -> ModelInfo {
    let p = Params::default();
    ModelInfo {
        model_identifier: MODEL_IDENTIFIER,
        description: "A Traffic Speed Deflectometer half-car crossing a simply supported, \
                      Sinha-cracked FE beam (drive-by damage detection with time-shifted \
                      curvature)"
            .into(),
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: "tsd-bridge cargo xtask fmu",
        capabilities: Capabilities::default(),
        units: UNITS.to_vec(),
        log_categories: all_categories(&[]),
        default_experiment: Some(DefaultExperiment {
            start_time: 0.0,
            stop_time: Some(p.end_time()),
            // Internal step, s (the paper's 1 kHz scanning rate).
            step_size: Some(p.dt),
        }),
    }
}

struct Generated {
    variables: Vec<ScalarVariable>,
    description: Description,
    fmi3: fmi3::description::Description,
}

fn generated() -> &'static Generated {
    static GENERATED: OnceLock<Generated> = OnceLock::new();
    GENERATED.get_or_init(|| {
        let variables = scalar_variables();
        let description = Description::new(&info(), &variables);
        let fmi3 = fmi3::description::Description::new(&info(), &variables);
        Generated {
            variables,
            description,
            fmi3,
        }
    })
}

/// The GUID of this FMU (content hash, see the module doc).
pub fn guid() -> &'static str {
    &generated().description.guid
}

/// The complete `modelDescription.xml`.
pub fn xml() -> &'static str {
    &generated().description.xml
}

/// The FMI 3.0 `modelDescription.xml` of the same table and its instantiation token (the
/// GUID's scheme).
pub fn fmi3_description() -> &'static fmi3::description::Description {
    &generated().fmi3
}

/// `documentation/index.html` of the FMI 3.0 FMU.
pub fn fmi3_index_html() -> String {
    fmi3::description::documentation(
        &index_html(),
        guid(),
        &fmi3_description().instantiation_token,
    )
}

/// Extracts the "Sign conventions" section of the model room's module doc (the one place
/// they are written) as plain lines.
fn sign_conventions() -> Vec<String> {
    let src = include_str!("../model/mod.rs");
    let mut lines = Vec::new();
    let mut inside = false;
    for line in src.lines() {
        let Some(doc) = line.strip_prefix("//!") else {
            break;
        };
        let doc = doc.strip_prefix(' ').unwrap_or(doc);
        if doc.starts_with('#') {
            inside = doc.to_ascii_lowercase().contains("sign convention");
            continue;
        }
        if inside {
            lines.push(doc.to_string());
        }
    }
    lines
}

/// `documentation/index.html`: what the FMU is, how to run it, the sign conventions, its
/// variables and log categories.
pub fn index_html() -> String {
    let p = Params::default();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<p>FMI 2.0 Co-Simulation model of a Traffic Speed Deflectometer (TSD): a 4-DOF half-car \
         with five (or three) displacement sensors crossing a simply supported Euler-Bernoulli FE \
         beam with a Sinha crack, after the paper <i>Drive-by damage detection with a TSD and \
         time-shifted curvature</i>. The coupled system (eq. 7) is integrated with Wilson-theta \
         (or Newmark) at its own internal step <code>dt</code> ({} s by default); communication \
         steps of any length are supported and end exactly at the requested time. GUID \
         <code>{}</code>.</p>",
        p.dt,
        guid()
    );
    let _ = write!(
        out,
        "<h2>Use from fmpy</h2>\n<pre>from fmpy import simulate_fmu\n\
         r = simulate_fmu('{MODEL_IDENTIFIER}.fmu', output_interval=1e-3,\n\
         \x20                start_values={{'damage': 0.3, 'seed': 7, 'snr': 75}})\n\
         print(r['time'][-1], r['w_mid'].min())</pre>\n\
         <p>The default experiment is one paper crossing: 0 to {} s (the rear axle leaves the \
         bridge). The <code>vehicle_speed</code> input can be driven with fmpy's \
         <code>input=</code>; the vehicle position integrates it.</p>\n\
         <p>Stop time: a crossing ends when the rear axle leaves the bridge, the output \
         <code>x_front</code> reaching <code>span + axle_spacing</code>, then \
         <code>extra_time</code> more. At a constant speed v that is at t = (approach_length + \
         axle_spacing + span) / v + extra_time, the default experiment for the defaults; the \
         default experiment does not follow other parameters or the input. Driving \
         <code>vehicle_speed</code>, give the importer a stop time that covers the slowest speed \
         (fmpy: <code>simulate_fmu(..., stop_time=(approach_length + axle_spacing + span) / \
         v_min + extra_time, input=...)</code>) and keep the samples up to the first with \
         <code>x_front &gt;= span + axle_spacing</code>, or step until that sample.</p>\n\
         <p>Capabilities: variable communication step size, get/set and (de)serialize FMU state, \
         any number of independent instances in one process and on different threads. \
         Model Exchange, directional derivatives, input interpolation and asynchronous steps are \
         not provided (those functions return fmi2Error with a log message).</p>\n",
        p.end_time()
    );
    out.push_str("<h2>Sign conventions</h2>\n<pre>\n");
    for l in sign_conventions() {
        out.push_str(&escape(&l));
        out.push('\n');
    }
    out.push_str("</pre>\n");
    description::index_html(&info(), &generated().variables, &out)
}

#[cfg(test)]
mod tests {
    use super::super::variables::{Causality, VARIABLES};
    use super::*;

    #[test]
    fn guid_is_the_content_hash() {
        assert_eq!(guid().len(), 38);
        assert!(xml().contains(&format!("guid=\"{}\"", guid())));
        let mut other = info();
        other.description.push('.');
        assert_ne!(
            Description::new(&other, &generated().variables).guid,
            guid()
        );
    }

    #[test]
    fn every_output_is_listed_in_both_structure_lists() {
        let n_out = VARIABLES
            .iter()
            .filter(|v| v.causality() == Causality::Output)
            .count();
        assert_eq!(n_out, 31);
        assert_eq!(xml().matches("<Unknown index=").count(), 2 * n_out);
    }

    #[test]
    fn documentation_carries_the_sign_conventions() {
        let html = index_html();
        assert!(html.contains("up-positive"), "sign conventions missing");
        assert!(html.contains("vehicle_speed"));
    }
}
