//! The generator on small specs written here and on the two models' real files.

use super::*;

const TEMPLATE: &str = "{{style}} {{heading}} {{default_experiment}}\n{{interface}}\n";

/// The `[model]` table of the specs here.
const MODEL: &str = r#"
[model]
name = "m"
identifier = "m"
description = "a test model"
author = "a"
license = "MIT"
[model.default_experiment]
start = 0.0
stop = 1.0
step = 0.001
tolerance = 1e-6
"#;

/// A spec with one of each causality; `extra` is appended to the last variable's table.
fn spec(extra: &str) -> String {
    format!(
        r#"{MODEL}[[unit]]
name = "m"
base = {{ m = 1 }}
display = [{{ name = "mm", factor = 1000.0 }}]
[[variable]]
name = "length"
vr = 1
type = "Real"
causality = "parameter"
variability = "fixed"
start = 0.5
min = 0.0
unit = "m"
display_unit = "mm"
description = "a length"
[[variable]]
name = "count"
vr = 2
type = "Integer"
causality = "input"
variability = "discrete"
start = 3
min = 0
max = 10
description = "a count"
[[variable]]
name = "position"
vr = 3
type = "Real"
causality = "output"
variability = "continuous"
unit = "m"
description = "a position"
{extra}
"#
    )
}

/// A spec with an array (FMI 3.0 only) sized by a parameter; `extra` is appended.
fn array_spec(extra: &str) -> String {
    format!(
        r#"{MODEL}[[unit]]
name = "N"
base = {{ kg = 1, m = 1, s = -2 }}
[[variable]]
name = "count"
vr = 2
type = "Integer"
causality = "parameter"
variability = "fixed"
start = 3
min = 1
max = 8
description = "how many"
[[variable]]
name = "forces"
vr = 3
type = "Real"
causality = "output"
variability = "continuous"
unit = "N"
dimension = "count"
description = "one force each"
[[variable]]
name = "on"
vr = 4
type = "Boolean"
causality = "parameter"
variability = "fixed"
start = true
description = "a switch"
{extra}
"#
    )
}

/// Asserts that `text` contains each of `parts`, naming the first one it lacks.
fn assert_contains(text: &str, parts: &[&str]) {
    for part in parts {
        assert!(text.contains(part), "no {part:?} in:\n{text}");
    }
}

fn generate(spec_text: &str) -> Result<Interface, SpecError> {
    Interface::from_text(spec_text, TEMPLATE, "testcrate", "1.2.3")
}

fn refusal(extra: &str) -> SpecError {
    generate(&spec(extra)).expect_err("must be refused")
}

#[test]
fn the_xml_has_every_variable_the_structure_and_names_the_generating_crate() {
    let interface = generate(&spec("")).expect("valid");
    let xml = &interface.model_description;
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"));
    assert_eq!(xml.matches("<ScalarVariable").count(), 3);
    assert_contains(
        xml,
        &[
            "generationTool=\"testcrate 1.2.3 (codegen, from modelDescription/variables.toml, 3 variables)\"",
            "<Integer min=\"0\" max=\"10\" start=\"3\"/>",
            "<Real unit=\"m\" displayUnit=\"mm\" min=\"0.0\" start=\"0.5\"/>",
            "initial=\"exact\"",
            "<Outputs>\n      <Unknown index=\"3\"/>",
            "<BaseUnit m=\"1\"/>",
            &format!("guid=\"{}\"", interface.guid),
        ],
    );
    assert_eq!(xml.matches("<Category ").count(), 6);
}

#[test]
fn the_guid_is_the_hash_of_the_unguided_xml_and_follows_every_change() {
    let a = generate(&spec("")).unwrap();
    let b = generate(&spec("")).unwrap();
    assert_eq!(a.guid, b.guid);
    let unguided = a.model_description.replace(&a.guid, "");
    assert_eq!(guid_of(&unguided), a.guid);
    let other_version = Interface::from_text(&spec(""), TEMPLATE, "testcrate", "1.2.4").unwrap();
    assert_ne!(other_version.guid, a.guid);
    let other_crate = Interface::from_text(&spec(""), TEMPLATE, "other", "1.2.3").unwrap();
    assert_ne!(other_crate.guid, a.guid);
    let g = &a.guid;
    assert_eq!(g.len(), 38);
    assert_eq!(g.matches('-').count(), 4);
}

