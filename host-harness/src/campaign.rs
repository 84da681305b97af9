//! Monte Carlo grids of crossings: `tsd campaign`, and the engine behind `tsd paper`.
//!
//! A grid is conditions (sensor layout × speed × noise × crack position × spread of Young's
//! modulus) × runs × damage levels. The unit of work is a *group*: one run of one condition,
//! i.e. one healthy **reference** crossing plus one crossing per other damage level (the first
//! level of exactly 0 *is* the reference: its row has no comparison; a second 0 level is a
//! healthy crossing of its own, the noise floor). Every crossing draws its carpet track and
//! noise from its own seed, derived from the master seed, the run and the level only (common
//! random numbers across conditions; with a spread of Young's modulus, E / E0 comes from the
//! crossing's seed too, [`youngs_factor`]). Each damaged crossing's filtered indicators are
//! compared with its group's reference ([`crate::processing::compare`]): RMS over the bridge
//! and the position of the peak.
//!
//! A 3-sensor group with a 5-sensor partner (same run and condition) is computed with it as
//! one *unit*: the 3-sensor TSD is the 5-sensor TSD's sensors A, C, E, and the model gives each
//! sensor the same noise in either layout, so one simulated crossing serves both (bit-identical
//! to simulating the 3-sensor layout on its own, tested; half the cost).
//!
//! Determinism: a group's result depends on the grid and its index only. Workers (one FMU
//! instance each) take units from a shared counter and results are put back in index order,
//! so the output is bit-identical whatever the thread count. `--shard K/N` keeps the groups
//! whose unit ([`Grid::unit_of`]) has `index % N == K - 1`; every row carries its global
//! crossing index and `tsd merge` sorts the shards' rows back into the unsharded order.

use crate::cli::{CampaignArgs, MergeArgs};
use crate::engine::{self, Engine, EngineChoice, HarnessError, RecordedOutputs};
use crate::journal;
use crate::processing::{self, compare_with, Comparison, Trace};
use firmware_core::Indicator;
use fmu::model::{Noise, Params, SensorLayout};
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// One condition of the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Condition {
    pub sensors: SensorLayout,
    /// m/s.
    pub speed: f64,
    /// Measurement noise of every crossing: none, an SNR (eq. 13) or an absolute sigma.
    pub noise: Noise,
    /// Crack position from the left support, m (replaces the grid base's `crack_position`).
    pub crack_position: f64,
    /// Standard deviation of Young's modulus between crossings, relative to the base's E
    /// (temperature, [`youngs_factor`]); 0 = every crossing has the base's E.
    pub youngs_sigma: f64,
}

impl Default for Condition {
    /// The paper's 5-sensor TSD at 20 m/s without noise; other dimensions at the paper's values.
    fn default() -> Self {
        Condition {
            sensors: SensorLayout::Five,
            speed: Params::default().speed,
            noise: Noise::None,
            crack_position: Params::default().crack_position,
            youngs_sigma: 0.0,
        }
    }
}

/// Largest [`Condition::youngs_sigma`]: E stays positive (and within 3 sigma of E0 by more
/// than a factor 2) for every draw.
pub const YOUNGS_SIGMA_MAX: f64 = 0.1;

/// A Monte Carlo grid: conditions x runs groups, each a healthy reference crossing plus one
/// crossing per damage level, every crossing with its own seed.
///
/// ```rust
/// use fmu::model::{Params, SensorLayout};
/// use host_harness::campaign::{crossing_seed, Condition, Grid};
///
/// let grid = Grid {
///     base: Params::default(),
///     conditions: vec![
///         Condition { sensors: SensorLayout::Three, ..Condition::default() },
///         Condition::default(), // 5 sensors
///     ],
///     damage: vec![0.0, 0.1, 0.3],
///     runs: 2,
///     seed: 2017,
/// };
/// grid.validate().unwrap();
/// assert_eq!(grid.groups(), 4); // conditions x runs
/// assert_eq!(grid.reference_level(), Some(0)); // damage 0 is the reference crossing itself
/// assert_eq!(grid.crossings_per_group(), 3);
/// // Group 1 is (3 sensors, run 1); its sensors A, C, E are those of group 3 (5 sensors, run 1).
/// assert_eq!(grid.group_coordinates(1), (0, 1));
/// assert_eq!(grid.five_sensor_partner(1), Some(3));
/// assert_eq!(grid.unit_of(1), 3);
/// // A crossing's parameters: the condition, the level's damage, the run's and slot's seed.
/// let p = grid.crossing_params(1, Some(2));
/// assert_eq!((p.sensors, p.damage), (SensorLayout::Three, 0.3));
/// assert_eq!(p.seed, crossing_seed(2017, 1, 3));
/// assert_eq!(grid.crossing_params(1, None).seed, crossing_seed(2017, 1, 0));
/// assert!(p.seed < 1 << 31);
/// ```
#[derive(Clone, Debug)]
pub struct Grid {
    /// Parameters shared by every crossing (road, carpet seed, vehicle, bridge …).
    pub base: Params,
    pub conditions: Vec<Condition>,
    /// Damage levels (crack depth ratio) simulated in every group.
    pub damage: Vec<f64>,
    pub runs: usize,
    pub seed: u64,
}

