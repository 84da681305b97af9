//! The harness's error: bad input (exit code 2) or a failure at run time (exit code 1).

use fmi2::import::ImportError;

/// An error of the harness, with the exit code the CLI uses.
#[derive(Debug, thiserror::Error)]
pub enum HarnessError {
    /// Bad user input (option value out of range …): exit code 2.
    #[error("{0}")]
    Usage(String),
    /// Anything else (FMU failure, I/O): exit code 1.
    #[error("{0}")]
    Runtime(String),
}

impl HarnessError {
    pub fn exit_code(&self) -> u8 {
        match self {
            HarnessError::Usage(_) => 2,
            HarnessError::Runtime(_) => 1,
        }
    }
}

impl From<ImportError> for HarnessError {
    fn from(e: ImportError) -> Self {
        HarnessError::Runtime(e.to_string())
    }
}
