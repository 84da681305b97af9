//! The paper's damage levels and its Table 2: the levels and their names, the adjacent pairs
//! Table 2 compares and the paper's value of each.

use super::studied::Studied;
use firmware_core::Indicator;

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

/// "healthy" or "30% damage".
pub fn level_name(d: f64) -> String {
    if d == 0.0 {
        "healthy".into()
    } else {
        format!("{:.0}% damage", d * 100.0)
    }
}

/// "10% - 20%": the pair of level `lower` of [`LEVELS`] and the next.
pub fn pair_label(lower: usize) -> String {
    format!(
        "{:.0}% - {:.0}%",
        LEVELS[lower] * 100.0,
        LEVELS[lower + 1] * 100.0
    )
}

/// The paper's Table 2 value of a pair, for the kurtosis (the paper gives no other).
pub fn paper_value(s: &Studied, label: &str) -> Option<f64> {
    if s.indicator != Indicator::Kurtosis {
        return None;
    }
    PAPER_TABLE2
        .iter()
        .find(|(l, _)| *l == label)
        .map(|(_, p)| *p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::studied::{CURVATURE, KURTOSIS, STUDIED};

    #[test]
    fn pairs_are_labelled_as_the_papers_table_2() {
        let labels: Vec<String> = (1..LEVELS.len() - 1).map(pair_label).collect();
        let paper: Vec<&str> = PAPER_TABLE2.iter().map(|(l, _)| *l).collect();
        assert_eq!(labels, paper);
        assert_eq!(paper_value(&STUDIED[KURTOSIS], "20% - 30%"), Some(0.00289));
        assert_eq!(paper_value(&STUDIED[CURVATURE], "20% - 30%"), None);
        assert_eq!(level_name(0.0), "healthy");
        assert_eq!(level_name(0.3), "30% damage");
    }
}
