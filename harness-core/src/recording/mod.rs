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

use crate::atomic;
use crate::engine::{Engine, RecordedOutputs};
use crate::error::{HarnessError, Message};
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

/// The largest |offset| of a simulated odometer ([`Odometer::offset_m`]), m.
pub const ODOMETER_OFFSET_MAX_M: f64 = 1e6;
/// The range of a simulated odometer's scale ([`Odometer::scale`]).
pub const ODOMETER_SCALE_RANGE: [f64; 2] = [0.9, 1.1];

/// An odometer's instrument errors: it reads `offset_m + scale * travel`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Odometer {
    /// m.
    pub offset_m: f64,
    /// 1 for a calibrated odometer.
    pub scale: f64,
}

impl Odometer {
    /// A calibrated odometer from 0.
    pub const EXACT: Odometer = Odometer {
        offset_m: 0.0,
        scale: 1.0,
    };

    /// What it reads after `travel_m`.
    pub fn reading(&self, travel_m: f64) -> f64 {
        self.offset_m + self.scale * travel_m
    }
}

/// Checks an odometer offset (finite, at most [`ODOMETER_OFFSET_MAX_M`] in magnitude).
pub fn check_odometer_offset(v: f64) -> Result<(), String> {
    if v.is_finite() && v.abs() <= ODOMETER_OFFSET_MAX_M {
        return Ok(());
    }
    Err(format!(
        "{}: must be a finite offset in [-{m}, {m}] m",
        fmu::model::readable(v),
        m = fmu::model::readable(ODOMETER_OFFSET_MAX_M)
    ))
}

/// Checks an odometer scale (in [`ODOMETER_SCALE_RANGE`]).
pub fn check_odometer_scale(v: f64) -> Result<(), String> {
    let [lo, hi] = ODOMETER_SCALE_RANGE;
    if (lo..=hi).contains(&v) {
        return Ok(());
    }
    Err(format!(
        "{}: must be in [{lo}, {hi}] (1 is a calibrated odometer)",
        fmu::model::readable(v)
    ))
}

/// `tsd simulate --recording FILE`: the crossing written atomically to `path`; returns the
/// note for stderr (rows, and the `tsd compare` geometry of the bridge).
pub fn write_simulated(
    engine: &Engine,
    params: &Params,
    path: &Path,
) -> Result<String, HarnessError> {
    write_simulated_with(engine, params, Odometer::EXACT, path)
}

/// [`write_simulated`] with an odometer that reads `odometer.reading(travel)`; the bridge
/// start printed is that odometer's.
pub fn write_simulated_with(
    engine: &Engine,
    params: &Params,
    odometer: Odometer,
    path: &Path,
) -> Result<String, HarnessError> {
    check_odometer_offset(odometer.offset_m)
        .and_then(|()| check_odometer_scale(odometer.scale))
        .map_err(|m| {
            HarnessError::Input(
                Message::field("odometer_offset")
                    .text("/")
                    .then_field("odometer_scale")
                    .text(format!(" {m}")),
            )
        })?;
    let mut rec = simulate(engine, params, &path.display().to_string())?;
    for d in &mut rec.distance_m {
        *d = odometer.reading(*d);
    }
    atomic::write_atomically(path, &rec.to_csv())?;
    Ok(format!(
        "tsd simulate: wrote {} ({} rows, {} sensors); tsd compare needs {}",
        path.display(),
        rec.len(),
        rec.sensors,
        crate::user_commands::compare_geometry(
            params.sensors.spacing(),
            &micrometres(odometer.reading(bridge_start_m(params))),
            &micrometres(odometer.scale * params.span)
        )
    ))
}

/// `v` m to 1 µm, as [`fmu::model::readable`] writes it.
fn micrometres(v: f64) -> String {
    fmu::model::readable((v * 1e6).round() / 1e6)
}

/// The marker file an [`OutDir`] holds while it is being written: if it remains, the run did
/// not finish and the directory does not hold one run's files.
pub const INCOMPLETE: &str = "INCOMPLETE";

