//! Drawing a [`Figure`]'s panels, series and heat maps into an RGB buffer and writing it as PNG.

use super::fonts::{ensure_font, FONT_FAMILY};
use super::*;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

pub(super) fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(1e-300) {
        let pad = if hi == 0.0 { 1.0 } else { hi.abs() * 0.1 };
        return (lo - pad, hi + pad);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// A tick value with at most three decimals and no trailing zeros ("2", "0.25", "-100").
pub(super) fn tick_label(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// The largest font size up to `max` (down to 10) at which `text` fits `area`'s width.
fn fitting_font_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    text: &str,
    max: u32,
) -> u32 {
    let width = area.dim_in_pixel().0.saturating_sub(24);
    (10..=max)
        .rev()
        .find(|&size| {
            area.estimate_text_size(text, &(FONT_FAMILY, size).into_text_style(area))
                .is_ok_and(|(w, _)| w <= width)
        })
        .unwrap_or(10)
}

type DrawResult<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// A display coordinate of `v` (SI): scaled, and log10 of that on a log axis (None if not
/// drawable: non-finite, or not positive on a log axis).
pub(super) fn display(v: f64, scale: f64, log: bool) -> Option<f64> {
    let d = v * scale;
    let d = if log {
        if d > 0.0 {
            d.log10()
        } else {
            return None;
        }
    } else {
        d
    };
    d.is_finite().then_some(d)
}

/// A tick on a log axis at log10 value `v`: "0.01", "1", "100", "1e-6", "3.2e-7".
pub(super) fn log_tick_label(v: f64) -> String {
    let r = v.round();
    let value = 10f64.powf(v);
    if (v - r).abs() < 1e-9 {
        if (-3.0..=4.0).contains(&r) {
            tick_label(10f64.powi(r as i32))
        } else {
            format!("1e{}", r as i32)
        }
    } else if (1e-3..1e4).contains(&value) {
        format!("{:.2}", value)
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_owned()
    } else {
        format!("{value:.1e}")
    }
}

/// Number of tick labels for a log axis spanning `lo..hi` decades: one per decade.
pub(super) fn log_label_count(lo: f64, hi: f64) -> usize {
    ((hi.floor() - lo.ceil()) as usize + 1).clamp(2, 12)
}

/// Height (px) above a panel's plot area for the labels of its vertical lines.
const VLINE_LABEL_ROOM: u32 = 18;

/// Legend entries of a panel: the named series, then the bands.
fn legend_entries(panel: &Panel) -> Vec<(String, LegendSwatch)> {
    let mut e: Vec<(String, LegendSwatch)> = panel
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.name.is_empty())
        .map(|(i, s)| {
            (
                s.name.clone(),
                LegendSwatch::Series(s.mark, series_colour(panel, i)),
            )
        })
        .collect();
    e.extend(
        panel
            .bands
            .iter()
            .filter(|b| !b.label.is_empty())
            .map(|b| (b.label.clone(), LegendSwatch::Band)),
    );
    e
}

#[derive(Clone, Copy)]
enum LegendSwatch {
    Series(Mark, RGBColor),
    Band,
}

/// Colour of a band's shading.
const BAND_COLOUR: RGBColor = RGBColor(232, 232, 232);

fn series_colour(panel: &Panel, i: usize) -> RGBColor {
    COLOURS[panel.colours.get(i).copied().unwrap_or(i) % COLOURS.len()]
}

/// Font size of legend text.
const LEGEND_FONT: u32 = 14;

/// Width (px) of the legend column the figure's panels need (0: no legend), at most a third
/// of the figure's width (longer labels wrap).
pub(super) fn legend_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    fig: &Figure,
) -> u32 {
    let style = (FONT_FAMILY, LEGEND_FONT).into_text_style(area);
    let widest = fig
        .panels
        .iter()
        .flat_map(legend_entries)
        .map(|(name, _)| area.estimate_text_size(&name, &style).map_or(0, |(w, _)| w))
        .max();
    match widest {
        None => 0,
        Some(w) => (w + 44).min(area.dim_in_pixel().0 / 3),
    }
}

