//! The time-shifted indicators on synthetic crossings: exact cancellations (eq. 11, 14,
//! section 4) and the road leakage bound while accelerating or braking.
mod common;
use common::*;
use firmware_core::synthetic::Scenario;
use firmware_core::{status, Frame, Indicator, Output};

const C: usize = Indicator::Curvature as usize;
const CNP: usize = Indicator::CurvatureNoPitch as usize;
const K: usize = Indicator::Kurtosis as usize;

fn valid(outs: &[Output], i: Indicator) -> Vec<(usize, &Output)> {
    outs.iter()
        .enumerate()
        .filter(|(_, o)| o.is_valid(i))
        .collect()
}

#[test]
fn road_and_bounce_cancel_exactly_in_the_curvature() {
    for n in [3, 5] {
        let sc = exact_scenario(n);
        let frames = sc.frames();
        // The halves themselves carry centimetre-scale road differences.
        let spread = frames
            .iter()
            .map(|f| (f.h_counts[0] - f.h_counts[1]).abs())
            .max()
            .unwrap();
        assert!(
            spread > 500,
            "{n} sensors: road difference only {spread} counts"
        );
        let outs = run(&config_for(n), &frames);
        let v = valid(&outs, Indicator::Curvature);
        // Valid once the vehicle has covered one spacing (n = 3: 2 m = 100 frames at 20 m/s).
        let shift_frames = if n == 3 { 100 } else { 50 };
        assert_eq!(v[0].0, shift_frames, "{n} sensors: first valid frame");
        assert_eq!(v.len(), frames.len() - shift_frames);
        for (k, o) in v {
            assert_eq!(
                (o.raw_q14[C], o.raw_q14[CNP]),
                (0, 0),
                "{n} sensors, frame {k}"
            );
        }
    }
}

#[test]
fn kurtosis_cancels_bounce_pitch_and_road() {
    // Pitch in multiples of 100 counts (1e-6 rad) so that e * pitch is a whole count.
    let sc = Scenario {
        pitch_rad: 2e-3,
        pitch_quantum_counts: 100,
        ..exact_scenario(5)
    };
    let outs = run(&config_for(5), &sc.frames());
    let v = valid(&outs, Indicator::Kurtosis);
    assert_eq!(v[0].0, 100, "valid after two spacings (2 m = 100 frames)");
    assert!(v.iter().all(|(_, o)| o.raw_q14[K] == 0));
    // The pitch does not cancel in the plain curvature.
    let c_max = v
        .iter()
        .map(|(_, o)| o.raw_q14[C].unsigned_abs())
        .max()
        .unwrap();
    assert!(
        c_max > 100 << 14,
        "curvature should carry the pitch: {c_max}"
    );
}

#[test]
fn measured_pitch_is_removed_exactly() {
    for n in [3, 5] {
        let sc = Scenario {
            pitch_rad: 2e-3,
            pitch_quantum_counts: 100,
            ..exact_scenario(n)
        };
        let frames = sc.frames();
        let cfg = config_for(n);
        let outs = run(&cfg, &frames);
        let shift_frames = if n == 3 { 100 } else { 50 };
        let s = cfg.sensor_spacing_m;
        for (k, o) in valid(&outs, Indicator::Curvature) {
            assert_eq!(o.raw_q14[CNP], 0, "{n} sensors, frame {k}");
            // Left in the curvature: s * (pitch(t1) - pitch(t2)), in counts (exact here).
            let dp = (frames[k - shift_frames].pitch_counts - frames[k].pitch_counts) as f64;
            let want = (s * dp * cfg.pitch_resolution_rad / cfg.sensor_resolution_m).round();
            assert_eq!(
                o.raw_q14[C] as f64,
                want * 16384.0,
                "{n} sensors, frame {k}"
            );
        }
    }
}

#[test]
fn curvature_without_pitch_is_the_bridge_term() {
    // Bridge + damage + road + bounce + pitch, no noise, components quantised: what is left is
    // exactly -(bA - bB)(t1) + (bB - bC)(t2) of the quantised bridge displacements.
    let sc = Scenario {
        bridge: true,
        damage: 0.3,
        pitch_rad: 1e-3,
        pitch_quantum_counts: 100,
        ..exact_scenario(5)
    };
    let frames = sc.frames();
    let outs = run(&config_for(5), &frames);
    let res = sc.sensor_resolution_m;
    let offsets: Vec<i64> = sc
        .offsets_m()
        .iter()
        .map(|e| (e / sc.odometer_resolution_m).round() as i64)
        .collect();
    let qb = |k: usize, i: usize| -> i64 {
        let x = sc.position_counts(k);
        let xs = (x + offsets[i]) as f64 * sc.odometer_resolution_m;
        (sc.bridge_m(xs, x as f64 * sc.odometer_resolution_m) / res).round() as i64
    };
    let mut peak = 0;
    for (k, o) in valid(&outs, Indicator::Curvature)
        .into_iter()
        .filter(|(k, _)| *k >= 100)
    {
        let k1 = k - 50;
        let want = -(qb(k1, 0) - qb(k1, 1)) + (qb(k, 1) - qb(k, 2));
        assert_eq!(o.raw_q14[CNP] as i64, want << 14, "frame {k}");
        let kw = -(qb(k - 100, 0) - 2 * qb(k - 100, 1) + qb(k - 100, 2))
            + (qb(k, 2) - 2 * qb(k, 3) + qb(k, 4));
        if o.is_valid(Indicator::Kurtosis) {
            assert_eq!(o.raw_q14[K] as i64, kw << 14, "kurtosis, frame {k}");
        }
        peak = peak.max(want.abs());
    }
    assert!(peak > 20, "bridge term should be visible: {peak} um");
}

