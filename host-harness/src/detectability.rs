//! `tsd detectability`: how small a crack, how much noise, how fast, how warm.
//!
//! For both indicators of the study — the time-shifted curvature without pitch on the 3-sensor
//! TSD (A, B, C at +2, 0, -2 m; section 4.1) and the time-shifted kurtosis on the 5-sensor TSD
//! (A .. E at +2 .. -2 m; section 5, eq. 14) — the probability of a failed diagnosis over a grid
//! of damage level x noise x speed x crack position x spread of Young's modulus, and the
//! **minimum detectable damage** of each cell.
//!
//! Crossings come from a [`crate::campaign`] grid, so sharding (`--shard K/N` + `tsd merge`),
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

use crate::campaign::{self, Condition, Grid, Keep};
use crate::cli::DetectabilityArgs;
use crate::csv::{self as csvw, column, Column};
use crate::engine::{Engine, EngineChoice, HarnessError};
use crate::journal;
use crate::paper::statistics::median;
use crate::plot::{self, Figure, GridAxis, HeatMap, Mark, Panel, Series};
use crate::stats;
use firmware_core::Indicator;
use fmu::model::{Noise, Params, RoadKind, SensorLayout};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// A cell passes when its probability of a failed diagnosis is at most this.
pub const THRESHOLD: f64 = 0.05;

/// One of the two studied indicators and the layout it is read on.
#[derive(Clone, Copy, Debug)]
pub struct Studied {
    pub indicator: Indicator,
    pub sensors: SensorLayout,
    /// Short name in CSVs and file names.
    pub key: &'static str,
    pub title: &'static str,
    /// Its RMS column in the campaign CSV.
    column: &'static str,
}

/// Curvature without pitch on 3 sensors (section 4.1), kurtosis on 5 (section 5), in this
/// order (condition `2 i + k` of cell `i` is indicator `k`).
pub const STUDIED: [Studied; 2] = [
    Studied {
        indicator: Indicator::CurvatureNoPitch,
        sensors: SensorLayout::Three,
        key: "curvature_no_pitch",
        title: "curvature without pitch (3 sensors, 2 m)",
        column: "rms_curvature_no_pitch",
    },
    Studied {
        indicator: Indicator::Kurtosis,
        sensors: SensorLayout::Five,
        key: "kurtosis",
        title: "kurtosis (5 sensors, 1 m)",
        column: "rms_kurtosis",
    },
];

/// Which part of the grid a cell belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Block {
    /// Noise x speed at the first crack position, no E spread.
    Map,
    /// Another crack position, at the side speed.
    Crack,
    /// An E spread, at the side speed and the first crack position.
    Youngs,
}

/// One cell of the grid: a sensor-independent condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// m/s.
    pub speed: f64,
    /// Noise standard deviation on every sensor reading, m.
    pub noise_std: f64,
    /// m from the left support.
    pub crack_position: f64,
    /// Relative standard deviation of Young's modulus between crossings.
    pub youngs_sigma: f64,
    pub block: Block,
}

/// What to compute.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Damage levels (crack depth ratio), > 0, increasing.
    pub damage: Vec<f64>,
    /// Noise standard deviations, m, increasing.
    pub noise_std: Vec<f64>,
    /// m/s, increasing.
    pub speeds: Vec<f64>,
    /// m; the first is the map's, the others are run at `side_speed`.
    pub crack_positions: Vec<f64>,
    /// Relative E spreads; the non-zero ones are run at `side_speed`, first crack position.
    pub youngs_sigma: Vec<f64>,
    /// m/s, one of `speeds`.
    pub side_speed: f64,
    /// Runs per cell (= independent pairs per probability).
    pub runs: usize,
    pub seed: u64,
}

impl Settings {
    /// The default study: 7 damage levels x 5 noises x 5 speeds, crack at 13.5 / 5 / 10 m,
    /// E spread 0 / 0.5 / 1 / 3 %, 240 runs per cell (50 cells, 108 000 simulated crossings).
    pub fn full() -> Settings {
        Settings {
            damage: vec![0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5],
            noise_std: vec![0.5e-6, 1e-6, 2e-6, 5e-6, 10e-6],
            speeds: vec![10.0, 15.0, 20.0, 25.0, 30.0],
            crack_positions: vec![13.5, 5.0, 10.0],
            youngs_sigma: vec![0.0, 0.005, 0.01, 0.03],
            side_speed: 20.0,
            runs: 240,
            seed: 2017,
        }
    }

    /// `--quick`: the same dimensions, fewer speeds, noises and runs (about a minute).
    pub fn quick() -> Settings {
        Settings {
            noise_std: vec![1e-6, 5e-6],
            speeds: vec![10.0, 20.0, 30.0],
            crack_positions: vec![13.5, 5.0],
            youngs_sigma: vec![0.0, 0.01],
            runs: 24,
            ..Settings::full()
        }
    }

