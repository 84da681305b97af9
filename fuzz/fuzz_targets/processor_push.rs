//! firmware-core's `Processor::push` over random configurations and frame streams.
//!
//! A configuration is [`Config::five_sensor`] / [`Config::three_sensor`] with fields replaced by
//! edge values or raw bits; `Processor::new` must accept exactly what `Config::validate` accepts.
//! Frames follow a vehicle driving at a random speed with dropouts (sequence gaps), stale
//! sequence numbers, out-of-range readings, saturating readings, odometer reversals and jumps,
//! and standstill. A shadow of the acquisition rules (frame.rs `status`) checks the flags:
//! INVALID_INPUT alone on a rejected frame, RESTARTED on the first frame / after a gap longer
//! than `max_gap_frames` / on an odometer step backwards or too large, DROPPED on a bridged
//! gap, SATURATED when a half exceeds the full scale, no CURVATURE_VALID before one spacing is
//! covered; the travelled distance; and every output finite.
#![no_main]
use firmware_core::{status, Config, Frame, Indicator, Processor, INDICATOR_LIMIT_COUNTS};
use libfuzzer_sys::fuzz_target;
use tsd_fuzz::Input;

fn real(input: &mut Input, v: f64) -> f64 {
    if input.u8() % 4 == 0 {
        input.real(v)
    } else {
        v
    }
}

fn config(input: &mut Input) -> Config {
    let mut c = if input.bool() {
        Config::five_sensor()
    } else {
        Config::three_sensor()
    };
    if input.u8() % 4 == 0 {
        c.sensor_count = *input.pick(&[0, 1, 3, 4, 5, 6, u32::MAX]);
    }
    c.sensor_spacing_m = real(input, c.sensor_spacing_m);
    c.sample_rate_hz = real(input, c.sample_rate_hz);
    c.sensor_resolution_m = real(input, c.sensor_resolution_m);
    c.pitch_resolution_rad = real(input, c.pitch_resolution_rad);
    c.odometer_resolution_m = real(input, c.odometer_resolution_m);
    c.reading_min_m = real(input, c.reading_min_m);
    c.reading_max_m = real(input, c.reading_max_m);
    c.pitch_max_rad = real(input, c.pitch_max_rad);
    c.speed_max_m_s = real(input, c.speed_max_m_s);
    if input.u8() % 4 == 0 {
        c.max_gap_frames = *input.pick(&[0, 1, 2, 1000, 1001, u32::MAX]);
    }
    c
}

/// What the acquisition rules say about one frame.
struct Shadow {
    started: bool,
    last_seq: u32,
    last_odometer: u32,
    travelled: u32,
}

