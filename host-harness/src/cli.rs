//! Command-line interface of `tsd`. Option names are the model's vocabulary: a `Params` field
//! with underscores turned into dashes (`--crack-position`), which is also the FMI parameter
//! name with dashes turned back into underscores.
//!
//! Parsing checks only the *form* of a value (a number, one of the listed words); the allowed
//! *range* of every model parameter is checked by the model itself (`Params::validate`), so
//! the ranges are written once, in fmu/src/model.

use clap::{Args, Parser, Subcommand};
use firmware_core::FilterVariant;
use fmu::model::{Integrator, Noise, Params, RoadClass, RoadKind, SensorLayout};
use harness_core::campaign::Shard;
use harness_core::engine::EngineRequest;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "tsd",
    version,
    about = "TSD drive-by bridge damage detection: drive TsdBridge.fmu, process the sensor \
             stream with firmware-core, reproduce the paper, run campaigns"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// One crossing as CSV: t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1..hN,
    /// road1..roadN,bridge1..bridgeN (SI units, floats that round-trip).
    Simulate(SimulateArgs),
    /// Reproduce the paper's sections 3-5: DIR/report.md with figures, CSVs and Table 2.
    Paper(PaperArgs),
    /// Monte Carlo grid (damage x runs x speed x SNR x sensors), one CSV row per crossing.
    Campaign(CampaignArgs),
    /// Merge the CSV shards of a campaign (`--shard K/N` outputs) into one file.
    Merge(MergeArgs),
    /// How small a crack, how much noise, how fast, how warm: failed-diagnosis probabilities
    /// and the minimum detectable damage over damage x noise x speed x crack position x
    /// spread of Young's modulus, both indicators: DIR/detectability.md with figures and CSVs.
    Detectability(DetectabilityArgs),
    /// Couple TsdBridge.fmu and TsdProcessor.fmu (1 ms steps, the bridge's frame outputs into
    /// the processor's inputs) and write the processor outputs as CSV: t (the frame's time),
    /// then the columns `simulate --processed` adds.
    Cosim(CosimArgs),
    /// Write an SSP 1.0 package (TsdSystem.ssp) of both FMUs connected, with the crossing's
    /// parameters bound for both.
    Ssp(SspArgs),
    /// Run firmware-core's Processor over a recording (CSV time_s, distance_m, h1_m..hN_m,
    /// optionally pitch_rad): DIR/indicators.csv, one PNG per indicator, DIR/summary.md.
    Process(ProcessArgs),
    /// Judge crossings against healthy baseline crossings of one bridge (recordings):
    /// DIR/compare.json, DIR/compare.md, one figure per crossing.
    Compare(CompareArgs),
}

/// Where crossings are simulated.
#[derive(Args, Debug, Clone)]
pub struct EngineArgs {
    /// The FMU to drive (FMI 2.0 co-simulation). Default: target/fmu/TsdBridge.fmu of the
    /// workspace (built by `cargo xtask fmu`).
    #[arg(long, value_name = "PATH")]
    pub fmu: Option<PathBuf>,
    /// Run the model in-process instead of through the FMU (the test oracle).
    #[arg(long, conflicts_with = "fmu")]
    pub in_process: bool,
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub engine: EngineArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Output CSV file (stdout when absent).
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// Add firmware-core's outputs per sample (each sample pushed through the Processor as
    /// `tsd paper` does), named as TsdProcessor.fmu's outputs: curvature_raw,
    /// curvature_filtered, curvature_no_pitch_raw, curvature_no_pitch_filtered, kurtosis_raw,
    /// kurtosis_filtered, status, frame_count, travelled, filter_group_delay.
    #[arg(long)]
    pub processed: bool,
    /// The filter arithmetic of the _filtered columns: q31 (fixed point) or f32 (needs
    /// --processed).
    #[arg(long, value_name = "q31|f32", default_value = "q31", value_parser = parse_filter, requires = "processed")]
    pub filter: FilterVariant,
    /// Write the crossing as a recording (time_s,distance_m,h1_m..hN_m,pitch_rad: the input
    /// of `tsd process` and `tsd compare`) to this file instead of the crossing CSV.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["out", "processed"])]
    pub recording: Option<PathBuf>,
}

