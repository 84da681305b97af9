//! The units of work of a grid in physics batches, generated lazily from the conditions.
//!
//! A *unit* is a group, or a 5-sensor group followed by the 3-sensor groups whose
//! [`Grid::five_sensor_partner`] it is (computed from one set of crossings). A *batch* is the
//! units of one run whose lead conditions are equal but for their noise: they share their
//! noiseless crossings, so one worker computes them one after another (the cache holds a
//! crossing while they need it and two workers do not simulate it at once).
//!
//! Batches come in the order (noiseless class, in the order of its first lead condition; run), units in a batch in
//! the order of their lead condition. Preparing them costs O(conditions²) once; each batch is
//! made when it is asked for, with only the groups `requested` accepts, so a grid of any number
//! of runs is scheduled in memory of the order of its conditions.

use super::{Condition, Grid};
use fmu::model::Noise;

/// The batches of units of a grid, made on demand (an iterator from both ends).
pub struct Batches<'a> {
    grid: &'a Grid,
    /// Per condition, the 3-sensor conditions whose 5-sensor partner it is (in order).
    threes_of: Vec<Vec<usize>>,
    /// Per noiseless class (in the order of its first lead), the conditions that lead a unit:
    /// all but the 3-sensor ones that have a 5-sensor partner.
    classes: Vec<Vec<usize>>,
    requested: &'a (dyn Fn(usize) -> bool + Sync),
    /// The next batch from the front, (class, run), and one past the last from the back.
    front: (usize, usize),
    back: (usize, usize),
}

impl<'a> Batches<'a> {
    /// The batches of `grid` holding the groups `requested` accepts.
    pub fn new(grid: &'a Grid, requested: &'a (dyn Fn(usize) -> bool + Sync)) -> Batches<'a> {
        let n = grid.conditions.len();
        // The 5-sensor partner condition of each condition (runs do not matter: group = c * runs + run).
        let partner: Vec<Option<usize>> = (0..n)
            .map(|c| {
                let cond = grid.conditions[c];
                (cond.sensors == fmu::model::SensorLayout::Three)
                    .then(|| {
                        grid.conditions.iter().position(|o| {
                            *o == Condition {
                                sensors: fmu::model::SensorLayout::Five,
                                ..cond
                            }
                        })
                    })
                    .flatten()
            })
            .collect();
        let mut threes_of = vec![Vec::new(); n];
        for (c, p) in partner.iter().enumerate() {
            if let Some(p) = p {
                threes_of[*p].push(c);
            }
        }
        let noiseless = |c: &Condition| Condition {
            noise: Noise::None,
            ..*c
        };
        let mut classes: Vec<Vec<usize>> = Vec::new();
        let mut class_of_first: Vec<usize> = Vec::new();
        for (c, cond) in grid.conditions.iter().enumerate() {
            if partner[c].is_some() {
                continue;
            }
            let first = grid
                .conditions
                .iter()
                .position(|o| noiseless(o) == noiseless(cond))
                .unwrap_or(c);
            match class_of_first.iter().position(|&f| f == first) {
                Some(k) => classes[k].push(c),
                None => {
                    class_of_first.push(first);
                    classes.push(vec![c]);
                }
            }
        }
        let back = if grid.runs == 0 {
            (0, 0)
        } else {
            (classes.len(), 0)
        };
        Batches {
            grid,
            threes_of,
            classes,
            requested,
            front: (0, 0),
            back,
        }
    }

    /// An upper bound of the number of batches (classes × runs).
    pub fn max_len(&self) -> usize {
        self.classes.len().saturating_mul(self.grid.runs)
    }

    /// The units of batch (class, run) with their requested groups (maybe none).
    fn batch(&self, (class, run): (usize, usize)) -> Vec<Vec<usize>> {
        let runs = self.grid.runs;
        let mut units = Vec::new();
        for &c in &self.classes[class] {
            let lead = c * runs + run;
            let threes = self.threes_of[c]
                .iter()
                .map(|&c3| c3 * runs + run)
                .filter(|&g| (self.requested)(g));
            if (self.requested)(lead) {
                units.push(std::iter::once(lead).chain(threes).collect());
            } else {
                // Without its partner a 3-sensor group is simulated on its own.
                units.extend(threes.map(|g| vec![g]));
            }
        }
        units
    }

    fn step(&self, (class, run): (usize, usize)) -> (usize, usize) {
        if run + 1 < self.grid.runs {
            (class, run + 1)
        } else {
            (class + 1, 0)
        }
    }

    fn step_back(&self, (class, run): (usize, usize)) -> (usize, usize) {
        if run > 0 {
            (class, run - 1)
        } else {
            (class - 1, self.grid.runs - 1)
        }
    }
}

