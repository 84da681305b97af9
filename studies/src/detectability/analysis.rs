//! Failure probabilities and minimum detectable damage from the crossings' comparisons.

use super::*;
use harness_core::clean::CleanCrossings;
use harness_core::error::Message;

/// Level of the noise-floor crossing in [`Settings::grid`]; damage level i is `FIRST_DAMAGED + i`.
pub(super) const FLOOR_LEVEL: usize = 1;
pub(super) const FIRST_DAMAGED: usize = 2;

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
    /// Distinct noiseless crossings the engine simulated (`None` when analysed from a file;
    /// each once while the cache holds it);
    /// every crossing of the grid is one of them with its own noise, processed on its own.
    pub distinct_simulated: Option<u64>,
    pub engine: String,
    /// The crack's signature per speed ([`signatures`]; empty when analysed from a file).
    pub signature: Vec<Signature>,
}

/// Groups of shard `k` of `n` (1-based; all for `None`): the campaign's rule (by unit).
pub(super) fn shard_groups(grid: &Grid, shard: Option<(usize, usize)>) -> Vec<usize> {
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
    simulate_rows_counted(engine, settings, shard, threads, quiet).map(|(rows, _)| rows)
}

/// [`simulate_rows`] and the number of distinct noiseless crossings.
fn simulate_rows_counted(
    engine: &Engine,
    settings: &Settings,
    shard: Option<(usize, usize)>,
    threads: usize,
    quiet: bool,
) -> Result<(Vec<String>, u64), HarnessError> {
    let grid = settings.grid();
    grid.validate()?;
    let groups = shard_groups(&grid, shard);
    let bar = campaign::progress_bar(
        groups.len() * grid.crossings_per_group(),
        quiet,
        "detectability",
    );
    let clean = CleanCrossings::default();
    let workers = campaign::Workers {
        engine,
        threads,
        clean: &clean,
        progress: &bar,
    };
    let results = workers.run(&grid, &groups, &|_| Keep::Nothing, &|_| Ok(()))?;
    bar.finish_and_clear();
    let rows = results
        .iter()
        .flat_map(|g| g.rows.iter().map(campaign::csv_row))
        .collect();
    Ok((rows, clean.distinct()))
}

/// Runs the whole study (no files written).
pub fn compute(
    engine: &Engine,
    settings: &Settings,
    threads: usize,
    quiet: bool,
) -> Result<Outcome, HarnessError> {
    let started = Instant::now();
    let (rows, distinct) = simulate_rows_counted(engine, settings, None, threads, quiet)?;
    let simulated = started.elapsed().as_secs_f64();
    let mut text = String::from(campaign::csv_header());
    text.push('\n');
    for r in rows {
        text.push_str(&r);
        text.push('\n');
    }
    let mut o = analyse(settings, &text)?;
    o.simulated_s = Some(simulated);
    o.distinct_simulated = Some(distinct);
    o.engine = engine.describe();
    o.signature = signatures(engine, settings, threads)?;
    Ok(o)
}

/// Analyses a campaign CSV of `settings`' grid (every crossing; what [`compute`] or `tsd
/// merge` of the shards writes). Every row is checked against the grid (index, seed and the
/// condition of every axis, [`campaign::AXES`]).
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
    if header != campaign::csv_header() {
        return Err(usage(
            "not a campaign CSV of this tsd (its first line must be the campaign header)".into(),
        ));
    }
    let names: Vec<&str> = header.split(',').collect();
    let col = |name: &str| names.iter().position(|&n| n == name).unwrap_or(usize::MAX);
    let (c_index, c_seed) = (col("index"), col("seed"));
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
            let mut m = Message::text_first(format!(
                "campaign CSV line {line_no}: {what} (was it written with other detectability \
                 options? rerun with the same "
            ));
            for (i, f) in SETTINGS_FIELDS.iter().enumerate() {
                m = if i == 0 { m } else { m.text("/") }.then_field(*f);
            }
            HarnessError::Input(m.text(")"))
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
        // The condition the line's axis fields describe ([`campaign::AXES`]) must be the grid's.
        let read = campaign::read_condition(Condition::default(), |name| f.get(col(name)).copied());
        if read != Ok(cond) || num(c_seed) != Some(p.seed as f64) {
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
        distinct_simulated: None,
        engine: String::new(),
        signature: Vec::new(),
    })
}

// ---- tables --------------------------------------------------------------------------------
