//! 4-DOF half-car (paper section 2.2, eq. 5, Table 1): DOFs `[bounce y_s, pitch θ_s, axle hop
//! y_u1 (front), axle hop y_u2 (rear)]`, measured from the static equilibrium on a level rigid
//! road (up-positive, pitch nose-up). The CG is midway between the axles.
//!
//! The pitch inertia (24 000 kg m² by default) is not given by the paper; it is our choice for an
//! 18 t two-axle body. The tyre is a linear spring that always stays in contact: loss of contact
//! (a negative total tyre force) is **not modelled** — the forces are reported as computed.

use super::params::Params;
use nalgebra::{Matrix4, Vector4};

/// Number of vehicle DOFs.
pub const VEHICLE_DOFS: usize = 4;
/// Index of the axle-hop DOFs (front, rear) in the vehicle DOF vector.
pub const AXLE_DOF: [usize; 2] = [2, 3];

/// Vehicle matrices and static loads.
#[derive(Clone, Debug, PartialEq)]
pub struct HalfCar {
    /// M_v = diag(m_s, J, m_u1, m_u2).
    pub mass: Matrix4<f64>,
    /// C_v (suspension dampers only).
    pub damping: Matrix4<f64>,
    /// K_v (suspension springs and the tyre springs to the ground/bridge surface).
    pub stiffness: Matrix4<f64>,
    /// Tyre stiffnesses k_t1, k_t2, N/m.
    pub tyre_stiffness: [f64; 2],
    /// Axle offsets from the CG, m (front +s/2, rear -s/2).
    pub axle_offset: [f64; 2],
    /// Static axle loads P1, P2 (eq. 2), N, compression positive.
    pub static_load: [f64; 2],
}

impl HalfCar {
    pub fn new(p: &Params) -> HalfCar {
        let e = [p.axle_spacing / 2.0, -p.axle_spacing / 2.0];
        let mut k = Matrix4::zeros();
        let mut c = Matrix4::zeros();
        for i in 0..2 {
            // Suspension i connects body point (y_s + e_i θ) to axle i.
            let v = {
                let mut v = Vector4::zeros();
                v[0] = 1.0;
                v[1] = e[i];
                v[AXLE_DOF[i]] = -1.0;
                v
            };
            k += v * v.transpose() * p.suspension_stiffness[i];
            c += v * v.transpose() * p.suspension_damping[i];
            k[(AXLE_DOF[i], AXLE_DOF[i])] += p.tyre_stiffness[i];
        }
        let mass = Matrix4::from_diagonal(&Vector4::new(
            p.body_mass,
            p.pitch_inertia,
            p.axle_mass[0],
            p.axle_mass[1],
        ));
        // The CG is midway: each axle carries half the body plus its own mass.
        let static_load = [
            (0.5 * p.body_mass + p.axle_mass[0]) * p.gravity,
            (0.5 * p.body_mass + p.axle_mass[1]) * p.gravity,
        ];
        HalfCar {
            mass,
            damping: c,
            stiffness: k,
            tyre_stiffness: p.tyre_stiffness,
            axle_offset: e,
            static_load,
        }
    }

    /// Static equilibrium `K_v y = [0, 0, k_t1 r1, k_t2 r2]` with the tyres on a rigid surface at
    /// heights `r` (m) under the axles.
    pub fn static_equilibrium(&self, r: [f64; 2]) -> [f64; 4] {
        let mut f = Vector4::zeros();
        for i in 0..2 {
            f[AXLE_DOF[i]] = self.tyre_stiffness[i] * r[i];
        }
        let y = self
            .stiffness
            .lu()
            .solve(&f)
            .expect("vehicle stiffness is non-singular");
        [y[0], y[1], y[2], y[3]]
    }

    /// Undamped natural frequencies (Hz, ascending) with the tyres on a rigid road.
    pub fn natural_frequencies(&self) -> [f64; 4] {
        let minv_sqrt = self.mass.map_diagonal(|m| 1.0 / m.sqrt());
        let d = Matrix4::from_diagonal(&minv_sqrt);
        let a = d * self.stiffness * d;
        let eig = nalgebra::SymmetricEigen::new((a + a.transpose()) * 0.5);
        let mut f: Vec<f64> = eig
            .eigenvalues
            .iter()
            .map(|l| l.sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        f.sort_by(f64::total_cmp);
        [f[0], f[1], f[2], f[3]]
    }
}
