//! The reports `bearing cwru` and `bearing case` write, and the Markdown table of a comparison.

use std::path::Path;

use bearing::signal::Statistics;
use serde::Serialize;

use super::{
    fault_frequency, Criteria, Criterion, Diagnosis, FaultFrequency, FaultLine, SignalReport,
    SimulatedSignal, SETTLE,
};
use crate::error::CliError;
use crate::files::{write_json, write_spectrum_csv, write_text};
use crate::mat::Channel;
use crate::matching::{CaseChoice, MatchingCase, MatchingDefaults};
use crate::simulate::PassFrequencies;

/// The simulated side of the report: the case and what its signal shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimulatedReport {
    /// The signal's statistics, envelope line and diagnosis.
    #[serde(flatten)]
    pub signal: SignalReport,
    /// The matching case it was simulated from.
    pub case: MatchingCase,
    /// Speed \[rpm\].
    pub speed_rpm: f64,
    /// Defect width \[mm\].
    pub defect_width_mm: f64,
    /// Radial load along x \[N\].
    pub load_n: f64,
    /// Settling time discarded \[s\].
    pub settle_s: f64,
    /// Record length \[s\].
    pub duration_s: f64,
    /// What is compared: the model's `sensor_acceleration` in g.
    pub quantity: &'static str,
}

/// Everything `bearing cwru` writes to report.json.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CwruReport {
    /// The MAT-file.
    pub file: String,
    /// The channel's variable, e.g. `X105_DE_time`.
    pub variable: String,
    /// The channel analysed.
    pub channel: Channel,
    /// Channels the file holds.
    pub channels_in_file: Vec<Channel>,
    /// The fault code (from the name or `--fault`).
    pub fault_code: String,
    /// Shaft speed \[rpm\] (the record's, `--rpm`, or the nominal speed of its motor load).
    pub rpm: f64,
    /// The file's sample rate \[Hz\].
    pub sample_rate: f64,
    /// The analysis rate \[Hz\].
    pub analysis_sample_rate: f64,
    /// Decimation factor from the file's rate to the analysis rate.
    pub decimation_factor: usize,
    /// Samples in the file's channel.
    pub samples: usize,
    /// Unit of every dimensional value.
    pub unit: &'static str,
    /// What was assumed or looks wrong.
    pub warnings: Vec<String>,
    /// Band-pass before enveloping \[Hz\].
    pub band_hz: Option<[f64; 2]>,
    /// Shaft frequency \[Hz\].
    pub shaft_hz: f64,
    /// BPFI, BPFO, FTF, BSF with CWRU's geometry.
    #[serde(flatten)]
    pub pass_frequencies: PassFrequencies,
    /// The fault frequency of the record's fault code (None: healthy).
    pub fault_frequency: Option<FaultFrequency>,
    /// The measured signal's strongest envelope line in 100–600 Hz \[Hz\].
    pub envelope_peak_hz: f64,
    /// Its amplitude \[g\].
    pub envelope_peak_amplitude: f64,
    /// The measured signal's diagnosis.
    pub diagnosis: Diagnosis,
    /// The rule in words.
    pub diagnosis_rule: String,
    /// The measured signal's candidate lines.
    pub fault_lines: Vec<FaultLine>,
    /// The measured signal.
    pub measured: SignalReport,
    /// The simulated matching case.
    pub simulated: SimulatedReport,
    /// MODEL.md 13.7, measured beside simulated.
    pub criteria: Criteria,
}

