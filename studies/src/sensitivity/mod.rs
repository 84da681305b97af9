//! How firm is the paper's Table 2? Two studies around its 15-run, normal-assumption
//! failed-diagnosis probability (section 5, [`stats::failed_diagnosis_normal`]):
//!
//! - **Seed spread**: the same estimate for each adjacent pair of damage levels over several
//!   study seeds (each seed: its own carpet, tracks and noise; grids from
//!   [`monte_carlo_grid`], the paper study's, so the first seed's numbers are the paper
//!   study's), for both studied indicators ([`STUDIED`]) and each noise of
//!   [`Scope::spread_blocks`].
//!   It shows how far one 15-run estimate (such as the paper's 0.0668) moves by chance.
//! - **Sensitivity** to three choices the paper leaves open, on one set of crossings (seed
//!   `seed`, [`Scope::block`]'s noise): the crossings are the same in every combination,
//!   only the comparison changes:
//!   - the healthy reference ([`Reference`]): a noisy healthy crossing per run (the study's
//!     method), one noiseless healthy crossing, or one noisy healthy crossing shared by all
//!     runs;
//!   - the samples the RMS is taken over ([`Window`]): indicator position on the bridge (the
//!     study's), while an axle is on the bridge, or the whole record;
//!   - the filter phase ([`FilterPhase`]): firmware-core's causal Butterworth with the group-delay
//!     shift (the study's), or the same cascade run forward and then backward
//!     ([`zero_phase_fixed`]).
//!
//! The harness still does no filter arithmetic: the zero-phase variant steps firmware-core's
//! own fixed-point cascade ([`FixedCascadeState`] with the compiled-in [`coefficients`] table, the
//! code and table [`firmware_core::Processor`] uses for `filtered_fixed_q14`) over the raw Q14
//! indicator, reverses, and steps a fresh cascade again.
//!
//! Files: this module (settings and the comparison options), `compute` (results),
//! `markdown` (the report section), `tables` (CSVs).

mod compute;
mod markdown;
mod tables;

pub use compute::*;
pub use markdown::*;
pub use tables::*;

use crate::common::levels::{pair_label, paper_value, LEVELS, PAPER_TABLE2};
use crate::common::matrix;
use crate::common::noise::{NoiseBlock, PAPER_NOISE_STD_M, PAPER_SNR_DB};
use crate::common::scenario::{grid_condition, monte_carlo_grid};
use crate::common::studied::{Studied, KURTOSIS, STUDIED};
use firmware_core::butterworth::{coefficients, FixedCascadeState};
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::campaign::{self, Grid, GroupResult, Keep};
use harness_core::clean::CleanCrossings;
use harness_core::engine::{Engine, HarnessError, RecordedOutputs};
use harness_core::processing::{self, Stage, Trace};
use indicatif::ProgressBar;
use report::csv::{self, column, Column};
use report::fmt::probability_5dp;
use report::stats;
use std::fmt::Write as _;

/// What to compute.
#[derive(Clone, Debug, PartialEq)]
pub struct Scope {
    /// Runs per damage level (the paper: 15).
    pub runs: usize,
    /// Study seeds of the seed spread: `seed, seed + 1, …` (the first is the study's).
    pub seeds: usize,
    /// Noises of the seed spread.
    pub spread_blocks: Vec<NoiseBlock>,
    /// Noise of the sensitivity table's crossings.
    pub block: NoiseBlock,
}

impl Scope {
    /// The report's: 15 runs, 20 seeds at 5 um and at SNR 75 dB, sensitivity at 5 um.
    pub fn full() -> Scope {
        Scope {
            runs: 15,
            seeds: 20,
            spread_blocks: vec![
                NoiseBlock::std(PAPER_NOISE_STD_M),
                NoiseBlock::snr(PAPER_SNR_DB),
            ],
            block: NoiseBlock::std(PAPER_NOISE_STD_M),
        }
    }

