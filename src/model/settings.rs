//! How a simulation is integrated: the solver, its tolerance and the error norm's scales
//! (MODEL.md section 7).

use serde::{Deserialize, Serialize};

use super::integer_enum::integer_enum;
use super::params::in_range;
use super::ModelError;
use crate::solver::adaptive::AdaptiveSettings;

integer_enum! {
    /// Which integrator advances the simulation (FMI Integer `solver`).
    pub enum SolverKind {
        /// Error-controlled Dormand–Prince 5(4), landing on every defect entry/exit.
        #[default]
        Adaptive = 0,
        /// The paper's Newmark-β (average acceleration) with a fixed step.
        Newmark = 1,
    }
}

/// Which embedded pair the adaptive solver uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum AdaptiveMethod {
    /// Dormand–Prince 5(4), landing on every communication point: about twice the per-regime
    /// method's evaluations on case 1, slightly fewer CPU seconds at 15,500 rpm with W = 2 mm
    /// (docs/PERFORMANCE.md has the counts).
    DormandPrince5,
    /// Dormand–Prince 8(5,3): few steps on smooth stretches, but at 15,500 rpm with W = 2 mm it
    /// rejects about 40 % of its steps and comes near the 1e-3 accuracy limit: the impacts of a
    /// wide defect are too rough for an eighth-order method (docs/PERFORMANCE.md).
    DormandPrince853,
    /// Per regime: Dormand–Prince 8(5,3) between defect passes, where the solution is smooth,
    /// and 5(4) across them, with steps that cross communication points (the state at a point is
    /// interpolated from the step that covers it) and an error norm balanced through the contact
    /// resonance (`regime.rs`); a retry after a rejected step ends at the predicted ball contact
    /// change (`contact_events.rs`). The counts: docs/PERFORMANCE.md.
    PerRegime,
    /// Per regime as [`Self::PerRegime`], with Runge–Kutta–Nyström pairs (RKN8(6) between the
    /// passes, RKN6(4) across them) on the damping-free form of the ring's equation
    /// (`solver/src/nystrom.rs`), the default; the housing model, whose damping is not uniform,
    /// keeps the Dormand–Prince pairs. The counts: docs/PERFORMANCE.md.
    #[default]
    Nystrom,
}

/// How the simulation is integrated. All in one `Copy` struct; defaults in one place.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulationSettings {
    /// Integrator. Default adaptive.
    pub solver: SolverKind,
    /// Embedded pairs of the adaptive integrator (not an FMI variable). Default Nyström per regime.
    pub adaptive_method: AdaptiveMethod,
    /// Relative tolerance of the adaptive solver \[-\]. Default 1e-6.
    pub tolerance: f64,
    /// Fixed step of Newmark-β \[s\]. Default 1e-6.
    pub newmark_step: f64,
    /// Start from the static equilibrium (true) or from x = y = 0 (false, the paper). Default true.
    pub start_at_equilibrium: bool,
    /// Cap on internal steps in one `advance_to`, so that every call does bounded work.
    /// Default 10,000,000.
    pub max_steps_per_advance: u64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            solver: SolverKind::Adaptive,
            adaptive_method: AdaptiveMethod::Nystrom,
            tolerance: 1e-6,
            newmark_step: 1e-6,
            start_at_equilibrium: true,
            max_steps_per_advance: 10_000_000,
        }
    }
}

/// Displacement scale \[m\] of the error norm: the adaptive solver keeps each step's position
/// error below `tolerance` × this. A scale, not |x|: the ring's static offset (tens of µm) carries
/// no information about the vibration, and a tolerance relative to it let the x-acceleration drift
/// by 6e-3 of its peak in case 3 at 1e-6, about a hundred times what this norm gives (measured;
/// docs/MODEL.md section 9 has today's figure).
pub const DISPLACEMENT_SCALE: f64 = 1e-6;
/// Velocity scale \[m/s\] of the error norm: the displacement scale at 1000 rad/s.
pub const VELOCITY_SCALE: f64 = 1e-3;

impl SimulationSettings {
    /// Checks the settings; the error names the field and value.
    pub fn validate(&self) -> Result<(), ModelError> {
        in_range(
            "tolerance",
            self.tolerance,
            1e-14..=1e-1,
            "must be in [1e-14, 0.1]",
        )?;
        in_range(
            "newmark_step",
            self.newmark_step,
            1e-9..=1e-2,
            "must be in [1e-9, 1e-2] s",
        )?;
        if self.max_steps_per_advance == 0 {
            return Err(ModelError::OutOfRange {
                field: "max_steps_per_advance",
                value: 0.0,
                limit: "must be >= 1".into(),
            });
        }
        Ok(())
    }

    pub(super) fn adaptive(&self) -> AdaptiveSettings {
        self.adaptive_with(DISPLACEMENT_SCALE)
    }

    /// The adaptive settings with another displacement scale \[m\] (the per-regime method's).
    pub(super) fn adaptive_with(&self, displacement_scale: f64) -> AdaptiveSettings {
        AdaptiveSettings {
            rtol: 0.0,
            atol_position: self.tolerance * displacement_scale,
            atol_velocity: self.tolerance * VELOCITY_SCALE,
            max_step: f64::INFINITY,
        }
    }
}
