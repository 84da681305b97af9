//! How firm is the paper's Table 2? Two studies around its 15-run, normal-assumption
//! failed-diagnosis probability (section 5, [`stats::failed_diagnosis_normal`]):
//!
//! - **Seed spread**: the same estimate for each adjacent pair of damage levels over several
//!   study seeds (each seed: its own carpet, tracks and noise; grids from
//!   [`paper::Study::grid`], so the first seed's numbers are the paper study's), for both
//!   studied indicators ([`paper::STUDIED`]) and each noise of [`Settings::spread_blocks`].
//!   It shows how far one 15-run estimate (such as the paper's 0.0668) moves by chance.
//! - **Sensitivity** to three choices the paper leaves open, on one set of crossings (seed
//!   `seed`, [`Settings::block`]'s noise): the crossings are the same in every combination,
//!   only the comparison changes:
//!   - the healthy reference ([`Reference`]): a noisy healthy crossing per run (the study's
//!     method), one noiseless healthy crossing, or one noisy healthy crossing shared by all
//!     runs;
//!   - the samples the RMS is taken over ([`Window`]): indicator position on the bridge (the
//!     study's), while an axle is on the bridge, or the whole record;
//!   - the filter phase ([`Phase`]): firmware-core's causal Butterworth with the group-delay
//!     shift (the study's), or the same cascade run forward and then backward
//!     ([`zero_phase_fixed`]).
//!
//! The harness still does no filter arithmetic: the zero-phase variant steps firmware-core's
//! own fixed-point cascade ([`FixedCascadeState`] with the compiled-in [`coefficients`] table, the
//! code and table [`firmware_core::Processor`] uses for `filtered_fixed_q14`) over the raw Q14
//! indicator, reverses, and steps a fresh cascade again.

use crate::campaign::{self, Grid, GroupResult, Keep};
use crate::csv::{self, column, Column};
use crate::engine::{Engine, HarnessError, RecordedOutputs};
use crate::paper::statistics::{fmt_p, pair_label, paper_value};
use crate::paper::{self, NoiseBlock, Studied, LEVELS, PAPER_NOISE_STD_M, STUDIED};
use crate::processing::{self, Stage, Trace};
use crate::stats;
use firmware_core::butterworth::{coefficients, FixedCascadeState};
use fmu::model::{Noise, Params, SensorLayout};
use indicatif::ProgressBar;
use std::fmt::Write as _;

/// What to compute.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Runs per damage level (the paper: 15).
    pub runs: usize,
    /// Study seeds of the seed spread: `seed, seed + 1, …` (the first is the study's).
    pub seeds: usize,
    /// Noises of the seed spread.
    pub spread_blocks: Vec<NoiseBlock>,
    /// Noise of the sensitivity table's crossings.
    pub block: NoiseBlock,
}

impl Settings {
    /// The report's: 15 runs, 20 seeds at 5 um and at SNR 75 dB, sensitivity at 5 um.
    pub fn full() -> Settings {
        Settings {
            runs: 15,
            seeds: 20,
            spread_blocks: vec![
                NoiseBlock::std(PAPER_NOISE_STD_M),
                NoiseBlock::snr(paper::PAPER_SNR_DB),
            ],
            block: NoiseBlock::std(PAPER_NOISE_STD_M),
        }
    }

    /// A reduced run (5 runs, 3 seeds) for `--quick` and tests.
    pub fn quick() -> Settings {
        Settings {
            runs: 5,
            seeds: 3,
            ..Settings::full()
        }
    }

    /// Crossings simulated by [`compute_with`] (each read by both layouts).
    pub fn crossings(&self) -> usize {
        let per_grid = self.runs * LEVELS.len();
        let shared = self.seeds > 0 && self.spread_blocks.contains(&self.block);
        self.spread_blocks.len() * self.seeds * per_grid + if shared { 0 } else { per_grid } + 2
    }

    fn validate(&self) -> Result<(), HarnessError> {
        if self.runs < 2 {
            return Err(HarnessError::Usage(format!(
                "sensitivity runs = {}: must be >= 2 (a standard deviation per level)",
                self.runs
            )));
        }
        Ok(())
    }
}

