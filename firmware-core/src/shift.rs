//! Time-shift buffers: the first half of each indicator stored against travelled distance and
//! read back at exactly `distance - shift`, by 4-point Lagrange (cubic) interpolation where
//! the entries are uniformly spaced and linear interpolation elsewhere.
//!
//! # Capacity and speed range
//! [`ShiftLines`] holds one ring of `N` distances with two value arrays: the long line
//! (`N` entries, kurtosis, two spacings) and the short line (the newest `M` entries, curvature
//! and curvature without pitch, one spacing). An entry is stored only if the vehicle has moved
//! at least `min_step = max(ceil(long / (N - 2)), ceil(short / (M - 2)))` odometer counts since
//! the previous one, so each line always spans its shift whatever the speed (down to
//! standstill). When the vehicle covers at least `min_step` per frame every frame is stored;
//! at constant speed with the shift a multiple of the step the lookup lands exactly on a
//! stored sample and the road cancels exactly. At other speeds, and while accelerating, it
//! cancels up to the cubic interpolation error `0.0234 dx^4 max|F''''|` (dx = step per
//! frame, F the half's road terms). Below `min_step` per frame entries are spaced
//! `min_step`..`2 min_step` apart and the line interpolates linearly (error
//! `dx^2 / 8 max|F''|`).
//!
//! With [`crate::Processor`]'s sizes (N = 256, M = 128) at 1 kHz: 5 sensors (1 m spacing),
//! every frame is stored from 7.94 m/s up; 3 sensors (2 m spacing, short line only) from
//! 15.9 m/s up. The upper limit is [`crate::Config::speed_max_m_s`]; tested 5-30 m/s with
//! acceleration up to 4 m/s^2 (tests/indicators.rs).
//!
//! With [`crate::ShiftMode::FixedFrames`] the processor feeds the same lines the frame count
//! instead of the distance (shifts in frames): the naive constant time shift, which lets the
//! road through whenever the speed differs from the nominal one (tests/shift_mode.rs).
#![forbid(unsafe_code)]

use core::num::NonZeroU32;

/// Read position of one line: its shift and the absolute index of the entry at or before
/// the last looked-up distance.
#[derive(Clone, Copy, Debug)]
struct Tap {
    shift: u32,
    cursor: u32,
}

/// One distance ring with a long (`N`, 1 value) and a short (`M`, 2 values) line.
/// `N` and `M` are powers of two, `M <= N`. Values are Q14 indicator halves.
#[derive(Clone, Debug)]
pub struct ShiftLines<const N: usize, const M: usize> {
    distance: [u32; N],
    long: [[i32; 1]; N],
    short: [[i32; 2]; M],
    /// Entries written since the last reset (absolute index of the next entry).
    written: u32,
    min_step: u32,
    long_tap: Tap,
    short_tap: Tap,
}

impl<const N: usize, const M: usize> ShiftLines<N, M> {
    const MASK: usize = {
        assert!(N.is_power_of_two() && M.is_power_of_two() && M >= 8 && M <= N && N <= (1 << 20));
        N - 1
    };

    /// Empty lines for shifts of `short_shift` and `long_shift` odometer counts (0 = unused).
    pub const fn new(short_shift: u32, long_shift: u32) -> Self {
        let a = long_shift.div_ceil((N - 2) as u32);
        let b = short_shift.div_ceil((M - 2) as u32);
        let min_step = if a > b { a } else { b };
        ShiftLines {
            distance: [0; N],
            long: [[0; 1]; N],
            short: [[0; 2]; M],
            written: 0,
            min_step: if min_step == 0 { 1 } else { min_step },
            long_tap: Tap {
                shift: long_shift,
                cursor: 0,
            },
            short_tap: Tap {
                shift: short_shift,
                cursor: 0,
            },
        }
    }

    /// Smallest distance between stored entries, odometer counts.
    pub const fn min_step(&self) -> u32 {
        self.min_step
    }

