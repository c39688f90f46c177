//! The FMI 3.0 side of the interface, from the same checked variables.toml as the FMI 2.0 one:
//! modelDescription.xml with fmiVersion="3.0" and the table the `fmi3` glue reads
//! (variables_fmi3.rs).
//!
//! What differs from FMI 2.0, by the standard: the types are Float64, Int32 and Boolean; an
//! Integer parameter that sizes an array (a variable's `dimension`) is a UInt64 structural
//! parameter (causality="structuralParameter", variability="fixed", changed only in Configuration
//! Mode); such arrays carry `<Dimension valueReference=.../>`; exactly one independent variable
//! (`time`, value reference 0) exists; the model structure names value references instead of
//! indices; the token the binary checks is `instantiationToken`, the SHA-256 of the XML written
//! with an empty token.

use std::io;
use std::path::Path;

use fmu_core::{Causality, Kind, Start, Variability};

use crate::rust::Code;
use crate::spec::{Checked, VariableSpec};
use crate::text::optional_real;
use crate::xml::{borrowed, value_attributes, variable_attributes, FmiVersion, XmlWriter};

/// Value reference of the independent variable `time` (variables.toml must leave 0 free).
pub const TIME_VALUE_REFERENCE: u32 = 0;

/// The FMI 3.0 type element of a variable.
pub fn type_name(checked: &Checked, v: &VariableSpec) -> &'static str {
    match v.kind {
        Kind::Real => "Float64",
        Kind::Integer if is_structural(checked, v) => "UInt64",
        Kind::Integer => "Int32",
        Kind::Boolean => "Boolean",
        Kind::String => "String",
    }
}

/// Whether an array's dimension names this variable: then it is a structural parameter.
pub fn is_structural(checked: &Checked, v: &VariableSpec) -> bool {
    checked
        .spec
        .variable
        .iter()
        .any(|a| a.dimension.as_deref() == Some(v.name.as_str()))
}

/// The value reference of the structural parameter that sizes `v`, if `v` is an array.
pub fn dimension_vr(checked: &Checked, v: &VariableSpec) -> Option<u32> {
    let name = v.dimension.as_deref()?;
    checked
        .spec
        .variable
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.vr)
}

fn causality_text(checked: &Checked, v: &VariableSpec) -> String {
    if is_structural(checked, v) {
        "structuralParameter".into()
    } else {
        v.causality.to_string()
    }
}

