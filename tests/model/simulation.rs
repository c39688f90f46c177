//! Behaviour of the Simulation API: start states, input changes, snapshots, errors, edges.

use bearing::model::cases::{cases, run_sampled, CWRU_SAMPLE_RATE};
use bearing::model::{
    rpm_to_rad_per_s, BearingParams, Inputs, ModelError, Simulation, SimulationError,
    SimulationSettings,
};
use proptest::prelude::*;

use crate::{start, start_default, with_each_solver};

const DT: f64 = 1.0 / CWRU_SAMPLE_RATE;

#[test]
fn equilibrium_start_at_the_defaults() {
    let sim = start_default();
    let o = sim.outputs();
    assert!((o.x - 2.9021e-5).abs() < 5e-10, "x = {:e}", o.x);
    assert!(o.y.abs() < 1e-12);
    // At equilibrium only the (tiny) unbalance accelerates the ring.
    let unbalance = 5e-6 * Inputs::default().shaft_speed.powi(2);
    assert!((o.ax - unbalance).abs() < 1e-6, "ax = {}", o.ax);
    assert!((o.contact_force_x - 300.0).abs() < 1e-9);
    assert!((o.bpfi - 162.78).abs() < 0.005);
    assert!(o.loaded_balls >= 3);
}

#[test]
fn zero_start_falls_through_the_clearance() {
    let zero_start = SimulationSettings {
        start_at_equilibrium: false,
        ..Default::default()
    };
    let mut sim = start(BearingParams::default(), Inputs::default(), zero_start);
    let o = sim.outputs();
    assert_eq!((o.x, o.y, o.loaded_balls), (0.0, 0.0, 0));
    assert!(
        (o.ax - 300.0).abs() < 1.0,
        "free fall under 300 N / 1 kg: {}",
        o.ax
    );
    sim.advance_to(0.01).unwrap();
    assert!(
        sim.outputs().x > 20e-6,
        "ring should be resting on the balls"
    );
}

#[test]
fn time_lands_exactly_and_angles_follow_a_changing_speed() {
    let mut sim = start_default();
    let mut expected_shaft = 0.0;
    for k in 0..200 {
        let rpm = 1000.0 + 10.0 * k as f64;
        let speed = rpm_to_rad_per_s(rpm);
        sim.set_inputs(Inputs {
            shaft_speed: speed,
            ..Inputs::default()
        })
        .unwrap();
        let t_end = (k + 1) as f64 * DT;
        sim.advance_to(t_end).unwrap();
        assert_eq!(sim.time(), t_end);
        expected_shaft += speed * DT;
    }
    let o = sim.outputs();
    assert!((o.shaft_angle - expected_shaft).abs() < 1e-12 * expected_shaft);
    let gamma = 8.0 / 38.5;
    assert!((o.cage_angle - expected_shaft * (1.0 - gamma) / 2.0).abs() < 1e-9);
}

#[test]
fn snapshot_restores_and_continues_bit_identically() {
    for settings in with_each_solver(SimulationSettings::default()) {
        let mut sim = start(BearingParams::default(), Inputs::default(), settings);
        run_sampled(&mut sim, DT, 120, |_| Inputs::default()).unwrap();
        let bytes = postcard::to_stdvec(&sim.snapshot()).unwrap();
        let a = run_sampled(&mut sim, DT, 120, |_| Inputs::default()).unwrap();
        let snapshot = postcard::from_bytes(&bytes).unwrap();
        let mut restored = Simulation::from_snapshot(snapshot).unwrap();
        let b = run_sampled(&mut restored, DT, 120, |_| Inputs::default()).unwrap();
        assert_eq!(a, b, "{:?}", settings.solver);
        assert_eq!(sim.solver_stats(), restored.solver_stats());
    }
}

#[test]
fn invalid_inputs_are_refused_and_change_nothing() {
    let mut sim = start_default();
    sim.advance_to(0.001).unwrap();
    let before = sim.snapshot();
    for bad in [
        Inputs {
            defect_width: 8.0e-3,
            ..Inputs::default()
        },
        Inputs {
            load_x: f64::NAN,
            ..Inputs::default()
        },
        Inputs {
            shaft_speed: f64::INFINITY,
            ..Inputs::default()
        },
    ] {
        let err = sim.set_inputs(bad).unwrap_err();
        assert!(matches!(
            err,
            ModelError::OutOfRange { .. } | ModelError::NotFinite { .. }
        ));
        assert_eq!(sim.snapshot(), before);
    }
    let err = sim.advance_to(0.0005).unwrap_err();
    assert!(matches!(err, SimulationError::InvalidTime { .. }));
    assert_eq!(sim.snapshot(), before);
}

#[test]
fn step_cap_stops_at_the_last_good_point() {
    let capped = SimulationSettings {
        max_steps_per_advance: 50,
        ..Default::default()
    };
    let mut sim = start(BearingParams::default(), Inputs::default(), capped);
    let err = sim.advance_to(0.1).unwrap_err();
    let reached = err.time_reached();
    assert!(reached > 0.0 && reached < 0.1, "{err}");
    assert_eq!(sim.time(), reached);
    assert!(err.to_string().contains("50"), "{err}");
    let o = sim.outputs();
    assert!(o.x.is_finite() && o.ax.is_finite());
    // It can go on from there.
    sim.advance_to(reached + DT).unwrap();
}