/// The firmware options of a recording (absent: the paper's, `Config::for_sensors`).
#[derive(Args, Debug, Clone)]
pub struct FirmwareArgs {
    /// Distance between neighbouring sensors, m (sensor 1 foremost).
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub sensor_spacing: f64,
    /// Sensor resolution, m per count (readings become round(h / resolution)).
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub sensor_resolution: Option<f64>,
    /// Measured-pitch resolution, rad per count.
    #[arg(long, value_name = "RAD", value_parser = parse_f64, allow_negative_numbers = true)]
    pub pitch_resolution: Option<f64>,
    /// Odometer resolution, m per count.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub odometer_resolution: Option<f64>,
    /// Highest speed, m/s: a larger odometer step restarts the firmware's buffers.
    #[arg(long, value_name = "M/S", value_parser = parse_f64, allow_negative_numbers = true)]
    pub speed_max: Option<f64>,
    /// Longest run of missing frames the firmware bridges by interpolation.
    #[arg(long, value_name = "N", value_parser = parse_u32)]
    pub max_gap_frames: Option<u32>,
}

#[derive(Args, Debug)]
pub struct ProcessArgs {
    /// The recording (CSV).
    #[arg(value_name = "REC.csv")]
    pub recording: PathBuf,
    #[command(flatten)]
    pub firmware: FirmwareArgs,
    /// The filter arithmetic of the _filtered columns: q31 (fixed point) or f32.
    #[arg(long, value_name = "q31|f32", default_value = "q31", value_parser = parse_filter)]
    pub filter: FilterVariant,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Healthy baseline crossings (recordings), at least 2.
    #[arg(long, value_name = "FILE", num_args = 1.., required = true)]
    pub baseline: Vec<PathBuf>,
    /// Crossings to judge (recordings); repeat or list several.
    #[arg(long, value_name = "FILE", num_args = 1.., required = true)]
    pub crossing: Vec<PathBuf>,
    #[command(flatten)]
    pub firmware: FirmwareArgs,
    /// distance_m at which sensor 1 is over the bridge's first support, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub bridge_start: f64,
    /// Span between the supports, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub bridge_length: f64,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// The chain both `tsd cosim` and `tsd ssp` couple: the two FMUs, the crossing and the
/// processor's filter arithmetic.
#[derive(Args, Debug)]
pub struct ChainArgs {
    /// The bridge FMU (target/fmu/TsdBridge.fmu after `cargo xtask fmu`).
    #[arg(long, value_name = "PATH")]
    pub bridge: PathBuf,
    /// The processor FMU (target/fmu/TsdProcessor.fmu after `cargo xtask fmu`).
    #[arg(long, value_name = "PATH")]
    pub processor: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
    /// The processor's filter arithmetic: q31 (fixed point) or f32.
    #[arg(long, value_name = "q31|f32", default_value = "q31", value_parser = parse_filter)]
    pub filter: FilterVariant,
}

#[derive(Args, Debug)]
pub struct CosimArgs {
    #[command(flatten)]
    pub chain: ChainArgs,
    /// Output CSV file (stdout when absent).
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
}

/// `tsd ssp`: the FMUs are copied into the package.
#[derive(Args, Debug)]
pub struct SspArgs {
    #[command(flatten)]
    pub chain: ChainArgs,
    /// The .ssp file to write.
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct PaperArgs {
    #[command(flatten)]
    pub engine: EngineArgs,
    /// Output directory (created): report.md, fig*.png, fig*.csv, table2.csv.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Reduced run for tests: 3 runs per level instead of 15, a Monte Carlo of 8 runs, and
    /// fewer seeds, runs and crossings in the seed spread, sensitivity and speed adjustment.
    #[arg(long)]
    pub quick: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Runs per damage level of the large Monte Carlo behind the empirical failure
    /// probabilities (values below --runs add nothing). Default 1000 (8 with --quick).
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub mc_runs: Option<usize>,
    /// Runs per damage level for Fig. 12 / 15 and the normal-assumption Table 2 (paper: 15).
    #[arg(long, value_name = "N", value_parser = parse_positive_count)]
    pub runs: Option<usize>,
    /// Master seed of the study: every crossing's seed is derived from it.
    #[arg(long, value_name = "N", default_value_t = 2017, value_parser = parse_u64)]
    pub seed: u64,
    /// The first of the two noise blocks of the repeated crossings (sections 4.1, 5): eq. 13
    /// as written, signal-to-noise ratio in dB (the paper's "SNR level of 75").
    #[arg(long, value_name = "DB", default_value_t = 75.0, value_parser = parse_f64, allow_negative_numbers = true)]
    pub snr: f64,
    /// The second noise block: an absolute standard deviation, m, on every sensor reading (the
    /// measured pitch gets sigma / axle spacing). Both blocks always run; this sets the second
    /// block's sigma. Default 5e-6 (the paper's "noise of 5 microns").
    #[arg(long, value_name = "M", value_parser = parse_f64)]
    pub noise_std: Option<f64>,
    /// A finished `tsd detectability` output directory: report.md's verdict cites its
    /// minimum detectable damage (min_detectable.csv, detectability.csv). `cargo xtask paper`
    /// runs that study first and passes OUT/detectability.
    #[arg(long, value_name = "DIR")]
    pub detectability: Option<PathBuf>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = parse_positive_count)]
    pub threads: Option<usize>,
}

