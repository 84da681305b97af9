//! The coupled vehicle–bridge step (eq. 6–7) without a dense solve.
//!
//! Unknowns at t + τ: vehicle `x_v` (4) and beam `x_b` (2n). With wheel i at x_i, `g_i = N(x_i)`
//! (zero off the bridge), tyre stiffness k_i, road height r_i and static load P_i, the tyre
//! force is `P_i + k_i (g_i·x_b + r_i - x_u,i)` (compression positive) and the effective system
//! is
//! ```text
//! K̂_vv x_v - Σ k_i e_ui (g_i·x_b)                = R_v   (R_v ∋ k_i r_i on axle i)
//! B x_b + Σ k_i g_i (g_i·x_b - x_u,i)           = R_b   (R_b ∋ -g_i (P_i + k_i r_i))
//! ```
//! with the constant banded `B = K̂_b = K_b + km M_b + kc C_b` (factored once per Δt) and the
//! constant 4×4 `K̂_vv`. The contact terms are rank ≤ 2; with `s_i = g_i·x_b` the system reduces
//! (Schur complement) to a 2×2 solve for s, after banded solves `z0 = B⁻¹R_b`, `Z_i = B⁻¹g_i`:
//! `(I + G D (I - H D)) s = p + G D w0_u`, `G_ij = g_i·Z_j`, `p_i = g_i·z0`, `D = diag(k)`,
//! `w0 = K̂_vv⁻¹ R_v`, `H = (K̂_vv⁻¹)_uu`; then `x_v = w0 + K̂_vv⁻¹ Σ e_ui k_i s_i` and
//! `x_b = z0 - Σ Z_i k_i (s_i - x_u,i)`.
//!
//! While no wheel has reached the bridge the beam is exactly at rest and is not integrated.
//!
//! Cost per step on the bridge: one fused banded mat-vec (M p + C q), one banded forward/back
//! substitution with 3 right-hand sides (R_b, g_1, g_2), a 2×2 solve and the vector update:
//! O(DOFs), no dense LU. Measured (criterion, `cargo bench -p fmu`): about 0.6–1 µs per step
//! at 20 elements; a whole paper crossing (6201 samples, ISO road, 5 sensors, SNR noise)
//! about 2.7 ms, 100 elements about 1.7× that.

use super::banded::{BandedCholesky, SymBanded};
use super::beam::{Beam, PointMap};
use super::half_car::{HalfCar, AXLE_DOF};
use super::integrator::Scheme;
use super::params::Integrator;
use super::road::Profile;
use nalgebra::{Matrix4, Vector4};
use std::sync::Arc;

/// Dynamic state of the coupled system (displacements, velocities, accelerations).
#[derive(Clone, Debug, PartialEq)]
pub struct DynState {
    pub vehicle_u: [f64; 4],
    pub vehicle_v: [f64; 4],
    pub vehicle_a: [f64; 4],
    pub beam_u: Vec<f64>,
    pub beam_v: Vec<f64>,
    pub beam_a: Vec<f64>,
    /// False while the beam is exactly at rest and unloaded (its integration is skipped).
    pub beam_active: bool,
}

/// Per-Δt constants: the scheme and the factored effective matrices.
#[derive(Debug)]
struct StepFactor {
    scheme: Scheme,
    beam: BandedCholesky,
    vehicle_inv: Matrix4<f64>,
}

/// Coupled vehicle–bridge integrator.
#[derive(Clone, Debug)]
pub struct CoupledIntegrator {
    pub beam: Arc<Beam>,
    beam_damping: Arc<SymBanded>,
    pub car: HalfCar,
    integrator: Integrator,
    theta: f64,
    nominal: Arc<StepFactor>,
    other: Option<Arc<StepFactor>>,
    // scratch
    p: Vec<f64>,
    q: Vec<f64>,
    rhs: Vec<f64>,
    /// Columns: z0 = B⁻¹R_b, Z_1 = B⁻¹g_1, Z_2 = B⁻¹g_2.
    work: Vec<[f64; 3]>,
}

impl CoupledIntegrator {
    pub fn new(
        beam: Arc<Beam>,
        car: HalfCar,
        integrator: Integrator,
        theta: f64,
        dt: f64,
    ) -> CoupledIntegrator {
        let beam_damping = Arc::new(beam.damping());
        let n = beam.dofs();
        let mut e = CoupledIntegrator {
            nominal: Arc::new(StepFactor {
                scheme: Scheme::new(integrator, dt, theta),
                beam: BandedCholesky::placeholder(),
                vehicle_inv: Matrix4::zeros(),
            }),
            beam,
            beam_damping,
            car,
            integrator,
            theta,
            other: None,
            p: vec![0.0; n],
            q: vec![0.0; n],
            rhs: vec![0.0; n],
            work: vec![[0.0; 3]; n],
        };
        e.nominal = Arc::new(e.factor(dt));
        e
    }

