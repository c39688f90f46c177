//! The local inner-race defect as a time-varying displacement excitation (MODEL.md section 4;
//! the paper's eqs. 1–2).

use std::f64::consts::{PI, TAU};

use super::params::BALL_COUNT_RANGE;
use super::{BearingParams, DefectLocation};

/// Angular span and depth of the defect for one defect width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefectGeometry {
    /// Defect angle φ_f \[rad\]; 0 when healthy.
    pub angle: f64,
    /// Maximum extra clearance H_m \[m\] a ball sees at the middle of the defect.
    pub max_depth: f64,
}

impl DefectGeometry {
    /// Geometry for width W \[m\] (0 <= W < d, validated elsewhere) at the parameters'
    /// `defect_location` (MODEL.md 4 and 13.1).
    pub fn new(params: &BearingParams, width: f64) -> Self {
        if width <= 0.0 {
            return Self {
                angle: 0.0,
                max_depth: 0.0,
            };
        }
        let d = params.ball_diameter;
        let half = width / 2.0;
        let r = d / 2.0;
        let sag_ball = r - (r * r - half * half).sqrt();
        let sagitta = |radius: f64| radius - (radius * radius - half * half).max(0.0).sqrt();
        let (angle, depth) = match params.defect_location {
            DefectLocation::InnerRace => {
                let inner_raceway_radius = (params.pitch_diameter - d) / 2.0;
                let angle = if params.paper_defect_angle {
                    2.0 * width / params.bore_diameter
                } else {
                    2.0 * (width / (params.pitch_diameter - d)).asin()
                };
                // Sagitta of the ball plus sagitta of the convex raceway across the chord W:
                // where the ball's centre drops to when it rests on both edges.
                (angle, sag_ball + sagitta(inner_raceway_radius))
            }
            DefectLocation::OuterRace => {
                let outer_raceway_radius = (params.pitch_diameter + d) / 2.0;
                // A concave raceway curves towards the ball: its sagitta is subtracted.
                (
                    2.0 * (width / (params.pitch_diameter + d)).asin(),
                    sag_ball - sagitta(outer_raceway_radius),
                )
            }
            // The ball's own surface over a flat-enough raceway.
            DefectLocation::Ball => (2.0 * (width / d).asin(), sag_ball),
        };
        Self {
            angle,
            max_depth: params.defect_depth.min(depth),
        }
    }

    /// True when there is no defect.
    pub fn is_healthy(&self) -> bool {
        self.angle <= 0.0 || self.max_depth <= 0.0
    }

    /// Excitation H \[m\] for a ball at angular distance Δ ∈ [0, 2π) behind the leading edge.
    #[inline]
    pub fn excitation(&self, delta: f64) -> f64 {
        if delta >= 0.0 && delta <= self.angle && self.angle > 0.0 {
            self.max_depth * (PI * delta / self.angle).sin()
        } else {
            0.0
        }
    }
}

/// `x.rem_euclid(period)` for a period > 0, to the bit, without fmod's bit-by-bit loop (about
/// 110 instructions for the angles of a long run). With n = ⌊x/period⌋, x − n·period is exact
/// in one fused multiply-add: for |x| ≥ period it is a multiple of ulp(period) below period,
/// so representable, and for |x| < period its one rounding is rem_euclid's own. A quotient
/// rounded up across an integer is undone by adding one period (exact again). Zero results
/// (rem_euclid keeps the sign of a negative multiple) and quotients past 2^50 take rem_euclid.
#[inline]
pub fn reduce_angle(x: f64, period: f64) -> f64 {
    let quotient = floor(x / period);
    if quotient.abs() < LARGEST_FAST_QUOTIENT {
        let r = (-quotient).mul_add(period, x);
        if r > 0.0 {
            return r;
        }
        if r < 0.0 {
            return r + period;
        }
    }
    x.rem_euclid(period)
}

/// Beyond this quotient [`reduce_angle`] leaves the reduction to `rem_euclid`.
const LARGEST_FAST_QUOTIENT: f64 = (1u64 << 50) as f64;

