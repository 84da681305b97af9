//! What to compute: the studied indicators, the grid's cells and their crossings.

use super::*;
use crate::common::scenario::paper_road;
use fmu::model::readable;
use harness_core::error::Message;

/// The settings fields a campaign grid is made of: a campaign CSV is analysed with the
/// settings it was written with.
pub const SETTINGS_FIELDS: [&str; 8] = [
    "damage",
    "noise_std",
    "speeds",
    "crack_positions",
    "youngs_sigma",
    "side_speed",
    "runs",
    "seed",
];

/// A cell passes when its probability of a failed diagnosis is at most this.
pub const THRESHOLD: f64 = 0.05;

/// Which part of the grid a cell belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Block {
    /// Noise x speed at the first crack position, no E spread.
    Map,
    /// Another crack position, at the side speed.
    Crack,
    /// An E spread, at the side speed and the first crack position.
    Youngs,
}

impl Block {
    pub const ALL: [Block; 3] = [Block::Map, Block::Crack, Block::Youngs];
}

/// One cell of the grid: a sensor-independent condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Speed, noise (a standard deviation on every sensor reading, `Noise::Std`), crack
    /// position, E spread, …: the campaign's axes ([`campaign::AXES`]). Its `sensors` is the
    /// default's; each studied indicator runs the cell on its own layout ([`Settings::grid`]).
    pub condition: Condition,
    pub block: Block,
}

impl Cell {
    /// The noise standard deviation, m.
    pub fn noise_std(&self) -> f64 {
        noise_std(&self.condition)
    }
}

impl campaign::HasCondition for Cell {
    fn condition(&self) -> &Condition {
        &self.condition
    }
}

/// The noise standard deviation of a study's condition, m (NaN for other noise).
pub(super) fn noise_std(c: &Condition) -> f64 {
    match c.noise {
        Noise::Std(s) => s,
        _ => f64::NAN,
    }
}

/// The axes a cell's columns show: every campaign axis but the sensor layout (each studied
/// indicator has its own) and the SNR (the study's noise is a standard deviation).
pub fn cell_axes() -> impl Iterator<Item = &'static campaign::Axis> {
    campaign::AXES
        .iter()
        .filter(|a| !["sensors", "snr"].contains(&a.column))
}

/// The [`cell_axes`]' columns for rows of `T`, in table order.
pub(super) fn cell_columns<T: campaign::HasCondition>() -> Vec<Column<T>> {
    campaign::axis_columns::<T>()
        .into_iter()
        .filter(|c| cell_axes().any(|a| a.column == c.name))
        .collect()
}

/// What to compute.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Damage levels (crack depth ratio), > 0, increasing.
    pub damage: Vec<f64>,
    /// Noise standard deviations, m, increasing.
    pub noise_std: Vec<f64>,
    /// m/s, increasing.
    pub speeds: Vec<f64>,
    /// m; the first is the map's, the others are run at `side_speed`.
    pub crack_positions: Vec<f64>,
    /// Relative E spreads; the non-zero ones are run at `side_speed`, first crack position.
    pub youngs_sigma: Vec<f64>,
    /// m/s, one of `speeds`.
    pub side_speed: f64,
    /// Runs per cell (= independent pairs per probability).
    pub runs: usize,
    pub seed: u64,
}

impl Settings {
    /// The default study: 7 damage levels x 5 noises x 5 speeds, crack at 13.5 / 5 / 10 m,
    /// E spread 0 / 0.5 / 1 / 3 %, 240 runs per cell (50 cells, 108 000 simulated crossings).
    pub fn full() -> Settings {
        Settings {
            damage: vec![0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5],
            noise_std: vec![0.5e-6, 1e-6, 2e-6, 5e-6, 10e-6],
            speeds: vec![10.0, 15.0, 20.0, 25.0, 30.0],
            crack_positions: vec![13.5, 5.0, 10.0],
            youngs_sigma: vec![0.0, 0.005, 0.01, 0.03],
            side_speed: 20.0,
            runs: 240,
            seed: 2017,
        }
    }

    /// `--quick`: the same dimensions, fewer speeds, noises and runs (about a minute).
    pub fn quick() -> Settings {
        Settings {
            noise_std: vec![1e-6, 5e-6],
            speeds: vec![10.0, 20.0, 30.0],
            crack_positions: vec![13.5, 5.0],
            youngs_sigma: vec![0.0, 0.01],
            runs: 24,
            ..Settings::full()
        }
    }

