//! MODEL.md section 13 in the model core: outer-race and ball defects, the housing with its
//! sensor, slip and sensor noise. Accuracy on the checked cases E1–E3 (13.6) and on a slip case
//! and a CWRU-geometry case, the defect events, determinism (seeds, snapshots), and the trends
//! the physics predicts (pass rates, slip jitter).

use std::f64::consts::TAU;

use bearing::model::cases::{run_sampled, CWRU_SAMPLE_RATE};
use bearing::model::defect::MergedEvents;
use bearing::model::dynamics::{BearingModel, StepSystem};
use bearing::model::slip::SlipSegment;
use bearing::model::{
    characteristic_frequencies, BearingParams, DefectLocation, HousingParams, Inputs, Outputs,
    Simulation, SimulationSettings, SolverKind,
};

use crate::{start, with_each_solver};

const INCH: f64 = 25.4e-3;

/// The housing of MODEL.md 13.6 case E3.
fn e3_housing() -> HousingParams {
    HousingParams {
        enabled: true,
        mass: 5.0,
        stiffness: 1.5e7,
        damping: 2000.0,
        sensor_frequency: 3500.0,
        sensor_damping_ratio: 0.05,
        sensor_direction: 0.0,
    }
}

/// The test bearing as CWRU states it (MODEL.md 13.5), defect depth 0.011 in.
fn cwru_geometry() -> BearingParams {
    BearingParams {
        ball_count: 9,
        ball_diameter: 0.3126 * INCH,
        pitch_diameter: 1.537 * INCH,
        contact_angle: 0.0,
        defect_depth: 0.011 * INCH,
        ..BearingParams::default()
    }
}

fn simulate(
    params: BearingParams,
    inputs: Inputs,
    settings: SimulationSettings,
    duration: f64,
    rate: f64,
) -> Vec<Outputs> {
    let mut sim = start(params, inputs, settings);
    let n = (duration * rate).round() as usize;
    run_sampled(&mut sim, 1.0 / rate, n, |_| inputs).expect("run")
}

fn at_tolerance(params: BearingParams, inputs: Inputs, tolerance: f64) -> Vec<Outputs> {
    let settings = SimulationSettings {
        tolerance,
        ..SimulationSettings::default()
    };
    simulate(params, inputs, settings, 0.1, CWRU_SAMPLE_RATE)
}

/// max_k |a_k − b_k| / max_k |b_k| of one output.
fn relative_error(run: &[Outputs], reference: &[Outputs], output: fn(&Outputs) -> f64) -> f64 {
    let peak = reference
        .iter()
        .fold(0.0_f64, |m, o| m.max(output(o).abs()));
    let worst = run
        .iter()
        .zip(reference)
        .fold(0.0_f64, |m, (a, b)| m.max((output(a) - output(b)).abs()));
    worst / peak
}

/// MODEL.md 13.6 and section 7: at the default tolerance, x-acceleration (and with the housing
/// `sensor_acceleration`) at 12 kHz within 1e-3 of its peak in a converged run (tolerance 1e-10)
/// over 0.1 s. E1–E3, plus a slip case and a CWRU-geometry case.
#[test]
fn realism_cases_meet_the_accuracy_target() {
    let p = BearingParams::default();
    let i = Inputs::default();
    let cases: Vec<(&str, BearingParams, Inputs)> = vec![
        (
            "E1 outer race",
            BearingParams {
                defect_location: DefectLocation::OuterRace,
                outer_defect_angle: 0.0,
                ..p
            },
            i,
        ),
        (
            "E2 ball",
            BearingParams {
                defect_location: DefectLocation::Ball,
                ball_defect_start_angle: 0.0,
                ..p
            },
            i,
        ),
        (
            "E3 inner race, housing",
            BearingParams {
                housing: e3_housing(),
                ..p
            },
            i,
        ),
        (
            "outer race, housing, slip 0.02",
            BearingParams {
                defect_location: DefectLocation::OuterRace,
                housing: e3_housing(),
                slip: 0.02,
                seed: 7,
                ..p
            },
            i,
        ),
        (
            "CWRU geometry, OR021@6, housing, slip 0.01",
            BearingParams {
                defect_location: DefectLocation::OuterRace,
                housing: e3_housing(),
                slip: 0.01,
                seed: 3,
                ..cwru_geometry()
            },
            Inputs {
                defect_width: 0.021 * INCH,
                ..i
            },
        ),
        (
            "CWRU geometry, B007, housing, slip 0.01",
            BearingParams {
                defect_location: DefectLocation::Ball,
                housing: e3_housing(),
                slip: 0.01,
                seed: 3,
                ..cwru_geometry()
            },
            Inputs {
                defect_width: 0.007 * INCH,
                ..i
            },
        ),
    ];
    let mut report = String::new();
    let mut worst: f64 = 0.0;
    for (name, params, inputs) in cases {
        let reference = at_tolerance(params, inputs, 1e-10);
        let default = at_tolerance(params, inputs, SimulationSettings::default().tolerance);
        let ax = relative_error(&default, &reference, |o| o.ax);
        let sensor = relative_error(&default, &reference, |o| o.sensor_acceleration);
        report += &format!("{name}: ax {ax:.2e}, sensor_acceleration {sensor:.2e}\n");
        worst = worst.max(ax).max(sensor);
    }
    println!("relative error at tolerance 1e-6 against 1e-10:\n{report}");
    assert!(worst < 1e-3, "{report}");
}

