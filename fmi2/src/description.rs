//! `modelDescription.xml` and `documentation/index.html` of a Co-Simulation FMU, written from
//! its [`ModelInfo`] and a list of [`ScalarVariable`]s (the model keeps its own variable table
//! and converts it to these).
//!
//! The GUID is derived from the content: SHA-256 of the XML with the GUID left empty, its first
//! 16 bytes written as `{8-4-4-4-12}` hex. It is stable across builds and changes whenever any
//! variable, unit, start value or flag changes.

use sha2::{Digest, Sha256};
use std::fmt::{self, Write};

/// FMI 2.0 base type of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl BaseType {
    /// The element name, e.g. `"Real"`.
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
            BaseType::Enumeration => "Enumeration",
        }
    }

    /// The name with its article, for messages: `"a Real"`, `"an Integer"`.
    ///
    /// ```
    /// use fmi2::description::BaseType;
    /// assert_eq!(BaseType::Integer.with_article(), "an Integer");
    /// assert_eq!(BaseType::String.with_article(), "a String");
    /// ```
    pub fn with_article(self) -> &'static str {
        match self {
            BaseType::Real => "a Real",
            BaseType::Integer => "an Integer",
            BaseType::Boolean => "a Boolean",
            BaseType::String => "a String",
            BaseType::Enumeration => "an Enumeration",
        }
    }

    /// The base type of an element name.
    pub fn from_name(name: &str) -> Option<BaseType> {
        [
            BaseType::Real,
            BaseType::Integer,
            BaseType::Boolean,
            BaseType::String,
            BaseType::Enumeration,
        ]
        .into_iter()
        .find(|t| t.name() == name)
    }
}

impl fmt::Display for BaseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// FMI 2.0 `causality`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    /// The attribute value, e.g. `"calculatedParameter"`.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }

    /// The causality of an attribute value.
    pub fn from_name(name: &str) -> Option<Causality> {
        [
            Causality::Parameter,
            Causality::CalculatedParameter,
            Causality::Input,
            Causality::Output,
            Causality::Local,
            Causality::Independent,
        ]
        .into_iter()
        .find(|c| c.name() == name)
    }
}

/// FMI 2.0 `variability`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }

    pub fn from_name(name: &str) -> Option<Variability> {
        [
            Variability::Constant,
            Variability::Fixed,
            Variability::Tunable,
            Variability::Discrete,
            Variability::Continuous,
        ]
        .into_iter()
        .find(|v| v.name() == name)
    }
}

/// FMI 2.0 `initial`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }

    pub fn from_name(name: &str) -> Option<Initial> {
        [Initial::Exact, Initial::Approx, Initial::Calculated]
            .into_iter()
            .find(|i| i.name() == name)
    }
}

/// One `<ScalarVariable>` as written: everything the XML and the documentation say of it.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    /// The full description (with the allowed values, if the model writes them there).
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub base_type: BaseType,
    /// The `start` attribute's text (Reals: shortest round-trip decimal, [`format_real`]).
    pub start: Option<String>,
    /// A unit name from [`ModelInfo::units`] (Real only).
    pub unit: Option<String>,
    /// Declared `min` / `max` (Real, Integer).
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// An Integer whose `i32` carries the bits of an unsigned 32-bit count (wrapping modulo
    /// 2^32): FMI 3.0 `UInt32`. FMI 2.0 has no unsigned type; its writer ignores the flag.
    pub unsigned: bool,
}

/// SI base-unit exponents of a `<Unit>` (`<BaseUnit kg=".." m=".." .../>`; all 0 = no
/// `<BaseUnit>`, e.g. dB).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BaseUnit {
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub a: i8,
    pub k: i8,
    pub mol: i8,
    pub cd: i8,
    pub rad: i8,
}

/// One `<Unit>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unit {
    pub name: &'static str,
    pub base: BaseUnit,
}

impl Unit {
    /// A unit of mass, length, time and angle exponents (the others 0), e.g.
    /// `Unit::si("N", 1, 1, -2, 0)`.
    ///
    /// ```
    /// let n = fmi2::description::Unit::si("N", 1, 1, -2, 0);
    /// assert_eq!((n.base.kg, n.base.m, n.base.s, n.base.a), (1, 1, -2, 0));
    /// ```
    pub const fn si(name: &'static str, kg: i8, m: i8, s: i8, rad: i8) -> Unit {
        Unit {
            name,
            base: BaseUnit {
                kg,
                m,
                s,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad,
            },
        }
    }
}

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// s.
    pub start_time: f64,
    /// s.
    pub stop_time: Option<f64>,
    /// s.
    pub step_size: Option<f64>,
}

