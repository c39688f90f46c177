//! Time integrators for second-order mechanical systems q̈ = f(t, q, q̇), behind one small trait.
//!
//! The solvers know nothing about bearings: a [`SecondOrderSystem`] supplies the acceleration
//! (and its Jacobian, for implicit methods). The caller splits an interval at the instants where
//! the right-hand side has a kink and integrates each smooth piece with [`Integrator::integrate`],
//! which always ends exactly on the requested time.

#![forbid(unsafe_code)]

pub mod adaptive;
pub mod control;
pub mod crossing;
pub mod dop853;
pub mod dopri5;
pub mod newmark;
pub mod nystrom;

pub use adaptive::{Adaptive, AdaptiveMemory, AdaptiveSettings, DormandPrince, DormandPrince853};
pub use newmark::Newmark;

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A mechanical system with N degrees of freedom: q̈ = f(t, q, q̇).
pub trait SecondOrderSystem<const N: usize> {
    /// Acceleration f(t, q, v) \[units of q per s²\].
    fn acceleration(&self, t: f64, q: &[f64; N], v: &[f64; N]) -> [f64; N];

    /// (∂f/∂q, ∂f/∂v) at (t, q, v), for implicit methods.
    fn acceleration_jacobian(&self, t: f64, q: &[f64; N], v: &[f64; N]) -> Jacobian<N>;

    /// Factors (position, velocity) on the adaptive methods' absolute tolerances for component
    /// k: 1 for a component measured like the reference scales, smaller for one whose error
    /// matters more per unit (default 1).
    #[inline(always)]
    fn tolerance_weights(&self, _k: usize) -> (f64, f64) {
        (1.0, 1.0)
    }

    /// α \[1/s\] if the damping is uniform and scalar: f(t, q, v) = f(t, q, 0) − 2α v in every
    /// component. The Runge–Kutta–Nyström pairs ([`nystrom`]) need it. None by default.
    #[inline(always)]
    fn uniform_damping_rate(&self) -> Option<f64> {
        None
    }
}

/// (∂f/∂q, ∂f/∂v) of a [`SecondOrderSystem`] with N degrees of freedom.
pub type Jacobian<const N: usize> = (SMatrix<f64, N, N>, SMatrix<f64, N, N>);

/// Positions and velocities of the system at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotionState<const N: usize> {
    /// Generalized positions q.
    #[serde(with = "serde_arrays")]
    pub q: [f64; N],
    /// Generalized velocities q̇.
    #[serde(with = "serde_arrays")]
    pub v: [f64; N],
}

/// Why an integration stopped short; `time_reached` is where the state was left (the last
/// accepted point).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum SolverError {
    /// The error controller asked for a step below the smallest representable advance.
    #[error(
        "step size underflow at t = {time_reached} s (step {step} s cannot meet the tolerance)"
    )]
    StepSizeUnderflow { time_reached: f64, step: f64 },
    /// The state or acceleration became NaN or infinite.
    #[error("non-finite state at t = {time_reached} s")]
    NonFinite { time_reached: f64 },
    /// Newton iterations of an implicit method did not converge.
    #[error(
        "Newton iteration did not converge at t = {time_reached} s after {iterations} iterations"
    )]
    NewtonDiverged { time_reached: f64, iterations: u32 },
    /// The cap on internal steps for one call was reached.
    #[error("more than {cap} internal steps needed; stopped at t = {time_reached} s")]
    TooManySteps { time_reached: f64, cap: u64 },
}

impl SolverError {
    /// The time at which the state was left.
    pub fn time_reached(&self) -> f64 {
        match *self {
            SolverError::StepSizeUnderflow { time_reached, .. }
            | SolverError::NonFinite { time_reached }
            | SolverError::NewtonDiverged { time_reached, .. }
            | SolverError::TooManySteps { time_reached, .. } => time_reached,
        }
    }
}

/// Work counters, accumulated over the life of a solver.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (error too large or non-finite trial).
    pub rejected: u64,
    /// Evaluations of the acceleration.
    pub rhs_evaluations: u64,
    /// Newton iterations (implicit methods only).
    pub newton_iterations: u64,
}

/// One call of [`Integrator::integrate`]: from `t0` to exactly `t1` (> t0), over an interval on
/// which the system is smooth, spending at most `*budget` steps (decremented). On error `state`
/// holds the last accepted point.
pub struct Leg<'a, const N: usize> {
    /// Start time \[s\].
    pub t0: f64,
    /// End time \[s\].
    pub t1: f64,
    /// The state at t0 on entry, at t1 (or the time reached) on return.
    pub state: &'a mut MotionState<N>,
    /// Steps the call may still take.
    pub budget: &'a mut u64,
}

