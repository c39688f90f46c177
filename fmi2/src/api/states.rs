//! fmi2GetFMUstate .. fmi2DeSerializeFMUstate: FMU states in memory and as bytes (the shared
//! [`fmu_core::saved`]).

use fmu_core::saved::serialize_sized;
use fmu_core::Status;

use super::ffi::{api, free_state, keep, out, saved, slice, slice_mut};
use crate::state::{deserialize, serialize};
use crate::types::*;

api! {
    /// fmi2GetFMUstate: a new state, or the given one overwritten in place.
    fn get_fmu_state(state: *mut fmi2FMUstate) = GetFMUstate |i, call| keep::<M>(state, || i.save(call));
    /// fmi2SetFMUstate: restores values, time and lifecycle state (also the way out of the error state).
    fn set_fmu_state(state: fmi2FMUstate) = SetFMUstate |i, call| i.restore(call, saved::<M>(state, "FMUstate")?);
    /// fmi2FreeFMUstate: `*state == NULL` is ignored; `*state` is set to NULL.
    fn free_fmu_state(state: *mut fmi2FMUstate) = FreeFMUstate |_i, _call| free_state::<M>(state);
    /// fmi2SerializedFMUstateSize.
    fn serialized_fmu_state_size(state: fmi2FMUstate, size: *mut usize) = SerializedFMUstateSize |_i, _call| {
        let size = out(size, "size")?;
        *size = serialize(&saved::<M>(state, "FMUstate")?.core)?.len();
        Ok(Status::Ok)
    };
    /// fmi2SerializeFMUstate: `size` must be what fmi2SerializedFMUstateSize returned.
    fn serialize_fmu_state(state: fmi2FMUstate, serialized_state: *mut fmi2Byte, size: usize) = SerializeFMUstate |_i, _call| {
        let bytes = serialize_sized(M::info().guid, saved::<M>(state, "FMUstate")?, size, crate::machine::Call::SerializedFMUstateSize)?;
        slice_mut(serialized_state.cast::<u8>(), size, "serializedState")?.copy_from_slice(&bytes);
        Ok(Status::Ok)
    };
    /// fmi2DeSerializeFMUstate: checks the bytes completely before anything is written; `*state`
    /// is reused when not NULL.
    fn de_serialize_fmu_state(serialized_state: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) = DeSerializeFMUstate |_i, _call| {
        out(state, "FMUstate")?;
        let core = deserialize::<M>(slice(serialized_state.cast::<u8>(), size, "serializedState")?)?;
        keep::<M>(state, || core)
    };
}
