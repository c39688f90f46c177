//! Builds the FMU: `cargo run -p bearing-packaging [-- --features panic-test --out PATH]`.
//!
//! 1. `cargo build --release --lib -p bearing` (the cdylib, release profile),
//! 2. checks that the binary carries the GUID of the modelDescription.xml build.rs generated,
//! 3. writes target/fmu/bearing.fmu (a zip, with fixed timestamps so that the same sources give
//!    the same bytes): modelDescription.xml, binaries/<platform>/bearing.<ext>,
//!    documentation/index.html.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use bearing::fmi2::bearing::variables::{
    DOCUMENTATION_HTML, GUID, MODEL_DESCRIPTION_XML, MODEL_IDENTIFIER,
};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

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

struct Options {
    features: Option<String>,
    out: Option<PathBuf>,
}

fn parse_args() -> Result<Options, String> {
    let mut options = Options {
        features: None,
        out: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--features" => options.features = Some(args.next().ok_or("--features needs a value")?),
            "--out" => options.out = Some(args.next().ok_or("--out needs a path")?.into()),
            "-h" | "--help" => {
                println!("usage: bearing-packaging [--features LIST] [--out PATH]\nbuilds target/fmu/bearing.fmu (release cdylib, modelDescription.xml, documentation)");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    Ok(options)
}

fn build(root: &Path, features: Option<&str>) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .current_dir(root)
        .args(["build", "--release", "--lib", "-p", "bearing"]);
    if let Some(f) = features {
        command.args(["--features", f]);
    }
    let status = command
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo build --release failed ({status})"))
    }
}

fn package(library: &Path, fmu: &Path, folder: &str, ext: &str) -> Result<(), String> {
    let binary =
        std::fs::read(library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
    // The XML below and the binary must come from the same build.rs run.
    if !binary.windows(GUID.len()).any(|w| w == GUID.as_bytes()) {
        return Err(format!(
            "{} does not contain the GUID {GUID} of modelDescription.xml: stale build?",
            library.display()
        ));
    }
    if let Some(dir) = fmu.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file =
        std::fs::File::create(fmu).map_err(|e| format!("cannot create {}: {e}", fmu.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    let entries: [(String, &[u8]); 3] = [
        (
            "modelDescription.xml".into(),
            MODEL_DESCRIPTION_XML.as_bytes(),
        ),
        (
            format!("binaries/{folder}/{MODEL_IDENTIFIER}.{ext}"),
            &binary,
        ),
        (
            "documentation/index.html".into(),
            DOCUMENTATION_HTML.as_bytes(),
        ),
    ];
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .and_then(|()| zip.write_all(bytes).map_err(Into::into))
            .map_err(|e| format!("cannot write {name} into {}: {e}", fmu.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("cannot finish {}: {e}", fmu.display()))?;
    Ok(())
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
    let (folder, prefix, ext) = platform()?;
    build(&root, options.features.as_deref())?;
    let library = target
        .join("release")
        .join(format!("{prefix}bearing.{ext}"));
    let fmu = options
        .out
        .unwrap_or_else(|| target.join("fmu").join(format!("{MODEL_IDENTIFIER}.fmu")));
    package(&library, &fmu, folder, ext)?;
    Ok(fmu)
}

fn main() -> ExitCode {
    match run() {
        Ok(fmu) => {
            let size = std::fs::metadata(&fmu).map(|m| m.len()).unwrap_or(0);
            println!("wrote {} ({size} bytes, GUID {GUID})", fmu.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bearing-packaging: {e}");
            ExitCode::FAILURE
        }
    }
}
