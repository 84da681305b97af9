//! `ConfigField::bounds` is what `Config::derive` enforces on each field alone: just outside
//! a bound the field is rejected by name, at the bound (where the other fields allow it) it
//! passes.
use firmware_core::config::{Config, ConfigField, ShiftMode};

/// A configuration in which `field` at either of its bounds is valid, if one exists.
fn base(field: ConfigField) -> Config {
    use ConfigField as F;
    let mut c = Config {
        shift_mode: ShiftMode::FixedFrames as u32,
        ..Config::five_sensor()
    };
    match field {
        // reading_max_m: one count at the finest resolution .. 2^28 counts at the coarsest;
        // reading_min_m below it.
        F::ReadingMin | F::ReadingMax => {
            c.reading_min_m = 0.0;
            c.reading_max_m = 1e-9;
            c.sensor_resolution_m = 1e-9;
            c.pitch_max_rad = 1e-5;
        }
        F::PitchMax => {
            c.pitch_resolution_rad = 1e-9;
            c.sensor_resolution_m = 1e-5;
        }
        F::SensorResolution => {
            c.reading_max_m = 0.1;
            c.pitch_max_rad = 1e-5;
        }
        F::OdometerResolution => c.sensor_spacing_m = 0.5,
        _ => c.pitch_max_rad = 1e-3,
    }
    c
}

#[test]
fn values_just_outside_the_bounds_are_rejected_by_name() {
    for field in ConfigField::ALL {
        let b = field.bounds();
        assert!(b.min <= b.max, "{field:?}");
        let integer = matches!(
            field,
            ConfigField::SensorCount | ConfigField::MaxGapFrames | ConfigField::ShiftMode
        );
        let below = if integer {
            b.min - 1.0
        } else {
            b.min * (1.0 - 1e-9) - 1e-300
        };
        let above = if integer {
            b.max + 1.0
        } else {
            b.max * (1.0 + 1e-9)
        };
        for v in [below, above, f64::NAN] {
            if integer && (v < 0.0 || v.is_nan()) {
                continue; // u32 fields cannot hold it
            }
            let mut c = base(field);
            c.set_field_value(field, v);
            let e = c.validate().expect_err(&format!("{field:?} = {v}"));
            assert_eq!(e.field, field, "{field:?} = {v}: {e}");
        }
    }
}

#[test]
fn the_bounds_themselves_pass_where_the_other_fields_allow() {
    use ConfigField as F;
    for field in ConfigField::ALL {
        let b = field.bounds();
        for v in [b.min, b.max] {
            let mut c = base(field);
            if field == F::ReadingMax && v == b.max {
                c.sensor_resolution_m = 1e-3;
                c.pitch_max_rad = 1e-3;
            }
            if field == F::ReadingMin {
                // reading_min_m < reading_max_m: the upper bound is exclusive in practice.
                c.sensor_resolution_m = 1e-3;
                c.pitch_max_rad = 1e-3;
                c.reading_max_m = F::ReadingMax.bounds().max;
                if v == b.max {
                    continue;
                }
            }
            if field == F::SensorCount && v == 3.0 {
                c.sensor_count = 3;
            }
            if field == F::SpeedMax && v == b.max {
                c.max_gap_frames = 10;
            }
            c.set_field_value(field, v);
            if let Err(e) = c.validate() {
                panic!("{field:?} = {v}: {e}");
            }
        }
    }
}
