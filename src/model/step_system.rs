//! The bearing over one communication step (MODEL.md sections 2, 5 and 13): inputs constant,
//! angles linear in time, the defect events inside the step; what the solvers integrate.

use std::f64::consts::TAU;

use nalgebra::Matrix2;
use wide::f64x2;

use super::defect::{reduce_angle, DefectEvents, MergedEvents};
use super::dynamics::{BearingModel, ContactState, Orientation, Slip};
use super::params::DefectLocation;
use super::slip::{wrap, SlipSegment, HALF_TURN};
use super::Inputs;
use crate::solver::{Jacobian, SecondOrderSystem};

/// Taylor coefficients (−1)^k/(2k+1)! of sin, k = 1..=5.
const SIN_SERIES: [f64; 5] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
];
/// Taylor coefficients (−1)^k/(2k)! of cos, k = 1..=6.
const COS_SERIES: [f64; 6] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
];

/// Largest angle increment \[rad\] rotated by series rather than recomputed: 15,500 rpm over a
/// 1/12,000 s step is 0.135 rad.
pub(super) const SERIES_LIMIT: f64 = 0.25;

/// (sin φ, cos φ) for |φ| <= SERIES_LIMIT by Taylor series to φ^11 and φ^12 (truncation
/// < 3e-18): an angle increment within a step, far cheaper than libm's sincos.
#[inline(always)]
pub(super) fn small_angle_sin_cos(phi: f64) -> (f64, f64) {
    let (sin, cos) = small_angles_sin_cos(f64x2::new([phi, 0.0]));
    (sin.to_array()[0], cos.to_array()[0])
}

/// [`small_angle_sin_cos`] of two angles at once, one per lane (vector instructions): each
/// lane's operations and rounding are those of one angle alone.
#[inline(always)]
pub(super) fn small_angles_sin_cos(phi: f64x2) -> (f64x2, f64x2) {
    let p2 = phi * phi;
    let mut sin = f64x2::splat(SIN_SERIES[4]);
    for k in (0..4).rev() {
        sin = sin * p2 + f64x2::splat(SIN_SERIES[k]);
    }
    let mut cos = f64x2::splat(COS_SERIES[5]);
    for k in (0..5).rev() {
        cos = cos * p2 + f64x2::splat(COS_SERIES[k]);
    }
    (phi + phi * p2 * sin, f64x2::ONE + p2 * cos)
}

/// `o` turned by the angle increments `shaft_step` and `cage_step` \[rad\], each at most
/// [`SERIES_LIMIT`] in magnitude: the ball and shaft directions by series, the defect phase by its
/// increment (what [`StepSystem::orientation`] does within a step).
#[inline(always)]
pub(super) fn turned_by_series(
    model: &BearingModel,
    o: &Orientation,
    shaft_step: f64,
    cage_step: f64,
) -> Orientation {
    let (sin, cos) = small_angles_sin_cos(f64x2::new([cage_step, shaft_step]));
    let ([sc, ss], [cc, cs]) = (sin.to_array(), cos.to_array());
    let delta = match model.params().defect_location {
        DefectLocation::InnerRace => {
            let mut delta = o.defect_delta + (shaft_step - cage_step);
            if delta >= TAU {
                delta -= TAU;
            } else if delta < 0.0 {
                delta += TAU;
            }
            delta
        }
        DefectLocation::OuterRace => wrap(o.defect_delta + cage_step, TAU),
        DefectLocation::Ball => wrap(o.defect_delta + model.spin_ratio() * cage_step, HALF_TURN),
    };
    Orientation {
        ball_cos: o.ball_cos * cc - o.ball_sin * sc,
        ball_sin: o.ball_sin * cc + o.ball_cos * sc,
        shaft_cos: o.shaft_cos * cs - o.shaft_sin * ss,
        shaft_sin: o.shaft_sin * cs + o.shaft_cos * ss,
        defect_delta: delta,
    }
}

