//! The FMI side: [`TsdProcessorFmu`] implements the shared layer's [`fmi2::Model`] on the
//! FMI-free [`ProcessorModel`], its get/set through the layer's table machinery
//! ([`fmi2::variables`]) on the processor's table, and the model description
//! (`modelDescription.xml`, GUID, `documentation/index.html`) is written from that table by
//! the layer's writer.
//!
//! Value references are the table's row indices. A vector fmi2Set* is atomic: the settings
//! are staged on a copy that replaces them only if every value passes.

use crate::model::{ProcessorModel, Settings};
use crate::run::MAX_FRAMES_PER_STEP;
use crate::state_bytes;
use crate::variables::{Table, UNITS, VARIABLES};
use fmi2::description::{
    self, Capabilities, DefaultExperiment, Description, ModelInfo, ScalarVariable,
};
use fmi2::variables::{Changed, Variables};
use fmi2::{CallError, CallResult, Category, Context, StateReader, StateWriter, Status};
use std::sync::OnceLock;

/// `modelIdentifier`.
pub const MODEL_IDENTIFIER: &str = "TsdProcessor";

/// One TsdProcessor FMU instance's model (the FMU's [`fmi2::Model`]; not firmware-core's
/// C-API handle `firmware_core::ffi::TsdProcessor`).
pub struct TsdProcessorFmu {
    model: ProcessorModel,
}

impl TsdProcessorFmu {
    /// The FMI-free model (tests, tools).
    pub fn model(&self) -> &ProcessorModel {
        &self.model
    }
}

impl Variables for TsdProcessorFmu {
    type Values = Settings;
    type Outputs = ProcessorModel;

    fn table() -> &'static Table {
        &VARIABLES
    }

    fn values(&self) -> &Settings {
        &self.model.settings
    }

    fn outputs(&mut self, _: &Context) -> CallResult<&ProcessorModel> {
        Ok(&self.model)
    }

    /// Parameters are fixed once the run exists.
    fn parameters_settable(&self, _: &Context) -> bool {
        !self.model.initialized()
    }

    fn commit(&mut self, _: &mut Context, values: Settings, _: Changed) -> CallResult {
        self.model.settings = values;
        Ok(())
    }
}

impl fmi2::Model for TsdProcessorFmu {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const STATE_MAGIC: [u8; 8] = *b"TSDPRCS1";
    type Snapshot = ProcessorModel;

    fn guid() -> &'static str {
        &self::description().guid
    }

    fn instantiate(_: &mut Context) -> CallResult<Self> {
        Ok(TsdProcessorFmu {
            model: ProcessorModel::default(),
        })
    }

    fn exit_initialization_mode(&mut self, ctx: &mut Context) -> CallResult {
        self.model
            .initialize()
            .map_err(|e| CallError::error(e.to_string()))?;
        let p = &self.model.settings.params;
        let c = &p.config;
        ctx.logger.log(
            Status::Ok,
            Category::Events,
            &format!(
                "initialized: {} sensors {} m apart, {} Hz frames, filter {}, indicators {}",
                c.sensor_count,
                c.sensor_spacing_m,
                c.sample_rate_hz,
                p.filter.name(),
                p.indicators_text()
            ),
        );
        Ok(())
    }

    fn reset(&mut self, _: &mut Context) -> CallResult {
        self.model = ProcessorModel::default();
        Ok(())
    }

    fmi2::table_accessors!();

    fn do_step(&mut self, ctx: &mut Context, current: f64, h: f64) -> CallResult {
        let k = self.model.step(h).map_err(CallError::error)?;
        ctx.trace(|| format!("t = {current} s: {k} frames pushed"));
        Ok(())
    }

    fn snapshot(&self) -> ProcessorModel {
        self.model.clone()
    }

    fn restore(&mut self, snapshot: ProcessorModel) {
        self.model = snapshot;
    }

    fn encode_state(snapshot: &ProcessorModel, out: &mut StateWriter) {
        state_bytes::encode(snapshot, out);
    }

    fn decode_state(
        &self,
        _: &mut Context,
        input: &mut StateReader,
    ) -> Result<ProcessorModel, String> {
        state_bytes::decode(input)
    }
}

/// Everything of the model description but the variables.
pub fn model_info() -> ModelInfo {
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
        units: UNITS.to_vec(),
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
    VARIABLES.scalar_variables()
}

/// The generated model description (GUID and XML).
pub fn description() -> &'static Description {
    static D: OnceLock<Description> = OnceLock::new();
    D.get_or_init(|| Description::new(&model_info(), &scalar_variables()))
}

/// The FMI 3.0 model description of the same table (instantiation token: the GUID's scheme).
pub fn fmi3_description() -> &'static fmi3::description::Description {
    static D: OnceLock<fmi3::description::Description> = OnceLock::new();
    D.get_or_init(|| fmi3::description::Description::new(&model_info(), &scalar_variables()))
}

/// TsdProcessor through FMI 3.0: the same model, rows and state body.
impl fmi3::Model for TsdProcessorFmu {
    fn instantiation_token() -> &'static str {
        &fmi3_description().instantiation_token
    }
}

/// `documentation/index.html` of the FMI 3.0 FMU.
pub fn fmi3_index_html() -> String {
    fmi3::description::documentation(
        &index_html(),
        &description().guid,
        &fmi3_description().instantiation_token,
    )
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
        for v in VARIABLES.iter() {
            assert!(xml.contains(&format!("name=\"{}\"", v.name)), "{}", v.name);
        }
        assert!(xml.contains("<Real start=\"1\" unit=\"m\" min=\"0.1\" max=\"10\"/>"));
        assert!(xml.contains("causality=\"output\" variability=\"constant\" initial=\"exact\""));
        assert!(index_html().contains("k dt"));
    }
}
