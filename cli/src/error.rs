//! The command's errors and their exit codes.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can stop a subcommand; each says what was wrong and with which value or file.
#[derive(Debug, Error)]
pub enum CliError {
    /// An input file that cannot be used (not a MAT-file, missing channel, non-finite samples,
    /// malformed CSV or TOML). Exit code 2.
    #[error("{}: {problem}", path.display())]
    Input { path: PathBuf, problem: String },
    /// An option value that is not physical or not usable. Exit code 2.
    #[error("{0}")]
    Usage(String),
    /// A model parameter or input rejected by the model. Exit code 2.
    #[error("invalid model parameter: {0}")]
    Model(#[from] bearing::model::ModelError),
    /// The integration failed. Exit code 1.
    #[error("simulation failed: {0}")]
    Simulation(String),
    /// A signal that cannot be analysed. Exit code 1.
    #[error("signal analysis failed: {0}")]
    Signal(#[from] bearing::signal::SignalError),
    /// Writing an output failed. Exit code 1.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Drawing a plot failed. Exit code 1.
    #[error("plotting {}: {message}", path.display())]
    Plot { path: PathBuf, message: String },
}

impl CliError {
    /// 2 for bad input (files, options, parameters), 1 for failures while running.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input { .. } | CliError::Usage(_) | CliError::Model(_) => 2,
            _ => 1,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> CliError {
        CliError::Io {
            path: path.into(),
            source,
        }
    }
}
