//! The paper study's controls and noise settings, on the in-process engine (bit-identical to
//! the FMU path, tested in fmu_end_to_end.rs):
//! - `tsd paper --noise-std SIGMA` puts that sigma on every sensor reading and sigma /
//!   axle spacing on the measured pitch, within sampling error;
//! - the quasi-static control's kurtosis difference is zero outside the crack zone (within
//!   the 1 um quantisation), and not inside it.
use clap::Parser;
use firmware_core::Indicator;
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::engine::{Engine, RecordedOutputs};
use harness_core::processing;
use host_harness::cli::{Cli, Command};
use studies::common::studied::KURTOSIS;
use studies::paper::Study;

fn study(args: &[&str]) -> Study {
    let mut argv = vec!["tsd", "paper", "--out", "unused"];
    argv.extend_from_slice(args);
    match Cli::try_parse_from(argv).unwrap().command {
        Command::Paper(a) => host_harness::commands::study(&a),
        _ => unreachable!(),
    }
}

fn record(params: &Params) -> Vec<fmu::model::Outputs> {
    let mut out = Vec::new();
    let mut runner = Engine::InProcess.runner("test").unwrap();
    runner
        .run(params, RecordedOutputs::All, &mut |o| out.push(*o))
        .unwrap();
    out
}

#[test]
fn noise_std_reaches_every_sensor_and_the_pitch_with_the_requested_sigma() {
    let sigma = 2e-6;
    let s = study(&["--noise-std", "2e-6", "--quick"]);
    assert_eq!(s.blocks[1].noise, Noise::Std(sigma));
    let grid = s.grid();
    let noisy = grid.crossing_params(s.condition(1, KURTOSIS) * grid.runs, Some(3));
    assert_eq!(noisy.noise, Noise::Std(sigma));
    assert_eq!(noisy.sensors, SensorLayout::Five);
    let clean = Params {
        noise: Noise::None,
        ..noisy.clone()
    };
    let (a, b) = (record(&noisy), record(&clean));
    let n = a.len() as f64;
    // The sample sd of n normal draws has relative standard error 1 / sqrt(2 (n - 1)).
    let tolerance = 4.0 / (2.0 * (n - 1.0)).sqrt();
    let sd = |f: &dyn Fn(usize) -> f64| {
        let d: Vec<f64> = (0..a.len()).map(f).collect();
        fmu::model::noise::variance(d.iter().copied()).sqrt()
    };
    for j in 0..5 {
        let got = sd(&|k| a[k].h[j] - b[k].h[j]);
        assert!(
            (got / sigma - 1.0).abs() < tolerance,
            "sensor {j}: sd {got:e} vs {sigma:e} (tolerance {tolerance:.3})"
        );
    }
    let pitch_sigma = sigma / noisy.axle_spacing;
    let got = sd(&|k| a[k].pitch_measured - b[k].pitch_measured);
    assert!(
        (got / pitch_sigma - 1.0).abs() < tolerance,
        "pitch: sd {got:e} vs {pitch_sigma:e}"
    );
    // The noise does not touch the dynamics.
    assert!(a.iter().zip(&b).all(|(x, y)| x.bounce == y.bounce));
}

#[test]
fn quasi_static_kurtosis_difference_is_local_to_the_crack_zone() {
    let s = study(&["--quick"]);
    let mut runner = Engine::InProcess.runner("test").unwrap();
    let trace = |d: f64, r: &mut harness_core::engine::Runner<'_>| {
        processing::process_crossing(r, &s.quasi_static_params(d), RecordedOutputs::Firmware)
            .unwrap()
    };
    let healthy = trace(0.0, &mut runner);
    let cracked = trace(0.3, &mut runner);
    assert_eq!(healthy.params.sensor_resolution, 1e-7);
    let p = &healthy.params;
    let delay = processing::filter_group_delay_samples().round() as usize;
    let d = processing::difference_curve(&cracked, &healthy, Indicator::Kurtosis, delay);
    // The kurtosis sample at x compares points x - 1, x, x + 1 (m); the Sinha zone is
    // xc +- 1.5 d. Outside the union the bridge part of both crossings is the same (the
    // bending moment does not depend on EI), so only the rounding of the six readings to the
    // control's resolution (weights 1, 2, 1, 1, 2, 1: at most 4 LSB) is left.
    let half_span = processing::indicator_half_span(SensorLayout::Five, Indicator::Kurtosis);
    let zone = (
        p.crack_position - 1.5 * p.depth - half_span,
        p.crack_position + 1.5 * p.depth + half_span,
    );
    let lsb = p.sensor_resolution;
    let (mut outside, mut inside) = (0.0f64, 0.0f64);
    for (&x, &v) in d.x.iter().zip(&d.value) {
        if x < half_span || x > p.span - half_span {
            continue;
        }
        if x < zone.0 - 0.1 || x > zone.1 + 0.1 {
            outside = outside.max(v.abs());
        } else {
            inside = inside.max(v.abs());
        }
    }
    assert!(outside <= 4.0 * lsb, "outside the zone: {outside:e} m");
    assert!(
        inside > 10.0 * outside.max(lsb),
        "inside {inside:e} vs outside {outside:e}"
    );
}
