//! Cost per frame of TsdProcessor through its C ABI (the release `libprocessor_fmu.so`
//! loaded with `fmi2::import`, as an importer loads `binaries/linux64/TsdProcessor.so`), against
//! `firmware_core::Processor::push` called directly in the same run, on the paper crossing
//! (5 sensors, every indicator, the Q31 filter; 3000 frames, repeated):
//! - `push`: the baseline, `Processor::push` of each frame (channels as the FMU runs them);
//! - `doStep 1 frame`: fmi2SetInteger of the 7 inputs + fmi2DoStep(h = 1 ms);
//! - `doStep 1 frame + outputs`: the same + fmi2GetReal of the 8 Real outputs and
//!   fmi2GetInteger of the 2 Integer ones (an importer's pattern at a 1 ms interval);
//! - `push, inputs held 100 frames`: the baseline of the next one, `Processor::push` of each
//!   frame with the inputs held for 100 frames (the vehicle stands still between the
//!   communication points: cheaper processing than a moving stream);
//! - `doStep 100 frames`: fmi2SetInteger + fmi2DoStep(h = 100 ms) with held inputs, per frame.
//!
//! After criterion's report it prints each variant's time per frame and its ratio to its
//! baseline (medians of 7 interleaved repetitions).
use criterion::{criterion_group, Criterion};
use firmware_core::{Frame, Processor};
use processor_fmu::parameters::Parameters;
use processor_fmu::variables::{value_reference, INPUT_NAMES};
use std::hint::black_box;
use std::time::{Duration, Instant};

#[path = "../tests/abi/mod.rs"]
mod abi;
#[path = "../tests/common/mod.rs"]
mod common;
use abi::{load, new_instance, Library, Raw, OK};

const FRAMES: usize = 3000;

struct Setup {
    frames: Vec<Frame>,
    inputs: Vec<[i32; 7]>,
    in_vrs: Vec<u32>,
    real_vrs: Vec<u32>,
    int_vrs: Vec<u32>,
}

fn setup() -> Setup {
    let frames = common::stream(5, FRAMES);
    let vr = |n: &str| value_reference(n).unwrap();
    Setup {
        inputs: frames.iter().map(common::inputs_of).collect(),
        frames,
        in_vrs: INPUT_NAMES.iter().map(|n| vr(n)).collect(),
        real_vrs: [
            "curvature_raw",
            "curvature_filtered",
            "curvature_no_pitch_raw",
            "curvature_no_pitch_filtered",
            "kurtosis_raw",
            "kurtosis_filtered",
            "travelled",
            "filter_group_delay",
        ]
        .iter()
        .map(|n| vr(n))
        .collect(),
        int_vrs: vec![vr("status"), vr("frame_count")],
    }
}

/// `iters` frames of `Processor::push` (seq numbered on, the stream repeated).
fn push(s: &Setup, iters: u64) -> Duration {
    let params = Parameters::default();
    let mut p = Processor::with_channels(&params.config, params.channels()).unwrap();
    let t0 = Instant::now();
    for i in 0..iters {
        let mut f = s.frames[i as usize % FRAMES];
        f.seq = i as u32;
        black_box(p.push(black_box(&f)));
    }
    t0.elapsed()
}

/// `iters` frames of `Processor::push` with the inputs held for 100 frames (what
/// [`do_step_100`] pushes).
fn push_held(s: &Setup, iters: u64) -> Duration {
    let params = Parameters::default();
    let mut p = Processor::with_channels(&params.config, params.channels()).unwrap();
    let t0 = Instant::now();
    for i in 0..iters {
        let mut f = s.frames[(i as usize / 100 * 100) % FRAMES];
        f.seq = i as u32;
        black_box(p.push(black_box(&f)));
    }
    t0.elapsed()
}

/// `iters` 1-frame steps through the C ABI (with the outputs read if `outputs`).
fn do_step(api: &Library, s: &Setup, iters: u64, outputs: bool) -> Duration {
    let inst = new_instance(api);
    assert_eq!(inst.initialize(), OK);
    let mut reals = vec![0.0; s.real_vrs.len()];
    let mut ints = vec![0; s.int_vrs.len()];
    let h = 1e-3;
    let t0 = Instant::now();
    for i in 0..iters {
        inst.set_integer(&s.in_vrs, &s.inputs[i as usize % FRAMES]);
        inst.do_step(i as f64 * h, h);
        if outputs {
            inst.get_real(&s.real_vrs, &mut reals);
            inst.get_integer(&s.int_vrs, &mut ints);
            black_box((&reals, &ints));
        }
    }
    t0.elapsed()
}

/// `iters` frames as 100-frame steps (held inputs).
fn do_step_100(api: &Library, s: &Setup, iters: u64) -> Duration {
    let inst = new_instance(api);
    assert_eq!(inst.initialize(), OK);
    let steps = iters.div_ceil(100);
    let t0 = Instant::now();
    for i in 0..steps {
        inst.set_integer(&s.in_vrs, &s.inputs[(i as usize * 100) % FRAMES]);
        inst.do_step(i as f64 * 0.1, 0.1);
    }
    t0.elapsed() * iters as u32 / (steps * 100) as u32
}

fn bench(c: &mut Criterion) {
    let api = load();
    let s = setup();
    let mut g = c.benchmark_group("per frame");
    g.bench_function("push", |b| b.iter_custom(|n| push(&s, n)));
    g.bench_function("doStep 1 frame", |b| {
        b.iter_custom(|n| do_step(&api, &s, n, false))
    });
    g.bench_function("doStep 1 frame + outputs", |b| {
        b.iter_custom(|n| do_step(&api, &s, n, true))
    });
    g.bench_function("push, inputs held 100 frames", |b| {
        b.iter_custom(|n| push_held(&s, n))
    });
    g.bench_function("doStep 100 frames", |b| {
        b.iter_custom(|n| do_step_100(&api, &s, n))
    });
    g.finish();
}

/// Medians of 7 interleaved repetitions of 30 000 frames each, as ns per frame and ratio to
/// `push`.
fn ratios() {
    let api = load();
    let s = setup();
    const N: u64 = 30_000;
    let mut t: [Vec<f64>; 5] = Default::default();
    for _ in 0..7 {
        let ns = |d: Duration| d.as_secs_f64() * 1e9 / N as f64;
        t[0].push(ns(push(&s, N)));
        t[1].push(ns(do_step(&api, &s, N, false)));
        t[2].push(ns(do_step(&api, &s, N, true)));
        t[3].push(ns(push_held(&s, N)));
        t[4].push(ns(do_step_100(&api, &s, N)));
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let m: Vec<f64> = t.iter_mut().map(median).collect();
    println!("\nper frame (median of 7 x {N} frames, same session):");
    for (name, v, base) in [
        ("Processor::push", m[0], 0),
        ("doStep 1 frame", m[1], 0),
        ("doStep 1 frame + outputs", m[2], 0),
        ("push, inputs held 100", m[3], 3),
        ("doStep 100 frames", m[4], 3),
    ] {
        println!(
            "  {name:<26} {v:8.1} ns   x{:.2} of {}",
            v / m[base],
            if base == 0 {
                "push"
            } else {
                "push, inputs held"
            }
        );
    }
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    ratios();
}
