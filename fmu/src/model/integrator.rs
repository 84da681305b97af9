//! Time integration of the coupled system (eq. 7): Wilson-θ (paper, θ = 1.420815; Bathe &
//! Wilson 1976) or Newmark average acceleration (γ = 1/2, β = 1/4).
//!
//! Both are written as "enforce the equation of motion at t + τ":
//! `K̂ u_τ = R(t+τ) + M (m0 u + m1 v + m2 a) + C (c0 u + c1 v + c2 a)`,
//! `K̂ = K(t+τ) + km M + kc C`, followed by the scheme's update to t + Δt.
//! Wilson: τ = θ Δt; Newmark: τ = Δt. Loads and contact positions are evaluated at t + τ
//! (no iteration).

use super::params::Integrator;

/// Coefficients of one step of length `dt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scheme {
    pub kind: Integrator,
    pub dt: f64,
    /// θ (1 for Newmark).
    pub theta: f64,
    /// Time at which the equation is enforced, relative to the step start, s.
    pub tau: f64,
    pub km: f64,
    pub kc: f64,
    pub m: [f64; 3],
    pub c: [f64; 3],
    /// `a(t+Δt) = ua[0] (u_τ - u) + ua[1] v + ua[2] a`.
    ua: [f64; 3],
}

impl Scheme {
    pub fn new(kind: Integrator, dt: f64, theta: f64) -> Scheme {
        match kind {
            Integrator::Wilson => {
                let tau = theta * dt;
                Scheme {
                    kind,
                    dt,
                    theta,
                    tau,
                    km: 6.0 / (tau * tau),
                    kc: 3.0 / tau,
                    m: [6.0 / (tau * tau), 6.0 / tau, 2.0],
                    c: [3.0 / tau, 2.0, 0.5 * tau],
                    ua: [
                        6.0 / (theta * tau * tau),
                        -6.0 / (theta * tau),
                        1.0 - 3.0 / theta,
                    ],
                }
            }
            Integrator::Newmark => Scheme {
                kind,
                dt,
                theta: 1.0,
                tau: dt,
                km: 4.0 / (dt * dt),
                kc: 2.0 / dt,
                m: [4.0 / (dt * dt), 4.0 / dt, 1.0],
                c: [2.0 / dt, 1.0, 0.0],
                ua: [4.0 / (dt * dt), -4.0 / dt, -1.0],
            },
        }
    }

    /// Updates one DOF from (u, v, a) at t and u_τ to t + Δt.
    #[inline]
    pub fn update(&self, u: &mut f64, v: &mut f64, a: &mut f64, u_tau: f64) {
        self.update_all(
            std::slice::from_mut(u),
            std::slice::from_mut(v),
            std::slice::from_mut(a),
            std::iter::once(u_tau),
        );
    }

    /// Updates whole vectors from (u, v, a) at t and u_τ to t + Δt (scheme chosen once).
    pub fn update_all(
        &self,
        u: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
        u_tau: impl Iterator<Item = f64>,
    ) {
        let dt = self.dt;
        let ua = self.ua;
        let it = u.iter_mut().zip(v.iter_mut()).zip(a.iter_mut()).zip(u_tau);
        match self.kind {
            Integrator::Wilson => {
                for (((u, v), a), ut) in it {
                    let a_new = ua[0] * (ut - *u) + ua[1] * *v + ua[2] * *a;
                    let v_new = *v + 0.5 * dt * (a_new + *a);
                    let u_new = *u + dt * *v + dt * dt / 6.0 * (a_new + 2.0 * *a);
                    *u = u_new;
                    *v = v_new;
                    *a = a_new;
                }
            }
            Integrator::Newmark => {
                for (((u, v), a), ut) in it {
                    let a_new = ua[0] * (ut - *u) + ua[1] * *v + ua[2] * *a;
                    *v += 0.5 * dt * (*a + a_new);
                    *u = ut;
                    *a = a_new;
                }
            }
        }
    }
}