/// SplitMix64 finaliser: a well-mixed 64-bit hash step.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seed of a crossing in [0, 2^31 - 1] (the FMU's Integer seeds), from the master seed, the
/// run and the slot (0 = reference, 1 + i = damage level i).
pub fn crossing_seed(master: u64, run: usize, slot: usize) -> u64 {
    mix(mix(mix(master) ^ run as u64) ^ (slot as u64).wrapping_mul(0xD6E8_FEB8_6659_FD93))
        & 0x7FFF_FFFF
}

/// Stream constant of the Young's-modulus draw: its own stream of the crossing seed, so the
/// track and noise draws (the model's streams of the same seed) are untouched.
const YOUNGS_STREAM: u64 = 0x5DEE_CE66_D1CE_4E5B;

/// E / E0 of the crossing with seed `seed` when E varies between crossings with relative
/// standard deviation `sigma`: `1 + sigma z`, z standard normal (Box-Muller on two uniforms
/// of the seed's own stream). Exactly 1 for `sigma = 0`. A function of the seed alone, so
/// every condition (and both layouts) sees the same z for a run and level (common random
/// numbers).
pub fn youngs_factor(seed: u64, sigma: f64) -> f64 {
    if sigma == 0.0 {
        return 1.0;
    }
    let a = mix(seed ^ YOUNGS_STREAM);
    let b = mix(a);
    const TWO_POW_53: f64 = 9_007_199_254_740_992.0;
    let u1 = ((a >> 11) as f64 + 0.5) / TWO_POW_53; // (0, 1)
    let u2 = (b >> 11) as f64 / TWO_POW_53; // [0, 1)
    let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
    1.0 + sigma * z
}

/// Which crossings of a group to keep in full (for figures).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Keep {
    Nothing,
    /// The reference and every level's trace.
    Traces,
}

/// The indicators compared, in column order.
pub const INDICATORS: [Indicator; 3] = Indicator::ALL;

/// One crossing compared with its group's reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Global crossing index: group * levels + level.
    pub index: usize,
    pub condition: Condition,
    pub run: usize,
    pub level: usize,
    pub damage: f64,
    pub seed: u64,
    pub reference_seed: u64,
    /// Per indicator ([`INDICATORS`] order); `None` where the layout lacks it (kurtosis with 3
    /// sensors).
    pub comparison: [Option<Comparison>; 3],
}

/// A group's result.
#[derive(Clone, Debug)]
pub struct GroupResult {
    pub group: usize,
    pub rows: Vec<Row>,
    /// Reference then levels, if kept.
    pub traces: Option<(Trace, Vec<Trace>)>,
}

impl Grid {
    pub fn groups(&self) -> usize {
        self.conditions.len() * self.runs
    }

    /// The level that is the group's healthy reference crossing itself: the first level of
    /// exactly 0, if any (its row has no comparison). A further 0 level is a healthy crossing
    /// of its own compared with the reference: the noise floor.
    pub fn reference_level(&self) -> Option<usize> {
        self.damage.iter().position(|&d| d == 0.0)
    }

    /// True if `level` is the reference crossing ([`Grid::reference_level`]).
    pub fn is_reference_level(&self, level: usize) -> bool {
        self.reference_level() == Some(level)
    }

    /// The reference plus one crossing per other level.
    pub fn crossings_per_group(&self) -> usize {
        1 + (0..self.damage.len())
            .filter(|&l| !self.is_reference_level(l))
            .count()
    }

    /// (condition index, run) of a group.
    pub fn group_coordinates(&self, group: usize) -> (usize, usize) {
        (group / self.runs, group % self.runs)
    }

    /// Parameters of the reference (`level = None`) or a damaged crossing of a group.
    pub fn crossing_params(&self, group: usize, level: Option<usize>) -> Params {
        let (c, run) = self.group_coordinates(group);
        let cond = self.conditions[c];
        let mut p = self.base.clone();
        p.sensors = cond.sensors;
        p.speed = cond.speed;
        p.noise = cond.noise;
        p.crack_position = cond.crack_position;
        p.damage = level.map_or(0.0, |l| self.damage[l]);
        // The reference level is the reference crossing itself (slot 0).
        let slot = level.map_or(0, |l| if self.is_reference_level(l) { 0 } else { l + 1 });
        p.seed = crossing_seed(self.seed, run, slot);
        if cond.youngs_sigma != 0.0 {
            p.youngs_modulus = self.base.youngs_modulus * youngs_factor(p.seed, cond.youngs_sigma);
        }
        p
    }

