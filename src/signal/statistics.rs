//! The eight time-domain statistics of MODEL.md section 8 (the paper's Tables 2–3).

use serde::{Deserialize, Serialize};

use super::{check_samples, SignalError};

/// Time-domain statistics of a sampled signal x(k), k = 1..N.
///
/// The four dimensional ones are in the unit of the signal (m/s² for the model's x-acceleration,
/// g for CWRU records); the four factors are dimensionless.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Statistics {
    /// Effective value X_rms = √((1/N) Σ x²).
    pub rms: f64,
    /// Absolute mean X_a = (1/N) Σ |x|.
    pub abs_mean: f64,
    /// Square-root amplitude X_r = ((1/N) Σ √|x|)².
    pub sqrt_amplitude: f64,
    /// Peak X_max = max |x|.
    pub peak: f64,
    /// Kurtosis factor K_v = β/σ⁴ with central moments β = (1/N) Σ (x − μ)⁴, σ² = (1/N) Σ (x − μ)².
    pub kurtosis_factor: f64,
    /// Impulse (pulse) factor I_f = X_max / X_a.
    pub impulse_factor: f64,
    /// Crest (peak) factor C_f = X_max / X_rms.
    pub crest_factor: f64,
    /// Shape (waveform) factor S_f = X_rms / X_a.
    pub shape_factor: f64,
}

impl Statistics {
    /// The statistics' names, in the order of [`Statistics::values`] (also the JSON/CSV keys):
    /// the four dimensional ones, then the four factors.
    pub const NAMES: [&'static str; 8] = [
        "peak",
        "abs_mean",
        "rms",
        "sqrt_amplitude",
        "kurtosis_factor",
        "impulse_factor",
        "crest_factor",
        "shape_factor",
    ];

    /// Computes all eight; errors on an empty record, a non-finite sample or a constant signal.
    pub fn of(samples: &[f64]) -> Result<Statistics, SignalError> {
        check_samples(samples, 1)?;
        let n = samples.len() as f64;
        let mean = samples.iter().sum::<f64>() / n;
        let (mut sum_abs, mut sum_sq, mut sum_sqrt_abs, mut peak) = (0.0, 0.0, 0.0, 0.0f64);
        let (mut central2, mut central4) = (0.0, 0.0);
        for &x in samples {
            let a = x.abs();
            sum_abs += a;
            sum_sq += x * x;
            sum_sqrt_abs += a.sqrt();
            peak = peak.max(a);
            let d2 = (x - mean) * (x - mean);
            central2 += d2;
            central4 += d2 * d2;
        }
        let variance = central2 / n;
        // Relative to the signal's size: rounding leaves a tiny variance in a constant record.
        if variance <= (1e-12 * peak).powi(2) || peak == 0.0 {
            return Err(SignalError::Constant { value: samples[0] });
        }
        let abs_mean = sum_abs / n;
        let rms = (sum_sq / n).sqrt();
        let sqrt_amplitude = (sum_sqrt_abs / n).powi(2);
        Ok(Statistics {
            rms,
            abs_mean,
            sqrt_amplitude,
            peak,
            kurtosis_factor: (central4 / n) / (variance * variance),
            impulse_factor: peak / abs_mean,
            crest_factor: peak / rms,
            shape_factor: rms / abs_mean,
        })
    }

    /// The values in the order of [`Statistics::NAMES`].
    pub fn values(&self) -> [f64; 8] {
        [
            self.peak,
            self.abs_mean,
            self.rms,
            self.sqrt_amplitude,
            self.kurtosis_factor,
            self.impulse_factor,
            self.crest_factor,
            self.shape_factor,
        ]
    }

    /// Builds from values in the order of [`Statistics::NAMES`].
    pub fn from_values(v: [f64; 8]) -> Statistics {
        Statistics {
            peak: v[0],
            abs_mean: v[1],
            rms: v[2],
            sqrt_amplitude: v[3],
            kurtosis_factor: v[4],
            impulse_factor: v[5],
            crest_factor: v[6],
            shape_factor: v[7],
        }
    }

