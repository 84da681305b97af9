//! The parts of an FMI 2.0 `modelDescription.xml` an importer needs: GUID, model identifier,
//! capability flags and the variable table (name → value reference, type, causality, start).
//! Value references are always taken from here, never hard-coded.

use std::collections::HashMap;
use std::fmt;

/// The FMI 2.0 base type of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl fmt::Display for VarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration => "Enumeration",
        })
    }
}

/// One `<ScalarVariable>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub ty: VarType,
    /// `parameter`, `input`, `output`, `local`, `independent`, `calculatedParameter`.
    pub causality: String,
    pub variability: String,
    /// The `start` attribute as written, if any.
    pub start: Option<String>,
    pub description: Option<String>,
    pub unit: Option<String>,
}

/// The parsed model description.
#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    /// `CoSimulation/@modelIdentifier`: the binary is `binaries/<platform>/<id>.so`.
    pub model_identifier: String,
    pub can_handle_variable_step: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub default_start_time: Option<f64>,
    pub default_stop_time: Option<f64>,
    pub default_step_size: Option<f64>,
    pub variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
}

/// A malformed or unsupported model description.
#[derive(Debug, thiserror::Error)]
#[error("modelDescription.xml: {0}")]
pub struct ModelDescriptionError(pub String);

fn bool_attr(node: roxmltree::Node, name: &str) -> bool {
    matches!(node.attribute(name), Some("true") | Some("1"))
}

fn f64_attr(node: roxmltree::Node, name: &str) -> Result<Option<f64>, ModelDescriptionError> {
    node.attribute(name)
        .map(|s| {
            s.trim().parse::<f64>().map_err(|_| {
                ModelDescriptionError(format!("attribute {name}=\"{s}\" is not a number"))
            })
        })
        .transpose()
}