    /// For a 3-sensor group, the 5-sensor group of the same run and otherwise the same
    /// condition (speed, noise, crack position, E spread), if the grid has one: the 3-sensor TSD is that crossing's sensors A, C, E, so both groups
    /// are computed from one set of crossings ([`processing::process_crossing_both_layouts`]).
    pub fn five_sensor_partner(&self, group: usize) -> Option<usize> {
        let (c, run) = self.group_coordinates(group);
        let cond = self.conditions[c];
        if cond.sensors != SensorLayout::Three {
            return None;
        }
        self.conditions
            .iter()
            .position(|o| {
                *o == Condition {
                    sensors: SensorLayout::Five,
                    ..cond
                }
            })
            .map(|c5| c5 * self.runs + run)
    }

    /// The unit of work a group belongs to: its 5-sensor partner's index if it has one, else
    /// its own. Groups of one unit are computed together and go to the same shard.
    pub fn unit_of(&self, group: usize) -> usize {
        self.five_sensor_partner(group).unwrap_or(group)
    }

    /// Validates every distinct parameter set of the grid with the model's checks.
    pub fn validate(&self) -> Result<(), HarnessError> {
        if self.runs == 0 || self.conditions.is_empty() || self.damage.is_empty() {
            return Err(HarnessError::Usage(
                "the grid is empty (need runs >= 1, a damage level, a condition)".into(),
            ));
        }
        for (c, cond) in self.conditions.iter().enumerate() {
            if !(0.0..=YOUNGS_SIGMA_MAX).contains(&cond.youngs_sigma) {
                return Err(HarnessError::Usage(format!(
                    "youngs_sigma (spread of Young's modulus between crossings) = {}: allowed \
                     0 ..= {YOUNGS_SIGMA_MAX} (relative standard deviation)",
                    cond.youngs_sigma
                )));
            }
            engine::validate(&self.crossing_params(c * self.runs, None))?;
            for l in 0..self.damage.len() {
                engine::validate(&self.crossing_params(c * self.runs, Some(l)))?;
            }
        }
        Ok(())
    }
}

/// Computes the groups of one unit: `groups` is one group, or a 5-sensor group followed by
/// the 3-sensor groups whose partner it is. With partners every crossing is simulated once as
/// the 5-sensor TSD and also processed as the 3-sensor TSD.
fn compute_unit(
    runner: &mut engine::Runner<'_>,
    grid: &Grid,
    groups: &[usize],
    delay: usize,
    keep: &dyn Fn(usize) -> Keep,
    progress: &ProgressBar,
) -> Result<Vec<GroupResult>, HarnessError> {
    let lead = groups[0];
    // Traces of `groups` (in that order) for the reference (`None`) or a level.
    let mut crossing = |level: Option<usize>| -> Result<Vec<Trace>, HarnessError> {
        let params = grid.crossing_params(lead, level);
        let traces = if groups.len() == 1 {
            vec![processing::process_crossing(
                runner,
                &params,
                RecordedOutputs::Firmware,
            )?]
        } else {
            let (five, three) = processing::process_crossing_both_layouts(
                runner,
                &params,
                RecordedOutputs::Firmware,
            )?;
            let mut traces = vec![five];
            for &g in &groups[1..] {
                let mut t = three.clone();
                t.params = grid.crossing_params(g, level);
                traces.push(t);
            }
            traces
        };
        progress.inc(traces.len() as u64);
        Ok(traces)
    };
    let references = crossing(None)?;
    let mut levels: Vec<Option<Vec<Trace>>> = Vec::with_capacity(grid.damage.len());
    for level in 0..grid.damage.len() {
        // The reference level is the reference crossing itself.
        levels.push(if grid.is_reference_level(level) {
            None
        } else {
            Some(crossing(Some(level))?)
        });
    }
    let mut results = Vec::with_capacity(groups.len());
    for (j, (&group, reference)) in groups.iter().zip(references).enumerate() {
        let (c, run) = grid.group_coordinates(group);
        let keep = keep(group);
        let reference_seed = grid.crossing_params(group, None).seed;
        let reference_series: Vec<processing::Series> = INDICATORS
            .iter()
            .map(|&ind| reference.series(ind, processing::Stage::Filtered, delay))
            .collect();
        let mut rows = Vec::with_capacity(grid.damage.len());
        let mut traces = Vec::new();
        for (level, level_traces) in levels.iter().enumerate() {
            let mut comparison = [None; 3];
            match level_traces {
                None => {
                    if keep == Keep::Traces {
                        traces.push(reference.clone());
                    }
                }
                Some(level_traces) => {
                    let trace = &level_traces[j];
                    for ((slot, &ind), r) in comparison
                        .iter_mut()
                        .zip(&INDICATORS)
                        .zip(&reference_series)
                    {
                        if trace.has(ind) {
                            *slot = Some(compare_with(trace, &reference, r, ind, delay)?);
                        }
                    }
                    if keep == Keep::Traces {
                        traces.push(trace.clone());
                    }
                }
            }
            rows.push(Row {
                index: group * grid.damage.len() + level,
                condition: grid.conditions[c],
                run,
                level,
                damage: grid.damage[level],
                seed: grid.crossing_params(group, Some(level)).seed,
                reference_seed,
                comparison,
            });
        }
        results.push(GroupResult {
            group,
            rows,
            traces: (keep == Keep::Traces).then_some((reference, traces)),
        });
    }
    Ok(results)
}