/// The healthy crossing a damaged crossing is compared with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// (a) Each run's own noisy healthy crossing (the paper study's method).
    PerRun,
    /// (b) One noiseless healthy crossing on the carpet's centre track, for every run.
    Noiseless,
    /// (c) One noisy healthy crossing (run index `runs`, i.e. not one of the compared runs,
    /// track drawn as for any run) shared by every run.
    Shared,
}

/// The samples the RMS of (damaged − healthy) is taken over. The position of a filtered
/// sample is that of the frame its content comes from: `round(group delay)` frames earlier
/// for the causal filter, the same frame for the zero-phase one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Window {
    /// (i) The indicator's reference point (the midpoint of the road points it compares) on
    /// the bridge, 0..=L (the paper study's method).
    Bridge,
    /// (ii) The vehicle on the bridge: from the front axle entering (x_front = 0) to the rear
    /// axle leaving (x_front = L + axle spacing), i.e. while any axle loads the bridge.
    VehicleOn,
    /// (iii) Every valid sample of the record (100 m approach, the bridge, until the rear
    /// axle leaves).
    Record,
}

/// The Butterworth's phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// (1) The firmware's causal output (`filtered_fixed_q14`), placed `round(group delay)`
    /// frames earlier (the paper study's method).
    Causal,
    /// (2) Forward then backward through firmware-core's fixed-point cascade
    /// ([`zero_phase_fixed`]): no lag, squared magnitude (order 18, -6 dB at 20 Hz).
    ZeroPhase,
}

pub const REFERENCES: [Reference; 3] = [Reference::PerRun, Reference::Noiseless, Reference::Shared];
pub const WINDOWS: [Window; 3] = [Window::Bridge, Window::VehicleOn, Window::Record];
pub const PHASES: [Phase; 2] = [Phase::Causal, Phase::ZeroPhase];

impl Reference {
    pub fn key(self) -> &'static str {
        match self {
            Reference::PerRun => "per_run",
            Reference::Noiseless => "noiseless",
            Reference::Shared => "shared",
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            Reference::PerRun => "(a) noisy, per run",
            Reference::Noiseless => "(b) one noiseless",
            Reference::Shared => "(c) one noisy, shared",
        }
    }
}

impl Window {
    pub fn key(self) -> &'static str {
        match self {
            Window::Bridge => "bridge",
            Window::VehicleOn => "vehicle_on",
            Window::Record => "record",
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            Window::Bridge => "(i) bridge 0-L",
            Window::VehicleOn => "(ii) axle on bridge",
            Window::Record => "(iii) whole record",
        }
    }

    /// True if a sample whose indicator reference point is at `x` (m from the left support)
    /// and whose front axle is at `front` (m) belongs to the window.
    pub fn contains(self, x: f64, front: f64, p: &Params) -> bool {
        match self {
            Window::Bridge => (0.0..=p.span).contains(&x),
            Window::VehicleOn => (0.0..=p.span + p.axle_spacing).contains(&front),
            Window::Record => true,
        }
    }
}

impl Phase {
    pub fn key(self) -> &'static str {
        match self {
            Phase::Causal => "causal",
            Phase::ZeroPhase => "zero_phase",
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            Phase::Causal => "(1) causal + delay shift",
            Phase::ZeroPhase => "(2) zero-phase",
        }
    }
}

/// Samples of odd extension ([`zero_phase_fixed`]) at each end: the slowest pole of the
/// 20 Hz cascade has radius 0.978, so a start-up transient decays by 1e-9 over this many.
pub const ZERO_PHASE_PAD: usize = 1000;

