//! Physics of the model room against analytic values and the reference numbers of docs/facts.md.

use fmu::model::beam::Beam;
use fmu::model::coupling::moving_forces_midspan;
use fmu::model::half_car::HalfCar;
use fmu::model::{Integrator, Params, RoadKind, Simulation};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn healthy_frequencies_match_euler_bernoulli_within_0_01_percent() {
    let p = Params::default();
    let beam = Beam::new(&p).unwrap();
    let f = beam.natural_frequencies(3);
    let m = p.density * p.area;
    for (i, fi) in f.iter().enumerate() {
        let n = (i + 1) as f64;
        let analytic =
            (n * PI / p.span).powi(2) * (p.youngs_modulus * p.inertia / m).sqrt() / (2.0 * PI);
        assert!(rel(*fi, analytic) < 1e-4, "f{} = {fi} vs {analytic}", i + 1);
    }
    // docs/facts.md: the 20-element consistent-mass FE values.
    for (fi, fe) in f.iter().zip([4.28799, 17.15206, 38.59319]) {
        assert!(rel(*fi, fe) < 2e-6, "{fi} vs {fe}");
    }
}

#[test]
fn rayleigh_coefficients_give_3_percent_on_modes_1_and_2() {
    let beam = Beam::new(&Params::default()).unwrap();
    assert!(rel(beam.alpha, 1.2932) < 1e-4, "alpha {}", beam.alpha);
    assert!(rel(beam.beta, 4.454e-4) < 1e-3, "beta {}", beam.beta);
    for w in beam.omega12 {
        let zeta = beam.alpha / (2.0 * w) + beam.beta * w / 2.0;
        assert!((zeta - 0.03).abs() < 1e-12);
    }
}

#[test]
fn damaged_f1_matches_the_exact_sinha_integration() {
    for (delta, f1) in [
        (0.1, 4.2127),
        (0.2, 4.1255),
        (0.3, 4.0261),
        (0.4, 3.9166),
        (0.5, 3.8033),
    ] {
        let p = Params {
            damage: delta,
            ..Params::default()
        };
        let f = Beam::new(&p).unwrap().natural_frequencies(1)[0];
        assert!(rel(f, f1) < 1e-4, "delta {delta}: f1 = {f} vs {f1}");
    }
}

#[test]
fn static_midspan_deflection_is_pl3_over_48ei() {
    let p = Params::default();
    let beam = Beam::new(&p).unwrap();
    let load = 190_314.0;
    let u = beam.static_deflection(&[(10.0, -load)]);
    let w = beam.displacement_at(&u, 10.0);
    let exact = load * p.span.powi(3) / (48.0 * p.youngs_modulus * p.inertia);
    assert!(rel(-w, exact) < 1e-12, "{w} vs {exact}");
    assert!((exact - 2.7190e-3).abs() < 5e-8);
    // Off-node load: Hermite FE is exact at the nodes for any point load; check the deflection
    // at node 5 (x = 5 m) for a load at 13.3 m against the beam formula.
    let (a, x) = (13.3, 5.0);
    let b = p.span - a;
    let u = beam.static_deflection(&[(a, -load)]);
    let w = beam.displacement_at(&u, x);
    let exact = load * b * x * (p.span.powi(2) - b * b - x * x)
        / (6.0 * p.span * p.youngs_modulus * p.inertia);
    assert!(rel(-w, exact) < 1e-12, "{w} vs {exact}");
}

#[test]
fn half_car_frequencies_match_facts() {
    let car = HalfCar::new(&Params::default());
    let f = car.natural_frequencies();
    for (fi, want) in f.iter().zip([0.9560, 1.6511, 8.8324, 8.8573]) {
        assert!((fi - want).abs() < 6e-5, "{fi} vs {want}");
    }
    assert_eq!(car.static_load[0] + car.static_load[1], 190_314.0);
}

/// Fryba-type modal series for constant forces moving on a simply supported beam with exact
/// modes `sin(jπx/L)` and the same Rayleigh damping, each mode integrated exactly (Duhamel by
/// fine RK4; the forcing is smooth within each mode).
fn modal_series_midspan(
    p: &Params,
    forces: [f64; 2],
    alpha: f64,
    beta: f64,
    t_end: f64,
) -> Vec<(f64, f64)> {
    let m = p.density * p.area;
    let ei = p.youngs_modulus * p.inertia;
    let l = p.span;
    let modes = 10;
    let dt = 1e-4;
    let steps = (t_end / dt).round() as usize;
    let mut q = vec![[0.0f64; 2]; modes];
    let mut out = Vec::new();
    let force_on_mode = |j: usize, t: f64| -> f64 {
        let mut f = 0.0;
        for (i, &fi) in forces.iter().enumerate() {
            let x = -p.approach_length - i as f64 * p.axle_spacing + p.speed * t;
            if x > 0.0 && x < l {
                f += -fi * ((j as f64) * PI * x / l).sin();
            }
        }
        f * 2.0 / (m * l)
    };
    for s in 0..=steps {
        let t = s as f64 * dt;
        if s % 10 == 0 {
            let w: f64 = (0..modes)
                .map(|j| q[j][0] * ((j + 1) as f64 * PI * 0.5).sin())
                .sum();
            out.push((t, w));
        }
        for (j, qj) in q.iter_mut().enumerate() {
            let n = (j + 1) as f64;
            let w2 = (n * PI / l).powi(4) * ei / m;
            let c = alpha + beta * w2;
            let rhs = |t: f64, y: [f64; 2]| [y[1], force_on_mode(j + 1, t) - c * y[1] - w2 * y[0]];
            let k1 = rhs(t, *qj);
            let k2 = rhs(
                t + dt / 2.0,
                [qj[0] + dt / 2.0 * k1[0], qj[1] + dt / 2.0 * k1[1]],
            );
            let k3 = rhs(
                t + dt / 2.0,
                [qj[0] + dt / 2.0 * k2[0], qj[1] + dt / 2.0 * k2[1]],
            );
            let k4 = rhs(t + dt, [qj[0] + dt * k3[0], qj[1] + dt * k3[1]]);
            for d in 0..2 {
                qj[d] += dt / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]);
            }
        }
    }
    out
}

