//! The bearing's contacts ball by ball (MODEL.md sections 3–5): each ball's load, the contact
//! state the outputs report, the tangent stiffness the equilibrium and Newmark-β use. The force
//! the solvers integrate is `BearingModel::contact_force` (the parent module), summed without a
//! per-ball defect test.

use nalgebra::Matrix2;
use wide::f64x2;

use super::{to_cage_frame, BearingModel, Orientation, Slip, SlippedPairs, MAX_BALLS};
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
            let [oc, os] = self.ball_direction(i).to_array();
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
        match slip {
            None => self.nominal_contact_state(o, x, y),
            Some((segment, tau)) => {
                let near = self.balls_near_defect(o, segment.max_deviation);
                let balls = SlippedPairs::new(self, o, segment, tau, near);
                // A pair out of contact and away from the defect adds nothing: loads +0 (see
                // `sum_slipped_pairs`), H 0.
                let (along, across) = to_cage_frame(o, x, y);
                let (along2, across2) = (f64x2::splat(along), f64x2::splat(across));
                let apart = self.apart_below(along, across, segment.max_angle_from_cage(tau));
                self.sum_ball_pairs(o, x, y, balls.pairs(), |j| {
                    if (near >> (2 * j)) & 3 == 0 && self.pair_apart(j, along2, across2, apart) {
                        return None;
                    }
                    // H as a vector even when 0: these pairs passed the bound above, so a
                    // second test would seldom skip one.
                    let (oc, os, h) = balls.pair(j);
                    Some((oc, os, Some(h.unwrap_or(f64x2::ZERO))))
                })
            }
        }
    }

    /// [`Self::contact_state`] with every ball at its cage position, two balls at a time: each
    /// lane does one ball's operations of `for_each_ball`, and the sums and extremes are taken
    /// ball by ball in ball order, so the result is the same to the bit. A ball out of contact
    /// (or past Z) adds a load of +0.0, which changes no sum, count or maximum.
    fn nominal_contact_state(&self, o: &Orientation, x: f64, y: f64) -> ContactState {
        let pairs = (self.params.ball_count as usize)
            .div_ceil(2)
            .min(MAX_BALLS / 2);
        let phase = f64x2::splat(o.defect_delta);
        // Ball i's phase Δ_i, reduced as in `nominal_excitation`.
        let delta = |j: usize| {
            let d = phase - self.pair_phase_offset[j];
            d.simd_lt(f64x2::ZERO).select(d + f64x2::splat(TAU), d)
        };
        // The defect's sine is needed only with a ball inside, seldom; apart from the sums,
        // whose registers a call inside their loop would spill.
        let angle = f64x2::splat(self.defect.angle);
        let any_inside = !self.no_ball_in_defect(o)
            && (0..pairs).any(|j| {
                let d = delta(j);
                (d.simd_ge(f64x2::ZERO) & d.simd_le(angle)).any()
            });
        let direction = |j: usize| (self.ball_pairs[j].cos, self.ball_pairs[j].sin);
        if !any_inside {
            return self.sum_ball_pairs(o, x, y, pairs, |j| {
                let (oc, os) = direction(j);
                Some((oc, os, None))
            });
        }
        let mut excitation = [f64x2::ZERO; MAX_BALLS / 2];
        for (j, h) in excitation[..pairs].iter_mut().enumerate() {
            *h = f64x2::new(delta(j).to_array().map(|d| self.defect.excitation(d)));
        }
        self.sum_ball_pairs(o, x, y, pairs, |j| {
            let (oc, os) = direction(j);
            Some((oc, os, Some(excitation[j])))
        })
    }

    /// The contact state from `pair(j)`: the directions of balls (2j, 2j + 1) relative to ball
    /// 1's nominal position and their H, `None` for H = 0 in both (see
    /// [`Self::nominal_contact_state`]); `None` for a pair that changes nothing (no load, no
    /// H). A pair with H = 0 whose balls are both out of contact changes nothing either (loads
    /// +0, no count, H +0), so it is skipped once its overlaps are known.
    #[inline(always)]
    fn sum_ball_pairs(
        &self,
        o: &Orientation,
        x: f64,
        y: f64,
        pairs: usize,
        pair: impl Fn(usize) -> Option<(f64x2, f64x2, Option<f64x2>)>,
    ) -> ContactState {
        let (cb, sb) = (f64x2::splat(o.ball_cos), f64x2::splat(o.ball_sin));
        let (x2, y2) = (f64x2::splat(x), f64x2::splat(y));
        let clearance = f64x2::splat(self.params.radial_clearance);
        let k = f64x2::splat(self.stiffness);
        let mut out = ContactState::default();
        let mut force = f64x2::ZERO;
        // Each lane's largest load and H: a maximum is exact whatever the order.
        let mut max_loads = f64x2::ZERO;
        let mut max_excitation = f64x2::ZERO;
        for j in 0..pairs {
            let Some((oc, os, h)) = pair(j) else {
                continue;
            };
            let c = cb * oc - sb * os;
            let s = sb * oc + cb * os;
            // x − (+0) is x, −0 and NaN included: an H of 0 is not subtracted.
            let mut overlap = x2 * c + y2 * s - clearance;
            match h {
                Some(h) => overlap -= h,
                None if !overlap.simd_gt(f64x2::ZERO).any() => continue,
                None => {}
            }
            let contact = overlap.fast_max(f64x2::ZERO);
            let q = k * contact * contact.sqrt();
            if let Some(h) = h {
                // h > max ? h : max, which is f64::max(max, h) for a max never NaN, and keeps
                // +0.0 against −0.0 (as f64::max does from its +0.0 start).
                max_excitation = h.fast_max(max_excitation);
            }
            // Ball 2j's (x, y) terms, then ball 2j + 1's: the products of `q` in each.
            let (x_terms, y_terms) = ((q * c).to_array(), (q * s).to_array());
            force += f64x2::new([x_terms[0], y_terms[0]]);
            force += f64x2::new([x_terms[1], y_terms[1]]);
            // A load is never NaN or −0.0 (fast_max gives +0.0 for both): this is f64::max.
            max_loads = max_loads.fast_max(q);
            let loaded = overlap.simd_gt(f64x2::ZERO).to_bitmask();
            out.loaded_balls += (loaded & 1) + (loaded >> 1);
        }
        let larger = |lanes: f64x2| {
            let [even, odd] = lanes.to_array();
            if odd > even {
                odd
            } else {
                even
            }
        };
        out.max_ball_load = larger(max_loads);
        out.defect_excitation = larger(max_excitation);
        out.force = force.to_array();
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
    use crate::model::slip::SlipSegment;
    use crate::model::BearingParams;

    /// The contact state summed ball by ball through `for_each_ball`, as the slipping path does.
    fn ball_by_ball(m: &BearingModel, o: &Orientation, slip: Slip, x: f64, y: f64) -> ContactState {
        let mut out = ContactState::default();
        m.for_each_ball(o, slip, x, y, |c, s, overlap, h| {
            out.defect_excitation = out.defect_excitation.max(h);
            if overlap > 0.0 {
                let q = m.stiffness() * overlap * overlap.sqrt();
                out.force[0] += q * c;
                out.force[1] += q * s;
                out.max_ball_load = out.max_ball_load.max(q);
                out.loaded_balls += 1;
            }
        });
        out
    }

    #[test]
    fn two_lane_contact_state_is_the_ball_by_ball_one_to_the_bit() {
        let locations = [
            DefectLocation::InnerRace,
            DefectLocation::OuterRace,
            DefectLocation::Ball,
        ];
        let mut in_defect = 0;
        for (z, width) in [
            (9, 0.1778e-3),
            (9, 5e-3),
            (64, 7.9e-3),
            (3, 2e-3),
            (10, 0.0),
        ] {
            for location in locations {
                let p = BearingParams {
                    ball_count: z,
                    defect_location: location,
                    ..Default::default()
                };
                let m = BearingModel::new(p, width).unwrap();
                let slipping = BearingParams { slip: 0.05, ..p };
                for k in 0..3000 {
                    let shaft = 0.0137 * k as f64;
                    let o = m.orientation(shaft, 0.4 * shaft);
                    let (x, y) = (30e-6 * (0.01 * k as f64).cos(), -25e-6 + 1e-8 * k as f64);
                    // Without slip, and slipping with turns in each of direction()'s regimes.
                    let segment = SlipSegment::new(&slipping, 0.0, 0.4 * shaft, 70.0);
                    let tau = [3e-6, 8e-5, 4e-3, 0.3][k % 4];
                    let slip = (k % 2 == 1).then_some((&segment, tau));
                    let fast = m.contact_state(&o, slip, x, y);
                    let slow = ball_by_ball(&m, &o, slip, x, y);
                    let bits = |c: ContactState| {
                        let [fx, fy] = c.force.map(f64::to_bits);
                        let h = c.defect_excitation.to_bits();
                        (fx, fy, c.max_ball_load.to_bits(), c.loaded_balls, h)
                    };
                    assert_eq!(bits(fast), bits(slow), "Z {z}, {location:?}, k {k}");
                    in_defect += usize::from(slow.defect_excitation > 0.0);
                }
            }
        }
        assert!(
            in_defect > 1000,
            "{in_defect} states with a ball in the defect"
        );
    }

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
