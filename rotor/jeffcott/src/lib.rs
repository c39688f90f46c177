//! The Jeffcott rotor: a rigid disk of mass m_d on a massless shaft of lateral stiffness k_s and
//! damping c_s, with an unbalance m_u·e_u, driven at the shaft speed ω. The shaft's other end is
//! the bearing journal, whose motion (x_j, y_j, v_j) is an input. No FFI here.
//!
//! Per axis (x shown; y with sin θ_s and the y load):
//!
//! ```text
//! F_x   = k_s (x_d − x_j) + c_s (ẋ_d − ẋ_j)          force of the shaft on the journal (output)
//! m_d ẍ_d = F_static,x + m_u e_u ω² cos θ_s − F_x   the disk
//! dθ_s/dt = ω                                        shaft angle, integrated (θ_s = 0 at start)
//! ```
//!
//! At rest with no unbalance the shaft carries exactly the static load: F = F_static, the disk
//! sits F_static / k_s beyond the journal. Journal motion and speed are held constant over each
//! communication step, as the bearing holds its load (MODEL.md section 1).

#![forbid(unsafe_code)]

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use solver::adaptive::AdaptiveSettings;
use solver::{
    DormandPrince, Integrator, Jacobian, Leg, MotionState, SecondOrderSystem, SolverError,
    SolverStats,
};

/// The default shaft speed \[rad/s\]: 1797 rpm, the CWRU test rig's speed at 0 hp (the
/// bearing's default too).
pub const CWRU_SHAFT_SPEED: f64 = 1797.0 * std::f64::consts::PI / 30.0;

/// The rotor's physical parameters. Defaults: the drive end of the CWRU test rig's 2 hp motor
/// (SKF 6205 drive-end bearing, 25 mm shaft), see each field.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotorParams {
    /// Disk mass m_d \[kg\]: the share of the motor rotor, shaft and coupling half that the
    /// drive-end bearing carries. Default 5.0 kg.
    pub disk_mass: f64,
    /// Lateral shaft stiffness k_s between the disk and the journal \[N/m\]. Default 1.0e7 N/m: a
    /// 25 mm steel shaft (E = 210 GPa, I = π d⁴/64 = 1.92e-8 m⁴) overhung 0.1 m, 3 E I / L³ =
    /// 1.2e7 N/m, rounded down for the shoulder and keyway. With 5 kg this puts the disk's own
    /// mode at √(k_s/m_d)/2π = 225 Hz, above the 30 Hz running speed (a stiff rotor, as in a motor)
    /// and below the bearing's contact resonance (about 1.1 kHz).
    pub shaft_stiffness: f64,
    /// Shaft damping c_s \[N·s/m\]. Default 283 N·s/m: 2 % of critical, 2 ζ √(k_s m_d), typical
    /// of a steel shaft with press fits.
    pub shaft_damping: f64,
    /// Unbalance mass m_u \[kg\]. Default 1.3e-3 kg (with e_u = 50 mm: m_u e_u = 6.5e-5 kg·m,
    /// balance grade G 2.5 of ISO 21940-11 for electric motors at 1797 rpm, e ω = 2.45 mm/s).
    pub unbalance_mass: f64,
    /// Unbalance radius e_u \[m\]. Default 0.05 m.
    pub unbalance_radius: f64,
    /// Static radial load on the disk, x \[N\] (weight, belt or coupling preload). Default 300 N,
    /// the bearing's default load (MODEL.md section 1), so the coupled bearing carries what the
    /// stand-alone bearing does.
    pub static_load_x: f64,
    /// Static radial load on the disk, y \[N\]. Default 0 N.
    pub static_load_y: f64,
}

impl Default for RotorParams {
    fn default() -> Self {
        RotorParams {
            disk_mass: 5.0,
            shaft_stiffness: 1.0e7,
            shaft_damping: 283.0,
            unbalance_mass: 1.3e-3,
            unbalance_radius: 0.05,
            static_load_x: 300.0,
            static_load_y: 0.0,
        }
    }
}

