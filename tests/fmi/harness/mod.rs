//! The one FMI test harness: a host ([`host`]: callbacks and a captured log), the fake model
//! ([`fake`]), the function table a host calls through ([`functions`]), and [`Fmu`], one
//! instance driven through that table that can also look inside itself to prove that a refused
//! call changed nothing. Plus the shared tools: [`assert_refused`], the standard's table of
//! allowed calls ([`allowed`]), one seeded [`Rng`], [`env_or`] and a [`watchdog`]. The FMI 3.0
//! suites (tests/fmi3_*.rs) drive the bearing through [`fmi3::Fmu3`], with the same log.

#![allow(dead_code, unused_imports)] // the binaries outside tests/fmi/ use a part of it

pub mod fake;
pub mod fmi3;
pub mod functions;
pub mod host;

use std::ffi::CString;
use std::marker::PhantomData;
use std::ptr;

use bearing::fmu::variables::vr;
use bearing::fmu::{BearingFmu, REALISM_OUTPUTS, REAL_OUTPUTS};
use bearing::model::Outputs;
pub use fake::{arm, fake_vr, Fake, Other, FAKE_INFO, U_STEP_FAILS};
use fmi2::instance::Instance;
pub use fmi2::machine::MachineState;
pub use fmi2::types::*;
use fmi2::{FmuModel, Kind, Variable};
pub use functions::Functions;
pub use host::{callbacks, Entry, Log};

pub use fmi2Status::{
    fmi2Discard as DISCARD, fmi2Error as ERROR, fmi2OK as OK, fmi2Warning as WARNING,
};

/// 12 kHz, the CWRU sampling rate: the bearing's usual communication step \[s\].
pub const H: f64 = 1.0 / 12000.0;

/// A value reference no variable has.
pub const UNKNOWN_VR: fmi2ValueReference = 9999;

/// The bearing's Real outputs every run compares, in this order: the FMU's 17 Real outputs and
/// the calculated contact stiffness.
pub const OUTPUTS: [fmi2ValueReference; 18] = {
    let mut all = [vr::CONTACT_STIFFNESS; 18];
    let mut i = 0;
    while i < REAL_OUTPUTS.len() {
        all[i] = REAL_OUTPUTS[i];
        i += 1;
    }
    all
};

/// Every Real output of the bearing FMU: the paper model's 17, then the housing's and the
/// sensor's 3.
pub const ALL_REAL_OUTPUTS: [fmi2ValueReference; 20] = {
    let mut all = [0; 20];
    let mut i = 0;
    while i < 20 {
        all[i] = if i < 17 {
            REAL_OUTPUTS[i]
        } else {
            REALISM_OUTPUTS[i - 17]
        };
        i += 1;
    }
    all
};

/// The model core's outputs in the order of [`ALL_REAL_OUTPUTS`].
pub fn core_outputs(o: &Outputs) -> Vec<f64> {
    vec![
        o.x,
        o.y,
        o.vx,
        o.vy,
        o.ax,
        o.ay,
        o.contact_force_x,
        o.contact_force_y,
        o.contact_force,
        o.max_ball_load,
        o.defect_excitation,
        o.shaft_angle,
        o.cage_angle,
        o.bpfi,
        o.bpfo,
        o.ftf,
        o.bsf,
        o.housing_x,
        o.housing_y,
        o.sensor_acceleration,
    ]
}

/// FNV-1a over the bits of every value: equal hashes of two runs' outputs show equal bits.
pub fn output_hash<'a>(rows: impl Iterator<Item = &'a [f64]>) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325_u64;
    for v in rows.flatten() {
        for byte in v.to_bits().to_le_bytes() {
            h = (h ^ u64::from(byte)).wrapping_mul(0x100_0000_01b3);
        }
    }
    h
}

/// A model as a host sees it: through which functions it is called.
pub trait Hosted: FmuModel {
    fn functions() -> Functions {
        Functions::glue::<Self>()
    }
}

