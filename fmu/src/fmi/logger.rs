//! The importer's logger (`fmi2CallbackLogger`) and the log categories, independent of the
//! model.

use super::ffi::{call_logger, CallbackLogger, ComponentEnvironment, Status};
use std::ffi::CString;

/// Log categories: (name, description). Index = [`Category`] discriminant. Names as the
/// standard recommends.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Lifecycle: instantiation, initialization, reset, termination, FMU states",
    ),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    (
        "logStatusDiscard",
        "Calls that returned fmi2Discard (a status value the FMU cannot give)",
    ),
    (
        "logStatusError",
        "Calls that returned fmi2Error, with the function and the reason; the instance is then \
         in the error state",
    ),
    (
        "logStatusFatal",
        "Calls that returned fmi2Fatal (a caught panic)",
    ),
    (
        "logAll",
        "Everything, including a trace of every call, its step and every value set",
    ),
];

/// Log categories (index into [`LOG_CATEGORIES`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    StatusError = 3,
    StatusFatal = 4,
    All = 5,
}

impl Category {
    /// The category a call's non-OK `status` is logged under.
    pub fn of(status: Status) -> Category {
        match status {
            Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Fatal => Category::StatusFatal,
            _ => Category::StatusError,
        }
    }
}

/// The importer's logger and which categories are switched on.
pub struct Logger {
    callback: Option<CallbackLogger>,
    environment: ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    /// The status categories are on from the start, the others if `logging_on`.
    pub fn new(
        callback: Option<CallbackLogger>,
        environment: ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        let mut enabled = [logging_on; LOG_CATEGORIES.len()];
        for c in [
            Category::StatusWarning,
            Category::StatusDiscard,
            Category::StatusError,
            Category::StatusFatal,
        ] {
            enabled[c as usize] = true;
        }
        Logger {
            callback,
            environment,
            instance_name: c_string(instance_name),
            enabled,
        }
    }

    pub fn is_on(&self, category: Category) -> bool {
        self.callback.is_some()
            && (self.enabled[category as usize] || self.enabled[Category::All as usize])
    }

    /// Sends `message` with the fixed format `"%s"` (the message is never a format string).
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.is_on(category) {
            return;
        }
        if let Some(callback) = self.callback {
            call_logger(
                callback,
                self.environment,
                &self.instance_name,
                status,
                &c_string(LOG_CATEGORIES[category as usize].0),
                &c_string(message),
            );
        }
    }

    /// fmi2SetDebugLogging: `categories` empty = all of them.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        let mut enabled = self.enabled;
        for name in categories {
            let i = LOG_CATEGORIES
                .iter()
                .position(|(n, _)| n == name)
                .ok_or_else(|| {
                    format!(
                        "unknown log category \"{name}\" (allowed: {})",
                        LOG_CATEGORIES
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })?;
            enabled[i] = on;
        }
        self.enabled = enabled;
        Ok(())
    }
}

/// A C string without interior NULs (they become U+FFFD).
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{fffd}")).expect("NULs were replaced")
}
