//! The physics without FMI (`bearing::model`), one test binary: `cargo test --test model`.
//! One module per subject; a new physics test goes into the module of its subject, or into a new
//! module declared here. What several modules use is below.

mod accuracy;
mod realism;
mod simulation;

use bearing::model::{BearingParams, Inputs, Simulation, SimulationSettings, SolverKind};

/// A simulation from t = 0 of a case the model must accept.
fn start(params: BearingParams, inputs: Inputs, settings: SimulationSettings) -> Simulation {
    Simulation::new(params, inputs, settings, 0.0).expect("a valid case")
}

/// The default bearing, inputs and settings from t = 0.
fn start_default() -> Simulation {
    start(
        BearingParams::default(),
        Inputs::default(),
        SimulationSettings::default(),
    )
}

/// `settings` once with each solver.
fn with_each_solver(settings: SimulationSettings) -> [SimulationSettings; 2] {
    [SolverKind::Adaptive, SolverKind::Newmark]
        .map(|solver| SimulationSettings { solver, ..settings })
}
