//! The FMI 3.0 Co-Simulation state machine (standard sections 2.3 and 4.2) as far as this FMU
//! can reach it: the states and, per function, the mask of states it may be called in.
//!
//! The FMU declares `hasEventMode = false`, `providesIntermediateUpdate = false` and no tunable
//! structural parameter, so Event Mode, Intermediate Update Mode and Reconfiguration Mode are never
//! entered; a function that belongs only to them (fmi3EnterStepMode, fmi3UpdateDiscreteStates,
//! ...) has an empty mask. Per section 2.3, a function that returns fmi3Error in the super state
//! "FMU State Setable" puts the instance into Terminated; fmi3SetFMUState or fmi3Reset bring it back.

use std::fmt;

use fmu_core::machine::{Function, IncompleteStep, Lifecycle};

/// The state of one instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u16)]
pub enum MachineState {
    /// After fmi3InstantiateCoSimulation, fmi3ExitConfigurationMode or fmi3Reset.
    Instantiated = 1 << 0,
    /// Between fmi3EnterConfigurationMode and fmi3ExitConfigurationMode: structural parameters.
    ConfigurationMode = 1 << 1,
    /// Between fmi3EnterInitializationMode and fmi3ExitInitializationMode.
    InitializationMode = 1 << 2,
    /// Ready for fmi3DoStep.
    StepMode = 1 << 3,
    /// After fmi3Terminate, or after a call that returned fmi3Error.
    Terminated = 1 << 4,
}

impl MachineState {
    /// The name used in the standard and in log messages.
    pub fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "Instantiated",
            MachineState::ConfigurationMode => "Configuration Mode",
            MachineState::InitializationMode => "Initialization Mode",
            MachineState::StepMode => "Step Mode",
            MachineState::Terminated => "Terminated",
        }
    }
}

impl Lifecycle for MachineState {
    const ALL: &'static [MachineState] = &[
        MachineState::Instantiated,
        MachineState::ConfigurationMode,
        MachineState::InitializationMode,
        MachineState::StepMode,
        MachineState::Terminated,
    ];
    const INSTANTIATED: MachineState = MachineState::Instantiated;
    const INITIALIZATION_MODE: MachineState = MachineState::InitializationMode;
    // eventModeUsed is always false here, so Step Mode follows initialization.
    const STEP_MODE: MachineState = MachineState::StepMode;
    const TERMINATED: MachineState = MachineState::Terminated;
    const INCOMPLETE_STEP: IncompleteStep<MachineState> = IncompleteStep::AskToTerminate {
        recover: "fmi3Terminate, fmi3SetFMUState or fmi3Reset",
    };
    // Section 2.3: an error in the super state "FMU State Setable" leads to Terminated.
    const AFTER_ERROR: MachineState = MachineState::Terminated;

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
const CONFIGURATION: u16 = MachineState::ConfigurationMode as u16;
const INIT: u16 = MachineState::InitializationMode as u16;
const STEP: u16 = MachineState::StepMode as u16;
const TERMINATED: u16 = MachineState::Terminated as u16;
/// The super state "FMU State Setable": every state an instance can be in.
const ANY: u16 = INSTANTIATED | CONFIGURATION | INIT | STEP | TERMINATED;

