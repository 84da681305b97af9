//! `tsd detectability`: how small a crack, how much noise, how fast, how warm.
//!
//! For both indicators of the study — the time-shifted curvature without pitch on the 3-sensor
//! TSD (A, B, C at +2, 0, -2 m; section 4.1) and the time-shifted kurtosis on the 5-sensor TSD
//! (A .. E at +2 .. -2 m; section 5, eq. 14) — the probability of a failed diagnosis over a grid
//! of damage level x noise x speed x crack position x spread of Young's modulus, and the
//! **minimum detectable damage** of each cell.
//!
//! Crossings come from a [`harness_core::campaign`] grid, so sharding (`--shard K/N` + `tsd merge`),
//! bit-identity whatever the thread count and the shared 3/5-sensor crossings (the 3-sensor
//! TSD is the 5-sensor TSD's A, C, E) are the campaign's. Each cell (speed, noise sigma, crack
//! position, E spread) is one 3-sensor and one 5-sensor condition; each run of it is a group of
//! the healthy reference, a second healthy crossing (the noise floor) and one crossing per
//! damage level, each compared with the reference (RMS over the bridge of the difference of
//! the filtered indicators, as Fig. 12 / 15). Every crossing draws its carpet track, its noise
//! (`Noise::Std`, the same sigma on every sensor reading; the pitch channel sigma / axle
//! spacing) and its E from its own seed, the same in every cell (common random numbers: cells
//! differ by their condition, not by their draws).
//!
//! Failed diagnosis, counted over independent pairs as `tsd paper` does (run r of the lower
//! against run r + 1 of the higher, so the two values come from different references and
//! crossings), with a 95 % Wilson interval ([`stats::wilson_interval`]):
//! - *healthy vs damaged*: the noise-floor RMS (healthy crossing vs reference) of run r is at
//!   least the damaged RMS of run r + 1;
//! - *adjacent levels*: the RMS of the lower level (run r) is at least that of the next level
//!   (run r + 1).
//!
//! Minimum detectable damage of a cell: the smallest damage level from which on every level
//! has P(fail vs healthy) <= 0.05 ([`THRESHOLD`]), **not interpolated** (a grid level; none if
//! the largest level fails). Also given: the same with the Wilson upper bound <= 0.05
//! (confidently detectable) and a linear interpolation of P in the damage between the last
//! failing and the first passing level (from P = 0.5 at zero damage, where floor and "damaged"
//! RMS have one distribution, when the smallest level already passes).
//!
//! Grid: the noise x speed map at the first crack position and no E spread; the other crack
//! positions and the E spreads only at one speed (`--side-speed`, 20 m/s) x every noise, the
//! E spreads at the first crack position (13.5 m).
//!
//! Temperature, as a confounder, enters only through Young's modulus: every crossing (the
//! reference, the noise-floor crossing and each damaged crossing) gets
//! `E = E0 (1 + sigma_E z)`, z standard normal from its own seed
//! ([`campaign::youngs_factor`]), independently between crossings (they are made at different
//! temperatures); mass, geometry, crack and damping ratio stay fixed. Warmer means softer:
//! concrete's modulus falls by about 0.3 % per kelvin (CEB-FIP Model Code 1990, E(T) =
//! E(20 °C) (1.06 - 0.003 T / °C) for 0..80 °C), so sigma_E = 1 % is about 3 K between
//! crossings. Since f ~ sqrt(E), sigma_f ≈ sigma_E / 2. Magnitude: Peeters & De Roeck (2001),
//! "One-year monitoring of the Z24-Bridge: environmental effects versus damage events",
//! Earthquake Engng Struct. Dyn. 30:149-171, saw the natural frequencies of a concrete bridge
//! change by several per cent over a year with temperature (above 0 °C roughly linearly;
//! more below, where the asphalt stiffens): sigma_E = 3 % (sigma_f ≈ 1.5 %) is that seasonal
//! spread, 0.5-1 % crossings a few kelvin apart.
//!
//! Files: `settings` (the grid), `analysis` (probabilities, minimum detectable damage),
//! `tables` (CSVs), `figures`, `markdown` (detectability.md), `limits` (the minimum
//! detectable damage read back from a written directory, for the paper report's verdict);
//! this module writes them.

mod analysis;
mod figures;
mod limits;
mod markdown;
mod settings;
mod signature;
mod tables;

pub use analysis::*;
pub use figures::*;
pub use limits::*;
pub use markdown::*;
pub use settings::*;
pub use signature::*;
pub use tables::*;

/// The studied indicators; [`CellResult::studied`] indexes them.
pub use crate::common::studied::STUDIED;