    /// The settings of `tsd detectability`'s options (lists checked: non-empty, increasing,
    /// in range).
    pub fn from_args(a: &DetectabilityArgs) -> Result<Settings, HarnessError> {
        let mut s = if a.quick {
            Settings::quick()
        } else {
            Settings::full()
        };
        if let Some(d) = &a.damage {
            s.damage = d.0.clone();
        }
        if let Some(n) = &a.noise_std_um {
            s.noise_std = n.0.iter().map(|v| v * 1e-6).collect();
        }
        if let Some(v) = &a.speeds {
            s.speeds = v.0.clone();
        }
        if let Some(v) = &a.crack_positions {
            s.crack_positions = v.0.clone();
        }
        if let Some(v) = &a.youngs_sigma {
            s.youngs_sigma = v.0.clone();
        }
        if let Some(r) = a.runs {
            s.runs = r;
        }
        s.side_speed = a.side_speed;
        s.seed = a.seed;
        s.check()?;
        Ok(s)
    }

    /// Checks the lists (the model checks each crossing's ranges in [`Grid::validate`]).
    pub fn check(&self) -> Result<(), HarnessError> {
        let usage = |m: String| Err(HarnessError::Usage(m));
        let increasing = |name: &str, v: &[f64], lo: f64| -> Result<(), HarnessError> {
            if v.is_empty() || v.iter().any(|x| !x.is_finite() || *x < lo) {
                return usage(format!(
                    "{name}: expected a non-empty list of numbers >= {lo}"
                ));
            }
            if v.windows(2).any(|w| w[0] >= w[1]) {
                return usage(format!("{name}: expected increasing values, got {v:?}"));
            }
            Ok(())
        };
        increasing("--damage", &self.damage, f64::MIN_POSITIVE)?;
        increasing("--noise-std-um", &self.noise_std, f64::MIN_POSITIVE)?;
        increasing("--speeds", &self.speeds, f64::MIN_POSITIVE)?;
        let mut sigmas = self.youngs_sigma.clone();
        sigmas.sort_by(f64::total_cmp);
        increasing("--youngs-sigma", &sigmas, 0.0)?;
        if let Some(&s) = sigmas.last().filter(|&&s| s > campaign::YOUNGS_SIGMA_MAX) {
            return usage(format!(
                "--youngs-sigma: {s} is above {} (relative standard deviation)",
                campaign::YOUNGS_SIGMA_MAX
            ));
        }
        let mut cracks = self.crack_positions.clone();
        cracks.sort_by(f64::total_cmp);
        if cracks.is_empty() || cracks.windows(2).any(|w| w[0] == w[1]) {
            return usage("--crack-positions: expected distinct positions (m)".into());
        }
        if !self.speeds.contains(&self.side_speed) {
            return usage(format!(
                "--side-speed {}: must be one of --speeds {:?}",
                self.side_speed, self.speeds
            ));
        }
        if self.runs < 2 {
            return usage("--runs: expected at least 2 (pairs run r, run r + 1)".into());
        }
        Ok(())
    }

    /// The cells: the noise x speed map (speed-major), then the other crack positions, then
    /// the non-zero E spreads (noise-minor in both).
    pub fn cells(&self) -> Vec<Cell> {
        let crack = self.crack_positions[0];
        let mut cells = Vec::new();
        let mut push = |speed, crack_position, youngs_sigma, block| {
            for &noise_std in &self.noise_std {
                cells.push(Cell {
                    speed,
                    noise_std,
                    crack_position,
                    youngs_sigma,
                    block,
                });
            }
        };
        for &speed in &self.speeds {
            push(speed, crack, 0.0, Block::Map);
        }
        for &c in &self.crack_positions[1..] {
            push(self.side_speed, c, 0.0, Block::Crack);
        }
        for &s in self.youngs_sigma.iter().filter(|&&s| s != 0.0) {
            push(self.side_speed, crack, s, Block::Youngs);
        }
        cells
    }

    /// The campaign grid: per cell a 3-sensor and a 5-sensor condition; levels 0 (the
    /// reference), 0 (the noise floor), then the damage levels. The paper's road: ISO class-A
    /// carpet seeded by `seed`, track drawn per crossing.
    pub fn grid(&self) -> Grid {
        let base = Params {
            road: RoadKind::Iso,
            road_seed: self.seed & 0x7FFF_FFFF,
            track: None,
            ..Params::default()
        };
        let conditions = self
            .cells()
            .iter()
            .flat_map(|c| {
                STUDIED.map(|s| Condition {
                    sensors: s.sensors,
                    speed: c.speed,
                    noise: Noise::Std(c.noise_std),
                    crack_position: c.crack_position,
                    youngs_sigma: c.youngs_sigma,
                })
            })
            .collect();
        let mut damage = vec![0.0, 0.0];
        damage.extend(&self.damage);
        Grid {
            base,
            conditions,
            damage,
            runs: self.runs,
            seed: self.seed,
        }
    }
}

/// Level of the noise-floor crossing in [`Settings::grid`]; damage level i is `FIRST_DAMAGED + i`.
const FLOOR_LEVEL: usize = 1;
const FIRST_DAMAGED: usize = 2;

/// Failures among independent pairs and the 95 % Wilson interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Failures {
    pub failures: usize,
    pub pairs: usize,
    pub p: f64,
    pub ci: (f64, f64),
}

/// Pairs run r of `lower` with run r + 1 (cyclic) of `higher`: a failure when
/// `lower[r] >= higher[r + 1]`. Fewer than 2 runs give no pairs.
pub fn failed_pairs(lower: &[f64], higher: &[f64]) -> Failures {
    let n = lower.len().min(higher.len());
    let pairs = if n >= 2 { n } else { 0 };
    let failures = (0..pairs)
        .filter(|&r| lower[r] >= higher[(r + 1) % n])
        .count();
    Failures {
        failures,
        pairs,
        p: if pairs == 0 {
            f64::NAN
        } else {
            failures as f64 / pairs as f64
        },
        ci: stats::wilson_interval(failures, pairs, stats::Z95),
    }
}