/// FMI 3.0: the instantiationToken; Co-Simulation with variable steps and FMU states; no Event
/// Mode, no intermediate update, no early return, no derivatives, no per-element dependencies.
pub const FMI_3_0: FmiVersion = FmiVersion {
    fmi_version: "3.0",
    token_attribute: "instantiationToken",
    more_attributes: &[],
    capabilities: &[
        ("needsExecutionTool", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canGetAndSetFMUState", "true"),
        ("canSerializeFMUState", "true"),
        ("providesDirectionalDerivatives", "false"),
        ("providesAdjointDerivatives", "false"),
        ("providesPerElementDependencies", "false"),
        ("maxOutputDerivativeOrder", "0"),
        ("providesIntermediateUpdate", "false"),
        ("mightReturnEarlyFromDoStep", "false"),
        ("canReturnEarlyAfterIntermediateUpdate", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("hasEventMode", "false"),
        ("providesEvaluateDiscreteStates", "false"),
    ],
    variables: |w, checked| {
        model_variables(w, checked)?;
        model_structure(w, checked)
    },
};

fn model_variables(w: &mut XmlWriter, checked: &Checked) -> io::Result<()> {
    w.create_element("ModelVariables")
        .write_inner_content(|w| {
            let time = TIME_VALUE_REFERENCE.to_string();
            w.create_element("Float64")
                .with_attributes([
                    ("name", "time"),
                    ("valueReference", time.as_str()),
                    ("description", "Simulation time"),
                    ("causality", "independent"),
                    ("variability", "continuous"),
                    ("unit", "s"),
                ])
                .write_empty()?;
            for (v, start) in checked.spec.variable.iter().zip(&checked.starts) {
                variable(w, checked, v, *start)?;
            }
            Ok(())
        })?;
    Ok(())
}

fn variable(
    w: &mut XmlWriter,
    checked: &Checked,
    v: &VariableSpec,
    start: Start,
) -> io::Result<()> {
    let mut attributes = variable_attributes(v, causality_text(checked, v));
    attributes.extend(value_attributes(v, start));
    let element = w
        .create_element(type_name(checked, v))
        .with_attributes(borrowed(&attributes));
    match dimension_vr(checked, v) {
        None => {
            element.write_empty()?;
        }
        Some(dimension) => {
            let dimension = dimension.to_string();
            element.write_inner_content(|w| {
                w.create_element("Dimension")
                    .with_attribute(("valueReference", dimension.as_str()))
                    .write_empty()?;
                Ok(())
            })?;
        }
    }
    Ok(())
}

/// Outputs, and as initial unknowns the outputs and calculated parameters (initial="calculated").
fn model_structure(w: &mut XmlWriter, checked: &Checked) -> io::Result<()> {
    let variables = &checked.spec.variable;
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            for v in variables
                .iter()
                .filter(|v| v.causality == Causality::Output)
            {
                w.create_element("Output")
                    .with_attribute(("valueReference", v.vr.to_string().as_str()))
                    .write_empty()?;
            }
            for v in variables.iter().filter(|v| v.is_calculated()) {
                w.create_element("InitialUnknown")
                    .with_attribute(("valueReference", v.vr.to_string().as_str()))
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}

/// variables_fmi3.rs: the instantiationToken, the FMI 3.0 XML and the `fmi3` glue's table.
/// Included next to variables.rs (it uses its MODEL_IDENTIFIER); `dir` holds the XML.
pub fn rust_code(checked: &Checked, token: &str, dir: &Path) -> String {
    let mut code = Code::new();
    code.item(
        "The instantiationToken of the FMI 3.0 modelDescription.xml (SHA-256 of the XML written with an empty token).",
        format!("pub const INSTANTIATION_TOKEN: &str = {token:?};"),
    );
    code.include(
        "The complete FMI 3.0 modelDescription.xml of this FMU.",
        "FMI3_MODEL_DESCRIPTION_XML",
        &dir.join("modelDescription-fmi3.xml"),
    );
    code.blank();
    let time = format!(
        "    ::fmi3::Variable {{ name: \"time\", value_reference: {TIME_VALUE_REFERENCE}, kind: ::fmi3::Kind::Float64, causality: ::fmi3::Causality::Independent, variability: ::fmi3::Variability::Continuous, has_start: false, min: None, max: None, dimension: None }},"
    );
    let variables = checked.spec.variable.iter().zip(&checked.starts);
    code.table(
        "Every FMI 3.0 variable in the order of modelDescription.xml (time first).",
        "FMI3_VARIABLES",
        "::fmi3::Variable",
        std::iter::once(time)
            .chain(variables.map(|(v, start)| variable_entry(checked, v, *start)))
            .collect(),
    );
    code.blank();
    code.item(
        "What the FMI 3.0 glue needs to know about this model's interface.",
        "pub static FMI3_MODEL_INFO: ::fmi3::ModelInfo = ::fmi3::ModelInfo { identifier: MODEL_IDENTIFIER, instantiation_token: INSTANTIATION_TOKEN, variables: &FMI3_VARIABLES };".into(),
    );
    code.finish()
}

/// One `::fmi3::Variable { .. }` of the table.
fn variable_entry(checked: &Checked, v: &VariableSpec, start: Start) -> String {
    let causality = if is_structural(checked, v) {
        "StructuralParameter".to_string()
    } else {
        format!("{:?}", v.causality)
    };
    let variability = match v.variability {
        Variability::Fixed => "Fixed",
        Variability::Tunable => "Tunable",
        Variability::Discrete => "Discrete",
        Variability::Continuous => "Continuous",
    };
    let dimension = dimension_vr(checked, v).map_or("None".to_string(), |d| format!("Some({d})"));
    format!(
        "    ::fmi3::Variable {{ name: {:?}, value_reference: {}, kind: ::fmi3::Kind::{}, causality: ::fmi3::Causality::{causality}, variability: ::fmi3::Variability::{variability}, has_start: {}, min: {}, max: {}, dimension: {dimension} }},",
        v.name,
        v.vr,
        type_name(checked, v),
        start != Start::None,
        optional_real(v.min),
        optional_real(v.max),
    )
}
