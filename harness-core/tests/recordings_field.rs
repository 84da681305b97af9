//! Recordings as field loggers write them: a coarse odometer, gaps, an odometer scale error.
//! Each is processed as the firmware would and, where it matters, judged as `tsd compare`
//! judges it.

use firmware_core::{status, FilterVariant, Indicator};
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::engine::{Engine, RecordedOutputs};
use harness_core::recording::capture::{capture, Capture};
use harness_core::recording::compare;
use harness_core::recording::process::{self, FirmwareOptions};
use harness_core::recording::route::Bridge;
use harness_core::recording::Recording;

/// The crossings of harness-core/tests/recordings.rs: the paper's bridge and TSD, SNR 75 dB,
/// a 10 m approach and 0.2 s after the rear axle leaves.
fn params(damage: f64, seed: u64) -> Params {
    Params {
        damage,
        seed,
        sensors: SensorLayout::Five,
        noise: Noise::SnrDb(75.0),
        approach_length: 10.0,
        extra_time: 0.2,
        ..Params::default()
    }
}

fn simulated(p: &Params) -> Recording {
    let mut v = Vec::new();
    Engine::InProcess
        .runner("t")
        .unwrap()
        .run(p, RecordedOutputs::All, &mut |o| v.push(*o))
        .unwrap();
    Recording::of_samples("r.csv", &v)
}

/// The CSV of `rec` with `distance_m` rounded to `q` m, as a logger with that resolution
/// writes it.
fn quantised_csv(rec: &Recording, q: f64) -> String {
    let mut r = rec.clone();
    for d in &mut r.distance_m {
        *d = (*d / q).round() * q;
    }
    r.to_csv()
}

fn bridges() -> [Bridge; 1] {
    [Bridge {
        name: "b".into(),
        start_m: 10.0,
        length_m: 20.0,
    }]
}

fn curves(rec: &Recording) -> Capture {
    capture(
        &rec.info(),
        rec.samples(),
        &FirmwareOptions::with_spacing(1.0),
        &bridges(),
        FilterVariant::Q31,
    )
    .unwrap()
}

#[test]
fn the_30_percent_crack_is_detected_with_a_1_cm_odometer() {
    // At 19.87 m/s (not a whole number of cm per sample), every crossing's odometer in 1 cm
    // steps.
    let q = 0.01;
    let params = |damage, seed| Params {
        speed: 19.87,
        ..params(damage, seed)
    };
    let read = |p: &Params| {
        let r = Recording::parse("q.csv", &quantised_csv(&simulated(p), q)).unwrap();
        let o = r.odometer.expect("a coarse odometer");
        assert_eq!(o.resolution_m, q);
        r
    };
    let base: Vec<Capture> = (1..=4).map(|s| curves(&read(&params(0.0, s)))).collect();
    let crossings = [
        curves(&read(&params(0.0, 11))),
        curves(&read(&params(0.3, 13))),
    ];
    let v = compare::compare(None, &base, &crossings, &bridges()).unwrap();
    let v = &v[0].crossings;
    // Unsmoothed, for the record: the same files with the readings as written.
    let raw = |p: &Params| {
        let mut r = Recording::parse("q.csv", &simulated(p).to_csv()).unwrap();
        for d in &mut r.distance_m {
            *d = (*d / q).round() * q;
        }
        curves(&r)
    };
    let raw_base: Vec<Capture> = (1..=4).map(|s| raw(&params(0.0, s))).collect();
    let unsmoothed =
        compare::compare(None, &raw_base, &[raw(&params(0.3, 13))], &bridges()).unwrap();
    let unsmoothed = &unsmoothed[0].crossings;
    for c in v.iter().chain(unsmoothed) {
        eprintln!(
            "{} {:?} {:?}",
            c.on_bridge.source, c.not_judged, c.on_bridge.alignment
        );
    }
    for (what, c) in [
        ("healthy", &v[0]),
        ("30 %", &v[1]),
        ("30 %, unsmoothed", &unsmoothed[0]),
    ] {
        for i in &c.indicators {
            eprintln!(
                "{what} {}: rms {:.2} um threshold {:.2} um detected {:?} peak {:.2} m",
                i.indicator.name(),
                i.rms_m * 1e6,
                i.threshold_m.unwrap_or(f64::NAN) * 1e6,
                i.damage_detected,
                i.peak_position_m
            );
        }
    }
    let at = |c: &compare::CrossingVerdict, i: Indicator| {
        c.indicators
            .iter()
            .find(|x| x.indicator == i)
            .unwrap()
            .clone()
    };
    for i in [Indicator::Kurtosis, Indicator::CurvatureNoPitch] {
        assert_eq!(at(&v[1], i).damage_detected, Some(true), "{i:?}");
        assert_eq!(at(&v[0], i).damage_detected, Some(false), "{i:?}");
    }
    let peak = at(&v[1], Indicator::Kurtosis).peak_position_m;
    assert!((peak - 13.5).abs() <= 1.5, "{peak}");
}

