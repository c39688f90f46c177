//! Signal analysis for vibration records (MODEL.md section 8): the eight time-domain statistics
//! of the paper's Tables 2–3, the single-sided amplitude spectrum, the envelope spectrum (analytic
//! signal via an FFT Hilbert transform), spectral line search and decimation.
//!
//! Everything here works on plain `&[f64]` samples at a given sample rate in Hz, and knows nothing
//! about bearings; the callers pass the characteristic frequencies they want to look at.

mod resample;
mod spectrum;
mod statistics;

pub use resample::decimate;
pub use spectrum::{
    amplitude_spectrum, analytic_envelope, envelope_spectrum, Band, SpectralLine, Spectrum,
};
pub use statistics::Statistics;

use thiserror::Error;

/// Why a signal could not be analysed; says what was wrong and with which value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SignalError {
    /// No samples, or fewer than the analysis needs.
    #[error("signal has {len} samples, at least {needed} needed")]
    TooShort { len: usize, needed: usize },
    /// A NaN or infinite sample.
    #[error("sample {index} is {value}, not a finite number")]
    NotFinite { index: usize, value: f64 },
    /// All samples equal (the ratios of section 8 are undefined).
    #[error("signal is constant ({value}): its shape statistics are undefined")]
    Constant { value: f64 },
    /// A sample rate, band or factor that is not usable.
    #[error("{what} = {value} is out of range: {limit}")]
    OutOfRange {
        what: &'static str,
        value: f64,
        limit: String,
    },
}

/// Checks that every sample is finite and that there are at least `needed` of them.
pub fn check_samples(samples: &[f64], needed: usize) -> Result<(), SignalError> {
    if samples.len() < needed {
        return Err(SignalError::TooShort {
            len: samples.len(),
            needed,
        });
    }
    if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SignalError::NotFinite { index, value });
    }
    Ok(())
}

fn check_sample_rate(sample_rate: f64) -> Result<(), SignalError> {
    if sample_rate.is_finite() && sample_rate > 0.0 {
        Ok(())
    } else {
        Err(SignalError::OutOfRange {
            what: "sample_rate",
            value: sample_rate,
            limit: "must be a finite number > 0 Hz".into(),
        })
    }
}

/// Arithmetic mean (0 for an empty slice).
pub fn mean(samples: &[f64]) -> f64 {
    if samples.is_empty() {
        0.0
    } else {
        samples.iter().sum::<f64>() / samples.len() as f64
    }
}

/// Median of a slice (NaN-free input assumed; 0 for an empty slice).
pub fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

#[cfg(test)]
pub(crate) mod test_signals {
    //! Deterministic test signals (no external random generator).

    /// `amplitude · sin(2π f t + phase)` sampled at `sample_rate` Hz, `n` samples from t = 0.
    pub fn sine(
        amplitude: f64,
        frequency: f64,
        phase: f64,
        sample_rate: f64,
        n: usize,
    ) -> Vec<f64> {
        (0..n)
            .map(|k| {
                let t = k as f64 / sample_rate;
                amplitude * (2.0 * std::f64::consts::PI * frequency * t + phase).sin()
            })
            .collect()
    }

    /// Standard normal samples from a seeded xorshift64* generator and the Box–Muller transform.
    pub fn gaussian_noise(seed: u64, n: usize) -> Vec<f64> {
        let mut state = seed.max(1);
        let mut uniform = move || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let bits = state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
            // in (0, 1]: never 0, so ln() is finite
            (bits as f64 + 1.0) / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let (u1, u2) = (uniform(), uniform());
                (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_lengths() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(&[]), 0.0);
    }

    #[test]
    fn check_samples_names_the_bad_sample() {
        let err = check_samples(&[1.0, f64::NAN, 2.0], 1).unwrap_err();
        assert!(matches!(err, SignalError::NotFinite { index: 1, value } if value.is_nan()));
        assert!(err.to_string().contains("sample 1"), "{err}");
        assert!(matches!(
            check_samples(&[1.0], 4),
            Err(SignalError::TooShort { len: 1, needed: 4 })
        ));
    }
}
