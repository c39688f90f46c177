//! The call generators of the fuzzer, one method per family of functions: each draws the
//! arguments of one call (valid, boundary or invalid) from the sequence's generator, makes the
//! call through the instance's function table, and keeps the sequence's bookkeeping (live FMU
//! states, serialized bytes, the stop time) up to date. The order of the draws is part of the
//! reproducibility: sequence i of seed s must stay the same sequence.

use std::ptr;

use fmi2::{Kind, Start};

use super::{int_value, real_value, Foreign, Fuzzed, Live, Sequence};
use crate::harness::*;

/// NULL when `null`, else the values' pointer.
fn or_null<T>(null: bool, values: &mut [T]) -> *mut T {
    if null {
        ptr::null_mut()
    } else {
        values.as_mut_ptr()
    }
}

impl<M: Fuzzed> Sequence<'_, M> {
    /// Whether the state now saved was reused (drawn) and the slot to pass: that state or NULL.
    fn reuse_or_new(&mut self) -> (bool, fmi2FMUstate) {
        let reuse = !self.states.is_empty() && self.rng.chance(0.3);
        let slot = if reuse {
            self.states[0].state
        } else {
            ptr::null_mut()
        };
        (reuse, slot)
    }

    /// Keeps a state a call saved: in the reused first slot, or as a new live state.
    fn keep(&mut self, reuse: bool, state: fmi2FMUstate, saved_in: MachineState) {
        if reuse {
            self.states[0].saved_in = saved_in;
        } else {
            self.states.push(Live { state, saved_in });
        }
    }

    /// The lifecycle state a live FMU state was saved in; None for any other pointer.
    fn saved_in(&self, state: fmi2FMUstate) -> Option<MachineState> {
        let live = self.states.iter().find(|l| l.state == state);
        live.map(|l| l.saved_in)
    }

    /// fmi2SetDebugLogging, fmi2SetupExperiment, fmi2Enter/ExitInitializationMode,
    /// fmi2Terminate, fmi2Reset.
    pub(super) unsafe fn lifecycle_call(
        &mut self,
        name: &'static str,
        c: fmi2Component,
    ) -> fmi2Status {
        let ours = c == self.f.c;
        unsafe {
            match name {
                "fmi2SetDebugLogging" => {
                    let names = [
                        c"logEvents".as_ptr(),
                        c"logCalls".as_ptr(),
                        c"logStatusError".as_ptr(),
                        c"noSuchCategory".as_ptr(),
                        ptr::null(),
                    ];
                    let n = self.rng.below(4);
                    let list: Vec<fmi2String> = (0..n).map(|_| *self.rng.pick(&names)).collect();
                    let p = if self.rng.chance(0.05) {
                        ptr::null()
                    } else {
                        list.as_ptr()
                    };
                    self.note(format!("{name}(n={n})"));
                    (self.f.fns.set_debug_logging)(c, self.rng.below(2) as i32, n, p)
                }
                "fmi2SetupExperiment" => {
                    let bad = self.rng.chance(self.bad);
                    let tol = if bad {
                        *self.rng.pick(&[0.0, -1.0, f64::NAN, 1e-12, 2.0])
                    } else {
                        *self.rng.pick(&[1e-6, 1e-4])
                    };
                    let start = if bad {
                        *self.rng.pick(&[1.5, -2.0, f64::NAN, f64::INFINITY])
                    } else {
                        0.0
                    };
                    let stop_defined = self.rng.below(2) as i32;
                    let stop = start
                        + if bad {
                            *self.rng.pick(&[0.0, -1.0, f64::NAN])
                        } else {
                            *self.rng.pick(&[0.01, 0.003, 1.0])
                        };
                    self.note(format!(
                        "{name}(tol={tol}, start={start}, stop={stop_defined}:{stop})"
                    ));
                    let s = (self.f.fns.setup_experiment)(c, 1, tol, start, stop_defined, stop);
                    if s == fmi2Status::fmi2OK && ours {
                        self.stop_time = stop_defined != 0;
                    }
                    s
                }
                "fmi2EnterInitializationMode" | "fmi2ExitInitializationMode" | "fmi2Terminate" => {
                    let fns = self.f.fns;
                    let (function, next) = match name {
                        "fmi2EnterInitializationMode" => (
                            fns.enter_initialization_mode,
                            MachineState::InitializationMode,
                        ),
                        "fmi2ExitInitializationMode" => {
                            (fns.exit_initialization_mode, MachineState::StepComplete)
                        }
                        _ => (fns.terminate, MachineState::Terminated),
                    };
                    self.after = Some(next);
                    self.note(name.into());
                    function(c)
                }
                "fmi2Reset" => {
                    self.after = Some(MachineState::Instantiated);
                    self.note(name.into());
                    let s = (self.f.fns.reset)(c);
                    if s == fmi2Status::fmi2OK && ours {
                        self.stop_time = false;
                    }
                    s
                }
                _ => unreachable!("{name}"),
            }
        }
    }

    /// fmi2Get/Set Real, Integer, Boolean, String.
    pub(super) unsafe fn value_call(&mut self, name: &'static str, c: fmi2Component) -> fmi2Status {
        unsafe {
            match name {
                "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => {
                    let kind = match name {
                        "fmi2GetReal" => Kind::Real,
                        "fmi2GetInteger" => Kind::Integer,
                        "fmi2GetBoolean" => Kind::Boolean,
                        _ => Kind::String,
                    };
                    let (list, null) = self.vrs(kind);
                    let n = list.len();
                    let p = if null { ptr::null() } else { list.as_ptr() };
                    self.note(format!("{name}({list:?}, null={null})"));
                    let mut reals = vec![0.0f64; n];
                    let mut ints = vec![0i32; n];
                    let mut strings = vec![ptr::null::<fmi2Char>(); n];
                    let null_out = self.rng.chance(0.03);
                    let fns = self.f.fns;
                    match kind {
                        Kind::Real => (fns.get_real)(c, p, n, or_null(null_out, &mut reals)),
                        Kind::Integer => (fns.get_integer)(c, p, n, or_null(null_out, &mut ints)),
                        Kind::Boolean => (fns.get_boolean)(c, p, n, or_null(null_out, &mut ints)),
                        Kind::String => (fns.get_string)(c, p, n, or_null(null_out, &mut strings)),
                    }
                }
                "fmi2SetReal" => {
                    let (list, null) = self.vrs(Kind::Real);
                    let values: Vec<f64> = list
                        .iter()
                        .map(|r| {
                            let v = variables::<M>().iter().find(|v| v.value_reference == *r);
                            real_value::<M>(&mut self.rng, v, self.bad)
                        })
                        .collect();
                    self.note(format!("{name}({list:?}, {values:?}, null={null})"));
                    let p = if null { ptr::null() } else { list.as_ptr() };
                    (self.f.fns.set_real)(c, p, list.len(), values.as_ptr())
                }
                "fmi2SetInteger" | "fmi2SetBoolean" => {
                    let kind = if name == "fmi2SetInteger" {
                        Kind::Integer
                    } else {
                        Kind::Boolean
                    };
                    let (list, null) = self.vrs(kind);
                    let bad = self.rng.chance(self.bad);
                    let values: Vec<i32> = list
                        .iter()
                        .map(|r| {
                            let start = variables::<M>()
                                .iter()
                                .find(|v| v.value_reference == *r)
                                .map(|v| v.start);
                            match start {
                                Some(Start::Integer(i)) if !bad => i,
                                Some(Start::Boolean(b)) if !bad => {
                                    i32::from(b ^ self.rng.chance(0.3))
                                }
                                _ => int_value(&mut self.rng),
                            }
                        })
                        .collect();
                    self.note(format!("{name}({list:?}, {values:?}, null={null})"));
                    let p = if null { ptr::null() } else { list.as_ptr() };
                    if kind == Kind::Integer {
                        (self.f.fns.set_integer)(c, p, list.len(), values.as_ptr())
                    } else {
                        (self.f.fns.set_boolean)(c, p, list.len(), values.as_ptr())
                    }
                }
                "fmi2SetString" => {
                    let (list, _) = self.vrs(Kind::String);
                    let values = vec![c"text".as_ptr(); list.len()];
                    self.note(format!("{name}({list:?})"));
                    (self.f.fns.set_string)(c, list.as_ptr(), list.len(), values.as_ptr())
                }
                _ => unreachable!("{name}"),
            }
        }
    }

    /// fmi2Get/Set/FreeFMUstate, fmi2SerializedFMUstateSize, fmi2(De)SerializeFMUstate.
    pub(super) unsafe fn state_call(&mut self, name: &'static str, c: fmi2Component) -> fmi2Status {
        unsafe {
            match name {
                "fmi2GetFMUstate" => {
                    let (reuse, mut slot) = self.reuse_or_new();
                    let null_slot = self.rng.chance(0.03);
                    self.note(format!("{name}(reuse={reuse}, null={null_slot})"));
                    let state_now = self.f.machine_state();
                    let s = (self.f.fns.get_fmu_state)(
                        c,
                        if null_slot {
                            ptr::null_mut()
                        } else {
                            &mut slot
                        },
                    );
                    if s == fmi2Status::fmi2OK {
                        if reuse {
                            assert_eq!(slot, self.states[0].state, "a reused state moved");
                        } else {
                            assert!(!slot.is_null());
                        }
                        self.keep(reuse, slot, state_now);
                    } else {
                        assert!(reuse || slot.is_null(), "a state was returned with {s:?}");
                    }
                    s
                }
                "fmi2SetFMUstate" => {
                    let st = self.state_arg();
                    let saved_in = self.saved_in(st);
                    self.after = saved_in;
                    self.note(format!("{name}(known={})", saved_in.is_some()));
                    (self.f.fns.set_fmu_state)(c, st)
                }
                "fmi2FreeFMUstate" => {
                    let i = (!self.states.is_empty() && self.rng.chance(0.8))
                        .then(|| self.rng.below(self.states.len()));
                    let mut slot = match i {
                        Some(i) => self.states[i].state,
                        None if self.rng.chance(0.5) => (self.foreign as *mut Foreign).cast(),
                        None => ptr::null_mut(),
                    };
                    let null = self.rng.chance(0.03);
                    self.note(format!("{name}(known={}, null={null})", i.is_some()));
                    let s = (self.f.fns.free_fmu_state)(
                        c,
                        if null { ptr::null_mut() } else { &mut slot },
                    );
                    if let Some(i) = i {
                        if s == fmi2Status::fmi2OK && !null {
                            assert!(slot.is_null(), "fmi2FreeFMUstate left the pointer");
                            self.states.swap_remove(i);
                        }
                    }
                    s
                }
                "fmi2SerializedFMUstateSize" => {
                    let st = self.state_arg();
                    let mut size = 0usize;
                    self.note(name.to_string());
                    (self.f.fns.serialized_fmu_state_size)(c, st, &mut size)
                }
                "fmi2SerializeFMUstate" => {
                    let st = self.state_arg();
                    let saved_in = self.saved_in(st);
                    let mut size = 0usize;
                    if saved_in.is_some() {
                        (self.f.fns.serialized_fmu_state_size)(self.f.c, st, &mut size);
                    }
                    let wrong = self.rng.chance(0.1);
                    let n = if wrong {
                        size + 1 + self.rng.below(3)
                    } else {
                        size
                    };
                    let mut buffer = vec![0u8; n.max(1)];
                    let null = self.rng.chance(0.05);
                    self.note(format!("{name}(size={n}, null={null})"));
                    let s = (self.f.fns.serialize_fmu_state)(
                        c,
                        st,
                        if null {
                            ptr::null_mut()
                        } else {
                            buffer.as_mut_ptr().cast()
                        },
                        n,
                    );
                    if s == fmi2Status::fmi2OK && n > 0 {
                        buffer.truncate(n);
                        self.blobs
                            .push((buffer, saved_in.expect("serialized an unknown state")));
                    }
                    s
                }
                "fmi2DeSerializeFMUstate" => {
                    let bad = self.rng.chance(self.bad);
                    let (mut bytes, saved_in) =
                        if self.blobs.is_empty() || (bad && self.rng.chance(0.5)) {
                            let n = self.rng.below(300);
                            ((0..n).map(|_| self.rng.next_u64() as u8).collect(), None)
                        } else {
                            let i = self.rng.below(self.blobs.len());
                            (self.blobs[i].0.clone(), Some(self.blobs[i].1))
                        };
                    let mut mutated = false;
                    if !bytes.is_empty() && bad {
                        let at = self.rng.below(bytes.len());
                        bytes[at] ^= 1 << self.rng.below(8);
                        mutated = true;
                    }
                    let (reuse, mut slot) = self.reuse_or_new();
                    self.note(format!(
                        "{name}(len={}, mutated={mutated}, reuse={reuse})",
                        bytes.len()
                    ));
                    let s = (self.f.fns.de_serialize_fmu_state)(
                        c,
                        bytes.as_ptr().cast(),
                        bytes.len(),
                        &mut slot,
                    );
                    if s == fmi2Status::fmi2OK {
                        let saved_in = saved_in
                            .filter(|_| !mutated)
                            .expect("corrupted bytes were accepted");
                        self.keep(reuse, slot, saved_in);
                    }
                    s
                }
                _ => unreachable!("{name}"),
            }
        }
    }

    /// fmi2DoStep, fmi2CancelStep and the derivative functions (not supported).
    pub(super) unsafe fn step_call(&mut self, name: &'static str, c: fmi2Component) -> fmi2Status {
        unsafe {
            match name {
                "fmi2DoStep" => {
                    let t = self.f.time();
                    let bad = self.rng.chance(self.bad);
                    let current = match if bad { self.rng.below(12) } else { 11 } {
                        0 => t + 1e-3,
                        1 => f64::NAN,
                        2 => t - H,
                        _ => t,
                    };
                    let mut h = match if bad {
                        self.rng.below(14)
                    } else {
                        4 + self.rng.below(10)
                    } {
                        0 => 0.0,
                        1 => -H,
                        2 => f64::NAN,
                        3 => f64::INFINITY,
                        4 => 1e-3,
                        5 => 1e-5,
                        6 => H * (0.5 + self.rng.unit()),
                        7 if self.stop_time => 1e300,
                        _ => H,
                    };
                    if h > 0.01 && !self.stop_time {
                        h = H;
                    }
                    self.note(format!("{name}({current}, {h})"));
                    let s = (self.f.fns.do_step)(c, current, h, fmi2False);
                    self.after = Some(if s == fmi2Status::fmi2Discard {
                        MachineState::StepFailed
                    } else {
                        MachineState::StepComplete
                    });
                    s
                }
                _ => {
                    let fns = self.f.fns;
                    let unsupported = match name {
                        "fmi2GetDirectionalDerivative" => fns.get_directional_derivative,
                        "fmi2SetRealInputDerivatives" => fns.set_real_input_derivatives,
                        "fmi2GetRealOutputDerivatives" => fns.get_real_output_derivatives,
                        "fmi2CancelStep" => fns.cancel_step,
                        _ => unreachable!("{name}"),
                    };
                    self.note(name.into());
                    unsupported(c)
                }
            }
        }
    }

    /// fmi2GetStatus and fmi2Get{Real,Integer,Boolean,String}Status.
    pub(super) unsafe fn status_call(
        &mut self,
        name: &'static str,
        c: fmi2Component,
    ) -> fmi2Status {
        unsafe {
            let kind = *self.rng.pick(&[0, 1, 2, 3, -1, 7]);
            let null = self.rng.chance(0.05);
            self.note(format!("{name}({kind}, null={null})"));
            let fns = self.f.fns;
            match name {
                "fmi2GetStatus" => (fns.get_status)(c, kind, or_null(null, &mut [OK])),
                "fmi2GetRealStatus" => (fns.get_real_status)(c, kind, or_null(null, &mut [0.0])),
                "fmi2GetIntegerStatus" => {
                    (fns.get_integer_status)(c, kind, or_null(null, &mut [0]))
                }
                "fmi2GetBooleanStatus" => {
                    (fns.get_boolean_status)(c, kind, or_null(null, &mut [0]))
                }
                _ => (fns.get_string_status)(c, kind, or_null(null, &mut [ptr::null()])),
            }
        }
    }
}
