//! The study's figures (Fig. 3–5, 7, 8, 10–12, 14, 15, the location and control figures),
//! every one against position on the bridge unless it is per run or per level.

use crate::common::levels::{level_name, LEVELS};
use crate::common::matrix::Matrix;
use crate::common::position::{position_panel, search_window, WINDOW};
use firmware_core::Indicator;
use harness_core::processing::{self, Stage, Trace};
use report::plot::{Figure, Mark, Panel, Series as PlotSeries};
use report::stats;

/// The sensor names, front first.
pub const SENSOR_NAMES: [&str; 5] = ["A", "B", "C", "D", "E"];

fn windowed(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    points
        .filter(|(x, _)| (WINDOW.0..=WINDOW.1).contains(x))
        .collect()
}

/// Every point whose x is at least `dx` past the last one kept (the first is kept): a record
/// far denser than its plot thinned to what is drawn.
pub fn thinned(points: Vec<(f64, f64)>, dx: f64) -> Vec<(f64, f64)> {
    let mut last = f64::NEG_INFINITY;
    points
        .into_iter()
        .filter(|&(x, _)| {
            let keep = x - last >= dx;
            if keep {
                last = x;
            }
            keep
        })
        .collect()
}

/// Position of sensor `j` at sample `k` (the model's CG position and layout offsets).
fn sensor_x(t: &Trace, j: usize, k: usize) -> f64 {
    t.params.cg_position(t.x_front[k]) + t.params.sensors.offsets()[j]
}

/// Position of the CG at sample `k`.
fn cg_x(t: &Trace, k: usize) -> f64 {
    t.params.cg_position(t.x_front[k])
}

/// One panel per sensor, one line per damage level, `value(trace, sensor, sample)`.
pub fn per_sensor_figure(
    stem: &str,
    title: &str,
    y_label: &str,
    y_scale: f64,
    clean: &[Trace],
    value: fn(&Trace, usize, usize) -> f64,
) -> Figure {
    let n = clean[0].params.sensors.count();
    let panels = (0..n)
        .map(|j| {
            let mut panel = position_panel(
                &format!(
                    "sensor {} (offset {:+} m)",
                    SENSOR_NAMES[j],
                    clean[0].params.sensors.offsets()[j]
                ),
                y_label,
                y_scale,
                &clean[0].params,
            );
            for t in clean {
                panel.series.push(PlotSeries {
                    name: level_name(t.params.damage),
                    points: windowed(
                        (0..t.x_front.len()).map(|k| (sensor_x(t, j, k), value(t, j, k))),
                    ),
                    mark: Mark::Line,
                });
            }
            panel
        })
        .collect();
    Figure {
        stem: stem.into(),
        title: title.into(),
        panels,
    }
}

/// Fig. 4 as the paper draws it: the body's bounce and pitch (one motion, "identical for all
/// three sensors"), then the part of each sensor's reading they make, bounce + e * pitch
/// (healthy crossing), which is not identical: it differs by the lever arm e.
pub fn bounce_pitch_figure(clean: &[Trace]) -> Figure {
    let p = &clean[0].params;
    let mut bounce = position_panel(
        "body bounce (up-positive), against the CG position",
        "bounce (mm)",
        1e3,
        p,
    );
    let mut pitch = position_panel(
        "body pitch (nose-up positive), against the CG position",
        "pitch (mrad)",
        1e3,
        p,
    );
    for t in clean {
        let n = t.x_front.len();
        bounce.series.push(PlotSeries {
            name: level_name(t.params.damage),
            points: windowed((0..n).map(|k| (cg_x(t, k), t.outputs[k].bounce))),
            mark: Mark::Line,
        });
        pitch.series.push(PlotSeries {
            name: level_name(t.params.damage),
            points: windowed((0..n).map(|k| (cg_x(t, k), t.outputs[k].pitch))),
            mark: Mark::Line,
        });
    }
    let healthy = &clean[0];
    let mut read = position_panel(
        "what each sensor reads of them, bounce + e * pitch (healthy), against the CG position",
        "bounce + e * pitch (mm)",
        1e3,
        p,
    );
    for (j, &e) in healthy.params.sensors.offsets().iter().enumerate() {
        read.series.push(PlotSeries {
            name: format!("sensor {} (e = {e:+} m)", SENSOR_NAMES[j]),
            // A point at offset e on the body moves up by bounce + e * pitch (model convention).
            points: windowed((0..healthy.x_front.len()).map(|k| {
                (
                    cg_x(healthy, k),
                    healthy.outputs[k].bounce + e * healthy.outputs[k].pitch,
                )
            })),
            mark: Mark::Line,
        });
    }
    Figure {
        stem: "fig04_bounce_pitch".into(),
        title: "Fig. 4: bounce and pitch of the body (six damage levels) and their part in each \
                reading"
            .into(),
        panels: vec![bounce, pitch, read],
    }
}

/// An indicator of each trace against position, raw or filtered.
pub fn indicator_figure(
    stem: &str,
    title: &str,
    traces: &[Trace],
    indicator: Indicator,
    stage: Stage,
    delay: usize,
) -> Figure {
    let mut panel = position_panel(
        match stage {
            Stage::Raw => "raw",
            Stage::Filtered => "Butterworth 9th order 20 Hz, group delay compensated",
        },
        "indicator (um)",
        1e6,
        &traces[0].params,
    );
    for t in traces {
        let s = t.series(indicator, stage, delay);
        panel.series.push(PlotSeries {
            name: level_name(t.params.damage),
            points: windowed(s.x.into_iter().zip(s.value)),
            mark: Mark::Line,
        });
    }
    Figure {
        stem: stem.into(),
        title: title.into(),
        panels: vec![panel],
    }
}