#[derive(Args, Debug)]
pub struct CampaignArgs {
    #[command(flatten)]
    pub engine: EngineArgs,
    /// Output CSV (stdout when absent).
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// Damage levels (comma-separated crack depth ratios; 0 = healthy reference).
    #[arg(long, value_name = "LIST", default_value = "0,0.1,0.2,0.3,0.4,0.5", value_parser = parse_f64_list)]
    pub damage: F64List,
    /// Runs (independent track draws and noise) per grid point.
    #[arg(long, value_name = "N", default_value_t = 15, value_parser = parse_positive_count)]
    pub runs: usize,
    /// Vehicle speeds, m/s (comma-separated).
    #[arg(long, value_name = "LIST", default_value = "20", value_parser = parse_f64_list)]
    pub speeds: F64List,
    /// Signal-to-noise ratios, dB (comma-separated; "none" for no noise). Default 75, unless
    /// --noise-std is given.
    #[arg(long, value_name = "LIST", value_parser = parse_snr_list)]
    pub snr: Option<SnrList>,
    /// Noise as absolute standard deviations, m (comma-separated; after the --snr values):
    /// every sensor reading gets this sigma, the measured pitch sigma / axle spacing.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list)]
    pub noise_std: Option<F64List>,
    /// Sensor layouts (comma-separated, 3 and/or 5).
    #[arg(long, value_name = "LIST", default_value = "5", value_parser = parse_sensors_list)]
    pub sensors: SensorsList,
    /// Master seed: every crossing's seed is derived from it and the crossing's grid index.
    #[arg(long, value_name = "N", default_value_t = 2017, value_parser = parse_u64)]
    pub seed: u64,
    /// Run only piece K of N (1-based), e.g. 3/8 for a Slurm array task.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = parse_positive_count)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Road carpet seed (the same carpet for every crossing); default: --seed, as in
    /// `tsd paper`, so the default campaign is the paper's Monte Carlo grid.
    #[arg(long, value_name = "N", value_parser = parse_u64)]
    pub road_seed: Option<u64>,
    /// Discard the journal of an interrupted run (OUT.journal next to --out) and start again.
    /// Without it a rerun of the same command continues from the journal, computing only the
    /// crossings it lacks; a journal of another grid or shard is refused.
    #[arg(long)]
    pub restart: bool,
}

