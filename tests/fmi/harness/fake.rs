//! The fake model every glue test runs against: y' = gain · rate · u, integrated exactly. It
//! misbehaves on command: a panic in any of its methods, in `Clone` or in `Drop` ([`arm`]), a
//! failing step, a value it refuses itself, an initialization it refuses. [`Other`] is the same
//! model under another GUID: states of one must be refused by the other.

use std::cell::Cell;

use fmi2::variable::DefaultExperiment;
use fmi2::{
    Causality, Experiment, FmuModel, Kind, ModelFault, ModelInfo, Start, StepFailure, Variability,
    Variable,
};
use serde::{Deserialize, Serialize};

/// Writes the fake model's value references ([`fake_vr`]) and its [`FAKE_VARIABLES`] from one
/// table, as the generator does for a real FMU from its variables.toml.
macro_rules! fake_variables {
    ($($vr:literal $constant:ident $name:literal: $kind:ident $causality:ident $variability:ident
        $start:expr, $min:expr, $max:expr;)*) => {
        /// The fake model's value references.
        pub mod fake_vr {
            $(pub const $constant: u32 = $vr;)*
        }

        pub static FAKE_VARIABLES: [Variable; [$($vr),*].len()] = [$(Variable {
            name: $name,
            value_reference: $vr,
            kind: Kind::$kind,
            causality: Causality::$causality,
            variability: Variability::$variability,
            start: $start,
            min: $min,
            max: $max,
            unit: None,
            description: "fake",
        }),*];
    };
}

// value reference, constant, name: kind, causality, variability, start, min, max
fake_variables! {
    1 GAIN "gain": Real Parameter Fixed Start::Real(2.0), Some(0.0), Some(10.0);
    2 RATE "rate": Real Parameter Tunable Start::Real(1.0), None, None;
    3 COUNT "count": Integer Parameter Fixed Start::Integer(3), Some(1.0), Some(5.0);
    4 ENABLED "enabled": Boolean Parameter Fixed Start::Boolean(true), None, None;
    5 U "u": Real Input Continuous Start::Real(0.0), None, None;
    6 Y "y": Real Output Continuous Start::None, None, None;
    7 TWICE_GAIN "twice_gain": Real CalculatedParameter Fixed Start::None, None, None;
    8 STEPS "steps": Integer Output Discrete Start::None, None, None;
    9 HEALTHY "ok": Boolean Output Discrete Start::None, None, None;
}

const EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: 1.0,
    tolerance: 1e-6,
    step_size: 0.01,
};

pub static FAKE_INFO: ModelInfo = ModelInfo {
    identifier: "fake",
    guid: "{fake-0000-guid}",
    variables: &FAKE_VARIABLES,
    default_experiment: EXPERIMENT,
};

pub static OTHER_INFO: ModelInfo = ModelInfo {
    identifier: "other",
    guid: "{other-1111-guid}",
    variables: &FAKE_VARIABLES,
    default_experiment: EXPERIMENT,
};

/// u at or above this makes a step stop half-way (fmi2Discard).
pub const U_STEP_FAILS: f64 = 1000.0;
/// u above this is refused by the model itself (after the glue's checks).
pub const U_MODEL_LIMIT: f64 = 5000.0;

thread_local! {
    /// The method that panics next, on this thread (tests run in parallel threads).
    static PANIC_IN: Cell<&'static str> = const { Cell::new("") };
}

/// Makes the next call of `method` ("do_step", "clone", "drop", ...) on this thread panic with
/// "the model panicked in {method}"; "do_step, not a string" panics with a `u32` payload. `arm("")`
/// disarms.
pub fn arm(method: &'static str) {
    PANIC_IN.with(|p| p.set(method));
}

/// Whether `method` is armed; disarms it.
fn armed(method: &'static str) -> bool {
    let hit = PANIC_IN.with(|p| p.get()) == method && !std::thread::panicking();
    if hit {
        arm("");
    }
    hit
}

fn trip(method: &'static str) {
    if armed(method) {
        panic!("the model panicked in {method}");
    }
}

