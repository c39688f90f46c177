//! Slip of the balls (MODEL.md 13.3) and the seeded random numbers behind it and the sensor noise
//! (13.4).
//!
//! The random numbers come from a counter-based generator: a value is a pure function of
//! (seed, stream, index), so the random state of a run is its seed and where it is (its cage
//! angle, its count of communication points), and a restored snapshot continues bit-identically.
//!
//! Each ball's deviation s_i from its cage position is drawn at knots every [`KNOT_SPACING`] of
//! cage angle and interpolated linearly in cage angle in between. Within a knot interval every
//! ball's angle is therefore linear in time, like the cage's: its defect entries and exits stay
//! exactly computable, and a knot crossing (a kink of the ball's angle) is one more instant to
//! land on.

use std::f64::consts::{PI, TAU};

use wide::f64x2;

use super::params::BALL_COUNT_RANGE;
use super::step_system::{small_angle_sin_cos, small_angles_sin_cos};
use super::BearingParams;

const MAX_BALLS: usize = BALL_COUNT_RANGE.1 as usize;

/// Cage angle between two slip knots \[rad\]: one cage revolution, so that a ball meets an
/// outer-race defect (or the load zone) once per knot interval, each time somewhat early or late.
pub const KNOT_SPACING: f64 = TAU;

/// Stream of the sensor noise; ball i (from 0) draws its knots from stream 1 + i.
pub const NOISE_STREAM: u64 = 0;

/// Linear interpolation between independent knots has (1 − f)² + f² of their variance at
/// fraction f of the interval, 2/3 on average; knots drawn √(3/2) larger give the deviation a
/// mean square of (slip × spacing)² over each interval.
const KNOT_VARIANCE_COMPENSATION: f64 = 1.224_744_871_391_589; // √1.5

/// SplitMix64's finalizer (Steele, Lea & Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014): a bijection of u64 with full avalanche.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64 random bits for (seed, stream, index).
#[inline]
pub fn random_bits(seed: u64, stream: u64, index: u64) -> u64 {
    mix(mix(mix(seed) ^ stream) ^ index)
}

