//! detectability.md: the tables, figure links and the method in words.

use super::*;

pub(super) fn fmt_min(v: Option<f64>, top: f64) -> String {
    match v {
        Some(d) => format!("{} %", percent_trimmed(d, 1)),
        None => format!("> {} %", percent_trimmed(top, 1)),
    }
}

/// The detectability section as markdown (tables, figure links, method); figure and CSV
/// links are `link_prefix` + file name (e.g. `"detectability/"` when the files are in that
/// subdirectory of the report's, `""` next to it). Headings start at `###`.
pub fn markdown_section(o: &Outcome, link_prefix: &str) -> String {
    let s = &o.settings;
    let top = *s.damage.last().unwrap_or(&f64::NAN);
    let mut m = String::new();
    let link = |name: &str| format!("{link_prefix}{name}");
    let _ = writeln!(
        m,
        "Probability of a failed diagnosis and minimum detectable damage for the curvature \
         without pitch (3-sensor TSD, A, B, C at +2, 0, -2 m) and the kurtosis (5-sensor TSD, \
         A .. E at +2 .. -2 m; the 3-sensor TSD is its A, C, E, so one crossing serves both). \
         Damage {} %; noise sigma {} um on every sensor reading (absolute, `Noise::Std`); \
         speeds {} m/s; crack at {} m; {} runs per cell (= independent pairs per \
         probability).\n",
        s.damage
            .iter()
            .map(|&d| percent_trimmed(d, 1))
            .collect::<Vec<_>>()
            .join(", "),
        s.noise_std
            .iter()
            .map(|&n| um_shortest(n))
            .collect::<Vec<_>>()
            .join(", "),
        s.speeds
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        s.crack_positions[0],
        s.runs
    );
    let _ = writeln!(
        m,
        "Other crack positions ({} m) and the spreads of Young's modulus between crossings \
         (sigma_E {} %) are run at {} m/s only, for every noise; the E spreads with the crack \
         at {} m.\n",
        s.crack_positions[1..]
            .iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        s.youngs_sigma
            .iter()
            .map(|&v| percent_trimmed(v, 1))
            .collect::<Vec<_>>()
            .join(", "),
        s.side_speed,
        s.crack_positions[0]
    );
    let _ = writeln!(m, "**Method.** {}\n", METHOD);
    let _ = writeln!(m, "**Temperature.** {}\n", TEMPERATURE);
    // Minimum detectable damage, noise x speed.
    for (k, st) in STUDIED.iter().enumerate() {
        let _ = writeln!(
            m,
            "### Minimum detectable damage: {}\n\nGrid level (interpolated; confident = Wilson \
             upper bound <= {THRESHOLD}):\n",
            st.short_title
        );
        let _ = write!(m, "| speed \\ noise |");
        for &n in &s.noise_std {
            let _ = write!(m, " {} um |", um_shortest(n));
        }
        let _ = write!(m, "\n|---|");
        for _ in &s.noise_std {
            let _ = write!(m, "---|");
        }
        m.push('\n');
        for &v in &s.speeds {
            let _ = write!(m, "| {v} m/s |");
            for &n in &s.noise_std {
                let cell = map_cell(o, k, v, n);
                let _ = write!(
                    m,
                    " {} |",
                    cell.map_or("-".to_owned(), |r| format!(
                        "{} ({}; {})",
                        fmt_min(r.min.level, top),
                        r.min
                            .interpolated
                            .map_or("-".to_owned(), |d| format!("{:.1}", d * 100.0)),
                        fmt_min(r.min.confident, top)
                    ))
                );
            }
            m.push('\n');
        }
        m.push('\n');
    }
    let _ = writeln!(
        m,
        "![min detectable map]({}) ![min detectable curves]({})\n",
        link("detectability_map.png"),
        link("detectability_curves.png")
    );
    if let Some(p) = signature_paragraph(o) {
        let _ = writeln!(
            m,
            "{}",
            p.replace(
                "](detectability_signature.png)",
                &format!("]({})", link("detectability_signature.png"))
            )
        );
        let _ = writeln!(
            m,
            "![signature against speed]({})\n",
            link("detectability_signature.png")
        );
    }
    // Temperature and crack position.
    let _ = writeln!(
        m,
        "### Temperature and crack position ({} m/s)\n\nMinimum detectable damage (grid \
         level):\n",
        s.side_speed
    );
    let _ = write!(m, "| indicator | condition |");
    for &n in &s.noise_std {
        let _ = write!(m, " {} um |", um_shortest(n));
    }
    let _ = write!(m, "\n|---|---|");
    for _ in &s.noise_std {
        let _ = write!(m, "---|");
    }
    m.push('\n');
    let crack0 = s.crack_positions[0];
    for (k, st) in STUDIED.iter().enumerate() {
        let mut rowset: Vec<(String, CellFilter)> = Vec::new();
        let mut sigmas = s.youngs_sigma.clone();
        if !sigmas.contains(&0.0) {
            sigmas.insert(0, 0.0);
        }
        for sig in sigmas {
            rowset.push((
                format!("crack {crack0} m, sigma_E {} %", percent_trimmed(sig, 1)),
                Box::new(move |c: &Cell| {
                    c.condition.crack_position == crack0 && c.condition.youngs_sigma == sig
                }),
            ));
        }
        for &cp in &s.crack_positions[1..] {
            rowset.push((
                format!("crack {cp} m, sigma_E 0 %"),
                Box::new(move |c: &Cell| {
                    c.condition.crack_position == cp && c.condition.youngs_sigma == 0.0
                }),
            ));
        }
        for (label, pred) in rowset {
            let _ = write!(m, "| {} | {label} |", st.key);
            for &n in &s.noise_std {
                let r = o.results.iter().find(|r| {
                    r.studied == k
                        && r.cell.condition.speed == s.side_speed
                        && r.cell.noise_std() == n
                        && pred(&r.cell)
                });
                let _ = write!(
                    m,
                    " {} |",
                    r.map_or("-".to_owned(), |r| fmt_min(r.min.level, top))
                );
            }
            m.push('\n');
        }
    }
    let _ = writeln!(
        m,
        "\n![temperature]({}) ![crack position]({})\n",
        link("detectability_temperature.png"),
        link("detectability_crack_position.png")
    );
    // P(fail) tables at the side speed.
    for (k, st) in STUDIED.iter().enumerate() {
        let _ = writeln!(
            m,
            "### P(failed diagnosis), {} at {} m/s, crack {crack0} m\n\nHealthy vs damaged, \
             then adjacent levels (lower vs next); 0 failures: the Wilson upper bound.\n",
            st.short_title, s.side_speed
        );
        let _ = write!(m, "| noise | vs |");
        for &d in &s.damage {
            let _ = write!(m, " {} % |", percent_trimmed(d, 1));
        }
        let _ = write!(m, "\n|---|---|");
        for _ in &s.damage {
            let _ = write!(m, "---|");
        }
        m.push('\n');
        for &n in &s.noise_std {
            let Some(r) = map_cell(o, k, s.side_speed, n) else {
                continue;
            };
            let _ = write!(m, "| {} um | healthy |", um_shortest(n));
            for f in &r.vs_healthy {
                let _ = write!(m, " {} |", proportion_with_interval(f.failures, f.p, f.ci));
            }
            let _ = write!(m, "\n| {} um | next |", um_shortest(n));
            for f in &r.adjacent {
                let _ = write!(m, " {} |", proportion_with_interval(f.failures, f.p, f.ci));
            }
            m.push_str(" |\n");
        }
        m.push('\n');
    }
    let _ = writeln!(
        m,
        "![P(fail)]({})\n\nData: [`min_detectable.csv`]({}), [`detectability.csv`]({}) (every \
         cell and level: failures, pairs, Wilson bounds, median RMS), [`campaign.csv`]({}) \
         (every crossing, the `tsd campaign` format), and the CSV behind each figure.",
        link("detectability_pfail.png"),
        link("min_detectable.csv"),
        link("detectability.csv"),
        link("campaign.csv")
    );
    m
}

