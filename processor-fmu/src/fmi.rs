//! The FMI side: [`TsdProcessor`] implements the shared layer's [`fmi2::Model`] on the
//! FMI-free [`Model`], and the model description (`modelDescription.xml`, GUID,
//! `documentation/index.html`) is written from the variable table by the layer's writer.
//!
//! Value references are the table's row indices. A vector fmi2Set* is atomic: the parameters
//! and inputs are restored if any value is refused.

use crate::model::{Model, SetError};
use crate::run::MAX_FRAMES_PER_STEP;
use crate::state_bytes;
use crate::variables::{variable, variables, Variable, VariableKind, UNITS};
use fmi2::description::{
    self, BaseUnit, Capabilities, DefaultExperiment, Description, Initial, ModelInfo,
    ScalarVariable, Unit, Variability,
};
use fmi2::{CallError, CallResult, Category, Context, StateReader, StateWriter, Status};
use std::sync::OnceLock;

/// `modelIdentifier`.
pub const MODEL_IDENTIFIER: &str = "TsdProcessor";

/// One FMU instance's model.
pub struct TsdProcessor {
    model: Model,
}

impl TsdProcessor {
    /// The FMI-free model (tests, tools).
    pub fn model(&self) -> &Model {
        &self.model
    }
}

fn row(vr: u32) -> CallResult<&'static Variable> {
    variable(vr).ok_or_else(|| {
        CallError::error(format!(
            "unknown value reference {vr} (valid: 0..={})",
            variables().len() - 1
        ))
    })
}

/// The message of a refused value.
fn set_error(e: SetError, vr: u32, var: &Variable, function: &str) -> CallError {
    CallError::error(match e {
        SetError::Param(e) => e.to_string(),
        SetError::WrongType => format!(
            "value reference {vr} ({}) is {} variable, {function} cannot access it",
            var.name,
            var.var_type().with_article()
        ),
        SetError::Output => format!(
            "value reference {vr} ({}) is an output: it cannot be set",
            var.name
        ),
        SetError::Fixed => format!(
            "{} is a fixed parameter: it can only be set before fmi2ExitInitializationMode",
            var.name
        ),
    })
}

fn wrong_type(vr: u32, var: &Variable, function: &str) -> CallError {
    set_error(SetError::WrongType, vr, var, function)
}

impl TsdProcessor {
    /// The vector fmi2Set* the three share: every value through `set`; if one is refused the
    /// parameters and inputs are as before the call.
    fn set_all<T: Copy + std::fmt::Debug>(
        &mut self,
        ctx: &mut Context,
        vrs: &[u32],
        values: &[T],
        function: &str,
        set: impl Fn(&mut Model, &Variable, T) -> Result<(), SetError>,
    ) -> CallResult {
        let (params, inputs) = (self.model.params, self.model.inputs);
        for (&vr, &v) in vrs.iter().zip(values) {
            let result = row(vr).and_then(|var| {
                set(&mut self.model, var, v).map_err(|e| set_error(e, vr, var, function))?;
                ctx.trace(|| format!("set {} = {v:?}", var.name));
                Ok(())
            });
            if let Err(e) = result {
                self.model.params = params;
                self.model.inputs = inputs;
                return Err(e);
            }
        }
        Ok(())
    }
}

impl fmi2::Model for TsdProcessor {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const STATE_MAGIC: [u8; 8] = *b"TSDPRCS1";
    type Snapshot = Model;

