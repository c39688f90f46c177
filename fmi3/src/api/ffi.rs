//! What of the FMI 3.0 glue touches what a host passes and differs by its standard: the table
//! macro that writes each function around [`with_instance`], and the call of the host's logger
//! callback. Host pointers become references in the shared [`fmu_core::ffi`].

use std::ffi::c_void;

pub(super) use fmu_core::ffi::{out, slice, slice_mut, string, strings};
use fmu_core::ffi::{LoggerCallback, Message};
use fmu_core::logging::c_string;
use fmu_core::{Fault, Status};

use crate::instance::{Fmi3, Instance};
use crate::machine::Call;
use crate::model::Fmi3Model;
use crate::types::*;

/// The FMI 3.0 functions of a table, written by [`fmu_core::glue_functions!`].
macro_rules! api {
    ($($entries:tt)*) => {
        ::fmu_core::glue_functions! {
            $crate::instance::Fmi3, $crate::model::Fmi3Model, $crate::types::fmi3Instance, $crate::types::fmi3Status, Call;
            $($entries)*
        }
    };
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

/// An instance's logger callback and instanceEnvironment.
pub type HostLogger = fmu_core::ffi::HostLogger<Fmi3>;

impl LoggerCallback for Fmi3 {
    type Callback = fmi3LogMessageCallback;

    /// FMI 3.0 passes the message as plain text (no format string, so a `%` in a value cannot be
    /// misread); the callback has no instance-name argument, so the name leads the message.
    unsafe fn call(callback: Self::Callback, environment: *mut c_void, message: Message<'_>) {
        let Some(logger) = callback else { return };
        let text = format!("[{}] {}", message.instance_name, message.text);
        let (category, text) = (c_string(message.category.name), c_string(&text));
        // SAFETY: the host gave this function pointer for exactly this signature and this
        // environment; both strings are valid, NUL-terminated and outlive the call.
        unsafe {
            logger(
                environment,
                message.status.into(),
                category.as_ptr(),
                text.as_ptr(),
            )
        }
    }
}