/// Bound on the road leaking into one indicator half interpolated by a line with `min_step`
/// (odometer counts) over a run with per-frame steps in `[step_min, step_max]` counts.
/// `weight` bounds the half's road coefficients (2 for curvature, 4 for kurtosis). Cubic
/// interpolation (uniform entries): `0.0234 dx^4 max|F''''|`; where entries are decimated
/// (step < min_step) the line interpolates linearly over up to `2 min_step`: `dx^2/8 max|F''|`.
/// Plus 3 counts for the rounding of the readings.
fn leak_bound(sc: &Scenario, min_step: u32, step_min: f64, step_max: f64, weight: f64) -> f64 {
    let res_x = sc.odometer_resolution_m;
    let body = if step_min >= min_step as f64 {
        let dx = step_max * res_x;
        0.5625 / 24.0 * dx.powi(4) * weight * sc.road_fourth_derivative_bound()
    } else {
        let dx = step_max.max(2.0 * min_step as f64) * res_x;
        dx * dx / 8.0 * weight * sc.road_curvature_bound()
    };
    body / sc.sensor_resolution_m + 3.0
}

#[test]
fn road_leakage_under_acceleration_is_bounded() {
    // Accelerating 10 -> 30 m/s, braking 30 -> 10 and 12 -> 5 m/s: the stored first halves are
    // interpolated at the exact distance, so only the interpolation error remains (bound above).
    let cases = [(10.0, 4.0, 5000), (30.0, -4.0, 5000), (12.0, -1.75, 4000)];
    for n in [3, 5] {
        for (v0, a, frames_n) in cases {
            let sc = Scenario {
                speed_m_s: v0,
                acceleration_m_s2: a,
                frames: frames_n,
                start_x_m: -80.0,
                ..exact_scenario(n)
            };
            let frames = sc.frames();
            let cfg = config_for(n);
            let mut p = firmware_core::Processor::new(&cfg).unwrap();
            let outs: Vec<_> = frames.iter().map(|f| p.push(f)).collect();
            let d = *p.derived();
            let v1 = v0 + a * frames_n as f64 / 1000.0;
            let per_frame = |v: f64| v / 1000.0 / sc.odometer_resolution_m;
            let (step_min, step_max) = (per_frame(v0.min(v1)), per_frame(v0.max(v1)));
            let shift_c = d.curvature_shift_counts;
            let bound_c = leak_bound(&sc, shift_c.div_ceil(126), step_min, step_max, 2.0);
            let leak = |i: usize, ind: Indicator| {
                outs.iter()
                    .filter(|o| o.is_valid(ind))
                    .map(|o| o.raw_q14[i].unsigned_abs() as f64 / 16384.0)
                    .fold(0.0, f64::max)
            };
            let worst_c = leak(C, Indicator::Curvature);
            assert!(
                worst_c <= bound_c,
                "{n} sensors, v0 {v0} a {a}: curvature leak {worst_c} > {bound_c} counts"
            );
            // Without the distance adjustment (a fixed time shift for the nominal 20 m/s) the
            // road leaks far more.
            let fixed_shift = (cfg.sensor_spacing_m / 20.0 * 1000.0) as usize;
            let naive = (fixed_shift..frames.len())
                .map(|k| {
                    let f1: &Frame = &frames[k - fixed_shift];
                    let f2 = &frames[k];
                    ((f1.h_counts[0] - f1.h_counts[1]) - (f2.h_counts[1] - f2.h_counts[2])).abs()
                })
                .max()
                .unwrap() as f64;
            assert!(
                naive > 20.0 * worst_c.max(1.0),
                "naive {naive} vs adjusted {worst_c}"
            );
            eprintln!(
                "{n} sensors, {v0} -> {v1} m/s: curvature leak {worst_c:.2} counts (bound {bound_c:.2}), fixed time shift {naive}"
            );
            if n == 5 {
                let bound_k = leak_bound(&sc, (2 * shift_c).div_ceil(254), step_min, step_max, 4.0);
                let worst_k = leak(K, Indicator::Kurtosis);
                assert!(worst_k <= bound_k, "kurtosis leak {worst_k} > {bound_k}");
                eprintln!("   kurtosis leak {worst_k:.2} counts (bound {bound_k:.2})");
            }
            assert!(outs
                .iter()
                .skip(1)
                .all(|o| o.status & status::RESTARTED == 0));
        }
    }
}
