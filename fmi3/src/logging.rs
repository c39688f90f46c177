//! The FMI 3.0 call of the host's fmi3LogMessageCallback. FMI 3.0 passes the message as plain
//! text (no format string), so a `%` in a value cannot be misread; the callback has no
//! instance-name argument, so the name leads the message. Which messages are sent is decided by
//! the shared [`fmu_core::logging::Logger`].

use fmu_core::categories::LogCategory;
use fmu_core::logging::{c_string, LogSink};
use fmu_core::Status;

use crate::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};

/// An instance's logger: the shared debug-category filter over the host's callback.
pub type Logger = fmu_core::logging::Logger<HostLogger>;

/// The host's fmi3LogMessageCallback and its instanceEnvironment.
#[derive(Debug)]
pub struct HostLogger {
    pub callback: fmi3LogMessageCallback,
    pub environment: fmi3InstanceEnvironment,
}

// The environment pointer is opaque to the FMU and only handed back to the host's callback; the
// host owns its thread-safety (one instance is never called from two threads at once).
unsafe impl Send for HostLogger {}

impl LogSink for HostLogger {
    fn send(&self, instance_name: &str, status: Status, category: LogCategory, message: &str) {
        let message = format!("[{instance_name}] {message}");
        send(
            self.callback,
            self.environment,
            status.into(),
            category,
            &message,
        );
    }
}

/// Calls the host's logger, if there is one.
pub(crate) fn send(
    callback: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: LogCategory,
    message: &str,
) {
    let Some(logger) = callback else { return };
    let category = c_string(category.name);
    let message = c_string(message);
    // SAFETY: the host gave this function pointer for exactly this signature; both strings are
    // valid and NUL-terminated and outlive the call.
    unsafe { logger(environment, status, category.as_ptr(), message.as_ptr()) }
}
