//! The FMI 3.0 instance: the shared [`fmu_core::instance::Instance`] told what FMI 3.0 names and
//! requires ([`Fmi3`]), and what only FMI 3.0 has ([`Fmi3Instance`]: Configuration Mode,
//! fmi3DoStep's report, arrays and the independent variable in fmi3GetFloat64). The C layer ([`crate::api`]) turns pointers into
//! slices, guards against panics and maps a [`Fault`] to fmi3Error plus the Terminated state.

use fmu_core::{Fault, Status};

use crate::api::HostLogger;
use crate::machine::{Call, MachineState};
use crate::model::Fmi3Model;
use crate::variable::{Causality, Variable};

mod values;

pub use values::*;

#[cfg(test)]
mod tests;

/// FMI 3.0 Co-Simulation as the shared instance and FMU states see it.
#[derive(Clone, Copy, Debug)]
pub enum Fmi3 {}

/// One instance: what the host's fmi3Instance points to.
pub type Instance<M> = fmu_core::instance::Instance<Fmi3, M>;

/// Everything an FMU state saves: the lifecycle state, the model and the time keeping.
pub type Core<M> = fmu_core::instance::Core<M, MachineState>;

/// Tag at the start of every instance, to refuse a pointer that is not one (best effort: a
/// dangling pointer cannot be detected).
pub const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"FMI3INST");

impl fmu_core::instance::Version for Fmi3 {
    type Call = Call;
    type Sink = HostLogger;
    type Row = Variable;

    const INSTANCE_TAG: u64 = INSTANCE_MAGIC;
    const AFTER_ERROR_NOTE: &'static str =
        " (the instance is now in state Terminated; fmi3SetFMUState or fmi3Reset recover it)";
    const N_VALUES: &'static str = "nValues";
    const SETUP_EXPERIMENT: Call = Call::EnterInitializationMode;
    const VALUES: &'static str = "values";

    const STATE_ARGUMENTS: [&'static str; 2] = ["FMUState", "*FMUState"];
    const STATE_TAG: u64 = crate::state::STATE_MAGIC;
    const STATE_MAGIC: [u8; 8] = crate::state::MAGIC;
    const IDENTITY: &'static str = "instantiationToken";
    const NEVER_SAVED: Option<MachineState> = None;

    fn check_settable(variable: &'static Variable, state: MachineState) -> Result<(), Fault> {
        variable.check_settable(state)
    }

    fn check_gettable(variable: &'static Variable, state: MachineState) -> Result<(), Fault> {
        variable.check_gettable(state)
    }
}

/// What fmi3DoStep reports besides its status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// The status returned.
    pub status: Status,
    /// terminateSimulation.
    pub terminate: bool,
    /// lastSuccessfulTime \[s\].
    pub last_successful_time: f64,
}

/// What an FMI 3.0 instance adds to the shared lifecycle.
pub trait Fmi3Instance {
    /// fmi3EnterConfigurationMode.
    fn enter_configuration_mode(&mut self) -> Result<Status, Fault>;
    /// fmi3ExitConfigurationMode: array sizes follow the structural parameters from now on.
    fn exit_configuration_mode(&mut self) -> Result<Status, Fault>;
    /// fmi3DoStep: the shared step, and what it reports (never an event nor an early return).
    fn step(&mut self, current: f64, step: f64) -> Result<StepReport, Fault>;
    /// fmi3GetFloat64: arrays write all their elements, in order; the independent variable is
    /// the instance's time.
    fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<Status, Fault>;
}

impl<M: Fmi3Model> Fmi3Instance for Instance<M> {
    fn enter_configuration_mode(&mut self) -> Result<Status, Fault> {
        let variables = M::info3().variables;
        if !variables
            .iter()
            .any(|v| v.causality == Causality::StructuralParameter)
        {
            return Err(Fault::Unsupported(
                "Configuration Mode: this FMU has no structural parameters",
            ));
        }
        self.core.state = MachineState::ConfigurationMode;
        Ok(Status::Ok)
    }

    fn exit_configuration_mode(&mut self) -> Result<Status, Fault> {
        self.core.state = MachineState::Instantiated;
        self.core.dirty = true;
        Ok(Status::Ok)
    }

    fn step(&mut self, current: f64, step: f64) -> Result<StepReport, Fault> {
        let status = self.do_step(Call::DoStep, current, step)?;
        Ok(StepReport {
            status,
            terminate: self.core.terminated,
            last_successful_time: self.core.last_successful_time,
        })
    }

    fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<Status, Fault> {
        values::get_float64(self, vrs, values)
    }
}
