//! variables.toml, typed, and the checks that refuse a variable list which would give an invalid
//! or inconsistent FMU.

use std::collections::{BTreeMap, HashSet};

use fmu_core::{Causality, Kind, Start, Variability};
use serde::Deserialize;

use crate::SpecError;

/// The whole of modelDescription/variables.toml.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The `[model]` table.
    pub model: ModelSpec,
    /// Every `[[unit]]`.
    pub unit: Vec<UnitSpec>,
    /// Every `[[variable]]`, in modelDescription.xml order.
    pub variable: Vec<VariableSpec>,
}

/// `[model]`: the FMU's names and its default experiment.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    pub name: String,
    /// modelIdentifier: the name of the shared library.
    pub identifier: String,
    pub description: String,
    pub author: String,
    pub license: String,
    pub default_experiment: ExperimentSpec,
}

/// `[model.default_experiment]`, times in s.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentSpec {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub tolerance: f64,
}

/// `[[unit]]`: an SI unit as exponents of the base units, and its display units.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitSpec {
    pub name: String,
    #[serde(default)]
    pub base: BTreeMap<String, i32>,
    #[serde(default)]
    pub display: Vec<DisplayUnitSpec>,
}

/// A display unit: value in it = factor · value in the unit + offset.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisplayUnitSpec {
    pub name: String,
    pub factor: f64,
    #[serde(default)]
    pub offset: f64,
}

/// `[[variable]]`: one ScalarVariable.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableSpec {
    pub name: String,
    pub vr: u32,
    #[serde(rename = "type")]
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    /// Typed by [`check`] against `kind` (TOML does not know an integer-valued Real).
    pub start: Option<toml::Value>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub description: String,
    /// For an array (FMI 3.0 only; FMI 2.0 has no arrays and leaves it out): the name of the
    /// Integer parameter whose value is its length, a structural parameter in FMI 3.0.
    #[serde(default)]
    pub dimension: Option<String>,
}

impl VariableSpec {
    /// An array, part of the FMI 3.0 interface only.
    pub fn is_array(&self) -> bool {
        self.dimension.is_some()
    }

    /// Outputs and calculated parameters: computed by the FMU, no start value.
    pub fn is_calculated(&self) -> bool {
        matches!(
            self.causality,
            Causality::Output | Causality::CalculatedParameter
        )
    }

    /// The `initial` attribute, where FMI 2.0 and 3.0 allow one (never for inputs).
    pub fn initial(&self) -> Option<&'static str> {
        match self.causality {
            Causality::Parameter => Some("exact"),
            Causality::Output | Causality::CalculatedParameter => Some("calculated"),
            Causality::Input => None,
        }
    }
}

/// The SI base units in the attribute order of the FMI 2.0 schema.
pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// A spec that passed [`check`], with every start value typed.
#[derive(Debug)]
pub struct Checked {
    pub spec: Spec,
    /// Per variable, in order; [`Start::None`] for calculated values.
    pub starts: Vec<Start>,
}

/// Parses variables.toml text.
pub fn parse(text: &str) -> Result<Spec, SpecError> {
    toml::from_str(text).map_err(|e| SpecError::new("variables.toml", e.to_string()))
}

/// Refuses a spec that would give an invalid or inconsistent FMU; types the start values.
pub fn check(spec: Spec) -> Result<Checked, SpecError> {
    check_model(&spec.model)?;
    check_units(&spec.unit)?;
    let mut names = HashSet::new();
    let mut vrs = HashSet::new();
    let mut starts = Vec::with_capacity(spec.variable.len());
    for v in &spec.variable {
        let refuse = |problem: String| Err(SpecError::new(format!("variable {}", v.name), problem));
        if !names.insert(v.name.as_str()) {
            return refuse("declared twice".into());
        }
        if !vrs.insert(v.vr) {
            return refuse(format!("value reference {} used twice", v.vr));
        }
        check_variable(v)?;
        check_units_of(v, &spec.unit)?;
        let start = typed_start(v)?;
        check_start(v, start)?;
        starts.push(start);
    }
    check_arrays(&spec.variable)?;
    Ok(Checked { spec, starts })
}

/// Arrays are Real outputs sized by a fixed Integer parameter with limits (FMI 3.0 makes it a
/// structural parameter); value reference 0 is FMI 3.0's independent variable, time.
fn check_arrays(variables: &[VariableSpec]) -> Result<(), SpecError> {
    for v in variables {
        let refuse = |problem: String| Err(SpecError::new(format!("variable {}", v.name), problem));
        if v.vr == crate::fmi3::TIME_VALUE_REFERENCE {
            return refuse("value reference 0 is FMI 3.0's independent variable (time)".into());
        }
        let Some(dimension) = &v.dimension else {
            continue;
        };
        if !(v.kind == Kind::Real && v.causality == Causality::Output) {
            return refuse("only Real outputs can be arrays".into());
        }
        let Some(size) = variables.iter().find(|p| &p.name == dimension) else {
            return refuse(format!("dimension {dimension} is not a variable"));
        };
        let sized_by = size.kind == Kind::Integer
            && size.causality == Causality::Parameter
            && size.variability == Variability::Fixed
            && size.min.is_some_and(|lo| lo >= 0.0)
            && size.max.is_some();
        if !sized_by {
            return refuse(format!(
                "dimension {dimension} must be a fixed Integer parameter with min >= 0 and a max"
            ));
        }
    }
    Ok(())
}

