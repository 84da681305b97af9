//! Road generation: ISO 8608 PSD level, carpet coherence, tyre patch, CSV profiles.

use fmu::model::road::carpet::{coherence, CarpetSpec};
use fmu::model::road::iso8608::{psd, ROAD_DX};
use fmu::model::{ModelError, Params, RoadClass, RoadKind, Simulation};
use rustfft::{num_complex::Complex64, FftPlanner};
use std::path::PathBuf;

fn spectrum(h: &[f64]) -> Vec<Complex64> {
    let mut buf: Vec<Complex64> = h.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    FftPlanner::new()
        .plan_fft_forward(h.len())
        .process(&mut buf);
    buf
}

#[test]
fn generated_psd_lies_in_the_class_band_from_0_02_to_2_cycles_per_m() {
    for class in [
        RoadClass::Paper,
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::E,
    ] {
        let spec = CarpetSpec {
            gd_n0: class.gd_n0(),
            tracks: 11,
            spacing: 0.1,
            seed: 42,
            samples: 8192,
        };
        let tracks = spec.generate(&(0..11).collect::<Vec<_>>());
        let n = spec.samples;
        let dn = 1.0 / (n as f64 * ROAD_DX);
        let (lo, hi) = class.gd_band();
        for track in &tracks {
            let x = spectrum(track);
            // Octave bands 0.02-0.04, ..., 1.28-2.56 (cut at 2): mean periodogram / ISO shape.
            let mut f0: f64 = 0.02;
            while f0 < 2.0 {
                let f1 = (2.0 * f0).min(2.0);
                let bins: Vec<usize> = (1..n / 2)
                    .filter(|&k| (k as f64 * dn) >= f0 && (k as f64 * dn) < f1)
                    .collect();
                let level: f64 = bins
                    .iter()
                    .map(|&k| {
                        let g = 2.0 * x[k].norm_sqr() / (n as f64 * n as f64 * dn);
                        g / psd(1.0, k as f64 * dn) // = estimated Gd(n0)
                    })
                    .sum::<f64>()
                    / bins.len() as f64;
                assert!(
                    level > lo && level < hi,
                    "{class:?} band {f0}-{f1}: Gd(n0) estimate {level} outside ({lo}, {hi})"
                );
                // And close to the requested level (random amplitudes of correlated tracks).
                assert!(
                    (level / class.gd_n0()).ln().abs() < 0.6,
                    "{class:?} {f0}: {level}"
                );
                f0 = f1;
            }
        }
    }
}

#[test]
fn neighbouring_carpet_tracks_have_the_isotropic_coherence() {
    let spec = CarpetSpec {
        gd_n0: 8e-6,
        tracks: 11,
        spacing: 0.1,
        seed: 3,
        samples: 16384,
    };
    let tracks = spec.generate(&(0..11).collect::<Vec<_>>());
    let x: Vec<Vec<Complex64>> = tracks.iter().map(|t| spectrum(t)).collect();
    let n = spec.samples;
    let dn = 1.0 / (n as f64 * ROAD_DX);
    for separation in [1usize, 3] {
        let b = separation as f64 * spec.spacing;
        for (f0, f1) in [(0.3, 0.6), (0.6, 1.2), (1.2, 2.4), (2.4, 4.8)] {
            let (mut cross, mut pa, mut pb, mut model, mut weight) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for k in (1..n / 2).filter(|&k| (k as f64 * dn) >= f0 && (k as f64 * dn) < f1) {
                let w = psd(1.0, k as f64 * dn);
                for j in 0..11 - separation {
                    let (a, c) = (x[j][k], x[j + separation][k]);
                    cross += (a * c.conj()).re;
                    pa += a.norm_sqr();
                    pb += c.norm_sqr();
                }
                model += w * coherence(2.0 * std::f64::consts::PI * k as f64 * dn * b);
                weight += w;
            }
            let measured = cross / (pa * pb).sqrt();
            let expected = model / weight;
            assert!(
                (measured - expected).abs() < 0.04,
                "B = {b} m, {f0}-{f1} cycle/m: coherence {measured:.4} vs model {expected:.4}"
            );
        }
    }
}

