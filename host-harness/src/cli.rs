//! Command-line interface of `tsd`. Option names are the model's vocabulary: a `Params` field
//! with underscores turned into dashes (`--crack-position`), which is also the FMI parameter
//! name with dashes turned back into underscores.
//!
//! Parsing checks only the *form* of a value (a number, one of the listed words); the allowed
//! *range* of every model parameter is checked by the model itself (`Params::validate`), so
//! the ranges are written once, in fmu/src/model. The model options' `--help` ends each
//! option with its default and range, read from `Params::default()` and `fmu::model::ranges`
//! ([`command`]). Numeric options accept values starting with `-` (`--speed -5` is the
//! same as `--speed=-5`: a negative value reaches the range check and gets its message).

use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use firmware_core::FilterVariant;
use fmu::model::{
    ranges, readable, Integrator, Noise, Params, Range, RoadClass, RoadKind, SensorLayout,
};
use harness_core::campaign::Shard;
use harness_core::engine::EngineRequest;
use std::path::PathBuf;
use studies::detectability::Settings;
use studies::paper::PAPER_SNR_DB;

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
    /// The FMU to drive (FMI 2.0 co-simulation). Default: $TSD_FMU, else
    /// ../fmu/TsdBridge.fmu from this executable's directory (target/fmu/ for
    /// target/release/tsd, where `cargo xtask fmu` writes it), else TsdBridge.fmu next to it.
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
    /// The recording's odometer offset, m (an instrument error: distance_m = offset + scale *
    /// travel since the first sample); finite, |offset| <= 1e6 m (needs --recording).
    #[arg(long, value_name = "M", default_value_t = 0.0, value_parser = parse_odometer_offset,
          allow_hyphen_values = true, requires = "recording")]
    pub odometer_offset: f64,
    /// The recording's odometer scale (an instrument error: distance_m = offset + scale *
    /// travel), in [0.9, 1.1] (needs --recording).
    #[arg(long, value_name = "F", default_value_t = 1.0, value_parser = parse_odometer_scale,
          allow_hyphen_values = true, requires = "recording")]
    pub odometer_scale: f64,
}

/// The firmware options of a recording (defaults: the paper's, `Config::for_sensors`).
#[derive(Args, Debug, Clone)]
pub struct FirmwareArgs {
    /// Distance between neighbouring sensors, m (sensor 1 foremost).
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true)]
    pub sensor_spacing: f64,
    /// Sensor resolution, m per count (readings become round(h / resolution)).
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true,
          default_value_t = FIRMWARE_DEFAULTS.sensor_resolution_m)]
    pub sensor_resolution: f64,
    /// Measured-pitch resolution, rad per count.
    #[arg(long, value_name = "RAD", value_parser = parse_f64, allow_hyphen_values = true,
          default_value_t = FIRMWARE_DEFAULTS.pitch_resolution_rad)]
    pub pitch_resolution: f64,
    /// Odometer resolution, m per count.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true,
          default_value_t = FIRMWARE_DEFAULTS.odometer_resolution_m)]
    pub odometer_resolution: f64,
    /// Highest speed, m/s: a larger odometer step restarts the firmware's buffers.
    #[arg(long, value_name = "M/S", value_parser = parse_f64, allow_hyphen_values = true,
          default_value_t = FIRMWARE_DEFAULTS.speed_max_m_s)]
    pub speed_max: f64,
    /// Longest run of missing frames (a gap in time_s) the firmware bridges by interpolation;
    /// a longer gap in a recording is refused.
    #[arg(long, value_name = "N", value_parser = parse_u32, allow_hyphen_values = true,
          default_value_t = FIRMWARE_DEFAULTS.max_gap_frames)]
    pub max_gap_frames: u32,
}

