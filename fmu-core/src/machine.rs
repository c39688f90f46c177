//! What every version's state machine shares: states that are bits of a mask, and functions that
//! each carry the mask of the states they may be called in (as in Reference-FMUs). The version's
//! glue declares its states and its table of masks, which are the standard's; the checks and
//! the messages are here.

use std::fmt;

use crate::fault::Fault;

/// The lifecycle states of a version's state machine.
pub trait Lifecycle: Copy + Eq + fmt::Debug + fmt::Display + Send + 'static {
    /// Every state, in the standard's order.
    const ALL: &'static [Self];
    /// After instantiation and reset.
    const INSTANTIATED: Self;
    /// Between EnterInitializationMode and ExitInitializationMode.
    const INITIALIZATION_MODE: Self;
    /// After ExitInitializationMode: ready for DoStep.
    const STEP_MODE: Self;
    /// After Terminate.
    const TERMINATED: Self;
    /// What follows a step the model could not complete.
    const INCOMPLETE_STEP: IncompleteStep<Self>;
    /// After a call that returned an error.
    const AFTER_ERROR: Self;

    /// The name used in the standard and in log messages.
    fn name(self) -> &'static str;

    /// The bit of this state in a [`Function`] mask; also its code in serialized FMU states.
    fn bit(self) -> u16;

    /// Inverse of [`Lifecycle::bit`].
    fn from_bit(bit: u16) -> Option<Self> {
        Self::ALL.iter().copied().find(|s| s.bit() == bit)
    }
}

/// What a version's state machine does after a step the model could not complete (the step
/// returns Discard either way).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IncompleteStep<S> {
    /// A state of its own, which allows no further step (FMI 2.0's stepFailed).
    Enter(S),
    /// The instance stays in [`Lifecycle::STEP_MODE`] and asks to terminate (FMI 3.0's
    /// terminateSimulation); a further step is refused, naming the functions that may follow.
    AskToTerminate { recover: &'static str },
}

/// A C function of a version that takes an instance.
pub trait Function: Copy + 'static {
    /// The version's states.
    type State: Lifecycle;

    /// What a message says when the function is allowed in no state at all.
    const NEVER_ALLOWED: &'static str;

    /// The C function's name, for log messages.
    fn name(self) -> &'static str;

    /// The bits of the states this function may be called in.
    fn mask(self) -> u16;

    /// Whether this function may be called in `state`.
    fn allowed_in(self, state: Self::State) -> bool {
        self.mask() & state.bit() != 0
    }

    /// The states this function may be called in, for messages.
    fn allowed_states(self) -> String {
        let names: Vec<&str> = Self::State::ALL
            .iter()
            .filter(|s| self.allowed_in(**s))
            .map(|s| s.name())
            .collect();
        if names.is_empty() {
            Self::NEVER_ALLOWED.into()
        } else {
            names.join(", ")
        }
    }

    /// Refuses the call in `state` unless the state machine allows it there. Inlined (every
    /// call starts with it); the refusal is built out of line.
    #[inline]
    fn check(self, state: Self::State) -> Result<(), Fault> {
        if self.allowed_in(state) {
            Ok(())
        } else {
            Err(self.illegal_in(state))
        }
    }

    /// The refusal of this call in `state`.
    #[cold]
    #[inline(never)]
    fn illegal_in(self, state: Self::State) -> Fault {
        Fault::IllegalCall {
            state: state.name(),
            allowed: self.allowed_states(),
        }
    }
}
