//! `bearing cwru FILE.mat`: a CWRU record's statistics, spectra and envelope-spectrum diagnosis,
//! beside a simulation of the matching case (the paper's Figs. 7–8).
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

use std::path::{Path, PathBuf};

use bearing::model::{
    characteristic_frequencies, rpm_to_rad_per_s, BearingParams, CharacteristicFrequencies, Inputs,
    SimulationSettings,
};
use bearing::signal::{decimate, envelope_spectrum, Band, Spectrum, Statistics};
use serde::Serialize;
use serde_json::json;

use crate::error::CliError;
use crate::mat::{read_cwru, Channel};
use crate::plot::{draw_figure, min_max_decimated, Marker, Panel, Series};
use crate::run::RunSpec;
use crate::simulate::{inner_race_markers, write_spectrum_csv};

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

/// A fault the envelope spectrum can point to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Diagnosis {
    /// Lines at BPFI and its harmonics.
    #[serde(rename = "inner race")]
    InnerRace,
    /// Lines at BPFO and its harmonics.
    #[serde(rename = "outer race")]
    OuterRace,
    /// Lines at 2×BSF and its harmonics.
    #[serde(rename = "ball")]
    Ball,
    /// No fault line stands out.
    #[serde(rename = "none")]
    None,
}

/// What the envelope spectrum shows at one characteristic frequency.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaultLine {
    /// "BPFI", "BPFO", "2xBSF" or "FTF".
    pub name: &'static str,
    /// The fault this frequency indicates (None for FTF).
    pub indicates: Diagnosis,
    /// Theoretical frequency for the record's speed \[Hz\].
    pub theory_hz: f64,
    /// Strongest line within the search window \[Hz\].
    pub line_hz: f64,
    /// Its amplitude \[g\].
    pub amplitude: f64,
    /// Its height over the local median \[dB\].
    pub prominence_db: f64,
    /// Line at twice `line_hz` \[Hz\].
    pub harmonic_hz: f64,
    /// Its height over its local median \[dB\].
    pub harmonic_prominence_db: f64,
    /// Whether the line coincides with a shaft-speed harmonic (then it is not counted).
    pub shaft_harmonic: bool,
    /// Whether the rule counts this fault as present.
    pub detected: bool,
}

fn prominence_db(spectrum: &Spectrum, frequency: f64, amplitude: f64) -> f64 {
    let half_width = (FLOOR_HALF_WIDTH * frequency).max(20.0 * spectrum.frequency_step);
    let floor = spectrum.local_median(frequency, half_width);
    if floor > 0.0 && amplitude > 0.0 {
        20.0 * (amplitude / floor).log10()
    } else {
        0.0
    }
}

/// Finds the lines at FTF, BPFO, BPFI and 2×BSF and applies the rule in the module docs.
pub fn diagnose(envelope: &Spectrum, f: &CharacteristicFrequencies) -> (Diagnosis, Vec<FaultLine>) {
    let shaft = f.shaft.abs();
    let candidates = [
        ("BPFI", Diagnosis::InnerRace, f.bpfi.abs()),
        ("BPFO", Diagnosis::OuterRace, f.bpfo.abs()),
        ("2xBSF", Diagnosis::Ball, 2.0 * f.bsf.abs()),
        ("FTF", Diagnosis::None, f.ftf.abs()),
    ];
    let df = envelope.frequency_step;
    let mut lines = Vec::new();
    for (name, indicates, theory) in candidates {
        let tolerance = (SEARCH_TOLERANCE * theory).max(2.0 * df);
        let Some(line) = envelope.line_near(theory, tolerance) else {
            continue;
        };
        let prominence = prominence_db(envelope, line.frequency, line.amplitude);
        let second = 2.0 * line.frequency;
        let (harmonic_hz, harmonic_prominence_db) = envelope
            .line_near(second, (0.005 * second).max(3.0 * df))
            .map_or((second, 0.0), |h| {
                (
                    h.frequency,
                    prominence_db(envelope, h.frequency, h.amplitude),
                )
            });
        let nearest_shaft_harmonic = (line.frequency / shaft).round() * shaft;
        let shaft_harmonic = shaft > 0.0
            && nearest_shaft_harmonic > 0.0
            && (line.frequency - nearest_shaft_harmonic).abs() <= 2.0 * df;
        let detected = indicates != Diagnosis::None
            && !shaft_harmonic
            && prominence >= DETECTION_THRESHOLD_DB
            && harmonic_prominence_db >= DETECTION_THRESHOLD_DB;
        lines.push(FaultLine {
            name,
            indicates,
            theory_hz: theory,
            line_hz: line.frequency,
            amplitude: line.amplitude,
            prominence_db: prominence,
            harmonic_hz,
            harmonic_prominence_db,
            shaft_harmonic,
            detected,
        });
    }
    let diagnosis = lines
        .iter()
        .filter(|l| l.detected)
        .max_by(|a, b| a.prominence_db.total_cmp(&b.prominence_db))
        .map_or(Diagnosis::None, |l| l.indicates);
    (diagnosis, lines)
}

