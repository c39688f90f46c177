//! Embedded Runge–Kutta–Nyström pairs for q̈ = g(t, q) − 2α q̇ with uniform scalar damping α
//! (a [`SecondOrderSystem`] whose [`SecondOrderSystem::uniform_damping_rate`] is Some).
//!
//! Over a step from t0 the damping is removed exactly: with q(t0 + τ) = e^{−ατ} u(τ),
//!
//!   ü = α² u + e^{ατ} g(t0 + τ, e^{−ατ} u),   u(0) = q0,   u̇(0) = q̇0 + α q0,
//!
//! which has no velocity in its right-hand side, so a Nyström pair applies: its stages are
//! positions only, the velocity is combined once at the end, and it reaches a given order with
//! fewer stages than a Runge–Kutta pair on the first-order form. g(t, q) is the system's
//! acceleration at zero velocity. The pairs here have their last stage at the new point with the
//! propagated position (first same as last), so the step's derivative at its end, with the true
//! velocity, costs no further evaluation.
//!
//! Coefficients: J. R. Dormand, M. E. A. El-Mikkawy and P. J. Prince, "Families of Runge–Kutta–
//! Nyström formulae", IMA J. Numer. Anal. 7 (1987) 235–250 (RKN8(6)9), and J. R. Dormand and
//! P. J. Prince, "Runge–Kutta–Nyström triples", Comput. Math. Appl. 13 (1987) 937–949 (RKN6(4)6).

use super::adaptive::{lane_sums, nonzero_count, nonzero_terms, Derivative, StepStart, Trial};
use super::control::Control;
use super::crossing::StepPair;
use super::{MotionState, SecondOrderSystem};
use wide::f64x2;

/// Most stages of a pair here.
const MAX_STAGES: usize = 9;

/// An embedded Runge–Kutta–Nyström pair for ÿ = f(t, y): stage i at t0 + c_i h has the position
/// y0 + c_i h ẏ0 + h² Σ_j a_ij f_j; y1 = y0 + h ẏ0 + h² Σ b_j f_j, ẏ1 = ẏ0 + h Σ b'_j f_j. The last
/// stage has c = 1 and a = b (it is f at the new point), so the pair is first same as last.
pub trait NystromTableau: Clone + Copy + std::fmt::Debug + PartialEq + Default + 'static {
    /// The step-size controller's constants (`order`: that of the error estimate, plus one).
    const CONTROL: Control;
    /// Factor on the error norm. The estimate is the error of the embedded lower-order
    /// solution, while the step continues with the higher-order one, which is far more
    /// accurate: a factor below 1 makes a tolerance give about the accuracy it gives with the
    /// Dormand–Prince pairs.
    const ESTIMATE_WEIGHT: f64;
    /// Stage abscissae c_1..c_s (c_1 = 0, c_s = 1).
    const C: &'static [f64];
    /// Position coefficients a_ij, rows 2..=s (row s is `B`, whose weight on stage s is 0).
    const A: &'static [&'static [f64]];
    /// Position weights b_j.
    const B: &'static [f64];
    /// Velocity weights b'_j.
    const B_VELOCITY: &'static [f64];
    /// Position error weights: b_j less the embedded solution's.
    const E: &'static [f64];
    /// Velocity error weights: b'_j less the embedded solution's.
    const E_VELOCITY: &'static [f64];

    /// One trial step (see [`Nystrom`]): [`generic_attempt`] unless a pair writes its stages out
    /// ([`written_out_attempt`]), which is the same arithmetic.
    #[inline(always)]
    fn attempt<const N: usize>(
        f: &mut impl FnMut(f64, &MotionState<N>) -> Derivative<N>,
        start: &StepStart<N>,
        damping_rate: f64,
    ) -> Trial<N> {
        generic_attempt::<Self, N>(f, start, damping_rate)
    }
}

/// A trial step of pair `T` by a loop over its stages.
#[inline(always)]
fn generic_attempt<T: NystromTableau, const N: usize>(
    f: &mut impl FnMut(f64, &MotionState<N>) -> Derivative<N>,
    start: &StepStart<N>,
    damping_rate: f64,
) -> Trial<N> {
    let mut step = NystromStep::new(start, damping_rate);
    for s in 1..T::C.len() {
        step.stage(f, s, T::C[s], T::A[s - 1]);
    }
    step.finish(T::B_VELOCITY, T::E, T::E_VELOCITY, T::ESTIMATE_WEIGHT)
}

