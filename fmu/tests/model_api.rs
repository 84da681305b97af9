//! The Simulation contract: sensors, noise, determinism, stepping, state, errors, CSV.

use fmu::model::noise::PITCH_CHANNEL;
use fmu::model::{ModelError, Noise, Outputs, Params, RoadKind, SensorLayout, Simulation};

fn short(p: Params) -> Params {
    // A shorter crossing for debug-mode tests: 20 m approach.
    Params {
        approach_length: 20.0,
        ..p
    }
}

#[test]
fn sensor_readings_decompose_exactly_into_eq_8_to_10() {
    for layout in [SensorLayout::Three, SensorLayout::Five] {
        let p = short(Params {
            sensors: layout,
            ..Params::default()
        });
        let mut sim = Simulation::new(p.clone()).unwrap();
        let mut on_bridge = 0;
        while sim.time() < p.end_time() {
            sim.step();
            let o = *sim.outputs();
            assert_eq!(o.n_sensors, layout.count());
            let xs = sim.sensor_positions(o.x_front);
            for (k, (&e, &x)) in layout.offsets().iter().zip(&xs).enumerate() {
                assert_eq!(o.road[k], sim.road_height_at(x));
                assert_eq!(o.bridge[k], sim.bridge_displacement_at(x));
                assert_eq!(
                    o.h[k],
                    p.standoff + o.bounce + e * o.pitch - o.road[k] - o.bridge[k]
                );
                assert_eq!(o.h_counts[k], (o.h[k] / p.sensor_resolution).round() as i32);
                if x <= 0.0 || x >= p.span {
                    assert_eq!(o.bridge[k], 0.0);
                } else {
                    on_bridge += 1;
                }
            }
            for k in layout.count()..5 {
                assert_eq!(
                    (o.h[k], o.road[k], o.bridge[k], o.h_counts[k]),
                    (0.0, 0.0, 0.0, 0)
                );
            }
        }
        assert!(on_bridge > 1000);
    }
}

#[test]
fn bridge_under_a_sensor_follows_the_shape_functions_between_nodes() {
    // The beam displacement read by a sensor is the Hermite interpolation of the nodal
    // values, not the wheel value: at a node it equals w there, and it is C1 across nodes.
    let p = short(Params {
        road: RoadKind::Smooth,
        ..Params::default()
    });
    let mut sim = Simulation::new(p.clone()).unwrap();
    sim.advance_to(1.0 + 12.0 / p.speed).unwrap(); // front axle at 12 m
    let w = |x: f64| sim.bridge_displacement_at(x);
    let h = 1e-6;
    for node in 1..20 {
        let x = node as f64;
        let left = (w(x) - w(x - h)) / h;
        let right = (w(x + h) - w(x)) / h;
        assert!(
            (left - right).abs() < 1e-7 * w(10.0).abs().max(1e-6),
            "slope jump at node {node}"
        );
    }
    assert!(w(10.0) < -1e-3);
}

#[test]
fn measured_snr_is_within_0_2_db_of_the_requested_value() {
    // Full paper crossing (6201 samples: the variance estimate's standard error is 0.08 dB).
    let clean = Simulation::run(Params::default()).unwrap();
    for snr in [75.0, 40.0, 10.0] {
        let noisy = Simulation::run(Params {
            noise: Noise::SnrDb(snr),
            ..Params::default()
        })
        .unwrap();
        let var = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64
        };
        for k in 0..=5 {
            let (d, e): (Vec<f64>, Vec<f64>) = clean
                .iter()
                .zip(&noisy)
                .map(|(c, n)| {
                    if k < 5 {
                        (c.h[k], n.h[k] - c.h[k])
                    } else {
                        (c.pitch, n.pitch_measured - c.pitch)
                    }
                })
                .unzip();
            let measured = 10.0 * (var(&d) / var(&e)).log10();
            assert!(
                (measured - snr).abs() < 0.2,
                "channel {k}: {measured} dB vs {snr}"
            );
        }
    }
}

