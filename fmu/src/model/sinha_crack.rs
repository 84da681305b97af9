//! Sinha et al. (2002) crack model (paper section 3): the second moment of area drops linearly
//! from I0 to Ic at the crack over a zone of half-length lc = 1.5 d either side of it,
//! `I(x) = I0 - (I0 - Ic) (1 - |x - xc| / lc)` for `|x - xc| <= lc`, `Ic = I0 (1 - delta)^3`,
//! delta = crack depth / beam depth.
//!
//! The element stiffness `K_ab = ∫ E I(x) N_a''(x) N_b''(x) dx` has a piecewise-cubic integrand;
//! it is integrated exactly by splitting the element at the kinks `xc - lc`, `xc`, `xc + lc`
//! and using 2-point Gauss–Legendre on each piece (sampling I at element midpoints would be
//! wrong by several per cent in f1).

/// Second moment of area along a Sinha-cracked beam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SinhaCrack {
    /// Healthy second moment of area I0, m^4.
    pub inertia: f64,
    /// Crack position xc from the left support, m.
    pub position: f64,
    /// Half-length of the reduced-stiffness zone lc = 1.5 d, m.
    pub half_length: f64,
    /// Second moment of area at the crack, Ic = I0 (1 - delta)^3, m^4.
    pub cracked_inertia: f64,
}

impl SinhaCrack {
    /// `depth` d in m, `damage` delta in [0, 1).
    pub fn new(inertia: f64, depth: f64, position: f64, damage: f64) -> Self {
        SinhaCrack {
            inertia,
            position,
            half_length: 1.5 * depth,
            cracked_inertia: inertia * (1.0 - damage).powi(3),
        }
    }

    /// I(x) in m^4.
    pub fn inertia_at(&self, x: f64) -> f64 {
        let r = (x - self.position).abs();
        if r >= self.half_length {
            self.inertia
        } else {
            self.inertia - (self.inertia - self.cracked_inertia) * (1.0 - r / self.half_length)
        }
    }

    /// Hermite element stiffness matrix (DOFs w1, θ1, w2, θ2) of the element `[x0, x0 + h]`
    /// with Young's modulus `e`, integrated exactly.
    pub fn element_stiffness(&self, e: f64, x0: f64, h: f64) -> [[f64; 4]; 4] {
        let x1 = x0 + h;
        let mut cuts = vec![x0];
        for k in [
            self.position - self.half_length,
            self.position,
            self.position + self.half_length,
        ] {
            if k > x0 && k < x1 {
                cuts.push(k);
            }
        }
        cuts.push(x1);
        let g = 0.5 / 3f64.sqrt();
        let mut k = [[0.0; 4]; 4];
        for piece in cuts.windows(2) {
            let (a, b) = (piece[0], piece[1]);
            let half = 0.5 * (b - a);
            for xi in [0.5 - g, 0.5 + g] {
                let x = a + 2.0 * half * xi;
                let d2 = hermite_second_derivatives((x - x0) / h, h);
                let w = half * e * self.inertia_at(x); // Gauss weight 1 on [-1, 1] -> half
                for (i, row) in k.iter_mut().enumerate() {
                    for (j, kij) in row.iter_mut().enumerate() {
                        *kij += w * d2[i] * d2[j];
                    }
                }
            }
        }
        k
    }
}

/// Hermite cubic shape functions at ξ in [0, 1] of an element of length h
/// (w1, θ1, w2, θ2; θ = dw/dx).
pub fn hermite_shape(xi: f64, h: f64) -> [f64; 4] {
    let xi2 = xi * xi;
    let xi3 = xi2 * xi;
    [
        1.0 - 3.0 * xi2 + 2.0 * xi3,
        h * (xi - 2.0 * xi2 + xi3),
        3.0 * xi2 - 2.0 * xi3,
        h * (xi3 - xi2),
    ]
}

/// d²N/dx² of the Hermite shape functions, 1/m (per unit DOF).
pub fn hermite_second_derivatives(xi: f64, h: f64) -> [f64; 4] {
    [
        (-6.0 + 12.0 * xi) / (h * h),
        (-4.0 + 6.0 * xi) / h,
        (6.0 - 12.0 * xi) / (h * h),
        (-2.0 + 6.0 * xi) / h,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn healthy_element_is_the_textbook_matrix() {
        let c = SinhaCrack::new(0.3333, 1.0, 13.5, 0.0);
        let (e, h) = (35e9, 1.0);
        let k = c.element_stiffness(e, 2.0, h);
        let ei = e * 0.3333 / (h * h * h);
        let want = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        for i in 0..4 {
            for j in 0..4 {
                assert!((k[i][j] - ei * want[i][j]).abs() < 1e-6 * ei, "{i}{j}");
            }
        }
    }

    #[test]
    fn cracked_element_matches_fine_quadrature() {
        let c = SinhaCrack::new(0.3333, 1.0, 13.5, 0.4);
        let k = c.element_stiffness(35e9, 13.0, 1.0);
        // Midpoint rule with 200 000 points as an independent reference.
        let n = 200_000;
        let mut r = [[0.0; 4]; 4];
        for s in 0..n {
            let xi = (s as f64 + 0.5) / n as f64;
            let d2 = hermite_second_derivatives(xi, 1.0);
            let w = 35e9 * c.inertia_at(13.0 + xi) / n as f64;
            for i in 0..4 {
                for j in 0..4 {
                    r[i][j] += w * d2[i] * d2[j];
                }
            }
        }
        for i in 0..4 {
            for j in 0..4 {
                assert!(
                    (k[i][j] - r[i][j]).abs() < 1e-7 * 35e9 * 0.3333 * 12.0,
                    "{i}{j}"
                );
            }
        }
    }
}