/// The bearing over one communication step: inputs constant, angles linear in time from the
/// step start. This is what the solvers integrate.
#[derive(Clone, Copy, Debug)]
pub struct StepSystem<'a> {
    model: &'a BearingModel,
    inputs: Inputs,
    start_time: f64,
    start_shaft_angle: f64,
    start_cage_angle: f64,
    cage_speed: f64,
    /// M e ω² \[N\].
    unbalance: f64,
    inverse_mass: f64,
    /// Orientation at the step start, rotated by the angle increments at each evaluation.
    start_orientation: Orientation,
    /// Every ball's deviation from its cage position over this step (slip), if any.
    slip: Option<&'a SlipSegment>,
}

impl<'a> StepSystem<'a> {
    /// The system from `start_time` with the given angles \[rad\] there.
    pub fn new(
        model: &'a BearingModel,
        inputs: Inputs,
        start_time: f64,
        start_shaft_angle: f64,
        start_cage_angle: f64,
    ) -> Self {
        let start_orientation = model.orientation(start_shaft_angle, start_cage_angle);
        Self::with_orientation(
            model,
            inputs,
            start_time,
            start_shaft_angle,
            start_cage_angle,
            start_orientation,
        )
    }

    /// As [`Self::new`], with `model.orientation(start_shaft_angle, start_cage_angle)` computed
    /// by the caller (once per place instead of once per system).
    pub fn with_orientation(
        model: &'a BearingModel,
        inputs: Inputs,
        start_time: f64,
        start_shaft_angle: f64,
        start_cage_angle: f64,
        start_orientation: Orientation,
    ) -> Self {
        let p = model.params();
        Self {
            model,
            inputs,
            start_time,
            start_shaft_angle,
            start_cage_angle,
            cage_speed: model.cage_speed(inputs.shaft_speed),
            unbalance: p.inner_ring_mass * p.eccentricity * inputs.shaft_speed * inputs.shaft_speed,
            inverse_mass: 1.0 / p.inner_ring_mass,
            start_orientation,
            slip: None,
        }
    }

    /// The system with the balls slipping as `segment` says; the step must not leave the
    /// segment's knot interval.
    pub fn with_slip(mut self, segment: Option<&'a SlipSegment>) -> Self {
        self.slip = segment;
        self
    }

