//! Where `tsd paper`'s time goes: `cargo bench -p studies`.
//!
//! - `paper/no_mc`: the whole study without the large Monte Carlo (6 noiseless crossings for
//!   Fig. 3–8, 15 runs × 6 levels of noisy crossings, both indicators, figures and report).
//! - `paper/figures`: only writing the figures and the report of that study.
//! - `crossing/*`: one SNR 75 dB 5-sensor crossing through the FMU and in-process, with the
//!   firmware; `firmware/recorded_crossing`: firmware-core alone on a recorded crossing.
//!
//! The FMU is `$TSD_BENCH_FMU` or `target/fmu/TsdBridge.fmu` of this workspace (`cargo xtask
//! fmu`); without it the FMU benchmarks are skipped and the study runs in-process.
use criterion::{criterion_group, criterion_main, Criterion};
use firmware_core::{Frame, Processor};
use fmu::model::{Noise, Params, Simulation};
use harness_core::engine::{Engine, EngineChoice, RecordedOutputs};
use harness_core::processing::{firmware_config, process_crossing};
use std::time::Duration;
use studies::paper::{self, Study};

fn engine() -> Engine {
    let path = std::env::var_os("TSD_BENCH_FMU")
        .map(Into::into)
        .unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/TsdBridge.fmu")
        });
    if path.is_file() {
        Engine::load(&EngineChoice::Fmu(path)).expect("FMU loads")
    } else {
        eprintln!(
            "no FMU at {}: FMU benchmarks use the in-process model",
            path.display()
        );
        Engine::InProcess
    }
}

fn bench(c: &mut Criterion) {
    let engine = engine();
    let study = Study {
        mc_runs: 0,
        ..Study::paper(2017, harness_core::campaign::thread_count(None))
    };
    let dir = tempfile::tempdir().unwrap();
    let mut g = c.benchmark_group("paper");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("no_mc", |b| {
        b.iter(|| {
            let o = paper::compute(&engine, &study).unwrap();
            paper::write_outputs(dir.path(), &study, "bench", &o, study.threads).unwrap();
        })
    });
    let outcome = paper::compute(&engine, &study).unwrap();
    g.bench_function("figures", |b| {
        b.iter(|| {
            paper::write_outputs(dir.path(), &study, "bench", &outcome, study.threads).unwrap()
        })
    });
    g.finish();

    let params = Params {
        damage: 0.3,
        noise: Noise::SnrDb(75.0),
        track: None,
        ..Params::default()
    };
    let mut g = c.benchmark_group("crossing");
    g.sample_size(30);
    let mut runner = engine.runner("bench").unwrap();
    g.bench_function("engine_snr75_with_firmware", |b| {
        b.iter(|| process_crossing(&mut runner, &params, RecordedOutputs::Firmware).unwrap())
    });
    let mut in_process = Engine::InProcess.runner("bench").unwrap();
    g.bench_function("in_process_snr75_with_firmware", |b| {
        b.iter(|| process_crossing(&mut in_process, &params, RecordedOutputs::Firmware).unwrap())
    });
    g.finish();

    let record = Simulation::run(params.clone()).unwrap();
    let config = firmware_config(&params);
    c.bench_function("firmware/recorded_crossing", |b| {
        b.iter(|| {
            let mut p = Processor::new(&config).unwrap();
            let mut acc = 0i64;
            for (k, o) in record.iter().enumerate() {
                let out = p.push(&Frame {
                    seq: k as u32,
                    h_counts: o.h_counts,
                    pitch_counts: o.pitch_counts,
                    odometer_counts: o.odometer_counts,
                });
                acc += out.filtered_fixed_q14[2] as i64;
            }
            acc
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