#[test]
fn edge_conditions_run() {
    let p = BearingParams::default();
    let edge = |name, change: fn(&mut Inputs)| {
        let mut inputs = Inputs::default();
        change(&mut inputs);
        (name, inputs)
    };
    let edge_inputs = [
        edge("no load: ring floats in the clearance", |i| i.load_x = 0.0),
        edge("50 kN", |i| i.load_x = 50e3),
        edge("speed 0", |i| i.shaft_speed = 0.0),
        edge("reverse", |i| i.shaft_speed = -i.shaft_speed),
        edge("W just below d", |i| i.defect_width = 7.99e-3),
    ];
    for (name, inputs) in edge_inputs {
        let mut sim = start(p, inputs, SimulationSettings::default());
        let out =
            run_sampled(&mut sim, DT, 240, |_| inputs).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            out.iter().all(|o| o.x.is_finite() && o.ax.is_finite()),
            "{name}"
        );
    }
    let zero_clearance = BearingParams {
        radial_clearance: 0.0,
        ..p
    };
    let mut sim = start(
        zero_clearance,
        Inputs::default(),
        SimulationSettings::default(),
    );
    run_sampled(&mut sim, DT, 240, |_| Inputs::default()).unwrap();
    // With zero load and zero clearance the ring sits at the centre touching all balls lightly.
    let o = sim.outputs();
    assert!(o.x.is_finite());
}

#[test]
fn reverse_rotation_mirrors_the_defect_passes() {
    // Defect passes happen at BPFI either way round: count the excitation pulses in 0.1 s.
    let count_pulses = |speed: f64| {
        let inputs = Inputs {
            shaft_speed: speed,
            ..Inputs::default()
        };
        let mut sim = start(
            BearingParams::default(),
            inputs,
            SimulationSettings::default(),
        );
        let n = 48_000;
        let out = run_sampled(&mut sim, 0.1 / n as f64, n, |_| inputs).unwrap();
        out.windows(2)
            .filter(|w| w[0].defect_excitation == 0.0 && w[1].defect_excitation > 0.0)
            .count()
    };
    let fwd = count_pulses(Inputs::default().shaft_speed);
    let rev = count_pulses(-Inputs::default().shaft_speed);
    // BPFI 162.78 Hz over 0.1 s: 16 or 17 passes.
    assert!((16..=17).contains(&fwd), "{fwd}");
    assert!((16..=17).contains(&rev), "{rev}");
}

