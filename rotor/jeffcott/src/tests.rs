//! The rotor against closed-form results (static deflection, unbalance response), its
//! snapshots and its refusals.

use super::*;

fn run(rotor: &mut JeffcottRotor, t_end: f64, steps: u32) {
    let t0 = rotor.time();
    for k in 1..=steps {
        rotor
            .advance_to(t0 + (t_end - t0) * f64::from(k) / f64::from(steps))
            .expect("advance");
    }
}

/// A rotor at t = 0: the defaults, then what `change` makes of them.
fn rotor_with(
    change: impl FnOnce(&mut RotorParams, &mut RotorInputs, &mut RotorSettings),
) -> JeffcottRotor {
    let (mut params, mut inputs, mut settings) = Default::default();
    change(&mut params, &mut inputs, &mut settings);
    JeffcottRotor::new(params, inputs, settings, 0.0).expect("new")
}

#[test]
fn defaults_are_the_documented_rig() {
    let p = RotorParams::default();
    p.validate().expect("defaults valid");
    assert!((p.natural_frequency() - 225.08).abs() < 0.01);
    assert!((p.damping_ratio() - 0.0200).abs() < 1e-4);
    // ISO 21940 grade G = e_per ω with e_per = m_u e_u / m_d: 2.45 mm/s at 1797 rpm.
    let grade = p.unbalance() / p.disk_mass * CWRU_SHAFT_SPEED;
    assert!((grade - 2.446e-3).abs() < 1e-5, "{grade}");
}

#[test]
fn at_equilibrium_without_unbalance_the_shaft_carries_the_static_load() {
    let mut rotor = rotor_with(|params, inputs, _| {
        params.unbalance_mass = 0.0;
        params.static_load_y = -120.0;
        (inputs.journal.x, inputs.journal.y) = (2.9e-5, -1e-6);
    });
    let o = rotor.outputs();
    assert!((o.journal_force_x - 300.0).abs() < 1e-9, "{o:?}");
    assert!((o.journal_force_y + 120.0).abs() < 1e-9, "{o:?}");
    assert!((o.disk_x - (2.9e-5 + 3.0e-5)).abs() < 1e-15);
    run(&mut rotor, 0.05, 600);
    let o = rotor.outputs();
    assert!((o.journal_force_x - 300.0).abs() < 1e-6, "{o:?}");
    assert!(o.disk_ax.abs() < 1e-4, "{o:?}");
}

#[test]
fn unbalance_response_matches_the_closed_form_with_the_journal_held() {
    // Steady state of m ẍ + c ẋ + k x = U ω² cos ωt: amplitude U ω² / √((k − m ω²)² + (c ω)²).
    let omega = 600.0; // rad/s, near enough to the 1414 rad/s mode to matter
    let mut rotor = rotor_with(|params, inputs, settings| {
        params.static_load_x = 0.0;
        inputs.shaft_speed = omega;
        settings.tolerance = 1e-9;
    });
    let params = *rotor.params();
    // Transient decays as exp(−ζ ω_n t) = exp(−28 t): 0.6 s leaves 5e-8 of it.
    run(&mut rotor, 0.6, 600);
    let (k, m, c) = (
        params.shaft_stiffness,
        params.disk_mass,
        params.shaft_damping,
    );
    let expected = params.unbalance() * omega * omega
        / ((k - m * omega * omega).powi(2) + (c * omega).powi(2)).sqrt();
    let mut peak: f64 = 0.0;
    for _ in 0..200 {
        let t = rotor.time() + 1e-4;
        rotor.advance_to(t).expect("advance");
        let o = rotor.outputs();
        peak = peak.max(o.disk_x.hypot(o.disk_y));
    }
    assert!(
        (peak - expected).abs() < 1e-4 * expected,
        "orbit radius {peak} vs closed form {expected}"
    );
}

#[test]
fn shaft_angle_is_integrated_across_speed_changes() {
    let mut rotor = rotor_with(|_, _, _| {});
    rotor.advance_to(0.01).expect("advance");
    let mut inputs = *rotor.inputs();
    inputs.shaft_speed = -100.0;
    rotor.set_inputs(inputs).expect("set");
    rotor.advance_to(0.03).expect("advance");
    let expected = CWRU_SHAFT_SPEED * 0.01 - 100.0 * 0.02;
    assert!((rotor.outputs().shaft_angle - expected).abs() < 1e-12);
}

#[test]
fn damping_force_uses_the_relative_velocity() {
    let rotor = rotor_with(|_, inputs, _| inputs.journal.vx = 0.01);
    // Disk at rest, journal moving at +10 mm/s: the shaft pulls the journal back by c_s v.
    let o = rotor.outputs();
    assert!(
        (o.journal_force_x - (300.0 - 283.0 * 0.01)).abs() < 1e-9,
        "{o:?}"
    );
}

#[test]
fn snapshot_continues_bit_identically() {
    let mut a = rotor_with(|_, _, settings| settings.start_at_equilibrium = false);
    run(&mut a, 0.01, 120);
    let mut b = JeffcottRotor::from_snapshot(a.snapshot()).expect("restore");
    run(&mut a, 0.02, 120);
    run(&mut b, 0.02, 120);
    assert_eq!(a.outputs(), b.outputs());
    assert_eq!(a.solver_stats(), b.solver_stats());
}

#[test]
fn unphysical_values_are_refused_by_name() {
    let bad = RotorParams {
        shaft_stiffness: -1.0,
        ..RotorParams::default()
    };
    let e = JeffcottRotor::new(bad, RotorInputs::default(), RotorSettings::default(), 0.0)
        .expect_err("negative stiffness");
    assert_eq!(
        e.to_string(),
        "shaft_stiffness = -1 is out of range: must be > 0"
    );
    let mut rotor = rotor_with(|_, _, _| {});
    let mut inputs = *rotor.inputs();
    inputs.journal.x = f64::NAN;
    assert!(rotor.set_inputs(inputs).is_err());
    assert_eq!(*rotor.inputs(), RotorInputs::default());
    assert!(rotor.advance_to(-1.0).is_err());
}
