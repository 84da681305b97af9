//! TSD displacement sensors (paper section 3, eq. 8–10) and the per-sample [`Outputs`].
//!
//! Sensor k sits at offset `e_k` from the CG (3 sensors: +2, 0, -2 m; 5 sensors: +2, +1, 0, -1,
//! -2 m; front first), i.e. at `x_k = x_front - axle_spacing / 2 + e_k`. Its reading is the
//! distance down to the surface under it, with everything up-positive (see `model` docs):
//! `h_k = standoff + bounce + e_k pitch - road(x_k) - bridge(x_k)`, `bridge(x_k)` being the beam
//! displacement at the sensor's own position from the element shape functions (0 off the
//! bridge). Readings in [`Outputs::h`] include noise but are not quantised; the integer counts
//! are `round(h / sensor_resolution)`.

use std::io::{self, Write};

/// Most sensors of any layout.
pub const MAX_SENSORS: usize = 5;

/// One output sample (SI units; sign conventions in the `model` module docs).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Outputs {
    /// Time, s.
    pub t: f64,
    /// Front-axle position from the left support, m.
    pub x_front: f64,
    /// Body bounce y_s, m (up-positive).
    pub bounce: f64,
    /// Body pitch θ_s, rad (nose-up positive).
    pub pitch: f64,
    /// Axle hops y_u1 (front), y_u2 (rear), m.
    pub axle: [f64; 2],
    /// Total tyre contact forces (static + dynamic), N, compression positive.
    pub force: [f64; 2],
    /// Beam displacement at midspan, m.
    pub w_mid: f64,
    /// Sensor readings incl. noise, not quantised, m; slots >= n_sensors are 0.
    pub h: [f64; MAX_SENSORS],
    /// Road height under each sensor, m.
    pub road: [f64; MAX_SENSORS],
    /// Beam displacement under each sensor, m (0 off the bridge).
    pub bridge: [f64; MAX_SENSORS],
    /// `round(h / sensor_resolution)`, saturating.
    pub h_counts: [i32; MAX_SENSORS],
    /// Pitch plus its measurement noise, rad.
    pub pitch_measured: f64,
    /// `round(pitch_measured / pitch_resolution)`, saturating.
    pub pitch_counts: i32,
    /// `round((x_front - x_front(0)) / odometer_resolution)`, wrapping modulo 2^32.
    pub odometer_counts: i32,
    /// Number of sensors in use.
    pub n_sensors: usize,
}

impl Outputs {
    /// The noise channels' values of this sample ([`crate::model::noise::CHANNELS`]): the
    /// readings `h` (0 for sensors the layout lacks), then the pitch (the clean signal D the
    /// noise of eq. 12 is added to; the SNR's var(D) is taken over them).
    pub fn noise_channels(&self) -> [f64; MAX_SENSORS + 1] {
        let mut c = [0.0; MAX_SENSORS + 1];
        c[..MAX_SENSORS].copy_from_slice(&self.h);
        c[MAX_SENSORS] = self.pitch;
        c
    }

    /// What the 3-sensor TSD (A, B, C at +2, 0, -2 m) records on a crossing, from this sample
    /// of the 5-sensor TSD (its A, C, E) on the same crossing. Bit-identical to running the
    /// 3-sensor layout with the same other parameters: the sensors do not touch the dynamics,
    /// and each sensor's noise stream is keyed by its position
    /// ([`crate::model::SensorLayout::slots_in_five`]). `None` unless this is a 5-sensor sample.
    pub fn three_sensor_subset(&self) -> Option<Outputs> {
        use crate::model::SensorLayout;
        if self.n_sensors != SensorLayout::Five.count() {
            return None;
        }
        let mut o = Outputs {
            h: [0.0; MAX_SENSORS],
            road: [0.0; MAX_SENSORS],
            bridge: [0.0; MAX_SENSORS],
            h_counts: [0; MAX_SENSORS],
            n_sensors: SensorLayout::Three.count(),
            ..*self
        };
        for (k, &slot) in SensorLayout::Three.slots_in_five().iter().enumerate() {
            o.h[k] = self.h[slot];
            o.road[k] = self.road[slot];
            o.bridge[k] = self.bridge[slot];
            o.h_counts[k] = self.h_counts[slot];
        }
        Some(o)
    }
}

/// `round(value / resolution)` as i32, saturating (NaN gives 0).
#[inline]
pub fn counts(value: f64, resolution: f64) -> i32 {
    round_to_i32(value / resolution)
}

