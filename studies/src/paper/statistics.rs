//! The study's statistics over the Monte Carlo results: RMS and peak position per level and
//! run, Table 2 rows (normal assumption and empirical), mean difference curves and damage
//! location.

use crate::common::levels::{level_name, pair_label, paper_value, LEVELS};
use crate::common::matrix::{self, Matrix};
use crate::common::studied::Studied;
use firmware_core::Indicator;
use harness_core::campaign::{Grid, GroupResult};
use harness_core::engine::HarnessError;
use harness_core::processing::{self, difference_curve, Trace};
use report::csv::{self, column, Column};
use report::plot::{Mark, Series as PlotSeries};
use report::stats;

/// The [`Matrix`] of `indicator` on grid condition `condition` ([`matrix::from_rows`]) with
/// level 0 as the noise floor: healthy run r against healthy run r + 1 over the first `runs`
/// runs (whose traces are kept).
pub fn matrix_with_floor(
    grid: &Grid,
    results: &[GroupResult],
    indicator: Indicator,
    condition: usize,
    runs: usize,
    delay: usize,
) -> Result<Matrix, HarnessError> {
    let Matrix { mut rms, mut peak } = matrix::from_rows(grid, results, indicator, condition);
    let healthy: Vec<&Trace> = results
        .iter()
        .filter(|g| {
            let (c, run) = grid.group_coordinates(g.group);
            c == condition && run < runs
        })
        .filter_map(|g| g.traces.as_ref().map(|(reference, _)| reference))
        .collect();
    if let Some(zero) = grid.damage.iter().position(|&d| d == 0.0) {
        if healthy.len() >= 2 {
            for r in 0..healthy.len() {
                let cmp = processing::compare(
                    healthy[r],
                    healthy[(r + 1) % healthy.len()],
                    indicator,
                    delay,
                )?;
                rms[zero][r] = cmp.rms;
                peak[zero][r] = cmp.peak_x;
            }
        }
    }
    Ok(Matrix { rms, peak })
}

/// One row of Table 2.
#[derive(Clone, Debug, PartialEq)]
pub struct TableRow {
    /// Noise block key and label ([`crate::common::noise::NoiseBlock`]).
    pub block: &'static str,
    pub noise: String,
    pub indicator: &'static str,
    pub lower: usize,
    pub label: String,
    /// The paper's value (kurtosis rows only: the paper's Table 2 is Fig. 15's kurtosis).
    pub paper: Option<f64>,
    pub p_normal_runs: f64,
    pub runs: usize,
    pub p_normal_mc: f64,
    /// Independent pairs (lower level run r, higher level run r + 1) with X_lower >= X_higher.
    pub failures: usize,
    pub pairs: usize,
    pub ci: (f64, f64),
}

impl TableRow {
    /// Empirical failure probability (NaN without pairs).
    pub fn p_empirical(&self) -> f64 {
        if self.pairs > 0 {
            self.failures as f64 / self.pairs as f64
        } else {
            f64::NAN
        }
    }
}

