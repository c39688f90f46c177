//! The variable table a model's generated code provides (the `codegen` crate, from
//! modelDescription/variables.toml), and the per-variable rules every glue enforces: type,
//! finiteness, min/max. Which variable may be set in which lifecycle state is the version's state
//! machine's business (the `fmi2` crate's `variable` module).

use std::fmt;

use serde::Deserialize;

use crate::fault::{Fault, Refusal};

/// Value reference of a variable (modelDescription.xml `valueReference`; an unsigned 32-bit
/// integer in FMI 2.0 and 3.0 alike).
pub type ValueReference = u32;

/// FMI base type of a variable (variables.toml `type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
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

/// Causality (variables.toml and modelDescription.xml spelling: `calculatedParameter`, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "camelCase")]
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

/// Variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "camelCase")]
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
    /// Name, as in modelDescription.xml.
    pub name: &'static str,
    /// Value reference.
    pub value_reference: ValueReference,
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
    pub fn lookup(&self, vr: ValueReference, kind: Kind) -> Result<&'static Variable, Fault> {
        lookup(self.variables, vr, kind)
    }
}

/// One row of an FMI version's variable table, as the checks and messages every version shares
/// see it: FMI 2.0's [`Variable`] here, FMI 3.0's in the `fmi3` crate.
pub trait TableRow: fmt::Debug + Sync + 'static {
    /// The version's variable types.
    type Kind: Copy + PartialEq + fmt::Display;

    /// Name, as in modelDescription.xml.
    fn name(&self) -> &'static str;
    /// Value reference.
    fn value_reference(&self) -> ValueReference;
    /// Type.
    fn kind(&self) -> Self::Kind;
    /// Smallest and largest allowed value (inclusive), where declared.
    fn limits(&self) -> (Option<f64>, Option<f64>);
    /// Whether the model computes its value (outputs, calculated parameters): it is read after
    /// [`crate::FmuModel::calculate_values`].
    fn is_calculated(&self) -> bool;
    /// For an array, the value reference of the structural parameter that holds its length.
    fn dimension(&self) -> Option<ValueReference> {
        None
    }
    /// Whether it is the independent variable (FMI 3.0's time), whose value is the instance's
    /// clock, not the model's.
    fn is_independent(&self) -> bool {
        false
    }

    /// Finiteness and min/max of a floating-point value. Inlined (every value set passes here):
    /// one test accepts a value, the refusals are told apart and built out of line.
    #[inline]
    fn check_float(&'static self, value: f64) -> Result<(), Fault>
    where
        Self: Sized,
    {
        if value.is_finite() && inside(self.limits(), value) {
            return Ok(());
        }
        Err(refusal(self, value, self.limits()))
    }

    /// min/max of a value (an integer's too, as f64).
    #[inline]
    fn check_range(&'static self, value: f64) -> Result<(), Fault>
    where
        Self: Sized,
    {
        if inside(self.limits(), value) {
            return Ok(());
        }
        Err(refusal(self, value, self.limits()))
    }
}

/// Whether `value` is inside the limits (inclusive) that are declared; NaN is inside none.
#[inline]
fn inside((min, max): (Option<f64>, Option<f64>), value: f64) -> bool {
    value >= min.unwrap_or(f64::NEG_INFINITY) && value <= max.unwrap_or(f64::INFINITY)
}

/// Why [`TableRow::check_float`] or [`TableRow::check_range`] refused `value`: not a finite
/// number, or outside `(min, max)`.
#[cold]
#[inline(never)]
fn refusal(
    variable: &'static dyn Described,
    value: f64,
    (min, max): (Option<f64>, Option<f64>),
) -> Fault {
    if !value.is_finite() {
        return Fault::variable(variable, Refusal::NotFinite { value });
    }
    let limit = match (min, max) {
        (Some(lo), Some(hi)) => format!("[{}, {}]", number(lo), number(hi)),
        (Some(lo), None) => format!("[{}, +inf)", number(lo)),
        (None, Some(hi)) => format!("(-inf, {}]", number(hi)),
        (None, None) => unreachable!("no limit was exceeded"),
    };
    let value = number(value);
    Fault::variable(variable, Refusal::OutOfRange { value, limit })
}

/// A variable as a [`Fault`] names it, whatever its version's table.
pub trait Described: fmt::Debug + Sync {
    /// `name (vr N)` for messages.
    fn label(&self) -> String;
}

impl<V: TableRow> Described for V {
    fn label(&self) -> String {
        format!("{} (vr {})", self.name(), self.value_reference())
    }
}

/// The row of `table` with this value reference and type, or the fault to report. Inlined into
/// every getter and setter loop (each value read or set looks up its row): the search over a
/// constant table compiles to a jump table that returns the row in a register, and the faults
/// are built out of line.
#[inline]
pub fn lookup<V: TableRow>(
    table: &'static [V],
    vr: ValueReference,
    kind: V::Kind,
) -> Result<&'static V, Fault> {
    lookup_index(table, vr, kind).map(|(_, v)| v)
}

