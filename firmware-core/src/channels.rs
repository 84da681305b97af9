//! Which filter channels a [`crate::Processor`] runs: a vehicle build that needs only some
//! indicators, or only one arithmetic variant, pays only for those (each channel is one
//! 9th-order cascade per frame, about 120 instructions fixed / 110 f32 on Cortex-M4F).
#![forbid(unsafe_code)]

use crate::frame::{Indicator, INDICATORS};

/// One Butterworth arithmetic variant: Q31 fixed point
/// ([`crate::butterworth::FixedCascadeState`]) or f32
/// ([`crate::butterworth::FloatCascadeState`]); which filtered value a consumer of
/// [`crate::Output`] reads (the `filter` parameter of the processor FMU, `tsd --filter`) and
/// which cascades a [`Channels`] selection runs.
///
/// ```rust
/// use firmware_core::FilterVariant;
///
/// for f in FilterVariant::ALL {
///     assert_eq!(FilterVariant::from_name(f.name()), Some(f));
/// }
/// assert_eq!(FilterVariant::from_name("f64"), None);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FilterVariant {
    /// Q31 fixed point ([`crate::Output::filtered_fixed_m`]).
    #[default]
    Q31,
    /// f32 ([`crate::Output::filtered_float_m`]).
    F32,
}

impl FilterVariant {
    /// Both, in the order of their spellings.
    pub const ALL: [FilterVariant; 2] = [FilterVariant::Q31, FilterVariant::F32];
    /// The spelling: `q31` or `f32`.
    pub const fn name(self) -> &'static str {
        match self {
            FilterVariant::Q31 => "q31",
            FilterVariant::F32 => "f32",
        }
    }
    /// The variant spelled `name`.
    pub fn from_name(name: &str) -> Option<FilterVariant> {
        FilterVariant::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// A set of (indicator, variant) filter channels.
///
/// What a [`crate::Processor`] built with a selection does:
/// - a filtered output of a channel that is not selected stays exactly 0;
/// - an indicator selected in neither variant is not computed: its raw output stays 0 (and
///   cannot set [`crate::status::SATURATED`]); if neither curvature indicator is selected
///   the curvature time-shift line is not looked up (`CURVATURE_VALID` stays clear), if
///   kurtosis is not, the kurtosis line is not (`KURTOSIS_VALID` stays clear);
/// - everything else (acquisition, the selected indicators' raw and filtered values, the
///   flags) is bit-identical to the processor with [`Channels::ALL`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Channels {
    /// Bit `i` set: the fixed-point filter of indicator `i` runs.
    fixed: u8,
    /// Bit `i` set: the f32 filter of indicator `i` runs.
    float: u8,
}

impl Channels {
    /// Every indicator in both variants ([`crate::Processor::new`]'s choice).
    pub const ALL: Channels = Channels::new(&FilterVariant::ALL, &Indicator::ALL);

    /// `indicators`, each filtered in every variant of `filters`.
    ///
    /// ```rust
    /// use firmware_core::{Channels, FilterVariant, Indicator};
    ///
    /// let q31_kurtosis = Channels::new(&[FilterVariant::Q31], &[Indicator::Kurtosis]);
    /// assert!(q31_kurtosis.fixed(Indicator::Kurtosis));
    /// assert!(!q31_kurtosis.float(Indicator::Kurtosis));
    /// assert!(!q31_kurtosis.selected(Indicator::Curvature));
    /// ```
    pub const fn new(filters: &[FilterVariant], indicators: &[Indicator]) -> Channels {
        let mut mask = 0u8;
        let mut k = 0;
        while k < indicators.len() {
            mask |= 1 << indicators[k] as u8;
            k += 1;
        }
        let (mut fixed, mut float) = (0u8, 0u8);
        let mut k = 0;
        while k < filters.len() {
            match filters[k] {
                FilterVariant::Q31 => fixed = mask,
                FilterVariant::F32 => float = mask,
            }
            k += 1;
        }
        Channels { fixed, float }
    }

    /// Does the fixed-point filter of `i` run?
    pub const fn fixed(self, i: Indicator) -> bool {
        self.fixed & (1 << i as u8) != 0
    }

    /// Does the f32 filter of `i` run?
    pub const fn float(self, i: Indicator) -> bool {
        self.float & (1 << i as u8) != 0
    }

    /// Is `i` filtered in any variant?
    pub const fn selected(self, i: Indicator) -> bool {
        (self.fixed | self.float) & (1 << i as u8) != 0
    }
}

impl Default for Channels {
    fn default() -> Self {
        Channels::ALL
    }
}

const _: () = assert!(INDICATORS <= 8);
