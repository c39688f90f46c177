//! Single-sided amplitude spectra, the analytic-signal envelope and spectral line search.

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

use super::{check_sample_rate, check_samples, mean, median, SignalError};

/// A single-sided amplitude spectrum: bin k is at k · `frequency_step` Hz, 0 ≤ k ≤ N/2.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// Bin spacing Δf = f_s / N \[Hz\].
    pub frequency_step: f64,
    /// Amplitude per bin, in the unit of the signal (a sine of amplitude A centred on a bin
    /// reads A there).
    pub amplitudes: Vec<f64>,
}

/// A spectral line found by [`Spectrum::strongest_line`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectralLine {
    /// Frequency, refined between bins by a parabola through the log amplitudes \[Hz\].
    pub frequency: f64,
    /// Amplitude of the strongest bin, in the unit of the signal.
    pub amplitude: f64,
    /// Index of the strongest bin.
    pub bin: usize,
}

/// A frequency band \[Hz\], low < high.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Lower edge \[Hz\].
    pub low: f64,
    /// Upper edge \[Hz\].
    pub high: f64,
}

impl Band {
    /// Checks 0 ≤ low < high ≤ f_s/2.
    pub fn validate(&self, sample_rate: f64) -> Result<(), SignalError> {
        let nyquist = sample_rate / 2.0;
        if self.low.is_finite()
            && self.high.is_finite()
            && 0.0 <= self.low
            && self.low < self.high
            && self.high <= nyquist
        {
            Ok(())
        } else {
            Err(SignalError::OutOfRange {
                what: "band",
                value: self.low,
                limit: format!(
                    "needs 0 <= low < high <= {nyquist} Hz (half the sample rate), got {}..{} Hz",
                    self.low, self.high
                ),
            })
        }
    }
}

impl Spectrum {
    /// Frequency of bin `k` \[Hz\].
    pub fn frequency(&self, bin: usize) -> f64 {
        bin as f64 * self.frequency_step
    }

    /// Frequencies of all bins \[Hz\].
    pub fn frequencies(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.amplitudes.len()).map(|k| self.frequency(k))
    }

    /// Bins whose frequency lies in \[low, high\] Hz (clamped to the spectrum).
    pub fn bins_in(&self, low: f64, high: f64) -> std::ops::RangeInclusive<usize> {
        let last = self.amplitudes.len().saturating_sub(1);
        let lo = (low / self.frequency_step).ceil().max(0.0) as usize;
        let hi = ((high / self.frequency_step).floor().max(0.0) as usize).min(last);
        lo..=hi
    }

    /// The strongest line with frequency in \[low, high\] Hz, or None when no bin lies there.
    pub fn strongest_line(&self, low: f64, high: f64) -> Option<SpectralLine> {
        let range = self.bins_in(low, high);
        let bin = range
            .filter(|&k| k < self.amplitudes.len())
            .max_by(|&a, &b| self.amplitudes[a].total_cmp(&self.amplitudes[b]))?;
        Some(SpectralLine {
            frequency: self.refined_frequency(bin),
            amplitude: self.amplitudes[bin],
            bin,
        })
    }

    /// The strongest line within `tolerance` Hz of `frequency`.
    pub fn line_near(&self, frequency: f64, tolerance: f64) -> Option<SpectralLine> {
        self.strongest_line(frequency - tolerance, frequency + tolerance)
    }

    /// Median amplitude of the bins within `half_width` Hz of `frequency`: the local noise floor
    /// a line is compared with (the median ignores the few lines that stand out).
    pub fn local_median(&self, frequency: f64, half_width: f64) -> f64 {
        let range = self.bins_in(frequency - half_width, frequency + half_width);
        let values: Vec<f64> = range
            .filter(|&k| k < self.amplitudes.len())
            .map(|k| self.amplitudes[k])
            .collect();
        median(&values)
    }

    /// Peak frequency between bins: vertex of the parabola through the log amplitudes of the
    /// strongest bin and its neighbours (exact for a Gaussian peak, close for a Hann window).
    fn refined_frequency(&self, bin: usize) -> f64 {
        let a = &self.amplitudes;
        if bin == 0 || bin + 1 >= a.len() {
            return self.frequency(bin);
        }
        let (l, c, r) = (a[bin - 1], a[bin], a[bin + 1]);
        if !(l > 0.0 && c > 0.0 && r > 0.0) {
            return self.frequency(bin);
        }
        let (l, c, r) = (l.ln(), c.ln(), r.ln());
        let denominator = l - 2.0 * c + r;
        let offset = if denominator < 0.0 {
            (0.5 * (l - r) / denominator).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        (bin as f64 + offset) * self.frequency_step
    }
}

