//! Many FMI 3.0 instances at once: instances in eight threads, each with its own load, give the
//! same bits as the same runs one after another, and the FMI 3.0 instance gives the same bits as
//! the FMI 2.0 instance of the same library at equal steps (one model binding behind both).

#[path = "fmi/harness/mod.rs"]
mod harness;

use bearing::fmu::variables::vr;
use bearing::fmu::BearingFmu;
use harness::fmi3::*;
use harness::{Fmu, ALL_REAL_OUTPUTS};

const STEPS: usize = 120;

fn run3(load_x: f64) -> Vec<u64> {
    let f = Fmu3::with(false).expect("instantiate");
    assert_eq!(f.set_f64(&[vr::LOAD_X], &[load_x]), OK);
    assert_eq!(f.enter_init(None, 0.0, None), OK);
    assert_eq!(f.exit_init(), OK);
    f.output_bits(0, STEPS)
}

#[test]
fn eight_threads_give_the_bits_of_eight_sequential_runs() {
    let loads: Vec<f64> = (0..8).map(|i| 150.0 + 60.0 * i as f64).collect();
    let sequential: Vec<Vec<u64>> = loads.iter().map(|l| run3(*l)).collect();
    let threads: Vec<_> = loads
        .iter()
        .map(|l| {
            let l = *l;
            std::thread::spawn(move || run3(l))
        })
        .collect();
    for (i, t) in threads.into_iter().enumerate() {
        assert_eq!(
            t.join().expect("thread"),
            sequential[i],
            "load {}",
            loads[i]
        );
    }
    assert_ne!(
        sequential[0], sequential[1],
        "different loads give different runs"
    );
}

#[test]
fn fmi3_and_fmi2_instances_give_identical_bits_at_equal_steps() {
    for housing in [false, true] {
        fmi3_equals_fmi2(housing);
    }
}

fn fmi3_equals_fmi2(housing: bool) {
    let outputs = ALL_REAL_OUTPUTS;
    let load = [310.0, 25.0];
    let inputs = [vr::LOAD_X, vr::LOAD_Y];
    let f = Fmu3::with(false).expect("instantiate");
    assert_eq!(f.set_f64(&inputs, &load), OK);
    assert_eq!(f.set_bool(&[vr::HOUSING], &[housing]), OK);
    assert_eq!(f.enter_init(Some(1e-6), 0.0, None), OK);
    assert_eq!(f.exit_init(), OK);
    let f2 = Fmu::<BearingFmu>::named("bearing");
    f2.ok(f2.set_real(&inputs, &load), "fmi2SetReal");
    f2.ok(
        f2.set_boolean(&[vr::HOUSING], &[i32::from(housing)]),
        "fmi2SetBoolean",
    );
    f2.ok(f2.setup(Some(1e-6), 0.0, None), "fmi2SetupExperiment");
    f2.ok(f2.enter_init(), "fmi2EnterInitializationMode");
    f2.ok(f2.exit_init(), "fmi2ExitInitializationMode");
    for k in 0..STEPS {
        let t = k as f64 * H;
        f2.ok(f2.do_step(t, H), "fmi2DoStep");
        assert_eq!(f.do_step(t, H).status, OK);
        let fmi2_values = f2.outputs();
        let fmi3_values = f.f64s(&outputs);
        for (i, (a, b)) in fmi2_values.iter().zip(&fmi3_values).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "output vr {} at step {k}",
                outputs[i]
            );
        }
    }
    let housing_x = f.f64(vr::HOUSING_X);
    assert_eq!(housing_x != 0.0, housing, "housing_x = {housing_x}");
}
