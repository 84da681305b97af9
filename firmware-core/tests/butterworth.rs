//! Butterworth design (analytic response, scipy reference), the committed table, and both
//! arithmetic variants against the f64 design.
use firmware_core::butterworth::{coefficients, design, FixedCascadeState, FloatCascadeState};
use firmware_core::synthetic::Scenario;
use firmware_core::{Config, Indicator, Processor};

fn sos() -> Vec<design::Section64> {
    design::lowpass(
        coefficients::ORDER,
        coefficients::CUTOFF_HZ,
        coefficients::SAMPLE_RATE_HZ,
    )
    .unwrap()
}

#[test]
fn committed_table_is_the_generator_output() {
    let emitted = design::emit_table(
        coefficients::ORDER,
        coefficients::CUTOFF_HZ,
        coefficients::SAMPLE_RATE_HZ,
    )
    .unwrap();
    let committed = include_str!("../src/butterworth/coefficients.rs");
    assert!(
        emitted == committed,
        "coefficients.rs is stale: run `cargo xtask coeffs`"
    );
}

#[test]
fn design_has_the_analytic_butterworth_response() {
    // Bilinear-transformed Butterworth: |H|^2 = 1 / (1 + (tan(w/2) / tan(wc/2))^(2N)).
    let s = sos();
    assert_eq!(s.len(), 5);
    let (n, fc, fs) = (9, 20.0, 1000.0);
    for f in [
        0.0, 1.0, 5.0, 10.0, 19.0, 20.0, 21.0, 30.0, 50.0, 100.0, 250.0,
    ] {
        let r = (std::f64::consts::PI * f / fs).tan() / (std::f64::consts::PI * fc / fs).tan();
        let want = 1.0 / (1.0 + r.powi(2 * n)).sqrt();
        let got = design::gain(&s, f, fs);
        assert!(
            (got - want).abs() < 1e-12 * want.max(1e-6),
            "f = {f}: {got} vs {want}"
        );
    }
    for sec in &s {
        let dc = (sec.b[0] + sec.b[1] + sec.b[2]) / (1.0 - sec.a[0] - sec.a[1]);
        assert!((dc - 1.0).abs() < 1e-14, "section DC gain {dc}");
    }
    // docs/facts.md: pole radii 0.8816 ... 0.9785, ascending (scipy order).
    let radii: Vec<f64> = s.iter().map(design::pole_radius).collect();
    assert!(
        (radii[0] - 0.8816).abs() < 1e-4 && (radii[4] - 0.9785).abs() < 1e-4,
        "{radii:?}"
    );
    assert!(radii.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn group_delay_matches_the_butterworth_formula() {
    // DC group delay of an order-n analog Butterworth: sum over poles of -Re(1/p) =
    // 1 / (wc sin(pi / 2n)); the bilinear transform keeps it at DC (prewarped wc).
    let (n, fc, fs) = (
        coefficients::ORDER as f64,
        coefficients::CUTOFF_HZ,
        coefficients::SAMPLE_RATE_HZ,
    );
    let wc = 2.0 * fs * (std::f64::consts::PI * fc / fs).tan();
    let expected = fs / (wc * (std::f64::consts::PI / (2.0 * n)).sin());
    let measured = firmware_core::butterworth::group_delay_samples();
    assert!(
        (measured / expected - 1.0).abs() < 1e-4,
        "{measured} vs {expected}"
    );
}

#[test]
fn quantised_sections_have_dc_gain_exactly_one() {
    for c in coefficients::SECTIONS_FIXED {
        let sum_b: i64 = c.b.iter().map(|v| v.to_bits() as i64).sum();
        let sum_a: i64 = c.a.iter().map(|v| v.to_bits() as i64).sum();
        assert_eq!(sum_b, (1i64 << 30) - sum_a);
    }
}

#[test]
fn design_matches_scipy() {
    // tests/golden/butter_9_20_1000_scipy.txt: scipy.signal.butter(9, 20, fs=1000,
    // output='sos') rows (b0 b1 b2 a0 a1 a2, scipy signs), then sosfilt of a unit impulse.
    let text = include_str!("../../tests/golden/butter_9_20_1000_scipy.txt");
    let mut rows = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let ours = sos();
    let mut total_gain = 1.0;
    for sec in &ours {
        let v: Vec<f64> = rows
            .next()
            .unwrap()
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect();
        // Same poles: our CMSIS a = -scipy a.
        assert!(
            (sec.a[0] + v[4]).abs() < 1e-12 && (sec.a[1] + v[5]).abs() < 1e-12,
            "{sec:?} vs {v:?}"
        );
        // scipy pairs the single zero with the last section and carries the whole gain in the
        // first; compare zeros and gain through the impulse response below.
        total_gain *= (v[0] + v[1] + v[2]) / (1.0 + v[4] + v[5]);
    }
    assert!(
        (total_gain - 1.0).abs() < 1e-9,
        "scipy's overall DC gain {total_gain}"
    );
    let impulse: Vec<f64> = rows.map(|l| l.trim().parse().unwrap()).collect();
    assert_eq!(impulse.len(), 400);
    let mut x = vec![0.0; impulse.len()];
    x[0] = 1.0;
    let y = design::filter64(&ours, &x);
    for (k, (a, b)) in y.iter().zip(&impulse).enumerate() {
        assert!((a - b).abs() < 1e-15, "impulse[{k}]: {a} vs scipy {b}");
    }
}

fn run_fixed(x: &[i32]) -> Vec<i32> {
    let mut f = FixedCascadeState::new();
    x.iter()
        .map(|&v| f.step(&coefficients::SECTIONS_FIXED, v))
        .collect()
}

#[test]
fn fixed_step_and_impulse_follow_the_f64_design() {
    let n = 3000;
    let amp = 1i32 << 29; // quarter of full scale
    let step = vec![amp; n];
    let got = run_fixed(&step);
    let want = design::filter64(&sos(), &vec![amp as f64; n]);
    let max_err = got
        .iter()
        .zip(&want)
        .map(|(&g, &w)| (g as f64 - w).abs())
        .fold(0.0, f64::max);
    // Coefficient quantisation (b taps to 1e-7 relative) and rounding: a few thousand LSB of
    // a 2^29 step is < 1e-5 relative.
    assert!(max_err < 1e-5 * amp as f64, "step max error {max_err} LSB");
    assert_eq!(
        *got.last().unwrap(),
        amp,
        "step settles exactly to its value (DC gain 1)"
    );

    let mut imp = vec![0i32; n];
    imp[0] = amp;
    let got = run_fixed(&imp);
    let mut x = vec![0.0; n];
    x[0] = amp as f64;
    let want = design::filter64(&sos(), &x);
    let peak = want.iter().cloned().fold(0.0, f64::max);
    let max_err = got
        .iter()
        .zip(&want)
        .map(|(&g, &w)| (g as f64 - w).abs())
        .fold(0.0, f64::max);
    assert!(
        max_err < 1e-5 * peak,
        "impulse max error {max_err} LSB of peak {peak}"
    );
    assert_eq!(
        &got[n - 100..],
        &[0; 100][..],
        "impulse response settles to exactly 0"
    );
}

#[test]
fn float_step_follows_the_f64_design() {
    let n = 3000;
    let mut f = FloatCascadeState::new();
    let got: Vec<f32> = (0..n)
        .map(|_| f.step(&coefficients::SECTIONS_FLOAT, 1e-4))
        .collect();
    let want = design::filter64(&sos(), &vec![1e-4; n]);
    let max_err = got
        .iter()
        .zip(&want)
        .map(|(&g, &w)| (g as f64 - w).abs())
        .fold(0.0, f64::max);
    // f32 pole quantisation (r, k to 6e-8 relative) shifts the transient by ~1e-5 relative.
    assert!(max_err < 2e-9, "f32 step (100 um) max error {max_err} m");
    let last = *got.last().unwrap() as f64;
    assert!(
        (last - 1e-4).abs() < 1e-4 * 4.0 * f32::EPSILON as f64,
        "settles to {last}"
    );
}

struct Errors {
    rms: f64,
    max: f64,
    mean: f64,
}

fn errors(got: &[f64], want: &[f64]) -> Errors {
    let n = got.len() as f64;
    let e: Vec<f64> = got.iter().zip(want).map(|(g, w)| g - w).collect();
    Errors {
        rms: (e.iter().map(|v| v * v).sum::<f64>() / n).sqrt(),
        max: e.iter().fold(0.0f64, |m, v| m.max(v.abs())),
        mean: e.iter().sum::<f64>() / n,
    }
}

/// The paper's indicators (damaged, noisy synthetic crossing) through the processor: both
/// filter variants against the f64 design applied to the same raw indicator.
#[test]
fn filters_meet_the_precision_targets_on_paper_indicators() {
    let sc = Scenario {
        frames: 6000,
        start_x_m: -60.0,
        ..Scenario::paper_crossing()
    };
    let engine = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/golden/engine5.bin"
    ))
    .unwrap();
    let engine = firmware_core::golden::Golden::parse(&engine).unwrap();
    let mut all_failures = Vec::new();
    for (source, frames) in [
        ("synthetic", sc.frames()),
        ("engine", engine.frames().collect()),
    ] {
        let mut p = Processor::new(&Config::five_sensor()).unwrap();
        let outs: Vec<_> = frames.iter().map(|f| p.push(f)).collect();
        for ind in [
            Indicator::Curvature,
            Indicator::CurvatureNoPitch,
            Indicator::Kurtosis,
        ] {
            let valid: Vec<_> = outs.iter().filter(|o| o.is_valid(ind)).collect();
            assert!(valid.len() > 5000);
            let raw: Vec<f64> = valid.iter().map(|o| o.raw_m(ind)).collect();
            let want = design::filter64(&sos(), &raw);
            let fixed: Vec<f64> = valid.iter().map(|o| o.filtered_fixed_m(ind)).collect();
            let float: Vec<f64> = valid.iter().map(|o| o.filtered_float_m(ind)).collect();
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let mut failures = Vec::new();
            for (name, got) in [("fixed", &fixed), ("float", &float)] {
                let e = errors(got, &want);
                eprintln!(
                    "{source} {} {name}: peak {:.1} um, rms {:.3} nm, max {:.3} nm, mean {:.4} nm",
                    ind.name(),
                    scale * 1e6,
                    e.rms * 1e9,
                    e.max * 1e9,
                    e.mean * 1e9
                );
                if !(e.rms <= 1e-9 && e.max <= 5e-9 && e.mean.abs() <= 0.05e-9) {
                    failures.push(format!("{source} {} {name}", ind.name()));
                }
            }
            all_failures.extend(failures);
        }
    }
    assert!(
        all_failures.is_empty(),
        "precision targets missed: {all_failures:?}"
    );
}

