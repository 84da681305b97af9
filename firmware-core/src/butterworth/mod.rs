//! Butterworth low-pass as a cascade of second-order sections (one first-order for odd
//! orders), coefficients separate from state so one table serves several channels. The names
//! say which is which: [`FixedSectionCoefficients`] / [`FloatSectionCoefficients`] are one
//! section's taps (the compiled-in tables of [`coefficients`]), [`FixedCascadeState`] /
//! [`FloatCascadeState`] one channel's filter memory, stepped with a table.
//!
//! Sign convention (CMSIS, written once here): a section computes
//! `y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] + a1 y[n-1] + a2 y[n-2]`,
//! i.e. `a1`, `a2` are the *negated* denominator coefficients of scipy/MATLAB
//! (`H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 - a1 z^-1 - a2 z^-2)`).
//! Every section has DC gain exactly 1 (in the quantised table too, see `design`).
//!
//! Two arithmetic variants, chosen for the precision targets (rms <= 1 nm, max <= 5 nm, no
//! DC bias, zero input settles to exactly 0; measurements in docs/facts.md):
//! - [`FixedCascadeState`]: direct form I, Q31 signal, Q2.30 coefficients (`fixed::types::I2F30`,
//!   32-bit like Q31 but with the range +-2 that `a1` needs), 64-bit accumulator with
//!   first-order error feedback (the rounding residue of each section is added to its next
//!   accumulation), output saturating.
//! - [`FloatCascadeState`]: f32 "delta" form of direct form I. With `k = 1 - a1 - a2` (the DC
//!   denominator, small for poles near z = 1) and `r = -a2` the section is rewritten
//!   `d = (b0 x + b1 x1 + b2 x2) - k y1 + r (y1 - y2)`, `y = y1 + d`: the large terms
//!   `a1 y1 + a2 y2` that nearly cancel are never formed, so the rounding error reaching the
//!   output at DC is amplified by `(1 - r) / k` (about 3) instead of `1 / k` (about 65) in
//!   DF1/DF2T. Measured on the 531 um raw curvature: 2.3 nm rms in DF2T, see the report.
//!   `y1 - y2` is exact (Sterbenz) whenever consecutive outputs are within a factor 2, and
//!   the rounding error of `y1 + d` is fed back (Fast2Sum), which removes the dead band of
//!   +-(1/2k) ulp the plain delta form has around a constant input.
#![forbid(unsafe_code)]

pub mod coefficients;
#[cfg(feature = "host")]
pub mod design;

use fixed::types::I2F30;

/// One fixed-point section, CMSIS signs, Q2.30.
///
/// The compiled-in table (`cargo xtask coeffs`): each quantised section's taps add up to
/// exactly 1 at DC, `b0 + b1 + b2 + a1 + a2 = 2^30`.
///
/// ```rust
/// use firmware_core::butterworth::{coefficients, COEFF_FRAC_BITS};
///
/// for s in coefficients::SECTIONS_FIXED {
///     let sum: i64 = s.b.iter().chain(&s.a).map(|c| c.to_bits() as i64).sum();
///     assert_eq!(sum, 1 << COEFF_FRAC_BITS);
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FixedSectionCoefficients {
    /// Feed-forward taps.
    pub b: [I2F30; 3],
    /// Feedback taps `a1, a2` (CMSIS sign).
    pub a: [I2F30; 2],
}

/// One f32 section in delta form (see the module docs).
///
/// ```rust
/// use firmware_core::butterworth::coefficients;
///
/// // 9th order: first the first-order section (r = 0, its real pole 1 - k = 0.8816), then
/// // four second-order sections whose pole radii sqrt(r) grow towards the unit circle
/// // (scipy's order), up to 0.9785.
/// let s = coefficients::SECTIONS_FLOAT;
/// assert_eq!(s[0].r, 0.0);
/// assert!((1.0 - s[0].k - 0.8816).abs() < 1e-4);
/// let radii: Vec<f32> = s.iter().map(|s| s.r.sqrt()).collect();
/// assert!(radii.windows(2).all(|w| w[0] < w[1]));
/// assert!((radii[4] - 0.9785).abs() < 1e-4);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatSectionCoefficients {
    /// Feed-forward taps `b0, b1, b2`; `b1` is set so that `b0 + b1 + b2 = k` (DC gain 1).
    pub b: [f32; 3],
    /// `k = 1 - a1 - a2` (CMSIS signs).
    pub k: f32,
    /// `r = -a2`, the squared pole radius (0 for the first-order section).
    pub r: f32,
}

/// Number of sections of the compiled-in table.
pub const SECTIONS: usize = coefficients::SECTIONS_FIXED.len();

/// Fractional bits of the fixed-point coefficients.
pub const COEFF_FRAC_BITS: u32 = 30;

