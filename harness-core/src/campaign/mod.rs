//! Monte Carlo grids of crossings: `tsd campaign`, and the engine behind `tsd paper`.
//!
//! A grid is conditions (sensor layout × speed × noise × crack position × spread of Young's
//! modulus) × runs × damage levels. The unit of work is a *group*: one run of one condition,
//! i.e. one healthy **reference** crossing plus one crossing per other damage level (the first
//! level of exactly 0 *is* the reference: its row has no comparison; a second 0 level is a
//! healthy crossing of its own, the noise floor). Every crossing draws its carpet track and
//! noise from its own seed, derived from the master seed, the run and the level only (common
//! random numbers across conditions; with a spread of Young's modulus, E / E0 comes from the
//! crossing's seed too, [`youngs_factor`]). Each damaged crossing's filtered indicators are
//! compared with its group's reference ([`crate::processing::compare`]): RMS over the bridge
//! and the position of the peak.
//!
//! A 3-sensor group with a 5-sensor partner (same run and condition) is computed with it as
//! one *unit*: the 3-sensor TSD is the 5-sensor TSD's sensors A, C, E, and the model gives each
//! sensor the same noise in either layout, so one simulated crossing serves both (bit-identical
//! to simulating the 3-sensor layout on its own, tested; half the cost).
//!
//! Determinism: a group's result depends on the grid and its index only. Workers (one FMU
//! instance each) take batches of units from a shared lazy schedule and the rows are put back
//! in index order (in bounded memory, [`SortedRows`]), so the output is bit-identical whatever
//! the thread count and the order units finish in. `--shard K/N` keeps the groups
//! whose unit ([`Grid::unit_of`]) has `index % N == K - 1`; every row carries its global
//! crossing index and `tsd merge` sorts the shards' rows back into the unsharded order.

//!
//! - this module: [`Condition`], [`Grid`], the seeds, [`Row`] and [`GroupResult`];
//! - `axes`: the grid's swept axes, declared once ([`AXES`]: column, unit, CSV field and its
//!   reading, the crossing parameter it sets);
//! - `schedule`: units and physics batches made lazily from the conditions ([`Batches`]);
//! - `workers`: units of groups on worker threads, one engine runner each ([`run_groups`]);
//! - `sorted_rows`: rows in index order within a memory budget, spilling to disk ([`SortedRows`]);
//! - `rows`: the campaign CSV, a `report::csv` table ([`csv_header`], [`csv_row`]);
//! - `job`: a whole `tsd campaign` run with its journal and shard line ([`run_campaign`]);
//! - `merge`: shards back into one file ([`merge_texts`], [`merge_files`]).

mod axes;
mod job;
mod merge;
mod rows;
mod schedule;
mod sorted_rows;
mod workers;

pub use axes::{axis, axis_columns, read_condition, Axis, HasCondition, AXES};
pub use job::{run_campaign, CampaignJob, Shard};
pub use merge::{merge_files, merge_texts};
pub use rows::{csv_header, csv_row};
pub use schedule::Batches;
pub use sorted_rows::{SortedRows, MERGE_FAN_IN, ROW_BUDGET_BYTES};
pub use workers::{progress_bar, run_groups, run_groups_with, thread_count, Workers};

use crate::engine;
use crate::error::HarnessError;
use crate::processing::{Comparison, Trace};
use firmware_core::Indicator;
use fmu::model::{Noise, Params, SensorLayout};

/// One condition of the grid. Each field is swept along the [`AXES`] that name it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Condition {
    pub sensors: SensorLayout,
    /// m/s.
    pub speed: f64,
    /// Measurement noise of every crossing: none, an SNR (eq. 13) or an absolute sigma.
    pub noise: Noise,
    /// Crack position from the left support, m (replaces the grid base's `crack_position`).
    pub crack_position: f64,
    /// Standard deviation of Young's modulus between crossings, relative to the base's E
    /// (temperature, [`youngs_factor`]); 0 = every crossing has the base's E.
    pub youngs_sigma: f64,
}

impl Default for Condition {
    /// The paper's 5-sensor TSD at 20 m/s without noise; other dimensions at the paper's values.
    fn default() -> Self {
        Condition {
            sensors: SensorLayout::Five,
            speed: Params::default().speed,
            noise: Noise::None,
            crack_position: Params::default().crack_position,
            youngs_sigma: 0.0,
        }
    }
}