/// Entries and exits over `duration` from t = 0, every ball at its cage position.
fn event_count(params: BearingParams, inputs: Inputs, duration: f64) -> usize {
    let model = BearingModel::new(params, inputs.defect_width).unwrap();
    StepSystem::new(&model, inputs, 0.0, 0.0, 0.0)
        .defect_events(duration)
        .count()
}

#[test]
fn every_ball_passing_an_outer_race_defect_and_both_races_of_a_ball_defect_are_events() {
    let i = Inputs::default();
    let f = characteristic_frequencies(&BearingParams::default(), i.shaft_speed);
    let defect_on = |defect_location| BearingParams {
        defect_location,
        ..Default::default()
    };
    let (outer, ball) = (
        defect_on(DefectLocation::OuterRace),
        defect_on(DefectLocation::Ball),
    );
    let per_second = |params, inputs| event_count(params, inputs, 1.0) as f64;
    // One entry and one exit per ball pass: 2 BPFO per second.
    let n = per_second(outer, i);
    assert!((n - 2.0 * f.bpfo).abs() <= 2.0, "{n} vs 2 x {}", f.bpfo);
    // Reverse rotation passes as often.
    let mut back = i;
    back.shaft_speed = -i.shaft_speed;
    let n_back = per_second(outer, back);
    assert!((n_back - 2.0 * f.bpfo).abs() <= 2.0, "{n_back}");
    // A ball defect meets a race twice per spin: entries and exits at 2 x 2 BSF.
    let n = per_second(ball, i);
    assert!((n - 4.0 * f.bsf).abs() <= 2.0, "{n} vs 4 x {}", f.bsf);
    // Healthy: none.
    let healthy = Inputs {
        defect_width: 0.0,
        ..i
    };
    assert_eq!(event_count(outer, healthy, 1.0), 0);
    assert_eq!(event_count(ball, healthy, 1.0), 0);

    // With slip every ball has its own lattice: over one knot interval (one cage revolution)
    // each ball passes the outer-race defect once, Z entries and Z exits.
    // The defect half a ball spacing from ball 1's start, so that no pass straddles the
    // segment's ends (knots at cage angles 0 and 2π).
    let slipping = BearingParams {
        slip: 0.02,
        outer_defect_angle: TAU / 18.0,
        ..outer
    };
    let model = BearingModel::new(slipping, i.defect_width).unwrap();
    let cage_speed = model.cage_speed(i.shaft_speed);
    let segment = SlipSegment::new(&slipping, 0.0, 0.0, cage_speed);
    assert!((segment.end_time * cage_speed - TAU).abs() < 1e-9);
    let system = StepSystem::new(&model, i, 0.0, 0.0, 0.0).with_slip(Some(&segment));
    let end = 0.99 * segment.end_time;
    let mut merged = MergedEvents::new(0.0, 0.0, []);
    system.slipped_defect_events(&segment, end, &mut merged);
    let events: Vec<f64> = merged.collect();
    assert_eq!(events.len(), 2 * 9, "{events:?}");
    assert!(events.windows(2).all(|w| w[1] > w[0]));
}

