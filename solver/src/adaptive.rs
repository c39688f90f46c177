//! Embedded explicit Runge–Kutta integration with error control: the trial step of a pair and
//! its error norm, and the step loop that lands on the interval end with first-same-as-last
//! reuse (Hairer, Nørsett & Wanner, "Solving ODEs I", sections II.4 and II.5, and the DOPRI5
//! and DOP853 codes; the step-size control is in `control`). A method is a [`Tableau`]: its
//! coefficients and error weights.

use std::marker::PhantomData;

use serde::{Deserialize, Serialize};

use super::{
    spend_step, Integrator, Leg, MotionState, SecondOrderSystem, SolverError, SolverStats,
};

pub use super::control::Control;
pub use super::dop853::Dop853;
pub use super::dopri5::Dopri5;

use super::control::{check_step_size, toward, StepSizer, LOG_ERROR_FLOOR};

/// Most stages of a pair, counting the derivative at the new point.
const MAX_STAGES: usize = 13;

/// Settings of the adaptive method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveSettings {
    /// Relative tolerance \[-\]. Default 1e-6.
    pub rtol: f64,
    /// Absolute tolerance on positions \[units of q\]. Default 1e-12.
    pub atol_position: f64,
    /// Absolute tolerance on velocities \[units of q per s\]. Default 1e-9.
    pub atol_velocity: f64,
    /// Largest step \[s\]. Default infinity.
    pub max_step: f64,
}

impl Default for AdaptiveSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol_position: 1e-12,
            atol_velocity: 1e-9,
            max_step: f64::INFINITY,
        }
    }
}

/// The error norm's scales for one system: the settings' tolerances with the system's factors
/// on the absolute ones (see [`SecondOrderSystem::tolerance_weights`]).
#[derive(Clone, Copy, Debug)]
pub struct ErrorScale<'a, const N: usize> {
    /// Tolerances.
    pub settings: &'a AdaptiveSettings,
    /// (position, velocity) factors on the absolute tolerances per component.
    pub weights: [(f64, f64); N],
}

impl<const N: usize> ErrorScale<'_, N> {
    /// Error weights (position, velocity) of component k between states y0 and y1.
    #[inline]
    pub fn scale(&self, k: usize, y0: &MotionState<N>, y1: &MotionState<N>) -> (f64, f64) {
        let s = self.settings;
        let (wq, wv) = self.weights[k];
        if s.rtol == 0.0 {
            // The relative part is +0 for finite states; a non-finite one is refused by the
            // step's finiteness test whatever its error (`StepSizer::judge`).
            return (s.atol_position * wq, s.atol_velocity * wv);
        }
        (
            s.atol_position * wq + s.rtol * y0.q[k].abs().max(y1.q[k].abs()),
            s.atol_velocity * wv + s.rtol * y0.v[k].abs().max(y1.v[k].abs()),
        )
    }
}

/// (dq/dt, dv/dt) = (v, a), held as a MotionState for arithmetic convenience.
pub type Derivative<const N: usize> = MotionState<N>;

/// Where a trial step starts: (t, y) with k1 = f(t, y), its size h and its end `t_new` (t + h,
/// or the landing point exactly), and the error norm's scales.
pub struct StepStart<'a, const N: usize> {
    /// Start time \[s\].
    pub t: f64,
    /// Step size \[s\].
    pub h: f64,
    /// End time \[s\].
    pub t_new: f64,
    /// State at t.
    pub y: &'a MotionState<N>,
    /// f(t, y).
    pub k1: &'a Derivative<N>,
    /// Scales of the error norm.
    pub scale: &'a ErrorScale<'a, N>,
}

/// A trial step's outcome: the new state, f at it, and the scaled error norm (accept <= 1).
pub struct Trial<const N: usize> {
    /// State at t_new.
    pub y: MotionState<N>,
    /// f(t_new, y).
    pub f: Derivative<N>,
    /// Scaled error norm.
    pub error: f64,
}

/// One explicit embedded Runge–Kutta pair: its coefficients and its error estimate.
pub trait Tableau: Clone + Copy + std::fmt::Debug + PartialEq + Default + 'static {
    /// The step-size controller's constants.
    const CONTROL: Control;
    /// Stage abscissae c_1..c_s.
    const C: &'static [f64];
    /// Stage coefficients a_ij, rows 2..=s.
    const A: &'static [&'static [f64]];
    /// Weights of the propagated solution (s of them).
    const B: &'static [f64];
    /// Weights of the error estimate over the stages and then f at the new point.
    const E: &'static [f64];
    /// Weights of a lower-order second estimate that DOP853 blends with `E`: the error is then
    /// |h|·‖E‖² / √(‖E‖² + 0.01 ‖E_LOW‖²) (Hairer, Nørsett & Wanner's DOP853).
    const E_LOW: Option<&'static [f64]>;

    /// One trial step; `f` evaluates the derivative (and counts).
    #[inline(always)]
    fn attempt<const N: usize>(
        f: &mut impl FnMut(f64, &MotionState<N>) -> Derivative<N>,
        start: &StepStart<N>,
    ) -> Trial<N> {
        let stages = Self::B.len();
        let (t, h) = (start.t, start.h);
        let mut k = [*start.k1; MAX_STAGES];
        for s in 1..stages {
            let y = stage_state(start.y, h, Self::A[s - 1], &k[..s]);
            k[s] = f(t + Self::C[s] * h, &y);
        }
        let y = stage_state(start.y, h, Self::B, &k[..stages]);
        k[stages] = f(start.t_new, &y);
        Trial {
            error: error_norm::<Self, N>(&k[..=stages], start, &y),
            y,
            f: k[stages],
        }
    }
}

