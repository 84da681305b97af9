//! Property tests: arbitrary frame streams never panic, never produce NaN, stay bounded, and
//! invalid indicators hold their values.
use firmware_core::{status, Config, Frame, Indicator, Processor};
use proptest::prelude::*;

fn frame_strategy() -> impl Strategy<Value = (u32, [i32; 5], i32, i32)> {
    (
        prop_oneof![8 => Just(1u32), 1 => 0u32..20, 1 => any::<u32>()],
        prop_oneof![
            3 => prop::array::uniform5(400_000i32..600_000),
            1 => prop::array::uniform5(any::<i32>()),
        ],
        prop_oneof![3 => -100_000i32..100_000, 1 => any::<i32>()],
        prop_oneof![8 => 0i32..40_000, 1 => any::<i32>()],
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn random_streams_are_safe(five in any::<bool>(), steps in prop::collection::vec(frame_strategy(), 1..600)) {
        let cfg = if five { Config::five_sensor() } else { Config::three_sensor() };
        let mut p = Processor::new(&cfg).unwrap();
        let (mut seq, mut odo) = (0u32, 0i32);
        let mut prev = None;
        // The fixed path can overshoot the input full scale by the cascade's l1 gain (1.71).
        let limit_m = 1.8 * (1u64 << 17) as f64 * cfg.sensor_resolution_m;
        for (dseq, h, pitch, dodo) in steps {
            seq = seq.wrapping_add(dseq);
            odo = odo.wrapping_add(dodo);
            let o = p.push(&Frame { seq, h_counts: h, pitch_counts: pitch, odometer_counts: odo });
            for i in Indicator::ALL {
                prop_assert!(o.filtered_float_m(i).is_finite());
                prop_assert!(o.filtered_float_m(i).abs() <= limit_m);
                if let Some(prev) = prev {
                    let prev: firmware_core::Output = prev;
                    if !o.is_valid(i) && o.status & status::RESTARTED == 0 {
                        prop_assert_eq!(o.raw_q14[i as usize], prev.raw_q14[i as usize]);
                        prop_assert_eq!(o.filtered_fixed_q14[i as usize], prev.filtered_fixed_q14[i as usize]);
                    }
                }
            }
            if !five {
                prop_assert!(!o.is_valid(Indicator::Kurtosis));
            }
            prev = Some(o);
        }
    }
}
