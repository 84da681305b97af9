//! Survey-like recordings judged by `tsd compare`'s core: odometers off by metres and tenths
//! of a per mille, baselines at several speeds, braking, another road, a route of two bridges.
//! Every crossing is the in-process model (the test oracle of the FMU) with SNR 75 dB noise,
//! its own seed (track and noise) and, unless a test says otherwise, the default wander of the
//! wheel path (0.2 m standard deviation).

use firmware_core::{FilterVariant, Indicator};
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::engine::{Engine, RecordedOutputs, SpeedProfile};
use harness_core::recording::baselines::IndicatorVerdict;
use harness_core::recording::capture::{capture, Capture, Keep};
use harness_core::recording::compare::{self, BridgeVerdict, CrossingVerdict};
use harness_core::recording::process::FirmwareOptions;
use harness_core::recording::route::Bridge;
use harness_core::recording::Recording;
use rayon::prelude::*;

/// The paper's bridge and 5-sensor TSD at `speed`, `approach` m of road before the bridge and
/// `after` m after the rear axle leaves it.
fn params(damage: f64, seed: u64, speed: f64, approach: f64, after: f64) -> Params {
    Params {
        damage,
        seed,
        speed,
        sensors: SensorLayout::Five,
        noise: Noise::SnrDb(75.0),
        approach_length: approach,
        extra_time: after / speed,
        ..Params::default()
    }
}

/// A crossing's recording with the odometer `offset + scale · travel`.
fn recording(
    name: &str,
    p: &Params,
    profile: Option<SpeedProfile>,
    offset: f64,
    scale: f64,
) -> Recording {
    let mut samples = Vec::new();
    let mut runner = Engine::InProcess.runner("t").unwrap();
    match profile {
        None => runner.run(p, RecordedOutputs::All, &mut |o| samples.push(*o)),
        Some(prof) => runner.run_profile(p, &prof, RecordedOutputs::All, &mut |o| samples.push(*o)),
    }
    .unwrap();
    let mut rec = Recording::of_samples(name, &samples);
    for d in &mut rec.distance_m {
        *d = offset + scale * *d;
    }
    rec
}

fn bridge(p: &Params) -> Bridge {
    Bridge {
        name: "b".into(),
        start_m: harness_core::recording::bridge_start_m(p),
        length_m: p.span,
    }
}

fn captured(rec: &Recording, bridges: &[Bridge]) -> Capture {
    capture(
        &rec.info(),
        rec.samples(),
        &FirmwareOptions::with_spacing(1.0),
        bridges,
        FilterVariant::Q31,
    )
    .unwrap()
}

fn at(v: &CrossingVerdict, i: Indicator) -> &IndicatorVerdict {
    v.indicators.iter().find(|x| x.indicator == i).unwrap()
}

/// The bridge start errors (m) of every aligned recording but the reference, and the sources
/// of those not aligned.
fn start_errors(v: &BridgeVerdict, truth: &[f64]) -> (Vec<f64>, Vec<String>) {
    let (mut errors, mut not) = (Vec::new(), Vec::new());
    let on = v
        .baselines
        .iter()
        .skip(1)
        .chain(v.crossings.iter().map(|c| &c.on_bridge));
    for (o, t) in on.zip(truth) {
        match &o.alignment {
            Some(a) => errors.push(a.bridge_start_m - t),
            None => not.push(o.source.clone()),
        }
    }
    (errors, not)
}

