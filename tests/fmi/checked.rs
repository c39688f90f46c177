//! The getters and setters remember the value-reference array they checked last (one per type and
//! direction) and skip its checks when the same array comes again in the same state. What a
//! host changes must still be seen: an array rewritten in place (same pointer, other contents),
//! a different length over the same buffer, a reference that became invalid, a value outside
//! its limits, a state in which the array is no longer allowed. Each is refused with the
//! variable or the reference and the limit named, exactly as without the remembered array, and a
//! valid change reads the new variables. FMI 2.0 and FMI 3.0 (the shared getters and setters).
//! And in initialization mode, where no simulation is kept, the values read are the start
//! state's.

use bearing::fmu::variables::vr;
use bearing::fmu::{BearingFmu, REAL_OUTPUTS};

use crate::harness::fmi3::{self as h3, Fmu3};
use crate::harness::*;

type B = Fmu<BearingFmu>;

/// fmi2GetReal of the first `n` references of `vrs` into `out`, through the host's own arrays
/// (the same pointers at every call, as a host passes them).
fn get_real_into(f: &B, vrs: &[u32], n: usize, out: &mut [f64]) -> fmi2Status {
    assert!(n <= vrs.len() && n <= out.len());
    // SAFETY: arrays of at least `n` elements.
    unsafe { (f.fns.get_real)(f.c, vrs.as_ptr(), n, out.as_mut_ptr()) }
}

