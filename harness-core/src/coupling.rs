//! How TsdBridge.fmu and TsdProcessor.fmu are coupled, from their variable lists: every input
//! of the processor is the bridge output of the same name and type (the seven frame values
//! `h1_counts`…`h5_counts`, `pitch_counts`, `odometer_counts`), and the parameter values of
//! both for a crossing: the bridge's from its own variable table ([`fmu::fmi::parameter_values`]), the
//! processor's from [`firmware_config`] (the Config field names) and the filter variant. Used
//! by `tsd cosim` and by the SSP generator, so both couple the same way.

use crate::engine::HarnessError;
use crate::error::Message;
use crate::processing::firmware_config;
use firmware_core::FilterVariant;
use firmware_core::{ConfigField, ShiftMode};
use fmi2::import::model_description::Causality;
use fmi2::import::{BaseType, ModelDescription};
use fmu::model::Params;
use std::path::Path;

/// A parameter value as an importer sets it (the layer's typed value).
pub use fmi2::variables::Value as ParamValue;

/// The FMI type of a parameter value.
pub fn value_type(value: &ParamValue) -> BaseType {
    match value {
        ParamValue::Real(_) => BaseType::Real,
        ParamValue::Integer(_) => BaseType::Integer,
        ParamValue::String(_) => BaseType::String,
    }
}

/// A parameter value as text that reads back exactly (shortest round-trip float).
pub fn value_text(value: &ParamValue) -> String {
    match value {
        ParamValue::Real(v) => real_text(*v),
        ParamValue::Integer(v) => v.to_string(),
        ParamValue::String(s) => s.clone(),
    }
}

/// A float as the shortest decimal text that reads back to the same f64 (the FMI layer's, as
/// in the model descriptions).
pub fn real_text(v: f64) -> String {
    fmi2::description::format_real(v)
}

/// The processor's String parameter choosing the filter variant.
pub const FILTER_PARAMETER: &str = "filter";

/// One connection: a bridge output feeding the processor input of the same name.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub name: String,
    pub base_type: BaseType,
}

/// The connections, one per processor input, in the processor's variable order. An input
/// the bridge has no output of the same name and type for is an error naming it.
pub fn connections(
    bridge: &ModelDescription,
    processor: &ModelDescription,
) -> Result<Vec<Connection>, HarnessError> {
    let mut out = Vec::new();
    for v in processor
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input)
    {
        match bridge.variable(&v.name) {
            Some(b) if b.causality == Causality::Output && b.base_type == v.base_type => {
                out.push(Connection {
                    name: v.name.clone(),
                    base_type: v.base_type,
                })
            }
            Some(b) => {
                return Err(HarnessError::Runtime(format!(
                    "processor input {} ({}) cannot be connected: the bridge's {} is a {} {}",
                    v.name,
                    v.base_type,
                    b.name,
                    b.base_type,
                    b.causality.name()
                )))
            }
            None => {
                return Err(HarnessError::Runtime(format!(
                    "processor input {} ({}) cannot be connected: the bridge ({}) has no \
                     output of that name",
                    v.name, v.base_type, bridge.model_name
                )))
            }
        }
    }
    if out.is_empty() {
        return Err(HarnessError::Runtime(format!(
            "{} has no inputs: not the processor FMU",
            processor.model_name
        )));
    }
    Ok(out)
}

/// Which of the chain's FMUs a model description is, by its frame channels
/// ([`fmu::fmi::FRAME_CHANNELS`]): the bridge has each as an Integer output, the processor as
/// an Integer input.
fn role(md: &ModelDescription) -> Option<&'static str> {
    let all = |causality: Causality| {
        fmu::fmi::FRAME_CHANNELS.iter().all(|name| {
            md.variable(name)
                .is_some_and(|v| v.causality == causality && v.base_type == BaseType::Integer)
        })
    };
    if all(Causality::Output) {
        Some("bridge")
    } else if all(Causality::Input) {
        Some("processor")
    } else {
        None
    }
}

