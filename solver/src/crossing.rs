//! Error-controlled stepping whose steps may cross a communication point: a continuous extension
//! (quintic Hermite in the positions, from q, q̇ and q̈ at both ends of the last accepted step)
//! gives the state at any instant the step covers, so the step size is set by the error control
//! alone and not by the output rate. Kinks of the right-hand side are still landed on exactly
//! (the caller lists them), so a step never has one inside.
//!
//! The integrator's own state is the end of the last accepted step, which may lie past the time
//! the caller asked for; the state the caller sees at that time is interpolated. When the system
//! changes (new inputs), [`Crossing::restart`] discards the step and integration continues from the
//! interpolated state.

use serde::{Deserialize, Serialize};
use wide::f64x2;

use super::adaptive::{
    is_finite, lane_sums, AdaptiveSettings, Derivative, ErrorScale, StepStart, Tableau, Trial,
};
use super::control::{check_step_size, toward, Control, StepSizer, LOG_ERROR_FLOOR};
use super::{spend_step, MotionState, SecondOrderSystem, SolverError, SolverStats};

/// One accepted step \[t0, t1\]: the state and the acceleration at both ends.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Segment<const N: usize> {
    /// Start time \[s\].
    pub t0: f64,
    /// State at t0.
    pub y0: MotionState<N>,
    /// Derivative (q̇, q̈) at t0.
    pub f0: Derivative<N>,
    /// End time \[s\]: the integrator's current time.
    pub t1: f64,
    /// State at t1.
    pub y1: MotionState<N>,
    /// Derivative at t1 (the next step's first stage).
    pub f1: Derivative<N>,
}

impl<const N: usize> Segment<N> {
    /// State at t in \[t0, t1\]: quintic Hermite for q (exact for polynomials of degree 5, local
    /// error O(h⁶)), its derivative for q̇ (O(h⁵)). Exact at the ends.
    pub fn interpolate(&self, t: f64) -> MotionState<N> {
        if t == self.t1 {
            return self.y1;
        }
        if t == self.t0 {
            return self.y0;
        }
        let h = self.t1 - self.t0;
        let s = (t - self.t0) / h;
        let (position, velocity) = hermite_weights(s);
        let mut out = self.y0;
        if N % 2 == 1 {
            // An odd count (the housing's five) two components to a vector register, each
            // lane the loop below; for the paper model's two the loop measured cheaper.
            let (y0, y1) = (&self.y0, &self.y1);
            let values = [
                y0.q,
                y0.v.map(|v| h * v),
                self.f0.v.map(|a| h * h * a),
                y1.q,
                y1.v.map(|v| h * v),
                self.f1.v.map(|a| h * h * a),
            ];
            out.q = lane_sums(position.iter().copied().zip(&values));
            let dq = lane_sums(velocity.iter().copied().zip(&values));
            out.v = dq.map(|x| x / h);
            return out;
        }
        for i in 0..N {
            (out.q[i], out.v[i]) = self.component(i, h, (&position, &velocity));
        }
        out
    }

    /// Component i of [`Self::interpolate`] with the weights of its instant.
    #[inline(always)]
    fn component(&self, i: usize, h: f64, weights: (&[f64; 6], &[f64; 6])) -> (f64, f64) {
        let (position, velocity) = weights;
        let values = [
            self.y0.q[i],
            h * self.y0.v[i],
            h * h * self.f0.v[i],
            self.y1.q[i],
            h * self.y1.v[i],
            h * h * self.f1.v[i],
        ];
        let (mut q, mut dq) = (0.0, 0.0);
        for j in 0..6 {
            q += position[j] * values[j];
            dq += velocity[j] * values[j];
        }
        (q, dq / h)
    }
}

