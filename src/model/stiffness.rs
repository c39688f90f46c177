//! Hertzian ball-raceway contact stiffness (MODEL.md section 3; Harris, "Rolling Bearing
//! Analysis"; the paper's eqs. 3–6), with exact complete elliptic integrals.

use std::f64::consts::PI;

use super::{BearingParams, ModelError};

/// Complete elliptic integrals (K(m), E(m)) of parameter m in [0, 1), by the
/// arithmetic-geometric mean (quadratic convergence, exact to rounding).
pub fn elliptic_k_e(m: f64) -> (f64, f64) {
    let mut a = 1.0_f64;
    let mut b = (1.0 - m).sqrt();
    let mut c = m.sqrt();
    let mut sum = 0.5 * c * c; // 2^(n-1) c_n^2 at n = 0
    let mut power = 0.5;
    for _ in 0..64 {
        if (a - b).abs() <= f64::EPSILON * a {
            break;
        }
        c = 0.5 * (a - b);
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
        power *= 2.0;
        sum += power * c * c;
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Curvature sum Σρ \[1/mm\] and curvature difference F(ρ) \[-\] of one raceway.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curvature {
    /// Σρ \[1/mm\].
    pub sum: f64,
    /// F(ρ) \[-\].
    pub difference: f64,
}

/// Inner-raceway curvatures; d in mm.
pub fn inner_curvature(ball_diameter_mm: f64, conformity: f64, gamma: f64) -> Curvature {
    let g = 2.0 * gamma / (1.0 - gamma);
    let denom = 4.0 - 1.0 / conformity + g;
    Curvature {
        sum: denom / ball_diameter_mm,
        difference: (1.0 / conformity + g) / denom,
    }
}

/// Outer-raceway curvatures; d in mm.
pub fn outer_curvature(ball_diameter_mm: f64, conformity: f64, gamma: f64) -> Curvature {
    let g = 2.0 * gamma / (1.0 + gamma);
    let denom = 4.0 - 1.0 / conformity - g;
    Curvature {
        sum: denom / ball_diameter_mm,
        difference: (1.0 / conformity - g) / denom,
    }
}

/// F(κ) = [(κ²+1)E − 2K] / [(κ²−1)E], increasing from 0 at κ = 1 towards 1.
fn curvature_difference_of(kappa: f64) -> f64 {
    let k2 = kappa * kappa;
    let (k, e) = elliptic_k_e(1.0 - 1.0 / k2);
    ((k2 + 1.0) * e - 2.0 * k) / ((k2 - 1.0) * e)
}

/// Ellipticity κ > 1 of the contact ellipse for a curvature difference F in (0, 1).
pub fn ellipticity(curvature_difference: f64) -> f64 {
    // Bisection in ln κ: F is monotone, and 200 halvings of [0, ln 1e6] reach rounding.
    let (mut lo, mut hi) = (1e-12_f64, 1e6_f64.ln());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if curvature_difference_of(mid.exp()) < curvature_difference {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi {
            break;
        }
    }
    (0.5 * (lo + hi)).exp()
}

/// Dimensionless contact deformation δ* = (2K/π)(π / (2κ²E))^(1/3).
pub fn dimensionless_deformation(kappa: f64) -> f64 {
    let k2 = kappa * kappa;
    let (k, e) = elliptic_k_e(1.0 - 1.0 / k2);
    (2.0 * k / PI) * (PI / (2.0 * k2 * e)).cbrt()
}

/// Stiffness \[N/m^1.5\] of one ball-raceway contact of steel on steel.
pub fn raceway_stiffness(curvature: Curvature) -> f64 {
    let kappa = ellipticity(curvature.difference);
    let delta_star = dimensionless_deformation(kappa);
    // Harris: 2.15e5 Σρ^(-1/2) δ*^(-3/2) in N/mm^1.5; × 1000^1.5 for N/m^1.5.
    2.15e5 * curvature.sum.powf(-0.5) * delta_star.powf(-1.5) * 1000f64.powf(1.5)
}

/// Inner, outer and effective (series, n = 3/2) ball stiffness \[N/m^1.5\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactStiffness {
    /// Ball–inner raceway K_i.
    pub inner: f64,
    /// Ball–outer raceway K_o.
    pub outer: f64,
    /// Effective K = (K_i^(−2/3) + K_o^(−2/3))^(−3/2).
    pub effective: f64,
}

/// The Hertz stiffnesses of a bearing (ignores `contact_stiffness_override`).
pub fn hertz_stiffness(params: &BearingParams) -> Result<ContactStiffness, ModelError> {
    params.validate()?;
    let gamma = params.ball_diameter * params.contact_angle.cos() / params.pitch_diameter;
    let d_mm = params.ball_diameter * 1e3;
    let ci = inner_curvature(d_mm, params.groove_conformity_inner, gamma);
    let co = outer_curvature(d_mm, params.groove_conformity_outer, gamma);
    for (field, c, f) in [
        (
            "groove_conformity_inner",
            ci,
            params.groove_conformity_inner,
        ),
        (
            "groove_conformity_outer",
            co,
            params.groove_conformity_outer,
        ),
    ] {
        if !(c.sum > 0.0 && c.difference > 0.0 && c.difference < 1.0) {
            return Err(ModelError::OutOfRange {
                field,
                value: f,
                limit: format!(
                    "gives curvature sum {} 1/mm and difference {}, need > 0 and in (0, 1)",
                    c.sum, c.difference
                ),
            });
        }
    }
    let inner = raceway_stiffness(ci);
    let outer = raceway_stiffness(co);
    let effective = (inner.powf(-2.0 / 3.0) + outer.powf(-2.0 / 3.0)).powf(-1.5);
    Ok(ContactStiffness {
        inner,
        outer,
        effective,
    })
}

/// K \[N/m^1.5\]: `contact_stiffness_override` if > 0, else the Hertz value.
pub fn contact_stiffness(params: &BearingParams) -> Result<f64, ModelError> {
    params.validate()?;
    if params.contact_stiffness_override > 0.0 {
        Ok(params.contact_stiffness_override)
    } else {
        Ok(hertz_stiffness(params)?.effective)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn elliptic_integrals_match_reference_values() {
        // Abramowitz & Stegun table 17.1 / closed forms.
        let (k0, e0) = elliptic_k_e(0.0);
        assert!(rel(k0, PI / 2.0) < 1e-15 && rel(e0, PI / 2.0) < 1e-15);
        let (k, e) = elliptic_k_e(0.5);
        assert!(rel(k, 1.854_074_677_301_372) < 1e-14, "{k}");
        assert!(rel(e, 1.350_643_881_047_675) < 1e-14, "{e}");
        let (k9, e9) = elliptic_k_e(0.9);
        assert!(rel(k9, 2.578_092_113_348_173) < 1e-14, "{k9}");
        assert!(rel(e9, 1.104_774_732_704_073) < 1e-14, "{e9}");
    }

    #[test]
    fn ellipticity_inverts_the_curvature_difference() {
        for kappa in [1.5, 4.0, 11.0, 30.0] {
            let f = curvature_difference_of(kappa);
            assert!(rel(ellipticity(f), kappa) < 1e-10);
        }
    }

    #[test]
    fn defaults_give_the_model_md_stiffness() {
        let s = hertz_stiffness(&BearingParams::default()).unwrap();
        assert!(rel(s.inner, 2.5589e10) < 5e-5, "K_i = {:e}", s.inner);
        assert!(rel(s.outer, 2.7151e10) < 5e-5, "K_o = {:e}", s.outer);
        assert!(rel(s.effective, 9.3163e9) < 5e-5, "K = {:e}", s.effective);
    }

    #[test]
    fn override_replaces_the_hertz_value() {
        let p = BearingParams {
            contact_stiffness_override: 1.0e10,
            ..Default::default()
        };
        assert_eq!(contact_stiffness(&p).unwrap(), 1.0e10);
        let q = BearingParams::default();
        assert!(rel(contact_stiffness(&q).unwrap(), 9.3163e9) < 5e-5);
    }
}