    /// Forgets every entry.
    pub fn reset(&mut self) {
        self.written = 0;
        self.long_tap.cursor = 0;
        self.short_tap.cursor = 0;
    }

    /// True when the entry counter is close to its limit (> 49 days at 1 kHz): restart.
    pub fn needs_restart(&self) -> bool {
        self.written >= u32::MAX - 1
    }

    /// Stores the halves at `distance` (odometer counts since restart, non-decreasing,
    /// wrapping) if the vehicle moved at least `min_step` since the last stored entry.
    /// Returns whether it stored.
    pub fn push(&mut self, distance: u32, short: [i32; 2], long: i32) -> bool {
        if self.written > 0 {
            let last = self.distance[(self.written.wrapping_sub(1) as usize) & Self::MASK];
            if distance.wrapping_sub(last) < self.min_step {
                return false;
            }
        }
        let i = self.written as usize;
        self.distance[i & Self::MASK] = distance;
        self.long[i & Self::MASK] = [long];
        self.short[i & (M - 1)] = short;
        self.written = self.written.saturating_add(1);
        true
    }

    /// Both lines in one call: the short-line halves at `distance - short_shift` and the
    /// long-line half at `distance - long_shift`, each `None` while warming up (or not
    /// looked up). Only the short halves whose bit is set in `short_select` (bit 0: the
    /// first value, bit 1: the second) need be interpolated, the others may be 0;
    /// `short_select == 0` skips the short line, `!long` the long one.
    pub fn lookup(
        &mut self,
        distance: u32,
        short_select: u32,
        long: bool,
    ) -> (Option<[i32; 2]>, Option<i32>) {
        // Two out-of-line instances, both lookups sharing the prologue and arguments: the
        // second half alone (curvature without pitch, the vehicle build's choice) and both
        // halves (also used for the first half alone, flash).
        let (short, long) = match short_select & 3 {
            0 | 2 => self.lookup_lines::<2>(distance, long),
            _ => self.lookup_lines::<3>(distance, long),
        };
        (if short_select & 3 == 0 { None } else { short }, long)
    }

    // Out of line: measured fewer instructions per frame than inlined (register pressure).
    #[inline(never)]
    fn lookup_lines<const SHORT: u32>(
        &mut self,
        distance: u32,
        long: bool,
    ) -> (Option<[i32; 2]>, Option<i32>) {
        let short = lookup::<N, M, 2, SHORT>(
            &self.distance,
            self.written,
            &self.short,
            &mut self.short_tap,
            distance,
        );
        let long = if long {
            lookup::<N, N, 1, 1>(
                &self.distance,
                self.written,
                &self.long,
                &mut self.long_tap,
                distance,
            )
            .map(|[v]| v)
        } else {
            None
        };
        (short, long)
    }

    /// Writes the header (shifts, ring step), the entry counter, the cursors and both rings.
    pub(crate) fn save(&self, w: &mut crate::state::Writer<'_>) {
        w.u32(self.short_tap.shift);
        w.u32(self.long_tap.shift);
        w.u32(self.min_step);
        w.u32(self.written);
        w.u32(self.long_tap.cursor);
        w.u32(self.short_tap.cursor);
        for &d in &self.distance {
            w.u32(d);
        }
        for v in &self.long {
            w.i32s(v);
        }
        for v in &self.short {
            w.i32s(v);
        }
    }

    /// Reads what [`ShiftLines::save`] wrote; the header must match these lines'.
    pub(crate) fn load(
        &mut self,
        r: &mut crate::state::Reader<'_>,
    ) -> Result<(), crate::state::StateError> {
        let header = [r.u32(), r.u32(), r.u32()];
        if header != [self.short_tap.shift, self.long_tap.shift, self.min_step] {
            return Err(crate::state::StateError::Configuration);
        }
        self.written = r.u32();
        self.long_tap.cursor = r.u32();
        self.short_tap.cursor = r.u32();
        for d in &mut self.distance {
            *d = r.u32();
        }
        for v in &mut self.long {
            r.i32s(v);
        }
        for v in &mut self.short {
            r.i32s(v);
        }
        Ok(())
    }