/// The quintic Hermite weights at s ∈ \[0, 1\] of (q0, h q̇0, h² q̈0, q1, h q̇1, h² q̈1): for the
/// position, and their derivatives in s for the velocity.
#[inline(always)]
fn hermite_weights(s: f64) -> ([f64; 6], [f64; 6]) {
    let (s2, s3) = (s * s, s * s * s);
    let (s4, s5) = (s3 * s, s3 * s2);
    // Weights 2..=6 as (position, velocity) pairs in one vector register each: the same
    // operations lane by lane as the one-weight forms (a product by 1 is exact), the position's
    // in the powers (s³, s⁴, s⁵), the velocity's in (s², s³, s⁴).
    let lanes = |position: f64, velocity: f64| f64x2::new([position, velocity]);
    let (x, y, z) = (lanes(s3, s2), lanes(s4, s3), lanes(s5, s4));
    let half = f64x2::splat(0.5);
    let pairs = [
        lanes(s, 1.0) - lanes(6.0, 18.0) * x + lanes(8.0, 32.0) * y - lanes(3.0, 15.0) * z,
        half * (lanes(1.0, 2.0) * lanes(s2, s) - lanes(3.0, 9.0) * x + lanes(3.0, 12.0) * y
            - lanes(1.0, 5.0) * z),
        lanes(10.0, 30.0) * x - lanes(15.0, 60.0) * y + lanes(6.0, 30.0) * z,
        lanes(-4.0, -12.0) * x + lanes(7.0, 28.0) * y - lanes(3.0, 15.0) * z,
        half * (lanes(1.0, 3.0) * x - lanes(2.0, 8.0) * y + lanes(1.0, 5.0) * z),
    ]
    .map(|pair| pair.to_array());
    let position = [
        1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
        pairs[0][0],
        pairs[1][0],
        pairs[2][0],
        pairs[3][0],
        pairs[4][0],
    ];
    let velocity = [
        -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
        pairs[0][1],
        pairs[1][1],
        pairs[2][1],
        pairs[3][1],
        pairs[4][1],
    ];
    (position, velocity)
}

/// A step method of [`Crossing`]: an embedded Runge–Kutta pair ([`Tableau`]) or a
/// Runge–Kutta–Nyström one ([`crate::nystrom::Nystrom`]).
pub trait StepPair: Clone + Copy + std::fmt::Debug + PartialEq + Default + 'static {
    /// The step-size controller's constants.
    const CONTROL: Control;

    /// One trial step; `f` evaluates the derivative (and counts); `damping_rate` is the
    /// system's [`SecondOrderSystem::uniform_damping_rate`] (NaN if none), which only the
    /// Nyström pairs use.
    fn attempt<const N: usize>(
        f: &mut impl FnMut(f64, &MotionState<N>) -> Derivative<N>,
        start: &StepStart<N>,
        damping_rate: f64,
    ) -> Trial<N>;
}

impl<T: Tableau> StepPair for T {
    const CONTROL: Control = T::CONTROL;

    fn attempt<const N: usize>(
        f: &mut impl FnMut(f64, &MotionState<N>) -> Derivative<N>,
        start: &StepStart<N>,
        _damping_rate: f64,
    ) -> Trial<N> {
        <T as Tableau>::attempt(f, start)
    }
}

/// One method's step-size controller state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// Proposed next step \[s\]; 0 = none yet.
    pub next_step: f64,
    /// ln of the previous accepted error ratio (PI controller).
    pub log_previous_error: f64,
}

impl Default for Controller {
    fn default() -> Self {
        Self {
            next_step: 0.0,
            log_previous_error: LOG_ERROR_FLOOR,
        }
    }
}

/// The controllers' carried state and the last accepted step. Part of a snapshot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct CrossingMemory<const N: usize> {
    /// Controller memory for pieces of the smooth kind.
    pub smooth: Controller,
    /// Controller memory for pieces of the rough kind: a piece of one kind starts from the last
    /// step of the previous piece of its kind, which met the same dynamics.
    pub rough: Controller,
    /// The last accepted step, while the system it was computed for is in force. Finite, as
    /// every accepted step is (a restored one must be checked before use).
    pub segment: Option<Segment<N>>,
}

/// The piece of the solution up to the next landing point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// The landing point \[s\].
    pub end: f64,
    /// The piece is of the rough kind (each kind has its own controller memory).
    pub rough: bool,
    /// Integrate it with the low-order pair.
    pub low_order: bool,
}

/// Where steps must end: kinks of the right-hand side, and the farthest a step may reach.
pub trait Landings<const N: usize> {
    /// The piece from t to the first landing point strictly after t.
    fn next_after(&mut self, t: f64) -> Piece;

    /// A kink predicted from `at` = (t, state, derivative) in (t, `end`): a step from t is
    /// shortened to end there instead of straddling it. None by default.
    fn predicted_kink(&mut self, _at: StatePoint<N>, _end: f64) -> Option<f64> {
        None
    }
}

/// A time, the state then and its derivative (q̇, q̈).
pub type StatePoint<'a, const N: usize> = (f64, &'a MotionState<N>, &'a Derivative<N>);

