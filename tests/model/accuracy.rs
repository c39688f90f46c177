//! Accuracy of the solvers on the five MODEL.md cases: adaptive at the default tolerance against
//! a converged reference (tolerance 1e-10), convergence with tolerance, Newmark-β against the
//! reference.

use bearing::model::cases::{cases, relative_acceleration_error, Case, CWRU_SAMPLE_RATE};
use bearing::model::{AdaptiveMethod, Outputs, SimulationSettings, SolverKind};

fn run(case: &Case, settings: SimulationSettings) -> Vec<Outputs> {
    case.run(settings, CWRU_SAMPLE_RATE)
        .unwrap_or_else(|e| panic!("case {}: {e}", case.number))
}

fn newmark(case: &Case, step: f64) -> Vec<Outputs> {
    run(
        case,
        SimulationSettings {
            solver: SolverKind::Newmark,
            newmark_step: step,
            ..case.settings
        },
    )
}

fn adaptive(case: &Case, tolerance: f64) -> Vec<Outputs> {
    run(
        case,
        SimulationSettings {
            tolerance,
            ..case.settings
        },
    )
}

/// MODEL.md section 7: at the default tolerance, ẍ at 12 kHz within 1e-3 · max|ẍ| of the
/// converged solution over the first 0.1 s, for every case.
#[test]
fn adaptive_default_tolerance_meets_the_accuracy_target_on_all_cases() {
    for method in [
        AdaptiveMethod::DormandPrince5,
        AdaptiveMethod::DormandPrince853,
        AdaptiveMethod::PerRegime,
        AdaptiveMethod::Nystrom,
    ] {
        let mut report = String::new();
        let mut worst: f64 = 0.0;
        for case in cases() {
            let with = |tolerance: f64| {
                run(
                    &case,
                    SimulationSettings {
                        tolerance,
                        adaptive_method: method,
                        ..case.settings
                    },
                )
            };
            let reference = with(1e-10);
            let default = with(SimulationSettings::default().tolerance);
            let err = relative_acceleration_error(&default, &reference);
            report += &format!("case {}: {err:.2e}; ", case.number);
            worst = worst.max(err);
        }
        println!("{method:?}, relative ax error at tolerance 1e-6: {report}");
        assert!(worst < 1e-3, "{method:?}: {report}");
    }
}

#[test]
fn adaptive_error_falls_as_the_tolerance_tightens() {
    let case = cases()[0];
    let reference = adaptive(&case, 1e-10);
    let errors: Vec<f64> = [1e-4, 1e-6, 1e-8]
        .iter()
        .map(|&tol| relative_acceleration_error(&adaptive(&case, tol), &reference))
        .collect();
    println!("case 1 errors at 1e-4, 1e-6, 1e-8: {errors:?}");
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    assert!(errors[2] < 1e-5, "{errors:?}");
}

#[test]
fn newmark_agrees_with_the_converged_solution_and_the_paper_step_is_measured() {
    let case = cases()[0];
    let reference = adaptive(&case, 1e-10);
    let fine = relative_acceleration_error(&newmark(&case, 1e-6), &reference);
    let paper = relative_acceleration_error(&newmark(&case, 1e-4), &reference);
    println!(
        "Newmark vs adaptive 1e-10, case 1: step 1e-6 s -> {fine:.3e}, step 1e-4 s -> {paper:.3e}"
    );
    assert!(fine < 1e-2, "Newmark at 1e-6 s: {fine:.3e} of max|ax|");
    // The paper's 1e-4 s step puts about one step inside a defect pass: it is far coarser.
    assert!(
        paper > 10.0 * fine,
        "Newmark at the paper's 1e-4 s: {paper:.3e} of max|ax| (1e-6 s: {fine:.3e})"
    );
}

#[test]
fn newmark_is_second_order_on_the_bearing() {
    // Halving the step quarters the error (against the adaptive reference), away from the
    // round-off floor.
    let case = cases()[0];
    let reference = adaptive(&case, 1e-10);
    let err = |step: f64| relative_acceleration_error(&newmark(&case, step), &reference);
    let (e1, e2) = (err(4e-6), err(2e-6));
    let order = (e1 / e2).log2();
    println!("Newmark order on case 1: {order:.2} ({e1:.3e} at 4 µs, {e2:.3e} at 2 µs)");
    assert!((1.6..2.4).contains(&order), "order {order}: {e1:e} {e2:e}");
}

/// Operating points that none of the checked cases covers, one per corner of what the paper's
/// studies span (MODEL.md section 10) plus a slipping one: (speed \[rpm\], W \[mm\], load \[N\],
/// start at equilibrium, slip \[-\]). The error estimates' weights of the Nyström pairs were
/// chosen on the five checked cases; these points show what the default gives elsewhere.
const OFF_CASE_POINTS: [(f64, f64, [f64; 2], bool, f64); 8] = [
    (500.0, 0.5, [300.0, 0.0], true, 0.0),
    (3000.0, 0.3, [1200.0, 0.0], true, 0.0),
    (6000.0, 1.0, [200.0, 0.0], true, 0.0),
    (12_000.0, 0.1778, [1500.0, 0.0], true, 0.0),
    (15_500.0, 2.0, [300.0, 0.0], true, 0.0),
    (15_500.0, 0.5, [1500.0, -400.0], true, 0.0),
    (1797.0, 1.5, [600.0, 0.0], false, 0.0),
    (1797.0, 0.1778, [300.0, 0.0], true, 0.02),
];

/// MODEL.md section 7's target at the default tolerance on [`OFF_CASE_POINTS`], over 0.05 s,
/// for the default method; the per-regime Dormand–Prince method is printed beside it.
#[test]
fn default_tolerance_meets_the_accuracy_target_off_the_checked_cases() {
    use bearing::model::cases::run_sampled;
    use bearing::model::{rpm_to_rad_per_s, BearingParams, Inputs, Simulation};
    let mut report = String::new();
    let mut worst: f64 = 0.0;
    for (rpm, width_mm, load, start_at_equilibrium, slip) in OFF_CASE_POINTS {
        let inputs = Inputs {
            load_x: load[0],
            load_y: load[1],
            shaft_speed: rpm_to_rad_per_s(rpm),
            defect_width: width_mm * 1e-3,
        };
        let params = BearingParams {
            slip,
            ..BearingParams::default()
        };
        let with = |method: AdaptiveMethod, tolerance: f64| {
            let settings = SimulationSettings {
                tolerance,
                adaptive_method: method,
                start_at_equilibrium,
                ..SimulationSettings::default()
            };
            let mut sim = Simulation::new(params, inputs, settings, 0.0).unwrap();
            run_sampled(&mut sim, 1.0 / CWRU_SAMPLE_RATE, 600, |_| inputs)
                .unwrap_or_else(|e| panic!("{rpm} rpm, W {width_mm} mm: {e}"))
        };
        let default_method = SimulationSettings::default().adaptive_method;
        let tolerance = SimulationSettings::default().tolerance;
        let error =
            |method| relative_acceleration_error(&with(method, tolerance), &with(method, 1e-10));
        let (default, per_regime) = (error(default_method), error(AdaptiveMethod::PerRegime));
        report += &format!(
            "{rpm} rpm, W {width_mm} mm, {load:?} N, equilibrium {start_at_equilibrium}, \
             slip {slip}: {default:.2e} ({per_regime:.2e} per regime)\n"
        );
        worst = worst.max(default);
    }
    println!("relative ax error at tolerance 1e-6 off the checked cases:\n{report}");
    assert!(worst < 1e-3, "{report}");
}