#[test]
fn odometer_offsets_and_scales_are_recovered_to_a_centimetre() {
    // Offsets up to ±5 m, scales up to ±0.1 %, speeds 19-21 m/s, 100 m of road before the
    // bridge and 90 m after it. On the reference's wheel path (no wander) every bridge start is
    // found to 1 mm; with the default 0.2 m wander those aligned are within 1 cm.
    let cases = [
        (0.0, 1.0),
        (5.0, 1.001),
        (-5.0, 0.999),
        (2.3, 1.0004),
        (-0.05, 1.0),
        (3.7, 0.9991),
        (-4.2, 1.00085),
    ];
    for (wander, tolerance) in [(0.0, 1e-3), (0.2, 1e-2)] {
        let with = |p: Params| Params {
            track_sigma: wander,
            ..p
        };
        let p = with(params(0.0, 1, 20.0, 100.0, 90.0));
        let b = [bridge(&p)];
        let mut all: Vec<Capture> = cases
            .par_iter()
            .enumerate()
            .map(|(k, &(offset, scale))| {
                let q = with(params(
                    0.0,
                    10 + k as u64,
                    19.0 + 0.3 * k as f64,
                    100.0,
                    90.0,
                ));
                captured(
                    &recording(&format!("r{k}.csv"), &q, None, offset, scale),
                    &b,
                )
            })
            .collect();
        all.insert(0, captured(&recording("ref.csv", &p, None, 0.0, 1.0), &b));
        let crossing = [all.pop().unwrap()];
        let v = compare::compare(None, &all, &crossing, &b).unwrap();
        let truth: Vec<f64> = cases.iter().map(|(o, s)| o + s * b[0].start_m).collect();
        let (errors, not) = start_errors(&v[0], &truth);
        eprintln!(
            "wander {wander} m: bridge start errors, mm: {:?}; not aligned: {not:?}",
            errors
                .iter()
                .map(|e| (e * 1e4).round() / 10.0)
                .collect::<Vec<_>>()
        );
        assert!(errors.iter().all(|e| e.abs() < tolerance), "{errors:?}");
        if wander == 0.0 {
            assert!(not.is_empty(), "{not:?}");
            for (o, (_, s)) in v[0].baselines.iter().skip(1).zip(&cases) {
                let a = o.alignment.as_ref().unwrap();
                // From the sensors' own lag (self-calibrated), to 2e-4.
                assert!((a.odometer_scale - s).abs() < 2e-4, "{a:?}");
                assert!(a.correlation > 0.9, "{a:?}");
            }
        } else {
            // Those far from the reference's wheel path are aligned through a baseline.
            assert!(not.is_empty(), "{not:?}");
        }
    }
}

#[test]
fn another_road_or_a_reversed_run_is_not_judged() {
    let p = params(0.0, 1, 20.0, 100.0, 90.0);
    let b = [bridge(&p)];
    let base: Vec<Capture> = (0..3u64)
        .map(|k| {
            let q = Params {
                track: Some(5),
                ..params(0.0, 1 + k, 20.0, 100.0, 90.0)
            };
            captured(&recording(&format!("h{k}.csv"), &q, None, 0.0, 1.0), &b)
        })
        .collect();
    let other = Params {
        road_seed: 77,
        ..params(0.3, 9, 20.0, 100.0, 90.0)
    };
    let other = captured(&recording("other.csv", &other, None, 0.0, 1.0), &b);
    // The same road driven the other way: the readings reversed against distance.
    let mut reversed = recording(
        "reversed.csv",
        &params(0.0, 4, 20.0, 100.0, 90.0),
        None,
        0.0,
        1.0,
    );
    let end = *reversed.distance_m.last().unwrap();
    let distance: Vec<f64> = reversed
        .distance_m
        .iter()
        .rev()
        .map(|d| end - d + 1.3)
        .collect();
    reversed.distance_m = distance;
    reversed.h_m.reverse();
    let reversed = captured(&reversed, &b);
    let v = compare::compare(None, &base, &[other, reversed], &b).unwrap();
    for c in &v[0].crossings {
        let why = c.not_judged.as_deref().unwrap();
        assert!(
            why.starts_with("not aligned") && why.contains("below the floor"),
            "{why}"
        );
        assert!(c.verdict.is_none() && c.indicators.is_empty());
        assert_eq!(c.on_bridge.alignment, None);
    }
}