#[test]
fn absolute_noise_sigma_and_independent_channels() {
    let p = short(Params {
        noise: Noise::Std(5e-6),
        ..Params::default()
    });
    let sim = Simulation::new(p.clone()).unwrap();
    let s = sim.noise_sigma();
    assert_eq!(s[0], 5e-6);
    assert_eq!(s[PITCH_CHANNEL], 5e-6 / p.axle_spacing);
    let clean = Simulation::run(Params {
        noise: Noise::None,
        ..p.clone()
    })
    .unwrap();
    let noisy = Simulation::run(p).unwrap();
    let e: Vec<[f64; 2]> = clean
        .iter()
        .zip(&noisy)
        .map(|(c, n)| [n.h[0] - c.h[0], n.h[1] - c.h[1]])
        .collect();
    let n = e.len() as f64;
    let std0 = (e.iter().map(|x| x[0] * x[0]).sum::<f64>() / n).sqrt();
    let corr = e.iter().map(|x| x[0] * x[1]).sum::<f64>() / n / (5e-6 * 5e-6);
    assert!((std0 / 5e-6 - 1.0).abs() < 0.05, "{std0}");
    assert!(corr.abs() < 0.06, "channels correlated: {corr}");
}

/// The 3-sensor TSD is sensors A, C, E of the 5-sensor TSD: same dynamics, same readings,
/// same noise (streams keyed by position), so its record is exactly the 5-sensor record's
/// subset — what lets the harness run each Monte Carlo crossing once for both layouts.
#[test]
fn three_sensor_crossing_is_the_five_sensor_crossing_at_a_c_e() {
    for (noise, damage, seed) in [
        (Noise::SnrDb(75.0), 0.3, 5),
        (Noise::Std(5e-6), 0.0, 6),
        (Noise::None, 0.5, 7),
    ] {
        let five = short(Params {
            noise,
            damage,
            seed,
            sensors: SensorLayout::Five,
            ..Params::default()
        });
        let three = Params {
            sensors: SensorLayout::Three,
            ..five.clone()
        };
        let a = Simulation::run(five.clone()).unwrap();
        let b = Simulation::run(three.clone()).unwrap();
        assert_eq!(a.len(), b.len());
        let subset: Vec<Outputs> = a.iter().map(|o| o.three_sensor_subset().unwrap()).collect();
        assert!(
            subset == b,
            "{noise:?}: 3-sensor record != A, C, E of the 5-sensor record"
        );
        // And through the stepping API the FMU uses (SNR pre-run in Simulation::new).
        let mut sim = Simulation::new(three).unwrap();
        for o in &subset[1..200] {
            sim.step();
            assert_eq!(sim.outputs(), o, "{noise:?}");
        }
        assert_eq!(b[0].three_sensor_subset(), None);
    }
}

/// A shared profile cache changes nothing but the work: crossings built through it equal
/// fresh ones, a repeated road is not generated again, and any road parameter is a new key.
#[test]
fn profile_cache_gives_the_fresh_results() {
    use fmu::model::road::ProfileCache;
    let mut cache = ProfileCache::default();
    let base = short(Params {
        noise: Noise::SnrDb(75.0),
        ..Params::default()
    });
    let step_both = |p: Params, cache: &mut ProfileCache| {
        let mut a = Simulation::new_cached(p.clone(), cache).unwrap();
        let mut b = Simulation::new(p).unwrap();
        for _ in 0..300 {
            a.step();
            b.step();
            assert_eq!(a.outputs(), b.outputs());
        }
    };
    for seed in [1, 2, 3, 1, 2] {
        step_both(
            Params {
                seed,
                ..base.clone()
            },
            &mut cache,
        );
    }
    let tracks_seen = cache.len();
    assert!((1..=3).contains(&tracks_seen), "{tracks_seen}");
    step_both(
        Params {
            seed: 3,
            ..base.clone()
        },
        &mut cache,
    );
    assert_eq!(
        cache.len(),
        tracks_seen,
        "a seen road is taken from the cache"
    );
    for p in [
        Params {
            road_seed: 77,
            seed: 3,
            ..base.clone()
        },
        Params {
            tyre_patch: 0.0,
            seed: 3,
            ..base.clone()
        },
        Params {
            carpet_spacing: 0.2,
            seed: 3,
            ..base.clone()
        },
    ] {
        let before = cache.len();
        step_both(p, &mut cache);
        assert_eq!(
            cache.len(),
            before + 1,
            "a changed road parameter is a new profile"
        );
    }
}

