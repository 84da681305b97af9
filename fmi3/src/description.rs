//! The FMI 3.0 `modelDescription.xml` of a model, written from the same [`ModelInfo`] and
//! `<ScalarVariable>` rows ([`ScalarVariable`]) as its FMI 2.0 one: the same names, value
//! references, causalities, variabilities, units, ranges, start values and descriptions, in
//! FMI 3.0's elements (`<Float64>`, `<Int32>`, `<UInt32>`, `<String>`), plus the independent
//! variable `time` (value reference = the number of rows) that FMI 3.0 requires.
//!
//! The instantiation token is the FMI 2.0 GUID's scheme: SHA-256 of the XML with the token left
//! empty, its first 16 bytes as `{8-4-4-4-12}` hex ([`fmi2::description::content_guid`]).

use crate::model::Type;
use fmi2::description::{
    content_guid, escape, flag, write_default_experiment, write_log_categories,
    write_unit_and_range, write_unit_definitions, write_variable_attributes, Causality, Initial,
    ModelInfo, ScalarVariable,
};
use std::fmt::Write;

/// A generated FMI 3.0 model description: its instantiation token and XML text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Description {
    pub instantiation_token: String,
    pub xml: String,
}

impl Description {
    /// The XML of `info` and `variables` (value reference = index, as the layer's tables
    /// number them) with the content-hash token.
    pub fn new(info: &ModelInfo, variables: &[ScalarVariable]) -> Description {
        let instantiation_token = content_guid(&xml_with_token(info, variables, ""));
        let xml = xml_with_token(info, variables, &instantiation_token);
        Description {
            instantiation_token,
            xml,
        }
    }
}

/// The FMI 3.0 text of a generic log category's description (the statuses are fmi3's).
fn category_description(d: &str) -> String {
    d.replace("fmi2", "fmi3")
}

/// A start value's text in the FMI 3.0 type (a UInt32's `i32` bits as the unsigned value).
fn start_text(v: &ScalarVariable, ty: Type) -> Option<String> {
    let s = v.start.as_ref()?;
    Some(match ty {
        Type::UInt32 => s
            .parse::<i32>()
            .map_or(s.clone(), |i| (i as u32).to_string()),
        _ => s.clone(),
    })
}

fn variable(out: &mut String, v: &ScalarVariable) {
    let ty = Type::of(v.base_type, v.unsigned);
    let _ = write!(
        out,
        "    <{} name=\"{}\" valueReference=\"{}\"",
        ty.name(),
        escape(&v.name),
        v.value_reference
    );
    write_variable_attributes(out, v);
    let start = start_text(v, ty);
    if ty != Type::String {
        if let Some(s) = &start {
            let _ = write!(out, " start=\"{}\"", escape(s));
        }
    }
    write_unit_and_range(out, v);
    match (ty, start) {
        (Type::String, Some(s)) => {
            let _ = write!(
                out,
                ">\n      <Start value=\"{}\"/>\n    </String>\n",
                escape(&s)
            );
        }
        _ => out.push_str("/>\n"),
    }
}

fn xml_with_token(info: &ModelInfo, variables: &[ScalarVariable], token: &str) -> String {
    let id = info.model_identifier;
    let c = &info.capabilities;
    let mut out = String::with_capacity(32 * 1024);
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{id}\" \
         instantiationToken=\"{token}\" description=\"{}\" version=\"{}\" \
         generationTool=\"{}\" variableNamingConvention=\"flat\">",
        escape(&info.description),
        info.version,
        escape(info.generation_tool)
    );
    let _ = writeln!(
        out,
        "  <CoSimulation modelIdentifier=\"{id}\" needsExecutionTool=\"{}\" \
         canBeInstantiatedOnlyOncePerProcess=\"{}\" canGetAndSetFMUState=\"{}\" \
         canSerializeFMUState=\"{}\" providesDirectionalDerivatives=\"{}\" \
         providesAdjointDerivatives=\"false\" canHandleVariableCommunicationStepSize=\"{}\" \
         maxOutputDerivativeOrder=\"{}\" providesIntermediateUpdate=\"false\" \
         mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" \
         hasEventMode=\"false\"/>",
        flag(c.needs_execution_tool),
        flag(c.can_be_instantiated_only_once_per_process),
        flag(c.can_get_and_set_fmu_state),
        flag(c.can_serialize_fmu_state),
        flag(c.provides_directional_derivative),
        flag(c.can_handle_variable_communication_step_size),
        c.max_output_derivative_order,
    );
    write_unit_definitions(&mut out, &info.units);
    write_log_categories(&mut out, &info.log_categories, category_description);
    write_default_experiment(&mut out, info.default_experiment);
    out.push_str("  <ModelVariables>\n");
    let _ = writeln!(
        out,
        "    <Float64 name=\"time\" valueReference=\"{}\" description=\"Simulation time\" \
         causality=\"independent\" variability=\"continuous\"/>",
        variables.len()
    );
    for v in variables {
        variable(&mut out, v);
    }
    out.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    for v in variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let _ = writeln!(
            out,
            "    <Output valueReference=\"{}\"/>",
            v.value_reference
        );
    }
    for v in variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.initial != Some(Initial::Exact))
    {
        let _ = writeln!(
            out,
            "    <InitialUnknown valueReference=\"{}\"/>",
            v.value_reference
        );
    }
    out.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    out
}