use firmware_core::Indicator;
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::campaign::{self, Condition, Grid, Keep, Shard};
use harness_core::engine::{Engine, EngineRequest, HarnessError};
use harness_core::{atomic, journal};
use report::csv::{self as csvw, column, Column};
use report::fmt::{percent_trimmed, proportion_with_interval, um_fixed, um_shortest};
use report::plot::{self, Figure, GridAxis, HeatMap, Mark, Panel, Series};
use report::stats::{self, median};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Writes detectability.md, the CSVs and the figures into `dir`.
pub fn write_outputs(dir: &Path, o: &Outcome) -> Result<(), HarnessError> {
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text)
            .map_err(|e| HarnessError::Runtime(format!("{}: {e}", dir.join(name).display())))
    };
    write("campaign.csv", &o.campaign_csv)?;
    write("detectability.csv", &levels_csv(o))?;
    write("min_detectable.csv", &min_csv(o))?;
    for f in figures(o).iter().chain(signature_figure(o).as_ref()) {
        plot::write_figure(f, dir).map_err(HarnessError::Runtime)?;
    }
    write("detectability.md", &report(o))
}

/// One `tsd detectability` run.
#[derive(Clone, Debug)]
pub struct Job {
    pub settings: Settings,
    pub engine: EngineRequest,
    /// Output directory (created).
    pub out: PathBuf,
    /// Analyse this merged campaign CSV instead of simulating.
    pub from: Option<PathBuf>,
    /// Simulate only this piece of the grid and write its crossings to `out/campaign.csv`.
    pub shard: Option<Shard>,
    pub threads: usize,
    pub quiet: bool,
}

