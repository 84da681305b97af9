//! The values a numeric row accepts: [`Allowed`], declared as the row's `min`/`max` and
//! checked by the table ([`crate::variables`]) before the row's setter runs, in fmi2Set*,
//! fmi3Set* and when a serialized state is read. Its texts: the requirement of a refusal
//! ("must be in [0.1, 10] m") and the condition of a variable's description
//! ("0 < span <= 10000").
//!
//! ```
//! use fmi2::allowed::Allowed;
//!
//! let spacing = Allowed::closed(0.1, 10.0);
//! assert!(spacing.contains(2.0) && !spacing.contains(f64::NAN));
//! assert_eq!(
//!     spacing.refusal("sensor_spacing_m", Some("m"), 20.0, |v| format!("{v}")),
//!     "sensor_spacing_m = 20: must be in [0.1, 10] m"
//! );
//! assert_eq!(Allowed::one_of(&[3.0, 5.0]).requirement(None, |v| format!("{v}")), "must be 3 or 5");
//! let snr = Allowed::new(0.0, true, 300.0, false).or_off();
//! assert!(snr.contains(0.0) && !snr.contains(-1.0));
//! assert_eq!(snr.requirement(Some("dB"), |v| format!("{v}")), "must be 0 (off) or in (0, 300] dB");
//! assert_eq!((snr.min(), snr.max()), (Some(0.0), Some(300.0)));
//! assert_eq!(Allowed::new(-1.0, false, f64::INFINITY, false).condition("track"), "-1 <= track");
//! ```

use crate::description::format_real;

/// An interval `lo <(=) v <(=) hi` (an infinite `hi`: no upper bound), optionally with 0 as
/// "off" outside it, optionally only some values inside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allowed {
    pub lo: f64,
    /// `lo` itself is not allowed.
    pub lo_open: bool,
    pub hi: f64,
    /// `hi` itself is not allowed.
    pub hi_open: bool,
    /// 0 is allowed too and means "off" (the interval may exclude it).
    pub zero_is_off: bool,
    /// If not empty, only these values (ascending; `lo` and `hi` are the first and last).
    pub only: &'static [f64],
}

impl Allowed {
    /// The interval from `lo` to `hi`, each bound included unless `open`.
    pub const fn new(lo: f64, lo_open: bool, hi: f64, hi_open: bool) -> Allowed {
        Allowed {
            lo,
            lo_open,
            hi,
            hi_open,
            zero_is_off: false,
            only: &[],
        }
    }

    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Allowed {
        Allowed::new(lo, false, hi, false)
    }

    /// Exactly `values` (ascending, not empty), e.g. a sensor count of 3 or 5.
    pub const fn one_of(values: &'static [f64]) -> Allowed {
        Allowed {
            only: values,
            ..Allowed::closed(values[0], values[values.len() - 1])
        }
    }

    /// The same, and 0 = off.
    pub const fn or_off(self) -> Allowed {
        Allowed {
            zero_is_off: true,
            ..self
        }
    }

    /// Whether `v` is allowed (NaN never is).
    pub fn contains(&self, v: f64) -> bool {
        if self.zero_is_off && v == 0.0 {
            return true;
        }
        if !self.only.is_empty() {
            return self.only.contains(&v);
        }
        let above = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        let below = if self.hi_open {
            v < self.hi
        } else {
            v <= self.hi
        };
        above && below
    }

    /// Declared `min`: `lo` (0 with "off" below it), none for -inf.
    pub fn min(&self) -> Option<f64> {
        let lo = if self.zero_is_off {
            self.lo.min(0.0)
        } else {
            self.lo
        };
        Some(lo).filter(|v| v.is_finite())
    }

    /// Declared `max`: `hi`, none for +inf.
    pub fn max(&self) -> Option<f64> {
        Some(self.hi).filter(|v| v.is_finite())
    }

    /// What a refused value must be, numbers written by `number`, e.g. "must be in [0.1, 10]
    /// m", "must be >= -1", "must be 1000 Hz", "must be 3 or 5", "must be 0 (off) or in (0, 300]
    /// dB".
    pub fn requirement(&self, unit: Option<&str>, number: fn(f64) -> String) -> String {
        let unit = unit.map_or(String::new(), |u| format!(" {u}"));
        if !self.only.is_empty() {
            let mut values: Vec<String> = self.only.iter().map(|v| number(*v)).collect();
            let last = values.pop().unwrap_or_default();
            return match values.is_empty() {
                true => format!("must be {last}{unit}"),
                false => format!("must be {} or {last}{unit}", values.join(", ")),
            };
        }
        let single = self.lo == self.hi && !self.lo_open && !self.hi_open;
        let range = if single {
            number(self.lo)
        } else if self.hi.is_infinite() {
            format!(
                "{} {}",
                if self.lo_open { ">" } else { ">=" },
                number(self.lo)
            )
        } else {
            format!(
                "in {}{}, {}{}",
                if self.lo_open { "(" } else { "[" },
                number(self.lo),
                number(self.hi),
                if self.hi_open { ")" } else { "]" }
            )
        };
        match self.zero_is_off {
            true => format!("must be 0 (off) or {range}{unit}"),
            false => format!("must be {range}{unit}"),
        }
    }

    /// The one-line refusal of `v` for the variable `name`: `"name = v: requirement"`.
    pub fn refusal(
        &self,
        name: &str,
        unit: Option<&str>,
        v: f64,
        number: fn(f64) -> String,
    ) -> String {
        format!("{name} = {}: {}", number(v), self.requirement(unit, number))
    }

    /// The interval in words for `name`, bounds written as the model description writes
    /// numbers: `0 < span <= 10000`, `-1 <= track` (exclusive bounds are `<`).
    pub fn condition(&self, name: &str) -> String {
        let lo = if self.lo_open { "<" } else { "<=" };
        if self.hi.is_infinite() {
            format!("{} {lo} {name}", format_real(self.lo))
        } else {
            let hi = if self.hi_open { "<" } else { "<=" };
            format!(
                "{} {lo} {name} {hi} {}",
                format_real(self.lo),
                format_real(self.hi)
            )
        }
    }
}
