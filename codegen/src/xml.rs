//! modelDescription.xml, written with quick-xml, one function per top-level element: what FMI
//! 2.0 and FMI 3.0 write the same way (the root element, `<CoSimulation>`, the units, the log
//! categories, the default experiment, a variable's attributes), and FMI 2.0's variables and
//! model structure. A version is a [`FmiVersion`]: [`FMI_2_0`] here, [`crate::fmi3::FMI_3_0`].

use std::io;

use fmu_core::categories::LOG_CATEGORIES;
use fmu_core::{Causality, Start};
use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::Writer;

use crate::spec::{Checked, UnitSpec, VariableSpec, BASE_UNITS};
use crate::text::{limit_text, real, start_text};

/// What the XML is written with.
pub type XmlWriter = Writer<Vec<u8>>;

/// What one FMI version writes differently.
pub struct FmiVersion {
    /// The `fmiVersion` attribute.
    pub fmi_version: &'static str,
    /// The attribute that holds the token the binary checks (`guid`, `instantiationToken`).
    pub token_attribute: &'static str,
    /// Attributes of the root element after `variableNamingConvention`.
    pub more_attributes: &'static [(&'static str, &'static str)],
    /// The attributes of `<CoSimulation>` after `modelIdentifier`: the capabilities.
    pub capabilities: &'static [(&'static str, &'static str)],
    /// Writes `<ModelVariables>` and `<ModelStructure>`.
    pub variables: fn(&mut XmlWriter, &Checked) -> io::Result<()>,
}

/// FMI 2.0: the GUID, no event indicators; Co-Simulation with variable steps and FMU states,
/// nothing else.
pub const FMI_2_0: FmiVersion = FmiVersion {
    fmi_version: "2.0",
    token_attribute: "guid",
    more_attributes: &[("numberOfEventIndicators", "0")],
    capabilities: &[
        ("needsExecutionTool", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "false"),
        ("maxOutputDerivativeOrder", "0"),
        ("canRunAsynchronuously", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", "false"),
    ],
    variables: |w, checked| {
        model_variables(w, &checked.spec.variable, &checked.starts)?;
        model_structure(w, &checked.spec.variable)
    },
};

/// The modelDescription.xml of version `fmi`; `token` empty for the text whose hash becomes the
/// token (the GUID). `generation_tool` names the crate and version that generated it.
pub fn model_description_xml(
    checked: &Checked,
    fmi: &FmiVersion,
    version: &str,
    generation_tool: &str,
    token: &str,
) -> String {
    let m = &checked.spec.model;
    let mut attributes = vec![
        ("fmiVersion", fmi.fmi_version),
        ("modelName", m.name.as_str()),
        (fmi.token_attribute, token),
        ("description", m.description.as_str()),
        ("author", m.author.as_str()),
        ("version", version),
        ("license", m.license.as_str()),
        ("generationTool", generation_tool),
        ("variableNamingConvention", "flat"),
    ];
    attributes.extend_from_slice(fmi.more_attributes);
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let written = w
        .write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .and_then(|()| {
            w.create_element("fmiModelDescription")
                .with_attributes(attributes)
                .write_inner_content(|w| {
                    w.create_element("CoSimulation")
                        .with_attribute(("modelIdentifier", m.identifier.as_str()))
                        .with_attributes(fmi.capabilities.iter().copied())
                        .write_empty()?;
                    unit_definitions(w, &checked.spec.unit)?;
                    log_categories(w)?;
                    default_experiment(w, checked)?;
                    (fmi.variables)(w, checked)
                })
                .map(|_| ())
        });
    written.expect("in-memory XML write");
    let mut xml = String::from_utf8(w.into_inner()).expect("XML is UTF-8");
    xml.push('\n');
    xml
}

/// The attributes FMI 2.0 and 3.0 give a variable itself, in their order: name, valueReference,
/// description, causality (its text given: FMI 3.0 has structural parameters), variability and,
/// where allowed, initial.
pub(crate) fn variable_attributes(
    v: &VariableSpec,
    causality: String,
) -> Vec<(&'static str, String)> {
    let mut attributes = vec![
        ("name", v.name.clone()),
        ("valueReference", v.vr.to_string()),
        ("description", v.description.clone()),
        ("causality", causality),
        ("variability", v.variability.to_string()),
    ];
    attributes.extend(v.initial().map(|initial| ("initial", initial.to_string())));
    attributes
}

/// The attributes of a variable's value, those it has: unit, displayUnit, min, max and start
/// (FMI 2.0 writes them on the type element inside `<ScalarVariable>`, FMI 3.0 on the variable).
pub(crate) fn value_attributes(v: &VariableSpec, start: Start) -> Vec<(&'static str, String)> {
    let optional = [
        ("unit", v.unit.clone()),
        ("displayUnit", v.display_unit.clone()),
        ("min", v.min.map(|x| limit_text(v.kind, x))),
        ("max", v.max.map(|x| limit_text(v.kind, x))),
        ("start", start_text(start)),
    ];
    optional
        .into_iter()
        .filter_map(|(name, value)| value.map(|value| (name, value)))
        .collect()
}

/// `attributes` as quick-xml takes them.
pub(crate) fn borrowed<'a>(
    attributes: &'a [(&'static str, String)],
) -> impl Iterator<Item = (&'a str, &'a str)> + 'a {
    attributes
        .iter()
        .map(|(name, value)| (*name, value.as_str()))
}