#[derive(Args, Debug)]
pub struct DetectabilityArgs {
    #[command(flatten)]
    pub engine: EngineArgs,
    /// Output directory (created): detectability.md, PNG + CSV figures, detectability.csv,
    /// min_detectable.csv and campaign.csv (every crossing). With --shard only campaign.csv,
    /// this shard's crossings, for `tsd merge`.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Reduced run (about a minute): fewer runs per cell and a smaller grid.
    #[arg(long)]
    pub quick: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Runs per grid cell: each failure probability is counted over this many independent
    /// pairs. Default 240 (24 with --quick).
    #[arg(long, value_name = "N", value_parser = parse_positive_count)]
    pub runs: Option<usize>,
    /// Damage levels, crack depth ratios > 0, increasing (the healthy reference and a second
    /// healthy crossing for the noise floor are added). Default 0.02,0.05,0.1,0.15,0.2,0.3,0.5.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list)]
    pub damage: Option<F64List>,
    /// Noise standard deviations on every sensor reading, m (as every other --noise-std).
    /// Default 0.5e-6,1e-6,2e-6,5e-6,10e-6.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list)]
    pub noise_std: Option<F64List>,
    /// Vehicle speeds, m/s. Default 10,15,20,25,30.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list)]
    pub speeds: Option<F64List>,
    /// Crack positions from the left support, m; the first is the one of the noise x speed
    /// map, the others are run at --side-speed. Default 13.5,5,10.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list)]
    pub crack_positions: Option<F64List>,
    /// Spreads of Young's modulus between crossings (relative standard deviations, 0.01 =
    /// 1 %), run at --side-speed and the first crack position. Default 0,0.005,0.01,0.03.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list)]
    pub youngs_sigma: Option<F64List>,
    /// Speed of the crack-position and Young's-modulus blocks, m/s (one of --speeds).
    #[arg(long, value_name = "M/S", default_value_t = 20.0, value_parser = parse_f64)]
    pub side_speed: f64,
    /// Master seed: every crossing's seed is derived from it, the run and the level.
    #[arg(long, value_name = "N", default_value_t = 2017, value_parser = parse_u64)]
    pub seed: u64,
    /// Simulate only piece K of N (1-based) and write its crossings to DIR/campaign.csv;
    /// `tsd merge` the pieces and analyse the result with --from.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with = "from")]
    pub shard: Option<Shard>,
    /// Analyse this merged campaign CSV (written by the same grid options) instead of
    /// simulating.
    #[arg(long, value_name = "CSV")]
    pub from: Option<PathBuf>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = parse_positive_count)]
    pub threads: Option<usize>,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shard CSV files written by `tsd campaign --shard K/N`.
    #[arg(required = true, value_name = "FILE")]
    pub inputs: Vec<PathBuf>,
    /// Output CSV (stdout when absent).
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
}

