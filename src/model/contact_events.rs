//! Predicted ball contact changes: the instants a ball's deflection δ_j = (x, y)·e_j(θ_j) − c
//! crosses zero (MODEL.md section 3). The Hertz force k δ^{3/2} has an unbounded second
//! derivative there, so a Runge–Kutta step that straddles one drops to low order and is mostly
//! rejected; a step shortened to end at the predicted instant never straddles it.
//!
//! The prediction is a second-order Taylor expansion of each ball's deflection from the state at
//! the step's start (q, q̇, q̈) and the cage's rotation, so it needs no evaluation of the
//! right-hand side. It ignores the defect's depth: inside a pass the defect events already
//! bracket the steps.

use super::step_system::StepSystem;
use crate::solver::crossing::StatePoint;

/// What the prediction needs of one step system's balls.
pub(super) struct ContactGeometry {
    /// (cos, sin) of the angle 2π/Z between neighbouring balls: each ball's direction relative
    /// to ball 1 is its neighbour's turned by it (no table to fill per communication step).
    pitch: (f64, f64),
    balls: u32,
    /// The radial clearance c \[m\].
    clearance: f64,
    /// The cage speed ω_c \[rad/s\].
    cage_speed: f64,
    /// Start time of the step system \[s\] and (cos, sin) of ball 1's angle then.
    start: (f64, (f64, f64)),
}

impl ContactGeometry {
    /// The geometry of `bearing`'s balls at their cage positions; `None` when they slip (their
    /// angles then differ per ball, and no step is shortened).
    pub(super) fn of(bearing: &StepSystem) -> Option<Self> {
        if bearing.slip().is_some() {
            return None;
        }
        let params = bearing.model().params();
        let balls = params.ball_count;
        // Ball 2's direction is the pitch's (cos, sin), as libm gave it for 2π/Z: no sincos
        // call per communication step with a rejection (0.5 M a second at 15,500 rpm, W = 2 mm).
        let [pitch_cos, pitch_sin] = bearing.model().ball_direction(1).to_array();
        let t0 = bearing.start_time();
        let cage_speed = bearing.angles(t0 + 1.0).1 - bearing.angles(t0).1;
        let o = bearing.orientation(t0);
        Some(Self {
            start: (t0, (o.ball_cos, o.ball_sin)),
            pitch: (pitch_cos, pitch_sin),
            balls,
            clearance: params.radial_clearance,
            cage_speed,
        })
    }

