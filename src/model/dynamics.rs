//! Equations of motion of the inner ring (MODEL.md section 5; the paper's eqs. 7–12) and the
//! static equilibrium (section 6).

use std::f64::consts::TAU;

use nalgebra::{Matrix2, SMatrix, Vector2};

use super::defect::{DefectEvents, DefectGeometry};
use super::kinematics::diameter_ratio;
use super::params::BALL_COUNT_RANGE;
use super::stiffness::contact_stiffness;
use super::{BearingParams, Inputs, ModelError};
use crate::solver::SecondOrderSystem;

const MAX_BALLS: usize = BALL_COUNT_RANGE.1 as usize;

/// The bearing's derived constants: stiffness, ball directions, defect geometry.
#[derive(Clone, Debug)]
pub struct BearingModel {
    params: BearingParams,
    /// Effective ball stiffness K \[N/m^1.5\].
    stiffness: f64,
    /// cos/sin of 2π(i−1)/Z: ball directions relative to ball 1, rotated per evaluation
    /// instead of calling sin/cos per ball.
    offset_cos: [f64; MAX_BALLS],
    offset_sin: [f64; MAX_BALLS],
    /// Angular pitch 2π/Z \[rad\].
    pitch: f64,
    /// Cage speed / shaft speed, (1 − γ)/2 \[-\].
    cage_ratio: f64,
    defect: DefectGeometry,
}

