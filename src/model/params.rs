//! Bearing geometry, material and defect parameters, the continuous inputs, and their validation
//! (MODEL.md section 1). All quantities SI, angles in radians.

use serde::{Deserialize, Serialize};

use super::ModelError;

/// Fixed parameters of one bearing: geometry, contact, ring dynamics and the defect.
///
/// Defaults are the SKF 6205-2RS JEM drive-end bearing of the CWRU rig (the paper's Table 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BearingParams {
    /// Number of balls Z (3..=64). Default 9.
    pub ball_count: u32,
    /// Ball diameter d \[m\]. Default 8.0e-3.
    pub ball_diameter: f64,
    /// Pitch diameter d_m \[m\]. Default 38.5e-3.
    pub pitch_diameter: f64,
    /// Bore diameter d_b \[m\]; used only by the paper's defect-angle formula. Default 25.0e-3.
    pub bore_diameter: f64,
    /// Contact angle α \[rad\]. Default 0.
    pub contact_angle: f64,
    /// Radial clearance C_r \[m\]. Default 20e-6.
    pub radial_clearance: f64,
    /// Inner groove radius / ball diameter f_i \[-\]. Default 0.52.
    pub groove_conformity_inner: f64,
    /// Outer groove radius / ball diameter f_o \[-\]. Default 0.52.
    pub groove_conformity_outer: f64,
    /// If > 0, the effective ball stiffness K \[N/m^1.5\] used instead of the Hertz value. Default 0.
    pub contact_stiffness_override: f64,
    /// Inner ring plus shaft share M \[kg\]. Default 1.0.
    pub inner_ring_mass: f64,
    /// Equivalent viscous damping C in x and y \[N·s/m\]. Default 200.
    pub damping: f64,
    /// Mass eccentricity of the inner ring e \[m\]. Default 5e-6.
    pub eccentricity: f64,
    /// Defect depth H_d \[m\]. Default 0.2794e-3.
    pub defect_depth: f64,
    /// Angle of the defect's leading edge at the start time θ_f0 \[rad\]. Default 0.
    pub defect_start_angle: f64,
    /// Angle of ball 1 at the start time θ_b0 \[rad\]. Default 0.
    pub ball_start_angle: f64,
    /// Use the paper's φ_f = 2W/d_b instead of the raceway arc 2·asin(W/(d_m − d)). Default false.
    pub paper_defect_angle: bool,
}

impl Default for BearingParams {
    fn default() -> Self {
        Self {
            ball_count: 9,
            ball_diameter: 8.0e-3,
            pitch_diameter: 38.5e-3,
            bore_diameter: 25.0e-3,
            contact_angle: 0.0,
            radial_clearance: 20e-6,
            groove_conformity_inner: 0.52,
            groove_conformity_outer: 0.52,
            contact_stiffness_override: 0.0,
            inner_ring_mass: 1.0,
            damping: 200.0,
            eccentricity: 5e-6,
            defect_depth: 0.2794e-3,
            defect_start_angle: 0.0,
            ball_start_angle: 0.0,
            paper_defect_angle: false,
        }
    }
}

/// Smallest and largest ball count accepted.
pub const BALL_COUNT_RANGE: (u32, u32) = (3, 64);

fn finite(field: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NotFinite { field, value })
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), ModelError> {
    if finite(field, value)? > 0.0 {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            field,
            value,
            limit: "must be > 0".into(),
        })
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<(), ModelError> {
    if finite(field, value)? >= 0.0 {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            field,
            value,
            limit: "must be >= 0".into(),
        })
    }
}

impl BearingParams {
    /// Checks that the set is physical; the error names the first offending field and its value.
    pub fn validate(&self) -> Result<(), ModelError> {
        let (zmin, zmax) = BALL_COUNT_RANGE;
        if !(zmin..=zmax).contains(&self.ball_count) {
            return Err(ModelError::OutOfRange {
                field: "ball_count",
                value: f64::from(self.ball_count),
                limit: format!("must be in {zmin}..={zmax}"),
            });
        }
        positive("ball_diameter", self.ball_diameter)?;
        positive("pitch_diameter", self.pitch_diameter)?;
        if self.ball_diameter >= self.pitch_diameter {
            return Err(ModelError::OutOfRange {
                field: "ball_diameter",
                value: self.ball_diameter,
                limit: format!("must be < pitch_diameter = {}", self.pitch_diameter),
            });
        }
        positive("bore_diameter", self.bore_diameter)?;
        let raceway = self.pitch_diameter - self.ball_diameter;
        if self.bore_diameter >= raceway {
            return Err(ModelError::OutOfRange {
                field: "bore_diameter",
                value: self.bore_diameter,
                limit: format!(
                    "must be < pitch_diameter - ball_diameter = {raceway} (the inner raceway)"
                ),
            });
        }
        finite("contact_angle", self.contact_angle)?;
        if !(0.0..std::f64::consts::FRAC_PI_2).contains(&self.contact_angle) {
            return Err(ModelError::OutOfRange {
                field: "contact_angle",
                value: self.contact_angle,
                limit: "must be in [0, pi/2)".into(),
            });
        }
        non_negative("radial_clearance", self.radial_clearance)?;
        for (field, f) in [
            ("groove_conformity_inner", self.groove_conformity_inner),
            ("groove_conformity_outer", self.groove_conformity_outer),
        ] {
            // f <= 0.5 means a groove tighter than the ball: no Hertz contact ellipse.
            if finite(field, f)? <= 0.5 {
                return Err(ModelError::OutOfRange {
                    field,
                    value: f,
                    limit: "must be > 0.5".into(),
                });
            }
        }
        non_negative(
            "contact_stiffness_override",
            self.contact_stiffness_override,
        )?;
        positive("inner_ring_mass", self.inner_ring_mass)?;
        non_negative("damping", self.damping)?;
        non_negative("eccentricity", self.eccentricity)?;
        non_negative("defect_depth", self.defect_depth)?;
        finite("defect_start_angle", self.defect_start_angle)?;
        finite("ball_start_angle", self.ball_start_angle)?;
        Ok(())
    }
}