/// Largest [`Condition::youngs_sigma`]: E stays positive (and within 3 sigma of E0 by more
/// than a factor 2) for every draw.
pub const YOUNGS_SIGMA_MAX: f64 = 0.1;

/// A Monte Carlo grid: conditions x runs groups, each a healthy reference crossing plus one
/// crossing per damage level, every crossing with its own seed.
///
/// ```rust
/// use fmu::model::{Params, SensorLayout};
/// use harness_core::campaign::{crossing_seed, Condition, Grid};
///
/// let grid = Grid {
///     base: Params::default(),
///     conditions: vec![
///         Condition { sensors: SensorLayout::Three, ..Condition::default() },
///         Condition::default(), // 5 sensors
///     ],
///     damage: vec![0.0, 0.1, 0.3],
///     runs: 2,
///     seed: 2017,
/// };
/// grid.validate().unwrap();
/// assert_eq!(grid.groups(), 4); // conditions x runs
/// assert_eq!(grid.reference_level(), Some(0)); // damage 0 is the reference crossing itself
/// assert_eq!(grid.crossings_per_group(), 3);
/// // Group 1 is (3 sensors, run 1); its sensors A, C, E are those of group 3 (5 sensors, run 1).
/// assert_eq!(grid.group_coordinates(1), (0, 1));
/// assert_eq!(grid.five_sensor_partner(1), Some(3));
/// assert_eq!(grid.unit_of(1), 3);
/// // A crossing's parameters: the condition, the level's damage, the run's and slot's seed.
/// let p = grid.crossing_params(1, Some(2));
/// assert_eq!((p.sensors, p.damage), (SensorLayout::Three, 0.3));
/// assert_eq!(p.seed, crossing_seed(2017, 1, 3));
/// assert_eq!(grid.crossing_params(1, None).seed, crossing_seed(2017, 1, 0));
/// assert!(p.seed < 1 << 31);
/// ```
#[derive(Clone, Debug)]
pub struct Grid {
    /// Parameters shared by every crossing (road, carpet seed, vehicle, bridge …).
    pub base: Params,
    pub conditions: Vec<Condition>,
    /// Damage levels (crack depth ratio) simulated in every group.
    pub damage: Vec<f64>,
    pub runs: usize,
    pub seed: u64,
}

/// SplitMix64 finaliser: a well-mixed 64-bit hash step.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seed of a crossing in [0, 2^31 - 1] (the FMU's Integer seeds), from the master seed, the
/// run and the slot (0 = reference, 1 + i = damage level i).
pub fn crossing_seed(master: u64, run: usize, slot: usize) -> u64 {
    mix(mix(mix(master) ^ run as u64) ^ (slot as u64).wrapping_mul(0xD6E8_FEB8_6659_FD93))
        & 0x7FFF_FFFF
}

/// Stream constant of the Young's-modulus draw: its own stream of the crossing seed, so the
/// track and noise draws (the model's streams of the same seed) are untouched.
const YOUNGS_STREAM: u64 = 0x5DEE_CE66_D1CE_4E5B;

/// E / E0 of the crossing with seed `seed` when E varies between crossings with relative
/// standard deviation `sigma`: `1 + sigma z`, z standard normal (Box-Muller on two uniforms
/// of the seed's own stream). Exactly 1 for `sigma = 0`. A function of the seed alone, so
/// every condition (and both layouts) sees the same z for a run and level (common random
/// numbers).
pub fn youngs_factor(seed: u64, sigma: f64) -> f64 {
    if sigma == 0.0 {
        return 1.0;
    }
    let a = mix(seed ^ YOUNGS_STREAM);
    let b = mix(a);
    const TWO_POW_53: f64 = 9_007_199_254_740_992.0;
    let u1 = ((a >> 11) as f64 + 0.5) / TWO_POW_53; // (0, 1)
    let u2 = (b >> 11) as f64 / TWO_POW_53; // [0, 1)
    let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
    1.0 + sigma * z
}

/// Which crossings of a group to keep in full (for figures).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Keep {
    Nothing,
    /// The reference and every level's trace.
    Traces,
}