impl<const OTHER: bool> Hosted for Fake<OTHER> {}
impl Hosted for BearingFmu {
    fn functions() -> Functions {
        Functions::exports()
    }
}

/// One instance of model `M` with its own log; freed on drop.
pub struct Fmu<M: Hosted> {
    pub c: fmi2Component,
    pub log: Box<Log>,
    /// What this instance is called through.
    pub fns: Functions,
    _callbacks: Box<fmi2CallbackFunctions>,
    _model: PhantomData<M>,
}

// An instance may move between threads (never used by two at once).
unsafe impl<M: Hosted> Send for Fmu<M> {}

impl<M: Hosted> Fmu<M> {
    /// fmi2Instantiate for Co-Simulation as "test instance", debug logging off.
    pub fn new() -> Fmu<M> {
        Self::named("test instance")
    }

    pub fn named(name: &str) -> Fmu<M> {
        Self::with(name, M::info().guid, false)
            .unwrap_or_else(|log| panic!("fmi2Instantiate refused: {:?}", log.entries()))
    }

    /// fmi2Instantiate with this GUID; the log if the FMU refused.
    pub fn with(name: &str, guid: &str, logging_on: bool) -> Result<Fmu<M>, Box<Log>> {
        let log = Box::new(Log::default());
        let callbacks = Box::new(callbacks(&log));
        let fns = M::functions();
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            (fns.instantiate)(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///nonexistent/resources".as_ptr(),
                &*callbacks,
                fmi2False,
                logging_on as fmi2Boolean,
            )
        };
        if c.is_null() {
            return Err(log);
        }
        Ok(Fmu {
            c,
            log,
            fns,
            _callbacks: callbacks,
            _model: PhantomData,
        })
    }

    /// Instantiated, experiment set up (start 0, tolerance 1e-6, optional stop time), the given
    /// Reals set in initialization mode, initialized.
    pub fn initialized(stop: Option<f64>, reals: &[(fmi2ValueReference, f64)]) -> Fmu<M> {
        let f = Self::new();
        f.ok(f.setup(Some(1e-6), 0.0, stop), "fmi2SetupExperiment");
        f.ok(f.enter_init(), "fmi2EnterInitializationMode");
        for (r, x) in reals {
            f.ok(f.set_real(&[*r], &[*x]), "fmi2SetReal");
        }
        f.ok(f.exit_init(), "fmi2ExitInitializationMode");
        f
    }

    /// An instance in initialization mode (every parameter and input settable).
    pub fn in_init(name: &str) -> Fmu<M> {
        let f = Self::named(name);
        f.ok(f.setup(Some(1e-6), 0.0, None), "fmi2SetupExperiment");
        f.ok(f.enter_init(), "fmi2EnterInitializationMode");
        f
    }

    /// An initialized instance after `steps` steps of [`H`].
    pub fn stepped(name: &str, steps: usize) -> Fmu<M> {
        let f = Self::in_init(name);
        f.ok(f.exit_init(), "fmi2ExitInitializationMode");
        for k in 0..steps {
            f.ok(f.do_step(k as f64 * H, H), "fmi2DoStep");
        }
        f
    }

    /// After a refusal, fmi2Reset brings the instance back and it runs again.
    pub fn assert_recovers(&self) {
        self.ok(self.reset(), "fmi2Reset");
        assert_eq!(self.machine_state(), MachineState::Instantiated);
        self.ok(self.setup(Some(1e-6), 0.0, None), "setup after reset");
        self.ok(self.enter_init(), "enter after reset");
        self.ok(self.exit_init(), "exit after reset");
        self.ok(self.do_step(0.0, H), "a step after reset");
    }

    /// Runs `call` and asserts that it was refused and changed nothing ([`assert_refused`]);
    /// returns the message.
    pub fn refuses(
        &self,
        function: &str,
        needles: &[&str],
        call: impl FnOnce(&Self) -> fmi2Status,
    ) -> String {
        let before = self.fingerprint();
        let status = call(self);
        assert_refused(self, &before, status, function, needles)
    }

    /// Asserts fmi2OK, showing the log otherwise.
    pub fn ok(&self, status: fmi2Status, what: &str) {
        assert_eq!(status, OK, "{what}: {:?}", self.log.entries());
    }

    pub fn setup(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            (self.fns.setup_experiment)(
                self.c,
                tolerance.is_some() as i32,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&self) -> fmi2Status {
        unsafe { (self.fns.enter_initialization_mode)(self.c) }
    }
    pub fn exit_init(&self) -> fmi2Status {
        unsafe { (self.fns.exit_initialization_mode)(self.c) }
    }
    pub fn terminate(&self) -> fmi2Status {
        unsafe { (self.fns.terminate)(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        unsafe { (self.fns.reset)(self.c) }
    }
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.fns.do_step)(self.c, t, h, fmi2True) }
    }

    pub fn set_real(&self, r: &[fmi2ValueReference], x: &[f64]) -> fmi2Status {
        assert_eq!(r.len(), x.len());
        unsafe { (self.fns.set_real)(self.c, r.as_ptr(), r.len(), x.as_ptr()) }
    }
    pub fn set_integer(&self, r: &[fmi2ValueReference], x: &[i32]) -> fmi2Status {
        assert_eq!(r.len(), x.len());
        unsafe { (self.fns.set_integer)(self.c, r.as_ptr(), r.len(), x.as_ptr()) }
    }
    pub fn set_boolean(&self, r: &[fmi2ValueReference], x: &[i32]) -> fmi2Status {
        assert_eq!(r.len(), x.len());
        unsafe { (self.fns.set_boolean)(self.c, r.as_ptr(), r.len(), x.as_ptr()) }
    }
    pub fn get_real(&self, r: &[fmi2ValueReference]) -> (fmi2Status, Vec<f64>) {
        let mut x = vec![f64::NAN; r.len()];
        let s = unsafe { (self.fns.get_real)(self.c, r.as_ptr(), r.len(), x.as_mut_ptr()) };
        (s, x)
    }
    pub fn get_integer(&self, r: &[fmi2ValueReference]) -> (fmi2Status, Vec<i32>) {
        let mut x = vec![i32::MIN; r.len()];
        let s = unsafe { (self.fns.get_integer)(self.c, r.as_ptr(), r.len(), x.as_mut_ptr()) };
        (s, x)
    }
    pub fn get_boolean(&self, r: &[fmi2ValueReference]) -> (fmi2Status, Vec<i32>) {
        let mut x = vec![i32::MIN; r.len()];
        let s = unsafe { (self.fns.get_boolean)(self.c, r.as_ptr(), r.len(), x.as_mut_ptr()) };
        (s, x)
    }
    /// fmi2Set<Type> of one variable, `x` converted to its type.
    pub fn set_value(&self, v: &Variable, x: f64) -> fmi2Status {
        let r = [v.value_reference];
        match v.kind {
            Kind::Real => self.set_real(&r, &[x]),
            Kind::Integer => self.set_integer(&r, &[x as i32]),
            Kind::Boolean => self.set_boolean(&r, &[x as i32]),
            Kind::String => unreachable!("{}: no String variables", v.name),
        }
    }
    /// One Real, asserting fmi2OK.
    pub fn real(&self, r: fmi2ValueReference) -> f64 {
        let (s, x) = self.get_real(&[r]);
        self.ok(s, "fmi2GetReal");
        x[0]
    }

    /// fmi2GetFMUstate into a new state, asserting fmi2OK.
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = ptr::null_mut();
        self.ok(
            unsafe { (self.fns.get_fmu_state)(self.c, &mut state) },
            "fmi2GetFMUstate",
        );
        assert!(!state.is_null());
        state
    }
    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.fns.set_fmu_state)(self.c, state) }
    }
    /// fmi2FreeFMUstate, asserting fmi2OK and that the host's pointer is cleared.
    pub fn free_state(&self, mut state: fmi2FMUstate) {
        self.ok(
            unsafe { (self.fns.free_fmu_state)(self.c, &mut state) },
            "fmi2FreeFMUstate",
        );
        assert!(state.is_null());
    }
    /// The bytes of a state, through fmi2SerializedFMUstateSize and fmi2SerializeFMUstate.
    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        self.ok(
            unsafe { (self.fns.serialized_fmu_state_size)(self.c, state, &mut size) },
            "fmi2SerializedFMUstateSize",
        );
        let mut bytes = vec![0u8; size];
        self.ok(
            unsafe {
                (self.fns.serialize_fmu_state)(self.c, state, bytes.as_mut_ptr().cast(), size)
            },
            "fmi2SerializeFMUstate",
        );
        bytes
    }
    /// fmi2DeSerializeFMUstate into `*slot` (a new state when NULL).
    pub fn deserialize(&self, bytes: &[u8], slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe {
            (self.fns.de_serialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), slot)
        }
    }
    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        let s = unsafe { (self.fns.get_real_status)(self.c, fmi2LastSuccessfulTime, &mut t) };
        self.ok(s, "fmi2GetRealStatus");
        t
    }
    pub fn terminated(&self) -> bool {
        let mut b = -1;
        let s = unsafe { (self.fns.get_boolean_status)(self.c, fmi2Terminated, &mut b) };
        self.ok(s, "fmi2GetBooleanStatus");
        b == fmi2True
    }

    // -- looking inside (the test links the crate, so the component is a known Rust type) --

    fn instance(&self) -> &Instance<M> {
        // SAFETY: `c` came from fmi2Instantiate of model M and is not freed before drop.
        unsafe { &*(self.c as *const Instance<M>) }
    }

    /// The model's values.
    pub fn model(&self) -> &M {
        &self.instance().core.model
    }

    /// The lifecycle state.
    pub fn machine_state(&self) -> MachineState {
        self.instance().core.state
    }

    /// Everything an FMU state saves except the lifecycle state, as the exact bytes of the
    /// serialized form: parameters, inputs, settings, the model's state, experiment, step grid,
    /// fmi2Terminated and the last successful time.
    pub fn fingerprint(&self) -> Vec<u8> {
        let mut core = self.instance().core.clone();
        core.state = MachineState::Instantiated;
        fmi2::state::serialize(&core).expect("serializable")
    }

    /// The current communication time.
    pub fn time(&self) -> f64 {
        self.instance().core.time
    }
}

