//! Figures: PNG (plotters, bitmap backend, ab_glyph text) plus the CSV behind every figure.
//!
//! Text needs a TrueType font at run time (no system font library is linked): `TSD_FONT=PATH`
//! if set, else DejaVu Sans / Liberation Sans from the usual places, else the first `.ttf`
//! under /usr/share/fonts. On a bare machine install `fonts-dejavu-core`.

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    Line,
    Points,
    /// Dashed line (reference curves: bounds, requested values).
    Dashed,
}

/// One named data series, in SI units.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub mark: Mark,
}

/// One chart of a figure.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    /// Axis labels including the *display* unit, e.g. "position on the bridge (m)".
    pub x_label: String,
    pub y_label: String,
    /// Display value = SI value × scale (e.g. 1e3 for mm, 1e6 for um). The CSV keeps SI.
    pub x_scale: f64,
    pub y_scale: f64,
    pub series: Vec<Series>,
    /// Dashed vertical reference lines at these x (SI), e.g. the supports and the crack.
    pub vlines: Vec<f64>,
    /// Fixed x / y range (SI); the data's range when `None`. Data outside is clipped.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Corner of the legend.
    pub legend: Legend,
    /// Logarithmic x / y axis (ticks at decades). Points with a non-positive display value
    /// are not drawn (they stay in the CSV).
    pub x_log: bool,
    pub y_log: bool,
    /// A value per grid cell, drawn as coloured cells with a colour bar; `series` and `vlines`
    /// are drawn over it (numeric grid axes only). Log axes do not apply to a heat map.
    pub heat_map: Option<HeatMap>,
    /// Colour of series i = `COLOURS[colours[i]]` (e.g. a measured and a modelled series in
    /// one colour); series without an entry use `COLOURS[i]`.
    pub colours: Vec<usize>,
}

impl Panel {
    pub fn new(title: &str, x_label: &str, y_label: &str, y_scale: f64) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: 1.0,
            y_scale,
            series: Vec::new(),
            vlines: Vec::new(),
            x_range: None,
            y_range: None,
            legend: Legend::UpperRight,
            x_log: false,
            y_log: false,
            heat_map: None,
            colours: Vec::new(),
        }
    }

    /// A heat-map panel (`x_scale` = `y_scale` = 1; set them for numeric axes in other units).
    pub fn heat(title: &str, x_label: &str, y_label: &str, heat_map: HeatMap) -> Self {
        Panel {
            heat_map: Some(heat_map),
            ..Panel::new(title, x_label, y_label, 1.0)
        }
    }
}

/// Where a panel's legend goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Legend {
    UpperRight,
    UpperLeft,
    LowerLeft,
    LowerRight,
}

impl Legend {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
        }
    }
}

/// One axis of a heat-map grid.
#[derive(Clone, Debug, PartialEq)]
pub enum GridAxis {
    /// Cell centres (SI), strictly increasing; cell edges half-way between neighbours.
    Values(Vec<f64>),
    /// Named cells, equally wide, in this order (e.g. "SNR 65 dB", or speeds as text).
    Categories(Vec<String>),
}

