//! Recordings written from simulated crossings: replayed through firmware-core they give the
//! bits the simulation's own processing gives; the comparison's two filter arithmetics and
//! its 3-sensor case (the survey cases: `survey.rs`).

use firmware_core::{FilterVariant, Indicator};
use fmu::model::{Noise, Outputs, Params, SensorLayout};
use harness_core::engine::{Engine, RecordedOutputs, SpeedProfile};
use harness_core::processing::process_crossing;
use harness_core::recording::capture::{capture, Capture};
use harness_core::recording::compare;
use harness_core::recording::process::{self, FirmwareOptions};
use harness_core::recording::route::Bridge;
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

fn bridge(start_m: f64, length_m: f64) -> Bridge {
    Bridge {
        name: "b".into(),
        start_m,
        length_m,
    }
}

#[test]
fn the_f32_filter_compares_the_float_indicators() {
    let p = params(0.3, 5, SensorLayout::Five);
    let rec = recording("f.csv", &p, None);
    let options = FirmwareOptions::with_spacing(1.0);
    let b = [bridge(p.approach_length, p.span)];
    let on = |filter| {
        let c = capture(&rec.info(), rec.samples(), &options, &b, filter).unwrap();
        c.processed(0, 1.0).unwrap()
    };
    let (q31, f32) = (on(FilterVariant::Q31), on(FilterVariant::F32));
    assert_eq!(q31.len(), f32.len());
    for i in Indicator::ALL {
        // Two arithmetics of one filter: different values, within 0.1 % of the signal.
        let k = i as usize;
        let scale = q31.iter().fold(0.0f64, |m, s| m.max(s.filtered_m[k].abs()));
        let diff = q31.iter().zip(&f32).fold(0.0f64, |m, (a, b)| {
            m.max((a.filtered_m[k] - b.filtered_m[k]).abs())
        });
        assert!(
            diff > 0.0 && diff < 1e-3 * scale,
            "{i:?}: {diff} of {scale}"
        );
    }
}

#[test]
fn a_3_sensor_recording_gives_the_curvatures_and_bad_geometry_is_one_line() {
    let p = Params {
        approach_length: 40.0,
        ..params(0.0, 3, SensorLayout::Three)
    };
    let options = FirmwareOptions::with_spacing(2.0);
    let b = [bridge(p.approach_length, p.span)];
    let recs: Vec<Recording> = (0..3)
        .map(|k| {
            let q = Params {
                seed: 3 + k,
                track: Some(5),
                ..p.clone()
            };
            recording(&format!("three{k}.csv"), &q, None)
        })
        .collect();
    let caps = |b: &[Bridge]| -> Vec<Result<Capture, _>> {
        recs.iter()
            .map(|r| capture(&r.info(), r.samples(), &options, b, FilterVariant::Q31))
            .collect()
    };
    let c: Vec<Capture> = caps(&b).into_iter().map(Result::unwrap).collect();
    let names: Vec<&str> = c[0].indicators.iter().map(|i| i.name()).collect();
    assert_eq!(names, ["curvature", "curvature_no_pitch"]);
    let v = compare::compare(None, &c[..2], &c[2..], &b).unwrap();
    let cv = &v[0].crossings[0];
    assert_eq!(cv.indicators[0].difference_m.len(), 2001);
    assert!(cv.verdict.is_some(), "{:?}", cv.not_judged);
    let error = |b: Bridge| {
        let c: Vec<Capture> = caps(std::slice::from_ref(&b))
            .into_iter()
            .map(Result::unwrap)
            .collect();
        let e = compare::compare(None, &c[..2], &c[2..], &[b])
            .unwrap_err()
            .to_string();
        assert!(!e.contains('\n'), "{e}");
        e
    };
    // Outside the recordings.
    let e = error(bridge(500.0, 20.0));
    assert!(
        e.contains("bridge \"b\"") && e.contains("less than 8 m of road"),
        "{e}"
    );
    // Too short before the bridge for the time shift and the filter's start.
    let e = error(bridge(2.0, 20.0));
    assert!(
        e.contains("less than 8 m of road") || e.contains("too short before the bridge"),
        "{e}"
    );
    // Ends before the indicator has passed the second support.
    let end = recs[0].distance_m[recs[0].len() - 1];
    let e = error(bridge(p.approach_length, end - p.approach_length - 0.5));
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