/// Minimum detectable damage of a cell (crack depth ratios; `None`: not detected up to the
/// largest level).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinDetectable {
    /// The smallest grid level from which every level has P(fail vs healthy) <= threshold.
    pub level: Option<f64>,
    /// The same with the Wilson upper bound <= threshold.
    pub confident: Option<f64>,
    /// Linear interpolation of P in the damage at the threshold, between the last failing
    /// and the first passing level ((0, 0.5) below the smallest level).
    pub interpolated: Option<f64>,
}

/// The minimum detectable damage of `damage` levels with failure estimates `vs_healthy`.
pub fn min_detectable(damage: &[f64], vs_healthy: &[Failures], threshold: f64) -> MinDetectable {
    let first_passing = |pass: &dyn Fn(&Failures) -> bool| -> Option<usize> {
        let last_failing = vs_healthy.iter().rposition(|f| !pass(f));
        match last_failing {
            None => Some(0),
            Some(l) if l + 1 < damage.len() => Some(l + 1),
            Some(_) => None,
        }
    };
    let level = first_passing(&|f| f.p <= threshold);
    let confident = first_passing(&|f| f.ci.1 <= threshold);
    let interpolated = level.map(|l| {
        let (d0, p0) = if l == 0 {
            (0.0, 0.5)
        } else {
            (damage[l - 1], vs_healthy[l - 1].p)
        };
        let (d1, p1) = (damage[l], vs_healthy[l].p);
        if p0 <= threshold || p0 == p1 {
            d1
        } else {
            d0 + (p0 - threshold) / (p0 - p1) * (d1 - d0)
        }
    });
    MinDetectable {
        level: level.map(|l| damage[l]),
        confident: confident.map(|l| damage[l]),
        interpolated,
    }
}

/// One indicator in one cell.
#[derive(Clone, Debug)]
pub struct CellResult {
    /// Index into [`STUDIED`].
    pub studied: usize,
    pub cell: Cell,
    /// Noise-floor RMS per run, m.
    pub floor: Vec<f64>,
    /// RMS per damage level and run, m.
    pub rms: Vec<Vec<f64>>,
    /// Per damage level.
    pub vs_healthy: Vec<Failures>,
    /// Per adjacent pair (level i vs i + 1).
    pub adjacent: Vec<Failures>,
    pub min: MinDetectable,
}

/// Everything the outputs need.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub settings: Settings,
    pub results: Vec<CellResult>,
    /// Every crossing, `tsd campaign` CSV (what `tsd merge` of the shards gives).
    pub campaign_csv: String,
    /// Wall time of the simulation, s (`None` when analysed from a file).
    pub simulated_s: Option<f64>,
    pub engine: String,
}

/// Groups of shard `k` of `n` (1-based; all for `None`): the campaign's rule (by unit).
fn shard_groups(grid: &Grid, shard: Option<(usize, usize)>) -> Vec<usize> {
    (0..grid.groups())
        .filter(|&g| shard.is_none_or(|(k, n)| grid.unit_of(g) % n == k - 1))
        .collect()
}

/// Simulates the groups of one shard (`None`: all) and returns their campaign CSV rows (in
/// index order, no header).
pub fn simulate_rows(
    engine: &Engine,
    settings: &Settings,
    shard: Option<(usize, usize)>,
    threads: usize,
    quiet: bool,
) -> Result<Vec<String>, HarnessError> {
    let grid = settings.grid();
    grid.validate()?;
    let groups = shard_groups(&grid, shard);
    let bar = campaign::progress_bar(
        groups.len() * grid.crossings_per_group(),
        quiet,
        "detectability",
    );
    let results = campaign::run_groups(engine, &grid, &groups, threads, &|_| Keep::Nothing, &bar)?;
    bar.finish_and_clear();
    Ok(results
        .iter()
        .flat_map(|g| g.rows.iter().map(campaign::csv_row))
        .collect())
}

/// Runs the whole study (no files written).
pub fn compute(
    engine: &Engine,
    settings: &Settings,
    threads: usize,
    quiet: bool,
) -> Result<Outcome, HarnessError> {
    let started = Instant::now();
    let rows = simulate_rows(engine, settings, None, threads, quiet)?;
    let simulated = started.elapsed().as_secs_f64();
    let mut text = String::from(campaign::CSV_HEADER);
    text.push('\n');
    for r in rows {
        text.push_str(&r);
        text.push('\n');
    }
    let mut o = analyse(settings, &text)?;
    o.simulated_s = Some(simulated);
    o.engine = engine.describe();
    Ok(o)
}

