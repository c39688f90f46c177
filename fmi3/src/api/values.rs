//! The fmi3Get/fmi3Set functions and the variable dependencies.

use fmu_core::{Fault, Status};

use super::ffi::{api, slice, slice_mut, with_instance};
use crate::instance::{self, Fmi3Instance};
use crate::machine::Call;
use crate::model::Fmi3Model;
use crate::types::*;
use crate::variable::Kind;

api! {
    /// fmi3GetFloat64 (arrays write all their elements, in order).
    fn get_float64(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Float64, n_values: usize) = Get("Float64") |i, _call|
        i.get_float64(slice(vr, nvr, "valueReferences[]")?, slice_mut(values, n_values, "values[]")?);
    /// fmi3GetInt32.
    fn get_int32(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Int32, n_values: usize) = Get("Int32") |i, _call|
        i.get_scalars(M::info3().variables, slice(vr, nvr, "valueReferences[]")?, slice_mut(values, n_values, "values[]")?, Kind::Int32, M::get_integer);
    /// fmi3GetUInt64 (structural parameters).
    fn get_uint64(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3UInt64, n_values: usize) = Get("UInt64") |i, _call|
        i.get_scalars(M::info3().variables, slice(vr, nvr, "valueReferences[]")?, slice_mut(values, n_values, "values[]")?, Kind::UInt64, instance::read_uint64);
    /// fmi3GetBoolean (fmi3True = 1, fmi3False = 0).
    fn get_boolean(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Boolean, n_values: usize) = Get("Boolean") |i, _call|
        i.get_scalars(M::info3().variables, slice(vr, nvr, "valueReferences[]")?, slice_mut(values, n_values, "values[]")?, Kind::Boolean, instance::read_boolean);
    /// fmi3SetFloat64: finite, inside min/max, settable in this state; all or nothing.
    fn set_float64(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Float64, n_values: usize) = Set("Float64") |i, call|
        i.set_scalars(call, M::info3().variables, (slice(vr, nvr, "valueReferences[]")?, slice(values, n_values, "values[]")?), Kind::Float64, instance::check_float64, M::set_reals);
    /// fmi3SetInt32: inside min/max, settable in this state; all or nothing.
    fn set_int32(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Int32, n_values: usize) = Set("Int32") |i, call|
        i.set_scalars(call, M::info3().variables, (slice(vr, nvr, "valueReferences[]")?, slice(values, n_values, "values[]")?), Kind::Int32, instance::check_int32, M::set_integers);
    /// fmi3SetUInt64 (structural parameters; their max keeps them inside the model's Integer).
    fn set_uint64(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3UInt64, n_values: usize) = Set("UInt64") |i, call|
        i.set_scalars(call, M::info3().variables, (slice(vr, nvr, "valueReferences[]")?, slice(values, n_values, "values[]")?), Kind::UInt64, instance::check_uint64, instance::write_uint64);
    /// fmi3SetBoolean (any non-zero byte is true); all or nothing.
    fn set_boolean(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Boolean, n_values: usize) = Set("Boolean") |i, call|
        i.set_scalars(call, M::info3().variables, (slice(vr, nvr, "valueReferences[]")?, slice(values, n_values, "values[]")?), Kind::Boolean, |_, _| Ok(()), instance::write_boolean);
}

/// fmi3Get/Set of a type no variable of this FMU has (Float32, Int8, ..., String, Binary): an
/// empty call succeeds, any value reference is refused with what it is instead.
///
/// # Safety
/// See the module documentation; `values` is not touched.
pub unsafe fn no_such_type<M: Fmi3Model>(
    c: fmi3Instance,
    call: Call,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, call, |_| {
            let vrs = slice(vr, nvr, "valueReferences[]")?;
            match vrs.first() {
                None => Ok(Status::Ok),
                Some(v) => Err(M::info3()
                    .lookup(*v, Kind::Other(type_name))
                    .err()
                    .unwrap_or(Fault::Unsupported("this variable type"))),
            }
        })
    }
}

/// fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies: the dependency
/// information is not provided (providesPerElementDependencies = false); the outputs of
/// modelDescription.xml list no dependencies, which means they may depend on every input.
///
/// # Safety
/// See the module documentation.
pub unsafe fn variable_dependencies<M: Fmi3Model>(
    c: fmi3Instance,
    call: Call,
    vr: fmi3ValueReference,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, call, |_| {
            // Name what is wrong with the reference first, if anything.
            if !M::info3().variables.iter().any(|v| v.value_reference == vr) {
                return Err(Fault::invalid(
                    "valueReference",
                    vr,
                    "is not a value reference of this FMU",
                ));
            }
            Err(Fault::Unsupported(
                "per-element dependencies (providesPerElementDependencies = false; every output may depend on every input)",
            ))
        })
    }
}