/// Every FMI 3.0 function that takes an instance. The value functions carry their type's name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    /// fmi3Get{type}, the type's FMI name.
    Get(&'static str),
    /// fmi3Set{type}.
    Set(&'static str),
    GetClock,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    /// The clock interval and shift functions (fmi3GetIntervalDecimal, ...), by name.
    ClockTiming(&'static str),
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    /// A Model Exchange function, by name (this FMU is Co-Simulation only).
    ModelExchange(&'static str),
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
}

/// The function's name for log messages, for the calls whose name is not carried along.
macro_rules! names {
    ($self:ident; $($variant:ident => $name:literal),* $(,)?) => {
        match $self {
            Call::Get(t) => return format_name("fmi3Get", t),
            Call::Set(t) => return format_name("fmi3Set", t),
            Call::ClockTiming(n) | Call::ModelExchange(n) => n,
            $(Call::$variant => $name,)*
        }
    };
}

fn format_name(prefix: &'static str, type_name: &'static str) -> &'static str {
    // The type names are a closed set; each pair is spelled out once, so no allocation is needed.
    const NAMES: [(&str, &str, &str); 26] = [
        ("fmi3Get", "Float32", "fmi3GetFloat32"),
        ("fmi3Get", "Float64", "fmi3GetFloat64"),
        ("fmi3Get", "Int8", "fmi3GetInt8"),
        ("fmi3Get", "UInt8", "fmi3GetUInt8"),
        ("fmi3Get", "Int16", "fmi3GetInt16"),
        ("fmi3Get", "UInt16", "fmi3GetUInt16"),
        ("fmi3Get", "Int32", "fmi3GetInt32"),
        ("fmi3Get", "UInt32", "fmi3GetUInt32"),
        ("fmi3Get", "Int64", "fmi3GetInt64"),
        ("fmi3Get", "UInt64", "fmi3GetUInt64"),
        ("fmi3Get", "Boolean", "fmi3GetBoolean"),
        ("fmi3Get", "String", "fmi3GetString"),
        ("fmi3Get", "Binary", "fmi3GetBinary"),
        ("fmi3Set", "Float32", "fmi3SetFloat32"),
        ("fmi3Set", "Float64", "fmi3SetFloat64"),
        ("fmi3Set", "Int8", "fmi3SetInt8"),
        ("fmi3Set", "UInt8", "fmi3SetUInt8"),
        ("fmi3Set", "Int16", "fmi3SetInt16"),
        ("fmi3Set", "UInt16", "fmi3SetUInt16"),
        ("fmi3Set", "Int32", "fmi3SetInt32"),
        ("fmi3Set", "UInt32", "fmi3SetUInt32"),
        ("fmi3Set", "Int64", "fmi3SetInt64"),
        ("fmi3Set", "UInt64", "fmi3SetUInt64"),
        ("fmi3Set", "Boolean", "fmi3SetBoolean"),
        ("fmi3Set", "String", "fmi3SetString"),
        ("fmi3Set", "Binary", "fmi3SetBinary"),
    ];
    NAMES
        .iter()
        .find(|(p, t, _)| *p == prefix && *t == type_name)
        .map_or("fmi3Get/Set (unknown type)", |(_, _, n)| n)
}

impl Function for Call {
    type State = MachineState;

    const NEVER_ALLOWED: &'static str = "none: this FMU is Co-Simulation only, without Event Mode (hasEventMode = false), clocks or intermediate update";

    fn name(self) -> &'static str {
        names!(self;
            SetDebugLogging => "fmi3SetDebugLogging",
            FreeInstance => "fmi3FreeInstance",
            EnterInitializationMode => "fmi3EnterInitializationMode",
            ExitInitializationMode => "fmi3ExitInitializationMode",
            EnterEventMode => "fmi3EnterEventMode",
            Terminate => "fmi3Terminate",
            Reset => "fmi3Reset",
            GetClock => "fmi3GetClock",
            SetClock => "fmi3SetClock",
            GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            GetVariableDependencies => "fmi3GetVariableDependencies",
            GetFMUState => "fmi3GetFMUState",
            SetFMUState => "fmi3SetFMUState",
            FreeFMUState => "fmi3FreeFMUState",
            SerializedFMUStateSize => "fmi3SerializedFMUStateSize",
            SerializeFMUState => "fmi3SerializeFMUState",
            DeserializeFMUState => "fmi3DeserializeFMUState",
            GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            GetAdjointDerivative => "fmi3GetAdjointDerivative",
            EnterConfigurationMode => "fmi3EnterConfigurationMode",
            ExitConfigurationMode => "fmi3ExitConfigurationMode",
            EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            EnterStepMode => "fmi3EnterStepMode",
            GetOutputDerivatives => "fmi3GetOutputDerivatives",
            DoStep => "fmi3DoStep",
            ActivateModelPartition => "fmi3ActivateModelPartition",
        )
    }

    /// The standard's "Allowed Function Calls" of each state, restricted to the states this FMU
    /// can be in.
    fn mask(self) -> u16 {
        match self {
            // Super state FMU State Setable.
            Call::SetDebugLogging | Call::FreeInstance | Call::Reset => ANY,
            Call::GetFMUState
            | Call::SetFMUState
            | Call::FreeFMUState
            | Call::SerializedFMUStateSize
            | Call::SerializeFMUState
            | Call::DeserializeFMUState => ANY,
            Call::EnterConfigurationMode => INSTANTIATED,
            Call::ExitConfigurationMode => CONFIGURATION,
            Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => STEP,
            // Instantiated: start values; the other states: current values.
            Call::Get(_) => INSTANTIATED | INIT | STEP | TERMINATED,
            // Which variable may be set in which state is checked per variable.
            Call::Set(_) => INSTANTIATED | CONFIGURATION | INIT | STEP,
            Call::DoStep => STEP,
            // Dependencies are not provided (providesPerElementDependencies = false) and the
            // functions refuse with that reason in every state.
            Call::GetNumberOfVariableDependencies | Call::GetVariableDependencies => ANY,
            // Derivatives are not provided; the functions refuse with the capability flag named.
            Call::GetDirectionalDerivative
            | Call::GetAdjointDerivative
            | Call::GetOutputDerivatives => ANY,
            // Event Mode, clocks, Model Exchange and Scheduled Execution do not exist here.
            Call::EnterEventMode
            | Call::EnterStepMode
            | Call::GetClock
            | Call::SetClock
            | Call::ClockTiming(_)
            | Call::EvaluateDiscreteStates
            | Call::UpdateDiscreteStates
            | Call::ModelExchange(_)
            | Call::ActivateModelPartition => 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_sequence_is_allowed_and_nothing_around_it() {
        assert!(Call::EnterConfigurationMode.allowed_in(MachineState::Instantiated));
        assert!(!Call::EnterConfigurationMode.allowed_in(MachineState::StepMode));
        assert!(Call::ExitConfigurationMode.allowed_in(MachineState::ConfigurationMode));
        assert!(Call::EnterInitializationMode.allowed_in(MachineState::Instantiated));
        assert!(!Call::EnterInitializationMode.allowed_in(MachineState::ConfigurationMode));
        assert!(!Call::Get("Float64").allowed_in(MachineState::ConfigurationMode));
        assert!(Call::DoStep.allowed_in(MachineState::StepMode));
        assert!(!Call::DoStep.allowed_in(MachineState::Terminated));
        assert!(!Call::Terminate.allowed_in(MachineState::Terminated));
        assert!(!Call::Set("Float64").allowed_in(MachineState::Terminated));
        for s in MachineState::ALL.iter().copied() {
            assert!(Call::SetFMUState.allowed_in(s) && Call::Reset.allowed_in(s));
            assert!(!Call::EnterStepMode.allowed_in(s));
            assert_eq!(MachineState::from_bit(s.bit()), Some(s));
        }
    }

    #[test]
    fn names_are_the_c_names() {
        assert_eq!(Call::Get("Float64").name(), "fmi3GetFloat64");
        assert_eq!(Call::Set("UInt64").name(), "fmi3SetUInt64");
        assert_eq!(Call::DoStep.name(), "fmi3DoStep");
        assert_eq!(Call::ModelExchange("fmi3SetTime").name(), "fmi3SetTime");
    }
}
