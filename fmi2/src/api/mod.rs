//! The 34 FMI 2.0 Co-Simulation functions, generic over the model. [`crate::export_fmu!`] wraps
//! each in a `#[no_mangle] extern "C"` function of the standard's name; tests call these directly
//! with a fake model.
//!
//! Every function body runs inside the panic guard ([`guard`], [`with_instance`]); pointers are
//! checked before use (NULL with a count of 0 is an empty array, NULL with a count > 0 is
//! fmi2Error); then the state machine; then the safe [`Instance`] method. A refused call is
//! logged as "function: what was wrong" and puts the instance into the error state.
//!
//! Files: this one (the guard around every call, instances, lifecycle, values), [`pointers`]
//! (host pointers checked into references), [`states`] (FMU states), [`stepping`] (fmi2DoStep,
//! the status functions, and what this FMU does not provide).
//!
//! # Safety
//!
//! The host must pass what the FMI 2.0 standard says: an fmi2Component from fmi2Instantiate that
//! was not freed, arrays of at least the given length, NUL-terminated strings. What can be checked
//! is checked (NULL, alignment, the instance and state tags); a dangling pointer cannot be.

use std::ffi::{c_char, c_int};
use std::ptr;

use fmu_core::categories::{LOG_EVENTS, LOG_STATUS_ERROR};
use fmu_core::logging::c_string;
pub use fmu_core::panic::{guard, panic_message};
use fmu_core::{Fault, FmuModel, Kind, Status, TableRow};

use crate::instance::{Instance, INSTANCE_MAGIC};
use crate::logging::{send, HostLogger, Logger};
use crate::machine::Call;
use crate::types::*;

mod pointers;
mod states;
mod stepping;

use pointers::*;
pub use states::*;
pub use stepping::*;

/// The instance behind `c`, if it is one of this model's (NULL, misaligned and untagged
/// pointers are refused).
///
/// # Safety
/// `c` is NULL or points to memory that may be read as an `Instance<M>`.
unsafe fn instance_mut<'a, M: FmuModel>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    let p = c.cast::<Instance<M>>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL and aligned; read only the leading tag (repr(C)) before taking a reference,
    // so that a pointer to a smaller object (an FMU state, say) is refused without reading past it.
    if unsafe { p.cast::<u64>().read() } != INSTANCE_MAGIC {
        return None;
    }
    // SAFETY: tagged as an instance created by fmi2Instantiate.
    let instance = unsafe { &mut *p };
    instance.magic_ok().then_some(instance)
}

/// Runs `body` for the instance behind `c` inside the panic guard, after the state-machine check.
/// A fault or a panic is logged with the function's name, puts the instance into the error state
/// and returns fmi2Error. A NULL or foreign `c` returns fmi2Error (there is no logger to tell).
///
/// # Safety
/// As [`instance_mut`].
pub unsafe fn with_instance<M: FmuModel>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Fault>,
) -> fmi2Status {
    guard(
        |message| {
            // SAFETY: as the caller guarantees; the borrow of the panicked body has ended.
            if let Some(instance) = unsafe { instance_mut::<M>(c) } {
                instance.fail(call, &Fault::Panic(message));
            }
            fmi2Status::fmi2Error
        },
        || {
            // SAFETY: as the caller guarantees.
            let Some(instance) = (unsafe { instance_mut::<M>(c) }) else {
                return fmi2Status::fmi2Error;
            };
            match instance.check_state(call).and_then(|()| body(instance)) {
                Ok(status) => status.into(),
                Err(fault) => {
                    instance.fail(call, &fault);
                    fault.status().into()
                }
            }
        },
    )
}

