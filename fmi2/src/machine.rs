//! The FMI 2.0 Co-Simulation state machine (standard section 4.2.4): the states an instance can
//! be in and, per function, the mask of states it may be called in (as in Reference-FMUs
//! src/fmi2Functions.c). fmi2DoStep is synchronous here, so stepInProgress and stepCanceled never
//! occur; "startAndEnd" is the absence of an instance.

use std::fmt;

use fmu_core::machine::{Function, IncompleteStep, Lifecycle};

/// The state of one instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u16)]
pub enum MachineState {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 1 << 1,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 1 << 2,
    /// slaveInitialized: ready for fmi2DoStep.
    StepComplete = 1 << 3,
    /// fmi2DoStep returned fmi2Discard (fmi2Terminated is then true).
    StepFailed = 1 << 5,
    /// After fmi2Terminate.
    Terminated = 1 << 7,
    /// A function returned fmi2Error: only fmi2Get*, fmi2SetFMUstate, fmi2Reset and
    /// fmi2FreeInstance (and the functions that only read a saved or serialized state) remain.
    Error = 1 << 8,
}

impl MachineState {
    /// The name used in the standard and in log messages.
    pub fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "instantiated",
            MachineState::InitializationMode => "initializationMode",
            MachineState::StepComplete => "stepComplete",
            MachineState::StepFailed => "stepFailed",
            MachineState::Terminated => "terminated",
            MachineState::Error => "error",
        }
    }
}

impl Lifecycle for MachineState {
    const ALL: &'static [MachineState] = &[
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::StepFailed,
        MachineState::Terminated,
        MachineState::Error,
    ];
    const INSTANTIATED: MachineState = MachineState::Instantiated;
    const INITIALIZATION_MODE: MachineState = MachineState::InitializationMode;
    const STEP_MODE: MachineState = MachineState::StepComplete;
    const TERMINATED: MachineState = MachineState::Terminated;
    // fmi2Terminated is then true, and stepFailed allows no further fmi2DoStep.
    const INCOMPLETE_STEP: IncompleteStep<MachineState> =
        IncompleteStep::Enter(MachineState::StepFailed);
    const AFTER_ERROR: MachineState = MachineState::Error;

    fn name(self) -> &'static str {
        MachineState::name(self)
    }

    fn bit(self) -> u16 {
        self as u16
    }
}

impl fmt::Display for MachineState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

const INSTANTIATED: u16 = MachineState::Instantiated as u16;
const INIT: u16 = MachineState::InitializationMode as u16;
const STEP_COMPLETE: u16 = MachineState::StepComplete as u16;
const STEP_FAILED: u16 = MachineState::StepFailed as u16;
const TERMINATED: u16 = MachineState::Terminated as u16;
const ERROR: u16 = MachineState::Error as u16;
const ANY: u16 = INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;

/// Every FMI function that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function for Call {
    type State = MachineState;

    const NEVER_ALLOWED: &'static str = "none (no asynchronous step can be in progress)";

    fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    fn mask(self) -> u16 {
        match self {
            Call::SetDebugLogging | Call::FreeInstance | Call::Reset => ANY,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => STEP_COMPLETE | STEP_FAILED,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => {
                INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR
            }
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => {
                INSTANTIATED | INIT | STEP_COMPLETE
            }
            // A state saved in the error state would only save the error.
            Call::GetFMUstate => ANY & !ERROR,
            // The way back from an error: restore a state saved before it.
            Call::SetFMUstate | Call::FreeFMUstate => ANY,
            Call::SerializedFMUstateSize | Call::SerializeFMUstate | Call::DeSerializeFMUstate => {
                ANY
            }
            Call::GetDirectionalDerivative => {
                INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR
            }
            Call::SetRealInputDerivatives => INSTANTIATED | INIT | STEP_COMPLETE,
            Call::GetRealOutputDerivatives => STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR,
            Call::DoStep => STEP_COMPLETE,
            // Only meaningful while an asynchronous step is in progress, which never happens here.
            Call::CancelStep => 0,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => STEP_COMPLETE | STEP_FAILED | TERMINATED,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovery_calls_are_allowed_in_the_error_state_and_stepping_is_not() {
        for call in [
            Call::Reset,
            Call::SetFMUstate,
            Call::FreeInstance,
            Call::GetReal,
        ] {
            assert!(call.allowed_in(MachineState::Error), "{}", call.name());
        }
        for call in [
            Call::DoStep,
            Call::SetReal,
            Call::Terminate,
            Call::GetFMUstate,
        ] {
            assert!(!call.allowed_in(MachineState::Error), "{}", call.name());
        }
    }

    #[test]
    fn fixed_sequence_of_the_standard() {
        assert!(Call::SetupExperiment.allowed_in(MachineState::Instantiated));
        assert!(!Call::SetupExperiment.allowed_in(MachineState::InitializationMode));
        assert!(!Call::GetReal.allowed_in(MachineState::Instantiated));
        assert!(Call::DoStep.allowed_in(MachineState::StepComplete));
        assert!(!Call::DoStep.allowed_in(MachineState::StepFailed));
        assert!(Call::Terminate.allowed_in(MachineState::StepFailed));
        assert!(!Call::SetReal.allowed_in(MachineState::Terminated));
        assert_eq!(
            Call::CancelStep.allowed_states(),
            "none (no asynchronous step can be in progress)"
        );
        for s in MachineState::ALL.iter().copied() {
            assert_eq!(MachineState::from_bit(s.bit()), Some(s));
        }
    }
}