/// The legend, top-aligned in its column at `top` (px from the column's top).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    top: i32,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let entries = legend_entries(panel);
    if entries.is_empty() {
        return Ok(());
    }
    let (w, _) = area.dim_in_pixel();
    // Labels wider than the column wrap onto further lines.
    let lines: Vec<Vec<String>> = entries
        .iter()
        .map(|(name, _)| wrap(area, name, LEGEND_FONT, w.saturating_sub(44)))
        .collect();
    let line = 17;
    let gap = 4;
    let height: i32 = lines
        .iter()
        .map(|l| line * l.len().max(1) as i32 + gap)
        .sum::<i32>()
        + 8;
    area.draw(&Rectangle::new(
        [(4, top), (w as i32 - 4, top + height)],
        RGBColor(180, 180, 180).stroke_width(1),
    ))?;
    let mut y0 = top + 6;
    for ((_, swatch), text) in entries.iter().zip(&lines) {
        let y = y0 + 8;
        let (x0, x1) = (10, 30);
        match *swatch {
            LegendSwatch::Series(Mark::Line, c) => {
                area.draw(&PathElement::new([(x0, y), (x1, y)], c.stroke_width(2)))?
            }
            LegendSwatch::Series(Mark::Dashed, c) => {
                area.draw(&PathElement::new([(x0, y), (x0 + 7, y)], c.stroke_width(2)))?;
                area.draw(&PathElement::new(
                    [(x0 + 12, y), (x1, y)],
                    c.stroke_width(2),
                ))?
            }
            LegendSwatch::Series(Mark::Points, c) => {
                area.draw(&Circle::new((x0 + 10, y), 4, c.filled()))?
            }
            LegendSwatch::Series(Mark::Crosses, c) => {
                area.draw(&Cross::new((x0 + 10, y), 5, c.stroke_width(2)))?
            }
            LegendSwatch::Band => area.draw(&Rectangle::new(
                [(x0, y - 6), (x1, y + 6)],
                BAND_COLOUR.filled(),
            ))?,
        }
        for (i, t) in text.iter().enumerate() {
            area.draw(&Text::new(
                t.clone(),
                (36, y0 + line * i as i32),
                (FONT_FAMILY, LEGEND_FONT).into_font(),
            ))?;
        }
        y0 += line * text.len().max(1) as i32 + gap;
    }
    Ok(())
}