/// A parameter, input or setting that is not physical, or a failed integration.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RotorError {
    /// A value the rotor refuses: the field, the value given and the limit it broke; no limit:
    /// the value is not a finite number (the glue's `ModelFault::Value`, field for field).
    #[error("{field} = {value} {}", refusal(*limit))]
    Value {
        field: &'static str,
        value: f64,
        limit: Option<&'static str>,
    },
    /// The integrator stopped short (the rotor stays at the last good point).
    #[error("rotor integration failed: {0}")]
    Solver(#[from] SolverError),
    /// A time before the current one.
    #[error("cannot advance to t = {requested} s from t = {current} s")]
    InvalidTime { requested: f64, current: f64 },
}

/// How a refused value reads after "field = value".
fn refusal(limit: Option<&str>) -> String {
    limit.map_or_else(
        || "is not a finite number".into(),
        |limit| format!("is out of range: {limit}"),
    )
}

impl RotorError {
    /// Where the rotor was left, for a failed integration.
    pub fn time_reached(&self) -> Option<f64> {
        match self {
            RotorError::Solver(e) => Some(e.time_reached()),
            _ => None,
        }
    }
}

/// What a value must be, besides finite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Rule {
    Finite,
    Positive,
    NonNegative,
    /// In (0, 1).
    Fraction,
}

impl Rule {
    /// The limit a finite `value` breaks, if it breaks one.
    fn broken_by(self, value: f64) -> Option<&'static str> {
        match self {
            Rule::Positive | Rule::Fraction if value <= 0.0 => Some("must be > 0"),
            Rule::NonNegative if value < 0.0 => Some("must be >= 0"),
            Rule::Fraction if value >= 1.0 => Some("must be < 1"),
            _ => None,
        }
    }
}

/// Checks each (field, value, rule) in order; the error names the first value that fails.
fn check(values: &[(&'static str, f64, Rule)]) -> Result<(), RotorError> {
    for &(field, value, rule) in values {
        if !value.is_finite() {
            return Err(RotorError::Value {
                field,
                value,
                limit: None,
            });
        }
        if let Some(limit) = rule.broken_by(value) {
            return Err(RotorError::Value {
                field,
                value,
                limit: Some(limit),
            });
        }
    }
    Ok(())
}

impl RotorParams {
    /// Checks that every value is physical; the error names the field and the value.
    pub fn validate(&self) -> Result<(), RotorError> {
        use Rule::{Finite, NonNegative, Positive};
        check(&[
            ("disk_mass", self.disk_mass, Positive),
            ("shaft_stiffness", self.shaft_stiffness, Positive),
            ("shaft_damping", self.shaft_damping, NonNegative),
            ("unbalance_mass", self.unbalance_mass, NonNegative),
            ("unbalance_radius", self.unbalance_radius, NonNegative),
            ("static_load_x", self.static_load_x, Finite),
            ("static_load_y", self.static_load_y, Finite),
        ])
    }

    /// Natural frequency of the disk on the shaft with the journal held, √(k_s/m_d)/2π \[Hz\].
    pub fn natural_frequency(&self) -> f64 {
        (self.shaft_stiffness / self.disk_mass).sqrt() / std::f64::consts::TAU
    }

    /// Damping ratio of that mode, c_s / (2 √(k_s m_d)) \[-\].
    pub fn damping_ratio(&self) -> f64 {
        self.shaft_damping / (2.0 * (self.shaft_stiffness * self.disk_mass).sqrt())
    }

    /// Unbalance m_u e_u \[kg·m\].
    pub fn unbalance(&self) -> f64 {
        self.unbalance_mass * self.unbalance_radius
    }
}

/// The journal's motion, from the bearing \[m, m/s\].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JournalMotion {
    /// Journal displacement x \[m\].
    pub x: f64,
    /// Journal displacement y \[m\].
    pub y: f64,
    /// Journal velocity ẋ \[m/s\].
    pub vx: f64,
    /// Journal velocity ẏ \[m/s\].
    pub vy: f64,
}

/// The rotor's inputs, held over a communication step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotorInputs {
    /// Where the journal is.
    pub journal: JournalMotion,
    /// Shaft speed ω \[rad/s\]; negative = reverse. Default 188.1814 rad/s (1797 rpm, CWRU).
    pub shaft_speed: f64,
}

