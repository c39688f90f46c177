//! `bearing cwru FILE.mat`: a CWRU record's statistics, spectra and envelope-spectrum diagnosis,
//! beside a simulation of the record's matching case (MODEL.md 13.5) and the criteria of 13.7.
//!
//! Diagnosis rule. For each fault frequency (BPFI: inner race, BPFO: outer race, 2×BSF: ball; FTF
//! is reported but names no fault) the strongest envelope-spectrum line within ±3 % of the
//! theoretical value is taken (rolling elements slip, and the nominal geometry is not exact:
//! CWRU's own BPFI multiple differs from the 6205's nominal one by 0.4 %). Its prominence is its
//! amplitude over the median of the envelope spectrum within ±10 % of the frequency (at least
//! ±20 bins): the local noise floor, which the few lines in the window do not move. For Gaussian
//! noise the bins of an amplitude spectrum are Rayleigh distributed, and a bin exceeds k times the
//! median with probability 2^(−k²); k = 5 (14 dB) makes a false line in a search window of a few
//! hundred bins a 1e-5 event. A fault is detected when its line and the line at twice its
//! measured frequency (±max(3 bins, 0.5 %)) both stand 14 dB above their floors and the line is
//! not a shaft-speed harmonic (a localised defect repeats its impact, so the envelope spectrum
//! has a harmonic series; a single line may be interference). The diagnosis is the detected fault
//! with the most prominent line, or `none`.

mod criteria;
mod diagnosis;
mod figure;
mod report;

use std::path::{Path, PathBuf};

use bearing::model::{characteristic_frequencies, CharacteristicFrequencies};
use bearing::signal::{decimate, envelope_spectrum, Band, Spectrum, Statistics};
use serde::Serialize;

pub use criteria::{criteria, fault_frequency, Criteria, Criterion, FaultFrequency};
pub use diagnosis::{diagnose, Diagnosis, FaultLine};
pub use report::{markdown_table, simulate_case, CwruReport, SimulatedReport};

use figure::draw_comparison;

use crate::error::CliError;
use crate::files::{write_json, write_spectrum_csv, write_text};
use crate::identify::rate_from_file_name;
use crate::mat::{read_cwru, Channel};
use crate::matching::{CaseChoice, MatchingCase, MatchingDefaults};
use crate::run::RunSpec;

/// Standard gravity \[m/s²\]: CWRU records are in g.
pub const STANDARD_GRAVITY: f64 = 9.80665;
/// Half-width of the search window around a theoretical fault frequency, relative \[-\].
pub const SEARCH_TOLERANCE: f64 = 0.03;
/// Half-width of the window whose median is the local noise floor, relative \[-\].
pub const FLOOR_HALF_WIDTH: f64 = 0.10;
/// A line is detected when it stands this far above the local floor \[dB\] (k = 5).
pub const DETECTION_THRESHOLD_DB: f64 = 13.98;
/// The envelope peak the report names lies in this band \[Hz\].
pub const ENVELOPE_PEAK_BAND: (f64, f64) = (100.0, 600.0);

/// Options of `bearing cwru`.
#[derive(Clone, Debug)]
pub struct CwruJob {
    /// The MAT-file.
    pub file: PathBuf,
    /// Output directory.
    pub out: PathBuf,
    /// Accelerometer.
    pub channel: Channel,
    /// The file's sample rate \[Hz\]; None: from its name (`48k`: 48 kHz, else 12 kHz).
    pub sample_rate: Option<f64>,
    /// Rate the analysis runs at \[Hz\]: records sampled at an integer multiple of it are
    /// decimated to it. 0 = no decimation.
    pub analysis_rate: f64,
    /// Band-pass before enveloping (both signals).
    pub band: Option<Band>,
    /// What the matching case takes from options instead of the name, record and rule.
    pub choice: CaseChoice,
    /// The housing, sensor, load, slip and noise defaults.
    pub defaults: MatchingDefaults,
    /// Simulated record length \[s\] (after [`SETTLE`] of settling).
    pub simulated_duration: f64,
}

/// Time simulated and discarded before the record, so the start transient has decayed \[s\].
pub const SETTLE: f64 = 0.2;