/// Draws `panel` into `area`, its legend into `legend` (a column on its right).
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    legend: Option<&DrawingArea<DB, plotters::coord::Shift>>,
    panel: &Panel,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    if let Some(h) = &panel.heat_map {
        draw_heat_map(area, panel, h)?;
        if let Some(l) = legend {
            draw_legend(l, panel, 40)?;
        }
        return Ok(());
    }
    let (xs_, ys_) = (panel.x_scale, panel.y_scale);
    let (xl, yl) = (panel.x_log, panel.y_log);
    let xs = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter_map(|p| display(p.0, xs_, xl)));
    let (x0, x1) = match panel.x_range {
        Some((lo, hi)) => (
            display(lo, xs_, xl).unwrap_or(0.0),
            display(hi, xs_, xl).unwrap_or(1.0),
        ),
        None => bounds(
            xs.chain(panel.vlines.iter().filter_map(|v| display(v.x, xs_, xl)))
                .chain(
                    panel
                        .x_ticks
                        .iter()
                        .flatten()
                        .filter_map(|&v| display(v, xs_, xl)),
                ),
        ),
    };
    let ys = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter_map(|p| display(p.1, ys_, yl)));
    let (y0, y1) = match panel.y_range {
        Some((lo, hi)) => (
            display(lo, ys_, yl).unwrap_or(0.0),
            display(hi, ys_, yl).unwrap_or(1.0),
        ),
        None => bounds(ys),
    };
    let caption_size = fitting_font_size(area, &panel.title, 20);
    let labelled = panel.vlines.iter().any(|v| !v.label.is_empty());
    // The caption, then (with labelled lines) room for their labels above the plot area.
    let body = area.titled(&panel.title, (FONT_FAMILY, caption_size))?;
    let mut chart = ChartBuilder::on(&body)
        .margin(12)
        .margin_top(if labelled { VLINE_LABEL_ROOM } else { 4 })
        .x_label_area_size(42)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let x_fmt = |v: &f64| {
        if xl {
            log_tick_label(*v)
        } else {
            tick_label(*v)
        }
    };
    let y_fmt = |v: &f64| {
        if yl {
            log_tick_label(*v)
        } else {
            tick_label(*v)
        }
    };
    let ticks: Option<Vec<f64>> = panel.x_ticks.as_ref().map(|t| {
        t.iter()
            .filter_map(|&v| display(v, xs_, xl))
            .filter(|v| (x0.min(x1)..=x0.max(x1)).contains(v))
            .collect()
    });
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style((FONT_FAMILY, 14))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .axis_desc_style((FONT_FAMILY, 16))
        .light_line_style(RGBColor(235, 235, 235));
    if ticks.is_some() {
        mesh.x_labels(0).disable_x_mesh();
    } else if xl {
        mesh.x_labels(log_label_count(x0, x1));
    }
    if yl {
        mesh.y_labels(log_label_count(y0, y1));
    }
    mesh.draw()?;
    let base = area.get_base_pixel();
    if let Some(ticks) = &ticks {
        for &t in ticks {
            chart.draw_series(std::iter::once(PathElement::new(
                [(t, y0), (t, y1)],
                RGBColor(215, 215, 215).stroke_width(1),
            )))?;
            let (px, py) = chart.backend_coord(&(t, y0.min(y1)));
            let (px, py) = (px - base.0, py - base.1);
            area.draw(&PathElement::new(
                [(px, py), (px, py + 5)],
                BLACK.stroke_width(1),
            ))?;
            let text = if xl {
                // The grid value itself, not a rounded power of ten.
                significant(10f64.powf(t))
            } else {
                tick_label(t)
            };
            area.draw(&Text::new(
                text,
                (px, py + 8),
                (FONT_FAMILY, 14).into_font().color(&BLACK).pos(
                    plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Top,
                    ),
                ),
            ))?;
        }
    }
    for b in &panel.bands {
        if let (Some(lo), Some(hi)) = (display(b.lo, xs_, xl), display(b.hi, xs_, xl)) {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(lo, y0), (hi, y1)],
                BAND_COLOUR.mix(0.6).filled(),
            )))?;
        }
    }
    for v in &panel.vlines {
        let Some(x) = display(v.x, xs_, xl) else {
            continue;
        };
        chart.draw_series(DashedLineSeries::new(
            [(x, y0), (x, y1)],
            8,
            5,
            RGBColor(90, 90, 90).stroke_width(1),
        ))?;
        if !v.label.is_empty() && (x0.min(x1)..=x0.max(x1)).contains(&x) {
            let (px, py) = chart.backend_coord(&(x, y0.max(y1)));
            area.draw(&Text::new(
                v.label.clone(),
                (px - base.0, py - base.1 - 3),
                (FONT_FAMILY, 13)
                    .into_font()
                    .color(&RGBColor(60, 60, 60))
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Bottom,
                    )),
            ))?;
        }
    }
    draw_series(&mut chart, panel)?;
    if let Some(l) = legend {
        let top = chart.backend_coord(&(x0, y0.max(y1))).1 - base.1;
        draw_legend(l, panel, top)?;
    }
    Ok(())
}

/// The panel's series in display coordinates (scaled; log10 on log axes).
fn draw_series<DB: DrawingBackend>(
    chart: &mut ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    panel: &Panel,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (xl, yl) = (
        panel.x_log && panel.heat_map.is_none(),
        panel.y_log && panel.heat_map.is_none(),
    );
    // Crosses of earlier series are drawn larger (and below the later ones), so crosses at one
    // point stay visible.
    let mut crosses = panel
        .series
        .iter()
        .filter(|s| s.mark == Mark::Crosses)
        .count();
    for (i, s) in panel.series.iter().enumerate() {
        let colour = series_colour(panel, i);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter_map(|&(x, y)| {
                Some((
                    display(x, panel.x_scale, xl)?,
                    display(y, panel.y_scale, yl)?,
                ))
            })
            .collect();
        match s.mark {
            Mark::Line => {
                chart.draw_series(LineSeries::new(pts, colour.stroke_width(2)))?;
            }
            Mark::Dashed => {
                chart.draw_series(DashedLineSeries::new(pts, 7, 5, colour.stroke_width(2)))?;
            }
            Mark::Points => {
                chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled())))?;
            }
            Mark::Crosses => {
                crosses -= 1;
                let size = 6 + 4 * crosses as u32;
                chart.draw_series(
                    pts.into_iter()
                        .map(|p| Cross::new(p, size, colour.stroke_width(2))),
                )?;
            }
        }
    }
    Ok(())
}

