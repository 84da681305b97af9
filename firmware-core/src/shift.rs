//! Time-shift buffers: the first half of each indicator stored against travelled distance and
//! read back, by linear interpolation, at exactly `distance - shift`.
//!
//! # Capacity and speed range
//! A line holds `N` entries (compile-time). An entry is stored only if the vehicle has moved
//! at least `min_step = ceil(shift / (N - 2))` odometer counts since the previous stored entry,
//! so the ring always spans the shift whatever the speed (down to standstill). When the
//! vehicle covers at least `min_step` per frame every frame is stored and, at constant speed
//! with the shift a multiple of the step, the interpolation lands exactly on a stored sample:
//! the road cancels exactly. At lower speeds entries are spaced `min_step`..`2 min_step`
//! apart and the road cancels up to the linear-interpolation error over that spacing.
//! With [`crate::Processor`]'s lines at 1 kHz: kurtosis (2 m shift, 256 entries) and the
//! 5-sensor curvature (1 m, 128 entries) store every frame from 7.9 m/s up; the 3-sensor
//! curvature (2 m, 128 entries) from 15.9 m/s up. The upper limit is
//! [`crate::Config::speed_max_m_s`].
#![forbid(unsafe_code)]

use core::num::NonZeroU32;

/// A heapless ring of `(distance, [value; W])` entries with a monotone read cursor.
/// `N` must be a power of two. Values are Q14 indicator halves.
#[derive(Clone, Debug)]
pub struct ShiftLine<const N: usize, const W: usize> {
    distance: [u32; N],
    values: [[i32; W]; N],
    /// Entries written since the last reset (absolute index of the next entry).
    written: u32,
    /// Absolute index of the entry at or before the last looked-up distance.
    cursor: u32,
    /// Smallest distance between stored entries, odometer counts.
    min_step: u32,
    /// Shift distance, odometer counts.
    shift: u32,
}

impl<const N: usize, const W: usize> ShiftLine<N, W> {
    const MASK: usize = {
        assert!(N.is_power_of_two() && N >= 4 && N <= (1 << 20));
        N - 1
    };

    /// An empty line for a shift of `shift_counts` odometer counts (>= 1).
    pub const fn new(shift_counts: u32) -> Self {
        let spaces = (N - 2) as u32;
        ShiftLine {
            distance: [0; N],
            values: [[0; W]; N],
            written: 0,
            cursor: 0,
            min_step: shift_counts.div_ceil(spaces),
            shift: shift_counts,
        }
    }

    /// Smallest distance between stored entries, odometer counts.
    pub const fn min_step(&self) -> u32 {
        self.min_step
    }

    /// Forgets every entry.
    pub fn reset(&mut self) {
        self.written = 0;
        self.cursor = 0;
    }

    /// Stores `values` at `distance` (odometer counts since restart, non-decreasing, wrapping) if the
    /// vehicle moved at least `min_step` since the last stored entry. Returns whether stored.
    pub fn push(&mut self, distance: u32, values: [i32; W]) -> bool {
        if self.written > 0 {
            let last = self.distance[(self.written.wrapping_sub(1) as usize) & Self::MASK];
            if distance.wrapping_sub(last) < self.min_step {
                return false;
            }
        }
        let i = (self.written as usize) & Self::MASK;
        self.distance[i] = distance;
        self.values[i] = values;
        // 2^32 entries is > 49 days at 1 kHz; saturate rather than wrap (the processor
        // restarts long before, see `needs_restart`).
        self.written = self.written.saturating_add(1);
        true
    }

    /// True when the entry counter is close to its limit: restart the line.
    pub fn needs_restart(&self) -> bool {
        self.written >= u32::MAX - 1
    }

