//! Generates the FMU's interface from modelDescription/variables.toml, the single source of every
//! FMI variable:
//!
//! - `$OUT_DIR/bearing/modelDescription.xml` (written with quick-xml),
//! - `$OUT_DIR/bearing/index.html`, the documentation/index.html of the FMU,
//! - `$OUT_DIR/bearing/variables.rs`, included by src/fmi2/bearing.rs: value-reference constants,
//!   the variable table, the GUID.
//!
//! The GUID is the SHA-256 of the modelDescription.xml written with an empty `guid` attribute, so
//! any change of a variable, a unit or the version gives a new GUID, and the binary (which checks it
//! in fmi2Instantiate) and the XML can never disagree. Nothing is written outside OUT_DIR.

use std::collections::{BTreeMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use serde::Deserialize;
use sha2::{Digest, Sha256};

#[allow(dead_code)]
#[path = "src/fmi2/categories.rs"]
mod categories;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Spec {
    model: ModelSpec,
    unit: Vec<UnitSpec>,
    variable: Vec<VariableSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelSpec {
    name: String,
    identifier: String,
    description: String,
    author: String,
    license: String,
    default_experiment: ExperimentSpec,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentSpec {
    start: f64,
    stop: f64,
    step: f64,
    tolerance: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct UnitSpec {
    name: String,
    #[serde(default)]
    base: BTreeMap<String, i32>,
    #[serde(default)]
    display: Vec<DisplayUnitSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DisplayUnitSpec {
    name: String,
    factor: f64,
    #[serde(default)]
    offset: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VariableSpec {
    name: String,
    vr: u32,
    #[serde(rename = "type")]
    kind: String,
    causality: String,
    variability: String,
    start: Option<toml::Value>,
    min: Option<f64>,
    max: Option<f64>,
    unit: Option<String>,
    display_unit: Option<String>,
    description: String,
}

/// A start value, checked against the variable's type.
#[derive(Clone, Copy)]
enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// The SI base units in the attribute order of the FMI 2.0 schema.
const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    let version = std::env::var("CARGO_PKG_VERSION").expect("CARGO_PKG_VERSION");
    generate(&root, &root, &out_dir, &version);
}

/// The generator, shared by every model's build script ("one glue, two models"): another crate's
/// build.rs includes this file as a module (`#[path = "../build.rs"] mod fmi2_codegen;`) and calls
/// this with its own `model_dir`. `model_dir` holds modelDescription/variables.toml and
/// modelDescription/documentation.html; `glue_dir` is this crate's root (for this generator and
/// src/fmi2/categories.rs). Output goes to `out_dir/<modelIdentifier>/`. The generated Rust code
/// names the glue as `crate::fmi2`, so the including crate has the glue at its root
/// (`pub use bearing::fmi2;`).
pub fn generate(model_dir: &Path, glue_dir: &Path, out_dir: &Path, version: &str) {
    for file in [
        glue_dir.join("build.rs"),
        glue_dir.join("src/fmi2/categories.rs"),
        model_dir.join("modelDescription/variables.toml"),
        model_dir.join("modelDescription/documentation.html"),
    ] {
        println!("cargo:rerun-if-changed={}", file.display());
    }
    let spec_path = model_dir.join("modelDescription/variables.toml");
    let text = std::fs::read_to_string(&spec_path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", spec_path.display()));
    let spec: Spec =
        toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", spec_path.display()));
    let starts = check(&spec);

    let unguided = model_description_xml(&spec, &starts, version, "");
    let guid = guid_of(&unguided);
    let xml = model_description_xml(&spec, &starts, version, &guid);

    let template_path = model_dir.join("modelDescription/documentation.html");
    let template = std::fs::read_to_string(&template_path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", template_path.display()));
    let html = documentation_html(&spec, &starts, &template, version, &guid);

    let dir = out_dir.join(&spec.model.identifier);
    std::fs::create_dir_all(&dir).expect("create OUT_DIR/<identifier>");
    write(&dir.join("modelDescription.xml"), &xml);
    write(&dir.join("index.html"), &html);
    write(
        &dir.join("variables.rs"),
        &rust_code(&spec, &starts, &guid, &dir),
    );
}

fn write(path: &Path, contents: &str) {
    std::fs::write(path, contents)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

/// Refuses a variable list that would give an invalid or inconsistent FMU; returns the start
/// values, typed.
fn check(spec: &Spec) -> Vec<Option<Start>> {
    let e = &spec.model.default_experiment;
    assert!(
        [e.start, e.stop, e.step, e.tolerance]
            .iter()
            .all(|v| v.is_finite())
            && e.stop > e.start
            && e.step > 0.0
            && e.tolerance > 0.0,
        "default_experiment: need finite start < stop, step > 0, tolerance > 0"
    );
    assert!(
        is_identifier(&spec.model.identifier),
        "model.identifier {:?} is not a C identifier",
        spec.model.identifier
    );
    let mut unit_names = HashSet::new();
    for unit in &spec.unit {
        assert!(
            unit_names.insert(unit.name.as_str()),
            "unit {} declared twice",
            unit.name
        );
        for base in unit.base.keys() {
            assert!(
                BASE_UNITS.contains(&base.as_str()),
                "unit {}: unknown base unit {base}",
                unit.name
            );
        }
        for d in &unit.display {
            assert!(
                d.factor.is_finite() && d.factor != 0.0,
                "display unit {}: bad factor",
                d.name
            );
        }
    }
    let mut names = HashSet::new();
    let mut vrs = HashSet::new();
    let mut starts = Vec::new();
    for v in &spec.variable {
        let n = &v.name;
        assert!(is_identifier(n), "variable name {n:?} is not an identifier");
        assert!(names.insert(n.as_str()), "variable {n} declared twice");
        assert!(
            vrs.insert(v.vr),
            "variable {n}: value reference {} used twice",
            v.vr
        );
        assert!(
            !v.description.trim().is_empty(),
            "variable {n} has no description"
        );
        assert!(
            matches!(v.kind.as_str(), "Real" | "Integer" | "Boolean"),
            "variable {n}: type must be Real, Integer or Boolean"
        );
        let legal = matches!(
            (v.causality.as_str(), v.variability.as_str()),
            ("parameter", "fixed" | "tunable")
                | ("calculatedParameter", "fixed" | "tunable")
                | ("input", "continuous" | "discrete")
                | ("output", "continuous" | "discrete")
        );
        assert!(
            legal,
            "variable {n}: causality {} with variability {} is not supported",
            v.causality, v.variability
        );
        assert!(
            v.kind == "Real" || v.variability != "continuous",
            "variable {n}: only Real variables can be continuous"
        );
        let calculated = is_calculated(v);
        let start = match (&v.start, v.kind.as_str()) {
            (None, _) => None,
            (Some(toml::Value::Float(x)), "Real") => Some(Start::Real(*x)),
            (Some(toml::Value::Integer(i)), "Real") => Some(Start::Real(*i as f64)),
            (Some(toml::Value::Integer(i)), "Integer") => {
                Some(Start::Integer(i32::try_from(*i).unwrap_or_else(|_| {
                    panic!("variable {n}: start out of i32 range")
                })))
            }
            (Some(toml::Value::Boolean(b)), "Boolean") => Some(Start::Boolean(*b)),
            (Some(other), kind) => panic!("variable {n}: start {other} is not a {kind}"),
        };
        assert_eq!(
            start.is_some(),
            !calculated,
            "variable {n}: inputs and parameters need a start value, calculated values must not have one"
        );
        if v.kind == "Boolean" {
            assert!(
                v.min.is_none() && v.max.is_none(),
                "variable {n}: Boolean with min/max"
            );
        }
        if v.kind != "Real" {
            assert!(
                v.unit.is_none() && v.display_unit.is_none(),
                "variable {n}: only Real variables have units"
            );
        }
        if v.kind == "Integer" {
            for limit in [v.min, v.max].into_iter().flatten() {
                assert!(
                    limit.fract() == 0.0 && limit.abs() < 2f64.powi(31),
                    "variable {n}: integer limit {limit}"
                );
            }
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            assert!(lo <= hi, "variable {n}: min {lo} > max {hi}");
        }
        let start_value = match start {
            Some(Start::Real(x)) => Some(x),
            Some(Start::Integer(i)) => Some(f64::from(i)),
            _ => None,
        };
        if let Some(s) = start_value {
            assert!(s.is_finite(), "variable {n}: start {s} is not finite");
            assert!(
                !v.min.is_some_and(|lo| s < lo),
                "variable {n}: start {s} below min"
            );
            assert!(
                !v.max.is_some_and(|hi| s > hi),
                "variable {n}: start {s} above max"
            );
        }
        if let Some(unit) = &v.unit {
            let u = spec
                .unit
                .iter()
                .find(|u| &u.name == unit)
                .unwrap_or_else(|| panic!("variable {n}: unit {unit} is not declared"));
            if let Some(d) = &v.display_unit {
                assert!(
                    u.display.iter().any(|x| &x.name == d),
                    "variable {n}: display unit {d} is not declared for unit {unit}"
                );
            }
        } else {
            assert!(
                v.display_unit.is_none(),
                "variable {n}: display unit without unit"
            );
        }
        starts.push(start);
    }
    starts
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn is_calculated(v: &VariableSpec) -> bool {
    matches!(v.causality.as_str(), "output" | "calculatedParameter")
}

/// The `initial` attribute, where FMI 2.0 allows one (never for inputs).
fn initial_of(v: &VariableSpec) -> Option<&'static str> {
    match v.causality.as_str() {
        "parameter" => Some("exact"),
        "output" | "calculatedParameter" => Some("calculated"),
        _ => None,
    }
}

/// Shortest text that parses back to the same f64 (exponent form for small and large values).
fn real(x: f64) -> String {
    format!("{x:?}")
}

fn start_text(s: Start) -> String {
    match s {
        Start::Real(x) => real(x),
        Start::Integer(i) => i.to_string(),
        Start::Boolean(b) => b.to_string(),
    }
}

fn limit_text(kind: &str, x: f64) -> String {
    if kind == "Integer" {
        format!("{}", x as i64)
    } else {
        real(x)
    }
}

fn guid_of(xml: &str) -> String {
    let digest = Sha256::digest(xml.as_bytes());
    let hex: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

fn model_description_xml(
    spec: &Spec,
    starts: &[Option<Start>],
    version: &str,
    guid: &str,
) -> String {
    let m = &spec.model;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let io = |r: std::io::Result<()>| r.expect("in-memory XML write");
    io(w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))));
    let n_variables = spec.variable.len().to_string();
    let generation_tool = format!(
        "bearing build.rs {version} from modelDescription/variables.toml ({n_variables} variables)"
    );
    let result = w
        .create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", m.name.as_str()),
            ("guid", guid),
            ("description", m.description.as_str()),
            ("author", m.author.as_str()),
            ("version", version),
            ("license", m.license.as_str()),
            ("generationTool", generation_tool.as_str()),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", "0"),
        ])
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", m.identifier.as_str()),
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
                ])
                .write_empty()?;
            w.create_element("UnitDefinitions")
                .write_inner_content(|w| {
                    for unit in &spec.unit {
                        let element = w
                            .create_element("Unit")
                            .with_attribute(("name", unit.name.as_str()));
                        if unit.base.is_empty() && unit.display.is_empty() {
                            element.write_empty()?;
                            continue;
                        }
                        element.write_inner_content(|w| {
                            if !unit.base.is_empty() {
                                let exponents: Vec<(&str, String)> = BASE_UNITS
                                    .iter()
                                    .filter_map(|b| unit.base.get(*b).map(|e| (*b, e.to_string())))
                                    .collect();
                                w.create_element("BaseUnit")
                                    .with_attributes(
                                        exponents.iter().map(|(k, v)| (*k, v.as_str())),
                                    )
                                    .write_empty()?;
                            }
                            for d in &unit.display {
                                let factor = real(d.factor);
                                let offset = real(d.offset);
                                let mut attributes =
                                    vec![("name", d.name.as_str()), ("factor", factor.as_str())];
                                if d.offset != 0.0 {
                                    attributes.push(("offset", offset.as_str()));
                                }
                                w.create_element("DisplayUnit")
                                    .with_attributes(attributes)
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                    }
                    Ok(())
                })?;
            w.create_element("LogCategories").write_inner_content(|w| {
                for c in categories::LOG_CATEGORIES {
                    w.create_element("Category")
                        .with_attributes([("name", c.name), ("description", c.description)])
                        .write_empty()?;
                }
                Ok(())
            })?;
            let e = &m.default_experiment;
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
            w.create_element("ModelVariables")
                .write_inner_content(|w| {
                    for (index, (v, start)) in spec.variable.iter().zip(starts).enumerate() {
                        w.write_event(Event::Comment(quick_xml::events::BytesText::new(
                            &format!(" index {} ", index + 1),
                        )))?;
                        let vr = v.vr.to_string();
                        let mut attributes = vec![
                            ("name", v.name.as_str()),
                            ("valueReference", vr.as_str()),
                            ("description", v.description.as_str()),
                            ("causality", v.causality.as_str()),
                            ("variability", v.variability.as_str()),
                        ];
                        if let Some(initial) = initial_of(v) {
                            attributes.push(("initial", initial));
                        }
                        w.create_element("ScalarVariable")
                            .with_attributes(attributes)
                            .write_inner_content(|w| {
                                let min = v.min.map(|x| limit_text(&v.kind, x));
                                let max = v.max.map(|x| limit_text(&v.kind, x));
                                let start = start.map(start_text);
                                let mut attributes: Vec<(&str, &str)> = Vec::new();
                                if let Some(unit) = &v.unit {
                                    attributes.push(("unit", unit));
                                }
                                if let Some(d) = &v.display_unit {
                                    attributes.push(("displayUnit", d));
                                }
                                if let Some(min) = &min {
                                    attributes.push(("min", min));
                                }
                                if let Some(max) = &max {
                                    attributes.push(("max", max));
                                }
                                if let Some(start) = &start {
                                    attributes.push(("start", start));
                                }
                                w.create_element(v.kind.as_str())
                                    .with_attributes(attributes)
                                    .write_empty()?;
                                Ok(())
                            })?;
                    }
                    Ok(())
                })?;
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    let indices = |pred: &dyn Fn(&VariableSpec) -> bool| -> Vec<String> {
                        spec.variable
                            .iter()
                            .enumerate()
                            .filter(|(_, v)| pred(v))
                            .map(|(i, _)| (i + 1).to_string())
                            .collect()
                    };
                    let outputs = indices(&|v| v.causality == "output");
                    w.create_element("Outputs").write_inner_content(|w| {
                        for i in &outputs {
                            w.create_element("Unknown")
                                .with_attribute(("index", i.as_str()))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
                    // Outputs with initial="calculated" and every calculated parameter (FMI 2.0 section 2.2.8).
                    let initial_unknowns = indices(&|v| is_calculated(v));
                    w.create_element("InitialUnknowns")
                        .write_inner_content(|w| {
                            for i in &initial_unknowns {
                                w.create_element("Unknown")
                                    .with_attribute(("index", i.as_str()))
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                    Ok(())
                })?;
            Ok(())
        });
    result.expect("in-memory XML write");
    let mut xml = String::from_utf8(w.into_inner()).expect("XML is UTF-8");
    xml.push('\n');
    xml
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn documentation_html(
    spec: &Spec,
    starts: &[Option<Start>],
    template: &str,
    version: &str,
    guid: &str,
) -> String {
    let mut rows = String::new();
    for (index, (v, start)) in spec.variable.iter().zip(starts).enumerate() {
        let range = match (v.min, v.max) {
            (None, None) => String::new(),
            (lo, hi) => format!(
                "[{}, {}]",
                lo.map_or("-inf".into(), |x| limit_text(&v.kind, x)),
                hi.map_or("+inf".into(), |x| limit_text(&v.kind, x))
            ),
        };
        let display = v
            .display_unit
            .as_ref()
            .and_then(|d| {
                let unit = spec
                    .unit
                    .iter()
                    .find(|u| Some(&u.name) == v.unit.as_ref())?;
                let du = unit.display.iter().find(|x| &x.name == d)?;
                let shown = start.and_then(|s| match s {
                    Start::Real(x) => Some(format!(" = {} {d}", real(x * du.factor + du.offset))),
                    _ => None,
                });
                Some(format!("{d}{}", shown.unwrap_or_default()))
            })
            .unwrap_or_default();
        writeln!(
            rows,
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            index + 1,
            html_escape(&v.name),
            v.vr,
            v.kind,
            v.causality,
            v.variability,
            start.map(start_text).unwrap_or_else(|| "(calculated)".into()),
            html_escape(v.unit.as_deref().unwrap_or("")),
            html_escape(&display),
            html_escape(&range),
        )
        .expect("write to String");
        writeln!(
            rows,
            "<tr class=\"desc\"><td></td><td colspan=\"9\">{}</td></tr>",
            html_escape(&v.description)
        )
        .expect("write to String");
    }
    let e = &spec.model.default_experiment;
    let experiment = format!(
        "start {} s, stop {} s, communication step {} s ({} Hz), relative tolerance {}",
        real(e.start),
        real(e.stop),
        real(e.step),
        (1.0 / e.step).round(),
        real(e.tolerance)
    );
    let categories: String = categories::LOG_CATEGORIES
        .iter()
        .map(|c| {
            format!(
                "<li><code>{}</code>: {}</li>\n",
                c.name,
                html_escape(c.description)
            )
        })
        .collect();
    let mut html = template.to_string();
    for (key, value) in [
        ("{{variables}}", rows.as_str()),
        ("{{default_experiment}}", experiment.as_str()),
        ("{{log_categories}}", categories.as_str()),
        ("{{version}}", version),
        ("{{guid}}", guid),
        (
            "{{model_description}}",
            &html_escape(&spec.model.description),
        ),
    ] {
        assert!(
            html.contains(key),
            "documentation.html has no {key} placeholder"
        );
        html = html.replace(key, value);
    }
    html
}

fn rust_code(spec: &Spec, starts: &[Option<Start>], guid: &str, dir: &Path) -> String {
    let m = &spec.model;
    let mut s = String::new();
    let mut line = |text: String| {
        s.push_str(&text);
        s.push('\n');
    };
    line("// Generated by build.rs from modelDescription/variables.toml. Do not edit.".into());
    line(String::new());
    line("/// `modelIdentifier`: the name of the shared library and of the FMU.".into());
    line(format!(
        "pub const MODEL_IDENTIFIER: &str = {:?};",
        m.identifier
    ));
    line(
        "/// The GUID of modelDescription.xml (SHA-256 of the XML written with an empty guid)."
            .into(),
    );
    line(format!("pub const GUID: &str = {guid:?};"));
    line("/// The complete modelDescription.xml of this FMU.".into());
    line(format!(
        "pub const MODEL_DESCRIPTION_XML: &str = include_str!({:?});",
        dir.join("modelDescription.xml").display().to_string()
    ));
    line("/// documentation/index.html of this FMU.".into());
    line(format!(
        "pub const DOCUMENTATION_HTML: &str = include_str!({:?});",
        dir.join("index.html").display().to_string()
    ));
    let e = &m.default_experiment;
    line("/// The DefaultExperiment of modelDescription.xml.".into());
    line(format!(
        "pub const DEFAULT_EXPERIMENT: crate::fmi2::variable::DefaultExperiment = crate::fmi2::variable::DefaultExperiment {{ start_time: {}, stop_time: {}, tolerance: {}, step_size: {} }};",
        real(e.start), real(e.stop), real(e.tolerance), real(e.step)
    ));
    line(String::new());
    line("/// Value references, one constant per variable, named after it.".into());
    line("pub mod vr {".into());
    for v in &spec.variable {
        let unit = v
            .unit
            .as_deref()
            .map(|u| format!(" \\[{u}\\]"))
            .unwrap_or_default();
        line(format!(
            "    /// `{}`: {}{unit}.",
            v.name,
            v.description.replace('[', "\\[").replace(']', "\\]")
        ));
        line(format!(
            "    pub const {}: crate::fmi2::types::fmi2ValueReference = {};",
            v.name.to_uppercase(),
            v.vr
        ));
    }
    line("}".into());
    line(String::new());
    line("/// Every variable in the order of modelDescription.xml (index = position + 1).".into());
    line(format!(
        "pub static VARIABLES: [crate::fmi2::variable::Variable; {}] = [",
        spec.variable.len()
    ));
    for (v, start) in spec.variable.iter().zip(starts) {
        let kind = match v.kind.as_str() {
            "Real" => "Real",
            "Integer" => "Integer",
            _ => "Boolean",
        };
        let causality = match v.causality.as_str() {
            "parameter" => "Parameter",
            "calculatedParameter" => "CalculatedParameter",
            "input" => "Input",
            _ => "Output",
        };
        let variability = match v.variability.as_str() {
            "fixed" => "Fixed",
            "tunable" => "Tunable",
            "discrete" => "Discrete",
            _ => "Continuous",
        };
        let start = match start {
            None => "crate::fmi2::variable::Start::None".to_string(),
            Some(Start::Real(x)) => format!("crate::fmi2::variable::Start::Real({})", real(*x)),
            Some(Start::Integer(i)) => format!("crate::fmi2::variable::Start::Integer({i})"),
            Some(Start::Boolean(b)) => format!("crate::fmi2::variable::Start::Boolean({b})"),
        };
        let opt = |x: Option<f64>| x.map_or("None".to_string(), |x| format!("Some({})", real(x)));
        let unit = v
            .unit
            .as_ref()
            .map_or("None".to_string(), |u| format!("Some({u:?})"));
        line(format!(
            "    crate::fmi2::variable::Variable {{ name: {:?}, value_reference: {}, kind: crate::fmi2::variable::Kind::{kind}, causality: crate::fmi2::variable::Causality::{causality}, variability: crate::fmi2::variable::Variability::{variability}, start: {start}, min: {}, max: {}, unit: {unit}, description: {:?} }},",
            v.name, v.vr, opt(v.min), opt(v.max), v.description
        ));
    }
    line("];".into());
    line(String::new());
    line("/// What the glue needs to know about this model's interface.".into());
    line("pub static MODEL_INFO: crate::fmi2::variable::ModelInfo = crate::fmi2::variable::ModelInfo { identifier: MODEL_IDENTIFIER, guid: GUID, variables: &VARIABLES, default_experiment: DEFAULT_EXPERIMENT };".into());
    s
}