/// Width (px) of the colour bar's area on the right of a heat-map panel.
const COLOUR_BAR_WIDTH: u32 = 150;

fn draw_heat_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    h: &HeatMap,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    h.check()?;
    let caption_size = fitting_font_size(area, &panel.title, 20);
    let body = area.titled(&panel.title, (FONT_FAMILY, caption_size))?;
    let width = body.dim_in_pixel().0;
    let (main, bar) = body.split_horizontally(width.saturating_sub(COLOUR_BAR_WIDTH));
    let (nx, ny) = (h.x.len(), h.y.len());
    let x_lo = h.x.edges(0, panel.x_scale).0;
    let x_hi = h.x.edges(nx - 1, panel.x_scale).1;
    let y_lo = h.y.edges(0, panel.y_scale).0;
    let y_hi = h.y.edges(ny - 1, panel.y_scale).1;
    let mut chart = ChartBuilder::on(&main)
        .margin(12)
        .margin_top(4)
        .x_label_area_size(42)
        .y_label_area_size(78)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    let x_fmt = |v: &f64| h.x.tick(*v);
    let y_fmt = |v: &f64| h.y.tick(*v);
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style((FONT_FAMILY, 14))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .axis_desc_style((FONT_FAMILY, 16));
    if let GridAxis::Categories(c) = &h.x {
        mesh.x_labels(c.len() + 1);
    }
    if let GridAxis::Categories(c) = &h.y {
        mesh.y_labels(c.len() + 1);
    }
    mesh.draw()?;
    let (v0, v1) = h.display_range();
    let t = |v: f64| (v * h.value_scale - v0) / (v1 - v0);
    let mut has_nan = false;
    for (iy, row) in h.values.iter().enumerate() {
        let (ya, yb) = h.y.edges(iy, panel.y_scale);
        for (ix, &v) in row.iter().enumerate() {
            let (xa, xb) = h.x.edges(ix, panel.x_scale);
            let colour = if v.is_finite() {
                h.colour_map.colour(t(v))
            } else {
                has_nan = true;
                NO_VALUE_COLOUR
            };
            chart.draw_series(std::iter::once(Rectangle::new(
                [(xa, ya), (xb, yb)],
                colour.filled(),
            )))?;
            if h.cell_text {
                let text = if v.is_finite() {
                    significant(v * h.value_scale)
                } else {
                    "-".to_owned()
                };
                let dark = v.is_finite() && {
                    let c = h.colour_map.colour(t(v));
                    0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64 > 140.0
                };
                let style = (FONT_FAMILY, 14)
                    .into_font()
                    .color(if dark || !v.is_finite() {
                        &BLACK
                    } else {
                        &WHITE
                    })
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Center,
                    ));
                chart.draw_series(std::iter::once(Text::new(
                    text,
                    (0.5 * (xa + xb), 0.5 * (ya + yb)),
                    style,
                )))?;
            }
        }
    }
    for x in panel.vlines.iter().map(|v| v.x * panel.x_scale) {
        chart.draw_series(DashedLineSeries::new(
            [(x, y_lo), (x, y_hi)],
            8,
            5,
            RGBColor(60, 60, 60).stroke_width(1),
        ))?;
    }
    draw_series(&mut chart, panel)?;
    // Colour bar: the scale on the right, with the NaN swatch and its label (wrapped to the
    // bar's width) under it.
    let nan_lines = if has_nan {
        wrap(
            &bar,
            &h.nan_label,
            12,
            bar.dim_in_pixel().0.saturating_sub(32),
        )
    } else {
        Vec::new()
    };
    let bottom = 42 + 16 * nan_lines.len() as u32 + if has_nan { 6 } else { 0 };
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(4)
        .margin_bottom(bottom)
        .margin_right(4)
        .margin_left(8)
        .y_label_area_size(0)
        .right_y_label_area_size(58)
        .build_cartesian_2d(0.0..1.0, v0..v1)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&h.value_label)
        .label_style((FONT_FAMILY, 13))
        .axis_desc_style((FONT_FAMILY, 15))
        .y_label_formatter(&|v| tick_label_sig(*v, v1 - v0))
        .draw()?;
    let steps = 120;
    cb.draw_series((0..steps).map(|k| {
        let a = v0 + (v1 - v0) * k as f64 / steps as f64;
        let b = v0 + (v1 - v0) * (k + 1) as f64 / steps as f64;
        let colour = h.colour_map.colour((k as f64 + 0.5) / steps as f64);
        Rectangle::new([(0.0, a), (1.0, b)], colour.filled())
    }))?;
    if has_nan {
        let (_, bh) = bar.dim_in_pixel();
        let y = bh as i32 - 10 - 16 * nan_lines.len() as i32;
        bar.draw(&Rectangle::new(
            [(8, y), (26, y + 14)],
            NO_VALUE_COLOUR.filled(),
        ))?;
        for (i, line) in nan_lines.iter().enumerate() {
            bar.draw(&Text::new(
                line.clone(),
                (30, y + 16 * i as i32),
                (FONT_FAMILY, 12).into_font(),
            ))?;
        }
    }
    Ok(())
}

