//! The FMI 3.0 state machine of the bearing FMU through its exported C functions: the standard's
//! calling sequence works; every call outside it, and every refused argument, returns fmi3Error
//! with the function and the reason logged, leaves the values unchanged and puts the instance in
//! Terminated, from which fmi3SetFMUState or fmi3Reset bring it back.

#[path = "fmi/harness/mod.rs"]
mod harness;

use std::ffi::{CStr, CString};
use std::ptr;

use bearing::fmu::variables::{vr, INSTANTIATION_TOKEN};
use bearing::fmu::*;
use harness::fmi3::*;

/// The independent variable `time`.
const TIME: u32 = 0;

#[test]
fn version_and_instantiation_refusals_name_the_reason() {
    // SAFETY: a static string.
    assert_eq!(
        unsafe { CStr::from_ptr(fmi3GetVersion()) }.to_str(),
        Ok("3.0")
    );
    let log = Log::default();
    assert!(instantiate("b", "{not-the-token}", true, false, &log).is_null());
    assert!(
        log.last_error().contains("is not this FMU's"),
        "{:?}",
        log.entries()
    );
    assert!(instantiate("  ", INSTANTIATION_TOKEN, true, false, &log).is_null());
    assert!(log
        .last_error()
        .contains("instanceName must be a non-empty string"));
    assert!(instantiate("b", INSTANTIATION_TOKEN, true, true, &log).is_null());
    assert!(log.last_error().contains("hasEventMode = false"));
    let name = CString::new("b").unwrap();
    let env = (&log as *const Log).cast_mut().cast();
    // SAFETY: valid strings and a logger with a Log environment.
    unsafe {
        let token = CString::new(INSTANTIATION_TOKEN).unwrap();
        let me = fmi3InstantiateModelExchange(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            0,
            0,
            env,
            Some(log_message),
        );
        assert!(me.is_null());
        assert!(log.last_error().contains("Co-Simulation only"));
        let vrs = [vr::X];
        let cs = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            0,
            0,
            0,
            0,
            vrs.as_ptr(),
            1,
            env,
            Some(log_message),
            None,
        );
        assert!(cs.is_null());
        assert!(log.last_error().contains("intermediateUpdate"));
    }
}

#[test]
fn a_whole_run_then_reset_repeats_it_bit_for_bit() {
    let f = Fmu3::new();
    let run = |f: &Fmu3| -> Vec<u64> {
        assert_eq!(f.enter_init(Some(1e-6), 0.0, Some(0.01)), OK);
        assert_eq!(f.exit_init(), OK);
        let h = 1.0 / 12_000.0;
        let mut bits = Vec::new();
        for k in 0..120 {
            let s = f.do_step(k as f64 * h, h);
            assert_eq!(s.status, OK);
            assert!(!s.event_handling_needed && !s.terminate && !s.early_return);
            assert_eq!(s.last_successful_time, (k + 1) as f64 * h);
            assert_eq!(f.f64(TIME), (k + 1) as f64 * h, "time is origin + n h");
            bits.extend(f.f64s(&REAL_OUTPUTS).iter().map(|x| x.to_bits()));
        }
        assert_eq!(f.terminate(), OK);
        assert!(
            f.f64(vr::X).is_finite(),
            "final values readable in Terminated"
        );
        bits
    };
    let first = run(&f);
    assert_eq!(f.reset(), OK);
    assert_eq!(run(&f), first);
}

#[test]
fn calls_outside_the_state_machine_are_refused_and_change_nothing() {
    let f = Fmu3::new();
    // Instantiated: no step, no outputs yet, no exit.
    assert_eq!(f.do_step(0.0, 1e-4).status, ERROR);
    let message = f.log.last_error();
    assert!(
        message.starts_with(
            "[bearing] fmi3DoStep: illegal call sequence: the instance is in state Instantiated"
        ),
        "{message}"
    );
    assert!(message.contains("Terminated; fmi3SetFMUState or fmi3Reset recover it"));
    assert_eq!(
        f.enter_init(None, 0.0, None),
        ERROR,
        "Terminated after the error"
    );
    assert_eq!(f.reset(), OK);
    assert_eq!(
        f.get_f64_n(&[vr::X], 1).0,
        ERROR,
        "outputs have no value before initialization"
    );
    assert!(f
        .log
        .last_error()
        .contains("x (vr 100) has no value before fmi3EnterInitializationMode"));
    assert_eq!(f.reset(), OK);
    assert_eq!(
        f.f64(vr::LOAD_X),
        300.0,
        "start values are readable in Instantiated"
    );
    assert_eq!(f.exit_init(), ERROR);
    assert_eq!(f.reset(), OK);

    let f = Fmu3::initialized(0.0, Some(0.001));
    let saved = f.get_state();
    // Fixed parameters cannot change in Step Mode; inputs can.
    f.refused(
        f.set_f64(&[vr::DAMPING], &[100.0]),
        "damping (vr 20) cannot be set in state Step Mode",
    );
    assert_eq!(f.f64(vr::DAMPING), 200.0);
    assert_eq!(f.set_f64(&[vr::LOAD_X], &[400.0]), ERROR, "Terminated now");
    assert_eq!(f.set_state(saved), OK);
    assert_eq!(f.set_f64(&[vr::LOAD_X], &[400.0]), OK);
    // A refused value in a multi-value set changes none of them.
    f.refused(
        f.set_f64(&[vr::LOAD_Y, vr::DEFECT_WIDTH], &[50.0, -1.0]),
        "defect_width (vr 4) = -1 is outside its range [0, +inf)",
    );
    assert_eq!(f.f64s(&[vr::LOAD_X, vr::LOAD_Y]), [400.0, 0.0]);
    assert_eq!(f.set_state(saved), OK);
    assert_eq!(f.f64(vr::LOAD_X), 300.0, "the saved input came back");
    // Time: the communication point must match, the stop time holds.
    f.refused(
        f.do_step(0.5, 1e-4).status,
        "does not match the instance's time 0",
    );
    assert_eq!(f.set_state(saved), OK);
    f.refused(f.do_step(0.0, 0.002).status, "past the stop time 0.001 s");
    assert_eq!(f.set_state(saved), OK);
    assert_eq!(f.do_step(0.0, 0.001).status, OK);
    assert_eq!(
        f.enter_configuration(),
        ERROR,
        "no tunable structural parameter"
    );
    assert_eq!(f.set_state(saved), OK);
    assert_eq!(f.terminate(), OK);
    assert_eq!(f.terminate(), ERROR);
    f.free_state(saved);
}