/// [`Tableau::attempt`] with the stages written out, as an item of a pair's `impl Tableau`:
/// `attempt_written_out!(#[doc] [stage rows], B, E, E_LOW)`, a row per stage 2..=s as the
/// (index, weight) terms of its nonzero weights ([`nonzero_terms`]), `B` the solution's weights
/// over every stage, `E` and `E_LOW` (an `Option`) the error's nonzero terms (see
/// [`error_norm_over`]). With constant row lengths each sum is unrolled: the same operations in
/// the same order as the generic loop of [`Tableau::attempt`], in fewer instructions
/// (docs/PERFORMANCE.md, "the solver's overhead").
macro_rules! attempt_written_out {
    (
        $(#[$doc:meta])* [$($row:expr),+ $(,)?], $b:expr, $e:expr, $e_low:expr
    ) => {
        $(#[$doc])*
        #[inline(always)]
        fn attempt<const N: usize>(
            f: &mut impl FnMut(f64, &$crate::MotionState<N>) -> $crate::adaptive::Derivative<N>,
            start: &$crate::adaptive::StepStart<N>,
        ) -> $crate::adaptive::Trial<N> {
            use $crate::adaptive::{error_norm_over, stage_state, stage_state_over, Tableau, Trial};
            let (t, h, y) = (start.t, start.h, start.y);
            let mut k = [*start.k1; { $b.len() + 1 }];
            let mut stage = 1;
            $(
                let at = t + <Self as Tableau>::C[stage] * h;
                k[stage] = f(at, &stage_state_over(y, h, &$row, &k[..stage]));
                stage += 1;
            )+
            let y_new = stage_state(y, h, &$b, &k[..stage]);
            k[stage] = f(start.t_new, &y_new);
            Trial {
                error: error_norm_over(&k, start, &y_new, &$e[..], $e_low),
                y: y_new,
                f: k[stage],
            }
        }
    };
}
pub(crate) use attempt_written_out;

/// The scaled RMS error of a step from `start` to `y_new` with stages `k` (see [`Tableau::E`]).
#[inline(always)]
pub(super) fn error_norm<T: Tableau, const N: usize>(
    k: &[Derivative<N>],
    start: &StepStart<N>,
    y_new: &MotionState<N>,
) -> f64 {
    error_norm_over(k, start, y_new, T::E, T::E_LOW)
}

/// Weights over the stages: one per stage (`[f64]`), or the (index, weight) terms of the nonzero
/// ones (`[(usize, f64)]`, from [`nonzero_terms`]).
pub(super) trait StageWeights {
    /// Σ_j w_j k_j, component by component (see [`weighted_sums`]).
    fn sums<const N: usize>(&self, k: &[Derivative<N>]) -> Derivative<N>;
}

impl StageWeights for [f64] {
    #[inline(always)]
    fn sums<const N: usize>(&self, k: &[Derivative<N>]) -> Derivative<N> {
        weighted_sums(self.iter().copied().zip(k))
    }
}

impl StageWeights for [(usize, f64)] {
    #[inline(always)]
    fn sums<const N: usize>(&self, k: &[Derivative<N>]) -> Derivative<N> {
        weighted_sums(self.iter().map(|&(j, w)| (w, &k[j])))
    }
}

/// Σ_j w_j k_j over the (w_j, k_j) of `terms`, as [`lane_sums`] sums, but over the 2N values
/// (q, then v) of each term as one sequence: with N odd the last position and the first
/// velocity share a vector register instead of each taking a scalar loop of its own (the
/// housing's five degrees of freedom: five vector loops instead of four and two scalar ones).
#[inline(always)]
fn weighted_sums<'k, const N: usize>(
    terms: impl Iterator<Item = (f64, &'k Derivative<N>)> + Clone,
) -> Derivative<N> {
    use wide::f64x2;
    let mut out = MotionState {
        q: [0.0; N],
        v: [0.0; N],
    };
    let mut m = 0;
    while m < 2 * N {
        let mut sum = f64x2::ZERO;
        for (w, k) in terms.clone() {
            sum += f64x2::splat(w) * f64x2::new([flat(k, m), flat(k, m + 1)]);
        }
        let [low, high] = sum.to_array();
        *flat_mut(&mut out, m) = low;
        *flat_mut(&mut out, m + 1) = high;
        m += 2;
    }
    out
}

/// The m-th of a state's 2N values: q_m, then v_{m−N}.
#[inline(always)]
fn flat<const N: usize>(y: &MotionState<N>, m: usize) -> f64 {
    if m < N {
        y.q[m]
    } else {
        y.v[m - N]
    }
}

/// [`flat`], to write.
#[inline(always)]
fn flat_mut<const N: usize>(y: &mut MotionState<N>, m: usize) -> &mut f64 {
    if m < N {
        &mut y.q[m]
    } else {
        &mut y.v[m - N]
    }
}

/// Σ_j w_j x_j over the (w_j, x_j) of `terms`, each component's sum in their order from +0, as
/// a scalar loop per component would give it bit for bit, but two components to a vector
/// register (`wide::f64x2`: a lane's multiply and add are the scalar ones), where LLVM had kept
/// about half of these sums scalar.
#[inline(always)]
pub(super) fn lane_sums<'x, const N: usize>(
    terms: impl Iterator<Item = (f64, &'x [f64; N])> + Clone,
) -> [f64; N] {
    use wide::f64x2;
    let mut out = [0.0; N];
    let mut i = 0;
    while i + 1 < N {
        let mut sum = f64x2::ZERO;
        for (w, x) in terms.clone() {
            sum += f64x2::splat(w) * f64x2::new([x[i], x[i + 1]]);
        }
        out[i..i + 2].copy_from_slice(&sum.to_array());
        i += 2;
    }
    if i < N {
        for (w, x) in terms {
            out[i] += w * x[i];
        }
    }
    out
}

/// [`error_norm`] with the error weights `e` and `e_low` given as [`StageWeights`]. Terms of
/// zero weight may be left out (bit-identical while the stages are finite, as in
/// [`stage_state_over`]) when `y_new` takes every stage: a non-finite stage then makes the trial
/// blow up whatever the error.
#[inline(always)]
pub(super) fn error_norm_over<W: StageWeights + ?Sized, const N: usize>(
    k: &[Derivative<N>],
    start: &StepStart<N>,
    y_new: &MotionState<N>,
    e: &W,
    e_low: Option<&W>,
) -> f64 {
    use wide::f64x2;
    let h = start.h;
    let estimate = e.sums(k);
    let low = e_low.map(|low| low.sums(k));
    let mut scales = MotionState {
        q: [0.0; N],
        v: [0.0; N],
    };
    for i in 0..N {
        (scales.q[i], scales.v[i]) = start.scale.scale(i, start.y, y_new);
    }
    // Per component ((f x_q)/s_q)² + ((f x_v)/s_v)² (f = 1 changes no bit): the quotients'
    // squares two of the 2N values to a vector register, as in [`weighted_sums`]; the sums over
    // the components stay in component order.
    let squares = |d: &Derivative<N>, f: f64| -> [f64; N] {
        let pair = |x: &MotionState<N>, m: usize| f64x2::new([flat(x, m), flat(x, m + 1)]);
        let mut each = MotionState {
            q: [0.0; N],
            v: [0.0; N],
        };
        let mut m = 0;
        while m < 2 * N {
            let x = f64x2::splat(f) * pair(d, m) / pair(&scales, m);
            let [low, high] = (x * x).to_array();
            *flat_mut(&mut each, m) = low;
            *flat_mut(&mut each, m + 1) = high;
            m += 2;
        }
        std::array::from_fn(|i| each.q[i] + each.v[i])
    };
    let (mut sum, mut sum_low) = (0.0, 0.0);
    match low {
        None => squares(&estimate, h).iter().for_each(|x| sum += x),
        Some(low) => {
            let (terms, terms_low) = (squares(&estimate, 1.0), squares(&low, 1.0));
            for i in 0..N {
                sum += terms[i];
                sum_low += terms_low[i];
            }
        }
    }
    let components = (2 * N) as f64;
    match e_low {
        None => (sum / components).sqrt(),
        Some(_) => {
            let denominator = sum + 0.01 * sum_low;
            if denominator > 0.0 {
                h.abs() * sum / (denominator * components).sqrt()
            } else {
                0.0
            }
        }
    }
}

/// y + h Σ_j a_j k_j over the first `a.len()` stages.
#[inline(always)]
pub(super) fn stage_state<const N: usize>(
    y: &MotionState<N>,
    h: f64,
    a: &[f64],
    k: &[Derivative<N>],
) -> MotionState<N> {
    advanced(y, h, &a.sums(k))
}

/// [`stage_state`] for a stage, not the solution, over the terms of nonzero weight only
/// (`terms`: (stage index, weight), from [`nonzero_terms`]). Bit-identical while the stages are
/// finite: each sum starts at +0, a sum is −0 (rounding to nearest) only if both terms are, so no
/// partial sum is ever −0, and adding ±0 to a value that is not −0 leaves it unchanged. A
/// non-finite stage left out here still makes the solution non-finite, since the solution
/// ([`stage_state`]) takes every stage, zeros included: the trial is rejected as before.
#[inline(always)]
pub(super) fn stage_state_over<const N: usize>(
    y: &MotionState<N>,
    h: f64,
    terms: &[(usize, f64)],
    k: &[Derivative<N>],
) -> MotionState<N> {
    advanced(y, h, &terms.sums(k))
}

/// y + h d.
#[inline(always)]
fn advanced<const N: usize>(y: &MotionState<N>, h: f64, d: &Derivative<N>) -> MotionState<N> {
    use wide::f64x2;
    let mut out = *y;
    if N % 2 == 0 {
        // Measured: with N even (the paper model's two degrees of freedom) the component loop
        // is cheaper, since the evaluation takes a vector stage state apart again; with N odd
        // (the housing's five) the vector form is (docs/PERFORMANCE.md, "the housing's cost").
        for i in 0..N {
            out.q[i] += h * d.q[i];
            out.v[i] += h * d.v[i];
        }
        return out;
    }
    let pair = |x: &MotionState<N>, m: usize| f64x2::new([flat(x, m), flat(x, m + 1)]);
    let mut m = 0;
    while m < 2 * N {
        let [low, high] = (pair(y, m) + f64x2::splat(h) * pair(d, m)).to_array();
        *flat_mut(&mut out, m) = low;
        *flat_mut(&mut out, m + 1) = high;
        m += 2;
    }
    out
}

/// How many of `row`'s weights are not zero: the length of [`nonzero_terms`]'s array.
pub(super) const fn nonzero_count(row: &[f64]) -> usize {
    let (mut count, mut j) = (0, 0);
    while j < row.len() {
        if row[j] != 0.0 {
            count += 1;
        }
        j += 1;
    }
    count
}

/// The (index, weight) pairs of `row`'s nonzero weights, in order; `M` = [`nonzero_count`].
pub(super) const fn nonzero_terms<const M: usize>(row: &[f64]) -> [(usize, f64); M] {
    let mut terms = [(0, 0.0); M];
    let (mut n, mut j) = (0, 0);
    while j < row.len() {
        if row[j] != 0.0 {
            terms[n] = (j, row[j]);
            n += 1;
        }
        j += 1;
    }
    assert!(n == M, "M must be the row's nonzero count");
    terms
}

/// What the method carries from one call to the next: the step-size proposal, the controller's
/// previous error, and the first-same-as-last derivative. Part of a snapshot, so a restored
/// simulation continues bit-identically.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveMemory<const N: usize> {
    /// Proposed next step \[s\]; 0 = none yet.
    pub next_step: f64,
    /// Natural log of the previous accepted error ratio (PI controller), kept as a log so a
    /// step costs one ln and one exp instead of two pow.
    pub log_previous_error: f64,
    /// Time and state at which `derivative` holds f (FSAL), if valid.
    pub fsal: Option<(f64, MotionState<N>, MotionState<N>)>,
}

impl<const N: usize> Default for AdaptiveMemory<N> {
    fn default() -> Self {
        Self {
            next_step: 0.0,
            log_previous_error: LOG_ERROR_FLOOR,
            fsal: None,
        }
    }
}

/// An error-controlled integrator with the embedded pair `T`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Adaptive<const N: usize, T: Tableau> {
    /// Tolerances and limits.
    pub settings: AdaptiveSettings,
    /// Carried state of the controller.
    pub memory: AdaptiveMemory<N>,
    /// Counters.
    pub stats: SolverStats,
    #[serde(skip)]
    method: PhantomData<T>,
}

