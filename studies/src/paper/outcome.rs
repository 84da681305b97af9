//! What the paper study computes: per noise block its Table 2 and RMS summary, the damage
//! location, the figures, the noise readings and the side studies' results; everything
//! report.md and the CSVs are written from.

use super::statistics::{LocationRow, TableRow};
use crate::common::noise::NoiseBlock;
use report::plot::Figure;

/// The results of one noise block.
pub struct BlockOutcome {
    pub block: NoiseBlock,
    /// Table 2 rows, both indicators.
    pub table: Vec<TableRow>,
    /// Per indicator (and the curvature with pitch for contrast): mean and sd of the RMS of
    /// (damaged − healthy) per level over the first `runs` runs, m.
    pub rms_summary: Vec<(String, Vec<(f64, f64)>)>,
    /// Noise standard deviation per channel (sensors 1..5 in m, pitch in rad) on the first
    /// noisy 5-sensor crossing of the block (model in-process, for the report only).
    pub noise_sigma: Vec<f64>,
}

/// The standard deviation of one reading of the paper's D (eq. 13) on the healthy
/// single-track crossing, sensor A.
#[derive(Clone, Debug, PartialEq)]
pub struct SignalReading {
    pub name: &'static str,
    /// m.
    pub std_m: f64,
}

/// Everything the report needs.
pub struct Outcome {
    pub blocks: Vec<BlockOutcome>,
    pub location: Vec<LocationRow>,
    pub figures: Vec<Figure>,
    /// The Butterworth's DC group delay, samples.
    pub delay_samples: f64,
    /// std(D) for several readings of "the original signal" (eq. 13).
    pub signal_readings: Vec<SignalReading>,
    /// Fig. 7 contrast: per damaged level, RMS over the bridge of (damaged − healthy) raw
    /// curvature with pitch on the same noiseless track, and of the healthy signal itself, m.
    pub same_track_contrast: Vec<(f64, f64, f64)>,
    /// The Monte Carlo's (distinct noiseless crossings, crossings processed from them; each
    /// read by both layouts).
    pub monte_carlo_counts: (u64, u64),
    /// Every Monte Carlo crossing as a `tsd campaign` CSV (the same grid and seeds as
    /// `tsd campaign --runs N --seed S` with the study's conditions, so the same bytes).
    pub monte_carlo_csv: String,
    /// Fig. 2 / Fig. 9's paragraph (Gd(n0) estimate, carpet coherence).
    pub road_text: String,
    /// Table 2's spread over study seeds and its sensitivity to the open choices.
    pub sensitivity: crate::sensitivity::Sensitivity,
    /// The speed adjustment: distance-indexed vs fixed-frame shift while braking / accelerating.
    pub speed: crate::speed_adjustment::SpeedAdjustment,
    /// The detection limits of [`super::Study::detectability`] (the verdict cites them).
    pub limits: Option<crate::detectability::Limits>,
}