/// How the probabilities and the minimum are obtained (report text).
pub(super) const METHOD: &str =
    "Each run of a cell is a healthy reference crossing, a second healthy \
crossing (the noise floor) and one crossing per damage level, each on a carpet track drawn \
for it and with its own noise; each is compared with the reference as in Fig. 12 / 15 (RMS \
over the bridge of the difference of the Butterworth-filtered indicators). A *healthy vs \
damaged* diagnosis fails when the noise-floor RMS of run r is at least the damaged RMS of run \
r + 1; an *adjacent levels* diagnosis when the lower level's RMS of run r is at least the next \
level's of run r + 1 (pairs of different runs: independent values, as `tsd paper`'s Monte \
Carlo). Probabilities are failures / pairs with a 95 % Wilson interval. The minimum detectable \
damage is the smallest damage level from which on every level has P(fail vs healthy) <= 0.05 \
(a grid level, not interpolated; \"confident\": the Wilson upper bound <= 0.05; the \
interpolated value is linear in P between the last failing and the first passing level, from \
P = 0.5 at zero damage). All cells use the same seeds per run and level (common random \
numbers), so differences between cells are differences of condition.";

/// The temperature model (report text; the module docs say the same).
pub(super) const TEMPERATURE: &str =
    "Temperature enters through Young's modulus only: every crossing \
(reference, noise floor, each damaged crossing) gets E = E0 (1 + sigma_E z) with z standard \
normal drawn from its own seed, independently between crossings; mass, geometry, crack and \
damping ratio stay fixed. Warmer means softer: concrete's modulus falls by about 0.3 % per \
kelvin (CEB-FIP Model Code 1990: E(T) = E(20 °C) (1.06 - 0.003 T/°C), 0 to 80 °C), so \
sigma_E = 1 % is about 3 K between crossings; f ~ sqrt(E), so sigma_f is about sigma_E / 2. \
Magnitude: Peeters & De Roeck (2001, Earthquake Engng Struct. Dyn. 30:149-171, one year of \
the Z24 bridge) report natural frequencies changing by several per cent over a year with \
temperature; sigma_E = 3 % (sigma_f about 1.5 %) is that seasonal spread, 0.5-1 % crossings a \
few kelvin apart.";

/// The whole detectability.md.
pub fn report(o: &Outcome) -> String {
    let mut m =
        String::from("# Detectability: how small a crack, how much noise, how fast, how warm\n\n");
    if let Some(t) = o.simulated_s {
        let g = o.settings.grid();
        let distinct = o.distinct_simulated.map_or(String::new(), |n| {
            format!("{n} distinct noiseless crossings simulated by the engine, ")
        });
        let _ = writeln!(
            m,
            "{} crossings processed ({} cells x 2 layouts from one crossing each, {} runs, {} \
             crossings per run: {}each crossing's noise added by the model's noise code and \
             its frames run through firmware-core) in {:.0} s; engine: {}; seed {}.\n",
            g.groups() / 2 * g.crossings_per_group(),
            o.settings.cells().len(),
            o.settings.runs,
            g.crossings_per_group(),
            distinct,
            t,
            o.engine,
            o.settings.seed
        );
    }
    m.push_str(&markdown_section(o, ""));
    m
}
