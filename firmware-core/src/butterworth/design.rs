//! Host-side (std, f64) Butterworth design: analog prototype, bilinear transform with
//! pre-warping, conjugate pairs as second-order sections (one first-order section for odd
//! orders), each normalised to unity DC gain, then quantised into the const table the firmware
//! compiles in (`coefficients.rs`, written by `cargo xtask coeffs`).
//!
//! Section order follows scipy's `butter(..., output='sos')`: increasing pole radius (the
//! first-order section, whose real pole is farthest from the unit circle, first), which keeps
//! the intermediate gains at 1.
#![forbid(unsafe_code)]

use super::{FixedSectionCoefficients, FloatSectionCoefficients, COEFF_FRAC_BITS};
use fixed::types::I2F30;
use std::format;
use std::string::String;
use std::vec::Vec;

/// One f64 section, **CMSIS signs** (see the module docs of `butterworth`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section64 {
    /// Feed-forward taps.
    pub b: [f64; 3],
    /// Feedback taps `a1, a2`, CMSIS sign (`y = ... + a1 y1 + a2 y2`).
    pub a: [f64; 2],
}

/// Why a design was refused.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignError(pub String);

impl std::fmt::Display for DesignError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Designs a digital Butterworth low-pass of `order` (1..=20) with -3 dB cutoff `cutoff_hz`
/// (0 < cutoff < rate / 2) at `rate_hz`, as unity-DC-gain sections in scipy's order.
pub fn lowpass(order: usize, cutoff_hz: f64, rate_hz: f64) -> Result<Vec<Section64>, DesignError> {
    if !(1..=20).contains(&order) {
        return Err(DesignError(format!("order = {order}: must be in [1, 20]")));
    }
    if !(rate_hz > 0.0 && rate_hz.is_finite()) {
        return Err(DesignError(format!(
            "sample_rate_hz = {rate_hz}: must be > 0"
        )));
    }
    if !(cutoff_hz > 0.0 && cutoff_hz < rate_hz / 2.0) {
        return Err(DesignError(format!(
            "cutoff_hz = {cutoff_hz}: must be in (0, {}) (below Nyquist)",
            rate_hz / 2.0
        )));
    }
    // Pre-warped analog cutoff, normalised so the bilinear transform is z = (1 + k s)/(1 - k s).
    let k = (std::f64::consts::PI * cutoff_hz / rate_hz).tan();
    let mut sections = Vec::new();
    // Analog prototype poles p_m = exp(i pi (2m + n + 1) / (2n)), m = 0..n-1 (left half plane).
    for m in 0..order / 2 {
        let theta = std::f64::consts::PI * (2 * m + order + 1) as f64 / (2 * order) as f64;
        let (re, im) = (k * theta.cos(), k * theta.sin());
        // z = (1 + s)/(1 - s) for s = re + i im.
        let den = (1.0 - re) * (1.0 - re) + im * im;
        let zr = ((1.0 + re) * (1.0 - re) - im * im) / den;
        let zi = (im * (1.0 - re) + (1.0 + re) * im) / den;
        let a1 = 2.0 * zr; // CMSIS sign: 1 - a1 z^-1 - a2 z^-2 = (1 - z z^-1)(1 - z* z^-1)
        let a2 = -(zr * zr + zi * zi);
        let g = (1.0 - a1 - a2) / 4.0;
        sections.push(Section64 {
            b: [g, 2.0 * g, g],
            a: [a1, a2],
        });
    }
    if order % 2 == 1 {
        let zr = (1.0 - k) / (1.0 + k);
        let g = (1.0 - zr) / 2.0;
        sections.push(Section64 {
            b: [g, g, 0.0],
            a: [zr, 0.0],
        });
    }
    sections.sort_by(|x, y| pole_radius(x).total_cmp(&pole_radius(y)));
    Ok(sections)
}

/// Largest pole magnitude of a section.
pub fn pole_radius(s: &Section64) -> f64 {
    let (a1, a2) = (s.a[0], s.a[1]);
    // Poles of z^2 - a1 z - a2.
    let disc = a1 * a1 + 4.0 * a2;
    if disc >= 0.0 {
        let r = disc.sqrt();
        ((a1 + r) / 2.0).abs().max(((a1 - r) / 2.0).abs())
    } else {
        (-a2).sqrt()
    }
}

fn q30(v: f64) -> i32 {
    (v * (1u64 << COEFF_FRAC_BITS) as f64).round() as i32
}

/// Quantises to Q2.30, keeping each section's DC gain exactly 1: the feedback taps and `b0`,
/// `b2` are rounded, then `b1 = 1 - a1 - a2 - b0 - b2` exactly in integers (this removes the DC
/// bias and lets a zero input settle to exactly 0 together with the error feedback).
pub fn quantise_fixed(sections: &[Section64]) -> Vec<FixedSectionCoefficients> {
    let one = 1i64 << COEFF_FRAC_BITS;
    sections
        .iter()
        .map(|s| {
            let a = [q30(s.a[0]), q30(s.a[1])];
            let b0 = q30(s.b[0]);
            let b2 = q30(s.b[2]);
            let b1 = (one - a[0] as i64 - a[1] as i64 - b0 as i64 - b2 as i64) as i32;
            FixedSectionCoefficients {
                b: [b0, b1, b2].map(I2F30::from_bits),
                a: a.map(I2F30::from_bits),
            }
        })
        .collect()
}

