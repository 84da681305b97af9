//! The study's CSV tables: detectability.csv and min_detectable.csv.

use super::*;

pub(super) fn block_name(b: Block) -> &'static str {
    match b {
        Block::Map => "map",
        Block::Crack => "crack_position",
        Block::Youngs => "youngs_sigma",
    }
}

/// One row of detectability.csv: an indicator, a cell, a damage level.
pub(super) struct LevelRow<'a> {
    r: &'a CellResult,
    level: usize,
    damage: f64,
}

pub(super) fn opt(v: Option<f64>) -> String {
    csvw::opt_float(v)
}

impl campaign::HasCondition for LevelRow<'_> {
    fn condition(&self) -> &Condition {
        &self.r.cell.condition
    }
}

impl campaign::HasCondition for CellResult {
    fn condition(&self) -> &Condition {
        &self.cell.condition
    }
}

/// detectability.csv's columns: the indicator, the block, the cell's axes ([`cell_axes`]),
/// then the level's damage and statistics.
pub(super) fn level_columns<'a>() -> Vec<Column<LevelRow<'a>>> {
    let mut c = vec![
        column("indicator", |x: &LevelRow| {
            STUDIED[x.r.studied].key.to_owned()
        }),
        column("block", |x| block_name(x.r.cell.block).to_owned()),
    ];
    c.extend(cell_columns());
    c.extend([
        column("damage", |x: &LevelRow| csvw::float(x.damage)),
        column("median_rms", |x| csvw::float(median(&x.r.rms[x.level]))),
        column("median_floor_rms", |x| csvw::float(median(&x.r.floor))),
        column("pairs", |x| x.r.vs_healthy[x.level].pairs.to_string()),
        column("failures_vs_healthy", |x| {
            x.r.vs_healthy[x.level].failures.to_string()
        }),
        column("p_fail_vs_healthy", |x| {
            csvw::float(x.r.vs_healthy[x.level].p)
        }),
        column("ci_low_vs_healthy", |x| {
            csvw::float(x.r.vs_healthy[x.level].ci.0)
        }),
        column("ci_high_vs_healthy", |x| {
            csvw::float(x.r.vs_healthy[x.level].ci.1)
        }),
        column("failures_vs_next", |x| {
            x.r.adjacent
                .get(x.level)
                .map_or(String::new(), |f| f.failures.to_string())
        }),
        column("p_fail_vs_next", |x| {
            opt(x.r.adjacent.get(x.level).map(|f| f.p))
        }),
        column("ci_high_vs_next", |x| {
            opt(x.r.adjacent.get(x.level).map(|f| f.ci.1))
        }),
    ]);
    c
}

/// min_detectable.csv's columns: the indicator, the block, the cell's axes ([`cell_axes`]),
/// then the minimum detectable damage.
pub(super) fn min_columns() -> Vec<Column<CellResult>> {
    let mut c = vec![
        column("indicator", |r: &CellResult| {
            STUDIED[r.studied].key.to_owned()
        }),
        column("block", |r| block_name(r.cell.block).to_owned()),
    ];
    c.extend(cell_columns());
    c.extend([
        column("min_detectable", |r: &CellResult| opt(r.min.level)),
        column("min_detectable_confident", |r| opt(r.min.confident)),
        column("min_detectable_interpolated", |r| opt(r.min.interpolated)),
    ]);
    c
}

/// detectability.csv: every indicator x cell x damage level (empty "next" fields on the top
/// level).
pub fn levels_csv(o: &Outcome) -> String {
    let rows: Vec<LevelRow> = o
        .results
        .iter()
        .flat_map(|r| {
            o.settings
                .damage
                .iter()
                .enumerate()
                .map(move |(level, &damage)| LevelRow { r, level, damage })
        })
        .collect();
    csvw::write(&level_columns(), &rows)
}

/// min_detectable.csv: one row per indicator and cell.
pub fn min_csv(o: &Outcome) -> String {
    csvw::write(&min_columns(), &o.results)
}

// ---- figures -------------------------------------------------------------------------------
