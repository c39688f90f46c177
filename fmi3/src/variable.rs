//! The FMI 3.0 variable table a model's generated code provides, and the FMI 3.0 rules of which
//! variable may be set or read in which state. Type, finiteness and min/max are checked by the
//! shared [`TableRow`] methods.

use std::fmt;

pub use fmu_core::variable::number;
use fmu_core::{Fault, Refusal, TableRow};

use crate::machine::MachineState;
use crate::types::fmi3ValueReference;

/// FMI 3.0 type of a variable. The model's value interface is the shared one: Float64 through
/// its Real functions, Int32 and UInt64 through its Integer functions, Boolean through its Boolean
/// functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Float64,
    Int32,
    /// Structural parameters that size arrays (the standard asks for UInt64 there).
    UInt64,
    Boolean,
    /// A type no variable of this FMU has (Float32, Int8, String, ...), by its FMI name.
    Other(&'static str),
}

impl Kind {
    /// The FMI name of the type.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Float64 => "Float64",
            Kind::Int32 => "Int32",
            Kind::UInt64 => "UInt64",
            Kind::Boolean => "Boolean",
            Kind::Other(name) => name,
        }
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// FMI 3.0 causality (the ones this glue supports).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable, time: read from the glue's clock, never set.
    Independent,
    StructuralParameter,
    Parameter,
    CalculatedParameter,
    Input,
    Output,
}

impl fmt::Display for Causality {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Causality::Independent => "independent",
            Causality::StructuralParameter => "structuralParameter",
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        })
    }
}

/// FMI 3.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// One variable of modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// Name.
    pub name: &'static str,
    /// Value reference.
    pub value_reference: fmi3ValueReference,
    /// Type.
    pub kind: Kind,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Whether it has a start value (everything but calculated values and time).
    pub has_start: bool,
    /// Smallest allowed value (inclusive).
    pub min: Option<f64>,
    /// Largest allowed value (inclusive).
    pub max: Option<f64>,
    /// A one-dimensional array whose length is the value of this structural parameter; `None` for
    /// a scalar.
    pub dimension: Option<fmi3ValueReference>,
}

/// What the FMI 3.0 glue knows about a model's interface.
#[derive(Debug)]
pub struct ModelInfo {
    /// modelIdentifier.
    pub identifier: &'static str,
    /// instantiationToken, checked in fmi3InstantiateCoSimulation.
    pub instantiation_token: &'static str,
    /// Every variable, in modelDescription.xml order.
    pub variables: &'static [Variable],
}

impl ModelInfo {
    /// The variable with this value reference and type, or the fault to report.
    pub fn lookup(&self, vr: fmi3ValueReference, kind: Kind) -> Result<&'static Variable, Fault> {
        fmu_core::variable::lookup(self.variables, vr, kind)
    }
}

fmu_core::table_row!(Variable, Kind, Causality, dimension, Independent);

impl Variable {
    /// Whether fmi3Set{type} may change this variable in `state` (sections 2.3 and 4.2: structural
    /// parameters only in Configuration Mode; parameters and inputs in Instantiated and
    /// Initialization Mode; inputs and tunable parameters in Step Mode).
    pub fn check_settable(&'static self, state: MachineState) -> Result<(), Fault> {
        let refuse = |reason: &'static str| {
            Err(Fault::variable(
                self,
                Refusal::NotSettable {
                    state: state.name(),
                    reason,
                },
            ))
        };
        match (self.causality, state) {
            (Causality::Independent, _) => {
                refuse("it is the independent variable (time), advanced by fmi3DoStep")
            }
            (Causality::Output, _) => refuse("it is an output, computed by the FMU"),
            (Causality::CalculatedParameter, _) => {
                refuse("it is a calculated parameter, computed by the FMU")
            }
            (Causality::StructuralParameter, MachineState::ConfigurationMode) => Ok(()),
            (Causality::StructuralParameter, _) => refuse(
                "it is a structural parameter: call fmi3EnterConfigurationMode in Instantiated first",
            ),
            (_, MachineState::ConfigurationMode) => {
                refuse("only structural parameters can be set in Configuration Mode")
            }
            (_, MachineState::Instantiated | MachineState::InitializationMode) => Ok(()),
            (Causality::Input, MachineState::StepMode) => Ok(()),
            (Causality::Parameter, MachineState::StepMode)
                if self.variability == Variability::Tunable =>
            {
                Ok(())
            }
            (Causality::Parameter, _) => refuse(
                "it is a fixed parameter: set it before fmi3ExitInitializationMode",
            ),
            (Causality::Input, _) => refuse("inputs are not settable in this state"),
        }
    }

    /// Whether fmi3Get{type} may read this variable in `state`: in Instantiated only variables
    /// with a start value exist yet.
    pub fn check_gettable(&'static self, state: MachineState) -> Result<(), Fault> {
        if state == MachineState::Instantiated && self.is_calculated() {
            let before = "fmi3EnterInitializationMode";
            return Err(Fault::variable(self, Refusal::NotYetComputed { before }));
        }
        Ok(())
    }
}
