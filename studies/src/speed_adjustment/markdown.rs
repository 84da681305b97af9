//! The study's markdown table and its summary paragraph.

use super::*;
use report::fmt::{probability_3dp, um_fixed};
use std::fmt::Write as _;

/// The markdown table of the rows (um; "distance / fixed" per cell).
pub fn table(rows: &[SpeedRow]) -> String {
    let mut s = String::from(
        "| profile | indicator | road leakage (um) distance / fixed | 10 % RMS mean (um) \
         distance / fixed | noise floor mean / max (um) distance | noise floor mean / max \
         (um) fixed | P(fail) distance / fixed | 10 % detected distance / fixed |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let yes = |m: usize| if r.detected(m) { "yes" } else { "no" };
        let _ = writeln!(
            s,
            "| {} ({:+.2} m/s²) | {} | {} / {} | {} / {} | {} / {} | {} / {} | {} / {} | {} / {} |",
            r.case.name,
            r.acceleration,
            r.studied.name,
            um_fixed(r.leakage[0], 3),
            um_fixed(r.leakage[1], 3),
            um_fixed(r.damaged_mean[0], 3),
            um_fixed(r.damaged_mean[1], 3),
            um_fixed(r.floor_mean[0], 3),
            um_fixed(r.floor_max[0], 3),
            um_fixed(r.floor_mean[1], 3),
            um_fixed(r.floor_max[1], 3),
            probability_3dp(r.p_fail[0]),
            probability_3dp(r.p_fail[1]),
            yes(0),
            yes(1),
        );
    }
    s
}

pub(super) fn paragraph(rows: &[SpeedRow], runs: usize) -> String {
    let changing: Vec<&SpeedRow> = rows
        .iter()
        .filter(|r| r.case.start_speed != r.case.end_speed)
        .collect();
    let max = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0, f64::max) * 1e6;
    let leak_d = max(&mut changing.iter().map(|r| r.leakage[0]));
    let leak_f = changing
        .iter()
        .map(|r| r.leakage[1])
        .fold(f64::INFINITY, f64::min)
        * 1e6;
    let constant = max(&mut rows
        .iter()
        .filter(|r| r.case.start_speed == r.case.end_speed)
        .map(|r| r.leakage[0]));
    let detected = |m: usize| changing.iter().filter(|r| r.detected(m)).count();
    let n = changing.len();
    format!(
        "The paper's speed adjustment is firmware-core's distance-indexed shift: the first half of \
         each indicator is read back at exactly one (two) sensor spacing(s) of odometer distance, \
         so the two halves see the same road points whatever the speed. Braking 20 -> 14 m/s or \
         accelerating 14 -> 20 m/s over the bridge, the road leakage (filtered indicator, \
         centre track against a track 0.2 m aside, healthy, no noise) stays at most {leak_d:.3} um \
         with it (constant 20 m/s: {constant:.3} um, the change of the bridge's response to the \
         other track's axle forces), while a naive shift by a fixed number of frames, sized for \
         the entry speed, lets through at least {leak_f:.3} um. With {runs} runs at SNR {SNR_DB} dB \
         per profile, 10 % damage stays detected (every damaged RMS above every noise-floor RMS) \
         in {} of {n} speed-changing cases with the distance-indexed shift and in {} of {n} with \
         the fixed frame shift.",
        detected(0),
        detected(1),
    )
}
