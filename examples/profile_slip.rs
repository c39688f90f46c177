//! The realism options' evaluation for a profiler (docs/PERFORMANCE.md, the slipping
//! evaluation): `valgrind --tool=callgrind target/release/examples/profile_slip CASE` after
//! `cargo build --release --example profile_slip`, with CASE one of those listed in `CASES`
//! (1 simulated second at 12 kHz; prints the solver's counters and a hash of every output).
//!
//! `profile_slip hash`: 1 s of every case, one hash of all outputs each, to check that a
//! change leaves every output bit as it was.
//!
//! `profile_slip time CASE...`: the best wall-clock time of 15 runs of each case, the runs of
//! the cases interleaved (so that a neighbour's load falls on all of them), and each case's
//! ratio to the first: a second figure beside the instruction counts.

use std::hash::{DefaultHasher, Hash, Hasher};
use std::time::Instant;

use bearing::model::cases::{run_sampled, CWRU_SAMPLE_RATE};
use bearing::model::{
    rpm_to_rad_per_s, BearingParams, DefectLocation, HousingParams, Inputs, Simulation,
    SimulationSettings,
};

/// Name, parameters and inputs of each case: case 1 of MODEL.md section 7 with the realism
/// options of section 13.
const CASES: [&str; 8] = [
    "case1",
    "hard",
    "housing",
    "housing-slip",
    "slip",
    "outer-slip",
    "ball",
    "ball-slip",
];

fn case(name: &str) -> Option<(BearingParams, Inputs)> {
    let paper = BearingParams::default();
    let housing = BearingParams {
        housing: HousingParams {
            enabled: true,
            ..HousingParams::default()
        },
        ..paper
    };
    let case1 = Inputs::default();
    Some(match name {
        "case1" => (paper, case1),
        "hard" => (
            paper,
            Inputs {
                shaft_speed: rpm_to_rad_per_s(15_500.0),
                defect_width: 2e-3,
                ..case1
            },
        ),
        "housing" => (housing, case1),
        "housing-slip" => (
            BearingParams {
                slip: 0.01,
                ..housing
            },
            case1,
        ),
        "slip" => (
            BearingParams {
                slip: 0.02,
                ..paper
            },
            case1,
        ),
        "outer-slip" => (
            BearingParams {
                slip: 0.02,
                defect_location: DefectLocation::OuterRace,
                ..paper
            },
            case1,
        ),
        "ball" => (
            BearingParams {
                defect_location: DefectLocation::Ball,
                ..paper
            },
            case1,
        ),
        "ball-slip" => (
            BearingParams {
                slip: 0.02,
                defect_location: DefectLocation::Ball,
                ..housing
            },
            case1,
        ),
        _ => return None,
    })
}

/// `seconds` of the case at 12 kHz: the solver's counters and, if `hash`, a hash of every
/// output's bits (`Debug` prints each f64 so that it parses back to the same bits; it costs
/// more than the simulation, so the profiled run skips it).
fn run(name: &str, seconds: f64, hash: bool) -> Result<String, Box<dyn std::error::Error>> {
    let (params, inputs) = case(name).ok_or_else(|| format!("no case {name}; cases {CASES:?}"))?;
    let mut sim = Simulation::new(params, inputs, SimulationSettings::default(), 0.0)?;
    let points = (seconds * CWRU_SAMPLE_RATE).round() as usize;
    let outputs = run_sampled(&mut sim, 1.0 / CWRU_SAMPLE_RATE, points, |_| inputs)?;
    let mut digest = String::new();
    if hash {
        let mut hasher = DefaultHasher::new();
        for o in &outputs {
            format!("{o:?}").hash(&mut hasher);
        }
        digest = format!(" outputs hash {:016x},", hasher.finish());
    }
    Ok(format!("{name}:{digest} {:?}", sim.solver_stats()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("hash") => {
            for name in CASES {
                println!("{}", run(name, 1.0, true)?);
            }
        }
        Some("time") => {
            let names = &args[1..];
            let mut best = vec![f64::INFINITY; names.len()];
            for _ in 0..15 {
                for (name, best) in names.iter().zip(&mut best) {
                    let start = Instant::now();
                    run(name, 1.0, false)?;
                    *best = best.min(start.elapsed().as_secs_f64());
                }
            }
            for (name, seconds) in names.iter().zip(&best) {
                println!(
                    "{name}: {:.2} ms, {:.3}x {}",
                    seconds * 1e3,
                    seconds / best[0],
                    names[0]
                );
            }
        }
        Some(name) => println!("{}", run(name, 1.0, false)?),
        None => return Err(format!("usage: profile_slip hash | CASE, CASE in {CASES:?}").into()),
    }
    Ok(())
}
