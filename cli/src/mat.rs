//! Reading CWRU Bearing Data Center records (MATLAB 5 MAT-files).
//!
//! Each file holds `XnnnRPM` (shaft speed, rpm) and one column per accelerometer, in g:
//! `Xnnn_DE_time` (drive end), `Xnnn_FE_time` (fan end), `Xnnn_BA_time` (base).

use std::path::Path;

use crate::error::CliError;

/// An accelerometer position of the CWRU rig.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
pub enum Channel {
    /// Drive end (the test bearing's housing).
    #[value(name = "DE")]
    #[serde(rename = "DE")]
    DriveEnd,
    /// Fan end.
    #[value(name = "FE")]
    #[serde(rename = "FE")]
    FanEnd,
    /// Base plate.
    #[value(name = "BA")]
    #[serde(rename = "BA")]
    Base,
}

impl Channel {
    /// The variable name suffix, e.g. `_DE_time`.
    pub fn suffix(self) -> &'static str {
        match self {
            Channel::DriveEnd => "_DE_time",
            Channel::FanEnd => "_FE_time",
            Channel::Base => "_BA_time",
        }
    }
}

/// One channel of a CWRU record.
#[derive(Clone, Debug)]
pub struct CwruRecord {
    /// Name of the variable holding the samples, e.g. `X105_DE_time`.
    pub variable: String,
    /// Acceleration samples \[g\].
    pub samples: Vec<f64>,
    /// Shaft speed from the `X…RPM` variable \[rpm\], if the file has one.
    pub rpm: Option<f64>,
    /// The channels the file holds.
    pub channels_present: Vec<Channel>,
}

fn input_error(path: &Path, problem: impl Into<String>) -> CliError {
    CliError::Input {
        path: path.to_path_buf(),
        problem: problem.into(),
    }
}

fn as_f64(array: &matfile::Array) -> Option<Vec<f64>> {
    use matfile::NumericData as D;
    Some(match array.data() {
        D::Double { real, .. } => real.clone(),
        D::Single { real, .. } => real.iter().map(|&v| f64::from(v)).collect(),
        D::Int16 { real, .. } => real.iter().map(|&v| f64::from(v)).collect(),
        D::Int32 { real, .. } => real.iter().map(|&v| f64::from(v)).collect(),
        _ => return None,
    })
}

/// The record number nnn of a variable named `Xnnn…`, if it has that form.
fn record_number(name: &str) -> Option<&str> {
    let rest = name.strip_prefix('X')?;
    let digits = rest
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(rest.len());
    (digits > 0).then(|| &rest[..digits])
}

/// Reads `channel` of a CWRU file; errors (exit code 2) name the file and what is missing.
///
/// A file with several records (variables of more than one number nnn) is read for the number that
/// appears in its file name, else the first with the channel.
pub fn read_cwru(path: &Path, channel: Channel) -> Result<CwruRecord, CliError> {
    let file = std::fs::File::open(path)
        .map_err(|e| input_error(path, format!("cannot be opened: {e}")))?;
    let mat = matfile::MatFile::parse(std::io::BufReader::new(file)).map_err(|e| {
        input_error(
            path,
            format!("is not a readable MATLAB 5 MAT-file ({e:?}); CWRU records are MAT-files"),
        )
    })?;
    let names: Vec<&str> = mat.arrays().iter().map(|a| a.name()).collect();
    let channels_of = |number: &str| -> Vec<Channel> {
        [Channel::DriveEnd, Channel::FanEnd, Channel::Base]
            .into_iter()
            .filter(|c| names.contains(&format!("X{number}{}", c.suffix()).as_str()))
            .collect()
    };
    let mut numbers: Vec<&str> = Vec::new();
    for number in names
        .iter()
        .filter(|n| n.ends_with("_time"))
        .filter_map(|n| record_number(n))
    {
        if !numbers.contains(&number) {
            numbers.push(number);
        }
    }
    let stem = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let with_channel: Vec<&str> = numbers
        .iter()
        .copied()
        .filter(|n| channels_of(n).contains(&channel))
        .collect();
    let number = with_channel
        .iter()
        .copied()
        .find(|n| stem.contains(n))
        .or(with_channel.first().copied())
        .ok_or_else(|| {
            input_error(
                path,
                format!(
                    "has no `X…{}` channel ({:?}); variables found: {}",
                    channel.suffix(),
                    channel,
                    if names.is_empty() {
                        "none".to_string()
                    } else {
                        names.join(", ")
                    }
                ),
            )
        })?;
    let variable = format!("X{number}{}", channel.suffix());
    let array = mat
        .find_by_name(&variable)
        .expect("the channel was found by name above");
    let samples = as_f64(array).ok_or_else(|| {
        input_error(
            path,
            format!("`{variable}` is not a real numeric array of a supported type"),
        )
    })?;
    if samples.len() < 2 {
        return Err(input_error(
            path,
            format!("`{variable}` holds {} samples", samples.len()),
        ));
    }
    if let Some((index, value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(input_error(
            path,
            format!("`{variable}` holds a non-finite sample: element {index} is {value}"),
        ));
    }
    let rpm_variable = format!("X{number}RPM");
    let rpm = mat
        .find_by_name(&rpm_variable)
        .or_else(|| {
            mat.arrays()
                .iter()
                .find(|a| a.name().starts_with('X') && a.name().ends_with("RPM"))
        })
        .and_then(as_f64)
        .and_then(|v| v.first().copied())
        .filter(|r| r.is_finite() && *r > 0.0);
    Ok(CwruRecord {
        variable,
        samples,
        rpm,
        channels_present: channels_of(number),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scratch::scratch_file;

    #[test]
    fn record_numbers_are_the_digits_after_x() {
        assert_eq!(record_number("X105_DE_time"), Some("105"));
        assert_eq!(record_number("X097RPM"), Some("097"));
        assert_eq!(record_number("ans"), None);
        assert_eq!(record_number("X_DE_time"), None);
    }

    #[test]
    fn a_text_file_is_not_a_mat_file() {
        let (dir, path) = scratch_file("notes.mat", "this is not a MAT-file");
        let err = read_cwru(&path, Channel::DriveEnd).unwrap_err();
        let message = err.to_string();
        assert!(message.contains("notes.mat"), "{message}");
        assert!(message.contains("MAT-file"), "{message}");
        assert_eq!(err.exit_code(), 2);
        let missing = read_cwru(&dir.path().join("absent.mat"), Channel::DriveEnd).unwrap_err();
        assert!(missing.to_string().contains("absent.mat"));
    }
}
