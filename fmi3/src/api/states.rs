//! FMU states: get, set, free, serialize and deserialize.

use std::ptr;

use super::{out, saved, slice, slice_mut, with_instance};
use fmu_core::categories::LOG_EVENTS;
use fmu_core::{Fault, Status};

use crate::machine::Call;
use crate::model::Fmi3Model;
use crate::state::{deserialize, serialize, SavedState};
use crate::types::*;

/// fmi3GetFMUState: a new state, or the given one overwritten in place.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_fmu_state<M: Fmi3Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::GetFMUState, |instance| {
            let slot = out(state, "FMUState")?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(SavedState::<M>::new(
                    M::info3().instantiation_token,
                    instance.core.clone(),
                )))
                .cast();
            } else {
                saved::<M>(*slot, "*FMUState")?.core = instance.core.clone();
            }
            instance.logger.log(
                Status::Ok,
                LOG_EVENTS,
                &format!("fmi3GetFMUState: saved at t = {} s", instance.core.time),
            );
            Ok(Status::Ok)
        })
    }
}

/// fmi3SetFMUState: restores values, time and lifecycle state (also the way back after an error).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_fmu_state<M: Fmi3Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SetFMUState, |instance| {
            let saved = saved::<M>(state, "FMUState")?;
            instance.core = saved.core.clone();
            instance.core.dirty = true;
            instance.logger.log(
                Status::Ok,
                LOG_EVENTS,
                &format!(
                    "fmi3SetFMUState: restored t = {} s, state {}",
                    instance.core.time, instance.core.state
                ),
            );
            Ok(Status::Ok)
        })
    }
}

/// fmi3FreeFMUState: `*state == NULL` is ignored; `*state` is set to NULL.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_fmu_state<M: Fmi3Model>(
    c: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::FreeFMUState, |_| {
            let slot = out(state, "FMUState")?;
            if slot.is_null() {
                return Ok(Status::Ok);
            }
            saved::<M>(*slot, "*FMUState")?.clear_magic();
            // NULL first: a panic in the model's Drop still frees the memory while unwinding.
            let p = std::mem::replace(slot, ptr::null_mut());
            // SAFETY: allocated by Box::into_raw in get_fmu_state or deserialize_fmu_state, tag
            // checked just now; the host gives up the pointer.
            drop(Box::from_raw(p.cast::<SavedState<M>>()));
            Ok(Status::Ok)
        })
    }
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialized_fmu_state_size<M: Fmi3Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SerializedFMUStateSize, |_| {
            let size = out(size, "size")?;
            *size = serialize(&saved::<M>(state, "FMUState")?.core)?.len();
            Ok(Status::Ok)
        })
    }
}

/// fmi3SerializeFMUState: `size` must be what fmi3SerializedFMUStateSize returned.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialize_fmu_state<M: Fmi3Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    serialized_state: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SerializeFMUState, |_| {
            let bytes = serialize(&saved::<M>(state, "FMUState")?.core)?;
            if size != bytes.len() {
                return Err(Fault::invalid(
                    "size",
                    size,
                    format!(
                        "must be {}, the value fmi3SerializedFMUStateSize returns for this state",
                        bytes.len()
                    ),
                ));
            }
            slice_mut(serialized_state, size, "serializedState")?.copy_from_slice(&bytes);
            Ok(Status::Ok)
        })
    }
}

/// fmi3DeserializeFMUState: checks the bytes completely before anything is written; `*state` is
/// reused when not NULL.
///
/// # Safety
/// See the module documentation.
pub unsafe fn deserialize_fmu_state<M: Fmi3Model>(
    c: fmi3Instance,
    serialized_state: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::DeserializeFMUState, |_| {
            let slot = out(state, "FMUState")?;
            let bytes = slice(serialized_state, size, "serializedState")?;
            let core = deserialize::<M>(bytes)?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(SavedState::<M>::new(
                    M::info3().instantiation_token,
                    core,
                )))
                .cast();
            } else {
                saved::<M>(*slot, "*FMUState")?.core = core;
            }
            Ok(Status::Ok)
        })
    }
}
