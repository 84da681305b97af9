//! Small statistics for the study: mean / standard deviation, RMS, the normal CDF, the
//! paper's failed-diagnosis probability (section 5, Table 2) and binomial confidence
//! intervals for the Monte Carlo estimate.

/// Mean and sample standard deviation (n - 1 in the denominator; 0 for n < 2).
pub fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len();
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (mean, 0.0);
    }
    let ss: f64 = xs.iter().map(|x| (x - mean) * (x - mean)).sum();
    (mean, (ss / (n - 1) as f64).sqrt())
}

/// Root mean square of `xs` (NaN when empty).
pub fn rms(xs: impl IntoIterator<Item = f64>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for x in xs {
        sum += x * x;
        n += 1;
    }
    (sum / n as f64).sqrt()
}

/// Standard normal cumulative distribution function Φ(x).
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// Probability of a failed diagnosis between a lower and the next higher damage level under
/// the paper's assumption (section 5): the RMS indicators `X_lo`, `X_hi` of the two levels are
/// independent and normal, `Z = X_lo - X_hi`, and a diagnosis fails when `Z > 0`:
/// `P(Z > 0) = Φ((μ_lo - μ_hi) / sqrt(σ_lo² + σ_hi²))`.
pub fn failed_diagnosis_normal(lower: &[f64], higher: &[f64]) -> f64 {
    let (m_lo, s_lo) = mean_sd(lower);
    let (m_hi, s_hi) = mean_sd(higher);
    let s = (s_lo * s_lo + s_hi * s_hi).sqrt();
    if s == 0.0 {
        return if m_lo > m_hi { 1.0 } else { 0.0 };
    }
    normal_cdf((m_lo - m_hi) / s)
}

/// Wilson score interval for a binomial proportion with `k` successes in `n` trials at the
/// two-sided normal quantile `z` (1.96 for 95 %). Unlike the normal (Wald) interval it stays
/// inside [0, 1] and is useful when `k = 0` (upper bound ≈ z² / n).
pub fn wilson_interval(k: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    // The bounds are exactly 0 (k = 0) and 1 (k = n); avoid rounding residue there.
    let lo = if k == 0.0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (lo, hi)
}

/// The 95 % two-sided standard normal quantile.
pub const Z95: f64 = 1.959963984540054;

/// Median of the finite values (NaN if none).
pub fn median(xs: &[f64]) -> f64 {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Lower and upper quartile of the finite values (nearest rank).
pub fn quartiles(xs: &[f64]) -> (f64, f64) {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    (q(0.25), q(0.75))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_sd_rms_known_values() {
        let (m, s) = mean_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m, 5.0);
        assert!((s - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
        assert!((rms([3.0, 4.0]) - (12.5f64).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn normal_cdf_matches_tables() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-16);
        assert!((normal_cdf(1.0) - 0.841344746068543).abs() < 1e-14);
        assert!((normal_cdf(-1.5) - 0.0668072012688581).abs() < 1e-14);
        assert!((normal_cdf(-2.7587) - 0.00290).abs() < 1e-5);
    }

    #[test]
    fn failed_diagnosis_reproduces_a_known_z() {
        // μ_lo - μ_hi = -3, σ² sum = 4 → Φ(-1.5) = 0.0668 (the paper's 10-20 % value).
        let lo = [1.0 - 2f64.sqrt(), 1.0 + 2f64.sqrt()]; // mean 1, sd 2
        let hi = [4.0 - 2f64.sqrt(), 4.0 + 2f64.sqrt()]; // mean 4, sd 2
        let p = failed_diagnosis_normal(&lo, &hi);
        assert!((p - normal_cdf(-3.0 / 8f64.sqrt())).abs() < 1e-15);
    }

    #[test]
    fn wilson_interval_known_values() {
        // 0 of 1000: upper bound z²/(n+z²).
        let (lo, hi) = wilson_interval(0, 1000, Z95);
        assert_eq!(lo, 0.0);
        assert!((hi - Z95 * Z95 / (1000.0 + Z95 * Z95)).abs() < 1e-12);
        // 50 of 100: symmetric about 0.5, half-width 0.0962 (textbook value).
        let (lo, hi) = wilson_interval(50, 100, Z95);
        assert!((0.5 - lo - (hi - 0.5)).abs() < 1e-12);
        assert!((hi - 0.5 - 0.0962).abs() < 1e-3);
    }
}