    /// (cos, sin) of ball 1's angle at t: the start's turned by ω_c (t − t0), by series (a
    /// prediction needs no more than ~1e-8 of it; the turn is < 0.3 rad within a step system).
    fn ball_direction(&self, t: f64) -> (f64, f64) {
        let (t0, (c0, s0)) = self.start;
        let x = self.cage_speed * (t - t0);
        let (c, s) = if x.abs() < 0.3 {
            let x2 = x * x;
            (
                1.0 - x2 * (0.5 - x2 * (1.0 / 24.0 - x2 / 720.0)),
                x * (1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 / 5040.0))),
            )
        } else {
            let (s, c) = x.sin_cos();
            (c, s)
        };
        (c0 * c - s0 * s, s0 * c + c0 * s)
    }

    /// The first instant in (t + `earliest`, t + `latest`) at which a ball's predicted deflection
    /// changes sign, from the state `y` and its derivative `f` at t. The contact displacement is
    /// (q₀, q₁), or with the housing the inner ring's relative to the outer ring (q₀ − q₂,
    /// q₁ − q₃; see `housing`).
    pub(super) fn first_change<const N: usize>(
        &self,

        (t, y, f): StatePoint<N>,
        (earliest, latest): (f64, f64),
    ) -> Option<f64> {
        let relative = |q: &[f64; N]| {
            if N >= 4 {
                (q[0] - q[2], q[1] - q[3])
            } else {
                (q[0], q[1])
            }
        };
        let (ball_cos, ball_sin) = self.ball_direction(t);
        let to_cage = |q: &[f64; N]| {
            let (x, y) = relative(q);
            (x * ball_cos + y * ball_sin, y * ball_cos - x * ball_sin)
        };
        let (p, v, a) = (to_cage(&y.q), to_cage(&y.v), to_cage(&f.v));
        let w = self.cage_speed;
        // δ_j(s) ≈ e_j·P − c + (e_j·Q) s + (e_j·R) s², e_j turning at ω_c in the cage frame of t
        // (d e_j/ds = ω_c J e_j, J the quarter turn) and (x, y) following q, q̇, q̈:
        // P = p, Q = v − ω_c J p, R = a/2 − ω_c J v − ω_c² p/2, with J (x, y) = (−y, x).
        let q_lin = (v.0 + w * p.1, v.1 - w * p.0);
        let r_quad = (
            0.5 * a.0 + w * v.1 - 0.5 * w * w * p.0,
            0.5 * a.1 - w * v.0 - 0.5 * w * w * p.1,
        );
        let norm = |(x, y): (f64, f64)| x.abs() + y.abs();
        // No ball whose deflection is farther from zero than this can cross it by `latest`.
        let reach = (norm(q_lin) + norm(r_quad) * latest) * latest;
        let dot = |(x, y): (f64, f64), (ec, es): (f64, f64)| x * ec + y * es;
        let (pitch_cos, pitch_sin) = self.pitch;
        let mut e = (1.0, 0.0);
        let mut first: Option<f64> = None;
        for _ in 0..self.balls {
            let d0 = dot(p, e) - self.clearance;
            if d0.abs() <= reach {
                let bound = first.unwrap_or(latest);
                if let Some(s) = first_root(d0, dot(q_lin, e), dot(r_quad, e), earliest, bound) {
                    first = Some(s);
                }
            }
            e = (
                e.0 * pitch_cos - e.1 * pitch_sin,
                e.1 * pitch_cos + e.0 * pitch_sin,
            );
        }
        first.map(|s| t + s)
    }
}

/// The smallest root of d0 + d1 s + d2 s² in (lo, hi) where the sign changes, if any.
fn first_root(d0: f64, d1: f64, d2: f64, lo: f64, hi: f64) -> Option<f64> {
    let at = |s: f64| d0 + s * (d1 + s * d2);
    let start = at(lo);
    // The sign must change by hi, or by the vertex if it lies inside (a graze and back).
    let vertex = if d2 != 0.0 {
        -d1 / (2.0 * d2)
    } else {
        f64::NAN
    };
    let end = if vertex > lo && vertex < hi && (at(vertex) > 0.0) != (start > 0.0) {
        vertex
    } else if (at(hi) > 0.0) != (start > 0.0) {
        hi
    } else {
        return None;
    };
    // One root lies in (lo, end): a few steps of regula falsi (Illinois) on the quadratic.
    let (mut a, mut fa, mut b, mut fb) = (lo, start, end, at(end));
    for _ in 0..8 {
        let c = b - fb * (b - a) / (fb - fa);
        let fc = at(c);
        if (fc > 0.0) == (fb > 0.0) {
            fa *= 0.5;
        } else {
            (a, fa) = (b, fb);
        }
        (b, fb) = (c, fc);
        if !(fb != 0.0 && (b - a).abs() > 1e-9 * hi) {
            break;
        }
    }
    (b > lo && b < hi).then_some(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_quadratics_are_found_where_the_sign_changes() {
        // (s − 0.3)(s − 2): sign change at 0.3 inside (0, 1).
        let r = first_root(0.6, -2.3, 1.0, 0.0, 1.0).unwrap();
        assert!((r - 0.3).abs() < 1e-9, "{r}");
        // A graze: −(s − 0.4)² + 0.01 is positive on (0.3, 0.5) only.
        let r = first_root(-0.15, 0.8, -1.0, 0.0, 1.0).unwrap();
        assert!((r - 0.3).abs() < 1e-9, "{r}");
        // No change inside.
        assert_eq!(first_root(1.0, 0.1, 0.0, 0.0, 1.0), None);
        assert_eq!(first_root(0.6, -2.3, 1.0, 0.0, 0.2), None);
    }
}