/// `text` broken at spaces into lines at most `width` px wide at font `size` (a word longer
/// than the width stays on its own line).
pub(super) fn wrap<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    text: &str,
    size: u32,
    width: u32,
) -> Vec<String> {
    let style = (FONT_FAMILY, size).into_text_style(area);
    let fits = |t: &str| {
        area.estimate_text_size(t, &style)
            .is_ok_and(|(w, _)| w <= width)
    };
    // A unit or a closing mark stays with the word before it ("20 %", "(m)").
    let mut words: Vec<String> = Vec::new();
    for w in text.split_whitespace() {
        match words.last_mut() {
            Some(last) if w.len() <= 2 && !w.chars().any(|c| c.is_alphanumeric()) => {
                last.push(' ');
                last.push_str(w);
            }
            _ => words.push(w.to_owned()),
        }
    }
    let mut lines: Vec<String> = Vec::new();
    for word in &words {
        let word = word.as_str();
        match lines.last_mut() {
            Some(l) if fits(&format!("{l} {word}")) => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_owned()),
        }
    }
    lines
}

/// A value with three significant digits and no trailing zeros ("0.0123", "45.6", "1.2e-5").
pub(super) fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&e) {
        return format!("{v:.2e}");
    }
    let decimals = (2 - e).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// A colour-bar tick: enough decimals for a range `span` wide.
pub(super) fn tick_label_sig(v: f64, span: f64) -> String {
    if span > 0.0 && span < 0.01 {
        let decimals = (2.0 - span.log10().floor()).max(0.0) as usize;
        let s = format!("{v:.decimals$}");
        return s.trim_end_matches('0').trim_end_matches('.').to_owned();
    }
    tick_label(v)
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.csv` (columns `panel,series,x,y`, SI units,
/// floats that round-trip). Returns the PNG path.
pub fn write_figure(fig: &Figure, dir: &Path) -> Result<PathBuf, String> {
    ensure_font()?;
    let png = dir.join(format!("{}.png", fig.stem));
    let panel_height = 330u32;
    let (width, height) = (1100u32, 50 + panel_height * fig.panels.len() as u32);
    let mut rgb = vec![0u8; 3 * width as usize * height as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        let draw = || -> DrawResult<()> {
            root.fill(&WHITE)?;
            let title_size = fitting_font_size(&root, &fig.title, 24);
            let body = root.titled(&fig.title, (FONT_FAMILY, title_size))?;
            let lw = legend_width(&root, fig);
            for (area, panel) in body
                .split_evenly((fig.panels.len(), 1))
                .iter()
                .zip(&fig.panels)
            {
                // A heat map without legend entries keeps the whole width for its colour bar.
                let bare_heat = panel.heat_map.is_some() && legend_entries(panel).is_empty();
                if lw == 0 || bare_heat {
                    draw_panel(area, None, panel)?;
                } else {
                    let (plot, legend) = area.split_horizontally(width - lw);
                    draw_panel(&plot, Some(&legend), panel)?;
                }
            }
            root.present()?;
            Ok(())
        };
        draw().map_err(|e| format!("{}: cannot draw: {e}", png.display()))?;
    }
    write_png(&png, width, height, &rgb)?;
    let csv = figure_csv(fig);
    let csv_path = dir.join(format!("{}.csv", fig.stem));
    std::fs::write(&csv_path, csv).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    Ok(png)
}

/// Writes 8-bit RGB pixels, rows top to bottom, as a PNG file.
fn write_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("{}: cannot write: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| fail(&e))?;
    writer.write_image_data(rgb).map_err(|e| fail(&e))?;
    writer.finish().map_err(|e| fail(&e))
}