#[test]
fn functions_of_other_interfaces_refuse_with_their_name() {
    let f = Fmu3::initialized(0.0, None);
    // SAFETY: a live instance; these functions do not touch their array arguments.
    unsafe {
        assert_eq!(fmi3EnterEventMode(f.c), ERROR);
        assert!(f
            .log
            .last_error()
            .starts_with("[bearing] fmi3EnterEventMode: illegal call sequence"));
        assert_eq!(fmi3Reset(f.c), OK);
        f.refused(fmi3SetTime(f.c, 1.0), "fmi3SetTime");
        assert_eq!(fmi3Reset(f.c), OK);
        let mut n = 0usize;
        f.refused(
            fmi3GetNumberOfVariableDependencies(f.c, vr::X, &mut n),
            "providesPerElementDependencies = false",
        );
        assert_eq!(fmi3Reset(f.c), OK);
        let vrs = [vr::X];
        let mut value = 0.0f32;
        f.refused(
            fmi3GetFloat32(f.c, vrs.as_ptr(), 1, &mut value, 1),
            "x (vr 100) is a Float64, not a Float32",
        );
        assert_eq!(
            fmi3GetFloat32(f.c, ptr::null(), 0, ptr::null_mut(), 0),
            OK,
            "an empty call"
        );
    }
}

#[test]
fn ball_count_is_a_structural_parameter_set_in_configuration_mode() {
    let f = Fmu3::new();
    assert_eq!(f.get_u64(&[vr::BALL_COUNT]), (OK, vec![9]));
    f.refused(
        f.set_u64(&[vr::BALL_COUNT], &[12]),
        "call fmi3EnterConfigurationMode in Instantiated first",
    );
    assert_eq!(f.reset(), OK);
    assert_eq!(f.enter_configuration(), OK);
    assert_eq!(
        f.set_f64(&[vr::LOAD_X], &[100.0]),
        ERROR,
        "only structural parameters here"
    );
    assert_eq!(f.reset(), OK);
    assert_eq!(f.enter_configuration(), OK);
    f.refused(
        f.set_u64(&[vr::BALL_COUNT], &[65]),
        "ball_count (vr 10) = 65 is outside its range [3, 64]",
    );
    assert_eq!(f.reset(), OK);
    assert_eq!(f.enter_configuration(), OK);
    assert_eq!(f.set_u64(&[vr::BALL_COUNT], &[12]), OK);
    assert_eq!(f.exit_configuration(), OK);
    assert_eq!(f.get_u64(&[vr::BALL_COUNT]), (OK, vec![12]));
    assert_eq!(f.enter_init(None, 0.0, None), OK);
    assert_eq!(f.exit_init(), OK);
    let h = 1e-4;
    for k in 0..20 {
        assert_eq!(f.do_step(k as f64 * h, h).status, OK);
    }
    // ball_loads has ball_count elements; nValues must count them all.
    f.refused(
        f.get_f64_n(&[vr::BALL_LOADS], 9).0,
        "nValues = 9, but the 1 value references need 12 values",
    );
    assert_eq!(f.reset(), OK);
    let f = Fmu3::initialized(0.0, None);
    // At the start state and after steps (where the loads are computed on request).
    for k in 0..=30 {
        if k > 0 {
            assert_eq!(f.do_step((k - 1) as f64 * h, h).status, OK);
        }
        let (s, loads) = f.get_f64_n(&[vr::X, vr::BALL_LOADS, vr::MAX_BALL_LOAD], 11);
        assert_eq!(s, OK);
        let (x, balls, max) = (loads[0], &loads[1..10], loads[10]);
        assert!(x > 0.0);
        assert_eq!(balls.iter().cloned().fold(0.0, f64::max), max, "step {k}");
        let (_, loaded) = f.get_i32(&[vr::LOADED_BALLS]);
        assert_eq!(balls.iter().filter(|q| **q > 0.0).count() as i32, loaded[0]);
    }
}
