//! An FMI 2.0 Co-Simulation importer (feature `import`): a `.fmu` unzipped to a temporary
//! directory, its model description parsed and `binaries/linux64/<modelIdentifier>.so` loaded
//! ([`Fmu`]); or any shared library ([`Library`]); or functions linked into the binary
//! ([`import_functions!`](crate::import_functions)). Each gives the 34 functions as one
//! [`Functions`] table of [`crate::ffi`]'s types, and [`ImportedInstance`] drives one instance safely.
//!
//! Logging: the FMU's variadic logger goes through a C shim (`csrc/fmi2_logger.c`) that formats
//! with `vsnprintf`, so any FMU's messages arrive whole ([`Message`], [`ImportedInstance::log`]).
//!
//! Statuses: fmi2OK is success; fmi2Warning is success too, but the call and the FMU's last
//! message are kept on the instance ([`ImportedInstance::warnings`]); any other status is an
//! [`ImportError::Call`].
//!
//! ```no_run
//! use fmi2::import::{BaseType, Fmu};
//! # fn main() -> Result<(), fmi2::import::ImportError> {
//! let fmu = Fmu::load(std::path::Path::new("target/fmu/TsdBridge.fmu"))?;
//! let w_mid = fmu.model_description().require("w_mid", BaseType::Real)?.value_reference;
//! let mut instance = fmu.instantiate("bridge", false, false)?;
//! instance.setup_experiment(0.0, None)?;
//! instance.enter_initialization_mode()?;
//! instance.exit_initialization_mode()?;
//! instance.do_step(0.0, 1e-3)?;
//! let mut value = [0.0];
//! instance.get_real(&[w_mid], &mut value)?;
//! # Ok(())
//! # }
//! ```
//!
//! `unsafe` is in its submodules `functions`, `instance` and `log`, the crate's ABI modules.

mod functions;
mod instance;
mod log;
pub mod model_description;

pub use functions::{cdylib_next_to_exe, check_version, load_library, symbol, Functions, Library};
pub use instance::{ImportedInstance, Instantiation, State};
pub use log::Message;
pub use model_description::{BaseType, ModelDescription, ModelDescriptionError, ScalarVariable};

use crate::ffi::{Status, StatusCode};
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The last log line of a call, after ": " (nothing if the FMU logged none).
fn last_line(log: &[String]) -> String {
    log.last().map(|l| format!(": {l}")).unwrap_or_default()
}

/// An error of the importer: loading an FMU, or one of its functions failing.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The .fmu archive or its files could not be read.
    #[error("{0}")]
    Archive(String),
    #[error(transparent)]
    ModelDescription(#[from] ModelDescriptionError),
    /// The shared library or one of the fmi2 symbols could not be loaded.
    #[error("{0}")]
    Load(String),
    /// A function returned a status other than fmi2OK / fmi2Warning.
    #[error("{function} returned {}{}", log::status_name(*status), last_line(log))]
    Call {
        function: &'static str,
        status: StatusCode,
        /// The instance's last log messages (the FMU's explanation).
        log: Vec<String>,
    },
    /// A value handed to the importer cannot be passed to C (e.g. a string with a NUL byte).
    #[error("{0}")]
    Argument(String),
}

/// What `status` returned by `function` means: fmi2OK `Ok(None)`, fmi2Warning `Ok(Some(the
/// warning))`, anything else the error; `log` gives the instance's messages.
fn outcome(
    function: &'static str,
    status: StatusCode,
    log: impl FnOnce() -> Vec<String>,
) -> Result<Option<String>, ImportError> {
    match Status::from_c(status) {
        Some(Status::Ok) => Ok(None),
        Some(Status::Warning) => Ok(Some(format!(
            "{function} returned fmi2Warning{}",
            last_line(&log())
        ))),
        _ => Err(ImportError::Call {
            function,
            status,
            log: log(),
        }),
    }
}

/// `file:///abs/path` with every byte outside RFC 3986's unreserved set and `/` percent-escaped.
fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for &b in path.to_string_lossy().as_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

