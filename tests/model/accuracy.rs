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