/// Where the files of `tsd process` / `tsd compare` go: `dir` (created if missing). While a
/// run writes, `dir` holds the marker file [`INCOMPLETE`] and a scratch directory
/// `.tsd-partial-<pid>` into which the files are written. [`OutDir::finish`] removes the
/// files the command owns that this run did not write (a previous run's), moves the new ones
/// into `dir` one by one in the order they were written (the summary last), then removes the
/// scratch directory and the marker. Dropped unfinished (an error), it removes the scratch
/// directory and its marker and leaves `dir` as it was (an earlier unfinished run's marker
/// stays); killed (Ctrl-C), the marker and the scratch directory stay.
pub struct OutDir {
    pub dir: PathBuf,
    scratch: PathBuf,
    created: bool,
    /// A marker of an earlier run that did not finish was there (kept if this one fails).
    was_incomplete: bool,
    owns: fn(&str) -> bool,
    staged: std::cell::RefCell<Vec<String>>,
    finished: bool,
}

impl OutDir {
    /// Creates `dir` (the settings field `field` names it in errors: `out`); the command owns
    /// no file names beyond those it writes.
    pub fn create(dir: &Path, field: &'static str) -> Result<OutDir, HarnessError> {
        OutDir::create_owning(dir, field, |_| false)
    }

    /// Creates `dir`; `owns(name)` says which file names the command writes, so that
    /// [`OutDir::finish`] removes a previous run's that this run did not write.
    pub fn create_owning(
        dir: &Path,
        field: &'static str,
        owns: fn(&str) -> bool,
    ) -> Result<OutDir, HarnessError> {
        let created = !dir.exists();
        let was_incomplete = dir.join(INCOMPLETE).exists();
        let scratch = dir.join(format!(".tsd-partial-{}", std::process::id()));
        let cannot = |e: std::io::Error| {
            HarnessError::field(field, format!(" {}: cannot create: {e}", dir.display()))
        };
        std::fs::create_dir_all(&scratch).map_err(cannot)?;
        let out = OutDir {
            dir: dir.to_path_buf(),
            scratch,
            created,
            was_incomplete,
            owns,
            staged: Default::default(),
            finished: false,
        };
        std::fs::write(
            dir.join(INCOMPLETE),
            format!(
                "tsd (process {}) is writing this directory. If this file remains, that run \
                 did not finish: the files here are not one run's outputs.\n",
                std::process::id()
            ),
        )
        .map_err(cannot)?;
        Ok(out)
    }

    /// Writes `name` and [`OutDir::publish`]es it.
    pub fn write(&self, name: &str, text: &str) -> Result<(), HarnessError> {
        let path = self.scratch.join(name);
        std::fs::write(&path, text)
            .map_err(|e| HarnessError::Runtime(format!("{}: cannot write: {e}", path.display())))?;
        self.publish(name)
    }

    /// A buffered file `name` in the scratch directory, to be written as a stream and then
    /// [`OutDir::publish`]ed.
    pub fn create_file(
        &self,
        name: &str,
    ) -> Result<std::io::BufWriter<std::fs::File>, HarnessError> {
        let path = self.scratch.join(name);
        let file = std::fs::File::create(&path)
            .map_err(|e| HarnessError::Runtime(format!("{}: cannot write: {e}", path.display())))?;
        Ok(std::io::BufWriter::with_capacity(1 << 16, file))
    }

    /// The scratch directory a writer of several files (a figure) writes into; then
    /// [`OutDir::publish`] them.
    pub fn scratch(&self) -> &Path {
        &self.scratch
    }

    /// Marks the file `name` of the scratch directory as an output of this run (moved into
    /// the directory by [`OutDir::finish`], in the order published).
    pub fn publish(&self, name: &str) -> Result<(), HarnessError> {
        if !self.scratch.join(name).is_file() {
            return Err(HarnessError::Runtime(format!(
                "{}: not written",
                self.scratch.join(name).display()
            )));
        }
        let mut staged = self.staged.borrow_mut();
        if !staged.iter().any(|n| n == name) {
            staged.push(name.to_string());
        }
        Ok(())
    }

