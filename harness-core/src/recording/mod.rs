//! Recorded crossings (from a real TSD or any simulator): the CSV format ([`format`](mod@format)),
//! processing by firmware-core exactly as on the vehicle ([`process`], `tsd process`), and a
//! crossing judged against healthy baseline crossings ([`compare`], `tsd compare`). The
//! format, the rounding to counts and the decision rule: `docs/recordings.md`.

pub mod align;
pub mod baselines;
pub mod capture;
pub mod compare;
pub mod format;
pub mod process;
pub mod route;

pub use format::{Info, Recording, Sample};

use crate::engine::{Engine, RecordedOutputs};
use crate::error::HarnessError;
use crate::journal;
use fmu::model::Params;
use std::path::{Path, PathBuf};

/// One crossing of `params` simulated by `engine`, as a recording
/// ([`Recording::of_samples`]).
pub fn simulate(engine: &Engine, params: &Params, source: &str) -> Result<Recording, HarnessError> {
    let mut samples = Vec::with_capacity(crate::engine::step_count(params) + 1);
    engine
        .runner("tsd-simulate")?
        .run(params, RecordedOutputs::All, &mut |o| samples.push(*o))?;
    Ok(Recording::of_samples(source, &samples))
}

/// The `distance_m` at which sensor 1 of a simulated crossing's recording is over the first
/// support: sensor 1 sits `offsets()[0] - axle_spacing / 2` ahead of the front axle, which
/// starts `approach_length` before the support.
pub fn bridge_start_m(params: &Params) -> f64 {
    params.approach_length - (params.sensors.offsets()[0] - params.axle_spacing / 2.0)
}

/// `tsd simulate --recording FILE`: the crossing written atomically to `path`; returns the
/// note for stderr (rows, and the `tsd compare` geometry of the bridge).
pub fn write_simulated(
    engine: &Engine,
    params: &Params,
    path: &Path,
) -> Result<String, HarnessError> {
    let rec = simulate(engine, params, &path.display().to_string())?;
    journal::write_atomically(path, &rec.to_csv())?;
    Ok(format!(
        "tsd simulate: wrote {} ({} rows, {} sensors); tsd compare needs --sensor-spacing {} \
         --bridge-start {} --bridge-length {}",
        path.display(),
        rec.len(),
        rec.sensors,
        params.sensors.spacing(),
        bridge_start_m(params),
        params.span
    ))
}

/// Where the files of `tsd process` / `tsd compare` go: `dir` (created if missing) and a
/// scratch directory inside it whose files are moved into `dir` one by one when complete.
pub struct OutDir {
    pub dir: PathBuf,
    scratch: PathBuf,
}

impl OutDir {
    /// Creates `dir` (`option` names it in errors: `--out`).
    pub fn create(dir: &Path, option: &str) -> Result<OutDir, HarnessError> {
        let scratch = dir.join(".partial");
        std::fs::create_dir_all(&scratch).map_err(|e| {
            HarnessError::Usage(format!("{option} {}: cannot create: {e}", dir.display()))
        })?;
        Ok(OutDir {
            dir: dir.to_path_buf(),
            scratch,
        })
    }

    /// Writes `name` atomically.
    pub fn write(&self, name: &str, text: &str) -> Result<(), HarnessError> {
        journal::write_atomically(&self.dir.join(name), text)
    }

    /// The scratch directory a writer of several files (a figure) writes into; then
    /// [`OutDir::publish`] them.
    pub fn scratch(&self) -> &Path {
        &self.scratch
    }

    /// Moves the file `name` of the scratch directory into the directory (an atomic rename).
    pub fn publish(&self, name: &str) -> Result<(), HarnessError> {
        std::fs::rename(self.scratch.join(name), self.dir.join(name)).map_err(|e| {
            HarnessError::Runtime(format!(
                "{}: cannot write: {e}",
                self.dir.join(name).display()
            ))
        })
    }

    /// Removes the scratch directory.
    pub fn finish(self) -> Result<(), HarnessError> {
        std::fs::remove_dir_all(&self.scratch).map_err(|e| {
            HarnessError::Runtime(format!("{}: cannot remove: {e}", self.scratch.display()))
        })
    }
}
