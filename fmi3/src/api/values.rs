//! The fmi3Get/fmi3Set functions and the variable dependencies.

use fmu_core::{Fault, Status};

use super::{slice, slice_mut, with_instance};
use crate::instance::{self, Fmi3Instance, Instance};
use crate::machine::Call;
use crate::model::Fmi3Model;
use crate::types::*;
use crate::variable::Kind;

/// fmi3Get{type}: the host's arrays as slices, then `get`.
///
/// # Safety
/// As [`with_instance`]; `vr` points to `nvr` elements and `values` to `n_values` (or the
/// count is 0).
unsafe fn get_values<M: Fmi3Model, T>(
    c: fmi3Instance,
    type_name: &'static str,
    (vr, nvr, values, n_values): (*const fmi3ValueReference, usize, *mut T, usize),
    get: impl FnOnce(&mut Instance<M>, &[fmi3ValueReference], &mut [T]) -> Result<Status, Fault>,
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, Call::Get(type_name), |instance| {
            let vrs = slice(vr, nvr, "valueReferences[]")?;
            let values = slice_mut(values, n_values, "values[]")?;
            get(instance, vrs, values)
        })
    }
}

/// fmi3Set{type}: the host's arrays as slices, logged (category logCalls), then `set`.
///
/// # Safety
/// As [`get_values`].
unsafe fn set_values<M: Fmi3Model, T: std::fmt::Debug>(
    c: fmi3Instance,
    type_name: &'static str,
    (vr, nvr, values, n_values): (*const fmi3ValueReference, usize, *const T, usize),
    set: impl FnOnce(&mut Instance<M>, &[fmi3ValueReference], &[T]) -> Result<Status, Fault>,
) -> fmi3Status {
    let call = Call::Set(type_name);
    // SAFETY: as the caller guarantees.
    unsafe {
        with_instance::<M>(c, call, |instance| {
            let vrs = slice(vr, nvr, "valueReferences[]")?;
            let values = slice(values, n_values, "values[]")?;
            instance.log_call(call, || format!("vr={vrs:?}, values={values:?}"));
            set(instance, vrs, values)
        })
    }
}

/// One fmi3Get{type} or fmi3Set{type} function: through `get_values` or `set_values` into the
/// instance, with the model's FMI 3.0 table (`M::info3()`) and the variable type.
macro_rules! values {
    ($(#[$doc:meta])* $name:ident, $type_name:literal, $pointer:ty, $through:ident, $access:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: Fmi3Model>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: $pointer,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: as the caller guarantees.
            unsafe { $through(c, $type_name, (vr, nvr, values, n_values), $access) }
        }
    };
}

values!(/// fmi3GetFloat64 (arrays write all their elements, in order).
    get_float64, "Float64", *mut fmi3Float64, get_values,
    |i: &mut Instance<M>, vrs, values| i.get_float64(vrs, values));
values!(/// fmi3GetInt32.
    get_int32, "Int32", *mut fmi3Int32, get_values,
    |i: &mut Instance<M>, vrs, values| i.get_scalars(M::info3().variables, vrs, values, Kind::Int32, M::get_integer));
values!(/// fmi3GetUInt64 (structural parameters).
    get_uint64, "UInt64", *mut fmi3UInt64, get_values,
    |i: &mut Instance<M>, vrs, values| i.get_scalars(M::info3().variables, vrs, values, Kind::UInt64, instance::read_uint64));
values!(/// fmi3GetBoolean (fmi3True = 1, fmi3False = 0).
    get_boolean, "Boolean", *mut fmi3Boolean, get_values,
    |i: &mut Instance<M>, vrs, values| i.get_scalars(M::info3().variables, vrs, values, Kind::Boolean, instance::read_boolean));
values!(/// fmi3SetFloat64: finite, inside min/max, settable in this state; all or nothing.
    set_float64, "Float64", *const fmi3Float64, set_values,
    |i: &mut Instance<M>, vrs, values| i.set_scalars(M::info3().variables, (vrs, values), Kind::Float64, instance::check_float64, M::set_reals));
values!(/// fmi3SetInt32: inside min/max, settable in this state; all or nothing.
    set_int32, "Int32", *const fmi3Int32, set_values,
    |i: &mut Instance<M>, vrs, values| i.set_scalars(M::info3().variables, (vrs, values), Kind::Int32, instance::check_int32, M::set_integers));
values!(/// fmi3SetUInt64 (structural parameters; their max keeps them inside the model's Integer).
    set_uint64, "UInt64", *const fmi3UInt64, set_values,
    |i: &mut Instance<M>, vrs, values| i.set_scalars(M::info3().variables, (vrs, values), Kind::UInt64, instance::check_uint64, instance::write_uint64));
values!(/// fmi3SetBoolean (any non-zero byte is true); all or nothing.
    set_boolean, "Boolean", *const fmi3Boolean, set_values,
    |i: &mut Instance<M>, vrs, values| i.set_scalars(M::info3().variables, (vrs, values), Kind::Boolean, |_, _| Ok(()), instance::write_boolean));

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
