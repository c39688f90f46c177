//! FMU states: in memory (a clone of the instance's [`Core`]) and serialized, in a versioned,
//! self-checking byte format:
//!
//! | bytes        | content                                                        |
//! |--------------|----------------------------------------------------------------|
//! | 0..8         | magic `FMI2STAT`                                               |
//! | 8..10        | format version, u16 little-endian ([`FORMAT_VERSION`])         |
//! | 10..12       | reserved, 0                                                    |
//! | 12..20       | body length n, u64 little-endian                               |
//! | 20..20+n     | body: postcard of the GUID, lifecycle state, time keeping and the model's [`FmuModel::Snapshot`] |
//! | 20+n..24+n   | CRC-32 (IEEE) of bytes 0..20+n, u32 little-endian              |
//!
//! Restoring checks all of it, in this order, and then the model's own validation; a refusal
//! names the first check that failed and leaves the instance unchanged. f64 values travel as
//! their exact bits, so a restored instance continues bit-identically.

use serde::{Deserialize, Serialize};

use super::error::Fault;
use super::instance::{Core, StepGrid};
use super::machine::MachineState;
use super::model::{Experiment, FmuModel};

/// First bytes of every serialized state.
pub const MAGIC: [u8; 8] = *b"FMI2STAT";
/// The byte format written and the only one read.
pub const FORMAT_VERSION: u16 = 1;
/// Magic, version, reserved, body length.
pub const HEADER_LEN: usize = 20;
/// CRC-32.
pub const TRAILER_LEN: usize = 4;

/// Tag at the start of every in-memory FMU state.
pub const STATE_MAGIC: u64 = u64::from_le_bytes(*b"FMI2SAVE");

/// What an fmi2FMUstate points to (`repr(C)`, tag first, like [`super::instance::Instance`]).
#[repr(C)]
pub struct SavedState<M: FmuModel> {
    magic: u64,
    /// GUID of the FMU that saved it.
    pub guid: &'static str,
    /// The saved instance.
    pub core: Core<M>,
}

impl<M: FmuModel> SavedState<M> {
    /// Saves a copy of `core`.
    pub fn new(core: Core<M>) -> SavedState<M> {
        SavedState {
            magic: STATE_MAGIC,
            guid: M::info().guid,
            core,
        }
    }

    /// Whether the tag and the GUID are this model's (best effort, like [`super::instance::Instance::magic_ok`]).
    pub fn is_ours(&self) -> bool {
        self.magic == STATE_MAGIC && self.guid == M::info().guid
    }

    /// Clears the tag before the memory is freed.
    pub fn clear_magic(&mut self) {
        self.magic = 0;
    }
}

#[derive(Serialize, Deserialize)]
struct Body<S> {
    guid: String,
    state: u16,
    experiment: Experiment,
    time: f64,
    grid: Option<StepGrid>,
    terminated: bool,
    last_successful_time: f64,
    model: S,
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), as in zip and PNG.
pub fn crc32(bytes: &[u8]) -> u32 {
    const TABLE: [u32; 256] = {
        let mut table = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut k = 0;
            while k < 8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
                k += 1;
            }
            table[i] = c;
            i += 1;
        }
        table
    };
    let mut crc = !0u32;
    for b in bytes {
        crc = TABLE[((crc ^ u32::from(*b)) & 0xFF) as usize] ^ (crc >> 8);
    }
    !crc
}