    /// All-zero state with the vehicle at `vehicle_u` (static equilibrium).
    pub fn rest_state(&self, vehicle_u: [f64; 4]) -> DynState {
        let n = self.beam.dofs();
        DynState {
            vehicle_u,
            vehicle_v: [0.0; 4],
            vehicle_a: [0.0; 4],
            beam_u: vec![0.0; n],
            beam_v: vec![0.0; n],
            beam_a: vec![0.0; n],
            beam_active: false,
        }
    }

    fn factor(&self, dt: f64) -> StepFactor {
        let scheme = Scheme::new(self.integrator, dt, self.theta);
        let b = self
            .beam
            .stiffness
            .combine(1.0, &self.beam.mass, scheme.km)
            .combine(1.0, &self.beam_damping, scheme.kc);
        let beam = b
            .cholesky()
            .expect("effective beam matrix is positive definite");
        let kv = self.car.stiffness + self.car.mass * scheme.km + self.car.damping * scheme.kc;
        let vehicle_inv = kv
            .try_inverse()
            .expect("effective vehicle matrix is invertible");
        StepFactor {
            scheme,
            beam,
            vehicle_inv,
        }
    }

    /// Makes sure a factor for `dt` exists (the nominal one or the cached other one).
    fn prepare(&mut self, dt: f64) {
        if dt != self.nominal.scheme.dt && self.other.as_ref().is_none_or(|f| f.scheme.dt != dt) {
            self.other = Some(Arc::new(self.factor(dt)));
        }
    }

    /// Wheel positions (m from the left support), front first, for the front axle at `x_front`.
    pub fn wheel_positions(&self, x_front: f64) -> [f64; 2] {
        [
            x_front,
            x_front - (self.car.axle_offset[0] - self.car.axle_offset[1]),
        ]
    }

    /// Total tyre forces (N, compression positive) for the state `s` with the front axle at
    /// `x_front` (eq. 2, 6).
    pub fn contact_forces(&self, s: &DynState, x_front: f64, road: &Profile) -> [f64; 2] {
        let xw = self.wheel_positions(x_front);
        std::array::from_fn(|i| {
            let w = self.beam.displacement_at(&s.beam_u, xw[i]);
            self.car.static_load[i]
                + self.car.tyre_stiffness[i] * (w + road.height(xw[i]) - s.vehicle_u[AXLE_DOF[i]])
        })
    }