/// [`counts`] of one resolution for many values, by a multiplication with the reciprocal
/// where that provably gives the same count, else by the division: the same counts, bit
/// for bit, mostly without a division.
///
/// Why it is exact: with `u = 2^-53`, `p = value * (1 / resolution)` (two roundings) and
/// `d = value / resolution` (one) differ by less than `4 u |p|`. Counts round half away from
/// zero, so they change only at the half-integers; when `p` is farther than that bound from
/// the nearest half-integer, `p` and `d` lie between the same two half-integers and round
/// to the same count. Otherwise (about 2 in 10^12 readings of 1 000 counts), and from
/// |p| = 2^31 - 1 on (where the count saturates), the division decides.
///
/// ```rust
/// use fmu::model::sensors::{counts, Quantizer};
///
/// let q = Quantizer::new(1e-6);
/// for v in [2.5e-6, -2.5e-6, 0.0012345, 7.0000005e-3, f64::NAN, 1e300, -3e-9, 2147.4836477] {
///     assert_eq!(q.counts(v), counts(v, 1e-6));
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantizer {
    resolution: f64,
    inverse: f64,
}

impl Quantizer {
    /// The quantizer of `resolution` (one LSB, in the value's unit).
    pub fn new(resolution: f64) -> Quantizer {
        Quantizer {
            resolution,
            inverse: 1.0 / resolution,
        }
    }

    /// `counts(value, resolution)`.
    #[inline(always)]
    pub fn counts(&self, value: f64) -> i32 {
        match self.certain(value) {
            (c, true) => c,
            _ => counts(value, self.resolution),
        }
    }

    /// The count by the reciprocal and whether it is certain (the same as [`counts`]), without
    /// branches: `p = value * (1 / resolution)` rounded to the nearest integer `n` by adding
    /// and taking away `1.5 * 2^52` (exact for |p| < 2^51; ties to even, but a tie is never
    /// certain), the count the low 32 bits of `p + 1.5 * 2^52`. Certain when |p| < 2^31 - 1
    /// (so the count fits) and `p` is farther than `2^-50 |p| + 10^-300` from the nearest
    /// half-integer, `0.5 - |p - n|` (`p - n` is exact). False for NaN and the infinities.
    #[inline(always)]
    fn certain(&self, value: f64) -> (i32, bool) {
        const LIMIT: f64 = 2_147_483_647.0; // 2^31 - 1
        const ROUNDER: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
                                                      // 4 u = 2^-51, doubled for margin; the absolute term covers underflow.
        const RELATIVE: f64 = 1.0 / 1_125_899_906_842_624.0; // 2^-50
        const ABSOLUTE: f64 = 1e-300;
        let p = value * self.inverse;
        let magnitude = p.abs();
        let shifted = p + ROUNDER;
        let nearest = shifted - ROUNDER;
        let from_half = 0.5 - (p - nearest).abs();
        let certain = (magnitude < LIMIT) & (from_half > RELATIVE * magnitude + ABSOLUTE);
        (shifted.to_bits() as u32 as i32, certain)
    }
}

/// `x.round() as i32` (half away from zero, saturating, NaN gives 0), for every `x`, without
/// the `round` library call the baseline x86-64 target makes (no SSE4.1 rounding
/// instruction): below 2^52 in magnitude the truncation `x as i64` is exact and so is the
/// fraction `x - trunc(x)`, which decides the step away from zero; from 2^52 on (and for NaN
/// and the infinities) `x` is already integral and the cast does the rest.
#[inline(always)]
fn round_to_i32(x: f64) -> i32 {
    if x.is_nan() || x.abs() >= INTEGRAL_FROM {
        return x as i32;
    }
    round_below_2_52(x).clamp(i32::MIN as i64, i32::MAX as i64) as i32
}

/// 2^52: from here on every `f64` is an integer.
const INTEGRAL_FROM: f64 = 4_503_599_627_370_496.0;

/// `x.round()` as i64 for |x| < 2^52 ([`round_to_i32`] says why it is exact).
#[inline(always)]
fn round_below_2_52(x: f64) -> i64 {
    let t = x as i64;
    let fraction = x - t as f64;
    // Without branches: the fraction of a noisy reading is as likely above 0.5 as below.
    t + (fraction >= 0.5) as i64 - (fraction <= -0.5) as i64
}