/// Analyses a campaign CSV of `settings`' grid (every crossing; what [`compute`] or `tsd
/// merge` of the shards writes). Every row is checked against the grid (index, layout, speed,
/// noise, crack position, E spread, seed).
pub fn analyse(settings: &Settings, csv_text: &str) -> Result<Outcome, HarnessError> {
    settings.check()?;
    let grid = settings.grid();
    let levels = grid.damage.len();
    let usage = |m: String| HarnessError::Usage(m);
    let mut lines = csv_text.lines();
    let header = lines.next().unwrap_or("");
    if journal::parse_shard_line(header).is_some() {
        return Err(usage(
            "the campaign CSV is one shard: `tsd merge` all shards first, then analyse the \
             merged file"
                .into(),
        ));
    }
    if header != campaign::CSV_HEADER {
        return Err(usage(
            "not a campaign CSV of this tsd (its first line must be the campaign header)".into(),
        ));
    }
    let names: Vec<&str> = header.split(',').collect();
    let col = |name: &str| names.iter().position(|&n| n == name).unwrap_or(usize::MAX);
    let (c_index, c_sensors, c_speed, c_noise, c_crack, c_sigma, c_seed) = (
        col("index"),
        col("sensors"),
        col("speed"),
        col("noise_std"),
        col("crack_position"),
        col("youngs_sigma"),
        col("seed"),
    );
    let rms_cols = STUDIED.map(|s| col(s.column));
    let mut values = vec![f64::NAN; grid.groups() * levels];
    let mut seen = vec![false; values.len()];
    for (n, line) in lines.enumerate() {
        if line.is_empty() {
            continue;
        }
        let line_no = n + 2;
        let f: Vec<&str> = line.split(',').collect();
        let bad = |what: &str| {
            usage(format!(
                "campaign CSV line {line_no}: {what} (was it written with other detectability \
                 options? rerun with the same --damage/--noise-std-um/--speeds/\
                 --crack-positions/--youngs-sigma/--side-speed/--runs/--seed)"
            ))
        };
        let num = |c: usize| f.get(c).and_then(|v| v.parse::<f64>().ok());
        let index = f
            .get(c_index)
            .and_then(|v| v.parse::<usize>().ok())
            .ok_or_else(|| bad("no crossing index"))?;
        if index >= values.len() || seen[index] {
            return Err(bad(&format!(
                "crossing index {index} is not in this grid or twice"
            )));
        }
        let (group, level) = (index / levels, index % levels);
        let (c, _) = grid.group_coordinates(group);
        let cond = grid.conditions[c];
        let p = grid.crossing_params(group, Some(level));
        let expected = [
            (c_sensors, cond.sensors.count() as f64),
            (c_speed, cond.speed),
            (
                c_noise,
                match cond.noise {
                    Noise::Std(s) => s,
                    _ => f64::NAN,
                },
            ),
            (c_crack, cond.crack_position),
            (c_sigma, cond.youngs_sigma),
            (c_seed, p.seed as f64),
        ];
        if expected.iter().any(|&(col, v)| num(col) != Some(v)) {
            return Err(bad(&format!(
                "crossing {index} does not match this grid's condition or seed"
            )));
        }
        seen[index] = true;
        if level == 0 {
            continue;
        }
        let k = c % STUDIED.len();
        values[index] =
            num(rms_cols[k]).ok_or_else(|| bad(&format!("no {} value", STUDIED[k].column)))?;
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(usage(format!(
            "the campaign CSV lacks crossings (first missing index {missing}; {} of {} present): \
             merge every shard",
            seen.iter().filter(|s| **s).count(),
            seen.len()
        )));
    }
    let mut results = Vec::new();
    for (i, cell) in settings.cells().into_iter().enumerate() {
        for (k, _) in STUDIED.iter().enumerate() {
            let c = STUDIED.len() * i + k;
            let per_run = |level: usize| -> Vec<f64> {
                (0..grid.runs)
                    .map(|r| values[(c * grid.runs + r) * levels + level])
                    .collect()
            };
            let floor = per_run(FLOOR_LEVEL);
            let rms: Vec<Vec<f64>> = (0..settings.damage.len())
                .map(|l| per_run(FIRST_DAMAGED + l))
                .collect();
            let vs_healthy: Vec<Failures> = rms.iter().map(|x| failed_pairs(&floor, x)).collect();
            let adjacent = rms.windows(2).map(|w| failed_pairs(&w[0], &w[1])).collect();
            let min = min_detectable(&settings.damage, &vs_healthy, THRESHOLD);
            results.push(CellResult {
                studied: k,
                cell,
                floor,
                rms,
                vs_healthy,
                adjacent,
                min,
            });
        }
    }
    Ok(Outcome {
        settings: settings.clone(),
        results,
        campaign_csv: csv_text.to_owned(),
        simulated_s: None,
        engine: String::new(),
    })
}

// ---- tables --------------------------------------------------------------------------------

fn block_name(b: Block) -> &'static str {
    match b {
        Block::Map => "map",
        Block::Crack => "crack_position",
        Block::Youngs => "youngs_sigma",
    }
}

/// One row of detectability.csv: an indicator, a cell, a damage level.
struct LevelRow<'a> {
    r: &'a CellResult,
    level: usize,
    damage: f64,
}

fn opt(v: Option<f64>) -> String {
    csvw::opt_float(v)
}

fn level_columns<'a>() -> [Column<LevelRow<'a>>; 17] {
    [
        column("indicator", |x| STUDIED[x.r.studied].key.to_owned()),
        column("block", |x| block_name(x.r.cell.block).to_owned()),
        column("speed", |x| csvw::float(x.r.cell.speed)),
        column("noise_std", |x| csvw::float(x.r.cell.noise_std)),
        column("crack_position", |x| csvw::float(x.r.cell.crack_position)),
        column("youngs_sigma", |x| csvw::float(x.r.cell.youngs_sigma)),
        column("damage", |x| csvw::float(x.damage)),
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
    ]
}

