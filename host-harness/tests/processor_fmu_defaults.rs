//! The processor FMU's start values are the firmware configuration the harness runs the
//! paper scenario with, field by field, and its output names are firmware-core's.
use firmware_core::{ConfigField, Indicator};
use fmu::model::Params;
use host_harness::processing::firmware_config;
use processor_fmu::parameters::{Filter, Parameters, ALL_INDICATORS};
use processor_fmu::variables::{real_field, value_reference, variables};

#[test]
fn fmu_start_values_equal_the_harness_firmware_config() {
    let harness = firmware_config(&Params::default());
    let fmu = Parameters::default();
    for f in ConfigField::ALL {
        assert_eq!(
            real_field(&fmu.config, f).to_bits(),
            real_field(&harness, f).to_bits(),
            "{}",
            f.name()
        );
        // The start value written into modelDescription.xml reads back to it.
        let var = &variables()[value_reference(f.name()).unwrap() as usize];
        let start = var.start().unwrap();
        if f != ConfigField::ShiftMode {
            assert_eq!(
                start.parse::<f64>().unwrap(),
                real_field(&harness, f),
                "{}",
                f.name()
            );
        }
    }
    assert_eq!(fmu.config, harness);
    // The harness plots the fixed-point filter of every indicator.
    assert_eq!((fmu.filter, fmu.indicators), (Filter::Q31, ALL_INDICATORS));
    for i in Indicator::ALL {
        assert!(value_reference(i.raw_name()).is_some());
        assert!(value_reference(i.filtered_name()).is_some());
    }
}