impl Default for RotorInputs {
    fn default() -> Self {
        RotorInputs {
            journal: JournalMotion::default(),
            shaft_speed: CWRU_SHAFT_SPEED,
        }
    }
}

impl RotorInputs {
    /// Every input finite.
    pub fn validate(&self) -> Result<(), RotorError> {
        let j = &self.journal;
        check(&[
            ("journal_x", j.x, Rule::Finite),
            ("journal_y", j.y, Rule::Finite),
            ("journal_vx", j.vx, Rule::Finite),
            ("journal_vy", j.vy, Rule::Finite),
            ("shaft_speed", self.shaft_speed, Rule::Finite),
        ])
    }
}

/// How the rotor is integrated and started.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotorSettings {
    /// Relative tolerance of the Dormand–Prince integrator \[-\]. Default 1e-6.
    pub tolerance: f64,
    /// Start with the disk at rest at its static deflection F_static / k_s beyond the journal
    /// (true, default), or at rest on the journal (false: the disk first falls under the load).
    pub start_at_equilibrium: bool,
    /// Cap on internal steps in one [`JeffcottRotor::advance_to`]. Default 10,000,000.
    pub max_steps_per_advance: u64,
}

impl Default for RotorSettings {
    fn default() -> Self {
        RotorSettings {
            tolerance: 1e-6,
            start_at_equilibrium: true,
            max_steps_per_advance: 10_000_000,
        }
    }
}

impl RotorSettings {
    /// Tolerance in (0, 1), step cap ≥ 1.
    pub fn validate(&self) -> Result<(), RotorError> {
        check(&[("tolerance", self.tolerance, Rule::Fraction)])?;
        if self.max_steps_per_advance == 0 {
            return Err(RotorError::Value {
                field: "max_steps_per_advance",
                value: 0.0,
                limit: Some("must be >= 1"),
            });
        }
        Ok(())
    }
}

/// The disk's equations over one communication step (inputs held, shaft angle linear in time).
pub struct DiskEquations<'a> {
    params: &'a RotorParams,
    inputs: RotorInputs,
    /// Step start \[s\] and the shaft angle there \[rad\].
    t0: f64,
    shaft_angle_at_t0: f64,
}

impl DiskEquations<'_> {
    /// Force of the shaft on the journal \[N\] for disk position q and velocity v.
    pub fn journal_force(&self, q: &[f64; 2], v: &[f64; 2]) -> [f64; 2] {
        let j = &self.inputs.journal;
        let p = self.params;
        [
            p.shaft_stiffness * (q[0] - j.x) + p.shaft_damping * (v[0] - j.vx),
            p.shaft_stiffness * (q[1] - j.y) + p.shaft_damping * (v[1] - j.vy),
        ]
    }

    /// Shaft angle θ_s at t \[rad\].
    pub fn shaft_angle(&self, t: f64) -> f64 {
        self.shaft_angle_at_t0 + self.inputs.shaft_speed * (t - self.t0)
    }

    /// Unbalance force on the disk at t \[N\].
    pub fn unbalance_force(&self, t: f64) -> [f64; 2] {
        let omega = self.inputs.shaft_speed;
        let amplitude = self.params.unbalance() * omega * omega;
        let (s, c) = self.shaft_angle(t).sin_cos();
        [amplitude * c, amplitude * s]
    }
}

