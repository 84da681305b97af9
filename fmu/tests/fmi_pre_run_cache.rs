//! The SNR's noiseless pre-run for an importer: run once per noiseless physics across
//! fmi2Reset + a new seed (the instance's cache), the same bits as a fresh instance, and its
//! cost limit and SNR range refused at fmi2ExitInitializationMode with a message.

use fmi2::{Instance, Logger};
use fmu::fmi::instance::TsdBridge;
use fmu::fmi::variables::value_reference;
use fmu::model::{Noise, Params, Simulation, MAX_PRE_RUN_STEPS};

fn vr(name: &str) -> u32 {
    value_reference(name).unwrap_or_else(|| panic!("no variable {name}"))
}

fn instance() -> Instance<TsdBridge> {
    Instance::new(Logger::silent(), None).unwrap()
}

/// Sets a short SNR crossing's parameters (10 m approach) with `seed` and `track` (-1 drawn).
fn configure(inst: &mut Instance<TsdBridge>, seed: i32, track: i32, snr: f64) {
    inst.set_real(&[vr("approach_length"), vr("snr")], &[10.0, snr])
        .unwrap();
    inst.set_integer(&[vr("seed"), vr("track")], &[seed, track])
        .unwrap();
}

/// The whole crossing's frame channels (h1..h5, pitch and odometer counts) and h1..h5 floats.
fn crossing(inst: &mut Instance<TsdBridge>) -> Vec<(Vec<i32>, Vec<u64>)> {
    let ints: Vec<u32> = fmu::fmi::FRAME_CHANNELS.iter().map(|n| vr(n)).collect();
    let reals: Vec<u32> = ["h1", "h2", "h3", "h4", "h5", "pitch_measured"]
        .iter()
        .map(|n| vr(n))
        .collect();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let steps = Params {
        approach_length: 10.0,
        ..Params::default()
    }
    .steps();
    let mut out = Vec::with_capacity(steps + 1);
    let read = |inst: &mut Instance<TsdBridge>| {
        let mut i = vec![0; ints.len()];
        let mut r = vec![0.0; reals.len()];
        inst.get_integer(&ints, &mut i).unwrap();
        inst.get_real(&reals, &mut r).unwrap();
        (i, r.iter().map(|v| v.to_bits()).collect())
    };
    out.push(read(inst));
    for k in 0..steps {
        inst.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        out.push(read(inst));
    }
    inst.terminate().unwrap();
    out
}

#[test]
fn reseeded_crossings_pre_run_once_and_equal_fresh_instances_bit_for_bit() {
    let mut reused = instance();
    let seeds = [7, 8, 9, 1234];
    for (n, &seed) in seeds.iter().enumerate() {
        if n > 0 {
            reused.reset().unwrap();
        }
        configure(&mut reused, seed, 5, 75.0);
        let got = crossing(&mut reused);
        let mut fresh = instance();
        configure(&mut fresh, seed, 5, 75.0);
        assert_eq!(got, crossing(&mut fresh), "seed {seed}");
        assert_eq!(fresh.model().caches.borrow().pre_runs.runs(), 1);
        // One pre-run for all the seeds so far: the physics is the same (the track is fixed).
        assert_eq!(
            reused.model().caches.borrow().pre_runs.runs(),
            1,
            "after seed {seed}"
        );
        // And the noise is the model's, with its sigma.
        let model = Simulation::new(Params {
            approach_length: 10.0,
            seed: seed as u64,
            track: Some(5),
            noise: Noise::SnrDb(75.0),
            ..Params::default()
        })
        .unwrap();
        let sim = reused.model().simulation.as_ref().unwrap();
        assert_eq!(sim.noise_sigma(), model.noise_sigma());
    }
    // Another physics (damage) pre-runs again; back to the first one is a hit.
    reused.reset().unwrap();
    configure(&mut reused, 7, 5, 75.0);
    reused.set_real(&[vr("damage")], &[0.3]).unwrap();
    crossing(&mut reused);
    assert_eq!(reused.model().caches.borrow().pre_runs.runs(), 2);
    reused.reset().unwrap();
    configure(&mut reused, 11, 5, 60.0); // another SNR: the same var(D)
    crossing(&mut reused);
    assert_eq!(reused.model().caches.borrow().pre_runs.runs(), 2);
}

