//! [`export_fmu!`](crate::export_fmu): the 75 `#[no_mangle] extern "C"` functions of the FMI 3.0
//! headers (fmi3Functions.h) for one model, each a one-line call into [`crate::api`]. Importers
//! such as fmpy resolve every function of the header when they load the binary, so the Model
//! Exchange, Scheduled Execution, clock and event functions exist too and refuse with a logged
//! reason.
//!
//! The functions are written from tables: [`__fmi3_extern!`](crate::__fmi3_extern) turns one row
//! (the C signature and the call into [`crate::api`]) into one exported function, and the files
//! here hold the rows by concern; where a whole family shares one signature up to a type or a
//! name (fmi3Get/fmi3Set of every type, the Model Exchange functions, ...), one row per member
//! is enough.

mod lifecycle;
mod states;
mod unavailable;
mod values;

/// Exports the FMI 3.0 functions for the model type `$model` (an
/// [`Fmi3Model`](crate::Fmi3Model)). Invoke it once, in the cdylib of one FMU.
///
/// The functions are also ordinary Rust functions of the invoking module (tests call them
/// in-process under their FMI names). They are written in a module of their own, which imports
/// the C types, so that each signature reads as in the header; `pub use` puts them beside the
/// caller's other items.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// The model the FMI 3.0 functions of `fmi3_exports` serve.
        type __Fmi3ExportedModel = $model;

        /// The FMI 3.0 functions of this FMU (see `fmi3::export_fmu!`).
        #[doc(hidden)]
        pub mod fmi3_exports {
            // What the rows of the tables name: the model `M`, the API, the calls, the C types.
            #[allow(unused_imports)]
            use $crate::{api, machine::Call, types::*};
            type M = super::__Fmi3ExportedModel;

            $crate::__fmi3_export_lifecycle!();
            $crate::__fmi3_export_values!();
            $crate::__fmi3_export_states!();
            $crate::__fmi3_export_unavailable!();
        }
        pub use fmi3_exports::*;
    };
}

/// One `#[no_mangle] pub unsafe extern "C" fn` per row `fn name(parameters) -> return = call;`.
/// Every exported function has this one shape, whatever its signature: the host's side of the
/// contract is the standard's, and the call into [`crate::api`] runs the panic guard and checks
/// the instance and every pointer, so the export itself only passes its arguments on.
/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_extern {
    ($($(#[$doc:meta])* fn $name:ident($($arg:ident: $t:ty),* $(,)?) $(-> $ret:ty)? = $call:expr;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// As the FMI 3.0 standard requires of the host (see `fmi3::api`).
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $t),*) $(-> $ret)? {
            unsafe { $call }
        }
    )*};
}

/// [`__fmi3_extern!`](crate::__fmi3_extern) for the functions that pass every argument on, in
/// order, to the API function of the row: `fn name(parameters) -> return => api_function;`.
/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_forward {
    ($($(#[$doc:meta])* fn $name:ident($($arg:ident: $t:ty),* $(,)?) $(-> $ret:ty)? => $api:ident;)*) => {
        $crate::__fmi3_extern! {$(
            $(#[$doc])*
            fn $name($($arg: $t),*) $(-> $ret)? = api::$api::<M>($($arg),*);
        )*}
    };
}

/// The number of functions [`export_fmu!`](crate::export_fmu) exports.
pub const EXPORTED_FUNCTIONS: usize = 75;
