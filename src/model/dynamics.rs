//! The bearing's contacts (MODEL.md sections 3–5, 13.1, 13.3): derived constants, the ring's
//! orientation, each ball's defect phase and the contact force the solvers integrate. The
//! ball-by-ball view (the outputs' contact state, ball loads, tangent stiffness) is in
//! `dynamics/per_ball.rs`, the equilibrium in `equilibrium.rs`, the system the solvers
//! integrate in `step_system.rs`.

mod per_ball;

use std::f64::consts::TAU;

use wide::f64x2;

use super::defect::{reduce_angle, DefectGeometry};
use super::kinematics::diameter_ratio;
use super::params::DefectLocation;
use super::params::BALL_COUNT_RANGE;
use super::slip::{wrap, SlipSegment, HALF_TURN};
pub use super::step_system::StepSystem;
use super::stiffness::contact_stiffness;
use super::{BearingParams, Inputs, ModelError};
pub use per_ball::ContactState;

const MAX_BALLS: usize = BALL_COUNT_RANGE.1 as usize;

/// Angle \[rad\] past the defect's far edge beyond which a ball is surely outside it: far above
/// the rounding of Δ_i (about 1e-15 rad).
const PAST_DEFECT_MARGIN: f64 = 1e-12;

/// The directions of two balls relative to ball 1, (cos, sin) of 2π(i−1)/Z: as the two
/// cosines and the two sines, for both balls' loads at once, and as each ball's (cos, sin), for
/// the sum ball by ball. One table, so that the contact force's loop walks one pointer.
#[derive(Clone, Copy, Debug)]
struct BallPair {
    cos: f64x2,
    sin: f64x2,
    direction: [f64x2; 2],
}

/// The bearing's derived constants: stiffness, ball directions, defect geometry.
#[derive(Clone, Debug)]
pub struct BearingModel {
    params: BearingParams,
    /// Effective ball stiffness K \[N/m^1.5\].
    stiffness: f64,
    /// The directions of balls (2j, 2j + 1) relative to ball 1, zero past Z: rotated per
    /// evaluation instead of calling sin/cos per ball.
    ball_pairs: [BallPair; MAX_BALLS / 2],
    /// Balls (2j, 2j + 1)'s nominal defect phase is Δ_1 minus this \[rad\]: NaN for a ball that
    /// never meets the defect and past Z.
    pair_phase_offset: [f64x2; MAX_BALLS / 2],
    /// 2π(i−1)/Z \[rad\].
    offset_angle: [f64; MAX_BALLS],
    /// Balls per radian, Z/2π \[1/rad\].
    balls_per_radian: f64,
    /// Balls that can be inside the defect at once, plus one (see `for_each_defect_ball`).
    defect_candidates: usize,
    /// A ball whose defect phase is above this \[rad\] is surely outside the defect: its angle
    /// plus `PAST_DEFECT_MARGIN`; −∞ when healthy (no ball is ever inside).
    past_defect: f64,
    /// Cage speed / shaft speed, (1 − γ)/2 \[-\].
    cage_ratio: f64,
    /// Ball spin speed / cage speed, ω_r/ω_c = (d_m/d)(1 + γ) \[-\].
    spin_ratio: f64,
    defect: DefectGeometry,
}

/// Ball positions that deviate from the cage's (slip): a knot segment and the time τ since its
/// start \[s\]; `None` = every ball exactly at its cage position.
pub type Slip<'a> = Option<(&'a SlipSegment, f64)>;

/// The trigonometry of the ring's angles at one instant: all the per-evaluation angle work.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orientation {
    /// cos, sin of ball 1's angle θ_1 = θ_b0 + θ_c.
    pub ball_cos: f64,
    /// See `ball_cos`.
    pub ball_sin: f64,
    /// cos, sin of the shaft angle θ_s (unbalance direction).
    pub shaft_cos: f64,
    /// See `shaft_cos`.
    pub shaft_sin: f64,
    /// The defect phase of the nominal ball 1, reduced: inner race Δ_1 = (θ_f − θ_1) mod 2π;
    /// outer race Δ_1 = (θ_1 − θ_o + φ_o/2) mod 2π; ball θ_r mod π (MODEL.md 4, 13.1) \[rad\].
    pub defect_delta: f64,
}

/// The ring displacement (x, y) in the cage frame, ball 1 along its first axis: rotated once, so
/// that each ball costs a dot product with its direction in that frame.
#[inline(always)]
fn to_cage_frame(o: &Orientation, x: f64, y: f64) -> (f64, f64) {
    let (sb, cb) = (o.ball_sin, o.ball_cos);
    (x * cb + y * sb, y * cb - x * sb)
}

/// A force summed in the cage frame, rotated back to (x, y) \[N\].
#[inline(always)]
fn from_cage_frame(o: &Orientation, along: f64, across: f64) -> [f64; 2] {
    let (sb, cb) = (o.ball_sin, o.ball_cos);
    [cb * along - sb * across, sb * along + cb * across]
}

