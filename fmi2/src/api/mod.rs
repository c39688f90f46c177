//! The 34 FMI 2.0 Co-Simulation functions, generic over the model. [`crate::export_fmu!`] wraps
//! each in a `#[no_mangle] extern "C"` function of the standard's name; tests call these directly
//! with a fake model.
//!
//! Every function body runs inside the panic guard ([`fmu_core::ffi::with_instance`]); pointers are checked
//! before use (NULL with a count of 0 is an empty array, NULL with a count > 0 is fmi2Error);
//! then the state machine; then the shared [`Instance`] method. A refused call is logged as
//! "function: what was wrong" and puts the instance into the error state.
//!
//! Files: this one (instances, lifecycle, values), `ffi` (host pointers into references, the
//! host's logger, the guard around every call and the table macro that writes each function),
//! `states` (FMU states), `stepping` (fmi2DoStep, the status functions, and what this FMU
//! does not provide).
//!
//! # Safety
//!
//! The host must pass what the FMI 2.0 standard says: an fmi2Component from fmi2Instantiate that
//! was not freed, arrays of at least the given length, NUL-terminated strings. What can be checked
//! is checked (NULL, alignment, the instance and state tags); a dangling pointer cannot be.

use std::ffi::{c_char, c_int};
use std::ptr;

use fmu_core::categories::LOG_STATUS_ERROR;
use fmu_core::instance::check_identity;
use fmu_core::logging::LogSink;
pub use fmu_core::panic::{guard, panic_message};
use fmu_core::{Fault, FmuModel, Kind, ModelFault, Status, TableRow};

use crate::instance::Instance;
use crate::machine::Call;
use crate::types::*;
use crate::variable::Variable;

pub(crate) mod ffi;
mod states;
mod stepping;

pub use ffi::HostLogger;
use ffi::{api, slice, slice_mut, string, strings};
pub use states::*;
pub use stepping::*;

/// An instance's logger: the shared debug-category filter over the host's callback.
pub type Logger = fmu_core::logging::Logger<HostLogger>;

/// fmi2GetTypesPlatform: "default" (static; guarded like every other export all the same).
pub fn get_types_platform() -> *const c_char {
    guard(|_| TYPES_PLATFORM.as_ptr(), || TYPES_PLATFORM.as_ptr())
}

/// fmi2GetVersion: "2.0".
pub fn get_version() -> *const c_char {
    guard(|_| VERSION.as_ptr(), || VERSION.as_ptr())
}

/// fmi2Instantiate: NULL (with a logged reason, when there is a logger) for a missing callback
/// struct, an empty name, Model Exchange, or a GUID that is not this FMU's.
///
/// # Safety
/// See the module documentation.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    _fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    const FUNCTION: &str = "fmi2Instantiate";
    if functions.is_null() {
        return ptr::null_mut();
    }
    // SAFETY: non-NULL; the host's struct of fmi2CallbackFunctions layout; copied, not kept.
    let callbacks = unsafe { ptr::read_unaligned(functions) };
    let sink = HostLogger {
        callback: callbacks.logger,
        environment: callbacks.componentEnvironment,
    };
    // SAFETY: NULL or a NUL-terminated string.
    let name = unsafe { string(instance_name) }.unwrap_or_default();
    // SAFETY: NULL or a NUL-terminated string.
    let guid = unsafe { string(fmu_guid) };
    let refuse = |sink: &HostLogger, message: String| {
        let message = format!("{FUNCTION}: {message}");
        sink.send(&name, Status::Error, LOG_STATUS_ERROR, &message);
        ptr::null_mut()
    };
    guard(
        |message| refuse(&sink, format!("internal error (panic): {message}")),
        || {
            if name.is_empty() {
                return refuse(&sink, "instanceName must be a non-empty string".into());
            }
            if fmu_type != fmi2CoSimulation {
                return refuse(&sink, format!(
                    "fmuType = {fmu_type}: this FMU implements Co-Simulation (fmi2CoSimulation = 1) only"
                ));
            }
            let ours = M::info().guid;
            if let Err(why) =
                check_identity::<crate::instance::Fmi2>("fmuGUID", guid.as_deref(), ours)
            {
                return refuse(&sink, why);
            }
            let logger = Logger::new(sink, &name, logging_on != 0);
            let instance =
                Instance::<M>::instantiated(FUNCTION, logger, M::info().identifier, ours);
            Box::into_raw(instance).cast()
        },
    )
}

