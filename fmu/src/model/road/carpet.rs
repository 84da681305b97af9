//! Carpet of transversely correlated ISO 8608 tracks (paper section 4.1; Cebon & Newland 1983).
//!
//! For an isotropic surface with waviness 2 the coherence between two tracks a distance B apart
//! is `ρ(κ B) = κ B K1(κ B)`, κ = 2π n (K1: modified Bessel function of the second kind). At
//! every frequency bin the tracks are the Cholesky-correlated combination
//! `X_j = A(n) Σ_m L_jm(n) Z_m(n)` of independent unit random-phase spectra `Z_m` (stream `m` of
//! ChaCha8 seeded with `road_seed`), `L L^T = R(n)`, `R_ij = ρ(κ |i - j| B)`. Each row of L is
//! normalised to unit length so every track has exactly the ISO PSD.

use super::iso8608::{amplitude, ROAD_DX};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::{num_complex::Complex64, FftPlanner};

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarpetSpec {
    /// Gd(n0), m^3.
    pub gd_n0: f64,
    /// Number of tracks.
    pub tracks: usize,
    /// Transverse distance between neighbouring tracks, m.
    pub spacing: f64,
    /// Seed of the random phases.
    pub seed: u64,
    /// FFT length (samples per track, spaced [`ROAD_DX`]); the tracks are periodic in it.
    pub samples: usize,
}

/// FFT length covering `length` m: the next power of two, at least 1024.
pub fn samples_for_length(length: f64) -> usize {
    ((length / ROAD_DX).ceil().max(1.0) as usize)
        .next_power_of_two()
        .max(1024)
}

/// Modified Bessel function I1(x) for 0 <= x <= 3.75 (Abramowitz & Stegun 9.8.3).
fn bessel_i1_small(x: f64) -> f64 {
    let t = x / 3.75;
    let t2 = t * t;
    x * (0.5
        + t2 * (0.87890594
            + t2 * (0.51498869
                + t2 * (0.15084934 + t2 * (0.02658733 + t2 * (0.00301532 + t2 * 0.00032411))))))
}

/// Coherence `ρ(x) = x K1(x)` for x >= 0 (ρ(0) = 1), Abramowitz & Stegun 9.8.7 / 9.8.8
/// (relative error below 3e-7).
pub fn coherence(x: f64) -> f64 {
    if x <= 0.0 {
        1.0
    } else if x <= 2.0 {
        let y = 0.25 * x * x;
        x * (0.5 * x).ln() * bessel_i1_small(x)
            + 1.0
            + y * (0.15443144
                + y * (-0.67278579
                    + y * (-0.18156897 + y * (-0.01919402 + y * (-0.00110404 + y * -0.00004686)))))
    } else {
        let y = 2.0 / x;
        x.sqrt()
            * (-x).exp()
            * (1.25331414
                + y * (0.23498619
                    + y * (-0.03655620
                        + y * (0.01504268
                            + y * (-0.00780353 + y * (0.00325614 + y * -0.00068245))))))
    }
}

/// K1(x) for x > 0.
pub fn bessel_k1(x: f64) -> f64 {
    coherence(x) / x
}

impl CarpetSpec {
    /// Physical track index of Cholesky row `r` (centre-out order).
    fn track_of_rank(&self, r: usize) -> usize {
        let c = self.tracks / 2;
        let step = r.div_ceil(2);
        if r % 2 == 1 && c + step < self.tracks || c < step {
            c + step
        } else {
            c - step
        }
    }

