//! seed_spread.csv and sensitivity.csv.

use super::*;

/// One line of `seed_spread.csv`.
pub struct SpreadLine {
    pub row: SpreadRow,
    pub seed: u64,
    pub runs: usize,
    pub p: f64,
}

/// The columns of `seed_spread.csv` (one line per noise, indicator, pair and seed).
pub const SPREAD_COLUMNS: [Column<SpreadLine>; 8] = [
    column("block", |l| l.row.block.key.to_owned()),
    column("noise", |l| csv::text(&l.row.block.label)),
    column("indicator", |l| l.row.indicator.to_owned()),
    column("levels", |l| l.row.label.clone()),
    column("paper", |l| csv::opt_float(l.row.paper)),
    column("seed", |l| l.seed.to_string()),
    column("runs", |l| l.runs.to_string()),
    column("p_normal_runs", |l| csv::float(l.p)),
];

/// One line of `sensitivity.csv`.
pub struct CellLine {
    pub cell: Cell,
    pub block: NoiseBlock,
    pub seed: u64,
    pub runs: usize,
}

/// The columns of `sensitivity.csv` (one line per indicator and combination; m, SI).
pub const CELL_COLUMNS: [Column<CellLine>; 22] = [
    column("block", |l| l.block.key.to_owned()),
    column("noise", |l| csv::text(&l.block.label)),
    column("seed", |l| l.seed.to_string()),
    column("runs", |l| l.runs.to_string()),
    column("indicator", |l| l.cell.indicator.to_owned()),
    column("reference", |l| l.cell.reference.key().to_owned()),
    column("window", |l| l.cell.window.key().to_owned()),
    column("phase", |l| l.cell.phase.key().to_owned()),
    column("floor_mean_m", |l| csv::float(l.cell.rms[0].0)),
    column("floor_sd_m", |l| csv::float(l.cell.rms[0].1)),
    column("rms_mean_10_m", |l| csv::float(l.cell.rms[1].0)),
    column("rms_mean_20_m", |l| csv::float(l.cell.rms[2].0)),
    column("rms_mean_30_m", |l| csv::float(l.cell.rms[3].0)),
    column("rms_mean_40_m", |l| csv::float(l.cell.rms[4].0)),
    column("rms_mean_50_m", |l| csv::float(l.cell.rms[5].0)),
    column("rms_sd_10_m", |l| csv::float(l.cell.rms[1].1)),
    column("ratio_10_floor", |l| csv::float(l.cell.ratio_10())),
    column("p_10_20", |l| csv::float(l.cell.p[0])),
    column("p_20_30", |l| csv::float(l.cell.p[1])),
    column("p_30_40", |l| csv::float(l.cell.p[2])),
    column("p_40_50", |l| csv::float(l.cell.p[3])),
    column("p_10_20_paper", |l| {
        csv::opt_float(if l.cell.indicator == KURTOSIS_KEY {
            PAPER_TABLE2.first().map(|(_, p)| *p)
        } else {
            None
        })
    }),
];

/// The two CSVs as (file name, contents): `seed_spread.csv` and `sensitivity.csv`.
pub fn csv_files(s: &Sensitivity) -> [(&'static str, String); 2] {
    let spread: Vec<SpreadLine> = s
        .spread
        .iter()
        .flat_map(|row| {
            s.seeds
                .iter()
                .zip(&row.p)
                .map(move |(&seed, &p)| SpreadLine {
                    row: row.clone(),
                    seed,
                    runs: s.settings.runs,
                    p,
                })
        })
        .collect();
    let cells: Vec<CellLine> = s
        .cells
        .iter()
        .map(|cell| CellLine {
            cell: cell.clone(),
            block: s.settings.block.clone(),
            seed: s.seed,
            runs: s.settings.runs,
        })
        .collect();
    [
        ("seed_spread.csv", csv::write(&SPREAD_COLUMNS, &spread)),
        ("sensitivity.csv", csv::write(&CELL_COLUMNS, &cells)),
    ]
}
