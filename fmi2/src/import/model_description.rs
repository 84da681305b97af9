//! The parts of an FMI 2.0 `modelDescription.xml` an importer needs: GUID, model identifier,
//! capability flags and the variables, read into the FMI layer's own descriptor
//! ([`ScalarVariable`], the one the FMUs' descriptions are written from). Value references are
//! always taken from here, never hard-coded.

pub use crate::description::{BaseType, Causality, Initial, ScalarVariable, Variability};
use std::collections::HashMap;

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
    /// In `<ModelVariables>` order.
    pub variables: Vec<ScalarVariable>,
    by_name: HashMap<String, usize>,
}

/// A malformed or unsupported model description.
#[derive(Debug, thiserror::Error)]
#[error("modelDescription.xml: {0}")]
pub struct ModelDescriptionError(pub String);

/// An enumeration attribute of variable `name`, or its default when absent.
fn enum_attr<T>(
    node: roxmltree::Node,
    attr: &str,
    name: &str,
    default: Option<T>,
    parse: fn(&str) -> Option<T>,
) -> Result<Option<T>, ModelDescriptionError> {
    match node.attribute(attr) {
        None => Ok(default),
        Some(text) => parse(text).map(Some).ok_or_else(|| {
            ModelDescriptionError(format!(
                "variable {name}: {attr}=\"{text}\" is not an FMI 2.0 {attr}"
            ))
        }),
    }
}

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
                let tag = type_node.tag_name().name();
                let base_type = BaseType::from_name(tag).ok_or_else(|| {
                    ModelDescriptionError(format!("variable {name} has unknown type <{tag}>"))
                })?;
                let bound = |attr: &str| {
                    f64_attr(type_node, attr)
                        .map_err(|e| ModelDescriptionError(format!("variable {name}: {}", e.0)))
                };
                let var = ScalarVariable {
                    name: name.clone(),
                    value_reference,
                    description: sv.attribute("description").unwrap_or("").to_owned(),
                    causality: enum_attr(
                        sv,
                        "causality",
                        &name,
                        Some(Causality::Local),
                        Causality::from_name,
                    )?
                    .expect("has a default"),
                    variability: enum_attr(
                        sv,
                        "variability",
                        &name,
                        Some(Variability::Continuous),
                        Variability::from_name,
                    )?
                    .expect("has a default"),
                    initial: enum_attr(sv, "initial", &name, None, Initial::from_name)?,
                    base_type,
                    start: type_node.attribute("start").map(str::to_owned),
                    unit: type_node.attribute("unit").map(str::to_owned),
                    min: bound("min")?,
                    max: bound("max")?,
                    unsigned: false,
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
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// The variable called `name` with base type `ty`, or an error naming it.
    pub fn require(
        &self,
        name: &str,
        ty: BaseType,
    ) -> Result<&ScalarVariable, ModelDescriptionError> {
        let v = self.variable(name).ok_or_else(|| {
            ModelDescriptionError(format!(
                "the FMU {} has no variable named {name}",
                self.model_name
            ))
        })?;
        if v.base_type != ty {
            return Err(ModelDescriptionError(format!(
                "variable {name} is {}, expected {ty}",
                v.base_type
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
      <Integer min="-5"/>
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
        let d = md.require("damage", BaseType::Real).unwrap();
        assert_eq!((d.value_reference, d.start.as_deref()), (7, Some("0")));
        assert_eq!(
            md.require("h1_counts", BaseType::Integer)
                .unwrap()
                .value_reference,
            3
        );
        let road = md.variable("road").unwrap();
        assert_eq!(road.base_type, BaseType::String);
        assert_eq!(
            (road.causality, road.variability),
            (Causality::Parameter, Variability::Fixed)
        );
        let counts = md.variable("h1_counts").unwrap();
        assert_eq!(
            (counts.causality, counts.variability, counts.min),
            (Causality::Output, Variability::Continuous, Some(-5.0))
        );
        let e = md
            .require("damage", BaseType::Integer)
            .unwrap_err()
            .to_string();
        assert!(e.contains("damage is Real"), "{e}");
        assert!(md.require("nope", BaseType::Real).is_err());
    }

    #[test]
    fn rejects_unknown_causalities_and_bad_bounds_naming_the_variable() {
        let e = ModelDescription::parse(&XML.replace("\"output\"", "\"outptu\""))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("h1_counts") && e.contains("causality=\"outptu\""),
            "{e}"
        );
        let e = ModelDescription::parse(&XML.replace("min=\"-5\"", "min=\"x\""))
            .unwrap_err()
            .to_string();
        assert!(e.contains("h1_counts") && e.contains("min"), "{e}");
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
