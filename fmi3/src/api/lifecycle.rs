//! Version, instantiation, lifecycle and stepping: fmi3GetVersion to fmi3ExitConfigurationMode,
//! fmi3DoStep, and the functions that refuse in every state.

use std::ptr;

use super::{instance_mut, out, slice, string, with_instance};
use fmu_core::categories::{LOG_EVENTS, LOG_STATUS_ERROR};
use fmu_core::panic::guard;
use fmu_core::{Fault, Status};

use crate::instance::{Fmi3Instance, Instance};
use crate::logging::{send, HostLogger, Logger};
use crate::machine::Call;
use crate::model::Fmi3Model;
use crate::types::*;

/// fmi3GetVersion: "3.0".
pub fn get_version() -> *const std::ffi::c_char {
    guard(|_| VERSION.as_ptr(), || VERSION.as_ptr())
}

/// fmi3SetDebugLogging.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_debug_logging<M: Fmi3Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, |instance| {
            let pointers = slice(categories, n_categories, "categories[]")?;
            let mut names = Vec::with_capacity(pointers.len());
            for p in pointers {
                // SAFETY: each entry is NULL or a NUL-terminated string.
                match string(*p) {
                    Some(name) => names.push(name),
                    None => {
                        return Err(Fault::NullArgument {
                            argument: "categories[i]",
                        })
                    }
                }
            }
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            Ok(instance.set_debug_logging(Call::SetDebugLogging, logging_on != 0, &names))
        })
    }
}

/// Logs why an instantiation function returned NULL.
fn refuse_instantiation(
    log_message: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
    function: &str,
    name: &str,
    message: &str,
) -> fmi3Instance {
    send(
        log_message,
        environment,
        fmi3Status::fmi3Error,
        LOG_STATUS_ERROR,
        &format!("[{name}] {function}: {message}"),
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
    // SAFETY: NULL or a NUL-terminated string.
    let name = unsafe { string(instance_name) }.unwrap_or_default();
    let refuse = |message: String| {
        refuse_instantiation(log_message, instance_environment, FUNCTION, &name, &message)
    };
    guard(
        |message| refuse(format!("internal error (panic): {message}")),
        || {
            if name.trim().is_empty() {
                return refuse("instanceName must be a non-empty string".into());
            }
            let ours = M::info3().instantiation_token;
            // SAFETY: NULL or a NUL-terminated string.
            match unsafe { string(instantiation_token) } {
                None => return refuse("instantiationToken must not be NULL".into()),
                Some(t) if t != ours => {
                    return refuse(format!(
                        "instantiationToken {t} is not this FMU's {ours}: modelDescription.xml and the binary come from different builds"
                    ))
                }
                Some(_) => {}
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
            let sink = HostLogger {
                callback: log_message,
                environment: instance_environment,
            };
            let logger = Logger::new(sink, &name, logging_on != 0);
            let instance = Box::new(Instance::<M>::new(logger));
            instance.logger.log(
                Status::Ok,
                LOG_EVENTS,
                &format!(
                    "{FUNCTION}: instance {name:?} of {} (instantiationToken {ours})",
                    M::info3().identifier
                ),
            );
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
    // SAFETY: as the caller guarantees.
    let name = unsafe { string(instance_name) }.unwrap_or_default();
    guard(
        |_| ptr::null_mut(),
        || {
            refuse_instantiation(
                log_message,
                instance_environment,
                function,
                &name,
                "this FMU implements Co-Simulation only (modelDescription.xml has only a <CoSimulation> element)",
            )
        },
    )
}

/// fmi3FreeInstance: NULL and foreign pointers are ignored.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_instance<M: Fmi3Model>(c: fmi3Instance) {
    guard(
        |_| (),
        || {
            // SAFETY: as the caller guarantees.
            if let Some(instance) = unsafe { instance_mut::<M>(c) } {
                let freed = "fmi3FreeInstance: instance freed";
                instance.logger.log(Status::Ok, LOG_EVENTS, freed);
                instance.clear_magic();
                // SAFETY: allocated by Box::into_raw in instantiate_co_simulation; the host gives
                // up the pointer.
                drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
            }
        },
    )
}

/// fmi3EnterInitializationMode.
///
/// # Safety
/// See the module documentation.
pub unsafe fn enter_initialization_mode<M: Fmi3Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::EnterInitializationMode, |instance| {
            instance.log_call(Call::EnterInitializationMode, || {
                format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}")
            });
            instance.enter_initialization(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            )
        })
    }
}

/// A function whose only argument is the instance: `body` of the instance `i` and the call.
macro_rules! lifecycle {
    ($(#[$doc:meta])* $name:ident, $call:ident, |$i:ident, $c:ident| $body:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: Fmi3Model>(c: fmi3Instance) -> fmi3Status {
            let $c = Call::$call;
            // SAFETY: as the caller guarantees.
            unsafe { with_instance::<M>(c, $c, |$i| $body) }
        }
    };
}

lifecycle!(/// fmi3ExitInitializationMode.
    exit_initialization_mode, ExitInitializationMode, |i, call| i.exit_initialization_mode(call));
lifecycle!(/// fmi3Terminate.
    terminate, Terminate, |i, call| i.terminate(call));
lifecycle!(/// fmi3Reset.
    reset, Reset, |i, call| i.reset(call));
lifecycle!(/// fmi3EnterConfigurationMode (Instantiated only: there is no tunable structural parameter).
    enter_configuration_mode, EnterConfigurationMode, |i, _call| i.enter_configuration_mode());
lifecycle!(/// fmi3ExitConfigurationMode.
    exit_configuration_mode, ExitConfigurationMode, |i, _call| i.exit_configuration_mode());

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

// ---------------------------------------------------------------------------------------------
// Stepping

/// fmi3DoStep: never an event (eventHandlingNeeded = false) nor an early return; after a step the
/// model could not complete, fmi3Discard with terminateSimulation = true and the time reached.
///
/// # Safety
/// See the module documentation.
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn do_step<M: Fmi3Model>(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::DoStep, |instance| {
            let event_handling_needed = out(event_handling_needed, "eventHandlingNeeded")?;
            let terminate_simulation = out(terminate_simulation, "terminateSimulation")?;
            let early_return = out(early_return, "earlyReturn")?;
            let last_successful_time = out(last_successful_time, "lastSuccessfulTime")?;
            instance.log_call(Call::DoStep, || {
                format!("currentCommunicationPoint={current_communication_point}, communicationStepSize={communication_step_size}")
            });
            let report = instance.step(current_communication_point, communication_step_size)?;
            *event_handling_needed = fmi3False;
            *early_return = fmi3False;
            *terminate_simulation = if report.terminate {
                fmi3True
            } else {
                fmi3False
            };
            *last_successful_time = report.last_successful_time;
            Ok(report.status)
        })
    }
}