/// Zero-phase Butterworth of a raw Q14 indicator sequence (`Output::raw_q14`, the fixed
/// cascade's Q31 input): the sequence is extended at each end by its odd reflection
/// (`2 x[0] - x[i]`, [`ZERO_PHASE_PAD`] samples, fewer for short inputs), run forward
/// through a fresh [`FixedCascadeState`] with the firmware's [`coefficients::SECTIONS_FIXED`],
/// reversed, run through a second fresh cascade, reversed back and trimmed. Output in the
/// input's format (Q14 counts), one value per input sample.
pub fn zero_phase_fixed(x: &[i32]) -> Vec<i32> {
    let n = x.len();
    if n == 0 {
        return Vec::new();
    }
    let pad = ZERO_PHASE_PAD.min(n - 1);
    let odd = |edge: i32, v: i32| {
        (2 * edge as i64 - v as i64).clamp(i32::MIN as i64, i32::MAX as i64) as i32
    };
    let mut ext = Vec::with_capacity(n + 2 * pad);
    ext.extend((1..=pad).rev().map(|i| odd(x[0], x[i])));
    ext.extend_from_slice(x);
    ext.extend((1..=pad).map(|i| odd(x[n - 1], x[n - 1 - i])));
    let table = &coefficients::SECTIONS_FIXED;
    let mut forward = FixedCascadeState::new();
    let ext: Vec<i32> = ext.iter().map(|&v| forward.step(table, v)).collect();
    let mut backward = FixedCascadeState::new();
    let mut out: Vec<i32> = ext.iter().rev().map(|&v| backward.step(table, v)).collect();
    out.reverse();
    out.truncate(pad + n);
    out.drain(..pad);
    out
}

/// One filtered indicator of one crossing, per valid sample: frame index, the indicator's
/// reference position and the front-axle position of the frame its content comes from, value.
#[derive(Clone, Debug, Default)]
struct Curve {
    index: Vec<usize>,
    x: Vec<f64>,
    front: Vec<f64>,
    value: Vec<f64>,
}

/// The causal and the zero-phase curve of `studied`'s indicator in `trace`.
fn curves(trace: &Trace, s: &Studied, delay: usize) -> Result<[Curve; 2], HarnessError> {
    let ind = s.indicator;
    // Causal: exactly the series the study compares (processing::compare_with).
    let f = trace.series(ind, Stage::Filtered, delay);
    let causal = Curve {
        front: f.index.iter().map(|&k| trace.x_front[k - delay]).collect(),
        index: f.index,
        x: f.x,
        value: f.value,
    };
    // Zero-phase: the raw series' positions (no lag), the raw Q14 values filtered both ways.
    let r = trace.series(ind, Stage::Raw, 0);
    if r.index.windows(2).any(|w| w[1] != w[0] + 1) {
        return Err(HarnessError::Runtime(format!(
            "{:?}: the valid samples of a crossing are not contiguous (a firmware restart?); \
             the zero-phase filter needs one run of samples",
            ind
        )));
    }
    let raw: Vec<i32> = r
        .index
        .iter()
        .map(|&k| trace.firmware[k].raw_q14[ind as usize])
        .collect();
    let zero = Curve {
        front: r.index.iter().map(|&k| trace.x_front[k]).collect(),
        value: r
            .index
            .iter()
            .zip(zero_phase_fixed(&raw))
            .map(|(&k, v)| v as f64 * trace.firmware[k].indicator_lsb_m)
            .collect(),
        index: r.index,
        x: r.x,
    };
    Ok([causal, zero])
}

/// RMS of (damaged − reference) over the samples of `window` (matched by frame index, placed
/// by the damaged crossing's position, as [`processing::compare_with`] does). For the bridge
/// window and the causal curves this is `compare_with`'s RMS, bit for bit.
fn window_rms(d: &Curve, r: &Curve, window: Window, p: &Params) -> f64 {
    let mut diffs = Vec::with_capacity(d.index.len());
    let mut j = 0;
    for i in 0..d.index.len() {
        while j < r.index.len() && r.index[j] < d.index[i] {
            j += 1;
        }
        if j == r.index.len() || r.index[j] != d.index[i] {
            continue;
        }
        if window.contains(d.x[i], d.front[i], p) {
            diffs.push(d.value[i] - r.value[j]);
        }
    }
    stats::rms(diffs)
}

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
        (v[0], paper::statistics::median(&v), v[v.len() - 1])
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
    pub phase: Phase,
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

/// Everything [`markdown`] and [`csv_files`] need.
#[derive(Clone, Debug)]
pub struct Sensitivity {
    pub settings: Settings,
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
}

impl Sensitivity {
    pub fn cell(&self, indicator: &str, r: Reference, w: Window, ph: Phase) -> Option<&Cell> {
        self.cells.iter().find(|c| {
            c.indicator == indicator && c.reference == r && c.window == w && c.phase == ph
        })
    }
}

