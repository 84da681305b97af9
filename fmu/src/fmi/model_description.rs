//! `modelDescription.xml` and `documentation/index.html`, generated from the variable table
//! ([`super::variables::VARIABLES`]). `cargo xtask fmu` writes both into the FMU and keeps the
//! committed `modelDescription/modelDescription.xml` equal to [`xml()`] (a test checks it).
//!
//! The GUID is derived from the content: SHA-256 of the XML with the GUID left empty, its first
//! 16 bytes written as `{8-4-4-4-12}` hex. It is stable across builds and changes whenever any
//! variable, unit, start value or flag changes.

use super::logger::LOG_CATEGORIES;
use super::variables::{format_real, Causality, VarType, Variable, UNITS, VARIABLES};
use crate::model::Params;
use sha2::{Digest, Sha256};
use std::fmt::Write;
use std::sync::OnceLock;

/// `modelIdentifier` (= the shared library's base name inside the FMU).
pub const MODEL_IDENTIFIER: &str = "TsdBridge";

/// Internal step of the default experiment, s (the paper's 1 kHz scanning rate).
fn default_step() -> f64 {
    Params::default().dt
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn scalar_variable(out: &mut String, vr: usize, v: &Variable) {
    let (causality, variability, initial) = match (v.causality(), v.var_type()) {
        (Causality::Parameter, _) => ("parameter", "fixed", Some("exact")),
        (Causality::Input, _) => ("input", "continuous", None),
        (Causality::Output, VarType::Real) => ("output", "continuous", Some("calculated")),
        (Causality::Output, _) => ("output", "discrete", Some("calculated")),
    };
    let _ = write!(
        out,
        "    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" description=\"{}\" \
         causality=\"{causality}\" variability=\"{variability}\"",
        v.name,
        escape(&v.full_description())
    );
    if let Some(i) = initial {
        let _ = write!(out, " initial=\"{i}\"");
    }
    out.push_str(">\n      <");
    out.push_str(v.var_type().name());
    if let Some(s) = v.start() {
        let _ = write!(out, " start=\"{}\"", escape(&s));
    }
    if let Some(u) = v.unit {
        let _ = write!(out, " unit=\"{u}\"");
    }
    if let Some(a) = &v.allowed {
        for (attr, bound) in [("min", a.min()), ("max", a.max())] {
            if let Some(b) = bound {
                let _ = write!(out, " {attr}=\"{}\"", format_real(b));
            }
        }
    }
    out.push_str("/>\n    </ScalarVariable>\n");
}

fn xml_with_guid(guid: &str) -> String {
    let p = Params::default();
    let mut out = String::with_capacity(32 * 1024);
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{MODEL_IDENTIFIER}\" guid=\"{guid}\" \
         description=\"A Traffic Speed Deflectometer half-car crossing a simply supported, \
         Sinha-cracked FE beam (drive-by damage detection with time-shifted curvature)\" \
         version=\"{}\" generationTool=\"tsd-bridge cargo xtask fmu\" \
         variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        out,
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" \
         canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" \
         maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" \
         canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" \
         providesDirectionalDerivative=\"false\"/>"
    );
    out.push_str("  <UnitDefinitions>\n");
    for (name, base) in UNITS {
        if base.is_empty() {
            let _ = writeln!(out, "    <Unit name=\"{name}\"/>");
        } else {
            let _ = writeln!(
                out,
                "    <Unit name=\"{name}\">\n      <BaseUnit {base}/>\n    </Unit>"
            );
        }
    }
    out.push_str("  </UnitDefinitions>\n  <LogCategories>\n");
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(
            out,
            "    <Category name=\"{name}\" description=\"{desc}\"/>"
        );
    }
    out.push_str("  </LogCategories>\n");
    let _ = writeln!(
        out,
        "  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" stepSize=\"{}\"/>",
        p.end_time(),
        default_step()
    );
    out.push_str("  <ModelVariables>\n");
    for (vr, v) in VARIABLES.iter().enumerate() {
        let _ = writeln!(out, "    <!-- index {} -->", vr + 1);
        scalar_variable(&mut out, vr, v);
    }
    out.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<usize> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality() == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    for i in &outputs {
        let _ = writeln!(out, "      <Unknown index=\"{i}\"/>");
    }
    out.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in &outputs {
        let _ = writeln!(out, "      <Unknown index=\"{i}\"/>");
    }
    out.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    out
}