/// The defaults of [`FirmwareArgs`].
static FIRMWARE_DEFAULTS: std::sync::LazyLock<harness_core::recording::process::FirmwareOptions> =
    std::sync::LazyLock::new(|| {
        harness_core::recording::process::FirmwareOptions::with_spacing(1.0)
    });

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
    /// The recording's odometer calibration: distance_m times this is the travel the
    /// firmware counts, in [0.9, 1.1] (a 0.1 % scale error changes the kurtosis by more than
    /// a 30 % crack does).
    #[arg(long, value_name = "F", default_value_t = 1.0, value_parser = parse_odometer_scale,
          allow_hyphen_values = true)]
    pub odometer_scale: f64,
    /// Also write the frames as firmware-core's frame log (the golden-vector format, replayed
    /// on Cortex-M by `cargo xtask qemu-recording FILE`); needs firmware-core's default
    /// configuration for the sensor count, and no more frames than the test image holds.
    #[arg(long, value_name = "FILE")]
    pub frames: Option<PathBuf>,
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
    /// The recording whose odometer the bridge positions are given in (default: the first
    /// --baseline); every other recording is aligned to it by the road.
    #[arg(long, value_name = "FILE")]
    pub reference: Option<PathBuf>,
    /// distance_m of the reference at which sensor 1 is over the bridge's first support, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true,
          required_unless_present = "bridges", conflicts_with = "bridges", requires = "bridge_length")]
    pub bridge_start: Option<f64>,
    /// Span between the supports, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true,
          conflicts_with = "bridges", requires = "bridge_start")]
    pub bridge_length: Option<f64>,
    /// Every bridge of a route: CSV `name,start_m,length_m` on the reference's odometer
    /// (instead of --bridge-start and --bridge-length).
    #[arg(long, value_name = "FILE")]
    pub bridges: Option<PathBuf>,
    /// The filter arithmetic of the compared indicators: q31 (fixed point) or f32.
    #[arg(long, value_name = "q31|f32", default_value = "q31", value_parser = parse_filter)]
    pub filter: FilterVariant,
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
    /// probabilities (values below --runs add nothing)
    #[arg(long, value_name = "N", value_parser = parse_count, allow_hyphen_values = true)]
    pub mc_runs: Option<usize>,
    /// Runs per damage level for Fig. 12 / 15 and the normal-assumption Table 2
    #[arg(long, value_name = "N", value_parser = parse_positive_count, allow_hyphen_values = true)]
    pub runs: Option<usize>,
    /// Master seed of the study: every crossing's seed is derived from it.
    #[arg(long, value_name = "N", default_value_t = 2017, value_parser = parse_u64, allow_hyphen_values = true)]
    pub seed: u64,
    /// The first of the two noise blocks of the repeated crossings (sections 4.1, 5): eq. 13
    /// as written, signal-to-noise ratio in dB (the paper's "SNR level of 75").
    #[arg(long, value_name = "DB", default_value_t = PAPER_SNR_DB, value_parser = parse_f64, allow_hyphen_values = true)]
    pub snr: f64,
    /// The second noise block: an absolute standard deviation, m, on every sensor reading (the
    /// measured pitch gets sigma / axle spacing). Both blocks always run; this sets the second
    /// block's sigma (the paper's "noise of 5 microns" by default)
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true)]
    pub noise_std: Option<f64>,
    /// A finished `tsd detectability` output directory: report.md's verdict cites its
    /// minimum detectable damage (min_detectable.csv, detectability.csv). `cargo xtask paper`
    /// runs that study first and passes OUT/detectability.
    #[arg(long, value_name = "DIR")]
    pub detectability: Option<PathBuf>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = parse_positive_count, allow_hyphen_values = true)]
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
    #[arg(long, value_name = "LIST", default_value = "0,0.1,0.2,0.3,0.4,0.5", value_parser = parse_f64_list, allow_hyphen_values = true)]
    pub damage: F64List,
    /// Runs (independent track draws and noise) per grid point.
    #[arg(long, value_name = "N", default_value_t = 15, value_parser = parse_positive_count, allow_hyphen_values = true)]
    pub runs: usize,
    /// Vehicle speeds, m/s (comma-separated).
    #[arg(long, value_name = "LIST", default_value = "20", value_parser = parse_f64_list, allow_hyphen_values = true)]
    pub speeds: F64List,
    /// Signal-to-noise ratios, dB (comma-separated; "none" for no noise). Default 75, unless
    /// --noise-std is given.
    #[arg(long, value_name = "LIST", value_parser = parse_snr_list, allow_hyphen_values = true)]
    pub snr: Option<SnrList>,
    /// Noise as absolute standard deviations, m (comma-separated; after the --snr values):
    /// every sensor reading gets this sigma, the measured pitch sigma / axle spacing.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list, allow_hyphen_values = true)]
    pub noise_std: Option<F64List>,
    /// Sensor layouts (comma-separated, 3 and/or 5).
    #[arg(long, value_name = "LIST", default_value = "5", value_parser = parse_sensors_list, allow_hyphen_values = true)]
    pub sensors: SensorsList,
    /// Master seed. Each crossing's seed (its track draw, its noise and, with a spread of
    /// Young's modulus, its E / E0) is a hash (SplitMix64) of the master seed, the run and the
    /// damage level only, in [0, 2^31 - 1] (the seed and reference_seed columns): every speed,
    /// noise and sensor layout sees the same draws for one run and level, and the run's
    /// healthy reference (the first level 0) has its own. Also the road carpet's seed (its low
    /// 31 bits) unless --road-seed is given.
    #[arg(long, value_name = "N", default_value_t = 2017, value_parser = parse_u64, allow_hyphen_values = true)]
    pub seed: u64,
    /// Run only piece K of N (1-based), e.g. 3/8 for a Slurm array task.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, allow_hyphen_values = true)]
    pub shard: Option<Shard>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = parse_positive_count, allow_hyphen_values = true)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Road carpet seed (the same carpet for every crossing; its low 31 bits); default:
    /// --seed, as in `tsd paper`, so the default campaign is the paper's Monte Carlo grid.
    #[arg(long, value_name = "N", value_parser = parse_u64, allow_hyphen_values = true)]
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
    /// pairs.
    #[arg(long, value_name = "N", value_parser = parse_positive_count, allow_hyphen_values = true)]
    pub runs: Option<usize>,
    /// Damage levels, crack depth ratios > 0, increasing (the healthy reference and a second
    /// healthy crossing for the noise floor are added).
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list, allow_hyphen_values = true)]
    pub damage: Option<F64List>,
    /// Noise standard deviations on every sensor reading, m (as every other --noise-std).
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list, allow_hyphen_values = true)]
    pub noise_std: Option<F64List>,
    /// Vehicle speeds, m/s.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list, allow_hyphen_values = true)]
    pub speeds: Option<F64List>,
    /// Crack positions from the left support, m; the first is the one of the noise x speed
    /// map, the others are run at --side-speed.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list, allow_hyphen_values = true)]
    pub crack_positions: Option<F64List>,
    /// Spreads of Young's modulus between crossings (relative standard deviations, 0.01 =
    /// 1 %), run at --side-speed and the first crack position.
    #[arg(long, value_name = "LIST", value_parser = parse_f64_list, allow_hyphen_values = true)]
    pub youngs_sigma: Option<F64List>,
    /// Speed of the crack-position and Young's-modulus blocks, m/s (one of --speeds).
    #[arg(long, value_name = "M/S", default_value_t = Settings::full().side_speed, value_parser = parse_f64, allow_hyphen_values = true)]
    pub side_speed: f64,
    /// Master seed: every crossing's seed is derived from it, the run and the level.
    #[arg(long, value_name = "N", default_value_t = Settings::full().seed, value_parser = parse_u64, allow_hyphen_values = true)]
    pub seed: u64,
    /// Simulate only piece K of N (1-based) and write its crossings to DIR/campaign.csv;
    /// `tsd merge` the pieces and analyse the result with --from.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with = "from", allow_hyphen_values = true)]
    pub shard: Option<Shard>,
    /// Analyse this merged campaign CSV (written by the same grid options) instead of
    /// simulating.
    #[arg(long, value_name = "CSV")]
    pub from: Option<PathBuf>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = parse_positive_count, allow_hyphen_values = true)]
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
    #[arg(long, value_name = "RATIO", value_parser = parse_f64, allow_hyphen_values = true)]
    pub damage: Option<f64>,
    /// Crack position from the left support, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true)]
    pub crack_position: Option<f64>,
    /// Vehicle speed, m/s.
    #[arg(long, value_name = "M/S", value_parser = parse_f64, allow_hyphen_values = true)]
    pub speed: Option<f64>,
    /// Road: smooth, iso (ISO 8608 random carpet) or file:PATH, a CSV of x,elevation[,…]: x
    /// in m from the bridge's left support (negative on the approach, increasing), elevations
    /// in m (up-positive), one column per track (--track picks one); an optional header line
    /// of names, `#` comments. It must cover the crossing: from the rear wheel at t = 0
    /// (-approach_length - axle_spacing) to the front sensor at the end.
    #[arg(long, value_name = "KIND", value_parser = parse_road)]
    pub road: Option<RoadKind>,
    /// ISO 8608 roughness class, Gd(n0) at n0 = 0.1 cycle/m.
    #[arg(long, value_name = "CLASS", value_parser = parse_road_class)]
    pub road_class: Option<RoadClass>,
    /// Tyre-patch moving-average length, m (0 disables).
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true)]
    pub tyre_patch: Option<f64>,
    /// Seed of the crossing (track draw and noise).
    #[arg(long, value_name = "N", value_parser = integer_in::<u64>(ranges::SEED), allow_hyphen_values = true)]
    pub seed: Option<u64>,
    /// Seed of the road carpet.
    #[arg(long, value_name = "N", value_parser = integer_in::<u64>(ranges::ROAD_SEED), allow_hyphen_values = true)]
    pub road_seed: Option<u64>,
    /// Carpet track index (0-based; -1 draws it from the transverse-position distribution).
    #[arg(long, value_name = "INDEX", value_parser = parse_track, allow_hyphen_values = true)]
    pub track: Option<TrackChoice>,
    /// Sensor layout: 3 or 5 sensors, offsets from the body's centre of gravity (forward
    /// positive).
    #[arg(long, value_name = "3|5", value_parser = parse_sensors, allow_hyphen_values = true)]
    pub sensors: Option<SensorLayout>,
    /// Measurement noise as a signal-to-noise ratio, dB (eq. 13).
    #[arg(long, value_name = "DB", value_parser = parse_f64, conflicts_with = "noise_std", allow_hyphen_values = true)]
    pub snr: Option<f64>,
    /// Measurement noise as an absolute standard deviation, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true)]
    pub noise_std: Option<f64>,
    /// Time integration: wilson (Wilson-theta, paper) or newmark (average acceleration).
    #[arg(long, value_name = "NAME", value_parser = parse_integrator)]
    pub integrator: Option<Integrator>,
    /// Number of beam elements.
    #[arg(long, value_name = "N", value_parser = integer_in::<usize>(ranges::ELEMENTS), allow_hyphen_values = true)]
    pub elements: Option<usize>,
    /// Time step, s (= sensor sampling interval).
    #[arg(long, value_name = "S", value_parser = parse_f64, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Distance of the front axle before the left support at t = 0, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true)]
    pub approach_length: Option<f64>,
    /// Extra time simulated after the rear axle leaves the bridge, s.
    #[arg(long, value_name = "S", value_parser = parse_f64, allow_hyphen_values = true)]
    pub extra_time: Option<f64>,
    /// Sensor resolution, m per count.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true)]
    pub sensor_resolution: Option<f64>,
    /// Standard deviation of the vehicle's transverse position, m.
    #[arg(long, value_name = "M", value_parser = parse_f64, allow_hyphen_values = true)]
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

