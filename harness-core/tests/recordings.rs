//! Recordings written from simulated crossings: replayed through firmware-core they give the
//! bits the simulation's own processing gives; judged against healthy baselines the 10 % and
//! 30 % cracks are found near 13.5 m and healthy crossings are flagged at the stated rate.

use firmware_core::{FilterVariant, Indicator};
use fmu::model::{Noise, Outputs, Params, SensorLayout};
use harness_core::engine::{Engine, RecordedOutputs, SpeedProfile};
use harness_core::processing::process_crossing;
use harness_core::recording::compare::DEFAULT_SPEED_TOLERANCE_M_S as TOL;
use harness_core::recording::compare::{self, Curves, Geometry};
use harness_core::recording::process::{self, FirmwareOptions};
use harness_core::recording::Recording;

/// The crossings of these tests: the paper's bridge and TSD, SNR 75 dB noise, each seed its
/// own track and noise, a short approach (10 m) and 0.2 s after the rear axle leaves.
fn params(damage: f64, seed: u64, sensors: SensorLayout) -> Params {
    Params {
        damage,
        seed,
        sensors,
        noise: Noise::SnrDb(75.0),
        approach_length: 10.0,
        extra_time: 0.2,
        ..Params::default()
    }
}

fn samples(p: &Params, profile: Option<SpeedProfile>) -> Vec<Outputs> {
    let engine = Engine::InProcess;
    let mut runner = engine.runner("t").unwrap();
    let mut v = Vec::new();
    match profile {
        None => runner.run(p, RecordedOutputs::All, &mut |o| v.push(*o)),
        Some(prof) => runner.run_profile(p, &prof, RecordedOutputs::All, &mut |o| v.push(*o)),
    }
    .unwrap();
    v
}

/// The recording through its CSV text, as `tsd simulate --recording` writes it.
fn recording(name: &str, p: &Params, profile: Option<SpeedProfile>) -> Recording {
    let rec = Recording::of_samples(name, &samples(p, profile));
    Recording::parse(name, &rec.to_csv()).unwrap()
}

/// Sensor 1 (at x_front for both layouts) is over the first support at distance_m =
/// approach_length.
fn geometry(p: &Params) -> Geometry {
    Geometry {
        bridge_start_m: p.approach_length,
        bridge_length_m: p.span,
    }
}

#[test]
fn a_replayed_recording_gives_the_simulation_s_firmware_bits() {
    let p = params(0.3, 7, SensorLayout::Five);
    let engine = Engine::InProcess;
    let trace =
        process_crossing(&mut engine.runner("t").unwrap(), &p, RecordedOutputs::All).unwrap();
    let rec = recording("r.csv", &p, None);
    let options = FirmwareOptions::with_spacing(1.0);
    for filter in [FilterVariant::Q31, FilterVariant::F32] {
        let processed = process::process(&rec, &options, filter).unwrap();
        assert_eq!(
            processed.config,
            harness_core::processing::firmware_config(&p)
        );
        // Every field of every output, to the bit (Output is compared field by field).
        assert_eq!(processed.outputs.len(), trace.firmware.len());
        for (k, (a, b)) in processed.outputs.iter().zip(&trace.firmware).enumerate() {
            assert_eq!(a, b, "frame {k}");
            assert_eq!(
                a.filtered_float_m.map(f32::to_bits),
                b.filtered_float_m.map(f32::to_bits)
            );
        }
        // indicators.csv holds the same bits.
        let csv = process::indicators_csv(&rec, &processed);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header.len(), 2 + 2 * 3 + 1);
        let mut rows = 0;
        for (line, out) in lines.zip(&trace.firmware) {
            let cells: Vec<&str> = line.split(',').collect();
            for (j, i) in Indicator::ALL.into_iter().enumerate() {
                let raw: f64 = cells[2 + 2 * j].parse().unwrap();
                let filtered: f64 = cells[3 + 2 * j].parse().unwrap();
                assert_eq!(raw.to_bits(), out.raw_m(i).to_bits());
                assert_eq!(filtered.to_bits(), out.filtered_m(i, filter).to_bits());
            }
            assert_eq!(cells[8], out.status.to_string());
            rows += 1;
        }
        assert_eq!(rows, trace.firmware.len());
    }
}

