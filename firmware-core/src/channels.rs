//! Which filter channels a [`crate::Processor`] runs: a vehicle build that needs only some
//! indicators, or only one arithmetic variant, pays only for those (each channel is one
//! 9th-order cascade per frame, about 120 instructions fixed / 110 f32 on Cortex-M4F).
#![forbid(unsafe_code)]

use crate::frame::{Indicator, INDICATORS};

/// The Butterworth arithmetic variant(s) to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variants {
    /// Q31 fixed point only ([`crate::butterworth::FixedCascade`]).
    Fixed,
    /// f32 only ([`crate::butterworth::FloatCascade`]).
    Float,
    /// Both (the default).
    Both,
}

/// A set of (indicator, variant) filter channels.
///
/// What a [`crate::Processor`] built with a selection does:
/// - a filtered output of a channel that is not selected stays exactly 0;
/// - an indicator group (curvature + curvature without pitch share one time-shift lookup;
///   kurtosis has its own) none of whose indicators is selected is not looked up at all: its
///   raw outputs stay 0 and its `*_VALID` bit stays clear;
/// - everything else (acquisition, the raw values, filtered values and flags of the groups
///   that are looked up) is bit-identical to the processor with [`Channels::ALL`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Channels {
    /// Bit `i` set: the fixed-point filter of indicator `i` runs.
    fixed: u8,
    /// Bit `i` set: the f32 filter of indicator `i` runs.
    float: u8,
}

impl Channels {
    /// Every indicator in both variants ([`crate::Processor::new`]'s choice).
    pub const ALL: Channels = Channels::new(Variants::Both, &Indicator::ALL);

    /// `indicators` in `variants`.
    pub const fn new(variants: Variants, indicators: &[Indicator]) -> Channels {
        let mut mask = 0u8;
        let mut k = 0;
        while k < indicators.len() {
            mask |= 1 << indicators[k] as u8;
            k += 1;
        }
        Channels {
            fixed: if matches!(variants, Variants::Float) {
                0
            } else {
                mask
            },
            float: if matches!(variants, Variants::Fixed) {
                0
            } else {
                mask
            },
        }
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
