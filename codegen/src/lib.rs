//! Generates an FMU's interface from its modelDescription/variables.toml, the single source of
//! every FMI variable:
//!
//! - `modelDescription.xml` (FMI 2.0 Co-Simulation, written with quick-xml: [`xml`]),
//! - `index.html`, the documentation/index.html of the FMU, from the model's
//!   modelDescription/documentation.html template ([`html`]),
//! - `variables.rs`, for `include!` in the model's FMU binding: value-reference constants, the
//!   variable table and the GUID, typed by `fmu_core` ([`rust`]),
//! - `modelDescription-fmi3.xml` and `variables_fmi3.rs`: the same interface for FMI 3.0 and the
//!   `fmi3` glue's table, with its instantiationToken ([`fmi3`]).
//!
//! The GUID is the SHA-256 of the modelDescription.xml written with an empty `guid` attribute, so
//! any change of a variable, a unit or the version gives a new GUID, and the binary (which checks
//! it in fmi2Instantiate) and the XML can never disagree.
//!
//! A model's build.rs is one call: `codegen::build_script()`, which writes into
//! `$OUT_DIR/<modelIdentifier>/` and nothing outside OUT_DIR. The packaging tool calls
//! [`Interface::generate`] for the same text.

#![forbid(unsafe_code)]

pub mod fmi3;
pub mod html;
pub mod rust;
pub mod spec;
pub mod text;
pub mod xml;

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};
use thiserror::Error;

use spec::Checked;

/// What is wrong with a model's interface files: the subject ("variable load_x", "unit m",
/// "default_experiment", a path) and the problem.
#[derive(Debug, Error, PartialEq)]
#[error("{subject}: {problem}")]
pub struct SpecError {
    pub subject: String,
    pub problem: String,
}

impl SpecError {
    /// A refusal of `subject`.
    pub fn new(subject: impl Into<String>, problem: impl Into<String>) -> SpecError {
        SpecError {
            subject: subject.into(),
            problem: problem.into(),
        }
    }
}

/// Which model, and which crate builds it.
#[derive(Clone, Debug)]
pub struct Source {
    /// The directory that holds modelDescription/variables.toml and
    /// modelDescription/documentation.html (the model crate's root).
    pub model_dir: PathBuf,
    /// The crate that builds the FMU binary (named in `generationTool`).
    pub crate_name: String,
    /// Its version: the FMU's `version` and part of the GUID.
    pub version: String,
}

impl Source {
    /// modelDescription/variables.toml.
    pub fn spec_path(&self) -> PathBuf {
        self.model_dir.join("modelDescription/variables.toml")
    }

    /// modelDescription/documentation.html.
    pub fn template_path(&self) -> PathBuf {
        self.model_dir.join("modelDescription/documentation.html")
    }
}

/// A model's generated interface.
#[derive(Debug)]
pub struct Interface {
    /// The checked spec, start values typed.
    pub checked: Checked,
    /// The GUID, `{8-4-4-4-12}` hex.
    pub guid: String,
    /// modelDescription.xml.
    pub model_description: String,
    /// documentation/index.html.
    pub documentation: String,
    /// The FMI 3.0 instantiationToken, `{8-4-4-4-12}` hex.
    pub instantiation_token: String,
    /// The FMI 3.0 modelDescription.xml.
    pub model_description_fmi3: String,
}

impl Interface {
    /// Reads and checks the model's files and generates the XML and the documentation.
    pub fn generate(source: &Source) -> Result<Interface, SpecError> {
        let read = |path: &Path| {
            std::fs::read_to_string(path).map_err(|e| {
                SpecError::new(path.display().to_string(), format!("cannot read: {e}"))
            })
        };
        let spec_text = read(&source.spec_path())?;
        let template = read(&source.template_path())?;
        Interface::from_text(&spec_text, &template, &source.crate_name, &source.version)
    }

    /// As [`Interface::generate`], from the files' text.
    pub fn from_text(
        spec_text: &str,
        template: &str,
        crate_name: &str,
        version: &str,
    ) -> Result<Interface, SpecError> {
        let checked = spec::check(spec::parse(spec_text)?)?;
        let tool = generation_tool(crate_name, version, checked.spec.variable.len());
        // Each version's token is the hash of its XML written with an empty token.
        let tokened = |fmi: &xml::FmiVersion| {
            let token = guid_of(&xml::model_description_xml(
                &checked, fmi, version, &tool, "",
            ));
            let xml = xml::model_description_xml(&checked, fmi, version, &tool, &token);
            (token, xml)
        };
        let (guid, model_description) = tokened(&xml::FMI_2_0);
        let (instantiation_token, model_description_fmi3) = tokened(&fmi3::FMI_3_0);
        let documentation = html::documentation_html(&checked, template, version, &guid)?;
        Ok(Interface {
            checked,
            guid,
            model_description,
            documentation,
            instantiation_token,
            model_description_fmi3,
        })
    }

    /// modelIdentifier.
    pub fn identifier(&self) -> &str {
        &self.checked.spec.model.identifier
    }

    /// Writes modelDescription.xml, index.html, variables.rs, modelDescription-fmi3.xml and
    /// variables_fmi3.rs into `out_dir/<identifier>/`.
    pub fn write(&self, out_dir: &Path) -> std::io::Result<PathBuf> {
        let dir = out_dir.join(self.identifier());
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join("modelDescription.xml"), &self.model_description)?;
        std::fs::write(dir.join("index.html"), &self.documentation)?;
        std::fs::write(
            dir.join("variables.rs"),
            rust::rust_code(&self.checked, &self.guid, &dir),
        )?;
        std::fs::write(
            dir.join("modelDescription-fmi3.xml"),
            &self.model_description_fmi3,
        )?;
        std::fs::write(
            dir.join("variables_fmi3.rs"),
            fmi3::rust_code(&self.checked, &self.instantiation_token, &dir),
        )?;
        Ok(dir)
    }
}

/// The `generationTool` attribute: the crate and version that generated the XML.
pub fn generation_tool(crate_name: &str, version: &str, n_variables: usize) -> String {
    format!("{crate_name} {version} (codegen, from modelDescription/variables.toml, {n_variables} variables)")
}

/// `{8-4-4-4-12}` from the first 16 bytes of the SHA-256 of `xml`.
pub fn guid_of(xml: &str) -> String {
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

/// The whole build script of a model crate: generates its interface into
/// `$OUT_DIR/<modelIdentifier>/` from `$CARGO_MANIFEST_DIR/modelDescription/`. A refused spec
/// fails the build with the subject and the problem.
pub fn build_script() {
    let env = |name: &str| std::env::var(name).unwrap_or_else(|_| panic!("{name} is not set"));
    let source = Source {
        model_dir: PathBuf::from(env("CARGO_MANIFEST_DIR")),
        crate_name: env("CARGO_PKG_NAME"),
        version: env("CARGO_PKG_VERSION"),
    };
    println!("cargo:rerun-if-changed=build.rs");
    for file in [source.spec_path(), source.template_path()] {
        println!("cargo:rerun-if-changed={}", file.display());
    }
    let interface = Interface::generate(&source).unwrap_or_else(|e| panic!("{e}"));
    let out_dir = PathBuf::from(env("OUT_DIR"));
    if let Err(e) = interface.write(&out_dir) {
        panic!("cannot write into {}: {e}", out_dir.display());
    }
}

#[cfg(test)]
mod tests;