#[test]
fn same_parameters_and_seeds_are_bit_identical_across_runs_and_threads() {
    let p = short(Params {
        noise: Noise::SnrDb(75.0),
        seed: 9,
        ..Params::default()
    });
    let a = Simulation::run(p.clone()).unwrap();
    let threads: Vec<_> = (0..2)
        .map(|_| {
            let p = p.clone();
            std::thread::spawn(move || Simulation::run(p).unwrap())
        })
        .collect();
    for t in threads {
        assert_eq!(t.join().unwrap(), a);
    }
    // Stepping a Simulation gives exactly what run() gives (run() skips the pre-run).
    let mut sim = Simulation::new(p.clone()).unwrap();
    let mut stepped = vec![*sim.outputs()];
    for _ in 0..p.steps() {
        sim.step();
        stepped.push(*sim.outputs());
    }
    assert_eq!(stepped, a);
    // A different noise seed changes the noise but not the clean signals' sigma.
    let b = Simulation::run(Params { seed: 10, ..p }).unwrap();
    assert_ne!(a, b);
}

#[test]
fn save_then_restore_continues_bit_identically() {
    let p = short(Params {
        noise: Noise::Std(2e-6),
        ..Params::default()
    });
    let mut sim = Simulation::new(p.clone()).unwrap();
    sim.advance_to(1.2).unwrap(); // front axle on the bridge: beam state is non-trivial
    let saved = sim.dynamic_state();
    let mut original = Vec::new();
    for _ in 0..300 {
        sim.step();
        original.push(*sim.outputs());
    }
    // Restore into the advanced simulation and into a fresh one.
    for mut target in [sim.clone(), Simulation::new(p.clone()).unwrap()] {
        target.set_dynamic_state(saved.clone()).unwrap();
        assert_eq!(target.time(), 1.2);
        let mut again = Vec::new();
        for _ in 0..300 {
            target.step();
            again.push(*target.outputs());
        }
        assert_eq!(again, original);
    }
}

#[test]
fn a_bad_dynamic_state_is_rejected_without_changing_the_simulation() {
    let p = short(Params::default());
    let mut sim = Simulation::new(p.clone()).unwrap();
    sim.advance_to(0.5).unwrap();
    let good = sim.dynamic_state();
    let before = *sim.outputs();
    let mut cases = vec![];
    let mut shorter = good.clone();
    shorter.beam[1].pop();
    cases.push((shorter, "beam DOFs"));
    let mut streams = good.clone();
    streams.noise.push((0, 0));
    cases.push((streams, "noise streams"));
    let mut nan = good.clone();
    nan.beam[2][3] = f64::NAN;
    cases.push((nan, "non-finite"));
    let mut inf = good.clone();
    inf.outputs.h[0] = f64::INFINITY;
    cases.push((inf, "non-finite"));
    let mut slow = good.clone();
    slow.speed = 0.0;
    cases.push((slow, "vehicle_speed"));
    for (state, what) in cases {
        let err = sim.set_dynamic_state(state).unwrap_err();
        assert!(matches!(err, ModelError::State(_)), "{err}");
        assert!(err.to_string().contains(what), "{err}");
        assert_eq!(sim.outputs(), &before);
        assert_eq!(sim.dynamic_state(), good);
    }
    // Another mesh: another beam size.
    let other = Simulation::new(Params { elements: 6, ..p }).unwrap();
    let err = sim.set_dynamic_state(other.dynamic_state()).unwrap_err();
    assert!(err.to_string().contains("beam DOFs"), "{err}");
}

#[test]
fn advance_to_takes_full_steps_then_one_short_step() {
    let p = short(Params::default());
    let mut a = Simulation::new(p.clone()).unwrap();
    let mut b = Simulation::new(p.clone()).unwrap();
    // On the grid (within 1e-9 dt): identical to stepping, time exactly t.
    a.advance_to(0.25 + 1e-13).unwrap();
    for _ in 0..250 {
        b.step();
    }
    assert_eq!(a.outputs().w_mid, b.outputs().w_mid);
    assert_eq!(a.outputs().x_front, b.outputs().x_front);
    assert_eq!(a.time(), 0.25 + 1e-13);
    // Off the grid: ends exactly at t with x advanced by speed * t.
    a.advance_to(0.2505).unwrap();
    assert_eq!(a.time(), 0.2505);
    assert!((a.outputs().x_front - (-p.approach_length + p.speed * 0.2505)).abs() < 1e-9);
    assert_eq!(a.outputs().t, 0.2505);
    a.step();
    assert!((a.time() - 0.2515).abs() < 1e-15);
    // Backwards is an error; advancing to now is a no-op.
    assert!(matches!(a.advance_to(0.1), Err(ModelError::State(_))));
    let now = a.time();
    let o = *a.outputs();
    a.advance_to(now).unwrap();
    assert_eq!(*a.outputs(), o);
    assert!(a.advance_to(f64::NAN).is_err());
}

