//! fmi2GetFMUstate .. fmi2DeSerializeFMUstate: FMU states in memory and as bytes (the shared
//! [`fmu_core::saved`]).

use fmu_core::Status;

use super::ffi::{api, free_state, keep, out, saved, slice, slice_mut};
use crate::machine::Call;
use crate::types::*;

api! {
    /// fmi2GetFMUstate: a new state, or the given one overwritten in place.
    fn get_fmu_state(state: *mut fmi2FMUstate) = GetFMUstate |i, call| keep(i, state, || i.save(call));
    /// fmi2SetFMUstate: restores values, time and lifecycle state (also the way out of the error state).
    fn set_fmu_state(state: fmi2FMUstate) = SetFMUstate |i, call| i.restore(call, saved(i, state, "FMUstate")?);
    /// fmi2FreeFMUstate: `*state == NULL` is ignored; `*state` is set to NULL.
    fn free_fmu_state(state: *mut fmi2FMUstate) = FreeFMUstate |i, _call| free_state(i, state);
    /// fmi2SerializedFMUstateSize.
    fn serialized_fmu_state_size(state: fmi2FMUstate, size: *mut usize) = SerializedFMUstateSize |i, _call| {
        let size = out(size, "size")?;
        *size = i.serialize(saved(i, state, "FMUstate")?)?.len();
        Ok(Status::Ok)
    };
    /// fmi2SerializeFMUstate: `size` must be what fmi2SerializedFMUstateSize returned.
    fn serialize_fmu_state(state: fmi2FMUstate, serialized_state: *mut fmi2Byte, size: usize) = SerializeFMUstate |i, _call| {
        let bytes = i.serialize_sized(saved(i, state, "FMUstate")?, size, Call::SerializedFMUstateSize)?;
        slice_mut(serialized_state.cast::<u8>(), size, "serializedState")?.copy_from_slice(&bytes);
        Ok(Status::Ok)
    };
    /// fmi2DeSerializeFMUstate: checks the bytes completely before anything is written; `*state`
    /// is reused when not NULL.
    fn de_serialize_fmu_state(serialized_state: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) = DeSerializeFMUstate |i, _call| {
        out(state, "FMUstate")?;
        let core = i.deserialize(slice(serialized_state.cast::<u8>(), size, "serializedState")?)?;
        keep(i, state, || core)
    };
}
