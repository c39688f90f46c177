//! Bearing geometry, material and defect parameters, the continuous inputs, and their validation
//! (MODEL.md section 1). All quantities SI, angles in radians.

use std::ops::RangeInclusive;

use serde::{Deserialize, Serialize};

use super::integer_enum::integer_enum;
use super::ModelError;

integer_enum! {
    /// Where the local defect sits (MODEL.md 13.1; FMI Integer `defect_location`).
    pub enum DefectLocation {
        /// On the inner raceway, turning with the shaft (sections 4–5). The default.
        #[default]
        InnerRace = 0,
        /// On the outer raceway, fixed in space at `outer_defect_angle`.
        OuterRace = 1,
        /// On ball 1, meeting both raceways as the ball spins.
        Ball = 2,
    }
}

/// The pedestal the outer ring sits in and the accelerometer on it (MODEL.md 13.2).
///
/// With `enabled` false (the default) the outer ring is rigid and fixed, as in the paper, and the
/// other fields are not used (they are still validated).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HousingParams {
    /// FMI `housing`: model the pedestal and the sensor. Default false.
    pub enabled: bool,
    /// FMI `housing_mass`: pedestal mass M_p \[kg\]. Default 10 (identified from the CWRU
    /// records, docs/CWRU.md).
    pub mass: f64,
    /// FMI `housing_stiffness`: pedestal stiffness k_p in x and y \[N/m\]. Default 1.5e7.
    pub stiffness: f64,
    /// FMI `housing_damping`: pedestal damping c_p in x and y \[N·s/m\]. Default 2000.
    pub damping: f64,
    /// FMI `sensor_frequency`: natural frequency f_s of the accelerometer resonance \[Hz\].
    /// Default 3422: the peak of the CWRU faulty records' PSDs (docs/CWRU.md).
    pub sensor_frequency: f64,
    /// FMI `sensor_damping_ratio`: damping ratio ζ_s of the sensor resonance \[-\]. Default
    /// 0.0406: the half-power width of that peak (docs/CWRU.md).
    pub sensor_damping_ratio: f64,
    /// FMI `sensor_direction`: angle ψ of the sensor's axis from +x \[rad\]. Default 0.
    pub sensor_direction: f64,
}

impl Default for HousingParams {
    fn default() -> Self {
        Self {
            enabled: false,
            mass: 10.0,
            stiffness: 1.5e7,
            damping: 2000.0,
            sensor_frequency: 3422.0,
            sensor_damping_ratio: 0.0406,
            sensor_direction: 0.0,
        }
    }
}

/// Largest sensor natural frequency accepted \[Hz\].
pub const MAX_SENSOR_FREQUENCY: f64 = 1.0e6;
/// Largest sensor damping ratio accepted \[-\].
pub const MAX_SENSOR_DAMPING_RATIO: f64 = 10.0;
/// Largest `slip` accepted \[-\]: a deviation of half a ball spacing already lets neighbours
/// trade places.
pub const MAX_SLIP: f64 = 0.5;