/// `tsd detectability`: the study simulated (or a shard of it, or analysed from a merged
/// campaign CSV) and its outputs written into `job.out`.
pub fn run(job: &Job) -> Result<(), HarnessError> {
    let a = job;
    let settings = &job.settings;
    std::fs::create_dir_all(&a.out).map_err(|e| {
        HarnessError::field("out", format!(" {}: cannot create: {e}", a.out.display()))
    })?;
    if let Some(from) = &a.from {
        let text = std::fs::read_to_string(from).map_err(|e| {
            HarnessError::field("from", format!(" {}: cannot read: {e}", from.display()))
        })?;
        let o = analyse(settings, &text)
            .map_err(|e| e.prefixed_field("from", &format!(" {}: ", from.display())))?;
        return write_outputs(&a.out, &o);
    }
    plot::ensure_font().map_err(HarnessError::Runtime)?;
    let engine = Engine::load(&a.engine.resolve()?)?;
    let threads = a.threads;
    if let Some(shard) = a.shard {
        let grid = settings.grid();
        let rows = simulate_rows(
            &engine,
            settings,
            Some((shard.index, shard.count)),
            threads,
            a.quiet,
        )?;
        let levels = grid.damage.len();
        let mut text = journal::shard_line(
            &journal::Identity::of(&grid),
            grid.seed,
            &format!("{}/{}", shard.index, shard.count),
            rows.len(),
            grid.groups() * levels,
        );
        text.push('\n');
        text.push_str(campaign::csv_header());
        text.push('\n');
        for r in rows {
            text.push_str(&r);
            text.push('\n');
        }
        let path = a.out.join("campaign.csv");
        atomic::write_atomically(&path, &text)?;
        if !a.quiet {
            eprintln!(
                "tsd detectability: shard {}/{} written to {} (merge all shards with `{}`, then \
                 `{}`)",
                shard.index,
                shard.count,
                path.display(),
                harness_core::user_commands::MERGE,
                harness_core::user_commands::DETECTABILITY_FROM_MERGED
            );
        }
        return Ok(());
    }
    let o = compute(&engine, settings, threads, a.quiet)?;
    write_outputs(&a.out, &o)?;
    if !a.quiet {
        eprintln!(
            "tsd detectability: {:.1} s; wrote {}",
            o.simulated_s.unwrap_or(0.0),
            a.out.join("detectability.md").display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(failures: usize, pairs: usize) -> Failures {
        Failures {
            failures,
            pairs,
            p: failures as f64 / pairs as f64,
            ci: stats::wilson_interval(failures, pairs, stats::Z95),
        }
    }

    #[test]
    fn pairs_are_run_r_against_run_r_plus_1() {
        // lower[r] >= higher[r + 1]: r = 0 (3 >= 2), r = 2 (5 >= 1, cyclic)
        let r = failed_pairs(&[3.0, 0.0, 5.0], &[1.0, 2.0, 9.0]);
        assert_eq!((r.failures, r.pairs), (2, 3));
        assert_eq!(failed_pairs(&[1.0], &[0.0]).pairs, 0);
    }

    #[test]
    fn minimum_detectable_damage_rules() {
        let d = [0.1, 0.2, 0.3];
        // fails, passes (0.04), passes: level 0.2; interpolated between (0.1, 0.5) and
        // (0.2, 0.04) at 0.05
        let m = min_detectable(&d, &[f(50, 100), f(4, 100), f(0, 100)], 0.05);
        assert_eq!(m.level, Some(0.2));
        let want = 0.1 + (0.5 - 0.05) / (0.5 - 0.04) * 0.1;
        assert!((m.interpolated.unwrap() - want).abs() < 1e-12);
        // 4 of 100: upper bound 0.098 > 0.05; 0 of 100: 0.037
        assert_eq!(m.confident, Some(0.3));
        // a failing level above a passing one moves the minimum up
        let m = min_detectable(&d, &[f(0, 100), f(10, 100), f(0, 100)], 0.05);
        assert_eq!(m.level, Some(0.3));
        // the smallest level passes: interpolated from P = 0.5 at zero damage
        let m = min_detectable(&d, &[f(0, 100), f(0, 100), f(0, 100)], 0.05);
        assert_eq!(m.level, Some(0.1));
        assert!((m.interpolated.unwrap() - 0.1 * 0.45 / 0.5).abs() < 1e-12);
        // the top fails: not detected
        let m = min_detectable(&d, &[f(0, 100), f(0, 100), f(30, 100)], 0.05);
        assert_eq!((m.level, m.interpolated, m.confident), (None, None, None));
    }

    /// The parser and the tables follow [`campaign::AXES`]: a line whose field of any axis
    /// is not the grid's is refused, and the cells read back from min_detectable.csv are the
    /// grid's.
    #[test]
    fn every_axis_is_parsed_and_written_back() {
        let s = Settings {
            damage: vec![0.1, 0.2],
            noise_std: vec![1e-6],
            speeds: vec![20.0],
            crack_positions: vec![13.5, 5.0],
            youngs_sigma: vec![0.0, 0.01],
            side_speed: 20.0,
            runs: 2,
            seed: 1,
        };
        let g = s.grid();
        let levels = g.damage.len();
        let compared = Some(harness_core::processing::Comparison {
            rms: 1e-6,
            peak_x: 13.0,
            samples: 1,
        });
        let rows: Vec<String> = (0..g.groups() * levels)
            .map(|index| {
                let (group, level) = (index / levels, index % levels);
                let (c, run) = g.group_coordinates(group);
                campaign::csv_row(&campaign::Row {
                    index,
                    condition: g.conditions[c],
                    run,
                    level,
                    damage: g.damage[level],
                    seed: g.crossing_params(group, Some(level)).seed,
                    reference_seed: g.crossing_params(group, None).seed,
                    comparison: [compared; 3],
                })
            })
            .collect();
        let text = |rows: &[String]| format!("{}\n{}\n", campaign::csv_header(), rows.join("\n"));
        let o = analyse(&s, &text(&rows)).unwrap();
        let l = Limits::parse(&min_csv(&o), &levels_csv(&o)).unwrap();
        let read: Vec<Condition> = l.rows.iter().map(|r| r.condition).collect();
        let cells: Vec<Condition> = o.results.iter().map(|r| r.cell.condition).collect();
        assert_eq!(read, cells);
        let names: Vec<&str> = campaign::csv_header().split(',').collect();
        for a in &campaign::AXES {
            let i = names.iter().position(|&n| n == a.column).unwrap();
            let mut bad = rows.clone();
            let mut fields: Vec<&str> = rows[levels + 1].split(',').collect();
            fields[i] = "7.0";
            bad[levels + 1] = fields.join(",");
            let e = analyse(&s, &text(&bad)).unwrap_err().to_string();
            assert!(
                e.contains("does not match this grid's condition"),
                "{}: {e}",
                a.column
            );
        }
    }

    #[test]
    fn grid_layout_and_settings_checks() {
        let s = Settings::full();
        let cells = s.cells();
        assert_eq!(cells.len(), 5 * 5 + 2 * 5 + 3 * 5);
        let g = s.grid();
        assert_eq!(g.conditions.len(), 2 * cells.len());
        assert_eq!(g.damage.len(), 9);
        assert_eq!(g.crossings_per_group(), 9);
        // every 3-sensor condition has its 5-sensor partner (one simulated crossing)
        for c in (0..g.conditions.len()).step_by(2) {
            assert_eq!(g.conditions[c].sensors, SensorLayout::Three);
            assert_eq!(
                g.five_sensor_partner(c * g.runs + 7),
                Some((c + 1) * g.runs + 7)
            );
        }
        // the noise floor is a healthy crossing of its own
        let p = g.crossing_params(0, Some(FLOOR_LEVEL));
        assert_eq!(p.damage, 0.0);
        assert_ne!(p.seed, g.crossing_params(0, None).seed);
        g.validate().unwrap();
        // The settings fields are named as fields (the binary writes them as its options).
        let mut bad = s.clone();
        bad.side_speed = 12.0;
        assert!(bad
            .check()
            .unwrap_err()
            .to_string()
            .starts_with("`side_speed` 12: must be one of `speeds` "));
        let mut bad = s.clone();
        bad.damage = vec![0.1, 0.05];
        assert!(bad
            .check()
            .unwrap_err()
            .to_string()
            .starts_with("`damage` "));
        let mut bad = s;
        bad.youngs_sigma = vec![0.0, 0.2];
        assert!(bad
            .check()
            .unwrap_err()
            .to_string()
            .starts_with("`youngs_sigma`: 0.2 is above"));
    }
}