    /// Advances `s` by `dt` with the front axle at `x_front` at the step start moving at `speed`.
    pub fn step(&mut self, s: &mut DynState, x_front: f64, speed: f64, dt: f64, road: &Profile) {
        self.prepare(dt);
        let f: &StepFactor = if dt == self.nominal.scheme.dt {
            &self.nominal
        } else {
            self.other.as_ref().expect("prepared")
        };
        let sc = &f.scheme;
        let spacing = self.car.axle_offset[0] - self.car.axle_offset[1];
        let xw = [x_front + speed * sc.tau, x_front + speed * sc.tau - spacing];
        let r = [road.height(xw[0]), road.height(xw[1])];
        let g: [PointMap; 2] = [self.beam.point(xw[0]), self.beam.point(xw[1])];
        let k = self.car.tyre_stiffness;

        let (u, v, a) = (
            Vector4::from(s.vehicle_u),
            Vector4::from(s.vehicle_v),
            Vector4::from(s.vehicle_a),
        );
        let mut rv = self.car.mass * (u * sc.m[0] + v * sc.m[1] + a * sc.m[2])
            + self.car.damping * (u * sc.c[0] + v * sc.c[1] + a * sc.c[2]);
        for i in 0..2 {
            rv[AXLE_DOF[i]] += k[i] * r[i];
        }
        let w0 = f.vehicle_inv * rv;
        let on = [!g[0].is_zero(), !g[1].is_zero()];
        if !s.beam_active && !on[0] && !on[1] {
            for d in 0..4 {
                sc.update(
                    &mut s.vehicle_u[d],
                    &mut s.vehicle_v[d],
                    &mut s.vehicle_a[d],
                    w0[d],
                );
            }
            return;
        }
        s.beam_active = true;

        // Beam right-hand side M p + C q - Σ g_i (P_i + k_i r_i), and g_1, g_2 beside it.
        let dofs = (s.beam_u.iter().zip(&s.beam_v)).zip(&s.beam_a);
        for ((p, q), ((&bu, &bv), &ba)) in self.p.iter_mut().zip(self.q.iter_mut()).zip(dofs) {
            *p = sc.m[0] * bu + sc.m[1] * bv + sc.m[2] * ba;
            *q = sc.c[0] * bu + sc.c[1] * bv + sc.c[2] * ba;
        }
        self.beam
            .mass
            .mul2_into(&self.p, &self.beam_damping, &self.q, &mut self.rhs);
        for (w, &r0) in self.work.iter_mut().zip(&self.rhs) {
            *w = [r0, 0.0, 0.0];
        }
        for i in 0..2 {
            let load = -(self.car.static_load[i] + k[i] * r[i]);
            for m in 0..4 {
                let row = &mut self.work[g[i].dofs[m]];
                row[0] += load * g[i].n[m];
                row[1 + i] += g[i].n[m];
            }
        }
        f.beam.solve3_in_place(&mut self.work);
        let col = |c: usize, gi: &PointMap| -> f64 {
            (0..4).map(|m| gi.n[m] * self.work[gi.dofs[m]][c]).sum()
        };
        let p = [col(0, &g[0]), col(0, &g[1])];
        let gm = [
            [col(1, &g[0]), col(2, &g[0])],
            [col(1, &g[1]), col(2, &g[1])],
        ];
        let h = [
            [
                f.vehicle_inv[(AXLE_DOF[0], AXLE_DOF[0])],
                f.vehicle_inv[(AXLE_DOF[0], AXLE_DOF[1])],
            ],
            [
                f.vehicle_inv[(AXLE_DOF[1], AXLE_DOF[0])],
                f.vehicle_inv[(AXLE_DOF[1], AXLE_DOF[1])],
            ],
        ];
        // A = I + G D (I - H D), b = p + G D w0_u
        let mut ihd = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                ihd[i][j] = if i == j { 1.0 } else { 0.0 } - h[i][j] * k[j];
            }
        }
        let mut am = [[0.0; 2]; 2];
        let mut b = p;
        for i in 0..2 {
            for j in 0..2 {
                am[i][j] = if i == j { 1.0 } else { 0.0 }
                    + gm[i][0] * k[0] * ihd[0][j]
                    + gm[i][1] * k[1] * ihd[1][j];
            }
            b[i] += gm[i][0] * k[0] * w0[AXLE_DOF[0]] + gm[i][1] * k[1] * w0[AXLE_DOF[1]];
        }
        let det = am[0][0] * am[1][1] - am[0][1] * am[1][0];
        let sol = [
            (b[0] * am[1][1] - am[0][1] * b[1]) / det,
            (am[0][0] * b[1] - am[1][0] * b[0]) / det,
        ];
        let mut xv = w0;
        for i in 0..2 {
            xv += f.vehicle_inv.column(AXLE_DOF[i]) * (k[i] * sol[i]);
        }
        let lambda = [
            k[0] * (sol[0] - xv[AXLE_DOF[0]]),
            k[1] * (sol[1] - xv[AXLE_DOF[1]]),
        ];
        for d in 0..4 {
            sc.update(
                &mut s.vehicle_u[d],
                &mut s.vehicle_v[d],
                &mut s.vehicle_a[d],
                xv[d],
            );
        }
        let solution = self
            .work
            .iter()
            .map(|w| w[0] - lambda[0] * w[1] - lambda[1] * w[2]);
        sc.update_all(&mut s.beam_u, &mut s.beam_v, &mut s.beam_a, solution);
    }
}

