//! The speed adjustment of the paper's section 3 ("In the event of an acceleration or
//! deceleration of the TSD, an adjustment will be made to ensure that the subtraction process
//! continues to remove the influence of the road profile"), measured: firmware-core's
//! distance-indexed shift (the adjustment, its default) against the naive fixed-frame shift
//! (`ShiftMode::FixedFrames`, sized for the speed the TSD enters the bridge with), on crossings
//! that brake 20 -> 14 m/s or accelerate 14 -> 20 m/s at constant rate while the TSD is over
//! the bridge ([`SpeedProfile::over_the_bridge`], through the FMU's `vehicle_speed` input),
//! and at a constant 20 m/s for reference. Both shifts are computed by firmware-core; every
//! crossing goes through one processor per mode and layout.
//!
//! - **Road leakage**: RMS over the bridge of the difference of the filtered indicator between
//!   two noiseless crossings of the healthy bridge with the same speed profile, one on the
//!   carpet's centre track and one on the track [`LEAKAGE_TRACK_OFFSET`] tracks (0.2 m, the
//!   paper scenario's `track_sigma`) to the side. The vehicle motion along the road is the
//!   same, so a shift that cancels the road leaves only the small change of the bridge's
//!   response to the other road's axle forces; what the shift lets through of the two
//!   different road profiles adds to it. This is the term that reaches the damage indicator,
//!   whose healthy reference is a crossing on another track.
//! - **Detection of 10 % damage**: per run a healthy and a 10 % crossing at SNR
//!   [`SNR_DB`] dB on tracks drawn per crossing (as the paper's sections 4.1 and 5), RMS of
//!   (damaged - healthy) filtered indicator against the noise floor healthy run r vs healthy
//!   run r + 1; detected when every damaged RMS is above every floor RMS, with the paper's
//!   normal-assumption failure probability P(floor > damaged).
//!
//! Curvature without pitch reads the 3-sensor TSD (A, B, C at +2, 0, -2 m), the kurtosis the
//! 5-sensor TSD (A..E), each crossing simulated once as the 5-sensor TSD.
//!
//! Files: the cases and the result types here; [`compute`] the crossings and the rows, its
//! figures in `figures.rs`, the table and the paragraph in `markdown.rs`.

mod compute;
mod figures;
mod markdown;

pub use compute::{compute, compute_runs, process};
pub use markdown::table;

use crate::common::noise::PAPER_SNR_DB;
use crate::common::scenario::paper_road;
use crate::common::studied::Studied;
use firmware_core::ShiftMode;
use fmu::model::{Params, SensorLayout};
use harness_core::engine::SpeedProfile;
use harness_core::processing::{firmware_config, Trace};
use report::plot::Figure;

/// Noise of the detection crossings, dB (the paper's SNR).
pub const SNR_DB: f64 = PAPER_SNR_DB;
/// Damage level whose detection is checked (crack depth / beam depth).
pub const DAMAGE: f64 = 0.1;
/// Runs per profile for the detection (the paper's 15 repeated crossings).
pub const RUNS: usize = 15;
/// The leakage pair's second track, tracks from the centre (0.1 m carpet spacing).
pub const LEAKAGE_TRACK_OFFSET: usize = 2;

/// The shift modes compared, in result order.
pub const MODES: [ShiftMode; 2] = [ShiftMode::Distance, ShiftMode::FixedFrames];

/// One speed profile of the study.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    pub name: &'static str,
    pub start_speed: f64,
    pub end_speed: f64,
}

/// Braking, accelerating, and the constant-speed reference.
pub const CASES: [Case; 3] = [
    Case {
        name: "braking 20 -> 14 m/s",
        start_speed: 20.0,
        end_speed: 14.0,
    },
    Case {
        name: "accelerating 14 -> 20 m/s",
        start_speed: 14.0,
        end_speed: 20.0,
    },
    Case {
        name: "constant 20 m/s",
        start_speed: 20.0,
        end_speed: 20.0,
    },
];

impl Case {
    pub fn profile(&self, params: &Params) -> SpeedProfile {
        SpeedProfile::over_the_bridge(params, self.start_speed, self.end_speed)
    }
}

/// One (profile, indicator) row: per mode ([`MODES`] order) the road leakage and the
/// detection figures; all RMS in m.
#[derive(Clone, Debug)]
pub struct SpeedRow {
    pub case: Case,
    /// The indicator and the layout it is read on.
    pub studied: &'static Studied,
    /// Acceleration over the bridge, m/s^2.
    pub acceleration: f64,
    pub leakage: [f64; 2],
    /// Mean RMS of (10 % - healthy) over the runs.
    pub damaged_mean: [f64; 2],
    /// Smallest RMS of (10 % - healthy) over the runs.
    pub damaged_min: [f64; 2],
    /// Mean and largest RMS of (healthy r + 1 - healthy r).
    pub floor_mean: [f64; 2],
    pub floor_max: [f64; 2],
    /// P(floor > damaged) under the normal assumption (stats::failed_diagnosis_normal).
    pub p_fail: [f64; 2],
}

impl SpeedRow {
    /// Every damaged run above every floor run.
    pub fn detected(&self, mode: usize) -> bool {
        self.damaged_min[mode] > self.floor_max[mode]
    }
}

/// What [`compute`] returns for the report.
pub struct SpeedAdjustment {
    pub rows: Vec<SpeedRow>,
    /// Leakage curves per accelerating profile and the detection curves (x = position on the
    /// bridge).
    pub figures: Vec<Figure>,
    /// Markdown table of [`SpeedAdjustment::rows`].
    pub table: String,
    /// One paragraph summarising the numbers.
    pub paragraph: String,
}

/// The study's road and bridge: the paper's ISO class-A carpet ([`paper_road`]) of `seed`,
/// the 5-sensor TSD.
pub fn base_params(seed: u64) -> Params {
    Params {
        sensors: SensorLayout::Five,
        ..paper_road(seed)
    }
}

/// One crossing's traces: `[layout][mode]`, layout 0 = 3-sensor, 1 = 5-sensor.
pub type Traces = [[Trace; 2]; 2];

/// The firmware configuration of `params` with the shift mode `mode`, the fixed shift sized
/// for `nominal_speed` (m/s).
pub fn mode_config(params: &Params, mode: ShiftMode, nominal_speed: f64) -> firmware_core::Config {
    let mut c = firmware_config(params);
    c.shift_mode = mode as u32;
    c.nominal_speed_m_s = nominal_speed;
    c
}

fn mode_name(m: ShiftMode) -> &'static str {
    match m {
        ShiftMode::Distance => "distance-indexed shift",
        ShiftMode::FixedFrames => "fixed frame shift",
    }
}