impl<M: Hosted> Fmu<M> {
    /// For an instance a test freed itself (fmi2FreeInstance): drops only the host's side.
    pub fn already_freed(self) {
        let f = std::mem::ManuallyDrop::new(self);
        // SAFETY: each owned field is read once, and `f` is never dropped.
        unsafe {
            drop(ptr::read(&f.log));
            drop(ptr::read(&f._callbacks));
        }
    }
}

impl Fmu<BearingFmu> {
    /// [`ALL_REAL_OUTPUTS`], asserting fmi2OK.
    pub fn outputs(&self) -> Vec<f64> {
        let (s, x) = self.get_real(&ALL_REAL_OUTPUTS);
        self.ok(s, "fmi2GetReal of the outputs");
        x
    }

    /// The Real outputs ([`OUTPUTS`]) as bits, asserting fmi2OK.
    pub fn output_bits(&self) -> Vec<u64> {
        let (s, x) = self.get_real(&OUTPUTS);
        self.ok(s, "fmi2GetReal of the outputs");
        x.iter().map(|v| v.to_bits()).collect()
    }

    /// The simulation's solver counters, once initialized.
    pub fn solver_steps(&self) -> Option<u64> {
        let simulation = self.model().simulation();
        simulation.map(|s| s.solver_stats().steps)
    }
}