/// fmi2SetReal of `vrs` to `values`, through the host's own arrays.
fn set_real_from(f: &B, vrs: &[u32], values: &[f64]) -> fmi2Status {
    assert_eq!(vrs.len(), values.len());
    // SAFETY: arrays of the given length.
    unsafe { (f.fns.set_real)(f.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
}

/// A stepped instance that has read the 17 Real outputs twice through `vrs` (remembered).
fn reading(name: &str, vrs: &[u32], out: &mut [f64]) -> B {
    let f = B::stepped(name, 3);
    for _ in 0..2 {
        f.ok(
            get_real_into(&f, vrs, REAL_OUTPUTS.len(), out),
            "fmi2GetReal",
        );
    }
    f
}

#[test]
fn an_array_rewritten_in_place_reads_its_new_variables() {
    let mut vrs = REAL_OUTPUTS;
    let mut out = [f64::NAN; REAL_OUTPUTS.len()];
    let f = reading("rewritten", &vrs, &mut out);
    let ax = out[4];
    assert_eq!(vrs[4], vr::AX);
    // Same pointer, same length: AX replaced by the input load_x and a parameter.
    vrs[4] = vr::LOAD_X;
    vrs[5] = vr::INNER_RING_MASS;
    f.ok(get_real_into(&f, &vrs, vrs.len(), &mut out), "fmi2GetReal");
    assert_eq!(out[4], f.real(vr::LOAD_X));
    assert_eq!(out[5], f.real(vr::INNER_RING_MASS));
    assert_ne!(out[4], ax);
    // And back: the outputs again, as at first.
    vrs[4] = vr::AX;
    vrs[5] = vr::AY;
    f.ok(get_real_into(&f, &vrs, vrs.len(), &mut out), "fmi2GetReal");
    assert_eq!(out[4].to_bits(), ax.to_bits());
}

#[test]
fn an_unknown_or_mistyped_reference_written_into_a_remembered_array_is_refused() {
    for (bad, needles) in [
        (
            UNKNOWN_VR,
            ["unknown value reference 9999", "no Real variable"],
        ),
        (vr::BALL_COUNT, ["ball_count (vr 10)", "Integer"]),
    ] {
        let mut vrs = REAL_OUTPUTS;
        let mut out = [f64::NAN; REAL_OUTPUTS.len()];
        let f = reading("rewritten to a bad reference", &vrs, &mut out);
        vrs[16] = bad;
        f.refuses("fmi2GetReal", &needles, |f| {
            get_real_into(f, &vrs, vrs.len(), &mut out)
        });
        f.assert_recovers();
    }
}

#[test]
fn a_different_length_over_the_same_buffer_is_checked_as_a_new_array() {
    let mut vrs = [UNKNOWN_VR; REAL_OUTPUTS.len() + 1];
    vrs[..REAL_OUTPUTS.len()].copy_from_slice(&REAL_OUTPUTS);
    let mut out = [f64::NAN; REAL_OUTPUTS.len() + 1];
    let f = reading("lengths", &vrs, &mut out);
    let all = out;
    // Shorter: a prefix of the remembered array, the same values.
    f.ok(get_real_into(&f, &vrs, 5, &mut out), "fmi2GetReal of 5");
    assert_eq!(out[..5], all[..5]);
    // Longer: the 18th reference is not a variable.
    f.refuses("fmi2GetReal", &["unknown value reference 9999"], |f| {
        get_real_into(f, &vrs, vrs.len(), &mut out)
    });
}

#[test]
fn a_remembered_set_still_checks_every_value_and_every_rewritten_reference() {
    let inputs = [vr::LOAD_X, vr::LOAD_Y, vr::SHAFT_SPEED, vr::DEFECT_WIDTH];
    let start = [250.0, -300.0, 30.0, 1e-4];
    let f = B::stepped("sets", 2);
    for _ in 0..3 {
        f.ok(set_real_from(&f, &inputs, &start), "fmi2SetReal");
    }
    assert_eq!(f.real(vr::LOAD_X), 250.0);
    // Values outside the limits or not finite, in the remembered array.
    for (k, bad, needles) in [
        (
            3,
            1.0,
            [
                "defect_width",
                "= 1 is out of range: must be in [0, ball_diameter",
            ],
        ),
        (2, f64::NAN, ["shaft_speed (vr 3)", "NaN"]),
    ] {
        let f = B::stepped("remembered set, bad value", 2);
        f.ok(set_real_from(&f, &inputs, &start), "fmi2SetReal");
        f.ok(set_real_from(&f, &inputs, &start), "fmi2SetReal");
        let mut values = start;
        values[k] = bad;
        f.refuses("fmi2SetReal", &needles, |f| {
            set_real_from(f, &inputs, &values)
        });
    }
    // An output and a fixed parameter written into the remembered array.
    for (bad, needles) in [
        (vr::X, ["x (vr 100)", "it is an output"]),
        (vr::DAMPING, ["damping", "fixed parameter"]),
    ] {
        let f = B::stepped("remembered set, bad reference", 2);
        let mut vrs = inputs;
        f.ok(set_real_from(&f, &vrs, &start), "fmi2SetReal");
        f.ok(set_real_from(&f, &vrs, &start), "fmi2SetReal");
        vrs[1] = bad;
        f.refuses("fmi2SetReal", &needles, |f| set_real_from(f, &vrs, &start));
    }
}

#[test]
fn an_array_remembered_in_initialization_mode_is_checked_again_after_it() {
    // A parameter may be set in initialization mode, not after fmi2ExitInitializationMode.
    let f = B::in_init("states");
    let vrs = [vr::LOAD_X, vr::DAMPING];
    let values = [250.0, f.real(vr::DAMPING)];
    f.ok(set_real_from(&f, &vrs, &values), "fmi2SetReal");
    f.ok(set_real_from(&f, &vrs, &values), "fmi2SetReal");
    f.ok(f.exit_init(), "fmi2ExitInitializationMode");
    f.refuses("fmi2SetReal", &["damping", "fixed parameter"], |f| {
        set_real_from(f, &vrs, &values)
    });
}

/// fmi3GetFloat64 of `vrs` with nValues = `n`, through the host's own arrays.
fn get_f64_into(f: &Fmu3, vrs: &[u32], out: &mut [f64], n: usize) -> h3::fmi3Status {
    assert!(n <= out.len());
    // SAFETY: arrays of the given lengths.
    unsafe { bearing::fmu::fmi3GetFloat64(f.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) }
}

#[test]
fn fmi3_a_remembered_array_follows_its_contents_its_count_and_the_time() {
    let time_vr = 0;
    let mut vrs = [time_vr, vr::X, vr::AX, vr::LOAD_X];
    let mut out = [f64::NAN; 4];
    let f = Fmu3::initialized(0.0, None);
    // Read first: any other fmi3GetFloat64 array would replace the remembered one.
    let (load_x, mass) = (f.f64(vr::LOAD_X), f.f64(vr::INNER_RING_MASS));
    assert_ne!(load_x, mass);
    for k in 0..3 {
        assert_eq!(f.do_step(k as f64 * H, H).status, h3::OK);
        assert_eq!(get_f64_into(&f, &vrs, &mut out, 4), h3::OK);
        // The independent variable is read at every call, not remembered.
        assert_eq!(out[0], (k + 1) as f64 * H);
        assert_eq!(out[3], load_x);
    }
    // Rewritten in place to another valid variable: its value.
    vrs[3] = vr::INNER_RING_MASS;
    assert_eq!(get_f64_into(&f, &vrs, &mut out, 4), h3::OK);
    assert_eq!(out[3], mass);
    // nValues that does not match the remembered array.
    assert_eq!(get_f64_into(&f, &vrs, &mut out, 4), h3::OK);
    let message = f.refused(get_f64_into(&f, &vrs, &mut out, 3), "nValues = 3");
    assert!(message.contains("need 4 values"), "{message}");
}

#[test]
fn fmi3_an_invalid_reference_or_state_after_a_remembered_success_is_refused() {
    let mut vrs = [vr::X, vr::AX];
    let mut out = [f64::NAN; 2];
    let f = Fmu3::initialized(0.0, None);
    assert_eq!(f.do_step(0.0, H).status, h3::OK);
    for _ in 0..2 {
        assert_eq!(get_f64_into(&f, &vrs, &mut out, 2), h3::OK);
    }
    // The time written in place of x: read from the instance's clock, not the model.
    vrs[0] = 0;
    assert_eq!(get_f64_into(&f, &vrs, &mut out, 2), h3::OK);
    assert_eq!(out[0], H);
    vrs[0] = vr::X;
    vrs[1] = UNKNOWN_VR;
    f.refused(
        get_f64_into(&f, &vrs, &mut out, 2),
        "unknown value reference 9999",
    );
    // Outputs are not computed yet in Instantiated: the array remembered in Step Mode is
    // checked again there.
    vrs[1] = vr::AX;
    assert_eq!(f.reset(), h3::OK);
    f.refused(get_f64_into(&f, &vrs, &mut out, 2), "x (vr 100)");
}

/// Before fmi3ExitInitializationMode the values are those of the start state the current values
/// give (built for the call, not kept), its per-ball loads included; the same array read again
/// after a set that changes the start state follows it.
#[test]
fn fmi3_in_initialization_mode_the_outputs_and_ball_loads_are_the_start_state() {
    let f = Fmu3::with(false).expect("instantiation");
    assert_eq!(f.enter_init(None, 0.0, None), h3::OK);
    let vrs = [vr::MAX_BALL_LOAD, vr::BALL_LOADS];
    let read = |f: &Fmu3| {
        let (s, values) = f.get_f64_n(&vrs, 10);
        assert_eq!(s, h3::OK, "{:?}", f.log.entries());
        let loads = &values[1..];
        assert!(loads.iter().any(|q| *q > 0.0), "{values:?}");
        assert_eq!(loads.iter().cloned().fold(0.0, f64::max), values[0]);
        values[0]
    };
    let at_start_load = read(&f);
    assert_eq!(f.set_f64(&[vr::LOAD_Y], &[-3000.0]), h3::OK);
    assert!(read(&f) > 2.0 * at_start_load);
}
