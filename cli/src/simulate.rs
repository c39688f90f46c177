//! `bearing simulate`: one run, written as signal.csv, statistics.json and signal.png.

use std::io::Write;
use std::path::Path;

use bearing::fmu::variables::VARIABLES;
use bearing::model::BearingParams;
use bearing::model::{characteristic_frequencies, rad_per_s_to_rpm, CharacteristicFrequencies};
use bearing::signal::{amplitude_spectrum, envelope_spectrum, Spectrum, Statistics};
use fmu_core::Causality;
use serde::Serialize;

use crate::error::CliError;
use crate::files::{write_json, write_spectrum_csv};
use crate::plot::{draw_figure, min_max_decimated, spectrum_points, Marker, Panel, Series};
use crate::run::{Recording, RunSpec};

/// The outputs of the FMI variable table (MODEL.md section 12), in its order: the columns of
/// signal.csv after `time`, each the [`Outputs`](bearing::model::Outputs) field of that name.
pub fn output_names() -> Vec<&'static str> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.name)
        .collect()
}

/// Writes the recording as CSV: `time`, then every output in SI units (floats in shortest
/// round-trip exponent notation, `loaded_balls` as an integer).
pub fn write_signal_csv(path: &Path, recording: &Recording) -> Result<(), CliError> {
    let io = |e| CliError::io(path, e);
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    let names = output_names();
    writeln!(out, "time,{}", names.join(",")).map_err(io)?;
    for (t, o) in recording.time.iter().zip(&recording.outputs) {
        // the fields by name, through serde (TOML keeps NaN and inf, JSON would not)
        let fields = toml::Table::try_from(o).expect("Outputs is a table of numbers");
        write!(out, "{t:e}").map_err(io)?;
        for name in &names {
            match &fields[*name] {
                toml::Value::Integer(count) => write!(out, ",{count}"),
                value => write!(out, ",{:e}", value.as_float().expect("a number")),
            }
            .map_err(io)?;
        }
        writeln!(out).map_err(io)?;
    }
    out.flush().map_err(io)
}

/// Markers of the paper's Fig. 8: f_r, BPFI and its harmonics, and ±f_r sidebands around each.
pub fn inner_race_markers(f: &CharacteristicFrequencies, harmonics: usize) -> Vec<Marker> {
    let (bpfi, fr) = (f.bpfi.abs(), f.shaft.abs());
    let mut markers = vec![Marker {
        x: fr,
        label: "fr".into(),
        color: 2,
    }];
    for h in 1..=harmonics {
        let centre = h as f64 * bpfi;
        let name = if h == 1 {
            "BPFI".to_string()
        } else {
            format!("{h}BPFI")
        };
        markers.push(Marker {
            x: centre,
            label: name,
            color: 3,
        });
        for (sign, tag) in [(-1.0, "−fr"), (1.0, "+fr")] {
            markers.push(Marker {
                x: centre + sign * fr,
                label: if h == 1 { tag.into() } else { String::new() },
                color: 7,
            });
        }
    }
    markers
}