const MIN_COLUMNS: [Column<CellResult>; 9] = [
    column("indicator", |r| STUDIED[r.studied].key.to_owned()),
    column("block", |r| block_name(r.cell.block).to_owned()),
    column("speed", |r| csvw::float(r.cell.speed)),
    column("noise_std", |r| csvw::float(r.cell.noise_std)),
    column("crack_position", |r| csvw::float(r.cell.crack_position)),
    column("youngs_sigma", |r| csvw::float(r.cell.youngs_sigma)),
    column("min_detectable", |r| opt(r.min.level)),
    column("min_detectable_confident", |r| opt(r.min.confident)),
    column("min_detectable_interpolated", |r| opt(r.min.interpolated)),
];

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
    csvw::write(&MIN_COLUMNS, &o.results)
}

// ---- figures -------------------------------------------------------------------------------

/// One plotted series' points, (x, y).
type Points = Vec<(f64, f64)>;

/// Which cells one row of a table summarises.
type CellFilter = Box<dyn Fn(&Cell) -> bool>;

fn find(o: &Outcome, k: usize, pred: impl Fn(&Cell) -> bool) -> Vec<&CellResult> {
    o.results
        .iter()
        .filter(|r| r.studied == k && pred(&r.cell))
        .collect()
}

fn um(v: f64) -> String {
    format!("{}", v * 1e6)
}

fn pct(v: f64) -> String {
    let s = format!("{:.1}", v * 100.0);
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

fn map_cell(o: &Outcome, k: usize, speed: f64, noise: f64) -> Option<&CellResult> {
    o.results.iter().find(|r| {
        r.studied == k
            && r.cell.block == Block::Map
            && r.cell.speed == speed
            && r.cell.noise_std == noise
    })
}

/// Min detectable (interpolated) against noise, one series per `label(cell)` of the cells
/// `pred` selects.
fn min_vs_noise_panel(
    o: &Outcome,
    k: usize,
    title: &str,
    pred: impl Fn(&Cell) -> bool,
    key: impl Fn(&Cell) -> (f64, String),
) -> Panel {
    let mut panel = Panel::new(
        title,
        "noise standard deviation (um)",
        "minimum detectable damage, interpolated (%)",
        100.0,
    );
    panel.x_scale = 1e6;
    panel.x_log = true;
    // (key value, series name, points)
    let mut groups: Vec<(f64, String, Points)> = Vec::new();
    for r in find(o, k, pred) {
        let (kv, name) = key(&r.cell);
        let entry = match groups.iter_mut().position(|g| g.0 == kv) {
            Some(i) => &mut groups[i],
            None => {
                groups.push((kv, name, Vec::new()));
                groups.last_mut().expect("just pushed")
            }
        };
        if let Some(d) = r.min.interpolated {
            entry.2.push((r.cell.noise_std, d));
        }
    }
    groups.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, name, points) in groups {
        panel.series.push(Series {
            name,
            points,
            mark: Mark::Line,
        });
    }
    panel
}