/// [`NystromTableau::attempt`] for pair `$pair` with its stages written out: rows `$row` of `A`
/// (0 for stage 2) and every sum over the nonzero terms only, as constant arrays, so that each
/// sum is unrolled: the generic loop costs 12 % more instructions a simulated second of case 1
/// (69.1 M against 61.7 M).
macro_rules! written_out_attempt {
    ($pair:ty, [$($row:literal),+ $(,)?]) => {
        #[inline(always)]
        fn attempt<const N: usize>(
            f: &mut impl FnMut(f64, &MotionState<N>) -> Derivative<N>,
            start: &StepStart<N>,
            damping_rate: f64,
        ) -> Trial<N> {
            /// The nonzero terms of a row of the pair's tables.
            macro_rules! terms {
                ($weights:expr) => {{
                    const ROW: &[f64] = $weights;
                    const TERMS: [(usize, f64); nonzero_count(ROW)] = nonzero_terms(ROW);
                    &TERMS[..]
                }};
            }
            let mut step = NystromStep::new(start, damping_rate);
            $(
                let c = <$pair as NystromTableau>::C[$row + 1];
                step.stage(f, $row + 1, c, terms!(<$pair as NystromTableau>::A[$row]));
            )+
            step.finish(
                terms!(<$pair as NystromTableau>::B_VELOCITY),
                terms!(<$pair as NystromTableau>::E),
                terms!(<$pair as NystromTableau>::E_VELOCITY),
                <$pair as NystromTableau>::ESTIMATE_WEIGHT,
            )
        }
    };
}

/// Weights over the stages: one per stage (`[f64]`) or the (index, weight) terms of the
/// nonzero ones (`[(usize, f64)]`, from `nonzero_terms`); zero terms left out change no bit
/// while the stages are finite (see `adaptive::stage_state_over`).
trait Weights {
    /// Σ_j w_j F_j component by component, each sum from +0 in stage order.
    fn combine<const N: usize>(&self, force: &[[f64; N]; MAX_STAGES]) -> [f64; N];
}

impl Weights for [f64] {
    #[inline(always)]
    fn combine<const N: usize>(&self, force: &[[f64; N]; MAX_STAGES]) -> [f64; N] {
        lane_sums(self.iter().copied().zip(force))
    }
}

impl Weights for [(usize, f64)] {
    #[inline(always)]
    fn combine<const N: usize>(&self, force: &[[f64; N]; MAX_STAGES]) -> [f64; N] {
        lane_sums(self.iter().map(|&(j, w)| (w, &force[j])))
    }
}

/// A Nyström step in progress on the damping-free problem: the start, the stage forces
/// α² u + e^{ατ} g, and the last stage's position u, q = e^{−ατ} u and g.
struct NystromStep<'a, const N: usize> {
    start: &'a StepStart<'a, N>,
    alpha: f64,
    /// u̇(0) = q̇0 + α q0.
    w0: [f64; N],
    force: [[f64; N]; MAX_STAGES],
    /// (u, q, g, e^{−ατ}) of the last stage computed.
    last: ([f64; N], [f64; N], [f64; N], f64),
    /// (c, e^{−α c h}, e^{α c h}) of the last stage computed (c = NaN before the first): a
    /// stage at the same c (RKN8(6)'s last two, both at c = 1) takes the same pair, which
    /// the written-out steps decide at compile time.
    factors: (f64, f64, f64),
}

impl<'a, const N: usize> NystromStep<'a, N> {
    #[inline(always)]
    fn new(start: &'a StepStart<'a, N>, alpha: f64) -> Self {
        let y = start.y;
        let mut force = [[0.0; N]; MAX_STAGES];
        // α² u0 + g0 with g0 = q̈0 + 2α q̇0.
        force[0] = std::array::from_fn(|i| {
            alpha * alpha * y.q[i] + (start.k1.v[i] + 2.0 * alpha * y.v[i])
        });
        Self {
            start,
            alpha,
            w0: std::array::from_fn(|i| y.v[i] + alpha * y.q[i]),
            force,
            last: ([0.0; N], [0.0; N], [0.0; N], 1.0),
            factors: (f64::NAN, 1.0, 1.0),
        }
    }

    /// Stage `s` at t0 + c h with position weights `a` over the stages before it; a stage at
    /// c = 1 is evaluated at the step's end time exactly.
    #[inline(always)]
    fn stage<W: Weights + ?Sized>(
        &mut self,
        f: &mut impl FnMut(f64, &MotionState<N>) -> Derivative<N>,
        s: usize,
        c: f64,
        a: &W,
    ) {
        let (start, alpha) = (self.start, self.alpha);
        let (h, tau) = (start.h, c * start.h);
        let sum = a.combine(&self.force);
        let u: [f64; N] = std::array::from_fn(|i| start.y.q[i] + tau * self.w0[i] + h * h * sum[i]);
        let (decay, growth) = if c == self.factors.0 {
            (self.factors.1, self.factors.2)
        } else {
            exp_pair(alpha * tau)
        };
        self.factors = (c, decay, growth);
        let q = u.map(|x| decay * x);
        let t = if c == 1.0 { start.t_new } else { start.t + tau };
        let g = f(t, &MotionState { q, v: [0.0; N] }).v;
        for i in 0..N {
            self.force[s][i] = alpha * alpha * u[i] + growth * g[i];
        }
        self.last = (u, q, g, decay);
    }