#[test]
fn the_documentation_fills_every_placeholder() {
    let interface = generate(&spec("")).unwrap();
    let html = &interface.documentation;
    assert!(!html.contains("{{"));
    assert!(html.contains(&format!(
        "<h1>m.fmu</h1>\n<p>a test model.</p>\n<p>FMI 2.0 Co-Simulation, version 1.2.3, GUID <code>{}</code>.",
        interface.guid
    )));
    assert!(html.contains("<code>length</code>"));
    assert!(html.contains("mm = 500.0 mm"));
    assert!(html.contains("(calculated)"));
    assert!(html.contains("1000 Hz"));
    let missing = Interface::from_text(&spec(""), "{{interface}}\n", "c", "1");
    assert_eq!(missing.unwrap_err().subject, "documentation.html");
}

#[test]
fn the_rust_code_has_a_constant_per_variable_and_each_versions_table() {
    let dir = Path::new("/out/m");
    let scalars = generate(&spec("")).unwrap();
    let arrays = generate(&array_spec("")).unwrap();
    let guid = format!("pub const GUID: &str = {:?};", scalars.guid);
    let expected: [(String, &[&str]); 2] = [
        (
            rust::rust_code(&scalars.checked, &scalars.guid, dir),
            &[
                "pub const LENGTH: ::fmu_core::ValueReference = 1;",
                "pub const POSITION: ::fmu_core::ValueReference = 3;",
                "pub static VARIABLES: [::fmu_core::Variable; 3] = [",
                "causality: ::fmu_core::Causality::Input",
                "start: ::fmu_core::Start::Integer(3)",
                "include_str!(\"/out/m/modelDescription.xml\")",
                &guid,
            ],
        ),
        // FMI 3.0: time first, the structural parameter, the array with its dimension.
        (
            fmi3::rust_code(&arrays.checked, &arrays.instantiation_token, dir),
            &[
                "pub static FMI3_VARIABLES: [::fmi3::Variable; 4]",
                "name: \"time\", value_reference: 0, kind: ::fmi3::Kind::Float64, causality: ::fmi3::Causality::Independent",
                "name: \"count\", value_reference: 2, kind: ::fmi3::Kind::UInt64, causality: ::fmi3::Causality::StructuralParameter",
                "name: \"forces\", value_reference: 3, kind: ::fmi3::Kind::Float64, causality: ::fmi3::Causality::Output, variability: ::fmi3::Variability::Continuous, has_start: false, min: None, max: None, dimension: Some(2)",
                "include_str!(\"/out/m/modelDescription-fmi3.xml\")",
            ],
        ),
    ];
    for (code, parts) in expected {
        assert_contains(&code, parts);
    }
}

#[test]
fn inconsistent_specs_are_refused_naming_the_variable_and_the_problem() {
    let duplicate_vr = "[[variable]]\nname = \"other\"\nvr = 3\ntype = \"Real\"\ncausality = \"output\"\nvariability = \"continuous\"\ndescription = \"x\"";
    let e = refusal(duplicate_vr);
    assert_eq!(e.subject, "variable other");
    assert!(e.problem.contains("value reference 3 used twice"));

    let calculated_with_start = "[[variable]]\nname = \"out2\"\nvr = 4\ntype = \"Real\"\ncausality = \"output\"\nvariability = \"continuous\"\nstart = 1.0\ndescription = \"x\"";
    assert!(refusal(calculated_with_start)
        .problem
        .contains("calculated values must not have one"));

    let undeclared_unit = "[[variable]]\nname = \"v\"\nvr = 4\ntype = \"Real\"\ncausality = \"input\"\nvariability = \"continuous\"\nstart = 1.0\nunit = \"s\"\ndescription = \"x\"";
    assert_eq!(refusal(undeclared_unit).problem, "unit s is not declared");

    let continuous_integer = "[[variable]]\nname = \"n\"\nvr = 4\ntype = \"Integer\"\ncausality = \"input\"\nvariability = \"continuous\"\nstart = 1\ndescription = \"x\"";
    assert_eq!(
        refusal(continuous_integer).problem,
        "only Real variables can be continuous"
    );

    let start_above_max = "[[variable]]\nname = \"n\"\nvr = 4\ntype = \"Integer\"\ncausality = \"input\"\nvariability = \"discrete\"\nstart = 11\nmax = 10\ndescription = \"x\"";
    assert_eq!(refusal(start_above_max).problem, "start 11 above max");

    let input_parameter = "[[variable]]\nname = \"p\"\nvr = 4\ntype = \"Real\"\ncausality = \"input\"\nvariability = \"fixed\"\nstart = 1.0\ndescription = \"x\"";
    assert!(refusal(input_parameter)
        .problem
        .contains("is not supported"));

    let bad_identifier = spec("").replace("identifier = \"m\"", "identifier = \"2m\"");
    assert_eq!(
        generate(&bad_identifier).unwrap_err().subject,
        "model.identifier"
    );

    let unknown_field = spec("").replace("author = \"a\"", "author = \"a\"\ncolour = \"red\"");
    assert_eq!(
        generate(&unknown_field).unwrap_err().subject,
        "variables.toml"
    );
}