/// A progress bar over crossings (hidden with `quiet` or when stderr is not a terminal).
pub fn progress_bar(total: usize, quiet: bool, label: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{msg:>12} [{elapsed_precise}] {bar:40.cyan/blue} {pos}/{len} crossings ({eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(label.to_owned());
    bar
}

/// Runs `groups` of `grid` on `threads` workers (one engine runner each). Results come back
/// in the order of `groups`. `keep(group)` says which groups keep their traces.
pub fn run_groups(
    engine: &Engine,
    grid: &Grid,
    groups: &[usize],
    threads: usize,
    keep: &(dyn Fn(usize) -> Keep + Sync),
    progress: &ProgressBar,
) -> Result<Vec<GroupResult>, HarnessError> {
    run_groups_with(engine, grid, groups, threads, keep, progress, &|_| Ok(()))
}

/// [`run_groups`], calling `finished` with the results of each unit as soon as it is computed
/// (on the worker's thread; an error stops the run and is returned).
pub fn run_groups_with(
    engine: &Engine,
    grid: &Grid,
    groups: &[usize],
    threads: usize,
    keep: &(dyn Fn(usize) -> Keep + Sync),
    progress: &ProgressBar,
    finished: &(dyn Fn(&[GroupResult]) -> Result<(), HarnessError> + Sync),
) -> Result<Vec<GroupResult>, HarnessError> {
    let delay = processing::filter_group_delay_samples().round() as usize;
    // Units of work in the order of their first group; a 3-sensor group joins its 5-sensor
    // partner's unit if the partner is requested too (else it is simulated on its own: the
    // same bits, twice the cost).
    let mut units: Vec<Vec<(usize, usize)>> = Vec::new();
    let mut unit_slot: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    for (i, &g) in groups.iter().enumerate() {
        let u = *unit_slot.entry(grid.unit_of(g)).or_insert_with(|| {
            units.push(Vec::new());
            units.len() - 1
        });
        units[u].push((i, g));
    }
    // The 5-sensor group leads its unit.
    for unit in &mut units {
        unit.sort_by_key(|&(_, g)| grid.five_sensor_partner(g).is_some());
    }
    let next = AtomicUsize::new(0);
    let abort = AtomicBool::new(false);
    let first_error: Mutex<Option<HarnessError>> = Mutex::new(None);
    let results: Mutex<Vec<(usize, GroupResult)>> = Mutex::new(Vec::with_capacity(groups.len()));
    let workers = threads.max(1).min(units.len().max(1));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers)
        .build()
        .map_err(|e| HarnessError::Runtime(format!("cannot start {workers} threads: {e}")))?;
    pool.scope(|s| {
        for w in 0..workers {
            let (next, abort, first_error, results, units) =
                (&next, &abort, &first_error, &results, &units);
            s.spawn(move |_| {
                let fail = |e: HarnessError| {
                    abort.store(true, Ordering::SeqCst);
                    let mut slot = first_error.lock().unwrap_or_else(|p| p.into_inner());
                    slot.get_or_insert(e);
                };
                let mut runner = match engine.runner(&format!("tsd-worker-{w}")) {
                    Ok(r) => r,
                    Err(e) => return fail(e),
                };
                while !abort.load(Ordering::SeqCst) {
                    let u = next.fetch_add(1, Ordering::SeqCst);
                    let Some(unit) = units.get(u) else { break };
                    let members: Vec<usize> = unit.iter().map(|&(_, g)| g).collect();
                    match compute_unit(&mut runner, grid, &members, delay, keep, progress)
                        .and_then(|rs| finished(&rs).map(|()| rs))
                    {
                        Ok(rs) => results
                            .lock()
                            .unwrap_or_else(|p| p.into_inner())
                            .extend(unit.iter().map(|&(i, _)| i).zip(rs)),
                        Err(e) => return fail(e),
                    }
                }
            });
        }
    });
    if let Some(e) = first_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    let mut results = results.into_inner().unwrap_or_else(|p| p.into_inner());
    results.sort_by_key(|(i, _)| *i);
    Ok(results.into_iter().map(|(_, r)| r).collect())
}

/// Worker threads: `--threads` or all cores.
pub fn thread_count(requested: Option<usize>) -> usize {
    requested.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    })
}

/// The campaign CSV header. The last four columns: the condition's crack position (m) and
/// E spread (relative), and E / E0 of the crossing and of its reference ([`youngs_factor`]).
pub const CSV_HEADER: &str = "index,sensors,speed,snr,noise_std,run,damage,seed,reference_seed,\
rms_curvature,rms_curvature_no_pitch,rms_kurtosis,peak_x_curvature,peak_x_curvature_no_pitch,\
peak_x_kurtosis,crack_position,youngs_sigma,youngs_factor,reference_youngs_factor";

