//! fmi2DoStep, the fmi2Get*Status functions and the functions this FMU does not provide.

use std::ffi::c_int;

use fmu_core::categories::LOG_STATUS_DISCARD;
use fmu_core::machine::Function;
use fmu_core::{Fault, FmuModel, Status};

use super::ffi::{api, out};
use crate::instance::Instance;
use crate::machine::Call;
use crate::types::*;

api! {
    /// fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false).
    fn get_directional_derivative() = GetDirectionalDerivative |_i, _call|
        Err(Fault::Unsupported("directional derivatives (providesDirectionalDerivative = false)"));
    /// fmi2SetRealInputDerivatives: not provided (canInterpolateInputs = false; inputs are held).
    fn set_real_input_derivatives() = SetRealInputDerivatives |_i, _call|
        Err(Fault::Unsupported("input derivatives (canInterpolateInputs = false: inputs are held over each step)"));
    /// fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder = 0).
    fn get_real_output_derivatives() = GetRealOutputDerivatives |_i, _call|
        Err(Fault::Unsupported("output derivatives (maxOutputDerivativeOrder = 0)"));
    /// fmi2CancelStep: fmi2DoStep is synchronous, so there is never a step to cancel.
    fn cancel_step() = CancelStep |_i, _call|
        Err(Fault::Unsupported("fmi2CancelStep: fmi2DoStep is synchronous and never returns fmi2Pending"));

    /// fmi2DoStep.
    fn do_step(current_communication_point: fmi2Real, communication_step_size: fmi2Real, _no_set_fmu_state_prior_to_current_point: fmi2Boolean) = DoStep |i, call| {
        i.log_call(call, || format!("currentCommunicationPoint={current_communication_point}, communicationStepSize={communication_step_size}"));
        i.do_step(call, current_communication_point, communication_step_size)
    };

    /// fmi2GetStatus: nothing to report (no asynchronous step), so fmi2Discard.
    fn get_status(s: c_int, value: *mut fmi2Status) = GetStatus |i, call|
        status(i, call, s, out(value, "value")?, None);
    /// fmi2GetRealStatus: fmi2LastSuccessfulTime.
    fn get_real_status(s: c_int, value: *mut fmi2Real) = GetRealStatus |i, call|
        status(i, call, s, out(value, "value")?, (s == fmi2LastSuccessfulTime).then_some(i.core.last_successful_time));
    /// fmi2GetIntegerStatus: no Integer status exists, so fmi2Discard.
    fn get_integer_status(s: c_int, value: *mut fmi2Integer) = GetIntegerStatus |i, call|
        status(i, call, s, out(value, "value")?, None);
    /// fmi2GetBooleanStatus: fmi2Terminated (true after a step the model could not complete).
    fn get_boolean_status(s: c_int, value: *mut fmi2Boolean) = GetBooleanStatus |i, call|
        status(i, call, s, out(value, "value")?, (s == fmi2Terminated).then_some(if i.core.terminated { fmi2True } else { fmi2False }));
    /// fmi2GetStringStatus: no pending step, so fmi2Discard.
    fn get_string_status(s: c_int, value: *mut fmi2String) = GetStringStatus |i, call|
        status(i, call, s, out(value, "value")?, None);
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

/// The status of kind `kind` into `value` when `answer` has one; otherwise fmi2Discard with a
/// logged reason: the status asked for is not available from this function.
fn status<M: FmuModel, T>(
    instance: &Instance<M>,
    call: Call,
    kind: c_int,
    value: &mut T,
    answer: Option<T>,
) -> Result<Status, Fault> {
    if let Some(answer) = answer {
        *value = answer;
        return Ok(Status::Ok);
    }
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
