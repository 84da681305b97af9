//! [`floor`] and [`floor_and_index`]: `f64::floor` without the library call.

/// `x.floor()`, bit for bit, for every `x`, without the `floor` library call the baseline
/// x86-64 target makes (no SSE4.1 rounding instruction).
///
/// Why it is exact: below 2^52 in magnitude the truncation `t = x as i64` is exact, and
/// `t as f64` is exact too (|t| < 2^52); truncation rounds towards zero, so it is the floor
/// unless it lies above `x` (a negative non-integer), then the floor is `t - 1`. The floor
/// of `x` always has the sign bit of `x` (it is at least +0 for `x >= +0`, at most -1 for
/// `x <= -2^-1074`, and -0 for -0), which `copysign` restores where `t` is 0 (`-0.0` and
/// `-0.3 < x < 0` give `t = 0`, but `floor(-0.0) = -0.0`; `x` in (-1, 0) gives -1 anyway).
/// From 2^52 on every `f64` is an integer, so `x` is its own floor; NaN and the infinities
/// are returned as they are (`f64::floor` returns them too).
#[inline(always)]
pub fn floor(x: f64) -> f64 {
    floor_and_index(x).0
}

/// `(x.floor(), x.floor() as i64)`, bit for bit, for every `x` ([`floor`]): below 2^52 the
/// index is the corrected truncation itself (exactly the floor, so casting the floor back
/// gives it), without a second conversion.
#[inline(always)]
pub fn floor_and_index(x: f64) -> (f64, i64) {
    const INTEGRAL_FROM: f64 = 4_503_599_627_370_496.0; // 2^52
    if x.is_nan() || x.abs() >= INTEGRAL_FROM {
        return (x, x as i64);
    }
    let t = x as i64;
    let t = t - ((t as f64) > x) as i64;
    ((t as f64).copysign(x), t)
}

#[cfg(test)]
mod tests {
    use super::{floor, floor_and_index};

    fn same(x: f64) {
        let (got, want) = (floor(x), x.floor());
        let (pair_floor, pair_index) = floor_and_index(x);
        assert_eq!(pair_index, want as i64, "{x:e} ({:#x})", x.to_bits());
        assert_eq!(
            pair_floor.to_bits(),
            got.to_bits(),
            "{x:e} ({:#x})",
            x.to_bits()
        );
        if want.is_nan() {
            assert!(got.is_nan(), "{x:e} ({:#x}): {got}", x.to_bits());
        } else {
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "{x:e} ({:#x}): {got:e} vs {want:e}",
                x.to_bits()
            );
        }
    }

    /// The same bits as `f64::floor` on the edges (signed zeros, exact integers and their
    /// neighbours, 2^52 and 2^53, the extremes, subnormals, NaN, the infinities), on a dense
    /// sweep of small values and on millions of random bit patterns and magnitudes.
    #[test]
    fn floor_is_f64_floor_bit_for_bit() {
        let two52 = 4_503_599_627_370_496.0f64;
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            0.49999999999999994,
            -0.49999999999999994,
            0.9999999999999999,
            -0.9999999999999999,
            1.0000000000000002,
            -1.0000000000000002,
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::from_bits(1),
            -f64::from_bits(1),
            f64::EPSILON,
            -f64::EPSILON,
            two52,
            -two52,
            two52 - 0.5,
            -(two52 - 0.5),
            two52 - 1.0,
            -(two52 - 1.0),
            2.0 * two52,
            -2.0 * two52,
            2.0 * two52 + 2.0,
            i64::MAX as f64,
            i64::MIN as f64,
            1e300,
            -1e300,
        ];
        for k in -100_000i64..100_000 {
            let x = k as f64;
            xs.extend([x, x / 8.0, x / 3.0, x * 1e-3, x * 1e9 + 0.5]);
            for d in [x.next_up(), x.next_down()] {
                xs.push(d);
            }
        }
        for k in 0..64 {
            let p = 2f64.powi(k);
            xs.extend([
                p,
                -p,
                p.next_up(),
                p.next_down(),
                -p.next_up(),
                -p.next_down(),
            ]);
        }
        // Magnitudes the road lookups have: sample indices of up to 2^20, either sign.
        xs.extend(crate::model::test_values::patterns_and_uniform(
            2_000_000, 1e6,
        ));
        for x in xs {
            same(x);
        }
    }
}
