//! What of the FMI 2.0 glue touches what a host passes and differs by its standard: the table
//! macro that writes each function around [`with_instance`], and the call of the host's logger
//! callback. Host pointers become references in the shared [`fmu_core::ffi`].

use std::ffi::c_void;

pub(super) use fmu_core::ffi::{out, slice, slice_mut, string, strings};
use fmu_core::ffi::{LoggerCallback, Message};
use fmu_core::logging::c_string;

use crate::instance::Fmi2;
use crate::types::*;

/// The FMI 2.0 functions of a table, written by [`fmu_core::glue_functions!`].
macro_rules! api {
    ($($entries:tt)*) => {
        ::fmu_core::glue_functions! {
            $crate::instance::Fmi2, ::fmu_core::FmuModel, $crate::types::fmi2Component, $crate::types::fmi2Status, Call;
            $($entries)*
        }
    };
}
pub(crate) use api;

/// An instance's logger callback and environment (fmi2CallbackFunctions).
pub type HostLogger = fmu_core::ffi::HostLogger<Fmi2>;

impl LoggerCallback for Fmi2 {
    type Callback = fmi2CallbackLogger;

    /// Calls the host's logger with `"%s"` and the message: never the message as the format
    /// itself (a `%` in a value or a path must not be read as a conversion).
    unsafe fn call(callback: Self::Callback, environment: *mut c_void, message: Message<'_>) {
        let Some(logger) = callback else { return };
        let name = c_string(message.instance_name);
        let (category, text) = (c_string(message.category.name), c_string(message.text));
        let status = message.status.into();
        // SAFETY: the host gave this function pointer for exactly this signature and this
        // environment; every string passed is valid, NUL-terminated and outlives the call.
        unsafe {
            let format = c"%s".as_ptr();
            logger(
                environment,
                name.as_ptr(),
                status,
                category.as_ptr(),
                format,
                text.as_ptr(),
            );
        }
    }
}
