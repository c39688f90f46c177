//! A time-stepping simulation of the bearing: the state, the inputs held per step, the chosen
//! solver, and the outputs of MODEL.md section 12.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::dynamics::BearingModel;
use super::housing::Housing;
use super::integration::{
    advance, Advance, Anchor, Dynamics, Place, Rigid, SlipScratch, SolverState,
};
use super::kinematics::{characteristic_frequencies, CharacteristicFrequencies};
use super::regime::balanced_displacement_scale;
pub use super::settings::{
    AdaptiveMethod, SimulationSettings, SolverKind, DISPLACEMENT_SCALE, VELOCITY_SCALE,
};
use super::slip::{standard_normal, SlipSegment, NOISE_STREAM};
use super::step_system::SERIES_LIMIT;
use super::{BearingParams, Inputs, ModelError};
use crate::solver::{MotionState, SolverError, SolverStats};

/// The outputs of MODEL.md section 12, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Inner ring displacement x \[m\].
    pub x: f64,
    /// Inner ring displacement y \[m\].
    pub y: f64,
    /// Velocity ẋ \[m/s\].
    pub vx: f64,
    /// Velocity ẏ \[m/s\].
    pub vy: f64,
    /// Acceleration ẍ from the equations of motion \[m/s²\].
    pub ax: f64,
    /// Acceleration ÿ \[m/s²\].
    pub ay: f64,
    /// Total contact force on the ring, x \[N\].
    pub contact_force_x: f64,
    /// Total contact force on the ring, y \[N\].
    pub contact_force_y: f64,
    /// Its magnitude \[N\].
    pub contact_force: f64,
    /// Largest ball load \[N\].
    pub max_ball_load: f64,
    /// Number of balls in contact.
    pub loaded_balls: u32,
    /// Largest defect excitation H_i \[m\].
    pub defect_excitation: f64,
    /// Accumulated shaft angle θ_s \[rad\].
    pub shaft_angle: f64,
    /// Accumulated cage angle θ_c \[rad\].
    pub cage_angle: f64,
    /// Ball pass frequency, inner race \[Hz\].
    pub bpfi: f64,
    /// Ball pass frequency, outer race \[Hz\].
    pub bpfo: f64,
    /// Fundamental train frequency \[Hz\].
    pub ftf: f64,
    /// Ball spin frequency \[Hz\].
    pub bsf: f64,
    /// Pedestal displacement x_p \[m\]; 0 without the housing (MODEL.md 13.2).
    pub housing_x: f64,
    /// Pedestal displacement y_p \[m\]; 0 without the housing.
    pub housing_y: f64,
    /// What the accelerometer reads along `sensor_direction`, plus `sensor_noise` \[m/s²\]: with
    /// the housing −(2ζ_s ω_s ż + ω_s² z); without it the ring's acceleration along the sensor
    /// direction.
    pub sensor_acceleration: f64,
}

/// A simulation step that could not be completed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimulationError {
    /// The integrator failed; the simulation stays at the last good point.
    #[error("solver failed: {0}")]
    Solver(SolverError),
    /// A target time before the current time or not finite.
    #[error("cannot advance to t = {requested} s from t = {current} s")]
    InvalidTime { requested: f64, current: f64 },
}

impl SimulationError {
    /// The time the simulation is at after the error.
    pub fn time_reached(&self) -> f64 {
        match self {
            SimulationError::Solver(e) => e.time_reached(),
            SimulationError::InvalidTime { current, .. } => *current,
        }
    }
}

/// Plain data that restores a simulation exactly (serde).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Bearing parameters.
    pub params: BearingParams,
    /// Inputs in force.
    pub inputs: Inputs,
    /// Integration settings.
    pub settings: SimulationSettings,
    /// Start time \[s\].
    pub start_time: f64,
    /// Current time \[s\].
    pub time: f64,
    /// θ_s \[rad\].
    pub shaft_angle: f64,
    /// θ_c \[rad\].
    pub cage_angle: f64,
    /// θ_s where the orientation (the angles' cosines and sines) was last computed directly
    /// \[rad\]; the current one is that turned by series, so within 0.25 rad of `shaft_angle`.
    pub anchor_shaft_angle: f64,
    /// θ_c of the same, within 0.25 rad of `cage_angle` \[rad\].
    pub anchor_cage_angle: f64,
    /// Communication points completed: the index of the current sensor-noise draw.
    pub noise_draws: u64,
    dynamics: Dynamics,
}