    /// Removes a previous run's files the command owns, moves this run's into the directory
    /// and removes the scratch directory and the marker (last).
    pub fn finish(mut self) -> Result<(), HarnessError> {
        let runtime = |path: &Path, what: &str, e: std::io::Error| {
            HarnessError::Runtime(format!("{}: cannot {what}: {e}", path.display()))
        };
        let staged = self.staged.take();
        let entries = std::fs::read_dir(&self.dir).map_err(|e| runtime(&self.dir, "read", e))?;
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let path = entry.path();
            if (self.owns)(&name) && !staged.contains(&name) && path.is_file() {
                std::fs::remove_file(&path).map_err(|e| runtime(&path, "remove", e))?;
            } else if name.starts_with(".tsd-partial-") && path != self.scratch && path.is_dir() {
                // A killed run's scratch directory.
                let _ = std::fs::remove_dir_all(&path);
            }
        }
        for name in &staged {
            let to = self.dir.join(name);
            std::fs::rename(self.scratch.join(name), &to).map_err(|e| runtime(&to, "write", e))?;
        }
        std::fs::remove_dir_all(&self.scratch).map_err(|e| runtime(&self.scratch, "remove", e))?;
        let marker = self.dir.join(INCOMPLETE);
        std::fs::remove_file(&marker).map_err(|e| runtime(&marker, "remove", e))?;
        self.finished = true;
        Ok(())
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        if self.finished {
            return;
        }
        let _ = std::fs::remove_dir_all(&self.scratch);
        if !self.was_incomplete {
            let _ = std::fs::remove_file(self.dir.join(INCOMPLETE));
        }
        if self.created {
            // Only if empty: nothing of another run or the user's is removed.
            let _ = std::fs::remove_dir(&self.dir);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn an_unfinished_out_dir_is_marked_and_an_abandoned_one_leaves_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("o");
        // Killed (no destructor runs): the marker says so.
        let out = OutDir::create_owning(&dir, "--out", |n| n.ends_with(".csv")).unwrap();
        out.write("a.csv", "1").unwrap();
        let scratch = out.scratch().to_path_buf();
        std::mem::forget(out);
        assert!(dir.join(INCOMPLETE).is_file());
        assert!(scratch.join("a.csv").is_file());
        // Dropped after an error: what it wrote goes; the killed run's marker stays.
        let out = OutDir::create_owning(&dir, "--out", |n| n.ends_with(".csv")).unwrap();
        out.write("b.csv", "2").unwrap();
        drop(out);
        assert!(dir.join(INCOMPLETE).exists());
        assert!(!dir.join("b.csv").exists());
        // Its own marker goes; a directory it did not create stays.
        std::fs::remove_file(dir.join(INCOMPLETE)).unwrap();
        drop(OutDir::create(&dir, "out").unwrap());
        assert!(!dir.join(INCOMPLETE).exists());
        assert!(dir.is_dir());
        // Finished: this run's files, a previous run's owned files removed, a killed run's
        // scratch removed, other files kept.
        std::fs::write(dir.join("old.csv"), "stale").unwrap();
        std::fs::write(dir.join("notes.md"), "mine").unwrap();
        let out = OutDir::create_owning(&dir, "--out", |n| n.ends_with(".csv")).unwrap();
        out.write("c.csv", "3").unwrap();
        out.write("summary.md", "done").unwrap();
        out.finish().unwrap();
        assert_eq!(names(&dir), ["c.csv", "notes.md", "summary.md"]);
        // A directory it created is removed when abandoned empty.
        let fresh = tmp.path().join("fresh");
        drop(OutDir::create(&fresh, "out").unwrap());
        assert!(!fresh.exists());
    }
}
