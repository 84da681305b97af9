//! Convergence of the time integration of the coupled system.

use fmu::model::{Integrator, Params, RoadKind, Simulation};

/// Midspan displacement and bounce every 4 ms up to 0.8 s, vehicle starting at the bridge.
fn record(integrator: Integrator, dt: f64) -> Vec<(f64, f64)> {
    let p = Params {
        road: RoadKind::Smooth,
        approach_length: 0.0,
        integrator,
        dt,
        ..Params::default()
    };
    let every = (4e-3 / dt).round() as usize;
    let steps = (0.8 / dt).round() as usize;
    let mut sim = Simulation::new(p).unwrap();
    let mut out = Vec::new();
    for k in 1..=steps {
        sim.step();
        if k % every == 0 {
            out.push((sim.outputs().w_mid, sim.outputs().bounce));
        }
    }
    out
}

fn max_error(a: &[(f64, f64)], b: &[(f64, f64)]) -> (f64, f64) {
    a.iter().zip(b).fold((0.0f64, 0.0f64), |acc, (x, y)| {
        (acc.0.max((x.0 - y.0).abs()), acc.1.max((x.1 - y.1).abs()))
    })
}

#[test]
fn wilson_theta_and_newmark_converge_at_second_order() {
    for integrator in [Integrator::Wilson, Integrator::Newmark] {
        let reference = record(integrator, 1e-3 / 16.0);
        let errors: Vec<(f64, f64)> = [4e-3, 2e-3, 1e-3]
            .iter()
            .map(|&dt| max_error(&record(integrator, dt), &reference))
            .collect();
        for w in errors.windows(2) {
            let order_w = (w[0].0 / w[1].0).log2();
            let order_b = (w[0].1 / w[1].1).log2();
            assert!(
                (1.8..2.3).contains(&order_w) && (1.8..2.3).contains(&order_b),
                "{integrator:?}: errors {errors:?}, orders {order_w:.3} {order_b:.3}"
            );
        }
        eprintln!("{integrator:?}: errors {errors:?}");
        // At the paper's 1 ms step the midspan error is far below the 1 um sensor resolution.
        assert!(errors[2].0 < 1e-6, "{integrator:?}: {errors:?}");
    }
}
