//! The MODEL.md section 13 variables through the FMU: set by value reference they reach the model
//! (the FMU's run equals the core's bit for bit, sensor and housing outputs included), their
//! limits are refused with the physics' message, and FMU states carry the slip and noise state
//! (a state saved and restored mid-run, serialized, continues bit-identically).

use bearing::fmu::variables::vr;
use bearing::fmu::BearingFmu;
use bearing::model::cases::run_sampled;
use bearing::model::{
    BearingParams, DefectLocation, HousingParams, Inputs, Simulation, SimulationSettings,
};

use crate::harness::*;

type F = Fmu<BearingFmu>;

/// Every section 13 parameter away from its default.
fn realism_params() -> BearingParams {
    BearingParams {
        defect_location: DefectLocation::OuterRace,
        outer_defect_angle: 0.1,
        ball_defect_start_angle: 0.2,
        housing: HousingParams {
            enabled: true,
            mass: 4.0,
            stiffness: 2.0e7,
            damping: 1500.0,
            sensor_frequency: 3000.0,
            sensor_damping_ratio: 0.04,
            sensor_direction: 0.3,
        },
        slip: 0.015,
        seed: 12,
        sensor_noise: 0.2,
        ..BearingParams::default()
    }
}

/// An instance with `realism_params()` set through the FMI functions, initialized at t = 0.
fn realism_fmu() -> F {
    let p = realism_params();
    let h = p.housing;
    let f = F::new();
    assert_eq!(f.setup(None, 0.0, None), OK);
    assert_eq!(
        f.set_real(
            &[
                vr::OUTER_DEFECT_ANGLE,
                vr::BALL_DEFECT_START_ANGLE,
                vr::HOUSING_MASS,
                vr::HOUSING_STIFFNESS,
                vr::HOUSING_DAMPING,
                vr::SENSOR_FREQUENCY,
                vr::SENSOR_DAMPING_RATIO,
                vr::SENSOR_DIRECTION,
                vr::SLIP,
                vr::SENSOR_NOISE,
            ],
            &[
                p.outer_defect_angle,
                p.ball_defect_start_angle,
                h.mass,
                h.stiffness,
                h.damping,
                h.sensor_frequency,
                h.sensor_damping_ratio,
                h.sensor_direction,
                p.slip,
                p.sensor_noise,
            ],
        ),
        OK
    );
    assert_eq!(
        f.set_integer(
            &[vr::DEFECT_LOCATION, vr::SEED],
            &[p.defect_location.index(), p.seed as i32]
        ),
        OK
    );
    assert_eq!(f.set_boolean(&[vr::HOUSING], &[1]), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    f
}

fn steps(f: &F, k0: u32, n: u32) -> Vec<Vec<f64>> {
    (k0..k0 + n)
        .map(|k| {
            assert_eq!(f.do_step(f64::from(k) * H, H), OK);
            f.outputs()
        })
        .collect()
}

#[test]
fn the_realism_variables_reach_the_model_and_the_run_is_the_core_run() {
    let f = realism_fmu();
    let p = realism_params();
    let i = Inputs::default();
    let mut core = Simulation::new(p, i, SimulationSettings::default(), 0.0).unwrap();
    let reference = run_sampled(&mut core, H, 300, |_| i).unwrap();
    let run = steps(&f, 0, 300);
    for (k, (a, o)) in run.iter().zip(&reference[1..]).enumerate() {
        assert_eq!(*a, core_outputs(o), "step {k}");
    }
    // Read back as set.
    assert_eq!(
        f.get_integer(&[vr::DEFECT_LOCATION, vr::SEED]),
        (OK, vec![1, 12])
    );
    assert_eq!(f.get_boolean(&[vr::HOUSING]), (OK, vec![1]));
    assert_eq!(f.real(vr::SENSOR_FREQUENCY), 3000.0);
    assert_eq!(f.real(vr::SLIP), 0.015);
    // The pedestal moves and the sensor reads.
    assert!(run.iter().any(|o| o[17] != 0.0) && run.iter().any(|o| o[19] != 0.0));
}

#[test]
fn fmu_states_carry_slip_and_noise_and_continue_bit_identically() {
    let f = realism_fmu();
    // Past a slip knot: one cage revolution at 1797 rpm is 0.084 s = 1008 steps.
    steps(&f, 0, 1020);
    let state = f.get_state();
    let bytes = f.serialize(state);
    let reference = steps(&f, 1020, 60);
    // Back in the same instance.
    assert_eq!(f.set_state(state), OK);
    assert_eq!(steps(&f, 1020, 60), reference);
    // In a fresh instance, through the bytes.
    let g = F::new();
    let mut restored = std::ptr::null_mut();
    assert_eq!(g.deserialize(&bytes, &mut restored), OK);
    assert_eq!(g.set_state(restored), OK);
    assert_eq!(steps(&g, 1020, 60), reference);
    let mut bad = bytes.clone();
    let middle = bytes.len() / 2;
    bad[middle] ^= 0x01;
    assert_eq!(g.deserialize(&bad, &mut std::ptr::null_mut()), ERROR);
    assert!(g.log.last_error().contains("checksum mismatch"));
    g.free_state(restored);
    f.free_state(state);
}

#[test]
fn out_of_range_realism_values_are_refused_naming_the_field() {
    // Outside the XML's range: refused at once by the glue.
    let f = F::new();
    assert_eq!(f.set_integer(&[vr::DEFECT_LOCATION], &[3]), ERROR);
    assert_eq!(
        f.log.last_error(),
        "fmi2SetInteger: defect_location (vr 120) = 3 is outside its range [0, 2]"
    );
    for (r, value, name) in [
        (vr::SEED, None, "seed"),
        (vr::SLIP, Some(0.6), "slip"),
        (vr::SENSOR_NOISE, Some(-1.0), "sensor_noise"),
    ] {
        let g = F::new();
        let status = match value {
            None => g.set_integer(&[r], &[-1]),
            Some(x) => g.set_real(&[r], &[x]),
        };
        assert_eq!(status, ERROR, "{name}");
        assert!(g.log.last_error().contains(name), "{}", g.log.last_error());
    }
    // Within the XML's range but not physical: refused when the bearing is built.
    let h = F::new();
    assert_eq!(h.set_real(&[vr::SENSOR_FREQUENCY], &[0.0]), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR);
    let m = h.log.last_error();
    assert!(
        m.contains("sensor_frequency = 0 is out of range: must be > 0"),
        "{m}"
    );
}

/// Without the housing the sensor reads the ring's acceleration along its axis ψ; the FMU keeps
/// the axis's cosine and sine for the run, so they must follow every way ψ reaches it.
#[test]
fn the_rigid_sensor_follows_sensor_direction_set_before_initialization_and_restored() {
    let along = |f: &F, psi: f64| {
        let (s, x) = f.get_real(&[vr::AX, vr::AY, vr::SENSOR_ACCELERATION]);
        f.ok(s, "fmi2GetReal");
        let (sin, cos) = f64::sin_cos(psi);
        assert!(x[0] != 0.0 && x[1] != 0.0, "{x:?}");
        let expected = x[0] * cos + x[1] * sin;
        assert!(
            (x[2] - expected).abs() <= 1e-12 * expected.abs(),
            "psi {psi}: sensor {} against {expected}",
            x[2]
        );
    };
    // Set twice before initialization: the last value counts.
    let f = F::in_init("sensor along psi");
    for psi in [0.3, 1.1] {
        f.ok(f.set_real(&[vr::SENSOR_DIRECTION], &[psi]), "fmi2SetReal");
    }
    f.ok(f.exit_init(), "fmi2ExitInitializationMode");
    steps(&f, 0, 40);
    along(&f, 1.1);
    // Restored, in memory and from bytes, into an instance whose sensor points elsewhere (ψ =
    // 0, the default).
    let state = f.get_state();
    let bytes = f.serialize(state);
    let reference = steps(&f, 40, 5);
    let g = F::stepped("sensor at psi 0", 40);
    along(&g, 0.0);
    assert_eq!(g.set_state(state), OK);
    along(&g, 1.1);
    let h = F::stepped("sensor at psi 0, restored from bytes", 40);
    let mut restored = std::ptr::null_mut();
    assert_eq!(h.deserialize(&bytes, &mut restored), OK);
    assert_eq!(h.set_state(restored), OK);
    along(&h, 1.1);
    for restored in [&g, &h] {
        assert_eq!(steps(restored, 40, 5), reference);
        along(restored, 1.1);
    }
    h.free_state(restored);
    f.free_state(state);
}