/// The four panels of a record: whole record, a 0.1 s detail, spectrum, envelope spectrum.
#[allow(clippy::too_many_arguments)]
pub fn record_panels(
    what: &str,
    time: &[f64],
    signal: &[f64],
    unit: &str,
    spectrum: &Spectrum,
    envelope: &Spectrum,
    markers: Vec<Marker>,
    envelope_max_frequency: f64,
) -> Vec<Panel> {
    let points: Vec<(f64, f64)> = time.iter().copied().zip(signal.iter().copied()).collect();
    let t0 = time.first().copied().unwrap_or(0.0);
    let detail: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .take_while(|p| p.0 <= t0 + 0.1)
        .collect();
    let nyquist = spectrum.frequency(spectrum.amplitudes.len().saturating_sub(1));
    let time_panel = |title: String, points: Vec<(f64, f64)>| {
        let series = vec![Series::unlabelled(points, 0)];
        Panel::new(title, "time (s)", format!("acceleration ({unit})"), series)
    };
    let spectrum_panel = |title: String, amplitude: &str, spectrum: &Spectrum, max: f64| {
        let points = min_max_decimated(&spectrum_points(spectrum, max), 4000);
        let series = vec![Series::unlabelled(points, 0)];
        Panel::new(
            title,
            "frequency (Hz)",
            format!("{amplitude} ({unit})"),
            series,
        )
        .with_x_up_to(max)
    };
    vec![
        time_panel(
            format!("(a) {what}: time signal"),
            min_max_decimated(&points, 4000),
        ),
        time_panel(format!("(b) {what}: first 0.1 s"), detail),
        spectrum_panel(
            format!("(c) {what}: amplitude spectrum (Hann)"),
            "amplitude",
            spectrum,
            nyquist,
        ),
        spectrum_panel(
            format!("(d) {what}: envelope spectrum"),
            "envelope amplitude",
            envelope,
            envelope_max_frequency,
        )
        .with_markers(markers),
    ]
}

/// Runs `spec` and writes DIR/signal.csv, DIR/spectrum.csv (amplitude and envelope spectra of
/// ẍ, or of the sensor acceleration when the housing is modelled, m/s²), DIR/statistics.json
/// and DIR/signal.png.
pub fn simulate(spec: &RunSpec, out: &Path) -> Result<SimulateReport, CliError> {
    std::fs::create_dir_all(out).map_err(|e| CliError::io(out, e))?;
    let recording = spec.record()?;
    // with the housing modelled, what an accelerometer on it reads; else the paper's ẍ
    let (signal_name, what) = if spec.params.housing.enabled {
        ("sensor_acceleration", "sensor acceleration")
    } else {
        ("ax", "x-acceleration")
    };
    let ax: Vec<f64> = if spec.params.housing.enabled {
        recording
            .outputs
            .iter()
            .map(|o| o.sensor_acceleration)
            .collect()
    } else {
        recording.x_acceleration()
    };
    let statistics = Statistics::of(&ax)?;
    let frequencies = characteristic_frequencies(&spec.params, spec.inputs.shaft_speed);
    let spectrum = amplitude_spectrum(&ax, spec.sample_rate)?;
    let envelope = envelope_spectrum(&ax, spec.sample_rate, None)?;
    let bpfi = frequencies.bpfi.abs();
    let envelope_line = envelope.line_near(bpfi, 0.03 * bpfi + 2.0 * envelope.frequency_step);

    write_signal_csv(&out.join("signal.csv"), &recording)?;
    write_spectrum_csv(
        &out.join("spectrum.csv"),
        &[("amplitude", &spectrum), ("envelope_amplitude", &envelope)],
    )?;
    let report = statistics_report(spec, signal_name, &statistics, &frequencies, envelope_line);
    write_json(&out.join("statistics.json"), &report)?;

    let envelope_max = (3.5 * bpfi).min(spec.sample_rate / 2.0);
    let panels = record_panels(
        what,
        &recording.time,
        &ax,
        "m/s²",
        &spectrum,
        &envelope,
        inner_race_markers(&frequencies, 3),
        envelope_max,
    );
    let title = format!(
        "Simulated {what}: {:.0} rpm, W = {} mm, load ({}, {}) N — BPFI {:.2} Hz",
        rad_per_s_to_rpm(spec.inputs.shaft_speed),
        spec.inputs.defect_width * 1e3,
        spec.inputs.load_x,
        spec.inputs.load_y,
        bpfi
    );
    draw_figure(&out.join("signal.png"), (1600, 1000), &title, 2, 2, &panels)?;
    Ok(report)
}

/// The four pass frequencies as reports write them \[Hz\] (flattened: keys `bpfi_hz`, `bpfo_hz`,
/// `ftf_hz`, `bsf_hz`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PassFrequencies {
    /// Ball pass frequency, inner race \[Hz\].
    pub bpfi_hz: f64,
    /// Ball pass frequency, outer race \[Hz\].
    pub bpfo_hz: f64,
    /// Fundamental train frequency \[Hz\].
    pub ftf_hz: f64,
    /// Ball spin frequency \[Hz\].
    pub bsf_hz: f64,
}

