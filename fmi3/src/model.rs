//! What an FMI 3.0 model adds to the shared model trait: its FMI 3.0 variable table and the
//! values of its array variables.

use crate::types::fmi3ValueReference;
use crate::variable::ModelInfo;
use fmu_core::{FmuModel, ModelFault};

/// A model behind the FMI 3.0 glue: the shared [`FmuModel`] (start values, get/set of scalars,
/// initialization, steps, snapshots) plus the FMI 3.0 interface.
pub trait Fmi3Model: FmuModel {
    /// The FMI 3.0 interface generated from modelDescription/variables.toml.
    fn info3() -> &'static ModelInfo;

    /// Writes the elements of a Float64 array variable; `values.len()` is the array's current
    /// size (the value of its structural parameter), checked by the glue. Read only after
    /// [`FmuModel::calculate_values`], like every calculated value.
    fn get_float64_array(
        &self,
        vr: fmi3ValueReference,
        values: &mut [f64],
    ) -> Result<(), ModelFault>;
}