    /// The trial from the last stage, which is the new point (c = 1, position weights B), and
    /// the velocity and error weights; `weight` is [`NystromTableau::ESTIMATE_WEIGHT`].
    #[inline(always)]
    fn finish<W: Weights + ?Sized>(
        &self,
        b_velocity: &W,
        e: &W,
        e_velocity: &W,
        weight: f64,
    ) -> Trial<N> {
        let (start, alpha) = (self.start, self.alpha);
        let h = start.h;
        let (u1, q1, g1, decay) = self.last;
        let (velocity, du, dw) = (
            b_velocity.combine(&self.force),
            e.combine(&self.force),
            e_velocity.combine(&self.force),
        );
        let mut y_new = MotionState { q: q1, v: [0.0; N] };
        let mut f_new = y_new;
        for i in 0..N {
            let w1 = self.w0[i] + h * velocity[i];
            y_new.v[i] = decay * (w1 - alpha * u1[i]);
            f_new.q[i] = y_new.v[i];
            f_new.v[i] = g1[i] - 2.0 * alpha * y_new.v[i];
        }
        let sum = error_squares(start, &y_new, (&du, &dw), decay, alpha);
        Trial {
            error: weight * (sum / (2 * N) as f64).sqrt(),
            y: y_new,
            f: f_new,
        }
    }
}

/// The sum over the components of the squared scaled errors of position and velocity, from
/// the damping-free estimates δu = h² Σ e_j F_j and δw = h Σ e'_j F_j (`sums`, before the
/// factors h² and h): e^{−αh} δu over s_q, e^{−αh} (δw − α δu) over s_v. Two components to a
/// vector register, each lane the scalar form of [`scalar_error_square`], the components
/// summed in order. The lanes' `max` is `maxpd`, which differs from `f64::max` only for a NaN
/// of the new state, whose trial is rejected whatever its error.
#[inline(always)]
fn error_squares<const N: usize>(
    start: &StepStart<N>,
    y_new: &MotionState<N>,
    sums: (&[f64; N], &[f64; N]),
    decay: f64,
    alpha: f64,
) -> f64 {
    let (h, y, scale) = (start.h, start.y, start.scale);
    let settings = scale.settings;
    let mut sum = 0.0;
    let mut i = 0;
    while i + 1 < N {
        let pair = |x: &[f64; N]| f64x2::new([x[i], x[i + 1]]);
        let largest = |a: &[f64; N], b: &[f64; N]| pair(a).abs().fast_max(pair(b).abs());
        let weights = |k: fn(&(f64, f64)) -> f64| {
            f64x2::new([k(&scale.weights[i]), k(&scale.weights[i + 1])])
        };
        let (mut sq, mut sv) = (
            f64x2::splat(settings.atol_position) * weights(|w| w.0),
            f64x2::splat(settings.atol_velocity) * weights(|w| w.1),
        );
        // As `ErrorScale::scale`: without a relative tolerance (the model's) its part is +0
        // for finite states, and a non-finite trial is refused whatever its error.
        if settings.rtol != 0.0 {
            sq += f64x2::splat(settings.rtol) * largest(&y.q, &y_new.q);
            sv += f64x2::splat(settings.rtol) * largest(&y.v, &y_new.v);
        }
        let du = f64x2::splat(h * h) * pair(sums.0);
        let dw = f64x2::splat(h) * pair(sums.1);
        let decay = f64x2::splat(decay);
        let position = decay * du / sq;
        let velocity = decay * (dw - f64x2::splat(alpha) * du) / sv;
        let [first, second] = (position * position + velocity * velocity).to_array();
        sum += first;
        sum += second;
        i += 2;
    }
    if i < N {
        sum += scalar_error_square(start, y_new, (sums.0[i], sums.1[i]), i, decay, alpha);
    }
    sum
}

/// Component `i`'s term of [`error_squares`], one component at a time.
#[inline(always)]
fn scalar_error_square<const N: usize>(
    start: &StepStart<N>,
    y_new: &MotionState<N>,
    (du, dw): (f64, f64),
    i: usize,
    decay: f64,
    alpha: f64,
) -> f64 {
    let h = start.h;
    let (du, dw) = (h * h * du, h * dw);
    let (sq, sv) = start.scale.scale(i, start.y, y_new);
    (decay * du / sq).powi(2) + (decay * (dw - alpha * du) / sv).powi(2)
}

/// Dormand & Prince's RKN6(4)6: sixth-order solution, fourth-order estimate, six stages of which
/// the last is the next step's first (five evaluations per step).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rkn6;

