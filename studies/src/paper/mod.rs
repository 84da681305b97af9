//! `tsd paper`: the paper's sections 3–5 end to end through the product path (FMU → frames →
//! firmware-core), written to `DIR/report.md` with a PNG and a CSV per figure and Table 2,
//! reconciled with the paper and followed by what the paper could not give.
//!
//! Crossings:
//! - Sections 3–4 (Fig. 3–5, 7, 8): three sensors, no noise, the centre track of the carpet,
//!   one crossing per damage level 0, 0.1 … 0.5.
//! - The quasi-static control: smooth road, 0.5 m/s, no noise, per damage level; where the
//!   indicators' (damaged − healthy) peaks without any dynamics.
//! - Sections 4.1 and 5 (Fig. 10–15, Table 2): a Monte Carlo grid ([`harness_core::campaign`]) of
//!   crossings on a track drawn per crossing, per run a healthy reference and one crossing per
//!   damage level, at each of the paper's two noise statements ([`crate::common::noise::NoiseBlock`]: eq. 13
//!   at 75 dB and 5 um), read by two layouts that are one TSD (the 3-sensor TSD is the
//!   5-sensor TSD's A, C, E): section 4.1's curvature without pitch on the 3-sensor TSD,
//!   section 5's kurtosis on the 5-sensor TSD. The first `--runs` (15) runs are the paper's
//!   repeated crossings (Fig. 12, 15, the normal-assumption Table 2); all `--mc-runs` (1000)
//!   give the empirical failure probabilities with confidence intervals.
//!
//! Everything is a function of `--seed`: the same seed gives the same report, figures and
//! tables bit for bit, whatever the thread count.
//!
//! Rooms: [`study`] (the study as data), [`compute`] (the computation, a function per part
//! of the report), [`outcome`] (what it computes), [`statistics`] (Table 2, location),
//! [`figures`], [`markdown`] (report.md) on `verdict` (its first section) and [`readings`]
//! (what both read off the outcome), this module (the run and its files). Below it
//! [`crate::common`] and the side studies; nothing outside this module imports it but `tsd`.

mod compute;
pub mod figures;
pub mod markdown;
pub mod outcome;
pub mod readings;
pub mod statistics;
pub mod study;
mod verdict;

/// The noise options of `tsd paper` (the studies' common noise statements).
pub use crate::common::noise::{NoiseBlock, PAPER_NOISE_STD_M, PAPER_SNR_DB};
pub use compute::compute;
pub use outcome::{BlockOutcome, Outcome, SignalReading};
pub use statistics::{LocationRow, TableRow};
pub use study::{Study, MC_RUNS, RUNS};

use crate::common::levels::LEVELS;
use crate::common::parallel::parallel_map;
use harness_core::engine::{Engine, EngineRequest, HarnessError};
use report::csv;
use report::plot;
use std::path::Path;
use std::time::Instant;

/// `tsd paper`: the study computed on `engine` and its outputs written into `out` (created).
pub fn run(study: &Study, engine: &EngineRequest, out: &Path) -> Result<(), HarnessError> {
    let started = Instant::now();
    std::fs::create_dir_all(out).map_err(|e| {
        HarnessError::field("out", format!(" {}: cannot create: {e}", out.display()))
    })?;
    plot::ensure_font().map_err(HarnessError::Runtime)?;
    let engine = Engine::load(&engine.resolve()?)?;
    let outcome = compute(&engine, study)?;
    let simulated = started.elapsed();
    write_outputs(out, study, &engine.describe(), &outcome, study.threads)?;
    if !study.quiet {
        eprintln!(
            "tsd paper: {} crossings simulated and processed in {:.2} s, figures and report in \
             {:.2} s; wrote {}",
            2 * LEVELS.len() + study.grid().groups() * study.grid().crossings_per_group(),
            simulated.as_secs_f64(),
            (started.elapsed() - simulated).as_secs_f64(),
            out.join("report.md").display()
        );
    }
    Ok(())
}

/// Writes report.md, table2.csv, location.csv, montecarlo.csv and every figure (PNG + CSV)
/// into `dir`.
pub fn write_outputs(
    dir: &Path,
    study: &Study,
    engine_desc: &str,
    o: &Outcome,
    threads: usize,
) -> Result<(), HarnessError> {
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text)
            .map_err(|e| HarnessError::Runtime(format!("{}: {e}", dir.join(name).display())))
    };
    let table: Vec<TableRow> = o.blocks.iter().flat_map(|b| b.table.clone()).collect();
    write(
        "table2.csv",
        &csv::write(&statistics::TABLE2_COLUMNS, &table),
    )?;
    write(
        "location.csv",
        &csv::write(&statistics::LOCATION_COLUMNS, &o.location),
    )?;
    write("montecarlo.csv", &o.monte_carlo_csv)?;
    for (name, text) in crate::sensitivity::csv_files(&o.sensitivity) {
        write(name, &text)?;
    }
    parallel_map(
        threads,
        &o.figures,
        || (),
        |_, f| {
            plot::write_figure(f, dir)
                .map(|_| ())
                .map_err(HarnessError::Runtime)
        },
    )?;
    write("report.md", &markdown::report(study, engine_desc, o))
}