#[test]
fn moving_constant_forces_match_the_modal_series_within_1_percent_of_the_peak() {
    let p = Params {
        road: RoadKind::Smooth,
        ..Params::default()
    };
    let beam = Beam::new(&p).unwrap();
    let forces = [95_157.0, 95_157.0];
    let fe = moving_forces_midspan(&p, forces).unwrap();
    let series = modal_series_midspan(&p, forces, beam.alpha, beam.beta, p.end_time());
    let peak = series.iter().map(|s| s.1).fold(0.0f64, f64::min);
    assert!((peak - -2.784e-3).abs() < 2e-6, "series peak {peak}");
    let fe_peak = fe.iter().map(|s| s.1).fold(0.0f64, f64::min);
    assert!(rel(fe_peak, peak) < 0.01, "FE peak {fe_peak} vs {peak}");
    // Whole history within 1 % of the peak (series sampled every 1 ms like the FE).
    let mut worst = 0.0f64;
    for (a, b) in fe.iter().zip(&series) {
        assert!((a.0 - b.0).abs() < 1e-9);
        worst = worst.max((a.1 - b.1).abs());
    }
    assert!(worst < 0.01 * peak.abs(), "worst difference {worst}");
}

#[test]
fn smooth_road_crossing_midspan_minimum_matches_facts() {
    for integrator in [Integrator::Wilson, Integrator::Newmark] {
        let p = Params {
            road: RoadKind::Smooth,
            integrator,
            ..Params::default()
        };
        let out = Simulation::run(p).unwrap();
        let (tmin, wmin) = out.iter().fold((0.0, 0.0), |acc, o| {
            if o.w_mid < acc.1 {
                (o.t, o.w_mid)
            } else {
                acc
            }
        });
        assert!(
            (wmin - -2.78e-3).abs() < 0.01e-3,
            "{integrator:?}: min {wmin}"
        );
        assert!((tmin - 5.62).abs() < 0.02, "{integrator:?}: at {tmin}");
    }
}

#[test]
fn starts_in_static_equilibrium_without_transient() {
    // Smooth road: everything stays exactly at rest until the front axle reaches the bridge.
    let p = Params {
        road: RoadKind::Smooth,
        ..Params::default()
    };
    let out = Simulation::run(p.clone()).unwrap();
    let t_arrive = p.approach_length / p.speed;
    for o in out.iter().filter(|o| o.t < t_arrive - 1e-9) {
        assert_eq!(
            (o.bounce, o.pitch, o.axle, o.w_mid),
            (0.0, 0.0, [0.0, 0.0], 0.0),
            "t = {}",
            o.t
        );
        assert_eq!(o.force, HalfCar::new(&p).static_load);
    }
    // ISO road: the t = 0 state is the static equilibrium on the road under the wheels, so the
    // tyre forces at t = 0 equal the static loads and the first step changes the state only by
    // the road's own variation (no jump from an unbalanced start).
    let p = Params::default();
    let mut sim = Simulation::new(p.clone()).unwrap();
    let o0 = *sim.outputs();
    let car = sim.vehicle().clone();
    for i in 0..2 {
        assert!((o0.force[i] - car.static_load[i]).abs() < 1e-9 * car.static_load[i]);
    }
    // Over the first step the axles barely move (they start at rest), so the tyre force
    // changes by k_t times the change of the road under the wheel (measured: within 0.05 %;
    // asserted: 1 %). A start that ignored the road height at the wheels would instead jump by
    // k_t * r(x0): 4 kN and 209 N here, against 64 N and 94 N of honest change.
    sim.step();
    let o1 = *sim.outputs();
    for (i, x_axle) in [(0, 0.0), (1, -p.axle_spacing)] {
        let (x0, x1) = (o0.x_front + x_axle, o1.x_front + x_axle);
        let (r0, r1) = (sim.road_height_at(x0), sim.road_height_at(x1));
        let expected = p.tyre_stiffness[i] * (r1 - r0);
        let change = o1.force[i] - o0.force[i];
        assert!(
            (change - expected).abs() <= 0.01 * expected.abs(),
            "wheel {i}: force change {change} N vs k_t dr = {expected} N"
        );
    }
}

#[test]
fn subspace_iteration_agrees_with_a_dense_eigen_solve_for_any_element_count() {
    use fmu::model::beam::dense_lowest_eigenvalues;
    for elements in [1, 2, 3, 5, 8, 13, 20, 40, 100] {
        let p = Params {
            elements,
            damage: 0.3,
            ..Params::default()
        };
        let beam = Beam::new(&p).unwrap();
        let f = beam.natural_frequencies(3);
        let dense = dense_lowest_eigenvalues(&beam.stiffness, &beam.mass, 3);
        assert_eq!(f.len(), 3.min(beam.dofs()));
        for (fi, l) in f.iter().zip(dense) {
            let fd = l.sqrt() / (2.0 * PI);
            // The dense solve loses ~eps * lambda_max / lambda_1 (1e-9 at 100 elements).
            assert!(rel(*fi, fd) < 1e-7, "{elements} elements: {fi} vs {fd}");
        }
        assert!(beam.alpha > 0.0 && beam.beta > 0.0);
    }
}
