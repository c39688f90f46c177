//! One simulated second at 12 kHz through `Simulation`, for a profiler (the figures of
//! docs/PERFORMANCE.md's profile): `valgrind --tool=callgrind target/release/examples/profile_sim`
//! after `cargo build --release --example profile_sim`.
//!
//! `profile_sim [hard|healthy] [housing] [slip] [dp5|dp853|dp] [TOLERANCE] [hash]`: case 1 (or
//! 15,500 rpm with W = 2 mm, or 15,500 rpm without a defect), optionally with the housing (E3
//! parameters) and slip 0.01, with the default method (or Dormand–Prince 5(4) / 8(5,3) landing on
//! every point, or the per-regime Dormand–Prince pairs) at the default tolerance (or TOLERANCE).
//! Prints the solver's counters; with `hash` also a hash of the bits of all outputs at the 12,001
//! points (equal hashes before and after a change show that it moved no output bit; left out of
//! the profiled run by default, since hashing costs about 8 % of case 1's instructions).

#[path = "../tests/fmi/harness/mod.rs"]
mod harness;

use bearing::model::cases::{run_sampled, CWRU_SAMPLE_RATE};
use bearing::model::{
    rpm_to_rad_per_s, AdaptiveMethod, BearingParams, HousingParams, Inputs, Simulation,
    SimulationSettings,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let has = |word: &str| args.iter().any(|a| a == word);
    let method = if has("dp5") {
        AdaptiveMethod::DormandPrince5
    } else if has("dp853") {
        AdaptiveMethod::DormandPrince853
    } else if has("dp") {
        AdaptiveMethod::PerRegime
    } else {
        SimulationSettings::default().adaptive_method
    };
    let inputs = if has("healthy") {
        Inputs {
            shaft_speed: rpm_to_rad_per_s(15_500.0),
            defect_width: 0.0,
            ..Inputs::default()
        }
    } else if has("hard") {
        Inputs {
            shaft_speed: rpm_to_rad_per_s(15_500.0),
            defect_width: 2e-3,
            ..Inputs::default()
        }
    } else {
        Inputs::default()
    };
    let params = BearingParams {
        housing: HousingParams {
            enabled: has("housing"),
            ..HousingParams::default()
        },
        slip: if has("slip") { 0.01 } else { 0.0 },
        ..BearingParams::default()
    };
    let defaults = SimulationSettings::default();
    let tolerance = args
        .iter()
        .find_map(|a| a.parse::<f64>().ok())
        .unwrap_or(defaults.tolerance);
    let settings = SimulationSettings {
        adaptive_method: method,
        tolerance,
        ..defaults
    };
    let mut sim = Simulation::new(params, inputs, settings, 0.0)?;
    let outputs = run_sampled(&mut sim, 1.0 / CWRU_SAMPLE_RATE, 12_000, |_| inputs)?;
    println!("{method:?}: {:?}", sim.solver_stats());
    if has("hash") {
        let rows: Vec<Vec<f64>> = outputs.iter().map(harness::core_outputs).collect();
        let digest = harness::output_hash(rows.iter().map(|r| &r[..]));
        println!("outputs hash {digest:016x}");
    }
    Ok(())
}
