//! The detection limits read back from a finished `tsd detectability` directory
//! (`min_detectable.csv`, `detectability.csv`), for the paper report's verdict.

use super::*;

/// One row of `min_detectable.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitRow {
    /// [`crate::common::studied::Studied::key`].
    pub indicator: String,
    pub block: Block,
    /// The cell's condition, read from its axes' columns ([`cell_axes`]).
    pub condition: Condition,
    /// The grid level; `None`: not detected up to the largest level.
    pub min_detectable: Option<f64>,
}

impl LimitRow {
    /// The noise standard deviation, m.
    pub fn noise_std(&self) -> f64 {
        settings::noise_std(&self.condition)
    }
}

/// A detection-limit study's minimum detectable damage per cell and its size.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    pub rows: Vec<LimitRow>,
    /// Runs per cell (= independent pairs per probability).
    pub runs: usize,
    /// The largest damage level of the grid.
    pub top: f64,
}

fn block_of(name: &str) -> Option<Block> {
    Block::ALL.into_iter().find(|&b| block_name(b) == name)
}

/// The rows of a CSV written by [`report::csv::write`] (no quoted fields in these files) as
/// maps from column name to field.
fn records(text: &str) -> Result<Vec<Vec<(String, String)>>, String> {
    let mut lines = text.lines().filter(|l| !l.is_empty());
    let header: Vec<String> = lines
        .next()
        .ok_or("empty file")?
        .split(',')
        .map(str::to_owned)
        .collect();
    lines
        .enumerate()
        .map(|(i, l)| {
            let fields: Vec<&str> = l.split(',').collect();
            if fields.len() != header.len() {
                return Err(format!(
                    "line {}: {} fields, the header has {}",
                    i + 2,
                    fields.len(),
                    header.len()
                ));
            }
            Ok(header
                .iter()
                .cloned()
                .zip(fields.into_iter().map(str::to_owned))
                .collect())
        })
        .collect()
}

fn field<'a>(r: &'a [(String, String)], name: &str) -> Result<&'a str, String> {
    r.iter()
        .find(|(k, _)| k == name)
        .map(|(_, v)| v.as_str())
        .ok_or_else(|| format!("no column {name}"))
}

fn number(r: &[(String, String)], name: &str) -> Result<f64, String> {
    let v = field(r, name)?;
    v.parse()
        .map_err(|_| format!("column {name}: {v:?} is not a number"))
}

impl Limits {
    /// Parses the texts of `min_detectable.csv` and `detectability.csv`.
    pub fn parse(min_detectable: &str, levels: &str) -> Result<Limits, String> {
        let rows = records(min_detectable)
            .map_err(|e| format!("min_detectable.csv: {e}"))?
            .iter()
            .map(|r| {
                let block = field(r, "block")?;
                let mut condition = Condition::default();
                for a in cell_axes() {
                    let v = field(r, a.column)?;
                    (a.parse)(&mut condition, v)
                        .ok_or_else(|| format!("column {}: {v:?} is not a value", a.column))?;
                }
                Ok(LimitRow {
                    indicator: field(r, "indicator")?.to_owned(),
                    block: block_of(block).ok_or_else(|| format!("unknown block {block:?}"))?,
                    condition,
                    min_detectable: match field(r, "min_detectable")? {
                        "" => None,
                        _ => Some(number(r, "min_detectable")?),
                    },
                })
            })
            .collect::<Result<Vec<_>, String>>()
            .map_err(|e| format!("min_detectable.csv: {e}"))?;
        let levels = records(levels).map_err(|e| format!("detectability.csv: {e}"))?;
        let first = levels.first().ok_or("detectability.csv: no rows")?;
        let runs = field(first, "pairs")
            .and_then(|v| v.parse::<usize>().map_err(|_| format!("pairs: {v:?}")))
            .map_err(|e| format!("detectability.csv: {e}"))?;
        let top = levels
            .iter()
            .map(|r| number(r, "damage"))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("detectability.csv: {e}"))?
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        if rows.is_empty() {
            return Err("min_detectable.csv: no rows".into());
        }
        Ok(Limits { rows, runs, top })
    }

    /// Reads `dir/min_detectable.csv` and `dir/detectability.csv`.
    pub fn read(dir: &Path) -> Result<Limits, HarnessError> {
        let read = |name: &str| {
            std::fs::read_to_string(dir.join(name)).map_err(|e| {
                HarnessError::field(
                    "detectability",
                    format!(" {}: cannot read {name}: {e}", dir.display()),
                )
            })
        };
        Limits::parse(&read("min_detectable.csv")?, &read("detectability.csv")?)
            .map_err(|e| HarnessError::field("detectability", format!(" {}: {e}", dir.display())))
    }

    /// The rows of one indicator and block, as [`Limits::rows`] orders them.
    pub fn of<'a>(
        &'a self,
        indicator: &'a str,
        block: Block,
    ) -> impl Iterator<Item = &'a LimitRow> {
        self.rows
            .iter()
            .filter(move |r| r.indicator == indicator && r.block == block)
    }

    /// The minimum detectable damage as text: "5 %", or "> 50 %" when not detected.
    pub fn text(&self, v: Option<f64>) -> String {
        markdown::fmt_min(v, self.top)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MIN: &str = "indicator,block,speed,noise_std,crack_position,youngs_sigma,min_detectable,min_detectable_confident,min_detectable_interpolated
curvature_no_pitch,map,10.0,1e-6,13.5,0.0,0.05,,0.047
kurtosis,map,10.0,1e-6,13.5,0.0,,,
kurtosis,youngs_sigma,20.0,1e-6,13.5,0.01,0.2,0.3,0.19
";
    const LEVELS: &str = "indicator,block,speed,noise_std,crack_position,youngs_sigma,damage,median_rms,median_floor_rms,pairs,failures_vs_healthy,p_fail_vs_healthy,ci_low_vs_healthy,ci_high_vs_healthy,failures_vs_next,p_fail_vs_next,ci_high_vs_next
kurtosis,map,10.0,1e-6,13.5,0.0,0.05,1e-6,1e-6,24,3,0.125,0.04,0.31,1,0.04,0.2
kurtosis,map,10.0,1e-6,13.5,0.0,0.5,1e-6,1e-6,24,0,0.0,0.0,0.138,,,
";

    #[test]
    fn reads_back_what_the_study_writes() {
        let l = Limits::parse(MIN, LEVELS).unwrap();
        assert_eq!((l.runs, l.top), (24, 0.5));
        assert_eq!(l.rows.len(), 3);
        assert_eq!(l.rows[0].min_detectable, Some(0.05));
        assert_eq!(l.rows[1].min_detectable, None);
        assert_eq!(l.text(l.rows[1].min_detectable), "> 50 %");
        assert_eq!(l.rows[2].block, Block::Youngs);
        assert_eq!(l.of("kurtosis", Block::Map).count(), 1);
        // The column list is the one min_csv writes.
        let header: Vec<&str> = MIN.lines().next().unwrap().split(',').collect();
        let written: Vec<&str> = min_columns().iter().map(|c| c.name).collect();
        assert_eq!(header, written);
        let err = Limits::parse("indicator,block\nkurtosis", LEVELS).unwrap_err();
        assert!(err.contains("min_detectable.csv"), "{err}");
    }
}
