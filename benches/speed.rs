//! Speed figures, each with its target (a benchmark that prints, not a timed test):
//! `cargo bench --bench speed`, or every figure of docs/PERFORMANCE.md with `scripts/bench.sh`.
//! Each figure is the best of several runs (after two untimed ones) of 1 simulated second at 12 kHz output, with the
//! solver's counters and the accuracy against a tolerance-1e-10 run of the same method. Times
//! are the thread's CPU time (the wall clock is printed too): on a machine shared with builds
//! the wall clock measures the neighbours.

use std::time::Instant;

use bearing::model::cases::{cases, relative_acceleration_error, run_sampled, CWRU_SAMPLE_RATE};
use bearing::model::{
    rpm_to_rad_per_s, AdaptiveMethod, BearingParams, HousingParams, Inputs, Outputs, Simulation,
    SimulationSettings, SolverStats,
};

#[path = "../tests/fmi/harness/mod.rs"]
mod harness;

use bearing::fmu::variables::GUID;
use bearing::fmu::{fmi2DoStep, fmi2GetReal, BearingFmu};
use fmi2::types::{fmi2Status, fmi2True};

const REPEATS: usize = 7;

/// Runs before the timed ones, not counted: the first runs of a process (cold caches, a vCPU
/// still being scheduled in) measured up to 16 % slower than the rest (case 1, 5.00 against
/// 4.32 ms, the first figure of two otherwise equal runs of this benchmark).
const WARM_UP: usize = 2;

use bearing::fmu::REAL_OUTPUTS as OUTPUTS;

/// Best thread CPU time \[s\] of 12,000 fmi2DoStep of 1/12,000 s, each followed by fmi2GetReal of
/// the 17 Real outputs, through the exported C functions in-process (defaults: case 1).
fn through_the_c_abi() -> f64 {
    let mut best = f64::INFINITY;
    for run in 0..WARM_UP + REPEATS {
        let Ok(fmu) = harness::Fmu::<BearingFmu>::with("bench", GUID, false) else {
            panic!("fmi2Instantiate refused");
        };
        assert_eq!(fmu.setup(None, 0.0, None), fmi2Status::fmi2OK);
        assert_eq!(fmu.enter_init(), fmi2Status::fmi2OK);
        assert_eq!(fmu.exit_init(), fmi2Status::fmi2OK);
        let mut values = [0.0; OUTPUTS.len()];
        let h = 1.0 / CWRU_SAMPLE_RATE;
        let start = harness::thread_cpu_seconds();
        for k in 0..12_000 {
            // SAFETY: a live instance, arrays of the stated lengths.
            unsafe {
                assert_eq!(
                    fmi2DoStep(fmu.c, k as f64 * h, h, fmi2True),
                    fmi2Status::fmi2OK
                );
                assert_eq!(
                    fmi2GetReal(fmu.c, OUTPUTS.as_ptr(), OUTPUTS.len(), values.as_mut_ptr()),
                    fmi2Status::fmi2OK
                );
            }
        }
        if run >= WARM_UP {
            best = best.min(harness::thread_cpu_seconds() - start);
        }
        assert!(values[4].is_finite());
    }
    best
}

fn simulate(
    params: BearingParams,
    inputs: Inputs,
    tolerance: f64,
    method: AdaptiveMethod,
) -> (Vec<Outputs>, SolverStats, f64) {
    let mut best = f64::INFINITY;
    let mut wall_best = f64::INFINITY;
    let mut result = None;
    // A reference run at a tight tolerance is run once, untimed.
    let (warm_up, repeats) = if tolerance < 1e-9 {
        (0, 1)
    } else {
        (WARM_UP, REPEATS)
    };
    for run in 0..warm_up + repeats {
        let start = Instant::now();
        let cpu_start = harness::thread_cpu_seconds();
        let mut sim = Simulation::new(
            params,
            inputs,
            SimulationSettings {
                tolerance,
                adaptive_method: method,
                ..Default::default()
            },
            0.0,
        )
        .expect("valid case");
        let out = run_sampled(&mut sim, 1.0 / CWRU_SAMPLE_RATE, 12_000, |_| inputs)
            .expect("run completes");
        let cpu = harness::thread_cpu_seconds() - cpu_start;
        if run >= warm_up {
            wall_best = wall_best.min(start.elapsed().as_secs_f64());
            best = best.min(cpu);
        }
        result = Some((out, sim.solver_stats()));
    }
    let (out, stats) = result.expect("at least one run");
    if tolerance >= 1e-9 {
        println!(
            "  (best wall-clock {:.2} ms, best thread CPU {:.2} ms)",
            wall_best * 1e3,
            best * 1e3
        );
    }
    (out, stats, best)
}

