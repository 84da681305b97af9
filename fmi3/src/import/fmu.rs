//! An FMI 3.0 FMU unpacked to a temporary directory and its x86_64-linux binary loaded.

use super::ImportError;
use super::{instantiate, Functions, ImportedInstance, Library, ModelDescription};
use std::path::Path;

/// An unpacked FMI 3.0 FMU with its x86_64-linux binary loaded.
pub struct Fmu {
    // Dropped before the directory it was loaded from.
    library: Library,
    model_description: ModelDescription,
    resource_path: String,
    _unpacked: Option<tempfile::TempDir>,
}

impl Fmu {
    /// Unzips `path` to a temporary directory (removed on drop) and loads it.
    pub fn load(path: &Path) -> Result<Fmu, ImportError> {
        let unpacked = fmi2::import::unpack(path, "tsd-fmu3-").map_err(ImportError::Archive)?;
        let mut fmu = Fmu::load_unpacked(unpacked.path())?;
        fmu._unpacked = Some(unpacked);
        Ok(fmu)
    }

    /// Loads an FMU unpacked in `dir`.
    pub fn load_unpacked(dir: &Path) -> Result<Fmu, ImportError> {
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).map_err(|e| {
            ImportError::Archive(format!(
                "{}: cannot read modelDescription.xml: {e}",
                dir.display()
            ))
        })?;
        let model_description = ModelDescription::parse(&xml)?;
        let binary = dir
            .join("binaries/x86_64-linux")
            .join(format!("{}.so", model_description.model_identifier));
        if !binary.is_file() {
            return Err(ImportError::Load(format!(
                "{}: no binaries/x86_64-linux/{}.so",
                dir.display(),
                model_description.model_identifier
            )));
        }
        let library = Library::open(&binary)?;
        let mut resource_path = dir.join("resources").display().to_string();
        resource_path.push('/');
        Ok(Fmu {
            library,
            model_description,
            resource_path,
            _unpacked: None,
        })
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.model_description
    }

    pub fn functions(&self) -> &Functions {
        self.library.functions()
    }

    /// The `resourcePath` given at instantiation (the unpacked `resources/`, with a trailing
    /// `/`).
    pub fn resource_path(&self) -> &str {
        &self.resource_path
    }

    /// A Co-Simulation instance with this FMU's token and resources.
    pub fn instantiate(
        &self,
        name: &str,
        logging_on: bool,
    ) -> Result<ImportedInstance<'_>, ImportError> {
        instantiate(
            self.functions(),
            name,
            &self.model_description.instantiation_token,
            Some(&self.resource_path),
            logging_on,
        )
    }
}
