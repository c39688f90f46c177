//! The outer ring in a pedestal with an accelerometer resonance on it (MODEL.md 13.2, after
//! Sawalhi & Randall, MSSP 22, 2008): five degrees of freedom q = (x, y, x_p, y_p, z), the inner
//! ring's absolute displacement, the pedestal's, and the sensor's relative displacement along
//! its axis.

use std::f64::consts::TAU;

use nalgebra::{Matrix2, SMatrix};

use super::dynamics::StepSystem;
use super::HousingParams;
use crate::solver::{MotionState, SecondOrderSystem};

/// Degrees of freedom with the housing.
pub const HOUSING_DOF: usize = 5;

/// The ring's contact resonance at the defaults, about 1.3 kHz \[rad/s\]: the frequency at which
/// the error norm's ring scales (1e-6 m, 1e-3 m/s) were chosen.
const RING_RESONANCE: f64 = TAU * 1300.0;

/// Index of the sensor coordinate z in q.
const SENSOR: usize = 4;

/// The pedestal and sensor constants derived from [`HousingParams`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Housing {
    inverse_mass: f64,
    stiffness: f64,
    damping: f64,
    /// ω_s = 2π f_s \[rad/s\].
    sensor_omega: f64,
    /// 2 ζ_s ω_s \[1/s\].
    sensor_damping: f64,
    /// ω_s² \[1/s²\].
    sensor_stiffness: f64,
    /// cos ψ, sin ψ of the sensor axis.
    axis: [f64; 2],
}

impl Housing {
    /// The constants of validated parameters.
    pub fn new(p: &HousingParams) -> Self {
        let sensor_omega = TAU * p.sensor_frequency;
        let (s, c) = p.sensor_direction.sin_cos();
        Self {
            inverse_mass: 1.0 / p.mass,
            stiffness: p.stiffness,
            damping: p.damping,
            sensor_omega,
            sensor_damping: 2.0 * p.sensor_damping_ratio * sensor_omega,
            sensor_stiffness: sensor_omega * sensor_omega,
            axis: [c, s],
        }
    }

    /// The start state: pedestal at its static deflection under `load`, the ring `offset` from
    /// it (its section 6 equilibrium relative to the outer ring), sensor at rest.
    pub fn start_state(&self, load: [f64; 2], offset: [f64; 2]) -> MotionState<HOUSING_DOF> {
        let xp = load[0] / self.stiffness;
        let yp = load[1] / self.stiffness;
        MotionState {
            q: [xp + offset[0], yp + offset[1], xp, yp, 0.0],
            v: [0.0; HOUSING_DOF],
        }
    }

    /// What the accelerometer reads \[m/s²\]: a_n + z̈ = −(2ζ_s ω_s ż + ω_s² z).
    #[inline]
    pub fn sensor_acceleration(&self, state: &MotionState<HOUSING_DOF>) -> f64 {
        -(self.sensor_damping * state.v[SENSOR] + self.sensor_stiffness * state.q[SENSOR])
    }

    /// Accelerations and the contact state at time t of the bearing `bearing` in this housing
    /// (the outputs' evaluation, without a [`HousingSystem`]'s copy of the bearing).
    pub fn evaluate(
        &self,
        bearing: &StepSystem,
        t: f64,
        state: &MotionState<HOUSING_DOF>,
    ) -> ([f64; HOUSING_DOF], super::dynamics::ContactState) {
        let (q, v) = (&state.q, &state.v);
        let o = bearing.orientation_at(t);
        let contact =
            bearing
                .model()
                .contact_state(&o, bearing.slip_at(t), q[0] - q[2], q[1] - q[3]);
        let ring = Ring::of(bearing);
        (
            self.accelerations(&ring, bearing.applied_force(&o), contact.force, q, v),
            contact,
        )
    }

    /// The accelerations given the ring's constants `ring`, the contact force on the ring
    /// `contact` \[N\] and the applied force `applied` \[N\].
    #[inline(always)]
    fn accelerations(
        &self,
        ring: &Ring,
        applied: [f64; 2],
        contact: [f64; 2],
        q: &[f64; HOUSING_DOF],
        v: &[f64; HOUSING_DOF],
    ) -> [f64; HOUSING_DOF] {
        let c = ring.damping;
        // The bearing's damping acts between the rings, like its contacts.
        let damping_x = c * (v[0] - v[2]);
        let damping_y = c * (v[1] - v[3]);
        let ax = (applied[0] - damping_x - contact[0]) * ring.inverse_mass;
        let ay = (applied[1] - damping_y - contact[1]) * ring.inverse_mass;
        let axp = (contact[0] + damping_x - self.damping * v[2] - self.stiffness * q[2])
            * self.inverse_mass;
        let ayp = (contact[1] + damping_y - self.damping * v[3] - self.stiffness * q[3])
            * self.inverse_mass;
        let base = axp * self.axis[0] + ayp * self.axis[1];
        let az = -self.sensor_damping * v[SENSOR] - self.sensor_stiffness * q[SENSOR] - base;
        [ax, ay, axp, ayp, az]
    }
}