/// The figures: heat map, curves, P(fail) against damage, E spread, crack position.
pub fn figures(o: &Outcome) -> Vec<Figure> {
    let s = &o.settings;
    let top = s.damage.last().copied().unwrap_or(f64::NAN);
    let heat = STUDIED
        .iter()
        .enumerate()
        .map(|(k, st)| {
            let values = s
                .speeds
                .iter()
                .map(|&v| {
                    s.noise_std
                        .iter()
                        .map(|&n| {
                            map_cell(o, k, v, n)
                                .and_then(|r| r.min.level)
                                .unwrap_or(f64::NAN)
                        })
                        .collect()
                })
                .collect();
            let mut h = HeatMap::new(
                GridAxis::Categories(s.noise_std.iter().map(|&n| um(n)).collect()),
                GridAxis::Categories(s.speeds.iter().map(|v| format!("{v}")).collect()),
                values,
                "minimum detectable damage (%)",
            );
            h.value_scale = 100.0;
            h.value_range = Some((0.0, top));
            h.cell_text = true;
            h.nan_label = format!("not detected up to {} %", pct(top));
            Panel::heat(
                &format!(
                    "{}: smallest level with P(fail vs healthy) <= {THRESHOLD}, crack {} m",
                    st.title, s.crack_positions[0]
                ),
                "noise standard deviation (um)",
                "speed (m/s)",
                h,
            )
        })
        .collect();
    let curves = (0..STUDIED.len())
        .map(|k| {
            min_vs_noise_panel(
                o,
                k,
                &format!("{}; one line per speed", STUDIED[k].title),
                |c| c.block == Block::Map,
                |c| (c.speed, format!("{} m/s", c.speed)),
            )
        })
        .collect();
    let pfail = (0..STUDIED.len())
        .map(|k| {
            let mut panel = Panel::new(
                &format!(
                    "{} at {} m/s; one line per noise sigma",
                    STUDIED[k].title, s.side_speed
                ),
                "damage (%)",
                "P(fail vs healthy)",
                1.0,
            );
            panel.x_scale = 100.0;
            for r in find(o, k, |c| c.block == Block::Map && c.speed == s.side_speed) {
                panel.series.push(Series {
                    name: format!("{} um", um(r.cell.noise_std)),
                    points: s
                        .damage
                        .iter()
                        .zip(&r.vs_healthy)
                        .map(|(&d, f)| (d, f.p))
                        .collect(),
                    mark: Mark::Line,
                });
            }
            panel.series.push(Series {
                name: format!("threshold {THRESHOLD}"),
                points: vec![(s.damage[0], THRESHOLD), (top, THRESHOLD)],
                mark: Mark::Dashed,
            });
            panel
        })
        .collect();
    let crack0 = s.crack_positions[0];
    let youngs = (0..STUDIED.len())
        .map(|k| {
            min_vs_noise_panel(
                o,
                k,
                &format!(
                    "{} at {} m/s, crack {crack0} m; one line per E spread",
                    STUDIED[k].title, s.side_speed
                ),
                |c| c.speed == s.side_speed && c.crack_position == crack0,
                |c| (c.youngs_sigma, format!("sigma_E {} %", pct(c.youngs_sigma))),
            )
        })
        .collect();
    let cracks = (0..STUDIED.len())
        .map(|k| {
            min_vs_noise_panel(
                o,
                k,
                &format!(
                    "{} at {} m/s; one line per crack position",
                    STUDIED[k].title, s.side_speed
                ),
                |c| c.speed == s.side_speed && c.youngs_sigma == 0.0,
                |c| (c.crack_position, format!("crack {} m", c.crack_position)),
            )
        })
        .collect();
    let figure = |stem: &str, title: String, panels| Figure {
        stem: stem.into(),
        title,
        panels,
    };
    vec![
        figure(
            "detectability_map",
            format!(
                "Minimum detectable damage (grid level), noise x speed, {} runs per cell",
                s.runs
            ),
            heat,
        ),
        figure(
            "detectability_curves",
            "Minimum detectable damage against noise (interpolated at P = 0.05)".into(),
            curves,
        ),
        figure(
            "detectability_pfail",
            "Probability of a failed diagnosis, healthy vs damaged".into(),
            pfail,
        ),
        figure(
            "detectability_temperature",
            "Temperature as confounder: spread of Young's modulus between crossings".into(),
            youngs,
        ),
        figure(
            "detectability_crack_position",
            "Crack position".into(),
            cracks,
        ),
    ]
}

// ---- report --------------------------------------------------------------------------------

fn fmt_min(v: Option<f64>, top: f64) -> String {
    match v {
        Some(d) => format!("{} %", pct(d)),
        None => format!("> {} %", pct(top)),
    }
}

fn fmt_p(f: &Failures) -> String {
    if f.failures == 0 {
        format!("0 (< {:.3})", f.ci.1)
    } else {
        format!("{:.3} [{:.3}, {:.3}]", f.p, f.ci.0, f.ci.1)
    }
}

