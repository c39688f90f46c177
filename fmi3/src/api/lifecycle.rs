//! Version, instantiation, lifecycle and stepping: fmi3GetVersion to fmi3ExitConfigurationMode,
//! fmi3DoStep, and the functions that refuse in every state.

use std::ptr;

use fmu_core::categories::LOG_STATUS_ERROR;
use fmu_core::instance::check_identity;
use fmu_core::logging::LogSink;
use fmu_core::panic::guard;
use fmu_core::{Fault, Status};

use super::ffi::{api, out, string, strings, with_instance};
use super::Logger;
use crate::instance::{Fmi3, Fmi3Instance, Instance};
use crate::machine::Call;
use crate::model::Fmi3Model;
use crate::types::*;

use super::HostLogger;

/// fmi3GetVersion: "3.0".
pub fn get_version() -> *const std::ffi::c_char {
    guard(|_| VERSION.as_ptr(), || VERSION.as_ptr())
}

/// Logs why an instantiation function returned NULL.
fn refuse_instantiation(
    sink: &HostLogger,
    function: &str,
    name: &str,
    message: &str,
) -> fmi3Instance {
    sink.send(
        name,
        Status::Error,
        LOG_STATUS_ERROR,
        &format!("{function}: {message}"),
    );
    ptr::null_mut()
}

/// fmi3InstantiateCoSimulation: NULL, with the reason logged, for an empty name, a token that is
/// not this FMU's, eventModeUsed (hasEventMode = false) or intermediate variables (none exist).
///
/// # Safety
/// See the module documentation.
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn instantiate_co_simulation<M: Fmi3Model>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    const FUNCTION: &str = "fmi3InstantiateCoSimulation";
    let sink = HostLogger {
        callback: log_message,
        environment: instance_environment,
    };
    // SAFETY: NULL or a NUL-terminated string.
    let name = unsafe { string(instance_name) }.unwrap_or_default();
    // SAFETY: NULL or a NUL-terminated string.
    let token = unsafe { string(instantiation_token) };
    let refuse = |message: String| refuse_instantiation(&sink, FUNCTION, &name, &message);
    guard(
        |message| refuse(format!("internal error (panic): {message}")),
        || {
            if name.trim().is_empty() {
                return refuse("instanceName must be a non-empty string".into());
            }
            let ours = M::info3().instantiation_token;
            if let Err(why) = check_identity::<Fmi3>("instantiationToken", token.as_deref(), ours) {
                return refuse(why);
            }
            if event_mode_used != 0 {
                return refuse(
                    "eventModeUsed = true, but this FMU has no Event Mode (hasEventMode = false)"
                        .into(),
                );
            }
            if n_required_intermediate_variables != 0 {
                return refuse(format!(
                    "nRequiredIntermediateVariables = {n_required_intermediate_variables}, but no variable of this FMU has intermediateUpdate = true"
                ));
            }
            let logger = Logger::new(sink, &name, logging_on != 0);
            let instance =
                Instance::<M>::instantiated(FUNCTION, logger, M::info3().identifier, ours);
            Box::into_raw(instance).cast()
        },
    )
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution: NULL, with the reason.
///
/// # Safety
/// `instance_name` is NULL or a NUL-terminated string.
pub unsafe fn instantiate_other(
    function: &'static str,
    instance_name: fmi3String,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let sink = HostLogger {
        callback: log_message,
        environment: instance_environment,
    };
    // SAFETY: as the caller guarantees.
    let name = unsafe { string(instance_name) }.unwrap_or_default();
    let why = "this FMU implements Co-Simulation only (modelDescription.xml has only a <CoSimulation> element)";
    guard(
        |_| ptr::null_mut(),
        || refuse_instantiation(&sink, function, &name, why),
    )
}

/// fmi3FreeInstance: NULL and foreign pointers are ignored.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_instance<M: Fmi3Model>(c: fmi3Instance) {
    // SAFETY: as the caller guarantees.
    guard(
        |_| (),
        || unsafe { fmu_core::ffi::free_instance::<Fmi3, M>(c, Call::FreeInstance) },
    )
}

api! {
    /// fmi3SetDebugLogging.
    fn set_debug_logging(logging_on: fmi3Boolean, n_categories: usize, categories: *const fmi3String) = SetDebugLogging |i, call| {
        Ok(i.set_debug_logging(call, logging_on != 0, &strings(categories, n_categories, "categories[]")?))
    };
    /// fmi3EnterInitializationMode: the experiment, then Initialization Mode.
    fn enter_initialization_mode(tolerance_defined: fmi3Boolean, tolerance: fmi3Float64, start_time: fmi3Float64, stop_time_defined: fmi3Boolean, stop_time: fmi3Float64) = EnterInitializationMode |i, call| {
        i.host_experiment(call, (tolerance_defined, tolerance), start_time, (stop_time_defined, stop_time))?;
        i.enter_initialization_mode()
    };
    /// fmi3ExitInitializationMode.
    fn exit_initialization_mode() = ExitInitializationMode |i, call| i.exit_initialization_mode(call);
    /// fmi3Terminate.
    fn terminate() = Terminate |i, call| i.terminate(call);
    /// fmi3Reset.
    fn reset() = Reset |i, call| i.reset(call);
    /// fmi3EnterConfigurationMode (Instantiated only: there is no tunable structural parameter).
    fn enter_configuration_mode() = EnterConfigurationMode |i, _call| i.enter_configuration_mode();
    /// fmi3ExitConfigurationMode.
    fn exit_configuration_mode() = ExitConfigurationMode |i, _call| i.exit_configuration_mode();

    /// fmi3DoStep: never an event (eventHandlingNeeded = false) nor an early return; after a step
    /// the model could not complete, fmi3Discard with terminateSimulation = true and the time
    /// reached.
    #[allow(clippy::too_many_arguments)] // the standard's signature
    fn do_step(current_communication_point: fmi3Float64, communication_step_size: fmi3Float64, _no_set_fmu_state_prior_to_current_point: fmi3Boolean, event_handling_needed: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean, early_return: *mut fmi3Boolean, last_successful_time: *mut fmi3Float64) = DoStep |i, call| {
        let event_handling_needed = out(event_handling_needed, "eventHandlingNeeded")?;
        let terminate_simulation = out(terminate_simulation, "terminateSimulation")?;
        let early_return = out(early_return, "earlyReturn")?;
        let last_successful_time = out(last_successful_time, "lastSuccessfulTime")?;
        i.log_call(call, || format!("currentCommunicationPoint={current_communication_point}, communicationStepSize={communication_step_size}"));
        let report = i.step(current_communication_point, communication_step_size)?;
        *event_handling_needed = fmi3False;
        *early_return = fmi3False;
        *terminate_simulation = if report.terminate { fmi3True } else { fmi3False };
        *last_successful_time = report.last_successful_time;
        Ok(report.status)
    };
}

/// A function this FMU does not provide in any state (Event Mode, clocks, Model Exchange,
/// Scheduled Execution): fmi3Error, with the reason logged, through the state machine.
///
/// # Safety
/// See the module documentation.
pub unsafe fn not_available<M: Fmi3Model>(c: fmi3Instance, call: Call) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe { with_instance::<M>(c, call, |_| Ok(Status::Ok)) }
}

/// A function whose capability flag is false: fmi3Error with the flag named.
///
/// # Safety
/// See the module documentation.
pub unsafe fn unsupported<M: Fmi3Model>(
    c: fmi3Instance,
    call: Call,
    reason: &'static str,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe { with_instance::<M>(c, call, |_| Err(Fault::Unsupported(reason))) }
}