    fn guid() -> &'static str {
        &self::description().guid
    }

    fn instantiate(_: &mut Context) -> CallResult<Self> {
        Ok(TsdProcessor {
            model: Model::default(),
        })
    }

    fn exit_initialization_mode(&mut self, ctx: &mut Context) -> CallResult {
        self.model
            .initialize()
            .map_err(|e| CallError::error(e.to_string()))?;
        let c = &self.model.params.config;
        ctx.logger.log(
            Status::Ok,
            Category::Events,
            &format!(
                "initialized: {} sensors {} m apart, {} Hz frames, filter {}, indicators {}",
                c.sensor_count,
                c.sensor_spacing_m,
                c.sample_rate_hz,
                self.model.params.filter.name(),
                self.model.params.indicators_text()
            ),
        );
        Ok(())
    }

    fn reset(&mut self, _: &mut Context) -> CallResult {
        self.model = Model::default();
        Ok(())
    }

    fn get_real(&mut self, _: &mut Context, vrs: &[u32], values: &mut [f64]) -> CallResult {
        for (&vr, v) in vrs.iter().zip(values) {
            let var = row(vr)?;
            *v = self
                .model
                .get_real(var)
                .ok_or_else(|| wrong_type(vr, var, "fmi2GetReal"))?;
        }
        Ok(())
    }

    fn get_integer(&mut self, _: &mut Context, vrs: &[u32], values: &mut [i32]) -> CallResult {
        for (&vr, v) in vrs.iter().zip(values) {
            let var = row(vr)?;
            *v = self
                .model
                .get_integer(var)
                .ok_or_else(|| wrong_type(vr, var, "fmi2GetInteger"))?;
        }
        Ok(())
    }

    fn get_string(&mut self, _: &mut Context, vrs: &[u32]) -> CallResult<Vec<String>> {
        vrs.iter()
            .map(|&vr| {
                let var = row(vr)?;
                self.model
                    .get_string(var)
                    .ok_or_else(|| wrong_type(vr, var, "fmi2GetString"))
            })
            .collect()
    }

    fn set_real(&mut self, ctx: &mut Context, vrs: &[u32], values: &[f64]) -> CallResult {
        self.set_all(ctx, vrs, values, "fmi2SetReal", |m, var, v| {
            m.set_real(var, v)
        })
    }

    fn set_integer(&mut self, ctx: &mut Context, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_all(ctx, vrs, values, "fmi2SetInteger", |m, var, v| {
            m.set_integer(var, v)
        })
    }

    fn set_string(&mut self, ctx: &mut Context, vrs: &[u32], values: &[&str]) -> CallResult {
        self.set_all(ctx, vrs, values, "fmi2SetString", |m, var, v| {
            m.set_string(var, v)
        })
    }

    fn do_step(&mut self, ctx: &mut Context, current: f64, h: f64) -> CallResult {
        let k = self.model.step(h).map_err(CallError::error)?;
        ctx.trace(|| format!("t = {current} s: {k} frames pushed"));
        Ok(())
    }

    fn snapshot(&self) -> Model {
        self.model.clone()
    }

    fn restore(&mut self, snapshot: Model) {
        self.model = snapshot;
    }

    fn encode_state(snapshot: &Model, out: &mut StateWriter) {
        out.blob(&state_bytes::encode(snapshot));
    }

    fn decode_state(&self, _: &mut Context, input: &mut StateReader) -> Result<Model, String> {
        state_bytes::decode(input.blob("TsdProcessor model state")?)
    }
}

/// Everything of the model description but the variables.
pub fn model_info() -> ModelInfo {
    let units = UNITS
        .iter()
        .map(|&(name, _)| Unit {
            name,
            base: match name {
                "m" => BaseUnit {
                    m: 1,
                    ..BaseUnit::default()
                },
                "s" => BaseUnit {
                    s: 1,
                    ..BaseUnit::default()
                },
                "rad" => BaseUnit {
                    rad: 1,
                    ..BaseUnit::default()
                },
                "Hz" => BaseUnit {
                    s: -1,
                    ..BaseUnit::default()
                },
                "m/s" => BaseUnit {
                    m: 1,
                    s: -1,
                    ..BaseUnit::default()
                },
                other => unreachable!("unit {other} without base units"),
            },
        })
        .collect();
    ModelInfo {
        model_identifier: MODEL_IDENTIFIER,
        description: "firmware-core's on-vehicle TSD Processor (acquisition checks, \
                      distance-indexed time shift, curvature / curvature without pitch / \
                      kurtosis, 9th-order Butterworth) sampling its held Integer inputs once \
                      per frame; a step of h = k / sample_rate_hz pushes k frames"
            .into(),
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: concat!("processor-fmu ", env!("CARGO_PKG_VERSION")),
        capabilities: Capabilities::default(),
        units,
        log_categories: fmi2::logger::all_categories(&[]),
        default_experiment: Some(DefaultExperiment {
            start_time: 0.0,
            stop_time: None,
            step_size: Some(
                1.0 / crate::parameters::Parameters::default()
                    .config
                    .sample_rate_hz,
            ),
        }),
    }
}