/// One CSV line (no newline). Floats round-trip; empty fields where an indicator is absent.
pub fn csv_row(r: &Row) -> String {
    let mut s = format!(
        "{},{},{:?},{},{},{},{:?},{},{}",
        r.index,
        r.condition.sensors.count(),
        r.condition.speed,
        match r.condition.noise {
            Noise::SnrDb(v) => format!("{v:?}"),
            _ => "none".to_owned(),
        },
        match r.condition.noise {
            Noise::Std(v) => format!("{v:?}"),
            _ => String::new(),
        },
        r.run,
        r.damage,
        r.seed,
        r.reference_seed
    );
    for c in &r.comparison {
        s.push(',');
        if let Some(c) = c {
            let _ = write!(s, "{:?}", c.rms);
        }
    }
    for c in &r.comparison {
        s.push(',');
        if let Some(c) = c {
            let _ = write!(s, "{:?}", c.peak_x);
        }
    }
    let sigma = r.condition.youngs_sigma;
    let _ = write!(
        s,
        ",{:?},{:?},{:?},{:?}",
        r.condition.crack_position,
        sigma,
        youngs_factor(r.seed, sigma),
        youngs_factor(r.reference_seed, sigma)
    );
    s
}

/// The grid of `tsd campaign`'s options.
pub fn grid_from_args(a: &CampaignArgs) -> Grid {
    let base = Params {
        road_seed: a.road_seed.unwrap_or(a.seed) & 0x7FFF_FFFF,
        track: None,
        ..Params::default()
    };
    let mut conditions = Vec::new();
    for &sensors in &a.sensors.0 {
        for &speed in &a.speeds.0 {
            // The SNRs, then the absolute sigmas; SNR 75 dB when neither is given.
            let mut noises: Vec<Noise> = a
                .snr
                .iter()
                .flat_map(|l| l.0.iter().map(|snr| snr.map_or(Noise::None, Noise::SnrDb)))
                .collect();
            noises.extend(
                a.noise_std
                    .iter()
                    .flat_map(|l| l.0.iter().map(|&s| Noise::Std(s))),
            );
            if noises.is_empty() {
                noises.push(Noise::SnrDb(crate::paper::PAPER_SNR_DB));
            }
            for noise in noises {
                conditions.push(Condition {
                    sensors,
                    speed,
                    noise,
                    ..Condition::default()
                });
            }
        }
    }
    Grid {
        base,
        conditions,
        damage: a.damage.0.clone(),
        runs: a.runs,
        seed: a.seed,
    }
}

/// `tsd campaign`. With `--out` the run keeps a journal (`OUT.journal`, see
/// [`crate::journal`]): each finished unit's rows are appended durably, a rerun of the same
/// command computes only the units it lacks, and the final file is written atomically. With
/// `--shard K/N` the output starts with the shard line `tsd merge` checks.
pub fn run(a: &CampaignArgs) -> Result<(), HarnessError> {
    let grid = grid_from_args(a);
    grid.validate()?;
    let groups: Vec<usize> = (0..grid.groups())
        .filter(|&g| {
            a.shard
                .is_none_or(|s| grid.unit_of(g) % s.count == s.index - 1)
        })
        .collect();
    let identity = journal::Identity::of(&grid);
    let shard = a
        .shard
        .map_or("all".to_owned(), |s| format!("{}/{}", s.index, s.count));
    let levels = grid.damage.len();
    // The journal first: an unwritable --out fails before any crossing is computed.
    let (journal, mut done) = match &a.out {
        Some(out) => {
            let (j, done) = journal::Journal::open(out, &identity, &shard, levels, a.restart)?;
            (Some(Mutex::new(j)), done)
        }
        None => (None, journal::DoneRows::new()),
    };
    done.retain(|g, _| groups.binary_search(g).is_ok());
    if let (Some(out), false) = (&a.out, done.is_empty()) {
        eprintln!(
            "tsd campaign: resuming from {}: {} of {} groups done",
            journal::journal_path(out).display(),
            done.len(),
            groups.len()
        );
    }
    let todo: Vec<usize> = groups
        .iter()
        .copied()
        .filter(|g| !done.contains_key(g))
        .collect();
    if !todo.is_empty() {
        let engine = Engine::load(&EngineChoice::from_cli(
            a.engine.fmu.clone(),
            a.engine.in_process,
        ))?;
        let bar = progress_bar(todo.len() * grid.crossings_per_group(), a.quiet, "campaign");
        let record = |unit: &[GroupResult]| -> Result<(), HarnessError> {
            let Some(j) = &journal else { return Ok(()) };
            let rows: Vec<(usize, Vec<String>)> = unit
                .iter()
                .map(|g| (g.group, g.rows.iter().map(csv_row).collect()))
                .collect();
            let refs: Vec<(usize, &[String])> =
                rows.iter().map(|(g, r)| (*g, r.as_slice())).collect();
            j.lock().unwrap_or_else(|p| p.into_inner()).append(&refs)
        };
        let results = run_groups_with(
            &engine,
            &grid,
            &todo,
            thread_count(a.threads),
            &|_| Keep::Nothing,
            &bar,
            &record,
        )?;
        bar.finish_and_clear();
        for g in results {
            done.insert(g.group, g.rows.iter().map(csv_row).collect());
        }
    }
    let mut text = String::new();
    if a.shard.is_some() {
        text.push_str(&journal::shard_line(
            &identity,
            grid.seed,
            &shard,
            groups.len() * levels,
            grid.groups() * levels,
        ));
        text.push('\n');
    }
    text.push_str(CSV_HEADER);
    text.push('\n');
    for rows in done.values() {
        for r in rows {
            text.push_str(r);
            text.push('\n');
        }
    }
    match (journal, &a.out) {
        (Some(j), Some(out)) => j
            .into_inner()
            .unwrap_or_else(|p| p.into_inner())
            .finish(out, &text),
        _ => write_output(None, &text),
    }
}

