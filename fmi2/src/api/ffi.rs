//! Everything of the FMI 2.0 glue that touches what a host passes: its pointers turned into
//! references after the shared checks of [`fmu_core::host`], the instance and FMU-state handles,
//! the host's logger callback, and the guard every function runs in ([`with_instance`], and the
//! `api!` macro that writes each function around it).

use std::ffi::CStr;
use std::ptr;

use fmu_core::categories::LogCategory;
use fmu_core::host::{check_array, check_pointer};
use fmu_core::logging::{c_string, LogSink};
use fmu_core::machine::Function;
use fmu_core::{Fault, FmuModel, Status};

use crate::instance::{Core, Instance, INSTANCE_MAGIC};
use crate::machine::Call;
use crate::state::{SavedState, STATE_MAGIC};
use crate::types::*;

/// Writes FMI functions from a table: `fn name(arguments) = Call |instance, call| body;` becomes
/// `pub unsafe fn name<M: FmuModel>(c: fmi2Component, arguments) -> fmi2Status`, which runs
/// `body` for the instance behind `c` inside [`with_instance`] (the panic guard, then the state
/// machine's check of `Call`).
macro_rules! api {
    ($($(#[$attr:meta])* fn $name:ident($($arg:ident: $t:ty),*) = $call:ident $(($type_name:literal))? |$i:ident, $c:ident| $body:expr;)*) => {$(
        $(#[$attr])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: ::fmu_core::FmuModel>(c: $crate::types::fmi2Component, $($arg: $t),*) -> $crate::types::fmi2Status {
            let $c = $crate::machine::Call::$call$(($type_name))?;
            // SAFETY: as the caller guarantees.
            unsafe { $crate::api::ffi::with_instance::<M>(c, $c, |$i| $body) }
        }
    )*};
}
pub(crate) use api;

/// Runs `body` for the instance behind `c` in the shared guard ([`fmu_core::instance::run`]:
/// the panic guard, the state-machine check, a refused call logged and returned as Error).
///
/// # Safety
/// `c` is NULL or points to memory that may be read as an `Instance<M>`.
pub unsafe fn with_instance<M: FmuModel>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Fault>,
) -> fmi2Status {
    // SAFETY: as the caller guarantees; after a panic the guard looks the instance up again only
    // when the body's borrow has ended.
    fmu_core::instance::run(|| unsafe { instance_mut::<M>(c) }, call, body).into()
}

/// The value behind `p` if it starts with the tag `tag` (`repr(C)`, tag first): NULL,
/// misaligned and untagged pointers are refused without reading past the tag.
///
/// # Safety
/// `p` is NULL or points to memory that may be read as a `T`.
unsafe fn tagged<'a, T>(p: *mut T, tag: u64) -> Option<&'a mut T> {
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL and aligned; only the leading tag is read before a reference is taken.
    (unsafe { p.cast::<u64>().read() } == tag).then(|| unsafe { &mut *p })
}

/// The instance behind `c`, if it is one of this model's.
///
/// # Safety
/// `c` is NULL or points to memory that may be read as an `Instance<M>`.
pub(super) unsafe fn instance_mut<'a, M: FmuModel>(
    c: fmi2Component,
) -> Option<&'a mut Instance<M>> {
    // SAFETY: as the caller guarantees.
    unsafe { tagged(c.cast::<Instance<M>>(), INSTANCE_MAGIC) }.filter(|i| i.magic_ok())
}

/// A host array of `n` elements; `n == 0` is an empty slice whatever the pointer.
///
/// # Safety
/// If `n > 0` and `p` is not NULL, `p` points to `n` readable elements.
pub(super) unsafe fn slice<'a, T>(
    p: *const T,
    n: usize,
    argument: &'static str,
) -> Result<&'a [T], Fault> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, argument)?;
    // SAFETY: checked non-NULL, aligned and of a representable size; the caller vouches for n.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice`], writable.
///
/// # Safety
/// If `n > 0` and `p` is not NULL, `p` points to `n` writable elements.
pub(super) unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    argument: &'static str,
) -> Result<&'a mut [T], Fault> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, argument)?;
    // SAFETY: as in `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A writable out-parameter.
///
/// # Safety
/// `p` is NULL or points to a writable `T` that outlives `'a` and is not otherwise borrowed.
pub(super) unsafe fn out<'a, T>(p: *mut T, argument: &'static str) -> Result<&'a mut T, Fault> {
    check_pointer(p, argument, "is not aligned for its type")?;
    // SAFETY: non-NULL and aligned; the caller vouches for the rest.
    Ok(unsafe { &mut *p })
}