    /// The stored halves interpolated at `distance - shift`, or `None` while the line does
    /// not reach back that far (warming up).
    pub fn lookup(&mut self, distance: u32) -> Option<[i32; W]> {
        if self.written == 0 {
            return None;
        }
        // Distances wrap mod 2^32; everything inside a window (< 2^30 counts) is compared by
        // wrapping differences.
        let target = distance.wrapping_sub(self.shift);
        let after = |a: u32, b: u32| (a.wrapping_sub(b) as i32) > 0;
        let oldest = self.written.saturating_sub(N as u32);
        if self.cursor < oldest {
            self.cursor = oldest;
        }
        let d = |k: u32| self.distance[(k as usize) & Self::MASK];
        if after(d(self.cursor), target) {
            return None;
        }
        while self.cursor + 1 < self.written && !after(d(self.cursor + 1), target) {
            self.cursor += 1;
        }
        let lo = (self.cursor as usize) & Self::MASK;
        let num = target.wrapping_sub(d(self.cursor));
        if num == 0 {
            return Some(self.values[lo]);
        }
        if self.cursor + 1 >= self.written {
            // Target beyond the newest entry: cannot happen while shift >= min_step.
            return None;
        }
        let c = self.cursor;
        if c == oldest {
            // The cubic needs the entry before; one more frame of warm-up.
            return None;
        }
        let hi = ((c + 1) as usize) & Self::MASK;
        let h1 = d(c + 1).wrapping_sub(d(c));
        let mut den = h1;
        let mut num = num;
        // Weight in Q16: reduce num/den to 16 bits first so (num << 16) fits u32.
        let excess = 16u32.saturating_sub(den.leading_zeros());
        den >>= excess;
        num >>= excess;
        let w = NonZeroU32::new(den).map_or(0, |den| (num << 16) / den) as i32;
        let mut out = [0i32; W];
        // Cubic (4-point Lagrange) when the neighbours k-1, k+2 exist and the spacing is
        // uniform to 0.1 % (constant speed or smooth acceleration); linear otherwise (start
        // of the line, dropouts, decimated entries at low speed).
        let tol = h1 >> 10;
        let uniform = c + 2 < self.written
            && h1.abs_diff(d(c).wrapping_sub(d(c - 1))) <= tol
            && h1.abs_diff(d(c + 2).wrapping_sub(d(c + 1))) <= tol;
        if uniform {
            let lm = ((c - 1) as usize) & Self::MASK;
            let lp = ((c + 2) as usize) & Self::MASK;
            let l = cubic_weights(w);
            for k in 0..W {
                let acc = l[0] as i64 * self.values[lm][k] as i64
                    + l[1] as i64 * self.values[lo][k] as i64
                    + l[2] as i64 * self.values[hi][k] as i64
                    + l[3] as i64 * self.values[lp][k] as i64;
                let v = (acc + (1 << 15)) >> 16;
                out[k] = v.clamp(i32::MIN as i64, i32::MAX as i64) as i32;
            }
        } else {
            for k in 0..W {
                let a = self.values[lo][k] as i64;
                let b = self.values[hi][k] as i64;
                out[k] = (a + (((b - a) * w as i64 + (1 << 15)) >> 16)) as i32;
            }
        }
        Some(out)
    }
}

/// Q16 weights of 4-point Lagrange interpolation at `t = w / 2^16` in [0, 1] between nodes
/// -1, 0, 1, 2: `-t(t-1)(t-2)/6, (t+1)(t-1)(t-2)/2, -(t+1)t(t-2)/2, (t+1)t(t-1)/6`. The
/// third is `1 - (the others)` so they sum to exactly 2^16.
fn cubic_weights(w: i32) -> [i32; 4] {
    const ONE: i64 = 1 << 16;
    let t = w as i64;
    let tm1 = t - ONE;
    let tm2 = t - 2 * ONE;
    let tp1 = t + ONE;
    let t_tm1 = (t * tm1) >> 16;
    let lm = (-((t_tm1 * tm2) >> 16) / 6) as i32;
    let l0 = ((((tp1 * tm1) >> 16) * tm2 >> 16) / 2) as i32;
    let l2 = (((t_tm1 * tp1) >> 16) / 6) as i32;
    let l1 = (ONE as i32) - lm - l0 - l2;
    [lm, l0, l1, l2]
}

#[cfg(test)]
mod tests {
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