/// fmi2FreeInstance: NULL and foreign pointers are ignored.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    // SAFETY: as the caller guarantees.
    guard(
        |_| (),
        || unsafe {
            fmu_core::ffi::free_instance::<crate::instance::Fmi2, M>(c, Call::FreeInstance)
        },
    )
}

api! {
    /// fmi2SetDebugLogging.
    fn set_debug_logging(logging_on: fmi2Boolean, n_categories: usize, categories: *const fmi2String) = SetDebugLogging |i, call| {
        Ok(i.set_debug_logging(call, logging_on != 0, &strings(categories, n_categories, "categories")?))
    };
    /// fmi2SetupExperiment.
    fn setup_experiment(tolerance_defined: fmi2Boolean, tolerance: fmi2Real, start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real) = SetupExperiment |i, call|
        i.host_experiment(call, (tolerance_defined, tolerance), start_time, (stop_time_defined, stop_time));
    /// fmi2EnterInitializationMode.
    fn enter_initialization_mode() = EnterInitializationMode |i, _call| i.enter_initialization_mode();
    /// fmi2ExitInitializationMode.
    fn exit_initialization_mode() = ExitInitializationMode |i, call| i.exit_initialization_mode(call);
    /// fmi2Terminate.
    fn terminate() = Terminate |i, call| i.terminate(call);
    /// fmi2Reset.
    fn reset() = Reset |i, call| i.reset(call);

    /// fmi2GetReal.
    fn get_real(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) = GetReal |i, _call|
        i.get_scalars(M::info().variables, slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?, Kind::Real, M::get_real);
    /// fmi2GetInteger.
    fn get_integer(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) = GetInteger |i, _call|
        i.get_scalars(M::info().variables, slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?, Kind::Integer, M::get_integer);
    /// fmi2GetBoolean (fmi2True = 1, fmi2False = 0).
    fn get_boolean(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) = GetBoolean |i, _call|
        i.get_scalars(M::info().variables, slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?, Kind::Boolean, |m, vr| m.get_boolean(vr).map(i32::from));
    /// fmi2SetReal: finite, inside min/max, settable in this state; all or nothing.
    fn set_real(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) = SetReal |i, call|
        i.set_scalars(call, M::info().variables, (slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?), Kind::Real, check_real, M::set_reals);
    /// fmi2SetInteger: inside min/max, settable in this state; all or nothing.
    fn set_integer(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) = SetInteger |i, call|
        i.set_scalars(call, M::info().variables, (slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?), Kind::Integer, |v, x| v.check_range(f64::from(x)), M::set_integers);
    /// fmi2SetBoolean (any non-zero value is true, as in C); all or nothing.
    fn set_boolean(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) = SetBoolean |i, call|
        i.set_scalars(call, M::info().variables, (slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?), Kind::Boolean, |_, _| Ok(()), set_booleans);
    /// fmi2GetString: this FMU has no String variables, so every reference is refused.
    fn get_string(vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) = GetString |_i, _call| {
        let vrs = slice(vr, nvr, "vr[]")?;
        slice_mut(value, nvr, "value[]")?;
        no_string_variables::<M>(vrs)
    };
    /// fmi2SetString: as [`get_string`].
    fn set_string(vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) = SetString |_i, _call| {
        let vrs = slice(vr, nvr, "vr[]")?;
        slice(value, nvr, "value[]")?;
        no_string_variables::<M>(vrs)
    };
}

/// fmi2SetReal's check of each value: finite and inside min/max.
#[inline]
fn check_real(v: &'static Variable, x: f64) -> Result<(), Fault> {
    #[cfg(feature = "panic-test")]
    if x == crate::PANIC_TEST_VALUE {
        panic!(
            "panic-test: {} = {x} provoked a panic inside fmi2SetReal",
            v.name
        );
    }
    v.check_float(x)
}

/// fmi2SetBoolean's values as the model's Booleans.
fn set_booleans<M: FmuModel>(
    model: &mut M,
    vrs: &[fmi2ValueReference],
    values: &[fmi2Boolean],
) -> Result<(), ModelFault> {
    let booleans: Vec<bool> = values.iter().map(|x| *x != 0).collect();
    model.set_booleans(vrs, &booleans)
}

/// OK for no value references; otherwise the fault for the first (unknown, or not a String).
fn no_string_variables<M: FmuModel>(vrs: &[fmi2ValueReference]) -> Result<Status, Fault> {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(v) => Err(M::info()
            .lookup(*v, Kind::String)
            .err()
            .unwrap_or(Fault::Unsupported("String variables"))),
    }
}