    /// The model.
    pub fn model(&self) -> &'a BearingModel {
        self.model
    }

    /// The slip segment in force, if any.
    pub fn slip(&self) -> Option<&'a SlipSegment> {
        self.slip
    }

    /// The balls' slip at time t.
    #[inline(always)]
    pub fn slip_at(&self, t: f64) -> Slip<'a> {
        self.slip.map(|segment| (segment, t - segment.start_time))
    }

    /// Orientation at time t: the start orientation rotated by ω τ and ω_c τ (τ = t − t0),
    /// by series when the increments are small, else computed afresh.
    #[inline(always)]
    pub fn orientation(&self, t: f64) -> Orientation {
        let tau = t - self.start_time;
        let shaft_step = self.inputs.shaft_speed * tau;
        let cage_step = self.cage_speed * tau;
        // Both limits in one vector test (NaN passes, as with two scalar ones).
        let steps = f64x2::new([cage_step, shaft_step]).abs();
        if steps.simd_gt(f64x2::splat(SERIES_LIMIT)).any() {
            return self.orientation_afresh(t);
        }
        turned_by_series(self.model, &self.start_orientation, shaft_step, cage_step)
    }

    /// [`Self::orientation`] for the outputs, evaluated at the start: there the start's own
    /// orientation, which is what the series gives bit for bit (it turns by sin 0 = ±0 and
    /// cos 0 = 1, which leave every nonzero cosine and sine as it is, and adds ±0 to a defect
    /// phase that needs no reduction when strictly inside its period; the speeds finite).
    #[inline]
    pub fn orientation_at(&self, t: f64) -> Orientation {
        let o = &self.start_orientation;
        // Every cosine and sine in (0, 1] in magnitude (so neither 0 nor NaN).
        let nonzero = |c: f64, s: f64| {
            let magnitude = f64x2::new([c, s]).abs();
            (magnitude.simd_gt(f64x2::ZERO) & magnitude.simd_le(f64x2::ONE)).all()
        };
        let unchanged = (self.inputs.shaft_speed - self.cage_speed).is_finite()
            && nonzero(o.ball_cos, o.ball_sin)
            && nonzero(o.shaft_cos, o.shaft_sin)
            && o.defect_delta > 0.0
            && o.defect_delta < self.model.defect_period();
        if t == self.start_time && unchanged {
            *o
        } else {
            self.orientation_later(t)
        }
    }

    /// [`Self::orientation`] called, not inlined: the branch in [`Self::orientation_at`] is
    /// then not replaced by computing both sides.
    #[inline(never)]
    fn orientation_later(&self, t: f64) -> Orientation {
        self.orientation(t)
    }

    /// [`Self::orientation`] computed directly from the angles at t: seldom, so out of line.
    #[inline(never)]
    fn orientation_afresh(&self, t: f64) -> Orientation {
        let (shaft, cage) = self.angles(t);
        self.model.orientation(shaft, cage)
    }

    /// Start time of the step \[s\].
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// (θ_s, θ_c) at time t \[rad\].
    #[inline]
    pub fn angles(&self, t: f64) -> (f64, f64) {
        let dt = t - self.start_time;
        (
            self.start_shaft_angle + self.inputs.shaft_speed * dt,
            self.start_cage_angle + self.cage_speed * dt,
        )
    }

    /// The defect entry/exit instants in (start_time, t_end), every ball at its cage position:
    /// the lattice of the defect phase, one ball every [`Self::defect_spacing`].
    pub fn defect_events(&self, t_end: f64) -> DefectEvents {
        let m = self.model;
        DefectEvents::with_pitch(
            self.start_time,
            t_end,
            m.defect_phase(self.start_shaft_angle, self.start_cage_angle),
            m.defect_phase_rate(self.inputs.shaft_speed),
            self.defect_spacing(),
            m.defect().angle,
        )
    }

    /// The defect entry/exit instants in (start_time, t_end) of balls slipping as `segment`
    /// says (the step must stay in its knot interval), into `out`: each ball's phase is linear
    /// in time with its own rate, one lattice per ball that can reach a defect edge in the step.
    pub fn slipped_defect_events(&self, segment: &SlipSegment, t_end: f64, out: &mut MergedEvents) {
        out.reset(self.start_time, t_end);
        if self.model.defect().angle <= 0.0 {
            return;
        }
        let mut candidates = self.slipped_event_candidates(segment, t_end);
        while candidates != 0 {
            let ball = candidates.trailing_zeros() as usize;
            candidates &= candidates - 1;
            if let Some(lattice) = self.slipped_ball_events(segment, t_end, ball) {
                out.push(lattice);
            }
        }
    }

    /// The balls (bit i = ball i) that may reach a defect edge before t_end: a superset of
    /// those [`Self::slipped_ball_events`] finds, as `balls_near_defect` finds the balls near
    /// the defect, with the sweep of the step and the events' margin added to the deviation
    /// (a ball defect has the one ball).
    fn slipped_event_candidates(&self, segment: &SlipSegment, t_end: f64) -> u64 {
        let m = self.model;
        let balls = match m.params().defect_location {
            DefectLocation::Ball => 1,
            _ => m.params().ball_count,
        };
        if m.defect().is_healthy() {
            return u64::MAX >> (64 - balls);
        }
        let rate = m.defect_phase_rate(self.inputs.shaft_speed);
        let sweep = (rate.abs() + segment.max_rate()) * (t_end - self.start_time).abs();
        let tau0 = self.start_time - segment.start_time;
        let reach = segment.max_angle_from_cage(tau0) + sweep * (1.0 + 1e-9) + 2e-9 * TAU;
        m.balls_near_defect(&self.start_orientation, reach)
    }

    /// The entries and exits of ball `ball` (from 0) in (start_time, t_end), if it can reach a
    /// defect edge in the step.
    #[inline(always)]
    fn slipped_ball_events(
        &self,
        segment: &SlipSegment,
        t_end: f64,
        ball: usize,
    ) -> Option<DefectEvents> {
        let m = self.model;
        let t0 = self.start_time;
        let angle = m.defect().angle;
        let tau0 = t0 - segment.start_time;
        let rate = m.defect_phase_rate(self.inputs.shaft_speed);
        let span = t_end - t0;
        let o = &self.start_orientation;
        let (nominal, pitch, sign) = match m.params().defect_location {
            DefectLocation::InnerRace => (m.nominal_race_delta(o, ball), TAU, -1.0),
            DefectLocation::OuterRace => (m.nominal_race_delta(o, ball), TAU, 1.0),
            DefectLocation::Ball => (o.defect_delta, HALF_TURN, m.spin_ratio()),
        };
        let margin = 1e-9 * pitch;
        let phase = m.slipped_delta(nominal, segment.deviation(ball, tau0));
        let ball_rate = rate + sign * segment.rate(ball);
        let sweep = ball_rate * span;
        let reaches_an_edge = if sweep > 0.0 {
            (phase < angle + margin && phase + sweep >= angle - margin)
                || phase + sweep >= pitch - margin
        } else if sweep < 0.0 {
            (phase > angle - margin && phase + sweep <= angle + margin) || phase + sweep <= margin
        } else {
            false
        };
        reaches_an_edge.then(|| DefectEvents::with_pitch(t0, t_end, phase, ball_rate, pitch, angle))
    }

    /// Contact force \[N\] at time t for the ring displaced by (x, y) \[m\] relative to the
    /// outer ring, with the balls slipping if the step says so.
    #[inline(always)]
    pub fn contact_force(&self, o: &Orientation, t: f64, x: f64, y: f64) -> [f64; 2] {
        match self.slip {
            None => self.model.contact_force(o, x, y),
            Some(segment) => {
                self.model
                    .contact_force_slipping(o, segment, t - segment.start_time, x, y)
            }
        }
    }

    /// M e ω² \[N\].
    pub fn unbalance(&self) -> f64 {
        self.unbalance
    }

    /// Whether a ball at its cage position is inside the defect at time t, between an entry
    /// and its exit of [`Self::defect_events`]: the pieces the per-regime method integrates
    /// with its low-order pair.
    pub fn in_defect_pass(&self, t: f64) -> bool {
        let m = self.model;
        let defect = m.defect();
        if defect.is_healthy() {
            return false;
        }
        let spacing = self.defect_spacing();
        defect.angle >= spacing
            || reduce_angle(self.orientation(t).defect_delta, spacing) <= defect.angle
    }

    /// Time from a defect exit to the next entry \[s\] (infinite when healthy or at rest).
    pub fn time_between_passes(&self) -> f64 {
        let m = self.model;
        if m.defect().is_healthy() {
            return f64::INFINITY;
        }
        let rate = m.defect_phase_rate(self.inputs.shaft_speed).abs();
        ((self.defect_spacing() - m.defect().angle) / rate).max(0.0)
    }

    /// Defect phase between two balls' passes \[rad\]: race defects meet a ball every pitch,
    /// a ball defect only ball 1, whose phase is reduced by its period.
    fn defect_spacing(&self) -> f64 {
        let m = self.model;
        match m.params().defect_location {
            DefectLocation::Ball => m.defect_period(),
            _ => TAU / f64::from(m.params().ball_count),
        }
    }

    /// External plus unbalance force \[N\].
    #[inline]
    pub fn applied_force(&self, o: &Orientation) -> [f64; 2] {
        [
            self.inputs.load_x + self.unbalance * o.shaft_cos,
            self.inputs.load_y + self.unbalance * o.shaft_sin,
        ]
    }

    /// Acceleration \[m/s²\] given the contact force.
    #[inline]
    fn acceleration_from(&self, applied: [f64; 2], contact: [f64; 2], v: &[f64; 2]) -> [f64; 2] {
        let c = self.model.params().damping;
        [
            (applied[0] - c * v[0] - contact[0]) * self.inverse_mass,
            (applied[1] - c * v[1] - contact[1]) * self.inverse_mass,
        ]
    }

    /// [`SecondOrderSystem::acceleration`], the balls slipping or not: one function for each,
    /// the orientation and the contact force inlined.
    #[inline(never)]
    fn acceleration_of<const SLIPPING: bool>(
        &self,
        t: f64,
        q: &[f64; 2],
        v: &[f64; 2],
    ) -> [f64; 2] {
        let o = self.orientation(t);
        let contact = if SLIPPING {
            self.contact_force(&o, t, q[0], q[1])
        } else {
            self.model.contact_force(&o, q[0], q[1])
        };
        self.acceleration_from(self.applied_force(&o), contact, v)
    }

    /// Acceleration and contact state at time t.
    pub fn evaluate(&self, t: f64, q: &[f64; 2], v: &[f64; 2]) -> ([f64; 2], ContactState) {
        let o = self.orientation_at(t);
        let contact = self.model.contact_state(&o, self.slip_at(t), q[0], q[1]);
        (
            self.acceleration_from(self.applied_force(&o), contact.force, v),
            contact,
        )
    }
}

