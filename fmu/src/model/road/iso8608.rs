//! ISO 8608 displacement PSD `Gd(n) = Gd(n0) (n / n0)^-w`, n0 = 0.1 cycle/m, w = 2, and the
//! random-phase amplitudes of its discrete realisation (Cebon 1999):
//! `r(x) = Σ_k A_k cos(2π n_k x + φ_k)`, `A_k = sqrt(2 Gd(n_k) Δn)`, φ_k uniform in [0, 2π).

/// Reference spatial frequency n0, cycle/m.
pub const N0: f64 = 0.1;
/// Waviness w.
pub const WAVINESS: f64 = 2.0;
/// Road sample spacing, m (Nyquist 10 cycle/m).
pub const ROAD_DX: f64 = 0.05;
/// Lowest generated spatial frequency, cycle/m (100 m wavelength). Below it the amplitude is 0.
pub const N_MIN: f64 = 0.01;
/// Highest generated spatial frequency, cycle/m (the sampling's Nyquist frequency).
pub const N_MAX: f64 = 0.5 / ROAD_DX;

/// One-sided displacement PSD Gd(n), m^3 (m^2 per cycle/m).
pub fn psd(gd_n0: f64, n: f64) -> f64 {
    gd_n0 * (n / N0).powf(-WAVINESS)
}

/// Amplitude A_k (m) of the FFT bin `k` of an `samples`-point record spaced `dx`:
/// `n_k = k / (samples dx)`; 0 outside [N_MIN, N_MAX) and for k = 0.
pub fn amplitude(gd_n0: f64, k: usize, samples: usize, dx: f64) -> f64 {
    let dn = 1.0 / (samples as f64 * dx);
    let n = k as f64 * dn;
    if k == 0 || !(N_MIN..N_MAX).contains(&n) {
        0.0
    } else {
        (2.0 * psd(gd_n0, n) * dn).sqrt()
    }
}