impl NystromTableau for Rkn6 {
    // As Dormand–Prince 5(4), whose estimate has the same order: I control, factors [0.2, 10].
    // PI control (β = 0.04) and the exponent 1/6 gained nothing at 15,500 rpm with W = 2 mm.
    const CONTROL: Control = Control::new(5, 0.0, 0.2, 10.0);
    // With it, at tolerance 1e-6 the impacts into a 40 µm deep defect (MODEL.md section 9,
    // case 3) come to 1.4e-5 of their peak, against 7.6e-5 with Dormand–Prince 5(4) across the
    // passes; 1/50 gave 1.2e-4 (docs/PERFORMANCE.md).
    const ESTIMATE_WEIGHT: f64 = 1.0 / 30.0;

    written_out_attempt!(Rkn6, [0, 1, 2, 3, 4]);
    // c_2 = (209 − √8581)/900, c_3 = 2 c_2, c_4 = (209 + √8581)/450.
    const C: &'static [f64] = &[
        0.0,
        0.12929590313670442,
        0.25859180627340883,
        0.67029708261548,
        0.9,
        1.0,
    ];
    const A: &'static [&'static [f64]] = &[
        &[0.008358715283968025],
        &[0.011144953711957367, 0.022289907423914734],
        &[0.1454747428010918, -0.22986064052264749, 0.3090349872029675],
        &[
            -0.20766826295078997,
            0.6863667842925143,
            -0.19954927787234925,
            0.12585075653062489,
        ],
        &RKN6_B,
    ];
    const B: &'static [f64] = &RKN6_B;
    const B_VELOCITY: &'static [f64] = &[
        0.07811016144349478,
        0.0,
        0.3888434787059826,
        0.3713207579288423,
        0.11172560192168035,
        0.05,
    ];
    const E: &'static [f64] = &[
        -0.9807490989269235,
        2.406751371924452,
        -1.559600370364267,
        0.12242553717457041,
        0.011172560192168035,
        0.0,
    ];
    const E_VELOCITY: &'static [f64] = &[
        0.023504273504273504,
        0.0,
        -0.07242330719764424,
        0.17543989844952962,
        -0.2765208647561589,
        0.15,
    ];
}

/// RKN6(4)6's position weights (329/4212, 0, (84119543 ± 366727√8581)/409622616, 200/17901, 0).
const RKN6_B: [f64; 6] = [
    0.07811016144349478,
    0.0,
    0.2882917411897668,
    0.12242553717457041,
    0.011172560192168035,
    0.0,
];

/// Dormand, El-Mikkawy & Prince's RKN8(6)9: eighth-order solution, sixth-order estimate, nine
/// stages of which the last is the next step's first (eight evaluations per step).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rkn8;

impl NystromTableau for Rkn8 {
    // The error estimate is of sixth order: exponent 1/7, DOP853's factors [1/3, 6], and PI
    // control: I control rejected one trial step in five on the bearing (2,168 per simulated
    // second of case 1 against 493 with β = 0.04).
    const CONTROL: Control = Control::new(7, 0.04, 0.333, 6.0);
    // At tolerance 1e-6, case 1 of MODEL.md section 9 comes to 6e-6 of its peak (1.1e-5 with
    // Dormand–Prince 8(5,3) between the passes; 8e-7 with the weight 1, at 30 % more
    // evaluations; docs/PERFORMANCE.md).
    const ESTIMATE_WEIGHT: f64 = 1.0 / 20.0;

    written_out_attempt!(Rkn8, [0, 1, 2, 3, 4, 5, 6, 7]);
    const C: &'static [f64] = &[0.0, 0.05, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0, 1.0];
    const A: &'static [&'static [f64]] = &[
        &[0.00125],
        &[0.0016666666666666668, 0.0033333333333333335],
        &[0.045, -0.09, 0.09],
        &[
            -0.3379798532571243,
            0.8611516478170984,
            -0.48613644655235316,
            0.0879646519923791,
        ],
        &[
            0.7461462641043086,
            -1.804347430246737,
            1.2761518285888953,
            -0.031220932716737166,
            0.05827027027027027,
        ],
        &[
            -1.2551623461807584,
            3.257463187064823,
            -2.068866619575089,
            0.4206478455603251,
            -0.018382978723404254,
            0.06930091185410335,
        ],
        &[
            3.772901830095941,
            -9.669613121677195,
            6.7991544547851674,
            -0.8490343907823893,
            0.4671734865470852,
            -0.04939742152466368,
            0.028815162556053812,
        ],
        &RKN8_B,
    ];
    const B: &'static [f64] = &RKN8_B;
    const B_VELOCITY: &'static [f64] = &[
        0.028092718568909044,
        0.0,
        0.1618992504409171,
        0.2184901738473167,
        0.18303571428571427,
        0.2184901738473167,
        0.1618992504409171,
        0.028092718568909044,
        0.0,
    ];
    const E: &'static [f64] = &[
        -0.044557986852984274,
        0.0,
        0.10965442077101599,
        -0.14620589436135464,
        0.1315853049252192,
        -0.06265966901200913,
        0.012183824530112887,
        0.0,
        0.0,
    ];
    const E_VELOCITY: &'static [f64] = &[
        -0.044557986852984274,
        0.0,
        0.12183824530112887,
        -0.2088655633733638,
        0.2631706098504384,
        -0.2088655633733638,
        0.12183824530112887,
        0.10544201314701572,
        -0.15,
    ];
}