fn curves(rec: &Recording, p: &Params) -> Curves {
    compare::curves(
        rec,
        &FirmwareOptions::with_spacing(1.0),
        &geometry(p),
        FilterVariant::Q31,
    )
    .unwrap()
}

fn healthy(seed: u64, profile: bool) -> Curves {
    let p = params(0.0, seed, SensorLayout::Five);
    let prof = profile.then(|| SpeedProfile::over_the_bridge(&p, 20.0, 14.0));
    curves(&recording(&format!("h{seed}.csv"), &p, prof), &p)
}

fn at(v: &compare::CrossingVerdict, i: Indicator) -> &compare::IndicatorVerdict {
    v.indicators.iter().find(|x| x.indicator == i).unwrap()
}

#[test]
fn the_30_percent_crack_is_detected_and_located_a_healthy_crossing_is_not() {
    let five = SensorLayout::Five;
    let base: Vec<Curves> = (1..=4).map(|s| healthy(s, false)).collect();
    let p = params(0.0, 1, five);
    let crossings: Vec<Curves> = [(0.0, 11), (0.1, 12), (0.3, 13)]
        .iter()
        .map(|&(d, s)| {
            let q = params(d, s, five);
            curves(&recording(&format!("d{d}.csv"), &q, None), &q)
        })
        .collect();
    let v = compare::compare(&base, &crossings, 1.0, &geometry(&p), TOL).unwrap();
    for c in &v {
        for i in &c.indicators {
            eprintln!(
                "{} {}: rms {:.4} um threshold {:.4} um detected {} peak {:.2} m",
                c.source,
                i.indicator.name(),
                i.rms_m * 1e6,
                i.threshold_m.unwrap() * 1e6,
                i.damage_detected.unwrap(),
                i.peak_position_m
            );
        }
    }
    let names: Vec<&str> = v[0].indicators.iter().map(|i| i.indicator.name()).collect();
    assert_eq!(names, ["curvature", "curvature_no_pitch", "kurtosis"]);
    // 30 % and 10 %: both indicators detect it, the kurtosis peak within 13.5 ± 1.5 m.
    for c in [1, 2] {
        for i in [Indicator::Kurtosis, Indicator::CurvatureNoPitch] {
            assert_eq!(
                at(&v[c], i).damage_detected,
                Some(true),
                "{} {i:?}",
                v[c].source
            );
        }
        let peak = at(&v[c], Indicator::Kurtosis).peak_position_m;
        assert!((peak - 13.5).abs() <= 1.5, "{peak}");
    }
    // The 30 % kurtosis difference is over three times the threshold, and grows with damage.
    let k = |c: usize| at(&v[c], Indicator::Kurtosis);
    assert!(k(2).rms_m > 3.0 * k(2).threshold_m.unwrap());
    assert!(k(0).rms_m < k(1).rms_m && k(1).rms_m < k(2).rms_m);
    // The healthy crossing is not flagged.
    for i in &v[0].indicators {
        assert_eq!(i.damage_detected, Some(false), "{:?}", i.indicator);
    }
    // The baselines' own spread is below the damaged crossings' difference.
    assert_eq!(k(2).baseline_rms_m.len(), 4);
    assert!(k(2)
        .baseline_rms_m
        .iter()
        .all(|&r| r > 0.0 && r < k(1).rms_m));

    // Exchangeability made exact: of the five healthy crossings, each judged against the
    // other four, exactly one is flagged per indicator (the largest score), whatever the data.
    let mut pool = base.clone();
    pool.push(crossings[0].clone());
    for k in 0..3 {
        let mut flagged = 0;
        for new in 0..pool.len() {
            let others: Vec<Curves> = (0..pool.len())
                .filter(|&j| j != new)
                .map(|j| pool[j].clone())
                .collect();
            let r = compare::compare(&others, &pool[new..=new], 1.0, &geometry(&p), TOL).unwrap();
            flagged += r[0].indicators[k].damage_detected.unwrap() as usize;
        }
        assert_eq!(flagged, 1, "indicator {k}");
    }
}

