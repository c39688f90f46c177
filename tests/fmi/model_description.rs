//! The generated interface: modelDescription.xml has exactly the variables of MODEL.md sections 12
//! and 13 with units and descriptions, the GUID is the hash of the XML, the value-reference constants
//! and the table agree, and documentation/index.html lists every variable.

use bearing::fmu::variables::{
    vr, DEFAULT_EXPERIMENT, DOCUMENTATION_HTML, GUID, MODEL_DESCRIPTION_XML, MODEL_IDENTIFIER,
    VARIABLES,
};
use fmi2::{Causality, Kind, Variability};
use sha2::{Digest, Sha256};

const INPUTS: [&str; 4] = ["load_x", "load_y", "shaft_speed", "defect_width"];
const PARAMETERS: [&str; 32] = [
    "ball_count",
    "ball_diameter",
    "pitch_diameter",
    "bore_diameter",
    "contact_angle",
    "radial_clearance",
    "groove_conformity_inner",
    "groove_conformity_outer",
    "contact_stiffness_override",
    "inner_ring_mass",
    "damping",
    "eccentricity",
    "defect_depth",
    "defect_start_angle",
    "ball_start_angle",
    "paper_defect_angle",
    "start_at_equilibrium",
    "solver",
    "newmark_step",
    // Section 13.
    "defect_location",
    "outer_defect_angle",
    "ball_defect_start_angle",
    "housing",
    "housing_mass",
    "housing_stiffness",
    "housing_damping",
    "sensor_frequency",
    "sensor_damping_ratio",
    "sensor_direction",
    "slip",
    "seed",
    "sensor_noise",
];
const OUTPUTS: [&str; 21] = [
    "x",
    "y",
    "vx",
    "vy",
    "ax",
    "ay",
    "contact_force_x",
    "contact_force_y",
    "contact_force",
    "max_ball_load",
    "loaded_balls",
    "defect_excitation",
    "shaft_angle",
    "cage_angle",
    "bpfi",
    "bpfo",
    "ftf",
    "bsf",
    // Section 13.
    "housing_x",
    "housing_y",
    "sensor_acceleration",
];

fn names(causality: Causality) -> Vec<&'static str> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == causality)
        .map(|v| v.name)
        .collect()
}

