//! FMU states: the shared [`fmu_core::saved`] in-memory states and byte format (the framing of
//! `fmu_core::state_format`, as the FMI 2.0 glue's), with this glue's magic and the
//! instantiationToken as the FMU's identity:
//!
//! | bytes        | content                                                        |
//! |--------------|----------------------------------------------------------------|
//! | 0..8         | magic `FMI3STAT`                                               |
//! | 8..10        | format version, u16 little-endian ([`FORMAT_VERSION`])         |
//! | 10..12       | reserved, 0                                                    |
//! | 12..20       | body length n, u64 little-endian                               |
//! | 20..20+n     | body: postcard of the instantiation token, lifecycle state, time keeping and the model's snapshot |
//! | 20+n..24+n   | CRC-32 (IEEE) of bytes 0..20+n, u32 little-endian              |
//!
//! Restoring checks all of it, in this order, then the model's own validation; a refusal names
//! the first check that failed and leaves the instance unchanged. f64 values travel as their exact
//! bits, so a restored instance continues bit-identically.

pub use fmu_core::state_format::FORMAT_VERSION;

/// What an fmi3FMUState points to.
pub type SavedState<M> = fmu_core::saved::SavedState<crate::instance::Fmi3, M>;

/// First bytes of every serialized state.
pub const MAGIC: [u8; 8] = *b"FMI3STAT";

/// Tag at the start of every in-memory FMU state.
pub const STATE_MAGIC: u64 = u64::from_le_bytes(*b"FMI3SAVE");