/// What one signal (measured or simulated) shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SignalReport {
    /// The eight statistics of MODEL.md section 8 \[g\].
    pub statistics: Statistics,
    /// Strongest envelope-spectrum line in [`ENVELOPE_PEAK_BAND`] \[Hz\].
    pub envelope_peak_hz: f64,
    /// Its amplitude \[g\].
    pub envelope_peak_amplitude: f64,
    /// The diagnosis rule's verdict on this signal.
    pub diagnosis: Diagnosis,
    /// The candidate lines the verdict rests on.
    pub fault_lines: Vec<FaultLine>,
}

/// Statistics, envelope spectrum, strongest line and diagnosis of a signal in g.
pub fn analyse(
    signal: &[f64],
    rate: f64,
    band: Option<Band>,
    f: &CharacteristicFrequencies,
) -> Result<(SignalReport, Spectrum), CliError> {
    let statistics = Statistics::of(signal)?;
    let envelope = envelope_spectrum(signal, rate, band)?;
    let peak = envelope
        .strongest_line(ENVELOPE_PEAK_BAND.0, ENVELOPE_PEAK_BAND.1)
        .ok_or_else(|| {
            CliError::Usage(format!(
                "the record is too short or sampled too slowly ({rate} Hz) for an envelope \
                 spectrum up to {} Hz",
                ENVELOPE_PEAK_BAND.1
            ))
        })?;
    let (diagnosis, fault_lines) = diagnose(&envelope, f);
    Ok((
        SignalReport {
            statistics,
            envelope_peak_hz: peak.frequency,
            envelope_peak_amplitude: peak.amplitude,
            diagnosis,
            fault_lines,
        },
        envelope,
    ))
}

/// Simulates `spec` and returns its `sensor_acceleration` in g.
pub fn simulate_sensor_g(spec: &RunSpec) -> Result<Vec<f64>, CliError> {
    Ok(spec
        .sampled(|o| o.sensor_acceleration)?
        .into_iter()
        .map(|a| a / STANDARD_GRAVITY)
        .collect())
}

/// A matching case simulated like a record: what its `sensor_acceleration` in g shows.
pub struct SimulatedSignal {
    /// The case's characteristic frequencies.
    pub frequencies: CharacteristicFrequencies,
    /// The sensor acceleration \[g\] at the case's sample rate.
    pub signal_g: Vec<f64>,
    /// Its statistics, envelope line and diagnosis.
    pub report: SignalReport,
    /// Its envelope spectrum \[g\] (after `band`, if any).
    pub envelope: Spectrum,
}

impl SimulatedSignal {
    /// Simulates `case` and analyses its signal as [`analyse`] does a record's.
    pub fn of(case: &MatchingCase, band: Option<Band>) -> Result<SimulatedSignal, CliError> {
        let spec = &case.spec;
        let frequencies = characteristic_frequencies(&spec.params, spec.inputs.shaft_speed);
        let signal_g = simulate_sensor_g(spec)?;
        let (report, envelope) = analyse(&signal_g, spec.sample_rate, band, &frequencies)?;
        Ok(SimulatedSignal {
            frequencies,
            signal_g,
            report,
            envelope,
        })
    }
}