/// An error-controlled integrator whose steps cross output times: the pair `S` on the pieces
/// [`Landings`] gives as high-order ones, `R` on the low-order ones.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Crossing<const N: usize, S: StepPair, R: StepPair> {
    /// Tolerances and limits.
    pub settings: AdaptiveSettings,
    /// Carried state.
    pub memory: CrossingMemory<N>,
    /// Counters.
    pub stats: SolverStats,
    #[serde(skip)]
    method: std::marker::PhantomData<(S, R)>,
}

impl<const N: usize, S: StepPair, R: StepPair> Crossing<N, S, R> {
    /// A fresh integrator.
    pub fn new(settings: AdaptiveSettings) -> Self {
        Self {
            settings,
            memory: CrossingMemory::default(),
            stats: SolverStats::default(),
            method: std::marker::PhantomData,
        }
    }

    /// The same settings, memory and counters with other pairs (the memory does not depend on
    /// the pairs).
    pub fn with_pairs<A: StepPair, B: StepPair>(&self) -> Crossing<N, A, B> {
        Crossing {
            settings: self.settings,
            memory: self.memory,
            stats: self.stats,
            method: std::marker::PhantomData,
        }
    }

    fn controller(&self, rough: bool) -> Controller {
        if rough {
            self.memory.rough
        } else {
            self.memory.smooth
        }
    }

    /// Forgets the last step: the system changed, its continuation is no longer valid.
    pub fn restart(&mut self) {
        self.memory.segment = None;
    }

    /// The state at `t_end` if the last accepted step covers it and the caller's time `t_now`:
    /// what [`Crossing::advance`] returns then, without a step or a call to the landings.
    pub fn covered(&self, t_now: f64, t_end: f64) -> Option<MotionState<N>> {
        match self.memory.segment {
            Some(seg) if seg.t0 <= t_now && t_now <= seg.t1 && t_end <= seg.t1 => {
                Some(seg.interpolate(t_end))
            }
            _ => None,
        }
    }