/// A step sees only the balls that can reach a defect edge within it: split into short pieces,
/// the events of a knot interval must be those of the interval in one piece.
#[test]
fn slipped_events_of_short_steps_are_those_of_the_whole_interval() {
    let i = Inputs::default();
    for location in [
        DefectLocation::InnerRace,
        DefectLocation::OuterRace,
        DefectLocation::Ball,
    ] {
        let params = BearingParams {
            defect_location: location,
            slip: 0.05,
            seed: 77,
            outer_defect_angle: TAU / 18.0,
            ..BearingParams::default()
        };
        let model = BearingModel::new(params, 1e-3).unwrap();
        let inputs = Inputs {
            defect_width: 1e-3,
            ..i
        };
        let cage_speed = model.cage_speed(inputs.shaft_speed);
        let segment = SlipSegment::new(&params, 0.0, 0.0, cage_speed);
        let end = 0.999 * segment.end_time;
        let whole_system = StepSystem::new(&model, inputs, 0.0, 0.0, 0.0).with_slip(Some(&segment));
        let mut merged = MergedEvents::new(0.0, 0.0, []);
        whole_system.slipped_defect_events(&segment, end, &mut merged);
        let whole: Vec<f64> = merged.by_ref().collect();
        let pieces = 997;
        let mut split = Vec::new();
        for k in 0..pieces {
            let (a, b) = (
                end * k as f64 / pieces as f64,
                end * (k + 1) as f64 / pieces as f64,
            );
            let (shaft, cage) = (inputs.shaft_speed * a, cage_speed * a);
            let system = StepSystem::new(&model, inputs, a, shaft, cage).with_slip(Some(&segment));
            system.slipped_defect_events(&segment, b, &mut merged);
            split.extend(merged.by_ref());
        }
        assert!(whole.len() >= 4, "{location:?}: {}", whole.len());
        assert_eq!(
            whole.len(),
            split.len(),
            "{location:?}: {whole:?} vs {split:?}"
        );
        for (a, b) in whole.iter().zip(&split) {
            assert!((a - b).abs() < 1e-12, "{location:?}: {a} vs {b}");
        }
    }
}

/// Every output of a run, bit for bit: their serialized bytes (postcard writes each f64's bits).
fn bits(run: &[Outputs]) -> Vec<u8> {
    postcard::to_stdvec(run).expect("outputs serialize")
}

fn everything_on(seed: u64) -> BearingParams {
    BearingParams {
        defect_location: DefectLocation::OuterRace,
        housing: e3_housing(),
        slip: 0.02,
        seed,
        sensor_noise: 0.5,
        ..BearingParams::default()
    }
}

#[test]
fn equal_seeds_give_bit_identical_runs_and_different_seeds_differ() {
    let i = Inputs::default();
    let s = SimulationSettings::default();
    let a = simulate(everything_on(42), i, s, 0.05, CWRU_SAMPLE_RATE);
    let b = simulate(everything_on(42), i, s, 0.05, CWRU_SAMPLE_RATE);
    assert_eq!(bits(&a), bits(&b));
    let c = simulate(everything_on(43), i, s, 0.05, CWRU_SAMPLE_RATE);
    assert_ne!(bits(&a), bits(&c));
    // The seed moves the balls (not only the noise): the ring's motion differs too.
    assert!(a.iter().zip(&c).any(|(x, y)| x.ax != y.ax));
    // Newmark-β is deterministic as well.
    let nm = SimulationSettings {
        solver: SolverKind::Newmark,
        ..s
    };
    let d = simulate(everything_on(42), i, nm, 0.005, CWRU_SAMPLE_RATE);
    let e = simulate(everything_on(42), i, nm, 0.005, CWRU_SAMPLE_RATE);
    assert_eq!(bits(&d), bits(&e));
}

#[test]
fn a_snapshot_taken_mid_run_continues_bit_identically() {
    for settings in with_each_solver(SimulationSettings::default()) {
        let i = Inputs::default();
        let dt = 1.0 / CWRU_SAMPLE_RATE;
        let mut sim = start(everything_on(9), i, settings);
        // Past a knot (one cage revolution is 0.084 s) when adaptive; Newmark-β is slower.
        let (before, after) = match settings.solver {
            SolverKind::Adaptive => (1100, 300),
            SolverKind::Newmark => (40, 20),
        };
        run_sampled(&mut sim, dt, before, |_| i).unwrap();
        let snapshot = sim.snapshot();
        let bytes = postcard::to_stdvec(&snapshot).unwrap();
        let decoded: bearing::model::Snapshot = postcard::from_bytes(&bytes).unwrap();
        let mut restored = Simulation::from_snapshot(decoded).unwrap();
        assert_eq!(bits(&[sim.outputs()]), bits(&[restored.outputs()]));
        let a = run_sampled(&mut sim, dt, after, |_| i).unwrap();
        let b = run_sampled(&mut restored, dt, after, |_| i).unwrap();
        assert_eq!(bits(&a), bits(&b), "{:?}", settings.solver);
        assert_eq!(sim.solver_stats(), restored.solver_stats());
    }
}