impl<M: Hosted> Drop for Fmu<M> {
    fn drop(&mut self) {
        unsafe { (self.fns.free_instance)(self.c) }
    }
}

/// Every variable of model `M`.
pub fn variables<M: FmuModel>() -> &'static [Variable] {
    M::info().variables
}

/// The value references of one type.
pub fn refs<M: FmuModel>(kind: Kind) -> Vec<fmi2ValueReference> {
    let of_kind = variables::<M>().iter().filter(|v| v.kind == kind);
    of_kind.map(|v| v.value_reference).collect()
}

/// Asserts that `status` is fmi2Error, that it was logged as an fmi2Error message starting with
/// `function` and containing every one of `needles`, and that the instance changed nothing but
/// its lifecycle state (now error). Returns the message.
pub fn assert_refused<M: Hosted>(
    f: &Fmu<M>,
    before: &[u8],
    status: fmi2Status,
    function: &str,
    needles: &[&str],
) -> String {
    assert_eq!(status, ERROR, "{function}: {:?}", f.log.entries());
    let message = f.log.last_error();
    assert!(
        message.starts_with(&format!("{function}: ")),
        "message does not name {function}: {message}"
    );
    for n in needles {
        assert!(message.contains(n), "message lacks {n:?}: {message}");
    }
    assert_eq!(f.machine_state(), MachineState::Error, "{message}");
    assert!(
        f.fingerprint() == before,
        "the refused call changed the instance: {message}"
    );
    message
}