/// ⌊x⌋, to the bit: by truncation for 0 < x < 2^52, where it is the floor (an integer there is
/// exact in an f64 and in an i64), otherwise `f64::floor` (a library call without SSE4.1, about
/// 24 instructions with its call).
#[inline(always)]
pub(super) fn floor(x: f64) -> f64 {
    if x > 0.0 && x < (1u64 << 52) as f64 {
        (x as i64) as f64
    } else {
        x.floor()
    }
}

/// (θ_f − θ_i) mod 2π in [0, 2π): wrap-safe, unlike mod(θ_f, 2π) − mod(θ_i, 2π).
#[inline]
pub fn angle_behind_leading_edge(defect_angle: f64, ball_angle: f64) -> f64 {
    let d = reduce_angle(defect_angle - ball_angle, TAU);
    // rem_euclid can round up to exactly 2π for tiny negative inputs.
    if d >= TAU {
        0.0
    } else {
        d
    }
}

/// The instants at which some ball enters or leaves the defect, in time order, over an interval
/// where the relative angle ψ(t) = ψ0 + ω_rel (t − t0) between the defect's leading edge and
/// ball 1 moves at constant rate. Events are ψ ≡ k·2π/Z (entry of a ball, for ω_rel > 0) and
/// ψ ≡ k·2π/Z + φ_f (exit). Allocation-free: two integer counters walk the two lattices.
#[derive(Clone, Debug)]
pub struct DefectEvents {
    t0: f64,
    t1: f64,
    psi0: f64,
    rate: f64,
    /// Next lattice indices for entries (ψ = k p) and exits (ψ = k p + φ_f).
    next_entry: f64,
    next_exit: f64,
    direction: f64,
    pitch: f64,
    defect_angle: f64,
    /// Events this close to the interval ends carry no information \[s\].
    sliver: f64,
    /// Whether the lattice point `next` looked at last is an exit (None before it looked).
    last_is_exit: Option<bool>,
}

impl DefectEvents {
    /// Events in the open interval (t0, t1) for ψ(t0) = psi0 \[rad\], rate \[rad/s\],
    /// Z balls and defect angle φ_f \[rad\]. Empty if healthy or not moving.
    pub fn new(t0: f64, t1: f64, psi0: f64, rate: f64, ball_count: u32, defect_angle: f64) -> Self {
        let pitch = TAU / f64::from(ball_count);
        Self::with_pitch(t0, t1, psi0, rate, pitch, defect_angle)
    }

    /// No events (healthy, or at rest): nothing reads the lattice, which would cost three
    /// `floor` calls without SSE4.1.
    #[cold]
    fn without_events(t0: f64, t1: f64, rate: f64, pitch: f64, defect_angle: f64) -> Self {
        Self {
            t0,
            t1,
            psi0: 0.0,
            rate,
            pitch,
            defect_angle,
            next_entry: 0.0,
            next_exit: 0.0,
            direction: 0.0,
            sliver: 0.0,
            last_is_exit: None,
        }
    }

    /// Events of the lattice ψ ≡ k·pitch (entries) and ψ ≡ k·pitch + φ (exits): one ball of a
    /// slipping set (pitch 2π), or a ball defect meeting a race every half turn (pitch π).
    pub fn with_pitch(
        t0: f64,
        t1: f64,
        psi0: f64,
        rate: f64,
        pitch: f64,
        defect_angle: f64,
    ) -> Self {
        let direction = if rate > 0.0 {
            1.0
        } else if rate < 0.0 {
            -1.0
        } else {
            0.0
        };
        let direction = if defect_angle > 0.0 { direction } else { 0.0 };
        if direction == 0.0 {
            return Self::without_events(t0, t1, rate, pitch, defect_angle);
        }
        // Only ψ modulo the pitch matters. Reduced, the lattice indices stay small, so stepping
        // one index always moves ψ (at |ψ0|/pitch > 2^53 `k + 1 == k` and `next` never ended).
        let psi0 = reduce_angle(psi0, pitch);
        let (next_entry, next_exit) = first_indices(psi0, pitch, defect_angle, direction);
        Self {
            t0,
            t1,
            psi0,
            rate,
            pitch,
            defect_angle,
            next_entry,
            next_exit,
            direction,
            sliver: 1e-12 * (t1 - t0).abs().max(1e-9),
            last_is_exit: None,
        }
    }

