//! The bounded grid search of the load, clearance and pedestal (step 3 of the module docs).

use std::path::PathBuf;

use bearing::model::HousingParams;
use bearing::signal::Spectrum;
use serde::Serialize;

use super::{file_name, ANALYSIS_RATE};
use crate::cwru::{
    criteria, fault_frequency, Criteria, FaultFrequency, SignalReport, SimulatedSignal, SETTLE,
};
use crate::error::CliError;
use crate::matching::{eccentricity_for, CaseChoice, LoadRule, MatchingCase, MatchingDefaults};

/// The bounded grid of the load, clearance and pedestal search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Grid {
    /// Static radial load at 0 hp \[N\].
    pub static_load: Vec<f64>,
    /// Rotating (unbalance) load M·e·ω² at 1797 rpm \[N\].
    pub rotating_load: Vec<f64>,
    /// Radial clearance \[µm\].
    pub clearance_um: Vec<f64>,
    /// Pedestal mass \[kg\].
    pub pedestal_mass: Vec<f64>,
}

impl Default for Grid {
    fn default() -> Self {
        Self {
            static_load: vec![25.0, 50.0, 100.0, 150.0, 200.0],
            rotating_load: vec![0.0, 50.0, 100.0, 150.0, 200.0, 250.0],
            clearance_um: vec![0.0, 2.0, 5.0],
            pedestal_mass: vec![3.0, 5.0, 7.0, 10.0],
        }
    }
}

/// One grid point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GridPoint {
    /// Static radial load \[N\].
    pub static_load: f64,
    /// Rotating load at 1797 rpm \[N\].
    pub rotating_load: f64,
    /// Radial clearance \[µm\].
    pub clearance_um: f64,
    /// Pedestal mass \[kg\].
    pub pedestal_mass: f64,
}

impl GridPoint {
    /// The defaults `base` with this point's load, clearance and pedestal.
    pub fn apply(&self, base: &MatchingDefaults) -> MatchingDefaults {
        MatchingDefaults {
            housing: HousingParams {
                mass: self.pedestal_mass,
                ..base.housing
            },
            load: LoadRule {
                static_load: self.static_load,
                ..base.load
            },
            eccentricity: eccentricity_for(self.rotating_load),
            radial_clearance: self.clearance_um * 1e-6,
            ..*base
        }
    }
}

impl Grid {
    /// Every combination, in a fixed order.
    pub fn points(&self) -> Vec<GridPoint> {
        let mut points = Vec::new();
        for &static_load in &self.static_load {
            for &rotating_load in &self.rotating_load {
                for &clearance_um in &self.clearance_um {
                    for &pedestal_mass in &self.pedestal_mass {
                        points.push(GridPoint {
                            static_load,
                            rotating_load,
                            clearance_um,
                            pedestal_mass,
                        });
                    }
                }
            }
        }
        points
    }
}

/// A record's measured side, as the fit compares with it.
#[derive(Clone, Debug)]
pub struct Target {
    /// File name.
    pub file: PathBuf,
    /// Its RPM value.
    pub rpm: Option<f64>,
    /// What the measured signal shows.
    pub measured: SignalReport,
    /// Its shaft-speed sideband level (race faults) \[dB\].
    pub sidebands_db: Option<f64>,
}

/// How one grid point does on one record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RecordFit {
    /// File name.
    pub file: String,
    /// The criteria of MODEL.md 13.7.
    pub criteria: Criteria,
    /// A race fault's shaft-speed sidebands, measured and simulated: the larger of the lines at
    /// the fault line ± f_r over the fault line \[dB\] (None for a ball).
    pub sidebands_db: Option<(f64, f64)>,
}

/// The larger of the envelope lines at `line` ± `offset` over the line at `line` \[dB\]
/// (each the strongest bin within ±1 Hz, at least one bin).
pub fn sideband_db(envelope: &Spectrum, line: f64, offset: f64) -> f64 {
    let tolerance = envelope.frequency_step.max(1.0);
    let at = |f: f64| {
        envelope
            .line_near(f, tolerance)
            .map_or(0.0, |l| l.amplitude)
    };
    let centre = at(line);
    if centre > 0.0 {
        20.0 * (at(line - offset).max(at(line + offset)) / centre).log10()
    } else {
        0.0
    }
}

