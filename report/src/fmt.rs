//! Numbers as a report's text writes them. Each function names its precision; lengths come in
//! metres and are written in micrometres, ratios are written in per cent. The CSVs write
//! floats with [`crate::csv::float`] (round trip) instead.

/// `x` with `decimals` (>= 1) decimals, trailing zeros and then a trailing point dropped.
///
/// ```
/// use report::fmt::trimmed;
/// assert_eq!(trimmed(2.5, 2), "2.5");
/// assert_eq!(trimmed(3.0, 1), "3");
/// assert_eq!(trimmed(0.666, 2), "0.67");
/// ```
pub fn trimmed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// `x` in scientific notation with `decimals` decimals in the mantissa.
///
/// ```
/// use report::fmt::sci;
/// assert_eq!(sci(0.000123, 2), "1.23e-4");
/// assert_eq!(sci(2.5e-7, 1), "2.5e-7");
/// ```
pub fn sci(x: f64, decimals: usize) -> String {
    format!("{x:.decimals$e}")
}

/// A length `m` (metres) in micrometres with `decimals` decimals, no unit.
///
/// ```
/// use report::fmt::um_fixed;
/// assert_eq!(um_fixed(2.3e-6, 3), "2.300");
/// assert_eq!(um_fixed(6.25e-7, 2), "0.62");
/// ```
pub fn um_fixed(m: f64, decimals: usize) -> String {
    format!("{:.decimals$}", m * 1e6)
}

/// A length `m` (metres) in micrometres, Rust's shortest form of `m * 1e6`, no unit.
///
/// ```
/// use report::fmt::um_shortest;
/// assert_eq!(um_shortest(5e-6), "5");
/// assert_eq!(um_shortest(0.5e-6), "0.5");
/// ```
pub fn um_shortest(m: f64) -> String {
    format!("{}", m * 1e6)
}

/// A length `m` (metres) in micrometres with at most `decimals` decimals ([`trimmed`]), no
/// unit.
///
/// ```
/// use report::fmt::um_trimmed;
/// assert_eq!(um_trimmed(5e-6, 2), "5");
/// assert_eq!(um_trimmed(6.8e-7, 2), "0.68");
/// ```
pub fn um_trimmed(m: f64, decimals: usize) -> String {
    trimmed(m * 1e6, decimals)
}

/// A ratio in per cent with at most `decimals` decimals ([`trimmed`]), no sign.
///
/// ```
/// use report::fmt::percent_trimmed;
/// assert_eq!(percent_trimmed(0.1, 1), "10");
/// assert_eq!(percent_trimmed(0.005, 1), "0.5");
/// ```
pub fn percent_trimmed(ratio: f64, decimals: usize) -> String {
    trimmed(ratio * 100.0, decimals)
}

/// A probability with 5 decimals, in scientific notation (2 decimals) below 1e-4; exactly 0
/// is "0" and NaN "-".
///
/// ```
/// use report::fmt::probability_5dp;
/// assert_eq!(probability_5dp(0.0668), "0.06680");
/// assert_eq!(probability_5dp(1.3e-16), "1.30e-16");
/// assert_eq!(probability_5dp(0.0), "0");
/// assert_eq!(probability_5dp(f64::NAN), "-");
/// ```
pub fn probability_5dp(p: f64) -> String {
    if p == 0.0 {
        "0".into()
    } else if p.is_nan() {
        "-".into()
    } else if p < 1e-4 {
        sci(p, 2)
    } else {
        format!("{p:.5}")
    }
}

/// A probability with 3 decimals, in scientific notation (1 decimal) when it is not 0 and
/// below 1e-3.
///
/// ```
/// use report::fmt::probability_3dp;
/// assert_eq!(probability_3dp(0.0419), "0.042");
/// assert_eq!(probability_3dp(0.0), "0.000");
/// assert_eq!(probability_3dp(2.4e-5), "2.4e-5");
/// ```
pub fn probability_3dp(p: f64) -> String {
    if p == 0.0 || p >= 1e-3 {
        format!("{p:.3}")
    } else {
        sci(p, 1)
    }
}

/// An observed proportion `p` of `failures` with its interval `(lo, hi)`, 3 decimals:
/// "0.125 [0.040, 0.310]"; with no failures only the upper bound, "0 (< 0.138)".
///
/// ```
/// use report::fmt::proportion_with_interval;
/// assert_eq!(proportion_with_interval(3, 0.125, (0.04, 0.31)), "0.125 [0.040, 0.310]");
/// assert_eq!(proportion_with_interval(0, 0.0, (0.0, 0.138)), "0 (< 0.138)");
/// ```
pub fn proportion_with_interval(failures: usize, p: f64, (lo, hi): (f64, f64)) -> String {
    if failures == 0 {
        format!("0 (< {hi:.3})")
    } else {
        format!("{p:.3} [{lo:.3}, {hi:.3}]")
    }
}