/// A standard normal draw for (seed, stream, index), by Box–Muller from two words.
pub fn standard_normal(seed: u64, stream: u64, index: u64) -> f64 {
    let a = random_bits(seed, stream, index);
    let b = mix(a);
    // u1 in (0, 1] (never 0: ln stays finite), u2 in [0, 1), both with 53 random bits.
    let u1 = ((a >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64);
    let u2 = (b >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

/// Deviation of ball `ball` (0-based) from its cage position at knot `knot` \[rad\].
pub fn knot_deviation(params: &BearingParams, ball: usize, knot: i64) -> f64 {
    if params.slip == 0.0 {
        return 0.0;
    }
    let spacing = TAU / f64::from(params.ball_count);
    params.slip
        * spacing
        * KNOT_VARIANCE_COMPENSATION
        * standard_normal(params.seed, 1 + ball as u64, knot as u64)
}

/// The knot interval [k S, (k + 1) S] of cage angle a segment from `cage_angle` lies in, moving
/// at `cage_speed`. At a knot (within rounding) the interval ahead is taken, so that a segment
/// never starts with a sliver.
pub fn knot_interval(cage_angle: f64, cage_speed: f64) -> i64 {
    let position = cage_angle / KNOT_SPACING;
    let below = super::defect::floor(position);
    let fraction = position - below;
    let near = 1e-12 * position.abs().max(1.0);
    let k = if cage_speed > 0.0 && 1.0 - fraction <= near {
        below + 1.0
    } else if cage_speed < 0.0 && fraction <= near {
        below - 1.0
    } else {
        below
    };
    // Saturating: at |θ_c| > 9e18·2π (far beyond any run) the knots simply repeat.
    k as i64
}

/// Largest turn \[rad\] rotated by the two-term series: a deviation changes by ~1e-5 rad over a
/// 12 kHz step.
const TINY_TURN: f64 = 1e-3;

/// Balls 2j and 2j + 1 of `values` in the two lanes of a vector.
#[inline(always)]
fn lanes(values: &[f64; MAX_BALLS], j: usize) -> f64x2 {
    f64x2::new([values[2 * j], values[2 * j + 1]])
}

/// Every ball's deviation at both knots of one knot interval: what a segment interpolates.
/// A pure function of the parameters and the interval, kept between steps (the draws cost more
/// than the rest of a step's slip).
#[derive(Clone, Debug, PartialEq)]
pub struct KnotValues {
    /// The interval: cage angles [k S, (k + 1) S].
    pub knot: i64,
    /// s_i at the interval's first knot \[rad\].
    at_start: [f64; MAX_BALLS],
    /// s_i at the second knot minus at the first \[rad\].
    change: [f64; MAX_BALLS],
    /// The change over the knot spacing, ds_i/dθ_c \[rad/rad\].
    slope: [f64; MAX_BALLS],
    /// Largest |deviation| at either knot, so anywhere in the interval \[rad\].
    max_deviation: f64,
    /// cos, sin of 2π i/Z.
    offset_cos: [f64; MAX_BALLS],
    offset_sin: [f64; MAX_BALLS],
}

impl KnotValues {
    /// The deviations of interval `knot`.
    pub fn new(params: &BearingParams, knot: i64) -> Self {
        let mut values = Self {
            knot,
            at_start: [0.0; MAX_BALLS],
            change: [0.0; MAX_BALLS],
            slope: [0.0; MAX_BALLS],
            max_deviation: 0.0,
            offset_cos: [0.0; MAX_BALLS],
            offset_sin: [0.0; MAX_BALLS],
        };
        let spacing = TAU / f64::from(params.ball_count);
        for i in 0..params.ball_count as usize {
            let (start, end) = (
                knot_deviation(params, i, knot),
                knot_deviation(params, i, knot.wrapping_add(1)),
            );
            values.at_start[i] = start;
            values.change[i] = end - start;
            values.slope[i] = values.change[i] / KNOT_SPACING;
            values.max_deviation = values.max_deviation.max(start.abs()).max(end.abs());
            let (s, c) = (spacing * i as f64).sin_cos();
            values.offset_cos[i] = c;
            values.offset_sin[i] = s;
        }
        values
    }
}

/// Every ball's deviation over one knot interval, linear in time from the segment start.
#[derive(Clone, Debug, PartialEq)]
pub struct SlipSegment {
    /// The knot interval: cage angles [k S, (k + 1) S].
    pub knot: i64,
    /// Start time of the segment \[s\].
    pub start_time: f64,
    /// When the cage reaches the end of the interval in its direction of motion \[s\]; infinite
    /// when it stands still.
    pub end_time: f64,
    ball_count: usize,
    /// Largest |s_i| over the interval \[rad\]: balls further than this from the defect
    /// (at their cage positions) cannot be in it.
    pub max_deviation: f64,
    /// Largest |ds_i/dt| \[rad/s\] (NaN if any is): bounds every ball's turn at once.
    max_rate: f64,
    /// s_i at the start \[rad\].
    deviation: [f64; MAX_BALLS],
    /// ds_i/dt \[rad/s\].
    rate: [f64; MAX_BALLS],
    /// cos, sin of 2π i/Z + s_i at the start: ball i's direction relative to ball 1's nominal
    /// position.
    cos: [f64; MAX_BALLS],
    sin: [f64; MAX_BALLS],
}

impl SlipSegment {
    /// The segment from `start_time` with the cage at `cage_angle` \[rad\] (accumulated, as in
    /// section 2) moving at `cage_speed` \[rad/s\].
    pub fn new(params: &BearingParams, start_time: f64, cage_angle: f64, cage_speed: f64) -> Self {
        let knots = KnotValues::new(params, knot_interval(cage_angle, cage_speed));
        Self::from_knots(params, &knots, start_time, cage_angle, cage_speed)
    }

    /// [`Self::new`] with the knot values given; `knots.knot` must be
    /// `knot_interval(cage_angle, cage_speed)`.
    pub fn from_knots(
        params: &BearingParams,
        knots: &KnotValues,
        start_time: f64,
        cage_angle: f64,
        cage_speed: f64,
    ) -> Self {
        let mut segment = Self {
            knot: knots.knot,
            start_time,
            end_time: start_time,
            ball_count: params.ball_count as usize,
            max_deviation: 0.0,
            max_rate: 0.0,
            deviation: [0.0; MAX_BALLS],
            rate: [0.0; MAX_BALLS],
            cos: [0.0; MAX_BALLS],
            sin: [0.0; MAX_BALLS],
        };
        segment.restart(params, knots, start_time, cage_angle, cage_speed);
        segment
    }

    /// Makes this the segment from `start_time` at `cage_angle` in place (no copy of the
    /// arrays); `knots.knot` must be `knot_interval(cage_angle, cage_speed)`.
    pub fn restart(
        &mut self,
        params: &BearingParams,
        knots: &KnotValues,
        start_time: f64,
        cage_angle: f64,
        cage_speed: f64,
    ) {
        self.set_rates(params, knots, cage_speed);
        self.slide(knots, start_time, cage_angle, cage_speed);
    }

    /// What a segment takes from its interval and the cage speed alone: the rates ds_i/dt, their
    /// largest magnitude and the largest deviation.
    fn set_rates(&mut self, params: &BearingParams, knots: &KnotValues, cage_speed: f64) {
        let z = params.ball_count as usize;
        self.knot = knots.knot;
        self.ball_count = z;
        self.max_deviation = knots.max_deviation;
        // Two balls at a time, each lane with one ball's operations (the same bits); the
        // padding past Z keeps no rate.
        let (mut largest, mut any_nan) = (f64x2::ZERO, false);
        for j in 0..z.div_ceil(2) {
            let mut rate = lanes(&knots.slope, j) * f64x2::splat(cage_speed);
            if 2 * j + 1 >= z {
                rate = f64x2::new([rate.to_array()[0], 0.0]);
            }
            let magnitude = rate.abs();
            // The largest |rate|, NaN if any is (the turn test then fails).
            largest = magnitude.simd_gt(largest).select(magnitude, largest);
            any_nan |= magnitude.simd_ne(magnitude).any();
            let [first, second] = rate.to_array();
            self.rate[2 * j] = first;
            self.rate[2 * j + 1] = second;
        }
        let [first, second] = largest.to_array();
        self.max_rate = if any_nan { f64::NAN } else { first.max(second) };
    }

    /// [`Self::restart`] from `time` \[s\] for a segment last restarted with the same `knots`
    /// and `cage_speed` (bit for bit): its rates stand, and only what changes with the place is
    /// computed (each communication point moves the segment within one interval at one speed).
    pub fn slide(&mut self, knots: &KnotValues, time: f64, cage_angle: f64, cage_speed: f64) {
        let z = self.ball_count;
        let knot = knots.knot;
        debug_assert_eq!(knot, knot_interval(cage_angle, cage_speed));
        debug_assert_eq!(knot, self.knot);
        let knot_angle = knot as f64 * KNOT_SPACING;
        let fraction = (cage_angle - knot_angle) / KNOT_SPACING;
        let end_angle = if cage_speed >= 0.0 {
            knot_angle + KNOT_SPACING
        } else {
            knot_angle
        };
        self.start_time = time;
        self.end_time = if cage_speed == 0.0 {
            f64::INFINITY
        } else {
            time + (end_angle - cage_angle) / cage_speed
        };
        let spacing = TAU / z as f64;
        // Ball i's direction: the nominal one turned by its deviation, by series for the usual
        // small ones; (0, 0) past Z.
        let direction = |i: usize, deviation: f64| {
            if i >= z {
                (0.0, 0.0)
            } else if deviation.abs() <= 0.25 {
                let (sd, cd) = small_angle_sin_cos(deviation);
                let (c0, s0) = (knots.offset_cos[i], knots.offset_sin[i]);
                (c0 * cd - s0 * sd, s0 * cd + c0 * sd)
            } else {
                let (s, c) = (spacing * i as f64 + deviation).sin_cos();
                (c, s)
            }
        };
        // Two balls at a time, each lane with one ball's operations (the same bits); the
        // padding past Z keeps no deviation or direction.
        // (Z is at most MAX_BALLS: the bound only spares the index checks.)
        for j in 0..z.div_ceil(2).min(MAX_BALLS / 2) {
            let (a, change) = (lanes(&knots.at_start, j), lanes(&knots.change, j));
            let mut deviation = a + change * f64x2::splat(fraction);
            if 2 * j + 1 >= z {
                deviation = f64x2::new([deviation.to_array()[0], 0.0]);
            }
            let (c, s) = if deviation.abs().simd_le(f64x2::splat(0.25)).all() {
                let (sd, cd) = small_angles_sin_cos(deviation);
                let (c0, s0) = (lanes(&knots.offset_cos, j), lanes(&knots.offset_sin, j));
                (
                    (c0 * cd - s0 * sd).to_array(),
                    (s0 * cd + c0 * sd).to_array(),
                )
            } else {
                let [first, second] = deviation.to_array();
                let (first, second) = (direction(2 * j, first), direction(2 * j + 1, second));
                ([first.0, second.0], [first.1, second.1])
            };
            let deviation = deviation.to_array();
            for lane in 0..2 {
                let i = 2 * j + lane;
                self.deviation[i] = deviation[lane];
                self.cos[i] = c[lane];
                self.sin[i] = s[lane];
            }
        }
    }

    /// Number of balls.
    pub fn ball_count(&self) -> usize {
        self.ball_count
    }

    /// s_i at τ after the segment start \[rad\].
    #[inline(always)]
    pub fn deviation(&self, ball: usize, tau: f64) -> f64 {
        self.deviation[ball] + self.rate[ball] * tau
    }

    /// ds_i/dt \[rad/s\].
    pub fn rate(&self, ball: usize) -> f64 {
        self.rate[ball]
    }

    /// The largest |ds_i/dt| \[rad/s\] (NaN if any is).
    pub fn max_rate(&self) -> f64 {
        self.max_rate
    }

    /// cos, sin of ball i's angle relative to ball 1's nominal position, at τ after the start.
    #[inline(always)]
    pub fn direction(&self, ball: usize, tau: f64) -> (f64, f64) {
        let (c0, s0) = (self.cos[ball], self.sin[ball]);
        let turn = self.rate[ball] * tau;
        let (st, ct) = if turn.abs() <= TINY_TURN {
            // Truncation below turn^5/120 and turn^6/720: under 1e-17 here.
            let t2 = turn * turn;
            (
                turn - turn * t2 * (1.0 / 6.0),
                1.0 - t2 * (0.5 - t2 * (1.0 / 24.0)),
            )
        } else if turn.abs() <= 0.25 {
            small_angle_sin_cos(turn)
        } else {
            let angle = TAU / self.ball_count as f64 * ball as f64 + self.deviation(ball, tau);
            let (s, c) = angle.sin_cos();
            return (c, s);
        };
        (c0 * ct - s0 * st, s0 * ct + c0 * st)
    }
}

impl SlipSegment {
    /// Whether every ball turns by at most `TINY_TURN` at τ: |max_i |ds_i/dt| τ| bounds each
    /// ball's rounded |ds_i/dt τ| (rounding is monotone), so then [`Self::pair_turned`] is
    /// [`Self::direction`] for every pair.
    #[inline(always)]
    pub(super) fn all_turns_tiny(&self, tau: f64) -> bool {
        (self.max_rate * tau).abs() <= TINY_TURN
    }

    /// A bound on every ball's angle from its cage position at τ \[rad\]: the largest
    /// deviation in the interval plus the largest turn since the start (NaN if a rate is),
    /// with room for their rounding.
    #[inline(always)]
    pub(super) fn max_angle_from_cage(&self, tau: f64) -> f64 {
        (self.max_deviation + (self.max_rate * tau).abs()) * (1.0 + 1e-9)
    }

    /// [`Self::direction`] of balls 2j and 2j + 1 in the two lanes of a vector, when both turn
    /// by at most `TINY_TURN` (the usual case): each lane does `direction`'s operations, so the
    /// result is the same to the bit. `None` otherwise. Balls past Z point nowhere, (0, 0).
    #[inline(always)]
    pub(super) fn pair_direction(&self, pair: usize, tau: f64) -> Option<(f64x2, f64x2)> {
        let turn = f64x2::new([self.rate[2 * pair], self.rate[2 * pair + 1]]) * f64x2::splat(tau);
        if !turn.abs().simd_le(f64x2::splat(TINY_TURN)).all() {
            return None;
        }
        Some(self.pair_turned(pair, tau))
    }

    /// [`Self::pair_direction`] without its test: both balls must turn by at most `TINY_TURN`
    /// (see [`Self::all_turns_tiny`]).
    #[inline(always)]
    pub(super) fn pair_turned(&self, pair: usize, tau: f64) -> (f64x2, f64x2) {
        let lanes =
            |values: &[f64; MAX_BALLS]| f64x2::new([values[2 * pair], values[2 * pair + 1]]);
        let turn = lanes(&self.rate) * f64x2::splat(tau);
        let t2 = turn * turn;
        let st = turn - turn * t2 * f64x2::splat(1.0 / 6.0);
        let ct = f64x2::ONE - t2 * (f64x2::splat(0.5) - t2 * f64x2::splat(1.0 / 24.0));
        let (c0, s0) = (lanes(&self.cos), lanes(&self.sin));
        (c0 * ct - s0 * st, s0 * ct + c0 * st)
    }
}

/// x reduced to [0, period) for an x at most a few periods out, without a division in the
/// common case of at most one period.
#[inline(always)]
pub fn wrap(mut x: f64, period: f64) -> f64 {
    if x < 0.0 {
        x += period;
    } else if x >= period {
        x -= period;
    }
    if (0.0..period).contains(&x) {
        x
    } else {
        let r = x.rem_euclid(period);
        if r >= period {
            0.0
        } else {
            r
        }
    }
}

/// Half a turn \[rad\]: a ball defect meets one race or the other every half spin.
pub const HALF_TURN: f64 = PI;

#[cfg(test)]
mod tests {
    use super::*;

    /// The default bearing with slip (fraction of the ball spacing) drawn from `seed`.
    fn slipping(slip: f64, seed: u64) -> BearingParams {
        BearingParams {
            slip,
            seed,
            ..Default::default()
        }
    }

    #[test]
    fn normal_draws_have_unit_variance_and_depend_on_every_index() {
        let n = 200_000u64;
        let (mut sum, mut sq, mut fourth) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let x = standard_normal(7, 3, k);
            sum += x;
            sq += x * x;
            fourth += x * x * x * x;
        }
        let mean = sum / n as f64;
        let var = sq / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "variance {var}");
        // Gaussian kurtosis 3.
        assert!(
            (fourth / n as f64 - 3.0).abs() < 0.05,
            "{}",
            fourth / n as f64
        );
        assert_eq!(standard_normal(1, 2, 3), standard_normal(1, 2, 3));
        assert_ne!(standard_normal(1, 2, 3), standard_normal(2, 2, 3));
        assert_ne!(standard_normal(1, 2, 3), standard_normal(1, 3, 3));
        assert_ne!(standard_normal(1, 2, 3), standard_normal(1, 2, 4));
    }

    #[test]
    fn deviation_is_continuous_across_knots_with_the_specified_rms() {
        let params = slipping(0.02, 11);
        let spacing = TAU / 9.0;
        // Continuity: the end of one interval is the start of the next.
        for knot in -3..3 {
            let angle = (knot + 1) as f64 * KNOT_SPACING;
            let a = SlipSegment::new(&params, 0.0, angle - 1e-3, 1.0);
            let end = a.deviation(4, 1e-3);
            let b = SlipSegment::new(&params, 0.0, angle, 1.0);
            assert_eq!(b.knot, knot + 1);
            assert!((end - b.deviation(4, 0.0)).abs() < 1e-12 * spacing);
        }
        // RMS over many intervals and balls: slip × spacing.
        let (mut sq, mut n) = (0.0, 0);
        for knot in 0..4000 {
            for f in [0.1, 0.3, 0.5, 0.7, 0.9] {
                let seg = SlipSegment::new(&params, 0.0, (knot as f64 + f) * KNOT_SPACING, 1.0);
                for i in 0..9 {
                    sq += seg.deviation(i, 0.0).powi(2);
                    n += 1;
                }
            }
        }
        let rms = (sq / n as f64).sqrt() / spacing;
        assert!((rms - 0.02).abs() < 0.0006, "rms {rms} of the spacing");
    }

    #[test]
    fn segment_rate_and_direction_follow_the_interpolation() {
        let params = slipping(0.05, 3);
        let speed = 80.0;
        let seg = SlipSegment::new(&params, 2.0, 10.0, speed);
        assert_eq!(seg.knot, 1);
        assert!((seg.end_time - (2.0 + (2.0 * KNOT_SPACING - 10.0) / speed)).abs() < 1e-12);
        let tau = 0.01;
        let later = SlipSegment::new(&params, 2.0 + tau, 10.0 + speed * tau, speed);
        for i in 0..9 {
            assert!((seg.deviation(i, tau) - later.deviation(i, 0.0)).abs() < 1e-12);
            let (c, s) = seg.direction(i, tau);
            let angle = TAU / 9.0 * i as f64 + later.deviation(i, 0.0);
            assert!((c - angle.cos()).abs() < 1e-12 && (s - angle.sin()).abs() < 1e-12);
        }
        // Backwards the interval behind is taken at a knot, and the end is its lower knot.
        let back = SlipSegment::new(&params, 0.0, KNOT_SPACING, -speed);
        assert_eq!(back.knot, 0);
        assert!((back.end_time - KNOT_SPACING / speed).abs() < 1e-12);
        assert_eq!(knot_interval(KNOT_SPACING * (1.0 - 1e-15), 1.0), 1);
        assert_eq!(knot_interval(KNOT_SPACING * (1.0 - 1e-15), -1.0), 0);
        let still = SlipSegment::new(&params, 0.0, 1.0, 0.0);
        assert!(still.end_time.is_infinite());
        // No slip: no deviation at all.
        let none = SlipSegment::new(&BearingParams::default(), 0.0, 3.0, 1.0);
        assert!((0..9).all(|i| none.deviation(i, 0.5) == 0.0));
    }

    #[test]
    fn a_slide_is_a_restart_to_the_bit() {
        // Odd and even ball counts (a padded last pair or none), both directions.
        for (balls, speed) in [(9, 80.0), (8, 80.0), (9, -55.0), (7, 0.0)] {
            let params = BearingParams {
                ball_count: balls,
                ..slipping(0.05, 5)
            };
            let start = 3.0 * KNOT_SPACING + 0.1;
            let knots = KnotValues::new(&params, knot_interval(start, speed));
            let mut segment = SlipSegment::from_knots(&params, &knots, 0.0, start, speed);
            for step in 1..40 {
                let (time, angle) = (step as f64 * 1e-3, start + step as f64 * 0.013);
                if knot_interval(angle, speed) != knots.knot {
                    break;
                }
                segment.slide(&knots, time, angle, speed);
                let fresh = SlipSegment::new(&params, time, angle, speed);
                // Debug prints every value's sign and digits: equal text is equal bits.
                assert_eq!(format!("{segment:?}"), format!("{fresh:?}"), "step {step}");
            }
        }
    }

    #[test]
    fn wrap_reduces_near_and_far_values() {
        assert_eq!(wrap(-0.5, 2.0), 1.5);
        assert_eq!(wrap(2.5, 2.0), 0.5);
        assert_eq!(wrap(1.0, 2.0), 1.0);
        assert!((wrap(9.5, 2.0) - 1.5).abs() < 1e-15);
        assert!((wrap(-9.5, 2.0) - 0.5).abs() < 1e-15);
        assert!((0.0..2.0).contains(&wrap(-1e-17, 2.0)));
    }
}
