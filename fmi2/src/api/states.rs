//! fmi2GetFMUstate .. fmi2DeSerializeFMUstate: FMU states in memory and as bytes.

use std::ptr;

use fmu_core::categories::LOG_EVENTS;
use fmu_core::{Fault, FmuModel, Status};

use super::pointers::*;
use super::with_instance;
use crate::machine::Call;
use crate::state::{deserialize, serialize, SavedState};
use crate::types::*;

/// fmi2GetFMUstate: a new state, or the given one overwritten in place.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::GetFMUstate, |instance| {
            let slot = out(state, "FMUstate")?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(SavedState::<M>::new(
                    M::info().guid,
                    instance.core.clone(),
                )))
                .cast();
            } else {
                saved::<M>(*slot, "*FMUstate")?.core = instance.core.clone();
            }
            instance.logger.log(
                Status::Ok,
                LOG_EVENTS,
                &format!("fmi2GetFMUstate: saved at t = {} s", instance.core.time),
            );
            Ok(Status::Ok)
        })
    }
}

/// fmi2SetFMUstate: restores values, time and lifecycle state (also the way out of the error state).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SetFMUstate, |instance| {
            let saved = saved::<M>(state, "FMUstate")?;
            instance.core = saved.core.clone();
            instance.core.dirty = true;
            instance.logger.log(
                Status::Ok,
                LOG_EVENTS,
                &format!(
                    "fmi2SetFMUstate: restored t = {} s, state {}",
                    instance.core.time, instance.core.state
                ),
            );
            Ok(Status::Ok)
        })
    }
}

/// fmi2FreeFMUstate: `*state == NULL` is ignored; `*state` is set to NULL.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::FreeFMUstate, |_| {
            let slot = out(state, "FMUstate")?;
            if slot.is_null() {
                return Ok(Status::Ok);
            }
            saved::<M>(*slot, "*FMUstate")?.clear_magic();
            // NULL first: a panic in the model's Drop still frees the memory while unwinding.
            let p = std::mem::replace(slot, ptr::null_mut());
            // SAFETY: allocated by Box::into_raw in get_fmu_state or de_serialize_fmu_state, tag
            // checked just now; the host gives up the pointer.
            drop(Box::from_raw(p.cast::<SavedState<M>>()));
            Ok(Status::Ok)
        })
    }
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SerializedFMUstateSize, |_| {
            let size = out(size, "size")?;
            *size = serialize(&saved::<M>(state, "FMUstate")?.core)?.len();
            Ok(Status::Ok)
        })
    }
}

/// fmi2SerializeFMUstate: `size` must be what fmi2SerializedFMUstateSize returned.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::SerializeFMUstate, |_| {
            let bytes = serialize(&saved::<M>(state, "FMUstate")?.core)?;
            if size != bytes.len() {
                return Err(Fault::invalid(
                    "size",
                    size,
                    format!(
                        "must be {}, the value fmi2SerializedFMUstateSize returns for this state",
                        bytes.len()
                    ),
                ));
            }
            let buffer = slice_mut(serialized_state.cast::<u8>(), size, "serializedState")?;
            buffer.copy_from_slice(&bytes);
            Ok(Status::Ok)
        })
    }
}

/// fmi2DeSerializeFMUstate: checks the bytes completely before anything is written; `*state`
/// is reused when not NULL.
///
/// # Safety
/// See the module documentation.
pub unsafe fn de_serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::DeSerializeFMUstate, |_| {
            let slot = out(state, "FMUstate")?;
            let bytes = slice(serialized_state.cast::<u8>(), size, "serializedState")?;
            let core = deserialize::<M>(bytes)?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(SavedState::<M>::new(M::info().guid, core))).cast();
            } else {
                saved::<M>(*slot, "*FMUstate")?.core = core;
            }
            Ok(Status::Ok)
        })
    }
}
