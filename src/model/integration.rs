//! How a simulation advances: the 2- or 5-DOF state with its integrator, one communication step
//! in pieces (slip knots) and each piece between its defect events (MODEL.md sections 7, 13).

use serde::{Deserialize, Serialize};

use super::defect::MergedEvents;
use super::dynamics::{BearingModel, Orientation, StepSystem};
use super::housing::{Housing, HousingSystem, HOUSING_DOF};
use super::regime::RegimeSolver;
use super::settings::{AdaptiveMethod, SimulationSettings, SolverKind};
use super::slip::{knot_interval, KnotValues, SlipSegment};
use super::step_system::{turned_by_series, SERIES_LIMIT};
use super::{BearingParams, Inputs};
use crate::solver::adaptive::{Adaptive, Tableau};
use crate::solver::{
    AdaptiveMemory, DormandPrince, DormandPrince853, Integrator, Leg, MotionState, Newmark,
    SecondOrderSystem, SolverError, SolverStats,
};

/// The integrator in use with its carried memory, for N degrees of freedom.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub(super) enum SolverState<const N: usize> {
    Adaptive(DormandPrince<N>),
    Adaptive853(DormandPrince853<N>),
    Newmark(Newmark),
    PerRegime(RegimeSolver<N>),
}

impl<const N: usize> SolverState<N> {
    /// `displacement_scale`: the per-regime method's (see
    /// [`super::regime::balanced_displacement_scale`]).
    pub(super) fn new(settings: &SimulationSettings, displacement_scale: f64) -> Self {
        match settings.solver {
            SolverKind::Adaptive => match settings.adaptive_method {
                AdaptiveMethod::DormandPrince5 => {
                    SolverState::Adaptive(DormandPrince::new(settings.adaptive()))
                }
                AdaptiveMethod::DormandPrince853 => {
                    SolverState::Adaptive853(DormandPrince853::new(settings.adaptive()))
                }
                AdaptiveMethod::PerRegime | AdaptiveMethod::Nystrom => {
                    SolverState::PerRegime(RegimeSolver::new(settings, displacement_scale))
                }
            },
            SolverKind::Newmark => SolverState::Newmark(Newmark::new(settings.newmark_step)),
        }
    }

    pub(super) fn invalidate(&mut self) {
        match self {
            SolverState::Adaptive(dp) => dp.invalidate(),
            SolverState::Adaptive853(dp) => dp.invalidate(),
            SolverState::PerRegime(r) => r.invalidate(),
            SolverState::Newmark(_) => {}
        }
    }

    pub(super) fn stats(&self) -> SolverStats {
        match self {
            SolverState::Adaptive(dp) => dp.stats(),
            SolverState::Adaptive853(dp) => dp.stats(),
            SolverState::PerRegime(r) => r.stats(),
            SolverState::Newmark(nm) => nm.stats,
        }
    }

    /// Whether a restored state fits the settings it came with, at `time`.
    pub(super) fn matches(&self, settings: &SimulationSettings, time: f64) -> bool {
        match (self, settings.solver) {
            (SolverState::Adaptive(dp), SolverKind::Adaptive) => {
                settings.adaptive_method == AdaptiveMethod::DormandPrince5
                    && dp.settings == settings.adaptive()
                    && memory_is_sane(&dp.memory)
            }
            (SolverState::Adaptive853(dp), SolverKind::Adaptive) => {
                settings.adaptive_method == AdaptiveMethod::DormandPrince853
                    && dp.settings == settings.adaptive()
                    && memory_is_sane(&dp.memory)
            }
            (SolverState::PerRegime(r), SolverKind::Adaptive) => {
                matches!(
                    settings.adaptive_method,
                    AdaptiveMethod::PerRegime | AdaptiveMethod::Nystrom
                ) && r.matches(settings, time)
            }
            (SolverState::Newmark(nm), SolverKind::Newmark) => nm.step == settings.newmark_step,
            _ => false,
        }
    }
}

/// The mechanical state: the paper's inner ring alone (2 DOF), or the ring in its housing with
/// the sensor (5 DOF, MODEL.md 13.2), each with its integrator.
// One per simulation, held inline: boxing the larger variant would only add an allocation.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) enum Dynamics {
    Rigid {
        motion: MotionState<2>,
        solver: SolverState<2>,
    },
    Housing {
        motion: MotionState<HOUSING_DOF>,
        solver: SolverState<HOUSING_DOF>,
    },
}

