//! The comparison figure: measured beside simulated, each pair of panels on one scale.

use std::path::Path;

use bearing::model::CharacteristicFrequencies;
use bearing::signal::Spectrum;

use super::{Criterion, CwruReport, SignalReport, ENVELOPE_PEAK_BAND};
use crate::error::CliError;
use crate::identify::file_name;
use crate::plot::{
    draw_figure_with_y_ranges, min_max_decimated, spectrum_points, Marker, Panel, Series,
};
use crate::simulate::inner_race_markers;

/// The figure: time signals (top) and envelope spectra (bottom), measured left, simulated
/// right, each pair on the same scale.
pub fn draw_comparison(
    path: &Path,
    report: &CwruReport,
    measured: (&[f64], &Spectrum),
    simulated: (&[f64], &Spectrum),
    f: &CharacteristicFrequencies,
) -> Result<(), CliError> {
    let rate = report.analysis_sample_rate;
    let shown = 0.2;
    let time_panel = |title: String, x_label: &str, y_label: &str, signal: &[f64], color| {
        let points: Vec<(f64, f64)> = signal
            .iter()
            .enumerate()
            .map(|(k, &v)| (k as f64 / rate, v))
            .take_while(|p| p.0 <= shown)
            .collect();
        let series = vec![Series::unlabelled(min_max_decimated(&points, 4000), color)];
        Panel::new(title, x_label, y_label, series).with_x_up_to(shown)
    };
    let markers = fault_markers(report, f);
    let envelope_panel = |title: String, envelope: &Spectrum, color| {
        let points = spectrum_points(envelope, ENVELOPE_PEAK_BAND.1);
        let series = vec![Series::unlabelled(points, color)];
        Panel::new(title, "frequency (Hz)", "envelope amplitude (g)", series)
            .with_x_up_to(ENVELOPE_PEAK_BAND.1)
            .with_markers(markers.clone())
    };
    let (m, s) = (&report.measured, &report.simulated.signal);
    let line_text = |r: &SignalReport| {
        format!(
            "peak {:.1} Hz, diagnosis {}",
            r.envelope_peak_hz,
            r.diagnosis.name()
        )
    };
    let stats_text = |r: &SignalReport| {
        format!(
            "RMS {:.3} g, kurtosis {:.2}",
            r.statistics.rms, r.statistics.kurtosis_factor
        )
    };
    let panels = vec![
        time_panel(
            format!("(a) measured {}: {}", report.variable, stats_text(m)),
            "time (s)",
            "acceleration (g)",
            measured.0,
            0,
        ),
        time_panel(
            format!(
                "(b) simulated {}, W = {:.4} mm: {}",
                report.fault_code,
                report.simulated.defect_width_mm,
                stats_text(s)
            ),
            "time after settling (s)",
            "sensor acceleration (g)",
            simulated.0,
            3,
        ),
        envelope_panel(
            format!("(c) measured envelope spectrum: {}", line_text(m)),
            measured.1,
            0,
        ),
        envelope_panel(
            format!("(d) simulated envelope spectrum: {}", line_text(s)),
            simulated.1,
            3,
        ),
    ];
    let shared = |a: &Panel, b: &Panel| {
        let (lo, hi) = a
            .series
            .iter()
            .chain(&b.series)
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        let span = (hi - lo).max(1e-12);
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let time_range = shared(&panels[0], &panels[1]);
    let envelope_range = (0.0, shared(&panels[2], &panels[3]).1);
    let verdict = |c: &Criterion| match c.met {
        Some(true) => "met",
        Some(false) => "NOT met",
        None => "n/a",
    };
    let title = format!(
        "CWRU {} ({} rpm): measured (left), simulated (right); criteria: line {}, RMS {}, \
         kurtosis {}",
        file_name(Path::new(&report.file)),
        report.rpm,
        verdict(&report.criteria.envelope_line),
        verdict(&report.criteria.rms),
        verdict(&report.criteria.kurtosis),
    );
    draw_figure_with_y_ranges(
        path,
        (1600, 1000),
        &title,
        (2, 2),
        &panels,
        &[
            Some(time_range),
            Some(time_range),
            Some(envelope_range),
            Some(envelope_range),
        ],
    )
}

/// Markers of the record's fault: its frequency and harmonics, with f_r sidebands for the inner
/// race and FTF sidebands for a ball; f_r itself. A healthy record gets every fault frequency.
fn fault_markers(report: &CwruReport, f: &CharacteristicFrequencies) -> Vec<Marker> {
    let Some(fault) = report.fault_frequency else {
        return inner_race_markers(f, 3)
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
            .collect();
    };
    let fr = f.shaft.abs();
    let mut markers = vec![Marker {
        x: fr,
        label: "fr".into(),
        color: 2,
    }];
    let sideband = match fault.name {
        "BPFI" => Some((fr, "fr")),
        "2xBSF" => Some((f.ftf.abs(), "FTF")),
        _ => None,
    };
    for h in 1..=5 {
        let centre = h as f64 * fault.hz;
        if centre > ENVELOPE_PEAK_BAND.1 {
            break;
        }
        markers.push(Marker {
            x: centre,
            label: if h == 1 {
                fault.name.replace("2x", "2")
            } else {
                format!("{h}×")
            },
            color: 3,
        });
        if let Some((offset, tag)) = sideband {
            for sign in [-1.0, 1.0] {
                markers.push(Marker {
                    x: centre + sign * offset,
                    label: if h == 1 && sign > 0.0 {
                        format!("±{tag}")
                    } else {
                        String::new()
                    },
                    color: 7,
                });
            }
        }
    }
    markers
}