    /// Whether a ball is inside the defect before the event `next` returned last, or, once it
    /// has returned None, before the first event past the interval's end. A pass lies between
    /// an entry lattice point and the exit after it (φ < pitch), so a ball is inside before an
    /// exit when ψ rises and before an entry when it falls; with φ >= pitch always. None while
    /// `next` has looked at no lattice point (before its first call, or a rate or defect angle
    /// of 0), where the lattice says nothing.
    pub fn inside_before_last(&self) -> Option<bool> {
        self.last_is_exit
            .map(|exit| self.defect_angle >= self.pitch || exit == (self.rate > 0.0))
    }
}

/// The lattice indices (entry, exit) of the first events from ψ0 in `direction` (±1):
/// ⌊ψ0/p⌋ + 1 and ⌊(ψ0 − φ)/p⌋ + 1 rising, ⌈ψ0/p⌉ − 1 and ⌈(ψ0 − φ)/p⌉ − 1 falling. For a reduced
/// ψ0 ∈ [0, p] and φ < p the quotients lie in [0, 1] and [−1, 1] (rounding is monotone and the
/// bounds are representable), so each floor or ceiling is one of two or three integers, told by
/// comparisons, without the `floor`/`ceil` calls (about 17 instructions each without SSE4.1). A
/// zero's sign is lost in the ± 1 either way.
#[inline]
fn first_indices(psi0: f64, pitch: f64, defect_angle: f64, direction: f64) -> (f64, f64) {
    let (entry, exit) = (psi0 / pitch, (psi0 - defect_angle) / pitch);
    let reduced = (0.0..=pitch).contains(&psi0) && defect_angle < pitch;
    match (reduced, direction > 0.0) {
        (true, true) => (
            if entry >= 1.0 { 2.0 } else { 1.0 },
            if exit < 0.0 { 0.0 } else { 1.0 },
        ),
        (true, false) => (
            if entry > 0.0 { 0.0 } else { -1.0 },
            if exit > 0.0 {
                0.0
            } else if exit > -1.0 {
                -1.0
            } else {
                -2.0
            },
        ),
        (false, true) => (entry.floor() + 1.0, exit.floor() + 1.0),
        (false, false) => (entry.ceil() - 1.0, exit.ceil() - 1.0),
    }
}

impl DefectEvents {
    /// An upper bound on the number of events in (t0, t1): each ball passage is one entry and
    /// one exit. NaN or infinite when the interval or the rate are beyond representation.
    pub fn count_bound(&self) -> f64 {
        if self.direction == 0.0 {
            return 0.0;
        }
        2.0 * ((self.t1 - self.t0) * self.rate.abs() / self.pitch + 2.0)
    }
}

impl Iterator for DefectEvents {
    type Item = f64;

    fn next(&mut self) -> Option<f64> {
        if self.direction == 0.0 {
            return None;
        }
        loop {
            let psi_entry = self.next_entry * self.pitch;
            let psi_exit = self.next_exit * self.pitch + self.defect_angle;
            let (psi, is_entry) = if (psi_entry - psi_exit) * self.direction <= 0.0 {
                (psi_entry, true)
            } else {
                (psi_exit, false)
            };
            if is_entry {
                self.next_entry += self.direction;
            } else {
                self.next_exit += self.direction;
            }
            self.last_is_exit = Some(!is_entry);
            let t = self.t0 + (psi - self.psi0) / self.rate;
            // Slivers next to the interval ends: skipped.
            if t <= self.t0 + self.sliver {
                continue;
            }
            if t >= self.t1 - self.sliver {
                self.direction = 0.0;
                return None;
            }
            return Some(t);
        }
    }
}

/// Most lattices merged at once: one per ball.
const MAX_LATTICES: usize = BALL_COUNT_RANGE.1 as usize;

/// The events of up to one lattice per ball, merged in time order: with slip every ball moves at
/// its own rate, so each has its own entries and exits. Allocation-free; each `next` looks at the
/// head of every lattice (Z is small and events are few per step).
#[derive(Clone, Debug)]
pub struct MergedEvents {
    lattices: [DefectEvents; MAX_LATTICES],
    heads: [Option<f64>; MAX_LATTICES],
    count: usize,
    sliver: f64,
    last: f64,
}

