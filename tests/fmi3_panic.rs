//! The FMI 3.0 panic guard on the real bearing FMU (built with `--features panic-test`): a panic
//! inside fmi3SetFloat64 or fmi3DoStep returns fmi3Error with the panic's text in the log, the
//! host survives, no value changed, and fmi3SetFMUState or fmi3Reset make the instance usable.

#![cfg(feature = "panic-test")]

#[path = "fmi/harness/mod.rs"]
mod harness;

use bearing::fmu::variables::vr;
use fmi3::PANIC_TEST_VALUE;
use harness::fmi3::*;

#[test]
fn a_panic_in_a_set_is_an_error_and_changes_nothing() {
    let f = Fmu3::initialized(0.0, None);
    let saved = f.get_state();
    assert_eq!(f.set_f64(&[vr::LOAD_X], &[PANIC_TEST_VALUE]), ERROR);
    let message = f.log.last_error();
    assert!(
        message.contains("fmi3SetFloat64: internal error (panic): panic-test: load_x = "),
        "{message}"
    );
    assert_eq!(f.f64(vr::LOAD_X), 300.0);
    assert_eq!(
        f.do_step(0.0, 1e-4).status,
        ERROR,
        "Terminated after the panic"
    );
    assert_eq!(f.set_state(saved), OK);
    assert_eq!(f.do_step(0.0, 1e-4).status, OK);
    f.free_state(saved);
}

#[test]
fn a_panic_in_a_step_is_an_error_and_reset_recovers() {
    let f = Fmu3::initialized(0.0, None);
    assert_eq!(f.do_step(0.0, PANIC_TEST_VALUE.abs()).status, ERROR);
    assert!(f
        .log
        .last_error()
        .contains("fmi3DoStep: internal error (panic): panic-test"));
    assert_eq!(f.reset(), OK);
    assert_eq!(f.enter_init(None, 0.0, None), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.do_step(0.0, 1e-4).status, OK);
}