impl ModelDescription {
    /// Parses the XML text of a model description (FMI 2.0 Co-Simulation only).
    pub fn parse(xml: &str) -> Result<Self, ModelDescriptionError> {
        let doc = roxmltree::Document::parse(xml)
            .map_err(|e| ModelDescriptionError(format!("not well-formed XML: {e}")))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(ModelDescriptionError(format!(
                "root element is <{}>, expected <fmiModelDescription>",
                root.tag_name().name()
            )));
        }
        let attr = |name: &str| -> Result<String, ModelDescriptionError> {
            root.attribute(name).map(str::to_owned).ok_or_else(|| {
                ModelDescriptionError(format!("<fmiModelDescription> has no {name} attribute"))
            })
        };
        let fmi_version = attr("fmiVersion")?;
        if fmi_version != "2.0" {
            return Err(ModelDescriptionError(format!(
                "fmiVersion is \"{fmi_version}\", only \"2.0\" is supported"
            )));
        }
        let model_name = attr("modelName")?;
        let guid = attr("guid")?;
        let cs = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .ok_or_else(|| {
                ModelDescriptionError("no <CoSimulation> element: not a co-simulation FMU".into())
            })?;
        let model_identifier = cs
            .attribute("modelIdentifier")
            .ok_or_else(|| ModelDescriptionError("<CoSimulation> has no modelIdentifier".into()))?
            .to_owned();
        let (mut default_start_time, mut default_stop_time, mut default_step_size) =
            (None, None, None);
        if let Some(de) = root
            .children()
            .find(|n| n.has_tag_name("DefaultExperiment"))
        {
            default_start_time = f64_attr(de, "startTime")?;
            default_stop_time = f64_attr(de, "stopTime")?;
            default_step_size = f64_attr(de, "stepSize")?;
        }
        let mut variables = Vec::new();
        let mut by_name = HashMap::new();
        if let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) {
            for sv in mv.children().filter(|n| n.has_tag_name("ScalarVariable")) {
                let name = sv
                    .attribute("name")
                    .ok_or_else(|| ModelDescriptionError("a <ScalarVariable> has no name".into()))?
                    .to_owned();
                let vr_text = sv.attribute("valueReference").ok_or_else(|| {
                    ModelDescriptionError(format!("variable {name} has no valueReference"))
                })?;
                let value_reference = vr_text.trim().parse::<u32>().map_err(|_| {
                    ModelDescriptionError(format!(
                        "variable {name}: valueReference \"{vr_text}\" is not an unsigned integer"
                    ))
                })?;
                let type_node = sv.children().find(|n| n.is_element()).ok_or_else(|| {
                    ModelDescriptionError(format!("variable {name} has no type element"))
                })?;
                let ty = match type_node.tag_name().name() {
                    "Real" => VarType::Real,
                    "Integer" => VarType::Integer,
                    "Boolean" => VarType::Boolean,
                    "String" => VarType::String,
                    "Enumeration" => VarType::Enumeration,
                    other => {
                        return Err(ModelDescriptionError(format!(
                            "variable {name} has unknown type <{other}>"
                        )))
                    }
                };
                let var = Variable {
                    name: name.clone(),
                    value_reference,
                    ty,
                    causality: sv.attribute("causality").unwrap_or("local").to_owned(),
                    variability: sv
                        .attribute("variability")
                        .unwrap_or("continuous")
                        .to_owned(),
                    start: type_node.attribute("start").map(str::to_owned),
                    description: sv.attribute("description").map(str::to_owned),
                    unit: type_node.attribute("unit").map(str::to_owned),
                };
                if by_name.insert(name.clone(), variables.len()).is_some() {
                    return Err(ModelDescriptionError(format!(
                        "variable name {name} appears twice"
                    )));
                }
                variables.push(var);
            }
        }
        Ok(ModelDescription {
            fmi_version,
            model_name,
            guid,
            model_identifier,
            can_handle_variable_step: bool_attr(cs, "canHandleVariableCommunicationStepSize"),
            can_be_instantiated_only_once_per_process: bool_attr(
                cs,
                "canBeInstantiatedOnlyOncePerProcess",
            ),
            default_start_time,
            default_stop_time,
            default_step_size,
            variables,
            by_name,
        })
    }

    /// The variable called `name`, if the FMU has one.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// The variable called `name` with base type `ty`, or an error naming it.
    pub fn require(&self, name: &str, ty: VarType) -> Result<&Variable, ModelDescriptionError> {
        let v = self.variable(name).ok_or_else(|| {
            ModelDescriptionError(format!(
                "the FMU {} has no variable named {name}",
                self.model_name
            ))
        })?;
        if v.ty != ty {
            return Err(ModelDescriptionError(format!(
                "variable {name} is {}, expected {ty}",
                v.ty
            )));
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{abc}">
  <CoSimulation modelIdentifier="M" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="6.2" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="damage" valueReference="7" causality="parameter" variability="fixed">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="h1_counts" valueReference="3" causality="output">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="road" valueReference="1" causality="parameter" variability="fixed">
      <String start="iso"/>
    </ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn parses_variables_and_flags() {
        let md = ModelDescription::parse(XML).unwrap();
        assert_eq!(md.guid, "{abc}");
        assert_eq!(md.model_identifier, "M");
        assert!(md.can_handle_variable_step);
        assert_eq!(md.default_stop_time, Some(6.2));
        let d = md.require("damage", VarType::Real).unwrap();
        assert_eq!((d.value_reference, d.start.as_deref()), (7, Some("0")));
        assert_eq!(
            md.require("h1_counts", VarType::Integer)
                .unwrap()
                .value_reference,
            3
        );
        assert_eq!(md.variable("road").unwrap().ty, VarType::String);
        let e = md
            .require("damage", VarType::Integer)
            .unwrap_err()
            .to_string();
        assert!(e.contains("damage is Real"), "{e}");
        assert!(md.require("nope", VarType::Real).is_err());
    }

    #[test]
    fn rejects_wrong_version_and_duplicates() {
        let e = ModelDescription::parse(&XML.replace("\"2.0\"", "\"3.0\"")).unwrap_err();
        assert!(e.to_string().contains("only \"2.0\""));
        let dup = XML.replace("name=\"road\"", "name=\"damage\"");
        assert!(ModelDescription::parse(&dup)
            .unwrap_err()
            .to_string()
            .contains("twice"));
    }
}
