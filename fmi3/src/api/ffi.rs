//! What of the FMI 3.0 glue touches what a host passes and differs by its standard: the table
//! macro that writes each function around [`with_instance`], and the call of the host's logger
//! callback. Host pointers become references in the shared [`fmu_core::ffi`].

use fmu_core::categories::LogCategory;
pub(super) use fmu_core::ffi::{free_state, keep, out, saved, slice, slice_mut, string, strings};
use fmu_core::logging::{c_string, LogSink};
use fmu_core::{Fault, Status};

use crate::instance::{Fmi3, Instance};
use crate::machine::Call;
use crate::model::Fmi3Model;
use crate::types::*;

/// Writes FMI functions from a table: `fn name(arguments) = Call |instance, call| body;` becomes
/// `pub unsafe fn name<M: Fmi3Model>(c: fmi3Instance, arguments) -> fmi3Status`, which runs
/// `body` for the instance behind `c` inside [`with_instance`] (the panic guard, then the state
/// machine's check of `Call`).
macro_rules! api {
    ($($(#[$attr:meta])* fn $name:ident($($arg:ident: $t:ty),*) = $call:ident $(($type_name:literal))? |$i:ident, $c:ident| $body:expr;)*) => {$(
        $(#[$attr])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: $crate::model::Fmi3Model>(c: $crate::types::fmi3Instance, $($arg: $t),*) -> $crate::types::fmi3Status {
            let $c = $crate::machine::Call::$call$(($type_name))?;
            // SAFETY: as the caller guarantees.
            unsafe { $crate::api::ffi::with_instance::<M>(c, $c, |$i| $body) }
        }
    )*};
}
pub(crate) use api;

/// Runs `body` for the instance behind `c` in the shared guard
/// ([`fmu_core::ffi::with_instance`]), with FMI 3.0's status.
///
/// # Safety
/// `c` is NULL or points to memory that may be read as an `Instance<M>`.
pub unsafe fn with_instance<M: Fmi3Model>(
    c: fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Fault>,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe { fmu_core::ffi::with_instance::<Fmi3, M>(c, call, body) }.into()
}

/// The host's fmi3LogMessageCallback and its instanceEnvironment.
#[derive(Clone, Copy, Debug)]
pub struct HostLogger {
    pub callback: fmi3LogMessageCallback,
    pub environment: fmi3InstanceEnvironment,
}

// The environment pointer is opaque to the FMU and only handed back to the host's callback; the
// host owns its thread-safety (one instance is never called from two threads at once).
unsafe impl Send for HostLogger {}

impl LogSink for HostLogger {
    /// Calls the host's logger, if there is one. FMI 3.0 passes the message as plain text (no
    /// format string, so a `%` in a value cannot be misread); the callback has no instance-name
    /// argument, so the name leads the message.
    fn send(&self, instance_name: &str, status: Status, category: LogCategory, message: &str) {
        let Some(logger) = self.callback else { return };
        let category = c_string(category.name);
        let message = c_string(&format!("[{instance_name}] {message}"));
        // SAFETY: the host gave this function pointer for exactly this signature; both strings
        // are valid and NUL-terminated and outlive the call.
        unsafe {
            logger(
                self.environment,
                status.into(),
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    }
}