#[test]
fn a_snapshot_whose_state_does_not_match_its_housing_parameter_is_refused() {
    let mut sim = start(
        everything_on(1),
        Inputs::default(),
        SimulationSettings::default(),
    );
    sim.advance_to(1e-3).unwrap();
    let mut s = sim.snapshot();
    s.params.housing.enabled = false;
    let err = Simulation::from_snapshot(s).unwrap_err();
    assert_eq!(err.field(), "housing", "{err}");
}

/// 48 kHz: fine enough to time each ball's entry into the defect.
const PASS_RATE: f64 = 48_000.0;

/// The defect passes of one run.
struct Passes {
    /// The outputs at [`PASS_RATE`].
    run: Vec<Outputs>,
    /// Instants at which the defect excitation turns on: each is a ball entering the defect [s].
    times: Vec<f64>,
    /// The mean and the standard deviation of the intervals between them [s].
    mean: f64,
    spread: f64,
}

/// `params` at the default inputs and settings over `duration` seconds.
fn passes(params: BearingParams, duration: f64) -> Passes {
    let settings = SimulationSettings::default();
    let run = simulate(params, Inputs::default(), settings, duration, PASS_RATE);
    let times: Vec<f64> = run
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].defect_excitation == 0.0 && w[1].defect_excitation > 0.0)
        .map(|(k, _)| (k + 1) as f64 * (1.0 / PASS_RATE))
        .collect();
    let d: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / d.len() as f64;
    Passes {
        run,
        times,
        mean,
        spread: var.sqrt(),
    }
}

#[test]
fn outer_race_passes_come_at_bpfo_and_each_rings_the_sensor() {
    let rate = PASS_RATE;
    let i = Inputs::default();
    let params = BearingParams {
        defect_location: DefectLocation::OuterRace,
        housing: e3_housing(),
        ..BearingParams::default()
    };
    let f = characteristic_frequencies(&params, i.shaft_speed);
    let Passes {
        run,
        times,
        mean,
        spread,
    } = passes(params, 0.5);
    assert!(
        (mean * f.bpfo - 1.0).abs() < 2e-3,
        "mean interval {mean} s, 1/BPFO = {}",
        1.0 / f.bpfo
    );
    // No slip: the passes are periodic to the sampling's resolution.
    assert!(spread < 1.0 / rate, "spread {spread}");
    // Every pass is in the load zone (θ_o = 0 under a load along +x): each rings the sensor.
    let healthy = simulate(
        params,
        Inputs {
            defect_width: 0.0,
            ..i
        },
        SimulationSettings::default(),
        0.5,
        rate,
    );
    let background = healthy
        .iter()
        .skip(2400)
        .fold(0.0_f64, |m, o| m.max(o.sensor_acceleration.abs()));
    for t in &times[1..] {
        let k = (t * rate) as usize;
        let burst = run[k..(k + 48).min(run.len())]
            .iter()
            .fold(0.0_f64, |m, o| m.max(o.sensor_acceleration.abs()));
        assert!(
            burst > 3.0 * background,
            "pass at {t} s: burst {burst} vs healthy {background}"
        );
    }
}

#[test]
fn a_ball_defect_meets_the_races_at_twice_bsf() {
    let params = BearingParams {
        defect_location: DefectLocation::Ball,
        ..BearingParams::default()
    };
    let f = characteristic_frequencies(&params, Inputs::default().shaft_speed);
    let mean = passes(params, 0.3).mean;
    assert!(
        (mean * 2.0 * f.bsf - 1.0).abs() < 2e-3,
        "mean interval {mean} s, 1/(2 BSF) = {}",
        0.5 / f.bsf
    );
}

/// MODEL.md 13.3: with independent deviations of std `slip` × spacing per ball, the interval
/// between two balls passing a fixed point varies with std √2 · slip × the mean interval.
#[test]
fn with_slip_the_pass_intervals_jitter_by_the_slip_and_the_mean_stays_at_bpfo() {
    let slip = 0.02;
    let params = BearingParams {
        defect_location: DefectLocation::OuterRace,
        slip,
        seed: 2024,
        ..BearingParams::default()
    };
    let f = characteristic_frequencies(&params, Inputs::default().shaft_speed);
    let Passes {
        times,
        mean,
        spread,
        ..
    } = passes(params, 2.0);
    let jitter = spread / mean;
    println!(
        "slip {slip}: {} passes, mean interval x BPFO = {:.5}, jitter {jitter:.4} (sqrt 2 x slip = {:.4})",
        times.len(),
        mean * f.bpfo,
        2f64.sqrt() * slip
    );
    assert!((mean * f.bpfo - 1.0).abs() < 5e-3, "{}", mean * f.bpfo);
    let expected = 2f64.sqrt() * slip;
    assert!(
        jitter > 0.7 * expected && jitter < 1.3 * expected,
        "jitter {jitter} of the interval, expected about {expected}"
    );
}