#[test]
fn set_speed_changes_the_position_rate_and_rejects_bad_values() {
    let mut sim = Simulation::new(short(Params::default())).unwrap();
    sim.set_speed(10.0).unwrap();
    let x0 = sim.outputs().x_front;
    sim.advance_to(0.1).unwrap();
    assert!((sim.outputs().x_front - x0 - 1.0).abs() < 1e-12);
    for bad in [0.0, -1.0, 100.5, f64::NAN, f64::INFINITY] {
        let e = sim.set_speed(bad).unwrap_err();
        assert_eq!(e.name, "vehicle_speed");
        assert!(e.to_string().contains("(0, 100]"), "{e}");
    }
    assert_eq!(sim.speed(), 10.0);
    // Odometer counts micrometres travelled.
    assert_eq!(sim.outputs().odometer_counts, 1_000_000);
}

#[test]
fn invalid_parameters_name_the_parameter_and_its_range() {
    let d = Params::default;
    let cases: Vec<(Params, &str)> = vec![
        (
            Params {
                body_mass: -1.0,
                ..d()
            },
            "body_mass",
        ),
        (
            Params {
                axle_mass: [700.0, -5.0],
                ..d()
            },
            "axle_mass",
        ),
        (Params { damage: 1.0, ..d() }, "damage"),
        (
            Params {
                damage: -0.1,
                ..d()
            },
            "damage",
        ),
        (Params { elements: 0, ..d() }, "elements"),
        (Params { speed: 0.0, ..d() }, "speed"),
        (Params { speed: -3.0, ..d() }, "speed"),
        (
            Params {
                youngs_modulus: f64::NAN,
                ..d()
            },
            "youngs_modulus",
        ),
        (
            Params {
                dt: f64::NAN,
                ..d()
            },
            "dt",
        ),
        (
            Params {
                crack_position: 25.0,
                ..d()
            },
            "crack_position",
        ),
        (
            Params {
                tyre_stiffness: [0.0, 1e6],
                ..d()
            },
            "tyre_stiffness",
        ),
        (
            Params {
                noise: Noise::SnrDb(f64::NAN),
                ..d()
            },
            "snr",
        ),
        (
            Params {
                noise: Noise::Std(-1.0),
                ..d()
            },
            "noise_std",
        ),
        (
            Params {
                track: Some(11),
                ..d()
            },
            "track",
        ),
        (
            Params {
                wilson_theta: 1.0,
                ..d()
            },
            "wilson_theta",
        ),
        (
            Params {
                tyre_patch: -0.1,
                ..d()
            },
            "tyre_patch",
        ),
        (
            Params {
                approach_length: -1.0,
                ..d()
            },
            "approach_length",
        ),
    ];
    // Tiny positive values once passed a bare "positive" check and then broke the Ritz mass
    // matrix / the factorisation inside `Simulation::new` (a panic): now a range error.
    let mut cases = cases;
    for (name, set) in [
        (
            "density",
            (|p: &mut Params| p.density = 1e-300) as fn(&mut Params),
        ),
        ("area", |p| p.area = 1e-300),
        ("youngs_modulus", |p| p.youngs_modulus = 1e-300),
        ("inertia", |p| p.inertia = 1e-300),
        ("dt", |p| p.dt = 1e-300),
        ("tyre_stiffness", |p| p.tyre_stiffness[0] = 1e-300),
        ("seed", |p| p.seed = 1 << 31),
        ("road_seed", |p| p.road_seed = u64::MAX),
        ("snr", |p| p.noise = Noise::SnrDb(0.0)),
    ] {
        let mut p = d();
        set(&mut p);
        cases.push((p, name));
    }
    for (p, name) in cases {
        let e = p.validate().unwrap_err();
        assert_eq!(e.name, name);
        let shown = ModelError::from(e.clone()).to_string();
        assert!(
            shown.starts_with(name) && shown.contains("must be") && !shown.contains('\n'),
            "{shown}"
        );
        assert!(matches!(Simulation::new(p), Err(ModelError::Param(ref x)) if x == &e));
    }
}