/// The bearing simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    model: BearingModel,
    /// The housing's constants, when it is modelled.
    housing: Option<Housing>,
    inputs: Inputs,
    settings: SimulationSettings,
    start_time: f64,
    place: Place,
    /// Where `place`'s orientation is turned from.
    anchor: Anchor,
    noise_draws: u64,
    dynamics: Dynamics,
    /// Slip's working memory, when the balls slip.
    slip: Option<Box<SlipScratch>>,
    /// cos ψ, sin ψ of the sensor's axis (`sensor_direction`, a parameter: fixed for the run).
    sensor_axis: [f64; 2],
    /// The characteristic frequencies at the shaft speed in force (set with the inputs).
    frequencies: CharacteristicFrequencies,
}

/// |(x, y)|: the square root of the squares (an instruction, where libm's `hypot` costs about 50
/// a point; within an ulp of it), `hypot` where the squares overflowed or came near the subnormal
/// range (and for 0 and NaN).
#[inline(always)]
fn magnitude([x, y]: [f64; 2]) -> f64 {
    let m = (x * x + y * y).sqrt();
    if m > 1e-150 && m < f64::INFINITY {
        m
    } else {
        x.hypot(y)
    }
}

/// The characteristic frequencies the outputs give: magnitudes, since a reverse-running shaft
/// passes its defect just as often.
fn output_frequencies(params: &BearingParams, inputs: &Inputs) -> CharacteristicFrequencies {
    characteristic_frequencies(params, inputs.shaft_speed.abs())
}

/// cos ψ, sin ψ of the sensor's axis at `sensor_direction` ψ \[rad\].
fn sensor_axis(sensor_direction: f64) -> [f64; 2] {
    let (sin, cos) = sensor_direction.sin_cos();
    [cos, sin]
}

impl Simulation {
    /// Validates everything and computes the start state at `start_time`.
    pub fn new(
        params: BearingParams,
        inputs: Inputs,
        settings: SimulationSettings,
        start_time: f64,
    ) -> Result<Self, ModelError> {
        settings.validate()?;
        inputs.validate(&params)?;
        if !start_time.is_finite() {
            return Err(ModelError::NotFinite {
                field: "start_time",
                value: start_time,
            });
        }
        let model = BearingModel::new(params, inputs.defect_width)?;
        let segment = (params.slip > 0.0).then(|| {
            SlipSegment::new(
                &params,
                start_time,
                0.0,
                model.cage_speed(inputs.shaft_speed),
            )
        });
        let load = [inputs.load_x, inputs.load_y];
        let q = if settings.start_at_equilibrium {
            model.static_equilibrium_slipping(0.0, 0.0, segment.as_ref(), load)?
        } else {
            [0.0, 0.0]
        };
        let housing = params
            .housing
            .enabled
            .then(|| Housing::new(&params.housing));
        let displacement_scale = balanced_displacement_scale(&model, load);
        let dynamics = match &housing {
            None => Dynamics::Rigid {
                motion: MotionState { q, v: [0.0, 0.0] },
                solver: SolverState::new(&settings, displacement_scale),
            },
            Some(h) => Dynamics::Housing {
                motion: h.start_state(load, q),
                solver: SolverState::new(&settings, displacement_scale),
            },
        };
        let mut anchor = Anchor::new(&model, 0.0, 0.0);
        let place = anchor.place(&model, start_time, 0.0, 0.0);
        Ok(Self {
            model,
            housing,
            inputs,
            settings,
            start_time,
            place,
            anchor,
            noise_draws: 0,
            dynamics,
            slip: None,
            sensor_axis: sensor_axis(params.housing.sensor_direction),
            frequencies: output_frequencies(&params, &inputs),
        }
        .with_slip_scratch())
    }

    /// The simulation with slip's working memory set up at its place, if the balls slip.
    fn with_slip_scratch(mut self) -> Self {
        let p = self.model.params();
        if p.slip > 0.0 {
            let cage_speed = self.model.cage_speed(self.inputs.shaft_speed);
            self.slip = Some(SlipScratch::new(p, self.place, cage_speed));
        }
        self
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.place.time
    }

    /// Start time \[s\].
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// Bearing parameters.
    pub fn params(&self) -> &BearingParams {
        self.model.params()
    }