/// Checks that `--bridge` (at `bridge_path`) is a bridge FMU and `--processor` a processor
/// FMU; two given the wrong way round are named as swapped, in one line (a usage error).
pub fn check_roles(
    bridge_path: &Path,
    bridge: &ModelDescription,
    processor_path: &Path,
    processor: &ModelDescription,
) -> Result<(), HarnessError> {
    let (b, p) = (bridge_path.display(), processor_path.display());
    match (role(bridge), role(processor)) {
        (Some("bridge"), Some("processor")) => Ok(()),
        (Some("processor"), Some("bridge")) => Err(HarnessError::Input(
            Message::field("bridge")
                .text(format!(" {b} and "))
                .then_field("processor")
                .text(format!(
                    " {p} are swapped: {b} is the processor FMU ({}), {p} the bridge FMU \
                     ({}); give ",
                    bridge.model_name, processor.model_name
                ))
                .then_field("bridge")
                .text(format!(" {p} "))
                .then_field("processor")
                .text(format!(" {b}")),
        )),
        (Some(x), Some(y)) if x == y => Err(HarnessError::Input(
            Message::field("bridge")
                .text(format!(" {b} and "))
                .then_field("processor")
                .text(format!(
                    " {p} are both the {x} FMU ({} and {})",
                    bridge.model_name, processor.model_name
                )),
        )),
        (rb, _) => {
            let (field, path, md, wanted) = if rb != Some("bridge") {
                (
                    "bridge",
                    b,
                    bridge,
                    "bridge FMU (every frame channel an Integer output)",
                )
            } else {
                (
                    "processor",
                    p,
                    processor,
                    "processor FMU (every frame channel an Integer input)",
                )
            };
            Err(HarnessError::field(
                field,
                format!(" {path} ({}) is not the {wanted}", md.model_name),
            ))
        }
    }
}

/// The bridge's value of `name` at a sample (its Integer outputs, from its variable table).
pub use fmu::fmi::integer_output as bridge_integer_output;

/// Every bridge parameter for `params`, from the FMU's variable table, in table order.
pub use fmu::fmi::parameter_values as bridge_parameters;

/// The processor's parameters for a crossing of `params`: every Config field the processor
/// declares, from [`firmware_config`] (the configuration `tsd paper` processes that crossing
/// with), typed as the processor declares it, and `filter`. `sensor_count` and `filter` must
/// be declared (else this is not the processor FMU).
pub fn processor_parameters(
    processor: &ModelDescription,
    params: &Params,
    filter: FilterVariant,
) -> Result<Vec<(String, ParamValue)>, HarnessError> {
    let config = firmware_config(params);
    let mut out = Vec::new();
    for field in ConfigField::ALL {
        let Some(v) = processor.variable(field.name()) else {
            if field == ConfigField::SensorCount {
                return Err(HarnessError::Runtime(format!(
                    "{} has no parameter {}: not the processor FMU",
                    processor.model_name,
                    field.name()
                )));
            }
            continue;
        };
        let x = config.field_value(field);
        let value = match v.base_type {
            BaseType::Real => ParamValue::Real(x),
            BaseType::Integer => ParamValue::Integer(x as i32),
            // The shift mode by its name (`ShiftMode::name`).
            BaseType::String if field == ConfigField::ShiftMode => {
                let mode = ShiftMode::from_u32(config.shift_mode).ok_or_else(|| {
                    HarnessError::Runtime(format!("shift_mode {} unknown", config.shift_mode))
                })?;
                ParamValue::String(mode.name().into())
            }
            other => {
                return Err(HarnessError::Runtime(format!(
                    "processor parameter {} is a {other}, expected Real or Integer (String: \
                     shift_mode)",
                    v.name
                )))
            }
        };
        out.push((v.name.clone(), value));
    }
    processor
        .require(FILTER_PARAMETER, BaseType::String)
        .map_err(|e| HarnessError::Runtime(e.to_string()))?;
    out.push((
        FILTER_PARAMETER.into(),
        ParamValue::String(filter.name().into()),
    ));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bridge_parameters_cover_the_table() {
        let p = bridge_parameters(&Params {
            damage: 0.3,
            sensors: fmu::model::SensorLayout::Three,
            ..Params::default()
        });
        assert!(p.contains(&("damage", ParamValue::Real(0.3))));
        assert!(p.contains(&("sensors", ParamValue::Integer(3))));
        assert!(p.contains(&("road", ParamValue::String("iso".into()))));
        assert_eq!(
            value_text(&ParamValue::Real(0.1 + 0.2)),
            "0.30000000000000004"
        );
    }

    #[test]
    fn bridge_outputs_by_name() {
        let sim = fmu::model::Simulation::new(Params {
            road: fmu::model::RoadKind::Smooth,
            ..Params::default()
        })
        .unwrap();
        // At rest on a smooth road: the 0.5 m standoff in 1 um counts.
        assert_eq!(
            bridge_integer_output("h3_counts", sim.outputs()),
            Some(500_000)
        );
        assert_eq!(
            bridge_integer_output("odometer_counts", sim.outputs()),
            Some(0)
        );
        assert_eq!(bridge_integer_output("h3", sim.outputs()), None);
    }
}
