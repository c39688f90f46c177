//! FMU states of every version: in memory (a clone of the instance's [`Core`]) and serialized,
//! in the framing of [`crate::state_format`] with the version's magic and a body that is the
//! postcard encoding of the FMU's identity (FMI 2.0 GUID, FMI 3.0 instantiationToken), the
//! lifecycle state, the time keeping and the model's [`FmuModel::Snapshot`].
//!
//! Restoring checks the framing, then the body, then the model's own validation; a refusal names
//! the first check that failed and leaves the instance unchanged. f64 values travel as their exact
//! bits, so a restored instance continues bit-identically.

use serde::{Deserialize, Serialize};

use crate::categories::LOG_EVENTS;
use crate::fault::Fault;
use crate::fault::Status;
use crate::instance::{Core, Instance, State, Version};
use crate::machine::Function;
use crate::machine::Lifecycle;
use crate::model::{Experiment, FmuModel};
use crate::state_format::{frame, unframe};
use crate::time::StepGrid;

/// What an FMU state handle points to (`repr(C)`, tag first, like
/// [`crate::instance::Instance`]).
#[repr(C)]
pub struct SavedState<V: Version, M> {
    magic: u64,
    /// The identity of the FMU that saved it.
    pub identity: &'static str,
    /// The saved instance.
    pub core: Core<M, State<V>>,
}

impl<V: Version, M: FmuModel> SavedState<V, M> {
    /// Saves `core` of the FMU `identity`.
    pub fn new(identity: &'static str, core: Core<M, State<V>>) -> SavedState<V, M> {
        SavedState {
            magic: V::STATE_TAG,
            identity,
            core,
        }
    }

    /// Whether the tag and the identity are this FMU's (best effort, like
    /// [`crate::instance::Instance::magic_ok`]).
    pub fn is_ours(&self, identity: &str) -> bool {
        self.magic == V::STATE_TAG && self.identity == identity
    }

    /// Clears the tag before the memory is freed.
    pub fn clear_magic(&mut self) {
        self.magic = 0;
    }
}

#[derive(Serialize, Deserialize)]
struct Body<S> {
    identity: String,
    state: u16,
    experiment: Experiment,
    time: f64,
    grid: Option<StepGrid>,
    terminated: bool,
    last_successful_time: f64,
    model: S,
}

/// The serialized form of a saved core of the FMU `identity`.
pub fn serialize<V: Version, M: FmuModel>(
    identity: &str,
    core: &Core<M, State<V>>,
) -> Result<Vec<u8>, Fault> {
    let body = Body {
        identity: identity.to_string(),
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
    Ok(frame(&V::STATE_MAGIC, &body))
}

/// Reads a serialized state back, refusing anything that is not exactly what [`serialize`] wrote
/// for this model.
pub fn deserialize<V: Version, M: FmuModel>(
    identity: &str,
    bytes: &[u8],
) -> Result<Core<M, State<V>>, Fault> {
    let refuse = |why: String| Err(Fault::BadState(why));
    let body = unframe(&V::STATE_MAGIC, bytes).map_err(Fault::BadState)?;
    let (body, rest): (Body<M::Snapshot>, &[u8]) = match postcard::take_from_bytes(body) {
        Ok(x) => x,
        Err(e) => return refuse(format!("the body does not decode: {e}")),
    };
    if !rest.is_empty() {
        return refuse(format!("{} undecoded bytes after the body", rest.len()));
    }
    if body.identity != identity {
        let name = V::IDENTITY;
        return refuse(format!(
            "saved by an FMU with {name} {}; this FMU's {name} is {identity}",
            body.identity
        ));
    }
    let state = match State::<V>::from_bit(body.state) {
        Some(s) if Some(s) != V::NEVER_SAVED => s,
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
    let model = M::from_snapshot(body.model).map_err(|e| Fault::BadState(e.to_string()))?;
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

impl<V: Version, M: FmuModel> Instance<V, M> {
    /// GetFMUState: a copy of the instance's core, to keep in an FMU state.
    pub fn save(&self, call: V::Call) -> Core<M, State<V>> {
        let message = format!("{}: saved at t = {} s", call.name(), self.core.time);
        self.logger.log(Status::Ok, LOG_EVENTS, &message);
        self.core.clone()
    }

    /// SetFMUState: values, time and lifecycle state as saved (also the way out of an error).
    pub fn restore(&mut self, call: V::Call, saved: &SavedState<V, M>) -> Result<Status, Fault> {
        self.core = saved.core.clone();
        self.core.dirty = true;
        let message = format!(
            "{}: restored t = {} s, state {}",
            call.name(),
            self.core.time,
            self.core.state
        );
        self.logger.log(Status::Ok, LOG_EVENTS, &message);
        Ok(Status::Ok)
    }
}

impl<V: Version, M: FmuModel> Instance<V, M> {
    /// SerializedFMUStateSize, SerializeFMUState: the bytes of an FMU state of this FMU.
    pub fn serialize(&self, saved: &SavedState<V, M>) -> Result<Vec<u8>, Fault> {
        serialize::<V, M>(self.identity, &saved.core)
    }

    /// DeserializeFMUState: the core of serialized bytes of this FMU, every check passed.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Core<M, State<V>>, Fault> {
        deserialize::<V, M>(self.identity, bytes)
    }

    /// SerializeFMUState: the bytes of `saved`, when `size` is what `size_function`
    /// (SerializedFMUStateSize) returns for it.
    pub fn serialize_sized(
        &self,
        saved: &SavedState<V, M>,
        size: usize,
        size_function: V::Call,
    ) -> Result<Vec<u8>, Fault> {
        let bytes = self.serialize(saved)?;
        if size != bytes.len() {
            let reason = format!(
                "must be {}, the value {} returns for this state",
                bytes.len(),
                size_function.name()
            );
            return Err(Fault::invalid("size", size, reason));
        }
        Ok(bytes)
    }
}
