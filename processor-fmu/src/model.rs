//! The processor model behind one FMU instance, in FMI-free terms: the parameters, the held
//! inputs and, once initialized, the [`Run`]. The FMI layer maps value references and calls
//! onto these methods.

use crate::parameters::{ParamError, Parameters};
use crate::run::{frames_in_step, Inputs, Run};
use crate::variables::{read_output, Access, Variable};

/// One instance's model.
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// The parameters (fixed once the run exists).
    pub params: Parameters,
    /// The held inputs.
    pub inputs: Inputs,
    /// Built at initialization ([`Model::initialize`]).
    pub run: Option<Run>,
}

/// Why a value could not be written.
#[derive(Clone, Debug, PartialEq)]
pub enum SetError {
    /// Outside the variable's allowed values.
    Param(ParamError),
    /// The variable cannot be written with this type (the caller names the function).
    WrongType,
    /// An output.
    Output,
    /// A parameter after initialization.
    Fixed,
}

impl From<ParamError> for SetError {
    fn from(e: ParamError) -> Self {
        SetError::Param(e)
    }
}

impl Model {
    /// Initialization: cross-field validity ([`Parameters::validate`], firmware-core's
    /// message) and a fresh run.
    pub fn initialize(&mut self) -> Result<(), ParamError> {
        self.params.validate()?;
        self.run = Some(Run::new(&self.params)?);
        Ok(())
    }

    /// True once initialized: parameters are fixed.
    pub fn initialized(&self) -> bool {
        self.run.is_some()
    }

    /// Writes a Real variable.
    pub fn set_real(&mut self, var: &Variable, v: f64) -> Result<(), SetError> {
        match var.access {
            Access::RealField(f) => {
                self.parameter_settable()?;
                var.check(v)?;
                self.params.config.set_field_value(f, v);
                Ok(())
            }
            Access::RealOutput(_) | Access::Constant(_) => Err(SetError::Output),
            _ => Err(SetError::WrongType),
        }
    }

    /// Writes an Integer variable.
    pub fn set_integer(&mut self, var: &Variable, v: i32) -> Result<(), SetError> {
        match var.access {
            Access::IntField(f) => {
                self.parameter_settable()?;
                var.check(v as f64)?;
                self.params.config.set_field_value(f, v as f64);
                Ok(())
            }
            Access::Input(slot) => {
                self.inputs.0[slot] = v;
                Ok(())
            }
            Access::IntOutput(_) => Err(SetError::Output),
            _ => Err(SetError::WrongType),
        }
    }

    /// Writes a String variable.
    pub fn set_string(&mut self, var: &Variable, v: &str) -> Result<(), SetError> {
        match var.access {
            Access::Text { set, .. } => {
                self.parameter_settable()?;
                Ok(set(&mut self.params, v)?)
            }
            _ => Err(SetError::WrongType),
        }
    }

    fn parameter_settable(&self) -> Result<(), SetError> {
        if self.initialized() {
            Err(SetError::Fixed)
        } else {
            Ok(())
        }
    }

    /// Reads a Real variable (`None`: not a Real).
    pub fn get_real(&self, var: &Variable) -> Option<f64> {
        match var.access {
            Access::RealField(f) => Some(self.params.config.field_value(f)),
            Access::RealOutput(_) | Access::Constant(_) => {
                read_output(var, self.run.as_ref(), &self.params)
            }
            _ => None,
        }
    }

    /// Reads an Integer variable (`None`: not an Integer).
    pub fn get_integer(&self, var: &Variable) -> Option<i32> {
        match var.access {
            Access::IntField(f) => Some(self.params.config.field_value(f) as i32),
            Access::Input(slot) => Some(self.inputs.0[slot]),
            Access::IntOutput(_) => {
                read_output(var, self.run.as_ref(), &self.params).map(|v| v as i32)
            }
            _ => None,
        }
    }

    /// Reads a String variable (`None`: not a String).
    pub fn get_string(&self, var: &Variable) -> Option<String> {
        match var.access {
            Access::Text { get, .. } => Some(get(&self.params)),
            _ => None,
        }
    }

    /// One communication step of `h` seconds: `h` must be a whole number of frame periods
    /// ([`frames_in_step`]); pushes that many frames with the held inputs.
    pub fn step(&mut self, h: f64) -> Result<u64, String> {
        let k = frames_in_step(h, self.params.config.sample_rate_hz)?;
        let run = self
            .run
            .as_mut()
            .ok_or_else(|| "the model is not initialized".to_string())?;
        run.push_frames(&self.inputs, k);
        Ok(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{value_reference, variables};

    fn var(name: &str) -> &'static Variable {
        &variables()[value_reference(name).unwrap() as usize]
    }

    #[test]
    fn parameters_are_fixed_after_initialization_and_inputs_are_not() {
        let mut m = Model::default();
        m.set_integer(var("sensor_count"), 3).unwrap();
        m.set_real(var("sensor_spacing_m"), 2.0).unwrap();
        assert_eq!(
            m.set_integer(var("sensor_count"), 4),
            Err(SetError::Param(ParamError {
                name: "sensor_count",
                value: "4".into(),
                allowed: "must be 3 or 5".into()
            }))
        );
        assert_eq!(
            m.set_real(var("sensor_count"), 3.0),
            Err(SetError::WrongType)
        );
        assert_eq!(m.set_real(var("curvature_raw"), 0.0), Err(SetError::Output));
        m.initialize().unwrap();
        assert_eq!(
            m.set_real(var("sensor_spacing_m"), 1.0),
            Err(SetError::Fixed)
        );
        assert_eq!(m.set_string(var("filter"), "f32"), Err(SetError::Fixed));
        m.set_integer(var("h1_counts"), 123).unwrap();
        assert_eq!(m.get_integer(var("h1_counts")), Some(123));
        assert_eq!(m.get_integer(var("sensor_count")), Some(3));
        assert_eq!(m.get_real(var("sensor_spacing_m")), Some(2.0));
    }

    #[test]
    fn initialization_reports_firmware_cores_cross_field_error() {
        let mut m = Model::default();
        m.set_real(var("sensor_resolution_m"), 1e-9).unwrap();
        let e = m.initialize().unwrap_err();
        assert_eq!(
            e.to_string(),
            "reading_max_m = 1: must be in [1, 2^28] sensor counts (reading_max_m / \
             sensor_resolution_m)"
        );
        assert!(!m.initialized());
    }
}
