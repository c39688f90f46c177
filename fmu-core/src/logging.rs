//! An instance's debug-logging settings and the path of every message to the host's logger, the
//! same in every FMI version. Messages with a status other than OK explain that status and are
//! always sent; OK messages are debug messages, sent only for the categories the host enabled
//! (fmi2SetDebugLogging, fmi3SetDebugLogging, or loggingOn at instantiation). The call of the
//! host's callback, whose C signature is the standard's, is the version's glue's ([`LogSink`]).

use std::ffi::CString;

use crate::categories::{LogCategory, LOG_CATEGORIES};
use crate::fault::Status;

/// The host's logger callback as the version's glue calls it.
pub trait LogSink: Send {
    /// Passes one message about the instance `instance_name` to the host; without a callback,
    /// drops it.
    fn send(&self, instance_name: &str, status: Status, category: LogCategory, message: &str);
}

/// The host's logger and this instance's debug-logging settings.
#[derive(Debug)]
pub struct Logger<S> {
    sink: S,
    instance_name: String,
    debug: [bool; LOG_CATEGORIES.len()],
}

impl<S: LogSink> Logger<S> {
    /// The logger of the instance `instance_name`; `logging_on` enables every debug category.
    pub fn new(sink: S, instance_name: &str, logging_on: bool) -> Logger<S> {
        Logger {
            sink,
            instance_name: instance_name.to_string(),
            debug: [logging_on; LOG_CATEGORIES.len()],
        }
    }

    /// The instance's name, as the host gave it.
    pub fn instance_name(&self) -> &str {
        &self.instance_name
    }

    /// Whether a debug (OK) message of this category would be sent. Every call asks it (for
    /// logCalls), so the names are compared by address first: the constants share theirs.
    pub fn enabled(&self, category: LogCategory) -> bool {
        LOG_CATEGORIES
            .iter()
            .position(|c| std::ptr::eq(c.name, category.name) || c.name == category.name)
            .is_some_and(|i| self.debug[i])
    }

    /// SetDebugLogging: `categories` empty means all. Returns the names it does not know.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Vec<String> {
        if categories.is_empty() {
            self.debug = [logging_on; LOG_CATEGORIES.len()];
            return Vec::new();
        }
        if logging_on {
            // "only debug messages according to the categories argument shall be output"
            self.debug = [false; LOG_CATEGORIES.len()];
        }
        let mut unknown = Vec::new();
        for name in categories {
            match LOG_CATEGORIES.iter().position(|c| c.name == *name) {
                Some(i) => self.debug[i] = logging_on,
                None => unknown.push((*name).to_string()),
            }
        }
        unknown
    }

    /// Sends one message (status messages always, debug messages if their category is on).
    pub fn log(&self, status: Status, category: LogCategory, message: &str) {
        if status == Status::Ok && !self.enabled(category) {
            return;
        }
        self.sink
            .send(&self.instance_name, status, category, message);
    }
}

/// Text as a C string; an interior NUL (never produced by these FMUs' messages) becomes '?'.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "?")).unwrap_or_default()
}