/// The paper study's grid ([`paper::Study::grid`]) for `seed` with one noise block and `runs`
/// runs: conditions in [`STUDIED`] order, crossing seeds the study's.
pub fn study_grid(seed: u64, block: &NoiseBlock, runs: usize) -> Grid {
    let mut study = paper::Study::paper(seed, 1);
    study.runs = runs;
    study.mc_runs = runs;
    study.blocks = vec![block.clone()];
    study.grid()
}

/// RMS per level and run of `STUDIED[si]` from a one-block grid's rows (level 0 stays NaN).
fn rows_matrix(grid: &Grid, results: &[GroupResult], si: usize) -> Vec<Vec<f64>> {
    let slot = campaign::INDICATORS
        .iter()
        .position(|&i| i == STUDIED[si].indicator)
        .unwrap_or(0);
    let mut m = vec![vec![f64::NAN; grid.runs]; grid.damage.len()];
    for g in results {
        let (c, run) = grid.group_coordinates(g.group);
        if c != si {
            continue;
        }
        for row in &g.rows {
            if let Some(cmp) = row.comparison[slot] {
                m[row.level][run] = cmp.rms;
            }
        }
    }
    m
}

/// Normal-assumption P of each adjacent damaged pair (as the paper study's Table 2).
fn pair_probabilities(m: &[Vec<f64>]) -> Vec<f64> {
    (1..LEVELS.len() - 1)
        .map(|lower| stats::failed_diagnosis_normal(&m[lower], &m[lower + 1]))
        .collect()
}

/// The trace of `layout` from a crossing read by both layouts (5-sensor, 3-sensor).
fn layout_trace(both: &(Trace, Trace), layout: SensorLayout) -> &Trace {
    if layout == SensorLayout::Five {
        &both.0
    } else {
        &both.1
    }
}

/// [`compute_with`] with [`Settings::full`] (or [`Settings::quick`]) and no progress bar.
pub fn compute(
    engine: &Engine,
    seed: u64,
    threads: usize,
    quick: bool,
) -> Result<Sensitivity, HarnessError> {
    let settings = if quick {
        Settings::quick()
    } else {
        Settings::full()
    };
    compute_with(engine, &settings, seed, threads, &ProgressBar::hidden())
}

/// Runs the seed spread and the sensitivity table (no files written). `progress` counts
/// [`Settings::crossings`].
pub fn compute_with(
    engine: &Engine,
    settings: &Settings,
    seed: u64,
    threads: usize,
    progress: &ProgressBar,
) -> Result<Sensitivity, HarnessError> {
    settings.validate()?;
    let delay = processing::filter_group_delay_samples().round() as usize;
    let seeds: Vec<u64> = (0..settings.seeds as u64)
        .map(|i| seed.wrapping_add(i))
        .collect();
    let run = |seed: u64, block: &NoiseBlock, keep: Keep| {
        let grid = study_grid(seed, block, settings.runs);
        grid.validate()?;
        let groups: Vec<usize> = (0..grid.groups()).collect();
        let results = campaign::run_groups(engine, &grid, &groups, threads, &|_| keep, progress)?;
        Ok::<_, HarnessError>((grid, results))
    };

    // The sensitivity table's crossings (traces kept); their rows are also the spread's first
    // seed at that noise.
    let (grid, results) = run(seed, &settings.block, Keep::Traces)?;
    let mut spread = Vec::new();
    for block in &settings.spread_blocks {
        // seed -> studied -> pairs
        let mut per_seed: Vec<Vec<Vec<f64>>> = Vec::new();
        for &s in &seeds {
            let ps = if s == seed && *block == settings.block {
                (0..STUDIED.len())
                    .map(|si| pair_probabilities(&rows_matrix(&grid, &results, si)))
                    .collect()
            } else {
                let (g, r) = run(s, block, Keep::Nothing)?;
                (0..STUDIED.len())
                    .map(|si| pair_probabilities(&rows_matrix(&g, &r, si)))
                    .collect()
            };
            per_seed.push(ps);
        }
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
    let lead = paper::study::KURTOSIS * grid.runs;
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
                for phase in PHASES {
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
    })
}

const KURTOSIS_KEY: &str = "kurtosis";