/// The attributes of `<CoSimulation>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

impl Default for Capabilities {
    /// What the layer provides for every model: variable step size, FMU states get/set and
    /// serialized, any number of instances; no interpolation, output derivatives,
    /// asynchronous steps or directional derivatives.
    fn default() -> Self {
        Capabilities {
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        }
    }
}

/// Everything of a model description but its variables.
#[derive(Clone, Debug)]
pub struct ModelInfo {
    /// `modelName` and `modelIdentifier`.
    pub model_identifier: &'static str,
    /// `description` of `<fmiModelDescription>`.
    pub description: String,
    /// `version`.
    pub version: &'static str,
    /// `generationTool`.
    pub generation_tool: &'static str,
    pub capabilities: Capabilities,
    pub units: Vec<Unit>,
    /// Every log category, generic ones first ([`crate::logger::all_categories`]).
    pub log_categories: Vec<(&'static str, &'static str)>,
    pub default_experiment: Option<DefaultExperiment>,
}

/// Shortest decimal text that reads back to the same f64 (Rust's `Display` guarantees it).
pub fn format_real(v: f64) -> String {
    format!("{v}")
}

/// Escapes text for an XML attribute or HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// An XML boolean attribute's text.
pub fn flag(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

/// A variable's ` description=".." causality=".." variability=".." initial=".."` (both
/// standards write them alike; no description, no initial: left out).
pub fn write_variable_attributes(out: &mut String, v: &ScalarVariable) {
    if !v.description.is_empty() {
        let _ = write!(out, " description=\"{}\"", escape(&v.description));
    }
    let _ = write!(
        out,
        " causality=\"{}\" variability=\"{}\"",
        v.causality.name(),
        v.variability.name()
    );
    if let Some(i) = v.initial {
        let _ = write!(out, " initial=\"{}\"", i.name());
    }
}

/// A variable's ` unit=".." min=".." max=".."` (those it has).
pub fn write_unit_and_range(out: &mut String, v: &ScalarVariable) {
    if let Some(u) = &v.unit {
        let _ = write!(out, " unit=\"{}\"", escape(u));
    }
    for (attr, bound) in [("min", v.min), ("max", v.max)] {
        if let Some(b) = bound {
            let _ = write!(out, " {attr}=\"{}\"", format_real(b));
        }
    }
}

fn scalar_variable(out: &mut String, v: &ScalarVariable) {
    let _ = write!(
        out,
        "    <ScalarVariable name=\"{}\" valueReference=\"{}\"",
        escape(&v.name),
        v.value_reference
    );
    write_variable_attributes(out, v);
    out.push_str(">\n      <");
    out.push_str(v.base_type.name());
    if let Some(s) = &v.start {
        let _ = write!(out, " start=\"{}\"", escape(s));
    }
    write_unit_and_range(out, v);
    out.push_str("/>\n    </ScalarVariable>\n");
}

/// `<UnitDefinitions>` of `units` (nothing without units; the same element in both
/// standards).
pub fn write_unit_definitions(out: &mut String, units: &[Unit]) {
    if units.is_empty() {
        return;
    }
    out.push_str("  <UnitDefinitions>\n");
    for u in units {
        unit(out, u);
    }
    out.push_str("  </UnitDefinitions>\n");
}

/// `<LogCategories>`, each description through `describe` (nothing without categories).
pub fn write_log_categories(
    out: &mut String,
    categories: &[(&str, &str)],
    describe: fn(&str) -> String,
) {
    if categories.is_empty() {
        return;
    }
    out.push_str("  <LogCategories>\n");
    for (name, desc) in categories {
        let _ = writeln!(
            out,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            escape(&describe(desc))
        );
    }
    out.push_str("  </LogCategories>\n");
}

/// `<DefaultExperiment>` (nothing without one).
pub fn write_default_experiment(out: &mut String, experiment: Option<DefaultExperiment>) {
    let Some(d) = experiment else { return };
    let _ = write!(
        out,
        "  <DefaultExperiment startTime=\"{}\"",
        format_real(d.start_time)
    );
    if let Some(t) = d.stop_time {
        let _ = write!(out, " stopTime=\"{}\"", format_real(t));
    }
    if let Some(h) = d.step_size {
        let _ = write!(out, " stepSize=\"{}\"", format_real(h));
    }
    out.push_str("/>\n");
}

fn unit(out: &mut String, u: &Unit) {
    let b = u.base;
    let exponents: String = [
        ("kg", b.kg),
        ("m", b.m),
        ("s", b.s),
        ("A", b.a),
        ("K", b.k),
        ("mol", b.mol),
        ("cd", b.cd),
        ("rad", b.rad),
    ]
    .iter()
    .filter(|(_, e)| *e != 0)
    .map(|(n, e)| format!("{n}=\"{e}\""))
    .collect::<Vec<_>>()
    .join(" ");
    if exponents.is_empty() {
        let _ = writeln!(out, "    <Unit name=\"{}\"/>", u.name);
    } else {
        let _ = writeln!(
            out,
            "    <Unit name=\"{}\">\n      <BaseUnit {exponents}/>\n    </Unit>",
            u.name
        );
    }
}

/// The XML with `guid` written in (empty for the hash).
fn xml_with_guid(info: &ModelInfo, variables: &[ScalarVariable], guid: &str) -> String {
    let id = info.model_identifier;
    let c = &info.capabilities;
    let mut out = String::with_capacity(32 * 1024);
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{id}\" guid=\"{guid}\" \
         description=\"{}\" version=\"{}\" generationTool=\"{}\" \
         variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">",
        escape(&info.description),
        info.version,
        escape(info.generation_tool)
    );
    let _ = writeln!(
        out,
        "  <CoSimulation modelIdentifier=\"{id}\" needsExecutionTool=\"{}\" \
         canHandleVariableCommunicationStepSize=\"{}\" canInterpolateInputs=\"{}\" \
         maxOutputDerivativeOrder=\"{}\" canRunAsynchronuously=\"{}\" \
         canBeInstantiatedOnlyOncePerProcess=\"{}\" canNotUseMemoryManagementFunctions=\"{}\" \
         canGetAndSetFMUstate=\"{}\" canSerializeFMUstate=\"{}\" \
         providesDirectionalDerivative=\"{}\"/>",
        flag(c.needs_execution_tool),
        flag(c.can_handle_variable_communication_step_size),
        flag(c.can_interpolate_inputs),
        c.max_output_derivative_order,
        flag(c.can_run_asynchronuously),
        flag(c.can_be_instantiated_only_once_per_process),
        flag(c.can_not_use_memory_management_functions),
        flag(c.can_get_and_set_fmu_state),
        flag(c.can_serialize_fmu_state),
        flag(c.provides_directional_derivative),
    );
    write_unit_definitions(&mut out, &info.units);
    write_log_categories(&mut out, &info.log_categories, str::to_string);
    write_default_experiment(&mut out, info.default_experiment);
    out.push_str("  <ModelVariables>\n");
    for (i, v) in variables.iter().enumerate() {
        let _ = writeln!(out, "    <!-- index {} -->", i + 1);
        scalar_variable(&mut out, v);
    }
    out.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    // Indices are 1-based positions in <ModelVariables>.
    let outputs: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    // Initial unknowns (Co-Simulation): the outputs whose start is not exact.
    let initial_unknowns: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output && v.initial != Some(Initial::Exact))
        .map(|(i, _)| i + 1)
        .collect();
    for (element, list) in [
        ("Outputs", &outputs),
        ("InitialUnknowns", &initial_unknowns),
    ] {
        if list.is_empty() {
            continue;
        }
        let _ = writeln!(out, "    <{element}>");
        for i in list {
            let _ = writeln!(out, "      <Unknown index=\"{i}\"/>");
        }
        let _ = writeln!(out, "    </{element}>");
    }
    out.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    out
}