    /// A reduced run (5 runs, 3 seeds) for `--quick` and tests.
    pub fn quick() -> Scope {
        Scope {
            runs: 5,
            seeds: 3,
            ..Scope::full()
        }
    }

    /// Crossings simulated by [`compute_with`] (each read by both layouts).
    pub fn crossings(&self) -> usize {
        let per_grid = self.runs * LEVELS.len();
        let shared = self.seeds > 0 && self.spread_blocks.contains(&self.block);
        self.spread_blocks.len() * self.seeds * per_grid + if shared { 0 } else { per_grid } + 2
    }

    fn validate(&self) -> Result<(), HarnessError> {
        if self.runs < 2 {
            return Err(HarnessError::Usage(format!(
                "sensitivity runs = {}: must be >= 2 (a standard deviation per level)",
                self.runs
            )));
        }
        Ok(())
    }
}

/// The healthy crossing a damaged crossing is compared with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// (a) Each run's own noisy healthy crossing (the paper study's method).
    PerRun,
    /// (b) One noiseless healthy crossing on the carpet's centre track, for every run.
    Noiseless,
    /// (c) One noisy healthy crossing (run index `runs`, i.e. not one of the compared runs,
    /// track drawn as for any run) shared by every run.
    Shared,
}

/// The samples the RMS of (damaged − healthy) is taken over. The position of a filtered
/// sample is that of the frame its content comes from: `round(group delay)` frames earlier
/// for the causal filter, the same frame for the zero-phase one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Window {
    /// (i) The indicator's reference point (the midpoint of the road points it compares) on
    /// the bridge, 0..=L (the paper study's method).
    Bridge,
    /// (ii) The vehicle on the bridge: from the front axle entering (x_front = 0) to the rear
    /// axle leaving (x_front = L + axle spacing), i.e. while any axle loads the bridge.
    VehicleOn,
    /// (iii) Every valid sample of the record (100 m approach, the bridge, until the rear
    /// axle leaves).
    Record,
}

/// The Butterworth's phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterPhase {
    /// (1) The firmware's causal output (`filtered_fixed_q14`), placed `round(group delay)`
    /// frames earlier (the paper study's method).
    Causal,
    /// (2) Forward then backward through firmware-core's fixed-point cascade
    /// ([`zero_phase_fixed`]): no lag, squared magnitude (order 18, -6 dB at 20 Hz).
    ZeroPhase,
}

pub const REFERENCES: [Reference; 3] = [Reference::PerRun, Reference::Noiseless, Reference::Shared];
pub const WINDOWS: [Window; 3] = [Window::Bridge, Window::VehicleOn, Window::Record];
pub const FILTER_PHASES: [FilterPhase; 2] = [FilterPhase::Causal, FilterPhase::ZeroPhase];

impl Reference {
    pub fn key(self) -> &'static str {
        match self {
            Reference::PerRun => "per_run",
            Reference::Noiseless => "noiseless",
            Reference::Shared => "shared",
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            Reference::PerRun => "(a) noisy, per run",
            Reference::Noiseless => "(b) one noiseless",
            Reference::Shared => "(c) one noisy, shared",
        }
    }
}

impl Window {
    pub fn key(self) -> &'static str {
        match self {
            Window::Bridge => "bridge",
            Window::VehicleOn => "vehicle_on",
            Window::Record => "record",
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            Window::Bridge => "(i) bridge 0-L",
            Window::VehicleOn => "(ii) axle on bridge",
            Window::Record => "(iii) whole record",
        }
    }

    /// True if a sample whose indicator reference point is at `x` (m from the left support)
    /// and whose front axle is at `front` (m) belongs to the window.
    pub fn contains(self, x: f64, front: f64, p: &Params) -> bool {
        match self {
            Window::Bridge => (0.0..=p.span).contains(&x),
            Window::VehicleOn => (0.0..=p.span + p.axle_spacing).contains(&front),
            Window::Record => true,
        }
    }
}

