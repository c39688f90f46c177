//! A call-sequence fuzzer, run on the fake model (through the glue) and on the bearing (through
//! its exported C symbols): random calls of all 30 instance functions with random arguments
//! (valid, boundary and invalid values; NULL, foreign and mismatched pointers; good and
//! corrupted FMU states), checked after every call against an oracle:
//!
//! - the status is one the function may return (never fmi2Fatal or fmi2Pending);
//! - a call the standard's state machine forbids is refused;
//! - after fmi2Error the instance is in the error state, changed nothing else, and logged an
//!   fmi2Error message that starts with the function's name;
//! - the lifecycle state after a successful call is the one the standard prescribes;
//! - every log message was passed with the format "%s" and names the instance, and none reports
//!   a panic (the guard would catch it, but it is a bug all the same);
//! - no call hangs (a watchdog aborts the process, naming the seed and the sequence).
//!
//! Reproducible: sequence i of seed s is generated from `s + i` alone. Bounded: stops after
//! FMI_FUZZ_SEQUENCES sequences per model (default 10,000) or FMI_FUZZ_SECONDS (default 120).
//! FMI_FUZZ_SEED picks the seed (default 2026); FMI_FUZZ_TRACE=1 prints every call. The call
//! generators, one per family of functions, are in [`calls`].

mod calls;

use std::ptr;
use std::time::{Duration, Instant};

use bearing::fmu::variables::vr;
use bearing::fmu::BearingFmu;
use fmi2::{Causality, Start, Variable};

use crate::harness::*;

const FUNCTIONS: [&str; 30] = [
    "fmi2SetDebugLogging",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

const UNSUPPORTED: [&str; 4] = [
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2CancelStep",
];

/// The functions that need a live FMU state to succeed.
const STATE_USERS: [&str; 4] = [
    "fmi2SetFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
];

/// A model the fuzzer drives.
trait Fuzzed: Hosted {
    /// A valid input value that makes the next step fail (fmi2Discard), drawn now and then.
    const STEP_BREAKER: (fmi2ValueReference, f64);
}

impl Fuzzed for BearingFmu {
    /// Too fast to resolve.
    const STEP_BREAKER: (fmi2ValueReference, f64) = (vr::SHAFT_SPEED, -1e300);
}

impl Fuzzed for Fake {
    const STEP_BREAKER: (fmi2ValueReference, f64) = (fake_vr::U, U_STEP_FAILS);
}

/// A live FMU state and the lifecycle state it was saved in.
struct Live {
    state: fmi2FMUstate,
    saved_in: MachineState,
}

/// Not an instance and not an FMU state: tagged with zeros.
#[repr(C, align(8))]
struct Foreign([u64; 16]);

struct Sequence<'a, M: Fuzzed> {
    rng: Rng,
    f: Fmu<M>,
    states: Vec<Live>,
    /// Bytes of states serialized so far, with the lifecycle state inside.
    blobs: Vec<(Vec<u8>, MachineState)>,
    foreign: &'a mut Foreign,
    trace: bool,
    calls: Vec<String>,
    /// Whether the host set a stop time (a huge step is then refused, not integrated).
    stop_time: bool,
    /// The lifecycle state the standard prescribes after the current call if it succeeds (None:
    /// unchanged); the call generators set it.
    after: Option<MachineState>,
    /// This sequence's probability of a bad argument or a call out of order (0.02..0.4).
    bad: f64,
}

fn real_value<M: Fuzzed>(rng: &mut Rng, v: Option<&Variable>, bad: f64) -> f64 {
    let start = match v.map(|v| v.start) {
        Some(Start::Real(x)) => x,
        _ => 1.0,
    };
    if !rng.chance(bad) {
        let (breaker, value) = M::STEP_BREAKER;
        if v.is_some_and(|v| v.value_reference == breaker) && rng.chance(0.05) {
            return value;
        }
        let input = v.is_some_and(|v| v.causality == Causality::Input);
        let spread = if input { 0.5 } else { 0.02 };
        return start * (1.0 - spread + 2.0 * spread * rng.unit());
    }
    match rng.below(16) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 0.0,
        4 => -0.0,
        5 => f64::from_bits(1),
        6 => -1e300,
        7 => 1e300,
        8 => v.and_then(|v| v.min).unwrap_or(-1.0),
        9 => v.and_then(|v| v.max).unwrap_or(1e6),
        10 => -start,
        _ => start * (0.5 + rng.unit()),
    }
}