fn unit_definitions(w: &mut XmlWriter, units: &[UnitSpec]) -> io::Result<()> {
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for unit in units {
                unit_element(w, unit)?;
            }
            Ok(())
        })?;
    Ok(())
}

fn unit_element(w: &mut XmlWriter, unit: &UnitSpec) -> io::Result<()> {
    let element = w
        .create_element("Unit")
        .with_attribute(("name", unit.name.as_str()));
    if unit.base.is_empty() && unit.display.is_empty() {
        element.write_empty()?;
        return Ok(());
    }
    element.write_inner_content(|w| {
        if !unit.base.is_empty() {
            let exponents: Vec<(&str, String)> = BASE_UNITS
                .iter()
                .filter_map(|b| unit.base.get(*b).map(|e| (*b, e.to_string())))
                .collect();
            w.create_element("BaseUnit")
                .with_attributes(exponents.iter().map(|(k, v)| (*k, v.as_str())))
                .write_empty()?;
        }
        for d in &unit.display {
            let factor = real(d.factor);
            let offset = real(d.offset);
            let mut attributes = vec![("name", d.name.as_str()), ("factor", factor.as_str())];
            if d.offset != 0.0 {
                attributes.push(("offset", offset.as_str()));
            }
            w.create_element("DisplayUnit")
                .with_attributes(attributes)
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

fn log_categories(w: &mut XmlWriter) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for c in LOG_CATEGORIES {
            w.create_element("Category")
                .with_attributes([("name", c.name), ("description", c.description)])
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

fn default_experiment(w: &mut XmlWriter, checked: &Checked) -> io::Result<()> {
    let e = &checked.spec.model.default_experiment;
    let (start, stop, tolerance, step) =
        (real(e.start), real(e.stop), real(e.tolerance), real(e.step));
    w.create_element("DefaultExperiment")
        .with_attributes([
            ("startTime", start.as_str()),
            ("stopTime", stop.as_str()),
            ("tolerance", tolerance.as_str()),
            ("stepSize", step.as_str()),
        ])
        .write_empty()?;
    Ok(())
}

fn model_variables(
    w: &mut XmlWriter,
    variables: &[VariableSpec],
    starts: &[Start],
) -> io::Result<()> {
    w.create_element("ModelVariables")
        .write_inner_content(|w| {
            let scalars = variables.iter().zip(starts).filter(|(v, _)| !v.is_array());
            for (index, (v, start)) in scalars.enumerate() {
                w.write_event(Event::Comment(BytesText::new(&format!(
                    " index {} ",
                    index + 1
                ))))?;
                scalar_variable(w, v, *start)?;
            }
            Ok(())
        })?;
    Ok(())
}

fn scalar_variable(w: &mut XmlWriter, v: &VariableSpec, start: Start) -> io::Result<()> {
    let attributes = variable_attributes(v, v.causality.to_string());
    let type_attributes = value_attributes(v, start);
    let kind = v.kind.to_string();
    w.create_element("ScalarVariable")
        .with_attributes(borrowed(&attributes))
        .write_inner_content(|w| {
            w.create_element(kind.as_str())
                .with_attributes(borrowed(&type_attributes))
                .write_empty()?;
            Ok(())
        })?;
    Ok(())
}

/// Outputs, and as initial unknowns the outputs with initial="calculated" and every calculated
/// parameter (FMI 2.0 section 2.2.8).
fn model_structure(w: &mut XmlWriter, variables: &[VariableSpec]) -> io::Result<()> {
    let indices = |pred: &dyn Fn(&VariableSpec) -> bool| -> Vec<String> {
        variables
            .iter()
            .filter(|v| !v.is_array())
            .enumerate()
            .filter(|(_, v)| pred(v))
            .map(|(i, _)| (i + 1).to_string())
            .collect()
    };
    let outputs = indices(&|v| v.causality == Causality::Output);
    let initial_unknowns = indices(&VariableSpec::is_calculated);
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            unknowns(w, "Outputs", &outputs)?;
            unknowns(w, "InitialUnknowns", &initial_unknowns)
        })?;
    Ok(())
}

fn unknowns(w: &mut XmlWriter, element: &str, indices: &[String]) -> io::Result<()> {
    w.create_element(element).write_inner_content(|w| {
        for i in indices {
            w.create_element("Unknown")
                .with_attribute(("index", i.as_str()))
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}