/// RKN8(6)9's position weights (223/7938, 0, 1175/8064, 925/6048, 41/448, 925/14112,
/// 1175/72576, 0, 0).
const RKN8_B: [f64; 9] = [
    0.028092718568909044,
    0.0,
    0.1457093253968254,
    0.1529431216931217,
    0.09151785714285714,
    0.06554705215419501,
    0.01618992504409171,
    0.0,
    0.0,
];

/// A Runge–Kutta–Nyström pair as a step method of [`super::crossing::Crossing`]. It needs the
/// system's uniform damping rate; without one (NaN) every trial is non-finite and rejected, so
/// the integration stops with a step-size underflow rather than a wrong answer.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Nystrom<T: NystromTableau>(T);

/// (e^{−x}, e^{x}): by series to x^10 for |x| <= 1/8 (truncation < 3e-18 relative; α h is
/// about 0.01 on the bearing), else by `exp`.
#[inline(always)]
fn exp_pair(x: f64) -> (f64, f64) {
    if x.abs() > 0.125 {
        return ((-x).exp(), x.exp());
    }
    // Even part Σ x^2k/(2k)!, odd part x Σ x^2k/(2k+1)!, k = 0..=5 and 0..=4, by Horner in x²
    // in the two lanes of one vector register (the odd lane's first step, from 0, gives its
    // first coefficient exactly: the same operations as each series alone).
    let x2 = f64x2::splat(x * x);
    let mut series = f64x2::new([1.0 / 3_628_800.0, 0.0]);
    for (even, odd) in [
        (1.0 / 40_320.0, 1.0 / 362_880.0),
        (1.0 / 720.0, 1.0 / 5_040.0),
        (1.0 / 24.0, 1.0 / 120.0),
        (1.0 / 2.0, 1.0 / 6.0),
        (1.0, 1.0),
    ] {
        series = f64x2::new([even, odd]) + x2 * series;
    }
    let [even, odd] = series.to_array();
    let odd = x * odd;
    (even - odd, even + odd)
}

impl<T: NystromTableau> StepPair for Nystrom<T> {
    const CONTROL: Control = T::CONTROL;

    #[inline(always)]
    fn attempt<const N: usize>(
        f: &mut impl FnMut(f64, &MotionState<N>) -> Derivative<N>,
        start: &StepStart<N>,
        damping_rate: f64,
    ) -> Trial<N> {
        T::attempt(f, start, damping_rate)
    }
}