impl SecondOrderSystem<2> for DiskEquations<'_> {
    fn acceleration(&self, t: f64, q: &[f64; 2], v: &[f64; 2]) -> [f64; 2] {
        let p = self.params;
        let shaft = self.journal_force(q, v);
        let unbalance = self.unbalance_force(t);
        [
            (p.static_load_x + unbalance[0] - shaft[0]) / p.disk_mass,
            (p.static_load_y + unbalance[1] - shaft[1]) / p.disk_mass,
        ]
    }

    fn acceleration_jacobian(&self, _t: f64, _q: &[f64; 2], _v: &[f64; 2]) -> Jacobian<2> {
        let p = self.params;
        let k = -p.shaft_stiffness / p.disk_mass;
        let c = -p.shaft_damping / p.disk_mass;
        (
            SMatrix::<f64, 2, 2>::new(k, 0.0, 0.0, k),
            SMatrix::<f64, 2, 2>::new(c, 0.0, 0.0, c),
        )
    }
}

/// The rotor's outputs at one instant, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RotorOutputs {
    /// Force of the shaft on the journal, x \[N\] (the bearing's `load_x`).
    pub journal_force_x: f64,
    /// Force of the shaft on the journal, y \[N\] (the bearing's `load_y`).
    pub journal_force_y: f64,
    /// Disk displacement x \[m\].
    pub disk_x: f64,
    /// Disk displacement y \[m\].
    pub disk_y: f64,
    /// Disk velocity x \[m/s\].
    pub disk_vx: f64,
    /// Disk velocity y \[m/s\].
    pub disk_vy: f64,
    /// Disk acceleration x \[m/s²\], from the equations of motion at this instant.
    pub disk_ax: f64,
    /// Disk acceleration y \[m/s²\].
    pub disk_ay: f64,
    /// Shaft angle θ_s, accumulated \[rad\].
    pub shaft_angle: f64,
}

/// Plain data that restores a [`JeffcottRotor`] which continues bit-identically.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotorSnapshot {
    pub params: RotorParams,
    pub inputs: RotorInputs,
    pub settings: RotorSettings,
    pub time: f64,
    pub shaft_angle: f64,
    pub disk: MotionState<2>,
    pub solver: DormandPrince<2>,
}

/// A time-stepping Jeffcott rotor.
#[derive(Clone, Debug)]
pub struct JeffcottRotor {
    params: RotorParams,
    inputs: RotorInputs,
    settings: RotorSettings,
    time: f64,
    shaft_angle: f64,
    disk: MotionState<2>,
    solver: DormandPrince<2>,
}

/// Error-norm scales of the disk state: 1 nm and 1 µm/s (the disk moves tens of µm).
const DISK_ATOL_POSITION: f64 = 1e-12;
const DISK_ATOL_VELOCITY: f64 = 1e-9;

impl JeffcottRotor {
    /// Validates everything; the disk starts at rest, at its static deflection beyond the journal
    /// (`start_at_equilibrium`) or on the journal.
    pub fn new(
        params: RotorParams,
        inputs: RotorInputs,
        settings: RotorSettings,
        start_time: f64,
    ) -> Result<Self, RotorError> {
        params.validate()?;
        inputs.validate()?;
        settings.validate()?;
        check(&[("start_time", start_time, Rule::Finite)])?;
        let (dx, dy) = if settings.start_at_equilibrium {
            Self::static_deflection(&params)
        } else {
            (0.0, 0.0)
        };
        let disk = MotionState {
            q: [inputs.journal.x + dx, inputs.journal.y + dy],
            v: [0.0, 0.0],
        };
        let solver = DormandPrince::new(AdaptiveSettings {
            rtol: settings.tolerance,
            atol_position: DISK_ATOL_POSITION,
            atol_velocity: DISK_ATOL_VELOCITY,
            max_step: f64::INFINITY,
        });
        Ok(JeffcottRotor {
            params,
            inputs,
            settings,
            time: start_time,
            shaft_angle: 0.0,
            disk,
            solver,
        })
    }