/// The FMI 3.0 FMU's `documentation/index.html` from the FMI 2.0 FMU's (`fmi2_html`, which
/// names `guid`): the same text with FMI 3.0's version, function and status names and the
/// instantiation token `token`.
pub fn documentation(fmi2_html: &str, guid: &str, token: &str) -> String {
    fmi2_html
        .replace(guid, token)
        .replace("FMI 2.0", "FMI 3.0")
        .replace("GUID", "instantiation token")
        .replace("FMUstate", "FMUState")
        .replace("fmi2SetupExperiment", "fmi3EnterInitializationMode")
        .replace("fmi2", "fmi3")
        .replace("<td>Real</td>", "<td>Float64</td>")
        .replace("<td>Integer</td>", "<td>Int32</td>")
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2::description::{BaseType, Capabilities, Variability};

    fn row(name: &str, vr: u32, base_type: BaseType, causality: Causality) -> ScalarVariable {
        ScalarVariable {
            name: name.into(),
            value_reference: vr,
            description: "d".into(),
            causality,
            variability: Variability::Discrete,
            initial: (causality == Causality::Output).then_some(Initial::Calculated),
            base_type,
            start: None,
            unit: None,
            min: None,
            max: None,
            unsigned: false,
        }
    }

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "M",
            description: "m".into(),
            version: "1",
            generation_tool: "t",
            capabilities: Capabilities::default(),
            units: vec![],
            log_categories: fmi2::logger::all_categories(&[]),
            default_experiment: None,
        }
    }

    #[test]
    fn fmi3_elements_time_and_a_content_token() {
        let mut odo = row("odo", 1, BaseType::Integer, Causality::Input);
        odo.unsigned = true;
        odo.start = Some("-1".into());
        let mut road = row("road", 2, BaseType::String, Causality::Parameter);
        road.start = Some("a&b".into());
        let vars = [row("x", 0, BaseType::Real, Causality::Output), odo, road];
        let d = Description::new(&info(), &vars);
        assert!(d.xml.contains("<Float64 name=\"x\" valueReference=\"0\""));
        assert!(
            d.xml.contains("start=\"4294967295\""),
            "a UInt32 start is unsigned: {}",
            d.xml
        );
        assert!(d.xml.contains("<Start value=\"a&amp;b\"/>"));
        assert!(d.xml.contains(
            "<Float64 name=\"time\" valueReference=\"3\" description=\"Simulation time\" \
             causality=\"independent\""
        ));
        assert_eq!(d.xml.matches("<Output valueReference=\"0\"/>").count(), 1);
        assert_eq!(d.xml.matches("<InitialUnknown ").count(), 1);
        assert!(d.xml.contains("Calls that returned fmi3Warning"));
        assert!(!d.xml.contains("fmi2"));
        assert!(d
            .xml
            .contains(&format!("instantiationToken=\"{}\"", d.instantiation_token)));
        assert_eq!(d.instantiation_token.len(), 38);
        assert_ne!(
            Description::new(&info(), &vars[..2]).instantiation_token,
            d.instantiation_token,
            "the token follows the content"
        );
    }
}
