//! `tsd`'s commands and their options (clap derive): one struct per command, the option
//! groups they share (engine, model, firmware).

use super::values::*;
use clap::{Args, Parser, Subcommand};
use firmware_core::FilterVariant;
use fmu::model::{ranges, Integrator, Noise, Params, RoadClass, RoadKind, SensorLayout};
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