fn fft_forward(samples: &[f64]) -> Vec<Complex<f64>> {
    let mut buffer: Vec<Complex<f64>> = samples.iter().map(|&x| Complex::new(x, 0.0)).collect();
    FftPlanner::new()
        .plan_fft_forward(buffer.len())
        .process(&mut buffer);
    buffer
}

/// Single-sided amplitude spectrum of `samples` at `sample_rate` Hz with a periodic Hann window.
///
/// Amplitudes are corrected for the window's coherent gain, so a sine of amplitude A whose
/// frequency is a bin centre reads A at that bin (and A/2 in its two neighbours). The mean is not
/// removed (it appears at bin 0).
pub fn amplitude_spectrum(samples: &[f64], sample_rate: f64) -> Result<Spectrum, SignalError> {
    check_samples(samples, 2)?;
    check_sample_rate(sample_rate)?;
    let n = samples.len();
    let window: Vec<f64> = (0..n)
        .map(|k| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos()))
        .collect();
    let window_sum: f64 = window.iter().sum();
    let windowed: Vec<f64> = samples.iter().zip(&window).map(|(x, w)| x * w).collect();
    let transform = fft_forward(&windowed);
    let half = n / 2;
    let amplitudes = (0..=half)
        .map(|k| {
            // DC and (for even N) Nyquist have no mirror bin to fold in
            let fold = if k == 0 || (n % 2 == 0 && k == half) {
                1.0
            } else {
                2.0
            };
            fold * transform[k].norm() / window_sum
        })
        .collect();
    Ok(Spectrum {
        frequency_step: sample_rate / n as f64,
        amplitudes,
    })
}

/// Envelope |x + i·H\[x\]| of the mean-removed signal, H the Hilbert transform done with one FFT.
///
/// With `band`, only the spectral content in \[low, high\] Hz is kept before the transform (an
/// ideal band-pass, the usual way to isolate a structural resonance excited by the impacts).
pub fn analytic_envelope(
    samples: &[f64],
    sample_rate: f64,
    band: Option<Band>,
) -> Result<Vec<f64>, SignalError> {
    check_samples(samples, 2)?;
    check_sample_rate(sample_rate)?;
    if let Some(band) = band {
        band.validate(sample_rate)?;
    }
    let n = samples.len();
    let mu = mean(samples);
    let centred: Vec<f64> = samples.iter().map(|x| x - mu).collect();
    let mut transform = fft_forward(&centred);
    let frequency_step = sample_rate / n as f64;
    for (k, value) in transform.iter_mut().enumerate() {
        // analytic signal: keep DC and Nyquist, double positive, drop negative frequencies
        let gain = if k == 0 || (n % 2 == 0 && k == n / 2) {
            1.0
        } else if k < n.div_ceil(2) {
            2.0
        } else {
            0.0
        };
        let in_band = band.map_or(true, |b| {
            let f = k as f64 * frequency_step;
            b.low <= f && f <= b.high
        });
        *value *= if in_band { gain } else { 0.0 };
    }
    FftPlanner::new()
        .plan_fft_inverse(n)
        .process(&mut transform);
    Ok(transform.iter().map(|z| z.norm() / n as f64).collect())
}

/// Envelope spectrum: the amplitude spectrum of the analytic envelope with its mean removed.
pub fn envelope_spectrum(
    samples: &[f64],
    sample_rate: f64,
    band: Option<Band>,
) -> Result<Spectrum, SignalError> {
    let envelope = analytic_envelope(samples, sample_rate, band)?;
    let mu = mean(&envelope);
    let centred: Vec<f64> = envelope.iter().map(|e| e - mu).collect();
    amplitude_spectrum(&centred, sample_rate)
}

#[cfg(test)]
mod tests {
    use super::super::test_signals::{gaussian_noise, sine};
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn sine_on_a_bin_reads_its_amplitude_there() {
        // 12 kHz, 12000 samples: Δf = 1 Hz; 162 Hz sits on bin 162
        let x = sine(3.0, 162.0, 0.7, 12_000.0, 12_000);
        let s = amplitude_spectrum(&x, 12_000.0).unwrap();
        assert_eq!(s.amplitudes.len(), 6001);
        assert!((s.frequency_step - 1.0).abs() < 1e-12);
        assert!(
            (s.amplitudes[162] - 3.0).abs() < 1e-9,
            "{}",
            s.amplitudes[162]
        );
        assert!((s.amplitudes[161] - 1.5).abs() < 1e-9);
        assert!(s.amplitudes[170] < 1e-9);
        let line = s.strongest_line(100.0, 600.0).unwrap();
        assert_eq!(line.bin, 162);
        assert!((line.frequency - 162.0).abs() < 1e-9);
    }

