//! The commands a message tells the user to run, written once (a settings field the user
//! sets is named as a field, [`crate::error::Message`]; these are whole command lines).

/// Builds and packages the FMUs into `target/fmu/`.
pub const BUILD_FMUS: &str = "cargo xtask fmu";

/// Runs the whole study (the README's main job) into `DIR`.
pub const RUN_STUDY: &str = "cargo xtask paper --out DIR";

/// Runs shard K of N of a campaign.
pub const CAMPAIGN_SHARD: &str = "tsd campaign --shard K/N";

/// Runs the recording test image in QEMU.
pub const QEMU_RECORDING: &str = "cargo xtask qemu-recording";

/// The geometry options `tsd compare` needs for a recording: sensor spacing, m, and the
/// bridge's start and length in the recording's odometer (already formatted).
///
/// ```
/// assert_eq!(
///     harness_core::user_commands::compare_geometry(1.0, "30", "20"),
///     "--sensor-spacing 1 --bridge-start 30 --bridge-length 20"
/// );
/// ```
pub fn compare_geometry(spacing_m: f64, start_m: &str, length_m: &str) -> String {
    format!("--sensor-spacing {spacing_m} --bridge-start {start_m} --bridge-length {length_m}")
}

/// Merges campaign shards.
pub const MERGE: &str = "tsd merge";

/// Analyses a merged detectability campaign.
pub const DETECTABILITY_FROM_MERGED: &str = "tsd detectability --from MERGED.csv";

/// Runs the detection-limit study into `DIR`.
pub const RUN_DETECTABILITY: &str = "tsd detectability --out DIR";

/// Runs the paper study citing the detection limits in `DIR`.
pub const PAPER_CITING_DETECTABILITY: &str = "tsd paper --detectability DIR";

/// The study's reduced run.
pub const QUICK: &str = "--quick";

/// The paper study without its larger Monte Carlo.
pub const NO_MONTE_CARLO: &str = "--mc-runs 0";

/// The options that make a paper run smaller than the study's.
pub const PAPER_RUN_SIZE: &str = "`--quick` / `--runs` / `--mc-runs`";

/// The study command that reproduces a run: [`RUN_STUDY`] with `seed`, `--quick` if `quick`,
/// and each option given (`None`: the study's default).
///
/// ```
/// use harness_core::user_commands::reproduce_paper;
/// assert_eq!(
///     reproduce_paper(2017, true, None, None, None, Some(8)),
///     "cargo xtask paper --out DIR --seed 2017 --quick --mc-runs 8"
/// );
/// ```
pub fn reproduce_paper(
    seed: u64,
    quick: bool,
    snr_db: Option<f64>,
    noise_std_m: Option<f64>,
    runs: Option<usize>,
    mc_runs: Option<usize>,
) -> String {
    let mut s = format!("{RUN_STUDY} --seed {seed}");
    if quick {
        s.push_str(&format!(" {QUICK}"));
    }
    if let Some(db) = snr_db {
        s.push_str(&format!(" --snr {db}"));
    }
    if let Some(v) = noise_std_m {
        s.push_str(&format!(" --noise-std {v}"));
    }
    if let Some(r) = runs {
        s.push_str(&format!(" --runs {r}"));
    }
    if let Some(r) = mc_runs {
        s.push_str(&format!(" --mc-runs {r}"));
    }
    s
}
