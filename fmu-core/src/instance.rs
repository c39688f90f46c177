//! One FMU instance in safe Rust, the same for every FMI version: the lifecycle, time keeping,
//! argument and value checks, and the calls into the model. The version's glue names its states,
//! its functions and what differs by its standard in a [`Version`]; its C layer turns pointers
//! into slices, guards against panics and calls these methods.

use std::fmt;

use crate::categories::{LOG_CALLS, LOG_CATEGORIES, LOG_EVENTS, LOG_STATUS_DISCARD};
use crate::categories::{LOG_STATUS_ERROR, LOG_STATUS_WARNING};
use crate::checked::{Access, Checked, Remembered, CAPACITY};
use crate::fault::{Fault, Status};
use crate::logging::{LogSink, Logger};
use crate::machine::{Function, IncompleteStep, Lifecycle};
use crate::model::{Experiment, FmuModel, ModelFault};
use crate::panic::guard;
use crate::time::{communication_tolerance, StepGrid};
use crate::variable::{lookup, lookup_index, TableRow, ValueReference};

/// What an FMI version's glue tells the shared instance: its functions (and through them its
/// state machine), its logger, its variable table and what differs by its standard.
pub trait Version: 'static {
    /// The functions that take an instance; their [`Function::State`] are the version's states.
    type Call: Function;
    /// The host's logger callback.
    type Sink: LogSink;
    /// A row of the version's variable table.
    type Row: TableRow;

    /// Tag at the start of every instance, to refuse a pointer that is not one.
    const INSTANCE_TAG: u64;
    /// What the message of a refused call adds about the state it leaves the instance in.
    const AFTER_ERROR_NOTE: &'static str;
    /// The argument that counts the values of a Get or Set ([`Fault::ValueCount`]).
    const N_VALUES: &'static str;
    /// The function that gives the stop time (fmi2SetupExperiment, fmi3EnterInitializationMode).
    const SETUP_EXPERIMENT: Self::Call;
    /// How the log of a Set function names its values argument.
    const VALUES: &'static str;

    /// The FMU-state handle as the version's functions name it, and what it points to
    /// ("FMUstate", "*FMUstate").
    const STATE_ARGUMENTS: [&'static str; 2];
    /// Tag at the start of every in-memory FMU state ([`crate::saved::SavedState`]).
    const STATE_TAG: u64;
    /// First bytes of every serialized FMU state.
    const STATE_MAGIC: [u8; 8];
    /// What the FMU's identity in an FMU state is called in messages ("GUID",
    /// "instantiationToken").
    const IDENTITY: &'static str;
    /// A state no FMU state is saved in (FMI 2.0's error state), if any.
    const NEVER_SAVED: Option<State<Self>>;

    /// Whether a Set function may change `variable` in `state` (the standard's rules per
    /// causality and variability); the fault says why not.
    fn check_settable(variable: &'static Self::Row, state: State<Self>) -> Result<(), Fault>;

    /// Whether a Get function may read `variable` in `state`.
    fn check_gettable(variable: &'static Self::Row, state: State<Self>) -> Result<(), Fault>;
}

/// The lifecycle states of a version.
pub type State<V> = <<V as Version>::Call as Function>::State;

/// The FMU identity a host passed at instantiation (`argument`: fmuGUID, instantiationToken)
/// against this FMU's, `ours`; the error is the reason to log.
pub fn check_identity<V: Version>(
    argument: &str,
    given: Option<&str>,
    ours: &str,
) -> Result<(), String> {
    match given {
        None => Err(format!("{argument} must not be NULL")),
        Some(given) if given != ours => Err(format!(
            "{argument} {given} is not this FMU's {} {ours}: modelDescription.xml and the binary come from different builds",
            V::IDENTITY
        )),
        Some(_) => Ok(()),
    }
}

/// The guard every exported function of a glue runs in: finds the instance (`find`, the glue's
/// check of the host's handle), checks the state machine, runs `body`. A fault or a panic is
/// logged with the function's name, leaves the instance in the version's state after an error
/// and returns Error; no instance (a NULL or foreign handle) returns Error, with no logger to
/// tell.
pub fn run<'a, V: Version, M: FmuModel>(
    find: impl Fn() -> Option<&'a mut Instance<V, M>>,
    call: V::Call,
    body: impl FnOnce(&mut Instance<V, M>) -> Result<Status, Fault>,
) -> Status {
    guard(
        |message| {
            if let Some(instance) = find() {
                instance.fail(call, &Fault::Panic(message));
            }
            Status::Error
        },
        || {
            let Some(instance) = find() else {
                return Status::Error;
            };
            match instance.check_state(call).and_then(|()| body(instance)) {
                Ok(status) => status,
                Err(fault) => {
                    instance.fail(call, &fault);
                    fault.status()
                }
            }
        },
    )
}

/// Everything an FMU state saves: the lifecycle state, the model and the time keeping.
#[derive(Clone, Debug)]
pub struct Core<M, S> {
    /// Where the instance is in the state machine.
    pub state: S,
    /// The model's values.
    pub model: M,
    /// The experiment's tolerance, start and stop time.
    pub experiment: Experiment,
    /// Current communication time \[s\].
    pub time: f64,
    /// The grid of the current run of equal steps.
    pub grid: Option<StepGrid>,
    /// Calculated values need [`FmuModel::calculate_values`] before they are read.
    pub dirty: bool,
    /// Set after a step the model could not complete: the FMU asks to end the simulation
    /// (fmi2Terminated status, fmi3DoStep's terminateSimulation).
    pub terminated: bool,
    /// The time \[s\] the last step reached (fmi2LastSuccessfulTime, lastSuccessfulTime).
    pub last_successful_time: f64,
}

impl<M: FmuModel, S> Core<M, S> {
    /// The core right after instantiation or reset, in `state`.
    pub fn new(state: S) -> Core<M, S> {
        Core {
            state,
            model: M::with_start_values(),
            experiment: Experiment::default(),
            time: 0.0,
            grid: None,
            dirty: true,
            terminated: false,
            last_successful_time: 0.0,
        }
    }
}

/// One instance: what the host's fmi2Component or fmi3Instance points to. `repr(C)` with the tag
/// first, so the glue can read the tag before anything else of a pointer the host passed.
#[repr(C)]
pub struct Instance<V: Version, M> {
    magic: u64,
    /// The FMU's identity the instance was created with (FMI 2.0 GUID, FMI 3.0
    /// instantiationToken), which its FMU states carry.
    pub identity: &'static str,
    /// The host's logger and the debug-logging settings (not part of an FMU state).
    pub logger: Logger<V::Sink>,
    /// Values, lifecycle state and time.
    pub core: Core<M, State<V>>,
    /// The value-reference arrays the getters and setters checked last (not part of an FMU
    /// state: what it holds depends on nothing an FMU state changes).
    checked: Checked<V>,
}

impl<V: Version, M: FmuModel> Instance<V, M> {
    /// A new instance of the FMU `identity` in state instantiated, holding the start values.
    pub fn new(logger: Logger<V::Sink>, identity: &'static str) -> Instance<V, M> {
        Instance {
            magic: V::INSTANCE_TAG,
            identity,
            logger,
            core: Core::new(State::<V>::INSTANTIATED),
            checked: Checked::default(),
        }
    }

    /// A new instance on the heap, its instantiation logged (category logEvents) by `function`
    /// with the model `identifier` and the FMU's identity `ours`.
    pub fn instantiated(
        function: &str,
        logger: Logger<V::Sink>,
        identifier: &str,
        ours: &'static str,
    ) -> Box<Instance<V, M>> {
        let instance = Box::new(Instance::new(logger, ours));
        let message = format!(
            "{function}: instance {:?} of {identifier} ({} {ours})",
            instance.logger.instance_name(),
            V::IDENTITY
        );
        instance.logger.log(Status::Ok, LOG_EVENTS, &message);
        instance
    }

    /// Whether the tag is intact.
    pub fn magic_ok(&self) -> bool {
        self.magic == V::INSTANCE_TAG
    }

    /// Clears the tag before the memory is freed, so a second FreeInstance is refused while the
    /// allocator has not reused it.
    pub fn clear_magic(&mut self) {
        self.magic = 0;
    }

    /// Refuses a call the state machine does not allow now.
    pub fn check_state(&self, call: V::Call) -> Result<(), Fault> {
        call.check(self.core.state)
    }

    /// Records a refused call: the version's state after an error, and the log message.
    pub fn fail(&mut self, call: V::Call, fault: &Fault) {
        self.core.state = State::<V>::AFTER_ERROR;
        let message = format!("{}: {fault}{}", call.name(), V::AFTER_ERROR_NOTE);
        self.logger.log(fault.status(), LOG_STATUS_ERROR, &message);
    }

    /// A debug message in category logCalls, formatted only if that category is on.
    pub fn log_call(&self, call: V::Call, arguments: impl FnOnce() -> String) {
        if self.logger.enabled(LOG_CALLS) {
            let message = format!("{}({})", call.name(), arguments());
            self.logger.log(Status::Ok, LOG_CALLS, &message);
        }
    }

    /// A debug message in category logEvents.
    pub fn event(&self, call: V::Call, message: &str) {
        let message = format!("{}: {message}", call.name());
        self.logger.log(Status::Ok, LOG_EVENTS, &message);
    }

    /// SetDebugLogging: a warning names the categories this FMU does not declare.
    pub fn set_debug_logging(
        &mut self,
        call: V::Call,
        logging_on: bool,
        categories: &[String],
    ) -> Status {
        let categories: Vec<&str> = categories.iter().map(String::as_str).collect();
        let unknown = self.logger.set_debug_logging(logging_on, &categories);
        if unknown.is_empty() {
            return Status::Ok;
        }
        let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.name).collect();
        let message = format!(
            "{}: unknown log categories {unknown:?} ignored; this FMU declares {known:?}",
            call.name()
        );
        self.logger
            .log(Status::Warning, LOG_STATUS_WARNING, &message);
        Status::Warning
    }

    /// The experiment (fmi2SetupExperiment, the arguments of fmi3EnterInitializationMode).
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Status, Fault> {
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
                let reason = "a relative tolerance must be in (0, 1)";
                return Err(Fault::invalid("tolerance", tol, reason));
            }
        }
        if !start_time.is_finite() {
            return Err(Fault::invalid("startTime", start_time, "must be finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                let reason = format!("must be finite and >= startTime = {start_time}");
                return Err(Fault::invalid("stopTime", stop, reason));
            }
        }
        let core = &mut self.core;
        core.experiment = Experiment {
            start_time,
            tolerance,
            stop_time,
        };
        core.time = start_time;
        core.last_successful_time = start_time;
        core.dirty = true;
        Ok(Status::Ok)
    }

    /// The experiment as the host passes it (fmi2SetupExperiment, fmi3EnterInitializationMode:
    /// each "defined" flag the C Boolean it gives, then the value), logged (category logCalls).
    pub fn host_experiment<B: Copy + fmt::Display + Into<i32>>(
        &mut self,
        call: V::Call,
        (tolerance_defined, tolerance): (B, f64),
        start_time: f64,
        (stop_time_defined, stop_time): (B, f64),
    ) -> Result<Status, Fault> {
        self.log_call(call, || {
            format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}")
        });
        let tolerance = (tolerance_defined.into() != 0).then_some(tolerance);
        let stop_time = (stop_time_defined.into() != 0).then_some(stop_time);
        self.setup_experiment(tolerance, start_time, stop_time)
    }

    /// EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<Status, Fault> {
        self.core.state = State::<V>::INITIALIZATION_MODE;
        self.core.dirty = true;
        Ok(Status::Ok)
    }

    /// ExitInitializationMode: the model builds its start state; stepping follows.
    pub fn exit_initialization_mode(&mut self, call: V::Call) -> Result<Status, Fault> {
        let experiment = self.core.experiment;
        self.core.model.exit_initialization_mode(&experiment)?;
        let core = &mut self.core;
        core.state = State::<V>::STEP_MODE;
        core.time = experiment.start_time;
        core.last_successful_time = experiment.start_time;
        core.grid = None;
        core.terminated = false;
        core.dirty = true;
        let tolerance = experiment
            .tolerance
            .map_or("model default".into(), |t| t.to_string());
        let stop = experiment
            .stop_time
            .map_or("none".into(), |t| format!("{t} s"));
        let message = format!(
            "initialized at t = {} s (tolerance {tolerance}, stop time {stop})",
            experiment.start_time
        );
        self.event(call, &message);
        Ok(Status::Ok)
    }

    /// Terminate.
    pub fn terminate(&mut self, call: V::Call) -> Result<Status, Fault> {
        self.core.state = State::<V>::TERMINATED;
        let message = format!("terminated at t = {} s", self.core.time);
        self.event(call, &message);
        Ok(Status::Ok)
    }

    /// Reset: back to instantiated with the start values (logging settings are kept).
    pub fn reset(&mut self, call: V::Call) -> Result<Status, Fault> {
        self.core = Core::new(State::<V>::INSTANTIATED);
        self.event(call, "reset to the start values");
        Ok(Status::Ok)
    }

    /// DoStep: integrates exactly to the end of the step (origin + n·h on a grid of equal
    /// steps), or returns Discard with the time reached and the FMU asking to terminate.
    pub fn do_step(&mut self, call: V::Call, current: f64, step: f64) -> Result<Status, Fault> {
        if let (true, IncompleteStep::AskToTerminate { recover }) =
            (self.core.terminated, State::<V>::INCOMPLETE_STEP)
        {
            let time = self.core.time;
            return Err(Fault::TerminateRequested { time, recover });
        }
        if !(step.is_finite() && step > 0.0) {
            let reason = "must be finite and > 0";
            return Err(Fault::invalid("communicationStepSize", step, reason));
        }
        let time = self.core.time;
        let tolerance = communication_tolerance(time, step);
        let difference = (current - time).abs();
        if difference.is_nan() || difference > tolerance {
            return Err(Fault::CommunicationPoint {
                given: current,
                expected: time,
                difference,
                tolerance,
            });
        }
        let grid = match self.core.grid {
            Some(g) if (step - g.step).abs() <= 1e-9 * g.step => StepGrid {
                count: g.count + 1,
                ..g
            },
            _ => StepGrid {
                origin: time,
                step,
                count: 1,
            },
        };
        let end = grid.origin + grid.count as f64 * grid.step;
        if let Some(stop) = self.core.experiment.stop_time {
            if end > stop + communication_tolerance(stop, step) {
                return Err(Fault::PastStopTime {
                    setup: V::SETUP_EXPERIMENT.name(),
                    from: time,
                    step,
                    end,
                    stop,
                });
            }
        }
        #[cfg(feature = "panic-test")]
        if step == crate::PANIC_TEST_VALUE.abs() {
            panic!(
                "panic-test: communicationStepSize = {step} provoked a panic inside {}",
                call.name()
            );
        }
        let result = self.core.model.do_step(end);
        let core = &mut self.core;
        core.dirty = true;
        let failure = match result {
            Ok(()) => {
                core.time = end;
                core.grid = Some(grid);
                core.last_successful_time = end;
                return Ok(Status::Ok);
            }
            Err(failure) => failure,
        };
        core.time = failure.time_reached;
        core.grid = None;
        core.last_successful_time = failure.time_reached;
        core.terminated = true;
        if let IncompleteStep::Enter(state) = State::<V>::INCOMPLETE_STEP {
            core.state = state;
        }
        let message = format!(
            "{}: step from {time} s to {end} s not completed, stopped at {} s: {}",
            call.name(),
            failure.time_reached,
            failure.message
        );
        self.logger
            .log(Status::Discard, LOG_STATUS_DISCARD, &message);
        Ok(Status::Discard)
    }

    /// The number of values a variable holds now: 1 for a scalar, the value of its structural
    /// parameter for an array.
    pub fn size_of(&self, v: &V::Row) -> Result<usize, Fault> {
        let Some(dimension) = v.dimension() else {
            return Ok(1);
        };
        let n = self.core.model.get_integer(dimension)?;
        usize::try_from(n).map_err(|_| {
            let cause = "a structural parameter must not be negative";
            Fault::Model(ModelFault::new(format!(
                "the size of {} is {n}: {cause}",
                crate::variable::Described::label(v)
            )))
        })
    }

    /// Checks, without allocating (the getters run every step), every value reference (type,
    /// state, the count of values `n_values`: arrays count all their elements) and recalculates
    /// the calculated values if any is asked for and they are stale. An array of scalars that
    /// passed is remembered ([`crate::checked`]): the same array again in the same state skips
    /// the checks of its references; the count is checked every time. Returns the remembered
    /// array, if it is one.
    pub fn prepare_get(
        &mut self,
        table: &'static [V::Row],
        vrs: &[ValueReference],
        kind: <V::Row as TableRow>::Kind,
        n_values: usize,
    ) -> Result<Option<Remembered>, Fault> {
        let class = (table, kind, Access::Get);
        let state = self.core.state;
        let (remembered, calculated) = match self.checked.find(class, state, vrs) {
            Some(hit) if n_values == vrs.len() => (Some(hit), hit.calculated),
            _ => self.check_get(class, vrs, n_values)?,
        };
        if calculated && self.core.dirty {
            let experiment = self.core.experiment;
            self.core.model.calculate_values(&experiment)?;
            self.core.dirty = false;
        }
        Ok(remembered)
    }

    /// [`Instance::prepare_get`]'s checks of an array not remembered; an array of scalars that
    /// passes is remembered. Also returns whether any variable is calculated.
    #[inline(never)]
    fn check_get(
        &mut self,
        class: (&'static [V::Row], <V::Row as TableRow>::Kind, Access),
        vrs: &[ValueReference],
        n_values: usize,
    ) -> Result<(Option<Remembered>, bool), Fault> {
        let (table, kind, _) = class;
        let mut rows = [0u16; CAPACITY];
        let mut needed = 0usize;
        let mut calculated = false;
        let mut scalars = true;
        for (k, vr) in vrs.iter().enumerate() {
            let (i, v) = lookup_index(table, *vr, kind)?;
            V::check_gettable(v, self.core.state)?;
            needed = needed.saturating_add(self.size_of(v)?);
            calculated |= v.is_calculated();
            scalars &= v.dimension().is_none();
            if let (Some(row), Ok(i)) = (rows.get_mut(k), u16::try_from(i)) {
                *row = i;
            }
        }
        if needed != n_values {
            return Err(Fault::ValueCount {
                argument: V::N_VALUES,
                given: n_values,
                n_vr: vrs.len(),
                needed,
            });
        }
        if !scalars || vrs.len() > CAPACITY {
            return Ok((None, calculated));
        }
        let state = self.core.state;
        let rows = &rows[..vrs.len()];
        let remembered = self.checked.remember(class, state, (vrs, rows));
        Ok((remembered, calculated))
    }

    /// The rows of an array [`Instance::prepare_get`] or a setter remembered, in its order.
    pub fn remembered_rows(
        &self,
        remembered: Remembered,
    ) -> impl Iterator<Item = &'static V::Row> + '_ {
        self.checked.rows(remembered)
    }

    /// A getter of scalars: every value read with `read` after [`Instance::prepare_get`]; stops
    /// at the first refusal.
    pub fn get_scalars<T>(
        &mut self,
        table: &'static [V::Row],
        vrs: &[ValueReference],
        values: &mut [T],
        kind: <V::Row as TableRow>::Kind,
        read: impl Fn(&M, ValueReference) -> Result<T, ModelFault>,
    ) -> Result<Status, Fault> {
        self.prepare_get(table, vrs, kind, values.len())?;
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            *out = read(&self.core.model, *vr)?;
        }
        Ok(Status::Ok)
    }

    /// A setter of scalars, logged (category logCalls): checks, without allocating (the inputs
    /// are set every step), that every value reference names a scalar of this kind that may be
    /// set now (skipped for the array remembered from the last such call in this state, see
    /// [`crate::checked`]), that there is one value per reference and that `check` accepts each
    /// value; then `apply` sets them all or none.
    pub fn set_scalars<T: Copy + std::fmt::Debug>(
        &mut self,
        call: V::Call,
        table: &'static [V::Row],
        (vrs, values): (&[ValueReference], &[T]),
        kind: <V::Row as TableRow>::Kind,
        check: impl Fn(&'static V::Row, T) -> Result<(), Fault>,
        apply: impl FnOnce(&mut M, &[ValueReference], &[T]) -> Result<(), ModelFault>,
    ) -> Result<Status, Fault> {
        self.log_call(call, || format!("vr={vrs:?}, {}={values:?}", V::VALUES));
        let class = (table, kind, Access::Set);
        match self.checked.find(class, self.core.state, vrs) {
            Some(hit) => {
                Self::check_count(vrs, values)?;
                for (v, x) in self.checked.rows(hit).zip(values) {
                    check(v, *x)?;
                }
            }
            None => {
                self.check_set(class, vrs)?;
                Self::check_count(vrs, values)?;
                for (vr, x) in vrs.iter().zip(values) {
                    check(lookup(table, *vr, kind)?, *x)?;
                }
            }
        }
        apply(&mut self.core.model, vrs, values)?;
        self.core.dirty = true;
        Ok(Status::Ok)
    }

    /// [`Instance::set_scalars`]'s checks of the references of an array not remembered; an array
    /// that passes is remembered.
    #[inline(never)]
    fn check_set(
        &mut self,
        class: (&'static [V::Row], <V::Row as TableRow>::Kind, Access),
        vrs: &[ValueReference],
    ) -> Result<(), Fault> {
        let (table, kind, _) = class;
        let mut rows = [0u16; CAPACITY];
        for (k, vr) in vrs.iter().enumerate() {
            let (i, v) = lookup_index(table, *vr, kind)?;
            V::check_settable(v, self.core.state)?;
            if v.dimension().is_some() {
                return Err(Fault::Unsupported("setting array variables"));
            }
            if let (Some(row), Ok(i)) = (rows.get_mut(k), u16::try_from(i)) {
                *row = i;
            }
        }
        if vrs.len() <= CAPACITY {
            let state = self.core.state;
            let rows = &rows[..vrs.len()];
            self.checked.remember(class, state, (vrs, rows));
        }
        Ok(())
    }

    /// One value per reference.
    fn check_count<T>(vrs: &[ValueReference], values: &[T]) -> Result<(), Fault> {
        if values.len() != vrs.len() {
            return Err(Fault::ValueCount {
                argument: V::N_VALUES,
                given: values.len(),
                n_vr: vrs.len(),
                needed: vrs.len(),
            });
        }
        Ok(())
    }
}