/// The shaft-speed sideband level of a race fault's line (None for a ball or healthy case).
pub fn race_sidebands(
    envelope: &Spectrum,
    fault: Option<&FaultFrequency>,
    shaft_hz: f64,
) -> Option<f64> {
    let fault = fault.filter(|f| f.name != "2xBSF")?;
    let line = envelope
        .line_near(fault.hz, 0.02 * fault.hz)
        .map_or(fault.hz, |l| l.frequency);
    Some(sideband_db(envelope, line, shaft_hz))
}

/// How one grid point does on all faulty records.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fit {
    /// The point.
    pub point: GridPoint,
    /// Σ over records of ln²(RMS ratio) + ln²(kurtosis ratio) + 1 per envelope line off the
    /// fault frequency.
    pub score: f64,
    /// Criteria met, of 3 per record.
    pub criteria_met: usize,
    /// Per record.
    pub records: Vec<RecordFit>,
}

/// Simulates `defaults`' matching case of every target for `duration` s and compares.
pub fn evaluate(
    targets: &[Target],
    defaults: &MatchingDefaults,
    duration: f64,
) -> Result<Vec<RecordFit>, CliError> {
    targets
        .iter()
        .map(|t| {
            let mut warnings = Vec::new();
            let case = MatchingCase::build(
                &t.file,
                t.rpm,
                &CaseChoice::default(),
                defaults,
                SETTLE,
                duration,
                ANALYSIS_RATE,
                &mut warnings,
            )?;
            let simulated = SimulatedSignal::of(&case, None)?;
            let f = &simulated.frequencies;
            let fault = fault_frequency(case.fault, f);
            let sidebands = race_sidebands(&simulated.envelope, fault.as_ref(), f.shaft.abs());
            Ok(RecordFit {
                sidebands_db: t.sidebands_db.zip(sidebands),
                file: file_name(&t.file),
                criteria: criteria(fault.as_ref(), &t.measured, &simulated.report),
            })
        })
        .collect()
}

fn score(records: &[RecordFit]) -> (f64, usize) {
    let mut score = 0.0;
    let mut met = 0;
    for r in records {
        let c = &r.criteria;
        score += (c.rms.simulated / c.rms.measured).ln().powi(2)
            + (c.kurtosis.simulated / c.kurtosis.measured).ln().powi(2);
        if c.envelope_line.met == Some(false) {
            score += 1.0;
        }
        // a race line's shaft-speed sidebands tell static from rotating load: 10 dB off
        // weighs as much as a factor e in RMS
        if let Some((measured, simulated)) = r.sidebands_db {
            score += ((simulated - measured) / 10.0).powi(2);
        }
        met += [&c.envelope_line, &c.rms, &c.kurtosis]
            .iter()
            .filter(|c| c.met == Some(true))
            .count();
    }
    (score, met)
}

/// Runs the grid (in parallel), best first: most criteria met, then lowest score.
pub fn fit_grid(
    targets: &[Target],
    base: &MatchingDefaults,
    grid: &Grid,
    duration: f64,
) -> Result<Vec<Fit>, CliError> {
    use rayon::prelude::*;
    let mut fits = grid
        .points()
        .into_par_iter()
        .map(|point| {
            let records = evaluate(targets, &point.apply(base), duration)?;
            let (score, criteria_met) = score(&records);
            Ok(Fit {
                point,
                score,
                criteria_met,
                records,
            })
        })
        .collect::<Result<Vec<Fit>, CliError>>()?;
    // the criteria are the target; among points meeting as many, the closest RMS and kurtosis
    fits.sort_by(|a, b| {
        b.criteria_met
            .cmp(&a.criteria_met)
            .then(a.score.total_cmp(&b.score))
    });
    Ok(fits)
}
