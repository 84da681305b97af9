//! One full paper crossing (5 sensors, ISO road, SNR noise), its parts, and the growth with
//! the number of beam elements. Target: <= 3 ms per paper crossing, 20 -> 100 elements <= 3x.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use fmu::model::road::carpet::{samples_for_length, CarpetSpec};
use fmu::model::road::planned_range;
use fmu::model::{Noise, Params, RoadKind, SensorLayout, Simulation};

fn paper() -> Params {
    Params {
        sensors: SensorLayout::Five,
        road: RoadKind::Iso,
        noise: Noise::SnrDb(75.0),
        ..Params::default()
    }
}

fn crossing(c: &mut Criterion) {
    let mut g = c.benchmark_group("crossing");
    g.bench_function("paper_run", |b| {
        b.iter(|| Simulation::run(black_box(paper())).unwrap())
    });
    g.bench_function("paper_new_plus_steps", |b| {
        b.iter(|| {
            let p = paper();
            let steps = p.steps();
            let mut sim = Simulation::new(p).unwrap();
            for _ in 0..steps {
                sim.step();
            }
            black_box(*sim.outputs())
        })
    });
    for elements in [20usize, 50, 100] {
        g.bench_with_input(
            BenchmarkId::new("elements", elements),
            &elements,
            |b, &n| {
                b.iter(|| {
                    Simulation::run(Params {
                        elements: n,
                        ..paper()
                    })
                    .unwrap()
                })
            },
        );
    }
    g.finish();

    let mut g = c.benchmark_group("parts");
    let p = paper();
    let (x0, x1) = planned_range(&p);
    let spec = CarpetSpec {
        gd_n0: p.road_class.gd_n0(),
        tracks: p.carpet_tracks,
        spacing: p.carpet_spacing,
        seed: p.road_seed,
        samples: samples_for_length(x1 - x0),
    };
    g.bench_function("carpet_centre_track", |b| {
        b.iter(|| spec.generate(black_box(&[5])))
    });
    g.bench_function("new_without_noise", |b| {
        b.iter(|| {
            Simulation::new(Params {
                noise: Noise::None,
                ..paper()
            })
            .unwrap()
        })
    });
    g.bench_function("new_smooth_road", |b| {
        b.iter(|| {
            Simulation::new(Params {
                noise: Noise::None,
                road: RoadKind::Smooth,
                ..paper()
            })
            .unwrap()
        })
    });
    let sim = Simulation::new(Params {
        noise: Noise::None,
        ..paper()
    })
    .unwrap();
    g.bench_function("1000_steps_on_bridge", |b| {
        b.iter_batched(
            || {
                let mut s = sim.clone();
                s.advance_to(5.0).unwrap();
                s
            },
            |mut s| {
                for _ in 0..1000 {
                    s.step();
                }
                s
            },
            criterion::BatchSize::SmallInput,
        )
    });
    g.bench_function("1000_steps_approach", |b| {
        b.iter_batched(
            || sim.clone(),
            |mut s| {
                for _ in 0..1000 {
                    s.step();
                }
                s
            },
            criterion::BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = crossing
}
criterion_main!(benches);
