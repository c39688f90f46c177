//! FMU states: get, set, free, serialize and deserialize (the shared [`fmu_core::saved`]).

use fmu_core::saved::{deserialize, serialize, serialize_sized};
use fmu_core::Status;

use super::ffi::{api, free_state, keep, out, saved, slice, slice_mut};
use crate::instance::Fmi3;
use crate::types::*;

api! {
    /// fmi3GetFMUState: a new state, or the given one overwritten in place.
    fn get_fmu_state(state: *mut fmi3FMUState) = GetFMUState |i, call| keep::<M>(state, || i.save(call));
    /// fmi3SetFMUState: restores values, time and lifecycle state (also the way back after an error).
    fn set_fmu_state(state: fmi3FMUState) = SetFMUState |i, call| i.restore(call, saved::<M>(state, "FMUState")?);
    /// fmi3FreeFMUState: `*state == NULL` is ignored; `*state` is set to NULL.
    fn free_fmu_state(state: *mut fmi3FMUState) = FreeFMUState |_i, _call| free_state::<M>(state);
    /// fmi3SerializedFMUStateSize.
    fn serialized_fmu_state_size(state: fmi3FMUState, size: *mut usize) = SerializedFMUStateSize |_i, _call| {
        let token = M::info3().instantiation_token;
        let size = out(size, "size")?;
        *size = serialize::<Fmi3, M>(token, &saved::<M>(state, "FMUState")?.core)?.len();
        Ok(Status::Ok)
    };
    /// fmi3SerializeFMUState: `size` must be what fmi3SerializedFMUStateSize returned.
    fn serialize_fmu_state(state: fmi3FMUState, serialized_state: *mut fmi3Byte, size: usize) = SerializeFMUState |_i, _call| {
        let token = M::info3().instantiation_token;
        let bytes = serialize_sized(token, saved::<M>(state, "FMUState")?, size, crate::machine::Call::SerializedFMUStateSize)?;
        slice_mut(serialized_state, size, "serializedState")?.copy_from_slice(&bytes);
        Ok(Status::Ok)
    };
    /// fmi3DeserializeFMUState: checks the bytes completely before anything is written; `*state`
    /// is reused when not NULL.
    fn deserialize_fmu_state(serialized_state: *const fmi3Byte, size: usize, state: *mut fmi3FMUState) = DeserializeFMUState |_i, _call| {
        out(state, "FMUState")?;
        let token = M::info3().instantiation_token;
        let core = deserialize::<Fmi3, M>(token, slice(serialized_state, size, "serializedState")?)?;
        keep::<M>(state, || core)
    };
}