/// Rounds to the f32 delta form: `k = 1 - a1 - a2`, `r = -a2`, `b0`, `b2` rounded, then
/// `b1 = k - b0 - b2` (from the rounded values) so the DC gain is 1 up to one f32 rounding.
pub fn quantise_float(sections: &[Section64]) -> Vec<FloatSectionCoefficients> {
    sections
        .iter()
        .map(|s| {
            let k = (1.0 - s.a[0] - s.a[1]) as f32;
            let (b0, b2) = (s.b[0] as f32, s.b[2] as f32);
            let b1 = (k as f64 - b0 as f64 - b2 as f64) as f32;
            FloatSectionCoefficients {
                b: [b0, b1, b2],
                k,
                r: (-s.a[1]) as f32,
            }
        })
        .collect()
}

/// The Rust source of `firmware-core/src/butterworth/coefficients.rs` for this design.
pub fn emit_table(order: usize, cutoff_hz: f64, rate_hz: f64) -> Result<String, DesignError> {
    let sos = lowpass(order, cutoff_hz, rate_hz)?;
    let fixed = quantise_fixed(&sos);
    let float = quantise_float(&sos);
    let n = sos.len();
    let mut s = String::new();
    s += "//! GENERATED by `cargo xtask coeffs` (firmware_core::butterworth::design) - do not edit.\n";
    s += &format!(
        "//! Butterworth low-pass, order {order}, cutoff {cutoff_hz} Hz at {rate_hz} Hz: {n} sections,\n"
    );
    s += "//! CMSIS signs, each with DC gain 1. Regenerate: `cargo xtask coeffs ORDER CUTOFF_HZ RATE_HZ`.\n";
    s += "#![forbid(unsafe_code)]\n\n";
    s += "use super::{FixedSectionCoefficients, FloatSectionCoefficients};\nuse fixed::types::I2F30;\n\n";
    s += &format!("/// Filter order.\npub const ORDER: usize = {order};\n");
    s += &format!("/// -3 dB cutoff, Hz.\npub const CUTOFF_HZ: f64 = {cutoff_hz:?};\n");
    s += &format!("/// Sample rate the table was designed for, Hz.\npub const SAMPLE_RATE_HZ: f64 = {rate_hz:?};\n\n");
    s += "const fn q(bits: i32) -> I2F30 {\n    I2F30::from_bits(bits)\n}\n\n";
    s += "/// Q2.30 sections (raw bits; value = bits / 2^30).\n#[rustfmt::skip]\n";
    s += &format!("pub const SECTIONS_FIXED: [FixedSectionCoefficients; {n}] = [\n");
    for c in &fixed {
        let b = c.b.map(|v| v.to_bits());
        let a = c.a.map(|v| v.to_bits());
        s += &format!(
            "    FixedSectionCoefficients {{ b: [q({}), q({}), q({})], a: [q({}), q({})] }},\n",
            b[0], b[1], b[2], a[0], a[1]
        );
    }
    s += "];\n\n/// f32 sections (delta form: b taps, k = 1 - a1 - a2, r = -a2).\n#[rustfmt::skip]\n";
    s += &format!("pub const SECTIONS_FLOAT: [FloatSectionCoefficients; {n}] = [\n");
    for c in &float {
        s += &format!(
            "    FloatSectionCoefficients {{ b: [{:?}, {:?}, {:?}], k: {:?}, r: {:?} }},\n",
            c.b[0], c.b[1], c.b[2], c.k, c.r
        );
    }
    s += "];\n";
    Ok(s)
}

/// f64 reference: the cascade in direct form II transposed, state carried in `state`
/// (`2 * sections.len()` words, zero to start).
pub fn filter64(sections: &[Section64], input: &[f64]) -> Vec<f64> {
    let mut state = std::vec![[0.0f64; 2]; sections.len()];
    input
        .iter()
        .map(|&x| {
            let mut v = x;
            for (c, s) in sections.iter().zip(state.iter_mut()) {
                let y = c.b[0] * v + s[0];
                s[0] = c.b[1] * v + c.a[0] * y + s[1];
                s[1] = c.b[2] * v + c.a[1] * y;
                v = y;
            }
            v
        })
        .collect()
}

/// Magnitude response of the cascade at `f_hz`.
pub fn gain(sections: &[Section64], f_hz: f64, rate_hz: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f_hz / rate_hz;
    let mut g = 1.0;
    for s in sections {
        // H = (b0 + b1 e^-iw + b2 e^-2iw) / (1 - a1 e^-iw - a2 e^-2iw)
        let (c1, s1, c2, s2) = (w.cos(), -w.sin(), (2.0 * w).cos(), -(2.0 * w).sin());
        let nr = s.b[0] + s.b[1] * c1 + s.b[2] * c2;
        let ni = s.b[1] * s1 + s.b[2] * s2;
        let dr = 1.0 - s.a[0] * c1 - s.a[1] * c2;
        let di = -s.a[0] * s1 - s.a[1] * s2;
        g *= ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt();
    }
    g
}
