//! The processor FMU's start values are the firmware configuration the harness runs the
//! paper scenario with, field by field, and its output names are firmware-core's.
use firmware_core::FilterVariant;
use firmware_core::{ConfigField, Indicator};
use fmu::model::Params;
use harness_core::processing::firmware_config;
use processor_fmu::parameters::{Parameters, ALL_INDICATORS};
use processor_fmu::variables::{value_reference, variables};

#[test]
fn fmu_start_values_equal_the_harness_firmware_config() {
    let harness = firmware_config(&Params::default());
    let fmu = Parameters::default();
    for f in ConfigField::ALL {
        assert_eq!(
            fmu.config.field_value(f).to_bits(),
            harness.field_value(f).to_bits(),
            "{}",
            f.name()
        );
        // The start value written into modelDescription.xml reads back to it.
        let var = &variables()[value_reference(f.name()).unwrap() as usize];
        let start = var.start.clone().unwrap();
        if f != ConfigField::ShiftMode {
            assert_eq!(
                start.parse::<f64>().unwrap(),
                harness.field_value(f),
                "{}",
                f.name()
            );
        }
    }
    assert_eq!(fmu.config, harness);
    // The harness plots the fixed-point filter of every indicator.
    assert_eq!(
        (fmu.filter, fmu.indicators),
        (FilterVariant::Q31, ALL_INDICATORS)
    );
    for i in Indicator::ALL {
        assert!(value_reference(i.raw_name()).is_some());
        assert!(value_reference(i.filtered_name()).is_some());
    }
}

/// The co-simulation timing: with 1 ms steps and the processor's inputs set from the bridge's
/// outputs at each step's start, the processor's outputs after the step starting at `n dt`
/// are the harness's firmware output of frame n, for a whole default crossing. (The FMU runs
/// only the filter variant its outputs carry, `q31` by default: the f32 filter values are
/// not computed, everything else is bit-identical.)
#[test]
fn one_ms_steps_reproduce_the_harness_firmware_trace() {
    use harness_core::engine::{RecordedOutputs, Runner};
    use harness_core::processing::process_crossing;
    use processor_fmu::model::ProcessorModel;
    use processor_fmu::run::Inputs;

    let params = Params::default();
    let trace = process_crossing(&mut Runner::InProcess, &params, RecordedOutputs::All).unwrap();
    let mut model = ProcessorModel::default();
    model.initialize().unwrap();
    for (n, o) in trace.outputs.iter().enumerate() {
        let h = o.h_counts;
        model.settings.inputs = Inputs([
            h[0],
            h[1],
            h[2],
            h[3],
            h[4],
            o.pitch_counts,
            o.odometer_counts,
        ]);
        model.step(1e-3).unwrap();
        let run = model.run.as_ref().unwrap();
        let want = &trace.firmware[n];
        let got = firmware_core::Output {
            filtered_float_m: want.filtered_float_m,
            ..*run.output()
        };
        assert_eq!(&got, want, "frame {n}");
        assert_eq!(run.frames() as usize, n + 1);
    }
    // The crossing exercised the indicators.
    assert!(trace.firmware.iter().any(|o| o.status & 3 == 3));
}
