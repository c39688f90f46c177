//! One simulated second of case 1 at 12 kHz through the exported FMI 2.0 C functions, as a host
//! drives the FMU (fmi2DoStep, then fmi2GetReal of the 17 Real outputs), for a profiler:
//! `valgrind --tool=callgrind target/release/examples/profile_fmu` after
//! `cargo build --release --example profile_fmu`.
//!
//! `profile_fmu set-inputs` also sets the four inputs (to their start values) before every step,
//! as a host with constant inputs would. `profile_fmu native` does the same steps on `Simulation` directly (`advance_to`, then
//! `outputs`). The FMU path's own cost per communication point is the difference of the
//! inclusive counts of `c_abi_points` and `native_points` (`callgrind_annotate --inclusive=yes`)
//! over 12,000. Both print the loop's thread CPU time and a hash of every output read: equal hashes show that the FMU returns
//! what the core computes, bit for bit.

#[path = "../tests/fmi/harness/mod.rs"]
mod harness;

use bearing::fmu::variables::vr;
use bearing::fmu::variables::GUID;
use bearing::fmu::{fmi2DoStep, fmi2GetReal, fmi2SetReal, BearingFmu, REAL_OUTPUTS};
use bearing::model::cases::CWRU_SAMPLE_RATE;
use bearing::model::{BearingParams, Inputs, Outputs, Simulation, SimulationSettings};
use fmi2::types::{fmi2Component, fmi2Status, fmi2True};

const POINTS: usize = 12_000;
const STEP: f64 = 1.0 / CWRU_SAMPLE_RATE;

type Row = [f64; REAL_OUTPUTS.len()];

/// The steps through the C ABI, each point's outputs into `rows` (allocated beforehand); before
/// each step `inputs` (value references and values), if any.
#[inline(never)]
fn c_abi_points(
    c: fmi2Component,
    (input_vrs, inputs): (&[u32], &[f64]),
    rows: &mut Vec<Row>,
) -> Result<(), String> {
    for k in 0..POINTS {
        let mut values = [0.0; REAL_OUTPUTS.len()];
        // SAFETY: a live instance, arrays of the stated lengths.
        let (set, stepped, read) = unsafe {
            (
                match inputs.len() {
                    0 => fmi2Status::fmi2OK,
                    n => fmi2SetReal(c, input_vrs.as_ptr(), n, inputs.as_ptr()),
                },
                fmi2DoStep(c, k as f64 * STEP, STEP, fmi2True),
                fmi2GetReal(c, REAL_OUTPUTS.as_ptr(), values.len(), values.as_mut_ptr()),
            )
        };
        if [set, stepped, read] != [fmi2Status::fmi2OK; 3] {
            return Err(format!(
                "point {k}: fmi2SetReal {set:?}, fmi2DoStep {stepped:?}, fmi2GetReal {read:?}"
            ));
        }
        rows.push(values);
    }
    Ok(())
}

/// The same steps on the core, each point's outputs into `rows` (allocated beforehand).
#[inline(never)]
fn native_points(sim: &mut Simulation, rows: &mut Vec<Outputs>) -> Result<(), String> {
    for k in 1..=POINTS {
        sim.advance_to(k as f64 * STEP).map_err(|e| e.to_string())?;
        rows.push(sim.outputs());
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "native") {
        let settings = SimulationSettings::default();
        let mut sim = Simulation::new(BearingParams::default(), Inputs::default(), settings, 0.0)?;
        let mut rows = Vec::with_capacity(POINTS);
        let start = harness::thread_cpu_seconds();
        native_points(&mut sim, &mut rows)?;
        let ms = (harness::thread_cpu_seconds() - start) * 1e3;
        // The harness's column order starts with the 17 Real outputs.
        let values: Vec<Vec<f64>> = rows.iter().map(harness::core_outputs).collect();
        let digest = harness::output_hash(values.iter().map(|v| &v[..REAL_OUTPUTS.len()]));
        println!("native: {POINTS} points in {ms:.2} ms CPU, outputs hash {digest:016x}");
        return Ok(());
    }
    let Ok(fmu) = harness::Fmu::<BearingFmu>::with("profile", GUID, false) else {
        return Err("fmi2Instantiate refused".into());
    };
    for (status, call) in [
        (fmu.setup(None, 0.0, None), "fmi2SetupExperiment"),
        (fmu.enter_init(), "fmi2EnterInitializationMode"),
        (fmu.exit_init(), "fmi2ExitInitializationMode"),
    ] {
        if status != fmi2Status::fmi2OK {
            return Err(format!("{call} returned {status:?}").into());
        }
    }
    let start = Inputs::default();
    let input_vrs = [vr::LOAD_X, vr::LOAD_Y, vr::SHAFT_SPEED, vr::DEFECT_WIDTH];
    let inputs = [
        start.load_x,
        start.load_y,
        start.shaft_speed,
        start.defect_width,
    ];
    let n_inputs = if args.iter().any(|a| a == "set-inputs") {
        inputs.len()
    } else {
        0
    };
    let mut rows = Vec::with_capacity(POINTS);
    let start = harness::thread_cpu_seconds();
    c_abi_points(fmu.c, (&input_vrs, &inputs[..n_inputs]), &mut rows)?;
    let ms = (harness::thread_cpu_seconds() - start) * 1e3;
    let digest = harness::output_hash(rows.iter().map(|r| &r[..]));
    println!("C ABI: {POINTS} points in {ms:.2} ms CPU, outputs hash {digest:016x}");
    Ok(())
}
