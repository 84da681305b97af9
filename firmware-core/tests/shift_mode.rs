//! `Config::shift_mode`: the naive fixed-frame shift against the distance-indexed default.
//! At constant speed with the shift a whole number of frames both read the same stored
//! sample (bit-identical outputs); while braking the fixed shift is the plain frame
//! difference of the readings and lets the road through.
mod common;

use common::{config_for, exact_scenario, run};
use firmware_core::golden::Golden;
use firmware_core::synthetic::Scenario;
use firmware_core::{Config, ConfigField, Frame, Indicator, Output, Processor, ShiftMode};

fn fixed(mut c: Config, nominal_speed_m_s: f64) -> Config {
    c.shift_mode = ShiftMode::FixedFrames as u32;
    c.nominal_speed_m_s = nominal_speed_m_s;
    c
}

fn assert_same(a: &[Output], b: &[Output], what: &str) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        // Output has f32 fields: compare bits (and every other field) through Debug.
        assert_eq!(format!("{x:?}"), format!("{y:?}"), "{what}: frame {k}");
    }
}

#[test]
fn default_is_distance_indexed() {
    for c in [
        Config::three_sensor(),
        Config::five_sensor(),
        Config::default(),
    ] {
        assert_eq!(c.shift_mode, ShiftMode::Distance as u32);
        let d = c.derive().unwrap();
        assert_eq!(d.shift_mode, ShiftMode::Distance);
        assert_eq!((d.curvature_shift_frames, d.kurtosis_shift_frames), (0, 0));
    }
}

#[test]
fn fixed_shift_frames_are_spacing_over_nominal_speed() {
    // round(spacing * 1000 Hz / v) frames, two spacings for the kurtosis.
    let cases = [
        (Config::three_sensor(), 20.0, 100, 200),
        (Config::five_sensor(), 20.0, 50, 100),
        (Config::five_sensor(), 15.0, 67, 133),
        (Config::three_sensor(), 100.0, 20, 40),
    ];
    for (c, v, short, long) in cases {
        let d = fixed(c, v).derive().unwrap();
        assert_eq!(d.shift_mode, ShiftMode::FixedFrames);
        assert_eq!(
            (d.curvature_shift_frames, d.kurtosis_shift_frames),
            (short, long),
            "{} sensors at {v} m/s",
            c.sensor_count
        );
        // The odometer shifts are unchanged (the acquisition checks use them).
        assert_eq!(
            d.curvature_shift_counts,
            c.derive().unwrap().curvature_shift_counts
        );
    }
}

#[test]
fn invalid_mode_and_nominal_speed_are_named() {
    let mut c = Config::five_sensor();
    c.shift_mode = 2;
    let e = c.validate().unwrap_err();
    assert_eq!(e.field, ConfigField::ShiftMode);
    assert_eq!(
        e.to_string(),
        "shift_mode = 2: must be 0 (distance-indexed) or 1 (fixed frames)"
    );
    for v in [0.5, 0.0, -20.0, 100.5, f64::NAN, f64::INFINITY] {
        let e = fixed(Config::five_sensor(), v).validate().unwrap_err();
        assert_eq!(e.field, ConfigField::NominalSpeed, "{v}");
        assert_eq!(
            e.to_string(),
            format!("nominal_speed_m_s = {v}: must be in [1, 100] m/s")
        );
    }
    for v in [1.0, 100.0] {
        assert!(fixed(Config::three_sensor(), v).validate().is_ok());
    }
    // The distance-indexed mode never reads the nominal speed.
    let mut c = Config::three_sensor();
    c.nominal_speed_m_s = f64::NAN;
    assert!(c.validate().is_ok());
    // The C API names both fields.
    let name = |f: ConfigField| {
        let p = firmware_core::ffi::tsd_error_field_name(-(f as i32 + 1));
        // SAFETY: tsd_error_field_name returns a static NUL-terminated string.
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_str()
            .unwrap()
            .to_owned()
    };
    assert_eq!(name(ConfigField::ShiftMode), "shift_mode");
    assert_eq!(name(ConfigField::NominalSpeed), "nominal_speed_m_s");
}