/// `trials` disjoint groups of n baselines and one healthy crossing, speeds uniform over
/// 20 ± 1 m/s, odometers off by up to ±2 m: (flags per indicator, flags by the verdict,
/// the expected count Σ 1/k_i over the judged crossings and its variance, k_i the curves that
/// competed: n − 1 of the n + 1, fewer where a baseline was not aligned).
fn healthy_flags(n: usize, trials: usize, seed0: u64) -> ([usize; 3], usize, f64, f64) {
    let results: Vec<Option<(Vec<bool>, bool, usize)>> = (0..trials)
        .into_par_iter()
        .map(|t| {
            let seed = seed0 + ((n + 1) * t) as u64;
            let mut rng = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15);
            let mut uniform = || {
                rng ^= rng << 13;
                rng ^= rng >> 7;
                rng ^= rng << 17;
                (rng >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut group = Vec::new();
            let mut b = Vec::new();
            for j in 0..=n {
                let speed = 19.0 + 2.0 * uniform();
                let offset = if j == 0 { 0.0 } else { 4.0 * uniform() - 2.0 };
                let p = params(0.0, seed + j as u64, speed, 45.0, 10.0);
                if j == 0 {
                    b = vec![bridge(&p)];
                }
                group.push(captured(
                    &recording(&format!("g{t}-{j}.csv"), &p, None, offset, 1.0),
                    &b,
                ));
            }
            let crossing = [group.pop().unwrap()];
            let v = compare::compare(None, &group, &crossing, &b).ok()?;
            let c = &v[0].crossings[0];
            c.verdict.map(|verdict| {
                (
                    c.indicators
                        .iter()
                        .map(|i| i.rms_m > i.threshold_m.unwrap())
                        .collect(),
                    verdict.damage_detected,
                    c.indicators[0].competing.iter().filter(|&&x| x).count(),
                )
            })
        })
        .collect();
    let (mut per, mut verdicts, mut mean, mut var) = ([0usize; 3], 0, 0.0, 0.0);
    for (flags, verdict, used) in results.into_iter().flatten() {
        for (p, f) in per.iter_mut().zip(flags) {
            *p += f as usize;
        }
        verdicts += verdict as usize;
        let q = 1.0 / used as f64;
        mean += q;
        var += q * (1.0 - q);
    }
    (per, verdicts, mean, var)
}

#[test]
fn healthy_crossings_at_any_speed_are_flagged_at_one_over_n_plus_one() {
    for (n, trials) in [(4usize, 200usize), (9, 200)] {
        let (per, verdicts, mean, var) = healthy_flags(n, trials, 10_000 * n as u64);
        let bound = 3.5 * var.sqrt();
        eprintln!(
            "n = {n}, {trials} trials: flagged per indicator {per:?} (curvature, without pitch, \
             kurtosis), by the verdict {verdicts}; expected {mean:.1} ± {:.1} each",
            var.sqrt()
        );
        for f in per.iter().chain([&verdicts]) {
            assert!(
                (*f as f64 - mean).abs() < bound,
                "n = {n}: {per:?} {verdicts}: {mean:.1} ± {bound:.1}"
            );
        }
    }
}

#[test]
fn the_30_percent_crack_is_found_against_baselines_at_several_speeds() {
    // Nine healthy baselines at 19.0 to 21.0 m/s with odometer offsets and scale errors; the
    // crossings at 19.6 and 20.5 m/s.
    let speeds = [19.0, 19.25, 19.5, 19.75, 20.0, 20.25, 20.5, 20.75, 21.0];
    let p = params(0.0, 1, 20.0, 100.0, 30.0);
    let b = [bridge(&p)];
    let mut base: Vec<Capture> = speeds
        .par_iter()
        .enumerate()
        .map(|(k, &v)| {
            let q = params(0.0, 300 + k as u64, v, 100.0, 30.0);
            let (o, s) = (
                if k == 0 {
                    0.0
                } else {
                    3.0 * (k as f64 * 1.7).sin()
                },
                1.0 + 8e-4 * (k as f64).cos(),
            );
            captured(
                &recording(
                    &format!("h{k}.csv"),
                    &q,
                    None,
                    o,
                    if k == 0 { 1.0 } else { s },
                ),
                &b,
            )
        })
        .collect();
    // The reference on the lane's centre line.
    base[0] = captured(
        &recording(
            "h0.csv",
            &Params {
                track: Some(5),
                ..params(0.0, 300, 19.0, 100.0, 30.0)
            },
            None,
            0.0,
            1.0,
        ),
        &b,
    );
    let crossings: Vec<Capture> = [(0.3, 19.6, 1.2), (0.0, 20.5, -2.5), (0.3, 20.5, 4.0)]
        .par_iter()
        .enumerate()
        .map(|(k, &(d, v, o))| {
            let q = params(d, 400 + k as u64, v, 100.0, 30.0);
            captured(
                &recording(&format!("c{k}-{d}.csv"), &q, None, o, 0.9995),
                &b,
            )
        })
        .collect();
    let v = compare::compare(None, &base, &crossings, &b).unwrap();
    for o in &v[0].baselines {
        eprintln!("{}: {:?} {:?}", o.source, o.alignment, o.not_aligned);
    }
    for c in &v[0].crossings {
        eprintln!("{}: {:?} {:?}", c.on_bridge.source, c.verdict, c.not_judged);
        eprintln!(
            "  kurtosis scores {:?}",
            at(c, Indicator::Kurtosis)
                .scores_m
                .iter()
                .map(|s| (s * 1e7).round() / 10.0)
                .collect::<Vec<_>>()
        );
        for i in &c.indicators {
            eprintln!(
                "  {}: rms {:.3} um threshold {:.3} um peak {:.2} m",
                i.indicator.name(),
                i.rms_m * 1e6,
                i.threshold_m.unwrap_or(f64::NAN) * 1e6,
                i.peak_position_m
            );
        }
    }
    for k in [0, 2] {
        let c = &v[0].crossings[k];
        assert_eq!(
            c.model,
            Some(harness_core::recording::baselines::Model::Linear)
        );
        assert!(c.verdict.unwrap().damage_detected, "{c:?}");
        for i in [Indicator::Kurtosis, Indicator::CurvatureNoPitch] {
            assert_eq!(
                at(c, i).damage_detected,
                Some(true),
                "{} {i:?}",
                c.on_bridge.source
            );
        }
        let peak = at(c, Indicator::Kurtosis).peak_position_m;
        assert!((peak - 13.5).abs() <= 1.5, "{peak}");
    }
    assert_eq!(
        at(&v[0].crossings[0], Indicator::Curvature).damage_detected,
        None
    );
}

#[test]
fn a_braking_crossing_is_judged_against_braking_baselines_only() {
    let p = params(0.0, 1, 20.0, 60.0, 20.0);
    let b = [bridge(&p)];
    let make = |seed: u64, braking: bool| {
        let q = Params {
            track: Some(5),
            ..params(0.0, seed, 20.0, 60.0, 20.0)
        };
        let prof = braking.then(|| SpeedProfile::over_the_bridge(&q, 20.0, 14.0));
        captured(
            &recording(
                &format!("{}{seed}.csv", if braking { "brake" } else { "const" }),
                &q,
                prof,
                0.0,
                1.0,
            ),
            &b,
        )
    };
    let constant: Vec<Capture> = (1..=4).map(|s| make(s, false)).collect();
    let braking: Vec<Capture> = (11..=14).map(|s| make(s, true)).collect();
    let crossing = [make(20, true)];
    let v = compare::compare(None, &constant, &crossing, &b).unwrap();
    let c = &v[0].crossings[0];
    let why = c.not_judged.as_deref().unwrap();
    assert!(
        why.contains("speed profile") && why.contains("matches 0 of the 4"),
        "{why}"
    );
    assert!(c.verdict.is_none() && c.indicators.iter().all(|i| i.threshold_m.is_none()));
    // From a pool of both the braking ones are used.
    let mut pool = constant.clone();
    pool.extend(braking);
    let v = compare::compare(None, &pool, &crossing, &b).unwrap();
    let c = &v[0].crossings[0];
    assert_eq!(c.baselines_used, [4, 5, 6, 7], "{:?}", c.not_judged);
    assert_eq!(c.verdict.unwrap().false_alarm_rate, 0.2);
}

#[test]
fn a_crossing_faster_than_every_baseline_is_not_judged() {
    let p = params(0.0, 1, 20.0, 60.0, 20.0);
    let b = [bridge(&p)];
    let make = |seed: u64, speed: f64| {
        let q = Params {
            track: Some(5),
            ..params(0.0, seed, speed, 60.0, 20.0)
        };
        captured(&recording(&format!("v{seed}.csv"), &q, None, 0.0, 1.0), &b)
    };
    let base: Vec<Capture> = [19.0, 19.5, 20.0, 20.5]
        .iter()
        .enumerate()
        .map(|(k, &v)| make(k as u64 + 1, v))
        .collect();
    let v = compare::compare(None, &base, &[make(9, 21.0)], &b).unwrap();
    let why = v[0].crossings[0].not_judged.as_deref().unwrap();
    assert!(
        why.contains("21.00 m/s, is not inside the baselines' 19.00-20.50 m/s"),
        "{why}"
    );
}

/// Two recordings joined into one: `b`'s time and distance continue `a`'s.
fn join(a: &Recording, b: &Recording) -> Recording {
    let mut r = a.clone();
    let (t0, d0) = (
        a.time_s[a.len() - 1] + a.period_s,
        a.distance_m[a.len() - 1] + 0.02,
    );
    r.time_s
        .extend(b.time_s.iter().map(|t| t0 + t - b.time_s[0]));
    r.distance_m
        .extend(b.distance_m.iter().map(|d| d0 + d - b.distance_m[0]));
    let q0 = a.seq[a.len() - 1] + 1;
    r.seq.extend(b.seq.iter().map(|q| q0 + q - b.seq[0]));
    r.h_m.extend_from_slice(&b.h_m);
    if let (Some(p), Some(q)) = (r.pitch_rad.as_mut(), b.pitch_rad.as_ref()) {
        p.extend_from_slice(q);
    }
    r
}

#[test]
fn a_route_of_two_bridges_gives_one_verdict_per_bridge() {
    // Each run: a crossing of a healthy bridge, then one of a bridge cracked 30 % in the
    // cracked runs, joined with time and distance continued; the odometer off by up to 3 m.
    let first = params(0.0, 1, 20.0, 60.0, 40.0);
    let len = |p: &Params| {
        recording("x", p, None, 0.0, 1.0)
            .distance_m
            .last()
            .copied()
            .unwrap()
            + 0.02
    };
    let shift = len(&first);
    let bridges = [
        Bridge {
            name: "river".into(),
            ..bridge(&first)
        },
        Bridge {
            name: "rail".into(),
            start_m: shift + bridge(&first).start_m,
            length_m: 20.0,
        },
    ];
    // Each run on its own wheel path, the same over both bridges.
    let run = |seed: u64, damage: f64, offset: f64| {
        let on = |p: Params| Params {
            track: Some(4 + (seed / 10) as usize % 3),
            ..p
        };
        let a = recording(
            "a",
            &on(params(0.0, seed, 20.0, 60.0, 40.0)),
            None,
            0.0,
            1.0,
        );
        let b = recording(
            "b",
            &on(params(damage, seed + 1, 20.0, 60.0, 40.0)),
            None,
            0.0,
            1.0,
        );
        let mut r = join(&a, &b);
        r.source = format!("run{seed}.csv");
        for d in &mut r.distance_m {
            *d += offset;
        }
        captured(&r, &bridges)
    };
    let keep = Keep::around(&bridges[1]);
    assert!(keep.hi_m - keep.lo_m < 250.0, "{keep:?}");
    let base: Vec<Capture> = [(10, 0.0), (20, 1.5), (30, -2.0), (40, 3.0), (50, -0.7)]
        .par_iter()
        .map(|&(s, o)| run(s, 0.0, o))
        .collect();
    let crossings = [run(60, 0.3, 2.2)];
    let v = compare::compare(None, &base, &crossings, &bridges).unwrap();
    assert_eq!(v.len(), 2);
    assert_eq!(
        (v[0].bridge.name.as_str(), v[1].bridge.name.as_str()),
        ("river", "rail")
    );
    for (b, cracked) in v.iter().zip([false, true]) {
        let c = &b.crossings[0];
        eprintln!(
            "{}: {:?} {:?} {:?}",
            b.bridge.name, c.verdict, c.not_judged, c.on_bridge.alignment
        );
        // Each bridge judged; the cracked one flagged by twice its threshold (the healthy
        // one is flagged with probability 1/6, so only its score is compared).
        let verdict = c.verdict.unwrap_or_else(|| panic!("{:?}", c.not_judged));
        if cracked {
            assert!(verdict.damage_detected && verdict.score > 2.0 * verdict.threshold);
            let healthy = v[0].crossings[0].verdict.unwrap();
            assert!(healthy.score < 0.5 * verdict.score, "{healthy:?}");
        }
        let a = c.on_bridge.alignment.as_ref().unwrap();
        assert!(
            (a.bridge_start_m - (b.bridge.start_m + 2.2)).abs() < 0.01,
            "{a:?}"
        );
    }
}

#[test]
fn the_pass_keeps_only_the_road_around_the_bridges() {
    // Recordings of 2 and of 16 crossings joined, one bridge in the first: the capture keeps
    // what Keep::around says, whatever the length of the file.
    let p = params(0.0, 1, 20.0, 100.0, 20.0);
    let rec = recording("r.csv", &p, None, 0.0, 1.0);
    let b = [bridge(&p)];
    let mut long = join(&rec, &rec);
    let two = captured(&long, &b);
    for _ in 0..14 {
        long = join(&long, &rec);
    }
    let sixteen = captured(&long, &b);
    assert!(long.len() >= 16 * rec.len());
    assert_eq!(
        two.bridges[0].samples.len(),
        sixteen.bridges[0].samples.len()
    );
    let keep = Keep::around(&b[0]);
    let per_m = 50.0; // 20 m/s at 1 kHz
    assert!(sixteen.bridges[0].samples.len() as f64 <= (keep.hi_m - keep.lo_m) * per_m + 1.0);
}

#[test]
fn aligned_constant_speed_baselines_give_the_numbers_of_the_fixed_odometer_rule() {
    // The README's scenario on one wheel path (`tsd simulate --in-process --snr 75 --track 5
    // --seed S --recording F`, 100 m approach): four baselines, a 30 % crack (seed 13) and a
    // healthy crossing (seed 14). The numbers the comparison gave when the odometers were
    // taken as they are (tsd compare of commit bfc451e, µm: RMS, threshold, peak m). The
    // alignment moves each curve by a fraction of a millimetre and the processors start at
    // the stretch kept around the bridge (95 m before it) instead of at the file's start: they
    // hold to 2 %.
    let one = |seed: u64, damage: f64| {
        let p = Params {
            damage,
            seed,
            track: Some(5),
            sensors: SensorLayout::Five,
            noise: Noise::SnrDb(75.0),
            ..Params::default()
        };
        recording(&format!("s{seed}.csv"), &p, None, 0.0, 1.0)
    };
    let p = Params::default();
    let b = [Bridge {
        name: "b".into(),
        start_m: p.approach_length,
        length_m: p.span,
    }];
    let base: Vec<Capture> = (1..=4).map(|s| captured(&one(s, 0.0), &b)).collect();
    let crossings = [captured(&one(13, 0.3), &b), captured(&one(14, 0.0), &b)];
    let v = compare::compare(None, &base, &crossings, &b).unwrap();
    let today: [[(f64, f64, f64); 3]; 2] = [
        [
            (95.9603, 24.1206, 17.78),
            (59.9931, 15.1207, 18.10),
            (6.1536, 1.7444, 13.18),
        ],
        [
            (0.3974, 0.5058, 10.74),
            (0.3947, 0.5470, 10.74),
            (0.7380, 0.7303, 5.48),
        ],
    ];
    for (c, t) in v[0].crossings.iter().zip(today) {
        assert_eq!(
            c.model,
            Some(harness_core::recording::baselines::Model::Mean)
        );
        assert_eq!(c.false_alarm_rate(), Some(0.2));
        for (i, (rms, threshold, peak)) in c.indicators.iter().zip(t) {
            let close = |a: f64, b: f64| (a * 1e6 - b).abs() <= 0.02 * b;
            assert!(
                close(i.rms_m, rms),
                "{}: {:?} rms {}",
                c.on_bridge.source,
                i.indicator,
                i.rms_m
            );
            assert!(
                close(i.threshold_m.unwrap(), threshold),
                "{:?} {:?}",
                i.indicator,
                i.threshold_m
            );
            assert!(
                (i.peak_position_m - peak).abs() < 0.1,
                "{:?} {}",
                i.indicator,
                i.peak_position_m
            );
        }
    }
}