/// Balls slipping as a segment says, two at a time: each pair's directions relative to ball 1's
/// nominal position and H, each lane as `SlipSegment::direction` and `slipped_excitation` give
/// it for its ball, to the bit. A pair whose turns need more than the two-term series is done
/// ball by ball with those two; a pair that may reach the defect takes its H from
/// `slipped_excitation`, the others none (H = 0: `slipped_excitation` would return 0).
struct SlippedPairs<'a> {
    model: &'a BearingModel,
    o: &'a Orientation,
    segment: &'a SlipSegment,
    tau: f64,
    /// Every ball turns by the two-term series (`SlipSegment::all_turns_tiny`).
    all_tiny: bool,
    /// Bit i: ball i (from 0) may reach the defect (`BearingModel::balls_near_defect`).
    near: u64,
}

impl<'a> SlippedPairs<'a> {
    /// The pairs at τ after the segment start with the balls `near` the defect (a superset of
    /// [`BearingModel::balls_near_defect`] at `o`).
    #[inline(always)]
    fn new(
        model: &'a BearingModel,
        o: &'a Orientation,
        segment: &'a SlipSegment,
        tau: f64,
        near: u64,
    ) -> Self {
        Self {
            model,
            o,
            segment,
            tau,
            all_tiny: segment.all_turns_tiny(tau),
            near,
        }
    }

    /// Pairs of balls, the last one padded past Z.
    #[inline(always)]
    fn pairs(&self) -> usize {
        (self.model.params.ball_count as usize)
            .div_ceil(2)
            .min(MAX_BALLS / 2)
    }

    /// (cos, sin) of balls 2j and 2j + 1 and their H, `None` for H = 0 in both; (0, 0, 0)
    /// past Z.
    #[inline(always)]
    fn pair(&self, j: usize) -> (f64x2, f64x2, Option<f64x2>) {
        let near = (self.near >> (2 * j)) & 3 != 0;
        let direction = if self.all_tiny {
            Some(self.segment.pair_turned(j, self.tau))
        } else {
            self.segment.pair_direction(j, self.tau)
        };
        match direction {
            Some((oc, os)) if !near => (oc, os, None),
            Some((oc, os)) => (oc, os, Some(self.pair_excitation(j))),
            None => self.pair_ball_by_ball(j),
        }
    }

    /// H of balls 2j and 2j + 1 (0 past Z): seldom needed, kept out of the sum's loop.
    #[inline(never)]
    fn pair_excitation(&self, j: usize) -> f64x2 {
        let m = self.model;
        f64x2::new([2 * j, 2 * j + 1].map(|i| {
            if i >= m.params.ball_count as usize || m.defect.is_healthy() {
                0.0
            } else {
                m.slipped_excitation(self.o, self.segment, i, self.tau)
            }
        }))
    }

    /// [`Self::pair`] for turns past the two-term series, ball by ball.
    #[inline(never)]
    fn pair_ball_by_ball(&self, j: usize) -> (f64x2, f64x2, Option<f64x2>) {
        let direction = |i: usize| {
            if i >= self.model.params.ball_count as usize {
                return (0.0, 0.0);
            }
            self.segment.direction(i, self.tau)
        };
        let (a, b) = (direction(2 * j), direction(2 * j + 1));
        (
            f64x2::new([a.0, b.0]),
            f64x2::new([a.1, b.1]),
            Some(self.pair_excitation(j)),
        )
    }
}

impl BearingModel {
    /// Validates the parameters and the defect width, and derives the constants.
    pub fn new(params: BearingParams, defect_width: f64) -> Result<Self, ModelError> {
        params.validate()?;
        let stiffness = contact_stiffness(&params)?;
        let z = params.ball_count as usize;
        let pitch = TAU / f64::from(params.ball_count);
        let mut offset_cos = [0.0; MAX_BALLS];
        let mut offset_sin = [0.0; MAX_BALLS];
        let mut offset_angle = [0.0; MAX_BALLS];
        for i in 0..z {
            offset_angle[i] = pitch * i as f64;
            let (s, c) = offset_angle[i].sin_cos();
            offset_cos[i] = c;
            offset_sin[i] = s;
        }
        let pair = |values: &[f64; MAX_BALLS]| {
            std::array::from_fn(|j| f64x2::new([values[2 * j], values[2 * j + 1]]))
        };
        // What ball i's nominal defect phase is Δ_1 minus (see `nominal_excitation`); NaN, so
        // never inside the defect, for balls that never see it and past Z.
        let mut phase_offset = [f64::NAN; MAX_BALLS];
        for (i, offset) in phase_offset[..z].iter_mut().enumerate() {
            *offset = match params.defect_location {
                DefectLocation::InnerRace => offset_angle[i],
                DefectLocation::OuterRace => offset_angle[(z - i) % z],
                DefectLocation::Ball if i == 0 => 0.0,
                DefectLocation::Ball => f64::NAN,
            };
        }
        let (pair_cos, pair_sin) = (pair(&offset_cos), pair(&offset_sin));
        let direction = |i: usize| f64x2::new([offset_cos[i], offset_sin[i]]);
        let mut model = Self {
            params,
            stiffness,
            ball_pairs: std::array::from_fn(|j| BallPair {
                cos: pair_cos[j],
                sin: pair_sin[j],
                direction: [direction(2 * j), direction(2 * j + 1)],
            }),
            pair_phase_offset: pair(&phase_offset),
            offset_angle,
            balls_per_radian: 1.0 / pitch,
            defect_candidates: 0,
            past_defect: f64::NEG_INFINITY,
            cage_ratio: (1.0 - diameter_ratio(&params)) / 2.0,
            spin_ratio: params.pitch_diameter / params.ball_diameter
                * (1.0 + diameter_ratio(&params)),
            defect: DefectGeometry::new(&params, 0.0),
        };
        model.set_defect_width(defect_width)?;
        Ok(model)
    }