/// Dormand–Prince 5(4), 6 evaluations per step.
pub type DormandPrince<const N: usize> = Adaptive<N, Dopri5>;
/// Dormand–Prince 8(5,3), 12 evaluations per step.
pub type DormandPrince853<const N: usize> = Adaptive<N, Dop853>;

impl<const N: usize, T: Tableau> Adaptive<N, T> {
    /// A fresh integrator.
    pub fn new(settings: AdaptiveSettings) -> Self {
        Self {
            settings,
            memory: AdaptiveMemory::default(),
            stats: SolverStats::default(),
            method: PhantomData,
        }
    }

    /// Forgets the FSAL derivative; call when the system itself changed (e.g. new inputs),
    /// since it was computed for the old one.
    pub fn invalidate(&mut self) {
        self.memory.fsal = None;
    }

    fn derivative<S: SecondOrderSystem<N>>(
        &mut self,
        system: &S,
        t: f64,
        y: &MotionState<N>,
    ) -> Derivative<N> {
        self.stats.rhs_evaluations += 1;
        MotionState {
            q: y.v,
            v: system.acceleration(t, &y.q, &y.v),
        }
    }

    /// Scaled RMS norm of a derivative-like quantity relative to state y.
    fn norm(&self, d: &MotionState<N>, y: &MotionState<N>, weights: &[(f64, f64); N]) -> f64 {
        let scale = ErrorScale {
            settings: &self.settings,
            weights: *weights,
        };
        let mut sum = 0.0;
        for k in 0..N {
            let (sq, sv) = scale.scale(k, y, y);
            sum += (d.q[k] / sq).powi(2) + (d.v[k] / sv).powi(2);
        }
        (sum / (2 * N) as f64).sqrt()
    }

