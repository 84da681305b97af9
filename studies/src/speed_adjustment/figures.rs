//! The study's figures: the road leakage of each speed-changing case, and the detection
//! while braking (x = position on the bridge).

use super::compute::{Crossings, Role};
use super::*;
use crate::common::position::position_panel;
use crate::common::studied::STUDIED;
use harness_core::processing::difference_curve;
use report::plot::{Mark, Series as PlotSeries};

/// Case `c`'s road leakage: per studied indicator, the filtered difference of the leakage
/// pair (track +0.2 m minus centre track) for each shift mode.
pub(super) fn leakage(
    crossings: &Crossings,
    c: usize,
    case: &Case,
    base: &Params,
    delay: usize,
) -> Figure {
    let profile = case.profile(base);
    let mut panels = Vec::new();
    for st in &STUDIED {
        let mut panel = position_panel(
            &format!(
                "{}: filtered, track +{:.1} m minus centre track, healthy, no noise",
                st.name,
                LEAKAGE_TRACK_OFFSET as f64 * base.carpet_spacing
            ),
            "indicator difference (um)",
            1e6,
            base,
        );
        for (m, &mode) in MODES.iter().enumerate() {
            let (a, b) = (
                &crossings.get(c, Role::Leakage(0), st)[m],
                &crossings.get(c, Role::Leakage(1), st)[m],
            );
            let curve = difference_curve(b, a, st.indicator, delay);
            panel.series.push(PlotSeries {
                name: mode_name(mode).into(),
                points: curve.x.into_iter().zip(curve.value).collect(),
                mark: Mark::Line,
            });
        }
        panels.push(panel);
    }
    let stem = case.name.split_whitespace().next().unwrap_or("case");
    Figure {
        stem: format!("fig_speed_{stem}_leakage"),
        title: format!(
            "Road leakage, {} over the bridge ({:+.2} m/s^2): distance-indexed vs fixed {:.0} m/s \
             frame shift",
            case.name,
            profile.acceleration(),
            case.start_speed
        ),
        panels,
    }
}

/// Detection while braking: run 0's (10 % - healthy) and (healthy 1 - healthy 0) curves, a
/// panel per indicator and shift mode, each on its own scale (the fixed frame shift's are
/// hundreds of times the distance-indexed shift's).
pub(super) fn braking_detection(
    crossings: &Crossings,
    base: &Params,
    runs: usize,
    delay: usize,
) -> Figure {
    let mut panels = Vec::new();
    for st in &STUDIED {
        for (m, &mode) in MODES.iter().enumerate() {
            let mut panel = position_panel(
                &format!(
                    "{}, {}, {}: run 0, SNR {SNR_DB} dB, drawn tracks",
                    st.name,
                    mode_name(mode),
                    CASES[0].name
                ),
                "filtered difference (um)",
                1e6,
                base,
            );
            let h = &crossings.get(0, Role::Healthy(0), st)[m];
            for (what, other) in [
                ("10 % - healthy", &crossings.get(0, Role::Damaged(0), st)[m]),
                (
                    "healthy run 1 - healthy",
                    &crossings.get(0, Role::Healthy(1 % runs), st)[m],
                ),
            ] {
                let curve = difference_curve(other, h, st.indicator, delay);
                panel.series.push(PlotSeries {
                    name: what.to_owned(),
                    points: curve.x.into_iter().zip(curve.value).collect(),
                    mark: Mark::Line,
                });
            }
            panels.push(panel);
        }
    }
    Figure {
        stem: "fig_speed_braking_detection".into(),
        title: format!(
            "{:.0} % damage while braking 20 -> 14 m/s: distance-indexed vs fixed frame shift",
            DAMAGE * 100.0
        ),
        panels,
    }
}
