//! Acquisition: dropouts, invalid and out-of-range readings, odometer glitches, saturation,
//! wrapping counters, the interrupt -> main-loop queue, and config validation.
mod common;

type Edit<T> = Box<dyn Fn(&mut T)>;
use common::*;
use firmware_core::frame::SENSOR_INVALID;
use firmware_core::synthetic::Scenario;
use firmware_core::{status, Config, ConfigField, Frame, FrameQueue, Indicator, Output, Processor};

const C: usize = Indicator::Curvature as usize;
const K: usize = Indicator::Kurtosis as usize;

fn has(o: &Output, flag: u32) -> bool {
    o.status & flag != 0
}

#[test]
fn short_dropout_is_bridged_and_flagged() {
    let mut frames = exact_scenario(5).frames();
    frames.drain(1000..1003); // three frames lost
    let outs = run(&Config::five_sensor(), &frames);
    let at = &outs[1000];
    assert_eq!(at.seq, 1003);
    assert!(
        has(at, status::DROPPED)
            && has(at, status::CURVATURE_VALID)
            && has(at, status::KURTOSIS_VALID)
    );
    assert!(!has(&outs[1001], status::DROPPED));
    // The missing first halves are interpolated while the shift window crosses the gap...
    let worst = outs[1000..1110]
        .iter()
        .map(|o| o.raw_q14[C].unsigned_abs() >> 14)
        .max()
        .unwrap();
    assert!(worst < 200, "gap leak {worst} counts");
    // ...and once it is past, the cancellation is exact again.
    assert!(outs[1110..]
        .iter()
        .all(|o| o.raw_q14[C] == 0 && o.raw_q14[K] == 0));
    // Distance keeps counting across the gap (odometer is cumulative).
    assert_eq!(at.travelled_counts, 1003 * 20_000);
}

#[test]
fn long_dropout_restarts_and_warms_up_again() {
    let mut frames = exact_scenario(5).frames();
    frames.drain(1000..1020); // 20 > max_gap_frames = 10
    let outs = run(&Config::five_sensor(), &frames);
    let at = &outs[1000];
    assert!(has(at, status::RESTARTED) && has(at, status::WARMING_UP));
    assert!(!at.is_valid(Indicator::Curvature));
    assert_eq!(at.travelled_counts, 0);
    assert_eq!(at.raw_q14, [0; 3], "restart clears the held values");
    // Curvature (1 m) valid again after 50 frames, kurtosis (2 m) after 100.
    let first = |ind| outs[1000..].iter().position(|o| o.is_valid(ind)).unwrap();
    assert_eq!(first(Indicator::Curvature), 50);
    assert_eq!(first(Indicator::Kurtosis), 100);
}

#[test]
fn invalid_and_out_of_range_frames_hold_the_outputs() {
    let frames = Scenario {
        noise_m: 5e-6,
        ..exact_scenario(5)
    }
    .frames();
    let cfg = Config::five_sensor();
    let max_counts = (cfg.reading_max_m / cfg.sensor_resolution_m) as i32;
    let bad: [(usize, Edit<Frame>); 5] = [
        (0, Box::new(|f: &mut Frame| f.h_counts[2] = SENSOR_INVALID)),
        (
            1,
            Box::new(move |f: &mut Frame| f.h_counts[4] = max_counts + 1),
        ),
        (2, Box::new(|f: &mut Frame| f.h_counts[0] = -1)),
        (3, Box::new(|f: &mut Frame| f.pitch_counts = 5_000_001)), // > 0.05 rad
        (4, Box::new(|f: &mut Frame| f.pitch_counts = SENSOR_INVALID)),
    ];
    for (case, corrupt) in bad {
        let mut frames = frames.clone();
        corrupt(&mut frames[800]);
        let outs = run(&cfg, &frames);
        let (before, at, after) = (&outs[799], &outs[800], &outs[801]);
        assert_eq!(at.status, status::INVALID_INPUT, "case {case}");
        assert_eq!(at.seq, 800);
        assert_eq!(
            (
                at.raw_q14,
                at.filtered_fixed_q14,
                at.filtered_float_m,
                at.travelled_counts
            ),
            (
                before.raw_q14,
                before.filtered_fixed_q14,
                before.filtered_float_m,
                before.travelled_counts
            ),
            "case {case}: outputs hold"
        );
        assert!(
            has(after, status::DROPPED) && after.is_valid(Indicator::Kurtosis),
            "case {case}"
        );
    }
    // The 3-sensor layout ignores slots 3 and 4.
    let mut f3 = exact_scenario(3).frames();
    f3[500].h_counts[4] = SENSOR_INVALID;
    assert_eq!(
        run(&Config::three_sensor(), &f3)[500].status & status::INVALID_INPUT,
        0
    );
}