fn int_value(rng: &mut Rng) -> i32 {
    *rng.pick(&[-1, 0, 1, 2, 3, 9, 64, 65, i32::MIN, i32::MAX])
}

impl<M: Fuzzed> Sequence<'_, M> {
    fn vrs(&mut self, kind: fmi2::Kind) -> (Vec<fmi2ValueReference>, bool) {
        let n = *self.rng.pick(&[0usize, 1, 1, 1, 2, 3, 5]);
        let typed = refs::<M>(kind);
        let any: Vec<u32> = variables::<M>().iter().map(|v| v.value_reference).collect();
        let state = self.f.machine_state();
        let settable: Vec<u32> = variables::<M>()
            .iter()
            .filter(|v| v.kind == kind && fmi2::variable::check_settable(v, state).is_ok())
            .map(|v| v.value_reference)
            .collect();
        if !self.rng.chance(self.bad) {
            let pool = if settable.is_empty() {
                &typed
            } else {
                &settable
            };
            if pool.is_empty() {
                return (Vec::new(), false);
            }
            return ((0..n).map(|_| *self.rng.pick(pool)).collect(), false);
        }
        let list = (0..n)
            .map(|_| match self.rng.below(20) {
                0..=13 if !typed.is_empty() => *self.rng.pick(&typed),
                14..=16 => *self.rng.pick(&any),
                17 => UNKNOWN_VR,
                _ => self.rng.next_u64() as u32,
            })
            .collect();
        // NULL arrays now and then (with their count).
        (list, self.rng.chance(0.04))
    }

    fn component(&mut self) -> fmi2Component {
        if !self.rng.chance(self.bad) {
            return self.f.c;
        }
        match self.rng.below(12) {
            0 => ptr::null_mut(),
            1 => (self.foreign as *mut Foreign).cast(),
            2 if !self.states.is_empty() => self.states[0].state,
            _ => self.f.c,
        }
    }

    fn state_arg(&mut self) -> fmi2FMUstate {
        if !self.states.is_empty() && !self.rng.chance(self.bad) {
            let i = self.rng.below(self.states.len());
            return self.states[i].state;
        }
        match self.rng.below(10) {
            0 => ptr::null_mut(),
            1 => (self.foreign as *mut Foreign).cast(),
            2 => self.f.c,
            _ if !self.states.is_empty() => {
                let i = self.rng.below(self.states.len());
                self.states[i].state
            }
            _ => ptr::null_mut(),
        }
    }

    /// The function to call next: mostly what a host would call now, weighted towards stepping.
    fn pick_function(&mut self) -> &'static str {
        let state = self.f.machine_state();
        if self.rng.chance(self.bad) {
            return FUNCTIONS[self.rng.below(FUNCTIONS.len())];
        }
        if state == MachineState::Error {
            let reset = self.states.is_empty() || self.rng.chance(0.3);
            return if reset {
                "fmi2Reset"
            } else {
                "fmi2SetFMUstate"
            };
        }
        // Not the functions whose capability flags are false (they always return fmi2Error).
        let no_states = self.states.is_empty();
        let now: Vec<&str> = FUNCTIONS
            .iter()
            .copied()
            .filter(|n| allowed(n, state) && !UNSUPPORTED.contains(n))
            .filter(|n| !(no_states && STATE_USERS.contains(n)))
            .collect();
        let onward = match state {
            MachineState::Instantiated => "fmi2EnterInitializationMode",
            MachineState::InitializationMode => "fmi2ExitInitializationMode",
            MachineState::StepComplete => "fmi2DoStep",
            MachineState::StepFailed => {
                *self
                    .rng
                    .pick(&["fmi2Terminate", "fmi2Reset", "fmi2GetRealStatus"])
            }
            _ => "fmi2Reset",
        };
        if self.rng.chance(0.4) {
            onward
        } else {
            now[self.rng.below(now.len())]
        }
    }

    /// Runs one random call; returns the function name, the status, the lifecycle state the
    /// standard prescribes after success (None: unchanged) and whether it was called on this
    /// instance (not NULL or a foreign pointer).
    fn call(&mut self) -> (&'static str, fmi2Status, Option<MachineState>, bool) {
        let name = self.pick_function();
        let c = self.component();
        let ours = c == self.f.c;
        self.after = None;
        // SAFETY: every pointer passed is valid, NULL, or one the FMU must recognise as foreign.
        let status = unsafe {
            match name {
                "fmi2SetDebugLogging"
                | "fmi2SetupExperiment"
                | "fmi2EnterInitializationMode"
                | "fmi2ExitInitializationMode"
                | "fmi2Terminate"
                | "fmi2Reset" => self.lifecycle_call(name, c),
                n if n.starts_with("fmi2Get") && n.ends_with("Status") => self.status_call(name, c),
                n if n.contains("FMUstate") => self.state_call(name, c),
                "fmi2DoStep"
                | "fmi2CancelStep"
                | "fmi2GetDirectionalDerivative"
                | "fmi2SetRealInputDerivatives"
                | "fmi2GetRealOutputDerivatives" => self.step_call(name, c),
                _ => self.value_call(name, c),
            }
        };
        (name, status, self.after, ours)
    }

    fn note(&mut self, call: String) {
        if self.trace {
            eprintln!("  {call}");
        }
        self.calls.push(call);
    }

    fn fail(&self, seed: u64, what: String) -> ! {
        panic!(
            "sequence seed {seed}: {what}\ncalls:\n  {}\nlog: {:#?}",
            self.calls.join("\n  "),
            self.f.log.entries()
        );
    }

    /// The oracle: what must hold after `name` returned `status` (see the module documentation).
    fn check(
        &self,
        seed: u64,
        call: Call,
        before_state: MachineState,
        before: &[u8],
        log_len: usize,
    ) {
        let (name, status, after, ours) = call;
        let fail = |what: String| self.fail(seed, what);
        if !possible(name, status) {
            fail(format!("{name} returned {status:?}"));
        }
        let now = self.f.machine_state();
        let new_log: Vec<Entry> = self.f.log.entries().split_off(log_len);
        let instance = format!("fuzz-{seed}");
        if let Some(e) = new_log
            .iter()
            .find(|e| e.format != "%s" || e.instance != instance)
        {
            fail(format!("bad log entry {e:?}"));
        }
        if let Some(e) = new_log
            .iter()
            .find(|e| e.message.contains("internal error (panic)"))
        {
            fail(format!("a panic inside the FMU: {}", e.message));
        }
        if !ours {
            // NULL or foreign: refused, and this instance untouched.
            if status != ERROR || now != before_state || self.f.fingerprint() != before {
                fail(format!(
                    "{name} on a pointer that is not an instance: {status:?}"
                ));
            }
            return;
        }
        if !allowed(name, before_state) && status != ERROR {
            fail(format!(
                "{name} in {before_state} was not refused ({status:?})"
            ));
        }
        if status == ERROR {
            if now != MachineState::Error {
                fail(format!("{name} returned fmi2Error but the state is {now}"));
            }
            if self.f.fingerprint() != before {
                fail(format!(
                    "{name} returned fmi2Error and changed the instance"
                ));
            }
            let prefix = format!("{name}: ");
            if !new_log
                .iter()
                .any(|e| e.status == ERROR && e.message.starts_with(&prefix))
            {
                fail(format!(
                    "{name} returned fmi2Error without an error message"
                ));
            }
            return;
        }
        let expected = after.unwrap_or(before_state);
        if now != expected {
            fail(format!(
                "{name} returned {status:?}: state {now}, expected {expected}"
            ));
        }
        let discard_logged = new_log.iter().any(|e| e.status == DISCARD);
        if status == DISCARD && name == "fmi2DoStep" && !discard_logged {
            fail("fmi2Discard without a message".into());
        }
    }
}

