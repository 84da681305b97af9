//! Symmetric banded matrices with half-bandwidth 3 (the Hermite beam's DOF coupling) and their
//! Cholesky factorisation. Cost of a solve is O(n), not O(n^2).

/// Half-bandwidth of the Hermite beam matrices: an element couples 4 consecutive DOFs.
pub const HALF_BANDWIDTH: usize = 3;
const B: usize = HALF_BANDWIDTH;
// The unrolled loops below are written for B = 3.
const _: () = assert!(B == 3);

/// Symmetric banded matrix stored by its lower band: `lower[i][k] = A[i][i - k]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SymBanded {
    lower: Vec<[f64; B + 1]>,
}

impl SymBanded {
    pub fn zeros(n: usize) -> Self {
        SymBanded {
            lower: vec![[0.0; B + 1]; n],
        }
    }
    pub fn dim(&self) -> usize {
        self.lower.len()
    }
    /// Entry (i, j) (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > B {
            0.0
        } else {
            self.lower[i][i - j]
        }
    }
    /// Adds `value` to entry (i, j) and, by symmetry, (j, i). Panics outside the band (a bug).
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        assert!(i - j <= B, "entry ({i}, {j}) outside the band");
        self.lower[i][i - j] += value;
    }
    /// `a * self + b * other`.
    pub fn combine(&self, a: f64, other: &SymBanded, b: f64) -> SymBanded {
        SymBanded {
            lower: self
                .lower
                .iter()
                .zip(&other.lower)
                .map(|(x, y)| std::array::from_fn(|k| a * x[k] + b * y[k]))
                .collect(),
        }
    }
    /// `y = self * x`.
    pub fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        let n = self.dim();
        debug_assert!(x.len() == n && y.len() == n);
        for i in 0..n {
            let row = &self.lower[i];
            let mut acc = row[0] * x[i];
            for k in 1..=B.min(i) {
                acc += row[k] * x[i - k];
            }
            for k in 1..=B.min(n - 1 - i) {
                acc += self.lower[i + k][k] * x[i + k];
            }
            y[i] = acc;
        }
    }
    /// `y = self * p + other * q` in one pass (same dimension).
    pub fn mul2_into(&self, p: &[f64], other: &SymBanded, q: &[f64], y: &mut [f64]) {
        let n = self.dim();
        assert!(p.len() == n && q.len() == n && y.len() == n && other.dim() == n);
        let (a, b) = (&self.lower, &other.lower);
        // y_i = sum over the band; lower part from row i, upper part from rows i+1..i+3.
        // Rows with the whole band (B..n-B) read a window of 2B + 1 rows centred on i; the
        // first and last B rows the general loops. The same sums in the same order.
        #[inline(always)]
        fn edge(a: &[[f64; B + 1]], b: &[[f64; B + 1]], p: &[f64], q: &[f64], i: usize) -> f64 {
            let n = a.len();
            let mut acc = a[i][0] * p[i] + b[i][0] * q[i];
            for k in 1..=B.min(i) {
                acc += a[i][k] * p[i - k] + b[i][k] * q[i - k];
            }
            for k in 1..=B.min(n - 1 - i) {
                acc += a[i + k][k] * p[i + k] + b[i + k][k] * q[i + k];
            }
            acc
        }
        let head = B.min(n);
        let tail = n.saturating_sub(B).max(head);
        for (i, yi) in y.iter_mut().enumerate().take(head) {
            *yi = edge(a, b, p, q, i);
        }
        for (yi, i) in y[head..tail].iter_mut().zip(head..) {
            let w = i - B..=i + B;
            let (a, b, p, q) = (&a[w.clone()], &b[w.clone()], &p[w.clone()], &q[w]);
            let mut acc = a[3][0] * p[3] + b[3][0] * q[3];
            acc += a[3][1] * p[2] + b[3][1] * q[2];
            acc += a[3][2] * p[1] + b[3][2] * q[1];
            acc += a[3][3] * p[0] + b[3][3] * q[0];
            acc += a[4][1] * p[4] + b[4][1] * q[4];
            acc += a[5][2] * p[5] + b[5][2] * q[5];
            acc += a[6][3] * p[6] + b[6][3] * q[6];
            *yi = acc;
        }
        for (i, yi) in y.iter_mut().enumerate().skip(tail) {
            *yi = edge(a, b, p, q, i);
        }
    }

    /// Dense copy (tests and small problems).
    pub fn to_dense(&self) -> nalgebra::DMatrix<f64> {
        let n = self.dim();
        nalgebra::DMatrix::from_fn(n, n, |i, j| self.get(i, j))
    }
    /// Cholesky factor `L L^T`; `None` if the matrix is not positive definite.
    pub fn cholesky(&self) -> Option<BandedCholesky> {
        let n = self.dim();
        let mut l = vec![[0.0; B + 1]; n];
        let mut inv_diag = vec![0.0; n];
        for i in 0..n {
            let first = i.saturating_sub(B);
            for j in first..=i {
                let mut sum = self.lower[i][i - j];
                for p in first.max(j.saturating_sub(B))..j {
                    sum -= l[i][i - p] * l[j][j - p];
                }
                if j == i {
                    if sum.is_nan() || sum <= 0.0 || sum.is_infinite() {
                        return None;
                    }
                    l[i][0] = sum.sqrt();
                    inv_diag[i] = 1.0 / l[i][0];
                } else {
                    l[i][i - j] = sum * inv_diag[j];
                }
            }
        }
        let fwd = (0..n)
            .map(|i| {
                std::array::from_fn(|k| {
                    if k == 0 {
                        inv_diag[i]
                    } else {
                        l[i][k] * inv_diag[i]
                    }
                })
            })
            .collect();
        let bwd = (0..n)
            .map(|i| {
                std::array::from_fn(|k| {
                    if k == 0 {
                        inv_diag[i]
                    } else if i + k < n {
                        l[i + k][k] * inv_diag[i]
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        Some(BandedCholesky {
            l,
            inv_diag,
            fwd,
            bwd,
        })
    }
}

/// Banded Cholesky factor of a [`SymBanded`] matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct BandedCholesky {
    l: Vec<[f64; B + 1]>,
    inv_diag: Vec<f64>,
    /// `[1/L_ii, L_i,i-1/L_ii, L_i,i-2/L_ii, L_i,i-3/L_ii]` (forward substitution).
    fwd: Vec<[f64; B + 1]>,
    /// `[1/L_ii, L_i+1,i/L_ii, L_i+2,i/L_ii, L_i+3,i/L_ii]` (back substitution).
    bwd: Vec<[f64; B + 1]>,
}

impl BandedCholesky {
    /// Solves `A X = B` in place for three right-hand sides stored row by row (`b[i][c]`).
    /// The three recurrences run interleaved, with the row scaling folded into the factors
    /// and the latest unknown subtracted last (short dependency chain per row).
    pub fn solve3_in_place(&self, b: &mut [[f64; 3]]) {
        let n = self.dim();
        assert_eq!(b.len(), n);
        let (fwd, bwd) = (&self.fwd, &self.bwd);
        // The first rows have fewer than B predecessors (the general loop); from row B on
        // every row has all B, kept in registers (`w[k - 1]` = row i - k): the same
        // operations in the same order.
        let head = B.min(n);
        for i in 0..head {
            let f = fwd[i];
            let mut acc = [b[i][0] * f[0], b[i][1] * f[0], b[i][2] * f[0]];
            for k in (1..=i).rev() {
                let prev = b[i - k];
                for c in 0..3 {
                    acc[c] -= f[k] * prev[c];
                }
            }
            b[i] = acc;
        }
        if n > B {
            let mut w = [b[B - 1], b[B - 2], b[B - 3]];
            for (row, f) in b[B..].iter_mut().zip(&fwd[B..]) {
                *row = row3(*row, f, &w);
                w = [*row, w[0], w[1]];
            }
        }
        let tail = n.saturating_sub(B);
        for i in (tail..n).rev() {
            let g = bwd[i];
            let mut acc = [b[i][0] * g[0], b[i][1] * g[0], b[i][2] * g[0]];
            for k in (1..n - i).rev() {
                let next = b[i + k];
                for c in 0..3 {
                    acc[c] -= g[k] * next[c];
                }
            }
            b[i] = acc;
        }
        if n > B {
            let mut w = [b[tail], b[tail + 1], b[tail + 2]];
            for (row, g) in b[..tail].iter_mut().zip(&bwd[..tail]).rev() {
                *row = row3(*row, g, &w);
                w = [*row, w[0], w[1]];
            }
        }
    }

    pub fn dim(&self) -> usize {
        self.l.len()
    }
    /// Solves `A x = b` in place (`b` becomes `x`).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.dim();
        debug_assert_eq!(b.len(), n);
        for i in 0..n {
            let row = &self.l[i];
            let mut acc = b[i];
            for k in 1..=B.min(i) {
                acc -= row[k] * b[i - k];
            }
            b[i] = acc * self.inv_diag[i];
        }
        for i in (0..n).rev() {
            let mut acc = b[i];
            for k in 1..=B.min(n - 1 - i) {
                acc -= self.l[i + k][k] * b[i + k];
            }
            b[i] = acc * self.inv_diag[i];
        }
    }
}

/// One full row of [`BandedCholesky::solve3_in_place`]: `x f[0] - f[3] w[2] - f[2] w[1] -
/// f[1] w[0]` per column, in that order (`w[k - 1]`: the row k away).
#[inline(always)]
fn row3(x: [f64; 3], f: &[f64; B + 1], w: &[[f64; 3]; B]) -> [f64; 3] {
    let mut acc = [x[0] * f[0], x[1] * f[0], x[2] * f[0]];
    for k in (1..=B).rev() {
        for c in 0..3 {
            acc[c] -= f[k] * w[k - 1][c];
        }
    }
    acc
}

impl BandedCholesky {
    /// An empty factor (dimension 0), replaced before use.
    pub(crate) fn placeholder() -> Self {
        BandedCholesky {
            l: Vec::new(),
            inv_diag: Vec::new(),
            fwd: Vec::new(),
            bwd: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solve_matches_dense() {
        let n = 9;
        let mut a = SymBanded::zeros(n);
        for i in 0..n {
            a.add(i, i, 10.0 + i as f64);
            for k in 1..=B.min(i) {
                a.add(i, i - k, 1.0 / (1.0 + k as f64 + i as f64));
            }
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut x = b.clone();
        a.cholesky().unwrap().solve_in_place(&mut x);
        let mut ax = vec![0.0; n];
        a.mul_into(&x, &mut ax);
        for i in 0..n {
            assert!((ax[i] - b[i]).abs() < 1e-14, "row {i}");
        }
        let dense = a
            .to_dense()
            .lu()
            .solve(&nalgebra::DVector::from_vec(b))
            .unwrap();
        for i in 0..n {
            assert!((dense[i] - x[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn not_positive_definite_is_none() {
        let mut a = SymBanded::zeros(2);
        a.add(0, 0, 1.0);
        a.add(1, 1, 1.0);
        a.add(1, 0, 2.0);
        assert!(a.cholesky().is_none());
    }
}