    /// Heights (m) of the tracks `which` (0-based), `samples` values each at `k * ROAD_DX` from
    /// the start of the carpet. Generating a subset gives the same tracks as generating all.
    pub fn generate(&self, which: &[usize]) -> Vec<Vec<f64>> {
        let n = self.samples;
        let half = n / 2;
        let order: Vec<usize> = (0..self.tracks).map(|r| self.track_of_rank(r)).collect();
        let rank_of = |j: usize| {
            order
                .iter()
                .position(|&t| t == j)
                .expect("track on the carpet")
        };
        let ranks: Vec<usize> = which.iter().map(|&j| rank_of(j)).collect();
        let needed = ranks.iter().copied().max().map_or(0, |m| m + 1);
        // Independent unit random-phase spectra Z_m(k), k = 1 .. half-1.
        let z: Vec<Vec<Complex64>> = (0..needed)
            .map(|m| {
                let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
                rng.set_stream(m as u64);
                (0..half)
                    .map(|_| {
                        let phi = 2.0 * std::f64::consts::PI * rng.random::<f64>();
                        let (s, c) = phi.sin_cos();
                        Complex64::new(c, s)
                    })
                    .collect()
            })
            .collect();
        // Transverse distance (in spacings) between the tracks of ranks r and s.
        let max_distance = order[..needed]
            .iter()
            .flat_map(|&a| order[..needed].iter().map(move |&b| a.abs_diff(b)))
            .max()
            .unwrap_or(0);
        let mut spectra = vec![vec![Complex64::new(0.0, 0.0); n]; which.len()];
        let dn = 1.0 / (n as f64 * ROAD_DX);
        let mut rho = vec![0.0; max_distance + 1];
        let mut corr = vec![0.0; needed * needed];
        let mut l = vec![0.0; needed * needed];
        for k in 1..half {
            let a = amplitude(self.gd_n0, k, n, ROAD_DX);
            if a == 0.0 {
                continue;
            }
            let kappa = 2.0 * std::f64::consts::PI * k as f64 * dn;
            for (d, r) in rho.iter_mut().enumerate() {
                *r = coherence(kappa * d as f64 * self.spacing);
            }
            for r in 0..needed {
                for s in 0..needed {
                    corr[r * needed + s] = rho[order[r].abs_diff(order[s])];
                }
            }
            cholesky_rows(&corr, needed, &mut l);
            for (w, &j) in ranks.iter().enumerate() {
                let mut acc = Complex64::new(0.0, 0.0);
                for m in 0..=j {
                    acc += z[m][k - 1] * l[j * needed + m];
                }
                spectra[w][k] = acc * a;
            }
        }
        let fft = FftPlanner::<f64>::new().plan_fft_inverse(n);
        spectra
            .into_iter()
            .map(|mut s| {
                fft.process(&mut s);
                s.iter().map(|c| c.re).collect()
            })
            .collect()
    }
}

/// Cholesky factor (row-major, m²) of the correlation matrix `r` (m × m), with non-positive
/// pivots clamped to 0 (fully correlated tracks at long wavelengths) and every row normalised
/// to unit length.
fn cholesky_rows(r: &[f64], m: usize, l: &mut [f64]) {
    for i in 0..m {
        for j in 0..=i {
            let mut sum = r[i * m + j];
            for p in 0..j {
                sum -= l[i * m + p] * l[j * m + p];
            }
            l[i * m + j] = if i == j {
                sum.max(0.0).sqrt()
            } else if l[j * m + j] > 1e-9 {
                sum / l[j * m + j]
            } else {
                0.0
            };
        }
        let norm: f64 = (0..=i)
            .map(|p| l[i * m + p] * l[i * m + p])
            .sum::<f64>()
            .sqrt();
        for p in 0..=i {
            l[i * m + p] /= norm;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// K1 by its integral representation `∫_0^∞ exp(-x cosh t) cosh t dt` (trapezoid rule,
    /// spectrally accurate for this integrand).
    fn k1_by_quadrature(x: f64) -> f64 {
        let h: f64 = 0.005;
        let mut s = 0.5 * (-x).exp();
        let mut t = h;
        loop {
            let term = (-x * t.cosh()).exp() * t.cosh();
            s += term;
            if term < 1e-300 || t > 40.0 {
                break;
            }
            t += h;
        }
        s * h
    }

    #[test]
    fn k1_matches_reference_values_and_quadrature() {
        // Tabulated values (A&S table 9.8).
        for (x, k1) in [(1.0, 0.6019072302), (2.0, 0.1398658818), (0.5, 1.656441120)] {
            assert!((bessel_k1(x) - k1).abs() < 3e-7 * k1, "K1({x})");
        }
        for x in [0.01, 0.1, 0.7, 1.9, 2.1, 3.0, 8.0, 20.0] {
            let q = k1_by_quadrature(x);
            assert!(
                (bessel_k1(x) - q).abs() < 3e-7 * q,
                "K1({x}) = {} vs {q}",
                bessel_k1(x)
            );
        }
    }

    #[test]
    fn subset_generation_matches_full_carpet() {
        let spec = CarpetSpec {
            gd_n0: 8e-6,
            tracks: 5,
            spacing: 0.1,
            seed: 7,
            samples: 1024,
        };
        let all = spec.generate(&[0, 1, 2, 3, 4]);
        let two = spec.generate(&[3]);
        assert_eq!(all[3], two[0]);
        // Centre-out order: centre, +1, -1, +2, -2.
        let order: Vec<usize> = (0..5).map(|r| spec.track_of_rank(r)).collect();
        assert_eq!(order, [2, 3, 1, 4, 0]);
        let even = CarpetSpec { tracks: 4, ..spec };
        let order: Vec<usize> = (0..4).map(|r| even.track_of_rank(r)).collect();
        assert_eq!(order, [2, 3, 1, 0]);
    }
}