/// Model parameters of one crossing. Absent options keep the paper scenario's values.
#[derive(Args, Debug, Clone, Default)]
pub struct ModelArgs {
    /// Damage level: crack depth / beam depth, 0 = healthy.
    #[arg(long, value_name = "RATIO", value_parser = parse_f64, allow_negative_numbers = true)]
    pub damage: Option<f64>,
    /// Crack position from the left support, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub crack_position: Option<f64>,
    /// Vehicle speed, m/s.
    #[arg(long, value_name = "M/S", value_parser = parse_f64, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Road: smooth, iso (ISO 8608 random carpet) or file:PATH (CSV x,elevation[,…]).
    #[arg(long, value_name = "KIND", value_parser = parse_road)]
    pub road: Option<RoadKind>,
    /// ISO 8608 roughness: paper (Gd(n0) = 8e-6 m^3), A, B, C, D or E.
    #[arg(long, value_name = "CLASS", value_parser = parse_road_class)]
    pub road_class: Option<RoadClass>,
    /// Tyre-patch moving-average length, m (0 disables).
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub tyre_patch: Option<f64>,
    /// Seed of the crossing (track draw and noise).
    #[arg(long, value_name = "N", value_parser = parse_u64)]
    pub seed: Option<u64>,
    /// Seed of the road carpet.
    #[arg(long, value_name = "N", value_parser = parse_u64)]
    pub road_seed: Option<u64>,
    /// Carpet track index (0-based; -1 draws it from the transverse-position distribution).
    #[arg(long, value_name = "INDEX", value_parser = parse_track, allow_negative_numbers = true)]
    pub track: Option<TrackChoice>,
    /// Sensor layout: 3 (+2, 0, -2 m) or 5 (+2, +1, 0, -1, -2 m).
    #[arg(long, value_name = "3|5", value_parser = parse_sensors)]
    pub sensors: Option<SensorLayout>,
    /// Measurement noise as a signal-to-noise ratio, dB (eq. 13).
    #[arg(long, value_name = "DB", value_parser = parse_f64, conflicts_with = "noise_std", allow_negative_numbers = true)]
    pub snr: Option<f64>,
    /// Measurement noise as an absolute standard deviation, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub noise_std: Option<f64>,
    /// Time integration: wilson (Wilson-theta, paper) or newmark (average acceleration).
    #[arg(long, value_name = "NAME", value_parser = parse_integrator)]
    pub integrator: Option<Integrator>,
    /// Number of beam elements.
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub elements: Option<usize>,
    /// Time step, s (= sensor sampling interval).
    #[arg(long, value_name = "S", value_parser = parse_f64, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Distance of the front axle before the left support at t = 0, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub approach_length: Option<f64>,
    /// Extra time simulated after the rear axle leaves the bridge, s.
    #[arg(long, value_name = "S", value_parser = parse_f64, allow_negative_numbers = true)]
    pub extra_time: Option<f64>,
    /// Sensor resolution, m per count.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub sensor_resolution: Option<f64>,
    /// Standard deviation of the vehicle's transverse position, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_negative_numbers = true)]
    pub track_sigma: Option<f64>,
}

impl EngineArgs {
    /// The engine these options ask for.
    pub fn request(&self) -> EngineRequest {
        EngineRequest {
            fmu: self.fmu.clone(),
            in_process: self.in_process,
        }
    }
}

impl ModelArgs {
    /// `base` with every given option applied (ranges are checked later by the model).
    pub fn apply(&self, base: &Params) -> Params {
        let mut p = base.clone();
        macro_rules! set {
            ($($f:ident),*) => { $( if let Some(v) = self.$f.clone() { p.$f = v; } )* };
        }
        set!(
            damage,
            crack_position,
            speed,
            road,
            road_class,
            tyre_patch,
            seed,
            road_seed,
            sensors,
            integrator,
            elements,
            dt,
            approach_length,
            extra_time,
            sensor_resolution,
            track_sigma
        );
        if let Some(TrackChoice(t)) = self.track {
            p.track = t;
        }
        if let Some(snr) = self.snr {
            p.noise = Noise::SnrDb(snr);
        }
        if let Some(std) = self.noise_std {
            p.noise = Noise::Std(std);
        }
        p
    }
}

// ---- value parsers: form only, with the accepted form in the message ----

fn parse_f64(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .map_err(|_| "expected a number, e.g. 0.3 or 1e-6".to_owned())
}

fn parse_u64(s: &str) -> Result<u64, String> {
    s.trim()
        .parse::<u64>()
        .map_err(|_| format!("expected an integer in [0, {}]", u64::MAX))
}

