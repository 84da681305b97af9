//! The importer's logger: the FMU's variadic `fmi2CallbackLogger` calls go to the C shim
//! `csrc/fmi2_logger.c` (compiled by build.rs), which formats the message with `vsnprintf`
//! and passes the finished text to [`log_sink`]; sound for any FMU, whatever its formats.
#![allow(unsafe_code)]

use crate::ffi::{self, Status, StatusCode};
use std::borrow::Cow;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;

extern "C" {
    /// The C shim of csrc/fmi2_logger.c: `env` is a [`LogEnv`].
    pub(super) fn fmi2_import_logger(
        env: ffi::ComponentEnvironment,
        instance: ffi::FmiString,
        status: c_int,
        category: ffi::FmiString,
        format: ffi::FmiString,
        ...
    );
    pub(super) fn calloc(n: usize, size: usize) -> *mut c_void;
    pub(super) fn free(p: *mut c_void);
}

type SinkFn = extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// `tsd_log_env` of the C shim: the sink and its context.
#[repr(C)]
pub(super) struct LogEnv {
    sink: SinkFn,
    context: *const LogState,
}

impl LogEnv {
    /// The environment whose messages go to `state` (which must outlive its use).
    pub(super) fn new(state: &LogState) -> LogEnv {
        LogEnv {
            sink: log_sink,
            context: state,
        }
    }
}

/// One message the FMU logged.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Message {
    /// The `fmi2Status` it was logged with.
    pub status: StatusCode,
    pub category: String,
    /// The formatted message.
    pub text: String,
    /// The instance name the FMU passed.
    pub instance: String,
}

impl Message {
    /// `"[<instance>] <status> <category>: <text>"`.
    pub fn line(&self) -> String {
        format!(
            "[{}] {} {}: {}",
            self.instance,
            status_name(self.status),
            self.category,
            self.text
        )
    }
}

/// The standard's name of a returned status code.
pub(super) fn status_name(status: StatusCode) -> &'static str {
    Status::from_c(status).map_or("an unknown fmi2Status", Status::name)
}

/// [`super::ImportedInstance::log`] and [`super::ImportedInstance::warnings`] keep at most this many lines.
pub(super) const MAX_LOG_LINES: usize = 64;
/// [`super::ImportedInstance::messages`] keeps at most this many messages.
pub(super) const MAX_MESSAGES: usize = 1024;

/// The messages of one instance.
pub(super) struct LogState {
    pub(super) echo: bool,
    pub(super) messages: Mutex<Vec<Message>>,
}

impl LogState {
    pub(super) fn new(echo: bool) -> LogState {
        LogState {
            echo,
            messages: Mutex::new(Vec::new()),
        }
    }

    pub(super) fn messages(&self) -> Vec<Message> {
        self.messages.lock().map(|m| m.clone()).unwrap_or_default()
    }

    /// The last [`MAX_LOG_LINES`] messages as lines.
    pub(super) fn lines(&self) -> Vec<String> {
        self.messages
            .lock()
            .map(|m| {
                let from = m.len().saturating_sub(MAX_LOG_LINES);
                m[from..].iter().map(Message::line).collect()
            })
            .unwrap_or_default()
    }
}

pub(super) fn c_str_or<'a>(p: *const c_char, fallback: &'a str) -> Cow<'a, str> {
    if p.is_null() {
        Cow::Borrowed(fallback)
    } else {
        // SAFETY: the FMU passes NUL-terminated strings (FMI 2.0, 2.1.5); the shim's buffer is
        // NUL-terminated by vsnprintf.
        unsafe { CStr::from_ptr(p) }.to_string_lossy()
    }
}

/// Receives every formatted message. Never unwinds into C.
extern "C" fn log_sink(
    context: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if context.is_null() {
            return;
        }
        // SAFETY: context is the `LogState` owned by the instance whose FMU calls us; it
        // outlives the component (freed after fmi2FreeInstance).
        let state = unsafe { &*(context as *const LogState) };
        let message = Message {
            status,
            category: c_str_or(category, "-").into_owned(),
            text: c_str_or(message, "").into_owned(),
            instance: c_str_or(instance, "?").into_owned(),
        };
        if state.echo {
            eprintln!("{}", message.line());
        }
        if let Ok(mut messages) = state.messages.lock() {
            if messages.len() == MAX_MESSAGES {
                messages.remove(0);
            }
            messages.push(message);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn logger_shim_formats_varargs() {
        let state = LogState::new(false);
        let env = LogEnv::new(&state);
        // SAFETY: a valid LogEnv and a format whose conversions match the arguments.
        unsafe {
            fmi2_import_logger(
                &env as *const LogEnv as *mut c_void,
                c"inst".as_ptr(),
                3,
                c"logStatusError".as_ptr(),
                c"damage = %g: %s".as_ptr(),
                1.5f64,
                c"must be in [0, 1)".as_ptr(),
            )
        };
        assert_eq!(
            state.lines(),
            ["[inst] fmi2Error logStatusError: damage = 1.5: must be in [0, 1)"]
        );
    }
}
