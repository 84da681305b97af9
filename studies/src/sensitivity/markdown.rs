//! The report section: tables and the reading of them.

use super::*;

pub(super) const KURTOSIS_KEY: &str = "kurtosis";

/// The report section: the seed spread, the sensitivity table and a paragraph reading them.
/// `study_runs` and `study_blocks` are the paper study's (its Table 2): the text says the
/// first seed's column equals it only when the runs and the noise are the same.
pub fn markdown(s: &Sensitivity, study_runs: usize, study_blocks: &[NoiseBlock]) -> String {
    let mut out = String::new();
    let runs = s.settings.runs;
    let _ = writeln!(out, "## How firm is Table 2: seed spread\n");
    let same_noise = s
        .settings
        .spread_blocks
        .iter()
        .all(|b| study_blocks.contains(b));
    let first = if runs == study_runs && same_noise {
        "the first is this study's, so its column equals this study's Table 2 at that noise"
            .to_owned()
    } else if runs == study_runs {
        format!(
            "the first is this study's seed, but at the paper's noise ({}), not all of this \
             study's ({}): only a noise both have gives this study's Table 2",
            labels(&s.settings.spread_blocks),
            labels(study_blocks)
        )
    } else {
        format!(
            "the first is this study's seed, but with {runs} runs per level where this study's \
             Table 2 has {study_runs}: its column is not this study's Table 2"
        )
    };
    let _ = writeln!(
        out,
        "Table 2's {runs}-run normal-assumption probability of a failed diagnosis for {} study \
         seeds ({} to {}; each seed has its own carpet, tracks and noise; {first}). The paper's \
         values are the kurtosis'. *inside*: the paper's value lies within the seeds' [min, \
         max].\n",
        s.seeds.len(),
        s.seeds.first().copied().unwrap_or(s.seed),
        s.seeds.last().copied().unwrap_or(s.seed),
    );
    let _ = writeln!(
        out,
        "| noise | indicator | levels | paper | seed {} | min | median | max | seeds with P >= paper | inside |",
        s.seed
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    for r in &s.spread {
        let (lo, med, hi) = r.range();
        let (above, inside) = match (r.paper, r.paper_inside()) {
            (Some(p), Some(inside)) => (
                format!(
                    "{} of {}",
                    r.p.iter().filter(|&&v| v >= p).count(),
                    r.p.len()
                ),
                if inside { "yes" } else { "no" }.to_owned(),
            ),
            _ => ("-".into(), "-".into()),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.block.label,
            r.indicator,
            r.label,
            r.paper.map_or("-".into(), probability_5dp),
            probability_5dp(r.p[0]),
            probability_5dp(lo),
            probability_5dp(med),
            probability_5dp(hi),
            above,
            inside
        );
    }
    let _ = writeln!(out, "\nPer seed:\n");
    for block in &s.settings.spread_blocks {
        let rows: Vec<&SpreadRow> = s.spread.iter().filter(|r| r.block == *block).collect();
        let _ = writeln!(
            out,
            "| seed ({}) | {} |",
            block.label,
            rows.iter()
                .map(|r| format!("{} {}", r.indicator, r.label))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let _ = writeln!(out, "|---|{}", "---|".repeat(rows.len()));
        for (i, seed) in s.seeds.iter().enumerate() {
            let cells: Vec<String> = rows.iter().map(|r| probability_5dp(r.p[i])).collect();
            let _ = writeln!(out, "| {seed} | {} |", cells.join(" | "));
        }
        let _ = writeln!(out);
    }

    let _ = writeln!(out, "## How firm is Table 2: what the paper leaves open\n");
    let _ = writeln!(
        out,
        "The same {runs} runs per level (seed {}, {}), compared in {} ways. Reference: (a) each \
         run's own noisy healthy crossing (this study's method); (b) one noiseless healthy \
         crossing on the carpet's centre track; (c) one noisy healthy crossing (not one of the \
         {runs} runs) shared by all runs. RMS window: (i) the indicator's reference point on \
         the bridge, 0 to {} m (this study's); (ii) while an axle is on the bridge, front axle \
         entering to rear axle leaving ({} m of travel); (iii) the whole record (the {} m \
         approach included). Filter: (1) firmware-core's causal fixed-point Butterworth, each \
         sample placed {} frames earlier (this study's); (2) zero-phase: the same firmware-core \
         fixed-point cascade and table run forward over the raw indicator and then backward \
         over its output (odd extension of {} samples at each end; squared magnitude, -6 dB at \
         20 Hz), placed at its own frame. Floor: mean healthy RMS (run r against run r + 1 for \
         (a), against the reference for (b), (c)); 10 % / floor: mean 10 % RMS over the floor. \
         P: Table 2's normal-assumption probability over the {runs} runs (with a shared \
         reference, (b) and (c), the runs' RMS values share a crossing and are no longer \
         independent draws).\n",
        s.seed,
        s.settings.block.label,
        REFERENCES.len() * WINDOWS.len() * FILTER_PHASES.len(),
        s.params.span,
        s.params.span + s.params.axle_spacing,
        s.params.approach_length,
        s.delay,
        ZERO_PHASE_PAD,
    );
    for st in &STUDIED {
        let _ = writeln!(out, "### {}\n", st.title);
        let labels: Vec<String> = (1..LEVELS.len() - 1)
            .map(|lower| {
                let label = pair_label(lower);
                match paper_value(st, &label) {
                    Some(p) => format!("P {label} (paper {})", probability_5dp(p)),
                    None => format!("P {label}"),
                }
            })
            .collect();
        let _ = writeln!(
            out,
            "| reference | window | filter | floor (um) | 10 % (um) | 10 % / floor | {} |",
            labels.join(" | ")
        );
        let _ = writeln!(
            out,
            "|---|---|---|---|---|---|{}",
            "---|".repeat(labels.len())
        );
        for c in s.cells.iter().filter(|c| c.indicator == st.key) {
            let ps: Vec<String> = c.p.iter().map(|&p| probability_5dp(p)).collect();
            let _ = writeln!(
                out,
                "| {} | {} | {} | {:.3} | {:.3} | {:.2} | {} |",
                c.reference.label(),
                c.window.label(),
                c.phase.label(),
                c.floor() * 1e6,
                c.rms[1].0 * 1e6,
                c.ratio_10(),
                ps.join(" | ")
            );
        }
        let _ = writeln!(out);
    }
    let _ = writeln!(out, "{}\n", reading(s));
    let _ = writeln!(
        out,
        "Data: [`seed_spread.csv`](seed_spread.csv), [`sensitivity.csv`](sensitivity.csv)."
    );
    out
}

/// The paragraph reading the two tables, from their numbers.
pub(super) fn reading(s: &Sensitivity) -> String {
    let mut t = String::new();
    for block in &s.settings.spread_blocks {
        let rows: Vec<&SpreadRow> = s
            .spread
            .iter()
            .filter(|r| r.block == *block && r.indicator == KURTOSIS_KEY && r.paper.is_some())
            .collect();
        let inside = rows
            .iter()
            .filter(|r| r.paper_inside() == Some(true))
            .count();
        if let Some(first) = rows.first() {
            let (lo, _, hi) = first.range();
            let _ = write!(
                t,
                "At {}, the kurtosis' {}-run P for {} ranges from {} to {} over {} seeds \
                 (paper {}); {} of the paper's {} values lie inside the seeds' range. ",
                block.label,
                s.settings.runs,
                first.label,
                probability_5dp(lo),
                probability_5dp(hi),
                first.p.len(),
                probability_5dp(first.paper.unwrap_or(f64::NAN)),
                inside,
                rows.len()
            );
        }
        let curvature_max = s
            .spread
            .iter()
            .filter(|r| r.block == *block && r.indicator != KURTOSIS_KEY)
            .flat_map(|r| r.p.iter().copied())
            .fold(0.0, f64::max);
        let _ = write!(
            t,
            "The curvature without pitch's largest P over all seeds and pairs at {} is {}. ",
            block.label,
            probability_5dp(curvature_max)
        );
    }
    let cells: Vec<&Cell> = s
        .cells
        .iter()
        .filter(|c| c.indicator == KURTOSIS_KEY)
        .collect();
    let extreme = |max: bool| {
        cells
            .iter()
            .copied()
            .reduce(|a, b| if (b.p[0] > a.p[0]) == max { b } else { a })
    };
    let name = |c: &Cell| {
        format!(
            "{}, {}, {}",
            c.reference.label(),
            c.window.label(),
            c.phase.label()
        )
    };
    let today = s.cell(
        KURTOSIS_KEY,
        Reference::PerRun,
        Window::Bridge,
        FilterPhase::Causal,
    );
    if let (Some(lo), Some(hi), Some(today)) = (extreme(false), extreme(true), today) {
        let _ = write!(
            t,
            "Over the {} comparisons of the same crossings at {}, the kurtosis' 10-20 % P goes \
             from {} ({}) to {} ({}); this study's method gives {}. ",
            cells.len(),
            s.settings.block.label,
            probability_5dp(lo.p[0]),
            name(lo),
            probability_5dp(hi.p[0]),
            name(hi),
            probability_5dp(today.p[0])
        );
    }
    let of = |r, w, p, f: fn(&Cell) -> f64| s.cell(KURTOSIS_KEY, r, w, p).map_or(f64::NAN, f);
    let today_floor = of(
        Reference::PerRun,
        Window::Bridge,
        FilterPhase::Causal,
        Cell::floor,
    );
    let _ = write!(
        t,
        "Against a noiseless reference the kurtosis' noise floor is {:.2} times the per-run \
         one (bridge window, causal), against a shared noisy one {:.2} times; the 10 % / floor \
         ratio (per-run reference, causal) is {:.2} on the bridge, {:.2} while an axle is on \
         it and {:.2} over the whole record, and {:.2} on the bridge with the zero-phase filter.",
        of(
            Reference::Noiseless,
            Window::Bridge,
            FilterPhase::Causal,
            Cell::floor
        ) / today_floor,
        of(
            Reference::Shared,
            Window::Bridge,
            FilterPhase::Causal,
            Cell::floor
        ) / today_floor,
        of(
            Reference::PerRun,
            Window::Bridge,
            FilterPhase::Causal,
            Cell::ratio_10
        ),
        of(
            Reference::PerRun,
            Window::VehicleOn,
            FilterPhase::Causal,
            Cell::ratio_10
        ),
        of(
            Reference::PerRun,
            Window::Record,
            FilterPhase::Causal,
            Cell::ratio_10
        ),
        of(
            Reference::PerRun,
            Window::Bridge,
            FilterPhase::ZeroPhase,
            Cell::ratio_10
        ),
    );
    t
}

/// "5 um, 75 dB".
fn labels(blocks: &[NoiseBlock]) -> String {
    blocks
        .iter()
        .map(|b| b.label.clone())
        .collect::<Vec<_>>()
        .join(", ")
}
