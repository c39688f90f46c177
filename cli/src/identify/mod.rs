//! `bearing identify DIR`: the housing, sensor, load, slip and noise defaults of the matching
//! cases, derived from the CWRU records in DIR (docs/CWRU.md, "Identification").
//!
//! 1. Sensor resonance: from the Welch PSD of the faulty records, the frequency where the impacts
//!    put their power (the PSD peak in 1.5–5.5 kHz) and its half-power width (ζ = Δf / 2f).
//! 2. Noise: white, of the healthy record's RMS (the model's healthy bearing gives next to
//!    nothing at the sensor).
//! 3. Static load, rotating load (eccentricity), clearance and pedestal mass: a bounded grid,
//!    each point simulated for every faulty record's matching case; the best point meets most
//!    criteria of MODEL.md 13.7, then is closest in RMS, kurtosis and shaft-speed sidebands.
//! 4. Slip: from how sharp the outer-race record's BPFO harmonics are.
//!
//! One parameter set for all records; only the records' names and RPM values enter the cases.

mod grid;
mod slip;

use std::path::{Path, PathBuf};

use bearing::model::{characteristic_frequencies, rpm_to_rad_per_s, HousingParams};
use bearing::signal::{decimate, Spectrum, Statistics};
use serde::Serialize;

pub use grid::{fit_grid, race_sidebands, Fit, Grid, Target};
pub use slip::{fit_slip, SlipFit, SLIP_HARMONICS};

use crate::cwru::{analyse, fault_frequency, STANDARD_GRAVITY};
use crate::error::CliError;
use crate::files::write_json;
use crate::mat::{read_cwru, Channel};
use crate::matching::{cwru_bearing, FaultCode, MatchingDefaults, NOMINAL_RPM};
use crate::psd::{band_power, resonance, welch_psd, Resonance};

/// Rate every record is analysed at \[Hz\] (the 48 kHz ones are decimated to it).
pub const ANALYSIS_RATE: f64 = 12_000.0;
/// Welch segment length \[samples\]: 46.9 Hz bins at 12 kHz, about 950 averages over a 10 s
/// record. Short segments smooth away the shaft and pass-frequency lines, leaving the structural
/// resonances the impacts ring, which are hundreds of Hz wide.
pub const WELCH_SEGMENT: usize = 256;
/// The band searched for the sensor resonance \[Hz\].
pub const RESONANCE_BAND: (f64, f64) = (1500.0, 5500.0);

/// A record of the data directory, read for identification.
#[derive(Clone, Debug)]
pub struct MeasuredRecord {
    /// The file.
    pub file: PathBuf,
    /// Its fault code.
    pub fault: FaultCode,
    /// Its RPM variable.
    pub rpm: Option<f64>,
    /// Drive-end acceleration at [`ANALYSIS_RATE`] \[g\].
    pub samples: Vec<f64>,
}

/// The file name of a record's path, as the reports name the record.
pub fn file_name(path: &Path) -> String {
    path.file_name()
        .unwrap_or_default()
        .to_string_lossy()
        .into_owned()
}

/// The sample rate a CWRU file name states (`48k` or `12k`; 12 kHz when it says neither).
pub fn rate_from_file_name(path: &Path) -> f64 {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if name.contains("48k") {
        48_000.0
    } else {
        12_000.0
    }
}

/// Reads every `*.mat` in `dir` (sorted by name), drive-end channel, at [`ANALYSIS_RATE`].
pub fn read_records(dir: &Path) -> Result<Vec<MeasuredRecord>, CliError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| CliError::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("mat")))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(CliError::Input {
            path: dir.to_path_buf(),
            problem: "holds no .mat files".into(),
        });
    }
    files
        .into_iter()
        .map(|file| {
            let fault = FaultCode::from_file_name(&file)?;
            let record = read_cwru(&file, Channel::DriveEnd)?;
            let factor = (rate_from_file_name(&file) / ANALYSIS_RATE).round() as usize;
            Ok(MeasuredRecord {
                samples: decimate(&record.samples, factor.max(1))?,
                rpm: record.rpm,
                fault,
                file,
            })
        })
        .collect()
}

/// What the identification reads from one measured record.
#[derive(Clone, Debug, Serialize)]
pub struct SpectralFeatures {
    /// File name.
    pub file: String,
    /// Fault code.
    pub fault: String,
    /// The eight statistics \[g\].
    pub statistics: Statistics,
    /// Share of the power in 2–4 kHz \[-\].
    pub power_2_to_4_khz: f64,
    /// The resonance in [`RESONANCE_BAND`].
    pub resonance: Resonance,
    /// Welch PSD \[g²/Hz\] (not serialized; plotted).
    #[serde(skip)]
    pub psd: Spectrum,
}