/// Runs the whole comparison; writes DIR/report.json, DIR/table.md (measured beside simulated),
/// DIR/cwru.png and the envelope spectra DIR/envelope_measured.csv, DIR/envelope_simulated.csv
/// (g); returns the report.
pub fn cwru(job: &CwruJob) -> Result<CwruReport, CliError> {
    let sample_rate = job
        .sample_rate
        .unwrap_or_else(|| rate_from_file_name(&job.file));
    if !(sample_rate.is_finite() && sample_rate > 0.0) {
        return Err(CliError::Usage(format!(
            "--sample-rate {sample_rate}: must be > 0 Hz"
        )));
    }
    let record = read_cwru(&job.file, job.channel)?;
    let mut warnings: Vec<String> = sample_rate_warning(&job.file, sample_rate)
        .into_iter()
        .collect();
    let ratio = sample_rate / job.analysis_rate;
    let factor = if job.analysis_rate > 0.0 && ratio > 1.0 && (ratio - ratio.round()).abs() < 1e-9 {
        ratio.round() as usize
    } else {
        1
    };
    let measured = decimate(&record.samples, factor)?;
    let rate = sample_rate / factor as f64;
    if let Some(band) = job.band {
        band.validate(rate)?;
    }
    let case = MatchingCase::build(
        &job.file,
        record.rpm,
        &job.choice,
        &job.defaults,
        SETTLE,
        job.simulated_duration,
        rate,
        &mut warnings,
    )?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let rpm = case.rpm;
    let simulated = SimulatedSignal::of(&case, job.band)?;
    let f = simulated.frequencies;
    let fault = fault_frequency(case.fault, &f);
    let (measured_report, envelope) = analyse(&measured, rate, job.band, &f)?;
    let criteria = criteria(fault.as_ref(), &measured_report, &simulated.report);

    std::fs::create_dir_all(&job.out).map_err(|e| CliError::io(&job.out, e))?;
    let report = CwruReport {
        file: job.file.display().to_string(),
        variable: record.variable.clone(),
        channel: job.channel,
        channels_in_file: record.channels_present.clone(),
        fault_code: case.fault.to_string(),
        rpm,
        sample_rate,
        analysis_sample_rate: rate,
        decimation_factor: factor,
        samples: record.samples.len(),
        unit: "g",
        warnings,
        band_hz: job.band.map(|b| [b.low, b.high]),
        shaft_hz: f.shaft,
        pass_frequencies: (&f).into(),
        fault_frequency: fault,
        envelope_peak_hz: measured_report.envelope_peak_hz,
        envelope_peak_amplitude: measured_report.envelope_peak_amplitude,
        diagnosis: measured_report.diagnosis,
        diagnosis_rule: format!(
            "strongest envelope line within ±{:.0} % of each fault frequency; detected when it and \
             the line at twice its frequency stand >= {:.1} dB above the median of the envelope \
             spectrum within ±{:.0} % and it is not a shaft harmonic; the most prominent \
             detected fault wins",
            SEARCH_TOLERANCE * 100.0,
            DETECTION_THRESHOLD_DB,
            FLOOR_HALF_WIDTH * 100.0
        ),
        fault_lines: measured_report.fault_lines.clone(),
        measured: measured_report,
        simulated: SimulatedReport {
            signal: simulated.report,
            speed_rpm: rpm,
            defect_width_mm: case.defect_width_mm,
            load_n: case.load_n,
            settle_s: case.spec.settle,
            duration_s: case.spec.duration,
            quantity: "sensor_acceleration (MODEL.md 13.2) in g",
            case,
        },
        criteria,
    };
    write_spectrum_csv(
        &job.out.join("envelope_measured.csv"),
        &[("envelope_amplitude_g", &envelope)],
    )?;
    write_spectrum_csv(
        &job.out.join("envelope_simulated.csv"),
        &[("envelope_amplitude_g", &simulated.envelope)],
    )?;
    write_json(&job.out.join("report.json"), &report)?;
    write_text(&job.out.join("table.md"), &markdown_table(&report))?;
    draw_comparison(
        &job.out.join("cwru.png"),
        &report,
        (&measured, &envelope),
        (&simulated.signal_g, &simulated.envelope),
        &f,
    )?;
    Ok(report)
}

/// A warning when the file name states a rate (CWRU names end in `12k` or `48k`, e.g.
/// `097_normal_0hp_48k.mat`) other than the `--sample-rate` given: every frequency would be off.
pub fn sample_rate_warning(path: &Path, sample_rate: f64) -> Option<String> {
    let name = path.file_name()?.to_string_lossy().to_lowercase();
    let stated = [("48k", 48_000.0), ("12k", 12_000.0)]
        .into_iter()
        .find(|(tag, _)| name.contains(tag))?
        .1;
    (stated != sample_rate).then(|| {
        format!(
            "{} looks sampled at {stated} Hz (its name), but --sample-rate is {sample_rate} Hz",
            path.display()
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rate_in_the_file_name_that_disagrees_is_warned_about() {
        let name = Path::new("097_normal_0hp_48k.mat");
        assert!(sample_rate_warning(name, 12_000.0)
            .unwrap()
            .contains("48000"));
        assert_eq!(sample_rate_warning(name, 48_000.0), None);
        assert_eq!(
            sample_rate_warning(Path::new("105_IR007_0hp_DE12k.mat"), 12_000.0),
            None
        );
        assert_eq!(sample_rate_warning(Path::new("x.mat"), 12_000.0), None);
    }
}
