//! The FMI 2.0 instance: the shared [`fmu_core::instance::Instance`] told what FMI 2.0 names
//! and requires ([`Fmi2`]). The C layer ([`crate::api`]) turns pointers into slices, guards
//! against panics and maps a [`Fault`] to fmi2Error plus the error state.

pub use fmu_core::time::{communication_tolerance, StepGrid};
use fmu_core::Fault;

use crate::api::HostLogger;
use crate::machine::{Call, MachineState};
use crate::variable::{check_settable, Variable};

/// FMI 2.0 Co-Simulation as the shared instance and FMU states see it.
#[derive(Clone, Copy, Debug)]
pub enum Fmi2 {}

/// One instance: what the host's fmi2Component points to.
pub type Instance<M> = fmu_core::instance::Instance<Fmi2, M>;

/// Everything an FMU state saves: the lifecycle state, the model and the time keeping.
pub type Core<M> = fmu_core::instance::Core<M, MachineState>;

/// Tag at the start of every instance, to refuse a pointer that is not one (best effort: a
/// dangling pointer cannot be detected).
pub const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"FMI2INST");

impl fmu_core::instance::Version for Fmi2 {
    type Call = Call;
    type Sink = HostLogger;
    type Row = Variable;

    const INSTANCE_TAG: u64 = INSTANCE_MAGIC;
    const AFTER_ERROR_NOTE: &'static str = "";
    // fmi2Get* and fmi2Set* take one value per value reference.
    const N_VALUES: &'static str = "nvr";
    const SETUP_EXPERIMENT: Call = Call::SetupExperiment;
    const VALUES: &'static str = "value";

    const STATE_ARGUMENTS: [&'static str; 2] = ["FMUstate", "*FMUstate"];
    const STATE_TAG: u64 = crate::state::STATE_MAGIC;
    const STATE_MAGIC: [u8; 8] = crate::state::MAGIC;
    const IDENTITY: &'static str = "GUID";
    // fmi2GetFMUstate is refused in the error state: a state saved there would only save the error.
    const NEVER_SAVED: Option<MachineState> = Some(MachineState::Error);

    fn check_settable(variable: &'static Variable, state: MachineState) -> Result<(), Fault> {
        check_settable(variable, state)
    }

    fn check_gettable(_: &'static Variable, _: MachineState) -> Result<(), Fault> {
        // The state machine already refuses fmi2Get* before initialization.
        Ok(())
    }
}