impl HousingParams {
    /// Checks that the set is physical; the error names the FMI field, its value and the limit.
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("housing_mass", self.mass)?;
        positive("housing_stiffness", self.stiffness)?;
        non_negative("housing_damping", self.damping)?;
        positive("sensor_frequency", self.sensor_frequency)?;
        at_most(
            "sensor_frequency",
            self.sensor_frequency,
            MAX_SENSOR_FREQUENCY,
            " Hz",
        )?;
        non_negative("sensor_damping_ratio", self.sensor_damping_ratio)?;
        at_most(
            "sensor_damping_ratio",
            self.sensor_damping_ratio,
            MAX_SENSOR_DAMPING_RATIO,
            "",
        )?;
        finite("sensor_direction", self.sensor_direction)?;
        Ok(())
    }
}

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
    /// Applies to an inner-race defect only.
    pub paper_defect_angle: bool,
    /// Where the defect is (MODEL.md 13.1). Default inner race.
    pub defect_location: DefectLocation,
    /// Centre θ_o of an outer-race defect, measured like the ball angles \[rad\]. Default 0 (the
    /// middle of the load zone for a load along +x).
    pub outer_defect_angle: f64,
    /// Spin angle θ_r0 of ball 1 at the start time; a ball defect meets the inner race when
    /// θ_r mod 2π is in [0, φ_b] and the outer race when it is in [π, π + φ_b] \[rad\]. Default 0.
    pub ball_defect_start_angle: f64,
    /// Pedestal and sensor (MODEL.md 13.2). Default: disabled (rigid outer ring).
    pub housing: HousingParams,
    /// Standard deviation of each ball's angular deviation from its cage position, as a fraction
    /// of the ball spacing 2π/Z \[-\] (MODEL.md 13.3). Default 0.
    pub slip: f64,
    /// Seed of the slip and sensor-noise sequences (FMI Integer `seed`, >= 0). Default 0.
    pub seed: u64,
    /// RMS of the white noise added to `sensor_acceleration` at each communication point
    /// \[m/s²\] (MODEL.md 13.4). Default 0.
    pub sensor_noise: f64,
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
            defect_location: DefectLocation::InnerRace,
            outer_defect_angle: 0.0,
            ball_defect_start_angle: 0.0,
            housing: HousingParams::default(),
            slip: 0.0,
            seed: 0,
            sensor_noise: 0.0,
        }
    }
}

/// Smallest and largest ball count accepted.
pub const BALL_COUNT_RANGE: (u32, u32) = (3, 64);

// The value checks of the model's parameters and settings: each error names the field, the value
// given and the limit it broke.

/// `value` if it is finite.
pub(super) fn finite(field: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NotFinite { field, value })
    }
}

/// Checks `value` against a limit: finite, then `accepted`, else `limit` is the error's text.
fn check(
    field: &'static str,
    value: f64,
    accepted: impl FnOnce(f64) -> bool,
    limit: impl FnOnce() -> String,
) -> Result<(), ModelError> {
    if accepted(finite(field, value)?) {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            field,
            value,
            limit: limit(),
        })
    }
}

/// `value` finite and > 0.
pub(super) fn positive(field: &'static str, value: f64) -> Result<(), ModelError> {
    check(field, value, |v| v > 0.0, || "must be > 0".into())
}

/// `value` finite and >= 0.
pub(super) fn non_negative(field: &'static str, value: f64) -> Result<(), ModelError> {
    check(field, value, |v| v >= 0.0, || "must be >= 0".into())
}

/// `value` finite and <= `max`; `unit` follows the limit in the error (with its space).
pub(super) fn at_most(
    field: &'static str,
    value: f64,
    max: f64,
    unit: &str,
) -> Result<(), ModelError> {
    check(
        field,
        value,
        |v| v <= max,
        || format!("must be <= {max}{unit}"),
    )
}