impl GridAxis {
    pub fn len(&self) -> usize {
        match self {
            GridAxis::Values(v) => v.len(),
            GridAxis::Categories(c) => c.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell `i`'s lower and upper edge in display units (categories: `i - 0.5 .. i + 0.5`).
    fn edges(&self, i: usize, scale: f64) -> (f64, f64) {
        match self {
            GridAxis::Categories(_) => (i as f64 - 0.5, i as f64 + 0.5),
            GridAxis::Values(v) => {
                let c = |k: usize| v[k] * scale;
                let n = v.len();
                if n == 1 {
                    let half = if v[0] == 0.0 { 0.5 } else { 0.5 * c(0).abs() };
                    return (c(0) - half, c(0) + half);
                }
                let lo = if i == 0 {
                    c(0) - 0.5 * (c(1) - c(0))
                } else {
                    0.5 * (c(i - 1) + c(i))
                };
                let hi = if i + 1 == n {
                    c(n - 1) + 0.5 * (c(n - 1) - c(n - 2))
                } else {
                    0.5 * (c(i) + c(i + 1))
                };
                (lo, hi)
            }
        }
    }

    /// Cell `i`'s centre for the CSV: the SI value, or the category name.
    fn csv_value(&self, i: usize) -> String {
        match self {
            GridAxis::Values(v) => format!("{:?}", v[i]),
            GridAxis::Categories(c) => csv_field(&c[i]),
        }
    }

    /// Tick label at display coordinate `v`: a category's name at its integer position.
    fn tick(&self, v: f64) -> String {
        match self {
            GridAxis::Values(_) => tick_label(v),
            GridAxis::Categories(c) => {
                let r = v.round();
                if (v - r).abs() < 1e-6 && r >= 0.0 && (r as usize) < c.len() {
                    c[r as usize].clone()
                } else {
                    String::new()
                }
            }
        }
    }
}

/// Colour scale of a heat map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourMap {
    /// Viridis (perceptually uniform, colour-blind-friendly): magnitudes.
    Viridis,
    /// Blue - white - red, white at the middle of the range: signed values about 0.
    Diverging,
}

const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

const BLUE_RED: [(u8, u8, u8); 11] = [
    (5, 48, 97),
    (33, 102, 172),
    (67, 147, 195),
    (146, 197, 222),
    (209, 229, 240),
    (247, 247, 247),
    (253, 219, 199),
    (244, 165, 130),
    (214, 96, 77),
    (178, 24, 43),
    (103, 0, 31),
];

/// Colour of cells without a value (NaN).
pub const NO_VALUE_COLOUR: RGBColor = RGBColor(205, 205, 205);

impl ColourMap {
    /// Colour at `t` in [0, 1] (clamped), linear between the anchors.
    pub fn colour(self, t: f64) -> RGBColor {
        let anchors: &[(u8, u8, u8)] = match self {
            ColourMap::Viridis => &VIRIDIS,
            ColourMap::Diverging => &BLUE_RED,
        };
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let u = t * (anchors.len() - 1) as f64;
        let i = (u.floor() as usize).min(anchors.len() - 2);
        let f = u - i as f64;
        let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
        let (a, b) = (anchors[i], anchors[i + 1]);
        RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    }
}

/// A value per cell of an x × y grid.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatMap {
    pub x: GridAxis,
    pub y: GridAxis,
    /// `values[iy][ix]` (SI); NaN = no value (drawn grey, named by `nan_label`).
    pub values: Vec<Vec<f64>>,
    /// Colour-bar label including the display unit, e.g. "elevation (mm)".
    pub value_label: String,
    /// Display value = SI value × value_scale.
    pub value_scale: f64,
    /// Colour range (SI); the finite values' range when `None` (symmetric about 0 for
    /// [`ColourMap::Diverging`]).
    pub value_range: Option<(f64, f64)>,
    pub colour_map: ColourMap,
    /// Legend text of the NaN cells, e.g. "not detected" (shown only if there are some).
    pub nan_label: String,
    /// Print each cell's display value in it (small grids).
    pub cell_text: bool,
}

impl HeatMap {
    /// A grid with the defaults: Viridis, own range, no cell text, NaN = "no value".
    pub fn new(x: GridAxis, y: GridAxis, values: Vec<Vec<f64>>, value_label: &str) -> Self {
        HeatMap {
            x,
            y,
            values,
            value_label: value_label.into(),
            value_scale: 1.0,
            value_range: None,
            colour_map: ColourMap::Viridis,
            nan_label: "no value".into(),
            cell_text: false,
        }
    }