/// The FMI 2.0 Co-Simulation table of allowed calls (standard section 4.2.4) for the states
/// an instance can be in, written from the standard (not from the glue's masks), with the one
/// deliberate restriction: no fmi2GetFMUstate in the error state.
pub fn allowed(function: &str, state: MachineState) -> bool {
    use MachineState::*;
    let getters = !matches!(state, Instantiated);
    let setters = matches!(state, Instantiated | InitializationMode | StepComplete);
    let status = matches!(state, StepComplete | StepFailed | Terminated);
    match function {
        "fmi2SetDebugLogging" | "fmi2FreeInstance" | "fmi2Reset" => true,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => state == Instantiated,
        "fmi2ExitInitializationMode" => state == InitializationMode,
        "fmi2Terminate" => matches!(state, StepComplete | StepFailed),
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => getters,
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => setters,
        "fmi2GetFMUstate" => state != Error,
        "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => true,
        "fmi2GetDirectionalDerivative" => getters,
        "fmi2SetRealInputDerivatives" => setters,
        "fmi2GetRealOutputDerivatives" => {
            matches!(state, StepComplete | StepFailed | Terminated | Error)
        }
        "fmi2DoStep" => state == StepComplete,
        "fmi2CancelStep" => false,
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => status,
        other => panic!("not an instance function: {other}"),
    }
}

/// A small reproducible generator (SplitMix64): the tests' only source of randomness.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// True with probability p.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// An environment variable parsed, or the default.
pub fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Aborts the whole test process, naming `what`, unless dropped within `seconds`: a hang is a
/// failure with a message, not a CI run that never ends.
pub struct Watchdog(Option<std::sync::mpsc::Sender<()>>);

pub fn watchdog(what: impl Into<String>, seconds: f64) -> Watchdog {
    let what = what.into();
    let (tx, rx) = std::sync::mpsc::channel::<()>();
    std::thread::spawn(move || {
        if let Err(std::sync::mpsc::RecvTimeoutError::Timeout) =
            rx.recv_timeout(std::time::Duration::from_secs_f64(seconds))
        {
            eprintln!("WATCHDOG: {what} did not finish within {seconds} s: hang");
            std::process::abort();
        }
    });
    Watchdog(Some(tx))
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        if let Some(tx) = self.0.take() {
            let _ = tx.send(());
        }
    }
}

/// CPU time of this thread \[s\]: on a shared machine it is less disturbed than the wall clock.
pub fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}
