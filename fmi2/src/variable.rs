//! The variable table (from `fmu_core`) and the FMI 2.0 rule of which variable fmi2Set* may
//! change in which state of the state machine.

pub use fmu_core::variable::*;

use fmu_core::{Fault, Refusal};

use crate::machine::MachineState;

/// Whether fmi2Set* may change `variable` in `state` (FMI 2.0 section 4.2.4, table of allowed
/// calls per variable); the fault says why not.
pub fn check_settable(variable: &'static Variable, state: MachineState) -> Result<(), Fault> {
    let refuse = |reason: &'static str| {
        Err(Fault::variable(
            variable,
            Refusal::NotSettable {
                state: state.name(),
                reason,
            },
        ))
    };
    match variable.causality {
        Causality::Output => refuse("it is an output, computed by the FMU"),
        Causality::CalculatedParameter => {
            refuse("it is a calculated parameter, computed by the FMU")
        }
        Causality::Input => Ok(()),
        Causality::Parameter => match (state, variable.variability) {
            (MachineState::Instantiated | MachineState::InitializationMode, _) => Ok(()),
            (_, Variability::Tunable) => Ok(()),
            _ => refuse("it is a fixed parameter: set it before fmi2ExitInitializationMode"),
        },
    }
}