/// The reading and pitch range checks at their exact boundaries (one frame each on a fresh
/// processor: accepted frames restart, rejected ones are `INVALID_INPUT`), and a config
/// whose reading range holds no whole count rejects everything.
#[test]
fn range_checks_are_exact_at_the_boundaries() {
    let accepted = |cfg: &Config, h: i32, slot: usize, pitch: i32| {
        let d = *Processor::new(cfg).unwrap().derived();
        let mut f = Frame {
            h_counts: [d.reading_min_counts; 5],
            pitch_counts: pitch,
            ..Frame::default()
        };
        f.h_counts[slot] = h;
        Processor::new(cfg).unwrap().push(&f).status & status::INVALID_INPUT == 0
    };
    let mut cfg = Config::five_sensor();
    cfg.reading_min_m = 0.25;
    let d = *Processor::new(&cfg).unwrap().derived();
    let (lo, hi, p) = (
        d.reading_min_counts,
        d.reading_max_counts,
        d.pitch_max_counts,
    );
    assert_eq!((lo, hi, p), (250_000, 1_000_000, 5_000_000));
    for slot in 0..5 {
        for (h, ok) in [
            (lo - 1, false),
            (lo, true),
            (hi, true),
            (hi + 1, false),
            (i32::MIN, false),
            (i32::MAX, false),
            (-1, false),
            (0, false),
        ] {
            assert_eq!(accepted(&cfg, h, slot, 0), ok, "slot {slot} h {h}");
        }
    }
    for (pitch, ok) in [
        (p, true),
        (-p, true),
        (p + 1, false),
        (-p - 1, false),
        (i32::MIN, false),
    ] {
        assert_eq!(accepted(&cfg, lo, 0, pitch), ok, "pitch {pitch}");
    }
    // 3 sensors: slots 3, 4 are not checked.
    let mut cfg3 = Config::three_sensor();
    cfg3.reading_min_m = 0.25;
    assert!(accepted(&cfg3, i32::MIN, 4, 0));
    assert!(!accepted(&cfg3, i32::MIN, 2, 0));
    // [1.5, 1.6] um at 1 um resolution: valid config, but no whole count is in range.
    let mut empty = Config::five_sensor();
    empty.reading_min_m = 1.5e-6;
    empty.reading_max_m = 1.6e-6;
    let d = *Processor::new(&empty).unwrap().derived();
    assert!(d.reading_min_counts > d.reading_max_counts);
    for h in [0, 1, 2, d.reading_min_counts, d.reading_max_counts] {
        let f = Frame {
            h_counts: [h; 5],
            ..Frame::default()
        };
        assert_eq!(
            Processor::new(&empty).unwrap().push(&f).status,
            status::INVALID_INPUT,
            "h {h}"
        );
    }
}

#[test]
fn stale_sequence_numbers_are_rejected() {
    let frames = exact_scenario(5).frames();
    let mut p = Processor::new(&Config::five_sensor()).unwrap();
    for f in &frames[..300] {
        p.push(f);
    }
    assert_eq!(
        p.push(&frames[299]).status,
        status::INVALID_INPUT,
        "duplicate"
    );
    assert_eq!(p.push(&frames[100]).status, status::INVALID_INPUT, "older");
    let o = p.push(&frames[300]);
    assert!(o.is_valid(Indicator::Curvature) && !has(&o, status::DROPPED));
}

#[test]
fn odometer_glitches_restart() {
    let mut frames = exact_scenario(5).frames();
    frames[700].odometer_counts -= 30_000; // backwards
    let mut jump = exact_scenario(5).frames();
    for f in &mut jump[900..] {
        f.odometer_counts += 1_000_000; // 1 m in one frame: > speed_max_m_s
    }
    for (name, frames, k) in [("backwards", frames, 700), ("jump", jump, 900)] {
        let outs = run(&Config::five_sensor(), &frames);
        assert!(has(&outs[k], status::RESTARTED), "{name}");
        assert!(!has(&outs[k - 1], status::RESTARTED), "{name}");
        assert_eq!(outs[k].travelled_counts, 0, "{name}");
    }
}

#[test]
fn saturation_is_clamped_and_flagged() {
    let mut frames = exact_scenario(5).frames();
    for f in &mut frames[600..610] {
        // A and B 0.8 m apart: the half exceeds the 2^17-count full scale.
        f.h_counts[0] = 900_000;
        f.h_counts[1] = 100_000;
    }
    let outs = run(&Config::five_sensor(), &frames);
    assert!(outs[600..610].iter().all(|o| has(o, status::SATURATED)));
    assert!(!has(&outs[599], status::SATURATED));
    // Stored half clamped to i32::MAX; read back 50 frames later: still no wrap.
    let back = &outs[650..660];
    assert!(back
        .iter()
        .all(|o| has(o, status::SATURATED) || o.raw_q14[C] > 0));
    assert!(outs
        .iter()
        .all(|o| o.filtered_float_m.iter().all(|v| v.is_finite())));
}

