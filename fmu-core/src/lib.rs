//! What the FMI glues of every version share, with no FMI version's names in it: the trait a
//! model implements ([`FmuModel`]), the variable table its generated code provides ([`ModelInfo`])
//! and the view of any version's table the checks use ([`TableRow`]), one instance generic over
//! the version ([`instance`]: lifecycle, time keeping, value getters and setters), FMU states in
//! memory and as bytes ([`saved`], framed by [`state_format`]), the state-machine checks
//! ([`machine`]), the typed faults and the status they map to ([`Fault`], [`Status`]), logging
//! ([`logging`]) in the log categories every FMU declares ([`categories`]), the checks of host
//! pointers ([`host`]) and, in the one module with `unsafe` ([`ffi`]), what a host passes turned
//! into references, the panic guard ([`mod@panic`]) and the tolerance on a communication point
//! ([`time`]).
//!
//! A version's glue (the `fmi2` and `fmi3` crates) adds what its standard makes its own: the C
//! types, the states and per-function masks, a [`instance::Version`] naming them, the call of
//! the host's logger callback, and the exported functions; it maps [`Status`] to its own status
//! type in one place.

// Denied everywhere but in `ffi`, the one module that turns host pointers into references.
#![deny(unsafe_code)]

pub mod categories;
pub mod checked;
pub mod fault;
#[allow(unsafe_code)]
pub mod ffi;
pub mod host;
pub mod instance;
pub mod logging;
pub mod machine;
pub mod model;
pub mod panic;
pub mod saved;
pub mod state_format;
pub mod time;
pub mod variable;

pub use fault::{Fault, Refusal, Status};
pub use model::{Experiment, FmuModel, ModelFault, StepFailure};
pub use variable::{
    Causality, DefaultExperiment, Described, Kind, ModelInfo, Start, TableRow, ValueReference,
    Variability, Variable,
};

/// With the cargo feature `panic-test` (enabled by the glues' feature of that name), a Set of
/// this value (to any floating-point variable) and a DoStep with its absolute value as the step
/// size panic on purpose, so tests can show that the panic guard turns a panic into an error
/// status with the panic's text in the log. Without the feature it is an ordinary (tiny) number.
pub const PANIC_TEST_VALUE: f64 = -1.234_567_89e-300;