impl FilterPhase {
    pub fn key(self) -> &'static str {
        match self {
            FilterPhase::Causal => "causal",
            FilterPhase::ZeroPhase => "zero_phase",
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            FilterPhase::Causal => "(1) causal + delay shift",
            FilterPhase::ZeroPhase => "(2) zero-phase",
        }
    }
}

/// Samples of odd extension ([`zero_phase_fixed`]) at each end: the slowest pole of the
/// 20 Hz cascade has radius 0.978, so a start-up transient decays by 1e-9 over this many.
pub const ZERO_PHASE_PAD: usize = 1000;

/// Zero-phase Butterworth of a raw Q14 indicator sequence (`Output::raw_q14`, the fixed
/// cascade's Q31 input): the sequence is extended at each end by its odd reflection
/// (`2 x[0] - x[i]`, [`ZERO_PHASE_PAD`] samples, fewer for short inputs), run forward
/// through a fresh [`FixedCascadeState`] with the firmware's [`coefficients::SECTIONS_FIXED`],
/// reversed, run through a second fresh cascade, reversed back and trimmed. Output in the
/// input's format (Q14 counts), one value per input sample.
pub fn zero_phase_fixed(x: &[i32]) -> Vec<i32> {
    let n = x.len();
    if n == 0 {
        return Vec::new();
    }
    let pad = ZERO_PHASE_PAD.min(n - 1);
    let odd = |edge: i32, v: i32| {
        (2 * edge as i64 - v as i64).clamp(i32::MIN as i64, i32::MAX as i64) as i32
    };
    let mut ext = Vec::with_capacity(n + 2 * pad);
    ext.extend((1..=pad).rev().map(|i| odd(x[0], x[i])));
    ext.extend_from_slice(x);
    ext.extend((1..=pad).map(|i| odd(x[n - 1], x[n - 1 - i])));
    let table = &coefficients::SECTIONS_FIXED;
    let mut forward = FixedCascadeState::new();
    let ext: Vec<i32> = ext.iter().map(|&v| forward.step(table, v)).collect();
    let mut backward = FixedCascadeState::new();
    let mut out: Vec<i32> = ext.iter().rev().map(|&v| backward.step(table, v)).collect();
    out.reverse();
    out.truncate(pad + n);
    out.drain(..pad);
    out
}

/// One filtered indicator of one crossing, per valid sample: frame index, the indicator's
/// reference position and the front-axle position of the frame its content comes from, value.
#[derive(Clone, Debug, Default)]
pub(super) struct Curve {
    index: Vec<usize>,
    x: Vec<f64>,
    front: Vec<f64>,
    value: Vec<f64>,
}

/// The causal and the zero-phase curve of `studied`'s indicator in `trace`.
pub(super) fn curves(trace: &Trace, s: &Studied, delay: usize) -> Result<[Curve; 2], HarnessError> {
    let ind = s.indicator;
    // Causal: exactly the series the study compares (processing::compare_with).
    let f = trace.series(ind, Stage::Filtered, delay);
    let causal = Curve {
        front: f.index.iter().map(|&k| trace.x_front[k - delay]).collect(),
        index: f.index,
        x: f.x,
        value: f.value,
    };
    // Zero-phase: the raw series' positions (no lag), the raw Q14 values filtered both ways.
    let r = trace.series(ind, Stage::Raw, 0);
    if r.index.windows(2).any(|w| w[1] != w[0] + 1) {
        return Err(HarnessError::Runtime(format!(
            "{:?}: the valid samples of a crossing are not contiguous (a firmware restart?); \
             the zero-phase filter needs one run of samples",
            ind
        )));
    }
    let raw: Vec<i32> = r
        .index
        .iter()
        .map(|&k| trace.firmware[k].raw_q14[ind as usize])
        .collect();
    let zero = Curve {
        front: r.index.iter().map(|&k| trace.x_front[k]).collect(),
        value: r
            .index
            .iter()
            .zip(zero_phase_fixed(&raw))
            .map(|(&k, v)| v as f64 * trace.firmware[k].indicator_lsb_m)
            .collect(),
        index: r.index,
        x: r.x,
    };
    Ok([causal, zero])
}