/// Statistics, PSD and resonance of one record.
pub fn spectral_features(record: &MeasuredRecord) -> Result<SpectralFeatures, CliError> {
    let psd = welch_psd(&record.samples, ANALYSIS_RATE, WELCH_SEGMENT)?;
    let total = band_power(&psd, 0.0, f64::INFINITY);
    let resonance =
        resonance(&psd, RESONANCE_BAND.0, RESONANCE_BAND.1).ok_or_else(|| CliError::Input {
            path: record.file.clone(),
            problem: "too short for a PSD up to 5.5 kHz".into(),
        })?;
    Ok(SpectralFeatures {
        file: file_name(&record.file),
        fault: record.fault.to_string(),
        statistics: Statistics::of(&record.samples)?,
        power_2_to_4_khz: band_power(&psd, 2000.0, 4000.0) / total,
        resonance,
        psd,
    })
}

/// Draws the records' Welch PSDs (dB re 1 g²/Hz) in one panel, with the resonance band marked.
pub fn plot_psds(features: &[SpectralFeatures], path: &Path) -> Result<(), CliError> {
    use crate::plot::{draw_figure, Marker, Panel, Series};
    let series = features
        .iter()
        .enumerate()
        .map(|(i, f)| Series {
            label: format!(
                "{} {}: peak {:.0} Hz, ζ {:.3}",
                f.file.split('_').next().unwrap_or(""),
                f.fault,
                f.resonance.peak_hz,
                f.resonance.damping_ratio
            ),
            points: f
                .psd
                .frequencies()
                .zip(&f.psd.amplitudes)
                .skip(1)
                .map(|(fr, &p)| (fr, 10.0 * p.max(1e-30).log10()))
                .collect(),
            color: i,
        })
        .collect();
    let band_edges = [RESONANCE_BAND.0, RESONANCE_BAND.1].map(|x| Marker {
        x,
        label: String::new(),
        color: 7,
    });
    let panel = Panel::new(
        format!(
            "Welch PSD of the drive-end channels ({WELCH_SEGMENT}-sample Hann segments, {} Hz)",
            ANALYSIS_RATE
        ),
        "frequency (Hz)",
        "PSD (dB re 1 g²/Hz)",
        series,
    )
    .with_markers(band_edges.into())
    .with_x_up_to(ANALYSIS_RATE / 2.0);
    draw_figure(path, (1400, 700), "", 1, 1, &[panel])
}

/// The sensor resonance all faulty records share: the peak and half-power width of the sum of
/// their PSDs, each normalised to unit power (so the loudest record does not decide alone).
pub fn shared_resonance(features: &[SpectralFeatures]) -> Option<Resonance> {
    let faulty: Vec<&SpectralFeatures> = features
        .iter()
        .filter(|f| f.fault != FaultCode::Normal.to_string())
        .collect();
    let first = faulty.first()?;
    let mut sum = vec![0.0; first.psd.amplitudes.len()];
    for f in &faulty {
        let power = band_power(&f.psd, 0.0, f64::INFINITY);
        for (acc, p) in sum.iter_mut().zip(&f.psd.amplitudes) {
            *acc += p / power;
        }
    }
    resonance(
        &Spectrum {
            frequency_step: first.psd.frequency_step,
            amplitudes: sum,
        },
        RESONANCE_BAND.0,
        RESONANCE_BAND.1,
    )
}

/// Steps 1 and 2 of the module docs: the sensor resonance and the noise, read from the records
/// without a simulation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SensorAndNoise {
    /// The resonance of the faulty records' normalised PSDs, taken as the sensor's.
    pub shared_resonance: Resonance,
    /// The healthy records' mean RMS, taken as the sensor noise \[g\]; 0 without one.
    pub healthy_rms_g: f64,
}

impl SensorAndNoise {
    /// From the records' features; an error naming `data` when none of them is faulty.
    pub fn of(features: &[SpectralFeatures], data: &Path) -> Result<SensorAndNoise, CliError> {
        let shared_resonance = shared_resonance(features).ok_or_else(|| CliError::Input {
            path: data.to_path_buf(),
            problem: "holds no faulty record (IR, OR or B) to read the sensor resonance from"
                .into(),
        })?;
        let healthy: Vec<f64> = features
            .iter()
            .filter(|f| f.fault == FaultCode::Normal.to_string())
            .map(|f| f.statistics.rms)
            .collect();
        let healthy_rms_g = if healthy.is_empty() {
            0.0
        } else {
            healthy.iter().sum::<f64>() / healthy.len() as f64
        };
        Ok(SensorAndNoise {
            shared_resonance,
            healthy_rms_g,
        })
    }