#[test]
fn a_gap_in_a_recording_is_the_firmware_s_dropped_frames() {
    let full = simulated(&params(0.0, 1));
    // Samples 301 to 303 missing (sensor 1 on the approach, the indicators valid; line k + 1
    // of the CSV is sample k).
    let mut text = String::new();
    for (k, line) in full.to_csv().lines().enumerate() {
        if !(302..305).contains(&k) {
            text.push_str(line);
            text.push('\n');
        }
    }
    let gapped = Recording::parse("g.csv", &text).unwrap();
    assert_eq!(gapped.len(), full.len() - 3);
    assert_eq!(&gapped.seq[299..302], &[299, 300, 304]);
    let options = FirmwareOptions::with_spacing(1.0);
    let p = process::process(&gapped, &options, FilterVariant::Q31).unwrap();
    let whole = process::process(&full, &options, FilterVariant::Q31).unwrap();
    let dropped: Vec<usize> = (0..p.outputs.len())
        .filter(|&k| p.outputs[k].status & status::DROPPED != 0)
        .collect();
    assert_eq!(dropped, [301]);
    let restarted = p
        .outputs
        .iter()
        .filter(|o| o.status & status::RESTARTED != 0)
        .count();
    assert_eq!(restarted, 1, "bridged, not restarted");
    // The frame after the gap is frame 304, and the firmware's travel there is the whole
    // recording's.
    assert_eq!(p.outputs[301].seq, 304);
    assert_eq!(
        p.outputs[301].travelled_counts,
        whole.outputs[304].travelled_counts
    );
    let summary = process::summary(&gapped, &p);
    assert!(
        summary.contains("Gaps: 1 with 3 missing samples"),
        "{summary}"
    );
}

#[test]
fn an_odometer_scale_error_of_one_per_mille_against_the_crack_signal() {
    // The same crossing with distance_m scaled by 1.001 (an uncalibrated odometer): the RMS
    // over the bridge of the filtered indicators' difference, against the 30 % crack's
    // difference from the healthy crossing of the same seed.
    let options = FirmwareOptions::with_spacing(1.0);
    let run = |rec: &Recording| process::process(rec, &options, FilterVariant::Q31).unwrap();
    let healthy = simulated(&params(0.0, 13));
    let cracked = run(&simulated(&params(0.3, 13)));
    let mut scaled = healthy.clone();
    for d in &mut scaled.distance_m {
        *d *= 1.001;
    }
    let (h, s) = (run(&healthy), run(&scaled));
    let on_bridge: Vec<usize> = (0..healthy.len())
        .filter(|&k| (10.0..30.0).contains(&healthy.distance_m[k]))
        .collect();
    let rms = |a: &process::Processed, b: &process::Processed, i: Indicator| {
        let sum: f64 = on_bridge
            .iter()
            .map(|&k| {
                (a.outputs[k].filtered_m(i, FilterVariant::Q31)
                    - b.outputs[k].filtered_m(i, FilterVariant::Q31))
                .powi(2)
            })
            .sum();
        (sum / on_bridge.len() as f64).sqrt()
    };
    let mut corrected = FirmwareOptions::with_spacing(1.0);
    corrected.odometer_scale = 1.0 / 1.001;
    let c = process::process(&scaled, &corrected, FilterVariant::Q31).unwrap();
    let mut ratios = Vec::new();
    for i in Indicator::ALL {
        let (scale, crack, fixed) = (rms(&s, &h, i), rms(&cracked, &h, i), rms(&c, &h, i));
        eprintln!(
            "{}: scale 1.001 {:.4} um, 30 % crack {:.4} um, ratio {:.3}; with \
             --odometer-scale 1/1.001 {:.5} um",
            i.name(),
            scale * 1e6,
            crack * 1e6,
            scale / crack,
            fixed * 1e6
        );
        ratios.push(scale / crack);
        assert!(fixed < 0.01 * crack, "{i:?}: corrected {fixed} vs {crack}");
    }
    // It matters: the uncorrected error is a fifth of the crack's signal in the curvature
    // without pitch and more than all of it in the kurtosis.
    assert!(ratios[1] > 0.15 && ratios[2] > 1.0, "{ratios:?}");
}