/// Prints one run's figure against a target in ms per simulated second; returns the CPU time
/// \[s\].
fn report(
    name: &str,
    params: BearingParams,
    inputs: Inputs,
    method: AdaptiveMethod,
    target_ms: f64,
) -> f64 {
    let (reference, _, _) = simulate(params, inputs, 1e-10, method);
    let (out, stats, seconds) = simulate(
        params,
        inputs,
        SimulationSettings::default().tolerance,
        method,
    );
    let error = relative_acceleration_error(&out, &reference);
    let ms = seconds * 1e3;
    println!(
        "{name}, {method:?}: {ms:.2} ms CPU per simulated second ({:.0}x real time; target <= {target_ms:.1} ms: {}), \
         {} steps, {} rejected, {} rhs evaluations ({:.1} ns each), ax error {error:.2e} of max|ax|",
        1e3 / ms,
        if ms <= target_ms { "met" } else { "MISSED" },
        stats.steps,
        stats.rejected,
        stats.rhs_evaluations,
        seconds * 1e9 / stats.rhs_evaluations as f64,
    );
    seconds
}

/// MODEL.md section 7 for `method` on the five checked cases (the test is
/// tests/model_accuracy.rs; this prints the figures beside the speed).
fn accuracy_of_the_checked_cases(method: AdaptiveMethod) {
    let mut report = String::new();
    let mut worst: f64 = 0.0;
    for case in cases() {
        let with = |tolerance: f64| {
            let settings = SimulationSettings {
                tolerance,
                adaptive_method: method,
                ..case.settings
            };
            case.run(settings, CWRU_SAMPLE_RATE).expect("case runs")
        };
        let err = relative_acceleration_error(&with(1e-6), &with(1e-10));
        report += &format!("case {} {err:.2e}, ", case.number);
        worst = worst.max(err);
    }
    println!(
        "accuracy, {method:?} at tolerance 1e-6 against 1e-10 (MODEL.md section 7): {report}worst {worst:.2e} (target < 1e-3: {})",
        if worst < 1e-3 { "met" } else { "MISSED" }
    );
}

fn main() {
    println!(
        "bearing speed benchmark, {} cores available, one core used",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    let paper = BearingParams::default();
    let hard = Inputs {
        shaft_speed: rpm_to_rad_per_s(15_500.0),
        defect_width: 2e-3,
        ..Inputs::default()
    };
    let default_method = SimulationSettings::default().adaptive_method;
    let native = report(
        "native case 1 (1797 rpm, 300 N, W = 0.1778 mm)",
        paper,
        Inputs::default(),
        default_method,
        5.0,
    );
    report(
        "native hard case (15,500 rpm, 300 N, W = 2 mm)",
        paper,
        hard,
        default_method,
        20.0,
    );
    // The other methods, for comparison.
    for method in [
        AdaptiveMethod::DormandPrince5,
        AdaptiveMethod::DormandPrince853,
        AdaptiveMethod::PerRegime,
    ] {
        report("native case 1", paper, Inputs::default(), method, 5.0);
        report("native hard case", paper, hard, method, 20.0);
    }
    accuracy_of_the_checked_cases(default_method);
    // MODEL.md 13.2 and 13.3: the housing with the E3 parameters (the defaults), then with slip.
    let housing = BearingParams {
        housing: HousingParams {
            enabled: true,
            ..HousingParams::default()
        },
        ..paper
    };
    // Their target is the ratio to the paper model: at most twice its time.
    let with_housing = report(
        "native case 1 with the housing",
        housing,
        Inputs::default(),
        default_method,
        2e3 * native,
    );
    let with_slip = report(
        "native case 1 with the housing and slip 0.01",
        BearingParams {
            slip: 0.01,
            ..housing
        },
        Inputs::default(),
        default_method,
        2e3 * native,
    );
    println!(
        "housing: {:.2}x the paper model's cost; housing with slip: {:.2}x (target <= 2x: {})",
        with_housing / native,
        with_slip / native,
        if with_slip <= 2.0 * native {
            "met"
        } else {
            "MISSED"
        }
    );
    let abi = through_the_c_abi();
    let ratio = abi / native;
    println!(
        "through the C ABI, case 1: 12,000 fmi2DoStep + fmi2GetReal(17 outputs): {:.2} ms CPU \
         ({:.0}x real time; target <= 5 ms: {}), {ratio:.3}x the native figure (target <= 1.2x: {})",
        abi * 1e3,
        1.0 / abi,
        if abi <= 5e-3 { "met" } else { "MISSED" },
        if ratio <= 1.2 { "met" } else { "MISSED" }
    );
}
