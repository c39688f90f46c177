//! Builds the FMUs: `cargo run -p bearing-packaging [-- --features panic-test --out PATH]` builds
//! bearing.fmu; `cargo run -p bearing-packaging -- system` builds bearing.fmu, rotor.fmu and the
//! SSP target/fmu/bearing_rotor.ssp that couples them.
//!
//! Per FMU:
//! 1. `cargo build --release --lib -p <crate>` (the cdylib, release profile); on Linux x86_64
//!    `cargo zigbuild` for glibc 2.17 instead (see linkage.rs),
//! 2. generates modelDescription.xml and documentation/index.html with the same generator and
//!    inputs as the crate's build.rs (the `codegen` crate) and checks that the binary carries
//!    their GUID, so a stale binary or a diverging input is refused,
//! 3. writes target/fmu/<identifier>.fmu (a zip, with fixed timestamps so that the same sources
//!    give the same bytes): modelDescription.xml, binaries/<platform>/<identifier>.<ext>,
//!    documentation/index.html; for the bearing also target/fmu/bearing-fmi3.fmu, the FMI 3.0
//!    FMU of the same binary (FMI 3.0 modelDescription.xml, checked against the binary's
//!    instantiationToken; binaries/<FMI 3.0 platform tuple>/bearing.<ext>).
//!
//! The SSP: ssp/SystemStructure.ssd as SystemStructure.ssd, and resources/bearing.fmu and
//! resources/rotor.fmu, the files the SSD's components name.

#![forbid(unsafe_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use codegen::{Interface, Source};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

mod linkage;
use linkage::{build_release_library, Linkage};

/// FMI 2.0 platform folder, the shared library's file name prefix and extension.
fn platform() -> Result<(&'static str, &'static str, &'static str), String> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok(("linux64", "lib", "so")),
        ("linux", "x86") => Ok(("linux32", "lib", "so")),
        ("macos", _) => Ok(("darwin64", "lib", "dylib")),
        ("windows", "x86_64") => Ok(("win64", "", "dll")),
        (os, arch) => Err(format!("no FMI 2.0 platform name for {os}/{arch}")),
    }
}

/// FMI 3.0 platform tuple (binaries/<tuple>/, section 2.5.1 of the standard).
fn fmi3_platform() -> Result<&'static str, String> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok("x86_64-linux"),
        ("linux", "x86") => Ok("x86-linux"),
        ("linux", "aarch64") => Ok("aarch64-linux"),
        ("macos", "x86_64") => Ok("x86_64-darwin"),
        ("macos", "aarch64") => Ok("aarch64-darwin"),
        ("windows", "x86_64") => Ok("x86_64-windows"),
        (os, arch) => Err(format!("no FMI 3.0 platform tuple for {os}/{arch}")),
    }
}

/// What one FMU is made of: the crate that builds its binary and where its
/// modelDescription/ is. This tool links neither crate: a binary linking both would define the
/// fmi2* symbols twice.
struct FmuSpec {
    /// Cargo package (and library) name.
    crate_name: &'static str,
    /// The crate's directory, relative to the workspace root.
    dir: &'static str,
    /// Whether the binary also exports the FMI 3.0 functions: then <identifier>-fmi3.fmu is
    /// written beside <identifier>.fmu, with the same binary.
    fmi3: bool,
}

const BEARING: FmuSpec = FmuSpec {
    crate_name: "bearing",
    dir: ".",
    fmi3: true,
};

const ROTOR: FmuSpec = FmuSpec {
    crate_name: "rotor",
    dir: "rotor",
    fmi3: false,
};

/// The system structure of bearing_rotor.ssp.
const SYSTEM_STRUCTURE: &str = include_str!("../../ssp/SystemStructure.ssd");

struct Options {
    features: Option<String>,
    out: Option<PathBuf>,
    system: bool,
    linkage: Linkage,
}