    /// The short-line halves at `distance - short_shift`, or `None` while warming up.
    pub fn lookup_short(&mut self, distance: u32) -> Option<[i32; 2]> {
        self.lookup(distance, 3, false).0
    }

    /// The long-line half at `distance - long_shift`, or `None` while warming up.
    pub fn lookup_long(&mut self, distance: u32) -> Option<i32> {
        self.lookup(distance, 0, true).1
    }
}

/// Interpolates `values` (the newest `L` entries of the ring) at `distance - tap.shift`,
/// the components whose bit is set in `SELECT` (the others are 0).
#[inline(always)]
fn lookup<const N: usize, const L: usize, const W: usize, const SELECT: u32>(
    dist: &[u32; N],
    written: u32,
    values: &[[i32; W]; L],
    tap: &mut Tap,
    distance: u32,
) -> Option<[i32; W]> {
    if written == 0 {
        return None;
    }
    // Distances wrap mod 2^32; inside a window (< 2^30 counts) compare wrapping differences.
    let target = distance.wrapping_sub(tap.shift);
    let after = |a: u32, b: u32| (a.wrapping_sub(b) as i32) > 0;
    let d = |k: u32| dist[(k as usize) & (N - 1)];
    let v = |k: u32| values[(k as usize) & (L - 1)];
    let oldest = written.saturating_sub(L as u32);
    // The cursor advances in a local (one store), carrying the distances it has loaded:
    // `dc = d(c)` and, once the scan stops before the newest entry, `dn = d(c + 1)`.
    let mut c = if tap.cursor < oldest {
        oldest
    } else {
        tap.cursor
    };
    let mut dc = d(c);
    if after(dc, target) {
        tap.cursor = c;
        return None;
    }
    let mut dn = 0;
    let mut has_next = false;
    while c + 1 < written {
        dn = d(c + 1);
        if after(dn, target) {
            has_next = true;
            break;
        }
        c += 1;
        dc = dn;
    }
    tap.cursor = c;
    let num = target.wrapping_sub(dc);
    if num == 0 {
        let mut out = v(c);
        for (k, o) in out.iter_mut().enumerate() {
            if SELECT & (1 << k) == 0 {
                *o = 0;
            }
        }
        return Some(out);
    }
    if !has_next || c == oldest {
        // Target beyond the newest entry (cannot happen while shift >= min_step), or the
        // cubic's entry before is missing: one more frame of warm-up.
        return None;
    }
    let h1 = dn.wrapping_sub(dc);
    let mut den = h1;
    let mut num = num;
    // Weight in Q16: reduce num/den to 16 bits first so (num << 16) fits u32.
    let excess = 16u32.saturating_sub(den.leading_zeros());
    den >>= excess;
    num >>= excess;
    let w = NonZeroU32::new(den).map_or(0, |den| (num << 16) / den) as i32;
    let (lo, hi) = (v(c), v(c + 1));
    let mut out = [0i32; W];
    // Cubic (4-point Lagrange) when the entries k-1 .. k+2 are uniformly spaced to 0.1 %
    // (constant speed or smooth acceleration); linear otherwise (dropouts, decimated
    // entries at low speed, the newest entry).
    let tol = h1 >> 10;
    let uniform = c + 2 < written
        && within(h1, dc.wrapping_sub(d(c - 1)), tol)
        && within(h1, d(c + 2).wrapping_sub(dn), tol);
    if uniform {
        let (before, next) = (v(c - 1), v(c + 2));
        let l = cubic_weights(w);
        for k in 0..W {
            if SELECT & (1 << k) == 0 {
                continue;
            }
            let acc = l[0] as i64 * before[k] as i64
                + l[1] as i64 * lo[k] as i64
                + l[2] as i64 * hi[k] as i64
                + l[3] as i64 * next[k] as i64;
            out[k] = round_q16_saturating(acc);
        }
    } else {
        for k in 0..W {
            if SELECT & (1 << k) == 0 {
                continue;
            }
            let (a, b) = (lo[k] as i64, hi[k] as i64);
            out[k] = (a + (((b - a) * w as i64 + (1 << 15)) >> 16)) as i32;
        }
    }
    Some(out)
}

