//! The processor's outputs as named values, the names of `TsdProcessor.fmu`'s outputs:
//! `<indicator>_raw`, `<indicator>_filtered` for every firmware-core [`Indicator`] (its
//! [`Indicator::name`]), then `status`, `frame_count`, `travelled`, `filter_group_delay`.
//! `tsd simulate --processed` writes them per sample from [`Processor::push`]; `tsd cosim` and
//! the SSP read them from the processor FMU by these names. Every value is a float or an
//! integer written so it round-trips.

use crate::engine::HarnessError;
use crate::processing::{filter_group_delay_samples, firmware_config, Stage};
use firmware_core::butterworth::coefficients;
use firmware_core::{FilterVariant, Indicator, Processor};
use fmu::model::Params;

/// The FMI type of an output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
}

/// The name of an indicator's output: `curvature_raw`, `kurtosis_filtered`, … (firmware-core's
/// [`Indicator::raw_name`] / [`Indicator::filtered_name`], which TsdProcessor.fmu uses too).
pub fn indicator_output(indicator: Indicator, stage: Stage) -> &'static str {
    match stage {
        Stage::Raw => indicator.raw_name(),
        Stage::Filtered => indicator.filtered_name(),
    }
}

/// Status flags (firmware-core `status`), Integer.
pub const STATUS: &str = "status";
/// Frames pushed so far (the step count), Integer.
pub const FRAME_COUNT: &str = "frame_count";
/// Distance travelled since the last restart, m.
pub const TRAVELLED: &str = "travelled";
/// DC group delay of the Butterworth filter, s (firmware-core's, in samples, over the filter
/// table's sample rate).
pub const FILTER_GROUP_DELAY: &str = "filter_group_delay";

/// Every output, in column order, with its type.
pub fn outputs() -> Vec<(String, Kind)> {
    let mut v = Vec::new();
    for i in Indicator::ALL {
        for stage in [Stage::Raw, Stage::Filtered] {
            v.push((indicator_output(i, stage).to_string(), Kind::Real));
        }
    }
    v.push((STATUS.into(), Kind::Integer));
    v.push((FRAME_COUNT.into(), Kind::Integer));
    v.push((TRAVELLED.into(), Kind::Real));
    v.push((FILTER_GROUP_DELAY.into(), Kind::Real));
    v
}

/// The CSV header of the outputs (comma-separated, no leading comma).
pub fn header() -> String {
    outputs()
        .into_iter()
        .map(|(n, _)| n)
        .collect::<Vec<_>>()
        .join(",")
}

/// One output value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
}

impl Value {
    /// Round-trip text: `{:?}` for floats, decimal for integers.
    pub fn text(self) -> String {
        match self {
            Value::Real(v) => format!("{v:?}"),
            Value::Integer(v) => v.to_string(),
        }
    }
}

/// A firmware [`Processor`] for a crossing and the output values of every frame it is given.
pub struct ProcessedOutputs {
    processor: Processor,
    filter: FilterVariant,
    delay_s: f64,
    frames: u32,
}

impl ProcessedOutputs {
    /// The processor of `params`' sensors ([`firmware_config`]).
    pub fn new(params: &Params, filter: FilterVariant) -> Result<Self, HarnessError> {
        let config = firmware_config(params);
        let processor = Processor::new(&config).map_err(crate::processing::cannot_process)?;
        Ok(ProcessedOutputs {
            processor,
            filter,
            delay_s: filter_group_delay_samples() / coefficients::SAMPLE_RATE_HZ,
            frames: 0,
        })
    }

    /// Pushes the next frame (sequence number = frames pushed before) and returns the output
    /// values in [`outputs`] order.
    pub fn push(&mut self, o: &fmu::model::Outputs) -> Vec<Value> {
        let out = self.processor.push(&crate::frame::frame_of(self.frames, o));
        self.frames = self.frames.wrapping_add(1);
        let mut v = Vec::with_capacity(10);
        for i in Indicator::ALL {
            v.push(Value::Real(out.raw_m(i)));
            v.push(Value::Real(out.filtered_m(i, self.filter)));
        }
        v.push(Value::Integer(out.status as i64));
        v.push(Value::Integer(self.frames as i64));
        v.push(Value::Real(out.travelled_m()));
        v.push(Value::Real(self.delay_s));
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_indicators() {
        assert_eq!(
            header(),
            "curvature_raw,curvature_filtered,curvature_no_pitch_raw,\
             curvature_no_pitch_filtered,kurtosis_raw,kurtosis_filtered,status,frame_count,\
             travelled,filter_group_delay"
        );
    }

    #[test]
    fn values_match_the_columns() {
        let params = Params::default();
        let sim = fmu::model::Simulation::new(params.clone()).unwrap();
        let mut p = ProcessedOutputs::new(&params, FilterVariant::F32).unwrap();
        let v = p.push(sim.outputs());
        assert_eq!(v.len(), outputs().len());
        for (value, (_, kind)) in v.iter().zip(outputs()) {
            assert_eq!(matches!(value, Value::Integer(_)), kind == Kind::Integer);
        }
        // First frame: restarted, nothing valid yet, one frame pushed, 45.77 ms delay.
        assert_eq!(
            v[6],
            Value::Integer(
                (firmware_core::status::RESTARTED | firmware_core::status::WARMING_UP) as i64
            )
        );
        assert_eq!(v[7], Value::Integer(1));
        let Value::Real(d) = v[9] else { panic!() };
        assert!((d - 0.04577).abs() < 5e-6, "{d}");
    }
}