fn parse_args() -> Result<Options, String> {
    let mut options = Options {
        features: None,
        out: None,
        system: false,
        linkage: Linkage::default_for_this_machine(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--features" => options.features = Some(args.next().ok_or("--features needs a value")?),
            "--out" => options.out = Some(args.next().ok_or("--out needs a path")?.into()),
            "system" => options.system = true,
            "--host-glibc" => options.linkage = Linkage::Host,
            "-h" | "--help" => {
                println!("usage: bearing-packaging [--features LIST] [--out PATH] [--host-glibc]\n       bearing-packaging system [--out PATH] [--host-glibc]\nbuilds target/fmu/bearing.fmu and bearing-fmi3.fmu (release cdylib, modelDescription.xml, documentation);\nsystem: also target/fmu/rotor.fmu and target/fmu/bearing_rotor.ssp (--out: the .ssp)\non Linux x86_64 the libraries are linked for glibc 2.17 (cargo zigbuild); --host-glibc: for this machine's");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    Ok(options)
}

/// What an FMU of one FMI version holds besides the binary and the documentation.
struct Edition<'a> {
    /// Its modelDescription.xml.
    model_description: &'a str,
    /// The GUID or instantiationToken of that XML, which the binary must contain.
    token: &'a str,
    /// The token and its XML in words, e.g. "the GUID {…} of modelDescription.xml".
    token_name: String,
    /// The folder under binaries/.
    platform: &'a str,
}

impl<'a> Edition<'a> {
    /// The FMI 2.0 FMU: binaries/<FMI 2.0 platform folder>/.
    fn fmi2(interface: &'a Interface, platform: &'a str) -> Self {
        Edition {
            model_description: &interface.model_description,
            token_name: format!("the GUID {} of modelDescription.xml", interface.guid),
            token: &interface.guid,
            platform,
        }
    }

    /// The FMI 3.0 FMU of the same binary: its modelDescription.xml (fmiVersion 3.0), the binary
    /// under the FMI 3.0 platform tuple, the same documentation.
    fn fmi3(interface: &'a Interface) -> Result<Self, String> {
        Ok(Edition {
            model_description: &interface.model_description_fmi3,
            token_name: format!(
                "the instantiationToken {} of the FMI 3.0 modelDescription.xml",
                interface.instantiation_token
            ),
            token: &interface.instantiation_token,
            platform: fmi3_platform()?,
        })
    }
}

fn package(
    interface: &Interface,
    edition: &Edition,
    library: &Path,
    fmu: &Path,
    ext: &str,
) -> Result<(), String> {
    let binary =
        std::fs::read(library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
    // The XML below and the binary must come from the same generator inputs.
    let token = edition.token.as_bytes();
    if !binary.windows(token.len()).any(|w| w == token) {
        return Err(format!(
            "{} does not contain {}: stale build?",
            library.display(),
            edition.token_name
        ));
    }
    let entries: [(String, &[u8]); 3] = [
        (
            "modelDescription.xml".into(),
            edition.model_description.as_bytes(),
        ),
        (
            format!(
                "binaries/{}/{}.{ext}",
                edition.platform,
                interface.identifier()
            ),
            &binary,
        ),
        (
            "documentation/index.html".into(),
            interface.documentation.as_bytes(),
        ),
    ];
    write_zip(fmu, &entries)
}

/// bearing.fmu -> bearing-fmi3.fmu, beside it.
fn fmi3_path(fmu: &Path) -> PathBuf {
    let stem = fmu
        .file_stem()
        .map_or("fmu".into(), |s| s.to_string_lossy());
    fmu.with_file_name(format!("{stem}-fmi3.fmu"))
}

/// A zip with fixed timestamps and permissions: the same inputs give the same bytes.
fn write_zip(path: &Path, entries: &[(String, &[u8])]) -> Result<(), String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .and_then(|()| zip.write_all(bytes).map_err(Into::into))
            .map_err(|e| format!("cannot write {name} into {}: {e}", path.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("cannot finish {}: {e}", path.display()))?;
    Ok(())
}

/// Builds one FMU's binary and writes target/fmu/<identifier>.fmu (or `out`); returns the path
/// and the modelIdentifier.
fn build_fmu(
    spec: &FmuSpec,
    root: &Path,
    target: &Path,
    features: Option<&str>,
    linkage: Linkage,
    out: Option<PathBuf>,
) -> Result<(PathBuf, String), String> {
    let (folder, prefix, ext) = platform()?;
    let interface = Interface::generate(&Source {
        model_dir: root.join(spec.dir),
        crate_name: spec.crate_name.into(),
        // Every crate of the workspace has the workspace's version.
        version: env!("CARGO_PKG_VERSION").into(),
    })
    .map_err(|e| e.to_string())?;
    let library = build_release_library(root, target, spec.crate_name, features, linkage)?
        .join(format!("{prefix}{}.{ext}", spec.crate_name));
    let identifier = interface.identifier().to_string();
    let fmu = out.unwrap_or_else(|| target.join("fmu").join(format!("{identifier}.fmu")));
    package(
        &interface,
        &Edition::fmi2(&interface, folder),
        &library,
        &fmu,
        ext,
    )?;
    report(&fmu, &format!("GUID {}", interface.guid));
    if spec.fmi3 {
        let fmu3 = fmi3_path(&fmu);
        package(
            &interface,
            &Edition::fmi3(&interface)?,
            &library,
            &fmu3,
            ext,
        )?;
        report(
            &fmu3,
            &format!(
                "FMI 3.0, instantiationToken {}",
                interface.instantiation_token
            ),
        );
    }
    Ok((fmu, identifier))
}

fn report(path: &Path, what: &str) {
    let size = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    println!("wrote {} ({size} bytes, {what})", path.display());
}

fn run() -> Result<PathBuf, String> {
    let options = parse_args()?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("packaging/ has no parent")?
        .to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|t| if t.is_absolute() { t } else { root.join(t) })
        .unwrap_or_else(|| root.join("target"));
    if !options.system {
        return build_fmu(
            &BEARING,
            &root,
            &target,
            options.features.as_deref(),
            options.linkage,
            options.out,
        )
        .map(|(fmu, _)| fmu);
    }
    // One crate per cargo run, each packaged right after its build.
    let mut entries: Vec<(String, Vec<u8>)> = vec![(
        "SystemStructure.ssd".into(),
        SYSTEM_STRUCTURE.as_bytes().to_vec(),
    )];
    for spec in [&BEARING, &ROTOR] {
        let features = if spec.crate_name == "bearing" {
            options.features.as_deref()
        } else {
            None
        };
        let (fmu, identifier) = build_fmu(spec, &root, &target, features, options.linkage, None)?;
        let bytes =
            std::fs::read(&fmu).map_err(|e| format!("cannot read {}: {e}", fmu.display()))?;
        entries.push((format!("resources/{identifier}.fmu"), bytes));
    }
    let ssp = options
        .out
        .unwrap_or_else(|| target.join("fmu").join("bearing_rotor.ssp"));
    let borrowed: Vec<(String, &[u8])> = entries
        .iter()
        .map(|(name, bytes)| (name.clone(), bytes.as_slice()))
        .collect();
    write_zip(&ssp, &borrowed)?;
    Ok(ssp)
}

fn main() -> ExitCode {
    match run() {
        Ok(path) => {
            if path.extension().is_some_and(|e| e == "ssp") {
                report(
                    &path,
                    "SystemStructure.ssd, resources/bearing.fmu, resources/rotor.fmu",
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bearing-packaging: {e}");
            ExitCode::FAILURE
        }
    }
}
