//! The results (seed spread rows, sensitivity cells) and their computation on one engine.

use super::*;

/// One adjacent-pair row of the seed spread.
#[derive(Clone, Debug, PartialEq)]
pub struct SpreadRow {
    pub block: NoiseBlock,
    /// [`Studied::key`].
    pub indicator: &'static str,
    /// Lower damage level index in [`LEVELS`].
    pub lower: usize,
    pub label: String,
    /// The paper's Table 2 value (kurtosis only).
    pub paper: Option<f64>,
    /// Normal-assumption P over the runs, per seed in [`Sensitivity::seeds`] order.
    pub p: Vec<f64>,
}

impl SpreadRow {
    /// (min, median, max) over the seeds.
    pub fn range(&self) -> (f64, f64, f64) {
        let mut v = self.p.clone();
        v.sort_by(f64::total_cmp);
        (v[0], stats::median(&v), v[v.len() - 1])
    }

    /// True if the paper's value lies within the seeds' [min, max].
    pub fn paper_inside(&self) -> Option<bool> {
        let (lo, _, hi) = self.range();
        self.paper.map(|p| (lo..=hi).contains(&p))
    }
}

/// One combination of the sensitivity table, for one indicator.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub indicator: &'static str,
    pub reference: Reference,
    pub window: Window,
    pub phase: FilterPhase,
    /// RMS of (damaged − reference) per level of [`LEVELS`] and run, m. Level 0 is the noise
    /// floor: healthy run r against run r + 1 for [`Reference::PerRun`] (as the paper study's
    /// level 0), against the reference otherwise.
    pub values: Vec<Vec<f64>>,
    /// Mean and sd over runs of `values`, per level, m.
    pub rms: Vec<(f64, f64)>,
    /// Normal-assumption P of each adjacent damaged pair (10-20 % …).
    pub p: Vec<f64>,
}

impl Cell {
    /// Mean noise floor, m.
    pub fn floor(&self) -> f64 {
        self.rms[0].0
    }

    /// Mean 10 % RMS over the mean noise floor.
    pub fn ratio_10(&self) -> f64 {
        self.rms[1].0 / self.rms[0].0
    }
}

/// Everything [`markdown()`] and [`csv_files`] need.
#[derive(Clone, Debug)]
pub struct Sensitivity {
    pub settings: Scope,
    /// The study seed (of the sensitivity table and the first of the spread).
    pub seed: u64,
    pub seeds: Vec<u64>,
    pub spread: Vec<SpreadRow>,
    /// Per [`STUDIED`] indicator, every reference x window x phase.
    pub cells: Vec<Cell>,
    /// Delay shift of the causal curves, samples.
    pub delay: usize,
    /// The crossings' shared parameters (span, axle spacing, approach).
    pub params: Params,
    /// The grids' (distinct noiseless crossings, crossings processed from them; each read
    /// by both layouts).
    pub counts: (u64, u64),
}

impl Sensitivity {
    pub fn cell(&self, indicator: &str, r: Reference, w: Window, ph: FilterPhase) -> Option<&Cell> {
        self.cells.iter().find(|c| {
            c.indicator == indicator && c.reference == r && c.window == w && c.phase == ph
        })
    }
}

/// The paper study's Monte Carlo grid ([`monte_carlo_grid`]) for `seed` with one noise block
/// and `runs` runs: conditions in [`STUDIED`] order, crossing seeds the study's.
pub fn study_grid(seed: u64, block: &NoiseBlock, runs: usize) -> Grid {
    monte_carlo_grid(seed, std::slice::from_ref(block), runs)
}

/// RMS per level and run of `STUDIED[si]` from a one-block grid's rows (level 0 stays NaN).
pub(super) fn rows_matrix(grid: &Grid, results: &[GroupResult], si: usize) -> Vec<Vec<f64>> {
    matrix::from_rows(
        grid,
        results,
        STUDIED[si].indicator,
        grid_condition(1, 0, si),
    )
    .rms
}