    /// Hairer's starting step estimate.
    fn initial_step<S: SecondOrderSystem<N>>(
        &mut self,
        system: &S,
        t: f64,
        y: &MotionState<N>,
        f0: &Derivative<N>,
        span: f64,
        weights: &[(f64, f64); N],
    ) -> f64 {
        let d0 = self.norm(y, y, weights);
        let d1 = self.norm(f0, y, weights);
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(span).min(self.settings.max_step);
        let y1 = stage_state(y, h0, &[1.0], std::slice::from_ref(f0));
        let f1 = self.derivative(system, t + h0, &y1);
        let mut diff = f1;
        for k in 0..N {
            diff.q[k] -= f0.q[k];
            diff.v[k] -= f0.v[k];
        }
        let d2 = self.norm(&diff, y, weights) / h0;
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dmax).powf(1.0 / f64::from(T::CONTROL.order))
        };
        (100.0 * h0).min(h1).min(self.settings.max_step)
    }
}

pub(crate) fn is_finite<const N: usize>(y: &MotionState<N>) -> bool {
    y.q.iter().chain(y.v.iter()).all(|x| x.is_finite())
}

impl<const N: usize, T: Tableau> Integrator<N> for Adaptive<N, T> {
    fn integrate<S: SecondOrderSystem<N>>(
        &mut self,
        system: &S,
        leg: Leg<N>,
    ) -> Result<(), SolverError> {
        let Leg {
            t0,
            t1,
            state,
            budget,
        } = leg;
        let mut t = t0;
        let mut y = *state;
        let weights: [(f64, f64); N] = std::array::from_fn(|k| system.tolerance_weights(k));
        let mut k1 = match self.memory.fsal {
            Some((tf, yf, kf)) if tf == t && yf == y => kf,
            _ => self.derivative(system, t, &y),
        };
        if !is_finite(&k1) {
            return Err(SolverError::NonFinite { time_reached: t });
        }
        let mut h = self.memory.next_step;
        if h.is_nan() || h <= 0.0 {
            h = self.initial_step(system, t, &y, &k1, t1 - t0, &weights);
        }
        h = h.min(self.settings.max_step);
        let mut sizer = StepSizer {
            control: T::CONTROL,
            last_rejected: false,
        };
        loop {
            if let Err(e) = spend_step(budget, t).and_then(|()| check_step_size(t, h)) {
                *state = y;
                self.memory.fsal = None;
                return Err(e);
            }
            let proposal = h;
            let (step, t_new, landing) = toward(t, h, t1);
            h = step;
            let settings = self.settings;
            let scale = ErrorScale {
                settings: &settings,
                weights,
            };
            let mut evaluations = 0;
            let trial = T::attempt(
                &mut |ts, ys| {
                    evaluations += 1;
                    MotionState {
                        q: ys.v,
                        v: system.acceleration(ts, &ys.q, &ys.v),
                    }
                },
                &StepStart {
                    t,
                    h,
                    t_new,
                    y: &y,
                    k1: &k1,
                    scale: &scale,
                },
            );
            self.stats.rhs_evaluations += evaluations;
            let landed_from = landing.then_some(proposal);
            let log_previous = &mut self.memory.log_previous_error;
            match sizer.judge(&trial, h, landed_from, log_previous, &mut self.stats) {
                Err(retry) => h = retry,
                Ok(h_next) => {
                    (t, y, k1) = (t_new, trial.y, trial.f);
                    h = h_next.min(self.settings.max_step);
                    if landing {
                        *state = y;
                        self.memory.next_step = h;
                        self.memory.fsal = Some((t, y, k1));
                        return Ok(());
                    }
                }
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
    use crate::Jacobian;

    /// A pair's coefficients through the generic stage loop of [`Tableau::attempt`].
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    struct GenericLoop<T>(PhantomData<T>);

    impl<T: Tableau> Tableau for GenericLoop<T> {
        const CONTROL: Control = T::CONTROL;
        const C: &'static [f64] = T::C;
        const A: &'static [&'static [f64]] = T::A;
        const B: &'static [f64] = T::B;
        const E: &'static [f64] = T::E;
        const E_LOW: Option<&'static [f64]> = T::E_LOW;
    }

    /// A two-DOF system with a one-sided Hertz contact (a kink in q̈), or NaN in q̈ at the
    /// `nan_at`-th call. It turns a NaN state into a finite derivative (`f64::max` and `min`
    /// drop a NaN), so a NaN stage is caught only where a weight, zero or not, passes it on.
    fn system(nan_at: Option<usize>) -> impl FnMut(f64, &MotionState<2>) -> Derivative<2> {
        let mut calls = 0;
        #[allow(clippy::manual_clamp)] // clamp keeps a NaN
        let absorb = |x: f64| x.max(-1e6).min(1e6);
        move |t, y: &MotionState<2>| {
            calls += 1;
            let y = MotionState {
                q: y.q.map(absorb),
                v: y.v.map(absorb),
            };
            let deflection = (y.q[0] - 0.1).max(0.0);
            let a = [
                -1e3 * deflection * deflection.sqrt() - y.q[1] * t.cos(),
                -4.0 * y.q[1] + y.q[0].sin() - 0.3 * y.v[1],
            ];
            MotionState {
                q: y.v,
                v: if nan_at == Some(calls) {
                    [f64::NAN, a[1]]
                } else {
                    a
                },
            }
        }
    }

    /// The trials of pair `T`'s own step and of the generic loop from (t, y) with step h.
    fn both<T: Tableau>(
        t: f64,
        h: f64,
        y: &MotionState<2>,
        nan_at: Option<usize>,
    ) -> [Trial<2>; 2] {
        let settings = AdaptiveSettings::default();
        let scale = ErrorScale {
            settings: &settings,
            weights: [(1.0, 1.0), (1.0, 1.0)],
        };
        let k1 = system(None)(t, y);
        let start = StepStart {
            t,
            h,
            t_new: t + h,
            y,
            k1: &k1,
            scale: &scale,
        };
        [
            T::attempt(&mut system(nan_at), &start),
            GenericLoop::<T>::attempt(&mut system(nan_at), &start),
        ]
    }

    fn bits(trial: &Trial<2>) -> Vec<u64> {
        let values = [trial.y.q, trial.y.v, trial.f.q, trial.f.v];
        let mut bits: Vec<u64> = values.iter().flatten().map(|x| x.to_bits()).collect();
        bits.push(trial.error.to_bits());
        bits
    }

    /// `T`'s written-out step (its zero weights left out) equals the generic loop's bit for
    /// bit, and a NaN at any stage blows both up.
    fn matches_the_generic_loop<T: Tableau>() {
        let mut checked = 0;
        for (i, h) in [1e-4, 3e-3, 0.05, 0.4].into_iter().enumerate() {
            for j in 0..25 {
                let phase = f64::from(j) * 0.7 + i as f64;
                let y = MotionState {
                    q: [0.1 + 0.05 * phase.sin(), phase.cos()],
                    v: [2.0 * (1.3 * phase).cos(), -0.5 * phase],
                };
                let [written_out, generic] = both::<T>(0.2 * phase, h, &y, None);
                assert!(is_finite(&written_out.y) && written_out.error.is_finite());
                assert_eq!(bits(&written_out), bits(&generic), "h {h}, state {y:?}");
                checked += 1;
            }
        }
        assert_eq!(checked, 100);
        let y = MotionState {
            q: [0.12, 0.3],
            v: [1.0, -0.2],
        };
        // Calls 1..s-1 are stages 2..=s, call s the new point.
        for call in 1..=T::B.len() {
            for trial in both::<T>(0.0, 0.01, &y, Some(call)) {
                let blown_up =
                    !(trial.error.is_finite() && is_finite(&trial.y) && is_finite(&trial.f));
                assert!(blown_up, "NaN at call {call} went unnoticed");
            }
        }
    }

    /// The vector sums against one component at a time, for `N` components.
    fn vector_sums_match_scalar_ones<const N: usize>() {
        let value =
            |j: usize, i: usize| ((j * 7 + i * 3) as f64 * 0.37).sin() * 10f64.powi(i as i32 - 2);
        let k: Vec<Derivative<N>> = (0..9)
            .map(|j| MotionState {
                q: std::array::from_fn(|i| value(j, i)),
                v: std::array::from_fn(|i| -value(j + 3, i)),
            })
            .collect();
        let weights: Vec<f64> = (0..9).map(|j| 1.0 / (j as f64 + 0.7) - 0.5).collect();
        let sums = weights[..].sums(&k);
        for i in 0..N {
            let (mut q, mut v) = (0.0_f64, 0.0_f64);
            for (w, kj) in weights.iter().zip(&k) {
                q += w * kj.q[i];
                v += w * kj.v[i];
            }
            assert_eq!(
                (sums.q[i].to_bits(), sums.v[i].to_bits()),
                (q.to_bits(), v.to_bits())
            );
        }
    }

    /// The error norm against one component at a time (the form before the vector registers),
    /// for `N` components, with and without the blended low-order estimate.
    fn error_norm_matches_the_scalar_one<const N: usize>(seed: usize) {
        let value = |j: usize, i: usize| {
            ((j * 5 + i * 11 + seed * 3) as f64 * 0.41).cos() * 10f64.powi(i as i32 - 3)
        };
        let k: Vec<Derivative<N>> = (0..7)
            .map(|j| MotionState {
                q: std::array::from_fn(|i| value(j, i)),
                v: std::array::from_fn(|i| value(j + 2, i)),
            })
            .collect();
        let (e, e_low): (Vec<f64>, Vec<f64>) = (0..7)
            .map(|j| (0.01 * (j as f64 - 2.5), 0.02 / (j as f64 + 1.0)))
            .unzip();
        let y = k[3];
        let y_new = k[4];
        let settings = AdaptiveSettings::default();
        let scale = ErrorScale {
            settings: &settings,
            weights: std::array::from_fn(|i| (1.0 + i as f64, 2.0 - 0.1 * i as f64)),
        };
        let start = StepStart {
            t: 0.0,
            h: 3e-4,
            t_new: 3e-4,
            y: &y,
            k1: &k[0],
            scale: &scale,
        };
        let h = start.h;
        let (mut sum, mut sum_low, mut sum_h) = (0.0_f64, 0.0_f64, 0.0_f64);
        for i in 0..N {
            let (sq, sv) = scale.scale(i, &y, &y_new);
            let (mut eq, mut ev, mut lq, mut lv) = (0.0, 0.0, 0.0, 0.0);
            for j in 0..7 {
                (eq, ev) = (eq + e[j] * k[j].q[i], ev + e[j] * k[j].v[i]);
                (lq, lv) = (lq + e_low[j] * k[j].q[i], lv + e_low[j] * k[j].v[i]);
            }
            sum_h += (h * eq / sq).powi(2) + (h * ev / sv).powi(2);
            sum += (eq / sq).powi(2) + (ev / sv).powi(2);
            sum_low += (lq / sq).powi(2) + (lv / sv).powi(2);
        }
        let components = (2 * N) as f64;
        let single = (sum_h / components).sqrt();
        let blended = h.abs() * sum / ((sum + 0.01 * sum_low) * components).sqrt();
        let norm = |low| error_norm_over(&k, &start, &y_new, &e[..], low);
        assert_eq!(norm(None).to_bits(), single.to_bits());
        assert_eq!(norm(Some(&e_low[..])).to_bits(), blended.to_bits());
    }

    #[test]
    fn the_error_norm_is_the_scalar_one_bit_for_bit() {
        // A term one rounding apart often leaves the root's bits alone: many states.
        for seed in 0..200 {
            error_norm_matches_the_scalar_one::<1>(seed);
            error_norm_matches_the_scalar_one::<2>(seed);
            error_norm_matches_the_scalar_one::<3>(seed);
            error_norm_matches_the_scalar_one::<4>(seed);
            error_norm_matches_the_scalar_one::<5>(seed);
        }
    }

    /// The vector sums and y + h d for `N` components.
    fn vector_forms_match_scalar_ones<const N: usize>() {
        vector_sums_match_scalar_ones::<N>();
        stage_state_matches_the_scalar_one::<N>();
    }

    #[test]
    fn vector_sums_and_stage_states_are_the_scalar_ones_bit_for_bit() {
        vector_forms_match_scalar_ones::<1>();
        vector_forms_match_scalar_ones::<2>();
        vector_forms_match_scalar_ones::<3>();
        vector_forms_match_scalar_ones::<4>();
        vector_forms_match_scalar_ones::<5>();
    }

    /// y + h d against one component at a time, for `N` components.
    fn stage_state_matches_the_scalar_one<const N: usize>() {
        let value =
            |j: usize, i: usize| ((j * 3 + i * 5) as f64 * 0.29).sin() * 10f64.powi(i as i32);
        let state = |j: usize| MotionState::<N> {
            q: std::array::from_fn(|i| value(j, i)),
            v: std::array::from_fn(|i| -value(j + 1, i)),
        };
        for (j, h) in [1e-6, 3.7e-4, 0.2].into_iter().enumerate() {
            let (y, d) = (state(j), state(j + 4));
            let stepped = stage_state(&y, h, &[1.0], std::slice::from_ref(&d));
            for i in 0..N {
                let (q, v) = (y.q[i] + h * (1.0 * d.q[i]), y.v[i] + h * (1.0 * d.v[i]));
                assert_eq!(stepped.q[i].to_bits(), q.to_bits(), "q{i} of {N}");
                assert_eq!(stepped.v[i].to_bits(), v.to_bits(), "v{i} of {N}");
            }
        }
    }

    #[test]
    fn written_out_steps_match_the_generic_loop_bit_for_bit() {
        matches_the_generic_loop::<Dopri5>();
        matches_the_generic_loop::<Dop853>();
    }

    fn run(rtol: f64, osc: &LinearOscillator, t_end: f64, outputs: u32) -> (f64, SolverStats) {
        let mut dp = DormandPrince::<1>::new(AdaptiveSettings {
            rtol,
            atol_position: rtol * 1e-3,
            atol_velocity: rtol * 1e-3 * osc.omega,
            max_step: f64::INFINITY,
        });
        (osc.sampled_error(&mut dp, t_end, outputs), dp.stats())
    }

    #[test]
    fn oscillator_matches_closed_form_and_error_falls_with_tolerance() {
        let osc = LinearOscillator::new(2.0 * std::f64::consts::PI * 50.0, 0.05);
        let mut previous = f64::INFINITY;
        for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
            let (err, stats) = run(rtol, &osc, 0.2, 20);
            assert!(err < 100.0 * rtol, "rtol {rtol}: error {err}");
            assert!(err < previous, "error did not fall: {err} >= {previous}");
            assert!(stats.steps > 0);
            previous = err;
        }
    }

    #[test]
    fn fifth_order_step_count_scaling() {
        // For a p-th order method the steps grow like rtol^(-1/(p+1)); with p = 4 error
        // control (local extrapolation to 5), 100x tighter tolerance costs ~100^(1/5) = 2.5x.
        let osc = LinearOscillator::new(2.0 * std::f64::consts::PI * 50.0, 0.0);
        let (_, s1) = run(1e-6, &osc, 1.0, 1);
        let (_, s2) = run(1e-8, &osc, 1.0, 1);
        let ratio = s2.steps as f64 / s1.steps as f64;
        assert!(
            (2.0..3.2).contains(&ratio),
            "step ratio {ratio}: {s1:?} {s2:?}"
        );
        // FSAL: 6 evaluations per attempted step plus the start-up ones.
        let attempts = s1.steps + s1.rejected;
        assert!(s1.rhs_evaluations <= 6 * attempts + 3, "{s1:?}");
    }

    /// Error at t = 1 of a damped oscillator integrated with `steps` fixed steps: a tolerance
    /// nothing can violate and a step cap make the method run at fixed steps. Also checks the
    /// evaluation count: `evaluations_per_step` per step plus the first derivative.
    fn fixed_step_error<T: Tableau>(steps: u32, evaluations_per_step: u64) -> f64 {
        let osc = LinearOscillator::new(2.0 * std::f64::consts::PI, 0.1);
        let h = 1.0 / f64::from(steps);
        let mut dp = Adaptive::<1, T>::new(AdaptiveSettings {
            rtol: 0.0,
            atol_position: 1e10,
            atol_velocity: 1e10,
            max_step: h,
        });
        dp.memory.next_step = h;
        let mut y = MotionState { q: [1.0], v: [0.0] };
        let mut budget = u64::MAX;
        for k in 0..steps {
            let (a, b) = (f64::from(k) * h, f64::from(k + 1) * h);
            dp.integrate(&osc, Leg::new(a, b, &mut y, &mut budget))
                .unwrap();
        }
        assert_eq!(dp.stats.steps, u64::from(steps));
        assert_eq!(
            dp.stats.rhs_evaluations,
            evaluations_per_step * u64::from(steps) + 1
        );
        (y.q[0] - osc.exact(1.0).0).abs()
    }

    /// The observed order of `T` from `steps` and twice as many fixed steps.
    fn observed_order<T: Tableau>(steps: u32, evaluations_per_step: u64) -> f64 {
        let e1 = fixed_step_error::<T>(steps, evaluations_per_step);
        let e2 = fixed_step_error::<T>(2 * steps, evaluations_per_step);
        (e1 / e2).log2()
    }

    #[test]
    fn fixed_step_errors_show_the_orders() {
        let fifth = observed_order::<Dopri5>(20, 6);
        assert!(
            (4.7..5.3).contains(&fifth),
            "Dormand–Prince 5(4): order {fifth}"
        );
        let eighth = observed_order::<Dop853>(8, 12);
        assert!(
            (7.5..8.7).contains(&eighth),
            "Dormand–Prince 8(5,3): order {eighth}"
        );
    }

    #[test]
    fn dop853_meets_tolerances_with_fewer_steps_than_dopri5_when_tight() {
        let osc = LinearOscillator::new(2.0 * std::f64::consts::PI * 50.0, 0.05);
        let settings = AdaptiveSettings {
            rtol: 1e-10,
            atol_position: 1e-13,
            atol_velocity: 1e-13 * osc.omega,
            max_step: f64::INFINITY,
        };
        let mut steps = Vec::new();
        for eighth in [false, true] {
            let mut y = MotionState { q: [1.0], v: [0.0] };
            let mut budget = u64::MAX;
            let stats = if eighth {
                let mut dp = DormandPrince853::<1>::new(settings);
                dp.integrate(&osc, Leg::new(0.0, 0.2, &mut y, &mut budget))
                    .unwrap();
                dp.stats
            } else {
                let mut dp = DormandPrince::<1>::new(settings);
                dp.integrate(&osc, Leg::new(0.0, 0.2, &mut y, &mut budget))
                    .unwrap();
                dp.stats
            };
            let err = (y.q[0] - osc.exact(0.2).0).abs();
            assert!(err < 1e-8, "eighth {eighth}: error {err:e}");
            steps.push(stats.steps);
        }
        assert!(
            steps[1] * 2 < steps[0],
            "DOPRI5 {} vs DOP853 {} steps",
            steps[0],
            steps[1]
        );
    }

    /// Dormand–Prince 5(4) at the default settings from q = 1 at rest over [0, t_end], in one
    /// call allowed `budget` steps.
    fn one_call(
        omega: f64,
        t_end: f64,
        mut budget: u64,
    ) -> (DormandPrince<1>, f64, Result<(), SolverError>) {
        let mut dp = DormandPrince::<1>::new(AdaptiveSettings::default());
        let mut y = MotionState { q: [1.0], v: [0.0] };
        let result = dp.integrate(
            &LinearOscillator::new(omega, 0.1),
            Leg::new(0.0, t_end, &mut y, &mut budget),
        );
        (dp, y.q[0], result)
    }

    #[test]
    fn lands_exactly_on_the_end_time() {
        let (dp, _, result) = one_call(10.0, 0.123456789, 1_000_000);
        result.unwrap();
        let (tf, _, _) = dp.memory.fsal.unwrap();
        assert_eq!(tf, 0.123456789);
    }

    #[test]
    fn budget_exhaustion_is_an_error_with_the_time_reached() {
        let (_, q, result) = one_call(1000.0, 10.0, 10);
        let err = result.unwrap_err();
        assert!(matches!(err, SolverError::TooManySteps { .. }));
        assert!(err.time_reached() > 0.0 && err.time_reached() < 10.0);
        assert!(q.is_finite());
    }

    struct Blowup;
    impl SecondOrderSystem<1> for Blowup {
        fn acceleration(&self, t: f64, _q: &[f64; 1], _v: &[f64; 1]) -> [f64; 1] {
            [if t > 0.5 { f64::NAN } else { 1.0 }]
        }
        fn acceleration_jacobian(&self, _t: f64, _q: &[f64; 1], _v: &[f64; 1]) -> Jacobian<1> {
            unreachable!()
        }
    }

    #[test]
    fn non_finite_right_hand_side_stops_at_the_last_good_point() {
        // With a relative tolerance, and without one (the scales then skip the states).
        for rtol in [1e-6, 0.0] {
            let settings = AdaptiveSettings {
                rtol,
                atol_position: 1e-9,
                atol_velocity: 1e-9,
                ..AdaptiveSettings::default()
            };
            let mut dp = DormandPrince::<1>::new(settings);
            let mut y = MotionState { q: [0.0], v: [0.0] };
            let mut budget = 100_000;
            let err = dp
                .integrate(&Blowup, Leg::new(0.0, 1.0, &mut y, &mut budget))
                .unwrap_err();
            let t = err.time_reached();
            assert!(t <= 0.5 && t > 0.49, "rtol {rtol}: {err}");
            assert!(y.q[0].is_finite() && (y.q[0] - 0.5 * t * t).abs() < 1e-9);
        }
    }

    #[test]
    fn scales_without_a_relative_tolerance_are_the_general_form_for_finite_states() {
        let settings = AdaptiveSettings {
            rtol: 0.0,
            atol_position: 3e-12,
            atol_velocity: 7e-9,
            ..AdaptiveSettings::default()
        };
        let scale = ErrorScale {
            settings: &settings,
            weights: [(1.0, 1.0), (0.146, 0.38)],
        };
        let y0 = MotionState {
            q: [-2e-5, 1e300],
            v: [0.0, -3.5],
        };
        let y1 = MotionState {
            q: [4e-5, -0.0],
            v: [1e-3, f64::MIN_POSITIVE],
        };
        for k in 0..2 {
            let (wq, wv) = scale.weights[k];
            let general = (
                settings.atol_position * wq + 0.0 * y0.q[k].abs().max(y1.q[k].abs()),
                settings.atol_velocity * wv + 0.0 * y0.v[k].abs().max(y1.v[k].abs()),
            );
            let (sq, sv) = scale.scale(k, &y0, &y1);
            assert_eq!(
                (sq.to_bits(), sv.to_bits()),
                (general.0.to_bits(), general.1.to_bits())
            );
        }
    }
}