/// Writes `text` to `path` atomically, or to stdout.
fn write_output(path: Option<&std::path::Path>, text: &str) -> Result<(), HarnessError> {
    match path {
        Some(p) => journal::write_atomically(p, text),
        None => {
            use std::io::Write;
            std::io::stdout()
                .write_all(text.as_bytes())
                .map_err(|e| HarnessError::Runtime(format!("cannot write to stdout: {e}")))
        }
    }
}

/// Crossing indices as ranges, the first few (`3-5, 9, 12-14, … (40 in all)`).
fn index_ranges(indices: &[usize]) -> String {
    let mut ranges: Vec<(usize, usize)> = Vec::new();
    for &i in indices {
        match ranges.last_mut() {
            Some((_, hi)) if *hi + 1 == i => *hi = i,
            _ => ranges.push((i, i)),
        }
    }
    let mut parts: Vec<String> = ranges
        .iter()
        .take(8)
        .map(|&(lo, hi)| {
            if lo == hi {
                format!("{lo}")
            } else {
                format!("{lo}-{hi}")
            }
        })
        .collect();
    if ranges.len() > 8 {
        parts.push(format!("… ({} in all)", indices.len()));
    }
    parts.join(", ")
}

/// Merges the shards of one campaign (`(name, text)` each) into the unsharded file: every
/// input must carry the shard line of the same grid and seed, each shard 1..N exactly once
/// with all its rows; rows are sorted by crossing index.
pub fn merge_texts(inputs: &[(String, String)]) -> Result<String, HarnessError> {
    let usage = |m: String| HarnessError::Usage(m);
    let mut shards: Vec<(&str, journal::ShardLine)> = Vec::new();
    let mut rows: Vec<(usize, &str)> = Vec::new();
    for (name, text) in inputs {
        let mut lines = text.lines();
        let shard = lines
            .next()
            .and_then(journal::parse_shard_line)
            .ok_or_else(|| {
                usage(format!(
                    "{name}: not a campaign shard (its first line must be the '{}grid=…' line of `tsd campaign --shard K/N`)",
                    journal::SHARD_LINE_PREFIX
                ))
            })?;
        if lines.next() != Some(CSV_HEADER) {
            return Err(usage(format!(
                "{name}: the second line is not this tsd's campaign CSV header"
            )));
        }
        if let Some((first, f)) = shards.first() {
            let what = if f.seed != shard.seed {
                Some(format!("seed {} there, {} here", f.seed, shard.seed))
            } else if f.count != shard.count {
                Some(format!(
                    "shard {}/{} there, {}/{} here",
                    f.index, f.count, shard.index, shard.count
                ))
            } else if f.grid != shard.grid {
                Some(format!("grid {} there, {} here", f.grid, shard.grid))
            } else {
                None
            };
            if let Some(what) = what {
                return Err(usage(format!(
                    "{name} is from another campaign than {first} ({what})"
                )));
            }
        }
        if let Some((other, _)) = shards.iter().find(|(_, s)| s.index == shard.index) {
            return Err(usage(format!(
                "shard {}/{} is given twice: {other} and {name}",
                shard.index, shard.count
            )));
        }
        let before = rows.len();
        for (n, line) in lines.enumerate() {
            if line.is_empty() {
                continue;
            }
            let index = line
                .split(',')
                .next()
                .and_then(|f| f.parse::<usize>().ok())
                .ok_or_else(|| {
                    usage(format!(
                        "{name}, line {}: the first field must be the crossing index",
                        n + 3
                    ))
                })?;
            rows.push((index, line));
        }
        if rows.len() - before != shard.rows {
            return Err(usage(format!(
                "{name} (shard {}/{}): {} rows, it was written with {}",
                shard.index,
                shard.count,
                rows.len() - before,
                shard.rows
            )));
        }
        shards.push((name, shard));
    }
    let Some((_, first)) = shards.first() else {
        return Err(usage("no shards to merge".into()));
    };
    rows.sort_by_key(|r| r.0);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(usage(format!(
            "crossing index {} appears in more than one input",
            w[0].0
        )));
    }
    let missing_shards: Vec<String> = (1..=first.count)
        .filter(|k| !shards.iter().any(|(_, s)| s.index == *k))
        .map(|k| format!("{k}/{}", first.count))
        .collect();
    let present: std::collections::HashSet<usize> = rows.iter().map(|r| r.0).collect();
    let missing: Vec<usize> = (0..first.of).filter(|i| !present.contains(i)).collect();
    if !missing_shards.is_empty() || !missing.is_empty() || rows.len() != first.of {
        return Err(usage(format!(
            "incomplete campaign: shard{} {} missing; crossings not in any input: {}",
            if missing_shards.len() == 1 { "" } else { "s" },
            if missing_shards.is_empty() {
                "none".to_owned()
            } else {
                missing_shards.join(", ")
            },
            index_ranges(&missing)
        )));
    }
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for (_, line) in rows {
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}