/// Table 2 rows of one indicator and noise block: every adjacent pair of damaged levels.
pub fn table_rows(
    block: (&'static str, &str),
    s: &Studied,
    m: &Matrix,
    runs: usize,
) -> Vec<TableRow> {
    let mut rows = Vec::new();
    for lower in 1..LEVELS.len() - 1 {
        let (lo, hi) = (&m.rms[lower], &m.rms[lower + 1]);
        let n = lo.len();
        // Pair run r of the lower level with run r + 1 of the higher one: different
        // references and crossings, so the pairs are independent draws of (X_lo, X_hi).
        let pairs = if n >= 2 { n } else { 0 };
        let failures = (0..pairs).filter(|&r| lo[r] >= hi[(r + 1) % n]).count();
        let label = pair_label(lower);
        rows.push(TableRow {
            block: block.0,
            noise: block.1.to_owned(),
            indicator: s.key,
            lower,
            paper: paper_value(s, &label),
            label,
            p_normal_runs: stats::failed_diagnosis_normal(&lo[..runs], &hi[..runs]),
            runs,
            p_normal_mc: stats::failed_diagnosis_normal(lo, hi),
            failures,
            pairs,
            ci: stats::wilson_interval(failures, pairs, stats::Z95),
        });
    }
    rows
}

/// The columns of `table2.csv`.
pub const TABLE2_COLUMNS: [Column<TableRow>; 14] = [
    column("block", |r| r.block.to_owned()),
    column("noise", |r| csv::text(&r.noise)),
    column("indicator", |r| r.indicator.to_owned()),
    column("levels", |r| r.label.clone()),
    column("paper", |r| csv::opt_float(r.paper)),
    column("runs", |r| r.runs.to_string()),
    column("p_normal_runs", |r| csv::float(r.p_normal_runs)),
    column("mc_runs", |r| r.pairs.to_string()),
    column("p_normal_mc", |r| csv::float(r.p_normal_mc)),
    column("mc_failures", |r| r.failures.to_string()),
    column("mc_pairs", |r| r.pairs.to_string()),
    column("p_empirical", |r| csv::float(r.p_empirical())),
    column("ci95_low", |r| csv::float(r.ci.0)),
    column("ci95_high", |r| csv::float(r.ci.1)),
];

/// Mean over the first `runs` runs of the (damaged − healthy) filtered curves of grid
/// condition `condition`, per level, on the common grid of sample positions.
pub fn mean_difference_curves(
    results: &[GroupResult],
    grid: &Grid,
    indicator: Indicator,
    condition: usize,
    runs: usize,
    delay: usize,
) -> Vec<PlotSeries> {
    type Sum = Option<(Vec<f64>, Vec<f64>, usize)>;
    let mut sums: Vec<Sum> = vec![None; LEVELS.len()];
    for g in results {
        let (c, run) = grid.group_coordinates(g.group);
        if c != condition || run >= runs {
            continue;
        }
        let Some((reference, traces)) = &g.traces else {
            continue;
        };
        for (level, t) in traces.iter().enumerate() {
            let d = difference_curve(t, reference, indicator, delay);
            match &mut sums[level] {
                None => sums[level] = Some((d.x, d.value, 1)),
                Some((x, v, n)) if *x == d.x => {
                    for (a, b) in v.iter_mut().zip(&d.value) {
                        *a += b;
                    }
                    *n += 1;
                }
                Some(_) => {}
            }
        }
    }
    sums.into_iter()
        .enumerate()
        .filter_map(|(level, s)| {
            s.map(|(x, v, n)| PlotSeries {
                name: level_name(LEVELS[level]),
                points: x
                    .into_iter()
                    .zip(v.into_iter().map(|v| v / n as f64))
                    .collect(),
                mark: Mark::Line,
            })
        })
        .collect()
}

/// Position of the largest |y| of `series` within [lo, hi] (NaN if no point there).
pub fn peak_position(series: &PlotSeries, lo: f64, hi: f64) -> f64 {
    series
        .points
        .iter()
        .filter(|(x, _)| (lo..=hi).contains(x))
        .fold((f64::NAN, -1.0), |(bx, by), &(x, y)| {
            if y.abs() > by {
                (x, y.abs())
            } else {
                (bx, by)
            }
        })
        .0
}

/// Damage location per level, from one source of crossings.
#[derive(Clone, Debug, PartialEq)]
pub struct LocationRow {
    /// Where the crossings come from: a noise block's label or "quasi-static".
    pub source: String,
    pub indicator: &'static str,
    pub damage: f64,
    pub true_x: f64,
    /// Peak of the mean difference curve over the paper runs (the one curve of a control).
    pub mean_curve_peak: f64,
    /// Median of the per-run peaks over the paper runs (NaN for a control).
    pub median_peak_runs: f64,
    /// Median and quartile spread over all Monte Carlo runs (NaN for a control).
    pub median_peak_mc: f64,
    pub iqr_mc: (f64, f64),
}

/// The columns of `location.csv`.
pub const LOCATION_COLUMNS: [Column<LocationRow>; 9] = [
    column("source", |r| csv::text(&r.source)),
    column("indicator", |r| r.indicator.to_owned()),
    column("damage", |r| csv::float(r.damage)),
    column("true_x", |r| csv::float(r.true_x)),
    column("mean_curve_peak_x", |r| csv::float(r.mean_curve_peak)),
    column("median_peak_x_runs", |r| csv::float(r.median_peak_runs)),
    column("median_peak_x_mc", |r| csv::float(r.median_peak_mc)),
    column("q25_peak_x_mc", |r| csv::float(r.iqr_mc.0)),
    column("q75_peak_x_mc", |r| csv::float(r.iqr_mc.1)),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::studied::STUDIED;
    use report::stats::{median, quartiles};

    #[test]
    fn median_and_quartiles_skip_nan() {
        assert_eq!(median(&[3.0, f64::NAN, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[f64::NAN]).is_nan());
        assert_eq!(quartiles(&[1.0, 2.0, 3.0, 4.0, 5.0]), (2.0, 4.0));
    }

    #[test]
    fn table_rows_pair_run_r_with_run_r_plus_1() {
        // Levels 0..5, 4 runs; level 1 and 2 overlap in exactly one independent pair.
        let mut rms = vec![vec![0.0; 4]; 6];
        for (l, row) in rms.iter_mut().enumerate() {
            for (r, v) in row.iter_mut().enumerate() {
                *v = l as f64 + 0.1 * r as f64;
            }
        }
        rms[1][3] = 2.05; // > level 2 run 0 (2.0): fails; level 2 run 1 (2.1) vs run 0 ok
        let m = Matrix {
            peak: rms.clone(),
            rms,
        };
        let rows = table_rows(("std", "5 um"), &STUDIED[1], &m, 4);
        assert_eq!(rows.len(), 4);
        assert_eq!(rows[0].label, "10% - 20%");
        assert_eq!(rows[0].paper, Some(0.0668));
        assert_eq!((rows[0].failures, rows[0].pairs), (1, 4));
        assert_eq!(rows[1].failures, 0);
        let curvature = table_rows(("std", "5 um"), &STUDIED[0], &m, 4);
        assert_eq!(curvature[0].paper, None);
        let text = csv::write(&TABLE2_COLUMNS, &rows);
        assert!(text.starts_with("block,noise,indicator,levels,paper,"));
        assert_eq!(text.lines().count(), 5);
    }
}