/// `round(value / resolution)` modulo 2^32 as i32 (two's complement wrap). Below 2^52 in
/// magnitude without the `round` and `fmod` library calls: the rounded quotient is an
/// integer `r` of less than 2^52, `r.rem_euclid(2^32)` (exact for integers) is its low 32
/// bits, which the wrapping cast `r as u32` takes directly.
pub fn wrapping_counts(value: f64, resolution: f64) -> i32 {
    let c = value / resolution;
    if c.abs() < INTEGRAL_FROM {
        return round_below_2_52(c) as u32 as i32;
    }
    wrapping_counts_by_library(c)
}

/// [`wrapping_counts`] of the quotient `c` by `f64::round` and `f64::rem_euclid` (NaN and
/// the infinities give 0).
fn wrapping_counts_by_library(c: f64) -> i32 {
    (c.round().rem_euclid(4_294_967_296.0) as u64 as u32) as i32
}

impl Outputs {
    /// CSV header `t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1..hN,road1..roadN,
    /// bridge1..bridgeN` (no newline).
    pub fn csv_header(n_sensors: usize) -> String {
        let mut s = String::from("t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid");
        for prefix in ["h", "road", "bridge"] {
            for k in 1..=n_sensors {
                s.push_str(&format!(",{prefix}{k}"));
            }
        }
        s
    }

    /// Writes this sample as one CSV line (with newline) matching [`Outputs::csv_header`].
    /// Floats use Rust's shortest round-trip representation.
    pub fn write_csv_row<W: Write>(&self, w: &mut W) -> io::Result<()> {
        write!(
            w,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            self.t,
            self.x_front,
            self.bounce,
            self.pitch,
            self.axle[0],
            self.axle[1],
            self.force[0],
            self.force[1],
            self.w_mid
        )?;
        for column in [&self.h, &self.road, &self.bridge] {
            for v in &column[..self.n_sensors] {
                write!(w, ",{v:?}")?;
            }
        }
        writeln!(w)
    }
}

/// The sensors' and the pitch's quantizers of a crossing ([`Params::sensor_resolution`],
/// [`Params::pitch_resolution`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Quantizers {
    pub sensor: Quantizer,
    pub pitch: Quantizer,
}

impl Quantizers {
    /// The quantizers of `p`'s resolutions.
    pub fn of(p: &super::params::Params) -> Quantizers {
        Quantizers {
            sensor: Quantizer::new(p.sensor_resolution),
            pitch: Quantizer::new(p.pitch_resolution),
        }
    }

    /// The counts of the first `n` readings `h` (the others 0) and of the `pitch`:
    /// [`Quantizer::counts`] of each, all six taken together without branches and the
    /// division done only when one of them is not certain.
    #[inline(always)]
    pub fn readings(
        &self,
        n: usize,
        h: &[f64; MAX_SENSORS],
        pitch: f64,
    ) -> ([i32; MAX_SENSORS], i32) {
        let quantizer = |i: usize| {
            if i < MAX_SENSORS {
                self.sensor
            } else {
                self.pitch
            }
        };
        let value = |i: usize| match i {
            _ if i < n => h[i],
            MAX_SENSORS => pitch,
            _ => 0.0,
        };
        let mut counts = [0; MAX_SENSORS + 1];
        let mut all_certain = true;
        for (i, c) in counts.iter_mut().enumerate() {
            let (count, certain) = quantizer(i).certain(value(i));
            *c = count;
            all_certain &= certain;
        }
        if !all_certain {
            for (i, c) in counts.iter_mut().enumerate() {
                *c = quantizer(i).counts(value(i));
            }
        }
        let mut h_counts = [0; MAX_SENSORS];
        h_counts.copy_from_slice(&counts[..MAX_SENSORS]);
        (h_counts, counts[MAX_SENSORS])
    }
}

#[cfg(test)]
mod round_tests {
    use super::round_to_i32;

    /// The rounding is `f64::round` then the saturating cast, on the edges and on a sweep of
    /// bit patterns.
    #[test]
    fn round_to_i32_is_round_then_cast() {
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            -1.5,
            2.5,
            -2.5,
            0.49999999999999994,
            -0.49999999999999994,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            9_007_199_254_740_993.0,
            i32::MAX as f64 + 0.5,
            i32::MIN as f64 - 0.5,
            i32::MAX as f64 - 0.5,
            i32::MIN as f64 + 0.5,
            2_147_483_647.4,
            -2_147_483_648.4,
        ];
        for k in -2000i64..2000 {
            xs.push(k as f64 / 4.0);
            xs.push(k as f64 * 1e6 + 0.5);
        }
        // Magnitudes the readings have: up to 2^31 counts.
        xs.extend(crate::model::test_values::patterns_and_uniform(
            200_000, 2.2e9,
        ));
        for x in xs {
            assert_eq!(
                round_to_i32(x),
                x.round() as i32,
                "{x:e} ({:#x})",
                x.to_bits()
            );
        }
    }
}