/// What the balls do at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactState {
    /// Total contact force on the inner ring (F_cx, F_cy) \[N\].
    pub force: [f64; 2],
    /// Largest ball load \[N\].
    pub max_ball_load: f64,
    /// Balls carrying load.
    pub loaded_balls: u32,
    /// Largest defect excitation H_i \[m\].
    pub defect_excitation: f64,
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
        for i in 0..z {
            let (s, c) = (pitch * i as f64).sin_cos();
            offset_cos[i] = c;
            offset_sin[i] = s;
        }
        let mut model = Self {
            params,
            stiffness,
            offset_cos,
            offset_sin,
            pitch,
            cage_ratio: (1.0 - diameter_ratio(&params)) / 2.0,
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

    /// Angle of the defect's leading edge relative to ball 1, θ_f − θ_1 \[rad\], unwrapped.
    pub fn defect_to_ball_angle(&self, shaft_angle: f64, cage_angle: f64) -> f64 {
        self.params.defect_start_angle + shaft_angle - self.params.ball_start_angle - cage_angle
    }

    /// Calls `f(cos θ_i, sin θ_i, δ_i, H_i)` for every ball; δ_i = x cos θ_i + y sin θ_i − C_r − H_i.
    #[inline(always)]
    fn for_each_ball(
        &self,
        shaft_angle: f64,
        cage_angle: f64,
        x: f64,
        y: f64,
        mut f: impl FnMut(f64, f64, f64, f64),
    ) {
        let p = &self.params;
        let (sb, cb) = (p.ball_start_angle + cage_angle).sin_cos();
        let healthy = self.defect.is_healthy();
        let delta_first = if healthy {
            0.0
        } else {
            self.defect_to_ball_angle(shaft_angle, cage_angle)
                .rem_euclid(TAU)
        };
        let z = p.ball_count as usize;
        for i in 0..z {
            let c = cb * self.offset_cos[i] - sb * self.offset_sin[i];
            let s = sb * self.offset_cos[i] + cb * self.offset_sin[i];
            let h = if healthy {
                0.0
            } else {
                // Δ_i = (θ_f − θ_i) mod 2π from Δ_1 without another rem_euclid.
                let mut delta = delta_first - self.pitch * i as f64;
                if delta < 0.0 {
                    delta += TAU;
                }
                self.defect.excitation(delta)
            };
            f(c, s, x * c + y * s - p.radial_clearance - h, h);
        }
    }

    /// Total contact force (F_cx, F_cy) \[N\] with the ring at (x, y) \[m\].
    #[inline]
    pub fn contact_force(&self, shaft_angle: f64, cage_angle: f64, x: f64, y: f64) -> [f64; 2] {
        let k = self.stiffness;
        let (mut fx, mut fy) = (0.0, 0.0);
        self.for_each_ball(shaft_angle, cage_angle, x, y, |c, s, overlap, _| {
            if overlap > 0.0 {
                let q = k * overlap * overlap.sqrt();
                fx += q * c;
                fy += q * s;
            }
        });
        [fx, fy]
    }

    /// Contact force and its tangent stiffness ∂F_c/∂(x, y) \[N/m\] (paper eq. 12 with the
    /// cross term).
    pub fn contact_force_and_tangent(
        &self,
        shaft_angle: f64,
        cage_angle: f64,
        x: f64,
        y: f64,
    ) -> ([f64; 2], Matrix2<f64>) {
        let k = self.stiffness;
        let (mut fx, mut fy) = (0.0, 0.0);
        let (mut kxx, mut kxy, mut kyy) = (0.0, 0.0, 0.0);
        self.for_each_ball(shaft_angle, cage_angle, x, y, |c, s, overlap, _| {
            if overlap > 0.0 {
                let root = overlap.sqrt();
                let q = k * overlap * root;
                fx += q * c;
                fy += q * s;
                let kt = 1.5 * k * root;
                kxx += kt * c * c;
                kxy += kt * c * s;
                kyy += kt * s * s;
            }
        });
        ([fx, fy], Matrix2::new(kxx, kxy, kxy, kyy))
    }

    /// Everything the outputs report about the balls.
    pub fn contact_state(&self, shaft_angle: f64, cage_angle: f64, x: f64, y: f64) -> ContactState {
        let k = self.stiffness;
        let mut out = ContactState::default();
        self.for_each_ball(shaft_angle, cage_angle, x, y, |c, s, overlap, h| {
            out.defect_excitation = out.defect_excitation.max(h);
            if overlap > 0.0 {
                let q = k * overlap * overlap.sqrt();
                out.force[0] += q * c;
                out.force[1] += q * s;
                out.max_ball_load = out.max_ball_load.max(q);
                out.loaded_balls += 1;
            }
        });
        out
    }

    /// Static equilibrium (x, y) \[m\]: F_c(x, y) = (F_x, F_y) with the balls and the defect at the
    /// given angles, no unbalance. Damped Newton on the 2×2 system; residual below 1e-9 N.
    pub fn static_equilibrium(
        &self,
        shaft_angle: f64,
        cage_angle: f64,
        load: [f64; 2],
    ) -> Result<[f64; 2], ModelError> {
        let magnitude = load[0].hypot(load[1]);
        if magnitude == 0.0 {
            return Ok([0.0, 0.0]);
        }
        let fail = |reason: String| ModelError::Equilibrium {
            load_x: load[0],
            load_y: load[1],
            reason,
        };
        // Stribeck's estimate of the heaviest ball load, Q_max ≈ 5 F / Z, as a start.
        let z = f64::from(self.params.ball_count);
        let approach = (5.0 * magnitude / (z * self.stiffness)).powf(2.0 / 3.0);
        let reach = self.params.radial_clearance + self.defect.max_depth + approach;
        let mut q = Vector2::new(load[0], load[1]) * (reach / magnitude);
        let residual = |q: &Vector2<f64>| {
            let f = self.contact_force(shaft_angle, cage_angle, q.x, q.y);
            Vector2::new(load[0] - f[0], load[1] - f[1])
        };
        let mut r = residual(&q);
        let tolerance = 1e-9_f64.max(4.0 * f64::EPSILON * magnitude);
        for _ in 0..200 {
            if r.norm() <= tolerance {
                return Ok([q.x, q.y]);
            }
            let (_, kt) = self.contact_force_and_tangent(shaft_angle, cage_angle, q.x, q.y);
            // Where few balls touch the tangent is singular along some direction; a small
            // diagonal keeps the step finite and points it outward along the load.
            let regular = 1e-9 * kt.trace() + self.stiffness * 1e-9;
            let step = (kt + Matrix2::identity() * regular)
                .lu()
                .solve(&r)
                .ok_or_else(|| fail("singular tangent stiffness".into()))?;
            let mut lambda = 1.0;
            let mut accepted = false;
            for _ in 0..60 {
                let trial = q + step * lambda;
                let rt = residual(&trial);
                if rt.norm() < r.norm() {
                    q = trial;
                    r = rt;
                    accepted = true;
                    break;
                }
                lambda *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        if r.norm() <= tolerance * 10.0 {
            Ok([q.x, q.y])
        } else {
            Err(fail(format!(
                "Newton stalled with residual {:e} N at ({:e}, {:e}) m",
                r.norm(),
                q.x,
                q.y
            )))
        }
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
        }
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

    /// The defect entry/exit instants in (start_time, t_end).
    pub fn defect_events(&self, t_end: f64) -> DefectEvents {
        let m = self.model;
        DefectEvents::new(
            self.start_time,
            t_end,
            m.defect_to_ball_angle(self.start_shaft_angle, self.start_cage_angle),
            self.inputs.shaft_speed - self.cage_speed,
            m.params().ball_count,
            m.defect().angle,
        )
    }

    /// External plus unbalance force \[N\] at shaft angle θ_s.
    #[inline]
    fn applied_force(&self, shaft_angle: f64) -> [f64; 2] {
        let (s, c) = shaft_angle.sin_cos();
        [
            self.inputs.load_x + self.unbalance * c,
            self.inputs.load_y + self.unbalance * s,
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

    /// Acceleration and contact state at time t.
    pub fn evaluate(&self, t: f64, q: &[f64; 2], v: &[f64; 2]) -> ([f64; 2], ContactState) {
        let (shaft, cage) = self.angles(t);
        let contact = self.model.contact_state(shaft, cage, q[0], q[1]);
        (
            self.acceleration_from(self.applied_force(shaft), contact.force, v),
            contact,
        )
    }
}

impl SecondOrderSystem<2> for StepSystem<'_> {
    #[inline]
    fn acceleration(&self, t: f64, q: &[f64; 2], v: &[f64; 2]) -> [f64; 2] {
        let (shaft, cage) = self.angles(t);
        let contact = self.model.contact_force(shaft, cage, q[0], q[1]);
        self.acceleration_from(self.applied_force(shaft), contact, v)
    }

    fn acceleration_jacobian(
        &self,
        t: f64,
        q: &[f64; 2],
        _v: &[f64; 2],
    ) -> (SMatrix<f64, 2, 2>, SMatrix<f64, 2, 2>) {
        let (shaft, cage) = self.angles(t);
        let (_, kt) = self
            .model
            .contact_force_and_tangent(shaft, cage, q[0], q[1]);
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

    #[test]
    fn hertz_force_is_zero_when_separated() {
        let m = BearingModel::new(BearingParams::default(), 0.0).unwrap();
        // Anywhere inside the clearance circle no ball touches.
        for (x, y) in [(0.0, 0.0), (19.9e-6, 0.0), (0.0, -19.9e-6), (14e-6, 14e-6)] {
            let s = m.contact_state(0.3, 0.1, x, y);
            assert_eq!(s.force, [0.0, 0.0]);
            assert_eq!(s.loaded_balls, 0);
        }
        let s = m.contact_state(0.0, 0.0, 25e-6, 0.0);
        assert!(s.force[0] > 0.0 && s.loaded_balls >= 1);
    }

    #[test]
    fn single_ball_force_is_hertzian() {
        let m = BearingModel::new(BearingParams::default(), 0.0).unwrap();
        // Ball 1 at angle 0; push 5 µm past the clearance along x. Only ball 1 reaches.
        let s = m.contact_state(0.0, 0.0, 25e-6, 0.0);
        let expected = m.stiffness() * (5e-6f64).powf(1.5);
        assert_eq!(s.loaded_balls, 1);
        assert!((s.force[0] - expected).abs() < 1e-9 * expected, "{s:?}");
        assert!(s.force[1].abs() < 1e-9 * expected);
    }

    #[test]
    fn tangent_stiffness_matches_finite_differences() {
        let m = BearingModel::new(BearingParams::default(), 0.5e-3).unwrap();
        let (x, y, sa, ca) = (31e-6, 7e-6, 0.2, 0.05);
        let (_, kt) = m.contact_force_and_tangent(sa, ca, x, y);
        let h = 1e-11;
        let fxp = m.contact_force(sa, ca, x + h, y);
        let fxm = m.contact_force(sa, ca, x - h, y);
        let fyp = m.contact_force(sa, ca, x, y + h);
        let fym = m.contact_force(sa, ca, x, y - h);
        let fd = Matrix2::new(
            (fxp[0] - fxm[0]) / (2.0 * h),
            (fyp[0] - fym[0]) / (2.0 * h),
            (fxp[1] - fxm[1]) / (2.0 * h),
            (fyp[1] - fym[1]) / (2.0 * h),
        );
        assert!((kt - fd).norm() < 1e-5 * kt.norm(), "{kt} vs {fd}");
    }

    #[test]
    fn equilibrium_at_defaults() {
        let m = BearingModel::new(BearingParams::default(), 0.1778e-3).unwrap();
        let q = m.static_equilibrium(0.0, 0.0, [300.0, 0.0]).unwrap();
        assert!((q[0] - 2.9021e-5).abs() < 5e-10, "x = {:e}", q[0]);
        assert!(q[1].abs() < 1e-12, "y = {:e}", q[1]);
        let f = m.contact_force(0.0, 0.0, q[0], q[1]);
        assert!((f[0] - 300.0).abs() < 1e-9 && f[1].abs() < 1e-9, "{f:?}");
    }

    #[test]
    fn equilibrium_residual_below_a_nanonewton_for_many_loads() {
        let m = BearingModel::new(BearingParams::default(), 1e-3).unwrap();
        for (fx, fy, sa, ca) in [
            (1500.0, -400.0, 0.0, 0.0),
            (1.0, 0.0, 1.0, 0.3),
            (0.0, 50e3, 2.0, 0.7),
            (-700.0, 100.0, 5.0, 4.0),
        ] {
            let q = m.static_equilibrium(sa, ca, [fx, fy]).unwrap();
            let f = m.contact_force(sa, ca, q[0], q[1]);
            let r = (f[0] - fx).hypot(f[1] - fy);
            assert!(
                r < 1e-9_f64.max(1e-15 * fx.hypot(fy)),
                "({fx}, {fy}): residual {r:e}"
            );
        }
        assert_eq!(
            m.static_equilibrium(0.0, 0.0, [0.0, 0.0]).unwrap(),
            [0.0, 0.0]
        );
    }

    #[test]
    fn defect_under_a_ball_reduces_its_load() {
        let p = BearingParams::default();
        let healthy = BearingModel::new(p, 0.0).unwrap();
        let faulty = BearingModel::new(p, 1e-3).unwrap();
        // Put the middle of the defect under ball 1 (at angle 0): Δ_1 = θ_f − θ_1 = φ_f/2.
        let phi = faulty.defect().angle;
        let shaft = phi / 2.0;
        let a = healthy.contact_state(shaft, 0.0, 29e-6, 0.0);
        let b = faulty.contact_state(shaft, 0.0, 29e-6, 0.0);
        assert!((b.defect_excitation - faulty.defect().max_depth).abs() < 1e-15);
        assert!(b.force[0] < a.force[0]);
    }
}
