//! The per-regime adaptive methods' glue ([`AdaptiveMethod::Nystrom`], the default, and
//! [`AdaptiveMethod::PerRegime`]): a high-order pair between defect passes, where the solution is
//! smooth, and a low-order one across them (the defect events bracket each pass exactly), with
//! steps that cross communication points ([`crate::solver::crossing`]). The pairs are the
//! Runge–Kutta–Nyström 8(6) and 6(4) on the ring's equation with its uniform damping removed
//! ([`crate::solver::nystrom`]), or Dormand–Prince 8(5,3) and 5(4); a system without uniform
//! damping (the housing) takes the Dormand–Prince pairs either way. The error norm balances
//! position against velocity through the contact resonance ([`balanced_displacement_scale`]).

use serde::{Deserialize, Serialize};

use super::contact_events::ContactGeometry;
use super::defect::{DefectEvents, MergedEvents};
use super::dynamics::{BearingModel, StepSystem};
use super::settings::{AdaptiveMethod, SimulationSettings, DISPLACEMENT_SCALE, VELOCITY_SCALE};
use crate::solver::adaptive::{AdaptiveSettings, Dop853, Dopri5};
use crate::solver::crossing::{Controller, Crossing, CrossingMemory, Landings, Piece, StatePoint};
use crate::solver::nystrom::{Nystrom, Rkn6, Rkn8};
use crate::solver::{MotionState, SecondOrderSystem, SolverError, SolverStats};

/// A predicted contact change this early in a step (as a fraction of it) is where the last step
/// landed: the step is not shortened for it.
const KINK_MARGIN: f64 = 0.01;

/// How far a step may reach past the requested communication point, in communication steps.
const LOOKAHEAD_STEPS: f64 = 2.0;

/// Shortest time between defect passes \[s\] for which Dormand–Prince 8(5,3) integrates the
/// smooth stretches: it takes steps of ~0.1 ms on the 1.3 kHz ringing, and a stretch of a few
/// steps only pays its rejections at the passes' aftermath. 15,500 rpm with W = 2 mm has 0.58 ms
/// between passes: Dormand–Prince 5(4) throughout costs 10 % fewer instructions there (316 M
/// against 352 M per simulated second, about as many evaluations). The Nyström 8(6) pair pays
/// even there (257,556 evaluations against 271,111 with 6(4) throughout, and fewer rejections),
/// so it has no such limit.
const SHORTEST_SMOOTH_STRETCH: f64 = 1e-3;

/// Displacement scale \[m\] of the per-regime method's error norm: the velocity scale over the
/// contact resonance ω = √(λ_max(K_t)/M) at the static equilibrium under the load, so that a
/// position error counts as much as the velocity error of an oscillation of the same energy.
/// With the fixed 1 µm, an error rotating in phase space at the 1.3 kHz ringing of case 1 was
/// weighted 8× differently at different phases, and Dormand–Prince 8(5,3) rejected one step in
/// four (3,124 of 11,680 per simulated second; 877 with this scale). Never looser than
/// [`DISPLACEMENT_SCALE`].
pub(super) fn balanced_displacement_scale(model: &BearingModel, load: [f64; 2]) -> f64 {
    let Ok(q) = model.static_equilibrium(0.0, 0.0, load) else {
        return DISPLACEMENT_SCALE;
    };
    let (_, kt) = model.contact_force_and_tangent(&model.orientation(0.0, 0.0), None, q[0], q[1]);
    let (kxx, kxy, kyy) = (kt[(0, 0)], kt[(0, 1)], kt[(1, 1)]);
    let largest = 0.5 * (kxx + kyy) + (0.25 * (kxx - kyy).powi(2) + kxy * kxy).sqrt();
    let omega = (largest / model.params().inner_ring_mass).sqrt();
    if omega.is_finite() && omega > 0.0 {
        (VELOCITY_SCALE / omega).min(DISPLACEMENT_SCALE)
    } else {
        DISPLACEMENT_SCALE
    }
}

/// The pairs of the per-regime integrator: high-order between the passes, low-order across them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
enum Pairs<const N: usize> {
    /// Dormand–Prince 8(5,3) and 5(4) ([`AdaptiveMethod::PerRegime`]).
    DormandPrince(Crossing<N, Dop853, Dopri5>),
    /// Runge–Kutta–Nyström 8(6) and 6(4) ([`AdaptiveMethod::Nystrom`]), for a system with
    /// uniform damping.
    Nystrom(Crossing<N, Nystrom<Rkn8>, Nystrom<Rkn6>>),
}

