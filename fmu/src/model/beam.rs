//! Simply supported Euler–Bernoulli FE beam (paper section 2.1, eq. 1, 3, 4): Hermite cubic
//! elements with 2 DOFs per node (w up-positive, θ = dw/dx), consistent mass, stiffness with the
//! Sinha crack integrated exactly, Rayleigh damping `C = alpha M + beta K` fitted to the first two
//! modes of the beam being simulated.
//!
//! The supports remove w at both end nodes, so `n` elements have `2 n` free DOFs, ordered
//! `θ0, w1, θ1, …, w(n-1), θ(n-1), θn`; the matrices are banded with half-bandwidth 3.

use super::banded::{BandedCholesky, SymBanded};
use super::params::Params;
use super::ranges::ParamError;
use super::sinha_crack::{hermite_shape, SinhaCrack};

/// The FE beam: constant matrices and Rayleigh coefficients.
#[derive(Clone, Debug)]
pub struct Beam {
    /// Span L, m.
    pub span: f64,
    /// Number of elements.
    pub elements: usize,
    /// Element length L / n, m.
    pub element_length: f64,
    /// Consistent mass matrix M_b (free DOFs).
    pub mass: SymBanded,
    /// Stiffness matrix K_b (free DOFs).
    pub stiffness: SymBanded,
    /// Rayleigh mass coefficient alpha, 1/s (eq. 4).
    pub alpha: f64,
    /// Rayleigh stiffness coefficient beta, s (eq. 4).
    pub beta: f64,
    /// First two circular natural frequencies ω1, ω2 of this (possibly cracked) beam, rad/s.
    pub omega12: [f64; 2],
}

/// Interpolation (and, transposed, load-distribution) vector of one point on the beam: the
/// Hermite shape functions of the element under it on that element's 4 free DOFs — the rows
/// of N_b in eq. 1–3. All zero off the bridge (x <= 0 or x >= L).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PointMap {
    pub dofs: [usize; 4],
    pub n: [f64; 4],
}

impl PointMap {
    #[inline]
    pub fn is_zero(&self) -> bool {
        self.n == [0.0; 4]
    }
    /// Value at the point of the field with free-DOF values `u` (m).
    #[inline]
    pub fn dot(&self, u: &[f64]) -> f64 {
        self.n[0] * u[self.dofs[0]]
            + self.n[1] * u[self.dofs[1]]
            + self.n[2] * u[self.dofs[2]]
            + self.n[3] * u[self.dofs[3]]
    }
    /// `f += scale * N` (a point force `scale` distributed to the nodes).
    pub fn add_scaled_to(&self, scale: f64, f: &mut [f64]) {
        for k in 0..4 {
            f[self.dofs[k]] += scale * self.n[k];
        }
    }
}

impl Beam {
    /// Builds the beam of `p` (parameters must be valid: see [`Params::validate`]).
    pub fn new(p: &Params) -> Result<Beam, ParamError> {
        let n = p.elements;
        let h = p.span / n as f64;
        let crack = SinhaCrack::new(p.inertia, p.depth, p.crack_position, p.damage);
        let dofs = 2 * n;
        let mut mass = SymBanded::zeros(dofs);
        let mut stiffness = SymBanded::zeros(dofs);
        let m = p.density * p.area * h / 420.0;
        let me = [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ];
        for e in 0..n {
            let ke = crack.element_stiffness(p.youngs_modulus, e as f64 * h, h);
            let map = element_dofs(n, e);
            for a in 0..4 {
                for b in 0..=a {
                    if let (Some(i), Some(j)) = (map[a], map[b]) {
                        mass.add(i, j, m * me[a][b]);
                        stiffness.add(i, j, ke[a][b]);
                    }
                }
            }
        }
        let mut beam = Beam {
            span: p.span,
            elements: n,
            element_length: h,
            mass,
            stiffness,
            alpha: 0.0,
            beta: 0.0,
            omega12: [0.0; 2],
        };
        let f = beam.natural_frequencies(2);
        let w = [
            2.0 * std::f64::consts::PI * f[0],
            2.0 * std::f64::consts::PI * f[1],
        ];
        beam.omega12 = w;
        beam.alpha = 2.0 * p.damping_ratio * w[0] * w[1] / (w[0] + w[1]);
        beam.beta = 2.0 * p.damping_ratio / (w[0] + w[1]);
        Ok(beam)
    }

