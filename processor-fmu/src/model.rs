//! The processor model behind one FMU instance, in FMI-free terms: the settings (parameters
//! and held inputs) and, once initialized, the [`Run`]. The FMI side reads and writes the
//! settings through the variable table ([`crate::variables`]) and steps the model.

use crate::parameters::{ParameterError, Parameters};
use crate::run::{frames_in_step, Inputs, Run};
use firmware_core::Output;

/// What an importer sets: the parameters and the held inputs (a vector fmi2Set* stages a
/// copy).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Settings {
    /// The parameters (fixed once the run exists).
    pub params: Parameters,
    /// The held inputs.
    pub inputs: Inputs,
}

/// One instance's model.
#[derive(Clone, Debug, Default)]
pub struct ProcessorModel {
    /// Parameters and inputs.
    pub settings: Settings,
    /// Built at initialization ([`ProcessorModel::initialize`]).
    pub run: Option<Run>,
}

const NO_OUTPUT: Output = Output {
    seq: 0,
    status: 0,
    travelled_counts: 0,
    raw_q14: [0; firmware_core::frame::INDICATORS],
    filtered_fixed_q14: [0; firmware_core::frame::INDICATORS],
    filtered_float_m: [0.0; firmware_core::frame::INDICATORS],
    indicator_lsb_m: 0.0,
    odometer_resolution_m: 0.0,
};

impl ProcessorModel {
    /// Initialization: cross-field validity ([`Parameters::validate`], firmware-core's
    /// message) and a fresh run.
    pub fn initialize(&mut self) -> Result<(), ParameterError> {
        self.settings.params.validate()?;
        self.run = Some(Run::new(&self.settings.params)?);
        Ok(())
    }

    /// True once initialized: parameters are fixed.
    pub fn initialized(&self) -> bool {
        self.run.is_some()
    }

    /// The last frame's output (all 0 before the first step).
    pub fn last_output(&self) -> &Output {
        self.run.as_ref().map_or(&NO_OUTPUT, Run::output)
    }

    /// Frames pushed so far (0 before the run exists).
    pub fn frames(&self) -> u32 {
        self.run.as_ref().map_or(0, Run::frames)
    }

    /// One communication step of `h` seconds: `h` must be a whole number of frame periods
    /// ([`frames_in_step`]); pushes that many frames with the held inputs.
    pub fn step(&mut self, h: f64) -> Result<u64, String> {
        let k = frames_in_step(h, self.settings.params.config.sample_rate_hz)?;
        let run = self
            .run
            .as_mut()
            .ok_or_else(|| "the model is not initialized".to_string())?;
        run.push_frames(&self.settings.inputs, k);
        Ok(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_output_is_the_default_output() {
        assert_eq!(NO_OUTPUT, Output::default());
        let mut m = ProcessorModel::default();
        assert_eq!(m.last_output(), &Output::default());
        m.initialize().unwrap();
        m.step(0.003).unwrap();
        assert_eq!(m.frames(), 3);
        assert_eq!(m.last_output().seq, 2);
    }

    #[test]
    fn initialization_reports_firmware_cores_cross_field_error() {
        let mut m = ProcessorModel::default();
        m.settings.params.config.sensor_resolution_m = 1e-9;
        let e = m.initialize().unwrap_err();
        assert_eq!(
            e.to_string(),
            "reading_max_m = 1: must be in [1, 2^28] sensor counts (reading_max_m / \
             sensor_resolution_m)"
        );
        assert!(!m.initialized());
    }
}
