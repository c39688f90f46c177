//! The FMI 2.0 call of the host's logger. The message is always passed as the argument of a
//! `"%s"` format, never as the format itself (a `%` in a value or a path must not be read as a
//! conversion). Which messages are sent is decided by the shared [`fmu_core::logging::Logger`].

use std::ffi::CStr;

use fmu_core::categories::LogCategory;
use fmu_core::logging::{c_string, LogSink};
use fmu_core::Status;

use crate::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};

/// An instance's logger: the shared debug-category filter over the host's callback.
pub type Logger = fmu_core::logging::Logger<HostLogger>;

/// The host's fmi2CallbackLogger and its environment, from fmi2Instantiate.
#[derive(Debug)]
pub struct HostLogger {
    pub callback: fmi2CallbackLogger,
    pub environment: fmi2ComponentEnvironment,
}

// The environment pointer is opaque to the FMU and only handed back to the host's callback; the
// host owns its thread-safety (FMI 2.0: one instance is never called from two threads at once).
unsafe impl Send for HostLogger {}

impl LogSink for HostLogger {
    fn send(&self, instance_name: &str, status: Status, category: LogCategory, message: &str) {
        let name = c_string(instance_name);
        send(
            self.callback,
            self.environment,
            &name,
            status.into(),
            category,
            message,
        );
    }
}

/// Calls the host's logger, if there is one, with `"%s"` and the message.
pub(crate) fn send(
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: &CStr,
    status: fmi2Status,
    category: LogCategory,
    message: &str,
) {
    let Some(logger) = callback else { return };
    let category = c_string(category.name);
    let message = c_string(message);
    // SAFETY: the host gave this function pointer for exactly this signature; every pointer
    // passed is a valid NUL-terminated string that outlives the call.
    unsafe {
        logger(
            environment,
            instance_name.as_ptr(),
            status,
            category.as_ptr(),
            c"%s".as_ptr(),
            message.as_ptr(),
        );
    }
}
