//! The instance with a small fake model: the paths the bearing cannot be driven into on
//! purpose (a step the model cannot complete) and the array sizing by a structural parameter.

use serde::{Deserialize, Serialize};

use fmu_core::{Experiment, FmuModel, ModelFault, StepFailure};

use super::*;
use crate::api::{HostLogger, Logger};
use crate::variable::{Kind, ModelInfo, Variability, Variable};

const SIZE: u32 = 1;
const VALUES: u32 = 2;
const FAIL_AT: u32 = 3;

static VARIABLES: [Variable; 3] = [
    Variable {
        name: "size",
        value_reference: SIZE,
        kind: Kind::UInt64,
        causality: Causality::StructuralParameter,
        variability: Variability::Fixed,
        has_start: true,
        min: Some(0.0),
        max: Some(4.0),
        dimension: None,
    },
    Variable {
        name: "values",
        value_reference: VALUES,
        kind: Kind::Float64,
        causality: Causality::Output,
        variability: Variability::Continuous,
        has_start: false,
        min: None,
        max: None,
        dimension: Some(SIZE),
    },
    Variable {
        name: "fail_at",
        value_reference: FAIL_AT,
        kind: Kind::Float64,
        causality: Causality::Input,
        variability: Variability::Continuous,
        has_start: true,
        min: None,
        max: None,
        dimension: None,
    },
];
static INFO: ModelInfo = ModelInfo {
    identifier: "fake",
    instantiation_token: "{fake}",
    variables: &VARIABLES,
};

/// `size` values k·t; a step past `fail_at` stops there.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Fake {
    size: i32,
    fail_at: f64,
    t: f64,
}

impl FmuModel for Fake {
    type Snapshot = Fake;
    fn info() -> &'static fmu_core::ModelInfo {
        unreachable!("the FMI 2.0 table is not used by the FMI 3.0 glue")
    }
    fn with_start_values() -> Self {
        Fake {
            size: 2,
            fail_at: f64::INFINITY,
            t: 0.0,
        }
    }
    fn set_real(&mut self, _: u32, value: f64) -> Result<(), ModelFault> {
        self.fail_at = value;
        Ok(())
    }
    fn set_integer(&mut self, _: u32, value: i32) -> Result<(), ModelFault> {
        self.size = value;
        Ok(())
    }
    fn set_boolean(&mut self, _: u32, _: bool) -> Result<(), ModelFault> {
        Err(ModelFault::new("no Booleans"))
    }
    fn get_real(&self, _: u32) -> Result<f64, ModelFault> {
        Ok(self.fail_at)
    }
    fn get_integer(&self, _: u32) -> Result<i32, ModelFault> {
        Ok(self.size)
    }
    fn get_boolean(&self, _: u32) -> Result<bool, ModelFault> {
        Err(ModelFault::new("no Booleans"))
    }
    fn calculate_values(&mut self, _: &Experiment) -> Result<(), ModelFault> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self, e: &Experiment) -> Result<(), ModelFault> {
        self.t = e.start_time;
        Ok(())
    }
    fn do_step(&mut self, t_end: f64) -> Result<(), StepFailure> {
        if t_end > self.fail_at {
            self.t = self.fail_at;
            return Err(StepFailure {
                time_reached: self.fail_at,
                message: "fake failure".into(),
            });
        }
        self.t = t_end;
        Ok(())
    }
    fn snapshot(&self) -> Fake {
        self.clone()
    }
    fn from_snapshot(s: Fake) -> Result<Self, ModelFault> {
        Ok(s)
    }
}

impl Fmi3Model for Fake {
    fn info3() -> &'static ModelInfo {
        &INFO
    }
    fn get_float64_array(&self, _: u32, values: &mut [f64]) -> Result<(), ModelFault> {
        for (k, v) in values.iter_mut().enumerate() {
            *v = k as f64 * self.t;
        }
        Ok(())
    }
}

fn new_instance() -> Instance<Fake> {
    let sink = HostLogger {
        callback: None,
        environment: std::ptr::null_mut(),
    };
    Instance::new(Logger::new(sink, "fake", false), INFO.instantiation_token)
}

/// fmi3SetUInt64 of the structural parameter `size`.
fn set_size(i: &mut Instance<Fake>, size: u64) -> Result<Status, Fault> {
    let call = Call::Set("UInt64");
    let values = (&[SIZE][..], &[size][..]);
    i.set_scalars(
        call,
        &VARIABLES,
        values,
        Kind::UInt64,
        check_uint64,
        write_uint64,
    )
}

fn initialized() -> Instance<Fake> {
    let mut i = new_instance();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode(Call::ExitInitializationMode)
        .unwrap();
    i
}

#[test]
fn an_incomplete_step_is_a_discard_that_asks_to_terminate() {
    let mut i = initialized();
    i.set_scalars(
        Call::Set("Float64"),
        &VARIABLES,
        (&[FAIL_AT], &[0.25]),
        Kind::Float64,
        check_float64,
        Fake::set_reals,
    )
    .unwrap();
    let saved = i.core.clone();
    let report = i.step(0.0, 0.5).unwrap();
    assert_eq!(
        report,
        StepReport {
            status: Status::Discard,
            terminate: true,
            last_successful_time: 0.25
        }
    );
    assert_eq!(i.core.time, 0.25);
    assert!(matches!(
        i.step(0.25, 0.1),
        Err(Fault::TerminateRequested { time, .. }) if time == 0.25
    ));
    assert_eq!(i.terminate(Call::Terminate).unwrap(), Status::Ok);
    i.core = saved;
    assert_eq!(i.step(0.0, 0.2).unwrap().status, Status::Ok);
}

#[test]
fn array_sizes_follow_the_structural_parameter() {
    let mut i = new_instance();
    assert!(set_size(&mut i, 3).is_err(), "only in Configuration Mode");
    i.enter_configuration_mode().unwrap();
    assert!(matches!(
        set_size(&mut i, 5),
        Err(Fault::Variable {
            refusal: fmu_core::Refusal::OutOfRange { .. },
            ..
        })
    ));
    set_size(&mut i, 3).unwrap();
    i.exit_configuration_mode().unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode(Call::ExitInitializationMode)
        .unwrap();
    i.step(0.0, 0.5).unwrap();
    let mut values = [f64::NAN; 4];
    assert!(matches!(
        i.get_float64(&[VALUES], &mut values[..2]),
        Err(Fault::ValueCount { needed: 3, .. })
    ));
    i.get_float64(&[VALUES, FAIL_AT], &mut values).unwrap();
    assert_eq!(values, [0.0, 0.5, 1.0, f64::INFINITY]);
}