/// The model's one settable variable of a type: `*field = value` if `vr` is `its_vr`.
fn set_only<T>(field: &mut T, its_vr: u32, vr: u32, value: T) -> Result<(), ModelFault> {
    if vr != its_vr {
        return Err(ModelFault::new("not settable"));
    }
    *field = value;
    Ok(())
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Fake<const OTHER: bool = false> {
    pub gain: f64,
    pub rate: f64,
    pub count: i32,
    pub enabled: bool,
    pub u: f64,
    pub y: f64,
    pub time: f64,
    pub steps: i32,
    pub tolerance: Option<f64>,
    twice_gain: f64,
}

/// The fake model under another GUID.
pub type Other = Fake<true>;

impl<const OTHER: bool> Fake<OTHER> {
    /// The current value of `vr`, typed (`Start::None` for no such variable).
    fn value(&self, vr: u32) -> Start {
        match vr {
            fake_vr::GAIN => Start::Real(self.gain),
            fake_vr::RATE => Start::Real(self.rate),
            fake_vr::U => Start::Real(self.u),
            fake_vr::Y => Start::Real(self.y),
            fake_vr::TWICE_GAIN => Start::Real(self.twice_gain),
            fake_vr::COUNT => Start::Integer(self.count),
            fake_vr::STEPS => Start::Integer(self.steps),
            fake_vr::ENABLED => Start::Boolean(self.enabled),
            fake_vr::HEALTHY => Start::Boolean(self.steps < 1000),
            _ => Start::None,
        }
    }
}

impl<const OTHER: bool> Clone for Fake<OTHER> {
    fn clone(&self) -> Self {
        trip("clone");
        Fake { ..*self }
    }
}

impl<const OTHER: bool> Drop for Fake<OTHER> {
    fn drop(&mut self) {
        trip("drop");
    }
}

impl<const OTHER: bool> FmuModel for Fake<OTHER> {
    type Snapshot = Self;

    fn info() -> &'static ModelInfo {
        if OTHER {
            &OTHER_INFO
        } else {
            &FAKE_INFO
        }
    }

    fn with_start_values() -> Self {
        trip("with_start_values");
        Fake {
            gain: 2.0,
            rate: 1.0,
            count: 3,
            enabled: true,
            u: 0.0,
            y: 0.0,
            time: 0.0,
            steps: 0,
            tolerance: None,
            twice_gain: 0.0,
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelFault> {
        trip("set_real");
        match vr {
            fake_vr::GAIN => self.gain = value,
            fake_vr::RATE => self.rate = value,
            fake_vr::U if value > U_MODEL_LIMIT => {
                return Err(ModelFault::new(format!(
                    "u = {value} exceeds the fake model's limit {U_MODEL_LIMIT}"
                )))
            }
            fake_vr::U => self.u = value,
            _ => return Err(ModelFault::new("not settable")),
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelFault> {
        trip("set_integer");
        set_only(&mut self.count, fake_vr::COUNT, vr, value)
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelFault> {
        trip("set_boolean");
        set_only(&mut self.enabled, fake_vr::ENABLED, vr, value)
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelFault> {
        trip("get_real");
        match self.value(vr) {
            Start::Real(x) => Ok(x),
            _ => Err(ModelFault::new("no such Real")),
        }
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelFault> {
        trip("get_integer");
        match self.value(vr) {
            Start::Integer(i) => Ok(i),
            _ => Err(ModelFault::new("no such Integer")),
        }
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelFault> {
        trip("get_boolean");
        match self.value(vr) {
            Start::Boolean(b) => Ok(b),
            _ => Err(ModelFault::new("no such Boolean")),
        }
    }

    fn calculate_values(&mut self, _experiment: &Experiment) -> Result<(), ModelFault> {
        trip("calculate_values");
        self.twice_gain = 2.0 * self.gain;
        Ok(())
    }

    fn exit_initialization_mode(&mut self, experiment: &Experiment) -> Result<(), ModelFault> {
        trip("exit_initialization_mode");
        if self.count == 5 && !self.enabled {
            return Err(ModelFault::new("count = 5 requires enabled = true"));
        }
        self.time = experiment.start_time;
        self.tolerance = experiment.tolerance;
        Ok(())
    }

    fn do_step(&mut self, t_end: f64) -> Result<(), StepFailure> {
        trip("do_step");
        if armed("do_step, not a string") {
            std::panic::panic_any(42_u32);
        }
        if self.u >= U_STEP_FAILS {
            let half = 0.5 * (self.time + t_end);
            self.y += self.gain * self.rate * self.u * (half - self.time);
            self.time = half;
            return Err(StepFailure {
                time_reached: half,
                message: format!("fake solver gave up at t = {half} (u = {})", self.u),
            });
        }
        self.y += self.gain * self.rate * self.u * (t_end - self.time);
        self.time = t_end;
        self.steps += 1;
        Ok(())
    }

    fn snapshot(&self) -> Self {
        trip("snapshot");
        Fake { ..*self }
    }

    fn from_snapshot(s: Self) -> Result<Self, ModelFault> {
        trip("from_snapshot");
        if !s.y.is_finite() {
            return Err(ModelFault::new("y is not finite"));
        }
        Ok(s)
    }
}
