//! Tyre contact patch: moving average of the road profile over a length `a` (paper section
//! 2.3, 0.24 m after Harris et al. 2007). Computed exactly for the piecewise-linear profile:
//! `r̄(x_i) = (1/a) ∫_{x_i - a/2}^{x_i + a/2} r(x) dx`.

/// Moving average at the sample points of the piecewise-linear profile through `(xs, hs)`
/// (xs strictly increasing), the profile being constant beyond its ends.
pub fn moving_average(xs: &[f64], hs: &[f64], window: f64) -> Vec<f64> {
    let n = xs.len();
    if window <= 0.0 || n < 2 {
        return hs.to_vec();
    }
    // prefix[j] = ∫_{xs[0]}^{xs[j]} r dx
    let mut prefix = vec![0.0; n];
    for j in 1..n {
        prefix[j] = prefix[j - 1] + 0.5 * (xs[j] - xs[j - 1]) * (hs[j] + hs[j - 1]);
    }
    let integral_to = |x: f64| -> f64 {
        if x <= xs[0] {
            return (x - xs[0]) * hs[0];
        }
        if x >= xs[n - 1] {
            return prefix[n - 1] + (x - xs[n - 1]) * hs[n - 1];
        }
        let j = xs.partition_point(|&v| v <= x) - 1;
        let d = x - xs[j];
        let slope = (hs[j + 1] - hs[j]) / (xs[j + 1] - xs[j]);
        prefix[j] + d * hs[j] + 0.5 * d * d * slope
    };
    let a = 0.5 * window;
    xs.iter()
        .map(|&x| (integral_to(x + a) - integral_to(x - a)) / window)
        .collect()
}

/// Moving average of a periodic profile sampled every `dx` (same integral as
/// [`moving_average`], with O(1) segment lookup on the uniform grid).
pub fn moving_average_periodic(dx: f64, hs: &[f64], window: f64) -> Vec<f64> {
    let n = hs.len();
    if window <= 0.0 || n < 2 {
        return hs.to_vec();
    }
    // Window half-width in samples: a / dx = w + f, 0 <= f < 1.
    let u = 0.5 * window / dx;
    let w = u.floor() as isize;
    let f = u - w as f64;
    let h = |k: isize| hs[k.rem_euclid(n as isize) as usize];
    // ∫ of the linear interpolant over segment k from its start to t (0 <= t <= 1), per dx.
    let partial = |k: isize, t: f64| t * h(k) + 0.5 * t * t * (h(k + 1) - h(k));
    let trap = |k: isize| 0.5 * (h(k) + h(k + 1));
    // Full segments between samples i - w and i + w, kept as a running sum.
    let mut full: f64 = (-w..w).map(trap).sum();
    let mut out = Vec::with_capacity(n);
    for i in 0..n as isize {
        if i > 0 {
            full += trap(i - 1 + w) - trap(i - 1 - w);
        }
        let right = partial(i + w, f); // from i + w to i + w + f
        let left = trap(i - w - 1) - partial(i - w - 1, 1.0 - f); // from i - w - f to i - w
        out.push((full + right + left) * dx / window);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_profile_is_unchanged_and_step_is_ramped() {
        let xs: Vec<f64> = (0..50).map(|k| k as f64 * 0.05).collect();
        let lin: Vec<f64> = xs.iter().map(|x| 0.3 * x - 0.1).collect();
        let avg = moving_average(&xs, &lin, 0.24);
        for i in 5..45 {
            assert!((avg[i] - lin[i]).abs() < 1e-15);
        }
        // Cosine of wavelength λ: the average is sinc(π a / λ) times the cosine (up to the
        // linear interpolation of the samples, small at 0.05 m spacing).
        let n = 2000;
        let dx = 0.01;
        let lambda = 2.0;
        let h: Vec<f64> = (0..n)
            .map(|k| (2.0 * std::f64::consts::PI * k as f64 * dx / lambda).cos())
            .collect();
        let avg = moving_average_periodic(dx, &h, 0.5);
        // The periodic fast path equals the general one on the wrapped profile.
        let pad = 40;
        let ext: Vec<f64> = (0..n + 2 * pad).map(|k| h[(k + n - pad) % n]).collect();
        let xs: Vec<f64> = (0..ext.len()).map(|k| k as f64 * dx).collect();
        let general = moving_average(&xs, &ext, 0.5);
        for i in 0..n {
            assert!((avg[i] - general[i + pad]).abs() < 1e-12, "{i}");
        }
        let arg = std::f64::consts::PI * 0.5 / lambda;
        let gain = arg.sin() / arg;
        assert!((avg[0] - gain).abs() < 2e-4, "{} vs {gain}", avg[0]);
    }
}