/// `tsd`'s command line: [`Cli`] with each model option's help ending in its default and the
/// values it allows, both read from the model ([`model_note`]).
pub fn command() -> clap::Command {
    let ids: Vec<String> = ModelArgs::augment_args(clap::Command::new("model"))
        .get_arguments()
        .map(|a| a.get_id().to_string())
        .collect();
    let mut cmd = Cli::command();
    for sub in ["simulate", "cosim", "ssp"] {
        cmd = cmd.mut_subcommand(sub, |mut c| {
            for id in &ids {
                c = c.mut_arg(id, |a| {
                    let help = a.get_help().map(ToString::to_string).unwrap_or_default();
                    a.help(format!("{help}. {}", model_note(id)))
                });
            }
            c
        });
    }
    // The detection-limit study's grid: its defaults from its own settings.
    let (full, quick) = (Settings::full(), Settings::quick());
    let list = |v: &[f64]| v.iter().map(|&x| readable(x)).collect::<Vec<_>>().join(",");
    let defaults = [
        ("runs", full.runs.to_string(), quick.runs.to_string()),
        ("damage", list(&full.damage), list(&quick.damage)),
        ("noise_std", list(&full.noise_std), list(&quick.noise_std)),
        ("speeds", list(&full.speeds), list(&quick.speeds)),
        (
            "crack_positions",
            list(&full.crack_positions),
            list(&quick.crack_positions),
        ),
        (
            "youngs_sigma",
            list(&full.youngs_sigma),
            list(&quick.youngs_sigma),
        ),
    ];
    // The paper study's run counts from its settings.
    let cmd = cmd.mut_subcommand("paper", |mut c| {
        for (id, (full, quick)) in [
            ("runs", studies::paper::RUNS),
            ("mc_runs", studies::paper::MC_RUNS),
        ] {
            c = c.mut_arg(id, |a| {
                let help = a.get_help().map(ToString::to_string).unwrap_or_default();
                a.help(format!("{help}. Default: {full} ({quick} with --quick)."))
            });
        }
        c.mut_arg("noise_std", |a| {
            let help = a.get_help().map(ToString::to_string).unwrap_or_default();
            a.help(format!(
                "{help}. Default: {}.",
                readable(studies::paper::PAPER_NOISE_STD_M)
            ))
        })
    });
    cmd.mut_subcommand("detectability", |mut c| {
        for (id, full, quick) in defaults {
            c = c.mut_arg(id, |a| {
                let help = a.get_help().map(ToString::to_string).unwrap_or_default();
                let quick = if quick == full {
                    String::new()
                } else {
                    format!(" ({quick} with --quick)")
                };
                a.help(format!("{help}. Default: {full}{quick}."))
            });
        }
        c
    })
}