#[test]
fn healthy_crossings_are_flagged_at_the_stated_rate_over_many_seeds() {
    // 40 independent trials, each 4 baselines and 1 new healthy crossing of its own seeds:
    // flagged ~ Binomial(40, 1/5) per indicator, mean 8, sd 2.53; accept 0..=17 (mean +
    // 3.5 sd; P(X > 17) < 0.1 %).
    let p = params(0.0, 1, SensorLayout::Five);
    let trials = 40u64;
    let mut flagged = [0usize; 3];
    for t in 0..trials {
        let set: Vec<Curves> = (0..5).map(|j| healthy(1000 + 5 * t + j, false)).collect();
        let v = compare::compare(&set[..4], &set[4..], 1.0, &geometry(&p), TOL).unwrap();
        for (f, i) in flagged.iter_mut().zip(&v[0].indicators) {
            *f += i.damage_detected.unwrap() as usize;
        }
    }
    eprintln!("flagged of {trials}: {flagged:?} (expected 8 each)");
    for f in flagged {
        assert!(f <= 17, "{flagged:?}");
    }
    assert!(
        flagged.iter().sum::<usize>() >= 6,
        "{flagged:?}: fewer than chance allows"
    );
}

#[test]
fn braking_crossings_are_judged_against_braking_baselines_only() {
    // 10 trials, each 4 braking baselines (20 -> 14 m/s over the bridge) and 1 braking
    // healthy crossing, from a pool that also holds 4 constant 20 m/s baselines: the braking
    // ones are used, flagged ~ Binomial(10, 1/5) per indicator; accept at most 6
    // (P(X >= 7) < 0.1 %). Against the 20 m/s baselines alone the crossing is not judged:
    // no false alarm from the speed change (without the speed rule the kurtosis RMS is over
    // twice the threshold in every trial: the bridge's response depends on the speed).
    let p = params(0.0, 1, SensorLayout::Five);
    let constant: Vec<Curves> = (21..=24).map(|s| healthy(s, false)).collect();
    for c in &constant {
        assert!(
            (c.speed.min_m_s - 20.0).abs() < 0.01 && (c.speed.max_m_s - 20.0).abs() < 0.01,
            "{}",
            c.speed
        );
    }
    let mut flagged = [0usize; 3];
    let trials = 10u64;
    for t in 0..trials {
        let set: Vec<Curves> = (0..5).map(|j| healthy(2000 + 5 * t + j, true)).collect();
        let s = set[4].speed;
        assert!(s.min_m_s < 16.0 && s.max_m_s > 19.0, "{s}");
        let mut pool = constant.clone();
        pool.extend_from_slice(&set[..4]);
        let v = compare::compare(&pool, &set[4..], 1.0, &geometry(&p), TOL).unwrap();
        assert_eq!(v[0].baselines_used, [4, 5, 6, 7]);
        assert_eq!(v[0].false_alarm_rate(), Some(0.2));
        for (f, i) in flagged.iter_mut().zip(&v[0].indicators) {
            *f += i.damage_detected.unwrap() as usize;
        }
        let v = compare::compare(&constant, &set[4..], 1.0, &geometry(&p), TOL).unwrap();
        let why = v[0].not_judged.as_deref().unwrap();
        assert!(
            why.contains("0 of the baselines") && why.contains("20.00-20.00 m/s"),
            "{why}"
        );
        assert!(v[0]
            .indicators
            .iter()
            .all(|i| i.damage_detected.is_none() && i.threshold_m.is_none()));
        let k = at(&v[0], Indicator::Kurtosis);
        assert!(
            k.rms_m > 2.0 * constant_threshold(&constant, &set[4], &p),
            "{}",
            k.rms_m
        );
    }
    eprintln!("braking vs braking flagged of {trials}: {flagged:?}");
    assert!(flagged.iter().all(|&f| f <= 6), "{flagged:?}");
    // A 20 m/s crossing from the same pool is judged against the 20 m/s baselines.
    let c = healthy(31, false);
    let mut pool = constant.clone();
    pool.extend((0..2).map(|j| healthy(2100 + j, true)));
    let v = compare::compare(&pool, &[c], 1.0, &geometry(&p), TOL).unwrap();
    assert_eq!(v[0].baselines_used, [0, 1, 2, 3]);
}

/// The kurtosis threshold of a crossing judged against `constant` with the speed rule off.
fn constant_threshold(constant: &[Curves], c: &Curves, p: &Params) -> f64 {
    let v = compare::compare(
        constant,
        std::slice::from_ref(c),
        1.0,
        &geometry(p),
        f64::MAX,
    )
    .unwrap();
    at(&v[0], Indicator::Kurtosis).threshold_m.unwrap()
}

