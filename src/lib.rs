//! bearing: the rolling-bearing inner-race defect model of docs/MODEL.md and its FMI 2.0
//! Co-Simulation FMU.
//!
//! Layers (dependencies point one way): [`model`] (physics), [`solver`] (the integrators, a crate
//! of their own, re-exported), [`signal`] (statistics and spectra, feature `signal`), [`fmu`] (the
//! binding of the model to the FMI glue of the `fmi2` crate, which holds every `unsafe`).

// No unsafe code in this crate. The one exception is in `fmu`: the 34 `#[no_mangle] extern "C"`
// functions that the glue's `fmi2::export_fmu!` writes there (the lint counts `no_mangle`).
#![deny(unsafe_code)]

pub mod fmu;
pub mod model;
#[cfg(feature = "signal")]
pub mod signal;
pub use solver;
