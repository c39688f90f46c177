//! The fmi3Get/fmi3Set functions of every variable type and the variable dependencies of [`export_fmu!`](crate::export_fmu), for one model.

/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_export_values {
    () => {
        // The types this FMU has variables of: C names, element type, API functions.
        $crate::__fmi3_get_set! {
            fmi3GetFloat64, fmi3SetFloat64: fmi3Float64 => get_float64, set_float64;
            fmi3GetInt32, fmi3SetInt32: fmi3Int32 => get_int32, set_int32;
            fmi3GetUInt64, fmi3SetUInt64: fmi3UInt64 => get_uint64, set_uint64;
            fmi3GetBoolean, fmi3SetBoolean: fmi3Boolean => get_boolean, set_boolean;
        }

        // The types it has none of: C names, element type, the type's name in the refusal.
        $crate::__fmi3_no_such_type! {
            fmi3GetFloat32, fmi3SetFloat32: fmi3Float32, "Float32";
            fmi3GetInt8, fmi3SetInt8: fmi3Int8, "Int8";
            fmi3GetUInt8, fmi3SetUInt8: fmi3UInt8, "UInt8";
            fmi3GetInt16, fmi3SetInt16: fmi3Int16, "Int16";
            fmi3GetUInt16, fmi3SetUInt16: fmi3UInt16, "UInt16";
            fmi3GetUInt32, fmi3SetUInt32: fmi3UInt32, "UInt32";
            fmi3GetInt64, fmi3SetInt64: fmi3Int64, "Int64";
            fmi3GetString, fmi3SetString: fmi3String, "String";
            // A Binary value comes with its size: the extra array before the values.
            fmi3GetBinary, fmi3SetBinary: fmi3Binary, "Binary", _value_sizes;
        }

        $crate::__fmi3_extern! {
            /// fmi3GetNumberOfVariableDependencies: not provided (providesPerElementDependencies = false).
            fn fmi3GetNumberOfVariableDependencies(
                instance: fmi3Instance,
                value_reference: fmi3ValueReference,
                _n_dependencies: *mut usize,
            ) -> fmi3Status = api::variable_dependencies::<M>(
                instance,
                Call::GetNumberOfVariableDependencies,
                value_reference,
            );

            /// fmi3GetVariableDependencies: not provided (providesPerElementDependencies = false).
            fn fmi3GetVariableDependencies(
                instance: fmi3Instance,
                dependent: fmi3ValueReference,
                _element_indices_of_dependent: *mut usize,
                _independents: *mut fmi3ValueReference,
                _element_indices_of_independents: *mut usize,
                _dependency_kinds: *mut fmi3DependencyKind,
                _n_dependencies: usize,
            ) -> fmi3Status = api::variable_dependencies::<M>(
                instance,
                Call::GetVariableDependencies,
                dependent,
            );
        }
    };
}

/// fmi3Get{Type} and fmi3Set{Type} of the types with variables. The standard gives every type
/// the same pair of signatures up to the element type, which the getter writes (`*mut`) and the
/// setter reads (`*const`), so one row per type writes both, through one arm for either.
/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_get_set {
    ($($get:ident, $set:ident: $t:ty => $get_api:ident, $set_api:ident;)*) => {$(
        $crate::__fmi3_get_set!(@one $get, mut $t => $get_api);
        $crate::__fmi3_get_set!(@one $set, const $t => $set_api);
    )*};
    (@one $name:ident, $pointer:tt $t:ty => $api:ident) => {
        $crate::__fmi3_forward! {
            #[doc = concat!(stringify!($name), ".")]
            fn $name(
                instance: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                values: *$pointer $t,
                n_values: usize,
            ) -> fmi3Status => $api;
        }
    };
}

/// fmi3Get{Type} and fmi3Set{Type} of the types no variable of this FMU has: the signatures of
/// [`__fmi3_get_set!`](crate::__fmi3_get_set) (Binary's with the sizes array first), and one
/// refusal, [`no_such_type`](crate::api::no_such_type), that names the type.
/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_such_type {
    ($($get:ident, $set:ident: $t:ty, $type_name:literal $(, $sizes:ident)?;)*) => {$(
        $crate::__fmi3_no_such_type!(@one $get, Get, mut $t, $type_name $(, $sizes)?);
        $crate::__fmi3_no_such_type!(@one $set, Set, const $t, $type_name $(, $sizes)?);
    )*};
    (@one $name:ident, $direction:ident, $pointer:tt $t:ty, $type_name:literal $(, $sizes:ident)?) => {
        $crate::__fmi3_extern! {
            #[doc = concat!(stringify!($name), ": this FMU has no ", $type_name, " variables.")]
            fn $name(
                instance: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                $($sizes: *$pointer usize,)?
                _values: *$pointer $t,
                _n_values: usize,
            ) -> fmi3Status
                = api::no_such_type::<M>(instance, Call::$direction($type_name), $type_name, vr, nvr);
        }
    };
}