/// The variable table as the layer's scalar variables (vr = index).
pub fn scalar_variables() -> Vec<ScalarVariable> {
    variables()
        .iter()
        .enumerate()
        .map(|(vr, v)| {
            let (causality, variability, initial) = match v.kind() {
                VariableKind::Parameter => {
                    (description::Causality::Parameter, Variability::Fixed, None)
                }
                VariableKind::Input => (description::Causality::Input, Variability::Discrete, None),
                VariableKind::Output => (
                    description::Causality::Output,
                    Variability::Discrete,
                    Some(Initial::Calculated),
                ),
                VariableKind::ConstantOutput => (
                    description::Causality::Output,
                    Variability::Constant,
                    Some(Initial::Exact),
                ),
            };
            let bounds = v.bounds();
            ScalarVariable {
                name: v.name.into(),
                value_reference: vr as u32,
                description: v.full_description(),
                causality,
                variability,
                initial,
                base_type: v.var_type(),
                start: v.start(),
                unit: v.unit.map(str::to_string),
                min: bounds.map(|b| b.min),
                max: bounds.map(|b| b.max),
            }
        })
        .collect()
}

/// The generated model description (GUID and XML).
pub fn description() -> &'static Description {
    static D: OnceLock<Description> = OnceLock::new();
    D.get_or_init(|| Description::new(&model_info(), &scalar_variables()))
}

/// `documentation/index.html`.
pub fn index_html() -> String {
    let body = format!(
        "<p>firmware-core's on-vehicle <code>Processor</code> as an FMU. Connect the inputs \
         to TsdBridge.fmu's Integer outputs of the same names; every output is \
         <code>Processor::push</code> of the frame the inputs make, bit for bit.</p>\n\
         <h2>Timing</h2>\n<p>The processor samples its held inputs once per frame period \
         <code>dt = 1 / sample_rate_hz</code>. A communication step <code>h = k dt</code> \
         (k a whole number from 1 to {MAX_FRAMES_PER_STEP}, to 1e-9 relative) pushes k \
         frames carrying the inputs set before the step, numbered on from the frames pushed so \
         far (the first frame of a run is seq 0): the step starting at <code>t = n dt</code> \
         pushes frame n with the inputs set at t. Any other step size is an fmi2Error naming h \
         and the frame period. Outputs are those of the last frame (0 before the first \
         step).</p>\n<h2>Parameters</h2>\n<p>firmware-core's <code>Config</code> fields \
         under their Rust names, declared min/max = firmware-core's per-field bounds \
         (checked by fmi2Set*); their combination is checked by \
         fmi2ExitInitializationMode with firmware-core's message. Readings or pitch outside \
         the configured ranges are not FMI errors: the frame is rejected (status bit 4), as on \
         the vehicle.</p>\n"
    );
    description::index_html(&model_info(), &scalar_variables(), &body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_description_declares_every_variable_with_its_range() {
        let xml = &description().xml;
        assert!(xml.contains("modelIdentifier=\"TsdProcessor\""));
        assert!(xml.contains("canHandleVariableCommunicationStepSize=\"true\""));
        assert!(xml.contains("canSerializeFMUstate=\"true\""));
        assert!(xml.contains("providesDirectionalDerivative=\"false\""));
        for v in variables() {
            assert!(xml.contains(&format!("name=\"{}\"", v.name)), "{}", v.name);
        }
        assert!(xml.contains("<Real start=\"1\" unit=\"m\" min=\"0.1\" max=\"10\"/>"));
        assert!(xml.contains("causality=\"output\" variability=\"constant\" initial=\"exact\""));
        assert!(index_html().contains("k dt"));
    }
}