    /// Checks that `values` is `y.len()` rows of `x.len()` values.
    pub fn check(&self) -> Result<(), String> {
        if self.x.is_empty() || self.y.is_empty() {
            return Err("heat map: empty x or y axis".into());
        }
        if self.values.len() != self.y.len() || self.values.iter().any(|r| r.len() != self.x.len())
        {
            return Err(format!(
                "heat map: values must be {} rows (y) of {} values (x)",
                self.y.len(),
                self.x.len()
            ));
        }
        for axis in [&self.x, &self.y] {
            if let GridAxis::Values(v) = axis {
                if v.windows(2)
                    .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
                    || v.iter().any(|x| !x.is_finite())
                {
                    return Err("heat map: numeric axis values must increase strictly".into());
                }
            }
        }
        Ok(())
    }

    /// Colour range in display units.
    fn display_range(&self) -> (f64, f64) {
        let (lo, hi) = match self.value_range {
            Some(r) => r,
            None => {
                let finite = || {
                    self.values
                        .iter()
                        .flatten()
                        .copied()
                        .filter(|v| v.is_finite())
                };
                let lo = finite().fold(f64::INFINITY, f64::min);
                let hi = finite().fold(f64::NEG_INFINITY, f64::max);
                if !lo.is_finite() {
                    (0.0, 1.0)
                } else if self.colour_map == ColourMap::Diverging {
                    let m = lo.abs().max(hi.abs());
                    (-m, m)
                } else {
                    (lo, hi)
                }
            }
        };
        let (mut lo, mut hi) = (lo * self.value_scale, hi * self.value_scale);
        if lo > hi {
            std::mem::swap(&mut lo, &mut hi);
        }
        if hi - lo <= f64::EPSILON * hi.abs().max(1e-300) {
            let pad = if hi == 0.0 { 1.0 } else { hi.abs() * 0.1 };
            (lo - pad, hi + pad)
        } else {
            (lo, hi)
        }
    }
}

/// A figure: stacked panels, written as `<stem>.png` and `<stem>.csv`.
#[derive(Clone, Debug)]
pub struct Figure {
    pub stem: String,
    pub title: String,
    pub panels: Vec<Panel>,
}

const FONT_FAMILY: &str = "sans-serif";

fn font_candidates() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = Vec::new();
    if let Some(p) = std::env::var_os("TSD_FONT") {
        v.push(p.into());
    }
    for p in [
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/TTF/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
        "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
        "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
        "/Library/Fonts/Arial.ttf",
        "/System/Library/Fonts/Supplemental/Arial.ttf",
    ] {
        v.push(p.into());
    }
    fn walk(dir: &Path, out: &mut Vec<PathBuf>, depth: usize) {
        if depth > 4 {
            return;
        }
        if let Ok(rd) = std::fs::read_dir(dir) {
            let mut entries: Vec<_> = rd.flatten().map(|e| e.path()).collect();
            entries.sort();
            for p in entries {
                if p.is_dir() {
                    walk(&p, out, depth + 1);
                } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("ttf")) {
                    out.push(p);
                }
            }
        }
    }
    walk(Path::new("/usr/share/fonts"), &mut v, 0);
    v
}

/// Registers a TrueType font with plotters once per process.
pub fn ensure_font() -> Result<(), String> {
    static FONT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    FONT.get_or_init(|| {
        for path in font_candidates() {
            let Ok(bytes) = std::fs::read(&path) else {
                continue;
            };
            // plotters keeps a &'static reference; the font lives for the whole process.
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            if register_font(FONT_FAMILY, FontStyle::Normal, bytes).is_ok() {
                return Ok(path);
            }
        }
        Err(
            "no TrueType font found for the figures: install fonts-dejavu-core or set \
             TSD_FONT=/path/to/font.ttf"
                .to_owned(),
        )
    })
    .as_ref()
    .map(|_| ())
    .map_err(Clone::clone)
}