#[test]
fn the_variables_are_exactly_those_of_model_md() {
    assert_eq!(MODEL_IDENTIFIER, "bearing");
    assert_eq!(names(Causality::Input), INPUTS);
    assert_eq!(names(Causality::Parameter), PARAMETERS);
    assert_eq!(names(Causality::CalculatedParameter), ["contact_stiffness"]);
    assert_eq!(names(Causality::Output), OUTPUTS);
    for v in VARIABLES.iter() {
        assert!(!v.description.is_empty(), "{}", v.name);
        assert!(MODEL_DESCRIPTION_XML.contains(&format!("name=\"{}\"", v.name)));
        let integer = [
            "ball_count",
            "solver",
            "loaded_balls",
            "defect_location",
            "seed",
        ]
        .contains(&v.name);
        let boolean = ["paper_defect_angle", "start_at_equilibrium", "housing"].contains(&v.name);
        let expected = if integer {
            Kind::Integer
        } else if boolean {
            Kind::Boolean
        } else {
            Kind::Real
        };
        assert_eq!(v.kind, expected, "{}", v.name);
        if v.causality == Causality::Parameter {
            assert_eq!(v.variability, Variability::Fixed, "{}", v.name);
        }
    }
    let unit = |name: &str| VARIABLES.iter().find(|v| v.name == name).unwrap().unit;
    assert_eq!(unit("shaft_speed"), Some("rad/s"));
    assert_eq!(unit("ax"), Some("m/s2"));
    assert_eq!(unit("contact_stiffness"), Some("N/m1.5"));
    assert!(
        MODEL_DESCRIPTION_XML.contains(r#"<DisplayUnit name="rpm" factor="9.549296585513721"/>"#)
    );
    assert!(MODEL_DESCRIPTION_XML.contains(r#"<DisplayUnit name="µm" factor="1000000.0"/>"#));
    assert!(
        MODEL_DESCRIPTION_XML.contains(r#"unit="m" displayUnit="mm" min="0.0" start="0.0001778""#)
    );
}

#[test]
fn value_reference_constants_match_the_table_and_are_unique() {
    let mut seen = std::collections::HashSet::new();
    for v in VARIABLES.iter() {
        assert!(seen.insert(v.value_reference), "{}", v.name);
    }
    let lookup = |name: &str| {
        VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .value_reference
    };
    assert_eq!(vr::LOAD_X, lookup("load_x"));
    assert_eq!(vr::DEFECT_WIDTH, lookup("defect_width"));
    assert_eq!(vr::CONTACT_STIFFNESS, lookup("contact_stiffness"));
    assert_eq!(vr::BSF, lookup("bsf"));
}

#[test]
fn the_guid_is_the_hash_of_the_xml() {
    let unguided = MODEL_DESCRIPTION_XML.replace(&format!("guid=\"{GUID}\""), "guid=\"\"");
    assert_ne!(unguided, MODEL_DESCRIPTION_XML);
    let hex: String = Sha256::digest(unguided.as_bytes())
        .iter()
        .take(16)
        .map(|b| format!("{b:02x}"))
        .collect();
    // {8-4-4-4-12} hex digits: the first 16 bytes of the hash.
    let groups: Vec<&str> = GUID
        .strip_prefix('{')
        .and_then(|g| g.strip_suffix('}'))
        .expect("braces")
        .split('-')
        .collect();
    let lengths: Vec<usize> = groups.iter().map(|g| g.len()).collect();
    assert_eq!(lengths, [8, 4, 4, 4, 12], "{GUID}");
    assert_eq!(groups.concat(), hex, "{GUID}");
}

#[test]
fn default_experiment_and_capabilities() {
    assert_eq!(DEFAULT_EXPERIMENT.start_time, 0.0);
    assert_eq!(DEFAULT_EXPERIMENT.stop_time, 0.08);
    assert_eq!(DEFAULT_EXPERIMENT.step_size, 1.0 / 12000.0);
    assert_eq!(DEFAULT_EXPERIMENT.tolerance, 1e-6);
    for flag in [
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canGetAndSetFMUstate=\"true\"",
        "canSerializeFMUstate=\"true\"",
        "canBeInstantiatedOnlyOncePerProcess=\"false\"",
        "modelIdentifier=\"bearing\"",
    ] {
        assert!(MODEL_DESCRIPTION_XML.contains(flag), "{flag}");
    }
}

#[test]
fn model_structure_lists_outputs_and_initial_unknowns_by_one_based_index() {
    let index = |name: &str| VARIABLES.iter().position(|v| v.name == name).unwrap() + 1;
    let section = |tag: &str| {
        let start = MODEL_DESCRIPTION_XML.find(&format!("<{tag}>")).unwrap();
        let end = MODEL_DESCRIPTION_XML.find(&format!("</{tag}>")).unwrap();
        MODEL_DESCRIPTION_XML[start..end]
            .split("index=\"")
            .skip(1)
            .map(|s| s[..s.find('"').unwrap()].parse::<usize>().unwrap())
            .collect::<Vec<_>>()
    };
    let outputs: Vec<usize> = OUTPUTS.iter().map(|n| index(n)).collect();
    assert_eq!(section("Outputs"), outputs);
    let mut initial = vec![index("contact_stiffness")];
    initial.extend(&outputs);
    assert_eq!(section("InitialUnknowns"), initial);
}

#[test]
fn the_documentation_lists_every_variable_and_the_equations() {
    for v in VARIABLES.iter() {
        assert!(
            DOCUMENTATION_HTML.contains(&format!("<code>{}</code>", v.name)),
            "{}",
            v.name
        );
    }
    assert!(DOCUMENTATION_HTML.contains(GUID));
    assert!(DOCUMENTATION_HTML.contains("M x'' + C x' + F_cx = F_x + M e omega^2 cos(theta_s)"));
    assert!(
        DOCUMENTATION_HTML.contains("rpm = 1797"),
        "display value of the start speed"
    );
    assert!(
        !DOCUMENTATION_HTML.contains("{{"),
        "every placeholder filled"
    );
}