impl<const N: usize> Pairs<N> {
    fn settings(&self) -> &AdaptiveSettings {
        match self {
            Pairs::DormandPrince(c) => &c.settings,
            Pairs::Nystrom(c) => &c.settings,
        }
    }

    fn memory(&self) -> &CrossingMemory<N> {
        match self {
            Pairs::DormandPrince(c) => &c.memory,
            Pairs::Nystrom(c) => &c.memory,
        }
    }

    fn stats(&self) -> SolverStats {
        match self {
            Pairs::DormandPrince(c) => c.stats,
            Pairs::Nystrom(c) => c.stats,
        }
    }

    /// Shortest time between passes for which the high-order pair integrates between them \[s\].
    fn shortest_smooth_stretch(&self) -> f64 {
        match self {
            Pairs::DormandPrince(_) => SHORTEST_SMOOTH_STRETCH,
            Pairs::Nystrom(_) => 0.0,
        }
    }

    /// See [`Crossing::covered`].
    fn covered(&self, t_now: f64, t_end: f64) -> Option<MotionState<N>> {
        match self {
            Pairs::DormandPrince(c) => c.covered(t_now, t_end),
            Pairs::Nystrom(c) => c.covered(t_now, t_end),
        }
    }

    fn restart(&mut self) {
        match self {
            Pairs::DormandPrince(c) => c.restart(),
            Pairs::Nystrom(c) => c.restart(),
        }
    }

    /// The Nyström pairs need uniform damping; a system without it (the housing's) continues
    /// with the Dormand–Prince pairs from the same memory.
    fn suit<S: SecondOrderSystem<N>>(&mut self, system: &S) {
        if let Pairs::Nystrom(c) = self {
            if system.uniform_damping_rate().is_none() {
                *self = Pairs::DormandPrince(c.with_pairs());
            }
        }
    }
}

/// The per-regime integrator, its error scale and its landing policy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub(super) struct RegimeSolver<const N: usize> {
    solver: Pairs<N>,
    /// See [`balanced_displacement_scale`] \[m\].
    displacement_scale: f64,
    /// The inputs changed since the last communication step: land exactly on the next point.
    /// A host that changes them tends to do so at every point, and a step past it would be
    /// thrown away.
    land_next: bool,
}

impl<const N: usize> RegimeSolver<N> {
    pub(super) fn new(settings: &SimulationSettings, displacement_scale: f64) -> Self {
        let adaptive = settings.adaptive_with(displacement_scale);
        let solver = match settings.adaptive_method {
            AdaptiveMethod::Nystrom => Pairs::Nystrom(Crossing::new(adaptive)),
            _ => Pairs::DormandPrince(Crossing::new(adaptive)),
        };
        Self {
            solver,
            displacement_scale,
            land_next: false,
        }
    }

    /// New inputs: the step past the current point was computed for the old ones.
    pub(super) fn invalidate(&mut self) {
        self.solver.restart();
        self.land_next = true;
    }

    pub(super) fn stats(&self) -> SolverStats {
        self.solver.stats()
    }

    /// Whether a restored state fits its settings and the current time.
    pub(super) fn matches(&self, settings: &SimulationSettings, time: f64) -> bool {
        let controller_ok = |c: &Controller| {
            c.next_step.is_finite()
                && c.next_step >= 0.0
                && c.log_previous_error.is_finite()
                && c.log_previous_error <= 0.0
        };
        let pairs_ok = match self.solver {
            Pairs::DormandPrince(_) => true,
            Pairs::Nystrom(_) => settings.adaptive_method == AdaptiveMethod::Nystrom,
        };
        let m = self.solver.memory();
        let segment_ok = m.segment.map_or(true, |s| {
            let values = [s.t0, s.t1]
                .into_iter()
                .chain(s.y0.q)
                .chain(s.y0.v)
                .chain(s.f0.v)
                .chain(s.y1.q)
                .chain(s.y1.v)
                .chain(s.f1.v);
            s.t0 <= time && time <= s.t1 && values.into_iter().all(f64::is_finite)
        });
        self.displacement_scale > 0.0
            && self.displacement_scale <= DISPLACEMENT_SCALE
            && pairs_ok
            && *self.solver.settings() == settings.adaptive_with(self.displacement_scale)
            && controller_ok(&m.smooth)
            && controller_ok(&m.rough)
            && segment_ok
    }