#[test]
fn counters_wrap_without_effect() {
    let sc = Scenario {
        odometer_start_counts: u32::MAX - 5_000_000,
        ..exact_scenario(5)
    };
    let mut frames = sc.frames();
    for f in &mut frames {
        f.seq = f.seq.wrapping_add(u32::MAX - 1000);
    }
    let outs = run(&Config::five_sensor(), &frames);
    assert!(outs
        .iter()
        .skip(1)
        .all(|o| o.status & (status::RESTARTED | status::DROPPED | status::INVALID_INPUT) == 0));
    let v: Vec<_> = outs
        .iter()
        .filter(|o| o.is_valid(Indicator::Kurtosis))
        .collect();
    assert_eq!(v.len(), frames.len() - 100);
    assert!(v.iter().all(|o| o.raw_q14 == [0; 3]));
}

#[test]
fn queue_overflow_shows_up_as_a_dropout() {
    let frames = exact_scenario(5).frames();
    let mut queue = FrameQueue::new();
    let (mut producer, mut consumer) = queue.split();
    let mut p = Processor::new(&Config::five_sensor()).unwrap();
    let mut outs = Vec::new();
    for (k, f) in frames[..400].iter().enumerate() {
        // The "interrupt": drops the frame if the queue is full.
        let _ = producer.enqueue(*f);
        // The main loop stalls for 20 frames at frame 200, otherwise drains every 4 frames.
        let stalled = (200..220).contains(&k);
        if !stalled && k % 4 == 3 {
            while let Some(f) = consumer.dequeue() {
                outs.push(p.push(&f));
            }
        }
    }
    // Capacity 15: frames 200..215 stay queued; 215..224 find it full (the first drain is at
    // frame 223, after its enqueue failed): a 9-frame gap, bridged.
    let dropped: Vec<u32> = outs
        .iter()
        .filter(|o| has(o, status::DROPPED))
        .map(|o| o.seq)
        .collect();
    assert_eq!(dropped, [224]);
    assert_eq!(outs.len(), 391);
    assert!(outs.iter().skip(1).all(|o| !has(o, status::RESTARTED)));
}

#[test]
fn config_errors_name_the_field_and_range() {
    let cases: [(ConfigField, Edit<Config>); 13] = [
        (
            ConfigField::PitchResolution,
            Box::new(|c| c.pitch_resolution_rad = 0.0),
        ),
        (
            ConfigField::OdometerResolution,
            Box::new(|c| c.odometer_resolution_m = 1.0),
        ),
        (
            ConfigField::ReadingMax,
            Box::new(|c| c.reading_max_m = 1000.0),
        ),
        (ConfigField::PitchMax, Box::new(|c| c.pitch_max_rad = 0.2)), // 1 m * 0.2 rad > 2^17 um
        (ConfigField::PitchMax, Box::new(|c| c.pitch_max_rad = -1.0)),
        (ConfigField::SensorCount, Box::new(|c| c.sensor_count = 4)),
        (
            ConfigField::SensorSpacing,
            Box::new(|c| c.sensor_spacing_m = 0.0),
        ),
        (
            ConfigField::SensorSpacing,
            Box::new(|c| c.sensor_spacing_m = f64::NAN),
        ),
        (
            ConfigField::SampleRate,
            Box::new(|c| c.sample_rate_hz = 500.0),
        ),
        (
            ConfigField::SensorResolution,
            Box::new(|c| c.sensor_resolution_m = 1.0),
        ),
        (ConfigField::ReadingMin, Box::new(|c| c.reading_min_m = 2.0)),
        (ConfigField::SpeedMax, Box::new(|c| c.speed_max_m_s = -1.0)),
        (
            ConfigField::MaxGapFrames,
            Box::new(|c| c.max_gap_frames = 5000),
        ),
    ];
    for (field, edit) in cases {
        let mut c = Config::five_sensor();
        edit(&mut c);
        let e = Processor::new(&c).unwrap_err();
        assert_eq!(e.field, field);
        let msg = e.to_string();
        assert!(
            msg.starts_with(field.name()) && msg.contains("must"),
            "{msg}"
        );
    }
    assert_eq!(
        Config {
            sensor_spacing_m: 0.0,
            ..Config::five_sensor()
        }
        .validate()
        .unwrap_err()
        .to_string(),
        "sensor_spacing_m = 0: must be in [0.1, 10] m"
    );
}