/// Whether `system`'s damping is uniform at rate α: f(t, q, v) = f(t, q, 0) − 2α v (checked at
/// one point, for tests of an implementation of [`SecondOrderSystem::uniform_damping_rate`]).
pub fn damping_is_uniform<const N: usize, S: SecondOrderSystem<N>>(
    system: &S,
    t: f64,
    q: &[f64; N],
    v: &[f64; N],
    relative_tolerance: f64,
) -> bool {
    let Some(alpha) = system.uniform_damping_rate() else {
        return false;
    };
    let with = system.acceleration(t, q, v);
    let without = system.acceleration(t, q, &[0.0; N]);
    (0..N).all(|i| {
        let expected = without[i] - 2.0 * alpha * v[i];
        (with[i] - expected).abs() <= relative_tolerance * with[i].abs().max(without[i].abs())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::adaptive::{AdaptiveSettings, Dop853, Dopri5, ErrorScale};
    use crate::test_problems::LinearOscillator;
    use crate::Jacobian;
    use nalgebra::SMatrix;

    /// The pendulum with linear damping: θ̈ = −ω² sin θ − 2α θ̇ (one DOF, nonlinear).
    struct Pendulum {
        omega: f64,
        alpha: f64,
    }

    impl SecondOrderSystem<1> for Pendulum {
        fn acceleration(&self, _t: f64, q: &[f64; 1], v: &[f64; 1]) -> [f64; 1] {
            [-self.omega * self.omega * q[0].sin() - 2.0 * self.alpha * v[0]]
        }
        fn acceleration_jacobian(&self, _t: f64, q: &[f64; 1], _v: &[f64; 1]) -> Jacobian<1> {
            (
                SMatrix::<f64, 1, 1>::new(-self.omega * self.omega * q[0].cos()),
                SMatrix::<f64, 1, 1>::new(-2.0 * self.alpha),
            )
        }
        fn uniform_damping_rate(&self) -> Option<f64> {
            Some(self.alpha)
        }
    }

    /// The Kepler problem in the plane, eccentricity 0.5: q̈ = −q/|q|³, period 2π, undamped.
    struct Kepler;

    impl SecondOrderSystem<2> for Kepler {
        fn acceleration(&self, _t: f64, q: &[f64; 2], _v: &[f64; 2]) -> [f64; 2] {
            let r3 = (q[0] * q[0] + q[1] * q[1]).powf(1.5);
            [-q[0] / r3, -q[1] / r3]
        }
        fn acceleration_jacobian(&self, _t: f64, _q: &[f64; 2], _v: &[f64; 2]) -> Jacobian<2> {
            unreachable!()
        }
        fn uniform_damping_rate(&self) -> Option<f64> {
            Some(0.0)
        }
    }

    impl LinearOscillator {
        fn rate(&self) -> f64 {
            self.zeta * self.omega
        }
    }

    /// The oscillator with its damping declared uniform.
    struct Declared(LinearOscillator);

    impl SecondOrderSystem<1> for Declared {
        fn acceleration(&self, t: f64, q: &[f64; 1], v: &[f64; 1]) -> [f64; 1] {
            self.0.acceleration(t, q, v)
        }
        fn acceleration_jacobian(&self, t: f64, q: &[f64; 1], v: &[f64; 1]) -> Jacobian<1> {
            self.0.acceleration_jacobian(t, q, v)
        }
        fn uniform_damping_rate(&self) -> Option<f64> {
            Some(self.0.rate())
        }
    }

    /// `steps` fixed steps of `P` over [0, t_end] from `y0`; returns the end state and the
    /// last trial's error norm (at unit scales).
    fn fixed_steps<P: StepPair, const N: usize, S: SecondOrderSystem<N>>(
        system: &S,
        y0: MotionState<N>,
        t_end: f64,
        steps: u32,
    ) -> (MotionState<N>, f64, u64) {
        let settings = AdaptiveSettings {
            rtol: 0.0,
            atol_position: 1.0,
            atol_velocity: 1.0,
            max_step: f64::INFINITY,
        };
        let scale = ErrorScale {
            settings: &settings,
            weights: [(1.0, 1.0); N],
        };
        let rate = system.uniform_damping_rate().unwrap_or(f64::NAN);
        let h = t_end / f64::from(steps);
        let mut evaluations = 0;
        let mut f = |t: f64, y: &MotionState<N>| {
            evaluations += 1;
            MotionState {
                q: y.v,
                v: system.acceleration(t, &y.q, &y.v),
            }
        };
        let mut y = y0;
        let mut k1 = f(0.0, &y);
        let mut error = 0.0;
        for k in 0..steps {
            let (t, t_new) = (f64::from(k) * h, f64::from(k + 1) * h);
            let start = StepStart {
                t,
                h: t_new - t,
                t_new,
                y: &y,
                k1: &k1,
                scale: &scale,
            };
            let trial = P::attempt(&mut f, &start, rate);
            (y, k1, error) = (trial.y, trial.f, trial.error);
        }
        (y, error, evaluations - 1)
    }

    /// Kepler orbit of eccentricity `e` from pericentre (semi-major axis 1, period 2π): the
    /// state at time t from Kepler's equation E − e sin E = t.
    fn kepler_exact(e: f64, t: f64) -> MotionState<2> {
        let mut anomaly = t;
        for _ in 0..50 {
            anomaly -= (anomaly - e * anomaly.sin() - t) / (1.0 - e * anomaly.cos());
        }
        let (sin, cos) = anomaly.sin_cos();
        let (minor, rate) = ((1.0 - e * e).sqrt(), 1.0 / (1.0 - e * cos));
        MotionState {
            q: [cos - e, minor * sin],
            v: [-sin * rate, minor * cos * rate],
        }
    }

    /// The largest error of position or velocity of `P` after `steps` fixed steps over
    /// [0, 5] of the Kepler orbit of eccentricity 0.5.
    fn kepler_error<P: StepPair>(steps: u32) -> f64 {
        let (y0, exact) = (kepler_exact(0.5, 0.0), kepler_exact(0.5, 5.0));
        let (y, _, _) = fixed_steps::<P, 2, _>(&Kepler, y0, 5.0, steps);
        (0..2)
            .map(|i| (y.q[i] - exact.q[i]).abs().max((y.v[i] - exact.v[i]).abs()))
            .fold(0.0, f64::max)
    }

    /// Order observed from the global error at `steps` and twice as many.
    fn order_from(error: impl Fn(u32) -> f64, steps: u32) -> f64 {
        (error(steps) / error(2 * steps)).log2()
    }

    #[test]
    fn kepler_orbit_shows_the_orders_of_the_propagated_solutions() {
        let sixth = order_from(kepler_error::<Nystrom<Rkn6>>, 200);
        assert!((5.6..6.5).contains(&sixth), "RKN6(4): order {sixth}");
        let eighth = order_from(kepler_error::<Nystrom<Rkn8>>, 50);
        assert!((7.5..8.7).contains(&eighth), "RKN8(6): order {eighth}");
        // The same steps of Dormand–Prince 5(4) on the first-order form: fifth order.
        let fifth = order_from(kepler_error::<Dopri5>, 200);
        assert!(
            (4.6..5.5).contains(&fifth),
            "Dormand–Prince 5(4): order {fifth}"
        );
    }

    /// The one-step error estimate's order on the damped pendulum: the local error estimate
    /// of one step of size h from a fixed state falls like h^(p+1) with p the embedded order.
    fn estimate_order<P: StepPair>(h: f64) -> f64 {
        let pendulum = Pendulum {
            omega: 2.0,
            alpha: 0.3,
        };
        let y0 = MotionState { q: [1.2], v: [0.4] };
        let estimate = |h: f64| fixed_steps::<P, 1, _>(&pendulum, y0, h, 1).1;
        (estimate(h) / estimate(0.5 * h)).log2()
    }

    /// The one-step error of the propagated solution against a tight reference (many small
    /// steps of the eighth-order pair) on the damped pendulum.
    fn local_error_order<P: StepPair>(h: f64) -> f64 {
        let pendulum = Pendulum {
            omega: 2.0,
            alpha: 0.3,
        };
        let y0 = MotionState { q: [1.2], v: [0.4] };
        let error = |h: f64| {
            let (y, _, _) = fixed_steps::<P, 1, _>(&pendulum, y0, h, 1);
            let (reference, _, _) = fixed_steps::<Nystrom<Rkn8>, 1, _>(&pendulum, y0, h, 64);
            (y.q[0] - reference.q[0])
                .abs()
                .max((y.v[0] - reference.v[0]).abs())
        };
        (error(h) / error(0.5 * h)).log2()
    }

    #[test]
    fn damped_pendulum_shows_local_and_estimated_orders() {
        // Local error of an order-p solution: O(h^(p+1)) (RKN6(4) approaches 7 from below).
        let sixth = local_error_order::<Nystrom<Rkn6>>(0.1);
        assert!((6.5..7.6).contains(&sixth), "RKN6(4) local order {sixth}");
        let eighth = local_error_order::<Nystrom<Rkn8>>(0.4);
        assert!((8.5..9.7).contains(&eighth), "RKN8(6) local order {eighth}");
        // The estimates: fourth and sixth order, so O(h^5) and O(h^7).
        let fourth = estimate_order::<Nystrom<Rkn6>>(0.1);
        assert!(
            (4.6..5.5).contains(&fourth),
            "RKN6(4) estimate order {fourth}"
        );
        let sixth = estimate_order::<Nystrom<Rkn8>>(0.2);
        assert!(
            (6.4..7.6).contains(&sixth),
            "RKN8(6) estimate order {sixth}"
        );
    }

    #[test]
    fn damped_oscillator_matches_the_closed_form_with_fewer_evaluations() {
        let osc = LinearOscillator::new(std::f64::consts::TAU, 0.1);
        let declared = Declared(LinearOscillator::new(osc.omega, osc.zeta));
        let y0 = MotionState { q: [1.0], v: [0.0] };
        let exact = osc.exact(1.0);
        let error = |y: MotionState<1>| (y.q[0] - exact.0).abs().max((y.v[0] - exact.1).abs());
        let (y6, _, n6) = fixed_steps::<Nystrom<Rkn6>, 1, _>(&declared, y0, 1.0, 20);
        let (y5, _, n5) = fixed_steps::<Dopri5, 1, _>(&osc, y0, 1.0, 20);
        let (y8, _, n8) = fixed_steps::<Nystrom<Rkn8>, 1, _>(&declared, y0, 1.0, 10);
        let (y853, _, n853) = fixed_steps::<Dop853, 1, _>(&osc, y0, 1.0, 10);
        // First same as last: five and eight evaluations a step against six and twelve.
        assert_eq!((n6, n5, n8, n853), (100, 120, 80, 120));
        assert!(
            error(y6) < 0.2 * error(y5),
            "{:e} {:e}",
            error(y6),
            error(y5)
        );
        assert!(
            error(y8) < 1e-8,
            "{:e} (DOP853 {:e})",
            error(y8),
            error(y853)
        );
        assert!(damping_is_uniform(&declared, 0.0, &[0.3], &[2.0], 1e-14));
        assert!(!damping_is_uniform(&osc, 0.0, &[0.3], &[2.0], 1e-14));
    }

    #[test]
    fn the_written_out_steps_are_the_generic_loop_bit_for_bit() {
        fn check<T: NystromTableau>() {
            let pendulum = Pendulum {
                omega: 2.0,
                alpha: 0.3,
            };
            let settings = AdaptiveSettings::default();
            let scale = ErrorScale {
                settings: &settings,
                weights: [(1.0, 1.0)],
            };
            let y = MotionState { q: [1.2], v: [0.4] };
            let mut f = |t: f64, y: &MotionState<1>| MotionState {
                q: y.v,
                v: pendulum.acceleration(t, &y.q, &y.v),
            };
            let k1 = f(0.5, &y);
            let start = StepStart {
                t: 0.5,
                h: 0.1,
                t_new: 0.6,
                y: &y,
                k1: &k1,
                scale: &scale,
            };
            let written = T::attempt(&mut f, &start, 0.3);
            let looped = generic_attempt::<T, 1>(&mut f, &start, 0.3);
            assert_eq!((written.y, written.f), (looped.y, looped.f));
            assert_eq!(written.error.to_bits(), looped.error.to_bits());
        }
        check::<Rkn6>();
        check::<Rkn8>();
    }

    #[test]
    fn the_last_stage_is_the_new_point() {
        fn check<T: NystromTableau>() {
            let s = T::C.len();
            assert!(s <= MAX_STAGES && T::A.len() == s - 1);
            assert_eq!(T::C[s - 1], 1.0);
            assert_eq!(T::A[s - 2], T::B);
            assert_eq!(T::B[s - 1], 0.0);
            for (row, c) in T::A.iter().zip(&T::C[1..]) {
                let sum: f64 = row.iter().sum();
                assert!((sum - 0.5 * c * c).abs() < 1e-15, "{sum} vs {c}");
            }
            assert!((T::B_VELOCITY.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(T::E.iter().sum::<f64>().abs() < 1e-15);
            assert!(T::E_VELOCITY.iter().sum::<f64>().abs() < 1e-15);
        }
        check::<Rkn6>();
        check::<Rkn8>();
    }

    #[test]
    fn without_a_damping_rate_every_trial_fails() {
        let osc = LinearOscillator::new(std::f64::consts::TAU, 0.1);
        let (y, error, _) =
            fixed_steps::<Nystrom<Rkn6>, 1, _>(&osc, MotionState { q: [1.0], v: [0.0] }, 0.1, 1);
        assert!(y.q[0].is_nan() && error.is_nan());
    }

    /// The paired error sum is the one-component loop's to the bit (two components: one
    /// register; three: a register and the one-component remainder), with a relative
    /// tolerance and without one.
    fn error_squares_match<const N: usize>(rtol: f64) {
        let settings = AdaptiveSettings {
            rtol,
            ..AdaptiveSettings::default()
        };
        let mut seed = 0.377_f64;
        let mut next = || {
            seed = (seed * 9301.0 + 0.2113).fract();
            seed - 0.5
        };
        for _ in 0..200 {
            let scale = ErrorScale {
                settings: &settings,
                weights: std::array::from_fn(|_| (1.0 + next(), 0.5 + next())),
            };
            let state = |next: &mut dyn FnMut() -> f64| MotionState::<N> {
                q: std::array::from_fn(|_| 1e-5 * next()),
                v: std::array::from_fn(|_| 1e-2 * next()),
            };
            let (y, y_new) = (state(&mut next), state(&mut next));
            let k1 = y;
            let start = StepStart {
                t: 0.0,
                h: 1e-4 * (1.0 + next()),
                t_new: 1e-4,
                y: &y,
                k1: &k1,
                scale: &scale,
            };
            let du: [f64; N] = std::array::from_fn(|_| 1e-3 * next());
            let dw: [f64; N] = std::array::from_fn(|_| 10.0 * next());
            let (decay, alpha) = (0.99 + 0.01 * next(), 100.0);
            let paired = error_squares(&start, &y_new, (&du, &dw), decay, alpha);
            let mut looped = 0.0;
            for i in 0..N {
                looped += scalar_error_square(&start, &y_new, (du[i], dw[i]), i, decay, alpha);
            }
            assert_eq!(paired.to_bits(), looped.to_bits(), "N {N}");
        }
    }

    #[test]
    fn the_paired_error_sum_is_the_scalar_one_bit_for_bit() {
        for rtol in [1e-6, 0.0] {
            error_squares_match::<2>(rtol);
            error_squares_match::<3>(rtol);
        }
    }

    #[test]
    fn exponential_pair_is_accurate_on_both_branches() {
        for x in [-0.3, -0.125, -0.05, -1e-3, 0.0, 1e-3, 0.01, 0.1, 0.125, 0.2] {
            let (decay, growth) = exp_pair(x);
            assert!(((decay - (-x).exp()) / decay).abs() < 4e-16, "{x}");
            assert!(((growth - x.exp()) / growth).abs() < 4e-16, "{x}");
        }
    }
}