impl From<&CharacteristicFrequencies> for PassFrequencies {
    fn from(f: &CharacteristicFrequencies) -> Self {
        PassFrequencies {
            bpfi_hz: f.bpfi,
            bpfo_hz: f.bpfo,
            ftf_hz: f.ftf,
            bsf_hz: f.bsf,
        }
    }
}

/// How the record was simulated (statistics.json `run`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunReport {
    /// Shaft speed \[rpm\].
    pub speed_rpm: f64,
    /// Defect width \[mm\].
    pub defect_width_mm: f64,
    /// Load F_x \[N\].
    pub load_x_n: f64,
    /// Load F_y \[N\].
    pub load_y_n: f64,
    /// Settling time discarded \[s\].
    pub settle_s: f64,
    /// Record length \[s\].
    pub duration_s: f64,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Number of samples.
    pub samples: usize,
    /// "adaptive" or "newmark".
    pub solver: String,
    /// Relative tolerance of the adaptive solver.
    pub tolerance: f64,
    /// Every bearing parameter (SI).
    pub params: BearingParams,
}

/// statistics.json: the eight statistics of the recorded signal, the characteristic
/// frequencies, the envelope line near BPFI and the run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimulateReport {
    /// "ax", or "sensor_acceleration" when the housing is modelled.
    pub signal: &'static str,
    /// Unit of the dimensional statistics.
    pub unit: &'static str,
    /// The eight statistics (MODEL.md section 8).
    #[serde(flatten)]
    pub statistics: Statistics,
    /// Shaft frequency \[Hz\].
    pub shaft_frequency_hz: f64,
    /// BPFI, BPFO, FTF, BSF.
    #[serde(flatten)]
    pub pass_frequencies: PassFrequencies,
    /// Strongest envelope line within 3 % of BPFI \[Hz\].
    pub envelope_line_near_bpfi_hz: Option<f64>,
    /// Its amplitude \[m/s²\].
    pub envelope_line_near_bpfi_amplitude: Option<f64>,
    /// How it was simulated.
    pub run: RunReport,
}

fn statistics_report(
    spec: &RunSpec,
    signal: &'static str,
    statistics: &Statistics,
    f: &CharacteristicFrequencies,
    envelope_line: Option<bearing::signal::SpectralLine>,
) -> SimulateReport {
    SimulateReport {
        signal,
        unit: "m/s^2",
        statistics: *statistics,
        shaft_frequency_hz: f.shaft,
        pass_frequencies: f.into(),
        envelope_line_near_bpfi_hz: envelope_line.map(|l| l.frequency),
        envelope_line_near_bpfi_amplitude: envelope_line.map(|l| l.amplitude),
        run: RunReport {
            speed_rpm: rad_per_s_to_rpm(spec.inputs.shaft_speed),
            defect_width_mm: spec.inputs.defect_width * 1e3,
            load_x_n: spec.inputs.load_x,
            load_y_n: spec.inputs.load_y,
            settle_s: spec.settle,
            duration_s: spec.duration,
            sample_rate_hz: spec.sample_rate,
            samples: spec.sample_count(),
            solver: format!("{:?}", spec.settings.solver).to_lowercase(),
            tolerance: spec.settings.tolerance,
            params: spec.params,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A new FMI output without an `Outputs` field of its name fails here, not in a user's run.
    #[test]
    fn every_output_of_the_variable_table_is_a_field_of_outputs() {
        let fields = toml::Table::try_from(bearing::model::Outputs::default()).unwrap();
        let names = output_names();
        assert_eq!(names.len(), fields.len(), "{names:?}");
        for name in names {
            assert!(
                fields[name].is_float() || name == "loaded_balls",
                "{name}: {:?}",
                fields.get(name)
            );
        }
    }
}
