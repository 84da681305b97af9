//! The result of an FMI call in safe Rust: `Ok`, or a non-OK status with its reason.

use crate::ffi::Status;

/// Why a call did not return fmi2OK: its status and the reason. The layer logs it as
/// `"<function>: <message>"` under the status's category and applies what the status does to
/// the phase ([`crate::state_machine::StateMachine::failed`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct CallError {
    /// fmi2Error, fmi2Discard or fmi2Fatal (fmi2Warning is [`crate::Context::warn`]).
    pub status: Status,
    /// The reason, without the function name (the layer prepends it).
    pub message: String,
}

impl CallError {
    /// fmi2Error: the call failed; the instance goes into the error state.
    pub fn error(message: impl Into<String>) -> CallError {
        CallError {
            status: Status::Error,
            message: message.into(),
        }
    }

    /// fmi2Discard: the FMU cannot give what was asked (a status value); nothing changes.
    pub fn discard(message: impl Into<String>) -> CallError {
        CallError {
            status: Status::Discard,
            message: message.into(),
        }
    }
}

/// The result of one call's safe part.
pub type CallResult<T = ()> = Result<T, CallError>;
