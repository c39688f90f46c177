//! The FMI 3.0 functions, generic over the model. [`crate::export_fmu!`] wraps each in a
//! `#[no_mangle] extern "C"` function of the standard's name; tests call these directly.
//!
//! Files: `ffi` (host pointers into references, the host's logger, the guard around every call
//! and the table macro that writes each function), `lifecycle`, `states`, `values`.
//!
//! Every body runs inside the shared panic guard; pointers are checked before use (NULL with a
//! count of 0 is an empty array, NULL with a count > 0 is fmi3Error); then the state machine;
//! then the shared [`crate::instance::Instance`] method. A refused call is logged as "function: what was wrong" and
//! puts the instance into Terminated (standard section 2.3); its values are unchanged.
//!
//! # Safety
//!
//! The host must pass what the FMI 3.0 standard says: an fmi3Instance from
//! fmi3InstantiateCoSimulation that was not freed, arrays of at least the given length,
//! NUL-terminated strings. What can be checked is checked (NULL, alignment, the instance and state
//! tags); a dangling pointer cannot be.

pub(crate) mod ffi;
mod lifecycle;
mod states;
mod values;

pub use ffi::{with_instance, HostLogger};
pub use lifecycle::*;
pub use states::*;
pub use values::*;

/// An instance's logger: the shared debug-category filter over the host's callback.
pub type Logger = fmu_core::logging::Logger<HostLogger>;
