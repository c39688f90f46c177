//! What a model provides to the glue ("one glue, two models"): its generated interface, start
//! values, get/set by value reference, initialization, one communication step, and a plain-data
//! snapshot. The glue owns everything else: the FMI lifecycle and state machine, argument and
//! range checks, time keeping, logging, FMU states and their byte format, and the panic guard.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::types::fmi2ValueReference;
use super::variable::ModelInfo;

/// A model-specific refusal: what was wrong, naming the variable and the value.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelFault(pub String);

impl ModelFault {
    /// A fault with this message.
    pub fn new(message: impl std::fmt::Display) -> ModelFault {
        ModelFault(message.to_string())
    }
}

impl std::fmt::Display for ModelFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// A communication step the model could not complete.
#[derive(Clone, Debug, PartialEq)]
pub struct StepFailure {
    /// The time \[s\] up to which the model did integrate; it stays consistent there.
    pub time_reached: f64,
    /// Why, naming the time and the cause.
    pub message: String,
}

/// The experiment of fmi2SetupExperiment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Start time t0 \[s\].
    pub start_time: f64,
    /// Relative tolerance for the model's integrator, if the host defined one.
    pub tolerance: Option<f64>,
    /// Stop time \[s\], if the host defined one; a step past it is refused.
    pub stop_time: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            start_time: 0.0,
            tolerance: None,
            stop_time: None,
        }
    }
}

/// A model behind the FMI 2.0 Co-Simulation glue.
///
/// The glue has already checked, before any `set_*` is called, that the value reference exists
/// with this type, that the variable may be set in the current state, and that a Real is finite
/// and every value inside the variable's min/max. A `set_*` that returns `Err` must leave the model
/// unchanged. Values of calculated variables are read only after [`FmuModel::calculate_values`].
pub trait FmuModel: Clone + Send + 'static {
    /// Plain data from which [`FmuModel::from_snapshot`] rebuilds a model that continues
    /// bit-identically; the body of serialized FMU states.
    type Snapshot: Serialize + DeserializeOwned;

    /// The interface generated from modelDescription/variables.toml.
    fn info() -> &'static ModelInfo;

    /// A model holding the start values of modelDescription.xml (fmi2Instantiate, fmi2Reset).
    fn with_start_values() -> Self;

    /// Sets a Real variable (see the trait's contract).
    fn set_real(&mut self, vr: fmi2ValueReference, value: f64) -> Result<(), ModelFault>;
    /// Sets several Real variables, all or nothing (fmi2SetReal with n > 1, e.g. every input at
    /// every step). The default applies them to a copy of the model; a model can do better.
    fn set_reals(&mut self, vrs: &[fmi2ValueReference], values: &[f64]) -> Result<(), ModelFault> {
        if let ([vr], [x]) = (vrs, values) {
            return self.set_real(*vr, *x);
        }
        let mut trial = self.clone();
        for (vr, x) in vrs.iter().zip(values) {
            trial.set_real(*vr, *x)?;
        }
        *self = trial;
        Ok(())
    }
    /// Sets an Integer variable.
    fn set_integer(&mut self, vr: fmi2ValueReference, value: i32) -> Result<(), ModelFault>;
    /// Sets a Boolean variable.
    fn set_boolean(&mut self, vr: fmi2ValueReference, value: bool) -> Result<(), ModelFault>;

    /// Reads a Real variable.
    fn get_real(&self, vr: fmi2ValueReference) -> Result<f64, ModelFault>;
    /// Reads an Integer variable.
    fn get_integer(&self, vr: fmi2ValueReference) -> Result<i32, ModelFault>;
    /// Reads a Boolean variable.
    fn get_boolean(&self, vr: fmi2ValueReference) -> Result<bool, ModelFault>;

    /// Brings calculated values (outputs, calculated parameters) up to date after sets; in
    /// initialization mode they are those of the start state the current values give.
    fn calculate_values(&mut self, experiment: &Experiment) -> Result<(), ModelFault>;

    /// fmi2ExitInitializationMode: validates everything set and builds the state at
    /// `experiment.start_time`. On `Err` the model is unchanged.
    fn exit_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelFault>;

    /// Integrates from the current time exactly to `t_end` \[s\] with the inputs held.
    fn do_step(&mut self, t_end: f64) -> Result<(), StepFailure>;

    /// The plain-data form of the whole model.
    fn snapshot(&self) -> Self::Snapshot;

    /// Rebuilds a model from a snapshot, validating it.
    fn from_snapshot(snapshot: Self::Snapshot) -> Result<Self, ModelFault>;
}