    /// Changes the defect width W \[m\] (an input); 0 <= W < d.
    pub fn set_defect_width(&mut self, width: f64) -> Result<(), ModelError> {
        Inputs {
            defect_width: width,
            ..Inputs::default()
        }
        .validate(&self.params)?;
        self.defect = DefectGeometry::new(&self.params, width);
        self.past_defect = if self.defect.is_healthy() {
            f64::NEG_INFINITY
        } else {
            self.defect.angle + PAST_DEFECT_MARGIN
        };
        // One more than fit in φ_f, for the ball whose Δ rounds across a lattice point.
        // Saturating: the paper's angle 2W/d_b is unbounded for a tiny bore (`as` saturates).
        self.defect_candidates = ((self.defect.angle * self.balls_per_radian) as usize)
            .saturating_add(2)
            .min(self.params.ball_count as usize);
        Ok(())
    }

    /// The parameters.
    pub fn params(&self) -> &BearingParams {
        &self.params
    }

    /// Effective ball stiffness K \[N/m^1.5\].
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// Current defect geometry.
    pub fn defect(&self) -> &DefectGeometry {
        &self.defect
    }

    /// Cage speed ω_c \[rad/s\] for shaft speed ω.
    pub fn cage_speed(&self, shaft_speed: f64) -> f64 {
        self.cage_ratio * shaft_speed
    }

    /// Ball spin speed over cage speed, ω_r/ω_c = (d_m/d)(1 + γ) \[-\].
    pub fn spin_ratio(&self) -> f64 {
        self.spin_ratio
    }

    /// Angle of the defect's leading edge relative to ball 1, θ_f − θ_1 \[rad\], unwrapped.
    pub fn defect_to_ball_angle(&self, shaft_angle: f64, cage_angle: f64) -> f64 {
        self.params.defect_start_angle + shaft_angle - self.params.ball_start_angle - cage_angle
    }

    /// The defect phase of the nominal ball 1 at (θ_s, θ_c), unwrapped \[rad\]: inner race
    /// θ_f − θ_1; outer race θ_1 − θ_o + φ_o/2; ball its spin angle θ_r = θ_r0 + (ω_r/ω_c) θ_c.
    /// A ball is in the defect when its phase, reduced by [`Self::defect_period`], is in [0, φ].
    pub fn defect_phase(&self, shaft_angle: f64, cage_angle: f64) -> f64 {
        let p = &self.params;
        match p.defect_location {
            DefectLocation::InnerRace => self.defect_to_ball_angle(shaft_angle, cage_angle),
            DefectLocation::OuterRace => {
                p.ball_start_angle + cage_angle - p.outer_defect_angle + self.defect.angle / 2.0
            }
            DefectLocation::Ball => p.ball_defect_start_angle + self.spin_ratio * cage_angle,
        }
    }

    /// Rate of [`Self::defect_phase`] for shaft speed ω \[rad/s\].
    pub fn defect_phase_rate(&self, shaft_speed: f64) -> f64 {
        let cage_speed = self.cage_speed(shaft_speed);
        match self.params.defect_location {
            DefectLocation::InnerRace => shaft_speed - cage_speed,
            DefectLocation::OuterRace => cage_speed,
            DefectLocation::Ball => self.spin_ratio * cage_speed,
        }
    }

    /// Period of the defect phase \[rad\]: 2π for a race defect, π for a ball defect (it meets the
    /// inner race at θ_r ≡ 0 and the outer race at θ_r ≡ π).
    pub fn defect_period(&self) -> f64 {
        match self.params.defect_location {
            DefectLocation::Ball => HALF_TURN,
            _ => TAU,
        }
    }

    /// The trigonometry of the angles (θ_s, θ_c), computed directly.
    pub fn orientation(&self, shaft_angle: f64, cage_angle: f64) -> Orientation {
        let (ball_sin, ball_cos) = (self.params.ball_start_angle + cage_angle).sin_cos();
        let (shaft_sin, shaft_cos) = shaft_angle.sin_cos();
        let defect_delta = match self.params.defect_location {
            DefectLocation::InnerRace => {
                reduce_angle(self.defect_to_ball_angle(shaft_angle, cage_angle), TAU)
            }
            _ => wrap(
                self.defect_phase(shaft_angle, cage_angle),
                self.defect_period(),
            ),
        };
        Orientation {
            ball_cos,
            ball_sin,
            shaft_cos,
            shaft_sin,
            defect_delta,
        }
    }

