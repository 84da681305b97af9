//! What the importer reads of an FMI 3.0 `modelDescription.xml`.

use super::ImportError;

/// One variable of an FMI 3.0 model description, as the importer needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    /// The element name: `Float64`, `Int32`, `UInt32`, `String`, ...
    pub type_name: String,
    pub causality: String,
    pub start: Option<String>,
}

/// What the importer reads of an FMI 3.0 `modelDescription.xml`.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    pub model_identifier: String,
    pub instantiation_token: String,
    pub variables: Vec<Variable>,
}

impl ModelDescription {
    /// Reads `xml`: an FMI 3.0 Co-Simulation description.
    pub fn parse(xml: &str) -> Result<ModelDescription, ImportError> {
        let bad = |m: String| ImportError::ModelDescription(m);
        let doc = roxmltree::Document::parse(xml).map_err(|e| bad(format!("not XML: {e}")))?;
        let root = doc.root_element();
        match root.attribute("fmiVersion") {
            Some("3.0") => {}
            v => return Err(bad(format!("fmiVersion = {v:?}, expected \"3.0\""))),
        }
        let instantiation_token = root
            .attribute("instantiationToken")
            .ok_or_else(|| bad("no instantiationToken".into()))?
            .to_string();
        let cs = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .ok_or_else(|| bad("no <CoSimulation>: not a Co-Simulation FMU".into()))?;
        let model_identifier = cs
            .attribute("modelIdentifier")
            .ok_or_else(|| bad("<CoSimulation> has no modelIdentifier".into()))?
            .to_string();
        let mut variables = Vec::new();
        if let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) {
            for v in mv.children().filter(|n| n.is_element()) {
                let name = v
                    .attribute("name")
                    .ok_or_else(|| bad("a variable without name".into()))?;
                let vr = v
                    .attribute("valueReference")
                    .and_then(|s| s.parse().ok())
                    .ok_or_else(|| bad(format!("variable {name}: no valid valueReference")))?;
                let start = v.attribute("start").map(str::to_string).or_else(|| {
                    v.children()
                        .find(|n| n.has_tag_name("Start"))
                        .and_then(|n| n.attribute("value"))
                        .map(str::to_string)
                });
                variables.push(Variable {
                    name: name.to_string(),
                    value_reference: vr,
                    type_name: v.tag_name().name().to_string(),
                    causality: v.attribute("causality").unwrap_or("local").to_string(),
                    start,
                });
            }
        }
        Ok(ModelDescription {
            model_identifier,
            instantiation_token,
            variables,
        })
    }

    /// The variable `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The value reference of `name`, which must be of type `type_name`.
    pub fn require(&self, name: &str, type_name: &str) -> Result<u32, ImportError> {
        match self.variable(name) {
            Some(v) if v.type_name == type_name => Ok(v.value_reference),
            Some(v) => Err(ImportError::Argument(format!(
                "{name} is a {}, not a {type_name}",
                v.type_name
            ))),
            None => Err(ImportError::Argument(format!("no variable named {name}"))),
        }
    }
}