#[test]
fn the_f32_filter_compares_the_float_indicators() {
    let p = params(0.3, 5, SensorLayout::Five);
    let rec = recording("f.csv", &p, None);
    let options = FirmwareOptions::with_spacing(1.0);
    let q31 = compare::curves(&rec, &options, &geometry(&p), FilterVariant::Q31).unwrap();
    let f32 = compare::curves(&rec, &options, &geometry(&p), FilterVariant::F32).unwrap();
    for ((i, a), (_, b)) in q31.curves.iter().zip(&f32.curves) {
        // Two arithmetics of one filter: different values, within 0.1 % of the signal.
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(
            diff > 0.0 && diff < 1e-3 * scale,
            "{i:?}: {diff} of {scale}"
        );
    }
}

#[test]
fn a_3_sensor_recording_gives_the_curvatures() {
    let p = params(0.0, 3, SensorLayout::Three);
    let rec = recording("three.csv", &p, None);
    let options = FirmwareOptions::with_spacing(2.0);
    let c = compare::curves(&rec, &options, &geometry(&p), FilterVariant::Q31).unwrap();
    let names: Vec<&str> = c.curves.iter().map(|c| c.0.name()).collect();
    assert_eq!(names, ["curvature", "curvature_no_pitch"]);
    assert_eq!(c.curves[0].1.len(), 2001);
    // Bad geometry: one line naming the file and the recording's range.
    let far = Geometry {
        bridge_start_m: 40.0,
        bridge_length_m: 20.0,
    };
    let e = compare::curves(&rec, &options, &far, FilterVariant::Q31)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("three.csv: the bridge") && e.contains("outside the recording"),
        "{e}"
    );
    // Too short before the bridge for the time shift and the filter's start: the bridge
    // starts at 2 m of travel.
    let early = Geometry {
        bridge_start_m: 2.0,
        bridge_length_m: 20.0,
    };
    let e = compare::curves(&rec, &options, &early, FilterVariant::Q31)
        .unwrap_err()
        .to_string();
    assert!(e.contains("too short before the bridge"), "{e}");
    // Ends before the indicator has passed the second support.
    let late = Geometry {
        bridge_start_m: 10.0,
        bridge_length_m: rec.distance_m[rec.len() - 1] - 10.5,
    };
    let e = compare::curves(&rec, &options, &late, FilterVariant::Q31)
        .unwrap_err()
        .to_string();
    assert!(e.contains("does not cover the bridge"), "{e}");
}

#[test]
fn the_paper_crossing_s_recording_is_the_qemu_golden_vector_engine5() {
    // `tsd simulate --damage 0.3 --snr 75 --recording FILE` (the paper scenario, seed 1): its
    // frames are tests/golden/engine5.bin frame for frame, and `tsd process` gives the
    // output-stream hashes of engine5.hashes, which the Cortex-M4F/M7 firmware must print under
    // QEMU (`cargo xtask qemu`): host and target agree on this recording to the bit.
    let p = Params {
        damage: 0.3,
        noise: Noise::SnrDb(75.0),
        sensors: SensorLayout::Five,
        ..Params::default()
    };
    let rec = recording("engine5.csv", &p, None);
    assert_eq!(rec.len(), 6201);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden");
    let bin = std::fs::read(dir.join("engine5.bin")).unwrap();
    let golden = firmware_core::golden::Golden::parse(&bin).unwrap();
    let options = FirmwareOptions::with_spacing(1.0);
    let processed = process::process(&rec, &options, FilterVariant::Q31).unwrap();
    let frames = process::frames(&rec, &processed.config, &[0, 1, 2, 3, 4]);
    assert_eq!(frames.len(), golden.len());
    for (k, (a, b)) in frames.iter().zip(golden.frames()).enumerate() {
        assert_eq!(*a, b, "frame {k}");
    }
    let mut hashes = firmware_core::hash::StreamHashes::new();
    for o in &processed.outputs {
        hashes.update(o);
    }
    let mut text = format!("frames {}\n", processed.outputs.len());
    for (name, h) in firmware_core::hash::STREAM_NAMES.iter().zip(hashes.values) {
        text.push_str(&format!("{name}={h:016x}\n"));
    }
    assert_eq!(
        text,
        std::fs::read_to_string(dir.join("engine5.hashes")).unwrap()
    );
}