fn parse_u32(s: &str) -> Result<u32, String> {
    s.parse()
        .map_err(|_| "expected a whole number in [0, 4294967295]".to_string())
}

fn parse_count(s: &str) -> Result<usize, String> {
    s.trim()
        .parse::<usize>()
        .map_err(|_| "expected a non-negative integer".to_owned())
}

fn parse_positive_count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err("expected an integer >= 1".to_owned()),
    }
}

/// `--track`: `None` draws the track per crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrackChoice(pub Option<usize>);

fn parse_track(s: &str) -> Result<TrackChoice, String> {
    match s.trim().parse::<i64>() {
        Ok(-1) => Ok(TrackChoice(None)),
        Ok(n) if n >= 0 => Ok(TrackChoice(Some(n as usize))),
        _ => Err("expected -1 (draw the track) or a track index >= 0".to_owned()),
    }
}

fn parse_road(s: &str) -> Result<RoadKind, String> {
    // A relative file is relative to the current directory, made absolute: the FMU would
    // otherwise look for it inside its own resources/.
    let cwd = std::env::current_dir().ok();
    RoadKind::parse(s, Some(cwd.as_deref().unwrap_or(std::path::Path::new("."))))
        .map_err(|_| format!("expected {}", RoadKind::SPELLINGS))
}

fn parse_road_class(s: &str) -> Result<RoadClass, String> {
    RoadClass::from_name(s)
        .ok_or_else(|| format!("expected one of {}", RoadClass::NAMES.join(", ")))
}

fn parse_sensors(s: &str) -> Result<SensorLayout, String> {
    s.trim()
        .parse::<i64>()
        .ok()
        .and_then(SensorLayout::from_count)
        .ok_or_else(|| format!("expected {}", SensorLayout::COUNTS))
}

fn parse_filter(s: &str) -> Result<FilterVariant, String> {
    FilterVariant::from_name(s.trim()).ok_or_else(|| {
        format!(
            "expected {}",
            FilterVariant::ALL.map(FilterVariant::name).join(" or ")
        )
    })
}

fn parse_integrator(s: &str) -> Result<Integrator, String> {
    Integrator::from_name(s).ok_or_else(|| format!("expected {}", Integrator::NAMES.join(" or ")))
}

/// A comma-separated list of numbers (a newtype so clap treats it as one value).
#[derive(Clone, Debug, PartialEq)]
pub struct F64List(pub Vec<f64>);
/// A comma-separated list of SNRs in dB, `None` = no noise.
#[derive(Clone, Debug, PartialEq)]
pub struct SnrList(pub Vec<Option<f64>>);
/// A comma-separated list of sensor layouts.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorsList(pub Vec<SensorLayout>);

fn parse_list<T>(s: &str, item: fn(&str) -> Result<T, String>) -> Result<Vec<T>, String> {
    let v = s
        .split(',')
        .map(|x| item(x.trim()).map_err(|e| format!("item '{}': {e}", x.trim())))
        .collect::<Result<Vec<T>, String>>()?;
    if v.is_empty() {
        return Err("expected a comma-separated list".into());
    }
    Ok(v)
}

fn parse_f64_list(s: &str) -> Result<F64List, String> {
    parse_list(s, parse_f64).map(F64List)
}

fn parse_snr_list(s: &str) -> Result<SnrList, String> {
    parse_list(s, |x| {
        if x == "none" {
            Ok(None)
        } else {
            parse_f64(x)
                .map(Some)
                .map_err(|_| "expected a number (dB) or none".into())
        }
    })
    .map(SnrList)
}

fn parse_sensors_list(s: &str) -> Result<SensorsList, String> {
    parse_list(s, parse_sensors).map(SensorsList)
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    let err = || "expected K/N with 1 <= K <= N, e.g. 3/8".to_owned();
    let (k, n) = s.split_once('/').ok_or_else(err)?;
    let (index, count) = (
        k.trim().parse::<usize>().map_err(|_| err())?,
        n.trim().parse::<usize>().map_err(|_| err())?,
    );
    if index == 0 || index > count {
        return Err(err());
    }
    Ok(Shard { index, count })
}