/// Unzips the `.fmu` at `path` into a new temporary directory named `prefix…` (removed when
/// the handle drops); the error names the file and the step that failed. Both standards'
/// importers unpack with it.
pub fn unpack(path: &Path, prefix: &str) -> Result<tempfile::TempDir, String> {
    let fail = |what: &str, e: &dyn fmt::Display| format!("{}: {what}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(|e| fail("cannot open", &e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| fail("not a zip archive", &e))?;
    let unpacked = tempfile::Builder::new()
        .prefix(prefix)
        .tempdir()
        .map_err(|e| fail("cannot create a temporary directory", &e))?;
    zip.extract(unpacked.path())
        .map_err(|e| fail("cannot unzip", &e))?;
    Ok(unpacked)
}

/// An unpacked, loaded FMU. Instances borrow it; it is `Sync`, so worker threads can each
/// instantiate their own.
pub struct Fmu {
    // Dropped before the directory it was loaded from.
    library: Library,
    model_description: ModelDescription,
    resource_uri: String,
    path: PathBuf,
    _unpacked: Option<tempfile::TempDir>,
}

impl Fmu {
    /// Unzips `path` to a temporary directory and loads its linux64 binary.
    pub fn load(path: &Path) -> Result<Fmu, ImportError> {
        let unpacked = unpack(path, "tsd-fmu-").map_err(ImportError::Archive)?;
        let mut fmu = Fmu::open(path, unpacked.path())?;
        fmu._unpacked = Some(unpacked);
        Ok(fmu)
    }

    /// Loads an FMU already unpacked into `dir` (left in place).
    pub fn load_unpacked(dir: &Path) -> Result<Fmu, ImportError> {
        Fmu::open(dir, dir)
    }

    /// The FMU unpacked in `dir`; `path` names it in errors.
    fn open(path: &Path, dir: &Path) -> Result<Fmu, ImportError> {
        let mut xml = String::new();
        std::fs::File::open(dir.join("modelDescription.xml"))
            .and_then(|mut f| f.read_to_string(&mut xml))
            .map_err(|e| {
                ImportError::Archive(format!(
                    "{}: cannot read modelDescription.xml: {e}",
                    path.display()
                ))
            })?;
        let model_description = ModelDescription::parse(&xml)?;
        let binary = dir
            .join("binaries/linux64")
            .join(format!("{}.so", model_description.model_identifier));
        if !binary.is_file() {
            return Err(ImportError::Load(format!(
                "{}: no binaries/linux64/{}.so in the archive",
                path.display(),
                model_description.model_identifier
            )));
        }
        let library = Library::open(&binary)?;
        Ok(Fmu {
            library,
            model_description,
            resource_uri: file_uri(&dir.join("resources")),
            path: path.to_path_buf(),
            _unpacked: None,
        })
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.model_description
    }

    /// `fmi2GetVersion` of the binary.
    pub fn fmi_version(&self) -> &str {
        "2.0"
    }

    /// The .fmu file (or directory) this was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `file:///…/resources` as passed to fmi2Instantiate.
    pub fn resource_uri(&self) -> &str {
        &self.resource_uri
    }

    /// The binary's 34 functions.
    pub fn functions(&self) -> &Functions {
        self.library.functions()
    }

    /// `fmi2Instantiate` a co-simulation instance with the FMU's GUID and resources (not
    /// visible; `logging_on` passed as given; log lines echoed to stderr when `echo_log`).
    pub fn instantiate(
        &self,
        instance_name: &str,
        logging_on: bool,
        echo_log: bool,
    ) -> Result<ImportedInstance<'_>, ImportError> {
        let how = Instantiation {
            resource_location: Some(&self.resource_uri),
            logging_on,
            echo_log,
            ..Instantiation::new(instance_name, &self.model_description.guid)
        };
        let mut instance = self.library.functions().instantiate(&how)?;
        instance.fmu = Some(self);
        Ok(instance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warnings_are_kept_errors_carry_the_last_message() {
        let log = || vec!["[i] fmi2Warning logStatusWarning: fmi2DoStep: n clamped".to_string()];
        assert_eq!(outcome("fmi2DoStep", 0, log).unwrap(), None);
        assert_eq!(
            outcome("fmi2DoStep", 1, log).unwrap().as_deref(),
            Some("fmi2DoStep returned fmi2Warning: [i] fmi2Warning logStatusWarning: fmi2DoStep: n clamped")
        );
        let e = outcome("fmi2SetReal", 3, log).unwrap_err().to_string();
        assert!(e.starts_with("fmi2SetReal returned fmi2Error: [i]"), "{e}");
        let e = outcome("fmi2SetReal", 9, Vec::new).unwrap_err().to_string();
        assert_eq!(e, "fmi2SetReal returned an unknown fmi2Status");
        let e = outcome("fmi2GetReal", 2, Vec::new).unwrap_err().to_string();
        assert_eq!(e, "fmi2GetReal returned fmi2Discard");
    }

    #[test]
    fn file_uri_escapes_like_fmpy_expects() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résources")),
            "file:///tmp/a%20b/r%C3%A9sources"
        );
        assert_eq!(file_uri(Path::new("/x/y_z-1.2~")), "file:///x/y_z-1.2~");
    }

    fn zip_with(files: &[(&str, &str)]) -> tempfile::NamedTempFile {
        use std::io::Write;
        let f = tempfile::Builder::new().suffix(".fmu").tempfile().unwrap();
        let mut zip = zip::ZipWriter::new(f.reopen().unwrap());
        for (name, text) in files {
            zip.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            zip.write_all(text.as_bytes()).unwrap();
        }
        zip.finish().unwrap();
        f
    }

    #[test]
    fn broken_archives_are_clear_errors() {
        let not_zip = tempfile::NamedTempFile::new().unwrap();
        std::fs::write(not_zip.path(), "hello").unwrap();
        let e = Fmu::load(not_zip.path()).err().unwrap().to_string();
        assert!(e.contains("not a zip archive"), "{e}");

        let no_md = zip_with(&[("documentation/index.html", "<p/>")]);
        let e = Fmu::load(no_md.path()).err().unwrap().to_string();
        assert!(e.contains("modelDescription.xml"), "{e}");

        let md = r#"<fmiModelDescription fmiVersion="2.0" modelName="X" guid="{1}">
            <CoSimulation modelIdentifier="X"/></fmiModelDescription>"#;
        let no_binary = zip_with(&[("modelDescription.xml", md)]);
        let e = Fmu::load(no_binary.path()).err().unwrap().to_string();
        assert!(e.contains("no binaries/linux64/X.so"), "{e}");

        let not_elf = zip_with(&[
            ("modelDescription.xml", md),
            ("binaries/linux64/X.so", "junk"),
        ]);
        let e = Fmu::load(not_elf.path()).err().unwrap().to_string();
        assert!(e.contains("cannot load"), "{e}");
    }

    #[test]
    fn missing_file_is_a_clear_error() {
        let e = Fmu::load(Path::new("/nonexistent/TsdBridge.fmu"))
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("/nonexistent/TsdBridge.fmu") && e.contains("cannot open"),
            "{e}"
        );
    }
}