    /// Number of free DOFs (2 × elements).
    pub fn dofs(&self) -> usize {
        self.mass.dim()
    }

    /// Damping matrix C_b = alpha M_b + beta K_b (eq. 4).
    pub fn damping(&self) -> SymBanded {
        self.mass.combine(self.alpha, &self.stiffness, self.beta)
    }

    /// The [`PointMap`] of position `x` (m from the left support).
    #[inline]
    pub fn point(&self, x: f64) -> PointMap {
        if !(x > 0.0 && x < self.span) {
            return PointMap::default();
        }
        let u = x / self.element_length;
        // u > 0 (x > 0 above): the truncating cast is the floor (and saturates as it would).
        let e = (u as usize).min(self.elements - 1);
        let xi = u - e as f64;
        let shape = hermite_shape(xi, self.element_length);
        let map = element_dofs(self.elements, e);
        let mut pm = PointMap::default();
        for k in 0..4 {
            if let Some(i) = map[k] {
                pm.dofs[k] = i;
                pm.n[k] = shape[k];
            }
        }
        pm
    }

    /// Displacement (m, up-positive) at `x` of the nodal displacement vector `u`.
    #[inline]
    pub fn displacement_at(&self, u: &[f64], x: f64) -> f64 {
        self.point(x).dot(u)
    }

    /// Nodal displacements of the static problem `K u = sum N(x_i) F_i` for point forces
    /// `(x_i, F_i)`, F up-positive in N.
    ///
    /// Hermite elements are exact at the nodes for point loads: the whole vehicle weight
    /// (190 314 N) at midspan deflects it by `P L^3 / 48 E I` = 2.7190 mm.
    ///
    /// ```rust
    /// use fmu::model::{beam::Beam, Params};
    ///
    /// let p = Params::default();
    /// let beam = Beam::new(&p).unwrap();
    /// let u = beam.static_deflection(&[(10.0, -190_314.0)]);
    /// let w = beam.displacement_at(&u, 10.0);
    /// assert!((w - -2.7190e-3).abs() < 5e-8, "{w}");
    /// ```
    pub fn static_deflection(&self, forces: &[(f64, f64)]) -> Vec<f64> {
        let mut f = vec![0.0; self.dofs()];
        for &(x, force) in forces {
            self.point(x).add_scaled_to(force, &mut f);
        }
        self.stiffness
            .cholesky()
            .expect("beam stiffness is positive definite")
            .solve_in_place(&mut f);
        f
    }