#[cfg(test)]
mod wrapping_tests {
    use super::{wrapping_counts, wrapping_counts_by_library};

    /// The same counts as `round` then `rem_euclid(2^32)` then the casts, on the edges and
    /// on a sweep of bit patterns and odometer-sized values.
    #[test]
    fn wrapping_counts_is_round_then_rem_euclid() {
        let two52 = 4_503_599_627_370_496.0f64;
        let mut cs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            -1.5,
            0.49999999999999994,
            -0.49999999999999994,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            two52,
            -two52,
            two52 - 0.5,
            -(two52 - 0.5),
            two52 - 1.0,
            -(two52 - 1.0),
            4_294_967_296.0,
            -4_294_967_296.0,
            4_294_967_295.5,
            -4_294_967_295.5,
            2_147_483_647.5,
            -2_147_483_648.5,
        ];
        for k in -20_000i64..20_000 {
            cs.extend([
                k as f64 / 4.0,
                k as f64 * 1e6 + 0.5,
                k as f64 * 4.3e11 - 0.5,
            ]);
        }
        cs.extend(crate::model::test_values::patterns_and_uniform(
            500_000, 1e13,
        ));
        for c in cs {
            // value / 1.0 is the value itself: the quotient is c.
            assert_eq!(
                wrapping_counts(c, 1.0),
                wrapping_counts_by_library(c),
                "{c:e} ({:#x})",
                c.to_bits()
            );
        }
    }
}

#[cfg(test)]
mod quantizer_tests {
    use super::{counts, Quantizer};

    fn next_up(x: f64) -> f64 {
        if x == 0.0 {
            f64::from_bits(1)
        } else if x > 0.0 {
            f64::from_bits(x.to_bits() + 1)
        } else {
            f64::from_bits(x.to_bits() - 1)
        }
    }

    fn next_down(x: f64) -> f64 {
        -next_up(-x)
    }

    /// The multiplication path gives the division's count: on values within a few ulps of
    /// every half-integer multiple of the resolution (where the two could round apart), on
    /// random readings of every magnitude, and on the edges, for the default resolutions
    /// and random ones.
    #[test]
    fn quantizer_counts_are_the_divisions() {
        let mut z = 0x2545_F491_4F6C_DD1Du64;
        let mut next = || {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            z
        };
        let mut resolutions = vec![1e-6, 1e-7, 1e-5, 2.5e-7, 3e-6, 1.0, 0.1];
        for _ in 0..20 {
            resolutions.push(10f64.powf(-8.0 + 6.0 * (next() >> 11) as f64 / (1u64 << 53) as f64));
        }
        let mut checked = 0usize;
        for &r in &resolutions {
            let q = Quantizer::new(r);
            let mut check = |v: f64| {
                assert_eq!(q.counts(v), counts(v, r), "value {v:e}, resolution {r:e}");
                checked += 1;
            };
            for v in [
                0.0,
                -0.0,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::MAX,
                f64::MIN,
                f64::MIN_POSITIVE,
                -f64::MIN_POSITIVE,
                2_147_483_647.5 * r,
                -2_147_483_648.5 * r,
                // Counts of 2^31 - 1 and beyond: saturated, not wrapped.
                2_147_483_646.7 * r,
                2_147_483_647.3 * r,
                2_147_483_647.7 * r,
                -2_147_483_647.7 * r,
                -2_147_483_648.3 * r,
                2_147_483_648.7 * r,
            ] {
                check(v);
            }
            for k in 0..20_000u64 {
                // A half-integer count m + 1/2 (some near 2^31) and its neighbours.
                let m = if k % 4 == 0 {
                    (next() % (1 << 31)) as f64
                } else {
                    (next() % 200_000) as f64
                };
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                let mut v = sign * (m + 0.5) * r;
                let mut w = v;
                for _ in 0..4 {
                    check(v);
                    check(w);
                    v = next_up(v);
                    w = next_down(w);
                }
                // A random reading of up to 2^31 counts.
                let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
                check((u * 4.4e9 - 2.2e9) * r);
                check(f64::from_bits(next()));
            }
        }
        assert!(checked > 4_000_000);
    }
}