impl Dynamics {
    pub(super) fn solver_stats(&self) -> SolverStats {
        match self {
            Dynamics::Rigid { solver, .. } => solver.stats(),
            Dynamics::Housing { solver, .. } => solver.stats(),
        }
    }

    pub(super) fn invalidate(&mut self) {
        match self {
            Dynamics::Rigid { solver, .. } => solver.invalidate(),
            Dynamics::Housing { solver, .. } => solver.invalidate(),
        }
    }

    /// Positions and velocities, every component.
    pub(super) fn components(&self) -> impl Iterator<Item = f64> + '_ {
        let (q, v): (&[f64], &[f64]) = match self {
            Dynamics::Rigid { motion, .. } => (&motion.q, &motion.v),
            Dynamics::Housing { motion, .. } => (&motion.q, &motion.v),
        };
        q.iter().chain(v).copied()
    }
}

/// How the bearing's step system becomes the system integrated: itself (rigid outer ring) or
/// inside the housing.
pub(super) trait Mechanics<const N: usize> {
    type System<'a>: SecondOrderSystem<N>;
    fn system<'a>(&self, bearing: StepSystem<'a>) -> Self::System<'a>;
}

pub(super) struct Rigid;

impl Mechanics<2> for Rigid {
    type System<'a> = StepSystem<'a>;
    #[inline(always)]
    fn system<'a>(&self, bearing: StepSystem<'a>) -> StepSystem<'a> {
        bearing
    }
}

impl Mechanics<HOUSING_DOF> for Housing {
    type System<'a> = HousingSystem<'a>;
    #[inline(always)]
    fn system<'a>(&self, bearing: StepSystem<'a>) -> HousingSystem<'a> {
        HousingSystem::new(bearing, *self)
    }
}

/// Where a simulation is in time and angle, with the trigonometry of the angles (computed once
/// per place: the step from it and the outputs at it share it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Place {
    pub(super) time: f64,
    pub(super) shaft_angle: f64,
    pub(super) cage_angle: f64,
    pub(super) orientation: Orientation,
}

/// The angles at which the places' orientation was last computed directly (two libm sincos),
/// with that orientation. A place within [`SERIES_LIMIT`] of it in both angles takes it turned by
/// the angle differences, by series; a farther place becomes the anchor. So every place's
/// orientation is one series turn from a direct one (no drift, however long the run) and a pure
/// function of the anchor's angles and the place's: a restored state recomputes it bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Anchor {
    pub(super) shaft_angle: f64,
    pub(super) cage_angle: f64,
    orientation: Orientation,
}

impl Anchor {
    /// The anchor at (θ_s, θ_c) \[rad\].
    pub(super) fn new(model: &BearingModel, shaft_angle: f64, cage_angle: f64) -> Self {
        Self {
            shaft_angle,
            cage_angle,
            orientation: model.orientation(shaft_angle, cage_angle),
        }
    }

    /// Whether a place at (θ_s, θ_c) is turned from this anchor (false for a NaN angle).
    pub(super) fn reaches(&self, shaft_angle: f64, cage_angle: f64) -> bool {
        (shaft_angle - self.shaft_angle).abs() <= SERIES_LIMIT
            && (cage_angle - self.cage_angle).abs() <= SERIES_LIMIT
    }

    /// The place at `time` and (θ_s, θ_c), the anchor moved there first when out of reach.
    #[inline(always)]
    pub(super) fn place(
        &mut self,
        model: &BearingModel,
        time: f64,
        shaft_angle: f64,
        cage_angle: f64,
    ) -> Place {
        if !self.reaches(shaft_angle, cage_angle) {
            *self = Self::new(model, shaft_angle, cage_angle);
        }
        let orientation = if shaft_angle == self.shaft_angle && cage_angle == self.cage_angle {
            self.orientation
        } else {
            // Exact differences (Sterbenz) once the angles exceed half a radian.
            turned_by_series(
                model,
                &self.orientation,
                shaft_angle - self.shaft_angle,
                cage_angle - self.cage_angle,
            )
        };
        Place {
            time,
            shaft_angle,
            cage_angle,
            orientation,
        }
    }
}

impl Place {
    /// The bearing's step system from this place.
    pub(super) fn system<'a>(&self, model: &'a BearingModel, inputs: Inputs) -> StepSystem<'a> {
        StepSystem::with_orientation(
            model,
            inputs,
            self.time,
            self.shaft_angle,
            self.cage_angle,
            self.orientation,
        )
    }
}