/// The ring's constants in the housing's equations.
#[derive(Clone, Copy, Debug)]
struct Ring {
    /// 1/M \[1/kg\].
    inverse_mass: f64,
    /// C \[N·s/m\], between the rings.
    damping: f64,
}

impl Ring {
    #[inline(always)]
    fn of(bearing: &StepSystem) -> Self {
        let p = bearing.model().params();
        Self {
            inverse_mass: 1.0 / p.inner_ring_mass,
            damping: p.damping,
        }
    }
}

/// The bearing in its housing over one communication step: what the solvers integrate.
#[derive(Clone, Copy, Debug)]
pub struct HousingSystem<'a> {
    bearing: StepSystem<'a>,
    housing: Housing,
    ring: Ring,
}

impl<'a> HousingSystem<'a> {
    /// The bearing `bearing` (its angles, inputs and slip) in `housing`.
    pub fn new(bearing: StepSystem<'a>, housing: Housing) -> Self {
        Self {
            ring: Ring::of(&bearing),
            bearing,
            housing,
        }
    }

    /// The bearing part.
    pub fn bearing(&self) -> &StepSystem<'a> {
        &self.bearing
    }

    /// [`SecondOrderSystem::acceleration`], the balls slipping or not: one function for each,
    /// the orientation and the contact force inlined.
    #[inline(never)]
    fn acceleration_of<const SLIPPING: bool>(
        &self,
        t: f64,
        q: &[f64; HOUSING_DOF],
        v: &[f64; HOUSING_DOF],
    ) -> [f64; HOUSING_DOF] {
        let o = self.bearing.orientation(t);
        let (x, y) = (q[0] - q[2], q[1] - q[3]);
        let contact = if SLIPPING {
            self.bearing.contact_force(&o, t, x, y)
        } else {
            self.bearing.model().contact_force(&o, x, y)
        };
        let applied = self.bearing.applied_force(&o);
        self.housing
            .accelerations(&self.ring, applied, contact, q, v)
    }
}

