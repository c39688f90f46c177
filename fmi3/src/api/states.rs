//! FMU states: get, set, free, serialize and deserialize, the six functions
//! [`fmu_core::fmu_state_functions!`] writes for both glues.

use crate::machine::Call;
use crate::types::*;

fmu_core::fmu_state_functions! {
    crate::instance::Fmi3, crate::model::Fmi3Model, fmi3Instance, fmi3Status, Call, fmi3Byte;
    get_fmu_state = GetFMUState, set_fmu_state = SetFMUState, free_fmu_state = FreeFMUState,
    serialized_fmu_state_size = SerializedFMUStateSize, serialize_fmu_state = SerializeFMUState,
    deserialize_fmu_state = DeserializeFMUState,
}