/// (damaged − healthy) of an indicator for each damaged trace of `traces` (the first is the
/// healthy one), sample by sample on their common time grid.
fn differences(
    traces: &[Trace],
    indicator: Indicator,
    stage: Stage,
    delay: usize,
) -> Vec<PlotSeries> {
    let healthy = traces[0].series(indicator, stage, delay);
    traces[1..]
        .iter()
        .map(|t| {
            let s = t.series(indicator, stage, delay);
            let mut points = Vec::new();
            let mut j = 0;
            for i in 0..s.x.len() {
                while j < healthy.index.len() && healthy.index[j] < s.index[i] {
                    j += 1;
                }
                if j < healthy.index.len() && healthy.index[j] == s.index[i] {
                    points.push((s.x[i], s.value[i] - healthy.value[j]));
                }
            }
            PlotSeries {
                name: level_name(t.params.damage),
                points: windowed(points.into_iter()),
                mark: Mark::Line,
            }
        })
        .collect()
}

/// RMS over the bridge of the raw indicator of a trace, m.
pub fn raw_rms_on_bridge(t: &Trace, indicator: Indicator) -> f64 {
    let s = t.series(indicator, Stage::Raw, 0);
    stats::rms(
        s.x.iter()
            .zip(&s.value)
            .filter(|(x, _)| (0.0..=t.params.span).contains(*x))
            .map(|(_, v)| *v),
    )
}

/// Fig. 7 both ways: on the same track without noise the curvature with pitch does change
/// with damage (top: damaged − healthy), but by a few per cent of a pitch-dominated signal;
/// on a random track per crossing the RMS of (damaged − healthy) is flat in damage (bottom).
pub fn curvature_contrast_figure(clean: &[Trace], with_pitch: &Matrix, runs: usize) -> Figure {
    let p = &clean[0].params;
    let mut same = position_panel(
        "same track, no noise: damaged - healthy, raw (eq. 11 with pitch)",
        "difference (um)",
        1e6,
        p,
    );
    same.series = differences(clean, Indicator::Curvature, Stage::Raw, 0);
    let mut random = Panel::new(
        &format!("random track per crossing: RMS of (damaged - healthy), filtered, mean +- sd of {runs} runs"),
        "damage level (%)",
        "RMS (um)",
        1e6,
    );
    random.x_scale = 100.0;
    let ms: Vec<(f64, f64)> = with_pitch
        .rms
        .iter()
        .map(|r| stats::mean_sd(&r[..runs]))
        .collect();
    for (name, f) in [("mean", 0.0), ("mean - sd", -1.0), ("mean + sd", 1.0)] {
        random.series.push(PlotSeries {
            name: name.into(),
            points: LEVELS
                .iter()
                .zip(&ms)
                .map(|(&d, &(m, s))| (d, m + f * s))
                .collect(),
            mark: if f == 0.0 { Mark::Points } else { Mark::Dashed },
        });
    }
    Figure {
        stem: "fig07_curvature_contrast".into(),
        title:
            "Fig. 7 contrast: the curvature with pitch, same track (top) and random tracks (bottom)"
                .into(),
        panels: vec![same, random],
    }
}

/// RMS of (damaged − healthy) per run and level (Fig. 12 / 15).
pub fn rms_figure(stem: &str, title: &str, m: &Matrix, runs: usize) -> Figure {
    let mut panel = Panel::new(
        &format!("{runs} runs per level; healthy: run r against run r + 1 (noise floor)"),
        "run",
        "RMS of (damaged - healthy) filtered indicator (um)",
        1e6,
    );
    for (level, row) in m.rms.iter().enumerate() {
        panel.series.push(PlotSeries {
            name: level_name(LEVELS[level]),
            points: (0..runs).map(|r| ((r + 1) as f64, row[r])).collect(),
            mark: Mark::Points,
        });
    }
    // The run axis ends at the data: runs 1 ..= runs, each labelled while that stays legible.
    panel.x_range = Some((0.5, runs as f64 + 0.5));
    if runs <= 30 {
        panel.x_ticks = Some((1..=runs).map(|r| r as f64).collect());
    }
    Figure {
        stem: stem.into(),
        title: title.into(),
        panels: vec![panel],
    }
}

/// The quasi-static control: (damaged − healthy) filtered indicator per level, one panel per
/// indicator; `traces[i]` holds the healthy trace first, then one per damaged level.
pub fn quasi_static_figure(panels: &[(&str, Indicator, &[Trace])], delay: usize) -> Figure {
    Figure {
        stem: "fig_location_quasi_static".into(),
        title: "Quasi-static control (smooth road, 0.5 m/s, no noise): damaged - healthy".into(),
        panels: panels
            .iter()
            .map(|(title, indicator, traces)| {
                let p = &traces[0].params;
                let mut panel = position_panel(title, "damaged - healthy, filtered (um)", 1e6, p);
                // The 0.5 m/s record has a sample every 0.5 mm: 1 cm is finer than a pixel.
                panel.series = differences(traces, *indicator, Stage::Filtered, delay)
                    .into_iter()
                    .map(|s| PlotSeries {
                        points: thinned(s.points, 0.01),
                        ..s
                    })
                    .collect();
                search_window(
                    &mut panel,
                    p,
                    processing::indicator_half_span(p.sensors, *indicator),
                );
                panel
            })
            .collect(),
    }
}