type Call = (&'static str, fmi2Status, Option<MachineState>, bool);

/// Statuses each function may return.
fn possible(name: &str, s: fmi2Status) -> bool {
    use fmi2Status::*;
    match s {
        fmi2OK | fmi2Error => true,
        fmi2Discard => {
            name == "fmi2DoStep" || (name.starts_with("fmi2Get") && name.ends_with("Status"))
        }
        fmi2Warning => name == "fmi2SetDebugLogging",
        fmi2Fatal | fmi2Pending => false,
    }
}

type Tally = std::collections::BTreeMap<(&'static str, &'static str), u64>;

/// One sequence; returns the number of calls made.
fn run_sequence<M: Fuzzed>(seed: u64, trace: bool, tally: &mut Tally) -> usize {
    let mut rng = Rng(seed);
    let mut foreign = Foreign([0; 16]);
    let f = Fmu::<M>::named(&format!("fuzz-{seed}"));
    let length = 5 + rng.below(60);
    let mut seq = Sequence {
        rng,
        f,
        states: Vec::new(),
        blobs: Vec::new(),
        foreign: &mut foreign,
        trace,
        calls: Vec::new(),
        stop_time: false,
        after: None,
        bad: 0.0,
    };
    seq.bad = 0.02 + 0.38 * seq.rng.unit();
    // Half the sequences start from a running instance, to reach stepping sooner.
    if seq.rng.chance(0.5) {
        seq.f.ok(seq.f.setup(Some(1e-6), 0.0, None), "setup");
        seq.f.ok(seq.f.enter_init(), "enter");
        seq.f.ok(seq.f.exit_init(), "exit");
        seq.note("(initialized)".into());
    }
    for _ in 0..length {
        let before_state = seq.f.machine_state();
        let before = seq.f.fingerprint();
        let log_len = seq.f.log.len();
        let call = seq.call();
        *tally.entry((call.0, call.1.name())).or_default() += 1;
        seq.check(seed, call, before_state, &before, log_len);
    }
    // Leave nothing behind: free every state, then the instance (on drop).
    for live in std::mem::take(&mut seq.states) {
        seq.f.free_state(live.state);
    }
    seq.calls.len()
}

/// The campaign over one model: FMI_FUZZ_SEQUENCES sequences from FMI_FUZZ_SEED.
fn campaign<M: Fuzzed>(model: &str) {
    let seed: u64 = env_or("FMI_FUZZ_SEED", 2026);
    let sequences: u64 = env_or("FMI_FUZZ_SEQUENCES", 10_000);
    let seconds: f64 = env_or("FMI_FUZZ_SECONDS", 120.0);
    let trace = env_or("FMI_FUZZ_TRACE", 0) != 0;
    let started = Instant::now();
    let (mut done, mut calls) = (0u64, 0usize);
    let mut tally = Tally::new();
    for i in 0..sequences {
        if started.elapsed() > Duration::from_secs_f64(seconds) {
            break;
        }
        let s = seed.wrapping_add(i);
        if trace {
            eprintln!("sequence seed {s}");
        }
        let rerun = format!("FMI_FUZZ_SEED={s} FMI_FUZZ_SEQUENCES=1 FMI_FUZZ_TRACE=1");
        let _watchdog = watchdog(
            format!("{model}: fuzz sequence seed {s} (rerun: {rerun})"),
            60.0,
        );
        calls += run_sequence::<M>(s, trace, &mut tally);
        done += 1;
    }
    eprintln!(
        "{model}: fuzzed {done} sequences, {calls} calls (seed {seed}) in {:?}",
        started.elapsed()
    );
    assert!(
        done >= sequences.min(100),
        "only {done} sequences in {seconds} s"
    );
    for ((name, status), n) in &tally {
        eprintln!("  {name:32} {status:12} {n}");
    }
    // The sequences reach deep: steps that complete and fail, states restored and deserialized.
    if done >= 1000 {
        for (name, status) in [
            ("fmi2DoStep", "fmi2OK"),
            ("fmi2DoStep", "fmi2Discard"),
            ("fmi2ExitInitializationMode", "fmi2OK"),
            ("fmi2SetFMUstate", "fmi2OK"),
            ("fmi2DeSerializeFMUstate", "fmi2OK"),
            ("fmi2SetReal", "fmi2OK"),
            ("fmi2Terminate", "fmi2OK"),
        ] {
            assert!(
                tally.get(&(name, status)).copied().unwrap_or(0) > 0,
                "{model}: {name} never returned {status}"
            );
        }
    }
}

#[test]
fn random_call_sequences_never_break_the_bearing_fmu() {
    campaign::<BearingFmu>("bearing");
}

#[test]
fn random_call_sequences_never_break_the_glue_on_the_fake_model() {
    campaign::<Fake>("fake model");
}
