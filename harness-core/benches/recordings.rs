//! `tsd process` and `tsd compare` on a 6,201-row recording (the paper crossing, 5 sensors,
//! 30 % crack, SNR 75 dB, as `tsd simulate --recording` writes it): the CSV parse, firmware-core's
//! `Processor::push` over its frames, the whole process path (parse, counts, push,
//! `indicators.csv` text, summary; no figures) and a comparison of one crossing against 100
//! baseline crossings of their own seeds (every recording parsed, processed and aligned). And
//! a survey-length recording,
//! 2.5 M rows (403 copies of that crossing joined with time and distance continued, 50 km at
//! 20 m/s): the streaming reader alone, and the reader with every sample pushed through the
//! `Processor` as `tsd process` does.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use firmware_core::{FilterVariant, Processor};
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::engine::Engine;
use harness_core::recording::capture::{capture, Capture};
use harness_core::recording::compare;
use harness_core::recording::format::Reader;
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

/// `parsed` repeated `copies` times with time and distance continued, as CSV text.
fn survey(parsed: &Recording, copies: usize) -> String {
    let n = parsed.len();
    let period = parsed.period_s;
    let length = parsed.distance_m[n - 1] - parsed.distance_m[0] + 0.02;
    let mut text = rec::format::header(parsed.sensors, true);
    text.push('\n');
    let mut buf = ryu::Buffer::new();
    for c in 0..copies {
        for k in 0..n {
            let row = c * n + k;
            text.push_str(buf.format(row as f64 * period));
            text.push(',');
            text.push_str(buf.format(c as f64 * length + parsed.distance_m[k]));
            for h in &parsed.h_m[k][..parsed.sensors] {
                text.push(',');
                text.push_str(buf.format(*h));
            }
            text.push(',');
            text.push_str(buf.format(parsed.pitch_rad.as_ref().unwrap()[k]));
            text.push('\n');
        }
    }
    text
}

fn bench_survey(c: &mut Criterion) {
    let params = Params {
        damage: 0.3,
        noise: Noise::SnrDb(75.0),
        sensors: SensorLayout::Five,
        ..Params::default()
    };
    let parsed = rec::simulate(&Engine::InProcess, &params, "r.csv").unwrap();
    let text = survey(&parsed, 403);
    let options = FirmwareOptions::with_spacing(1.0);
    if let Ok(path) = std::env::var("TSD_BENCH_SURVEY_CSV") {
        // For the RSS of `tsd process` on the same file (`/usr/bin/time -v`).
        std::fs::write(path, &text).unwrap();
    }
    let mut g = c.benchmark_group("recording_2_5m_rows");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("parse", |b| {
        b.iter(|| {
            let r = Reader::new("s.csv", black_box(text.as_bytes())).unwrap();
            let mut n = 0u64;
            for s in r {
                n += u64::from(black_box(s.unwrap()).seq & 1);
            }
            n
        })
    });
    g.bench_function("parse_and_push", |b| {
        b.iter(|| {
            let r = Reader::new("s.csv", black_box(text.as_bytes())).unwrap();
            let mut run = process::Run::new(r.info(), &options, FilterVariant::Q31).unwrap();
            let mut n = 0u32;
            for s in r {
                n ^= black_box(run.push(&s.unwrap())).status;
            }
            n
        })
    });
    g.finish();
}

criterion_group!(benches, bench, bench_survey);
criterion_main!(benches);
