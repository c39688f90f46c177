//! The FMI 3.0 host of the fmi3_* suites: instantiates the bearing through its exported fmi3*
//! functions (the same C symbols an importer resolves), captures its log messages in the
//! harness's [`Log`] and wraps the calls the tests make. FMI 3.0's value functions take nValues
//! and report more from a step, so [`Fmu3`] stands beside the FMI 2.0 [`super::Fmu`].

use std::ffi::{c_void, CString};
use std::ptr;

use bearing::fmu::variables::INSTANTIATION_TOKEN;
use bearing::fmu::*;
pub use fmi3::types::*;

use super::host::text;
pub use super::host::{Entry, Log as HostLog};

pub const OK: fmi3Status = fmi3Status::fmi3OK;
pub const ERROR: fmi3Status = fmi3Status::fmi3Error;

/// 12 kHz, the CWRU sampling rate: the usual communication step \[s\].
pub const H: f64 = super::H;

/// The messages of one FMI 3.0 instance.
pub type Log = HostLog<fmi3Status>;

/// The host's fmi3LogMessageCallback: the environment is the instance's `Log`.
pub unsafe extern "C" fn log_message(
    environment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: every instance of this harness passes a pointer to its boxed Log.
    let log = unsafe { &*environment.cast::<Log>() };
    log.0.lock().unwrap().push(Entry {
        instance: String::new(),
        status,
        category: text(category),
        format: String::new(),
        message: text(message),
    });
}

/// What fmi3DoStep reported.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub status: fmi3Status,
    pub event_handling_needed: bool,
    pub terminate: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// An exported fmi3Get<Type>.
pub type Getter<T> =
    unsafe extern "C" fn(fmi3Instance, *const u32, usize, *mut T, usize) -> fmi3Status;
/// An exported fmi3Set<Type>.
pub type Setter<T> =
    unsafe extern "C" fn(fmi3Instance, *const u32, usize, *const T, usize) -> fmi3Status;

/// One instance of the bearing; freed on drop.
pub struct Fmu3 {
    pub c: fmi3Instance,
    pub log: Box<Log>,
}

// The instance is used from one thread at a time (moved into worker threads by the tests).
unsafe impl Send for Fmu3 {}

pub fn instantiate(
    name: &str,
    token: &str,
    logging_on: bool,
    event_mode_used: bool,
    log: &Log,
) -> fmi3Instance {
    let name = CString::new(name).unwrap();
    let token = CString::new(token).unwrap();
    // SAFETY: valid strings and a logger with a Log as its environment.
    unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            fmi3False,
            u8::from(logging_on),
            u8::from(event_mode_used),
            fmi3False,
            ptr::null(),
            0,
            (log as *const Log).cast_mut().cast::<c_void>(),
            Some(log_message),
            None,
        )
    }
}

impl Fmu3 {
    /// An instance with debug logging on.
    pub fn new() -> Fmu3 {
        Fmu3::with(true).expect("instantiation")
    }

    /// An instance, or the log of the refusal.
    pub fn with(logging_on: bool) -> Result<Fmu3, Box<Log>> {
        let log = Box::<Log>::default();
        let c = instantiate("bearing", INSTANTIATION_TOKEN, logging_on, false, &log);
        if c.is_null() {
            Err(log)
        } else {
            Ok(Fmu3 { c, log })
        }
    }

    /// Instantiated, initialized at `start` (no tolerance, optional stop time): Step Mode.
    pub fn initialized(start: f64, stop: Option<f64>) -> Fmu3 {
        let f = Fmu3::new();
        assert_eq!(f.enter_init(None, start, stop), OK);
        assert_eq!(f.exit_init(), OK, "{:?}", f.log.entries());
        f
    }