    /// `defaults` with this sensor resonance and noise.
    pub fn apply(&self, defaults: MatchingDefaults) -> MatchingDefaults {
        MatchingDefaults {
            housing: HousingParams {
                sensor_frequency: self.shared_resonance.peak_hz,
                sensor_damping_ratio: self.shared_resonance.damping_ratio,
                ..defaults.housing
            },
            sensor_noise: self.healthy_rms_g * STANDARD_GRAVITY,
            ..defaults
        }
    }
}

/// What `bearing identify` found.
#[derive(Clone, Debug, Serialize)]
pub struct Identification {
    /// Per record: statistics, 2–4 kHz power share, resonance.
    pub records: Vec<SpectralFeatures>,
    /// The sensor resonance and noise (steps 1 and 2).
    #[serde(flatten)]
    pub sensor: SensorAndNoise,
    /// The grid searched.
    pub grid: Grid,
    /// Simulated record length of each grid run \[s\].
    pub duration_s: f64,
    /// Every grid point's result, best first.
    pub fits: Vec<Fit>,
    /// The slip fit (after the grid, with the grid's best point).
    pub slip_fit: Option<SlipFit>,
    /// The identified defaults (the best point, and the fitted slip).
    pub defaults: MatchingDefaults,
}

/// Runs the whole procedure of the module docs on the records in `data`; writes
/// OUT/identify.json and OUT/psd.png.
pub fn identify(
    data: &Path,
    out: &Path,
    grid: &Grid,
    duration: f64,
) -> Result<Identification, CliError> {
    let records = read_records(data)?;
    let features = records
        .iter()
        .map(spectral_features)
        .collect::<Result<Vec<_>, _>>()?;
    std::fs::create_dir_all(out).map_err(|e| CliError::io(out, e))?;
    plot_psds(&features, &out.join("psd.png"))?;
    let sensor = SensorAndNoise::of(&features, data)?;
    let base = sensor.apply(MatchingDefaults::default());
    let targets = records
        .iter()
        .filter(|r| r.fault != FaultCode::Normal)
        .map(|r| {
            let rpm = r.rpm.unwrap_or(NOMINAL_RPM[0]);
            let f = characteristic_frequencies(&cwru_bearing(), rpm_to_rad_per_s(rpm));
            let (measured, envelope) = analyse(&r.samples, ANALYSIS_RATE, None, &f)?;
            let fault = fault_frequency(r.fault, &f);
            Ok(Target {
                file: r.file.clone(),
                rpm: r.rpm,
                measured,
                sidebands_db: race_sidebands(&envelope, fault.as_ref(), f.shaft.abs()),
            })
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let fits = fit_grid(&targets, &base, grid, duration)?;
    let best = fits.first().map_or(base, |best| best.point.apply(&base));
    let slip_fit = fit_slip(&records, &best)?;
    let defaults = MatchingDefaults {
        slip: slip_fit.as_ref().map_or(best.slip, |s| s.slip),
        ..best
    };
    let identification = Identification {
        records: features,
        sensor,
        grid: grid.clone(),
        duration_s: duration,
        fits,
        slip_fit,
        defaults,
    };
    write_json(&out.join("identify.json"), &identification)?;
    Ok(identification)
}

/// The fit as text: the records, the resonance, the best grid points and the defaults.
pub fn render(id: &Identification, best: usize) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "record                      RMS (g)  kurtosis  2-4 kHz power  PSD peak (Hz)  zeta"
    );
    for r in &id.records {
        let _ = writeln!(
            s,
            "{:<27} {:>7.4}  {:>8.2}  {:>12.1} %  {:>13.0}  {:.3}",
            r.file,
            r.statistics.rms,
            r.statistics.kurtosis_factor,
            100.0 * r.power_2_to_4_khz,
            r.resonance.peak_hz,
            r.resonance.damping_ratio
        );
    }
    let sr = &id.sensor.shared_resonance;
    let _ = writeln!(
        s,
        "sensor resonance (faulty records' normalised PSDs): {:.0} Hz, half power {:.0}-{:.0} Hz, \
         zeta {:.4}\nsensor noise (healthy RMS): {:.4} g = {:.3} m/s^2\n\
         grid: {} points x {} records, {} s each; best {} (most criteria met, then score = sum of \
         ln^2 RMS ratio + ln^2 kurtosis ratio + 1 per line off + (sideband dB off / 10)^2):",
        sr.peak_hz,
        sr.half_power_hz.0,
        sr.half_power_hz.1,
        sr.damping_ratio,
        id.sensor.healthy_rms_g,
        id.sensor.healthy_rms_g * STANDARD_GRAVITY,
        id.fits.len(),
        id.fits.first().map_or(0, |f| f.records.len()),
        id.duration_s,
        best.min(id.fits.len()),
    );
    let _ = writeln!(
        s,
        "static N  rotating N  clearance um  pedestal kg   score  met  per record: RMS ratio / kurtosis ratio / line Hz / f_r sidebands dB measured:simulated"
    );
    for fit in id.fits.iter().take(best) {
        let p = &fit.point;
        let _ = write!(
            s,
            "{:>8.0}  {:>10.0}  {:>12.1}  {:>11.1}  {:>6.3}  {:>3}  ",
            p.static_load,
            p.rotating_load,
            p.clearance_um,
            p.pedestal_mass,
            fit.score,
            fit.criteria_met
        );
        for r in &fit.records {
            let c = &r.criteria;
            let _ = write!(
                s,
                " {}: {:.2}/{:.2}/{:.1}{}{}",
                r.file.split('_').next().unwrap_or(""),
                c.rms.simulated / c.rms.measured,
                c.kurtosis.simulated / c.kurtosis.measured,
                c.envelope_line.simulated,
                if c.envelope_line.met == Some(true) {
                    ""
                } else {
                    "(off)"
                },
                r.sidebands_db
                    .map_or(String::new(), |(m, sim)| format!("/{m:.0}:{sim:.0}"))
            );
        }
        let _ = writeln!(s);
    }
    if let Some(fit) = &id.slip_fit {
        let _ = writeln!(
            s,
            "slip: {} envelope power within 1 Hz of BPFO harmonics 1-{SLIP_HARMONICS} (of +-FTF): \
             measured {:.3}; simulated {}",
            fit.file,
            fit.measured,
            fit.simulated
                .iter()
                .map(|(slip, c)| format!("{slip}: {c:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let d = &id.defaults;
    let _ = writeln!(
        s,
        "identified: static load {} N, eccentricity {:.4e} m, clearance {:.1} um, pedestal {} kg, \
         {:.2e} N/m, {} N s/m; sensor {:.0} Hz, zeta {:.4}; slip {}; noise {:.3} m/s^2",
        d.load.static_load,
        d.eccentricity,
        d.radial_clearance * 1e6,
        d.housing.mass,
        d.housing.stiffness,
        d.housing.damping,
        d.housing.sensor_frequency,
        d.housing.sensor_damping_ratio,
        d.slip,
        d.sensor_noise
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matching::SENSOR_NOISE;

    /// The shared records beside the repository (or $BEARING_CWRU_DIR).
    fn shared_records() -> PathBuf {
        std::env::var_os("BEARING_CWRU_DIR").map_or_else(
            || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/cwru"),
            PathBuf::from,
        )
    }

    /// Steps 1 and 2 (no simulation) give the sensor and noise defaults the model ships with.
    #[test]
    fn the_sensor_and_noise_defaults_are_the_ones_the_records_give() {
        let records = read_records(&shared_records()).unwrap();
        assert_eq!(records.len(), 4);
        let features: Vec<SpectralFeatures> = records
            .iter()
            .map(|r| spectral_features(r).unwrap())
            .collect();
        let sensor = SensorAndNoise::of(&features, Path::new("records")).unwrap();
        let shipped = MatchingDefaults::default();
        let identified = sensor.apply(shipped);
        let (housing, found) = (shipped.housing, identified.housing);
        assert!(
            (found.sensor_frequency - housing.sensor_frequency).abs() < 1.0,
            "{sensor:?}"
        );
        assert!(
            (found.sensor_damping_ratio - housing.sensor_damping_ratio).abs() < 1e-4,
            "{sensor:?}"
        );
        assert!(
            (identified.sensor_noise - SENSOR_NOISE).abs() < 1e-4,
            "{sensor:?}"
        );
        // the faulty records carry most of their power in 2–4 kHz, the healthy one does not
        for f in &features {
            let faulty = f.fault != "normal";
            assert_eq!(
                f.power_2_to_4_khz > 0.7,
                faulty,
                "{}: {}",
                f.file,
                f.power_2_to_4_khz
            );
        }
    }
}