impl SecondOrderSystem<HOUSING_DOF> for HousingSystem<'_> {
    #[inline]
    fn acceleration(
        &self,
        t: f64,
        q: &[f64; HOUSING_DOF],
        v: &[f64; HOUSING_DOF],
    ) -> [f64; HOUSING_DOF] {
        // One function per contact model, as the bearing's own system does.
        match self.bearing.slip() {
            None => self.acceleration_of::<false>(t, q, v),
            Some(_) => self.acceleration_of::<true>(t, q, v),
        }
    }

    fn acceleration_jacobian(
        &self,
        t: f64,
        q: &[f64; HOUSING_DOF],
        _v: &[f64; HOUSING_DOF],
    ) -> (
        SMatrix<f64, HOUSING_DOF, HOUSING_DOF>,
        SMatrix<f64, HOUSING_DOF, HOUSING_DOF>,
    ) {
        let (_, kt) = self.bearing.model().contact_force_and_tangent(
            &self.bearing.orientation(t),
            self.bearing.slip_at(t),
            q[0] - q[2],
            q[1] - q[3],
        );
        let h = &self.housing;
        let (m, mp) = (self.ring.inverse_mass, h.inverse_mass);
        let c = self.ring.damping;
        let mut dq = SMatrix::<f64, HOUSING_DOF, HOUSING_DOF>::zeros();
        let mut dv = SMatrix::<f64, HOUSING_DOF, HOUSING_DOF>::zeros();
        let identity = Matrix2::<f64>::identity();
        // Ring rows: −K_t/M on (x, y), +K_t/M on (x_p, y_p); −C/M and +C/M on the velocities.
        dq.fixed_view_mut::<2, 2>(0, 0).copy_from(&(-kt * m));
        dq.fixed_view_mut::<2, 2>(0, 2).copy_from(&(kt * m));
        dv.fixed_view_mut::<2, 2>(0, 0)
            .copy_from(&(identity * (-c * m)));
        dv.fixed_view_mut::<2, 2>(0, 2)
            .copy_from(&(identity * (c * m)));
        // Pedestal rows.
        dq.fixed_view_mut::<2, 2>(2, 0).copy_from(&(kt * mp));
        dq.fixed_view_mut::<2, 2>(2, 2)
            .copy_from(&((-kt - identity * h.stiffness) * mp));
        dv.fixed_view_mut::<2, 2>(2, 0)
            .copy_from(&(identity * (c * mp)));
        dv.fixed_view_mut::<2, 2>(2, 2)
            .copy_from(&(identity * (-(c + h.damping) * mp)));
        // Sensor row: −(cos ψ, sin ψ)·(pedestal rows) − ω_s² z − 2ζ_s ω_s ż.
        for col in 0..4 {
            dq[(SENSOR, col)] = -(h.axis[0] * dq[(2, col)] + h.axis[1] * dq[(3, col)]);
            dv[(SENSOR, col)] = -(h.axis[0] * dv[(2, col)] + h.axis[1] * dv[(3, col)]);
        }
        dq[(SENSOR, SENSOR)] = -h.sensor_stiffness;
        dv[(SENSOR, SENSOR)] = -h.sensor_damping;
        (dq, dv)
    }

    // z enters sensor_acceleration as ω_s² z: the ring's scales moved from its resonance ω_n to ω_s, (r², r) with r = ω_n/ω_s, allow it the ring's acceleration error ω_n²·1e-6 m per unit tolerance.
    #[inline(always)]
    fn tolerance_weights(&self, k: usize) -> (f64, f64) {
        if k == SENSOR {
            let r = RING_RESONANCE / self.housing.sensor_omega;
            (r * r, r)
        } else {
            (1.0, 1.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dynamics::BearingModel;
    use crate::model::{BearingParams, Inputs};

    fn model() -> BearingModel {
        BearingModel::new(BearingParams::default(), 0.5e-3).unwrap()
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let m = model();
        let housing = Housing::new(&HousingParams {
            enabled: true,
            sensor_direction: 0.4,
            ..HousingParams::default()
        });
        let sys = HousingSystem::new(
            StepSystem::new(&m, Inputs::default(), 0.0, 0.2, 0.05),
            housing,
        );
        let q = [31e-6, 7e-6, 2e-6, -1e-6, 3e-9];
        let v = [1e-3, -2e-3, 5e-4, 1e-4, 2e-4];
        let (dq, dv) = sys.acceleration_jacobian(1e-5, &q, &v);
        for col in 0..HOUSING_DOF {
            for (which, h, jac) in [(0, 1e-11, &dq), (1, 1e-7, &dv)] {
                let (mut qp, mut qm, mut vp, mut vm) = (q, q, v, v);
                if which == 0 {
                    qp[col] += h;
                    qm[col] -= h;
                } else {
                    vp[col] += h;
                    vm[col] -= h;
                }
                let ap = sys.acceleration(1e-5, &qp, &vp);
                let am = sys.acceleration(1e-5, &qm, &vm);
                for row in 0..HOUSING_DOF {
                    let fd = (ap[row] - am[row]) / (2.0 * h);
                    let scale = jac.column(col).amax().max(1.0);
                    assert!(
                        (fd - jac[(row, col)]).abs() < 1e-5 * scale,
                        "d a{row}/d {}{col}: {fd} vs {}",
                        if which == 0 { "q" } else { "v" },
                        jac[(row, col)]
                    );
                }
            }
        }
    }

    #[test]
    fn start_state_is_static() {
        let m = model();
        let params = HousingParams {
            enabled: true,
            ..HousingParams::default()
        };
        let housing = Housing::new(&params);
        let load = [300.0, -120.0];
        let inputs = Inputs {
            load_x: load[0],
            load_y: load[1],
            ..Inputs::default()
        };
        let offset = m.static_equilibrium(0.0, 0.0, load).unwrap();
        let start = housing.start_state(load, offset);
        let p = BearingParams {
            eccentricity: 0.0,
            ..BearingParams::default()
        };
        let balanced = BearingModel::new(p, 0.5e-3).unwrap();
        let sys = HousingSystem::new(StepSystem::new(&balanced, inputs, 0.0, 0.0, 0.0), housing);
        let a = sys.acceleration(0.0, &start.q, &start.v);
        // The model without unbalance at the same geometry: everything at rest.
        for (k, ak) in a.iter().enumerate() {
            assert!(ak.abs() < 1e-6, "a{k} = {ak}");
        }
        assert!((start.q[2] - 300.0 / params.stiffness).abs() < 1e-18);
        assert_eq!(housing.sensor_acceleration(&start), 0.0);
    }
}