/// `|a - b| <= tol` for a, b < 2^31 and tol < 2^30 (entry spacings and their tolerance: an
/// entry spacing is at most `max_step_counts * (max_gap_frames + 1) <= 2^30`) as one
/// unsigned compare: `a - b + tol` in [0, 2 tol] (test `within_matches_abs_diff`).
#[inline(always)]
fn within(a: u32, b: u32, tol: u32) -> bool {
    a.wrapping_sub(b).wrapping_add(tol) <= 2 * tol
}

/// `acc / 2^16` rounded (half up) and saturated to i32, for |acc| < 2^62. The result fits
/// iff `t = acc + 2^15` is in [-2^47, 2^47), i.e. iff the high word of `t` is in
/// [-2^15, 2^15): one add and compare on that word (test `rounding_matches_the_i64_form`).
#[inline(always)]
fn round_q16_saturating(acc: i64) -> i32 {
    let t = acc + (1 << 15);
    let fits = (((t >> 32) as i32 as u32).wrapping_add(1 << 15)) < (1 << 16);
    if fits {
        (t >> 16) as i32
    } else if t > 0 {
        i32::MAX
    } else {
        i32::MIN
    }
}

#[inline(always)]
/// Q16 weights of 4-point Lagrange interpolation at `t = w / 2^16` in [0, 1] between nodes
/// -1, 0, 1, 2: `-t(t-1)(t-2)/6, (t+1)(t-1)(t-2)/2, -(t+1)t(t-2)/2, (t+1)t(t-1)/6`. The
/// third is `1 - (the others)` so they sum to exactly 2^16.
fn cubic_weights(w: i32) -> [i32; 4] {
    const ONE: i32 = 1 << 16;
    // Products shifted back by `shift` bits (floor). `mul64` is a 32 x 32 -> 64 product
    // (SMULL); `mul32` a 32-bit one (MUL), used where the product provably fits i32 for every
    // w in [0, 2^16]: |t (t-1)| <= 2^30; |t (t-1)| (2-t) and |t (t-1)| (1+t) are at most
    // 0.385 * 2^32 + 2^17 < 2^31 (max of t(1-t)(2-t) and t(1-t)(1+t) on [0, 1]); after the
    // shift they are below 2^15 and times 43691 below 2^31. (Exhaustively equal to the
    // all-64-bit form: test `cubic_weights_match_the_64_bit_form`.)
    let mul64 = |a: i32, b: i32, shift: u32| ((a as i64 * b as i64) >> shift) as i32;
    let mul32 = |a: i32, b: i32, shift: u32| a.wrapping_mul(b) >> shift;
    let (t, tm1, tm2, tp1) = (w, w - ONE, w - 2 * ONE, w + ONE);
    let t_tm1 = mul32(t, tm1, 16);
    // x / 6 as (x * 43691) >> 18 (floor): no division in the per-frame path. The weights
    // need not be exact, only deterministic and summing to 1.
    let lm = mul32(-mul32(t_tm1, tm2, 16), 43691, 18);
    let l0 = mul64(mul64(tp1, tm1, 16), tm2, 17);
    let l2 = mul32(mul32(t_tm1, tp1, 16), 43691, 18);
    let l1 = ONE - lm - l0 - l2;
    [lm, l0, l1, l2]
}

