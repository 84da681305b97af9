//! The figures: heat map, curves, P(fail) against damage, E spread, crack position.

use super::*;

/// One plotted series' points, (x, y).
pub(super) type Points = Vec<(f64, f64)>;

/// Which cells one row of a table summarises.
pub(super) type CellFilter = Box<dyn Fn(&Cell) -> bool>;

pub(super) fn find(o: &Outcome, k: usize, pred: impl Fn(&Cell) -> bool) -> Vec<&CellResult> {
    o.results
        .iter()
        .filter(|r| r.studied == k && pred(&r.cell))
        .collect()
}

pub(super) fn map_cell(o: &Outcome, k: usize, speed: f64, noise: f64) -> Option<&CellResult> {
    o.results.iter().find(|r| {
        r.studied == k
            && r.cell.block == Block::Map
            && r.cell.condition.speed == speed
            && r.cell.noise_std() == noise
    })
}

/// Min detectable (interpolated) against noise, one series per `label(cell)` of the cells
/// `pred` selects.
pub(super) fn min_vs_noise_panel(
    o: &Outcome,
    k: usize,
    title: &str,
    pred: impl Fn(&Cell) -> bool,
    key: impl Fn(&Cell) -> (f64, String),
) -> Panel {
    let mut panel = Panel::new(
        title,
        "noise standard deviation (um)",
        "minimum detectable damage, interpolated (%)",
        100.0,
    );
    panel.x_scale = 1e6;
    panel.x_log = true;
    // Labelled at the grid's noise values.
    panel.x_ticks = Some(o.settings.noise_std.clone());
    let top = o.settings.damage.last().copied().unwrap_or(f64::NAN);
    // (key value, series name, detected points, not detected: noise values)
    let mut groups: Vec<(f64, String, Points, Vec<f64>)> = Vec::new();
    for r in find(o, k, pred) {
        let (kv, name) = key(&r.cell);
        let entry = match groups.iter_mut().position(|g| g.0 == kv) {
            Some(i) => &mut groups[i],
            None => {
                groups.push((kv, name, Vec::new(), Vec::new()));
                groups.last_mut().expect("just pushed")
            }
        };
        match r.min.interpolated {
            Some(d) => entry.2.push((r.cell.noise_std(), d)),
            None => entry.3.push(r.cell.noise_std()),
        }
    }
    groups.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut missing = Vec::new();
    for (i, (_, name, points, not_detected)) in groups.into_iter().enumerate() {
        panel.series.push(Series {
            name: name.clone(),
            points,
            mark: Mark::Line,
        });
        panel.colours.push(i);
        if !not_detected.is_empty() {
            missing.push((i, name.clone(), not_detected));
        }
    }
    // A cell not detected is a cross at the top level in its line's colour, not a line that
    // just ends.
    for (i, name, noise) in missing {
        panel.series.push(Series {
            name: format!("{name}: not detected up to {} %", percent_trimmed(top, 1)),
            points: noise.into_iter().map(|n| (n, top)).collect(),
            mark: Mark::Crosses,
        });
        panel.colours.push(i);
    }
    panel
}