/// The serialized form of a saved core.
pub fn serialize<M: FmuModel>(core: &Core<M>) -> Result<Vec<u8>, Fault> {
    let body = Body {
        guid: M::info().guid.to_string(),
        state: core.state.bit(),
        experiment: core.experiment,
        time: core.time,
        grid: core.grid,
        terminated: core.terminated,
        last_successful_time: core.last_successful_time,
        model: core.model.snapshot(),
    };
    let body = postcard::to_allocvec(&body)
        .map_err(|e| Fault::BadState(format!("cannot serialize: {e}")))?;
    let mut bytes = Vec::with_capacity(HEADER_LEN + body.len() + TRAILER_LEN);
    bytes.extend_from_slice(&MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&0u16.to_le_bytes());
    bytes.extend_from_slice(&(body.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&body);
    let crc = crc32(&bytes);
    bytes.extend_from_slice(&crc.to_le_bytes());
    Ok(bytes)
}

/// Reads a serialized state back, refusing anything that is not exactly what [`serialize`] wrote
/// for this model.
pub fn deserialize<M: FmuModel>(bytes: &[u8]) -> Result<Core<M>, Fault> {
    let refuse = |why: String| Err(Fault::BadState(why));
    let min = HEADER_LEN + TRAILER_LEN;
    if bytes.is_empty() {
        return refuse("the byte string is empty".into());
    }
    if bytes.len() < min {
        return refuse(format!(
            "truncated: {} bytes, a serialized state has at least {min}",
            bytes.len()
        ));
    }
    if bytes[0..8] != MAGIC {
        return refuse(format!(
            "not a serialized FMU state of this FMU: starts with {:02x?} instead of \"FMI2STAT\"",
            &bytes[0..8]
        ));
    }
    let version = u16::from_le_bytes([bytes[8], bytes[9]]);
    if version != FORMAT_VERSION {
        return refuse(format!(
            "format version {version}; this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let reserved = u16::from_le_bytes([bytes[10], bytes[11]]);
    if reserved != 0 {
        return refuse(format!("reserved header field is {reserved}, must be 0"));
    }
    let mut len = [0u8; 8];
    len.copy_from_slice(&bytes[12..20]);
    let body_len = u64::from_le_bytes(len);
    let expected = (body_len as u128) + (HEADER_LEN + TRAILER_LEN) as u128;
    if expected != bytes.len() as u128 {
        return refuse(format!(
            "length mismatch: the header announces a {body_len}-byte body ({expected} bytes in all) but {} bytes were given (truncated or with trailing bytes)",
            bytes.len()
        ));
    }
    let crc_at = bytes.len() - TRAILER_LEN;
    let stored = u32::from_le_bytes([
        bytes[crc_at],
        bytes[crc_at + 1],
        bytes[crc_at + 2],
        bytes[crc_at + 3],
    ]);
    let computed = crc32(&bytes[..crc_at]);
    if stored != computed {
        return refuse(format!(
            "checksum mismatch (stored {stored:08x}, computed {computed:08x}): the bytes were altered"
        ));
    }
    let (body, rest): (Body<M::Snapshot>, &[u8]) =
        match postcard::take_from_bytes(&bytes[HEADER_LEN..crc_at]) {
            Ok(x) => x,
            Err(e) => return refuse(format!("the body does not decode: {e}")),
        };
    if !rest.is_empty() {
        return refuse(format!("{} undecoded bytes after the body", rest.len()));
    }
    let guid = M::info().guid;
    if body.guid != guid {
        return refuse(format!(
            "saved by an FMU with GUID {}; this FMU's GUID is {guid}",
            body.guid
        ));
    }
    let state = match MachineState::from_bit(body.state) {
        Some(s) if s != MachineState::Error => s,
        _ => {
            return refuse(format!(
                "lifecycle state code {} is not a state a saved FMU can be in",
                body.state
            ))
        }
    };
    let finite = [
        body.time,
        body.last_successful_time,
        body.experiment.start_time,
    ];
    if finite.iter().any(|t| !t.is_finite()) {
        return refuse("a time in the state is not finite".into());
    }
    let model = M::from_snapshot(body.model).map_err(|e| Fault::BadState(e.0))?;
    Ok(Core {
        state,
        model,
        experiment: body.experiment,
        time: body.time,
        grid: body.grid,
        dirty: true,
        terminated: body.terminated,
        last_successful_time: body.last_successful_time,
    })
}

#[cfg(test)]
mod tests {
    use super::crc32;

    #[test]
    fn crc32_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }
}
