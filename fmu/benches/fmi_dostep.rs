//! Cost of the FMU through its C ABI, loading the release `libfmu.so` with
//! `fmi2::import` as an importer does:
//! - `fmi2DoStep` of 1 ms alone, on the paper crossing (ISO road, 5 sensors, SNR 75);
//! - `fmi2DoStep` + every output (`fmi2GetReal` of 23 Reals, `fmi2GetInteger` of 8), fmpy's
//!   call pattern at a 1 ms output interval;
//! - fmi2Instantiate .. fmi2ExitInitializationMode .. fmi2FreeInstance alone (with an SNR the
//!   model runs the noiseless crossing once to get var(D), eq. 13);
//! - one whole paper crossing in that pattern, fmi2Instantiate to fmi2FreeInstance.
//!
//! Steps are timed in blocks between t = 0.5 s and 6 s; the instance is rewound with
//! fmi2SetFMUstate outside the timed blocks.
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::{Duration, Instant};

#[path = "../tests/fmi_importer.rs"]
mod importer;
use importer::*;

const H: f64 = 1e-3;

fn paper<'a>(api: &'a Library) -> ImportedInstance<'a> {
    let inst = new_instance(api);
    assert_eq!(inst.set_real("damage", 0.3), OK);
    assert_eq!(inst.set_real("snr", 75.0), OK);
    assert_eq!(inst.set_integer("seed", 7), OK);
    assert_eq!(inst.setup(None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    inst
}

/// Times `iters` steps of `body`, rewinding to t = 0.5 s (untimed) whenever t reaches 6 s.
fn stepped(inst: &ImportedInstance, iters: u64, mut body: impl FnMut(f64)) -> Duration {
    for k in 0..500 {
        assert_eq!(inst.do_step(k as f64 * H, H), OK);
    }
    let start_state = inst.get_state();
    let mut total = Duration::ZERO;
    let mut left = iters;
    while left > 0 {
        let block = left.min(5500);
        let t0 = Instant::now();
        for k in 0..block {
            body(0.5 + k as f64 * H);
        }
        total += t0.elapsed();
        left -= block;
        assert_eq!(inst.set_state(start_state), OK);
    }
    inst.free_state(start_state);
    total
}

fn bench(c: &mut Criterion) {
    let api = load();
    let out = outputs();
    let mut g = c.benchmark_group("fmi");
    g.bench_function("doStep 1 ms", |b| {
        b.iter_custom(|iters| {
            let inst = paper(&api);
            stepped(&inst, iters, |t| {
                assert_eq!(inst.do_step(t, H), OK);
            })
        })
    });
    g.bench_function("doStep 1 ms + all outputs", |b| {
        b.iter_custom(|iters| {
            let inst = paper(&api);
            let mut reals = vec![0.0; out.real.len()];
            let mut ints = vec![0; out.int.len()];
            stepped(&inst, iters, |t| {
                assert_eq!(inst.do_step(t, H), OK);
                // SAFETY: valid instance, arrays of the right length.
                unsafe {
                    (api.get_real)(
                        inst.component(),
                        out.real.as_ptr(),
                        reals.len(),
                        reals.as_mut_ptr(),
                    );
                    (api.get_integer)(
                        inst.component(),
                        out.int.as_ptr(),
                        ints.len(),
                        ints.as_mut_ptr(),
                    );
                }
                std::hint::black_box((&reals, &ints));
            })
        })
    });
    g.sample_size(20);
    g.bench_function("instantiate + initialize (SNR pre-run)", |b| {
        b.iter(|| paper(&api).time())
    });
    g.bench_function("paper crossing, fmpy pattern", |b| {
        b.iter(|| {
            let inst = paper(&api);
            inst.run(6200, H, &out)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
