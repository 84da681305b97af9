//! An FMI 3.0 Co-Simulation importer (feature `import`): a `.fmu` unzipped to a temporary
//! directory, its `modelDescription.xml` read ([`ModelDescription`]) and
//! `binaries/x86_64-linux/<modelIdentifier>.so` loaded ([`Fmu`]); or any shared library
//! ([`Library`]). The functions are held as [`Functions`] of [`crate::ffi`]'s types, the same
//! declarations the exports are checked against, and [`ImportedInstance`] drives one instance
//! (freeing the states it holds, then itself, on drop).
//!
//! Statuses: fmi3OK is success; fmi3Warning is success too, kept in
//! [`ImportedInstance::warnings`]; any other status is an [`ImportError::Call`] carrying the
//! FMU's last log message.
//!
//! Files: `functions.rs` (the function table, from a shared library or linked statically),
//! `model_description.rs`, `fmu.rs` (an `.fmu` unpacked and loaded), `instance.rs` (one
//! instance, its log, freed on drop).
#![allow(unsafe_code)]

mod fmu;
mod functions;
mod instance;
mod model_description;

pub use fmu::Fmu;
pub use functions::{Functions, Library};
pub use instance::{instantiate, ImportedInstance, State, Step};
pub use model_description::{ModelDescription, Variable};

/// Where cargo puts a crate's cdylib for a test or bench binary (the same rule as FMI 2.0's).
pub use fmi2::import::cdylib_next_to_exe;

use crate::ffi::{self, StatusCode};

#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("{0}")]
    Archive(String),
    #[error("modelDescription.xml: {0}")]
    ModelDescription(String),
    #[error("{0}")]
    Load(String),
    #[error("{function} returned {}{}", ffi::status_name(*status).unwrap_or("an unknown fmi3Status"), last_line(log))]
    Call {
        function: &'static str,
        status: StatusCode,
        log: Vec<String>,
    },
    #[error("{0}")]
    Argument(String),
}

pub(super) fn last_line(log: &[String]) -> String {
    log.last().map(|l| format!(": {l}")).unwrap_or_default()
}