/// Every frame at exactly 20 m/s (20 000 odometer counts per frame): the distance-indexed
/// lookup of `distance - spacing` lands on the entry of frame `k - spacing / 0.02 m`, the
/// one the fixed shift reads, so every output is bit-identical (raw, both filters, flags).
#[test]
fn fixed_frames_equal_distance_at_the_nominal_speed() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden");
    let engine = std::fs::read(dir.join("engine5.bin")).unwrap();
    let g = Golden::parse(&engine).unwrap();
    let engine_frames: Vec<Frame> = g.frames().collect();
    let mut cases = vec![("engine5".to_owned(), g.config(), engine_frames)];
    for n in [3, 5] {
        let sc = Scenario {
            sensor_count: n,
            spacing_m: if n == 3 { 2.0 } else { 1.0 },
            ..Scenario::paper_crossing()
        };
        cases.push((
            format!("paper crossing, {n} sensors"),
            config_for(n),
            sc.frames(),
        ));
    }
    for (name, config, frames) in cases {
        // The premise: a constant odometer step of 20 000 counts.
        assert!(
            frames
                .windows(2)
                .all(|w| w[1].odometer_counts.wrapping_sub(w[0].odometer_counts) == 20_000),
            "{name}: not exactly 20 m/s"
        );
        let distance = run(&config, &frames);
        let frames_mode = run(&fixed(config, 20.0), &frames);
        assert_same(&distance, &frames_mode, &name);
        assert!(
            distance.iter().any(|o| o.raw_q14[1] != 0),
            "{name}: all zero"
        );
    }
}

/// Braking 30 -> 10 m/s on the exact (integer) scenario: the fixed-frame mode's raw
/// indicators are exactly the readings' plain frame differences
/// `(hA - hB)[k - N] - (hB - hC)[k]` (eq. 11) and `(hA - 2hB + hC)[k - 2N'] - (hC - 2hD +
/// hE)[k]` (eq. 14) in Q14, and they carry the road, which the distance-indexed mode removes.
#[test]
fn fixed_frames_is_the_plain_frame_shift_and_leaks_the_road_while_braking() {
    for n in [3, 5] {
        let sc = Scenario {
            speed_m_s: 30.0,
            acceleration_m_s2: -4.0,
            frames: 5000,
            start_x_m: -80.0,
            ..exact_scenario(n)
        };
        let frames = sc.frames();
        let config = fixed(config_for(n), 20.0);
        let d = config.derive().unwrap();
        let outs = run(&config, &frames);
        let h = |k: usize, i: usize| frames[k].h_counts[i] as i64;
        let (ns, nl) = (
            d.curvature_shift_frames as usize,
            d.kurtosis_shift_frames as usize,
        );
        let mut worst_fixed = 0i64;
        for (k, o) in outs.iter().enumerate() {
            assert_eq!(o.is_valid(Indicator::Curvature), k >= ns, "frame {k}");
            if k >= ns {
                let c = (h(k - ns, 0) - h(k - ns, 1)) - (h(k, 1) - h(k, 2));
                assert_eq!(o.raw_q14[0] as i64, c << 14, "{n} sensors, frame {k}");
                worst_fixed = worst_fixed.max(c.abs());
            }
            if n == 5 && k >= nl {
                let kw = (h(k - nl, 0) - 2 * h(k - nl, 1) + h(k - nl, 2))
                    - (h(k, 2) - 2 * h(k, 3) + h(k, 4));
                assert_eq!(o.raw_q14[2] as i64, kw << 14, "kurtosis, frame {k}");
            }
        }
        // The distance-indexed mode on the same frames: interpolation error only (bounded
        // in tests/indicators.rs, a few counts here).
        let adjusted = run(&config_for(n), &frames);
        let worst_distance = adjusted
            .iter()
            .filter(|o| o.is_valid(Indicator::Curvature))
            .map(|o| (o.raw_q14[0] as i64).abs() >> 14)
            .max()
            .unwrap();
        assert!(
            worst_fixed > 20 * worst_distance.max(1),
            "{n} sensors: fixed {worst_fixed} vs distance {worst_distance} counts"
        );
    }
}

/// The fixed-frame lines follow the sequence number: a dropped frame still counts as one
/// frame of shift, and a long gap restarts them as in the distance mode.
#[test]
fn fixed_frames_count_dropped_frames() {
    let frames = exact_scenario(3).frames();
    let config = fixed(config_for(3), 20.0);
    let mut p = Processor::new(&config).unwrap();
    let mut outs = Vec::new();
    for (k, f) in frames.iter().enumerate() {
        // Frames 500 and 501 lost.
        if k == 500 || k == 501 {
            continue;
        }
        outs.push((k, p.push(f)));
    }
    // At frame 700 the shift reads frame 600 (both present): the plain difference.
    let h = |k: usize, i: usize| frames[k].h_counts[i] as i64;
    let (_, o) = outs.iter().find(|(k, _)| *k == 700).unwrap();
    assert_eq!(
        o.raw_q14[0] as i64,
        ((h(600, 0) - h(600, 1)) - (h(700, 1) - h(700, 2))) << 14
    );
    let (_, o) = outs.iter().find(|(k, _)| *k == 502).unwrap();
    assert_ne!(o.status & firmware_core::status::DROPPED, 0);
    assert_eq!(o.travelled_counts, 502 * 20_000);
}
