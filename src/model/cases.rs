//! The five cases every implementation is checked on (MODEL.md section 9), and a sampled run
//! helper shared by tests, benchmarks and the command-line tool.

use super::params::{rpm_to_rad_per_s, CWRU_SHAFT_SPEED};
use super::{BearingParams, Inputs, Outputs, Simulation, SimulationError, SimulationSettings};
use crate::model::ModelError;

/// The CWRU sampling rate \[Hz\], the default communication rate.
pub const CWRU_SAMPLE_RATE: f64 = 12_000.0;

/// One checked case: a bearing, settings, and inputs held per communication step.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// Number in MODEL.md section 9 (1..=5).
    pub number: u32,
    /// Short description.
    pub name: &'static str,
    /// Bearing parameters.
    pub params: BearingParams,
    /// Settings (tolerance is overridden by callers that study it).
    pub settings: SimulationSettings,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Inputs at a communication point t \[s\], held until the next one.
    pub inputs: fn(f64) -> Inputs,
}

fn case1_inputs(_t: f64) -> Inputs {
    Inputs::default()
}

fn case3_inputs(_t: f64) -> Inputs {
    Inputs {
        load_x: 600.0,
        load_y: 0.0,
        shaft_speed: rpm_to_rad_per_s(8000.0),
        defect_width: 1.0e-3,
    }
}

fn case4_inputs(_t: f64) -> Inputs {
    Inputs {
        load_x: 1500.0,
        load_y: -400.0,
        shaft_speed: rpm_to_rad_per_s(15_500.0),
        defect_width: 0.0,
    }
}

/// Speed 500 → 3000 rpm linearly over 0.1 s; W from 0.1778 mm to 0.5 mm at t = 0.05 s.
fn case5_inputs(t: f64) -> Inputs {
    let rpm = 500.0 + 2500.0 * (t / 0.1).clamp(0.0, 1.0);
    Inputs {
        load_x: 300.0,
        load_y: 0.0,
        shaft_speed: rpm_to_rad_per_s(rpm),
        defect_width: if t < 0.05 { 0.1778e-3 } else { 0.5e-3 },
    }
}

/// The five cases of MODEL.md section 9.
pub fn cases() -> [Case; 5] {
    let p = BearingParams::default();
    let s = SimulationSettings::default();
    debug_assert_eq!(case1_inputs(0.0).shaft_speed, CWRU_SHAFT_SPEED);
    [
        Case {
            number: 1,
            name: "defaults (CWRU 1797 rpm, 300 N, W = 0.1778 mm), equilibrium start",
            params: p,
            settings: s,
            duration: 0.1,
            inputs: case1_inputs,
        },
        Case {
            number: 2,
            name: "defaults, zero start (ring falls through the clearance)",
            params: p,
            settings: SimulationSettings {
                start_at_equilibrium: false,
                ..s
            },
            duration: 0.1,
            inputs: case1_inputs,
        },
        Case {
            number: 3,
            name: "paper defect angle, W = 1 mm, 8000 rpm, 600 N",
            params: BearingParams {
                paper_defect_angle: true,
                ..p
            },
            settings: s,
            duration: 0.05,
            inputs: case3_inputs,
        },
        Case {
            number: 4,
            name: "healthy, 15,500 rpm, load (1500, -400) N",
            params: p,
            settings: s,
            duration: 0.02,
            inputs: case4_inputs,
        },
        Case {
            number: 5,
            name: "run-up 500 -> 3000 rpm over 0.1 s, W 0.1778 -> 0.5 mm at 0.05 s",
            params: p,
            settings: s,
            duration: 0.1,
            inputs: case5_inputs,
        },
    ]
}

impl Case {
    /// Runs the case at `sample_rate` \[Hz\] with these settings; outputs at t_k = k/rate,
    /// k = 0..=n, inputs set from `self.inputs(t_k)` before each step.
    pub fn run(
        &self,
        settings: SimulationSettings,
        sample_rate: f64,
    ) -> Result<Vec<Outputs>, CaseError> {
        let mut sim = Simulation::new(self.params, (self.inputs)(0.0), settings, 0.0)?;
        let n = (self.duration * sample_rate).round() as usize;
        run_sampled(&mut sim, 1.0 / sample_rate, n, self.inputs)
    }
}

/// Error of a case run.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// Bad parameters or inputs.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Solver failure.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
}

/// Samples `sim` at t_k = t_0 + k·dt, k = 0..=n (time computed, not accumulated), setting the
/// inputs from `inputs(t_k)` before each step. Returns n + 1 outputs.
pub fn run_sampled(
    sim: &mut Simulation,
    dt: f64,
    n: usize,
    inputs: impl Fn(f64) -> Inputs,
) -> Result<Vec<Outputs>, CaseError> {
    let t0 = sim.time();
    let mut out = Vec::with_capacity(n + 1);
    out.push(sim.outputs());
    for k in 0..n {
        let t = t0 + k as f64 * dt;
        sim.set_inputs(inputs(t))?;
        sim.advance_to(t0 + (k + 1) as f64 * dt)?;
        out.push(sim.outputs());
    }
    Ok(out)
}

/// max_k |a_k − b_k| / max_k |b_k| of the x-accelerations of two equal-length runs.
pub fn relative_acceleration_error(run: &[Outputs], reference: &[Outputs]) -> f64 {
    let scale = reference.iter().fold(0.0_f64, |m, o| m.max(o.ax.abs()));
    let worst = run
        .iter()
        .zip(reference)
        .fold(0.0_f64, |m, (a, b)| m.max((a.ax - b.ax).abs()));
    worst / scale
}