struct Generated {
    guid: String,
    xml: String,
}

fn generated() -> &'static Generated {
    static GENERATED: OnceLock<Generated> = OnceLock::new();
    GENERATED.get_or_init(|| {
        let digest = Sha256::digest(xml_with_guid("").as_bytes());
        let h: String = digest[..16].iter().map(|b| format!("{b:02x}")).collect();
        let guid = format!(
            "{{{}-{}-{}-{}-{}}}",
            &h[0..8],
            &h[8..12],
            &h[12..16],
            &h[16..20],
            &h[20..32]
        );
        let xml = xml_with_guid(&guid);
        Generated { guid, xml }
    })
}

/// The GUID of this FMU (content hash, see the module doc).
pub fn guid() -> &'static str {
    &generated().guid
}

/// The complete `modelDescription.xml`.
pub fn xml() -> &'static str {
    &generated().xml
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

/// `documentation/index.html`: what the FMU is, how to run it, its variables and the sign
/// conventions.
pub fn index_html() -> String {
    let p = Params::default();
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">\
         <title>{MODEL_IDENTIFIER}</title>\n<style>body{{font-family:sans-serif;max-width:70em;\
         margin:auto}} td,th{{border-bottom:1px solid #ccc;padding:2px 6px;text-align:left}}\
         code{{background:#f4f4f4}}</style></head>\n<body>\n<h1>{MODEL_IDENTIFIER}.fmu</h1>\n\
         <p>FMI 2.0 Co-Simulation model of a Traffic Speed Deflectometer (TSD): a 4-DOF half-car \
         with five (or three) displacement sensors crossing a simply supported Euler-Bernoulli FE \
         beam with a Sinha crack, after the paper <i>Drive-by damage detection with a TSD and \
         time-shifted curvature</i>. The coupled system (eq. 7) is integrated with Wilson-theta \
         (or Newmark) at its own internal step <code>dt</code> ({} s by default); communication \
         steps of any length are supported and end exactly at the requested time. GUID \
         <code>{}</code>.</p>\n",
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
    out.push_str(
        "</pre>\n<h2>Variables</h2>\n<table>\n<tr><th>vr</th><th>name</th>\
                  <th>causality</th><th>type</th><th>start</th><th>unit</th>\
                  <th>description</th></tr>\n",
    );
    for (vr, v) in VARIABLES.iter().enumerate() {
        let causality = match v.causality() {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let _ = writeln!(
            out,
            "<tr><td>{vr}</td><td><code>{}</code></td><td>{causality}</td><td>{}</td>\
             <td>{}</td><td>{}</td><td>{}</td></tr>",
            v.name,
            v.var_type().name(),
            escape(&v.start().unwrap_or_default()),
            v.unit.unwrap_or(""),
            escape(&v.full_description())
        );
    }
    out.push_str("</table>\n<h2>Log categories</h2>\n<ul>\n");
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(out, "<li><code>{name}</code>: {}</li>", escape(desc));
    }
    out.push_str(
        "</ul>\n<p>Warnings, errors and fatal errors are always sent to the logger unless their \
         category is switched off with fmi2SetDebugLogging; logEvents and logAll only when \
         loggingOn.</p>\n</body>\n</html>\n",
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_changes_with_the_content() {
        let a = Sha256::digest(xml_with_guid("").as_bytes());
        let b = Sha256::digest(
            xml_with_guid("")
                .replacen("stopTime", "stopTime ", 1)
                .as_bytes(),
        );
        assert_ne!(a[..16], b[..16]);
        assert_eq!(guid().len(), 38);
        assert!(xml().contains(&format!("guid=\"{}\"", guid())));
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