    /// The lowest `count` undamped natural frequencies in Hz (`K φ = ω² M φ`), by subspace
    /// iteration with banded solves (converged to ~1e-13 relative).
    ///
    /// The paper's healthy 20 m beam against Euler-Bernoulli,
    /// `f_n = (n pi / L)^2 sqrt(E I / m) / 2 pi` = 4.28799, 17.15194, 38.59187 Hz:
    ///
    /// ```rust
    /// use fmu::model::{beam::Beam, Params};
    ///
    /// let f = Beam::new(&Params::default()).unwrap().natural_frequencies(3);
    /// for (fe, analytic) in f.iter().zip([4.28799, 17.15194, 38.59187]) {
    ///     assert!((fe / analytic - 1.0).abs() < 1e-4, "{fe} vs {analytic}");
    /// }
    /// ```
    pub fn natural_frequencies(&self, count: usize) -> Vec<f64> {
        let n = self.dofs();
        let count = count.min(n);
        let values = if n <= 2 * count + 16 {
            None
        } else {
            lowest_eigenvalues(&self.stiffness, &self.mass, count, self.span, self.elements)
        };
        values
            .unwrap_or_else(|| dense_lowest_eigenvalues(&self.stiffness, &self.mass, count))
            .into_iter()
            .map(|l| l.sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }
}

/// Free-DOF indices of element `e`'s (w1, θ1, w2, θ2); `None` for a supported w.
fn element_dofs(n: usize, e: usize) -> [Option<usize>; 4] {
    let free = |full: usize| -> Option<usize> {
        if full == 0 || full == 2 * n {
            None
        } else if full < 2 * n {
            Some(full - 1)
        } else {
            Some(full - 2)
        }
    };
    [
        free(2 * e),
        free(2 * e + 1),
        free(2 * e + 2),
        free(2 * e + 3),
    ]
}

/// Lowest `count` eigenvalues of `K x = λ M x` by a dense solve (small beams and checks):
/// `L⁻¹ K L⁻ᵀ` with `M = L Lᵀ`.
pub fn dense_lowest_eigenvalues(k: &SymBanded, m: &SymBanded, count: usize) -> Vec<f64> {
    let l = m
        .to_dense()
        .cholesky()
        .expect("consistent mass matrix is positive definite")
        .l();
    let linv = l.try_inverse().expect("invertible");
    let a = &linv * k.to_dense() * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut values: Vec<f64> = nalgebra::SymmetricEigen::new(a)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    values.sort_by(f64::total_cmp);
    values.truncate(count);
    values
}

/// Lowest `count` eigenvalues of `K x = λ M x` by subspace iteration, starting from the
/// simply-supported sine modes sampled at the nodes; `None` if the Ritz basis degenerates.
fn lowest_eigenvalues(
    k: &SymBanded,
    m: &SymBanded,
    count: usize,
    span: f64,
    elements: usize,
) -> Option<Vec<f64>> {
    use nalgebra::{DMatrix, SymmetricEigen};
    let n = k.dim();
    let q = (count + 4).min(n);
    let factor: BandedCholesky = k.cholesky().expect("beam stiffness is positive definite");
    let h = span / elements as f64;
    // Start vectors: sin(j π x / L) and its slope at the free DOFs.
    let mut x = DMatrix::<f64>::zeros(n, q);
    for j in 0..q {
        let kj = (j + 1) as f64 * std::f64::consts::PI / span;
        for node in 0..=elements {
            let xn = node as f64 * h;
            let full_w = 2 * node;
            let full_t = 2 * node + 1;
            for (full, v) in [(full_w, (kj * xn).sin()), (full_t, kj * (kj * xn).cos())] {
                let idx = if full == 0 || full == 2 * elements {
                    None
                } else if full < 2 * elements {
                    Some(full - 1)
                } else {
                    Some(full - 2)
                };
                if let Some(i) = idx {
                    x[(i, j)] = v;
                }
            }
        }
    }
    let mut previous = vec![f64::INFINITY; count];
    let mut col = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    for _ in 0..100 {
        // Y = K^-1 M X; then K Y = M X exactly, so the Ritz stiffness is Y^T (M X) (no
        // round-off from the stiff K).
        let mut y = DMatrix::<f64>::zeros(n, q);
        let mut mx = DMatrix::<f64>::zeros(n, q);
        let mut my = DMatrix::<f64>::zeros(n, q);
        for j in 0..q {
            col.copy_from_slice(x.column(j).as_slice());
            m.mul_into(&col, &mut tmp);
            mx.column_mut(j).copy_from_slice(&tmp);
            factor.solve_in_place(&mut tmp);
            y.column_mut(j).copy_from_slice(&tmp);
            m.mul_into(&tmp, &mut col);
            my.column_mut(j).copy_from_slice(&col);
        }
        let kr = y.transpose() * &mx;
        let mr = y.transpose() * &my;
        let mr = (&mr + mr.transpose()) * 0.5;
        let kr = (&kr + kr.transpose()) * 0.5;
        let l = mr
            .cholesky()
            .expect("Ritz mass matrix positive definite")
            .l();
        let linv = l.clone().try_inverse().expect("invertible");
        let a = &linv * kr * linv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let eig = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..q).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let vecs = linv.transpose() * &eig.eigenvectors;
        let mut xn = DMatrix::<f64>::zeros(n, q);
        for (c, &i) in order.iter().enumerate() {
            let v = &y * vecs.column(i);
            xn.column_mut(c).copy_from(&v);
        }
        x = xn;
        let values: Vec<f64> = order
            .iter()
            .take(count)
            .map(|&i| eig.eigenvalues[i])
            .collect();
        let converged = values
            .iter()
            .zip(&previous)
            .all(|(v, p)| ((v - p) / v).abs() < 1e-12);
        previous = values;
        if converged {
            break;
        }
    }
    previous
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
        .then_some(previous)
}