// ---------------------------------------------------------------------------------------------
// Platform, version, instances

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
    if functions.is_null() {
        return ptr::null_mut();
    }
    // SAFETY: non-NULL; the host's struct of fmi2CallbackFunctions layout; copied, not kept.
    let callbacks = unsafe { ptr::read_unaligned(functions) };
    // SAFETY: NULL or a NUL-terminated string.
    let name = unsafe { string(instance_name) };
    let shown_name = c_string(name.as_deref().unwrap_or(""));
    let refuse = |message: String| {
        send(
            callbacks.logger,
            callbacks.componentEnvironment,
            &shown_name,
            fmi2Status::fmi2Error,
            LOG_STATUS_ERROR,
            &format!("fmi2Instantiate: {message}"),
        );
        ptr::null_mut()
    };
    guard(
        |message| refuse(format!("internal error (panic): {message}")),
        || {
            let name = match name.as_deref() {
                None | Some("") => return refuse("instanceName must be a non-empty string".into()),
                Some(n) => n,
            };
            if fmu_type != fmi2CoSimulation {
                return refuse(format!(
                    "fmuType = {fmu_type}: this FMU implements Co-Simulation (fmi2CoSimulation = 1) only"
                ));
            }
            let ours = M::info().guid;
            // SAFETY: NULL or a NUL-terminated string.
            match unsafe { string(fmu_guid) } {
                None => return refuse("fmuGUID must not be NULL".into()),
                Some(g) if g != ours => {
                    return refuse(format!(
                        "fmuGUID {g} is not this FMU's GUID {ours}: modelDescription.xml and the binary come from different builds"
                    ))
                }
                Some(_) => {}
            }
            let sink = HostLogger {
                callback: callbacks.logger,
                environment: callbacks.componentEnvironment,
            };
            let logger = Logger::new(sink, name, logging_on != 0);
            let instance = Box::new(Instance::<M>::new(logger));
            instance.logger.log(
                Status::Ok,
                LOG_EVENTS,
                &format!(
                    "fmi2Instantiate: instance {name:?} of {} (GUID {ours})",
                    M::info().identifier
                ),
            );
            Box::into_raw(instance).cast()
        },
    )
}

/// fmi2FreeInstance: NULL and foreign pointers are ignored.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    guard(
        |_| (),
        || {
            // SAFETY: as the caller guarantees.
            if let Some(instance) = unsafe { instance_mut::<M>(c) } {
                let freed = "fmi2FreeInstance: instance freed";
                instance.logger.log(Status::Ok, LOG_EVENTS, freed);
                instance.clear_magic();
                // SAFETY: allocated by Box::into_raw in `instantiate`, tag checked just now.
                drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
            }
        },
    )
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, |instance| {
            let pointers = slice(categories, n_categories, "categories")?;
            let mut names = Vec::with_capacity(pointers.len());
            for p in pointers {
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

// ---------------------------------------------------------------------------------------------
// Lifecycle

/// fmi2SetupExperiment.
///
/// # Safety
/// See the module documentation.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SetupExperiment, |instance| {
            instance.log_call(Call::SetupExperiment, || {
                format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}")
            });
            instance.setup_experiment(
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
        pub unsafe fn $name<M: FmuModel>(c: fmi2Component) -> fmi2Status {
            let $c = Call::$call;
            // SAFETY: as the caller guarantees.
            unsafe { with_instance::<M>(c, $c, |$i| $body) }
        }
    };
}

lifecycle!(/// fmi2EnterInitializationMode.
    enter_initialization_mode, EnterInitializationMode, |i, _call| i.enter_initialization_mode());
lifecycle!(/// fmi2ExitInitializationMode.
    exit_initialization_mode, ExitInitializationMode, |i, call| i.exit_initialization_mode(call));
lifecycle!(/// fmi2Terminate.
    terminate, Terminate, |i, call| i.terminate(call));
lifecycle!(/// fmi2Reset.
    reset, Reset, |i, call| i.reset(call));

// ---------------------------------------------------------------------------------------------
// Values

/// fmi2Get*: the host's arrays as slices, then `get`.
///
/// # Safety
/// As [`with_instance`]; `vr` and `value` point to `nvr` elements (or `nvr` is 0).
unsafe fn get_values<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    (vr, nvr, value): (*const fmi2ValueReference, usize, *mut T),
    get: impl FnOnce(&mut Instance<M>, &[fmi2ValueReference], &mut [T]) -> Result<Status, Fault>,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, call, |instance| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let values = slice_mut(value, nvr, "value[]")?;
            get(instance, vrs, values)
        })
    }
}

