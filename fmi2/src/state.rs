//! FMU states: the shared [`fmu_core::saved`] in-memory states and byte format, with this glue's
//! magic [`MAGIC`] (`FMI2STAT`) and the GUID as the FMU's identity.
//!
//! Restoring checks the framing, then the body, then the model's own validation; a refusal names
//! the first check that failed and leaves the instance unchanged. f64 values travel as their exact
//! bits, so a restored instance continues bit-identically.

pub use fmu_core::state_format::{crc32, frame, FORMAT_VERSION, HEADER_LEN, TRAILER_LEN};
use fmu_core::{Fault, FmuModel};

use crate::instance::{Core, Fmi2};

/// First bytes of every serialized state of this glue.
pub const MAGIC: [u8; 8] = *b"FMI2STAT";

/// Tag at the start of every in-memory FMU state.
pub const STATE_MAGIC: u64 = u64::from_le_bytes(*b"FMI2SAVE");

/// What an fmi2FMUstate points to.
pub type SavedState<M> = fmu_core::saved::SavedState<Fmi2, M>;

/// The serialized form of a saved core.
pub fn serialize<M: FmuModel>(core: &Core<M>) -> Result<Vec<u8>, Fault> {
    fmu_core::saved::serialize::<Fmi2, M>(M::info().guid, core)
}

/// Reads a serialized state back, refusing anything that is not exactly what [`serialize`] wrote
/// for this model.
pub fn deserialize<M: FmuModel>(bytes: &[u8]) -> Result<Core<M>, Fault> {
    fmu_core::saved::deserialize::<Fmi2, M>(M::info().guid, bytes)
}
