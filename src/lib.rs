//! bearing: the rolling-bearing inner-race defect model of MODEL.md and its FMI 2.0
//! Co-Simulation interface.
//!
//! Layers (dependencies point one way): [`model`] (physics), [`solver`] (integrators, no bearing
//! knowledge), [`signal`] (statistics and spectra, feature `signal`), [`fmi2`] (the C ABI; the
//! only place with `unsafe`).

pub mod fmi2;
pub mod model;
#[cfg(feature = "signal")]
pub mod signal;
pub mod solver;