/// Parses `tsd`'s arguments (the first is the program name) with [`command`].
pub fn parse_from<I, T>(args: I) -> Result<Cli, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let matches = command().try_get_matches_from(args)?;
    Cli::from_arg_matches(&matches)
}

/// "Default: 13.5. Allowed: [0, span = 20]." for the model option of the `Params` field (=
/// FMI parameter) `field`: the default is the paper scenario's (`Params::default()`, as the
/// FMU's start value), the allowed values the range `Params::validate` checks.
pub fn model_note(field: &str) -> String {
    let p = Params::default();
    let default = match field {
        "snr" | "noise_std" => "none (no noise)".to_owned(),
        _ => fmu::fmi::parameter_values(&p)
            .into_iter()
            .find(|(name, _)| *name == field)
            .map(|(_, v)| match v {
                harness_core::coupling::ParamValue::Real(v) => readable(v),
                harness_core::coupling::ParamValue::Integer(i) => i.to_string(),
                harness_core::coupling::ParamValue::String(s) => s,
            })
            .unwrap_or_default(),
    };
    let allowed = match field {
        "crack_position" => format!(
            "[{}, span] (span = {} m)",
            readable(ranges::CRACK_POSITION.lo),
            readable(p.span)
        ),
        "road_class" => RoadClass::NAMES
            .iter()
            .filter_map(|n| RoadClass::from_name(n))
            .map(|c| format!("{} ({} m^3)", c.name(), readable(c.gd_n0())))
            .collect::<Vec<_>>()
            .join(", "),
        "sensors" => [SensorLayout::Three, SensorLayout::Five]
            .iter()
            .map(|l| {
                let at: Vec<String> = l.offsets().iter().map(|&o| readable(o)).collect();
                format!("{} (at {} m)", l.count(), at.join(", "))
            })
            .collect::<Vec<_>>()
            .join(" or "),
        "track" => "-1 or a track index >= 0".to_owned(),
        "road" => RoadKind::SPELLINGS.to_owned(),
        "integrator" => Integrator::NAMES.join(" or "),
        _ => ranges::of(field).map_or_else(String::new, |r| r.interval()),
    };
    format!("Default: {default}. Allowed: {allowed}.")
}

