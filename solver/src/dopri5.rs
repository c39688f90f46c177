//! Dormand–Prince 5(4) (Dormand & Prince 1980; the DOPRI5 code of Hairer, Nørsett & Wanner):
//! seven stages, first same as last, so six evaluations per step; fifth-order solution with a
//! fourth-order embedded estimate.

use super::adaptive::{attempt_written_out, nonzero_count, nonzero_terms, Control, Tableau};

/// Dormand–Prince 5(4).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dopri5;

const C: [f64; 6] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];
const A2: [f64; 1] = [1.0 / 5.0];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
const A6: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
/// The rows' nonzero terms (index, a_ij): all of them.
const STAGE2: [(usize, f64); nonzero_count(&A2)] = nonzero_terms(&A2);
const STAGE3: [(usize, f64); nonzero_count(&A3)] = nonzero_terms(&A3);
const STAGE4: [(usize, f64); nonzero_count(&A4)] = nonzero_terms(&A4);
const STAGE5: [(usize, f64); nonzero_count(&A5)] = nonzero_terms(&A5);
const STAGE6: [(usize, f64); nonzero_count(&A6)] = nonzero_terms(&A6);
/// Fifth-order weights (stage 2 has weight 0).
const B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];
/// Fifth-order minus embedded fourth-order weights, stages 1..=7 (stage 7 = f at the new point).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// The error weights' nonzero terms (index, weight).
const ERROR: [(usize, f64); nonzero_count(&E)] = nonzero_terms(&E);

impl Tableau for Dopri5 {
    // I control (exponent 1/5, β = 0), factors in [0.2, 10]. DOPRI5's PI controller (β = 0.04)
    // took 5 % more evaluations on the bearing at 15,500 rpm with W = 2 mm, where this pair
    // integrates throughout, and 0.5 % more on case 1 (MODEL.md section 9).
    const CONTROL: Control = Control::new(5, 0.0, 0.2, 10.0);
    const C: &'static [f64] = &C;
    const A: &'static [&'static [f64]] = &[&A2, &A3, &A4, &A5, &A6];
    const B: &'static [f64] = &B;
    const E: &'static [f64] = &E;
    const E_LOW: Option<&'static [f64]> = None;

    attempt_written_out!(
        /// The stages written out (see `attempt_written_out`; the rows have no zero weights).
        [STAGE2, STAGE3, STAGE4, STAGE5, STAGE6],
        B,
        ERROR,
        None
    );
}
