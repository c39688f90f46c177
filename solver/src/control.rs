//! Step-size control shared by the step loops of `adaptive` and `crossing`: the PI controller of
//! a pair (Hairer, Nørsett & Wanner, "Solving ODEs I", section II.4, and the DOPRI5 and DOP853
//! codes), the verdict on each trial step, and landing on the end of an interval.

use wide::f64x2;

use super::adaptive::Trial;
use super::{MotionState, SolverError, SolverStats};

/// Safety factor of the step-size update.
const SAFETY: f64 = 0.9;
/// ln 1e-4: the smallest previous error the PI controller remembers (as DOPRI5).
pub(crate) const LOG_ERROR_FLOOR: f64 = -9.210_340_371_976_184;

/// A pair's step-size controller: h_next = h · SAFETY · err^(−exponent) · err_previous^beta
/// (PI control; beta = 0 is plain I control), the change limited to [fac_min, fac_max].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Control {
    /// Order of the propagated solution (for the starting-step estimate).
    pub order: i32,
    /// Exponent of the error.
    pub exponent: f64,
    /// Exponent of the previous accepted error.
    pub beta: f64,
    /// Smallest factor of a step-size change.
    pub fac_min: f64,
    /// Largest factor of a step-size change.
    pub fac_max: f64,
}

impl Control {
    /// The controller of a pair of order `order` with PI weight `beta`: the error's exponent
    /// is 1/order − 0.75 β (Hairer, Nørsett & Wanner's DOPRI5 and DOP853).
    pub const fn new(order: i32, beta: f64, fac_min: f64, fac_max: f64) -> Self {
        Self {
            order,
            exponent: 1.0 / order as f64 - 0.75 * beta,
            beta,
            fac_min,
            fac_max,
        }
    }

    /// The next step after an accepted one of size h with error ln `log_error`, where the
    /// previous accepted step had ln `log_previous`.
    #[inline]
    pub fn after_accepted(&self, h: f64, log_error: f64, log_previous: f64) -> f64 {
        let fac = ((self.exponent * log_error - self.beta * log_previous).exp() / SAFETY)
            .clamp(1.0 / self.fac_max, 1.0 / self.fac_min);
        h / fac
    }

    /// The retry after a step of size h was rejected with error ln `log_error`.
    #[inline]
    pub fn after_rejected(&self, h: f64, log_error: f64) -> f64 {
        h / ((self.exponent * log_error).exp() / SAFETY).min(1.0 / self.fac_min)
    }
}

/// The step-size decision of a step loop after each trial.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepSizer {
    /// The controller of the pair in use.
    pub(crate) control: Control,
    /// The previous trial was rejected: the next accepted step may not grow.
    pub(crate) last_rejected: bool,
}

impl StepSizer {
    /// Judges a trial of size h, which was shortened from `landed_from` to land on a point
    /// (None if not): `Ok(next step)` if accepted, `Err(retry)` if not (error above 1, or a
    /// trial that blew up). `log_previous` is the controller's memory of the last accepted
    /// error; `stats` counts the verdict.
    #[inline(always)]
    pub(crate) fn judge<const N: usize>(
        &mut self,
        trial: &Trial<N>,
        h: f64,
        landed_from: Option<f64>,
        log_previous: &mut f64,
        stats: &mut SolverStats,
    ) -> Result<f64, f64> {
        let err = trial.error;
        if !(err.is_finite() && all_finite([&trial.y, &trial.f])) {
            // A trial that blew up: shrink hard and retry.
            stats.rejected += 1;
            self.last_rejected = true;
            return Err(h * self.control.fac_min);
        }
        let log_err = err.max(1e-300).ln();
        if err > 1.0 {
            stats.rejected += 1;
            self.last_rejected = true;
            return Err(self.control.after_rejected(h, log_err));
        }
        stats.steps += 1;
        let mut h_next = self.control.after_accepted(h, log_err, *log_previous);
        if self.last_rejected {
            h_next = h_next.min(h);
        }
        if let Some(proposal) = landed_from {
            // The shortened step says nothing against the step it replaced.
            h_next = h_next.max(proposal);
        }
        *log_previous = log_err.max(LOG_ERROR_FLOOR);
        self.last_rejected = false;
        Ok(h_next)
    }
}

/// Whether every component of `states` is finite: x·0 is ±0 for a finite x and NaN for an
/// infinite or NaN one, and a sum of such products is ±0 only if all are, so one comparison
/// replaces a test and a branch per component; two components to a vector register.
#[inline(always)]
fn all_finite<const N: usize>(states: [&MotionState<N>; 2]) -> bool {
    let (mut pairs, mut single) = (f64x2::ZERO, 0.0);
    for state in states {
        for x in [&state.q, &state.v] {
            let mut i = 0;
            while i + 1 < N {
                pairs += f64x2::new([x[i], x[i + 1]]) * f64x2::ZERO;
                i += 2;
            }
            if i < N {
                single += x[i] * 0.0;
            }
        }
    }
    let [a, b] = pairs.to_array();
    a + b + single == 0.0
}

/// The step from t with proposal h toward `end`: shortened (or stretched by at most 1 %) to
/// land on `end` exactly rather than leave a sliver. Returns (h, t_new, whether it lands).
#[inline]
pub(crate) fn toward(t: f64, h: f64, end: f64) -> (f64, f64, bool) {
    if t + 1.01 * h >= end {
        (end - t, end, true)
    } else {
        (h, t + h, false)
    }
}

/// Refuses a step of size h at t below the smallest advance that still moves t.
#[inline]
pub(crate) fn check_step_size(t: f64, h: f64) -> Result<(), SolverError> {
    let min_step = 16.0 * f64::EPSILON * t.abs().max(1e-3);
    if h < min_step {
        return Err(SolverError::StepSizeUnderflow {
            time_reached: t,
            step: h,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::adaptive::is_finite;

    fn check<const N: usize>() {
        let finite: MotionState<N> = MotionState {
            q: std::array::from_fn(|i| 1.5 - i as f64),
            v: std::array::from_fn(|i| if i % 2 == 0 { -0.0 } else { 1e300 }),
        };
        assert!(all_finite([&finite, &finite]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..4 * N {
                let (mut y, mut f) = (finite, finite);
                let target = if k < 2 * N { &mut y } else { &mut f };
                let i = k % N;
                if (k / N) % 2 == 0 {
                    target.q[i] = bad;
                } else {
                    target.v[i] = bad;
                }
                assert!(!all_finite([&y, &f]), "N {N} component {k} {bad}");
                assert_eq!(all_finite([&y, &f]), is_finite(&y) && is_finite(&f));
            }
        }
    }

    #[test]
    fn the_finiteness_test_finds_every_non_finite_component() {
        check::<1>();
        check::<2>();
        check::<3>();
        check::<5>();
    }
}