/// As [`lookup`], with the row's index in `table` (what [`crate::checked`] remembers).
#[inline]
pub fn lookup_index<V: TableRow>(
    table: &'static [V],
    vr: ValueReference,
    kind: V::Kind,
) -> Result<(usize, &'static V), Fault> {
    match table.iter().position(|v| v.value_reference() == vr) {
        Some(i) if table[i].kind() == kind => Ok((i, &table[i])),
        _ => Err(lookup_fault(table, vr, kind)),
    }
}

/// The row of `table` with this value reference.
fn row<V: TableRow>(table: &'static [V], vr: ValueReference) -> Option<&'static V> {
    table.iter().find(|v| v.value_reference() == vr)
}

/// Why [`lookup`] found no row of this type: none has the value reference, or it has another type.
#[cold]
#[inline(never)]
fn lookup_fault<V: TableRow>(table: &'static [V], vr: ValueReference, kind: V::Kind) -> Fault {
    match row(table, vr) {
        None => Fault::UnknownValueReference {
            vr,
            kind: kind.to_string(),
        },
        Some(v) => {
            let actual = v.kind().to_string();
            let requested = kind.to_string();
            Fault::variable(v, Refusal::WrongType { actual, requested })
        }
    }
}

/// Implements [`TableRow`] for a version's variable struct with the fields `name`,
/// `value_reference`, `kind`, `causality` (with `Output` and `CalculatedParameter`), `min`, `max`
/// and, for a table with arrays and an independent variable, `dimension` and the independent
/// causality's variant. The two versions' tables have the same fields for what the shared checks
/// read.
#[macro_export]
macro_rules! table_row {
    ($variable:ty, $kind:ty, $causality:ident $(, $dimension:ident, $independent:ident)?) => {
        impl $crate::variable::TableRow for $variable {
            type Kind = $kind;

            fn name(&self) -> &'static str {
                self.name
            }

            fn value_reference(&self) -> $crate::ValueReference {
                self.value_reference
            }

            fn kind(&self) -> $kind {
                self.kind
            }

            fn limits(&self) -> (Option<f64>, Option<f64>) {
                (self.min, self.max)
            }

            fn is_calculated(&self) -> bool {
                matches!(
                    self.causality,
                    $causality::Output | $causality::CalculatedParameter
                )
            }

            $(fn dimension(&self) -> Option<$crate::ValueReference> {
                self.$dimension
            }

            fn is_independent(&self) -> bool {
                matches!(self.causality, $causality::$independent)
            })?
        }
    };
}

table_row!(Variable, Kind, Causality);

/// A number for messages: integers plainly ("10"), others in their shortest exact form
/// ("1e-300", "0.0001778").
pub fn number(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{x}")
    } else {
        format!("{x:?}")
    }
}