#[cfg(test)]
mod tests {
    /// The weights with every product in 64 bits (the original form).
    fn cubic_weights_64(w: i32) -> [i32; 4] {
        const ONE: i32 = 1 << 16;
        let mul = |a: i32, b: i32, shift: u32| ((a as i64 * b as i64) >> shift) as i32;
        let (t, tm1, tm2, tp1) = (w, w - ONE, w - 2 * ONE, w + ONE);
        let t_tm1 = mul(t, tm1, 16);
        let lm = mul(-mul(t_tm1, tm2, 16), 43691, 18);
        let l0 = mul(mul(tp1, tm1, 16), tm2, 17);
        let l2 = mul(mul(t_tm1, tp1, 16), 43691, 18);
        [lm, l0, (1 << 16) - lm - l0 - l2, l2]
    }

    #[test]
    // Safe integer arithmetic over 300 000 cases: under Miri it takes tens of minutes and finds
    // nothing the normal run does not.
    #[cfg_attr(miri, ignore)]
    fn within_matches_abs_diff() {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut cases = std::vec![(0u32, 0u32, 0u32), ((1 << 31) - 1, 0, (1 << 30) - 1)];
        for _ in 0..300_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let a = (x as u32) >> (1 + (x >> 32) as u32 % 31);
            let tol = ((x >> 40) as u32) >> (2 + (x >> 59) as u32 % 29);
            let b = match x % 3 {
                0 => a.wrapping_add(tol).wrapping_sub((x >> 20) as u32 % 3),
                1 => a.saturating_sub(tol).wrapping_add((x >> 20) as u32 % 3),
                _ => (x >> 33) as u32 >> 1,
            };
            cases.push((a, b & ((1 << 31) - 1), tol));
        }
        for (a, b, tol) in cases {
            assert_eq!(
                super::within(a, b, tol),
                a.abs_diff(b) <= tol,
                "{a} {b} {tol}"
            );
        }
    }

    #[test]
    // Safe integer arithmetic over 200 000 cases: under Miri it takes tens of minutes and finds
    // nothing the normal run does not.
    #[cfg_attr(miri, ignore)]
    fn rounding_matches_the_i64_form() {
        let reference = |acc: i64| {
            let v = (acc + (1 << 15)) >> 16;
            if v as i32 as i64 == v {
                v as i32
            } else if v > 0 {
                i32::MAX
            } else {
                i32::MIN
            }
        };
        let mut values = std::vec![0i64, 1, -1, (1 << 62) - 1, -(1 << 62) + 1];
        for b in [1i64 << 47, 1 << 15, 1 << 16, 1 << 31, 1 << 32, 1 << 48] {
            for d in -3..=3 {
                values.extend([b + d, -b + d, b - (1 << 15) + d, -b - (1 << 15) + d]);
            }
        }
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            values.push((x as i64) >> (1 + (x % 40)));
        }
        for acc in values {
            assert_eq!(
                super::round_q16_saturating(acc),
                reference(acc),
                "acc = {acc}"
            );
        }
    }

    #[test]
    fn cubic_weights_match_the_64_bit_form() {
        for w in 0..=(1 << 16) {
            assert_eq!(super::cubic_weights(w), cubic_weights_64(w), "w = {w}");
        }
    }

    #[test]
    fn cubic_weights_reproduce_a_cubic() {
        // f(x) = x^3 - 2x^2 + 3 at nodes -1, 0, 1, 2 interpolated at t is f(t) (to rounding).
        let f = |x: f64| x * x * x - 2.0 * x * x + 3.0;
        for w in [0, 1, 12345, 32768, 50000, 65535, 65536] {
            let l = super::cubic_weights(w);
            assert_eq!(l.iter().sum::<i32>(), 1 << 16);
            let t = w as f64 / 65536.0;
            let got: f64 = l
                .iter()
                .zip([-1.0, 0.0, 1.0, 2.0])
                .map(|(&l, x)| l as f64 * f(x))
                .sum::<f64>()
                / 65536.0;
            assert!((got - f(t)).abs() < 1e-3, "t = {t}: {got} vs {}", f(t));
        }
        assert_eq!(super::cubic_weights(0), [0, 1 << 16, 0, 0]);
    }
}