#[test]
fn sensor_noise_is_white_with_the_given_rms_and_leaves_the_dynamics_alone() {
    let i = Inputs::default();
    let s = SimulationSettings::default();
    let quiet = BearingParams {
        housing: e3_housing(),
        seed: 5,
        ..BearingParams::default()
    };
    let noisy = BearingParams {
        sensor_noise: 2.0,
        ..quiet
    };
    let a = simulate(quiet, i, s, 0.2, CWRU_SAMPLE_RATE);
    let b = simulate(noisy, i, s, 0.2, CWRU_SAMPLE_RATE);
    let noise: Vec<f64> = a
        .iter()
        .zip(&b)
        .map(|(x, y)| {
            assert_eq!(x.ax, y.ax, "the noise must not touch the dynamics");
            y.sensor_acceleration - x.sensor_acceleration
        })
        .collect();
    let n = noise.len() as f64;
    let mean = noise.iter().sum::<f64>() / n;
    let rms = (noise.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
    let lag1 = noise.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n * rms * rms);
    assert!((rms / 2.0 - 1.0).abs() < 0.05, "rms {rms}");
    assert!(mean.abs() < 0.1, "mean {mean}");
    assert!(lag1.abs() < 0.05, "lag-1 correlation {lag1}");
}

#[test]
fn without_the_housing_the_sensor_reads_the_ring_along_its_axis() {
    let i = Inputs::default();
    let psi = 0.7;
    let params = BearingParams {
        housing: HousingParams {
            sensor_direction: psi,
            ..HousingParams::default()
        },
        ..BearingParams::default()
    };
    let run = simulate(
        params,
        i,
        SimulationSettings::default(),
        0.01,
        CWRU_SAMPLE_RATE,
    );
    for o in &run {
        assert_eq!((o.housing_x, o.housing_y), (0.0, 0.0));
        let along = o.ax * psi.cos() + o.ay * psi.sin();
        assert!((o.sensor_acceleration - along).abs() <= 1e-12 * (1.0 + along.abs()));
    }
}

#[test]
fn with_the_housing_the_start_is_static_and_the_pedestal_carries_the_load() {
    let i = Inputs {
        load_x: 400.0,
        load_y: -100.0,
        ..Inputs::default()
    };
    let h = e3_housing();
    let params = BearingParams {
        housing: h,
        ..BearingParams::default()
    };
    let o = start(params, i, SimulationSettings::default()).outputs();
    assert!((o.housing_x - 400.0 / h.stiffness).abs() < 1e-18);
    assert!((o.housing_y + 100.0 / h.stiffness).abs() < 1e-18);
    assert_eq!(o.sensor_acceleration, 0.0);
    // The contacts see the ring relative to the pedestal: the paper's equilibrium, shifted.
    let rigid = start(BearingParams::default(), i, SimulationSettings::default()).outputs();
    assert!((o.x - o.housing_x - rigid.x).abs() < 1e-15);
    assert!((o.y - o.housing_y - rigid.y).abs() < 1e-15);
    assert!((o.contact_force_x - 400.0).abs() < 1e-6);
    // Zero start: the ring at the pedestal.
    let zero_start = SimulationSettings {
        start_at_equilibrium: false,
        ..SimulationSettings::default()
    };
    let zero = start(params, i, zero_start).outputs();
    assert_eq!((zero.x, zero.y), (zero.housing_x, zero.housing_y));
}

#[test]
fn every_option_runs_backwards_and_with_newmark() {
    for location in [
        DefectLocation::InnerRace,
        DefectLocation::OuterRace,
        DefectLocation::Ball,
    ] {
        for settings in with_each_solver(SimulationSettings::default()) {
            let params = BearingParams {
                defect_location: location,
                ..everything_on(4)
            };
            let i = Inputs {
                shaft_speed: -Inputs::default().shaft_speed,
                defect_width: 1e-3,
                ..Inputs::default()
            };
            let run = simulate(params, i, settings, 0.01, CWRU_SAMPLE_RATE);
            assert!(
                run.iter()
                    .all(|o| o.sensor_acceleration.is_finite() && o.ax.is_finite()),
                "{location:?} {:?}",
                settings.solver
            );
            assert!(run.last().unwrap().cage_angle < 0.0);
        }
    }
}