    #[test]
    fn off_bin_sine_frequency_is_refined_between_bins() {
        // Δf = 0.5 Hz; 161.7 Hz lies 0.4 bins above bin 323
        let x = sine(1.0, 161.7, 0.0, 12_000.0, 24_000);
        let s = amplitude_spectrum(&x, 12_000.0).unwrap();
        let line = s.line_near(162.0, 2.0).unwrap();
        assert!((line.frequency - 161.7).abs() < 0.05, "{line:?}");
        // scalloping loss of a Hann window is at most 1.42 dB
        assert!(line.amplitude > 0.84 && line.amplitude <= 1.0, "{line:?}");
    }

    #[test]
    fn dc_is_read_at_bin_zero_without_doubling() {
        let x = vec![2.0; 1000];
        let s = amplitude_spectrum(&x, 1000.0).unwrap();
        assert!((s.amplitudes[0] - 2.0).abs() < 1e-12);
        assert!(s.amplitudes[5] < 1e-12);
    }

    #[test]
    fn envelope_of_a_carrier_is_its_amplitude() {
        let x = sine(2.0, 1000.0, 0.2, 12_000.0, 12_000);
        let envelope = analytic_envelope(&x, 12_000.0, None).unwrap();
        for e in &envelope {
            assert!((e - 2.0).abs() < 1e-9, "{e}");
        }
    }

    #[test]
    fn envelope_spectrum_recovers_the_modulation_of_an_am_signal() {
        // carrier 3 kHz, modulated at 162 Hz with depth 0.5: envelope 1 + 0.5 cos(2π 162 t)
        let fs = 12_000.0;
        let x: Vec<f64> = (0..12_000)
            .map(|k| {
                let t = k as f64 / fs;
                (1.0 + 0.5 * (2.0 * PI * 162.0 * t).cos()) * (2.0 * PI * 3000.0 * t).sin()
            })
            .collect();
        let plain = amplitude_spectrum(&x, fs).unwrap();
        assert!(
            plain.amplitudes[162] < 1e-6,
            "no line at 162 Hz before demodulation"
        );
        let s = envelope_spectrum(&x, fs, None).unwrap();
        let line = s.strongest_line(100.0, 600.0).unwrap();
        assert_eq!(line.bin, 162);
        assert!((line.amplitude - 0.5).abs() < 1e-6, "{line:?}");
        assert!(s.amplitudes[0] < 1e-9, "mean removed");
    }

    #[test]
    fn band_pass_keeps_the_resonance_and_drops_a_strong_low_tone() {
        let fs = 12_000.0;
        let n = 12_000;
        let noise = gaussian_noise(7, n);
        let x: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 / fs;
                10.0 * (2.0 * PI * 30.0 * t).sin() // shaft tone, outside the band
                    + (1.0 + 0.8 * (2.0 * PI * 107.0 * t).cos()) * (2.0 * PI * 3200.0 * t).sin()
                    + 0.05 * noise[k]
            })
            .collect();
        let band = Band {
            low: 2500.0,
            high: 4000.0,
        };
        let s = envelope_spectrum(&x, fs, Some(band)).unwrap();
        let line = s.strongest_line(5.0, 600.0).unwrap();
        assert_eq!(line.bin, 107, "{line:?}");
        let prominence = line.amplitude / s.local_median(107.0, 20.0);
        assert!(prominence > 50.0, "{prominence}");
        assert!(envelope_spectrum(
            &x,
            fs,
            Some(Band {
                low: 100.0,
                high: 7000.0
            })
        )
        .is_err());
    }

    #[test]
    fn rejects_bad_rates_and_records() {
        assert!(amplitude_spectrum(&[1.0], 1000.0).is_err());
        assert!(amplitude_spectrum(&[1.0, 2.0], 0.0).is_err());
        assert!(amplitude_spectrum(&[1.0, f64::NAN], 1000.0).is_err());
    }

    #[test]
    fn odd_length_records_work() {
        let x = sine(1.0, 100.0, 0.0, 1001.0, 1001);
        let s = amplitude_spectrum(&x, 1001.0).unwrap();
        assert_eq!(s.amplitudes.len(), 501);
        assert!((s.amplitudes[100] - 1.0).abs() < 1e-9);
        let envelope = analytic_envelope(&x, 1001.0, None).unwrap();
        assert!(envelope.iter().all(|e| (e - 1.0).abs() < 1e-6));
    }
}