// ---- value parsers: form only, with the accepted form in the message ----

/// An integer model parameter: any integer is taken (values outside `range` are refused by
/// `Params::validate`, naming the option), one that does not fit the type (a negative count
/// or seed) is refused here with `range`'s allowed values.
fn integer_in<T: TryFrom<u64>>(range: Range) -> impl Fn(&str) -> Result<T, String> + Clone {
    move |s| {
        let v: i128 = s
            .trim()
            .parse()
            .map_err(|_| format!("expected an integer; {}", range.allowed()))?;
        u64::try_from(v)
            .ok()
            .and_then(|v| T::try_from(v).ok())
            .ok_or_else(|| range.allowed())
    }
}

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

fn parse_odometer_offset(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    harness_core::recording::check_odometer_offset(v)?;
    Ok(v)
}

fn parse_odometer_scale(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    harness_core::recording::check_odometer_scale(v)?;
    Ok(v)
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
/// The option of a settings field, the one place a field becomes command-line text:
/// `crack_position` → `--crack-position`.
///
/// ```
/// assert_eq!(host_harness::cli::option_of("crack_position"), "--crack-position");
/// ```
pub fn option_of(field: &str) -> String {
    format!("--{}", field.replace('_', "-"))
}

/// An error of the libraries as `tsd` prints it: each field named as its option.
///
/// ```
/// use harness_core::HarnessError;
/// let e = HarnessError::field("damage", " 1.5: must be in [0, 1)");
/// assert_eq!(host_harness::cli::error_line(&e), "--damage 1.5: must be in [0, 1)");
/// ```
pub fn error_line(e: &harness_core::HarnessError) -> String {
    e.render(&option_of)
}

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
    use super::option_of as option_name;
    use super::*;

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        parse_from(std::iter::once("tsd").chain(args.iter().copied()))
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

    /// Every option whose value is a number (or a list of numbers, K/N, 3|5) takes a value
    /// starting with `-` as its value, as `--x=-5` does: the value's own check answers, never
    /// clap's "unexpected argument".
    #[test]
    fn every_numeric_option_takes_a_negative_value() {
        let not_numbers = [
            "PATH", "DIR", "FILE", "CSV", "REC.csv", "KIND", "CLASS", "NAME",
        ];
        let mut checked = 0;
        for sub in command().get_subcommands() {
            for arg in sub.get_arguments() {
                let (Some(long), Some(names)) = (arg.get_long(), arg.get_value_names()) else {
                    continue;
                };
                if !arg.get_action().takes_values()
                    || not_numbers.contains(&names[0].as_str())
                    || names[0] == "q31|f32"
                {
                    continue;
                }
                for value in ["-5", "-1e-5", "-0.5,2"] {
                    let spaced = parse(&[sub.get_name(), &format!("--{long}"), value]);
                    if let Err(e) = &spaced {
                        assert_ne!(
                            e.kind(),
                            clap::error::ErrorKind::UnknownArgument,
                            "{} --{long} {value}: {}",
                            sub.get_name(),
                            one_line(e)
                        );
                    }
                    let joined = parse(&[sub.get_name(), &format!("--{long}={value}")]);
                    assert_eq!(
                        spaced.map_err(|e| one_line(&e)).err(),
                        joined.map_err(|e| one_line(&e)).err(),
                        "{} --{long} {value}",
                        sub.get_name()
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 50, "{checked}");
    }

    /// A negative count or seed of the model gets the model's range, not the type's.
    #[test]
    fn negative_model_integers_get_the_models_range() {
        for (args, needle) in [
            (["simulate", "--elements", "-3"], "must be in [1, 1000]"),
            (["simulate", "--seed", "-1"], "must be in [0, 2147483647]"),
            (["cosim", "--road-seed", "-1"], "must be in [0, 2147483647]"),
        ] {
            let line = one_line(&parse(&args).unwrap_err());
            assert!(
                line.contains(needle) && line.contains("'-"),
                "{args:?}: {line}"
            );
        }
    }

    /// The model options' help ends with the default and the range of the one range table.
    #[test]
    fn model_help_shows_the_models_default_and_range() {
        let mut cmd = command();
        let help = cmd
            .find_subcommand_mut("simulate")
            .unwrap()
            .render_help()
            .to_string();
        let p = Params::default();
        for (field, default) in [
            ("damage", p.damage),
            ("speed", p.speed),
            ("dt", p.dt),
            ("tyre_patch", p.tyre_patch),
            ("sensor_resolution", p.sensor_resolution),
            ("approach_length", p.approach_length),
        ] {
            let r = ranges::of(field).unwrap();
            let note = format!("Default: {}. Allowed: {}.", readable(default), r.interval());
            assert_eq!(model_note(field), note);
            let flat = help.split_whitespace().collect::<Vec<_>>().join(" ");
            assert!(flat.contains(&note), "{field}: {note} not in the help");
        }
        assert_eq!(model_note("dt"), "Default: 0.001. Allowed: [1e-6, 0.1].");
        assert_eq!(
            model_note("snr"),
            "Default: none (no noise). Allowed: [1, 300]."
        );
        assert!(model_note("sensors").contains("5 (at 2, 1, 0, -1, -2 m)"));
        // Every model option carries a note, in every command that has the model options.
        for sub in ["simulate", "cosim", "ssp"] {
            let c = cmd.find_subcommand_mut(sub).unwrap();
            for id in ["damage", "road", "elements", "track", "noise_std"] {
                let arg = c.get_arguments().find(|a| a.get_id() == id).unwrap();
                let h = arg.get_help().unwrap().to_string();
                assert!(
                    h.contains("Default: ") && h.contains("Allowed: "),
                    "{sub} {id}: {h}"
                );
            }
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
