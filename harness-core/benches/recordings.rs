//! `tsd process` and `tsd compare` on a 6,201-row recording (the paper crossing, 5 sensors,
//! 30 % crack, SNR 75 dB, as `tsd simulate --recording` writes it): the CSV parse, firmware-core's
//! `Processor::push` over its frames, the whole process path (parse, counts, push,
//! `indicators.csv` text, summary; no figures) and a comparison of one crossing against 100
//! baseline crossings of their own seeds (every recording parsed, processed and aligned).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use firmware_core::{FilterVariant, Processor};
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::engine::Engine;
use harness_core::recording::capture::{capture, Capture};
use harness_core::recording::compare;
use harness_core::recording::process::{self, FirmwareOptions};
use harness_core::recording::route::Bridge;
use harness_core::recording::{self as rec, Recording};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let params = Params {
        damage: 0.3,
        noise: Noise::SnrDb(75.0),
        sensors: SensorLayout::Five,
        ..Params::default()
    };
    let text = rec::simulate(&Engine::InProcess, &params, "r.csv")
        .unwrap()
        .to_csv();
    let options = FirmwareOptions::with_spacing(1.0);
    let parsed = Recording::parse("r.csv", &text).unwrap();
    assert_eq!(parsed.len(), 6201);
    let config = options.config(&parsed.info(), 5, 1.0).unwrap();
    let frames = process::frames(&parsed, &config, &[0, 1, 2, 3, 4]);

    let mut g = c.benchmark_group("recording_6201_rows");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    g.bench_function("parse", |b| {
        b.iter(|| Recording::parse("r.csv", black_box(&text)).unwrap())
    });
    g.bench_function("push", |b| {
        b.iter(|| {
            let mut p = Processor::new(&config).unwrap();
            for f in black_box(&frames) {
                black_box(p.push(f));
            }
        })
    });
    g.bench_function("process_path", |b| {
        b.iter(|| {
            let r = Recording::parse("r.csv", black_box(&text)).unwrap();
            let p = process::process(&r, &options, FilterVariant::Q31).unwrap();
            black_box(process::indicators_csv(&r, &p));
            black_box(process::summary(&r, &p));
        })
    });
    g.finish();

    // 101 crossings of their own seeds (tracks and noise), as CSV text.
    let texts: Vec<String> = (0..101u64)
        .map(|seed| {
            let p = Params {
                seed: 1000 + seed,
                ..params.clone()
            };
            rec::simulate(&Engine::InProcess, &p, &format!("r{seed}.csv"))
                .unwrap()
                .to_csv()
        })
        .collect();
    let bridges = [Bridge {
        name: "b".into(),
        start_m: rec::bridge_start_m(&params),
        length_m: params.span,
    }];
    let mut g = c.benchmark_group("compare");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.bench_function("100_baselines_1_crossing", |b| {
        b.iter(|| {
            let captured: Vec<Capture> = texts
                .iter()
                .map(|t| {
                    let r = Recording::parse("r.csv", t).unwrap();
                    capture(
                        &r.info(),
                        r.samples(),
                        &options,
                        &bridges,
                        FilterVariant::Q31,
                    )
                    .unwrap()
                })
                .collect();
            black_box(
                compare::compare(None, &captured[..100], &captured[100..], &bridges).unwrap(),
            );
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