/// The report as a Markdown table, measured beside simulated: the eight statistics, the
/// strongest envelope line, the fault frequency, the diagnoses and the three criteria.
pub fn markdown_table(report: &CwruReport) -> String {
    use std::fmt::Write as _;
    let (m, s) = (&report.measured, &report.simulated.signal);
    let mut out =
        String::from("| | measured | simulated | criterion (MODEL.md 13.7) |\n|---|---|---|---|\n");
    let verdict = |c: &Criterion| match c.met {
        Some(true) => "**met**".to_string(),
        Some(false) => "**not met**".to_string(),
        None => "n/a".to_string(),
    };
    let names = [
        ("RMS (g)", "rms"),
        ("absolute mean (g)", "abs_mean"),
        ("square-root amplitude (g)", "sqrt_amplitude"),
        ("peak (g)", "peak"),
        ("kurtosis factor", "kurtosis_factor"),
        ("impulse factor", "impulse_factor"),
        ("crest factor", "crest_factor"),
        ("shape factor", "shape_factor"),
    ];
    let value = |st: &Statistics, key: &str| -> f64 {
        let i = Statistics::NAMES
            .iter()
            .position(|n| *n == key)
            .expect("a statistic");
        st.values()[i]
    };
    for (label, key) in names {
        let criterion = match key {
            "rms" => format!(
                "{}: ratio {:.2}",
                verdict(&report.criteria.rms),
                s.statistics.rms / m.statistics.rms
            ),
            "kurtosis_factor" => format!(
                "{}: ratio {:.2}",
                verdict(&report.criteria.kurtosis),
                s.statistics.kurtosis_factor / m.statistics.kurtosis_factor
            ),
            _ => String::new(),
        };
        let _ = writeln!(
            out,
            "| {label} | {:.4} | {:.4} | {criterion} |",
            value(&m.statistics, key),
            value(&s.statistics, key)
        );
    }
    let fault = report.fault_frequency.map_or_else(
        || "none (healthy)".to_string(),
        |f| format!("{} = {:.2} Hz", f.name, f.hz),
    );
    let line_criterion = match &report.fault_frequency {
        Some(f) => {
            // the nearer of the fault frequency and (for a race) its second harmonic
            let second = f.second_harmonic_counts
                && (s.envelope_peak_hz - 2.0 * f.hz).abs() < (s.envelope_peak_hz - f.hz).abs();
            let (target, name) = if second {
                (2.0 * f.hz, format!("2×{}", f.name))
            } else {
                (f.hz, f.name.to_string())
            };
            format!(
                "{}: {:+.2} % from {name}",
                verdict(&report.criteria.envelope_line),
                100.0 * (s.envelope_peak_hz / target - 1.0)
            )
        }
        None => "n/a".into(),
    };
    let _ = writeln!(
        out,
        "| strongest envelope line, 100–600 Hz | {:.2} Hz | {:.2} Hz | {line_criterion} |",
        m.envelope_peak_hz, s.envelope_peak_hz
    );
    let _ = writeln!(out, "| fault frequency | {fault} | {fault} | |");
    let diagnosis = |d: Diagnosis| {
        serde_json::to_value(d)
            .expect("enum")
            .as_str()
            .unwrap_or("?")
            .to_string()
    };
    let _ = writeln!(
        out,
        "| diagnosis (the rule above) | {} | {} | |",
        diagnosis(m.diagnosis),
        diagnosis(s.diagnosis)
    );
    out
}

/// What `bearing case` writes to report.json: a matching case simulated without a record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseReport {
    /// The fault code.
    pub fault_code: String,
    /// Shaft frequency \[Hz\].
    pub shaft_hz: f64,
    /// BPFI, BPFO, FTF, BSF with CWRU's geometry.
    #[serde(flatten)]
    pub pass_frequencies: PassFrequencies,
    /// The fault frequency (None: healthy).
    pub fault_frequency: Option<FaultFrequency>,
    /// What the simulated signal shows, in g.
    pub simulated: SignalReport,
    /// The case.
    pub case: MatchingCase,
    /// Envelope spectrum bin width \[Hz\].
    pub envelope_resolution_hz: f64,
}

/// `bearing case`: simulates the matching case of a fault code (`choice.fault`) with
/// `defaults`; writes DIR/report.json, DIR/signal.csv (time, sensor acceleration in g) and
/// DIR/envelope.csv.
pub fn simulate_case(
    choice: &CaseChoice,
    defaults: &MatchingDefaults,
    duration: f64,
    sample_rate: f64,
    out: &Path,
) -> Result<CaseReport, CliError> {
    let fault = choice
        .fault
        .ok_or_else(|| CliError::Usage("case: give the fault code".into()))?;
    let mut warnings = Vec::new();
    let choice = CaseChoice {
        load_hp: Some(choice.load_hp.unwrap_or(0.0)),
        rpm: Some(choice.rpm.unwrap_or(crate::matching::NOMINAL_RPM[0])),
        ..*choice
    };
    let case = MatchingCase::build(
        Path::new(&fault.to_string()),
        None,
        &choice,
        defaults,
        SETTLE,
        duration,
        sample_rate,
        &mut warnings,
    )?;
    let simulated = SimulatedSignal::of(&case, None)?;
    let f = simulated.frequencies;
    std::fs::create_dir_all(out).map_err(|e| CliError::io(out, e))?;
    write_spectrum_csv(
        &out.join("envelope.csv"),
        &[("envelope_amplitude_g", &simulated.envelope)],
    )?;
    let csv = out.join("signal.csv");
    let mut text = String::from("time,sensor_acceleration_g\n");
    for (k, v) in simulated.signal_g.iter().enumerate() {
        text.push_str(&format!("{:e},{v:e}\n", case.spec.sample_time(k)));
    }
    write_text(&csv, &text)?;
    let report = CaseReport {
        fault_code: case.fault.to_string(),
        shaft_hz: f.shaft,
        pass_frequencies: (&f).into(),
        fault_frequency: fault_frequency(case.fault, &f),
        simulated: simulated.report,
        envelope_resolution_hz: simulated.envelope.frequency_step,
        case,
    };
    write_json(&out.join("report.json"), &report)?;
    Ok(report)
}
