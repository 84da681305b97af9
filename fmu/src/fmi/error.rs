//! The result of an FMI call in safe Rust: `Ok`, or a non-OK status with its reason.

use super::ffi::Status;

/// An error for the importer: its status, and the message (the function name is prepended by
/// the caller).
#[derive(Debug)]
pub struct FmiError {
    pub status: Status,
    pub message: String,
}

impl FmiError {
    /// fmi2Error: the call failed; the instance goes into the error state.
    pub fn error(message: impl Into<String>) -> FmiError {
        FmiError {
            status: Status::Error,
            message: message.into(),
        }
    }

    /// fmi2Discard: the FMU cannot give what was asked (a status value); nothing changes.
    pub fn discard(message: impl Into<String>) -> FmiError {
        FmiError {
            status: Status::Discard,
            message: message.into(),
        }
    }
}

pub type FmiResult<T = ()> = Result<T, FmiError>;