/// Options of `bearing cwru`.
#[derive(Clone, Debug)]
pub struct CwruJob {
    /// The MAT-file.
    pub file: PathBuf,
    /// Output directory.
    pub out: PathBuf,
    /// Accelerometer.
    pub channel: Channel,
    /// The file's sample rate \[Hz\] (CWRU: 12 kHz, or 48 kHz for the 48k sets).
    pub sample_rate: f64,
    /// Rate the analysis runs at \[Hz\]: records sampled at an integer multiple of it are
    /// decimated to it. 0 = no decimation.
    pub analysis_rate: f64,
    /// Speed \[rpm\] instead of the file's `X…RPM`.
    pub rpm: Option<f64>,
    /// Band-pass before enveloping.
    pub band: Option<Band>,
    /// Defect width of the simulated case \[mm\] instead of the one in the file name.
    pub defect_width_mm: Option<f64>,
    /// Radial load of the simulated case \[N\].
    pub load_n: f64,
    /// Simulated record length \[s\] (after 0.2 s of settling).
    pub simulated_duration: f64,
}

/// Defect width in mm from a CWRU file name such as `105_IR007_0hp_DE12k.mat` (7 mils).
pub fn width_from_file_name(path: &Path) -> Option<f64> {
    let name = path.file_name()?.to_string_lossy().to_uppercase();
    let at = name.find("IR")?;
    let digits: String = name[at + 2..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    (digits.len() == 3)
        .then(|| digits.parse::<f64>().ok())
        .flatten()
        .map(|mils| (mils * 254.0).round() / 10_000.0) // 1 mil = 0.0254 mm, to 0.1 µm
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

fn statistics_json(s: &Statistics) -> serde_json::Value {
    json!({
        "rms": s.rms,
        "abs_mean": s.abs_mean,
        "sqrt_amplitude": s.sqrt_amplitude,
        "peak": s.peak,
        "kurtosis_factor": s.kurtosis_factor,
        "impulse_factor": s.impulse_factor,
        "crest_factor": s.crest_factor,
        "shape_factor": s.shape_factor,
    })
}

/// Runs the whole comparison; writes DIR/report.json, DIR/cwru.png and the envelope spectra
/// DIR/envelope_measured.csv, DIR/envelope_simulated.csv (g); returns the report.
pub fn cwru(job: &CwruJob) -> Result<serde_json::Value, CliError> {
    if !(job.sample_rate.is_finite() && job.sample_rate > 0.0) {
        return Err(CliError::Usage(format!(
            "--sample-rate {}: must be > 0 Hz",
            job.sample_rate
        )));
    }
    let record = read_cwru(&job.file, job.channel)?;
    let warnings: Vec<String> = sample_rate_warning(&job.file, job.sample_rate)
        .into_iter()
        .collect();
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let rpm = job.rpm.or(record.rpm).ok_or_else(|| CliError::Input {
        path: job.file.clone(),
        problem: "has no `X…RPM` speed variable; give the speed with --rpm".into(),
    })?;
    let ratio = job.sample_rate / job.analysis_rate;
    let factor = if job.analysis_rate > 0.0 && ratio > 1.0 && (ratio - ratio.round()).abs() < 1e-9 {
        ratio.round() as usize
    } else {
        1
    };
    let measured = decimate(&record.samples, factor)?;
    let rate = job.sample_rate / factor as f64;
    if let Some(band) = job.band {
        band.validate(rate)?;
    }
    let statistics = Statistics::of(&measured)?;
    let envelope = envelope_spectrum(&measured, rate, job.band)?;
    let params = BearingParams::default();
    let f = characteristic_frequencies(&params, rpm_to_rad_per_s(rpm));
    let peak = envelope
        .strongest_line(ENVELOPE_PEAK_BAND.0, ENVELOPE_PEAK_BAND.1)
        .ok_or_else(|| {
            CliError::Usage(format!(
                "the record is too short or sampled too slowly ({rate} Hz) for an envelope \
                 spectrum up to {} Hz",
                ENVELOPE_PEAK_BAND.1
            ))
        })?;
    let (diagnosis, lines) = diagnose(&envelope, &f);

    // the matching case: the model knows only inner-race defects
    let width_mm = job.defect_width_mm.unwrap_or(match diagnosis {
        Diagnosis::InnerRace => width_from_file_name(&job.file).unwrap_or(0.1778),
        _ => 0.0,
    });
    let spec = RunSpec {
        params,
        inputs: Inputs {
            load_x: job.load_n,
            load_y: 0.0,
            shaft_speed: rpm_to_rad_per_s(rpm),
            defect_width: width_mm * 1e-3,
        },
        settings: SimulationSettings::default(),
        settle: 0.2,
        duration: job.simulated_duration,
        sample_rate: rate,
    };
    let simulated_g: Vec<f64> = spec
        .x_acceleration()?
        .into_iter()
        .map(|a| a / STANDARD_GRAVITY)
        .collect();
    let simulated_statistics = Statistics::of(&simulated_g)?;
    let simulated_envelope = envelope_spectrum(&simulated_g, rate, None)?;
    let simulated_peak =
        simulated_envelope.strongest_line(ENVELOPE_PEAK_BAND.0, ENVELOPE_PEAK_BAND.1);

    std::fs::create_dir_all(&job.out).map_err(|e| CliError::io(&job.out, e))?;
    let report = json!({
        "file": job.file.display().to_string(),
        "variable": record.variable,
        "channel": job.channel,
        "channels_in_file": record.channels_present,
        "rpm": rpm,
        "sample_rate": job.sample_rate,
        "analysis_sample_rate": rate,
        "decimation_factor": factor,
        "samples": record.samples.len(),
        "unit": "g",
        "warnings": warnings,
        "band_hz": job.band.map(|b| [b.low, b.high]),
        "shaft_hz": f.shaft,
        "bpfi_hz": f.bpfi,
        "bpfo_hz": f.bpfo,
        "ftf_hz": f.ftf,
        "bsf_hz": f.bsf,
        "envelope_peak_hz": peak.frequency,
        "envelope_peak_amplitude": peak.amplitude,
        "diagnosis": diagnosis,
        "diagnosis_rule": format!(
            "strongest envelope line within ±{:.0} % of each fault frequency; detected when it and \
             the line at twice its frequency stand >= {:.1} dB above the median of the envelope \
             spectrum within ±{:.0} % and it is not a shaft harmonic; the most prominent \
             detected fault wins",
            SEARCH_TOLERANCE * 100.0, DETECTION_THRESHOLD_DB, FLOOR_HALF_WIDTH * 100.0
        ),
        "fault_lines": lines,
        "measured": { "statistics": statistics_json(&statistics) },
        "simulated": {
            "statistics": statistics_json(&simulated_statistics),
            "speed_rpm": rpm,
            "defect_width_mm": width_mm,
            "load_n": job.load_n,
            "settle_s": spec.settle,
            "duration_s": spec.duration,
            "envelope_peak_hz": simulated_peak.map(|l| l.frequency),
            "note": "x-acceleration of the model converted to g; the model has no transfer path \
                     or structural resonance, so dimensional values are not expected to match",
        },
    });
    write_spectrum_csv(
        &job.out.join("envelope_measured.csv"),
        &[("envelope_amplitude_g", &envelope)],
    )?;
    write_spectrum_csv(
        &job.out.join("envelope_simulated.csv"),
        &[("envelope_amplitude_g", &simulated_envelope)],
    )?;
    let report_path = job.out.join("report.json");
    std::fs::write(
        &report_path,
        serde_json::to_string_pretty(&report).expect("plain data"),
    )
    .map_err(|e| CliError::io(&report_path, e))?;

    let shown = 0.2;
    let time_series = |signal: &[f64], color: usize| {
        let points: Vec<(f64, f64)> = signal
            .iter()
            .enumerate()
            .map(|(k, &v)| (k as f64 / rate, v))
            .take_while(|p| p.0 <= shown)
            .collect();
        Series {
            label: String::new(),
            points: min_max_decimated(&points, 4000),
            color,
        }
    };
    let envelope_series = |s: &Spectrum, color: usize| Series {
        label: String::new(),
        points: s
            .frequencies()
            .zip(&s.amplitudes)
            .take_while(|(fr, _)| *fr <= ENVELOPE_PEAK_BAND.1)
            .map(|(fr, &a)| (fr, a))
            .collect(),
        color,
    };
    let panels = vec![
        Panel {
            title: format!("(a) measured {}: first {shown} s", record.variable),
            x_label: "time (s)".into(),
            y_label: "acceleration (g)".into(),
            series: vec![time_series(&measured, 0)],
            ..Default::default()
        },
        Panel {
            title: format!("(b) simulated, W = {width_mm} mm: first {shown} s"),
            x_label: "time (s)".into(),
            y_label: "acceleration (g)".into(),
            series: vec![time_series(&simulated_g, 3)],
            ..Default::default()
        },
        Panel {
            title: format!(
                "(c) measured envelope spectrum: peak {:.1} Hz, diagnosis {}",
                peak.frequency,
                serde_json::to_value(diagnosis).expect("enum")
            ),
            x_label: "frequency (Hz)".into(),
            y_label: "envelope amplitude (g)".into(),
            series: vec![envelope_series(&envelope, 0)],
            markers: inner_race_markers(&f, 3)
                .into_iter()
                .chain([
                    Marker {
                        x: f.bpfo.abs(),
                        label: "BPFO".into(),
                        color: 4,
                    },
                    Marker {
                        x: 2.0 * f.bsf.abs(),
                        label: "2BSF".into(),
                        color: 1,
                    },
                ])
                .collect(),
            x_range: Some((0.0, ENVELOPE_PEAK_BAND.1)),
        },
        Panel {
            title: format!(
                "(d) simulated envelope spectrum: BPFI {:.1} Hz{}",
                f.bpfi.abs(),
                simulated_peak.map_or(String::new(), |l| format!(", peak {:.1} Hz", l.frequency))
            ),
            x_label: "frequency (Hz)".into(),
            y_label: "envelope amplitude (g)".into(),
            series: vec![envelope_series(&simulated_envelope, 3)],
            markers: inner_race_markers(&f, 3),
            x_range: Some((0.0, ENVELOPE_PEAK_BAND.1)),
        },
    ];
    let title = format!(
        "CWRU {} ({rpm} rpm, {rate} Hz): measured (left) and simulated (right)",
        job.file.file_name().unwrap_or_default().to_string_lossy()
    );
    draw_figure(
        &job.out.join("cwru.png"),
        (1600, 1000),
        &title,
        2,
        2,
        &panels,
    )?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bearing::model::params::CWRU_SHAFT_SPEED;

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

    #[test]
    fn width_is_read_from_cwru_names() {
        let w = width_from_file_name(Path::new("105_IR007_0hp_DE12k.mat")).unwrap();
        assert!((w - 0.1778).abs() < 1e-12);
        assert!((width_from_file_name(Path::new("x/IR021.mat")).unwrap() - 0.5334).abs() < 1e-12);
        assert_eq!(
            width_from_file_name(Path::new("097_normal_0hp_48k.mat")),
            None
        );
    }

    /// Synthetic envelope spectrum: a floor of 1 with lines of the given heights.
    fn spectrum_with(lines: &[(f64, f64)]) -> Spectrum {
        let df = 0.1;
        let mut amplitudes: Vec<f64> = (0..6000)
            .map(|k| 1.0 + 0.3 * ((k as f64 * 0.7).sin()))
            .collect();
        for &(f, a) in lines {
            amplitudes[(f / df).round() as usize] = a;
        }
        Spectrum {
            frequency_step: df,
            amplitudes,
        }
    }

    #[test]
    fn a_harmonic_series_at_bpfi_is_an_inner_race_fault() {
        let f = characteristic_frequencies(&BearingParams::default(), CWRU_SHAFT_SPEED);
        let measured = 0.993 * f.bpfi; // 0.7 % slip
        let s = spectrum_with(&[(measured, 40.0), (2.0 * measured, 12.0)]);
        let (diagnosis, lines) = diagnose(&s, &f);
        assert_eq!(diagnosis, Diagnosis::InnerRace, "{lines:#?}");
        let bpfi = lines.iter().find(|l| l.name == "BPFI").unwrap();
        assert!((bpfi.line_hz - measured).abs() < 0.1);
        assert!(bpfi.prominence_db > 30.0);
    }

    #[test]
    fn a_lone_line_or_a_weak_series_is_no_fault() {
        let f = characteristic_frequencies(&BearingParams::default(), CWRU_SHAFT_SPEED);
        // a strong line at BPFO without its second harmonic
        let (d, _) = diagnose(&spectrum_with(&[(f.bpfo, 40.0)]), &f);
        assert_eq!(d, Diagnosis::None);
        // a series only 3x (9.5 dB) above the floor
        let (d, _) = diagnose(&spectrum_with(&[(f.bpfi, 3.0), (2.0 * f.bpfi, 3.0)]), &f);
        assert_eq!(d, Diagnosis::None);
        let (d, _) = diagnose(&spectrum_with(&[]), &f);
        assert_eq!(d, Diagnosis::None);
    }

    #[test]
    fn the_most_prominent_detected_fault_wins() {
        let f = characteristic_frequencies(&BearingParams::default(), CWRU_SHAFT_SPEED);
        let s = spectrum_with(&[
            (f.bpfo, 20.0),
            (2.0 * f.bpfo, 10.0),
            (2.0 * f.bsf, 60.0),
            (4.0 * f.bsf, 20.0),
        ]);
        assert_eq!(diagnose(&s, &f).0, Diagnosis::Ball);
    }
}