/// `tsd merge`.
pub fn merge(a: &MergeArgs) -> Result<(), HarnessError> {
    let mut inputs = Vec::new();
    for p in &a.inputs {
        let text = std::fs::read_to_string(p)
            .map_err(|e| HarnessError::Usage(format!("{}: cannot read: {e}", p.display())))?;
        inputs.push((p.display().to_string(), text));
    }
    write_output(a.out.as_deref(), &merge_texts(&inputs)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_in_fmi_range_and_distinct() {
        let mut seen = std::collections::HashSet::new();
        for run in 0..200 {
            for slot in 0..7 {
                let s = crossing_seed(2017, run, slot);
                assert!(s <= i32::MAX as u64);
                assert!(seen.insert(s), "seed collision at run {run} slot {slot}");
            }
        }
        assert_eq!(crossing_seed(1, 2, 3), crossing_seed(1, 2, 3));
        assert_ne!(crossing_seed(1, 2, 3), crossing_seed(2, 2, 3));
    }

    #[test]
    fn merge_sorts_and_refuses_other_grids_duplicates_and_gaps() {
        let shard = |k: usize, n: usize, grid: &str, seed: u64, rows: &[usize]| -> String {
            let mut t = format!(
                "{}grid={grid} seed={seed} shard={k}/{n} rows={} of=4\n{CSV_HEADER}\n",
                journal::SHARD_LINE_PREFIX,
                rows.len()
            );
            for r in rows {
                t.push_str(&format!("{r},x{r}\n"));
            }
            t
        };
        let a = ("a".to_owned(), shard(1, 2, "g", 1, &[0, 2]));
        let b = ("b".to_owned(), shard(2, 2, "g", 1, &[1, 3]));
        let m = merge_texts(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(m, format!("{CSV_HEADER}\n0,x0\n1,x1\n2,x2\n3,x3\n"));
        let err = |inputs: &[(String, String)]| merge_texts(inputs).unwrap_err().to_string();
        assert!(err(&[a.clone(), a.clone()]).contains("shard 1/2 is given twice: a and a"));
        assert!(err(&[a.clone()]).contains("shard 2/2 missing; crossings not in any input: 1, 3"));
        let other_seed = ("c".to_owned(), shard(2, 2, "h", 7, &[1, 3]));
        assert!(err(&[a.clone(), other_seed])
            .contains("c is from another campaign than a (seed 1 there, 7 here)"));
        let other_grid = ("d".to_owned(), shard(2, 2, "h", 1, &[1, 3]));
        assert!(err(&[a.clone(), other_grid]).contains("(grid g there, h here)"));
        let short = (
            "e".to_owned(),
            shard(2, 2, "g", 1, &[1, 3]).replace("3,x3\n", ""),
        );
        assert!(err(&[a.clone(), short]).contains("e (shard 2/2): 1 rows, it was written with 2"));
        assert!(err(&[("x".into(), format!("{CSV_HEADER}\n0,a\n"))])
            .contains("x: not a campaign shard"));
        assert_eq!(index_ranges(&[1, 2, 3, 7, 9, 10]), "1-3, 7, 9-10");
    }

    #[test]
    fn grid_coordinates_and_params() {
        let grid = Grid {
            base: Params::default(),
            conditions: vec![
                Condition {
                    sensors: SensorLayout::Three,
                    speed: 20.0,
                    noise: Noise::SnrDb(75.0),
                    ..Condition::default()
                },
                Condition {
                    sensors: SensorLayout::Five,
                    speed: 15.0,
                    noise: Noise::None,
                    ..Condition::default()
                },
            ],
            damage: vec![0.0, 0.3],
            runs: 4,
            seed: 9,
        };
        assert_eq!(grid.groups(), 8);
        assert_eq!(grid.group_coordinates(5), (1, 1));
        let p = grid.crossing_params(5, Some(1));
        assert_eq!(
            (p.sensors, p.speed, p.noise, p.damage),
            (SensorLayout::Five, 15.0, Noise::None, 0.3)
        );
        assert_eq!(p.seed, crossing_seed(9, 1, 2));
        // a zero level is the reference crossing
        assert_eq!(
            grid.crossing_params(5, Some(0)).seed,
            grid.crossing_params(5, None).seed
        );
        assert_eq!(grid.crossings_per_group(), 2);
        // common random numbers: the same run and slot has the same seed in every condition
        assert_eq!(
            grid.crossing_params(1, None).seed,
            grid.crossing_params(5, None).seed
        );
        grid.validate().unwrap();
    }

    #[test]
    fn a_second_zero_level_is_a_healthy_crossing_of_its_own() {
        let grid = Grid {
            base: Params::default(),
            conditions: vec![Condition::default()],
            damage: vec![0.0, 0.0, 0.2],
            runs: 2,
            seed: 3,
        };
        assert_eq!(grid.reference_level(), Some(0));
        assert!(grid.is_reference_level(0) && !grid.is_reference_level(1));
        assert_eq!(grid.crossings_per_group(), 3);
        let (r, floor) = (
            grid.crossing_params(1, None),
            grid.crossing_params(1, Some(1)),
        );
        assert_eq!((r.damage, floor.damage), (0.0, 0.0));
        assert_eq!(floor.seed, crossing_seed(3, 1, 2));
        assert_ne!(floor.seed, r.seed);
    }

    #[test]
    fn youngs_modulus_per_crossing() {
        let cond = |youngs_sigma: f64, crack_position: f64| Condition {
            youngs_sigma,
            crack_position,
            ..Condition::default()
        };
        let grid = Grid {
            base: Params::default(),
            conditions: vec![cond(0.0, 13.5), cond(0.01, 5.0), cond(0.03, 13.5)],
            damage: vec![0.0, 0.1],
            runs: 2000,
            seed: 11,
        };
        grid.validate().unwrap();
        let e0 = Params::default().youngs_modulus;
        // sigma = 0: exactly the base's E (today's crossings); the crack where the condition says
        for run in 0..grid.runs {
            assert_eq!(grid.crossing_params(run, Some(1)).youngs_modulus, e0);
        }
        assert_eq!(grid.crossing_params(0, None).crack_position, 13.5);
        assert_eq!(grid.crossing_params(grid.runs, None).crack_position, 5.0);
        // sigma > 0: E / E0 = 1 + sigma z, the same z in every condition (common random numbers),
        // a different z for the reference and the damaged crossing, mean 0 and sd 1
        let z: Vec<f64> = (0..grid.runs)
            .map(|run| {
                let p1 = grid.crossing_params(grid.runs + run, Some(1));
                let p3 = grid.crossing_params(2 * grid.runs + run, Some(1));
                let (z1, z3) = (
                    (p1.youngs_modulus / e0 - 1.0) / 0.01,
                    (p3.youngs_modulus / e0 - 1.0) / 0.03,
                );
                assert!((z1 - z3).abs() < 1e-9, "run {run}: {z1} vs {z3}");
                assert_ne!(
                    p1.youngs_modulus,
                    grid.crossing_params(grid.runs + run, None).youngs_modulus
                );
                z1
            })
            .collect();
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let var = z.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (z.len() - 1) as f64;
        // 2000 draws: the mean's sd is 0.022, the variance's 0.032 (5 sigma bounds)
        assert!(mean.abs() < 0.11, "mean {mean}");
        assert!((var - 1.0).abs() < 0.16, "variance {var}");
        assert_eq!(youngs_factor(12345, 0.0), 1.0);
        let mut bad = grid.clone();
        bad.conditions[1].youngs_sigma = 0.5;
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("youngs_sigma") && e.contains("0.1"), "{e}");
    }

    #[test]
    fn three_sensor_partner_matches_the_whole_condition() {
        let mut conditions = Vec::new();
        for crack_position in [5.0, 13.5] {
            for sensors in [SensorLayout::Three, SensorLayout::Five] {
                conditions.push(Condition {
                    sensors,
                    crack_position,
                    ..Condition::default()
                });
            }
        }
        let grid = Grid {
            base: Params::default(),
            conditions,
            damage: vec![0.0, 0.1],
            runs: 3,
            seed: 1,
        };
        // condition 2 (3 sensors, 13.5 m) pairs with condition 3, not with condition 1 (5 m)
        assert_eq!(grid.five_sensor_partner(2 * 3 + 1), Some(3 * 3 + 1));
        assert_eq!(grid.five_sensor_partner(1), Some(3 + 1));
        assert_eq!(grid.five_sensor_partner(3 + 1), None);
    }
}