/// Colours of series 0, 1, … (colour-blind-friendly, Okabe–Ito order).
pub const COLOURS: [RGBColor; 8] = [
    RGBColor(0, 0, 0),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(213, 94, 0),
    RGBColor(0, 114, 178),
    RGBColor(204, 121, 167),
    RGBColor(240, 228, 66),
];

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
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
fn tick_label(v: f64) -> String {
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
fn display(v: f64, scale: f64, log: bool) -> Option<f64> {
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
fn log_tick_label(v: f64) -> String {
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
fn log_label_count(lo: f64, hi: f64) -> usize {
    ((hi.floor() - lo.ceil()) as usize + 1).clamp(2, 12)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    if let Some(h) = &panel.heat_map {
        return draw_heat_map(area, panel, h);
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
        None => bounds(xs.chain(panel.vlines.iter().filter_map(|&v| display(v, xs_, xl)))),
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
    // Scatter panels (values per run) get room on the right for the legend.
    let x1 = match (
        panel.x_range,
        panel.series.iter().all(|s| s.mark == Mark::Points),
    ) {
        (None, true) => x1 + 0.25 * (x1 - x0),
        _ => x1,
    };
    let caption_size = fitting_font_size(area, &panel.title, 20);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT_FAMILY, caption_size))
        .margin(12)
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
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style((FONT_FAMILY, 14))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .axis_desc_style((FONT_FAMILY, 16))
        .light_line_style(RGBColor(235, 235, 235));
    if xl {
        mesh.x_labels(log_label_count(x0, x1));
    }
    if yl {
        mesh.y_labels(log_label_count(y0, y1));
    }
    mesh.draw()?;
    for x in panel.vlines.iter().filter_map(|&v| display(v, xs_, xl)) {
        chart.draw_series(DashedLineSeries::new(
            [(x, y0), (x, y1)],
            8,
            5,
            RGBColor(90, 90, 90).stroke_width(1),
        ))?;
    }
    draw_series(&mut chart, panel)?;
    if panel.series.iter().any(|s| !s.name.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT_FAMILY, 14))
            .position(panel.legend.position())
            .draw()?;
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
    for (i, s) in panel.series.iter().enumerate() {
        let colour = COLOURS[panel.colours.get(i).copied().unwrap_or(i) % COLOURS.len()];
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
            Mark::Line => chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))?
                .label(&s.name)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2))
                }),
            Mark::Dashed => chart
                .draw_series(DashedLineSeries::new(pts, 7, 5, colour.stroke_width(2)))?
                .label(&s.name)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 7, y)], colour.stroke_width(2))
                }),
            Mark::Points => chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled())))?
                .label(&s.name)
                .legend(move |(x, y)| Circle::new((x + 9, y), 4, colour.filled())),
        };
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
    for x in panel.vlines.iter().map(|v| v * panel.x_scale) {
        chart.draw_series(DashedLineSeries::new(
            [(x, y_lo), (x, y_hi)],
            8,
            5,
            RGBColor(60, 60, 60).stroke_width(1),
        ))?;
    }
    draw_series(&mut chart, panel)?;
    if panel.series.iter().any(|s| !s.name.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT_FAMILY, 14))
            .position(panel.legend.position())
            .draw()?;
    }
    // Colour bar: the scale on the right, with the NaN swatch under it.
    let bottom = if has_nan { 62 } else { 42 };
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
        let (bw, bh) = bar.dim_in_pixel();
        let y = bh as i32 - 30;
        bar.draw(&Rectangle::new(
            [(8, y), (26, y + 16)],
            NO_VALUE_COLOUR.filled(),
        ))?;
        let size = fitting_font_size(&bar, &h.nan_label, 13).min(13);
        let _ = bw;
        bar.draw(&Text::new(
            h.nan_label.clone(),
            (30, y + 1),
            (FONT_FAMILY, size).into_font(),
        ))?;
    }
    Ok(())
}