/// Midspan displacement history `(t, w_mid)` of the beam of `p` under two constant forces
/// `forces` (N, downward positive) `axle_spacing` apart moving at `speed` from the vehicle's
/// start position, using the same beam, integrator and time grid as the coupled model but no
/// vehicle dynamics (tyre stiffness 0). The check against analytic moving-load solutions.
pub fn moving_forces_midspan(
    p: &super::Params,
    forces: [f64; 2],
) -> Result<Vec<(f64, f64)>, super::ModelError> {
    p.validate()?;
    let beam = Arc::new(Beam::new(p)?);
    let mut car = HalfCar::new(p);
    car.tyre_stiffness = [0.0; 2];
    car.static_load = forces;
    car.stiffness = HalfCar::new(&super::Params {
        tyre_stiffness: [0.0; 2],
        ..p.clone()
    })
    .stiffness;
    let mut engine = CoupledIntegrator::new(beam.clone(), car, p.integrator, p.wilson_theta, p.dt);
    let mut s = engine.rest_state([0.0; 4]);
    let mut x = -p.approach_length;
    let mut out = vec![(0.0, 0.0)];
    for k in 1..=p.steps() {
        engine.step(&mut s, x, p.speed, p.dt, &Profile::Smooth);
        x += p.speed * p.dt;
        out.push((
            k as f64 * p.dt,
            beam.displacement_at(&s.beam_u, 0.5 * p.span),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Integrator, Params};
    use nalgebra::{DMatrix, DVector};

    /// One coupled step against a dense assembly and LU solve of eq. 7 at t + τ.
    #[test]
    fn schur_step_matches_dense_solve_of_the_coupled_system() {
        for integrator in [Integrator::Wilson, Integrator::Newmark] {
            let p = Params {
                elements: 8,
                integrator,
                ..Params::default()
            };
            let beam = Arc::new(Beam::new(&p).unwrap());
            let car = HalfCar::new(&p);
            let mut engine =
                CoupledIntegrator::new(beam.clone(), car.clone(), integrator, p.wilson_theta, p.dt);
            let nb = beam.dofs();
            let mut s = engine.rest_state([1e-3, -2e-4, 3e-4, -1e-4]);
            s.vehicle_v = [0.01, 0.002, -0.03, 0.02];
            s.vehicle_a = [0.1, -0.05, 0.3, 0.2];
            for i in 0..nb {
                s.beam_u[i] = 1e-4 * ((i as f64) * 0.7).sin();
                s.beam_v[i] = 1e-3 * ((i as f64) * 1.3).cos();
                s.beam_a[i] = 1e-2 * ((i as f64) * 0.4).sin();
            }
            s.beam_active = true;
            let road = Profile::Periodic {
                x0: -50.0,
                dx: 0.05,
                h: (0..4096).map(|k| 2e-3 * (k as f64 * 0.01).sin()).collect(),
            };
            let (x_front, speed) = (13.3, 20.0);
            let mut fast = s.clone();
            engine.step(&mut fast, x_front, speed, p.dt, &road);

            // Dense reference.
            let sc = Scheme::new(integrator, p.dt, p.wilson_theta);
            let n = 4 + nb;
            let mut m = DMatrix::zeros(n, n);
            let mut c = DMatrix::zeros(n, n);
            let mut k = DMatrix::zeros(n, n);
            for i in 0..4 {
                for j in 0..4 {
                    m[(i, j)] = car.mass[(i, j)];
                    c[(i, j)] = car.damping[(i, j)];
                    k[(i, j)] = car.stiffness[(i, j)];
                }
            }
            let cb = beam.damping();
            for i in 0..nb {
                for j in 0..nb {
                    m[(4 + i, 4 + j)] = beam.mass.get(i, j);
                    c[(4 + i, 4 + j)] = cb.get(i, j);
                    k[(4 + i, 4 + j)] = beam.stiffness.get(i, j);
                }
            }
            let mut r = DVector::zeros(n);
            let xw = engine.wheel_positions(x_front + speed * sc.tau);
            for w in 0..2 {
                let g = beam.point(xw[w]);
                let kt = car.tyre_stiffness[w];
                let rh = road.height(xw[w]);
                let u = AXLE_DOF[w];
                r[u] += kt * rh;
                for a in 0..4 {
                    let ia = 4 + g.dofs[a];
                    r[ia] -= g.n[a] * (car.static_load[w] + kt * rh);
                    k[(u, ia)] -= kt * g.n[a];
                    k[(ia, u)] -= kt * g.n[a];
                    for b in 0..4 {
                        k[(ia, 4 + g.dofs[b])] += kt * g.n[a] * g.n[b];
                    }
                }
            }
            let cat = |v: &[f64; 4], b: &[f64]| {
                DVector::from_iterator(n, v.iter().copied().chain(b.iter().copied()))
            };
            let (u, v, a) = (
                cat(&s.vehicle_u, &s.beam_u),
                cat(&s.vehicle_v, &s.beam_v),
                cat(&s.vehicle_a, &s.beam_a),
            );
            let rhs = r
                + &m * (&u * sc.m[0] + &v * sc.m[1] + &a * sc.m[2])
                + &c * (&u * sc.c[0] + &v * sc.c[1] + &a * sc.c[2]);
            let kh = k + &m * sc.km + &c * sc.kc;
            let u_tau = kh.lu().solve(&rhs).unwrap();
            for i in 0..n {
                let (mut uu, mut vv, mut aa) = (u[i], v[i], a[i]);
                sc.update(&mut uu, &mut vv, &mut aa, u_tau[i]);
                let (fu, fv) = if i < 4 {
                    (fast.vehicle_u[i], fast.vehicle_v[i])
                } else {
                    (fast.beam_u[i - 4], fast.beam_v[i - 4])
                };
                assert!(
                    (fu - uu).abs() < 1e-12 * u.amax().max(1e-3),
                    "{integrator:?} dof {i}: {fu} vs {uu}"
                );
                assert!(
                    (fv - vv).abs() < 1e-9 * v.amax().max(1e-2),
                    "{integrator:?} dof {i}: {fv} vs {vv}"
                );
            }
        }
    }
}
