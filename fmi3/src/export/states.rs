//! The FMU state functions of [`export_fmu!`](crate::export_fmu), for one model.

/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_export_states {
    () => {
        $crate::__fmi3_forward! {
            /// fmi3GetFMUState.
            fn fmi3GetFMUState(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status
                => get_fmu_state;
            /// fmi3SetFMUState.
            fn fmi3SetFMUState(instance: fmi3Instance, state: fmi3FMUState) -> fmi3Status
                => set_fmu_state;
            /// fmi3FreeFMUState.
            fn fmi3FreeFMUState(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status
                => free_fmu_state;
            /// fmi3SerializedFMUStateSize.
            fn fmi3SerializedFMUStateSize(
                instance: fmi3Instance,
                state: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status => serialized_fmu_state_size;
            /// fmi3SerializeFMUState.
            fn fmi3SerializeFMUState(
                instance: fmi3Instance,
                state: fmi3FMUState,
                serialized: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status => serialize_fmu_state;
            /// fmi3DeserializeFMUState.
            fn fmi3DeserializeFMUState(
                instance: fmi3Instance,
                serialized: *const fmi3Byte,
                size: usize,
                state: *mut fmi3FMUState,
            ) -> fmi3Status => deserialize_fmu_state;
        }
    };
}
