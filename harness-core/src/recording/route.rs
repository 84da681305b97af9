//! The bridges of a route: where each lies on the reference recording's odometer.
//!
//! A route file is CSV with the header `name,start_m,length_m`: per bridge its name, the
//! reference's `distance_m` at which sensor 1 is over the first support (m) and the span (m).
//! Bridges must not overlap and names must be unique.

use crate::error::HarnessError;
use fmu::model::readable;

/// One bridge, on the reference's odometer.
#[derive(Clone, Debug, PartialEq)]
pub struct Bridge {
    /// Its name (a file stem in the outputs).
    pub name: String,
    /// The reference's `distance_m` at which sensor 1 is over the first support, m.
    pub start_m: f64,
    /// The span between the supports, m.
    pub length_m: f64,
}

/// The header of a route file.
pub const HEADER: &str = "name,start_m,length_m";

impl Bridge {
    /// Where sensor 1 is over the second support, m.
    pub fn end_m(&self) -> f64 {
        self.start_m + self.length_m
    }

    /// Checks the values; `what` names the source in errors (`--bridge-start`, a file row).
    pub fn validate(&self, start: &str, length: &str) -> Result<(), HarnessError> {
        if !self.start_m.is_finite() {
            return Err(HarnessError::Usage(format!(
                "{start} {}: must be a finite distance_m, m",
                readable(self.start_m)
            )));
        }
        if !(self.length_m.is_finite() && self.length_m > 0.0) {
            return Err(HarnessError::Usage(format!(
                "{length} {}: must be a finite length > 0, m",
                readable(self.length_m)
            )));
        }
        Ok(())
    }
}

/// Parses a route file's text; `source` names it in errors.
///
/// ```rust
/// use harness_core::recording::route::parse;
/// let b = parse("r.csv", "name,start_m,length_m\nriver,100,20\nrail,1500,35.5\n").unwrap();
/// assert_eq!((b[1].name.as_str(), b[1].start_m, b[1].length_m), ("rail", 1500.0, 35.5));
/// assert!(parse("r.csv", "name,start_m,length_m\na,100,20\nb,110,20\n")
///     .unwrap_err().to_string().contains("overlaps"));
/// ```
pub fn parse(source: &str, text: &str) -> Result<Vec<Bridge>, HarnessError> {
    let bad = |m: String| HarnessError::Usage(format!("{source}: {m}"));
    let mut lines = text
        .trim_start_matches('\u{feff}')
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty());
    match lines.next() {
        Some((_, h)) if h.split(',').map(str::trim).eq(HEADER.split(',')) => {}
        Some((r, h)) => {
            return Err(bad(format!(
                "row {r}: the header is {h:?}, expected {HEADER:?}"
            )))
        }
        None => return Err(bad(format!("empty file: expected the header {HEADER:?}"))),
    }
    let mut bridges: Vec<Bridge> = Vec::new();
    for (row, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != 3 {
            return Err(bad(format!(
                "row {row}: {} cells, expected 3 ({HEADER})",
                cells.len()
            )));
        }
        let number = |c: usize, name: &str| -> Result<f64, HarnessError> {
            cells[c].parse().map_err(|_| {
                bad(format!(
                    "row {row}, column {} ({name}): {:?} is not a number",
                    c + 1,
                    cells[c]
                ))
            })
        };
        let b = Bridge {
            name: cells[0].to_string(),
            start_m: number(1, "start_m")?,
            length_m: number(2, "length_m")?,
        };
        let valid_name = !b.name.is_empty()
            && b.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
        if !valid_name {
            return Err(bad(format!(
                "row {row}, column 1 (name): {:?}: a name is letters, digits, '-', '_' and '.'",
                b.name
            )));
        }
        b.validate(
            &format!("{source}: row {row}, start_m"),
            &format!("{source}: row {row}, length_m"),
        )?;
        if let Some(o) = bridges.iter().find(|o| o.name == b.name) {
            return Err(bad(format!(
                "row {row}: the name {:?} is already used (at {} m)",
                b.name,
                readable(o.start_m)
            )));
        }
        if let Some(o) = bridges
            .iter()
            .find(|o| b.start_m < o.end_m() && o.start_m < b.end_m())
        {
            return Err(bad(format!(
                "row {row}: {} ({} to {} m) overlaps {} ({} to {} m)",
                b.name,
                readable(b.start_m),
                readable(b.end_m()),
                o.name,
                readable(o.start_m),
                readable(o.end_m())
            )));
        }
        bridges.push(b);
    }
    if bridges.is_empty() {
        return Err(bad("no bridge: at least one row after the header".into()));
    }
    bridges.sort_by(|a, b| a.start_m.total_cmp(&b.start_m));
    Ok(bridges)
}

/// Reads and parses the route file `path`.
pub fn read(path: &std::path::Path) -> Result<Vec<Bridge>, HarnessError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| HarnessError::Usage(format!("{}: cannot read: {e}", path.display())))?;
    parse(&path.display().to_string(), &text)
}
