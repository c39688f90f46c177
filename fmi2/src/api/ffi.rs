//! What of the FMI 2.0 glue touches what a host passes and differs by its standard: the table
//! macro that writes each function around [`with_instance`], and the call of the host's logger
//! callback. Host pointers become references in the shared [`fmu_core::ffi`].

use fmu_core::categories::LogCategory;
pub(super) use fmu_core::ffi::{free_state, keep, out, saved, slice, slice_mut, string, strings};
use fmu_core::logging::{c_string, LogSink};
use fmu_core::{Fault, FmuModel, Status};

use crate::instance::{Fmi2, Instance};
use crate::machine::Call;
use crate::types::*;

/// Writes FMI functions from a table: `fn name(arguments) = Call |instance, call| body;` becomes
/// `pub unsafe fn name<M: FmuModel>(c: fmi2Component, arguments) -> fmi2Status`, which runs
/// `body` for the instance behind `c` inside [`with_instance`] (the panic guard, then the state
/// machine's check of `Call`).
macro_rules! api {
    ($($(#[$attr:meta])* fn $name:ident($($arg:ident: $t:ty),*) = $call:ident $(($type_name:literal))? |$i:ident, $c:ident| $body:expr;)*) => {$(
        $(#[$attr])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: ::fmu_core::FmuModel>(c: $crate::types::fmi2Component, $($arg: $t),*) -> $crate::types::fmi2Status {
            let $c = $crate::machine::Call::$call$(($type_name))?;
            // SAFETY: as the caller guarantees.
            unsafe { $crate::api::ffi::with_instance::<M>(c, $c, |$i| $body) }
        }
    )*};
}
pub(crate) use api;

/// Runs `body` for the instance behind `c` in the shared guard
/// ([`fmu_core::ffi::with_instance`]), with FMI 2.0's status.
///
/// # Safety
/// `c` is NULL or points to memory that may be read as an `Instance<M>`.
pub unsafe fn with_instance<M: FmuModel>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Fault>,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe { fmu_core::ffi::with_instance::<Fmi2, M>(c, call, body) }.into()
}

/// The host's fmi2CallbackLogger and its environment, from fmi2Instantiate.
#[derive(Clone, Copy, Debug)]
pub struct HostLogger {
    pub callback: fmi2CallbackLogger,
    pub environment: fmi2ComponentEnvironment,
}

// The environment pointer is opaque to the FMU and only handed back to the host's callback; the
// host owns its thread-safety (FMI 2.0: one instance is never called from two threads at once).
unsafe impl Send for HostLogger {}

impl LogSink for HostLogger {
    /// Calls the host's logger, if there is one, with `"%s"` and the message: never the message as
    /// the format itself (a `%` in a value or a path must not be read as a conversion).
    fn send(&self, instance_name: &str, status: Status, category: LogCategory, message: &str) {
        let Some(logger) = self.callback else { return };
        let (name, category, message) = (
            c_string(instance_name),
            c_string(category.name),
            c_string(message),
        );
        // SAFETY: the host gave this function pointer for exactly this signature; every pointer
        // passed is a valid NUL-terminated string that outlives the call.
        unsafe {
            logger(
                self.environment,
                name.as_ptr(),
                status.into(),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