fn check_model(m: &ModelSpec) -> Result<(), SpecError> {
    let e = &m.default_experiment;
    let finite = [e.start, e.stop, e.step, e.tolerance]
        .iter()
        .all(|v| v.is_finite());
    if !(finite && e.stop > e.start && e.step > 0.0 && e.tolerance > 0.0) {
        return Err(SpecError::new(
            "default_experiment",
            "need finite start < stop, step > 0, tolerance > 0",
        ));
    }
    if !is_identifier(&m.identifier) {
        return Err(SpecError::new(
            "model.identifier",
            format!("{:?} is not a C identifier", m.identifier),
        ));
    }
    Ok(())
}

fn check_units(units: &[UnitSpec]) -> Result<(), SpecError> {
    let mut unit_names = HashSet::new();
    for unit in units {
        let subject = || format!("unit {}", unit.name);
        if !unit_names.insert(unit.name.as_str()) {
            return Err(SpecError::new(subject(), "declared twice"));
        }
        if let Some(base) = unit.base.keys().find(|b| !BASE_UNITS.contains(&b.as_str())) {
            return Err(SpecError::new(
                subject(),
                format!("unknown base unit {base}"),
            ));
        }
        if let Some(d) = unit
            .display
            .iter()
            .find(|d| !(d.factor.is_finite() && d.factor != 0.0))
        {
            return Err(SpecError::new(
                subject(),
                format!("display unit {}: bad factor {}", d.name, d.factor),
            ));
        }
    }
    Ok(())
}

/// Name, description, type and the causality/variability pair.
fn check_variable(v: &VariableSpec) -> Result<(), SpecError> {
    let refuse = |problem: &str| Err(SpecError::new(format!("variable {}", v.name), problem));
    if !is_identifier(&v.name) {
        return refuse("the name is not an identifier");
    }
    if v.description.trim().is_empty() {
        return refuse("has no description");
    }
    if v.kind == Kind::String {
        return refuse("type must be Real, Integer or Boolean");
    }
    let legal = matches!(
        (v.causality, v.variability),
        (
            Causality::Parameter | Causality::CalculatedParameter,
            Variability::Fixed | Variability::Tunable
        ) | (
            Causality::Input | Causality::Output,
            Variability::Continuous | Variability::Discrete
        )
    );
    if !legal {
        return Err(SpecError::new(
            format!("variable {}", v.name),
            format!(
                "causality {} with variability {} is not supported",
                v.causality, v.variability
            ),
        ));
    }
    if v.kind != Kind::Real && v.variability == Variability::Continuous {
        return refuse("only Real variables can be continuous");
    }
    if v.kind == Kind::Boolean && (v.min.is_some() || v.max.is_some()) {
        return refuse("Boolean with min/max");
    }
    if v.kind == Kind::Integer {
        for limit in [v.min, v.max].into_iter().flatten() {
            if !(limit.fract() == 0.0 && limit.abs() < 2f64.powi(31)) {
                return refuse(&format!("integer limit {limit}"));
            }
        }
    }
    if let (Some(lo), Some(hi)) = (v.min, v.max) {
        if lo > hi {
            return refuse(&format!("min {lo} > max {hi}"));
        }
    }
    Ok(())
}

/// Units only on Reals, declared, and display units declared for their unit.
fn check_units_of(v: &VariableSpec, units: &[UnitSpec]) -> Result<(), SpecError> {
    let refuse = |problem: String| Err(SpecError::new(format!("variable {}", v.name), problem));
    if v.kind != Kind::Real && (v.unit.is_some() || v.display_unit.is_some()) {
        return refuse("only Real variables have units".into());
    }
    match (&v.unit, &v.display_unit) {
        (None, Some(_)) => refuse("display unit without unit".into()),
        (None, None) => Ok(()),
        (Some(unit), display) => {
            let Some(u) = units.iter().find(|u| &u.name == unit) else {
                return refuse(format!("unit {unit} is not declared"));
            };
            match display {
                Some(d) if !u.display.iter().any(|x| &x.name == d) => {
                    refuse(format!("display unit {d} is not declared for unit {unit}"))
                }
                _ => Ok(()),
            }
        }
    }
}

/// The start value as the variable's type; present exactly when the value is not calculated.
fn typed_start(v: &VariableSpec) -> Result<Start, SpecError> {
    let refuse = |problem: String| Err(SpecError::new(format!("variable {}", v.name), problem));
    let start = match (&v.start, v.kind) {
        (None, _) => Start::None,
        (Some(toml::Value::Float(x)), Kind::Real) => Start::Real(*x),
        (Some(toml::Value::Integer(i)), Kind::Real) => Start::Real(*i as f64),
        (Some(toml::Value::Integer(i)), Kind::Integer) => match i32::try_from(*i) {
            Ok(i) => Start::Integer(i),
            Err(_) => return refuse(format!("start {i} out of i32 range")),
        },
        (Some(toml::Value::Boolean(b)), Kind::Boolean) => Start::Boolean(*b),
        (Some(other), kind) => return refuse(format!("start {other} is not a {kind}")),
    };
    if (start != Start::None) == v.is_calculated() {
        return refuse(
            "inputs and parameters need a start value, calculated values must not have one".into(),
        );
    }
    Ok(start)
}

/// A numeric start value is finite and inside min/max.
fn check_start(v: &VariableSpec, start: Start) -> Result<(), SpecError> {
    let value = match start {
        Start::Real(x) => x,
        Start::Integer(i) => f64::from(i),
        Start::Boolean(_) | Start::None => return Ok(()),
    };
    let refuse = |problem: String| Err(SpecError::new(format!("variable {}", v.name), problem));
    if !value.is_finite() {
        return refuse(format!("start {value} is not finite"));
    }
    if v.min.is_some_and(|lo| value < lo) {
        return refuse(format!("start {value} below min"));
    }
    if v.max.is_some_and(|hi| value > hi) {
        return refuse(format!("start {value} above max"));
    }
    Ok(())
}

/// A C identifier: a letter or `_`, then letters, digits and `_`.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
