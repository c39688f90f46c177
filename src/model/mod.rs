//! The bearing physics of MODEL.md: parameters, Hertz stiffness, kinematics, defect excitation,
//! equations of motion, the static equilibrium and a time-stepping [`Simulation`]. No FFI here.

pub mod cases;
mod contact_events;
pub mod defect;
pub mod dynamics;
pub mod equilibrium;
pub mod housing;
mod integer_enum;
mod integration;
pub mod kinematics;
pub mod params;
mod regime;
mod settings;
pub mod simulation;
pub mod slip;
pub mod step_system;
pub mod stiffness;

pub use crate::solver::SolverStats;
pub use kinematics::{characteristic_frequencies, CharacteristicFrequencies};
pub use params::{
    rad_per_s_to_rpm, rpm_to_rad_per_s, BearingParams, DefectLocation, HousingParams, Inputs,
};
pub use simulation::{
    AdaptiveMethod, Outputs, Simulation, SimulationError, SimulationSettings, Snapshot, SolverKind,
};
pub use stiffness::contact_stiffness;

use thiserror::Error;

/// A parameter or input that is not physical; names the field and the value given.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A value that is NaN or infinite.
    #[error("{field} = {value} is not a finite number")]
    NotFinite { field: &'static str, value: f64 },
    /// A value outside the range the physics allows.
    #[error("{field} = {value} is out of range: {limit}")]
    OutOfRange {
        field: &'static str,
        value: f64,
        limit: String,
    },
    /// The static equilibrium could not be found.
    #[error("static equilibrium not found for load ({load_x}, {load_y}) N: {reason}")]
    Equilibrium {
        load_x: f64,
        load_y: f64,
        reason: String,
    },
}

impl ModelError {
    /// The name of the offending field (MODEL.md / FMI name).
    pub fn field(&self) -> &'static str {
        match self {
            ModelError::NotFinite { field, .. } | ModelError::OutOfRange { field, .. } => field,
            ModelError::Equilibrium { .. } => "start_at_equilibrium",
        }
    }
}