    /// (cos, sin) of ball i's direction relative to ball 1 (from 0; zero past Z).
    #[inline(always)]
    pub(super) fn ball_direction(&self, i: usize) -> f64x2 {
        self.ball_pairs[i / 2].direction[i % 2]
    }

    /// Δ_i of a ball at its cage position, in [0, 2π) (race defects; a ball defect's phase is
    /// ball 1's Δ_1): the mirrored lattice for an outer-race defect, as in `nominal_excitation`.
    #[inline(always)]
    pub(super) fn nominal_race_delta(&self, o: &Orientation, i: usize) -> f64 {
        let j = match self.params.defect_location {
            DefectLocation::OuterRace if i > 0 => self.params.ball_count as usize - i,
            _ => i,
        };
        let delta = o.defect_delta - self.offset_angle[j];
        if delta < 0.0 {
            delta + TAU
        } else {
            delta
        }
    }

    /// The defect phase of ball i, reduced, when it is `deviation` \[rad\] ahead of its cage
    /// position: `nominal` is [`Self::nominal_race_delta`] (race defects) or Δ_1 (ball).
    #[inline(always)]
    pub(super) fn slipped_delta(&self, nominal: f64, deviation: f64) -> f64 {
        match self.params.defect_location {
            DefectLocation::InnerRace => wrap(nominal - deviation, TAU),
            DefectLocation::OuterRace => wrap(nominal + deviation, TAU),
            // A ball that runs ahead has rolled further on the outer race: its spin follows.
            DefectLocation::Ball => wrap(nominal + self.spin_ratio * deviation, HALF_TURN),
        }
    }

    /// The balls (bit i = ball i, from 0) that may be within `reach` \[rad\] of the defect when
    /// at their cage positions: every ball for which `slipped_excitation`'s own test, with
    /// `reach` its segment's largest deviation, does not return 0 at once (a superset: a ball
    /// included needlessly only takes the longer way to the same H = 0). A race defect's
    /// candidates are a run of the ball lattice around Δ_1; a ball defect's is ball 1.
    #[inline(always)]
    pub(super) fn balls_near_defect(&self, o: &Orientation, reach: f64) -> u64 {
        let z = self.params.ball_count;
        let all = u64::MAX >> (64 - z);
        if self.defect.is_healthy() {
            return 0;
        }
        let mirrored = match self.params.defect_location {
            DefectLocation::InnerRace => false,
            DefectLocation::OuterRace => true,
            DefectLocation::Ball => return 1,
        };
        // `slipped_excitation` tests its 1e-9 beyond the deviation; as much again covers the
        // rounding of Δ_i and of these bounds (about 1e-15 rad).
        let reach = reach + 2e-9;
        // Ball m of the (unmirrored) lattice has Δ_1 − m·pitch in [−reach, φ + reach] (mod 2π)
        // when m is in [top − width, top] (mod Z).
        let top = (o.defect_delta + reach) * self.balls_per_radian;
        let width = (self.defect.angle + 2.0 * reach) * self.balls_per_radian;
        let zf = f64::from(z);
        // A run of Z − 1 or more, Δ_1 out of its range (or NaN): every ball.
        if !(width < zf - 1.0 && (0.0..2.0 * zf).contains(&top)) {
            return all;
        }
        // The lattice points ⌊top⌋, ⌊top⌋ − 1, ... down to top − width (`floor` would be a
        // library call without SSE4.1; top >= 0 truncates to it).
        let last = top as u32;
        let below_last = width - (top - f64::from(last));
        if below_last < 0.0 {
            return 0;
        }
        let count = below_last as u32 + 1;
        let (z, last) = (z as i32, last as i32);
        let first = last + 1 - count as i32;
        // A run of `count` < Z balls from `start`, wrapped at Z; the mirrored lattice has ball
        // i = (Z − m) mod Z, so it runs from Z − last. Both starts are in (−Z, 2Z).
        let count = last - first + 1;
        let start = if mirrored { z - last } else { first };
        let start = if start < 0 {
            start + z
        } else if start >= z {
            start - z
        } else {
            start
        };
        let run = ((1u128 << count) - 1) << start;
        (run | (run >> z)) as u64 & all
    }

    /// H_i of ball i slipping as `segment` says, τ after its start. Balls further from the
    /// defect than the segment's largest deviation are skipped without the wrap.
    #[inline(always)]
    fn slipped_excitation(
        &self,
        o: &Orientation,
        segment: &SlipSegment,
        i: usize,
        tau: f64,
    ) -> f64 {
        let nominal = match self.params.defect_location {
            DefectLocation::Ball => {
                if i > 0 {
                    return 0.0;
                }
                o.defect_delta
            }
            _ => {
                let nominal = self.nominal_race_delta(o, i);
                let reach = segment.max_deviation + 1e-9;
                if nominal > self.defect.angle + reach && nominal < TAU - reach {
                    return 0.0;
                }
                nominal
            }
        };
        self.defect
            .excitation(self.slipped_delta(nominal, segment.deviation(i, tau)))
    }