#[test]
fn zero_input_settles_to_exactly_zero() {
    let sc = Scenario::paper_crossing();
    let mut p = Processor::new(&Config::five_sensor()).unwrap();
    let raw: Vec<i32> = sc
        .frames()
        .iter()
        .map(|f| p.push(f))
        .filter(|o| o.is_valid(Indicator::Kurtosis))
        .map(|o| o.raw_q14[Indicator::Kurtosis as usize])
        .collect();
    let mut fixed = FixedCascadeState::new();
    let mut float = FloatCascadeState::new();
    for &v in &raw {
        fixed.step(&coefficients::SECTIONS_FIXED, v);
        float.step(&coefficients::SECTIONS_FLOAT, v as f32 * 6.1e-11);
    }
    let mut last = (1, 1.0f32);
    let mut settled_at = None;
    for k in 0..20_000 {
        last = (
            fixed.step(&coefficients::SECTIONS_FIXED, 0),
            float.step(&coefficients::SECTIONS_FLOAT, 0.0),
        );
        if last.0 == 0 && settled_at.is_none() {
            settled_at = Some(k);
        }
    }
    eprintln!("fixed path reached 0 after {settled_at:?} zero samples");
    assert_eq!(last.0, 0, "fixed-point output sticks at {} LSB", last.0);
    // No limit cycle: it stays at 0 (the error-feedback residues are < 1 LSB and cannot
    // produce an output on their own).
    for _ in 0..5000 {
        assert_eq!(fixed.step(&coefficients::SECTIONS_FIXED, 0), 0);
    }
    assert_eq!(last.1, 0.0, "f32 output sticks at {:e}", last.1);
}