impl<'a, const N: usize> Leg<'a, N> {
    /// From t0 to t1 with `state` and `budget`.
    pub fn new(t0: f64, t1: f64, state: &'a mut MotionState<N>, budget: &'a mut u64) -> Self {
        Self {
            t0,
            t1,
            state,
            budget,
        }
    }
}

/// Spends one step of `budget` at time t, or says that none is left.
#[inline]
pub(crate) fn spend_step(budget: &mut u64, t: f64) -> Result<(), SolverError> {
    if *budget == 0 {
        return Err(SolverError::TooManySteps {
            time_reached: t,
            cap: 0,
        });
    }
    *budget -= 1;
    Ok(())
}

/// One integration method.
pub trait Integrator<const N: usize> {
    /// Integrates one [`Leg`].
    fn integrate<S: SecondOrderSystem<N>>(
        &mut self,
        system: &S,
        leg: Leg<N>,
    ) -> Result<(), SolverError>;

    /// Counters so far.
    fn stats(&self) -> SolverStats;
}

/// serde for `[f64; N]` with a const N (serde derives only up to 32 and not for generic N).
mod serde_arrays {
    use serde::de::{Error, SeqAccess, Visitor};
    use serde::ser::SerializeTuple;
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer, const N: usize>(a: &[f64; N], s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(N)?;
        for x in a {
            t.serialize_element(x)?;
        }
        t.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<[f64; N], D::Error> {
        struct V<const N: usize>;
        impl<'de, const N: usize> Visitor<'de> for V<N> {
            type Value = [f64; N];
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "{N} floats")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
                let mut a = [0.0; N];
                for (i, x) in a.iter_mut().enumerate() {
                    *x = seq
                        .next_element()?
                        .ok_or_else(|| A::Error::invalid_length(i, &self))?;
                }
                Ok(a)
            }
        }
        d.deserialize_tuple(N, V::<N>)
    }
}

#[cfg(test)]
pub(crate) mod test_problems {
    //! Reusable problems with closed-form solutions, shared by the solver tests.
    use super::*;

    /// Damped linear oscillator q̈ + 2ζω q̇ + ω² q = 0 (one DOF).
    pub struct LinearOscillator {
        pub omega: f64,
        pub zeta: f64,
    }

    impl SecondOrderSystem<1> for LinearOscillator {
        fn acceleration(&self, _t: f64, q: &[f64; 1], v: &[f64; 1]) -> [f64; 1] {
            [-2.0 * self.zeta * self.omega * v[0] - self.omega * self.omega * q[0]]
        }
        fn acceleration_jacobian(&self, _t: f64, _q: &[f64; 1], _v: &[f64; 1]) -> Jacobian<1> {
            (
                SMatrix::<f64, 1, 1>::new(-self.omega * self.omega),
                SMatrix::<f64, 1, 1>::new(-2.0 * self.zeta * self.omega),
            )
        }
    }

    impl LinearOscillator {
        /// Oscillator with natural frequency `omega` \[rad/s\] and damping ratio `zeta`.
        pub const fn new(omega: f64, zeta: f64) -> Self {
            Self { omega, zeta }
        }

        /// The largest position error of `integrator` from q = 1 at rest over `outputs`
        /// equal calls spanning [0, t_end].
        pub fn sampled_error(
            &self,
            integrator: &mut impl Integrator<1>,
            t_end: f64,
            outputs: u32,
        ) -> f64 {
            let mut y = MotionState { q: [1.0], v: [0.0] };
            let mut budget = u64::MAX;
            let mut worst: f64 = 0.0;
            for k in 1..=outputs {
                let ta = f64::from(k - 1) * t_end / f64::from(outputs);
                let tb = f64::from(k) * t_end / f64::from(outputs);
                integrator
                    .integrate(self, Leg::new(ta, tb, &mut y, &mut budget))
                    .unwrap();
                worst = worst.max((y.q[0] - self.exact(tb).0).abs());
            }
            worst
        }

        /// Closed form for q(0) = 1, q̇(0) = 0 (underdamped).
        pub fn exact(&self, t: f64) -> (f64, f64) {
            let wd = self.omega * (1.0 - self.zeta * self.zeta).sqrt();
            let s = self.zeta * self.omega;
            let e = (-s * t).exp();
            let q = e * ((wd * t).cos() + s / wd * (wd * t).sin());
            let v = -e * (self.omega * self.omega / wd) * (wd * t).sin();
            (q, v)
        }
    }
}