/// The figures: heat map, curves, P(fail) against damage, E spread, crack position.
pub fn figures(o: &Outcome) -> Vec<Figure> {
    let s = &o.settings;
    let top = s.damage.last().copied().unwrap_or(f64::NAN);
    let heat = STUDIED
        .iter()
        .enumerate()
        .map(|(k, st)| {
            let values = s
                .speeds
                .iter()
                .map(|&v| {
                    s.noise_std
                        .iter()
                        .map(|&n| {
                            map_cell(o, k, v, n)
                                .and_then(|r| r.min.level)
                                .unwrap_or(f64::NAN)
                        })
                        .collect()
                })
                .collect();
            let mut h = HeatMap::new(
                GridAxis::Categories(s.noise_std.iter().map(|&n| um_shortest(n)).collect()),
                GridAxis::Categories(s.speeds.iter().map(|v| format!("{v}")).collect()),
                values,
                "minimum detectable damage (%)",
            );
            h.value_scale = 100.0;
            h.value_range = Some((0.0, top));
            h.cell_text = true;
            h.nan_label = format!("not detected up to {} %", percent_trimmed(top, 1));
            Panel::heat(
                &format!(
                    "{}: smallest level with P(fail vs healthy) <= {THRESHOLD}, crack {} m",
                    st.short_title, s.crack_positions[0]
                ),
                "noise standard deviation (um)",
                "speed (m/s)",
                h,
            )
        })
        .collect();
    let curves = (0..STUDIED.len())
        .map(|k| {
            min_vs_noise_panel(
                o,
                k,
                &format!("{}; one line per speed", STUDIED[k].short_title),
                |c| c.block == Block::Map,
                |c| (c.condition.speed, format!("{} m/s", c.condition.speed)),
            )
        })
        .collect();
    let pfail = (0..STUDIED.len())
        .map(|k| {
            let mut panel = Panel::new(
                &format!(
                    "{} at {} m/s; one line per noise sigma",
                    STUDIED[k].short_title, s.side_speed
                ),
                "damage (%)",
                "P(fail vs healthy)",
                1.0,
            );
            panel.x_scale = 100.0;
            for r in find(o, k, |c| {
                c.block == Block::Map && c.condition.speed == s.side_speed
            }) {
                panel.series.push(Series {
                    name: format!("{} um", um_shortest(r.cell.noise_std())),
                    points: s
                        .damage
                        .iter()
                        .zip(&r.vs_healthy)
                        .map(|(&d, f)| (d, f.p))
                        .collect(),
                    mark: Mark::Line,
                });
            }
            panel.series.push(Series {
                name: format!("threshold {THRESHOLD}"),
                points: vec![(s.damage[0], THRESHOLD), (top, THRESHOLD)],
                mark: Mark::Dashed,
            });
            panel
        })
        .collect();
    let crack0 = s.crack_positions[0];
    let youngs = (0..STUDIED.len())
        .map(|k| {
            min_vs_noise_panel(
                o,
                k,
                &format!(
                    "{} at {} m/s, crack {crack0} m; one line per E spread",
                    STUDIED[k].short_title, s.side_speed
                ),
                |c| c.condition.speed == s.side_speed && c.condition.crack_position == crack0,
                |c| {
                    (
                        c.condition.youngs_sigma,
                        format!("sigma_E {} %", percent_trimmed(c.condition.youngs_sigma, 1)),
                    )
                },
            )
        })
        .collect();
    let cracks = (0..STUDIED.len())
        .map(|k| {
            min_vs_noise_panel(
                o,
                k,
                &format!(
                    "{} at {} m/s; one line per crack position",
                    STUDIED[k].short_title, s.side_speed
                ),
                |c| c.condition.speed == s.side_speed && c.condition.youngs_sigma == 0.0,
                |c| {
                    (
                        c.condition.crack_position,
                        format!("crack {} m", c.condition.crack_position),
                    )
                },
            )
        })
        .collect();
    let figure = |stem: &str, title: String, panels| Figure {
        stem: stem.into(),
        title,
        panels,
    };
    vec![
        figure(
            "detectability_map",
            format!(
                "Minimum detectable damage (grid level), noise x speed, {} runs per cell",
                s.runs
            ),
            heat,
        ),
        figure(
            "detectability_curves",
            "Minimum detectable damage against noise (interpolated at P = 0.05)".into(),
            curves,
        ),
        figure(
            "detectability_pfail",
            "Probability of a failed diagnosis, healthy vs damaged".into(),
            pfail,
        ),
        figure(
            "detectability_temperature",
            "Temperature as confounder: spread of Young's modulus between crossings".into(),
            youngs,
        ),
        figure(
            "detectability_crack_position",
            "Crack position".into(),
            cracks,
        ),
    ]
}

// ---- report --------------------------------------------------------------------------------
