//! Why a call failed: one typed enum inside the glue, mapped to a [`Status`] in one place
//! ([`Fault::status`]) and from there to the FMI version's status type by its glue. Every message
//! names what was wrong and the value given; the logger adds the function's name in front.

use thiserror::Error;

use crate::model::ModelFault;
use crate::variable::{Described, ValueReference};

/// The outcome of a call, independent of the FMI version (FMI 2.0 and 3.0 both have these five;
/// fmi2Pending is never returned by a synchronous step).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// A refused call. Each one returns an error status (the instance then enters the error state)
/// and leaves the instance's values as they were. Lifecycle states are named by the version's
/// state machine (`state`: its name in the standard).
#[derive(Debug, Error)]
pub enum Fault {
    #[error("illegal call sequence: the instance is in state {state}; allowed in: {allowed}")]
    IllegalCall {
        state: &'static str,
        allowed: String,
    },
    #[error("argument {argument} must not be NULL")]
    NullArgument { argument: &'static str },
    #[error("argument {argument} = {value}: {reason}")]
    InvalidArgument {
        argument: &'static str,
        value: String,
        reason: String,
    },
    #[error("unknown value reference {vr}: no {kind} variable has it")]
    UnknownValueReference { vr: ValueReference, kind: String },
    /// A refusal because of what a variable is, or of the value given for it; the message starts
    /// with the variable.
    #[error("{} {refusal}", variable.label())]
    Variable {
        variable: &'static dyn Described,
        refusal: Refusal,
    },
    /// The count of values (`argument`) does not match what the value references need.
    #[error("{argument} = {given}, but the {n_vr} value references need {needed} values (arrays count all their elements)")]
    ValueCount {
        argument: &'static str,
        given: usize,
        n_vr: usize,
        needed: usize,
    },
    #[error("{0}")]
    Model(#[from] ModelFault),
    #[error("currentCommunicationPoint = {given} does not match the instance's time {expected} (difference {difference:e} s > tolerance {tolerance:e} s)")]
    CommunicationPoint {
        given: f64,
        expected: f64,
        difference: f64,
        tolerance: f64,
    },
    #[error("a step from {from} s by {step} s ends at {end} s, past the stop time {stop} s given to {setup}")]
    PastStopTime {
        /// The function that set the stop time (fmi2SetupExperiment, ...).
        setup: &'static str,
        from: f64,
        step: f64,
        end: f64,
        stop: f64,
    },
    /// A step after the model could not complete one: the FMU asked the host to terminate;
    /// `recover` names the functions that may follow.
    #[error("the FMU asked to terminate at t = {time} s (terminateSimulation after an incomplete step): call {recover}")]
    TerminateRequested { time: f64, recover: &'static str },
    #[error("not supported: {0}")]
    Unsupported(&'static str),
    #[error("FMU state refused: {0}")]
    BadState(String),
    #[error("internal error (panic): {0}")]
    Panic(String),
}

/// What is wrong with a variable or with the value given for it ([`Fault::Variable`]).
#[derive(Debug, Error)]
pub enum Refusal {
    #[error("is a {actual}, not a {requested}")]
    WrongType { actual: String, requested: String },
    #[error("cannot be set in state {state}: {reason}")]
    NotSettable {
        state: &'static str,
        reason: &'static str,
    },
    /// A calculated variable without a start value, read before the version's function that
    /// computes it (`before`).
    #[error("has no value before {before} (it is calculated, without a start value)")]
    NotYetComputed { before: &'static str },
    #[error("= {value:?} is not a finite number")]
    NotFinite { value: f64 },
    #[error("= {value} is outside its range {limit}")]
    OutOfRange { value: String, limit: String },
}

impl Fault {
    /// Convenience for [`Fault::Variable`].
    pub fn variable(variable: &'static dyn Described, refusal: Refusal) -> Fault {
        Fault::Variable { variable, refusal }
    }

    /// The status this fault returns to the host.
    pub fn status(&self) -> Status {
        Status::Error
    }

    /// Convenience for [`Fault::InvalidArgument`].
    pub fn invalid(argument: &'static str, value: impl ToString, reason: impl ToString) -> Fault {
        Fault::InvalidArgument {
            argument,
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }
}