/// `value` finite and in `range`; `limit` is how the error states the range.
pub(super) fn in_range(
    field: &'static str,
    value: f64,
    range: RangeInclusive<f64>,
    limit: &str,
) -> Result<(), ModelError> {
    check(field, value, |v| range.contains(&v), || limit.into())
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
        check(
            "ball_diameter",
            self.ball_diameter,
            |d| d < self.pitch_diameter,
            || format!("must be < pitch_diameter = {}", self.pitch_diameter),
        )?;
        positive("bore_diameter", self.bore_diameter)?;
        let raceway = self.pitch_diameter - self.ball_diameter;
        check(
            "bore_diameter",
            self.bore_diameter,
            |d| d < raceway,
            || format!("must be < pitch_diameter - ball_diameter = {raceway} (the inner raceway)"),
        )?;
        check(
            "contact_angle",
            self.contact_angle,
            |a| (0.0..std::f64::consts::FRAC_PI_2).contains(&a),
            || "must be in [0, pi/2)".into(),
        )?;
        non_negative("radial_clearance", self.radial_clearance)?;
        for (field, f) in [
            ("groove_conformity_inner", self.groove_conformity_inner),
            ("groove_conformity_outer", self.groove_conformity_outer),
        ] {
            // f <= 0.5 means a groove tighter than the ball: no Hertz contact ellipse.
            check(field, f, |f| f > 0.5, || "must be > 0.5".into())?;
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
        finite("outer_defect_angle", self.outer_defect_angle)?;
        finite("ball_defect_start_angle", self.ball_defect_start_angle)?;
        self.housing.validate()?;
        non_negative("slip", self.slip)?;
        at_most("slip", self.slip, MAX_SLIP, " (of the ball spacing)")?;
        non_negative("sensor_noise", self.sensor_noise)?;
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
        for (field, value) in [
            ("load_x", self.load_x),
            ("load_y", self.load_y),
            ("shaft_speed", self.shaft_speed),
        ] {
            finite(field, value)?;
        }
        check(
            "defect_width",
            self.defect_width,
            |w| (0.0..params.ball_diameter).contains(&w),
            || format!("must be in [0, ball_diameter = {})", params.ball_diameter),
        )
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

    /// A change to a parameter set.
    type Change = fn(&mut BearingParams);

    #[test]
    fn rejects_non_physical_sets_naming_the_field_and_the_limit() {
        // (field, text of its limit, the change to the defaults that breaks it)
        let cases: [(&str, &str, Change); 22] = [
            ("ball_diameter", "< pitch_diameter", |p| {
                p.ball_diameter = 40e-3
            }),
            ("inner_ring_mass", "> 0", |p| p.inner_ring_mass = 0.0),
            ("radial_clearance", ">= 0", |p| p.radial_clearance = -1e-6),
            ("damping", ">= 0", |p| p.damping = -1.0),
            ("ball_count", "3..=64", |p| p.ball_count = 2),
            ("ball_count", "3..=64", |p| p.ball_count = 65),
            ("pitch_diameter", "finite", |p| p.pitch_diameter = f64::NAN),
            ("contact_stiffness_override", ">= 0", |p| {
                p.contact_stiffness_override = -5.0
            }),
            ("housing_mass", "> 0", |p| p.housing.mass = 0.0),
            ("housing_stiffness", "> 0", |p| p.housing.stiffness = -1.0),
            ("housing_damping", ">= 0", |p| p.housing.damping = -1.0),
            ("sensor_frequency", "> 0", |p| {
                p.housing.sensor_frequency = 0.0
            }),
            ("sensor_frequency", "1000000", |p| {
                p.housing.sensor_frequency = 2e6
            }),
            ("sensor_damping_ratio", ">= 0", |p| {
                p.housing.sensor_damping_ratio = -0.1
            }),
            ("sensor_damping_ratio", "<= 10", |p| {
                p.housing.sensor_damping_ratio = 11.0
            }),
            ("sensor_direction", "finite", |p| {
                p.housing.sensor_direction = f64::NAN
            }),
            ("outer_defect_angle", "finite", |p| {
                p.outer_defect_angle = f64::INFINITY
            }),
            ("ball_defect_start_angle", "finite", |p| {
                p.ball_defect_start_angle = f64::NAN
            }),
            ("slip", ">= 0", |p| p.slip = -0.01),
            ("slip", "<= 0.5", |p| p.slip = 0.6),
            ("sensor_noise", ">= 0", |p| p.sensor_noise = -1.0),
            // A disabled housing is still validated: its values are parameters like any other.
            ("housing_mass", "> 0", |p| {
                p.housing.enabled = false;
                p.housing.mass = -1.0
            }),
        ];
        for (field, limit, change) in cases {
            let mut params = BearingParams::default();
            change(&mut params);
            let err = params.validate().unwrap_err();
            assert_eq!(err.field(), field, "{err}");
            let text = err.to_string();
            assert!(text.contains(field) && text.contains(limit), "{text}");
        }
    }

    #[test]
    fn realism_defaults_leave_the_paper_model() {
        let p = BearingParams::default();
        assert_eq!(p.defect_location, DefectLocation::InnerRace);
        assert!(!p.housing.enabled);
        assert_eq!((p.slip, p.sensor_noise), (0.0, 0.0));
        for i in 0..3 {
            assert_eq!(DefectLocation::from_index(i).unwrap().index(), i);
        }
        assert!(DefectLocation::from_index(3).is_none());
        assert!(DefectLocation::from_index(-1).is_none());
        BearingParams {
            housing: HousingParams {
                enabled: true,
                ..HousingParams::default()
            },
            ..p
        }
        .validate()
        .unwrap();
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
