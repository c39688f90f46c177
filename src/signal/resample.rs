//! Integer-factor decimation with a zero-phase anti-alias filter.

use super::{check_samples, SignalError};

/// Keeps every `factor`-th sample after a zero-phase low-pass FIR at the new Nyquist frequency.
///
/// The filter is a Hamming-windowed sinc of 20·factor + 1 taps with cut-off f_s/(2·factor), the
/// design `scipy.signal.decimate(x, q, ftype="fir")` uses; applied centred (no delay), with the
/// record's edge samples repeated beyond its ends. `factor` = 1 returns the record unchanged.
pub fn decimate(samples: &[f64], factor: usize) -> Result<Vec<f64>, SignalError> {
    if factor == 0 {
        return Err(SignalError::OutOfRange {
            what: "decimation factor",
            value: 0.0,
            limit: "must be >= 1".into(),
        });
    }
    check_samples(samples, 1)?;
    if factor == 1 {
        return Ok(samples.to_vec());
    }
    let half = 10 * factor;
    let taps = 2 * half + 1;
    let cutoff = 1.0 / factor as f64; // relative to the old Nyquist frequency
    let mut kernel: Vec<f64> = (0..taps)
        .map(|k| {
            let m = k as f64 - half as f64;
            let x = std::f64::consts::PI * cutoff * m;
            let sinc = if m == 0.0 { 1.0 } else { x.sin() / x };
            let hamming =
                0.54 - 0.46 * (2.0 * std::f64::consts::PI * k as f64 / (taps - 1) as f64).cos();
            cutoff * sinc * hamming
        })
        .collect();
    let gain: f64 = kernel.iter().sum();
    kernel.iter_mut().for_each(|c| *c /= gain); // unit gain at DC
    let last = samples.len() - 1;
    let at = |i: isize| samples[i.clamp(0, last as isize) as usize];
    Ok((0..samples.len())
        .step_by(factor)
        .map(|centre| {
            kernel
                .iter()
                .enumerate()
                .map(|(k, c)| c * at(centre as isize + k as isize - half as isize))
                .sum()
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::super::test_signals::sine;
    use super::super::{amplitude_spectrum, Statistics};
    use super::*;

    #[test]
    fn keeps_a_tone_below_the_new_nyquist_and_removes_one_above() {
        let fs = 48_000.0;
        let pass = sine(1.0, 500.0, 0.0, fs, 48_000);
        let stop = sine(1.0, 9_000.0, 0.0, fs, 48_000); // would alias to 3 kHz at 12 kHz
        let mixed: Vec<f64> = pass.iter().zip(&stop).map(|(a, b)| a + b).collect();
        let y = decimate(&mixed, 4).unwrap();
        assert_eq!(y.len(), 12_000);
        let s = amplitude_spectrum(&y, 12_000.0).unwrap();
        // pass-band ripple of the Hamming design is a few 0.1 %
        assert!(
            (s.amplitudes[500] - 1.0).abs() < 5e-3,
            "{}",
            s.amplitudes[500]
        );
        // the Hamming design attenuates the stop band by about 53 dB
        assert!(s.amplitudes[3000] < 3e-3, "aliased {}", s.amplitudes[3000]);
        // zero phase: the decimated tone lines up with the tone sampled at 12 kHz
        let direct = sine(1.0, 500.0, 0.0, 12_000.0, 12_000);
        let rms_difference = Statistics::of(
            &y[100..11_900]
                .iter()
                .zip(&direct[100..11_900])
                .map(|(a, b)| a - b)
                .collect::<Vec<_>>(),
        )
        .unwrap()
        .rms;
        assert!(rms_difference < 5e-3, "{rms_difference}");
    }

    #[test]
    fn factor_one_is_identity_and_zero_is_an_error() {
        assert_eq!(decimate(&[1.0, 2.0, 3.0], 1).unwrap(), vec![1.0, 2.0, 3.0]);
        assert!(decimate(&[1.0], 0).is_err());
        assert_eq!(decimate(&[1.0; 10], 3).unwrap().len(), 4);
    }
}
