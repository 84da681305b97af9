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
    /// Fixed x range (SI); the data's range when `None`.
    pub x_range: Option<(f64, f64)>,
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

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let xs = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0 * panel.x_scale));
    let (x0, x1) = match panel.x_range {
        Some((lo, hi)) => (lo * panel.x_scale, hi * panel.x_scale),
        None => bounds(xs.chain(panel.vlines.iter().map(|v| v * panel.x_scale))),
    };
    let ys = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1 * panel.y_scale));
    let (y0, y1) = bounds(ys);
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
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style((FONT_FAMILY, 14))
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .axis_desc_style((FONT_FAMILY, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for &v in &panel.vlines {
        let x = v * panel.x_scale;
        chart.draw_series(DashedLineSeries::new(
            [(x, y0), (x, y1)],
            8,
            5,
            RGBColor(90, 90, 90).stroke_width(1),
        ))?;
    }
    for (i, s) in panel.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let pts = s
            .points
            .iter()
            .map(|&(x, y)| (x * panel.x_scale, y * panel.y_scale));
        match s.mark {
            Mark::Line => chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))?
                .label(&s.name)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2))
                }),
            Mark::Points => chart
                .draw_series(pts.map(|p| Circle::new(p, 4, colour.filled())))?
                .label(&s.name)
                .legend(move |(x, y)| Circle::new((x + 9, y), 4, colour.filled())),
        };
    }
    if panel.series.iter().any(|s| !s.name.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT_FAMILY, 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.csv` (columns `panel,series,x,y`, SI units,
/// floats that round-trip). Returns the PNG path.
pub fn write_figure(fig: &Figure, dir: &Path) -> Result<PathBuf, String> {
    ensure_font()?;
    let png = dir.join(format!("{}.png", fig.stem));
    let panel_height = 330u32;
    let height = 50 + panel_height * fig.panels.len() as u32;
    {
        let root = BitMapBackend::new(&png, (1100, height)).into_drawing_area();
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
    let mut csv = String::from("panel,series,x,y\n");
    for panel in &fig.panels {
        for s in &panel.series {
            for &(x, y) in &s.points {
                let _ = writeln!(
                    csv,
                    "{},{},{x:?},{y:?}",
                    csv_field(&panel.title),
                    csv_field(&s.name)
                );
            }
        }
    }
    let csv_path = dir.join(format!("{}.csv", fig.stem));
    std::fs::write(&csv_path, csv).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    Ok(png)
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