/// Slip's working memory (derived from the state, never part of it): the knot values of the
/// current interval, the segment at the current place (a pure function of the place and the
/// inputs, so a restored simulation computes the same one), and room for a step's events.
#[derive(Clone, Debug)]
pub(super) struct SlipScratch {
    knots: KnotValues,
    /// The cage speed of the segment's rates \[rad/s\].
    cage_speed: f64,
    pub(super) segment: SlipSegment,
    events: MergedEvents,
}

impl SlipScratch {
    pub(super) fn new(params: &BearingParams, place: Place, cage_speed: f64) -> Box<Self> {
        let knots = KnotValues::new(params, knot_interval(place.cage_angle, cage_speed));
        let segment =
            SlipSegment::from_knots(params, &knots, place.time, place.cage_angle, cage_speed);
        Box::new(Self {
            knots,
            cage_speed,
            segment,
            events: MergedEvents::new(place.time, place.time, []),
        })
    }

    /// Moves the segment to `place` (new knots when the cage entered another interval).
    pub(super) fn move_to(&mut self, params: &BearingParams, place: Place, cage_speed: f64) {
        let knot = knot_interval(place.cage_angle, cage_speed);
        let (time, angle) = (place.time, place.cage_angle);
        // Within one interval at the same speed (bit for bit) the rates stand.
        if self.knots.knot == knot && self.cage_speed.to_bits() == cage_speed.to_bits() {
            self.segment.slide(&self.knots, time, angle, cage_speed);
            return;
        }
        if self.knots.knot != knot {
            self.knots = KnotValues::new(params, knot);
        }
        self.cage_speed = cage_speed;
        self.segment
            .restart(params, &self.knots, time, angle, cage_speed);
    }
}

/// One communication step's job: the model and inputs, slip's memory, where the step starts and
/// ends, and the step budget.
pub(super) struct Advance<'a> {
    pub(super) model: &'a BearingModel,
    pub(super) inputs: &'a Inputs,
    pub(super) slip: Option<&'a mut SlipScratch>,
    pub(super) anchor: &'a mut Anchor,
    pub(super) from: Place,
    pub(super) t_end: f64,
    pub(super) budget: &'a mut u64,
}

/// Integrates from `from` to `t_end` with the inputs held: in one piece, or with slip in one
/// piece per knot interval of the cage (each ball's angle is linear in time within one).
/// Returns where the state was left and the solver's verdict.
pub(super) fn advance<const N: usize, M: Mechanics<N>>(
    mechanics: &M,
    solver: &mut SolverState<N>,
    motion: &mut MotionState<N>,
    job: Advance,
) -> (Place, Result<(), SolverError>)
where
    Newmark: Integrator<N>,
{
    let Advance {
        model,
        inputs,
        mut slip,
        anchor,
        from,
        t_end,
        budget,
    } = job;
    let cage_speed = model.cage_speed(inputs.shaft_speed);
    let mut at = from;
    loop {
        // The scratch's segment is at `from` already; later pieces start at a knot.
        if at != from {
            if let Some(scratch) = slip.as_deref_mut() {
                scratch.move_to(model.params(), at, cage_speed);
            }
        }
        let (segment, events) = match slip.as_deref_mut() {
            Some(SlipScratch {
                segment, events, ..
            }) => (Some(&*segment), Some(events)),
            None => (None, None),
        };
        let sliver = 1e-12 * (t_end - at.time).abs().max(1e-9);
        let piece_end = match segment {
            Some(s) if s.end_time < t_end - sliver => s.end_time,
            _ => t_end,
        };
        let bearing = at.system(model, *inputs).with_slip(segment);
        let system = mechanics.system(bearing);
        let result = match solver {
            SolverState::Adaptive(dp) => {
                integrate_between_events(dp, &system, &bearing, events, motion, piece_end, budget)
            }
            SolverState::Adaptive853(dp) => {
                integrate_between_events(dp, &system, &bearing, events, motion, piece_end, budget)
            }
            SolverState::Newmark(nm) => {
                nm.integrate(&system, Leg::new(at.time, piece_end, motion, budget))
            }
            SolverState::PerRegime(r) => r.advance(
                &system,
                &bearing,
                events,
                motion,
                piece_end,
                piece_end == t_end,
                budget,
            ),
        };
        let reached = match &result {
            Ok(()) => piece_end,
            Err(e) => e.time_reached(),
        };
        let (shaft_angle, cage_angle) = bearing.angles(reached);
        at = anchor.place(model, reached, shaft_angle, cage_angle);
        if result.is_err() || piece_end == t_end {
            return (at, result);
        }
    }
}