    /// Inputs in force.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Integration settings.
    pub fn settings(&self) -> &SimulationSettings {
        &self.settings
    }

    /// Effective ball stiffness K \[N/m^1.5\].
    pub fn contact_stiffness(&self) -> f64 {
        self.model.stiffness()
    }

    /// The derived model (stiffness, defect geometry).
    pub fn model(&self) -> &BearingModel {
        &self.model
    }

    /// The inner ring's absolute position (x, y) \[m\] and velocity \[m/s\] now.
    pub fn motion(&self) -> MotionState<2> {
        match &self.dynamics {
            Dynamics::Rigid { motion, .. } => *motion,
            Dynamics::Housing { motion, .. } => MotionState {
                q: [motion.q[0], motion.q[1]],
                v: [motion.v[0], motion.v[1]],
            },
        }
    }

    /// Sets the inputs, held from now on. An invalid set is refused and changes nothing.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), ModelError> {
        // The inputs in force were validated (a NaN is never equal): a host's repeated set of
        // them, at every step, costs a comparison.
        if inputs == self.inputs {
            return Ok(());
        }
        inputs.validate(self.model.params())?;
        if inputs.defect_width != self.inputs.defect_width {
            self.model.set_defect_width(inputs.defect_width)?;
        }
        self.inputs = inputs;
        self.frequencies = output_frequencies(self.model.params(), &inputs);
        self.dynamics.invalidate();
        if let Some(scratch) = &mut self.slip {
            let cage_speed = self.model.cage_speed(inputs.shaft_speed);
            scratch.move_to(self.model.params(), self.place, cage_speed);
        }
        Ok(())
    }

    /// Integrates exactly to `t_end` (>= time()), landing on every defect entry and exit inside
    /// (adaptive) or with fixed steps (Newmark-β). On error the simulation stays at the last good
    /// point.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), SimulationError> {
        let time = self.place.time;
        if !(t_end.is_finite() && t_end >= time) {
            return Err(SimulationError::InvalidTime {
                requested: t_end,
                current: time,
            });
        }
        if t_end == time {
            return Ok(());
        }
        let cap = self.settings.max_steps_per_advance;
        let mut budget = cap;
        let job = Advance {
            model: &self.model,
            inputs: &self.inputs,
            slip: self.slip.as_deref_mut(),
            anchor: &mut self.anchor,
            from: self.place,
            t_end,
            budget: &mut budget,
        };
        let (reached, result) = match (&mut self.dynamics, &self.housing) {
            (Dynamics::Rigid { motion, solver }, _) => advance(&Rigid, solver, motion, job),
            (Dynamics::Housing { motion, solver }, Some(h)) => advance(h, solver, motion, job),
            (Dynamics::Housing { .. }, None) => unreachable!("a housing state has its constants"),
        };
        if reached.time > time {
            self.noise_draws = self.noise_draws.wrapping_add(1);
        }
        self.place = reached;
        if let Some(scratch) = &mut self.slip {
            let cage_speed = self.model.cage_speed(self.inputs.shaft_speed);
            scratch.move_to(self.model.params(), reached, cage_speed);
        }
        result.map_err(|e| {
            SimulationError::Solver(match e {
                SolverError::TooManySteps { time_reached, .. } => {
                    SolverError::TooManySteps { time_reached, cap }
                }
                other => other,
            })
        })
    }

    /// The slip segment at the current place, if the balls slip.
    fn slip_segment(&self) -> Option<&SlipSegment> {
        self.slip.as_deref().map(|scratch| &scratch.segment)
    }

    /// The sensor noise of the current communication point \[m/s²\].
    fn sensor_noise(&self) -> f64 {
        let p = self.model.params();
        p.sensor_noise * standard_normal(p.seed, NOISE_STREAM, self.noise_draws)
    }

    /// Outputs at the current time.
    pub fn outputs(&self) -> Outputs {
        self.outputs_now()
    }

    /// [`Self::outputs`] written into `out`: built there in place, without the copy of a
    /// returned value (a host reads the outputs at every communication point).
    pub fn write_outputs(&self, out: &mut Outputs) {
        *out = self.outputs_now();
    }

    #[inline(always)]
    fn outputs_now(&self) -> Outputs {
        let segment = self.slip_segment();
        let Place {
            time,
            shaft_angle,
            cage_angle,
            ..
        } = self.place;
        let bearing = self
            .place
            .system(&self.model, self.inputs)
            .with_slip(segment);
        let p = self.model.params();
        let f = self.frequencies;
        let (q, v, a, contact, housing, sensor) = match (&self.dynamics, &self.housing) {
            (Dynamics::Rigid { motion, .. }, _) => {
                let (a, contact) = bearing.evaluate(time, &motion.q, &motion.v);
                let [sensor_cos, sensor_sin] = self.sensor_axis;
                (
                    motion.q,
                    motion.v,
                    a,
                    contact,
                    [0.0, 0.0],
                    a[0] * sensor_cos + a[1] * sensor_sin,
                )
            }
            (Dynamics::Housing { motion, .. }, Some(h)) => {
                let (a, contact) = h.evaluate(&bearing, time, motion);
                (
                    [motion.q[0], motion.q[1]],
                    [motion.v[0], motion.v[1]],
                    [a[0], a[1]],
                    contact,
                    [motion.q[2], motion.q[3]],
                    h.sensor_acceleration(motion),
                )
            }
            (Dynamics::Housing { .. }, None) => unreachable!("a housing state has its constants"),
        };
        let noise = if p.sensor_noise > 0.0 {
            self.sensor_noise()
        } else {
            0.0
        };
        Outputs {
            x: q[0],
            y: q[1],
            vx: v[0],
            vy: v[1],
            ax: a[0],
            ay: a[1],
            contact_force_x: contact.force[0],
            contact_force_y: contact.force[1],
            contact_force: magnitude(contact.force),
            max_ball_load: contact.max_ball_load,
            loaded_balls: contact.loaded_balls,
            defect_excitation: contact.defect_excitation,
            shaft_angle,
            cage_angle,
            bpfi: f.bpfi,
            bpfo: f.bpfo,
            ftf: f.ftf,
            bsf: f.bsf,
            housing_x: housing[0],
            housing_y: housing[1],
            sensor_acceleration: if p.sensor_noise > 0.0 {
                sensor + noise
            } else {
                sensor
            },
        }
    }

    /// Hertz load of every ball \[N\] at the current time, ball i at index i − 1 (0 out of
    /// contact); their largest is [`Outputs::max_ball_load`]. `loads` must hold `ball_count`
    /// values. Allocation-free.
    pub fn ball_loads(&self, loads: &mut [f64]) {
        let segment = self.slip_segment();
        let system = self
            .place
            .system(&self.model, self.inputs)
            .with_slip(segment);
        // The contacts see the ring relative to the outer ring.
        let relative = match &self.dynamics {
            Dynamics::Rigid { motion, .. } => motion.q,
            Dynamics::Housing { motion, .. } => {
                [motion.q[0] - motion.q[2], motion.q[1] - motion.q[3]]
            }
        };
        system.ball_loads(self.place.time, &relative, loads);
    }

    /// Work counters of the solver.
    pub fn solver_stats(&self) -> SolverStats {
        self.dynamics.solver_stats()
    }

    /// Plain data that restores this simulation exactly.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            params: *self.model.params(),
            inputs: self.inputs,
            settings: self.settings,
            start_time: self.start_time,
            time: self.place.time,
            shaft_angle: self.place.shaft_angle,
            cage_angle: self.place.cage_angle,
            anchor_shaft_angle: self.anchor.shaft_angle,
            anchor_cage_angle: self.anchor.cage_angle,
            noise_draws: self.noise_draws,
            dynamics: self.dynamics.clone(),
        }
    }

    /// Rebuilds a simulation from a snapshot, validating it.
    pub fn from_snapshot(s: Snapshot) -> Result<Simulation, ModelError> {
        s.settings.validate()?;
        s.inputs.validate(&s.params)?;
        let finite = [
            ("start_time", s.start_time),
            ("time", s.time),
            ("shaft_angle", s.shaft_angle),
            ("cage_angle", s.cage_angle),
            ("anchor_shaft_angle", s.anchor_shaft_angle),
            ("anchor_cage_angle", s.anchor_cage_angle),
        ];
        for (field, value) in finite {
            if !value.is_finite() {
                return Err(ModelError::NotFinite { field, value });
            }
        }
        if let Some(value) = s.dynamics.components().find(|x| !x.is_finite()) {
            return Err(ModelError::NotFinite {
                field: "motion",
                value,
            });
        }
        let (consistent, housing_state) = match &s.dynamics {
            Dynamics::Rigid { solver, .. } => (solver.matches(&s.settings, s.time), false),
            Dynamics::Housing { solver, .. } => (solver.matches(&s.settings, s.time), true),
        };
        if !consistent {
            return Err(ModelError::OutOfRange {
                field: "solver",
                value: f64::from(s.settings.solver.index()),
                limit: "snapshot's solver state does not match its settings".into(),
            });
        }
        if housing_state != s.params.housing.enabled {
            return Err(ModelError::OutOfRange {
                field: "housing",
                value: f64::from(u8::from(s.params.housing.enabled)),
                limit: "snapshot's state does not match its housing parameter".into(),
            });
        }
        let model = BearingModel::new(s.params, s.inputs.defect_width)?;
        let mut anchor = Anchor::new(&model, s.anchor_shaft_angle, s.anchor_cage_angle);
        // A run turns only places within reach of the anchor; a farther one becomes the anchor.
        if !anchor.reaches(s.shaft_angle, s.cage_angle) {
            let shaft_off = !anchor.reaches(s.shaft_angle, s.anchor_cage_angle);
            let (field, value, name, angle) = if shaft_off {
                (
                    "anchor_shaft_angle",
                    s.anchor_shaft_angle,
                    "shaft_angle",
                    s.shaft_angle,
                )
            } else {
                (
                    "anchor_cage_angle",
                    s.anchor_cage_angle,
                    "cage_angle",
                    s.cage_angle,
                )
            };
            return Err(ModelError::OutOfRange {
                field,
                value,
                limit: format!(
                    "the orientation's anchor must be within {SERIES_LIMIT} rad of the \
                     snapshot's {name} = {angle}"
                ),
            });
        }
        let place = anchor.place(&model, s.time, s.shaft_angle, s.cage_angle);
        Ok(Simulation {
            model,
            housing: s
                .params
                .housing
                .enabled
                .then(|| Housing::new(&s.params.housing)),
            inputs: s.inputs,
            settings: s.settings,
            start_time: s.start_time,
            place,
            anchor,
            noise_draws: s.noise_draws,
            dynamics: s.dynamics,
            slip: None,
            sensor_axis: sensor_axis(s.params.housing.sensor_direction),
            frequencies: output_frequencies(&s.params, &s.inputs),
        }
        .with_slip_scratch())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_magnitude_is_hypot_to_an_ulp_and_hypot_at_the_extremes() {
        // A grid of forces of both signs, about 1e-4 to 1e6 N, off any round value.
        let scales = (0..100).map(|k| 1e-3 * 1.18_f64.powi(k) * std::f64::consts::E);
        for (i, scale) in scales.enumerate() {
            for j in -50..50 {
                let force = [
                    scale * (i as f64 - 49.7),
                    scale * f64::from(j) * 0.731 + 1e-3,
                ];
                let (m, h) = (magnitude(force), force[0].hypot(force[1]));
                assert!(
                    (m - h).abs() <= f64::EPSILON * h,
                    "{force:?}: {m} against {h}"
                );
            }
        }
        for force in [
            [1e200, 3e199],
            [-1e-200, 1e-201],
            [0.0, -0.0],
            [3.0, f64::INFINITY],
        ] {
            assert_eq!(magnitude(force), force[0].hypot(force[1]), "{force:?}");
        }
        assert!(magnitude([f64::NAN, 1.0]).is_nan());
    }

    #[test]
    fn ball_loads_agree_with_the_contact_outputs() {
        let params = BearingParams::default();
        let mut sim = Simulation::new(
            params,
            Inputs::default(),
            SimulationSettings::default(),
            0.0,
        )
        .expect("default bearing");
        sim.advance_to(0.002).expect("2 ms");
        let mut loads = vec![f64::NAN; params.ball_count as usize];
        sim.ball_loads(&mut loads);
        let out = sim.outputs();
        let largest = loads.iter().cloned().fold(0.0, f64::max);
        assert!(
            loads.iter().all(|q| q.is_finite() && *q >= 0.0),
            "{loads:?}"
        );
        assert_eq!(largest, out.max_ball_load);
        assert!(out.max_ball_load > 0.0);
        let loaded = loads.iter().filter(|q| **q > 0.0).count();
        assert_eq!(loaded as u32, out.loaded_balls);
        assert!(
            loaded < loads.len(),
            "a radially loaded ring lifts off some balls"
        );
    }
}