/// State of one channel of the fixed-point cascade (DF1: the cascade input history and each
/// section's output history, which is the next section's input history).
///
/// Every section has DC gain exactly 1, so a constant input settles to exactly that constant
/// (no bias), and back to exactly 0 when the input returns to 0:
///
/// ```rust
/// use firmware_core::butterworth::{coefficients, FixedCascadeState};
///
/// let mut f = FixedCascadeState::new();
/// let x = 1 << 24; // Q31: 2^-7 of the full scale (1024 sensor counts as a Q14 indicator)
/// let mut y = 0;
/// for _ in 0..3000 {
///     y = f.step(&coefficients::SECTIONS_FIXED, x);
/// }
/// assert_eq!(y, x);
/// for _ in 0..3000 {
///     y = f.step(&coefficients::SECTIONS_FIXED, 0);
/// }
/// assert_eq!(y, 0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FixedCascadeState {
    x: [i32; 2],
    y: [[i32; 2]; SECTIONS],
    residue: [u32; SECTIONS],
}

impl FixedCascadeState {
    /// Zero state.
    pub const fn new() -> Self {
        FixedCascadeState {
            x: [0; 2],
            y: [[0; 2]; SECTIONS],
            residue: [0; SECTIONS],
        }
    }

    /// Filters one Q31 sample through `sections`. The input is clamped to
    /// +-[`FIXED_INPUT_LIMIT`] (half the Q31 range); then no section output can leave the i32
    /// range, because every partial cascade of the table has an l1 (worst-case) gain below 2
    /// (1.71 for the whole 9th-order cascade; checked by tests/butterworth.rs), so there is no
    /// per-section overflow check.
    ///
    /// The 64-bit accumulator cannot overflow either: |a1| < 2, |a2| < 1 and
    /// |b0| + |b1| + |b2| < 1 (true for any unity-DC-gain low-pass section).
    // Out of line: measured fewer instructions per frame than inlined into
    // `Processor::push` (register pressure), and a symbol of its own for the benchmark.
    #[inline(never)]
    pub fn step(&mut self, sections: &[FixedSectionCoefficients; SECTIONS], x: i32) -> i32 {
        self.step_inline(sections, x)
    }

    /// [`FixedCascadeState::step`] with the compiled-in table [`coefficients::SECTIONS_FIXED`]
    /// folded into the code: its taps become immediate operands and the first-order
    /// section's zero taps vanish. The same arithmetic on integers, so the same bits:
    ///
    /// ```rust
    /// use firmware_core::butterworth::{coefficients, FixedCascadeState};
    ///
    /// let (mut a, mut b) = (FixedCascadeState::new(), FixedCascadeState::new());
    /// for k in 0..3000i32 {
    ///     let x = k.wrapping_mul(0x2545_f491) >> 1; // every magnitude up to the clamp
    ///     assert_eq!(a.step_compiled_table(x), b.step(&coefficients::SECTIONS_FIXED, x));
    /// }
    /// assert_eq!(a, b);
    /// ```
    #[inline(never)]
    pub fn step_compiled_table(&mut self, x: i32) -> i32 {
        self.step_inline(&coefficients::SECTIONS_FIXED, x)
    }

    #[inline(always)]
    fn step_inline(&mut self, sections: &[FixedSectionCoefficients; SECTIONS], x: i32) -> i32 {
        let x = x.clamp(-FIXED_INPUT_LIMIT, FIXED_INPUT_LIMIT);
        let (mut x0, mut x1, mut x2) = (x, self.x[0], self.x[1]);
        self.x = [x, self.x[0]];
        for ((c, y), r) in sections
            .iter()
            .zip(self.y.iter_mut())
            .zip(self.residue.iter_mut())
        {
            // 32 x 32 -> 64 multiply-accumulates (SMLAL on Cortex-M4).
            let mac = |coef: I2F30, v: i32| coef.to_bits() as i64 * v as i64;
            let acc = *r as i64
                + mac(c.b[0], x0)
                + mac(c.b[1], x1)
                + mac(c.b[2], x2)
                + mac(c.a[0], y[0])
                + mac(c.a[1], y[1]);
            *r = (acc as u32) & ((1 << COEFF_FRAC_BITS) - 1);
            let out = (acc >> COEFF_FRAC_BITS) as i32;
            x1 = y[0];
            x2 = y[1];
            *y = [out, y[0]];
            x0 = out;
        }
        x0
    }
}

impl FixedCascadeState {
    /// Writes the state (input history, section outputs, residues).
    pub(crate) fn save(&self, w: &mut crate::state::Writer<'_>) {
        w.i32s(&self.x);
        for y in &self.y {
            w.i32s(y);
        }
        for &r in &self.residue {
            w.u32(r);
        }
    }
    /// Reads what [`FixedCascadeState::save`] wrote.
    pub(crate) fn load(&mut self, r: &mut crate::state::Reader<'_>) {
        r.i32s(&mut self.x);
        for y in &mut self.y {
            r.i32s(y);
        }
        for v in &mut self.residue {
            *v = r.u32();
        }
    }
}

/// Largest |input| of [`FixedCascadeState::step`] (Q31, 2^30: 2^16 sensor counts = 65 mm at
/// 1 um); larger inputs are clamped (the processor flags them `SATURATED`).
pub const FIXED_INPUT_LIMIT: i32 = 1 << 30;