#[test]
fn all_five_cases_run_with_both_solvers() {
    for case in cases() {
        let settings = SimulationSettings {
            newmark_step: 2e-6,
            ..case.settings
        };
        for settings in with_each_solver(settings) {
            let out = case.run(settings, CWRU_SAMPLE_RATE).unwrap();
            assert_eq!(
                out.len(),
                (case.duration * CWRU_SAMPLE_RATE).round() as usize + 1
            );
            assert!(out.iter().all(|o| o.ax.is_finite()), "case {}", case.number);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn equilibrium_balances_any_load(
        fx in -5e3f64..5e3, fy in -5e3f64..5e3, width in 0.0f64..7.9e-3, clearance in 0.0f64..50e-6,
    ) {
        prop_assume!(fx.hypot(fy) > 1.0);
        let params = BearingParams { radial_clearance: clearance, ..Default::default() };
        let inputs = Inputs { load_x: fx, load_y: fy, defect_width: width, ..Default::default() };
        let sim = start(params, inputs, SimulationSettings::default());
        let o = sim.outputs();
        let residual = (o.contact_force_x - fx).hypot(o.contact_force_y - fy);
        prop_assert!(residual < 1e-9, "residual {residual:e} N");
    }

    #[test]
    fn equilibrium_over_eleven_decades_of_load(
        log_load in -6.0f64..5.0, direction in 0.0f64..std::f64::consts::TAU,
        ball_start in 0.0f64..1.0, balls in 3u32..=64,
    ) {
        let load = 10f64.powf(log_load);
        let params = BearingParams { ball_count: balls, ball_start_angle: ball_start, ..Default::default() };
        let inputs = Inputs { load_x: load * direction.cos(), load_y: load * direction.sin(), ..Default::default() };
        let sim = start(params, inputs, SimulationSettings::default());
        let o = sim.outputs();
        let residual = (o.contact_force_x - inputs.load_x).hypot(o.contact_force_y - inputs.load_y);
        prop_assert!(residual < 1e-9_f64.max(1e-14 * load), "load {load}: residual {residual:e} N");
    }

    #[test]
    fn defect_excitation_never_exceeds_its_depth(t in 0.0f64..0.05, width in 0.0f64..7.9e-3) {
        let inputs = Inputs { defect_width: width, ..Default::default() };
        let mut sim = start(BearingParams::default(), inputs, SimulationSettings::default());
        sim.advance_to(t).unwrap();
        let o = sim.outputs();
        prop_assert!(o.defect_excitation >= 0.0);
        prop_assert!(o.defect_excitation <= sim.model().defect().max_depth * (1.0 + 1e-12));
    }
}

#[test]
fn equilibrium_for_tiny_and_huge_loads() {
    for load in [1e-6, 1e-3, 0.1, 1e5] {
        let inputs = Inputs {
            load_x: load * 0.6,
            load_y: -load * 0.8,
            ..Inputs::default()
        };
        let sim = Simulation::new(
            BearingParams::default(),
            inputs,
            SimulationSettings::default(),
            0.0,
        )
        .unwrap_or_else(|e| panic!("load {load}: {e}"));
        let o = sim.outputs();
        let residual = (o.contact_force_x - inputs.load_x).hypot(o.contact_force_y - inputs.load_y);
        assert!(
            residual < 1e-9_f64.max(1e-14 * load),
            "load {load}: residual {residual:e}"
        );
    }
}

/// A snapshot at each of 40 consecutive points continues bit for bit over the next five, the
/// shaft speed changing on the way: the snapshots fall both on places where the orientation was
/// computed directly (its anchor) and on places turned from an anchor.
#[test]
fn snapshots_at_consecutive_points_continue_bit_identically() {
    let inputs = |k: usize| Inputs {
        shaft_speed: rpm_to_rad_per_s(if k % 9 < 5 { 1797.0 } else { 2600.0 }),
        ..Inputs::default()
    };
    let advance = |sim: &mut Simulation, k: usize| {
        sim.set_inputs(inputs(k)).unwrap();
        sim.advance_to((k + 1) as f64 * DT).unwrap();
        format!("{:?}", sim.outputs())
    };
    let mut sim = start_default();
    let mut at_anchor = 0;
    for k in 0..40 {
        advance(&mut sim, k);
        let snapshot = sim.snapshot();
        at_anchor += usize::from(snapshot.anchor_shaft_angle == snapshot.shaft_angle);
        let bytes = postcard::to_stdvec(&snapshot).unwrap();
        let mut restored =
            Simulation::from_snapshot(postcard::from_bytes(&bytes).unwrap()).unwrap();
        let mut original = sim.clone();
        for j in k + 1..k + 6 {
            assert_eq!(
                advance(&mut original, j),
                advance(&mut restored, j),
                "{k} {j}"
            );
        }
    }
    assert!(
        (2..35).contains(&at_anchor),
        "{at_anchor} snapshots at an anchor"
    );
}

#[test]
fn a_snapshot_whose_orientation_anchor_is_out_of_reach_is_refused() {
    let mut sim = start_default();
    sim.advance_to(0.05).unwrap();
    let good = sim.snapshot();
    let mut far = good.clone();
    far.anchor_shaft_angle = good.shaft_angle - 0.3;
    let err = Simulation::from_snapshot(far).unwrap_err();
    assert_eq!(err.field(), "anchor_shaft_angle", "{err}");
    assert!(err.to_string().contains("within 0.25 rad"), "{err}");
    let mut far = good.clone();
    far.anchor_cage_angle = good.cage_angle + 0.26;
    let err = Simulation::from_snapshot(far).unwrap_err();
    assert_eq!(err.field(), "anchor_cage_angle", "{err}");
    let mut nan = good.clone();
    nan.anchor_cage_angle = f64::NAN;
    let err = Simulation::from_snapshot(nan).unwrap_err();
    assert!(
        matches!(
            err,
            ModelError::NotFinite {
                field: "anchor_cage_angle",
                ..
            }
        ),
        "{err}"
    );
    assert!(Simulation::from_snapshot(good).is_ok());
}

/// The frequency outputs are kept with the inputs: they follow every shaft speed set (as
/// magnitudes, for a reversed shaft too) and come back with a restored state.
#[test]
fn the_frequency_outputs_follow_the_shaft_speed_and_a_restored_state() {
    let mut sim = start_default();
    let params = *sim.params();
    for rpm in [1797.0, 3000.0, -2500.0] {
        let inputs = Inputs {
            shaft_speed: rpm_to_rad_per_s(rpm),
            ..Inputs::default()
        };
        sim.set_inputs(inputs).unwrap();
        let f = bearing::model::characteristic_frequencies(&params, inputs.shaft_speed.abs());
        let expected = (f.bpfi, f.bpfo, f.ftf, f.bsf);
        let o = sim.outputs();
        assert_eq!((o.bpfi, o.bpfo, o.ftf, o.bsf), expected, "{rpm} rpm");
        sim.advance_to(sim.time() + DT).unwrap();
        let o = Simulation::from_snapshot(sim.snapshot()).unwrap().outputs();
        assert_eq!(
            (o.bpfi, o.bpfo, o.ftf, o.bsf),
            expected,
            "{rpm} rpm, restored"
        );
    }
}