    /// The ball k0 = ⌊Δ_1/pitch⌋ of the lattice Δ_1 − 2π k/Z (race defects): the one nearest
    /// behind the defect's leading edge. Every other ball's Δ is its Δ plus a whole number of
    /// pitches (to rounding, far below `PAST_DEFECT_MARGIN`): when it is past the defect's far
    /// edge, so are all.
    #[inline(always)]
    fn nearest_ball_behind_defect(&self, o: &Orientation) -> usize {
        // Δ_1/pitch < Z: through u32, a cheaper conversion than to usize, with the same value.
        ((o.defect_delta * self.balls_per_radian) as u32 as usize)
            .min(self.params.ball_count as usize - 1)
    }

    /// Whether no ball at its cage position can be inside the defect (its Δ in [0, φ]): false
    /// means perhaps.
    #[inline(always)]
    pub(super) fn no_ball_in_defect(&self, o: &Orientation) -> bool {
        let angle = self.defect.angle;
        // Healthy, in one test.
        if self.past_defect == f64::NEG_INFINITY {
            return true;
        }
        match self.params.defect_location {
            DefectLocation::Ball => !(o.defect_delta >= 0.0 && o.defect_delta <= angle),
            _ => {
                let nearest = self.nearest_ball_behind_defect(o);
                o.defect_delta - self.offset_angle[nearest] > self.past_defect
            }
        }
    }

    /// Calls `f(i, H_i)` for each ball inside the defect (H_i > 0 or at its edges), found from
    /// Δ_1 directly instead of testing every ball: ball k0 = ⌊Δ_1/pitch⌋ is the nearest behind
    /// the leading edge, and balls k0−1, k0−2, ... follow at one pitch each. An outer-race
    /// defect's balls are the same lattice mirrored (Δ_i = Δ_1 + 2π i/Z); a ball defect is on
    /// ball 1 only.
    #[inline(always)]
    fn for_each_defect_ball(&self, o: &Orientation, mut f: impl FnMut(usize, f64)) {
        if self.defect.is_healthy() {
            return;
        }
        let z = self.params.ball_count as usize;
        let mirrored = match self.params.defect_location {
            DefectLocation::InnerRace => false,
            DefectLocation::OuterRace => true,
            DefectLocation::Ball => {
                let h = self.defect.excitation(o.defect_delta);
                if h > 0.0 {
                    f(0, h);
                }
                return;
            }
        };
        let nearest = self.nearest_ball_behind_defect(o);
        if o.defect_delta - self.offset_angle[nearest] > self.defect.angle + PAST_DEFECT_MARGIN {
            return;
        }
        for j in 0..self.defect_candidates {
            let i = if j <= nearest {
                nearest - j
            } else {
                nearest + z - j
            };
            let mut delta = o.defect_delta - self.offset_angle[i];
            if delta < 0.0 {
                delta += TAU;
            }
            let h = self.defect.excitation(delta);
            if h > 0.0 {
                f(if mirrored && i > 0 { z - i } else { i }, h);
            }
        }
    }

    /// Total contact force (F_cx, F_cy) \[N\] with the ring at (x, y) \[m\]: the hot path.
    /// A branch-free healthy sum over all balls, then a correction for the one or two balls
    /// inside the defect (instead of an angle test per ball).
    #[inline]
    pub fn contact_force(&self, o: &Orientation, x: f64, y: f64) -> [f64; 2] {
        let (k, clearance) = (self.stiffness, self.params.radial_clearance);
        let (along, across) = to_cage_frame(o, x, y);
        let pairs = (self.params.ball_count as usize).div_ceil(2);
        let (along2, across2) = (f64x2::splat(along), f64x2::splat(across));
        let (k2, clearance2) = (f64x2::splat(k), f64x2::splat(clearance));
        let mut sum = f64x2::ZERO;
        for pair in &self.ball_pairs[..pairs] {
            // Two balls' loads at once, then summed ball by ball (along and across in the two
            // lanes) in ball order, as the scalar sum: the same rounding, the same bits. A
            // padded ball past Z has direction (0, 0) and load 0, and adds an exact +0.0.
            let raw = along2 * pair.cos + across2 * pair.sin - clearance2;
            // Neither ball in contact (raw <= 0 or NaN): both loads are +0, and adding ±0
            // changes no sum (see `sum_slipped_pairs`). Skipped, which also shortens the chain
            // of dependent additions, the latency of the evaluation.
            if !raw.simd_gt(f64x2::ZERO).any() {
                continue;
            }
            // fast_max(raw, 0) is `if raw > 0 { raw } else { 0 }`, NaN included.
            let overlap = raw.fast_max(f64x2::ZERO);
            let q = (k2 * overlap * overlap.sqrt()).to_array();
            sum += f64x2::splat(q[0]) * pair.direction[0];
            sum += f64x2::splat(q[1]) * pair.direction[1];
        }
        let [f_along, f_across] = sum.to_array();
        if self.no_ball_in_defect(o) {
            return from_cage_frame(o, f_along, f_across);
        }
        let [f_along, f_across] = self.defect_correction(o, along, across, [f_along, f_across]);
        from_cage_frame(o, f_along, f_across)
    }