    /// Advances `motion` from the bearing's start time to `t_end` (a slip knot or the
    /// communication point; `crossing` when a step may go past it), landing on every defect
    /// entry and exit. `slip_events` holds room for the slipped events when the balls slip.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn advance<S: SecondOrderSystem<N>>(
        &mut self,
        system: &S,
        bearing: &StepSystem,
        slip_events: Option<&mut MergedEvents>,
        motion: &mut MotionState<N>,
        t_end: f64,
        crossing: bool,
        budget: &mut u64,
    ) -> Result<(), SolverError> {
        self.solver.suit(system);
        let t_now = bearing.start_time();
        // A point the last step covers needs neither the defect events nor the landings.
        if let Some(state) = self.solver.covered(t_now, t_end) {
            *motion = state;
            self.land_next = false;
            return Ok(());
        }
        let span = t_end - t_now;
        let horizon = if crossing && !self.land_next {
            // Past the end of the slip segment (a knot, at t_end or later) the system is
            // another one.
            let reach = t_end + LOOKAHEAD_STEPS * span;
            bearing
                .slip()
                .map_or(reach, |s| reach.min(s.end_time.max(t_end)))
        } else {
            t_end
        };
        self.land_next = false;
        let sliver = 1e-12 * span.max(1e-9);
        // Events past t_end cost at most the one landing that ends the step across t_end.
        let result = match (bearing.slip(), slip_events) {
            (Some(segment), Some(events)) => {
                bearing.slipped_defect_events(segment, horizon, events);
                let bound = events.count_bound();
                self.advance_over(
                    system, bearing, events, bound, horizon, sliver, motion, t_end, budget,
                )
            }
            _ => {
                let events = bearing.defect_events(horizon);
                // The bound 2(T·rate/pitch + 2) of the events over (t_now, horizon), scaled
                // to (t_now, t_end): a second DefectEvents would cost as much as its walk.
                let whole = events.count_bound();
                let bound = if whole > 0.0 {
                    (whole - 4.0) * (span / (horizon - t_now)) + 4.0
                } else {
                    whole
                };
                self.advance_over(
                    system, bearing, events, bound, horizon, sliver, motion, t_end, budget,
                )
            }
        };
        if result.is_err() {
            // The state at the time reached is the end of the last accepted step.
            if let Some(segment) = self.solver.memory().segment {
                *motion = segment.y1;
            }
            self.solver.restart();
        }
        result
    }

    #[allow(clippy::too_many_arguments)]
    fn advance_over<S: SecondOrderSystem<N>>(
        &mut self,
        system: &S,
        bearing: &StepSystem,
        events: impl PassEvents,
        bound: f64,
        horizon: f64,
        sliver: f64,
        motion: &mut MotionState<N>,
        t_end: f64,
        budget: &mut u64,
    ) -> Result<(), SolverError> {
        let t_now = bearing.start_time();
        // Every defect event ends a step: more than the budget can never complete.
        if bound.is_nan() || bound > *budget as f64 {
            return Err(SolverError::TooManySteps {
                time_reached: t_now,
                cap: *budget,
            });
        }
        // The Nyström pairs have no shortest stretch: no divisions for the time between passes.
        let shortest = self.solver.shortest_smooth_stretch();
        let mut landings = PassLandings {
            bearing,
            events,
            pending: None,
            horizon,
            sliver,
            all_rough: shortest > 0.0 && bearing.time_between_passes() < shortest,
            // A defect of no depth still has events.
            lattice_knows_passes: !bearing.model().defect().is_healthy(),
            contacts: None,
        };
        *motion = match &mut self.solver {
            Pairs::DormandPrince(c) => {
                c.advance(system, t_now, motion, t_end, &mut landings, budget)
            }
            Pairs::Nystrom(c) => c.advance(system, t_now, motion, t_end, &mut landings, budget),
        }?;
        Ok(())
    }
}

/// Defect events in time order that may say whether a ball is inside the defect between them.
trait PassEvents: Iterator<Item = f64> {
    /// See [`DefectEvents::inside_before_last`]; None if not known.
    fn inside_before_last(&self) -> Option<bool> {
        None
    }
}

impl PassEvents for DefectEvents {
    fn inside_before_last(&self) -> Option<bool> {
        DefectEvents::inside_before_last(self)
    }
}

/// The slipped events: each ball has its own lattice.
impl PassEvents for &mut MergedEvents {}