/// A value with three significant digits and no trailing zeros ("0.0123", "45.6", "1.2e-5").
fn significant(v: f64) -> String {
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
fn tick_label_sig(v: f64, span: f64) -> String {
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
            for (area, panel) in body
                .split_evenly((fig.panels.len(), 1))
                .iter()
                .zip(&fig.panels)
            {
                draw_panel(area, panel)?;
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

/// The CSV behind a figure: `panel,series,x,y` (SI), one row per point; with a heat-map panel
/// a fifth column `value`: empty on series rows, and one row per cell (series = the value
/// label, x and y = the cell centre's SI value or category name, value = SI, NaN for none).
pub fn figure_csv(fig: &Figure) -> String {
    let heat = fig.panels.iter().any(|p| p.heat_map.is_some());
    let mut csv = String::from(if heat {
        "panel,series,x,y,value\n"
    } else {
        "panel,series,x,y\n"
    });
    let tail = if heat { "," } else { "" };
    for panel in &fig.panels {
        let title = csv_field(&panel.title);
        for s in &panel.series {
            let name = csv_field(&s.name);
            for &(x, y) in &s.points {
                let _ = writeln!(csv, "{title},{name},{x:?},{y:?}{tail}");
            }
        }
        if let Some(h) = &panel.heat_map {
            let name = csv_field(&h.value_label);
            for (iy, row) in h.values.iter().enumerate() {
                for (ix, v) in row.iter().enumerate() {
                    let _ = writeln!(
                        csv,
                        "{title},{name},{},{},{v:?}",
                        h.x.csv_value(ix),
                        h.y.csv_value(iy)
                    );
                }
            }
        }
    }
    csv
}

/// Quotes a CSV field if it contains a comma or a quote.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_png_and_csv() {
        let dir = tempfile::tempdir().unwrap();
        let mut p = Panel::new("sine", "x (m)", "y (mm)", 1e3);
        p.series.push(Series {
            name: "a, b".into(),
            points: (0..100)
                .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin() * 1e-3))
                .collect(),
            mark: Mark::Line,
        });
        p.vlines.push(5.0);
        let fig = Figure {
            stem: "t".into(),
            title: "test".into(),
            panels: vec![p.clone(), p],
        };
        let png = write_figure(&fig, dir.path()).unwrap();
        let bytes = std::fs::read(png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let csv = std::fs::read_to_string(dir.path().join("t.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 200);
        assert!(csv
            .lines()
            .nth(2)
            .unwrap()
            .starts_with("sine,\"a, b\",0.1,"));
    }

    #[test]
    fn heat_map_writes_png_and_csv_with_nan_cells() {
        let dir = tempfile::tempdir().unwrap();
        // Categorical x (noise), numeric y (speed), one cell "not detected".
        let noise = ["0.5 um", "1 um", "2 um"];
        let speeds = [15.0, 20.0, 25.0, 30.0];
        let values: Vec<Vec<f64>> = speeds
            .iter()
            .map(|v| {
                (0..3)
                    .map(|i| {
                        if i == 2 && *v > 25.0 {
                            f64::NAN
                        } else {
                            0.05 * (i + 1) as f64 * v / 20.0
                        }
                    })
                    .collect()
            })
            .collect();
        let mut h = HeatMap::new(
            GridAxis::Categories(noise.iter().map(|s| s.to_string()).collect()),
            GridAxis::Values(speeds.to_vec()),
            values,
            "minimum detectable damage (%)",
        );
        h.value_scale = 100.0;
        h.nan_label = "not detected".into();
        h.cell_text = true;
        let mut p = Panel::heat("detectability", "noise std", "speed (m/s)", h);
        p.series.push(Series {
            name: String::new(),
            points: vec![(0.0, 15.0), (2.0, 30.0)],
            mark: Mark::Dashed,
        });
        let fig = Figure {
            stem: "heat".into(),
            title: "heat map test".into(),
            panels: vec![p],
        };
        let png = write_figure(&fig, dir.path()).unwrap();
        let bytes = std::fs::read(png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let csv = std::fs::read_to_string(dir.path().join("heat.csv")).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "panel,series,x,y,value");
        // 2 series points (empty value) + 12 cells.
        assert_eq!(lines.len(), 1 + 2 + 12);
        assert_eq!(lines[1], "detectability,,0.0,15.0,");
        assert_eq!(
            lines[3],
            "detectability,minimum detectable damage (%),0.5 um,15.0,0.0375"
        );
        assert_eq!(
            lines[14],
            "detectability,minimum detectable damage (%),2 um,30.0,NaN"
        );
        // A ragged grid is refused by name.
        let mut bad = fig.clone();
        bad.panels[0].heat_map.as_mut().unwrap().values[1].pop();
        let err = write_figure(&bad, dir.path()).unwrap_err();
        assert!(err.contains("4 rows (y) of 3 values (x)"), "{err}");
    }

    #[test]
    fn heat_map_cell_edges_and_colours() {
        let a = GridAxis::Values(vec![0.0, 1.0, 3.0]);
        assert_eq!(a.edges(0, 1.0), (-0.5, 0.5));
        assert_eq!(a.edges(1, 1.0), (0.5, 2.0));
        assert_eq!(a.edges(2, 10.0), (20.0, 40.0));
        let c = GridAxis::Categories(vec!["a".into(), "b".into()]);
        assert_eq!(c.edges(1, 1.0), (0.5, 1.5));
        assert_eq!(c.tick(1.0), "b");
        assert_eq!(c.tick(0.5), "");
        assert_eq!(c.tick(2.0), "");
        assert_eq!(ColourMap::Viridis.colour(0.0), RGBColor(68, 1, 84));
        assert_eq!(ColourMap::Viridis.colour(1.0), RGBColor(253, 231, 37));
        assert_eq!(ColourMap::Diverging.colour(0.5), RGBColor(247, 247, 247));
        assert_eq!(ColourMap::Viridis.colour(f64::NAN), RGBColor(68, 1, 84));
    }

    #[test]
    fn log_axes_write_png_and_label_decades() {
        let dir = tempfile::tempdir().unwrap();
        let mut p = Panel::new("psd", "n (cycle/m)", "Gd (m^3)", 1.0);
        p.x_log = true;
        p.y_log = true;
        p.series.push(Series {
            name: "n^-2".into(),
            // The non-positive point is skipped in the PNG and kept in the CSV.
            points: (0..=30)
                .map(|i| {
                    let n = 0.01 * 10f64.powf(i as f64 / 10.0);
                    (n, 8e-6 * (n / 0.1).powi(-2))
                })
                .chain([(0.0, 1.0)])
                .collect(),
            mark: Mark::Line,
        });
        let fig = Figure {
            stem: "psd".into(),
            title: "log".into(),
            panels: vec![p],
        };
        write_figure(&fig, dir.path()).unwrap();
        let csv = std::fs::read_to_string(dir.path().join("psd.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 32);
        for (v, want) in [
            (-2.0, "0.01"),
            (0.0, "1"),
            (3.0, "1000"),
            (-6.0, "1e-6"),
            (5.0, "1e5"),
        ] {
            assert_eq!(log_tick_label(v), want, "{v}");
        }
        assert_eq!(log_tick_label(0.5), "3.16");
        assert_eq!(log_tick_label(-6.5), "3.2e-7");
        assert_eq!(log_label_count(-7.2, -2.9), 5);
        assert_eq!(significant(0.037_5), "0.0375");
        assert_eq!(significant(123.456), "123");
        assert_eq!(significant(1.5e-7), "1.50e-7");
    }

    #[test]
    fn tick_labels_drop_trailing_zeros() {
        for (v, want) in [
            (2.0, "2"),
            (0.25, "0.25"),
            (-100.0, "-100"),
            (0.30000000000000004, "0.3"),
            (-0.0, "0"),
            (1e-4, "0"),
            (13.5, "13.5"),
        ] {
            assert_eq!(tick_label(v), want, "{v}");
        }
    }

    #[test]
    fn bounds_pad_flat_and_empty_data() {
        assert_eq!(bounds([].into_iter()), (0.0, 1.0));
        let (lo, hi) = bounds([2.0, 2.0].into_iter());
        assert!(lo < 2.0 && hi > 2.0);
    }
}
