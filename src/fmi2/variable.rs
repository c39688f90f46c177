//! The variable table a model's generated code provides (build.rs from
//! modelDescription/variables.toml), and the per-variable rules the glue enforces: type,
//! causality and variability against the instance's state, finiteness, min/max.

use std::fmt;

use super::error::Fault;
use super::machine::MachineState;
use super::types::fmi2ValueReference;

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    /// No variable of this glue's models is a String; fmi2Get/SetString refuse every reference.
    String,
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
            Kind::String => "String",
        })
    }
}

/// FMI 2.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
}

impl fmt::Display for Causality {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        })
    }
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl fmt::Display for Variability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        })
    }
}

/// The start value of modelDescription.xml (none for calculated values).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One ScalarVariable of modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// Name, exactly as in MODEL.md section 12.
    pub name: &'static str,
    /// Value reference.
    pub value_reference: fmi2ValueReference,
    /// Base type.
    pub kind: Kind,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Start value.
    pub start: Start,
    /// Smallest allowed value (inclusive), Real and Integer only.
    pub min: Option<f64>,
    /// Largest allowed value (inclusive), Real and Integer only.
    pub max: Option<f64>,
    /// SI unit (Real only).
    pub unit: Option<&'static str>,
    /// Description.
    pub description: &'static str,
}

/// The DefaultExperiment of modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// s
    pub start_time: f64,
    /// s
    pub stop_time: f64,
    /// relative
    pub tolerance: f64,
    /// s
    pub step_size: f64,
}

/// What the glue knows about a model's interface.
#[derive(Debug)]
pub struct ModelInfo {
    /// modelIdentifier.
    pub identifier: &'static str,
    /// GUID, checked in fmi2Instantiate.
    pub guid: &'static str,
    /// Every variable, in modelDescription.xml order.
    pub variables: &'static [Variable],
    /// DefaultExperiment.
    pub default_experiment: DefaultExperiment,
}

impl ModelInfo {
    /// The variable with this value reference and type, or the fault to report.
    pub fn lookup(&self, vr: fmi2ValueReference, kind: Kind) -> Result<&'static Variable, Fault> {
        let variables: &'static [Variable] = self.variables;
        match variables.iter().find(|v| v.value_reference == vr) {
            None => Err(Fault::UnknownValueReference { vr, kind }),
            Some(v) if v.kind != kind => Err(Fault::WrongType {
                variable: v,
                requested: kind,
            }),
            Some(v) => Ok(v),
        }
    }
}

impl Variable {
    /// Whether fmi2Set* may change this variable in `state` (FMI 2.0 section 4.2.4, table of
    /// allowed calls per variable); the fault says why not.
    pub fn check_settable(&'static self, state: MachineState) -> Result<(), Fault> {
        let refuse = |reason: &str| {
            Err(Fault::NotSettable {
                variable: self,
                state,
                reason: reason.to_string(),
            })
        };
        match self.causality {
            Causality::Output => refuse("it is an output, computed by the FMU"),
            Causality::CalculatedParameter => {
                refuse("it is a calculated parameter, computed by the FMU")
            }
            Causality::Input => Ok(()),
            Causality::Parameter => match (state, self.variability) {
                (MachineState::Instantiated | MachineState::InitializationMode, _) => Ok(()),
                (_, Variability::Tunable) => Ok(()),
                _ => refuse("it is a fixed parameter: set it before fmi2ExitInitializationMode"),
            },
        }
    }

    /// Finiteness and min/max of a Real value.
    pub fn check_real(&'static self, value: f64) -> Result<(), Fault> {
        if !value.is_finite() {
            return Err(Fault::NotFinite {
                variable: self,
                value,
            });
        }
        self.check_range(value)
    }

    /// min/max of an Integer value.
    pub fn check_integer(&'static self, value: i32) -> Result<(), Fault> {
        self.check_range(f64::from(value))
    }

    fn check_range(&'static self, value: f64) -> Result<(), Fault> {
        let below = self.min.is_some_and(|lo| value < lo);
        let above = self.max.is_some_and(|hi| value > hi);
        if below || above {
            let limit = match (self.min, self.max) {
                (Some(lo), Some(hi)) => format!("[{}, {}]", number(lo), number(hi)),
                (Some(lo), None) => format!("[{}, +inf)", number(lo)),
                (None, Some(hi)) => format!("(-inf, {}]", number(hi)),
                (None, None) => unreachable!("no limit was exceeded"),
            };
            return Err(Fault::OutOfRange {
                variable: self,
                value: number(value),
                limit,
            });
        }
        Ok(())
    }

    /// `name (vr N)` for messages.
    pub fn label(&self) -> String {
        format!("{} (vr {})", self.name, self.value_reference)
    }
}

/// A number for messages: integers plainly ("10"), others in their shortest exact form
/// ("1e-300", "0.0001778").
pub fn number(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{x}")
    } else {
        format!("{x:?}")
    }
}