    pub fn enter_init(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe {
            fmi3EnterInitializationMode(
                self.c,
                u8::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                u8::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn exit_init(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { fmi3ExitInitializationMode(self.c) }
    }
    pub fn enter_configuration(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { fmi3EnterConfigurationMode(self.c) }
    }
    pub fn exit_configuration(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { fmi3ExitConfigurationMode(self.c) }
    }
    pub fn terminate(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { fmi3Terminate(self.c) }
    }
    pub fn reset(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { fmi3Reset(self.c) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> Step {
        let (mut event, mut terminate, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        // SAFETY: a live instance and four writable out-parameters.
        let status = unsafe {
            fmi3DoStep(
                self.c,
                t,
                h,
                fmi3True,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        Step {
            status,
            event_handling_needed: event != 0,
            terminate: terminate != 0,
            early_return: early != 0,
            last_successful_time: last,
        }
    }

    /// fmi3Get<Type> of `vrs` with nValues = `n`, the values first filled with `fill`.
    pub fn get<T: Clone>(
        &self,
        getter: Getter<T>,
        vrs: &[u32],
        n: usize,
        fill: T,
    ) -> (fmi3Status, Vec<T>) {
        let mut values = vec![fill; n];
        // SAFETY: arrays of the given lengths.
        let s = unsafe { getter(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), n) };
        (s, values)
    }
    /// fmi3Set<Type> of `vrs` to `values` (nValues = their count).
    pub fn set<T>(&self, setter: Setter<T>, vrs: &[u32], values: &[T]) -> fmi3Status {
        // SAFETY: arrays of the given lengths.
        unsafe {
            setter(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// fmi3GetFloat64 with nValues = `n`.
    pub fn get_f64_n(&self, vrs: &[u32], n: usize) -> (fmi3Status, Vec<f64>) {
        self.get(fmi3GetFloat64, vrs, n, f64::NAN)
    }
    /// fmi3GetFloat64 of scalars.
    pub fn f64s(&self, vrs: &[u32]) -> Vec<f64> {
        let (s, v) = self.get_f64_n(vrs, vrs.len());
        assert_eq!(s, OK, "fmi3GetFloat64 {vrs:?}: {:?}", self.log.entries());
        v
    }
    pub fn f64(&self, vr: u32) -> f64 {
        self.f64s(&[vr])[0]
    }
    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        self.set(fmi3SetFloat64, vrs, values)
    }
    pub fn get_i32(&self, vrs: &[u32]) -> (fmi3Status, Vec<i32>) {
        self.get(fmi3GetInt32, vrs, vrs.len(), i32::MIN)
    }
    pub fn set_i32(&self, vrs: &[u32], values: &[i32]) -> fmi3Status {
        self.set(fmi3SetInt32, vrs, values)
    }
    pub fn get_u64(&self, vrs: &[u32]) -> (fmi3Status, Vec<u64>) {
        self.get(fmi3GetUInt64, vrs, vrs.len(), u64::MAX)
    }
    pub fn set_u64(&self, vrs: &[u32], values: &[u64]) -> fmi3Status {
        self.set(fmi3SetUInt64, vrs, values)
    }
    pub fn get_bool(&self, vrs: &[u32]) -> (fmi3Status, Vec<bool>) {
        let (s, values) = self.get(fmi3GetBoolean, vrs, vrs.len(), 9u8);
        (s, values.iter().map(|b| *b != 0).collect())
    }
    pub fn set_bool(&self, vrs: &[u32], values: &[bool]) -> fmi3Status {
        let bytes: Vec<u8> = values.iter().map(|b| u8::from(*b)).collect();
        self.set(fmi3SetBoolean, vrs, &bytes)
    }

    /// Asserts that `status` is fmi3Error with a logged message containing `needle`; returns it.
    pub fn refused(&self, status: fmi3Status, needle: &str) -> String {
        assert_eq!(status, ERROR, "{:?}", self.log.entries());
        let message = self.log.last_error();
        assert!(
            message.contains(needle),
            "message lacks {needle:?}: {message}"
        );
        message
    }

    /// `steps` steps of [`H`] from step `from_step`: the bits of the Real outputs after each.
    pub fn output_bits(&self, from_step: usize, steps: usize) -> Vec<u64> {
        let mut bits = Vec::new();
        for k in from_step..from_step + steps {
            assert_eq!(self.do_step(k as f64 * H, H).status, OK);
            bits.extend(self.f64s(&REAL_OUTPUTS).iter().map(|x| x.to_bits()));
        }
        bits
    }

    pub fn get_state(&self) -> fmi3FMUState {
        let mut s: fmi3FMUState = ptr::null_mut();
        // SAFETY: a live instance and a writable slot.
        assert_eq!(unsafe { fmi3GetFMUState(self.c, &mut s) }, OK);
        s
    }
    pub fn set_state(&self, s: fmi3FMUState) -> fmi3Status {
        // SAFETY: a state of this FMU.
        unsafe { fmi3SetFMUState(self.c, s) }
    }
    pub fn free_state(&self, mut s: fmi3FMUState) {
        // SAFETY: a state of this FMU, given up here.
        assert_eq!(unsafe { fmi3FreeFMUState(self.c, &mut s) }, OK);
        assert!(s.is_null());
    }
    pub fn serialize(&self, s: fmi3FMUState) -> Vec<u8> {
        let mut size = 0usize;
        // SAFETY: a state of this FMU and writable buffers of the announced size.
        unsafe {
            assert_eq!(fmi3SerializedFMUStateSize(self.c, s, &mut size), OK);
            let mut bytes = vec![0u8; size];
            assert_eq!(
                fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), size),
                OK
            );
            bytes
        }
    }
    /// A new state from bytes, or the status of the refusal.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi3FMUState, fmi3Status> {
        let mut s: fmi3FMUState = ptr::null_mut();
        // SAFETY: a byte array of the given length and a writable slot.
        let status =
            unsafe { fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s) };
        if status == OK {
            Ok(s)
        } else {
            assert!(s.is_null(), "a refused deserialization wrote *FMUState");
            Err(status)
        }
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: the instance from fmi3InstantiateCoSimulation, freed once.
        unsafe { fmi3FreeInstance(self.c) }
    }
}
