//! What the report's text reads off the outcome, shared by the verdict and the sections
//! after it: a block's Table 2 rows of one indicator and their worst probability, the
//! location rows of one source, their span, the failed pairs per level pair, and the ratio of
//! the paper's two noise statements on this model.

use super::outcome::{BlockOutcome, Outcome};
use super::statistics::{LocationRow, TableRow};
use crate::common::noise::{sigma_at, PAPER_NOISE_STD_M, PAPER_SNR_DB};

/// The Table 2 rows of indicator `key` in a block.
pub fn rows_of<'a>(o: &'a BlockOutcome, key: &'a str) -> impl Iterator<Item = &'a TableRow> + 'a {
    o.table.iter().filter(move |r| r.indicator == key)
}

/// The largest normal-assumption P over the first runs of indicator `key` in a block (0
/// without rows).
pub fn worst(o: &BlockOutcome, key: &str) -> f64 {
    rows_of(o, key).map(|r| r.p_normal_runs).fold(0.0, f64::max)
}

/// The location rows of one source (a noise block's label or "quasi-static") and indicator.
pub fn locations<'a>(o: &'a Outcome, source: &'a str, key: &'a str) -> Vec<&'a LocationRow> {
    o.location
        .iter()
        .filter(|r| r.source == source && r.indicator == key)
        .collect()
}

/// (min, max) of `f` over rows, m.
pub fn span(rows: &[&LocationRow], f: fn(&LocationRow) -> f64) -> (f64, f64) {
    rows.iter()
        .map(|r| f(r))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

/// Sigma (m) of eq. 13 at the paper's 75 dB on sensor A's noiseless reading (the healthy
/// single-track crossing), and how many times the paper's stated 5 um that is: computed once,
/// printed from these values wherever the two statements are compared.
pub fn paper_noise_ratio(o: &Outcome) -> Option<(f64, f64)> {
    let std_d = o.signal_readings.first()?.std_m;
    let sigma = sigma_at(std_d, PAPER_SNR_DB);
    Some((sigma, PAPER_NOISE_STD_M / sigma))
}

/// The failed pairs per level pair: "10% - 20%: 92, 20% - 30%: 86, … of 1000 pairs each".
pub fn failures_per_pair(o: &BlockOutcome, key: &str) -> String {
    let rows: Vec<&TableRow> = rows_of(o, key).collect();
    let pairs = rows.iter().map(|r| r.pairs).max().unwrap_or(0);
    let same = rows.iter().all(|r| r.pairs == pairs);
    let list = rows
        .iter()
        .map(|r| {
            if same {
                format!("{}: {}", r.label, r.failures)
            } else {
                format!("{}: {} of {}", r.label, r.failures, r.pairs)
            }
        })
        .collect::<Vec<_>>()
        .join(", ");
    if same {
        format!("{list} of {pairs} pairs each")
    } else {
        list
    }
}