#[test]
fn the_models_own_specs_pass_and_name_their_crates() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (dir, crate_name, identifier) in [
        (root.clone(), "bearing", "bearing"),
        (root.join("rotor"), "rotor", "rotor"),
    ] {
        let source = Source {
            model_dir: dir,
            crate_name: crate_name.into(),
            version: "0.1.0".into(),
        };
        let interface = Interface::generate(&source).expect("the model's spec is valid");
        assert_eq!(interface.identifier(), identifier);
        assert!(interface
            .model_description
            .contains(&format!("generationTool=\"{crate_name} 0.1.0 (codegen")));
    }
}

// FMI 3.0

#[test]
fn fmi3_xml_has_time_the_structural_parameter_and_the_array() {
    let i = generate(&array_spec("")).unwrap();
    assert_contains(
        &i.model_description_fmi3,
        &[
            r#"fmiVersion="3.0""#,
            &format!(r#"instantiationToken="{}""#, i.instantiation_token),
            r#"<Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>"#,
            r#"<UInt64 name="count" valueReference="2" description="how many" causality="structuralParameter" variability="fixed" initial="exact" min="1" max="8" start="3"/>"#,
            r#"<Dimension valueReference="2"/>"#,
            r#"<Boolean name="on""#,
            r#"<Output valueReference="3"/>"#,
            r#"<InitialUnknown valueReference="3"/>"#,
            r#"canHandleVariableCommunicationStepSize="true""#,
        ],
    );
    // FMI 2.0 has no arrays: the array is left out, the size stays a parameter.
    let fmi2 = &i.model_description;
    assert!(!fmi2.contains("forces"));
    assert!(fmi2.contains(
        r#"name="count" valueReference="2" description="how many" causality="parameter""#
    ));
    assert!(fmi2.contains("<!-- index 2 -->") && !fmi2.contains("<!-- index 3 -->"));
}

#[test]
fn the_token_is_the_hash_of_the_untokened_fmi3_xml() {
    let i = generate(&array_spec("")).unwrap();
    let untokened = i.model_description_fmi3.replace(&i.instantiation_token, "");
    assert_eq!(guid_of(&untokened), i.instantiation_token);
    assert_ne!(i.instantiation_token, i.guid);
}

#[test]
fn bad_arrays_and_value_reference_0_are_refused() {
    let with_array = |dimension: &str| {
        array_spec(&format!(
            "[[variable]]\nname = \"more\"\nvr = 5\ntype = \"Real\"\ncausality = \"output\"\nvariability = \"continuous\"\ndimension = \"{dimension}\"\ndescription = \"x\"\n"
        ))
    };
    let e = generate(&with_array("nothing")).unwrap_err();
    assert_eq!(e.problem, "dimension nothing is not a variable");
    let e = generate(&with_array("on")).unwrap_err();
    assert!(
        e.problem.contains("must be a fixed Integer parameter"),
        "{e}"
    );
    let e = generate(&array_spec("").replace("vr = 4", "vr = 0")).unwrap_err();
    assert_eq!(e.subject, "variable on");
    assert!(e.problem.contains("value reference 0"));
    let input_array = array_spec("").replace(
        "causality = \"output\"",
        "causality = \"input\"\nstart = 1.0",
    );
    assert!(generate(&input_array)
        .unwrap_err()
        .problem
        .contains("only Real outputs can be arrays"));
}