    /// The cage-frame force `healthy` \[N\] corrected for the balls inside the defect, with
    /// the ring at (along, across) \[m\] in the cage frame: seldom needed, so kept out of
    /// [`Self::contact_force`] (its registers and stack).
    #[inline(never)]
    fn defect_correction(
        &self,
        o: &Orientation,
        along: f64,
        across: f64,
        healthy: [f64; 2],
    ) -> [f64; 2] {
        let (k, clearance) = (self.stiffness, self.params.radial_clearance);
        let [mut f_along, mut f_across] = healthy;
        self.for_each_defect_ball(o, |i, h| {
            let [oc, os] = self.ball_direction(i).to_array();
            let healthy = (along * oc + across * os - clearance).max(0.0);
            let faulty = (healthy - h).max(0.0);
            let dq = k * (faulty * faulty.sqrt() - healthy * healthy.sqrt());
            f_along += dq * oc;
            f_across += dq * os;
        });
        [f_along, f_across]
    }

    /// [`Self::contact_force`] with every ball at its own, slipped angle: each ball's
    /// direction and defect phase from the knot segment.
    #[inline(always)]
    pub fn contact_force_slipping(
        &self,
        o: &Orientation,
        segment: &SlipSegment,
        tau: f64,
        x: f64,
        y: f64,
    ) -> [f64; 2] {
        let near = self.balls_near_defect(o, segment.max_deviation);
        let (along, across) = to_cage_frame(o, x, y);
        let reach = segment.max_angle_from_cage(tau);
        let [f_along, f_across] = if near == 0 && segment.all_turns_tiny(tau) {
            // The usual case, without a test per pair: every turn by the two-term series and
            // no ball near the defect.
            let pairs = (self.params.ball_count as usize)
                .div_ceil(2)
                .min(MAX_BALLS / 2);
            self.sum_slipped_pairs(along, across, reach, pairs, |j| {
                let (oc, os) = segment.pair_turned(j, tau);
                (oc, os, None)
            })
        } else {
            let balls = SlippedPairs::new(self, o, segment, tau, near);
            self.sum_slipped_pairs_of(&balls, along, across, reach)
        };
        from_cage_frame(o, f_along, f_across)
    }

    /// [`Self::sum_slipped_pairs`] of `balls`, each pair tested for its turns and the defect:
    /// out of the usual case's way (its registers and stack).
    #[inline(never)]
    fn sum_slipped_pairs_of(
        &self,
        balls: &SlippedPairs,
        along: f64,
        across: f64,
        reach: f64,
    ) -> [f64; 2] {
        self.sum_slipped_pairs(along, across, reach, balls.pairs(), |j| balls.pair(j))
    }

    /// The cage-frame contact force of `pairs` pairs of balls with the ring at (along, across)
    /// in the cage frame \[m\], each ball within `reach` \[rad\] of its cage position: two
    /// balls at a time as in `contact_force`, summed ball by ball in ball order, each pair's
    /// directions and H from `pair` (see [`SlippedPairs::pair`]). An H of 0 is not subtracted
    /// (x − 0 is x, −0 included).
    ///
    /// A pair that cannot touch (both balls out of contact wherever they are within `reach`)
    /// is skipped: its loads would be +0, and adding ±0 changes no sum, which starts at +0 and
    /// is never −0 (x + (−x) is +0). Turning a unit vector by at most `reach` changes its dot
    /// product with (along, across) by at most (|along| + |across|)·reach; the margin covers
    /// the rounding of the directions and an H rounded below 0 (sin of π rounded up).
    #[inline(always)]
    fn sum_slipped_pairs(
        &self,
        along: f64,
        across: f64,
        reach: f64,
        pairs: usize,
        pair: impl Fn(usize) -> (f64x2, f64x2, Option<f64x2>),
    ) -> [f64; 2] {
        let (along2, across2) = (f64x2::splat(along), f64x2::splat(across));
        let clearance = f64x2::splat(self.params.radial_clearance);
        let k = f64x2::splat(self.stiffness);
        let apart = self.apart_below(along, across, reach);
        let mut sum = f64x2::ZERO;
        for j in 0..pairs {
            if self.pair_apart(j, along2, across2, apart) {
                continue;
            }
            let (oc, os, h) = pair(j);
            let mut overlap = along2 * oc + across2 * os - clearance;
            if let Some(h) = h {
                overlap -= h;
            }
            let contact = overlap.fast_max(f64x2::ZERO);
            let q = k * contact * contact.sqrt();
            // Ball 2j's (along, across) terms, then ball 2j + 1's: the products of `q` in each.
            let (along_terms, across_terms) = ((q * oc).to_array(), (q * os).to_array());
            sum += f64x2::new([along_terms[0], across_terms[0]]);
            sum += f64x2::new([along_terms[1], across_terms[1]]);
        }
        sum.to_array()
    }

