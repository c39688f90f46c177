//! The generic FMI 3.0 Co-Simulation glue: the only crate of the FMI 3.0 FMU with `unsafe`.
//!
//! A model implements the shared model trait ([`FmuModel`], the same one the FMI 2.0 glue
//! drives) and [`Fmi3Model`] (its FMI 3.0 variable table, generated from
//! modelDescription/variables.toml, and its array values); [`export_fmu!`] exports the 75 C
//! functions of fmi3Functions.h for it. The call chain of every function:
//!
//! ```text
//! host ──> fmi3DoStep (export/: #[no_mangle] extern "C", one line)
//!      ──> api::do_step::<M> (api/: panic guard, pointer checks, state-machine mask)
//!      ──> Instance::do_step (instance/: safe Rust; argument, time and stop-time checks)
//!      ──> M::do_step (the model)
//! ```
//!
//! A refused call returns fmi3Error, is logged as "fmi3Function: what, which variable, which
//! value", changes no value and puts the instance into Terminated (FMI 3.0 section 2.3), from
//! which fmi3SetFMUState or fmi3Reset recover it. A panic below the export is caught and handled
//! the same way. There is no global state: every instance owns all its data.
//!
//! Files: [`types`] (C types), [`machine`] (states and per-function masks), [`variable`] (the
//! FMI 3.0 variable table and its rules), [`model`] (the FMI 3.0 part of the model trait),
//! [`instance`] (what FMI 3.0 tells the shared instance, and what only it has), [`state`] (the
//! magic of its FMU states), [`api`] (the C-ABI functions, generic; `api/ffi.rs` holds what
//! touches host pointers and the host's logger), [`export`] (the macro). What both FMI versions share (the instance's
//! lifecycle, time keeping and value checks, [`Fault`], logging, FMU states and their bytes, the
//! panic guard) is in `fmu_core`.

pub mod api;
pub mod export;
pub mod instance;
pub mod machine;
pub mod model;
pub mod state;
pub mod types;
pub mod variable;

pub use fmu_core::{Experiment, Fault, FmuModel, ModelFault, StepFailure};
pub use model::Fmi3Model;
pub use variable::{Causality, Kind, ModelInfo, Variability, Variable};

/// With the cargo feature `panic-test`, fmi3SetFloat64 of this value and fmi3DoStep with its
/// absolute value as the step size panic on purpose (see [`fmu_core::PANIC_TEST_VALUE`]).
pub use fmu_core::PANIC_TEST_VALUE;