/// fmi2Set*: the host's arrays as slices, logged (category logCalls), then `set`.
///
/// # Safety
/// As [`get_values`].
unsafe fn set_values<M: FmuModel, T: std::fmt::Debug>(
    c: fmi2Component,
    call: Call,
    (vr, nvr, value): (*const fmi2ValueReference, usize, *const T),
    set: impl FnOnce(&mut Instance<M>, &[fmi2ValueReference], &[T]) -> Result<Status, Fault>,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, call, |instance| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let values = slice(value, nvr, "value[]")?;
            instance.log_call(call, || format!("vr={vrs:?}, value={values:?}"));
            set(instance, vrs, values)
        })
    }
}

/// One fmi2Get* or fmi2Set* function: through `get_values` or `set_values` into the instance,
/// with the model's table (`M::info()`) and the variable type.
macro_rules! values {
    ($(#[$doc:meta])* $name:ident, $call:ident, $pointer:ty, $through:ident, $access:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: FmuModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: $pointer,
        ) -> fmi2Status {
            // SAFETY: as the caller guarantees.
            unsafe { $through(c, Call::$call, (vr, nvr, value), $access) }
        }
    };
}

values!(/// fmi2GetReal.
    get_real, GetReal, *mut fmi2Real, get_values,
    |i: &mut Instance<M>, vrs, values| i.get_scalars(M::info().variables, vrs, values, Kind::Real, M::get_real));
values!(/// fmi2GetInteger.
    get_integer, GetInteger, *mut fmi2Integer, get_values,
    |i: &mut Instance<M>, vrs, values| i.get_scalars(M::info().variables, vrs, values, Kind::Integer, M::get_integer));
values!(/// fmi2GetBoolean (fmi2True = 1, fmi2False = 0).
    get_boolean, GetBoolean, *mut fmi2Boolean, get_values,
    |i: &mut Instance<M>, vrs, values| i.get_scalars(M::info().variables, vrs, values, Kind::Boolean, |m, vr| m.get_boolean(vr).map(i32::from)));
values!(/// fmi2SetReal: finite, inside min/max, settable in this state; all or nothing.
    set_real, SetReal, *const fmi2Real, set_values,
    |i: &mut Instance<M>, vrs, values| i.set_scalars(M::info().variables, (vrs, values), Kind::Real, check_real, M::set_reals));
values!(/// fmi2SetInteger: inside min/max, settable in this state; all or nothing.
    set_integer, SetInteger, *const fmi2Integer, set_values,
    |i: &mut Instance<M>, vrs, values| i.set_scalars(M::info().variables, (vrs, values), Kind::Integer, |v, x| v.check_range(f64::from(x)), M::set_integers));
values!(/// fmi2SetBoolean (any non-zero value is true, as in C); all or nothing.
    set_boolean, SetBoolean, *const fmi2Boolean, set_values,
    |i: &mut Instance<M>, vrs, values| i.set_scalars(M::info().variables, (vrs, values), Kind::Boolean, |_, _| Ok(()), set_booleans));

/// fmi2SetReal's check of each value: finite and inside min/max.
fn check_real(v: &'static crate::Variable, x: f64) -> Result<(), Fault> {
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
) -> Result<(), fmu_core::ModelFault> {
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

/// fmi2GetString: this FMU has no String variables, so every reference is refused.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::GetString, |_| {
            let vrs = slice(vr, nvr, "vr[]")?;
            slice_mut(value, nvr, "value[]")?;
            no_string_variables::<M>(vrs)
        })
    }
}

/// fmi2SetString: as [`get_string`].
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SetString, |_| {
            let vrs = slice(vr, nvr, "vr[]")?;
            slice(value, nvr, "value[]")?;
            no_string_variables::<M>(vrs)
        })
    }
}