/// The indicators compared, in column order.
pub const INDICATORS: [Indicator; 3] = Indicator::ALL;

/// One crossing compared with its group's reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Global crossing index: group * levels + level.
    pub index: usize,
    pub condition: Condition,
    pub run: usize,
    pub level: usize,
    pub damage: f64,
    pub seed: u64,
    pub reference_seed: u64,
    /// Per indicator ([`INDICATORS`] order); `None` where the layout lacks it (kurtosis with 3
    /// sensors).
    pub comparison: [Option<Comparison>; 3],
}

/// A group's result.
#[derive(Clone, Debug)]
pub struct GroupResult {
    pub group: usize,
    pub rows: Vec<Row>,
    /// Reference then levels, if kept.
    pub traces: Option<(Trace, Vec<Trace>)>,
}

impl Grid {
    pub fn groups(&self) -> usize {
        self.conditions.len() * self.runs
    }

    /// The level that is the group's healthy reference crossing itself: the first level of
    /// exactly 0, if any (its row has no comparison). A further 0 level is a healthy crossing
    /// of its own compared with the reference: the noise floor.
    pub fn reference_level(&self) -> Option<usize> {
        self.damage.iter().position(|&d| d == 0.0)
    }

    /// True if `level` is the reference crossing ([`Grid::reference_level`]).
    pub fn is_reference_level(&self, level: usize) -> bool {
        self.reference_level() == Some(level)
    }

    /// The reference plus one crossing per other level.
    pub fn crossings_per_group(&self) -> usize {
        1 + (0..self.damage.len())
            .filter(|&l| !self.is_reference_level(l))
            .count()
    }

    /// (condition index, run) of a group.
    pub fn group_coordinates(&self, group: usize) -> (usize, usize) {
        (group / self.runs, group % self.runs)
    }

    /// Parameters of the reference (`level = None`) or a damaged crossing of a group.
    pub fn crossing_params(&self, group: usize, level: Option<usize>) -> Params {
        let (c, run) = self.group_coordinates(group);
        let mut p = self.base.clone();
        p.damage = level.map_or(0.0, |l| self.damage[l]);
        // The reference level is the reference crossing itself (slot 0).
        let slot = level.map_or(0, |l| if self.is_reference_level(l) { 0 } else { l + 1 });
        p.seed = crossing_seed(self.seed, run, slot);
        for axis in &AXES {
            (axis.apply)(&self.conditions[c], &mut p);
        }
        p
    }

    /// For a 3-sensor group, the 5-sensor group of the same run and otherwise the same
    /// condition (speed, noise, crack position, E spread), if the grid has one: the 3-sensor TSD is that crossing's sensors A, C, E, so both groups
    /// are computed from one set of crossings ([`crate::processing::process_crossing_both_layouts`]).
    pub fn five_sensor_partner(&self, group: usize) -> Option<usize> {
        let (c, run) = self.group_coordinates(group);
        let cond = self.conditions[c];
        if cond.sensors != SensorLayout::Three {
            return None;
        }
        self.conditions
            .iter()
            .position(|o| {
                *o == Condition {
                    sensors: SensorLayout::Five,
                    ..cond
                }
            })
            .map(|c5| c5 * self.runs + run)
    }

    /// The unit of work a group belongs to: its 5-sensor partner's index if it has one, else
    /// its own. Groups of one unit are computed together and go to the same shard.
    pub fn unit_of(&self, group: usize) -> usize {
        self.five_sensor_partner(group).unwrap_or(group)
    }

