//! The paper's scenario as the studies build on it: its road (the ISO class-A carpet of a
//! study seed), the fine sensor resolution of the noiseless controls, and the Monte Carlo
//! grid of sections 4.1 and 5 (both studied indicators x the noise blocks x the levels).

use super::levels::LEVELS;
use super::noise::NoiseBlock;
use super::studied::STUDIED;
use fmu::model::{Params, RoadKind};
use harness_core::campaign::{Condition, Grid};

/// Sensor resolution of the noiseless controls (the quasi-static crossing, the crack's
/// signature per speed), m per count: fine enough that the 1 um rounding of the paper's
/// sensors neither hides a few-um signal nor adds its own difference between two crossings
/// (the firmware's measurable pitch range shrinks with it, to 5.9 mrad).
pub const FINE_RESOLUTION: f64 = 1e-7;

/// The paper's road for study seed `seed`: its ISO class-A carpet (`Params::default()`
/// otherwise). The FMU's seeds are Integers in [0, 2^31 - 1], so the carpet seed is the
/// study seed's low 31 bits (as `tsd campaign`'s).
pub fn paper_road(seed: u64) -> Params {
    Params {
        road: RoadKind::Iso,
        road_seed: seed & 0x7FFF_FFFF,
        ..Params::default()
    }
}

/// The Monte Carlo grid of sections 4.1 and 5 for `seed`: per [`STUDIED`] indicator (its
/// layout), one condition per noise block ([`grid_condition`]), every level of [`LEVELS`],
/// `runs` runs, the track drawn per crossing; the order of `tsd campaign --sensors 3,5 --snr
/// DB --noise-std SIGMA`.
pub fn monte_carlo_grid(seed: u64, blocks: &[NoiseBlock], runs: usize) -> Grid {
    let mut base = paper_road(seed);
    base.track = None;
    Grid {
        base,
        conditions: STUDIED
            .iter()
            .flat_map(|s| {
                blocks.iter().map(|b| Condition {
                    sensors: s.layout,
                    speed: Params::default().speed,
                    noise: b.noise,
                    ..Condition::default()
                })
            })
            .collect(),
        damage: LEVELS.to_vec(),
        runs,
        seed,
    }
}

/// Condition index in a [`monte_carlo_grid`] of `blocks` noise blocks of noise block `block`
/// and studied indicator `studied` (an index into [`STUDIED`]).
pub fn grid_condition(blocks: usize, block: usize, studied: usize) -> usize {
    studied * blocks + block
}
