//! Dormand–Prince 8(5,3) (Prince & Dormand 1981; the DOP853 code of Hairer, Nørsett & Wanner,
//! whose coefficients are used here): twelve stages plus the derivative at the new point, which
//! is the next step's first (twelve evaluations per step); eighth-order solution, error from the
//! blend of fifth- and third-order estimates of DOP853.

use super::adaptive::{attempt_written_out, nonzero_count, nonzero_terms, Control, Tableau};

/// Dormand–Prince 8(5,3).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dop853;

/// Stage abscissae c_1..c_12.
const C: [f64; 12] = [
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
];
/// Stage coefficients a_ij of rows 2..=12 (row i has i − 1 of them).
const A2: [f64; 1] = [0.05260015195876773];
const A3: [f64; 2] = [0.0197250569845379, 0.0591751709536137];
const A4: [f64; 3] = [0.02958758547680685, 0.0, 0.08876275643042054];
const A5: [f64; 4] = [
    0.2413651341592667,
    0.0,
    -0.8845494793282861,
    0.924834003261792,
];
const A6: [f64; 5] = [
    0.037037037037037035,
    0.0,
    0.0,
    0.17082860872947386,
    0.12546768756682242,
];
const A7: [f64; 6] = [
    0.037109375,
    0.0,
    0.0,
    0.17025221101954405,
    0.06021653898045596,
    -0.017578125,
];
const A8: [f64; 7] = [
    0.03709200011850479,
    0.0,
    0.0,
    0.17038392571223998,
    0.10726203044637328,
    -0.015319437748624402,
    0.008273789163814023,
];
const A9: [f64; 8] = [
    0.6241109587160757,
    0.0,
    0.0,
    -3.3608926294469414,
    -0.868219346841726,
    27.59209969944671,
    20.154067550477894,
    -43.48988418106996,
];
const A10: [f64; 9] = [
    0.47766253643826434,
    0.0,
    0.0,
    -2.4881146199716677,
    -0.590290826836843,
    21.230051448181193,
    15.279233632882423,
    -33.28821096898486,
    -0.020331201708508627,
];
const A11: [f64; 10] = [
    -0.9371424300859873,
    0.0,
    0.0,
    5.186372428844064,
    1.0914373489967295,
    -8.149787010746927,
    -18.52006565999696,
    22.739487099350505,
    2.4936055526796523,
    -3.0467644718982196,
];
const A12: [f64; 11] = [
    2.273310147516538,
    0.0,
    0.0,
    -10.53449546673725,
    -2.0008720582248625,
    -17.9589318631188,
    27.94888452941996,
    -2.8589982771350235,
    -8.87285693353063,
    12.360567175794303,
    0.6433927460157636,
];
/// The rows' nonzero terms (index, a_ij): what a stage state sums.
const STAGE2: [(usize, f64); nonzero_count(&A2)] = nonzero_terms(&A2);
const STAGE3: [(usize, f64); nonzero_count(&A3)] = nonzero_terms(&A3);
const STAGE4: [(usize, f64); nonzero_count(&A4)] = nonzero_terms(&A4);
const STAGE5: [(usize, f64); nonzero_count(&A5)] = nonzero_terms(&A5);
const STAGE6: [(usize, f64); nonzero_count(&A6)] = nonzero_terms(&A6);
const STAGE7: [(usize, f64); nonzero_count(&A7)] = nonzero_terms(&A7);
const STAGE8: [(usize, f64); nonzero_count(&A8)] = nonzero_terms(&A8);
const STAGE9: [(usize, f64); nonzero_count(&A9)] = nonzero_terms(&A9);
const STAGE10: [(usize, f64); nonzero_count(&A10)] = nonzero_terms(&A10);
const STAGE11: [(usize, f64); nonzero_count(&A11)] = nonzero_terms(&A11);
const STAGE12: [(usize, f64); nonzero_count(&A12)] = nonzero_terms(&A12);
const A: [&[f64]; 11] = [&A2, &A3, &A4, &A5, &A6, &A7, &A8, &A9, &A10, &A11, &A12];
/// Eighth-order weights.
const B: [f64; 12] = [
    0.054293734116568765,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    0.3111643669578199,
    -0.1521609496625161,
    0.20136540080403034,
    0.04471061572777259,
];
/// Fifth-order error weights.
const E5: [f64; 12] = [
    0.01312004499419488,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044,
    -0.4957589496572502,
    1.6643771824549864,
    -0.35032884874997366,
    0.3341791187130175,
    0.08192320648511571,
    -0.022355307863886294,
];
/// Third-order error weights: B less DOP853's third-order weights (stages 1, 9 and 12).
const E3: [f64; 12] = {
    let mut e = B;
    e[0] -= 0.2440944881889764;
    e[8] -= 0.7338466882816118;
    e[11] -= 0.022058823529411766;
    e
};

/// The error weights' nonzero terms (index, weight).
const ERROR5: [(usize, f64); nonzero_count(&E5)] = nonzero_terms(&E5);
const ERROR3: [(usize, f64); nonzero_count(&E3)] = nonzero_terms(&E3);

impl Tableau for Dop853 {
    // DOP853's defaults: I control (β = 0), factors in [1/3, 6].
    const CONTROL: Control = Control::new(8, 0.0, 0.333, 6.0);
    const C: &'static [f64] = &C;
    const A: &'static [&'static [f64]] = &A;
    const B: &'static [f64] = &B;
    const E: &'static [f64] = &E5;
    const E_LOW: Option<&'static [f64]> = Some(&E3);

    attempt_written_out!(
        /// The stages written out (see `attempt_written_out`), less the stages' terms of zero weight
        /// (16 of the 66; bit-identical, see `stage_state_over`).
        [ STAGE2, STAGE3, STAGE4, STAGE5, STAGE6, STAGE7, STAGE8, STAGE9, STAGE10, STAGE11, STAGE12, ],
        B,
        ERROR5,
        Some(&ERROR3[..])
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nonzero_terms_keep_the_order_and_leave_out_only_zeros() {
        assert_eq!(STAGE6, [(0, A6[0]), (3, A6[3]), (4, A6[4])]);
        assert_eq!(ERROR3.len(), 8);
        let rows = A.iter().copied().chain([&E5[..], &E3]);
        for (row, terms) in rows.zip([
            &STAGE2[..],
            &STAGE3,
            &STAGE4,
            &STAGE5,
            &STAGE6,
            &STAGE7,
            &STAGE8,
            &STAGE9,
            &STAGE10,
            &STAGE11,
            &STAGE12,
            &ERROR5,
            &ERROR3,
        ]) {
            let zeros = row.iter().filter(|&&a| a == 0.0).count();
            assert_eq!(terms.len() + zeros, row.len());
            assert!(terms.windows(2).all(|w| w[0].0 < w[1].0));
            assert!(terms.iter().all(|&(j, a)| row[j] == a && a != 0.0));
        }
    }
}
