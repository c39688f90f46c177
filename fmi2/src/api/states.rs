//! fmi2GetFMUstate .. fmi2DeSerializeFMUstate: FMU states in memory and as bytes, the six
//! functions [`fmu_core::fmu_state_functions!`] writes for both glues.

use crate::machine::Call;
use crate::types::*;

fmu_core::fmu_state_functions! {
    crate::instance::Fmi2, fmu_core::FmuModel, fmi2Component, fmi2Status, Call, fmi2Byte;
    get_fmu_state = GetFMUstate, set_fmu_state = SetFMUstate, free_fmu_state = FreeFMUstate,
    serialized_fmu_state_size = SerializedFMUstateSize, serialize_fmu_state = SerializeFMUstate,
    de_serialize_fmu_state = DeSerializeFMUstate,
}