    /// Static deflection of the disk relative to the journal under the static load,
    /// F_static / k_s \[m\].
    pub fn static_deflection(params: &RotorParams) -> (f64, f64) {
        (
            params.static_load_x / params.shaft_stiffness,
            params.static_load_y / params.shaft_stiffness,
        )
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Parameters.
    pub fn params(&self) -> &RotorParams {
        &self.params
    }

    /// Inputs held from now on.
    pub fn inputs(&self) -> &RotorInputs {
        &self.inputs
    }

    /// Settings.
    pub fn settings(&self) -> &RotorSettings {
        &self.settings
    }

    /// Solver work so far.
    pub fn solver_stats(&self) -> SolverStats {
        self.solver.stats()
    }

    /// New inputs, held from the current time on. Err leaves the rotor unchanged.
    pub fn set_inputs(&mut self, inputs: RotorInputs) -> Result<(), RotorError> {
        inputs.validate()?;
        if inputs != self.inputs {
            self.inputs = inputs;
            // The FSAL derivative belongs to the old right-hand side.
            self.solver.invalidate();
        }
        Ok(())
    }

    fn equations(&self) -> DiskEquations<'_> {
        DiskEquations {
            params: &self.params,
            inputs: self.inputs,
            t0: self.time,
            shaft_angle_at_t0: self.shaft_angle,
        }
    }

    /// Integrates exactly to `t_end` (≥ time()) with the inputs held. On Err the rotor stays at
    /// the last good point.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), RotorError> {
        if !(t_end.is_finite() && t_end >= self.time) {
            return Err(RotorError::InvalidTime {
                requested: t_end,
                current: self.time,
            });
        }
        if t_end == self.time {
            return Ok(());
        }
        let params = self.params;
        let equations = DiskEquations {
            params: &params,
            inputs: self.inputs,
            t0: self.time,
            shaft_angle_at_t0: self.shaft_angle,
        };
        let mut budget = self.settings.max_steps_per_advance;
        let leg = Leg::new(self.time, t_end, &mut self.disk, &mut budget);
        let result = self.solver.integrate(&equations, leg);
        let reached = match &result {
            Ok(()) => t_end,
            Err(e) => e.time_reached(),
        };
        self.shaft_angle = equations.shaft_angle(reached);
        self.time = reached;
        result.map_err(RotorError::from)
    }

    /// Outputs at the current time, with the current inputs (the force depends directly on
    /// the journal motion).
    pub fn outputs(&self) -> RotorOutputs {
        let e = self.equations();
        let (q, v) = (&self.disk.q, &self.disk.v);
        let force = e.journal_force(q, v);
        let a = e.acceleration(self.time, q, v);
        RotorOutputs {
            journal_force_x: force[0],
            journal_force_y: force[1],
            disk_x: q[0],
            disk_y: q[1],
            disk_vx: v[0],
            disk_vy: v[1],
            disk_ax: a[0],
            disk_ay: a[1],
            shaft_angle: self.shaft_angle,
        }
    }

    /// The plain-data form.
    pub fn snapshot(&self) -> RotorSnapshot {
        RotorSnapshot {
            params: self.params,
            inputs: self.inputs,
            settings: self.settings,
            time: self.time,
            shaft_angle: self.shaft_angle,
            disk: self.disk,
            solver: self.solver.clone(),
        }
    }

    /// Rebuilds a rotor from a snapshot, validating it.
    pub fn from_snapshot(s: RotorSnapshot) -> Result<Self, RotorError> {
        s.params.validate()?;
        s.inputs.validate()?;
        s.settings.validate()?;
        check(&[
            ("time", s.time, Rule::Finite),
            ("shaft_angle", s.shaft_angle, Rule::Finite),
            ("disk_x", s.disk.q[0], Rule::Finite),
            ("disk_y", s.disk.q[1], Rule::Finite),
            ("disk_vx", s.disk.v[0], Rule::Finite),
            ("disk_vy", s.disk.v[1], Rule::Finite),
        ])?;
        Ok(JeffcottRotor {
            params: s.params,
            inputs: s.inputs,
            settings: s.settings,
            time: s.time,
            shaft_angle: s.shaft_angle,
            disk: s.disk,
            solver: s.solver,
        })
    }
}

#[cfg(test)]
mod tests;