/// The detectability section as markdown (tables, figure links, method); figure and CSV
/// links are `link_prefix` + file name (e.g. `"detectability/"` when the files are in that
/// subdirectory of the report's, `""` next to it). Headings start at `###`.
pub fn markdown_section(o: &Outcome, link_prefix: &str) -> String {
    let s = &o.settings;
    let top = *s.damage.last().unwrap_or(&f64::NAN);
    let mut m = String::new();
    let link = |name: &str| format!("{link_prefix}{name}");
    let _ = writeln!(
        m,
        "Probability of a failed diagnosis and minimum detectable damage for the curvature \
         without pitch (3-sensor TSD, A, B, C at +2, 0, -2 m) and the kurtosis (5-sensor TSD, \
         A .. E at +2 .. -2 m; the 3-sensor TSD is its A, C, E, so one crossing serves both). \
         Damage {} %; noise sigma {} um on every sensor reading (absolute, `Noise::Std`); \
         speeds {} m/s; crack at {} m; {} runs per cell (= independent pairs per \
         probability).\n",
        s.damage
            .iter()
            .map(|&d| pct(d))
            .collect::<Vec<_>>()
            .join(", "),
        s.noise_std
            .iter()
            .map(|&n| um(n))
            .collect::<Vec<_>>()
            .join(", "),
        s.speeds
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        s.crack_positions[0],
        s.runs
    );
    let _ = writeln!(
        m,
        "Other crack positions ({} m) and the spreads of Young's modulus between crossings \
         (sigma_E {} %) are run at {} m/s only, for every noise; the E spreads with the crack \
         at {} m.\n",
        s.crack_positions[1..]
            .iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        s.youngs_sigma
            .iter()
            .map(|&v| pct(v))
            .collect::<Vec<_>>()
            .join(", "),
        s.side_speed,
        s.crack_positions[0]
    );
    let _ = writeln!(m, "**Method.** {}\n", METHOD);
    let _ = writeln!(m, "**Temperature.** {}\n", TEMPERATURE);
    // Minimum detectable damage, noise x speed.
    for (k, st) in STUDIED.iter().enumerate() {
        let _ = writeln!(
            m,
            "### Minimum detectable damage: {}\n\nGrid level (interpolated; confident = Wilson \
             upper bound <= {THRESHOLD}):\n",
            st.title
        );
        let _ = write!(m, "| speed \\ noise |");
        for &n in &s.noise_std {
            let _ = write!(m, " {} um |", um(n));
        }
        let _ = write!(m, "\n|---|");
        for _ in &s.noise_std {
            let _ = write!(m, "---|");
        }
        m.push('\n');
        for &v in &s.speeds {
            let _ = write!(m, "| {v} m/s |");
            for &n in &s.noise_std {
                let cell = map_cell(o, k, v, n);
                let _ = write!(
                    m,
                    " {} |",
                    cell.map_or("-".to_owned(), |r| format!(
                        "{} ({}; {})",
                        fmt_min(r.min.level, top),
                        r.min
                            .interpolated
                            .map_or("-".to_owned(), |d| format!("{:.1}", d * 100.0)),
                        fmt_min(r.min.confident, top)
                    ))
                );
            }
            m.push('\n');
        }
        m.push('\n');
    }
    let _ = writeln!(
        m,
        "![min detectable map]({}) ![min detectable curves]({})\n",
        link("detectability_map.png"),
        link("detectability_curves.png")
    );
    // Temperature and crack position.
    let _ = writeln!(
        m,
        "### Temperature and crack position ({} m/s)\n\nMinimum detectable damage (grid \
         level):\n",
        s.side_speed
    );
    let _ = write!(m, "| indicator | condition |");
    for &n in &s.noise_std {
        let _ = write!(m, " {} um |", um(n));
    }
    let _ = write!(m, "\n|---|---|");
    for _ in &s.noise_std {
        let _ = write!(m, "---|");
    }
    m.push('\n');
    let crack0 = s.crack_positions[0];
    for (k, st) in STUDIED.iter().enumerate() {
        let mut rowset: Vec<(String, CellFilter)> = Vec::new();
        let mut sigmas = s.youngs_sigma.clone();
        if !sigmas.contains(&0.0) {
            sigmas.insert(0, 0.0);
        }
        for sig in sigmas {
            rowset.push((
                format!("crack {crack0} m, sigma_E {} %", pct(sig)),
                Box::new(move |c: &Cell| c.crack_position == crack0 && c.youngs_sigma == sig),
            ));
        }
        for &cp in &s.crack_positions[1..] {
            rowset.push((
                format!("crack {cp} m, sigma_E 0 %"),
                Box::new(move |c: &Cell| c.crack_position == cp && c.youngs_sigma == 0.0),
            ));
        }
        for (label, pred) in rowset {
            let _ = write!(m, "| {} | {label} |", st.key);
            for &n in &s.noise_std {
                let r = o.results.iter().find(|r| {
                    r.studied == k
                        && r.cell.speed == s.side_speed
                        && r.cell.noise_std == n
                        && pred(&r.cell)
                });
                let _ = write!(
                    m,
                    " {} |",
                    r.map_or("-".to_owned(), |r| fmt_min(r.min.level, top))
                );
            }
            m.push('\n');
        }
    }
    let _ = writeln!(
        m,
        "\n![temperature]({}) ![crack position]({})\n",
        link("detectability_temperature.png"),
        link("detectability_crack_position.png")
    );
    // P(fail) tables at the side speed.
    for (k, st) in STUDIED.iter().enumerate() {
        let _ = writeln!(
            m,
            "### P(failed diagnosis), {} at {} m/s, crack {crack0} m\n\nHealthy vs damaged, \
             then adjacent levels (lower vs next); 0 failures: the Wilson upper bound.\n",
            st.title, s.side_speed
        );
        let _ = write!(m, "| noise | vs |");
        for &d in &s.damage {
            let _ = write!(m, " {} % |", pct(d));
        }
        let _ = write!(m, "\n|---|---|");
        for _ in &s.damage {
            let _ = write!(m, "---|");
        }
        m.push('\n');
        for &n in &s.noise_std {
            let Some(r) = map_cell(o, k, s.side_speed, n) else {
                continue;
            };
            let _ = write!(m, "| {} um | healthy |", um(n));
            for f in &r.vs_healthy {
                let _ = write!(m, " {} |", fmt_p(f));
            }
            let _ = write!(m, "\n| {} um | next |", um(n));
            for f in &r.adjacent {
                let _ = write!(m, " {} |", fmt_p(f));
            }
            m.push_str(" |\n");
        }
        m.push('\n');
    }
    let _ = writeln!(
        m,
        "![P(fail)]({})\n\nData: [`min_detectable.csv`]({}), [`detectability.csv`]({}) (every \
         cell and level: failures, pairs, Wilson bounds, median RMS), [`campaign.csv`]({}) \
         (every crossing, the `tsd campaign` format), and the CSV behind each figure.",
        link("detectability_pfail.png"),
        link("min_detectable.csv"),
        link("detectability.csv"),
        link("campaign.csv")
    );
    m
}

