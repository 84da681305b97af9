//! A grid condition's results as a runs x levels matrix: the RMS and the peak position of
//! each crossing's comparison with its run's reference.

use firmware_core::Indicator;
use harness_core::campaign::{Grid, GroupResult, INDICATORS};

/// RMS (m) and peak position (m, from the left support) per level and run, `[level][run]`.
pub struct Matrix {
    pub rms: Vec<Vec<f64>>,
    pub peak: Vec<Vec<f64>>,
}

/// The slot of `indicator` in a campaign row's comparisons.
pub fn campaign_slot(indicator: Indicator) -> usize {
    INDICATORS.iter().position(|&i| i == indicator).unwrap_or(0)
}

/// The [`Matrix`] of `indicator` on grid condition `condition` from the rows of `results`;
/// NaN where a crossing has no comparison (the reference's level among them).
pub fn from_rows(
    grid: &Grid,
    results: &[GroupResult],
    indicator: Indicator,
    condition: usize,
) -> Matrix {
    let slot = campaign_slot(indicator);
    let mut rms = vec![vec![f64::NAN; grid.runs]; grid.damage.len()];
    let mut peak = rms.clone();
    for g in results {
        let (c, run) = grid.group_coordinates(g.group);
        if c != condition {
            continue;
        }
        for row in &g.rows {
            if let Some(cmp) = row.comparison[slot] {
                rms[row.level][run] = cmp.rms;
                peak[row.level][run] = cmp.peak_x;
            }
        }
    }
    Matrix { rms, peak }
}