    /// Checks the lists (the model checks each crossing's ranges in [`Grid::validate`]).
    pub fn check(&self) -> Result<(), HarnessError> {
        let field = |f: &'static str, m: String| Err(HarnessError::field(f, m));
        let list = |v: &[f64]| v.iter().map(|&x| readable(x)).collect::<Vec<_>>().join(",");
        // `positive`: every value > 0, else >= 0.
        let increasing =
            |name: &'static str, v: &[f64], positive: bool| -> Result<(), HarnessError> {
                let bad = |x: f64| !x.is_finite() || x < 0.0 || (positive && x == 0.0);
                if let Some(&x) = v.iter().find(|&&x| bad(x)) {
                    return field(
                        name,
                        format!(
                            " {}: expected numbers {} 0, not {}",
                            list(v),
                            if positive { ">" } else { ">=" },
                            readable(x)
                        ),
                    );
                }
                if v.is_empty() {
                    return field(name, ": expected a non-empty list".into());
                }
                if v.windows(2).any(|w| w[0] >= w[1]) {
                    return field(name, format!(" {}: expected increasing values", list(v)));
                }
                Ok(())
            };
        increasing("damage", &self.damage, true)?;
        increasing("noise_std", &self.noise_std, true)?;
        increasing("speeds", &self.speeds, true)?;
        let mut sigmas = self.youngs_sigma.clone();
        sigmas.sort_by(f64::total_cmp);
        increasing("youngs_sigma", &sigmas, false)?;
        if let Some(&s) = sigmas.last().filter(|&&s| s > campaign::YOUNGS_SIGMA_MAX) {
            return field(
                "youngs_sigma",
                format!(
                    ": {} is above {} (relative standard deviation)",
                    readable(s),
                    readable(campaign::YOUNGS_SIGMA_MAX)
                ),
            );
        }
        let mut cracks = self.crack_positions.clone();
        cracks.sort_by(f64::total_cmp);
        if cracks.is_empty() || cracks.windows(2).any(|w| w[0] == w[1]) {
            return field(
                "crack_positions",
                ": expected distinct positions (m)".into(),
            );
        }
        if !self.speeds.contains(&self.side_speed) {
            return Err(HarnessError::Input(
                Message::field("side_speed")
                    .text(format!(" {}: must be one of ", readable(self.side_speed)))
                    .then_field("speeds")
                    .text(format!(" {}", list(&self.speeds))),
            ));
        }
        if self.runs < 2 {
            return field(
                "runs",
                ": expected at least 2 (pairs run r, run r + 1)".into(),
            );
        }
        Ok(())
    }

    /// The cells: the noise x speed map (speed-major), then the other crack positions, then
    /// the non-zero E spreads (noise-minor in both).
    pub fn cells(&self) -> Vec<Cell> {
        let crack = self.crack_positions[0];
        let mut cells = Vec::new();
        let mut push = |speed, crack_position, youngs_sigma, block| {
            for &noise_std in &self.noise_std {
                cells.push(Cell {
                    condition: Condition {
                        speed,
                        noise: Noise::Std(noise_std),
                        crack_position,
                        youngs_sigma,
                        ..Condition::default()
                    },
                    block,
                });
            }
        };
        for &speed in &self.speeds {
            push(speed, crack, 0.0, Block::Map);
        }
        for &c in &self.crack_positions[1..] {
            push(self.side_speed, c, 0.0, Block::Crack);
        }
        for &s in self.youngs_sigma.iter().filter(|&&s| s != 0.0) {
            push(self.side_speed, crack, s, Block::Youngs);
        }
        cells
    }

    /// The campaign grid: per cell a 3-sensor and a 5-sensor condition (condition `2 i + k`
    /// of cell `i` is [`STUDIED`] indicator `k`); levels 0 (the reference), 0 (the noise
    /// floor), then the damage levels. The paper's road ([`paper_road`] of `seed`), track
    /// drawn per crossing.
    pub fn grid(&self) -> Grid {
        let base = Params {
            track: None,
            ..paper_road(self.seed)
        };
        let conditions = self
            .cells()
            .iter()
            .flat_map(|c| {
                STUDIED.map(|s| Condition {
                    sensors: s.layout,
                    ..c.condition
                })
            })
            .collect();
        let mut damage = vec![0.0, 0.0];
        damage.extend(&self.damage);
        Grid {
            base,
            conditions,
            damage,
            runs: self.runs,
            seed: self.seed,
        }
    }
}