    /// The bound below which [`Self::pair_apart`] finds a pair's nominal dot products with the
    /// ring at (along, across) \[m\] in the cage frame, its balls within `reach` \[rad\] of
    /// their cage positions (see [`Self::sum_slipped_pairs`]).
    #[inline(always)]
    pub(super) fn apart_below(&self, along: f64, across: f64, reach: f64) -> f64x2 {
        let size = along.abs() + across.abs();
        let margin = 1e-12 * (size + self.params.radial_clearance + self.defect.max_depth);
        f64x2::splat(self.params.radial_clearance - size * reach - margin)
    }

    /// Whether both balls of pair j are out of contact wherever they are within the reach
    /// that `apart` was made for (see [`Self::apart_below`]; NaN is never apart).
    #[inline(always)]
    pub(super) fn pair_apart(&self, j: usize, along: f64x2, across: f64x2, apart: f64x2) -> bool {
        let pair = &self.ball_pairs[j];
        let nominal = along * pair.cos + across * pair.sin;
        nominal.simd_lt(apart).all()
    }

    /// The contact force with or without slip.
    #[inline(always)]
    pub fn contact_force_with(&self, o: &Orientation, slip: Slip, x: f64, y: f64) -> [f64; 2] {
        match slip {
            None => self.contact_force(o, x, y),
            Some((segment, tau)) => self.contact_force_slipping(o, segment, tau, x, y),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_contact_force_matches_the_per_ball_sum() {
        let locations = [DefectLocation::InnerRace, DefectLocation::OuterRace];
        for (z, width, location) in [(9, 0.1778e-3), (9, 5e-3), (64, 7.9e-3), (3, 2e-3)]
            .into_iter()
            .flat_map(|(z, w)| locations.map(|l| (z, w, l)))
        {
            let p = BearingParams {
                ball_count: z,
                defect_location: location,
                ..Default::default()
            };
            let m = BearingModel::new(p, width).unwrap();
            for k in 0..2000 {
                let shaft = 0.0137 * k as f64;
                let o = m.orientation(shaft, 0.4 * shaft);
                let (x, y) = (30e-6 + 1e-8 * k as f64, -3e-6);
                let fast = m.contact_force(&o, x, y);
                let slow = m.contact_state(&o, None, x, y).force;
                let scale = 1.0 + slow[0].abs() + slow[1].abs();
                assert!(
                    (fast[0] - slow[0]).abs() < 1e-12 * scale,
                    "{fast:?} {slow:?}"
                );
                assert!(
                    (fast[1] - slow[1]).abs() < 1e-12 * scale,
                    "{fast:?} {slow:?}"
                );
            }
        }
    }

    #[test]
    fn two_lane_slipping_force_is_the_ball_by_ball_sum_to_the_bit() {
        let locations = [
            DefectLocation::InnerRace,
            DefectLocation::OuterRace,
            DefectLocation::Ball,
        ];
        let (mut checked, mut in_defect) = (0, 0);
        for (z, width, slip) in [
            (9, 0.1778e-3, 0.01),
            (9, 2e-3, 0.2),
            (3, 5e-3, 0.05),
            (10, 0.0, 0.02),
        ] {
            for location in locations {
                let p = BearingParams {
                    ball_count: z,
                    defect_location: location,
                    slip,
                    ..Default::default()
                };
                let m = BearingModel::new(p, width).unwrap();
                for k in 0..400 {
                    let (shaft, cage_speed) = (0.0371 * k as f64, 70.0);
                    let segment = SlipSegment::new(&p, 0.0, 0.4 * shaft, cage_speed);
                    let o = m.orientation(shaft, 0.4 * shaft);
                    // τ from a few µs (the two-term turn) to a turn past the series limits.
                    for tau in [3e-6, 8e-5, 4e-3, 0.3] {
                        let (x, y) = (30e-6 * (0.01 * k as f64).cos(), -25e-6 + 1e-7 * k as f64);
                        let fast = m.contact_force_slipping(&o, &segment, tau, x, y);
                        let (along, across) = to_cage_frame(&o, x, y);
                        let (mut f_along, mut f_across) = (0.0, 0.0);
                        for i in 0..z as usize {
                            let (oc, os) = segment.direction(i, tau);
                            let h = m.slipped_excitation(&o, &segment, i, tau);
                            in_defect += usize::from(h > 0.0);
                            let raw = along * oc + across * os - p.radial_clearance - h;
                            let overlap = if raw > 0.0 { raw } else { 0.0 };
                            let q = m.stiffness() * overlap * overlap.sqrt();
                            f_along += q * oc;
                            f_across += q * os;
                        }
                        let slow = from_cage_frame(&o, f_along, f_across);
                        assert_eq!(
                            fast.map(f64::to_bits),
                            slow.map(f64::to_bits),
                            "{p:?} {k} {tau}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(
            checked == 19_200 && in_defect > 500,
            "{checked} {in_defect}"
        );
    }

    #[test]
    fn balls_near_the_defect_include_every_ball_the_exact_test_keeps() {
        let (mut kept, mut marked) = (0, 0);
        for (z, width) in [
            (9, 0.1778e-3),
            (9, 2e-3),
            (3, 5e-3),
            (64, 7.9e-3),
            (16, 0.3e-3),
        ] {
            for location in [DefectLocation::InnerRace, DefectLocation::OuterRace] {
                let p = BearingParams {
                    ball_count: z,
                    defect_location: location,
                    ..Default::default()
                };
                let m = BearingModel::new(p, width).unwrap();
                let pitch = TAU / f64::from(z);
                for k in 0..5000 {
                    let shaft = 0.00731 * k as f64;
                    let o = m.orientation(shaft, 0.4 * shaft);
                    // Deviations from none to past half a pitch.
                    let deviation = [0.0, 1e-4, 0.02, 0.3, 0.6 * pitch][k % 5];
                    let near = m.balls_near_defect(&o, deviation);
                    let reach = deviation + 1e-9;
                    for i in 0..z as usize {
                        let nominal = m.nominal_race_delta(&o, i);
                        let exact = nominal <= m.defect.angle + reach || nominal >= TAU - reach;
                        kept += usize::from(exact);
                        marked += (near >> i & 1) as usize;
                        assert!(
                            !exact || near >> i & 1 == 1,
                            "Z {z}, {location:?}, k {k}: ball {i} missing from {near:b}"
                        );
                    }
                    // A run no longer than the lattice points the interval can hold.
                    let most = ((m.defect.angle + 2.0 * reach) / pitch).floor() as u32 + 1;
                    assert!(near.count_ones() <= most.min(z), "{near:b}, at most {most}");
                }
            }
        }
        assert!(
            kept > 10_000 && marked < 2 * kept,
            "{kept} kept, {marked} marked"
        );
    }

    #[test]
    fn healthy_contact_force_is_the_sum_over_every_ball_to_the_bit() {
        // Pairs out of contact are skipped; the sum over every ball in ball order, loads of +0
        // included, must give the same bits (NaN displacements too).
        let (mut skipped, mut summed) = (0, 0);
        for z in [3, 9, 10, 64] {
            let p = BearingParams {
                ball_count: z,
                ..Default::default()
            };
            let m = BearingModel::new(p, 0.0).unwrap();
            for k in 0..3000 {
                let shaft = 0.0137 * k as f64;
                let o = m.orientation(shaft, 0.4 * shaft);
                let r = [0.0, 15e-6, 21e-6, 40e-6, f64::NAN][k % 5];
                let (x, y) = (r * (0.01 * k as f64).cos(), r * (0.01 * k as f64).sin());
                let (along, across) = to_cage_frame(&o, x, y);
                let (mut f_along, mut f_across) = (0.0, 0.0);
                for i in 0..z as usize {
                    let [oc, os] = m.ball_direction(i).to_array();
                    let raw = along * oc + across * os - p.radial_clearance;
                    let overlap = if raw > 0.0 { raw } else { 0.0 };
                    let q = m.stiffness() * overlap * overlap.sqrt();
                    f_along += q * oc;
                    f_across += q * os;
                    summed += usize::from(raw > 0.0);
                    skipped += usize::from(raw <= 0.0);
                }
                let slow = from_cage_frame(&o, f_along, f_across);
                let fast = m.contact_force(&o, x, y);
                assert_eq!(
                    fast.map(f64::to_bits),
                    slow.map(f64::to_bits),
                    "Z {z}, k {k}"
                );
            }
        }
        assert!(skipped > 10_000 && summed > 10_000, "{skipped} {summed}");
    }

    #[test]
    fn a_defect_wider_than_the_circle_makes_every_ball_a_candidate() {
        // Found by the call-sequence fuzzer (tests/fmi/fuzz/): paper_defect_angle with a bore of
        // 1e-300 m gives φ_f = 2W/d_b ~ 1e296 rad, and the candidate count overflowed (a panic in
        // debug builds, one candidate instead of Z in release).
        let p = BearingParams {
            bore_diameter: 1e-300,
            paper_defect_angle: true,
            ..Default::default()
        };
        let m = BearingModel::new(p, 1e-4).unwrap();
        assert_eq!(m.defect_candidates, p.ball_count as usize);
        let o = m.orientation(0.3, 0.12);
        let fast = m.contact_force(&o, 30e-6, -3e-6);
        let slow = m.contact_state(&o, None, 30e-6, -3e-6).force;
        assert!(
            (fast[0] - slow[0]).abs() <= 1e-12 * (1.0 + slow[0].abs()),
            "{fast:?} {slow:?}"
        );
        assert!(
            (fast[1] - slow[1]).abs() <= 1e-12 * (1.0 + slow[1].abs()),
            "{fast:?} {slow:?}"
        );
    }
}
