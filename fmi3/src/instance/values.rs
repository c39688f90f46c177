//! What FMI 3.0's value functions add to the shared getters and setters
//! ([`fmu_core::instance::Instance::get_scalars`], [`fmu_core::instance::Instance::set_scalars`]):
//! fmi3GetFloat64 of arrays and of the independent variable, and how each FMI 3.0 type maps to the
//! model's Real, Integer and Boolean values.

use fmu_core::model::all_or_nothing;
use fmu_core::{Fault, FmuModel, ModelFault, Refusal, Status, TableRow};

use super::Instance;
use crate::model::Fmi3Model;
use crate::types::fmi3ValueReference;
use crate::variable::{Causality, Kind, Variable};

/// fmi3GetFloat64 (arrays write all their elements, in order).
pub(super) fn get_float64<M: Fmi3Model>(
    instance: &mut Instance<M>,
    vrs: &[fmi3ValueReference],
    values: &mut [f64],
) -> Result<Status, Fault> {
    let table = M::info3().variables;
    if let Some(remembered) = instance.prepare_get(table, vrs, Kind::Float64, values.len())? {
        // Scalars only, one value each, their references checked; all of them the model's
        // values unless one is the time.
        if remembered.independent {
            let rows = instance.remembered_rows(remembered);
            for (v, out) in rows.zip(values.iter_mut()) {
                *out = scalar(instance, v)?;
            }
        } else {
            for (vr, out) in vrs.iter().zip(values.iter_mut()) {
                *out = instance.core.model.get_real(*vr)?;
            }
        }
        return Ok(Status::Ok);
    }
    let mut at = 0;
    for vr in vrs {
        let v = M::info3().lookup(*vr, Kind::Float64)?;
        let n = instance.size_of(v)?;
        let out = &mut values[at..at + n];
        if v.dimension.is_some() {
            instance.core.model.get_float64_array(*vr, out)?;
        } else {
            out[0] = scalar(instance, v)?;
        }
        at += n;
    }
    Ok(Status::Ok)
}

/// The value of a scalar Float64: the independent variable is the instance's time. Inlined
/// into the read loops, like the model's `get_real` (every output is read at every step).
#[inline(always)]
fn scalar<M: Fmi3Model>(instance: &Instance<M>, v: &Variable) -> Result<f64, ModelFault> {
    if v.causality == Causality::Independent {
        Ok(instance.core.time)
    } else {
        instance.core.model.get_real(v.value_reference)
    }
}

/// fmi3GetUInt64: structural parameters, which the model keeps as non-negative Integers.
pub fn read_uint64<M: FmuModel>(model: &M, vr: fmi3ValueReference) -> Result<u64, ModelFault> {
    let n = model.get_integer(vr)?;
    u64::try_from(n).map_err(|_| ModelFault::new(format!("vr {vr} holds {n} < 0")))
}

/// fmi3GetBoolean: fmi3True = 1, fmi3False = 0.
pub fn read_boolean<M: FmuModel>(model: &M, vr: fmi3ValueReference) -> Result<u8, ModelFault> {
    model.get_boolean(vr).map(u8::from)
}

/// fmi3SetFloat64's check of each value: finite and inside min/max.
#[inline]
pub fn check_float64(v: &'static Variable, x: f64) -> Result<(), Fault> {
    #[cfg(feature = "panic-test")]
    if x == crate::PANIC_TEST_VALUE {
        panic!(
            "panic-test: {} = {x} provoked a panic inside fmi3SetFloat64",
            v.name
        );
    }
    v.check_float(x)
}

/// fmi3SetInt32's check: inside min/max.
pub fn check_int32(v: &'static Variable, x: i32) -> Result<(), Fault> {
    v.check_range(f64::from(x))
}

/// fmi3SetUInt64's check: inside the model's Integer, then inside min/max.
pub fn check_uint64(v: &'static Variable, x: u64) -> Result<(), Fault> {
    let as_integer = i32::try_from(x).map_err(|_| {
        let (value, limit) = (x.to_string(), format!("[0, {}]", i32::MAX));
        Fault::variable(v, Refusal::OutOfRange { value, limit })
    })?;
    v.check_range(f64::from(as_integer))
}

/// fmi3SetUInt64 of checked values (each fits an i32), all or nothing.
pub fn write_uint64<M: FmuModel>(
    model: &mut M,
    vrs: &[fmi3ValueReference],
    values: &[u64],
) -> Result<(), ModelFault> {
    all_or_nothing(model, vrs, values, |m, vr, x| m.set_integer(vr, x as i32))
}

/// fmi3SetBoolean (any non-zero byte is true), all or nothing.
pub fn write_boolean<M: FmuModel>(
    model: &mut M,
    vrs: &[fmi3ValueReference],
    values: &[u8],
) -> Result<(), ModelFault> {
    all_or_nothing(model, vrs, values, |m, vr, b| m.set_boolean(vr, b != 0))
}