/// Every partial cascade (sections 1..k) has l1 gain < 2, so a Q31 input limited to 2^30 can
/// never overflow a section output (FixedCascadeState has no per-section overflow check). Also
/// drives the fixed cascade with the worst-case +-2^30 sign pattern.
#[test]
fn partial_cascades_cannot_overflow() {
    let s = sos();
    let n = 6000;
    let mut x = vec![0.0; n];
    x[0] = 1.0;
    for k in 1..=s.len() {
        let h = design::filter64(&s[..k], &x);
        let l1: f64 = h.iter().map(|v| v.abs()).sum();
        assert!(l1 < 1.9, "sections 1..{k}: l1 gain {l1}");
        if k == s.len() {
            assert!(
                (l1 - 1.71).abs() < 0.01,
                "docs/facts.md: whole cascade 1.71, got {l1}"
            );
        }
    }
    // Worst case for the whole cascade: input = 2^30 * sign(h[n0 - m]) peaks at n0.
    let h = design::filter64(&s, &x);
    let n0 = 3000;
    let worst: Vec<i32> = (0..=n0)
        .map(|m| {
            if h[n0 - m] >= 0.0 {
                1 << 30
            } else {
                -(1 << 30)
            }
        })
        .collect();
    let y = run_fixed(&worst);
    let peak = y.iter().map(|v| v.unsigned_abs()).max().unwrap();
    assert!(
        peak as f64 > 1.6 * (1u64 << 30) as f64,
        "reaches the l1 bound: {peak}"
    );
}