impl MergedEvents {
    /// The union of `lattices` (at most one per ball), in (t0, t1).
    pub fn new(t0: f64, t1: f64, lattices: impl IntoIterator<Item = DefectEvents>) -> Self {
        let idle = DefectEvents::new(t0, t1, 0.0, 0.0, 1, 0.0);
        let mut merged = Self {
            lattices: std::array::from_fn(|_| idle.clone()),
            heads: [None; MAX_LATTICES],
            count: 0,
            sliver: 0.0,
            last: t0,
        };
        merged.reset(t0, t1);
        for lattice in lattices {
            merged.push(lattice);
        }
        merged
    }

    /// Empties the set for the interval (t0, t1), in place.
    pub fn reset(&mut self, t0: f64, t1: f64) {
        self.count = 0;
        self.sliver = 1e-12 * (t1 - t0).abs().max(1e-9);
        self.last = t0;
    }

    /// Adds a lattice (ignored beyond one per ball).
    pub fn push(&mut self, mut lattice: DefectEvents) {
        if self.count < MAX_LATTICES {
            self.heads[self.count] = lattice.next();
            self.lattices[self.count] = lattice;
            self.count += 1;
        }
    }

    /// Lattices in the set.
    pub fn len(&self) -> usize {
        self.count
    }

    /// True when no lattice is in the set.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// An upper bound on the number of events (the sum of the lattices' bounds).
    pub fn count_bound(&self) -> f64 {
        self.lattices[..self.count]
            .iter()
            .map(DefectEvents::count_bound)
            .sum()
    }
}

impl Iterator for MergedEvents {
    type Item = f64;