impl StepSystem<'_> {
    /// Per-ball loads \[N\] at time t \[s\] and displacement q \[m\], at the same contact
    /// point as [`StepSystem::evaluate`] (see [`BearingModel::ball_loads`]).
    /// `q` is the inner ring's displacement relative to the outer ring \[m\].
    pub fn ball_loads(&self, t: f64, q: &[f64; 2], loads: &mut [f64]) {
        self.model
            .ball_loads(&self.orientation(t), self.slip_at(t), q[0], q[1], loads);
    }
}

impl SecondOrderSystem<2> for StepSystem<'_> {
    #[inline]
    fn acceleration(&self, t: f64, q: &[f64; 2], v: &[f64; 2]) -> [f64; 2] {
        // One function per contact model, each with its orientation and contact force inlined.
        match self.slip {
            None => self.acceleration_of::<false>(t, q, v),
            Some(_) => self.acceleration_of::<true>(t, q, v),
        }
    }

    /// C/(2M): the damping acts on the ring's velocity alone ([`Self::acceleration_from`]).
    #[inline(always)]
    fn uniform_damping_rate(&self) -> Option<f64> {
        Some(0.5 * self.model.params().damping * self.inverse_mass)
    }

    fn acceleration_jacobian(&self, t: f64, q: &[f64; 2], _v: &[f64; 2]) -> Jacobian<2> {
        let (_, kt) =
            self.model
                .contact_force_and_tangent(&self.orientation(t), self.slip_at(t), q[0], q[1]);
        let c = self.model.params().damping;
        (
            -kt * self.inverse_mass,
            Matrix2::identity() * (-c * self.inverse_mass),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::BearingParams;
    use crate::solver::nystrom::damping_is_uniform;

    #[test]
    fn the_damping_is_uniform_at_c_over_2m() {
        let m = BearingModel::new(BearingParams::default(), 1e-3).unwrap();
        let sys = StepSystem::new(&m, Inputs::default(), 0.0, 0.3, 0.1);
        assert_eq!(sys.uniform_damping_rate(), Some(100.0));
        for (q, v) in [
            ([2e-6, -3e-5], [0.01, -0.02]),
            ([-1e-5, -4e-5], [-0.3, 0.2]),
        ] {
            assert!(damping_is_uniform(&sys, 1e-4, &q, &v, 1e-12));
        }
    }
    /// `z` balls slipping by `slip` of their spacing, the defect at `location`.
    fn slipping_bearing(z: u32, location: DefectLocation, slip: f64) -> BearingParams {
        BearingParams {
            ball_count: z,
            defect_location: location,
            slip,
            ..BearingParams::default()
        }
    }

    #[test]
    fn slipped_event_candidates_hold_every_ball_that_reaches_an_edge() {
        let (mut reaching, mut candidates, mut balls) = (0, 0, 0);
        for location in [DefectLocation::InnerRace, DefectLocation::OuterRace] {
            for (z, width, slip) in [
                (9, 0.1778e-3, 0.01),
                (9, 2e-3, 0.2),
                (3, 5e-3, 0.5),
                (64, 1e-3, 0.05),
            ] {
                let params = slipping_bearing(z, location, slip);
                let m = BearingModel::new(params, width).unwrap();
                let inputs = Inputs {
                    shaft_speed: 400.0,
                    defect_width: width,
                    ..Inputs::default()
                };
                let cage_speed = m.cage_speed(inputs.shaft_speed);
                let segment = SlipSegment::new(&params, 0.0, 0.0, cage_speed);
                for k in 0..4000 {
                    // Steps from 1 µs to 1 ms anywhere in the knot interval.
                    let t0 = segment.end_time * k as f64 / 4000.0;
                    let span = [1e-6, 8.3e-5, 1e-3][k % 3];
                    let (shaft, cage) = (inputs.shaft_speed * t0, cage_speed * t0);
                    let sys =
                        StepSystem::new(&m, inputs, t0, shaft, cage).with_slip(Some(&segment));
                    let near = sys.slipped_event_candidates(&segment, t0 + span);
                    candidates += near.count_ones();
                    balls += z;
                    for ball in 0..z as usize {
                        if sys.slipped_ball_events(&segment, t0 + span, ball).is_some() {
                            reaching += 1;
                            assert!(
                                near >> ball & 1 == 1,
                                "{location:?} Z {z}, k {k}: ball {ball} not in {near:b}"
                            );
                        }
                    }
                }
            }
        }
        // Far fewer candidates than balls: the filter spares most of them.
        assert!(
            reaching > 1000 && candidates < balls / 4,
            "{reaching} reaching, {candidates} candidates of {balls}"
        );
    }

    #[test]
    fn the_orientation_at_the_start_is_the_series_one_to_the_bit() {
        let bits = |o: Orientation| {
            [
                o.ball_cos,
                o.ball_sin,
                o.shaft_cos,
                o.shaft_sin,
                o.defect_delta,
            ]
            .map(f64::to_bits)
        };
        let mut shortcuts = 0;
        for location in [
            DefectLocation::InnerRace,
            DefectLocation::OuterRace,
            DefectLocation::Ball,
        ] {
            let m = BearingModel::new(slipping_bearing(9, location, 0.0), 1e-3).unwrap();
            // Angles from zero (a sine of 0, a phase of 0) through a long run's.
            for (k, shaft_speed) in (0..3000).zip([188.0, -1600.0, 0.0].into_iter().cycle()) {
                let inputs = Inputs {
                    shaft_speed,
                    ..Inputs::default()
                };
                let shaft = [0.0, -0.0, 3.7e-3 * k as f64, 1.3e4 + k as f64][k % 4];
                let sys = StepSystem::new(&m, inputs, 0.5, shaft, 0.4 * shaft);
                let o = sys.orientation_at(0.5);
                shortcuts += usize::from(o == sys.start_orientation);
                assert_eq!(bits(o), bits(sys.orientation(0.5)), "{location:?} {k}");
            }
        }
        assert!(shortcuts > 4000, "{shortcuts}");
    }

    #[test]
    fn rotated_orientation_matches_direct_trigonometry() {
        let m = BearingModel::new(BearingParams::default(), 1e-3).unwrap();
        let inputs = Inputs {
            shaft_speed: 1600.0,
            ..Inputs::default()
        };
        let sys = StepSystem::new(&m, inputs, 0.25, 123.4, 56.7);
        for tau in [0.0, 1e-6, 8.3e-5, 3e-4, 1e-3] {
            let rotated = sys.orientation(0.25 + tau);
            let (shaft, cage) = sys.angles(0.25 + tau);
            let direct = m.orientation(shaft, cage);
            for (a, b) in [
                (rotated.ball_cos, direct.ball_cos),
                (rotated.ball_sin, direct.ball_sin),
                (rotated.shaft_cos, direct.shaft_cos),
                (rotated.shaft_sin, direct.shaft_sin),
                (rotated.defect_delta, direct.defect_delta),
            ] {
                assert!((a - b).abs() < 1e-12, "tau {tau}: {a} vs {b}");
            }
        }
    }
}
