//! Figures: PNG (plotters, bitmap backend, ab_glyph text) plus the CSV behind every figure.
//!
//! Text needs a TrueType font at run time (no system font library is linked): `TSD_FONT=PATH`
//! if set, else DejaVu Sans / Liberation Sans from the usual places, else the first `.ttf`
//! under /usr/share/fonts. On a bare machine install `fonts-dejavu-core`.

//! - `fonts`: finding and registering the TrueType font.
//! - `draw`: panels, series, heat maps, the legend column and the PNG file.
//!
//! Every legend is drawn in a column on the right of its panel, never over the data.

mod draw;
mod fonts;

use draw::tick_label;
pub use draw::write_figure;
pub use fonts::ensure_font;

use crate::csv::field as csv_field;
use plotters::prelude::*;
use std::fmt::Write as _;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    Line,
    Points,
    /// Dashed line (reference curves: bounds, requested values).
    Dashed,
    /// A cross per point (values that are not a measurement, e.g. "not detected").
    Crosses,
}

/// A dashed vertical reference line at `x` (SI), its label (if any) above the plot area.
#[derive(Clone, Debug, PartialEq)]
pub struct VLine {
    pub x: f64,
    pub label: String,
}

impl VLine {
    /// An unlabelled line.
    pub fn at(x: f64) -> VLine {
        VLine {
            x,
            label: String::new(),
        }
    }

    /// A line labelled above the plot area ("crack 13.5 m").
    pub fn labelled(x: f64, label: &str) -> VLine {
        VLine {
            x,
            label: label.into(),
        }
    }
}

/// A shaded x interval behind the data (SI), named in the legend ("search window").
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    pub lo: f64,
    pub hi: f64,
    pub label: String,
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
    /// Dashed vertical reference lines, e.g. the supports and the crack.
    pub vlines: Vec<VLine>,
    /// Shaded x intervals behind the data, e.g. where a peak is searched.
    pub bands: Vec<Band>,
    /// Fixed x / y range (SI); the data's range when `None`. Data outside is clipped.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// The x tick labels at exactly these values (SI; e.g. a grid's values on a log axis);
    /// automatic when `None`.
    pub x_ticks: Option<Vec<f64>>,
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
            bands: Vec::new(),
            x_range: None,
            y_range: None,
            x_ticks: None,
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

#[cfg(test)]
mod tests {
    use super::draw::*;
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
        p.vlines.push(VLine::labelled(5.0, "five"));
        p.bands.push(Band {
            lo: 2.0,
            hi: 4.0,
            label: "band".into(),
        });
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
    fn legend_text_wraps_to_its_column_and_keeps_units() {
        ensure_font().unwrap();
        let mut buf = vec![0u8; 3 * 400 * 100];
        let root = BitMapBackend::with_buffer(&mut buf, (400, 100)).into_drawing_area();
        let lines = wrap(&root, "not detected up to 20 %", 12, 120);
        assert!(lines.len() >= 2, "{lines:?}");
        assert!(lines.last().unwrap().ends_with("20 %"), "{lines:?}");
        assert_eq!(wrap(&root, "short", 12, 120), vec!["short"]);
        // A figure whose legend is long: the column is at most a third of the width.
        let mut p = Panel::new("t", "x", "y", 1.0);
        p.series.push(Series {
            name: "a label far longer than a third of the figure's width, wrapped onto lines"
                .into(),
            points: vec![(0.0, 0.0), (1.0, 1.0)],
            mark: Mark::Crosses,
        });
        let fig = Figure {
            stem: "legend".into(),
            title: "legend".into(),
            panels: vec![p],
        };
        assert!(legend_width(&root, &fig) <= 400 / 3);
        let dir = tempfile::tempdir().unwrap();
        write_figure(&fig, dir.path()).unwrap();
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