#[test]
fn tyre_patch_attenuates_short_wavelengths_like_a_moving_average() {
    let base = Params {
        track: Some(5),
        tyre_patch: 0.0,
        ..Params::default()
    };
    let raw = Simulation::new(base.clone()).unwrap();
    let filtered = Simulation::new(Params {
        tyre_patch: 0.24,
        ..base
    })
    .unwrap();
    // Exact moving average of the linear interpolant, evaluated at a few sample points.
    let a = 0.12;
    let x0 = fmu::model::road::planned_range(raw.params()).0;
    for i in 0..20 {
        let x = x0 + (400 + 61 * i) as f64 * ROAD_DX; // the profile's own sample points
        let m = 2000;
        let avg: f64 = (0..m)
            .map(|s| raw.road_height_at(x - a + (s as f64 + 0.5) * 2.0 * a / m as f64))
            .sum::<f64>()
            / m as f64;
        let got = filtered.road_height_at(x);
        assert!((got - avg).abs() < 1e-9, "x = {x}: {got} vs {avg}");
    }
    let rms = |s: &Simulation| -> f64 {
        let v: Vec<f64> = (0..4000)
            .map(|i| s.road_height_at(-90.0 + i as f64 * 0.025))
            .collect();
        let d: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
        (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt()
    };
    assert!(rms(&filtered) < 0.8 * rms(&raw));
}

fn write_temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tsd-model-road-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn csv_profile_is_used_as_given() {
    let mut text = String::from("# measured\nx,elevation,elevation2\n");
    for i in 0..=1000 {
        let x = -120.0 + i as f64 * 0.2;
        text.push_str(&format!("{x},{},{}\n", 1e-3 * (0.5 * x).sin(), -2e-3));
    }
    let path = write_temp("ok.csv", &text);
    let p = Params {
        road: RoadKind::File(path),
        tyre_patch: 0.0,
        track: Some(0),
        ..Params::default()
    };
    let sim = Simulation::new(p.clone()).unwrap();
    assert_eq!(
        sim.road_height_at(-120.0 + 37.0 * 0.2),
        1e-3 * (0.5 * (-120.0 + 37.0 * 0.2f64)).sin()
    );
    let mid = 0.5 * (sim.road_height_at(10.0) + sim.road_height_at(10.2));
    assert!((sim.road_height_at(10.1) - mid).abs() < 1e-15);
    // Beyond the ends: constant.
    assert_eq!(sim.road_height_at(500.0), sim.road_height_at(80.0));
    let second = Simulation::new(Params {
        track: Some(1),
        ..p.clone()
    })
    .unwrap();
    assert_eq!(second.road_height_at(3.0), -2e-3);
    let err = Simulation::new(Params {
        track: Some(2),
        ..p
    })
    .unwrap_err();
    assert!(
        matches!(err, ModelError::Param(ref e) if e.name == "track"),
        "{err}"
    );
}

#[test]
fn malformed_csv_names_file_line_and_problem() {
    let cases = [
        ("x,elevation\n0,0\n1,abc\n", 3, "not a number"),
        ("0,0\n1\n", 2, "at least 2 columns"),
        ("0,0,0\n1,0\n", 2, "expected 3 columns"),
        ("0,0\n2,0\n1,0\n", 3, "greater than the previous"),
        ("0,0\n1,inf\n", 2, "not finite"),
        ("# nothing\n0,1\n", 0, "at least 2 samples"),
    ];
    for (i, (text, line, what)) in cases.iter().enumerate() {
        let path = write_temp(&format!("bad{i}.csv"), text);
        let err = Simulation::new(Params {
            road: RoadKind::File(path.clone()),
            ..Params::default()
        })
        .unwrap_err();
        match &err {
            ModelError::RoadFile {
                path: p,
                line: l,
                message,
            } => {
                assert_eq!(p, &path);
                assert_eq!(l, line, "{err}");
                assert!(message.contains(what), "{err}");
            }
            other => panic!("case {i}: {other}"),
        }
        let shown = err.to_string();
        assert!(
            shown.contains(path.to_str().unwrap()) && !shown.contains('\n'),
            "{shown}"
        );
    }
    let missing = Simulation::new(Params {
        road: RoadKind::File("/nonexistent/road.csv".into()),
        ..Params::default()
    })
    .unwrap_err();
    assert!(
        matches!(missing, ModelError::RoadFile { line: 0, .. }),
        "{missing}"
    );
}

#[test]
fn track_draw_follows_the_seed_and_stays_on_the_carpet() {
    use fmu::model::noise::{crossing_rng, TRACK_STREAM};
    let mut counts = [0usize; 11];
    for seed in 0..400u64 {
        let mut rng = crossing_rng(seed, TRACK_STREAM);
        let k = fmu::model::road::draw_track(&mut rng, 11, 0.1, 0.2);
        if seed < 5 {
            let sim = Simulation::new(Params {
                seed,
                road: RoadKind::Iso,
                ..Params::default()
            })
            .unwrap();
            assert_eq!(sim.track(), Some(k));
        }
        counts[k] += 1;
    }
    // sigma 0.2 m, spacing 0.1 m: P(centre) = P(|y| < 0.05) = 0.197; P(|k - 5| >= 5) ≈ 0.01.
    let centre = counts[5] as f64 / 400.0;
    assert!((centre - 0.197).abs() < 0.06, "{counts:?}");
    let symmetric =
        counts[..5].iter().sum::<usize>() as f64 / counts[6..].iter().sum::<usize>() as f64;
    assert!((symmetric - 1.0).abs() < 0.3, "{counts:?}");
}

#[test]
fn a_first_line_of_numbers_is_a_sample_not_a_header() {
    use fmu::model::road::csv::parse;
    let at = std::path::Path::new("r.csv");
    // No header: every row is a sample.
    let t = parse(at, "-1,0.5\n0,1\n").unwrap();
    assert_eq!(t.x, vec![-1.0, 0.0]);
    assert_eq!(t.tracks, vec![vec![0.5, 1.0]]);
    // A header of names (after comments and a byte-order mark) is skipped.
    let t = parse(
        at,
        "\u{feff}# measured\nx_m,left_m,right_m\n-1,0.5,0\n0,1,0\n",
    )
    .unwrap();
    assert_eq!((t.x.len(), t.tracks.len()), (2, 2));
    // A first line mixing a name and numbers is neither: refused, not dropped.
    let e = parse(at, "x,0.5\n0,1\n1,1\n").unwrap_err().to_string();
    assert!(
        e.contains("line 1") && e.contains("'x' is not a number"),
        "{e}"
    );
}

#[test]
fn a_road_file_shorter_than_the_crossing_is_refused_with_both_ranges() {
    // Default crossing: rear wheel at -104 m at t = 0, front sensor at +24 m at the end, the
    // 0.24 m tyre patch reads 0.12 m further on both sides.
    let p = Params::default();
    let (lo, hi) = fmu::model::road::needed_range(&p);
    assert!(
        (lo - -104.12).abs() < 1e-9 && (hi - 24.12).abs() < 1e-9,
        "{lo} {hi}"
    );
    let file = |from: f64, to: f64, name: &str| {
        let mut text = String::from("x,elevation\n");
        let n = ((to - from) / 0.5).round() as usize;
        for i in 0..=n {
            text.push_str(&format!("{},0\n", from + (to - from) * i as f64 / n as f64));
        }
        write_temp(name, &text)
    };
    for (from, to) in [(-50.0, 80.0), (-120.0, 20.0)] {
        let path = file(from, to, "short.csv");
        let e = Simulation::new(Params {
            road: RoadKind::File(path.clone()),
            ..p.clone()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains(path.to_str().unwrap()), "{e}");
        assert!(
            e.contains(&format!("covers x = {from} .. {to} m"))
                && e.contains("needs x = -104.12 .. 24.12 m"),
            "{e}"
        );
        assert!(!e.contains('\n'), "{e}");
    }
    let path = file(-104.5, 25.0, "long_enough.csv");
    Simulation::new(Params {
        road: RoadKind::File(path),
        ..p
    })
    .unwrap();
}