/// A host string, `None` for NULL.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string.
pub(super) unsafe fn string(s: fmi2String) -> Option<String> {
    // SAFETY: as the caller guarantees.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// The host's strings, each refused if NULL.
///
/// # Safety
/// `p` points to `n` pointers that are NULL or NUL-terminated strings (or `n` is 0).
pub(super) unsafe fn strings(
    p: *const fmi2String,
    n: usize,
    argument: &'static str,
) -> Result<Vec<String>, Fault> {
    // SAFETY: as the caller guarantees.
    let pointers = unsafe { slice(p, n, argument) }?;
    // SAFETY: as the caller guarantees.
    let strings = pointers.iter().map(|s| unsafe { string(*s) });
    strings.collect::<Option<_>>().ok_or(Fault::NullArgument {
        argument: "categories[i]",
    })
}

/// The saved state behind `state`, if it is one of this model's.
///
/// # Safety
/// `state` is NULL or an fmi2FMUstate of this FMU that was not freed.
pub(super) unsafe fn saved<'a, M: FmuModel>(
    state: fmi2FMUstate,
    argument: &'static str,
) -> Result<&'a mut SavedState<M>, Fault> {
    let p = state.cast::<SavedState<M>>();
    check_pointer(p, argument, "is not an FMU state of this FMU")?;
    // SAFETY: non-NULL and aligned; as the caller guarantees.
    unsafe { tagged(p, STATE_MAGIC) }
        .filter(|s| s.is_ours(M::info().guid))
        .ok_or_else(|| {
            Fault::invalid(
                argument,
                format!("{p:p}"),
                "is not an FMU state of this FMU (or was freed)",
            )
        })
}

/// Keeps the core `save` returns in the FMU state `*state`: a new one when it is NULL, else the
/// given one overwritten in place; `save` runs only once `*state` passed its checks.
///
/// # Safety
/// `state` is NULL or points to a writable fmi2FMUstate that is NULL or one of this FMU's.
pub(super) unsafe fn keep<M: FmuModel>(
    state: *mut fmi2FMUstate,
    save: impl FnOnce() -> Core<M>,
) -> Result<Status, Fault> {
    // SAFETY: as the caller guarantees.
    let slot = unsafe { out(state, "FMUstate") }?;
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(SavedState::<M>::new(M::info().guid, save()))).cast();
    } else {
        // SAFETY: as the caller guarantees.
        unsafe { saved::<M>(*slot, "*FMUstate") }?.core = save();
    }
    Ok(Status::Ok)
}

/// Frees the FMU state `*state` and sets it to NULL; NULL is ignored.
///
/// # Safety
/// As [`keep`].
pub(super) unsafe fn free_state<M: FmuModel>(state: *mut fmi2FMUstate) -> Result<Status, Fault> {
    // SAFETY: as the caller guarantees.
    let slot = unsafe { out(state, "FMUstate") }?;
    if !slot.is_null() {
        // SAFETY: as the caller guarantees.
        unsafe { saved::<M>(*slot, "*FMUstate") }?.clear_magic();
        // NULL first: a panic in the model's Drop still frees the memory while unwinding.
        let p = std::mem::replace(slot, ptr::null_mut());
        // SAFETY: allocated by Box::into_raw in `keep`, tag checked just now; the host gives up
        // the pointer.
        drop(unsafe { Box::from_raw(p.cast::<SavedState<M>>()) });
    }
    Ok(Status::Ok)
}

/// Frees the instance behind `c` (NULL and foreign pointers are ignored).
///
/// # Safety
/// As [`instance_mut`]; the host gives up `c`.
pub(super) unsafe fn free_instance<M: FmuModel>(c: fmi2Component, call: Call) {
    // SAFETY: as the caller guarantees.
    if let Some(instance) = unsafe { instance_mut::<M>(c) } {
        let freed = format!("{}: instance freed", call.name());
        instance
            .logger
            .log(Status::Ok, fmu_core::categories::LOG_EVENTS, &freed);
        instance.clear_magic();
        // SAFETY: allocated by Box::into_raw at instantiation, tag checked just now.
        drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
    }
}

/// The host's fmi2CallbackLogger and its environment, from fmi2Instantiate.
#[derive(Clone, Copy, Debug)]
pub struct HostLogger {
    pub callback: fmi2CallbackLogger,
    pub environment: fmi2ComponentEnvironment,
}

// The environment pointer is opaque to the FMU and only handed back to the host's callback; the
// host owns its thread-safety (FMI 2.0: one instance is never called from two threads at once).
unsafe impl Send for HostLogger {}

impl LogSink for HostLogger {
    /// Calls the host's logger, if there is one, with `"%s"` and the message: never the message as
    /// the format itself (a `%` in a value or a path must not be read as a conversion).
    fn send(&self, instance_name: &str, status: Status, category: LogCategory, message: &str) {
        let Some(logger) = self.callback else { return };
        let (name, category, message) = (
            c_string(instance_name),
            c_string(category.name),
            c_string(message),
        );
        // SAFETY: the host gave this function pointer for exactly this signature; every pointer
        // passed is a valid NUL-terminated string that outlives the call.
        unsafe {
            logger(
                self.environment,
                name.as_ptr(),
                status.into(),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