    fn next(&mut self) -> Option<f64> {
        loop {
            let mut best: Option<(usize, f64)> = None;
            for (k, head) in self.heads[..self.count].iter().enumerate() {
                if let Some(t) = *head {
                    match best {
                        Some((_, b)) if b <= t => {}
                        _ => best = Some((k, t)),
                    }
                }
            }
            let (k, t) = best?;
            self.heads[k] = self.lattices[k].next();
            // Two balls' events within a sliver are one landing point: a second would be a
            // step of zero length.
            if t > self.last + self.sliver {
                self.last = t;
                return Some(t);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_give_the_model_md_geometry() {
        let p = BearingParams::default();
        let g = DefectGeometry::new(&p, 0.1778e-3);
        assert!((g.angle - 0.011659).abs() < 5e-7, "{g:?}");
        assert!((g.max_depth - 1.2471e-6).abs() < 5e-11, "{g:?}");
        let paper = DefectGeometry::new(
            &BearingParams {
                paper_defect_angle: true,
                ..p
            },
            0.1778e-3,
        );
        assert!((paper.angle - 2.0 * 0.1778e-3 / 25e-3).abs() < 1e-15);
        assert!(paper.angle / g.angle > 1.2 && paper.angle / g.angle < 1.24);
    }

    #[test]
    fn outer_race_and_ball_geometry_at_the_defaults() {
        let at = |location| {
            DefectGeometry::new(
                &BearingParams {
                    defect_location: location,
                    ..BearingParams::default()
                },
                0.1778e-3,
            )
        };
        let outer = at(DefectLocation::OuterRace);
        assert!((outer.angle - 0.0076473).abs() < 5e-8, "{outer:?}");
        assert!((outer.max_depth - 0.8181e-6).abs() < 5e-11, "{outer:?}");
        let ball = at(DefectLocation::Ball);
        assert!((ball.angle - 0.044454).abs() < 5e-7, "{ball:?}");
        assert!((ball.max_depth - 0.9880e-6).abs() < 5e-11, "{ball:?}");
        // Concave outer race < ball alone < convex inner race.
        let inner = at(DefectLocation::InnerRace);
        assert!(outer.max_depth < ball.max_depth && ball.max_depth < inner.max_depth);
        // paper_defect_angle is the inner race's only.
        let paper_outer = DefectGeometry::new(
            &BearingParams {
                defect_location: DefectLocation::OuterRace,
                paper_defect_angle: true,
                ..BearingParams::default()
            },
            0.1778e-3,
        );
        assert_eq!(paper_outer, outer);
    }

    #[test]
    fn depth_is_capped_by_the_defect_depth() {
        let p = BearingParams {
            defect_depth: 1e-6,
            ..Default::default()
        };
        assert_eq!(DefectGeometry::new(&p, 2e-3).max_depth, 1e-6);
    }

    #[test]
    fn healthy_bearing_has_no_excitation() {
        let g = DefectGeometry::new(&BearingParams::default(), 0.0);
        assert!(g.is_healthy());
        for d in [0.0, 1e-9, 0.01, 3.0] {
            assert_eq!(g.excitation(d), 0.0);
        }
    }

    #[test]
    fn excitation_is_a_half_sine_over_the_defect() {
        let g = DefectGeometry::new(&BearingParams::default(), 1e-3);
        assert_eq!(g.excitation(0.0), 0.0);
        assert!((g.excitation(g.angle / 2.0) - g.max_depth).abs() < 1e-18);
        assert!(g.excitation(g.angle * 1.0001) == 0.0);
        assert!(g.excitation(g.angle * 0.25) > 0.0);
    }

    #[test]
    fn first_indices_are_the_floors_and_ceilings() {
        let pitch = TAU / 9.0;
        let below = |x: f64| f64::from_bits(x.to_bits() - 1);
        for defect_angle in [1e-9, 0.011659, 0.3, below(pitch)] {
            let mut psis = vec![0.0, -0.0, pitch, below(pitch), f64::MIN_POSITIVE];
            psis.extend([defect_angle, below(defect_angle), defect_angle + 1e-17]);
            psis.extend((1..4000).map(|k| pitch * f64::from(k) / 4000.0));
            for psi0 in psis {
                let (entry, exit) = (psi0 / pitch, (psi0 - defect_angle) / pitch);
                for (direction, expected) in [
                    (1.0, (entry.floor() + 1.0, exit.floor() + 1.0)),
                    (-1.0, (entry.ceil() - 1.0, exit.ceil() - 1.0)),
                ] {
                    let got = first_indices(psi0, pitch, defect_angle, direction);
                    assert_eq!(got, expected, "ψ0 {psi0:e} φ {defect_angle:e} {direction}");
                }
            }
        }
        // Outside the reduced range, and a defect as wide as the pitch: the library forms.
        assert_eq!(first_indices(7.5, 0.5, 0.2, 1.0), (16.0, 15.0));
        assert_eq!(first_indices(0.3, 0.5, 0.6, -1.0), (0.0, -1.0));
    }

    #[test]
    fn floor_is_f64_floor_to_the_bit() {
        let two52 = (1u64 << 52) as f64;
        let values = [
            0.0,
            -0.0,
            1e-300,
            0.5,
            1.0,
            1.0 - f64::EPSILON / 2.0,
            8.999_999_999_999_998,
            12345.678,
            two52 - 0.5,
            two52,
            two52 + 2.0,
            1e300,
            -0.5,
            -1.0,
            -7.25,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for x in values {
            assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "floor({x:e})");
        }
    }

    #[test]
    fn reduce_angle_is_rem_euclid_to_the_bit() {
        let periods = [TAU, TAU / 9.0, PI, TAU / 64.0, 0.7];
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut checked = 0;
        for period in periods {
            let mut values = vec![0.0, -0.0, period, -period, 3.0 * period, -5.0 * period];
            values.extend([1e-300, -1e-300, -1e-17, 1e17, -3e20, f64::MAX, f64::NAN]);
            values.extend([
                f64::INFINITY,
                period * (1.0 - f64::EPSILON),
                -f64::MIN_POSITIVE,
            ]);
            for _ in 0..20_000 {
                // Magnitudes from 1e-20 to 1e12 rad, both signs, and the lattice's neighbours.
                let bits = next();
                let magnitude = 10f64.powf((bits % 3_200) as f64 / 100.0 - 20.0);
                let sign = if bits & (1 << 40) == 0 { 1.0 } else { -1.0 };
                let x = sign * magnitude * (1.0 + (bits >> 12) as f64 / 2f64.powi(52));
                let lattice = (x / period).round() * period;
                values.extend([x, lattice, f64::from_bits(lattice.to_bits() + 1)]);
            }
            for x in values {
                let (fast, exact) = (reduce_angle(x, period), x.rem_euclid(period));
                assert!(
                    fast.to_bits() == exact.to_bits() || (fast.is_nan() && exact.is_nan()),
                    "{x:e} mod {period}: {fast:e} against rem_euclid's {exact:e}"
                );
                checked += 1;
            }
        }
        assert!(checked > 300_000);
    }

    #[test]
    fn pass_straddling_the_wrap_is_seen() {
        // Defect leading edge just past 0 (at 2π + 0.001), ball just below 2π: the paper's
        // mod(θ_f,2π) − mod(θ_i,2π) gives 0.001 − (2π − 0.002) < 0 and misses the pass.
        let g = DefectGeometry::new(&BearingParams::default(), 1e-3); // φ_f ≈ 0.066 rad
        let theta_f = TAU + 0.001;
        let theta_i = TAU - 0.002;
        let delta = angle_behind_leading_edge(theta_f, theta_i);
        assert!((delta - 0.003).abs() < 1e-12, "{delta}");
        assert!(g.excitation(delta) > 0.0);
        let paper = theta_f.rem_euclid(TAU) - theta_i.rem_euclid(TAU);
        assert_eq!(g.excitation(paper), 0.0);
        // And the wrap itself gives a value in [0, 2π).
        assert_eq!(angle_behind_leading_edge(1.0, 1.0), 0.0);
        let tiny = angle_behind_leading_edge(1.0, 1.0 + 1e-17);
        assert!((0.0..TAU).contains(&tiny));
    }

    #[test]
    fn events_alternate_entry_exit_and_match_the_angles() {
        let z = 9;
        let phi = 0.05;
        let rate = 100.0;
        let psi0 = 0.3;
        let ev: Vec<f64> = DefectEvents::new(0.0, 0.2, psi0, rate, z, phi).collect();
        let pitch = TAU / 9.0;
        // ψ sweeps 20 rad: about 20/pitch = 28.6 entries and as many exits.
        assert!((56..=58).contains(&ev.len()), "{}", ev.len());
        for w in ev.windows(2) {
            assert!(w[1] > w[0]);
        }
        for (k, t) in ev.iter().enumerate() {
            let psi = psi0 + rate * t;
            let m = (psi / pitch).round();
            let on_entry = (psi - m * pitch).abs() < 1e-9;
            let m2 = ((psi - phi) / pitch).round();
            let on_exit = (psi - phi - m2 * pitch).abs() < 1e-9;
            assert!(on_entry ^ on_exit, "event {k} at ψ = {psi}");
        }
        // Reverse rotation gives the mirrored set.
        let back: Vec<f64> = DefectEvents::new(0.0, 0.2, psi0, -rate, z, phi).collect();
        assert!((56..=58).contains(&back.len()));
        assert!(DefectEvents::new(0.0, 0.2, psi0, 0.0, z, phi)
            .next()
            .is_none());
        assert!(DefectEvents::new(0.0, 0.2, psi0, rate, z, 0.0)
            .next()
            .is_none());
    }

    #[test]
    fn huge_start_angles_end_and_the_bound_holds() {
        // ψ0 = 1e17 rad: unreduced, `k + 1 == k` and the iterator never ended.
        for psi0 in [1e17, -3e20, 1e300] {
            let events = DefectEvents::new(0.0, 0.2, psi0, 100.0, 9, 0.05);
            let bound = events.count_bound();
            let n = events.count();
            assert!((56..=58).contains(&n), "ψ0 = {psi0}: {n} events");
            assert!(n as f64 <= bound, "{n} > {bound}");
        }
        // At absurd rates the bound says so at once, without walking the events.
        let dense = DefectEvents::new(0.0, 1e-4, 0.3, -1e300, 9, 0.05);
        assert!(dense.count_bound() > 1e290);
        assert_eq!(
            DefectEvents::new(0.0, 1.0, 0.3, 0.0, 9, 0.05).count_bound(),
            0.0
        );
    }
}
