//! The FMI 3.0 functions, generic over the model. [`crate::export_fmu!`] wraps each in a
//! `#[no_mangle] extern "C"` function of the standard's name; tests call these directly.
//!
//! Every body runs inside the shared panic guard; pointers are checked before use (NULL with a
//! count of 0 is an empty array, NULL with a count > 0 is fmi3Error); then the state machine;
//! then the safe [`Instance`] method. A refused call is logged as "function: what was wrong" and
//! puts the instance into Terminated (standard section 2.3); its values are unchanged.
//!
//! # Safety
//!
//! The host must pass what the FMI 3.0 standard says: an fmi3Instance from
//! fmi3InstantiateCoSimulation that was not freed, arrays of at least the given length,
//! NUL-terminated strings. What can be checked is checked (NULL, alignment, the instance and state
//! tags); a dangling pointer cannot be.

mod lifecycle;
mod states;
mod values;

pub use lifecycle::*;
pub use states::*;
pub use values::*;

use std::ffi::CStr;

use fmu_core::panic::guard;
use fmu_core::{Fault, Status};

use crate::instance::{Instance, INSTANCE_MAGIC};
use crate::machine::Call;
use crate::model::Fmi3Model;
use crate::state::{SavedState, STATE_MAGIC};
use crate::types::*;

/// The instance behind `c`, if it is one of this model's (NULL, misaligned and untagged pointers
/// are refused).
///
/// # Safety
/// `c` is NULL or points to memory that may be read as an `Instance<M>`.
unsafe fn instance_mut<'a, M: Fmi3Model>(c: fmi3Instance) -> Option<&'a mut Instance<M>> {
    let p = c.cast::<Instance<M>>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL and aligned; only the leading tag (repr(C)) is read before a reference is
    // taken, so a pointer to a smaller object (an FMU state, say) is refused without reading past it.
    if unsafe { p.cast::<u64>().read() } != INSTANCE_MAGIC {
        return None;
    }
    // SAFETY: tagged as an instance created by fmi3InstantiateCoSimulation.
    let instance = unsafe { &mut *p };
    instance.magic_ok().then_some(instance)
}

/// Runs `body` for the instance behind `c` inside the panic guard, after the state-machine check.
/// A fault or a panic is logged with the function's name, puts the instance into Terminated and
/// returns fmi3Error. A NULL or foreign `c` returns fmi3Error (there is no logger to tell).
///
/// # Safety
/// As [`instance_mut`].
pub unsafe fn with_instance<M: Fmi3Model>(
    c: fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Fault>,
) -> fmi3Status {
    guard(
        |message| {
            // SAFETY: as the caller guarantees; the borrow of the panicked body has ended.
            if let Some(instance) = unsafe { instance_mut::<M>(c) } {
                instance.fail(call, &Fault::Panic(message));
            }
            fmi3Status::fmi3Error
        },
        || {
            // SAFETY: as the caller guarantees.
            let Some(instance) = (unsafe { instance_mut::<M>(c) }) else {
                return fmi3Status::fmi3Error;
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

fn check_array<T>(p: *const T, n: usize, argument: &'static str) -> Result<(), Fault> {
    if p.is_null() {
        return Err(Fault::NullArgument { argument });
    }
    if !p.is_aligned() {
        return Err(Fault::invalid(
            argument,
            format!("{p:p}"),
            "is not aligned for its type",
        ));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Fault::invalid(
            argument,
            n,
            "is not a possible array length",
        ));
    }
    Ok(())
}

/// A host array of `n` elements; `n == 0` is an empty slice whatever the pointer.
///
/// # Safety
/// If `n > 0` and `p` is not NULL, `p` points to `n` readable elements.
unsafe fn slice<'a, T>(p: *const T, n: usize, argument: &'static str) -> Result<&'a [T], Fault> {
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
unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    argument: &'static str,
) -> Result<&'a mut [T], Fault> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p.cast_const(), n, argument)?;
    // SAFETY: as in `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A writable out-parameter.
///
/// # Safety
/// `p` is NULL or points to a writable `T`.
unsafe fn out<'a, T>(p: *mut T, argument: &'static str) -> Result<&'a mut T, Fault> {
    if p.is_null() {
        return Err(Fault::NullArgument { argument });
    }
    if !p.is_aligned() {
        return Err(Fault::invalid(
            argument,
            format!("{p:p}"),
            "is not aligned for its type",
        ));
    }
    // SAFETY: non-NULL and aligned; the host passes a pointer to its variable.
    Ok(unsafe { &mut *p })
}

/// A host string, `None` for NULL.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string.
unsafe fn string(s: fmi3String) -> Option<String> {
    // SAFETY: as the caller guarantees.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// The saved state behind `state`, if it is one of this model's.
///
/// # Safety
/// `state` is NULL or an fmi3FMUState of this FMU that was not freed.
unsafe fn saved<'a, M: Fmi3Model>(
    state: fmi3FMUState,
    argument: &'static str,
) -> Result<&'a mut SavedState<M>, Fault> {
    let p = state.cast::<SavedState<M>>();
    if p.is_null() {
        return Err(Fault::NullArgument { argument });
    }
    let address = p as usize;
    let foreign = move || {
        Fault::invalid(
            argument,
            format!("{address:#x}"),
            "is not an FMU state of this FMU (or was freed)",
        )
    };
    if !p.is_aligned() {
        return Err(foreign());
    }
    // SAFETY: non-NULL and aligned; the leading tag (repr(C)) is read first, as in `instance_mut`.
    if unsafe { p.cast::<u64>().read() } != STATE_MAGIC {
        return Err(foreign());
    }
    // SAFETY: tagged as a state from fmi3GetFMUState or fmi3DeserializeFMUState.
    let saved = unsafe { &mut *p };
    if saved.is_ours(M::info3().instantiation_token) {
        Ok(saved)
    } else {
        Err(foreign())
    }
}