/// With a zero input, an f32 cascade whose output falls below this (2^-100 m, 7.9e-31 m) is
/// reset to exactly 0 instead of cycling among denormals.
pub const FLUSH_BELOW: f32 = 7.888609e-31;

/// State of one channel of the f32 cascade (like DF1: the cascade input history and each
/// section's output history).
///
/// DC gain 1: a constant input (here 531 um, the size of a raw curvature) settles to the
/// constant within a few f32 ulps, and a zero input afterwards reaches exactly 0
/// ([`FLUSH_BELOW`]):
///
/// ```rust
/// use firmware_core::butterworth::{coefficients, FloatCascadeState};
///
/// let mut f = FloatCascadeState::new();
/// let x = 531e-6_f32;
/// let mut y = 0.0;
/// for _ in 0..3000 {
///     y = f.step(&coefficients::SECTIONS_FLOAT, x);
/// }
/// assert!((y - x).abs() <= 4.0 * f32::EPSILON * x);
/// for _ in 0..6000 {
///     y = f.step(&coefficients::SECTIONS_FLOAT, 0.0);
/// }
/// assert_eq!(y, 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FloatCascadeState {
    x: [f32; 2],
    y: [[f32; 2]; SECTIONS],
    residue: [f32; SECTIONS],
}

impl FloatCascadeState {
    /// Zero state.
    pub const fn new() -> Self {
        FloatCascadeState {
            x: [0.0; 2],
            y: [[0.0; 2]; SECTIONS],
            residue: [0.0; SECTIONS],
        }
    }

    /// Filters one sample through `sections`.
    // Out of line: measured fewer instructions per frame than inlined into
    // `Processor::push` (register pressure), and a symbol of its own for the benchmark.
    #[inline(never)]
    pub fn step(&mut self, sections: &[FloatSectionCoefficients; SECTIONS], x: f32) -> f32 {
        let (mut x0, mut x1, mut x2) = (x, self.x[0], self.x[1]);
        self.x = [x, self.x[0]];
        for ((c, y), e) in sections
            .iter()
            .zip(self.y.iter_mut())
            .zip(self.residue.iter_mut())
        {
            let u = c.b[0] * x0 + c.b[1] * x1 + c.b[2] * x2;
            let d = (u - c.k * y[0] + c.r * (y[0] - y[1])) + *e;
            let out = y[0] + d;
            // Fast2Sum: the exact rounding error of `y1 + d` (|d| <= |y1| in practice), fed
            // back next step so the integrator `y = y1 + d` has no dead band around DC.
            *e = d - (out - y[0]);
            x1 = y[0];
            x2 = y[1];
            *y = [out, y[0]];
            x0 = out;
        }
        if x == 0.0 && x0.abs() < FLUSH_BELOW {
            // Zero input and an output below 1e-30 m: without this the recursion would sit on
            // a limit cycle among denormals instead of reaching exactly 0.
            *self = FloatCascadeState::new();
            return 0.0;
        }
        x0
    }
}

impl FloatCascadeState {
    /// Writes the state (input history, section outputs, residues; f32 bit patterns).
    pub(crate) fn save(&self, w: &mut crate::state::Writer<'_>) {
        w.f32s(&self.x);
        for y in &self.y {
            w.f32s(y);
        }
        w.f32s(&self.residue);
    }
    /// Reads what [`FloatCascadeState::save`] wrote.
    pub(crate) fn load(&mut self, r: &mut crate::state::Reader<'_>) {
        r.f32s(&mut self.x);
        for y in &mut self.y {
            r.f32s(y);
        }
        r.f32s(&mut self.residue);
    }
}

/// Impulse-response samples [`group_delay_samples`] sums (the response has decayed below
/// 1e-12 of its peak long before: slowest pole radius 0.9785).
const GROUP_DELAY_SPAN: usize = 8000;

/// Low-frequency (DC) group delay of the compiled-in cascade, in samples: the first moment
/// `sum(n h[n]) / sum(h[n])` of its impulse response `h`, measured by running an impulse
/// through the f32 cascade ([`FloatCascadeState`], the firmware's own arithmetic) over
/// 8000 samples, summed in f64. For the 9th-order 20 Hz filter at 1 kHz this
/// is 45.77 samples (45.77 ms; 0.92 m at 20 m/s), the analytic `1 / (wc sin(pi / 2n))` of a
/// Butterworth low-pass with the bilinear transform's prewarped `wc = 2 fs tan(pi fc / fs)`
/// (tests/butterworth.rs).
///
/// ```rust
/// let delay = firmware_core::butterworth::group_delay_samples();
/// assert!((delay - 45.77).abs() < 0.005, "{delay}");
/// ```
pub fn group_delay_samples() -> f64 {
    let mut cascade = FloatCascadeState::new();
    let (mut moment, mut area) = (0.0f64, 0.0f64);
    let mut input = 1.0f32;
    for n in 0..GROUP_DELAY_SPAN {
        let y = cascade.step(&coefficients::SECTIONS_FLOAT, input) as f64;
        input = 0.0;
        moment += n as f64 * y;
        area += y;
    }
    moment / area
}
