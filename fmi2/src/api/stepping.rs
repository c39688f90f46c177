//! fmi2DoStep, the fmi2Get*Status functions and the functions this FMU does not provide.

use std::ffi::c_int;

use fmu_core::categories::LOG_STATUS_DISCARD;
use fmu_core::machine::Function;
use fmu_core::{Fault, FmuModel, Status};

use super::pointers::*;
use super::with_instance;
use crate::instance::Instance;
use crate::machine::Call;
use crate::types::*;

/// fmi2Error with the reason, in any state the function may be called in.
///
/// # Safety
/// As [`with_instance`].
unsafe fn unsupported<M: FmuModel>(c: fmi2Component, call: Call, what: &'static str) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe { with_instance::<M>(c, call, |_| Err(Fault::Unsupported(what))) }
}

/// fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_directional_derivative<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        unsupported::<M>(
            c,
            Call::GetDirectionalDerivative,
            "directional derivatives (providesDirectionalDerivative = false)",
        )
    }
}

/// fmi2SetRealInputDerivatives: not provided (canInterpolateInputs = false; inputs are held).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_real_input_derivatives<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        unsupported::<M>(
            c,
            Call::SetRealInputDerivatives,
            "input derivatives (canInterpolateInputs = false: inputs are held over each step)",
        )
    }
}

/// fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_output_derivatives<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        unsupported::<M>(
            c,
            Call::GetRealOutputDerivatives,
            "output derivatives (maxOutputDerivativeOrder = 0)",
        )
    }
}

/// fmi2CancelStep: fmi2DoStep is synchronous, so there is never a step to cancel.
///
/// # Safety
/// See the module documentation.
pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        unsupported::<M>(
            c,
            Call::CancelStep,
            "fmi2CancelStep: fmi2DoStep is synchronous and never returns fmi2Pending",
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Stepping and its status

/// fmi2DoStep.
///
/// # Safety
/// See the module documentation.
pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::DoStep, |instance| {
            instance.log_call(Call::DoStep, || {
                format!("currentCommunicationPoint={current_communication_point}, communicationStepSize={communication_step_size}")
            });
            instance.do_step(
                Call::DoStep,
                current_communication_point,
                communication_step_size,
            )
        })
    }
}

fn status_kind_name(kind: c_int) -> Result<&'static str, Fault> {
    [
        (fmi2DoStepStatus, "fmi2DoStepStatus"),
        (fmi2PendingStatus, "fmi2PendingStatus"),
        (fmi2LastSuccessfulTime, "fmi2LastSuccessfulTime"),
        (fmi2Terminated, "fmi2Terminated"),
    ]
    .into_iter()
    .find(|(k, _)| *k == kind)
    .map(|(_, name)| name)
    .ok_or_else(|| Fault::invalid("s", kind, "is not an fmi2StatusKind (0..=3)"))
}

/// fmi2Discard with a logged reason: the status asked for is not available from this function.
fn not_available<M: FmuModel>(
    instance: &Instance<M>,
    call: Call,
    kind: c_int,
) -> Result<Status, Fault> {
    let name = status_kind_name(kind)?;
    instance.logger.log(
        Status::Discard,
        LOG_STATUS_DISCARD,
        &format!(
            "{}: {name} is not available here (this FMU never returns fmi2Pending; it answers fmi2LastSuccessfulTime through fmi2GetRealStatus and fmi2Terminated through fmi2GetBooleanStatus)",
            call.name()
        ),
    );
    Ok(Status::Discard)
}

/// The status of kind `s` that `answer` gives; `None`: not available from this function.
///
/// # Safety
/// As [`with_instance`]; `value` is NULL or points to a writable `T`.
unsafe fn status<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    s: c_int,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, c_int) -> Option<T>,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, call, |instance| {
            let value = out(value, "value")?;
            match answer(instance, s) {
                Some(answer) => {
                    *value = answer;
                    Ok(Status::Ok)
                }
                None => not_available(instance, call, s),
            }
        })
    }
}

/// fmi2GetStatus: nothing to report (no asynchronous step), so fmi2Discard.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe { status::<M, _>(c, Call::GetStatus, s, value, |_, _| None) }
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        status::<M, _>(c, Call::GetRealStatus, s, value, |instance, s| {
            (s == fmi2LastSuccessfulTime).then_some(instance.core.last_successful_time)
        })
    }
}

/// fmi2GetIntegerStatus: no Integer status exists, so fmi2Discard.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe { status::<M, _>(c, Call::GetIntegerStatus, s, value, |_, _| None) }
}

/// fmi2GetBooleanStatus: fmi2Terminated (true after a step the model could not complete).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        status::<M, _>(c, Call::GetBooleanStatus, s, value, |instance, s| {
            let terminated = if instance.core.terminated {
                fmi2True
            } else {
                fmi2False
            };
            (s == fmi2Terminated).then_some(terminated)
        })
    }
}

/// fmi2GetStringStatus: no pending step, so fmi2Discard.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe { status::<M, _>(c, Call::GetStringStatus, s, value, |_, _| None) }
}