/// Normal-assumption P of each adjacent damaged pair (as the paper study's Table 2).
pub(super) fn pair_probabilities(m: &[Vec<f64>]) -> Vec<f64> {
    (1..LEVELS.len() - 1)
        .map(|lower| stats::failed_diagnosis_normal(&m[lower], &m[lower + 1]))
        .collect()
}

/// The trace of `layout` from a crossing read by both layouts (5-sensor, 3-sensor).
pub(super) fn layout_trace(both: &(Trace, Trace), layout: SensorLayout) -> &Trace {
    if layout == SensorLayout::Five {
        &both.0
    } else {
        &both.1
    }
}

/// [`compute_with`] with [`Scope::full`] (or [`Scope::quick`]) and no progress bar.
pub fn compute(
    engine: &Engine,
    seed: u64,
    threads: usize,
    quick: bool,
) -> Result<Sensitivity, HarnessError> {
    let settings = if quick { Scope::quick() } else { Scope::full() };
    compute_with(engine, &settings, seed, threads, &ProgressBar::hidden())
}

/// Runs the seed spread and the sensitivity table (no files written). `progress` counts
/// [`Scope::crossings`].
pub fn compute_with(
    engine: &Engine,
    settings: &Scope,
    seed: u64,
    threads: usize,
    progress: &ProgressBar,
) -> Result<Sensitivity, HarnessError> {
    settings.validate()?;
    let delay = processing::filter_group_delay_samples().round() as usize;
    let seeds: Vec<u64> = (0..settings.seeds as u64)
        .map(|i| seed.wrapping_add(i))
        .collect();
    // One carpet per seed: both noise blocks of a seed share their noiseless crossings, so
    // each seed's grids run on one cache.
    let run = |seed: u64, block: &NoiseBlock, keep: Keep, clean: &CleanCrossings| {
        let grid = study_grid(seed, block, settings.runs);
        grid.validate()?;
        let groups: Vec<usize> = (0..grid.groups()).collect();
        let workers = campaign::Workers {
            engine,
            threads,
            clean,
            progress,
        };
        let results = workers.run(&grid, &groups, &|_| keep, &|_| Ok(()))?;
        Ok::<_, HarnessError>((grid, results))
    };

    // The sensitivity table's crossings (traces kept); their rows are also the spread's first
    // seed at that noise.
    let first_seed_cache = CleanCrossings::default();
    let (grid, results) = run(seed, &settings.block, Keep::Traces, &first_seed_cache)?;
    let mut counts = (0u64, 0u64);
    let mut count = |c: &CleanCrossings| {
        counts = (counts.0 + c.distinct(), counts.1 + c.counts().1);
    };
    // block -> seed -> studied -> pairs
    let mut per_block: Vec<Vec<Vec<Vec<f64>>>> = vec![Vec::new(); settings.spread_blocks.len()];
    for &s in &seeds {
        let own_cache;
        let clean = if s == seed {
            &first_seed_cache
        } else {
            own_cache = CleanCrossings::default();
            &own_cache
        };
        for (block, per_seed) in settings.spread_blocks.iter().zip(&mut per_block) {
            let ps = if s == seed && *block == settings.block {
                (0..STUDIED.len())
                    .map(|si| pair_probabilities(&rows_matrix(&grid, &results, si)))
                    .collect()
            } else {
                let (g, r) = run(s, block, Keep::Nothing, clean)?;
                (0..STUDIED.len())
                    .map(|si| pair_probabilities(&rows_matrix(&g, &r, si)))
                    .collect()
            };
            per_seed.push(ps);
        }
        if s != seed {
            count(clean);
        }
    }
    count(&first_seed_cache);
    drop(first_seed_cache);
    let mut spread = Vec::new();
    for (block, per_seed) in settings.spread_blocks.iter().zip(&per_block) {
        for (si, st) in STUDIED.iter().enumerate() {
            for (i, lower) in (1..LEVELS.len() - 1).enumerate() {
                let label = pair_label(lower);
                spread.push(SpreadRow {
                    block: block.clone(),
                    indicator: st.key,
                    lower,
                    paper: paper_value(st, &label),
                    label,
                    p: per_seed.iter().map(|ps| ps[si][i]).collect(),
                });
            }
        }
    }

    // References (b) and (c), simulated as the 5-sensor TSD and also read as the 3-sensor.
    let lead = grid_condition(1, 0, KURTOSIS) * grid.runs;
    let mut noiseless = grid.crossing_params(lead, None);
    noiseless.noise = Noise::None;
    noiseless.track = Some(noiseless.carpet_tracks / 2);
    let mut shared = grid.crossing_params(lead, None);
    shared.seed = campaign::crossing_seed(seed, settings.runs, 0);
    let mut runner = engine.runner("tsd-sensitivity")?;
    let mut both = |p: &Params| {
        let t =
            processing::process_crossing_both_layouts(&mut runner, p, RecordedOutputs::Firmware)?;
        progress.inc(1);
        Ok::<_, HarnessError>(t)
    };
    let references = [both(&noiseless)?, both(&shared)?];

    let mut cells = Vec::new();
    for (si, st) in STUDIED.iter().enumerate() {
        let extra: Vec<[Curve; 2]> = references
            .iter()
            .map(|r| curves(layout_trace(r, st.layout), st, delay))
            .collect::<Result<_, _>>()?;
        // run -> level -> [causal, zero-phase]
        let mut runs: Vec<Vec<[Curve; 2]>> = vec![Vec::new(); grid.runs];
        for g in &results {
            let (c, r) = grid.group_coordinates(g.group);
            if c != si {
                continue;
            }
            let Some((_, levels)) = &g.traces else {
                return Err(HarnessError::Runtime(
                    "sensitivity: the traces were not kept".into(),
                ));
            };
            let motion = &references[0].0.x_front;
            if levels.iter().any(|t| &t.x_front != motion) {
                return Err(HarnessError::Runtime(
                    "cannot compare crossings with different vehicle motion (speed, dt, \
                     approach)"
                        .into(),
                ));
            }
            runs[r] = levels
                .iter()
                .map(|t| curves(t, st, delay))
                .collect::<Result<_, _>>()?;
        }
        let n = grid.runs;
        for reference in REFERENCES {
            for window in WINDOWS {
                for phase in FILTER_PHASES {
                    let ph = phase as usize;
                    let reference_of = |r: usize| -> &Curve {
                        match reference {
                            Reference::PerRun => &runs[r][0][ph],
                            Reference::Noiseless => &extra[0][ph],
                            Reference::Shared => &extra[1][ph],
                        }
                    };
                    let mut values = vec![vec![f64::NAN; n]; LEVELS.len()];
                    for r in 0..n {
                        let floor_reference = match reference {
                            Reference::PerRun => &runs[(r + 1) % n][0][ph],
                            _ => reference_of(r),
                        };
                        values[0][r] =
                            window_rms(&runs[r][0][ph], floor_reference, window, &grid.base);
                        for level in 1..LEVELS.len() {
                            values[level][r] = window_rms(
                                &runs[r][level][ph],
                                reference_of(r),
                                window,
                                &grid.base,
                            );
                        }
                    }
                    cells.push(Cell {
                        indicator: st.key,
                        reference,
                        window,
                        phase,
                        rms: values.iter().map(|v| stats::mean_sd(v)).collect(),
                        p: pair_probabilities(&values),
                        values,
                    });
                }
            }
        }
    }
    Ok(Sensitivity {
        settings: settings.clone(),
        seed,
        seeds,
        spread,
        cells,
        delay,
        params: grid.base.clone(),
        counts,
    })
}
