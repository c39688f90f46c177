//! The bearing's contacts ball by ball (MODEL.md sections 3–5): each ball's load, the contact
//! state the outputs report, the tangent stiffness the equilibrium and Newmark-β use. The force
//! the solvers integrate is `BearingModel::contact_force` (the parent module), summed without a
//! per-ball defect test.

use nalgebra::Matrix2;

use super::{BearingModel, Orientation, Slip};
use crate::model::params::DefectLocation;
use std::f64::consts::TAU;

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
    /// H_i of ball i (0-based) at its cage position.
    #[inline(always)]
    fn nominal_excitation(&self, o: &Orientation, i: usize) -> f64 {
        match self.params.defect_location {
            DefectLocation::InnerRace => {
                // Δ_i = (θ_f − θ_i) mod 2π from Δ_1 without another rem_euclid.
                let mut delta = o.defect_delta - self.offset_angle[i];
                if delta < 0.0 {
                    delta += TAU;
                }
                self.defect.excitation(delta)
            }
            DefectLocation::OuterRace => {
                // Δ_i = Δ_1 + 2π i/Z ≡ Δ_1 − 2π j/Z with j = (Z − i) mod Z.
                let z = self.params.ball_count as usize;
                let mut delta = o.defect_delta - self.offset_angle[(z - i) % z];
                if delta < 0.0 {
                    delta += TAU;
                }
                self.defect.excitation(delta)
            }
            DefectLocation::Ball => {
                if i == 0 {
                    self.defect.excitation(o.defect_delta)
                } else {
                    0.0
                }
            }
        }
    }

    /// Calls `f(cos θ_i, sin θ_i, δ_i, H_i)` for every ball; δ_i = x cos θ_i + y sin θ_i − C_r − H_i.
    #[inline(always)]
    pub(in crate::model) fn for_each_ball(
        &self,
        o: &Orientation,
        slip: Slip,
        x: f64,
        y: f64,
        mut f: impl FnMut(f64, f64, f64, f64),
    ) {
        let p = &self.params;
        let (sb, cb) = (o.ball_sin, o.ball_cos);
        let healthy = self.defect.is_healthy();
        let z = p.ball_count as usize;
        for i in 0..z {
            let [oc, os] = self.direction[i].to_array();
            let (c, s, h) = match slip {
                None => (
                    cb * oc - sb * os,
                    sb * oc + cb * os,
                    if healthy {
                        0.0
                    } else {
                        self.nominal_excitation(o, i)
                    },
                ),
                Some((segment, tau)) => {
                    let (oc, os) = segment.direction(i, tau);
                    (
                        cb * oc - sb * os,
                        sb * oc + cb * os,
                        if healthy {
                            0.0
                        } else {
                            self.slipped_excitation(o, segment, i, tau)
                        },
                    )
                }
            };
            f(c, s, x * c + y * s - p.radial_clearance - h, h);
        }
    }

    /// Contact force and its tangent stiffness ∂F_c/∂(x, y) \[N/m\] (paper eq. 12 with the
    /// cross term).
    pub fn contact_force_and_tangent(
        &self,
        o: &Orientation,
        slip: Slip,
        x: f64,
        y: f64,
    ) -> ([f64; 2], Matrix2<f64>) {
        let k = self.stiffness;
        let (mut fx, mut fy) = (0.0, 0.0);
        let (mut kxx, mut kxy, mut kyy) = (0.0, 0.0, 0.0);
        self.for_each_ball(o, slip, x, y, |c, s, overlap, _| {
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
    pub fn contact_state(&self, o: &Orientation, slip: Slip, x: f64, y: f64) -> ContactState {
        let k = self.stiffness;
        let mut out = ContactState::default();
        self.for_each_ball(o, slip, x, y, |c, s, overlap, h| {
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

    /// Hertz load Q_i = K·δ_i^1.5 \[N\] of every ball with the ring at (x, y) \[m\], ball i at
    /// index i − 1 (0 for a ball out of contact): the loads whose largest is
    /// [`ContactState::max_ball_load`]. `loads` must hold `ball_count` values.
    pub fn ball_loads(&self, o: &Orientation, slip: Slip, x: f64, y: f64, loads: &mut [f64]) {
        assert_eq!(
            loads.len(),
            self.params.ball_count as usize,
            "ball_loads needs one slot per ball"
        );
        let k = self.stiffness;
        let mut slots = loads.iter_mut();
        self.for_each_ball(o, slip, x, y, |_, _, overlap, _| {
            if let Some(q) = slots.next() {
                *q = if overlap > 0.0 {
                    k * overlap * overlap.sqrt()
                } else {
                    0.0
                };
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::BearingParams;

    #[test]
    fn hertz_force_is_zero_when_separated() {
        let m = BearingModel::new(BearingParams::default(), 0.0).unwrap();
        // Anywhere inside the clearance circle no ball touches.
        for (x, y) in [(0.0, 0.0), (19.9e-6, 0.0), (0.0, -19.9e-6), (14e-6, 14e-6)] {
            let s = m.contact_state(&m.orientation(0.3, 0.1), None, x, y);
            assert_eq!(s.force, [0.0, 0.0]);
            assert_eq!(s.loaded_balls, 0);
        }
        let s = m.contact_state(&m.orientation(0.0, 0.0), None, 25e-6, 0.0);
        assert!(s.force[0] > 0.0 && s.loaded_balls >= 1);
    }

    #[test]
    fn single_ball_force_is_hertzian() {
        let m = BearingModel::new(BearingParams::default(), 0.0).unwrap();
        // Ball 1 at angle 0; push 5 µm past the clearance along x. Only ball 1 reaches.
        let s = m.contact_state(&m.orientation(0.0, 0.0), None, 25e-6, 0.0);
        let expected = m.stiffness() * (5e-6f64).powf(1.5);
        assert_eq!(s.loaded_balls, 1);
        assert!((s.force[0] - expected).abs() < 1e-9 * expected, "{s:?}");
        assert!(s.force[1].abs() < 1e-9 * expected);
    }

    #[test]
    fn tangent_stiffness_matches_finite_differences() {
        let m = BearingModel::new(BearingParams::default(), 0.5e-3).unwrap();
        let (x, y, sa, ca) = (31e-6, 7e-6, 0.2, 0.05);
        let o = m.orientation(sa, ca);
        let (_, kt) = m.contact_force_and_tangent(&o, None, x, y);
        let h = 1e-11;
        let fxp = m.contact_force(&o, x + h, y);
        let fxm = m.contact_force(&o, x - h, y);
        let fyp = m.contact_force(&o, x, y + h);
        let fym = m.contact_force(&o, x, y - h);
        let fd = Matrix2::new(
            (fxp[0] - fxm[0]) / (2.0 * h),
            (fyp[0] - fym[0]) / (2.0 * h),
            (fxp[1] - fxm[1]) / (2.0 * h),
            (fyp[1] - fym[1]) / (2.0 * h),
        );
        assert!((kt - fd).norm() < 1e-5 * kt.norm(), "{kt} vs {fd}");
    }

    #[test]
    fn defect_under_a_ball_reduces_its_load() {
        let p = BearingParams::default();
        let healthy = BearingModel::new(p, 0.0).unwrap();
        let faulty = BearingModel::new(p, 1e-3).unwrap();
        // Put the middle of the defect under ball 1 (at angle 0): Δ_1 = θ_f − θ_1 = φ_f/2.
        let phi = faulty.defect().angle;
        let shaft = phi / 2.0;
        let a = healthy.contact_state(&healthy.orientation(shaft, 0.0), None, 29e-6, 0.0);
        let b = faulty.contact_state(&faulty.orientation(shaft, 0.0), None, 29e-6, 0.0);
        assert!((b.defect_excitation - faulty.defect().max_depth).abs() < 1e-15);
        assert!(b.force[0] < a.force[0]);
    }
}