#[test]
fn a_drawn_track_is_part_of_the_physics() {
    // The track is drawn from the seed (track = -1): seeds that draw different tracks are
    // different physics, each pre-run once; the result equals a fresh instance's.
    let mut reused = instance();
    let mut tracks = std::collections::BTreeSet::new();
    for (n, seed) in (1..=12).enumerate() {
        if n > 0 {
            reused.reset().unwrap();
        }
        configure(&mut reused, seed, -1, 75.0);
        let got = crossing(&mut reused);
        tracks.insert(reused.model().simulation.as_ref().unwrap().track().unwrap());
        assert_eq!(
            reused.model().caches.borrow().pre_runs.runs(),
            tracks.len() as u64
        );
        if n % 4 == 0 {
            let mut fresh = instance();
            configure(&mut fresh, seed, -1, 75.0);
            assert_eq!(got, crossing(&mut fresh), "seed {seed}");
        }
    }
    assert!(tracks.len() > 1, "{tracks:?}");
}

#[test]
fn absurd_snr_and_unbounded_pre_runs_are_refused_at_initialization() {
    let exit_error = |setup: &dyn Fn(&mut Instance<TsdBridge>)| -> String {
        let mut inst = instance();
        setup(&mut inst);
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap_err().message
    };
    // The fuzzer's snr = 4e-323 passes fmi2SetReal (declared (0, 300]) and is refused here.
    for snr in [4e-323, 0.5, f64::MIN_POSITIVE] {
        let e = exit_error(&|inst| inst.set_real(&[vr("snr")], &[snr]).unwrap());
        assert!(
            e.starts_with("snr = ") && e.contains("must be in [1, 300]"),
            "{e}"
        );
    }
    // 1e4 m at 1 m/s: 10 024 000 steps of pre-run.
    let e = exit_error(&|inst| {
        inst.set_real(
            &[vr("snr"), vr("approach_length"), vr("speed")],
            &[75.0, 1e4, 1.0],
        )
        .unwrap()
    });
    assert!(
        e.starts_with("snr = 75")
            && e.contains("10024000 steps")
            && e.contains(&format!("at most {MAX_PRE_RUN_STEPS}"))
            && e.contains("approach_length")
            && e.contains("dt"),
        "{e}"
    );
    // The same crossing with noise_std needs no pre-run.
    let mut inst = instance();
    inst.set_real(
        &[vr("noise_std"), vr("approach_length"), vr("speed")],
        &[1e-6, 1e4, 1.0],
    )
    .unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
}

#[test]
fn a_deserialized_state_of_a_physics_run_before_does_not_pre_run_again() {
    // A state taken half-way through an SNR crossing, serialized; the instance then runs
    // another physics; the state deserialized and restored continues bit for bit as the
    // uninterrupted crossing, without a third pre-run.
    let mut inst = instance();
    configure(&mut inst, 7, 5, 75.0);
    let whole = crossing(&mut inst);
    inst.reset().unwrap();
    configure(&mut inst, 7, 5, 75.0);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let half = whole.len() / 2;
    for k in 0..half {
        inst.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let bytes = fmi2::state::encode::<TsdBridge>(&inst.snapshot());
    inst.reset().unwrap();
    configure(&mut inst, 7, 5, 75.0);
    inst.set_real(&[vr("damage")], &[0.3]).unwrap();
    crossing(&mut inst);
    assert_eq!(inst.model().caches.borrow().pre_runs.runs(), 2);
    let state = inst.deserialize(&bytes).unwrap();
    inst.restore(state);
    assert_eq!(inst.model().caches.borrow().pre_runs.runs(), 2);
    let ints: Vec<u32> = fmu::fmi::FRAME_CHANNELS.iter().map(|n| vr(n)).collect();
    for (k, expected) in whole.iter().enumerate().skip(half + 1) {
        inst.do_step((k - 1) as f64 * 1e-3, 1e-3).unwrap();
        let mut i = vec![0; ints.len()];
        inst.get_integer(&ints, &mut i).unwrap();
        assert_eq!(i, expected.0, "sample {k}");
    }
    // A fresh instance has no cache: its deserialization pre-runs once.
    let mut fresh = instance();
    let state = fresh.deserialize(&bytes).unwrap();
    fresh.restore(state);
    assert_eq!(fresh.model().caches.borrow().pre_runs.runs(), 1);
}