#[test]
fn csv_rows_round_trip_exactly() {
    let out = Simulation::run(short(Params {
        sensors: SensorLayout::Three,
        ..Params::default()
    }))
    .unwrap();
    let header = Outputs::csv_header(3);
    assert_eq!(
        header,
        "t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1,h2,h3,road1,road2,road3,bridge1,bridge2,bridge3"
    );
    let o = out[1500];
    let mut line = Vec::new();
    o.write_csv_row(&mut line).unwrap();
    let line = String::from_utf8(line).unwrap();
    assert!(line.ends_with('\n'));
    let v: Vec<f64> = line
        .trim_end()
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!(v.len(), header.split(',').count());
    let want = [
        o.t,
        o.x_front,
        o.bounce,
        o.pitch,
        o.axle[0],
        o.axle[1],
        o.force[0],
        o.force[1],
        o.w_mid,
        o.h[0],
        o.h[1],
        o.h[2],
        o.road[0],
        o.road[1],
        o.road[2],
        o.bridge[0],
        o.bridge[1],
        o.bridge[2],
    ];
    for (a, b) in v.iter().zip(want) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

#[test]
fn end_time_is_when_the_rear_axle_leaves_the_bridge() {
    let p = Params::default();
    assert!((p.end_time() - 6.2).abs() < 1e-12);
    let out = Simulation::run(Params {
        road: RoadKind::Smooth,
        ..p.clone()
    })
    .unwrap();
    let last = out.last().unwrap();
    assert!((last.t - 6.2).abs() < 1e-9);
    assert!((last.x_front - p.axle_spacing - p.span).abs() < 1e-9);
    let longer = Params {
        extra_time: 0.5,
        ..p
    };
    assert!((longer.end_time() - 6.7).abs() < 1e-12);
}

#[test]
fn a_speed_just_above_zero_is_refused_not_an_endless_crossing() {
    // 5e-324 m/s is inside speed's own range (0, 100], but the crossing would take inf s and
    // the planned road length would overflow (found by the state_bytes fuzz target).
    let Err(e) = Simulation::new(Params {
        speed: 5e-324,
        ..Params::default()
    }) else {
        panic!("a speed of 5e-324 m/s was accepted");
    };
    let text = e.to_string();
    assert!(
        text.starts_with("speed = 5e-324: the crossing would last"),
        "{text}"
    );
    assert!(text.ends_with("at most 1e6 s"), "{text}");
    // The slowest speed the default approach allows: (100 + 5 + 30) m / 1e6 s order.
    let p = Params::default();
    let slowest = (p.approach_length + p.axle_spacing + p.span) / fmu::model::MAX_END_TIME;
    assert!(Params {
        speed: slowest * 1.01,
        ..p.clone()
    }
    .validate()
    .is_ok());
    assert!(Params {
        speed: slowest * 0.99,
        ..p
    }
    .validate()
    .is_err());
}

#[test]
fn a_span_just_above_zero_is_refused_not_a_singular_mass_matrix() {
    // 2.17e-322 m is inside span's own range (0, 1e4] m, but the element matrices underflow
    // and the mass matrix's Cholesky factorization failed (a panic, found by the state_bytes
    // fuzz target; the FMU returned fmi2Fatal).
    let Err(e) = Simulation::new(Params {
        span: 2.17e-322,
        elements: 2,
        crack_position: 0.0,
        ..Params::default()
    }) else {
        panic!("a span of 2.17e-322 m was accepted");
    };
    let text = e.to_string();
    assert!(
        text.starts_with("span = 2.17e-322: span / elements = "),
        "{text}"
    );
    assert!(
        text.ends_with("each element must be at least 0.001 m long"),
        "{text}"
    );
    // The boundary: 1 mm elements are accepted and simulate, shorter ones are refused.
    let at = |span: f64, elements: usize| Params {
        span,
        elements,
        crack_position: span / 2.0,
        ..Params::default()
    };
    let min = fmu::model::MIN_ELEMENT_LENGTH;
    assert!(at(1000.0 * min, 1000).validate().is_ok());
    assert!(at(0.999 * min, 1).validate().is_err());
    assert!(fmu::model::beam::Beam::new(&at(min, 1)).is_ok());
}