/// The continuous inputs, held constant over each communication step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// External radial load on the inner ring F_x \[N\]. Default 300.
    pub load_x: f64,
    /// External radial load F_y \[N\]. Default 0.
    pub load_y: f64,
    /// Inner ring angular speed ω \[rad/s\]; negative = reverse. Default 188.1814 (1797 rpm).
    pub shaft_speed: f64,
    /// Circumferential defect width W \[m\]; 0 = healthy; 0 <= W < d. Default 0.1778e-3.
    pub defect_width: f64,
}

/// 1797 rpm in rad/s, the CWRU 0 hp speed.
pub const CWRU_SHAFT_SPEED: f64 = 1797.0 * std::f64::consts::PI / 30.0;

impl Default for Inputs {
    fn default() -> Self {
        Self {
            load_x: 300.0,
            load_y: 0.0,
            shaft_speed: CWRU_SHAFT_SPEED,
            defect_width: 0.1778e-3,
        }
    }
}

impl Inputs {
    /// Checks finiteness and 0 <= W < d for the given bearing.
    pub fn validate(&self, params: &BearingParams) -> Result<(), ModelError> {
        finite("load_x", self.load_x)?;
        finite("load_y", self.load_y)?;
        finite("shaft_speed", self.shaft_speed)?;
        finite("defect_width", self.defect_width)?;
        if !(self.defect_width >= 0.0 && self.defect_width < params.ball_diameter) {
            return Err(ModelError::OutOfRange {
                field: "defect_width",
                value: self.defect_width,
                limit: format!("must be in [0, ball_diameter = {})", params.ball_diameter),
            });
        }
        Ok(())
    }
}

/// Converts rpm to rad/s.
pub fn rpm_to_rad_per_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// Converts rad/s to rpm.
pub fn rad_per_s_to_rpm(omega: f64) -> f64 {
    omega * 30.0 / std::f64::consts::PI
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        let p = BearingParams::default();
        p.validate().unwrap();
        Inputs::default().validate(&p).unwrap();
        assert!((rad_per_s_to_rpm(CWRU_SHAFT_SPEED) - 1797.0).abs() < 1e-12);
        assert!((CWRU_SHAFT_SPEED - 188.1814).abs() < 1e-4);
    }

    #[test]
    fn rejects_non_physical_sets_naming_the_field() {
        let cases: Vec<(BearingParams, &str)> = vec![
            (
                BearingParams {
                    ball_diameter: 40e-3,
                    ..Default::default()
                },
                "ball_diameter",
            ),
            (
                BearingParams {
                    inner_ring_mass: 0.0,
                    ..Default::default()
                },
                "inner_ring_mass",
            ),
            (
                BearingParams {
                    radial_clearance: -1e-6,
                    ..Default::default()
                },
                "radial_clearance",
            ),
            (
                BearingParams {
                    damping: -1.0,
                    ..Default::default()
                },
                "damping",
            ),
            (
                BearingParams {
                    ball_count: 2,
                    ..Default::default()
                },
                "ball_count",
            ),
            (
                BearingParams {
                    ball_count: 65,
                    ..Default::default()
                },
                "ball_count",
            ),
            (
                BearingParams {
                    pitch_diameter: f64::NAN,
                    ..Default::default()
                },
                "pitch_diameter",
            ),
            (
                BearingParams {
                    contact_stiffness_override: -5.0,
                    ..Default::default()
                },
                "contact_stiffness_override",
            ),
        ];
        for (p, field) in cases {
            let err = p.validate().unwrap_err();
            assert_eq!(err.field(), field, "{err}");
            assert!(err.to_string().contains(field), "{err}");
        }
    }

    #[test]
    fn rejects_defect_width_outside_zero_to_ball_diameter() {
        let p = BearingParams::default();
        for w in [-1e-9, 8.0e-3, 9e-3, f64::INFINITY] {
            let i = Inputs {
                defect_width: w,
                ..Default::default()
            };
            let err = i.validate(&p).unwrap_err();
            assert_eq!(err.field(), "defect_width");
        }
        let ok = Inputs {
            defect_width: 7.999e-3,
            ..Default::default()
        };
        ok.validate(&p).unwrap();
    }
}