/// The report section: the seed spread, the sensitivity table and a paragraph reading them.
pub fn markdown(s: &Sensitivity) -> String {
    let mut out = String::new();
    let runs = s.settings.runs;
    let _ = writeln!(out, "## How firm is Table 2: seed spread\n");
    let _ = writeln!(
        out,
        "Table 2's {runs}-run normal-assumption probability of a failed diagnosis for {} study \
         seeds ({} to {}; each seed has its own carpet, tracks and noise; the first is this \
         study's, so its column equals this study's Table 2 at that noise). The paper's values \
         are the kurtosis'. *inside*: the paper's value lies within the seeds' [min, max].\n",
        s.seeds.len(),
        s.seeds.first().copied().unwrap_or(s.seed),
        s.seeds.last().copied().unwrap_or(s.seed),
    );
    let _ = writeln!(
        out,
        "| noise | indicator | levels | paper | seed {} | min | median | max | seeds with P >= paper | inside |",
        s.seed
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    for r in &s.spread {
        let (lo, med, hi) = r.range();
        let (above, inside) = match (r.paper, r.paper_inside()) {
            (Some(p), Some(inside)) => (
                format!(
                    "{} of {}",
                    r.p.iter().filter(|&&v| v >= p).count(),
                    r.p.len()
                ),
                if inside { "yes" } else { "no" }.to_owned(),
            ),
            _ => ("-".into(), "-".into()),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.block.label,
            r.indicator,
            r.label,
            r.paper.map_or("-".into(), fmt_p),
            fmt_p(r.p[0]),
            fmt_p(lo),
            fmt_p(med),
            fmt_p(hi),
            above,
            inside
        );
    }
    let _ = writeln!(out, "\nPer seed:\n");
    for block in &s.settings.spread_blocks {
        let rows: Vec<&SpreadRow> = s.spread.iter().filter(|r| r.block == *block).collect();
        let _ = writeln!(
            out,
            "| seed ({}) | {} |",
            block.label,
            rows.iter()
                .map(|r| format!("{} {}", r.indicator, r.label))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let _ = writeln!(out, "|---|{}", "---|".repeat(rows.len()));
        for (i, seed) in s.seeds.iter().enumerate() {
            let cells: Vec<String> = rows.iter().map(|r| fmt_p(r.p[i])).collect();
            let _ = writeln!(out, "| {seed} | {} |", cells.join(" | "));
        }
        let _ = writeln!(out);
    }

    let _ = writeln!(out, "## How firm is Table 2: what the paper leaves open\n");
    let _ = writeln!(
        out,
        "The same {runs} runs per level (seed {}, {}), compared in {} ways. Reference: (a) each \
         run's own noisy healthy crossing (this study's method); (b) one noiseless healthy \
         crossing on the carpet's centre track; (c) one noisy healthy crossing (not one of the \
         {runs} runs) shared by all runs. RMS window: (i) the indicator's reference point on \
         the bridge, 0 to {} m (this study's); (ii) while an axle is on the bridge, front axle \
         entering to rear axle leaving ({} m of travel); (iii) the whole record (the {} m \
         approach included). Filter: (1) firmware-core's causal fixed-point Butterworth, each \
         sample placed {} frames earlier (this study's); (2) zero-phase: the same firmware-core \
         fixed-point cascade and table run forward over the raw indicator and then backward \
         over its output (odd extension of {} samples at each end; squared magnitude, -6 dB at \
         20 Hz), placed at its own frame. Floor: mean healthy RMS (run r against run r + 1 for \
         (a), against the reference for (b), (c)); 10 % / floor: mean 10 % RMS over the floor. \
         P: Table 2's normal-assumption probability over the {runs} runs (with a shared \
         reference, (b) and (c), the runs' RMS values share a crossing and are no longer \
         independent draws).\n",
        s.seed,
        s.settings.block.label,
        REFERENCES.len() * WINDOWS.len() * PHASES.len(),
        s.params.span,
        s.params.span + s.params.axle_spacing,
        s.params.approach_length,
        s.delay,
        ZERO_PHASE_PAD,
    );
    for st in &STUDIED {
        let _ = writeln!(out, "### {}\n", st.title);
        let labels: Vec<String> = (1..LEVELS.len() - 1)
            .map(|lower| {
                let label = pair_label(lower);
                match paper_value(st, &label) {
                    Some(p) => format!("P {label} (paper {})", fmt_p(p)),
                    None => format!("P {label}"),
                }
            })
            .collect();
        let _ = writeln!(
            out,
            "| reference | window | filter | floor (um) | 10 % (um) | 10 % / floor | {} |",
            labels.join(" | ")
        );
        let _ = writeln!(
            out,
            "|---|---|---|---|---|---|{}",
            "---|".repeat(labels.len())
        );
        for c in s.cells.iter().filter(|c| c.indicator == st.key) {
            let ps: Vec<String> = c.p.iter().map(|&p| fmt_p(p)).collect();
            let _ = writeln!(
                out,
                "| {} | {} | {} | {:.3} | {:.3} | {:.2} | {} |",
                c.reference.label(),
                c.window.label(),
                c.phase.label(),
                c.floor() * 1e6,
                c.rms[1].0 * 1e6,
                c.ratio_10(),
                ps.join(" | ")
            );
        }
        let _ = writeln!(out);
    }
    let _ = writeln!(out, "{}\n", reading(s));
    let _ = writeln!(
        out,
        "Data: [`seed_spread.csv`](seed_spread.csv), [`sensitivity.csv`](sensitivity.csv)."
    );
    out
}

/// The paragraph reading the two tables, from their numbers.
fn reading(s: &Sensitivity) -> String {
    let mut t = String::new();
    for block in &s.settings.spread_blocks {
        let rows: Vec<&SpreadRow> = s
            .spread
            .iter()
            .filter(|r| r.block == *block && r.indicator == KURTOSIS_KEY && r.paper.is_some())
            .collect();
        let inside = rows
            .iter()
            .filter(|r| r.paper_inside() == Some(true))
            .count();
        if let Some(first) = rows.first() {
            let (lo, _, hi) = first.range();
            let _ = write!(
                t,
                "At {}, the kurtosis' {}-run P for {} ranges from {} to {} over {} seeds \
                 (paper {}); {} of the paper's {} values lie inside the seeds' range. ",
                block.label,
                s.settings.runs,
                first.label,
                fmt_p(lo),
                fmt_p(hi),
                first.p.len(),
                fmt_p(first.paper.unwrap_or(f64::NAN)),
                inside,
                rows.len()
            );
        }
        let curvature_max = s
            .spread
            .iter()
            .filter(|r| r.block == *block && r.indicator != KURTOSIS_KEY)
            .flat_map(|r| r.p.iter().copied())
            .fold(0.0, f64::max);
        let _ = write!(
            t,
            "The curvature without pitch's largest P over all seeds and pairs at {} is {}. ",
            block.label,
            fmt_p(curvature_max)
        );
    }
    let cells: Vec<&Cell> = s
        .cells
        .iter()
        .filter(|c| c.indicator == KURTOSIS_KEY)
        .collect();
    let extreme = |max: bool| {
        cells
            .iter()
            .copied()
            .reduce(|a, b| if (b.p[0] > a.p[0]) == max { b } else { a })
    };
    let name = |c: &Cell| {
        format!(
            "{}, {}, {}",
            c.reference.label(),
            c.window.label(),
            c.phase.label()
        )
    };
    let today = s.cell(
        KURTOSIS_KEY,
        Reference::PerRun,
        Window::Bridge,
        Phase::Causal,
    );
    if let (Some(lo), Some(hi), Some(today)) = (extreme(false), extreme(true), today) {
        let _ = write!(
            t,
            "Over the {} comparisons of the same crossings at {}, the kurtosis' 10-20 % P goes \
             from {} ({}) to {} ({}); this study's method gives {}. ",
            cells.len(),
            s.settings.block.label,
            fmt_p(lo.p[0]),
            name(lo),
            fmt_p(hi.p[0]),
            name(hi),
            fmt_p(today.p[0])
        );
    }
    let of = |r, w, p, f: fn(&Cell) -> f64| s.cell(KURTOSIS_KEY, r, w, p).map_or(f64::NAN, f);
    let today_floor = of(
        Reference::PerRun,
        Window::Bridge,
        Phase::Causal,
        Cell::floor,
    );
    let _ = write!(
        t,
        "Against a noiseless reference the kurtosis' noise floor is {:.2} times the per-run \
         one (bridge window, causal), against a shared noisy one {:.2} times; the 10 % / floor \
         ratio (per-run reference, causal) is {:.2} on the bridge, {:.2} while an axle is on \
         it and {:.2} over the whole record, and {:.2} on the bridge with the zero-phase filter.",
        of(
            Reference::Noiseless,
            Window::Bridge,
            Phase::Causal,
            Cell::floor
        ) / today_floor,
        of(
            Reference::Shared,
            Window::Bridge,
            Phase::Causal,
            Cell::floor
        ) / today_floor,
        of(
            Reference::PerRun,
            Window::Bridge,
            Phase::Causal,
            Cell::ratio_10
        ),
        of(
            Reference::PerRun,
            Window::VehicleOn,
            Phase::Causal,
            Cell::ratio_10
        ),
        of(
            Reference::PerRun,
            Window::Record,
            Phase::Causal,
            Cell::ratio_10
        ),
        of(
            Reference::PerRun,
            Window::Bridge,
            Phase::ZeroPhase,
            Cell::ratio_10
        ),
    );
    t
}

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
            paper::PAPER_TABLE2.first().map(|(_, p)| *p)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_phase_keeps_a_constant() {
        for c in [0, 1, -7, 123_456, -(1 << 29)] {
            let y = zero_phase_fixed(&vec![c; 3000]);
            assert_eq!(y.len(), 3000);
            let worst = y
                .iter()
                .map(|&v| (v as i64 - c as i64).abs())
                .max()
                .unwrap();
            assert!(worst <= 1, "constant {c}: off by {worst} LSB");
        }
    }

    #[test]
    fn zero_phase_has_no_lag_on_a_symmetric_pulse() {
        // Gaussian pulse, sigma 20 samples (content well below 20 Hz), centred at 2500.
        let n0 = 2500usize;
        let x: Vec<i32> = (0..5000)
            .map(|n| {
                let u = (n as f64 - n0 as f64) / 20.0;
                (1e8 * (-0.5 * u * u).exp()).round() as i32
            })
            .collect();
        let argmax = |v: &[i32]| (0..v.len()).max_by_key(|&i| v[i]).unwrap();
        let zero = zero_phase_fixed(&x);
        assert!(
            (argmax(&zero) as i64 - n0 as i64).abs() <= 1,
            "zero-phase peak at {}",
            argmax(&zero)
        );
        // Also symmetric about the centre, within the fixed point's rounding (1e-6 of the peak).
        let asymmetry = (1..200)
            .map(|k| (zero[n0 + k] - zero[n0 - k]).abs())
            .max()
            .unwrap();
        assert!(asymmetry < 100, "asymmetry {asymmetry} of {}", zero[n0]);
        // The causal cascade alone lags by about its group delay (45.8 samples at DC; the
        // pulse peaks 49 samples late).
        let mut c = FixedCascadeState::new();
        let causal: Vec<i32> = x
            .iter()
            .map(|&v| c.step(&coefficients::SECTIONS_FIXED, v))
            .collect();
        let lag = argmax(&causal) as f64 - n0 as f64;
        assert!(
            (lag - processing::filter_group_delay_samples()).abs() < 5.0,
            "lag {lag}"
        );
    }

    #[test]
    fn zero_phase_of_short_inputs() {
        assert!(zero_phase_fixed(&[]).is_empty());
        assert_eq!(zero_phase_fixed(&[5]).len(), 1);
        assert_eq!(zero_phase_fixed(&[5, 5, 5]).len(), 3);
    }

    #[test]
    fn windows_are_as_documented() {
        let p = Params::default();
        assert!(Window::Bridge.contains(0.0, -100.0, &p));
        assert!(!Window::Bridge.contains(-0.01, 5.0, &p));
        assert!(Window::VehicleOn.contains(-3.0, 0.0, &p));
        assert!(Window::VehicleOn.contains(50.0, p.span + p.axle_spacing, &p));
        assert!(!Window::VehicleOn.contains(10.0, -0.01, &p));
        assert!(Window::Record.contains(-90.0, -90.0, &p));
    }
}
