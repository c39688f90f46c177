//! Bearing parameters and inputs as command-line options in user units, or a TOML file with the
//! same keys. Precedence: MODEL.md defaults < `--params FILE.toml` < options on the command line.

use std::path::{Path, PathBuf};

use bearing::model::{
    rpm_to_rad_per_s, BearingParams, DefectLocation, HousingParams, Inputs, SimulationSettings,
    SolverKind,
};
use clap::Args;
use serde::Deserialize;

use crate::error::CliError;

/// Integrator choice on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverChoice {
    /// Error-controlled Dormand–Prince 5(4) landing on every defect entry/exit (default).
    Adaptive,
    /// The paper's Newmark-β, fixed step `--newmark-step`.
    Newmark,
}

/// Defect location on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LocationChoice {
    /// Inner race (the paper's model).
    Inner,
    /// Outer race.
    Outer,
    /// One ball.
    Ball,
}

/// Declares [`BearingOptions`] from one table, `name: type [clap arguments],` under each
/// option's doc comment: every field is an `Option` (unset: the `--params` file's value, else the
/// default), and [`BearingOptions::or`] merges two sets field by field.
macro_rules! bearing_options {
    ($($(#[$doc:meta])* $field:ident: $ty:ty [$($arg:tt)*],)*) => {
        /// Every parameter and input of MODEL.md section 1 in user units; unset = file or default.
        ///
        /// A `--params` TOML file uses the same names with underscores, e.g. `speed_rpm = 1797`,
        /// `defect_width_mm = 0.1778`, `ball_count = 9`, `solver = "newmark"`.
        #[derive(Args, Clone, Debug, Default, Deserialize, PartialEq)]
        #[serde(deny_unknown_fields)]
        pub struct BearingOptions {
            /// TOML file of parameters (keys as these options, underscores); options override it.
            #[arg(long, value_name = "FILE.toml")]
            #[serde(skip)]
            pub params: Option<PathBuf>,
            $($(#[$doc])* #[arg($($arg)*)] pub $field: Option<$ty>,)*
        }

        impl BearingOptions {
            /// Each value of `self` where set, else the one of `fallback`; `params` of `self`.
            fn or(&self, fallback: BearingOptions) -> BearingOptions {
                BearingOptions {
                    params: self.params.clone(),
                    $($field: self.$field.or(fallback.$field),)*
                }
            }
        }
    };
}

bearing_options! {
    /// Shaft (inner ring) speed [rpm]; negative = reverse. Default 1797.
    speed_rpm: f64 [long = "speed-rpm", visible_alias = "rpm", allow_negative_numbers = true],
    /// Circumferential defect width W [mm]; 0 = healthy. Default 0.1778.
    defect_width_mm: f64 [long],
    /// External radial load F_x [N]. Default 300.
    load_x: f64 [long, allow_negative_numbers = true],
    /// External radial load F_y [N]. Default 0.
    load_y: f64 [long, allow_negative_numbers = true],

    /// Number of balls Z (3..=64). Default 9.
    ball_count: u32 [long],
    /// Ball diameter d [mm]. Default 8.0.
    ball_diameter_mm: f64 [long],
    /// Pitch diameter d_m [mm]. Default 38.5.
    pitch_diameter_mm: f64 [long],
    /// Bore diameter d_b [mm] (only for --paper-defect-angle). Default 25.0.
    bore_diameter_mm: f64 [long],
    /// Contact angle α [degrees]. Default 0.
    contact_angle_deg: f64 [long],
    /// Radial clearance C_r [µm]. Default 20.
    radial_clearance_um: f64 [long],
    /// Inner groove radius / ball diameter [-]. Default 0.52.
    groove_conformity_inner: f64 [long],
    /// Outer groove radius / ball diameter [-]. Default 0.52.
    groove_conformity_outer: f64 [long],
    /// Effective ball stiffness K [N/m^1.5] instead of the Hertz value; 0 = Hertz. Default 0.
    contact_stiffness: f64 [long],
    /// Inner ring + shaft share M [kg]. Default 1.0.
    inner_ring_mass_kg: f64 [long],
    /// Equivalent damping C [N·s/m]. Default 200.
    damping: f64 [long],
    /// Inner ring mass eccentricity e [µm]. Default 5.
    eccentricity_um: f64 [long],
    /// Defect depth H_d [mm]. Default 0.2794.
    defect_depth_mm: f64 [long],
    /// Angle of the defect's leading edge at start θ_f0 [degrees]. Default 0.
    defect_start_angle_deg: f64 [long, allow_negative_numbers = true],
    /// Angle of ball 1 at start θ_b0 [degrees]. Default 0.
    ball_start_angle_deg: f64 [long, allow_negative_numbers = true],
    /// Use the paper's defect angle 2W/d_b instead of the raceway arc. Default false.
    paper_defect_angle: bool [
        long, num_args = 0..=1, default_missing_value = "true", value_name = "BOOL",
    ],
    /// Start from the static equilibrium (true) or from x = y = 0 as the paper (false).
    /// Default true.
    start_at_equilibrium: bool [
        long, num_args = 0..=1, default_missing_value = "true", value_name = "BOOL",
    ],

    /// Where the defect is (MODEL.md 13.1): inner, outer or ball. Default inner.
    defect_location: LocationChoice [long, value_enum],
    /// Centre of an outer-race defect θ_o [degrees]; 0 = the load zone of a load along +x.
    /// Default 0.
    outer_defect_angle_deg: f64 [long, allow_negative_numbers = true],
    /// Spin angle of a ball defect at start [degrees]. Default 0.
    ball_defect_start_angle_deg: f64 [long, allow_negative_numbers = true],
    /// Model the pedestal and the accelerometer (MODEL.md 13.2). Default false.
    housing: bool [long, num_args = 0..=1, default_missing_value = "true", value_name = "BOOL"],
    /// Pedestal mass M_p [kg]. Default 5.
    housing_mass_kg: f64 [long],
    /// Pedestal stiffness k_p [N/m]. Default 1.5e7.
    housing_stiffness: f64 [long],
    /// Pedestal damping c_p [N·s/m]. Default 2000.
    housing_damping: f64 [long],
    /// Accelerometer resonance f_s [Hz]. Default 3500.
    sensor_frequency: f64 [long],
    /// Accelerometer resonance damping ratio ζ_s [-]. Default 0.05.
    sensor_damping_ratio: f64 [long],
    /// Sensor axis ψ from +x [degrees]. Default 0.
    sensor_direction_deg: f64 [long, allow_negative_numbers = true],
    /// Ball spacing wander, std as a fraction of the spacing (MODEL.md 13.3) [-]. Default 0.
    slip: f64 [long],
    /// Seed of the slip and noise sequences. Default 0.
    seed: u64 [long],
    /// White noise on the sensor acceleration [m/s² RMS] (MODEL.md 13.4). Default 0.
    sensor_noise: f64 [long],

    /// Integrator. Default adaptive.
    solver: SolverChoice [long, value_enum],
    /// Relative tolerance of the adaptive solver [-]. Default 1e-6.
    tolerance: f64 [long],
    /// Fixed step of Newmark-β [s]. Default 1e-6.
    newmark_step: f64 [long],
}

/// The model's inputs and settings a set of options describes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelSetup {
    /// Bearing parameters (SI).
    pub params: BearingParams,
    /// Inputs (SI).
    pub inputs: Inputs,
    /// Solver settings.
    pub settings: SimulationSettings,
}

impl BearingOptions {
    /// Reads a `--params` file.
    pub fn from_toml_file(path: &Path) -> Result<BearingOptions, CliError> {
        let text = std::fs::read_to_string(path).map_err(|e| CliError::Input {
            path: path.to_path_buf(),
            problem: format!("cannot be read: {e}"),
        })?;
        toml::from_str(&text).map_err(|e| CliError::Input {
            path: path.to_path_buf(),
            problem: format!("is not a valid parameter file: {e}"),
        })
    }

    /// Command-line values, then the `--params` file's, then nothing.
    pub fn resolved(&self) -> Result<BearingOptions, CliError> {
        let file = match &self.params {
            Some(path) => BearingOptions::from_toml_file(path)?,
            None => BearingOptions::default(),
        };
        Ok(self.or(file))
    }

    /// SI model parameters, inputs and settings (after [`BearingOptions::resolved`]), validated.
    pub fn to_model(&self) -> Result<ModelSetup, CliError> {
        let p0 = BearingParams::default();
        let h0 = p0.housing;
        let i0 = Inputs::default();
        let s0 = SimulationSettings::default();
        let mm = |v: Option<f64>, default: f64| v.map_or(default, |v| v * 1e-3);
        let um = |v: Option<f64>, default: f64| v.map_or(default, |v| v * 1e-6);
        let deg = |v: Option<f64>, default: f64| v.map_or(default, f64::to_radians);
        let params = BearingParams {
            ball_count: self.ball_count.unwrap_or(p0.ball_count),
            ball_diameter: mm(self.ball_diameter_mm, p0.ball_diameter),
            pitch_diameter: mm(self.pitch_diameter_mm, p0.pitch_diameter),
            bore_diameter: mm(self.bore_diameter_mm, p0.bore_diameter),
            contact_angle: deg(self.contact_angle_deg, p0.contact_angle),
            radial_clearance: um(self.radial_clearance_um, p0.radial_clearance),
            groove_conformity_inner: self
                .groove_conformity_inner
                .unwrap_or(p0.groove_conformity_inner),
            groove_conformity_outer: self
                .groove_conformity_outer
                .unwrap_or(p0.groove_conformity_outer),
            contact_stiffness_override: self
                .contact_stiffness
                .unwrap_or(p0.contact_stiffness_override),
            inner_ring_mass: self.inner_ring_mass_kg.unwrap_or(p0.inner_ring_mass),
            damping: self.damping.unwrap_or(p0.damping),
            eccentricity: um(self.eccentricity_um, p0.eccentricity),
            defect_depth: mm(self.defect_depth_mm, p0.defect_depth),
            defect_start_angle: deg(self.defect_start_angle_deg, p0.defect_start_angle),
            ball_start_angle: deg(self.ball_start_angle_deg, p0.ball_start_angle),
            paper_defect_angle: self.paper_defect_angle.unwrap_or(p0.paper_defect_angle),
            defect_location: match self.defect_location {
                Some(LocationChoice::Inner) => DefectLocation::InnerRace,
                Some(LocationChoice::Outer) => DefectLocation::OuterRace,
                Some(LocationChoice::Ball) => DefectLocation::Ball,
                None => p0.defect_location,
            },
            outer_defect_angle: deg(self.outer_defect_angle_deg, p0.outer_defect_angle),
            ball_defect_start_angle: deg(
                self.ball_defect_start_angle_deg,
                p0.ball_defect_start_angle,
            ),
            housing: HousingParams {
                enabled: self.housing.unwrap_or(h0.enabled),
                mass: self.housing_mass_kg.unwrap_or(h0.mass),
                stiffness: self.housing_stiffness.unwrap_or(h0.stiffness),
                damping: self.housing_damping.unwrap_or(h0.damping),
                sensor_frequency: self.sensor_frequency.unwrap_or(h0.sensor_frequency),
                sensor_damping_ratio: self.sensor_damping_ratio.unwrap_or(h0.sensor_damping_ratio),
                sensor_direction: deg(self.sensor_direction_deg, h0.sensor_direction),
            },
            slip: self.slip.unwrap_or(p0.slip),
            seed: self.seed.unwrap_or(p0.seed),
            sensor_noise: self.sensor_noise.unwrap_or(p0.sensor_noise),
        };
        let inputs = Inputs {
            load_x: self.load_x.unwrap_or(i0.load_x),
            load_y: self.load_y.unwrap_or(i0.load_y),
            shaft_speed: self.speed_rpm.map_or(i0.shaft_speed, rpm_to_rad_per_s),
            defect_width: mm(self.defect_width_mm, i0.defect_width),
        };
        let settings = SimulationSettings {
            solver: match self.solver {
                Some(SolverChoice::Newmark) => SolverKind::Newmark,
                Some(SolverChoice::Adaptive) => SolverKind::Adaptive,
                None => s0.solver,
            },
            tolerance: self.tolerance.unwrap_or(s0.tolerance),
            newmark_step: self.newmark_step.unwrap_or(s0.newmark_step),
            start_at_equilibrium: self.start_at_equilibrium.unwrap_or(s0.start_at_equilibrium),
            ..s0
        };
        params.validate()?;
        inputs.validate(&params)?;
        settings.validate()?;
        Ok(ModelSetup {
            params,
            inputs,
            settings,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scratch::scratch_file;

    #[test]
    fn no_options_give_the_model_md_defaults() {
        let setup = BearingOptions::default().to_model().unwrap();
        assert_eq!(setup.params, BearingParams::default());
        assert!((setup.inputs.shaft_speed - Inputs::default().shaft_speed).abs() < 1e-12);
        assert!((setup.inputs.defect_width - 0.1778e-3).abs() < 1e-15);
        assert_eq!(setup.settings, SimulationSettings::default());
    }

    #[test]
    fn user_units_are_converted_to_si() {
        let options = BearingOptions {
            speed_rpm: Some(8000.0),
            defect_width_mm: Some(1.0),
            radial_clearance_um: Some(10.0),
            contact_angle_deg: Some(15.0),
            eccentricity_um: Some(2.0),
            solver: Some(SolverChoice::Newmark),
            ..Default::default()
        };
        let setup = options.to_model().unwrap();
        assert!((setup.inputs.shaft_speed - 8000.0 * std::f64::consts::PI / 30.0).abs() < 1e-9);
        assert!((setup.inputs.defect_width - 1e-3).abs() < 1e-15);
        assert!((setup.params.radial_clearance - 10e-6).abs() < 1e-15);
        assert!((setup.params.contact_angle - 15f64.to_radians()).abs() < 1e-15);
        assert!((setup.params.eccentricity - 2e-6).abs() < 1e-15);
        assert_eq!(setup.settings.solver, SolverKind::Newmark);
    }

    #[test]
    fn a_toml_file_is_read_and_the_command_line_wins() {
        let (_dir, path) = scratch_file(
            "p.toml",
            "speed_rpm = 3000\nball_count = 12\nsolver = \"newmark\"\n",
        );
        let options = BearingOptions {
            params: Some(path.clone()),
            speed_rpm: Some(1200.0),
            ..Default::default()
        };
        let resolved = options.resolved().unwrap();
        assert_eq!(resolved.speed_rpm, Some(1200.0));
        assert_eq!(resolved.ball_count, Some(12));
        assert_eq!(resolved.solver, Some(SolverChoice::Newmark));
        std::fs::write(&path, "ball_cont = 12\n").unwrap();
        let err = options.resolved().unwrap_err();
        assert!(err.to_string().contains("ball_cont"), "{err}");
        assert!(err.to_string().contains("p.toml"), "{err}");
        assert_eq!(err.exit_code(), 2);
    }

    #[test]
    fn unphysical_values_are_rejected_naming_the_field() {
        let err = BearingOptions {
            defect_width_mm: Some(9.0),
            ..Default::default()
        }
        .to_model()
        .unwrap_err();
        assert!(err.to_string().contains("defect_width"), "{err}");
        assert_eq!(err.exit_code(), 2);
    }
}
