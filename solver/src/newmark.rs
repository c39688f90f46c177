//! Newmark-β, average acceleration (γ = 1/2, β = 1/4): implicit, unconditionally stable for
//! linear systems, second order; Newton iterations on the N×N system at each fixed step.

use nalgebra::{Const, DimMin, SMatrix};
use serde::{Deserialize, Serialize};

use super::{spend_step, Integrator, Leg, SecondOrderSystem, SolverError, SolverStats};

/// Newmark's γ (average acceleration).
pub const GAMMA: f64 = 0.5;
/// Newmark's β (average acceleration).
pub const BETA: f64 = 0.25;
/// Newton iterations allowed per step.
pub const MAX_NEWTON_ITERATIONS: u32 = 50;

/// The Newmark-β integrator with a fixed step; the last substep of an interval is shortened (or
/// stretched by at most a millionth) to land on its end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Newmark {
    /// Fixed step \[s\].
    pub step: f64,
    /// Counters.
    pub stats: SolverStats,
}

impl Newmark {
    /// A fresh integrator with step `step` \[s\].
    pub fn new(step: f64) -> Self {
        Self {
            step,
            stats: SolverStats::default(),
        }
    }
}

fn max_abs<const N: usize>(a: &[f64; N]) -> f64 {
    a.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl<const N: usize> Integrator<N> for Newmark
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    fn integrate<S: SecondOrderSystem<N>>(
        &mut self,
        system: &S,
        leg: Leg<N>,
    ) -> Result<(), SolverError> {
        let (t0, t1, state) = (leg.t0, leg.t1, leg.state);
        let mut t = t0;
        let mut a = system.acceleration(t, &state.q, &state.v);
        self.stats.rhs_evaluations += 1;
        if !a.iter().all(|x| x.is_finite()) {
            return Err(SolverError::NonFinite { time_reached: t });
        }
        let identity = SMatrix::<f64, N, N>::identity();
        let mut n: u64 = 0;
        loop {
            // Time as t0 + n·step, not accumulated, so long intervals do not drift.
            let mut t_next = t0 + (n + 1) as f64 * self.step;
            let landing = t_next + 1e-6 * self.step >= t1;
            if landing {
                t_next = t1;
            }
            let h = t_next - t;
            spend_step(leg.budget, t)?;

            let mut q_pred = state.q;
            let mut v_pred = state.v;
            for i in 0..N {
                q_pred[i] += h * state.v[i] + h * h * (0.5 - BETA) * a[i];
                v_pred[i] += h * (1.0 - GAMMA) * a[i];
            }
            let mut a_new = a;
            let mut q1 = q_pred;
            let mut v1 = v_pred;
            let mut converged = false;
            for _ in 0..MAX_NEWTON_ITERATIONS {
                for i in 0..N {
                    q1[i] = q_pred[i] + BETA * h * h * a_new[i];
                    v1[i] = v_pred[i] + GAMMA * h * a_new[i];
                }
                let f = system.acceleration(t_next, &q1, &v1);
                let (dq, dv) = system.acceleration_jacobian(t_next, &q1, &v1);
                self.stats.rhs_evaluations += 1;
                self.stats.newton_iterations += 1;
                let residual = SMatrix::<f64, N, 1>::from_fn(|i, _| a_new[i] - f[i]);
                let jacobian = identity - dq * (BETA * h * h) - dv * (GAMMA * h);
                let Some(delta) = jacobian.lu().solve(&residual) else {
                    break;
                };
                for i in 0..N {
                    a_new[i] -= delta[i];
                }
                let tol = 1e-10 * (max_abs(&a_new) + 1e-3);
                if !delta.iter().all(|d| d.is_finite()) {
                    break;
                }
                if delta.iter().all(|d| d.abs() <= tol) {
                    converged = true;
                    break;
                }
            }
            if !converged {
                return Err(SolverError::NewtonDiverged {
                    time_reached: t,
                    iterations: MAX_NEWTON_ITERATIONS,
                });
            }
            for i in 0..N {
                q1[i] = q_pred[i] + BETA * h * h * a_new[i];
                v1[i] = v_pred[i] + GAMMA * h * a_new[i];
            }
            if !(q1.iter().chain(v1.iter()).all(|x| x.is_finite())) {
                return Err(SolverError::NonFinite { time_reached: t });
            }
            state.q = q1;
            state.v = v1;
            a = a_new;
            t = t_next;
            n += 1;
            self.stats.steps += 1;
            if landing {
                return Ok(());
            }
        }
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_problems::LinearOscillator;
    use crate::MotionState;

    fn max_error(step: f64, osc: &LinearOscillator, t_end: f64) -> f64 {
        osc.sampled_error(&mut Newmark::new(step), t_end, 10)
    }

    #[test]
    fn oscillator_converges_at_second_order() {
        let osc = LinearOscillator::new(2.0 * std::f64::consts::PI * 10.0, 0.02);
        let e1 = max_error(1e-3, &osc, 0.5);
        let e2 = max_error(5e-4, &osc, 0.5);
        let e3 = max_error(2.5e-4, &osc, 0.5);
        let order1 = (e1 / e2).log2();
        let order2 = (e2 / e3).log2();
        assert!((1.8..2.2).contains(&order1), "order {order1} ({e1}, {e2})");
        assert!((1.8..2.2).contains(&order2), "order {order2} ({e2}, {e3})");
        assert!(e3 < 1e-3, "{e3}");
    }

    /// Newmark with `step` over [0, t_end] in one call, from q = 1 at rest.
    fn one_call(omega: f64, zeta: f64, step: f64, t_end: f64) -> (Newmark, f64) {
        let osc = LinearOscillator::new(omega, zeta);
        let mut nm = Newmark::new(step);
        let mut y = MotionState { q: [1.0], v: [0.0] };
        let mut budget = u64::MAX;
        nm.integrate(&osc, Leg::new(0.0, t_end, &mut y, &mut budget))
            .unwrap();
        (nm, (y.q[0] - osc.exact(t_end).0).abs())
    }

    #[test]
    fn last_substep_lands_on_the_interval_end() {
        let (nm, error) = one_call(5.0, 0.0, 1e-3, 0.01055);
        // 10 full steps and one of 0.55e-3 s.
        assert_eq!(nm.stats.steps, 11);
        assert!(error < 1e-5);
    }

    #[test]
    fn linear_problem_converges_in_one_newton_iteration_per_step() {
        let (nm, _) = one_call(50.0, 0.1, 1e-3, 0.1);
        // Newton on a linear residual: the first update is exact, the second confirms it.
        assert!(
            nm.stats.newton_iterations <= 2 * nm.stats.steps,
            "{:?}",
            nm.stats
        );
    }
}
