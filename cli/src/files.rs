//! Writing the commands' output files; every error names the file.

use std::io::Write;
use std::path::Path;

use bearing::signal::Spectrum;
use serde::Serialize;

use crate::error::CliError;

/// Writes `text` to `path`.
pub fn write_text(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|e| CliError::io(path, e))
}

/// Writes `report` as pretty-printed JSON.
pub fn write_json(path: &Path, report: &impl Serialize) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(report).expect("a report is plain data");
    write_text(path, &text)
}

/// Writes spectra sharing one frequency grid as CSV: `frequency_hz` then one column per spectrum.
pub fn write_spectrum_csv(path: &Path, columns: &[(&str, &Spectrum)]) -> Result<(), CliError> {
    let io = |e| CliError::io(path, e);
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    let names: Vec<&str> = columns.iter().map(|c| c.0).collect();
    writeln!(out, "frequency_hz,{}", names.join(",")).map_err(io)?;
    let Some((_, first)) = columns.first() else {
        return out.flush().map_err(io);
    };
    debug_assert!(columns
        .iter()
        .all(|(_, s)| s.amplitudes.len() == first.amplitudes.len()));
    for k in 0..first.amplitudes.len() {
        write!(out, "{:e}", first.frequency(k)).map_err(io)?;
        for (_, s) in columns {
            write!(out, ",{:e}", s.amplitudes[k]).map_err(io)?;
        }
        writeln!(out).map_err(io)?;
    }
    out.flush().map_err(io)
}