/// Where a per-regime step must end: every defect entry and exit, and the horizon; a piece is
/// rough while a ball is inside the defect, and integrated with the low-order pair then or when
/// the passes are too close for the high-order one. With Dormand–Prince 5(4) throughout, the
/// passes and the stretches between them keep separate step-size memories all the same (0.7 %
/// fewer evaluations at 15,500 rpm with W = 2 mm).
struct PassLandings<'a, I> {
    bearing: &'a StepSystem<'a>,
    events: I,
    pending: Option<f64>,
    horizon: f64,
    /// An event this close after the current time is where the last step ended \[s\].
    sliver: f64,
    /// Passes too close for the high-order pair to pay: every piece is low-order.
    all_rough: bool,
    /// A piece is rough if the event lattice says a ball is inside before the event that
    /// ends it (false when healthy: then the orientation at the middle decides, as it does
    /// when the lattice has no events).
    lattice_knows_passes: bool,
    /// The balls' geometry, to land on contact changes (None with slip).
    contacts: Option<Option<ContactGeometry>>,
}

impl<const N: usize, I: PassEvents> Landings<N> for PassLandings<'_, I> {
    fn predicted_kink(&mut self, at: StatePoint<N>, end: f64) -> Option<f64> {
        let span = end - at.0;
        // Built at the first trial: a communication step that a step crosses needs none.
        let bearing = self.bearing;
        self.contacts
            .get_or_insert_with(|| ContactGeometry::of(bearing))
            .as_ref()?
            .first_change(at, (KINK_MARGIN * span, span))
    }

    fn next_after(&mut self, t: f64) -> Piece {
        let end = loop {
            if self.pending.is_none() {
                self.pending = self.events.next();
            }
            match self.pending {
                Some(e) if e <= t + self.sliver => self.pending = None,
                Some(e) if e < self.horizon => break e,
                _ => break self.horizon,
            }
        };
        // The events bracket every pass, so the lattice's answer is the orientation's at the
        // piece's middle, without it (98 instructions a piece on case 1).
        let lattice = if self.lattice_knows_passes {
            self.events.inside_before_last()
        } else {
            None
        };
        let rough = lattice.unwrap_or_else(|| self.bearing.in_defect_pass(0.5 * (t + end)));
        Piece {
            end,
            rough,
            low_order: self.all_rough || rough,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{BearingParams, DefectLocation, Inputs};

    /// The lattice's answer after each event, and after the last, is the orientation's at the
    /// middle of the stretch before that event (or before the interval's end).
    #[test]
    fn the_lattice_says_where_a_ball_is_inside_as_the_orientation_does() {
        let mut checked = [0; 2];
        for location in [
            DefectLocation::InnerRace,
            DefectLocation::OuterRace,
            DefectLocation::Ball,
        ] {
            for (balls, width) in [(9, 0.1778e-3), (9, 2e-3), (3, 7.9e-3), (64, 1e-3)] {
                let params = BearingParams {
                    ball_count: balls,
                    defect_location: location,
                    ..BearingParams::default()
                };
                let model = BearingModel::new(params, width).unwrap();
                for (speed, t0, shaft, cage) in [
                    (188.2, 0.0, 0.0, 0.0),
                    (1623.0, 0.37, 1234.5, 501.25),
                    (-900.0, 0.125, -3.5, 17.0),
                ] {
                    let inputs = Inputs {
                        shaft_speed: speed,
                        ..Inputs::default()
                    };
                    let bearing = StepSystem::new(&model, inputs, t0, shaft, cage);
                    let t1 = t0 + 0.02;
                    let mut events = bearing.defect_events(t1);
                    let mut from = t0;
                    loop {
                        let next = events.next();
                        let to = next.unwrap_or(t1);
                        let inside = events.inside_before_last().unwrap();
                        assert_eq!(
                            inside,
                            bearing.in_defect_pass(0.5 * (from + to)),
                            "{location:?} Z {balls} W {width} ω {speed}: ({from}, {to})"
                        );
                        checked[usize::from(inside)] += 1;
                        let Some(t) = next else { break };
                        from = t;
                    }
                }
            }
        }
        assert!(checked[0] > 100 && checked[1] > 100, "{checked:?}");
        // A defect as wide as the pitch: always inside.
        let mut wide = DefectEvents::with_pitch(0.0, 1.0, 0.1, 3.0, 0.5, 0.6);
        while wide.next().is_some() {
            assert_eq!(wide.inside_before_last(), Some(true));
        }
        assert_eq!(wide.inside_before_last(), Some(true));
    }
}