/// Integrates the adaptive method over one piece of a communication step, landing on every
/// defect entry and exit inside it (kinks of the excitation). With slip the events are collected
/// in `scratch`.
#[allow(clippy::too_many_arguments)]
fn integrate_between_events<const N: usize, T: Tableau, S: SecondOrderSystem<N>>(
    integrator: &mut Adaptive<N, T>,
    system: &S,
    bearing: &StepSystem,
    scratch: Option<&mut MergedEvents>,
    motion: &mut MotionState<N>,
    t_end: f64,
    budget: &mut u64,
) -> Result<(), SolverError> {
    match (bearing.slip(), scratch) {
        (Some(segment), Some(events)) => {
            bearing.slipped_defect_events(segment, t_end, events);
            let bound = events.count_bound();
            integrate_over(
                integrator, system, bearing, events, bound, motion, t_end, budget,
            )
        }
        _ => {
            let events = bearing.defect_events(t_end);
            let bound = events.count_bound();
            integrate_over(
                integrator, system, bearing, events, bound, motion, t_end, budget,
            )
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn integrate_over<const N: usize, T: Tableau, S: SecondOrderSystem<N>>(
    integrator: &mut Adaptive<N, T>,
    system: &S,
    bearing: &StepSystem,
    events: impl Iterator<Item = f64>,
    bound: f64,
    motion: &mut MotionState<N>,
    t_end: f64,
    budget: &mut u64,
) -> Result<(), SolverError> {
    // Every defect event starts a solver step: more events than the budget can never complete,
    // so refuse at once rather than walk them (at absurd speeds there can be 10^290 in a step).
    if bound.is_nan() || bound > *budget as f64 {
        return Err(SolverError::TooManySteps {
            time_reached: bearing.start_time(),
            cap: *budget,
        });
    }
    let mut t_a = bearing.start_time();
    for t_event in events {
        integrator.integrate(system, Leg::new(t_a, t_event, motion, budget))?;
        t_a = t_event;
    }
    integrator.integrate(system, Leg::new(t_a, t_end, motion, budget))
}

pub(super) fn memory_is_sane<const N: usize>(m: &AdaptiveMemory<N>) -> bool {
    m.next_step.is_finite()
        && m.next_step >= 0.0
        && m.log_previous_error.is_finite()
        && m.log_previous_error <= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{DefectLocation, HousingParams};
    use crate::solver::Jacobian;
    use std::cell::RefCell;

    /// A system that records the times it is evaluated at.
    struct Recording<'a, S> {
        inner: S,
        times: &'a RefCell<Vec<f64>>,
    }

    impl<const N: usize, S: SecondOrderSystem<N>> SecondOrderSystem<N> for Recording<'_, S> {
        fn acceleration(&self, t: f64, q: &[f64; N], v: &[f64; N]) -> [f64; N] {
            self.times.borrow_mut().push(t);
            self.inner.acceleration(t, q, v)
        }
        fn acceleration_jacobian(&self, t: f64, q: &[f64; N], v: &[f64; N]) -> Jacobian<N> {
            self.inner.acceleration_jacobian(t, q, v)
        }
        fn tolerance_weights(&self, k: usize) -> (f64, f64) {
            self.inner.tolerance_weights(k)
        }
    }

    /// Integrates 0.05 s of `params` and checks that every defect entry and exit is the end of
    /// a step: DOPRI5 evaluates f at the end of each accepted step, so the instant is among
    /// the evaluation times, exactly. Returns the number of events.
    fn landed_events<const N: usize, M: Mechanics<N>>(
        params: BearingParams,
        mechanics: &M,
        start: MotionState<N>,
    ) -> usize {
        let inputs = Inputs {
            defect_width: 1e-3,
            ..Inputs::default()
        };
        let model = BearingModel::new(params, inputs.defect_width).unwrap();
        let segment = (params.slip > 0.0)
            .then(|| SlipSegment::new(&params, 0.0, 0.0, model.cage_speed(inputs.shaft_speed)));
        let bearing = StepSystem::new(&model, inputs, 0.0, 0.0, 0.0).with_slip(segment.as_ref());
        let t_end = 0.05;
        let events: Vec<f64> = match &segment {
            None => bearing.defect_events(t_end).collect(),
            Some(s) => {
                let mut events = MergedEvents::new(0.0, 0.0, []);
                bearing.slipped_defect_events(s, t_end, &mut events);
                events.collect()
            }
        };
        let times = RefCell::new(Vec::new());
        let system = Recording {
            inner: mechanics.system(bearing),
            times: &times,
        };
        let mut dp = DormandPrince::<N>::new(SimulationSettings::default().adaptive());
        let mut motion = start;
        let mut budget = u64::MAX;
        let mut scratch = MergedEvents::new(0.0, 0.0, []);
        integrate_between_events(
            &mut dp,
            &system,
            &bearing,
            Some(&mut scratch),
            &mut motion,
            t_end,
            &mut budget,
        )
        .unwrap();
        let times = times.into_inner();
        for t in &events {
            assert!(times.contains(t), "event at {t} s not landed on");
        }
        events.len()
    }

    /// 10^5 places, speeds changing every 1,000 (forward, fast, reversed, nearly still), each
    /// place's orientation turned from its anchor against the direct trigonometry. The angle
    /// increments are dyadic (close to 1797 and 15,500 rpm at 12 kHz), so the accumulated angles
    /// are exact and the direct computation is accurate to an ulp: the cosines and sines stay
    /// within 1e-15 (measured: 2.2e-16), whatever the run's length; turning each place from the
    /// previous one instead drifts to 9.5e-13 over this run.
    #[test]
    fn orientations_turned_from_their_anchor_stay_within_a_few_ulp_of_direct_ones() {
        let bits = |k: i32| 2f64.powi(-k);
        let increments = [
            (bits(6), bits(6) * 0.375),
            (69.0 * bits(9), 69.0 * bits(9) * 0.375),
            (-bits(5), -bits(5) * 0.375),
            (bits(20), bits(22)),
        ];
        let directions = |o: &Orientation| [o.ball_cos, o.ball_sin, o.shaft_cos, o.shaft_sin];
        for location in (0..3).filter_map(DefectLocation::from_index) {
            let params = BearingParams {
                defect_location: location,
                ..BearingParams::default()
            };
            let model = BearingModel::new(params, 1e-3).unwrap();
            let (mut shaft, mut cage) = (0.0, 0.0);
            let mut anchor = Anchor::new(&model, shaft, cage);
            let (mut worst_turn, mut worst_phase, mut anchors) = (0.0f64, 0.0f64, 0);
            for n in 0..100_000 {
                let (shaft_step, cage_step) = increments[(n / 1_000) % increments.len()];
                shaft += shaft_step;
                cage += cage_step;
                let before = anchor.shaft_angle;
                let o = anchor.place(&model, n as f64, shaft, cage).orientation;
                anchors += usize::from(anchor.shaft_angle != before);
                let direct = model.orientation(shaft, cage);
                let turned = directions(&o).into_iter().zip(directions(&direct));
                let off = turned.map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                worst_turn = worst_turn.max(off);
                // The direct phase of an outer-race or ball defect rounds its unwrapped sum.
                let phase = model.defect_phase(shaft, cage);
                let period = model.defect_period();
                let off = (o.defect_delta - direct.defect_delta).abs();
                let off = off.min(period - off) - 4.0 * f64::EPSILON * phase.abs();
                worst_phase = worst_phase.max(off);
            }
            assert!(worst_turn < 1e-15, "{location:?}: {worst_turn:e}");
            assert!(worst_phase < 1e-14, "{location:?}: {worst_phase:e}");
            assert!(anchors > 5_000, "{location:?}: {anchors} anchors");
        }
    }

    #[test]
    fn the_solver_lands_on_every_entry_and_exit_of_every_defect_kind() {
        let rigid = MotionState {
            q: [29e-6, 0.0],
            v: [0.0; 2],
        };
        for location in [
            DefectLocation::InnerRace,
            DefectLocation::OuterRace,
            DefectLocation::Ball,
        ] {
            for slip in [0.0, 0.02] {
                let params = BearingParams {
                    defect_location: location,
                    slip,
                    seed: 1,
                    ..BearingParams::default()
                };
                let n = landed_events(params, &Rigid, rigid);
                assert!(n >= 4, "{location:?}, slip {slip}: {n} events");
                let housing = HousingParams {
                    enabled: true,
                    ..HousingParams::default()
                };
                let h = Housing::new(&housing);
                let with_housing = BearingParams { housing, ..params };
                let start = h.start_state([300.0, 0.0], [29e-6, 0.0]);
                assert_eq!(landed_events(with_housing, &h, start), n);
            }
        }
    }
}