    /// Validates every distinct parameter set of the grid with the model's checks.
    pub fn validate(&self) -> Result<(), HarnessError> {
        if self.runs == 0 || self.conditions.is_empty() || self.damage.is_empty() {
            return Err(HarnessError::Usage(
                "the grid is empty (need runs >= 1, a damage level, a condition)".into(),
            ));
        }
        for (c, cond) in self.conditions.iter().enumerate() {
            if !(0.0..=YOUNGS_SIGMA_MAX).contains(&cond.youngs_sigma) {
                return Err(HarnessError::Usage(format!(
                    "youngs_sigma (spread of Young's modulus between crossings) = {}: allowed \
                     0 ..= {YOUNGS_SIGMA_MAX} (relative standard deviation)",
                    cond.youngs_sigma
                )));
            }
            engine::validate(&self.crossing_params(c * self.runs, None))?;
            for l in 0..self.damage.len() {
                engine::validate(&self.crossing_params(c * self.runs, Some(l)))?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::merge::index_ranges;
    use super::*;
    use crate::journal;

    #[test]
    fn seeds_are_in_fmi_range_and_distinct() {
        let mut seen = std::collections::HashSet::new();
        for run in 0..200 {
            for slot in 0..7 {
                let s = crossing_seed(2017, run, slot);
                assert!(s <= i32::MAX as u64);
                assert!(seen.insert(s), "seed collision at run {run} slot {slot}");
            }
        }
        assert_eq!(crossing_seed(1, 2, 3), crossing_seed(1, 2, 3));
        assert_ne!(crossing_seed(1, 2, 3), crossing_seed(2, 2, 3));
    }

    #[test]
    fn merge_sorts_and_refuses_other_grids_duplicates_and_gaps() {
        let header = csv_header();
        let shard = |k: usize, n: usize, grid: &str, seed: u64, rows: &[usize]| -> String {
            let mut t = format!(
                "{}grid={grid} seed={seed} shard={k}/{n} rows={} of=4\n{header}\n",
                journal::SHARD_LINE_PREFIX,
                rows.len()
            );
            for r in rows {
                t.push_str(&format!("{r},x{r}\n"));
            }
            t
        };
        let a = ("a".to_owned(), shard(1, 2, "g", 1, &[0, 2]));
        let b = ("b".to_owned(), shard(2, 2, "g", 1, &[1, 3]));
        let m = merge_texts(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(m, format!("{header}\n0,x0\n1,x1\n2,x2\n3,x3\n"));
        let err = |inputs: &[(String, String)]| merge_texts(inputs).unwrap_err().to_string();
        assert!(err(&[a.clone(), a.clone()]).contains("shard 1/2 is given twice: a and a"));
        assert!(err(std::slice::from_ref(&a))
            .contains("shard 2/2 missing; crossings not in any input: 1, 3"));
        let other_seed = ("c".to_owned(), shard(2, 2, "h", 7, &[1, 3]));
        assert!(err(&[a.clone(), other_seed])
            .contains("c is from another campaign than a (seed 1 there, 7 here)"));
        let other_grid = ("d".to_owned(), shard(2, 2, "h", 1, &[1, 3]));
        assert!(err(&[a.clone(), other_grid]).contains("(grid g there, h here)"));
        let short = (
            "e".to_owned(),
            shard(2, 2, "g", 1, &[1, 3]).replace("3,x3\n", ""),
        );
        assert!(err(&[a.clone(), short]).contains("e (shard 2/2): 1 rows, it was written with 2"));
        assert!(
            err(&[("x".into(), format!("{header}\n0,a\n"))]).contains("x: not a campaign shard")
        );
        assert_eq!(index_ranges(&[1, 2, 3, 7, 9, 10]), "1-3, 7, 9-10");
    }

    #[test]
    fn grid_coordinates_and_params() {
        let grid = Grid {
            base: Params::default(),
            conditions: vec![
                Condition {
                    sensors: SensorLayout::Three,
                    speed: 20.0,
                    noise: Noise::SnrDb(75.0),
                    ..Condition::default()
                },
                Condition {
                    sensors: SensorLayout::Five,
                    speed: 15.0,
                    noise: Noise::None,
                    ..Condition::default()
                },
            ],
            damage: vec![0.0, 0.3],
            runs: 4,
            seed: 9,
        };
        assert_eq!(grid.groups(), 8);
        assert_eq!(grid.group_coordinates(5), (1, 1));
        let p = grid.crossing_params(5, Some(1));
        assert_eq!(
            (p.sensors, p.speed, p.noise, p.damage),
            (SensorLayout::Five, 15.0, Noise::None, 0.3)
        );
        assert_eq!(p.seed, crossing_seed(9, 1, 2));
        // a zero level is the reference crossing
        assert_eq!(
            grid.crossing_params(5, Some(0)).seed,
            grid.crossing_params(5, None).seed
        );
        assert_eq!(grid.crossings_per_group(), 2);
        // common random numbers: the same run and slot has the same seed in every condition
        assert_eq!(
            grid.crossing_params(1, None).seed,
            grid.crossing_params(5, None).seed
        );
        grid.validate().unwrap();
    }

    #[test]
    fn a_second_zero_level_is_a_healthy_crossing_of_its_own() {
        let grid = Grid {
            base: Params::default(),
            conditions: vec![Condition::default()],
            damage: vec![0.0, 0.0, 0.2],
            runs: 2,
            seed: 3,
        };
        assert_eq!(grid.reference_level(), Some(0));
        assert!(grid.is_reference_level(0) && !grid.is_reference_level(1));
        assert_eq!(grid.crossings_per_group(), 3);
        let (r, floor) = (
            grid.crossing_params(1, None),
            grid.crossing_params(1, Some(1)),
        );
        assert_eq!((r.damage, floor.damage), (0.0, 0.0));
        assert_eq!(floor.seed, crossing_seed(3, 1, 2));
        assert_ne!(floor.seed, r.seed);
    }

    #[test]
    fn youngs_modulus_per_crossing() {
        let cond = |youngs_sigma: f64, crack_position: f64| Condition {
            youngs_sigma,
            crack_position,
            ..Condition::default()
        };
        let grid = Grid {
            base: Params::default(),
            conditions: vec![cond(0.0, 13.5), cond(0.01, 5.0), cond(0.03, 13.5)],
            damage: vec![0.0, 0.1],
            runs: 2000,
            seed: 11,
        };
        grid.validate().unwrap();
        let e0 = Params::default().youngs_modulus;
        // sigma = 0: exactly the base's E (today's crossings); the crack where the condition says
        for run in 0..grid.runs {
            assert_eq!(grid.crossing_params(run, Some(1)).youngs_modulus, e0);
        }
        assert_eq!(grid.crossing_params(0, None).crack_position, 13.5);
        assert_eq!(grid.crossing_params(grid.runs, None).crack_position, 5.0);
        // sigma > 0: E / E0 = 1 + sigma z, the same z in every condition (common random numbers),
        // a different z for the reference and the damaged crossing, mean 0 and sd 1
        let z: Vec<f64> = (0..grid.runs)
            .map(|run| {
                let p1 = grid.crossing_params(grid.runs + run, Some(1));
                let p3 = grid.crossing_params(2 * grid.runs + run, Some(1));
                let (z1, z3) = (
                    (p1.youngs_modulus / e0 - 1.0) / 0.01,
                    (p3.youngs_modulus / e0 - 1.0) / 0.03,
                );
                assert!((z1 - z3).abs() < 1e-9, "run {run}: {z1} vs {z3}");
                assert_ne!(
                    p1.youngs_modulus,
                    grid.crossing_params(grid.runs + run, None).youngs_modulus
                );
                z1
            })
            .collect();
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let var = z.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (z.len() - 1) as f64;
        // 2000 draws: the mean's sd is 0.022, the variance's 0.032 (5 sigma bounds)
        assert!(mean.abs() < 0.11, "mean {mean}");
        assert!((var - 1.0).abs() < 0.16, "variance {var}");
        assert_eq!(youngs_factor(12345, 0.0), 1.0);
        let mut bad = grid.clone();
        bad.conditions[1].youngs_sigma = 0.5;
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("youngs_sigma") && e.contains("0.1"), "{e}");
    }

    #[test]
    fn three_sensor_partner_matches_the_whole_condition() {
        let mut conditions = Vec::new();
        for crack_position in [5.0, 13.5] {
            for sensors in [SensorLayout::Three, SensorLayout::Five] {
                conditions.push(Condition {
                    sensors,
                    crack_position,
                    ..Condition::default()
                });
            }
        }
        let grid = Grid {
            base: Params::default(),
            conditions,
            damage: vec![0.0, 0.1],
            runs: 3,
            seed: 1,
        };
        // condition 2 (3 sensors, 13.5 m) pairs with condition 3, not with condition 1 (5 m)
        assert_eq!(grid.five_sensor_partner(2 * 3 + 1), Some(3 * 3 + 1));
        assert_eq!(grid.five_sensor_partner(1), Some(3 + 1));
        assert_eq!(grid.five_sensor_partner(3 + 1), None);
    }
}
