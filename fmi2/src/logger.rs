//! The importer's logger and the log categories: the generic ones every FMU of this layer has
//! ([`LOG_CATEGORIES`]) and those a model adds ([`crate::Model::LOG_CATEGORIES`], logged as
//! [`Category::Model`]). The categories, their switches and the message text are shared by
//! both ABIs; only the callback differs ([`Sink`]: `fmi2CallbackLogger` here, the `fmi3`
//! crate's `fmi3LogMessageCallback` there).

use crate::ffi::{call_logger, CallbackLogger, ComponentEnvironment, Status};
use std::ffi::{CStr, CString};

/// Where a message goes: `(status, category, message)`; the closure holds the importer's
/// callback and environment.
pub type Sink = Box<dyn Fn(Status, &CStr, &CStr)>;

/// The generic log categories: (name, description), index = [`Category`] discriminant. Names
/// as the standard recommends.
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

/// A log category.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    All,
    /// The model's own category `i` of [`crate::Model::LOG_CATEGORIES`] (off unless
    /// `loggingOn` or switched on by name).
    Model(usize),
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

    /// Index in the logger's category list (the generic ones, then the model's).
    fn index(self) -> usize {
        match self {
            Category::Events => 0,
            Category::StatusWarning => 1,
            Category::StatusDiscard => 2,
            Category::StatusError => 3,
            Category::StatusFatal => 4,
            Category::All => 5,
            Category::Model(i) => LOG_CATEGORIES.len() + i,
        }
    }
}

/// Every category of an FMU whose model adds `model`: the generic ones first (the order of
/// `<LogCategories>` in its `modelDescription.xml`).
pub fn all_categories(model: &[(&'static str, &'static str)]) -> Vec<(&'static str, &'static str)> {
    LOG_CATEGORIES.iter().chain(model).copied().collect()
}

/// The importer's logger and which categories are switched on.
pub struct Logger {
    sink: Option<Sink>,
    /// (name, description) of every category, index = [`Category::index`].
    categories: Vec<(&'static str, &'static str)>,
    enabled: Vec<bool>,
}

impl Logger {
    /// A logger with the generic categories and the model's `model_categories`. The status
    /// categories are on from the start, the others if `logging_on`.
    pub fn new(
        callback: Option<CallbackLogger>,
        environment: ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
        model_categories: &[(&'static str, &'static str)],
    ) -> Logger {
        let sink = callback.map(|callback| {
            let instance_name = c_string(instance_name);
            Box::new(move |status: Status, category: &CStr, message: &CStr| {
                call_logger(
                    callback,
                    environment,
                    &instance_name,
                    status,
                    category,
                    message,
                )
            }) as Sink
        });
        Logger::with_sink(sink, logging_on, model_categories)
    }

    /// A logger sending to `sink` (`None`: nowhere), with the categories of [`Logger::new`].
    pub fn with_sink(
        sink: Option<Sink>,
        logging_on: bool,
        model_categories: &[(&'static str, &'static str)],
    ) -> Logger {
        let categories = all_categories(model_categories);
        let mut enabled = vec![logging_on; categories.len()];
        for c in [
            Category::StatusWarning,
            Category::StatusDiscard,
            Category::StatusError,
            Category::StatusFatal,
        ] {
            enabled[c.index()] = true;
        }
        Logger {
            sink,
            categories,
            enabled,
        }
    }

    /// A logger that sends nothing anywhere (tests, tools).
    pub fn silent() -> Logger {
        Logger::new(None, std::ptr::null_mut(), "silent", false, &[])
    }

    /// Whether a message in `category` reaches the importer (`logAll` switches every category
    /// on; a model category outside the model's list is never on).
    pub fn is_on(&self, category: Category) -> bool {
        self.sink.is_some()
            && (self.enabled.get(category.index()).copied().unwrap_or(false)
                || self.enabled[Category::All.index()])
            && category.index() < self.enabled.len()
    }

    /// Sends `message` with the fixed format `"%s"` (the message is never a format string).
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.is_on(category) {
            return;
        }
        if let Some(sink) = &self.sink {
            sink(
                status,
                &c_string(self.categories[category.index()].0),
                &c_string(message),
            );
        }
    }

    /// fmi2SetDebugLogging: `categories` empty = all of them.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
            return Ok(());
        }
        let mut enabled = self.enabled.clone();
        for name in categories {
            let i = self
                .categories
                .iter()
                .position(|(n, _)| n == name)
                .ok_or_else(|| {
                    format!(
                        "unknown log category \"{name}\" (allowed: {})",
                        self.categories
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_categories_follow_the_generic_ones_and_are_switched_by_name() {
        let mut l = Logger::new(
            None,
            std::ptr::null_mut(),
            "t",
            false,
            &[("logFrames", "x")],
        );
        assert_eq!(Category::Model(0).index(), LOG_CATEGORIES.len());
        assert!(l.set_debug_logging(true, &["logFrames"]).is_ok());
        assert!(l.enabled[LOG_CATEGORIES.len()]);
        let e = l.set_debug_logging(true, &["logNope"]).unwrap_err();
        assert!(e.contains("logNope") && e.contains("logFrames"), "{e}");
        // No callback: nothing is on, whatever is enabled.
        assert!(!l.is_on(Category::Model(0)));
        assert!(!l.is_on(Category::Model(7)));
    }

    #[test]
    fn a_rejected_switch_changes_no_category() {
        let mut l = Logger::silent();
        let before = l.enabled.clone();
        // The known name before the unknown one is not switched either.
        assert!(l
            .set_debug_logging(false, &["logStatusError", "logNothing"])
            .is_err());
        assert_eq!(l.enabled, before);
        assert!(l.enabled[Category::StatusError.index()]);
    }
}
