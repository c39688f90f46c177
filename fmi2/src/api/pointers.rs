//! Host pointers into Rust references: NULL, alignment and length checks first, each refusal a
//! [`Fault`] naming the argument.

use std::ffi::CStr;

use fmu_core::{Fault, FmuModel};

use crate::state::{SavedState, STATE_MAGIC};
use crate::types::{fmi2FMUstate, fmi2String};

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
    check_array(p.cast_const(), n, argument)?;
    // SAFETY: as in `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// NULL and misaligned pointers refused; `misaligned` says what a misaligned one is not.
fn non_null_aligned<T>(
    p: *const T,
    argument: &'static str,
    misaligned: &'static str,
) -> Result<(), Fault> {
    if p.is_null() {
        return Err(Fault::NullArgument { argument });
    }
    if !p.is_aligned() {
        return Err(Fault::invalid(argument, format!("{p:p}"), misaligned));
    }
    Ok(())
}

fn check_array<T>(p: *const T, n: usize, argument: &'static str) -> Result<(), Fault> {
    non_null_aligned(p, argument, "is not aligned for its type")?;
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Fault::invalid(
            argument,
            n,
            "is not a possible array length",
        ));
    }
    Ok(())
}

/// A writable out-parameter.
///
/// # Safety
/// `p` is NULL or points to a writable `T` that outlives `'a` and is not otherwise borrowed.
pub(super) unsafe fn out<'a, T>(p: *mut T, argument: &'static str) -> Result<&'a mut T, Fault> {
    non_null_aligned(p.cast_const(), argument, "is not aligned for its type")?;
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

/// The saved state behind `state`, if it is one of this model's.
///
/// # Safety
/// `state` is NULL or an fmi2FMUstate of this FMU that was not freed.
pub(super) unsafe fn saved<'a, M: FmuModel>(
    state: fmi2FMUstate,
    argument: &'static str,
) -> Result<&'a mut SavedState<M>, Fault> {
    let p = state.cast::<SavedState<M>>();
    non_null_aligned(p.cast_const(), argument, "is not an FMU state of this FMU")?;
    let not_ours = move || {
        Err(Fault::invalid(
            argument,
            format!("{p:p}"),
            "is not an FMU state of this FMU (or was freed)",
        ))
    };
    // SAFETY: non-NULL and aligned; the leading tag (repr(C)) is read first, as in `instance_mut`.
    if unsafe { p.cast::<u64>().read() } != STATE_MAGIC {
        return not_ours();
    }
    // SAFETY: tagged as a state from fmi2GetFMUstate or fmi2DeSerializeFMUstate.
    let saved = unsafe { &mut *p };
    if saved.is_ours(M::info().guid) {
        Ok(saved)
    } else {
        not_ours()
    }
}
