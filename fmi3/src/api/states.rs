//! FMU states: get, set, free, serialize and deserialize (the shared [`fmu_core::saved`]).

use fmu_core::Status;

use super::ffi::{api, free_state, keep, out, saved, slice, slice_mut};
use crate::machine::Call;
use crate::types::*;

api! {
    /// fmi3GetFMUState: a new state, or the given one overwritten in place.
    fn get_fmu_state(state: *mut fmi3FMUState) = GetFMUState |i, call| keep(i, state, || i.save(call));
    /// fmi3SetFMUState: restores values, time and lifecycle state (also the way back after an error).
    fn set_fmu_state(state: fmi3FMUState) = SetFMUState |i, call| i.restore(call, saved(i, state, "FMUState")?);
    /// fmi3FreeFMUState: `*state == NULL` is ignored; `*state` is set to NULL.
    fn free_fmu_state(state: *mut fmi3FMUState) = FreeFMUState |i, _call| free_state(i, state);
    /// fmi3SerializedFMUStateSize.
    fn serialized_fmu_state_size(state: fmi3FMUState, size: *mut usize) = SerializedFMUStateSize |i, _call| {
        let size = out(size, "size")?;
        *size = i.serialize(saved(i, state, "FMUState")?)?.len();
        Ok(Status::Ok)
    };
    /// fmi3SerializeFMUState: `size` must be what fmi3SerializedFMUStateSize returned.
    fn serialize_fmu_state(state: fmi3FMUState, serialized_state: *mut fmi3Byte, size: usize) = SerializeFMUState |i, _call| {
        let bytes = i.serialize_sized(saved(i, state, "FMUState")?, size, Call::SerializedFMUStateSize)?;
        slice_mut(serialized_state, size, "serializedState")?.copy_from_slice(&bytes);
        Ok(Status::Ok)
    };
    /// fmi3DeserializeFMUState: checks the bytes completely before anything is written; `*state`
    /// is reused when not NULL.
    fn deserialize_fmu_state(serialized_state: *const fmi3Byte, size: usize, state: *mut fmi3FMUState) = DeserializeFMUState |i, _call| {
        out(state, "FMUState")?;
        let core = i.deserialize(slice(serialized_state, size, "serializedState")?)?;
        keep(i, state, || core)
    };
}