/// The GUID of a model description whose text (with the GUID left empty) is `xml`: SHA-256,
/// its first 16 bytes as `{8-4-4-4-12}` hex (FMI 3.0's instantiation token uses it too).
pub fn content_guid(xml: &str) -> String {
    let digest = Sha256::digest(xml.as_bytes());
    let h: String = digest[..16].iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// A generated model description: its GUID and XML text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Description {
    pub guid: String,
    pub xml: String,
}

impl Description {
    /// Writes the XML of `info` and `variables` (in value-reference order or not: the list
    /// order is the `<ModelVariables>` order) with the content-hash GUID.
    pub fn new(info: &ModelInfo, variables: &[ScalarVariable]) -> Description {
        let guid = content_guid(&xml_with_guid(info, variables, ""));
        let xml = xml_with_guid(info, variables, &guid);
        Description { guid, xml }
    }
}

/// `documentation/index.html`: a title, the model's own sections `body_html` (already HTML),
/// the table of variables, the log categories and how logging works.
pub fn index_html(info: &ModelInfo, variables: &[ScalarVariable], body_html: &str) -> String {
    let id = info.model_identifier;
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">\
         <title>{id}</title>\n<style>body{{font-family:sans-serif;max-width:70em;\
         margin:auto}} td,th{{border-bottom:1px solid #ccc;padding:2px 6px;text-align:left}}\
         code{{background:#f4f4f4}}</style></head>\n<body>\n<h1>{id}.fmu</h1>\n"
    );
    out.push_str(body_html);
    out.push_str(
        "<h2>Variables</h2>\n<table>\n<tr><th>vr</th><th>name</th>\
                  <th>causality</th><th>type</th><th>start</th><th>unit</th>\
                  <th>description</th></tr>\n",
    );
    for v in variables {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td>\
             <td>{}</td><td>{}</td><td>{}</td></tr>",
            v.value_reference,
            escape(&v.name),
            v.causality.name(),
            v.base_type.name(),
            escape(v.start.as_deref().unwrap_or_default()),
            v.unit.as_deref().unwrap_or(""),
            escape(&v.description)
        );
    }
    out.push_str("</table>\n<h2>Log categories</h2>\n<ul>\n");
    for (name, desc) in &info.log_categories {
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

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "M",
            description: "a & b".into(),
            version: "1",
            generation_tool: "t",
            capabilities: Capabilities::default(),
            units: vec![
                Unit {
                    name: "m/s2",
                    base: BaseUnit {
                        m: 1,
                        s: -2,
                        ..BaseUnit::default()
                    },
                },
                Unit {
                    name: "dB",
                    base: BaseUnit::default(),
                },
            ],
            log_categories: crate::logger::all_categories(&[]),
            default_experiment: Some(DefaultExperiment {
                start_time: 0.0,
                stop_time: Some(2.5),
                step_size: None,
            }),
        }
    }

    fn output(name: &str, vr: u32) -> ScalarVariable {
        ScalarVariable {
            name: name.into(),
            value_reference: vr,
            description: "d".into(),
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: Some(Initial::Calculated),
            base_type: BaseType::Integer,
            start: None,
            unit: None,
            min: None,
            max: None,
            unsigned: false,
        }
    }

    #[test]
    fn writes_units_structure_and_a_content_guid() {
        let vars = [output("a", 0), output("b", 1)];
        let d = Description::new(&info(), &vars);
        assert!(d.xml.contains("<BaseUnit m=\"1\" s=\"-2\"/>"), "{}", d.xml);
        assert!(d.xml.contains("<Unit name=\"dB\"/>"));
        assert!(d.xml.contains("description=\"a &amp; b\""));
        assert!(d
            .xml
            .contains("<DefaultExperiment startTime=\"0\" stopTime=\"2.5\"/>"));
        assert_eq!(d.xml.matches("<Unknown index=").count(), 4);
        assert!(d.xml.contains(&format!("guid=\"{}\"", d.guid)));
        assert_eq!(d.guid.len(), 38);
        let other = Description::new(&info(), &vars[..1]);
        assert_ne!(d.guid, other.guid, "the GUID follows the content");
        let html = index_html(&info(), &vars, "<p>x</p>\n");
        assert!(html.contains("<h1>M.fmu</h1>\n<p>x</p>\n<h2>Variables</h2>"));
    }

    #[test]
    fn enumerations_round_trip_their_names() {
        for t in ["Real", "Integer", "Boolean", "String", "Enumeration"] {
            assert_eq!(BaseType::from_name(t).unwrap().name(), t);
        }
        for c in [
            "parameter",
            "calculatedParameter",
            "input",
            "output",
            "local",
            "independent",
        ] {
            assert_eq!(Causality::from_name(c).unwrap().name(), c);
        }
        assert_eq!(
            Variability::from_name("tunable"),
            Some(Variability::Tunable)
        );
        assert_eq!(BaseType::from_name("real"), None);
    }
}
