//! Slip from the outer-race record: how much of its envelope power its harmonics keep in their
//! lines (step 4 of the module docs).

use bearing::model::{characteristic_frequencies, rpm_to_rad_per_s};
use bearing::signal::Spectrum;
use serde::Serialize;

use super::{file_name, MeasuredRecord, ANALYSIS_RATE};
use crate::cwru::{simulate_sensor_g, SETTLE};
use crate::error::CliError;
use crate::matching::{
    cwru_bearing, CaseChoice, FaultCode, MatchingCase, MatchingDefaults, NOMINAL_RPM,
};

/// Harmonics whose smearing measures slip.
pub const SLIP_HARMONICS: usize = 4;
/// Length of the segments slip is measured on \[s\] (0.5 Hz bins).
pub const SLIP_SEGMENT: f64 = 2.0;
/// Slip values tried \[-\].
pub const SLIP_GRID: [f64; 5] = [0.0, 0.005, 0.01, 0.02, 0.04];

/// The share of the envelope power around the harmonics 1..=[`SLIP_HARMONICS`] of `line`
/// (within ±`window` Hz of each) that lies within ±1 Hz of them, after the noise floor (the
/// median bin power of each window) is taken off both: 1 for a strictly periodic impact train
/// whatever the noise, less when the impacts wander (slip spreads each harmonic over sidebands
/// at the cage rate).
pub fn harmonic_concentration(envelope: &Spectrum, line: f64, window: f64) -> f64 {
    let (mut near, mut around) = (0.0, 0.0);
    for k in 1..=SLIP_HARMONICS {
        let centre = k as f64 * line;
        let powers: Vec<(f64, f64)> = envelope
            .bins_in(centre - window, centre + window)
            .map(|b| (envelope.frequency(b), envelope.amplitudes[b].powi(2)))
            .collect();
        let mut sorted: Vec<f64> = powers.iter().map(|p| p.1).collect();
        sorted.sort_by(f64::total_cmp);
        let floor = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
        for (f, p) in powers {
            let excess = (p - floor).max(0.0);
            around += excess;
            if (f - centre).abs() <= 1.0 {
                near += excess;
            }
        }
    }
    if around > 0.0 {
        near / around
    } else {
        0.0
    }
}

/// The slip fit: the measured outer-race record's harmonic concentration beside the simulated
/// one for each slip of [`SLIP_GRID`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlipFit {
    /// The record.
    pub file: String,
    /// Measured concentration, mean over [`SLIP_SEGMENT`] segments.
    pub measured: f64,
    /// (slip, simulated concentration).
    pub simulated: Vec<(f64, f64)>,
    /// The slip whose concentration is closest to the measured one.
    pub slip: f64,
}

/// Fits slip on the first outer-race record (its defect is fixed, so only the balls' wander and
/// the speed's smear its lines); None when there is none.
pub fn fit_slip(
    records: &[MeasuredRecord],
    defaults: &MatchingDefaults,
) -> Result<Option<SlipFit>, CliError> {
    use rayon::prelude::*;
    let Some(record) = records
        .iter()
        .find(|r| matches!(r.fault, FaultCode::OuterRace { .. }))
    else {
        return Ok(None);
    };
    let rpm = record.rpm.unwrap_or(NOMINAL_RPM[0]);
    let f = characteristic_frequencies(&cwru_bearing(), rpm_to_rad_per_s(rpm));
    let (bpfo, window) = (f.bpfo.abs(), f.ftf.abs());
    let concentration = |signal: &[f64]| -> Result<f64, CliError> {
        let envelope = bearing::signal::envelope_spectrum(signal, ANALYSIS_RATE, None)?;
        let line = envelope
            .line_near(bpfo, 0.03 * bpfo)
            .map_or(bpfo, |l| l.frequency);
        Ok(harmonic_concentration(&envelope, line, window))
    };
    let n = (SLIP_SEGMENT * ANALYSIS_RATE).round() as usize;
    let segments: Vec<f64> = record
        .samples
        .chunks_exact(n)
        .map(concentration)
        .collect::<Result<_, _>>()?;
    let measured = segments.iter().sum::<f64>() / segments.len().max(1) as f64;
    let simulated = SLIP_GRID
        .par_iter()
        .map(|&slip| {
            let mut warnings = Vec::new();
            let case = MatchingCase::build(
                &record.file,
                record.rpm,
                &CaseChoice::default(),
                &MatchingDefaults { slip, ..*defaults },
                SETTLE,
                SLIP_SEGMENT,
                ANALYSIS_RATE,
                &mut warnings,
            )?;
            Ok((slip, concentration(&simulate_sensor_g(&case.spec)?)?))
        })
        .collect::<Result<Vec<(f64, f64)>, CliError>>()?;
    let slip = simulated
        .iter()
        .min_by(|a, b| (a.1 - measured).abs().total_cmp(&(b.1 - measured).abs()))
        .map_or(defaults.slip, |p| p.0);
    Ok(Some(SlipFit {
        file: file_name(&record.file),
        measured,
        simulated,
        slip,
    }))
}