impl Iterator for Batches<'_> {
    /// A batch: its units, each a list of groups led by its first.
    type Item = Vec<Vec<usize>>;

    fn next(&mut self) -> Option<Vec<Vec<usize>>> {
        while self.front < self.back {
            let at = self.front;
            self.front = self.step(at);
            let units = self.batch(at);
            if !units.is_empty() {
                return Some(units);
            }
        }
        None
    }
}

impl DoubleEndedIterator for Batches<'_> {
    fn next_back(&mut self) -> Option<Vec<Vec<usize>>> {
        while self.front < self.back {
            self.back = self.step_back(self.back);
            let units = self.batch(self.back);
            if !units.is_empty() {
                return Some(units);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu::model::{Params, SensorLayout};

    /// The units of one run that differ only in their noise form one batch (they share their
    /// noiseless crossings); other conditions and runs are batches of their own.
    #[test]
    fn units_that_share_their_physics_are_batched() {
        let cond = |speed: f64, noise: Noise| Condition {
            speed,
            noise,
            ..Condition::default()
        };
        let grid = Grid {
            base: Params::default(),
            conditions: vec![
                cond(20.0, Noise::Std(1e-6)),
                cond(20.0, Noise::Std(5e-6)),
                cond(10.0, Noise::Std(1e-6)),
            ],
            damage: vec![0.0, 0.1],
            runs: 2,
            seed: 1,
        };
        // groups: condition * runs + run
        let all = |_: usize| true;
        assert_eq!(
            Batches::new(&grid, &all).collect::<Vec<_>>(),
            vec![
                vec![vec![0], vec![2]],
                vec![vec![1], vec![3]],
                vec![vec![4]],
                vec![vec![5]]
            ]
        );
        let some = |g: usize| g != 2 && g != 4;
        assert_eq!(
            Batches::new(&grid, &some).rev().collect::<Vec<_>>(),
            vec![vec![vec![5]], vec![vec![1], vec![3]], vec![vec![0]]]
        );
    }

    /// Both layouts and two noises: a 5-sensor group leads the 3-sensor group of its run and
    /// condition; a 3-sensor group whose partner is not requested is a unit of its own.
    #[test]
    fn three_sensor_groups_join_their_partner() {
        let mut conditions = Vec::new();
        for noise in [Noise::SnrDb(75.0), Noise::None] {
            for sensors in [SensorLayout::Three, SensorLayout::Five] {
                conditions.push(Condition {
                    sensors,
                    noise,
                    ..Condition::default()
                });
            }
        }
        let grid = Grid {
            base: Params::default(),
            conditions,
            damage: vec![0.0, 0.3],
            runs: 2,
            seed: 3,
        };
        let all = |_: usize| true;
        assert_eq!(
            Batches::new(&grid, &all).collect::<Vec<_>>(),
            vec![vec![vec![2, 0], vec![6, 4]], vec![vec![3, 1], vec![7, 5]]]
        );
        for g in 0..grid.groups() {
            let b: Vec<Vec<Vec<usize>>> = Batches::new(&grid, &|x| x == g).collect();
            assert_eq!(b, vec![vec![vec![g]]], "group {g} alone");
        }
    }

    /// A grid of 10^18 runs is scheduled at once (nothing per group): its first and last
    /// batches are those of the small grid's pattern, and a shard filter applies on the fly.
    #[test]
    fn batches_of_a_huge_grid_are_made_on_demand() {
        let conditions = [SensorLayout::Three, SensorLayout::Five]
            .map(|sensors| Condition {
                sensors,
                ..Condition::default()
            })
            .to_vec();
        let runs = 1_000_000_000_000_000_000usize;
        let grid = Grid {
            base: Params::default(),
            conditions,
            damage: vec![0.0, 0.1],
            runs,
            seed: 1,
        };
        let all = |_: usize| true;
        let mut b = Batches::new(&grid, &all);
        assert_eq!(b.max_len(), runs);
        assert_eq!(b.next(), Some(vec![vec![runs, 0]]));
        assert_eq!(b.next(), Some(vec![vec![runs + 1, 1]]));
        assert_eq!(b.next_back(), Some(vec![vec![2 * runs - 1, runs - 1]]));
        // Shard 2/3 by unit (the 5-sensor group): units 1, 4, 7 … from the front.
        let shard = |g: usize| grid.unit_of(g) % 3 == 1;
        let firsts: Vec<Vec<Vec<usize>>> = Batches::new(&grid, &shard).take(3).collect();
        let unit = |r: usize| vec![vec![runs + r, r]];
        let want: Vec<Vec<Vec<usize>>> = (0..runs + 9)
            .filter(|&r| (runs + r) % 3 == 1)
            .take(3)
            .map(unit)
            .collect();
        assert_eq!(firsts, want);
    }
}