/// How the probabilities and the minimum are obtained (report text).
const METHOD: &str = "Each run of a cell is a healthy reference crossing, a second healthy \
crossing (the noise floor) and one crossing per damage level, each on a carpet track drawn \
for it and with its own noise; each is compared with the reference as in Fig. 12 / 15 (RMS \
over the bridge of the difference of the Butterworth-filtered indicators). A *healthy vs \
damaged* diagnosis fails when the noise-floor RMS of run r is at least the damaged RMS of run \
r + 1; an *adjacent levels* diagnosis when the lower level's RMS of run r is at least the next \
level's of run r + 1 (pairs of different runs: independent values, as `tsd paper`'s Monte \
Carlo). Probabilities are failures / pairs with a 95 % Wilson interval. The minimum detectable \
damage is the smallest damage level from which on every level has P(fail vs healthy) <= 0.05 \
(a grid level, not interpolated; \"confident\": the Wilson upper bound <= 0.05; the \
interpolated value is linear in P between the last failing and the first passing level, from \
P = 0.5 at zero damage). All cells use the same seeds per run and level (common random \
numbers), so differences between cells are differences of condition.";

/// The temperature model (report text; the module docs say the same).
const TEMPERATURE: &str = "Temperature enters through Young's modulus only: every crossing \
(reference, noise floor, each damaged crossing) gets E = E0 (1 + sigma_E z) with z standard \
normal drawn from its own seed, independently between crossings; mass, geometry, crack and \
damping ratio stay fixed. Warmer means softer: concrete's modulus falls by about 0.3 % per \
kelvin (CEB-FIP Model Code 1990: E(T) = E(20 °C) (1.06 - 0.003 T/°C), 0 to 80 °C), so \
sigma_E = 1 % is about 3 K between crossings; f ~ sqrt(E), so sigma_f is about sigma_E / 2. \
Magnitude: Peeters & De Roeck (2001, Earthquake Engng Struct. Dyn. 30:149-171, one year of \
the Z24 bridge) report natural frequencies changing by several per cent over a year with \
temperature; sigma_E = 3 % (sigma_f about 1.5 %) is that seasonal spread, 0.5-1 % crossings a \
few kelvin apart.";

/// The whole detectability.md.
pub fn report(o: &Outcome) -> String {
    let mut m =
        String::from("# Detectability: how small a crack, how much noise, how fast, how warm\n\n");
    if let Some(t) = o.simulated_s {
        let g = o.settings.grid();
        let _ = writeln!(
            m,
            "{} crossings simulated ({} cells x 2 layouts from one crossing each, {} runs, {} \
             crossings per run) in {:.0} s; engine: {}; seed {}.\n",
            g.groups() / 2 * g.crossings_per_group(),
            o.settings.cells().len(),
            o.settings.runs,
            g.crossings_per_group(),
            t,
            o.engine,
            o.settings.seed
        );
    }
    m.push_str(&markdown_section(o, ""));
    m
}

/// Writes detectability.md, the CSVs and the figures into `dir`.
pub fn write_outputs(dir: &Path, o: &Outcome) -> Result<(), HarnessError> {
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text)
            .map_err(|e| HarnessError::Runtime(format!("{}: {e}", dir.join(name).display())))
    };
    write("campaign.csv", &o.campaign_csv)?;
    write("detectability.csv", &levels_csv(o))?;
    write("min_detectable.csv", &min_csv(o))?;
    for f in figures(o) {
        plot::write_figure(&f, dir).map_err(HarnessError::Runtime)?;
    }
    write("detectability.md", &report(o))
}

/// `tsd detectability`.
pub fn run(a: &DetectabilityArgs) -> Result<(), HarnessError> {
    let settings = Settings::from_args(a)?;
    std::fs::create_dir_all(&a.out).map_err(|e| {
        HarnessError::Usage(format!("--out {}: cannot create: {e}", a.out.display()))
    })?;
    if let Some(from) = &a.from {
        let text = std::fs::read_to_string(from).map_err(|e| {
            HarnessError::Usage(format!("--from {}: cannot read: {e}", from.display()))
        })?;
        let o = analyse(&settings, &text)
            .map_err(|e| HarnessError::Usage(format!("--from {}: {e}", from.display())))?;
        return write_outputs(&a.out, &o);
    }
    plot::ensure_font().map_err(HarnessError::Runtime)?;
    let engine = Engine::load(&EngineChoice::from_cli(
        a.engine.fmu.clone(),
        a.engine.in_process,
    ))?;
    let threads = campaign::thread_count(a.threads);
    if let Some(shard) = a.shard {
        let grid = settings.grid();
        let rows = simulate_rows(
            &engine,
            &settings,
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
        text.push_str(campaign::CSV_HEADER);
        text.push('\n');
        for r in rows {
            text.push_str(&r);
            text.push('\n');
        }
        let path = a.out.join("campaign.csv");
        journal::write_atomically(&path, &text)?;
        if !a.quiet {
            eprintln!(
                "tsd detectability: shard {}/{} written to {} (merge all shards with `tsd \
                 merge`, then `tsd detectability --from MERGED.csv`)",
                shard.index,
                shard.count,
                path.display()
            );
        }
        return Ok(());
    }
    let o = compute(&engine, &settings, threads, a.quiet)?;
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
        let mut bad = s.clone();
        bad.side_speed = 12.0;
        assert!(bad
            .check()
            .unwrap_err()
            .to_string()
            .contains("--side-speed"));
        let mut bad = s.clone();
        bad.damage = vec![0.1, 0.05];
        assert!(bad.check().unwrap_err().to_string().contains("--damage"));
        let mut bad = s;
        bad.youngs_sigma = vec![0.0, 0.2];
        assert!(bad
            .check()
            .unwrap_err()
            .to_string()
            .contains("--youngs-sigma"));
    }
}
