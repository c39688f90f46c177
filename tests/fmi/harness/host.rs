//! The host's side of the FMI logger: the messages an instance sent, of either FMI version, and
//! the callbacks a test passes to fmi2Instantiate (FMI 3.0's logger is in [`super::fmi3`]).

use std::ffi::{c_char, c_void, CStr};
use std::sync::Mutex;

use fmi2::types::*;
use fmi3::types::fmi3Status;

/// The status type of an FMI version, as a host receives it.
pub trait Status: Copy + PartialEq + std::fmt::Debug {
    const ERROR: Self;
}
impl Status for fmi2Status {
    const ERROR: Self = fmi2Status::fmi2Error;
}
impl Status for fmi3Status {
    const ERROR: Self = fmi3Status::fmi3Error;
}

/// One message the FMU sent.
#[derive(Clone, Debug)]
pub struct Entry<S = fmi2Status> {
    /// The instance name passed (FMI 2.0; empty from FMI 3.0, whose logger has none).
    pub instance: String,
    pub status: S,
    pub category: String,
    /// The printf format passed: an FMI 2.0 FMU must always pass "%s" (empty from FMI 3.0).
    pub format: String,
    pub message: String,
}

/// The messages one instance sent.
#[derive(Debug)]
pub struct Log<S = fmi2Status>(pub Mutex<Vec<Entry<S>>>);

impl<S> Default for Log<S> {
    fn default() -> Self {
        Log(Mutex::default())
    }
}

impl<S: Status> Log<S> {
    pub fn entries(&self) -> Vec<Entry<S>> {
        self.0.lock().unwrap().clone()
    }
    pub fn clear(&self) {
        self.0.lock().unwrap().clear();
    }
    pub fn len(&self) -> usize {
        self.0.lock().unwrap().len()
    }
    /// Messages with this status, oldest first.
    pub fn with_status(&self, status: S) -> Vec<String> {
        self.entries()
            .into_iter()
            .filter(|e| e.status == status)
            .map(|e| e.message)
            .collect()
    }
    /// The last error message; panics if there is none.
    pub fn last_error(&self) -> String {
        self.with_status(S::ERROR)
            .pop()
            .expect("an error message was logged")
    }
}

/// A string the FMU passed.
pub(super) fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        // SAFETY: the FMU passes NUL-terminated strings.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

extern "C" fn capture(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    message: fmi2String,
) {
    // SAFETY: env is the &Log given in `callbacks`, alive as long as the instance.
    let log = unsafe { &*(env as *const Log<fmi2Status>) };
    log.0.lock().unwrap().push(Entry {
        instance: text(instance),
        status,
        category: text(category),
        format: text(format),
        message: text(message),
    });
}

/// Callbacks that log into `log`. The C logger is variadic; this FMU always passes exactly
/// `"%s"` and one string, which on x86-64 and AArch64 Linux arrive in the same registers as the
/// six arguments of `capture`.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    type Capture = extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        fmi2String,
    );
    // SAFETY: see above; both are one function pointer wide.
    let logger =
        unsafe { std::mem::transmute::<Option<Capture>, fmi2CallbackLogger>(Some(capture)) };
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}