fuzz_target!(|data: &[u8]| {
    let mut input = Input::new(data);
    let c = config(&mut input);
    let p = Processor::new(&c);
    assert_eq!(p.is_ok(), c.validate().is_ok(), "new vs validate: {c:?}");
    let Ok(mut p) = p else {
        return;
    };
    let d = *p.derived();
    let five = c.sensor_count == 5;
    let sensors = if five { 5 } else { 3 };
    let mut shadow = Shadow {
        started: false,
        last_seq: 0,
        last_odometer: 0,
        travelled: 0,
    };
    let mut seq = input.u32();
    let mut odometer = input.u32() as i32;
    // Counts per frame (0 = standing still), up to the allowed maximum.
    let mut speed = input.below(d.max_step_counts as usize + 1) as i32;
    let surface = 300_000 + (input.u16() as i32);
    for _ in 0..2000 {
        if input.is_empty() {
            break;
        }
        let op = input.u8();
        let mut frame = Frame {
            seq: seq.wrapping_add(1),
            h_counts: [surface; 5],
            pitch_counts: 0,
            odometer_counts: odometer.wrapping_add(speed),
        };
        match op % 16 {
            0 => frame.seq = frame.seq.wrapping_add(input.u8() as u32 % 16), // gap
            1 => frame.seq = seq.wrapping_sub(input.u8() as u32 % 3),        // stale / repeated
            2 => {
                frame.h_counts[input.below(5)] = *input.pick(&[
                    -1,
                    i32::MIN,
                    i32::MAX,
                    d.reading_max_counts + 1,
                    d.reading_min_counts - 1,
                ])
            }
            3 => {
                frame.h_counts[input.below(sensors)] +=
                    *input.pick(&[INDICATOR_LIMIT_COUNTS, -INDICATOR_LIMIT_COUNTS, 1 << 20])
            }
            4 => {
                frame.pitch_counts = *input.pick(&[
                    d.pitch_max_counts,
                    d.pitch_max_counts + 1,
                    -d.pitch_max_counts - 1,
                    i32::MIN,
                    i32::MAX,
                ])
            }
            5 => frame.odometer_counts = odometer.wrapping_sub(1 + input.u8() as i32), // reversal
            6 => frame.odometer_counts = odometer.wrapping_add(d.max_step_counts as i32 * 3 + 7), // jump
            7 => speed = input.below(d.max_step_counts as usize + 1) as i32,
            8 => frame.odometer_counts = odometer, // standstill
            9 => frame.seq = input.u32(),
            _ => {
                let bump = input.u8() as i32 - 128;
                for h in &mut frame.h_counts[..sensors] {
                    *h = (*h + bump * 100).clamp(d.reading_min_counts, d.reading_max_counts);
                }
                frame.pitch_counts = (bump * 1000).clamp(-d.pitch_max_counts, d.pitch_max_counts);
            }
        }
        let out = p.push(&frame);

        // --- shadow of the acquisition rules ---
        let h = &frame.h_counts[..sensors];
        let in_range = h
            .iter()
            .all(|&v| v >= d.reading_min_counts && v <= d.reading_max_counts)
            && frame.pitch_counts.unsigned_abs() <= d.pitch_max_counts as u32;
        let missing = frame.seq.wrapping_sub(shadow.last_seq).wrapping_sub(1);
        let stale = shadow.started && missing >= 1 << 31;
        if !in_range || stale {
            assert_eq!(
                out.status,
                status::INVALID_INPUT,
                "rejected frame {frame:?}: {out:?}"
            );
            assert_eq!(out.seq, frame.seq);
            continue;
        }
        assert_eq!(
            out.status & status::INVALID_INPUT,
            0,
            "valid frame rejected: {frame:?}"
        );
        let delta = (frame.odometer_counts as u32).wrapping_sub(shadow.last_odometer);
        let restart = !shadow.started
            || missing > d.max_gap_frames
            || delta > d.max_step_counts * (missing + 1);
        if restart {
            assert_ne!(
                out.status & status::RESTARTED,
                0,
                "no restart: {frame:?} {out:?}"
            );
            shadow.travelled = 0;
        } else {
            shadow.travelled = shadow.travelled.wrapping_add(delta);
            if missing > 0 {
                assert_ne!(
                    out.status & status::DROPPED,
                    0,
                    "gap of {missing} not flagged"
                );
            }
        }
        if out.status & status::RESTARTED == 0 {
            assert!(!restart);
        }
        shadow.started = true;
        shadow.last_seq = frame.seq;
        shadow.last_odometer = frame.odometer_counts as u32;
        assert_eq!(out.travelled_counts, shadow.travelled, "travelled distance");
        let halves_over = h
            .windows(2)
            .take(2)
            .any(|w| (w[0] - w[1]).unsigned_abs() >= INDICATOR_LIMIT_COUNTS as u32);
        if halves_over {
            assert_ne!(
                out.status & status::SATURATED,
                0,
                "saturation not flagged: {frame:?}"
            );
        }
        if shadow.travelled < d.curvature_shift_counts {
            assert_eq!(
                out.status & status::CURVATURE_VALID,
                0,
                "curvature before one spacing"
            );
        }
        if !five {
            assert_eq!(
                out.status & status::KURTOSIS_VALID,
                0,
                "kurtosis with 3 sensors"
            );
        }
        for i in Indicator::ALL {
            assert!(
                out.filtered_float_m(i).is_finite(),
                "{i:?} f32 filter not finite: {out:?}"
            );
            assert!(out.filtered_fixed_m(i).is_finite() && out.raw_m(i).is_finite());
        }
        seq = frame.seq;
        odometer = frame.odometer_counts;
    }
});
