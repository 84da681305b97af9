//! Noiseless crossings simulated once, their noise added by the model's code: the traces are
//! those of the crossings simulated with their noise, bit for bit (in-process; the FMU path is
//! checked by the studies' byte-identical outputs), and each distinct physics is simulated once.

use firmware_core::Output;
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::clean::CleanCrossings;
use harness_core::engine::{RecordedOutputs, Runner};
use harness_core::processing::{
    process_crossing, process_crossing_both_layouts, process_crossing_both_layouts_clean,
    process_crossing_clean, Trace,
};

/// `a` simulated with its noise (every filter channel), `b` from the cache (the campaigns'
/// channels, `processing::CAMPAIGN_CHANNELS`: the Q31 filter only, the f32 outputs 0): the
/// same frames, hence the same outputs but for the f32 filter.
fn same(a: &Trace, b: &Trace) {
    let a = &Trace {
        firmware: a
            .firmware
            .iter()
            .map(|o| Output {
                filtered_float_m: [0.0; 3],
                ..*o
            })
            .collect(),
        ..a.clone()
    };
    assert!(b.firmware.iter().all(|o| o.filtered_float_m == [0.0; 3]));
    assert_eq!(a.params, b.params);
    assert_eq!(a.x_front.len(), b.x_front.len());
    assert!(a
        .x_front
        .iter()
        .zip(&b.x_front)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    // By their Debug text (f64s round-trip; NaN, if any, prints alike).
    assert!(
        format!("{:?}", a.firmware) == format!("{:?}", b.firmware),
        "firmware outputs differ"
    );
}

fn short(seed: u64, noise: Noise, damage: f64, sensors: SensorLayout) -> Params {
    Params {
        approach_length: 5.0,
        seed,
        noise,
        damage,
        sensors,
        ..Params::default()
    }
}

#[test]
fn noisy_crossings_from_one_noiseless_crossing_are_bit_identical() {
    let mut runner = Runner::InProcess;
    let clean = CleanCrossings::default();
    let noises = [
        Noise::SnrDb(75.0),
        Noise::SnrDb(40.0),
        Noise::Std(5e-6),
        Noise::Std(1e-4),
        Noise::None,
    ];
    let mut tracks = std::collections::BTreeSet::new();
    let seeds = [3u64, 4, 5, 6, 7, 8];
    for &seed in &seeds {
        for noise in noises {
            let p = short(seed, noise, 0.2, SensorLayout::Five);
            tracks.insert(p.iso_track().unwrap());
            let (five, three) =
                process_crossing_both_layouts(&mut runner, &p, RecordedOutputs::Firmware).unwrap();
            let (five_c, three_c) =
                process_crossing_both_layouts_clean(&mut runner, &clean, &p).unwrap();
            same(&five, &five_c);
            same(&three, &three_c);
            let p3 = Params {
                sensors: SensorLayout::Three,
                ..p.clone()
            };
            let t3 = process_crossing(&mut runner, &p3, RecordedOutputs::Firmware).unwrap();
            same(
                &t3,
                &process_crossing_clean(&mut runner, &clean, &p3).unwrap(),
            );
        }
    }
    // One noiseless crossing per (track, layout) for 60 crossings.
    let (simulated, served) = clean.counts();
    assert_eq!(served, (seeds.len() * noises.len() * 2) as u64);
    assert_eq!(simulated, 2 * tracks.len() as u64, "{tracks:?}");
    assert!(
        tracks.len() < seeds.len(),
        "some seeds share a track: {tracks:?}"
    );
    // ~ 60 bytes a sample.
    let samples = short(3, Noise::None, 0.0, SensorLayout::Five).steps() + 1;
    assert_eq!(clean.bytes(), simulated as usize * samples * 60);
}

#[test]
fn the_cache_is_bounded_and_an_evicted_physics_is_simulated_again() {
    let mut runner = Runner::InProcess;
    let samples = short(3, Noise::None, 0.0, SensorLayout::Five).steps() + 1;
    // Room for one crossing only.
    let clean = CleanCrossings::new(samples * 60);
    let a = short(3, Noise::SnrDb(75.0), 0.1, SensorLayout::Five);
    let b = short(3, Noise::SnrDb(75.0), 0.3, SensorLayout::Five);
    for p in [&a, &a, &b, &a] {
        let want = process_crossing(&mut runner, p, RecordedOutputs::Firmware).unwrap();
        same(
            &want,
            &process_crossing_clean(&mut runner, &clean, p).unwrap(),
        );
        assert!(clean.bytes() <= samples * 60);
    }
    assert_eq!(clean.counts(), (3, 4));
}
