//! The paper study as data: its run counts and noise blocks, its Monte Carlo grid and its
//! control crossings (section 3's single track, the quasi-static crossing). The levels, the
//! studied indicators and the noise statements are the studies' common ones
//! ([`crate::common`]).

use crate::common::noise::{NoiseBlock, PAPER_NOISE_STD_M, PAPER_SNR_DB};
use crate::common::scenario::{self, FINE_RESOLUTION};
use fmu::model::{Params, RoadKind, SensorLayout};
use harness_core::campaign::Grid;

/// Runs per level of Fig. 12 / 15 and the normal-assumption Table 2: (the paper's, `--quick`).
pub const RUNS: (usize, usize) = (15, 3);

/// Runs per level of the large Monte Carlo: (default, `--quick`).
pub const MC_RUNS: (usize, usize) = (1000, 8);

/// Speed of the quasi-static control crossing, m/s: slow enough that the bridge and the
/// vehicle follow the load statically (the crossing takes 68 s; f1 = 4.3 Hz).
pub const QUASI_STATIC_SPEED: f64 = 0.5;

/// Approach of the quasi-static control crossing, m (a smooth road needs no run-in).
pub const QUASI_STATIC_APPROACH: f64 = 10.0;

/// Study settings.
#[derive(Clone, Debug)]
pub struct Study {
    /// Runs per level for Fig. 12 / 15 and the normal-assumption table (paper: 15).
    pub runs: usize,
    /// Runs per level of the Monte Carlo (>= runs; the first `runs` are shared).
    pub mc_runs: usize,
    pub seed: u64,
    /// The noise of the repeated crossings, one Table 2 block each: eq. 13 at `--snr` and an
    /// absolute sigma at `--noise-std`. The first block's run 0 is drawn in Fig. 10, 11, 14.
    pub blocks: Vec<NoiseBlock>,
    pub threads: usize,
    pub quiet: bool,
    /// Reduced run (`--quick`): fewer study seeds for the seed spread.
    pub quick: bool,
    /// A finished `tsd detectability` directory whose detection limits the report's verdict
    /// cites (`cargo xtask paper` runs that study first and passes its directory).
    pub detectability: Option<std::path::PathBuf>,
}

impl Study {
    /// The paper's settings: 15 runs, 1000 Monte Carlo runs, 75 dB and 5 um.
    pub fn paper(seed: u64, threads: usize) -> Study {
        Study {
            runs: RUNS.0,
            mc_runs: MC_RUNS.0,
            seed,
            blocks: vec![
                NoiseBlock::snr(PAPER_SNR_DB),
                NoiseBlock::std(PAPER_NOISE_STD_M),
            ],
            threads,
            quiet: true,
            quick: false,
            detectability: None,
        }
    }

    /// Runs simulated per level and layout.
    pub fn total_runs(&self) -> usize {
        self.runs.max(self.mc_runs)
    }

    /// The study's road: the paper's ISO class-A carpet, one carpet for the whole study.
    pub fn base_params(&self) -> Params {
        scenario::paper_road(self.seed)
    }

    /// The Monte Carlo grid of sections 4.1 and 5 ([`scenario::monte_carlo_grid`]) of the
    /// study's seed, noise blocks and [`Study::total_runs`].
    pub fn grid(&self) -> Grid {
        scenario::monte_carlo_grid(self.seed, &self.blocks, self.total_runs())
    }

    /// Condition index in [`Study::grid`] of noise block `block` and studied indicator
    /// `studied` (an index into [`crate::common::studied::STUDIED`]).
    pub fn condition(&self, block: usize, studied: usize) -> usize {
        scenario::grid_condition(self.blocks.len(), block, studied)
    }

    /// Section 3's noiseless single-track crossing at `damage` (3 sensors, centre track).
    pub fn clean_params(&self, damage: f64) -> Params {
        let mut p = self.base_params();
        p.sensors = SensorLayout::Three;
        p.track = Some(p.carpet_tracks / 2);
        p.damage = damage;
        p
    }

    /// The quasi-static control: smooth road, [`QUASI_STATIC_SPEED`], no noise, sensors read
    /// to [`FINE_RESOLUTION`], the 5-sensor TSD (its A, C, E are the 3-sensor TSD).
    pub fn quasi_static_params(&self, damage: f64) -> Params {
        Params {
            road: RoadKind::Smooth,
            speed: QUASI_STATIC_SPEED,
            approach_length: QUASI_STATIC_APPROACH,
            sensor_resolution: FINE_RESOLUTION,
            sensors: SensorLayout::Five,
            damage,
            ..self.base_params()
        }
    }
}

/// A layout's sensor offsets from the CG, m, as "+2, 0, -2".
pub fn offsets_text(layout: SensorLayout) -> String {
    layout
        .offsets()
        .iter()
        .map(|&e| {
            if e == 0.0 {
                "0".to_owned()
            } else {
                format!("{e:+}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::studied::{CURVATURE, KURTOSIS};
    use fmu::model::Noise;

    #[test]
    fn curvature_reads_three_sensors_2_m_apart_and_kurtosis_five() {
        let study = Study::paper(2017, 1);
        let grid = study.grid();
        assert_eq!(grid.conditions.len(), 4);
        for b in 0..2 {
            let c = &grid.conditions[study.condition(b, CURVATURE)];
            assert_eq!(c.sensors.offsets(), &[2.0, 0.0, -2.0]);
            let k = &grid.conditions[study.condition(b, KURTOSIS)];
            assert_eq!(k.sensors.offsets(), &[2.0, 1.0, 0.0, -1.0, -2.0]);
            assert_eq!(c.noise, k.noise);
        }
        assert_eq!(grid.conditions[0].noise, Noise::SnrDb(75.0));
        assert_eq!(grid.conditions[1].noise, Noise::Std(5e-6));
        assert_eq!(study.condition(0, KURTOSIS), 2);
        assert_eq!(study.condition(1, CURVATURE), 1);
    }

    #[test]
    fn both_layouts_and_both_noise_blocks_draw_the_same_track_and_noise_seeds() {
        let study = Study::paper(2017, 1);
        let grid = study.grid();
        for run in [0, 14, 999] {
            for level in [None, Some(0), Some(3), Some(5)] {
                let p: Vec<Params> = (0..4)
                    .map(|c| grid.crossing_params(c * grid.runs + run, level))
                    .collect();
                for q in &p[1..] {
                    assert_eq!(q.seed, p[0].seed, "run {run}, level {level:?}");
                    assert_eq!(q.damage, p[0].damage);
                }
                assert_ne!(p[0].sensors, p[2].sensors);
            }
        }
        // Each 3-sensor condition is computed with the 5-sensor one of its noise block.
        assert_eq!(grid.five_sensor_partner(0), Some(2 * grid.runs));
        assert_eq!(grid.five_sensor_partner(grid.runs), Some(3 * grid.runs));
    }

    #[test]
    fn offsets_are_written_with_signs() {
        assert_eq!(offsets_text(SensorLayout::Three), "+2, 0, -2");
        assert_eq!(offsets_text(SensorLayout::Five), "+2, +1, 0, -1, -2");
    }

    #[test]
    fn the_quasi_static_control_is_valid_and_smooth() {
        let p = Study::paper(2017, 1).quasi_static_params(0.3);
        p.validate().unwrap();
        assert_eq!(p.road, RoadKind::Smooth);
        assert_eq!(p.noise, Noise::None);
        assert!((p.end_time() - 68.0).abs() < 1e-9, "{}", p.end_time());
    }
}