/// RMS of (damaged − reference) over the samples of `window` (matched by frame index, placed
/// by the damaged crossing's position, as [`processing::compare_with`] does). For the bridge
/// window and the causal curves this is `compare_with`'s RMS, bit for bit.
pub(super) fn window_rms(d: &Curve, r: &Curve, window: Window, p: &Params) -> f64 {
    let mut diffs = Vec::with_capacity(d.index.len());
    let mut j = 0;
    for i in 0..d.index.len() {
        while j < r.index.len() && r.index[j] < d.index[i] {
            j += 1;
        }
        if j == r.index.len() || r.index[j] != d.index[i] {
            continue;
        }
        if window.contains(d.x[i], d.front[i], p) {
            diffs.push(d.value[i] - r.value[j]);
        }
    }
    stats::rms(diffs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_phase_keeps_a_constant() {
        for c in [0, 1, -7, 123_456, -(1 << 29)] {
            let y = zero_phase_fixed(&vec![c; 3000]);
            assert_eq!(y.len(), 3000);
            let worst = y
                .iter()
                .map(|&v| (v as i64 - c as i64).abs())
                .max()
                .unwrap();
            assert!(worst <= 1, "constant {c}: off by {worst} LSB");
        }
    }

    #[test]
    fn zero_phase_has_no_lag_on_a_symmetric_pulse() {
        // Gaussian pulse, sigma 20 samples (content well below 20 Hz), centred at 2500.
        let n0 = 2500usize;
        let x: Vec<i32> = (0..5000)
            .map(|n| {
                let u = (n as f64 - n0 as f64) / 20.0;
                (1e8 * (-0.5 * u * u).exp()).round() as i32
            })
            .collect();
        let argmax = |v: &[i32]| (0..v.len()).max_by_key(|&i| v[i]).unwrap();
        let zero = zero_phase_fixed(&x);
        assert!(
            (argmax(&zero) as i64 - n0 as i64).abs() <= 1,
            "zero-phase peak at {}",
            argmax(&zero)
        );
        // Also symmetric about the centre, within the fixed point's rounding (1e-6 of the peak).
        let asymmetry = (1..200)
            .map(|k| (zero[n0 + k] - zero[n0 - k]).abs())
            .max()
            .unwrap();
        assert!(asymmetry < 100, "asymmetry {asymmetry} of {}", zero[n0]);
        // The causal cascade alone lags by about its group delay (45.8 samples at DC; the
        // pulse peaks 49 samples late).
        let mut c = FixedCascadeState::new();
        let causal: Vec<i32> = x
            .iter()
            .map(|&v| c.step(&coefficients::SECTIONS_FIXED, v))
            .collect();
        let lag = argmax(&causal) as f64 - n0 as f64;
        assert!(
            (lag - processing::filter_group_delay_samples()).abs() < 5.0,
            "lag {lag}"
        );
    }

    #[test]
    fn zero_phase_of_short_inputs() {
        assert!(zero_phase_fixed(&[]).is_empty());
        assert_eq!(zero_phase_fixed(&[5]).len(), 1);
        assert_eq!(zero_phase_fixed(&[5, 5, 5]).len(), 3);
    }

    #[test]
    fn windows_are_as_documented() {
        let p = Params::default();
        assert!(Window::Bridge.contains(0.0, -100.0, &p));
        assert!(!Window::Bridge.contains(-0.01, 5.0, &p));
        assert!(Window::VehicleOn.contains(-3.0, 0.0, &p));
        assert!(Window::VehicleOn.contains(50.0, p.span + p.axle_spacing, &p));
        assert!(!Window::VehicleOn.contains(10.0, -0.01, &p));
        assert!(Window::Record.contains(-90.0, -90.0, &p));
    }
}
