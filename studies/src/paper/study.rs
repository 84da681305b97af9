//! The study as data: the paper's damage levels and Table 2, its two statements of the noise
//! level, the two indicators with the layout each needs, the Monte Carlo grid and the control
//! crossings (section 3's single track, the quasi-static crossing).

use firmware_core::Indicator;
use fmu::model::{Noise, Params, RoadKind, SensorLayout};
use harness_core::campaign::{Condition, Grid};

/// Damage levels of the paper (crack depth / beam depth).
pub const LEVELS: [f64; 6] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];

/// The paper's Table 2 (probability of a failed diagnosis between adjacent levels, for the
/// time-shifted kurtosis of Fig. 15, 15 runs, normal assumption).
pub const PAPER_TABLE2: [(&str, f64); 4] = [
    ("10% - 20%", 0.0668),
    ("20% - 30%", 0.00289),
    ("30% - 40%", 0.00695),
    ("40% - 50%", 0.01255),
];

/// The paper's SNR, dB (section 4.1, eq. 12-13).
pub const PAPER_SNR_DB: f64 = 75.0;

/// The paper's "noise of 5 microns" (section 4.1), m.
pub const PAPER_NOISE_STD_M: f64 = 5e-6;

/// Runs per level of Fig. 12 / 15 and the normal-assumption Table 2: (the paper's, `--quick`).
pub const RUNS: (usize, usize) = (15, 3);

/// Runs per level of the large Monte Carlo: (default, `--quick`).
pub const MC_RUNS: (usize, usize) = (1000, 8);

/// Speed of the quasi-static control crossing, m/s: slow enough that the bridge and the
/// vehicle follow the load statically (the crossing takes 68 s; f1 = 4.3 Hz).
pub const QUASI_STATIC_SPEED: f64 = 0.5;

/// Approach of the quasi-static control crossing, m (a smooth road needs no run-in).
pub const QUASI_STATIC_APPROACH: f64 = 10.0;

/// Sensor resolution of the quasi-static control, m per count: fine enough that the 1 um
/// rounding of the paper's sensors does not hide the few-um static kurtosis signal (the
/// firmware's measurable pitch range shrinks with it, to 5.9 mrad; the control's pitch stays
/// below 1 mrad).
pub const QUASI_STATIC_RESOLUTION: f64 = 1e-7;

/// One of the paper's two statements of its noise level.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseBlock {
    /// File-name key: `snr` or `std`.
    pub key: &'static str,
    /// Heading of the block in the report.
    pub title: String,
    /// Short label, e.g. "75 dB" or "5 um".
    pub label: String,
    pub noise: Noise,
}

impl NoiseBlock {
    /// Eq. 13 as written: sigma from the variance of each channel's noiseless record.
    pub fn snr(db: f64) -> NoiseBlock {
        NoiseBlock {
            key: "snr",
            title: format!("eq. 13 as written, SNR {db} dB"),
            label: format!("{db} dB"),
            noise: Noise::SnrDb(db),
        }
    }

    /// An absolute sigma on every reading (the pitch channel gets sigma / axle spacing);
    /// titled as the paper's stated noise only at the paper's 5 um.
    pub fn std(sigma_m: f64) -> NoiseBlock {
        NoiseBlock {
            key: "std",
            title: if sigma_m == PAPER_NOISE_STD_M {
                format!("the paper's stated noise, sigma = {} um", sigma_m * 1e6)
            } else {
                format!("absolute noise, sigma = {} um", sigma_m * 1e6)
            },
            label: format!("{} um", sigma_m * 1e6),
            noise: Noise::Std(sigma_m),
        }
    }
}

/// One indicator of the study and the sensor layout it is read on.
#[derive(Clone, Copy, Debug)]
pub struct Studied {
    pub indicator: Indicator,
    pub layout: SensorLayout,
    pub title: &'static str,
    pub key: &'static str,
    /// The paper's figure of its RMS per run (Fig. 12 or 15).
    pub rms_figure: u32,
}

/// Section 4.1's curvature without pitch (3 sensors, A, B, C at +2, 0, -2 m, as Fig. 8) and
/// section 5's kurtosis (5 sensors, A to E at 1 m spacing). The 3-sensor TSD is the 5-sensor
/// TSD's A, C, E, so both are read from one simulated crossing ([`harness_core::campaign`]).
pub const STUDIED: [Studied; 2] = [
    Studied {
        indicator: Indicator::CurvatureNoPitch,
        layout: SensorLayout::Three,
        title: "time-shifted curvature without pitch (3-sensor TSD, A, B, C at 2 m spacing)",
        key: "curvature_no_pitch",
        rms_figure: 12,
    },
    Studied {
        indicator: Indicator::Kurtosis,
        layout: SensorLayout::Five,
        title: "time-shifted kurtosis (5-sensor TSD, A to E at 1 m spacing)",
        key: "kurtosis",
        rms_figure: 15,
    },
];

/// Index of the curvature (3-sensor) in [`STUDIED`].
pub const CURVATURE: usize = 0;
/// Index of the kurtosis (5-sensor) in [`STUDIED`].
pub const KURTOSIS: usize = 1;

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
        Params {
            road: RoadKind::Iso,
            // The FMU's seeds are Integers in [0, 2^31 - 1] (tsd campaign does the same).
            road_seed: self.seed & 0x7FFF_FFFF,
            ..Params::default()
        }
    }

    /// The Monte Carlo grid of sections 4.1 and 5: per [`STUDIED`] indicator (its layout),
    /// one condition per noise block (condition index [`Study::condition`]), the order of
    /// `tsd campaign --sensors 3,5 --snr DB --noise-std SIGMA`.
    pub fn grid(&self) -> Grid {
        let mut base = self.base_params();
        base.track = None;
        Grid {
            base,
            conditions: STUDIED
                .iter()
                .flat_map(|s| {
                    self.blocks.iter().map(|b| Condition {
                        sensors: s.layout,
                        speed: Params::default().speed,
                        noise: b.noise,
                        ..Condition::default()
                    })
                })
                .collect(),
            damage: LEVELS.to_vec(),
            runs: self.total_runs(),
            seed: self.seed,
        }
    }

    /// Condition index in [`Study::grid`] of noise block `block` and studied indicator
    /// `studied` (an index into [`STUDIED`]).
    pub fn condition(&self, block: usize, studied: usize) -> usize {
        studied * self.blocks.len() + block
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
    /// to [`QUASI_STATIC_RESOLUTION`], the 5-sensor TSD (its A, C, E are the 3-sensor TSD).
    pub fn quasi_static_params(&self, damage: f64) -> Params {
        Params {
            road: RoadKind::Smooth,
            speed: QUASI_STATIC_SPEED,
            approach_length: QUASI_STATIC_APPROACH,
            sensor_resolution: QUASI_STATIC_RESOLUTION,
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

/// "healthy" or "30% damage".
pub fn level_name(d: f64) -> String {
    if d == 0.0 {
        "healthy".into()
    } else {
        format!("{:.0}% damage", d * 100.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn only_the_papers_sigma_is_called_the_papers_stated_noise() {
        assert_eq!(
            NoiseBlock::std(PAPER_NOISE_STD_M).title,
            "the paper's stated noise, sigma = 5 um"
        );
        let custom = NoiseBlock::std(2e-6);
        assert_eq!(custom.title, "absolute noise, sigma = 2 um");
        assert_eq!(custom.label, "2 um");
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
