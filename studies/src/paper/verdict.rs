//! The verdict of `report.md`: what the reproduction shows and where it stops, each claim
//! with the number behind it (the noise levels, the failure counts, the detection limits).

use super::outcome::{BlockOutcome, Outcome};
use super::readings::{failures_per_pair, locations, paper_noise_ratio, rows_of, span, worst};
use super::statistics::LocationRow;
use super::study::Study;
use crate::common::noise::{sigma_at, snr_for, PAPER_NOISE_STD_M};
use crate::common::studied::{CURVATURE, KURTOSIS, STUDIED};
use crate::detectability::{Block, LimitRow, Limits};
use harness_core::user_commands;
use report::fmt::{probability_5dp, um_trimmed};
use std::fmt::Write as _;

/// The sigma of a block on sensor A, m (eq. 13 on the model's reading for an SNR block).
fn block_sigma(o: &Outcome, b: &BlockOutcome) -> Option<f64> {
    match b.block.noise {
        fmu::model::Noise::SnrDb(db) => o.signal_readings.first().map(|r| sigma_at(r.std_m, db)),
        fmu::model::Noise::Std(v) => Some(v),
        fmu::model::Noise::None => None,
    }
}

/// Consecutive equal values merged: [("10", "5 %"), ("15", "5 %"), ("20", "10 %")] with unit
/// "m/s" reads "5 % at 10-15 m/s, 10 % at 20 m/s".
fn runs_of(items: &[(String, String)], unit: &str) -> String {
    let mut groups: Vec<(String, String, String)> = Vec::new();
    for (x, v) in items {
        match groups.last_mut() {
            Some(g) if &g.2 == v => g.1 = x.clone(),
            _ => groups.push((x.clone(), x.clone(), v.clone())),
        }
    }
    groups
        .iter()
        .map(|(a, b, v)| {
            if a == b {
                format!("{v} at {a} {unit}")
            } else {
                format!("{v} at {a}-{b} {unit}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The detection limits of a `tsd detectability` run, a bullet each: noise, speed, temperature.
fn limits_bullets(s: &mut String, l: &Limits, link: &str) {
    let map: Vec<&LimitRow> = l.rows.iter().filter(|r| r.block == Block::Map).collect();
    let side = l
        .rows
        .iter()
        .find(|r| r.block != Block::Map)
        .map(|r| r.condition.speed)
        .or_else(|| map.first().map(|r| r.condition.speed))
        .unwrap_or(f64::NAN);
    let low = map
        .iter()
        .map(|r| r.noise_std())
        .fold(f64::INFINITY, f64::min);
    let crack = map.first().map_or(f64::NAN, |r| r.condition.crack_position);
    let _ = writeln!(
        s,
        "- **Detection limits** ([detection-limit study]({link}), {} runs per cell, crack at \
         {crack} m): the minimum detectable damage is the smallest damage level from which on \
         a healthy and a damaged crossing are told apart with P(fail) <= 0.05.",
        l.runs
    );
    let per = |pick: &dyn Fn(&LimitRow) -> Option<String>, unit: &str| {
        STUDIED
            .iter()
            .map(|st| {
                let items: Vec<(String, String)> = l
                    .rows
                    .iter()
                    .filter(|r| r.indicator == st.key)
                    .filter_map(|r| pick(r).map(|x| (x, l.text(r.min_detectable))))
                    .collect();
                format!("{}: {}", st.word, runs_of(&items, unit))
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let _ = writeln!(
        s,
        "  - noise, at {side} m/s: {}.",
        per(
            &|r| (r.block == Block::Map && r.condition.speed == side)
                .then(|| um_trimmed(r.noise_std(), 2)),
            "um"
        )
    );
    let _ = writeln!(
        s,
        "  - speed, at {} um: {}.",
        um_trimmed(low, 2),
        per(
            &|r| (r.block == Block::Map && r.noise_std() == low)
                .then(|| format!("{}", r.condition.speed)),
            "m/s"
        )
    );
    let has_youngs = l.rows.iter().any(|r| r.block == Block::Youngs);
    if has_youngs {
        let _ = writeln!(
            s,
            "  - temperature (spread of Young's modulus between crossings, sigma_E; 1 % is \
             about 3 K), at {side} m/s and {} um: {}.",
            um_trimmed(low, 2),
            per(
                &|r| {
                    let at = r.condition.speed == side
                        && r.noise_std() == low
                        && r.condition.crack_position == crack;
                    let row = r.block == Block::Youngs || (r.block == Block::Map && at);
                    (at && row).then(|| format!("{}", r.condition.youngs_sigma * 100.0))
                },
                "% sigma_E"
            )
        );
    }
}

/// The first section: which indicator detects what at which noise, the two noise readings,
/// where the crack is found, and the detection limits of the detection-limit study.
pub(super) fn verdict(s: &mut String, study: &Study, o: &Outcome) {
    let k = &STUDIED[KURTOSIS];
    let c = &STUDIED[CURVATURE];
    let _ = writeln!(s, "## Verdict\n");
    if study.quick || study.runs != 15 || study.mc_runs != 1000 {
        let reduced = study.quick || study.runs < 15 || study.total_runs() < 1000;
        let _ = writeln!(
            s,
            "- **A {} run**: {} runs per level for Fig. 12 / 15 (the paper's 15) and {} \
             for the Monte Carlo (the study's 1000){}; its probabilities are not the paper \
             study's. `{}` without {} gives those.",
            if reduced { "reduced" } else { "changed" },
            study.runs,
            study.total_runs(),
            if study.quick {
                format!(
                    ", and a reduced seed spread, sensitivity and speed adjustment (`{}`)",
                    user_commands::QUICK
                )
            } else {
                String::new()
            },
            user_commands::RUN_STUDY,
            user_commands::PAPER_RUN_SIZE,
        );
    }
    let c_fail = o
        .blocks
        .iter()
        .flat_map(|b| rows_of(b, c.key))
        .map(|r| r.failures)
        .max()
        .unwrap_or(0);
    let c_worst = o.blocks.iter().map(|b| worst(b, c.key)).fold(0.0, f64::max);
    let pairs = o
        .blocks
        .iter()
        .flat_map(|b| rows_of(b, c.key))
        .map(|r| r.pairs)
        .max()
        .unwrap_or(0);
    let labels = o
        .blocks
        .iter()
        .map(|b| b.block.label.clone())
        .collect::<Vec<_>>()
        .join(" and ");
    let _ = writeln!(
        s,
        "- **Which indicator detects what.** The {} {} every 10 % damage step (10 to 50 %) at \
         {labels}: {} of {pairs} independent pairs per level pair failed, the normal-assumption \
         failure probability is at most {}; but it does not locate the crack (below). The {} \
         locates the crack; how often it confuses two levels depends on the noise (next \
         bullets).",
        c.title,
        if c_fail == 0 {
            "separates"
        } else {
            "mostly separates"
        },
        if c_fail == 0 {
            "none".to_owned()
        } else {
            format!("at most {c_fail}")
        },
        probability_5dp(c_worst),
        k.title,
    );
    let ratio = paper_noise_ratio(o);
    for b in &o.blocks {
        let sigma = block_sigma(o, b).map_or("-".into(), |m| um_trimmed(m, 2));
        let what = match b.block.noise {
            fmu::model::Noise::SnrDb(db) => format!(
                "sigma = {sigma} um on sensor A here: eq. 13 at {db} dB scales the noise \
                 with this model's signal, std(D) = {:.2} mm",
                o.signal_readings
                    .first()
                    .map_or(f64::NAN, |r| r.std_m * 1e3),
            ),
            fmu::model::Noise::Std(v) if v == PAPER_NOISE_STD_M => match ratio {
                Some((_, r)) => format!(
                    "{r:.1}x the 75 dB sigma; SNR {:.1} dB on this model's signal",
                    o.signal_readings
                        .first()
                        .map_or(f64::NAN, |x| snr_for(x.std_m, v))
                ),
                None => "the paper's 5 um".into(),
            },
            _ => format!("sigma = {sigma} um on every reading"),
        };
        let _ = writeln!(
            s,
            "- **{}** ({what}): the kurtosis fails {}, at most {} under the normal assumption \
             over {} runs (the paper's Table 2: 0.00289 to 0.0668); the curvature {}.",
            b.block.title,
            failures_per_pair(b, k.key),
            probability_5dp(worst(b, k.key)),
            study.runs,
            if rows_of(b, c.key).all(|r| r.failures == 0) {
                format!("fails none (at most {})", probability_5dp(worst(b, c.key)))
            } else {
                format!("fails {}", failures_per_pair(b, c.key))
            },
        );
    }
    // Location.
    let mut parts = Vec::new();
    for i in [KURTOSIS, CURVATURE] {
        let key = STUDIED[i].key;
        let qs = locations(o, "quasi-static", key);
        let (lo, hi) = span(&qs, |r| r.mean_curve_peak);
        let mc: Vec<&LocationRow> = o
            .blocks
            .iter()
            .flat_map(|b| locations(o, &b.block.label, key))
            .collect();
        let (mlo, mhi) = span(&mc, |r| r.median_peak_mc);
        parts.push(format!(
            "the {} difference peaks at {mlo:.2} to {mhi:.2} m (median over the Monte Carlo \
             runs, 10-50 %, both noise blocks; the quasi-static control: {lo:.2} to {hi:.2} m)",
            STUDIED[i].word
        ));
    }
    let _ = writeln!(
        s,
        "- **Where.** The crack is at {} m: {}. The curvature's late peak is built into eq. 11 \
         without pitch (*Damage location*).",
        study.base_params().crack_position,
        parts.join("; ")
    );
    match &o.limits {
        Some(l) => {
            let link = match &study.detectability {
                Some(d) if d.file_name().is_some_and(|n| n == "detectability") => {
                    "detectability/detectability.md".to_owned()
                }
                Some(d) => d.join("detectability.md").display().to_string(),
                None => "detectability/detectability.md".to_owned(),
            };
            limits_bullets(s, l, &link);
        }
        None => {
            let _ = writeln!(
                s,
                "- **Detection limits** (speed, noise, temperature): not part of this run; \
                 `{}` computes them and `{}` cites them here (`cargo xtask paper` runs both).",
                user_commands::RUN_DETECTABILITY,
                user_commands::PAPER_CITING_DETECTABILITY
            );
        }
    }
    let _ = writeln!(s);
}