/// Renders a clap error as the one line the team standard asks for (clap's own rendering adds
/// usage and tips on further lines).
pub fn one_line(err: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue};
    let rendered = err.render().to_string();
    let mut lines = rendered.lines().skip_while(|l| l.trim().is_empty());
    let mut line = lines
        .next()
        .unwrap_or("error: invalid command line")
        .trim()
        .to_owned();
    // "the following required arguments were not provided:" lists them on the next lines.
    if line.ends_with(':') {
        let listed: Vec<&str> = lines
            .take_while(|l| !l.trim().is_empty())
            .map(str::trim)
            .collect();
        line.push(' ');
        line.push_str(&listed.join(", "));
    }
    if let Some(ContextValue::Strings(valid)) = err.get(ContextKind::ValidValue) {
        line.push_str(&format!(" (allowed: {})", valid.join(", ")));
    }
    if let Some(ContextValue::String(s)) = err.get(ContextKind::SuggestedArg) {
        line.push_str(&format!(" (did you mean {s}?)"));
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;
    use harness_core::engine::option_name;

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        Cli::try_parse_from(std::iter::once("tsd").chain(args.iter().copied()))
    }

    #[test]
    fn options_map_onto_params() {
        let cli = parse(&[
            "simulate",
            "--damage",
            "0.3",
            "--road",
            "file:/tmp/p.csv",
            "--sensors",
            "3",
            "--track",
            "-1",
            "--snr",
            "75",
            "--integrator",
            "newmark",
            "--crack-position",
            "10",
        ])
        .unwrap();
        let Command::Simulate(a) = cli.command else {
            panic!("not simulate")
        };
        let p = a.model.apply(&Params::default());
        assert_eq!(p.damage, 0.3);
        assert_eq!(p.crack_position, 10.0);
        assert_eq!(p.road, RoadKind::File("/tmp/p.csv".into()));
        assert_eq!(p.sensors, SensorLayout::Three);
        assert_eq!(p.track, None);
        assert_eq!(p.noise, Noise::SnrDb(75.0));
        assert_eq!(p.integrator, Integrator::Newmark);
        // untouched fields keep the paper scenario
        assert_eq!(p.speed, Params::default().speed);
    }

    #[test]
    fn bad_values_give_one_line_naming_the_option() {
        for (args, needle) in [
            (vec!["simulate", "--sensors", "4"], "expected 3 or 5"),
            (vec!["simulate", "--damage", "abc"], "--damage"),
            (
                vec!["simulate", "--road", "gravel"],
                "smooth, iso or file:PATH",
            ),
            (
                vec!["simulate", "--snr", "75", "--noise-std", "1e-6"],
                "--noise-std",
            ),
            (vec!["campaign", "--shard", "0/4"], "K/N"),
            (vec!["simulate", "--dampage", "0.1"], "--dampage"),
            (vec!["paper"], "--out <DIR>"),
            (vec!["simulate", "--filter", "f32"], "--processed"),
        ] {
            let e = parse(&args).unwrap_err();
            let line = one_line(&e);
            assert!(!line.contains('\n'));
            assert!(line.contains(needle), "{args:?}: {line}");
            assert_eq!(e.exit_code(), 2);
        }
    }

    #[test]
    fn shard_and_lists_parse() {
        assert_eq!(parse_shard("3/8"), Ok(Shard { index: 3, count: 8 }));
        assert!(parse_shard("9/8").is_err());
        assert_eq!(
            parse_snr_list("75, none").unwrap().0,
            vec![Some(75.0), None]
        );
        assert_eq!(option_name("crack_position"), "--crack-position");
    }
}