    /// Every statistic multiplied by `factor` where it is dimensional (a change of unit).
    pub fn scaled(&self, factor: f64) -> Statistics {
        Statistics {
            rms: self.rms * factor.abs(),
            abs_mean: self.abs_mean * factor.abs(),
            sqrt_amplitude: self.sqrt_amplitude * factor.abs(),
            peak: self.peak * factor.abs(),
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_signals::{gaussian_noise, sine};
    use super::*;
    use std::f64::consts::{PI, SQRT_2};

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn sine_over_whole_periods_has_the_textbook_values() {
        let amplitude = 2.5;
        // 50 Hz at 12 kHz for 1 s: 50 whole periods
        let x = sine(amplitude, 50.0, 0.3, 12_000.0, 12_000);
        let s = Statistics::of(&x).unwrap();
        assert!(close(s.rms, amplitude / SQRT_2, 1e-9), "{s:?}");
        // |x| has cusps and the crest falls between samples: sampling errors of ~1e-4
        assert!(close(s.abs_mean, 2.0 * amplitude / PI, 1e-4), "{s:?}");
        assert!(close(s.peak, amplitude, 2e-4), "{s:?}");
        assert!(close(s.kurtosis_factor, 1.5, 1e-9), "{s:?}");
        assert!(close(s.crest_factor, SQRT_2, 2e-4), "{s:?}");
        assert!(close(s.shape_factor, PI / (2.0 * SQRT_2), 1e-4), "{s:?}");
        assert!(close(s.impulse_factor, PI / 2.0, 3e-4), "{s:?}");
        // ((2/π) ∫_0^{π/2} √sin θ dθ)² = 0.581802...; the cusp of √|sin| at its zeros makes the
        // sampled mean converge slowly (error ~ h^1.5), hence the looser tolerance
        assert!(
            close(s.sqrt_amplitude, 0.581_802 * amplitude, 1e-3),
            "{s:?}"
        );
    }

    #[test]
    fn kurtosis_uses_central_moments_so_an_offset_does_not_change_it() {
        let x: Vec<f64> = sine(1.0, 50.0, 0.0, 12_000.0, 12_000)
            .into_iter()
            .map(|v| v + 10.0)
            .collect();
        let s = Statistics::of(&x).unwrap();
        assert!(close(s.kurtosis_factor, 1.5, 1e-9), "{s:?}");
        // peak is max |x|, not max x − min x
        assert!(close(s.peak, 11.0, 1e-4), "{s:?}");
    }

    #[test]
    fn gaussian_noise_has_kurtosis_three() {
        let x = gaussian_noise(20_260_513, 400_000);
        let s = Statistics::of(&x).unwrap();
        // standard error of the sample kurtosis is √(24/N) ≈ 0.008
        assert!((s.kurtosis_factor - 3.0).abs() < 0.04, "{s:?}");
        assert!((s.rms - 1.0).abs() < 0.01, "{s:?}");
        assert!(close(s.shape_factor, (PI / 2.0).sqrt(), 0.01), "{s:?}");
    }

    #[test]
    fn impulses_raise_kurtosis_and_crest_factor() {
        let mut x = sine(1.0, 50.0, 0.0, 12_000.0, 12_000);
        for k in (0..x.len()).step_by(1200) {
            x[k] += 8.0;
        }
        let s = Statistics::of(&x).unwrap();
        assert!(s.kurtosis_factor > 10.0, "{s:?}");
        assert!(s.crest_factor > 5.0, "{s:?}");
        assert!(s.peak >= 8.0, "{s:?}");
    }

    #[test]
    fn rejects_empty_constant_and_non_finite_records() {
        assert!(matches!(
            Statistics::of(&[]),
            Err(SignalError::TooShort { .. })
        ));
        assert!(matches!(
            Statistics::of(&[0.0; 10]),
            Err(SignalError::Constant { .. })
        ));
        assert!(matches!(
            Statistics::of(&[0.1; 10]),
            Err(SignalError::Constant { .. })
        ));
        assert!(matches!(
            Statistics::of(&[1.0, f64::INFINITY]),
            Err(SignalError::NotFinite { index: 1, .. })
        ));
    }

    #[test]
    fn values_and_names_round_trip_and_scaling_keeps_factors() {
        let s = Statistics::of(&sine(1.0, 7.0, 0.1, 1000.0, 1000)).unwrap();
        assert_eq!(Statistics::from_values(s.values()), s);
        let g = s.scaled(1.0 / 9.80665);
        assert!(close(g.rms * 9.80665, s.rms, 1e-12));
        assert_eq!(g.kurtosis_factor, s.kurtosis_factor);
        assert_eq!(g.crest_factor, s.crest_factor);
    }
}
