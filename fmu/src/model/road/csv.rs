//! Measured road profiles from CSV.
//!
//! Format: one sample per line, comma-separated `x,elevation[,elevation2…]`; x in m from the
//! bridge's left support (negative on the approach), strictly increasing; elevations in m
//! (up-positive), one column per transverse track. Blank lines and lines starting with `#`
//! are ignored (so is a UTF-8 byte-order mark). The first remaining line is a header if none
//! of its fields is a number (`x,elevation`); otherwise it is the first sample, so a file
//! without a header keeps every row, and a first line mixing names and numbers is an error
//! naming the column that is not a number. At least two samples. Errors name the file, the
//! 1-based line (0 when the file cannot be read or is too short) and the problem.
//!
//! The profile must cover the whole crossing ([`super::needed_range`]); this is checked when
//! the simulation is built, not here.

use crate::model::ModelError;
use std::path::Path;

/// A measured profile: x positions and one height vector per track.
#[derive(Clone, Debug, PartialEq)]
pub struct RoadTable {
    pub x: Vec<f64>,
    pub tracks: Vec<Vec<f64>>,
}

/// Reads and checks a profile file.
pub fn read(path: &Path) -> Result<RoadTable, ModelError> {
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::RoadFile {
        path: path.to_path_buf(),
        line: 0,
        message: format!("cannot read: {e}"),
    })?;
    parse(path, &text)
}

/// Parses the text of a profile file (`path` is only used in errors).
pub fn parse(path: &Path, text: &str) -> Result<RoadTable, ModelError> {
    let err = |line: usize, message: String| ModelError::RoadFile {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut x = Vec::new();
    let mut tracks: Vec<Vec<f64>> = Vec::new();
    let mut seen_first = false;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let first_is_header = !seen_first && fields.iter().all(|f| f.parse::<f64>().is_err());
        seen_first = true;
        if first_is_header {
            if fields.len() < 2 {
                return Err(err(
                    line_no,
                    "header needs at least 2 columns: x,elevation[,elevation2...]".into(),
                ));
            }
            continue;
        }
        if fields.len() < 2 {
            return Err(err(
                line_no,
                format!(
                    "expected at least 2 columns (x,elevation), found {}",
                    fields.len()
                ),
            ));
        }
        if tracks.is_empty() {
            tracks = vec![Vec::new(); fields.len() - 1];
        } else if fields.len() - 1 != tracks.len() {
            return Err(err(
                line_no,
                format!(
                    "expected {} columns like the first sample, found {}",
                    tracks.len() + 1,
                    fields.len()
                ),
            ));
        }
        let mut values = Vec::with_capacity(fields.len());
        for (col, f) in fields.iter().enumerate() {
            let name = if col == 0 {
                "x".to_string()
            } else {
                format!(
                    "elevation{}",
                    if col == 1 {
                        String::new()
                    } else {
                        col.to_string()
                    }
                )
            };
            let v: f64 = f.parse().map_err(|_| {
                err(
                    line_no,
                    format!("column {} ({name}): '{f}' is not a number", col + 1),
                )
            })?;
            if !v.is_finite() {
                return Err(err(
                    line_no,
                    format!("column {} ({name}): '{f}' is not finite", col + 1),
                ));
            }
            values.push(v);
        }
        if let Some(&last) = x.last() {
            if values[0] <= last {
                return Err(err(
                    line_no,
                    format!(
                        "x = {} must be greater than the previous x = {last}",
                        values[0]
                    ),
                ));
            }
        }
        x.push(values[0]);
        for (t, v) in tracks.iter_mut().zip(&values[1..]) {
            t.push(*v);
        }
    }
    if x.len() < 2 {
        return Err(err(
            0,
            format!("needs at least 2 samples, found {}", x.len()),
        ));
    }
    Ok(RoadTable { x, tracks })
}