    /// The state at `t_end` (>= the caller's current time `t_now`, where the state is `now`):
    /// steps until the last accepted one covers `t_end`, landing on every point `landings`
    /// gives. Without a valid segment, integration starts from (t_now, now). On error the
    /// state at the time reached is the end of `memory.segment` (or `now` if there is none).
    pub fn advance<Y: SecondOrderSystem<N>>(
        &mut self,
        system: &Y,
        t_now: f64,
        now: &MotionState<N>,
        t_end: f64,
        landings: &mut impl Landings<N>,
        step_budget: &mut u64,
    ) -> Result<MotionState<N>, SolverError> {
        if let Some(state) = self.covered(t_now, t_end) {
            return Ok(state);
        }
        // The end of an accepted step is finite (the verdict on its trial checked it, and a
        // restored memory is checked before use), a fresh start's derivative not yet.
        let (mut t, mut y, mut k1) = match self.memory.segment {
            Some(seg) if seg.t0 <= t_now && t_now <= seg.t1 => (seg.t1, seg.y1, seg.f1),
            _ => {
                self.memory.segment = None;
                self.stats.rhs_evaluations += 1;
                let f = MotionState {
                    q: now.v,
                    v: system.acceleration(t_now, &now.q, &now.v),
                };
                if !is_finite(&f) {
                    return Err(SolverError::NonFinite {
                        time_reached: t_now,
                    });
                }
                (t_now, *now, f)
            }
        };
        let weights: [(f64, f64); N] = std::array::from_fn(|k| system.tolerance_weights(k));
        let damping_rate = system.uniform_damping_rate().unwrap_or(f64::NAN);
        let mut piece = landings.next_after(t);
        let mut h = self.controller(piece.rough).next_step;
        if h.is_nan() || h <= 0.0 {
            h = (t_end - t).max(1e-9);
        }
        h = h.min(self.settings.max_step);
        let control = |piece: &Piece| {
            if piece.low_order {
                R::CONTROL
            } else {
                S::CONTROL
            }
        };
        let mut sizer = StepSizer {
            control: control(&piece),
            last_rejected: false,
        };
        let scale = ErrorScale {
            settings: &self.settings,
            weights,
        };
        loop {
            let rough = piece.rough;
            spend_step(step_budget, t)?;
            check_step_size(t, h)?;
            let proposal = h;
            // The retry of a rejected trial ends at a kink predicted inside it, if any (most
            // rejections are steps across one; predicting for every trial costs more than the
            // rejections it saves).
            let target = if sizer.last_rejected {
                landings.predicted_kink((t, &y, &k1), (t + 1.01 * h).min(piece.end))
            } else {
                None
            }
            .unwrap_or(piece.end);
            let (step, t_new, landing) = toward(t, h, target);
            h = step;
            let mut evaluations = 0;
            let mut f = |ts, ys: &MotionState<N>| {
                evaluations += 1;
                MotionState {
                    q: ys.v,
                    v: system.acceleration(ts, &ys.q, &ys.v),
                }
            };
            let start = StepStart {
                t,
                h,
                t_new,
                y: &y,
                k1: &k1,
                scale: &scale,
            };
            let trial = if piece.low_order {
                R::attempt(&mut f, &start, damping_rate)
            } else {
                S::attempt(&mut f, &start, damping_rate)
            };
            self.stats.rhs_evaluations += evaluations;
            let landed_from = landing.then_some(proposal);
            let controller = if rough {
                &mut self.memory.rough
            } else {
                &mut self.memory.smooth
            };
            let verdict = sizer.judge(
                &trial,
                h,
                landed_from,
                &mut controller.log_previous_error,
                &mut self.stats,
            );
            let h_next = match verdict {
                Ok(h_next) => h_next,
                Err(retry) => {
                    h = retry;
                    continue;
                }
            };
            h = h_next.min(scale.settings.max_step);
            controller.next_step = h;
            // Written in place, field by field once there is one: a copy of the segment into
            // the memory costs a memcpy call (with the housing's five components still when
            // the whole segment is inserted).
            let segment = match &mut self.memory.segment {
                Some(segment) => {
                    (segment.t0, segment.y0, segment.f0) = (t, y, k1);
                    (segment.t1, segment.y1, segment.f1) = (t_new, trial.y, trial.f);
                    segment
                }
                none => none.insert(Segment {
                    t0: t,
                    y0: y,
                    f0: k1,
                    t1: t_new,
                    y1: trial.y,
                    f1: trial.f,
                }),
            };
            if t_new >= t_end {
                return Ok(segment.interpolate(t_end));
            }
            (t, y, k1) = (t_new, trial.y, trial.f);
            if landing && t_new == piece.end {
                piece = landings.next_after(t);
                sizer.control = control(&piece);
                if piece.rough != rough {
                    // A piece of the other kind continues with its own last step size.
                    let next = self.controller(piece.rough).next_step;
                    if next > 0.0 && next.is_finite() {
                        h = next.min(scale.settings.max_step);
                    }
                    sizer.last_rejected = false;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::adaptive::{Dop853, Dopri5};
    use crate::test_problems::LinearOscillator;

    /// The interpolation with an odd count of components (paired lanes) is the one-component
    /// loop's to the bit.
    fn odd_interpolation_matches<const N: usize>() {
        let mut seed = 0.618_f64;
        let mut next = || {
            seed = (seed * 7919.0 + 0.377).fract();
            seed - 0.5
        };
        let mut state = || MotionState::<N> {
            q: std::array::from_fn(|_| 1e-5 * next()),
            v: std::array::from_fn(|_| 1e-2 * next()),
        };
        let segment = Segment {
            t0: 0.25,
            y0: state(),
            f0: state(),
            t1: 0.25 + 1.3e-4,
            y1: state(),
            f1: state(),
        };
        let h = segment.t1 - segment.t0;
        for k in 1..40 {
            let t = segment.t0 + h * f64::from(k) / 40.0;
            let (position, velocity) = hermite_weights((t - segment.t0) / h);
            let got = segment.interpolate(t);
            for i in 0..N {
                let (q, v) = segment.component(i, h, (&position, &velocity));
                assert_eq!(got.q[i].to_bits(), q.to_bits(), "N {N} component {i}");
                assert_eq!(got.v[i].to_bits(), v.to_bits(), "N {N} component {i}");
            }
        }
    }

    #[test]
    fn odd_component_counts_interpolate_as_the_one_component_loop() {
        odd_interpolation_matches::<1>();
        odd_interpolation_matches::<3>();
        odd_interpolation_matches::<5>();
    }

    #[test]
    fn paired_hermite_weights_are_the_one_weight_forms_bit_for_bit() {
        for k in 0..=2000 {
            let s = f64::from(k) / 2000.0 + if k % 3 == 1 { 1e-7 } else { 0.0 };
            let (s2, s3) = (s * s, s * s * s);
            let (s4, s5) = (s3 * s, s3 * s2);
            let position = [
                1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
                s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
                0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
                10.0 * s3 - 15.0 * s4 + 6.0 * s5,
                -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
                0.5 * (s3 - 2.0 * s4 + s5),
            ];
            let velocity = [
                -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
                1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
                0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
                30.0 * s2 - 60.0 * s3 + 30.0 * s4,
                -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
                0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
            ];
            let bits = |w: [f64; 6]| w.map(f64::to_bits);
            let (p, v) = hermite_weights(s);
            assert_eq!(
                (bits(p), bits(v)),
                (bits(position), bits(velocity)),
                "s = {s}"
            );
        }
    }

    #[test]
    fn quintic_hermite_is_exact_for_a_quintic() {
        // q = t^5 - 2t^3 + t: q' = 5t^4 - 6t^2 + 1, q'' = 20t^3 - 12t.
        let q = |t: f64| t.powi(5) - 2.0 * t.powi(3) + t;
        let v = |t: f64| 5.0 * t.powi(4) - 6.0 * t * t + 1.0;
        let a = |t: f64| 20.0 * t.powi(3) - 12.0 * t;
        let state = |t: f64| MotionState {
            q: [q(t)],
            v: [v(t)],
        };
        let derivative = |t: f64| MotionState {
            q: [v(t)],
            v: [a(t)],
        };
        let (t0, t1) = (0.3, 1.1);
        let seg = Segment {
            t0,
            y0: state(t0),
            f0: derivative(t0),
            t1,
            y1: state(t1),
            f1: derivative(t1),
        };
        for k in 0..=10 {
            let t = t0 + (t1 - t0) * f64::from(k) / 10.0;
            let y = seg.interpolate(t);
            assert!((y.q[0] - q(t)).abs() < 1e-13, "{t}: {} vs {}", y.q[0], q(t));
            assert!((y.v[0] - v(t)).abs() < 1e-12, "{t}: {} vs {}", y.v[0], v(t));
        }
        assert_eq!(seg.interpolate(t1), seg.y1);
        assert_eq!(seg.interpolate(t0), seg.y0);
    }

    /// Landing points every `period` s, the pieces alternately smooth and rough; records every
    /// point it handed out.
    struct Lattice {
        period: f64,
        horizon: f64,
        handed: Vec<f64>,
    }

    impl Landings<1> for Lattice {
        fn next_after(&mut self, t: f64) -> Piece {
            let k = (t / self.period).floor() + 1.0;
            let end = (k * self.period).min(self.horizon);
            self.handed.push(end);
            let rough = (k as i64) % 2 == 0;
            Piece {
                end,
                rough,
                low_order: rough,
            }
        }
    }

    const OSCILLATOR: LinearOscillator =
        LinearOscillator::new(2.0 * std::f64::consts::PI * 50.0, 0.05);

    fn settings() -> AdaptiveSettings {
        AdaptiveSettings {
            rtol: 0.0,
            atol_position: 1e-9,
            atol_velocity: 1e-9 * OSCILLATOR.omega,
            max_step: f64::INFINITY,
        }
    }

    /// Samples the oscillator at `outputs` points over 0.2 s; returns the worst position error
    /// and the solver.
    fn sampled(
        outputs: u32,
        horizon_intervals: f64,
        restart_every: Option<u32>,
    ) -> (f64, Crossing<1, Dop853, Dopri5>) {
        let mut solver = Crossing::<1, Dop853, Dopri5>::new(settings());
        let mut y = MotionState { q: [1.0], v: [0.0] };
        let dt = 0.2 / f64::from(outputs);
        let mut budget = u64::MAX;
        let mut worst: f64 = 0.0;
        for k in 0..outputs {
            if restart_every.is_some_and(|n| k % n == 0) {
                solver.restart();
            }
            let (t, t_end) = (f64::from(k) * dt, f64::from(k + 1) * dt);
            let mut landings = Lattice {
                period: 0.0123,
                horizon: t_end + horizon_intervals * dt,
                handed: Vec::new(),
            };
            y = solver
                .advance(&OSCILLATOR, t, &y, t_end, &mut landings, &mut budget)
                .unwrap();
            let segment = solver.memory.segment.unwrap();
            assert!(segment.t0 <= t_end && t_end <= segment.t1);
            // A step never passes a landing point: it ends on one or before the next.
            assert!(landings
                .handed
                .iter()
                .all(|&p| p >= segment.t1 || p <= segment.t0));
            worst = worst.max((y.q[0] - OSCILLATOR.exact(t_end).0).abs());
        }
        (worst, solver)
    }

    #[test]
    fn steps_cross_output_points_and_stay_accurate() {
        let (crossing_error, crossing) = sampled(2000, 8.0, None);
        let (landing_error, landing) = sampled(2000, 0.0, None);
        assert!(crossing_error < 1e-6, "{crossing_error:e}");
        assert!(landing_error < 1e-6, "{landing_error:e}");
        // 2000 output points: landing on each costs at least one step per interval.
        assert!(landing.stats.steps >= 2000, "{:?}", landing.stats);
        assert!(
            crossing.stats.steps * 2 < landing.stats.steps,
            "crossing {:?} vs landing {:?}",
            crossing.stats,
            landing.stats
        );
    }

    #[test]
    fn a_restart_continues_from_the_interpolated_state() {
        // Each restart starts from an interpolated state, whose error (O(h⁶) of the quintic,
        // here ~1e-6 with steps of ωh ≈ 0.6) is not under the tolerance's control: it adds up
        // over the restarts, but stays that small.
        let (error, solver) = sampled(400, 8.0, Some(7));
        let (without, _) = sampled(400, 8.0, None);
        assert!(error < 1e-5, "{error:e} (without restarts {without:e})");
        assert!(solver.stats.steps > 0);
    }

    #[test]
    fn a_covered_point_is_what_advance_returns_without_stepping() {
        let mut solver = Crossing::<1, Dop853, Dopri5>::new(settings());
        let y0 = MotionState { q: [1.0], v: [0.0] };
        let mut budget = u64::MAX;
        let landings = |t_end: f64| Lattice {
            period: 0.0123,
            horizon: t_end + 0.01,
            handed: Vec::new(),
        };
        assert_eq!(solver.covered(0.0, 1e-3), None);
        let y = solver
            .advance(
                &OSCILLATOR,
                0.0,
                &y0,
                1e-3,
                &mut landings(1e-3),
                &mut budget,
            )
            .unwrap();
        let segment = solver.memory.segment.unwrap();
        assert_eq!(solver.covered(0.0, 1e-3), Some(y));
        let inside = 0.5 * (1e-3 + segment.t1);
        let before = solver.stats;
        let stepped = solver
            .advance(
                &OSCILLATOR,
                1e-3,
                &y,
                inside,
                &mut landings(inside),
                &mut budget,
            )
            .unwrap();
        assert_eq!(solver.stats, before, "no step, no evaluation");
        assert_eq!(solver.covered(1e-3, inside), Some(stepped));
        assert_eq!(solver.covered(1e-3, segment.t1 * 1.01), None);
        solver.restart();
        assert_eq!(solver.covered(1e-3, inside), None);
    }

    #[test]
    fn a_copy_of_the_memory_continues_bit_identically() {
        let mut a = Crossing::<1, Dop853, Dopri5>::new(settings());
        let mut y = MotionState { q: [1.0], v: [0.0] };
        let mut budget = u64::MAX;
        let dt = 1e-3;
        let lattice = |t_end: f64| Lattice {
            period: 0.0123,
            horizon: t_end + dt,
            handed: Vec::new(),
        };
        for k in 0..37 {
            let t_end = f64::from(k + 1) * dt;
            y = a
                .advance(
                    &OSCILLATOR,
                    f64::from(k) * dt,
                    &y,
                    t_end,
                    &mut lattice(t_end),
                    &mut budget,
                )
                .unwrap();
        }
        let mut b = a.clone();
        let mut yb = y;
        for k in 37..80 {
            let (t, t_end) = (f64::from(k) * dt, f64::from(k + 1) * dt);
            y = a
                .advance(&OSCILLATOR, t, &y, t_end, &mut lattice(t_end), &mut budget)
                .unwrap();
            yb = b
                .advance(&OSCILLATOR, t, &yb, t_end, &mut lattice(t_end), &mut budget)
                .unwrap();
            assert_eq!(y, yb);
        }
        assert_eq!(a, b);
    }
}
