//! One simulated second of case 1 at 12 kHz through the exported FMI 2.0 C functions, as a host
//! drives the FMU (fmi2DoStep, then fmi2GetReal of the 17 Real outputs), for a profiler:
//! `valgrind --tool=callgrind target/release/examples/profile_fmu` after
//! `cargo build --release --example profile_fmu`.
//!
//! `profile_fmu set-inputs` also sets the four inputs (to their start values) before every step,
//! as a host with constant inputs would. `profile_fmu fmi3` (with or without `set-inputs`) does
//! the same through the FMI 3.0 functions (fmi3DoStep, fmi3GetFloat64, fmi3SetFloat64).
//! `profile_fmu native` does the same steps on `Simulation` directly (`advance_to`, then
//! `outputs`). The FMU path's own cost per communication point is the difference of the
//! inclusive counts of `c_abi_points` and `native_points` (`callgrind_annotate
//! --inclusive=yes`) over 12,000. Each mode prints the loop's thread CPU time and a hash of
//! every output read: equal hashes show that the FMU returns what the core computes, bit for
//! bit.

#[path = "../tests/fmi/harness/mod.rs"]
mod harness;

use bearing::fmu::variables::vr;
use bearing::fmu::variables::GUID;
use bearing::fmu::{fmi2DoStep, fmi2GetReal, fmi2SetReal, BearingFmu, REAL_OUTPUTS};
use bearing::fmu::{fmi3DoStep, fmi3GetFloat64, fmi3SetFloat64};
use bearing::model::cases::CWRU_SAMPLE_RATE;
use bearing::model::{BearingParams, Inputs, Outputs, Simulation, SimulationSettings};
use fmi2::types::{fmi2Component, fmi2Status, fmi2True};
use fmi3::types::{fmi3Instance, fmi3Status, fmi3True};

const POINTS: usize = 12_000;
const STEP: f64 = 1.0 / CWRU_SAMPLE_RATE;

type Row = [f64; REAL_OUTPUTS.len()];

/// The steps through the C ABI, each point's outputs into `rows` (allocated beforehand):
/// `point(k, values)` steps from point k to k + 1 and reads the outputs there.
#[inline(never)]
fn c_abi_points(
    rows: &mut Vec<Row>,
    mut point: impl FnMut(usize, &mut Row) -> Result<(), String>,
) -> Result<(), String> {
    for k in 0..POINTS {
        let mut values = [0.0; REAL_OUTPUTS.len()];
        point(k, &mut values)?;
        rows.push(values);
    }
    Ok(())
}

/// One point through the FMI 2.0 functions; before the step `inputs` (value references and
/// values), if any.
fn fmi2_point<'a>(
    c: fmi2Component,
    (input_vrs, inputs): (&'a [u32], &'a [f64]),
) -> impl FnMut(usize, &mut Row) -> Result<(), String> + 'a {
    move |k, values| {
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
        if [set, stepped, read] == [fmi2Status::fmi2OK; 3] {
            return Ok(());
        }
        all_ok(
            fmi2Status::fmi2OK,
            [
                (set, "fmi2SetReal"),
                (stepped, "fmi2DoStep"),
                (read, "fmi2GetReal"),
            ],
        )
        .map_err(|e| format!("point {k}: {e}"))
    }
}

/// As [`fmi2_point`], through the FMI 3.0 functions.
fn fmi3_point<'a>(
    c: fmi3Instance,
    (input_vrs, inputs): (&'a [u32], &'a [f64]),
) -> impl FnMut(usize, &mut Row) -> Result<(), String> + 'a {
    let (mut event, mut terminate, mut early, mut last) = (0, 0, 0, 0.0);
    move |k, values| {
        let n = values.len();
        // SAFETY: a live instance, arrays of the stated lengths, writable out-parameters.
        let (set, stepped, read) = unsafe {
            (
                match inputs.len() {
                    0 => fmi3Status::fmi3OK,
                    n => fmi3SetFloat64(c, input_vrs.as_ptr(), n, inputs.as_ptr(), n),
                },
                fmi3DoStep(
                    c,
                    k as f64 * STEP,
                    STEP,
                    fmi3True,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last,
                ),
                fmi3GetFloat64(c, REAL_OUTPUTS.as_ptr(), n, values.as_mut_ptr(), n),
            )
        };
        if [set, stepped, read] == [fmi3Status::fmi3OK; 3] {
            return Ok(());
        }
        all_ok(
            fmi3Status::fmi3OK,
            [
                (set, "fmi3SetFloat64"),
                (stepped, "fmi3DoStep"),
                (read, "fmi3GetFloat64"),
            ],
        )
        .map_err(|e| format!("point {k}: {e}"))
    }
}

/// Each call's status is `ok`, or the first that is not, named.
fn all_ok<S: PartialEq + std::fmt::Debug, const N: usize>(
    ok: S,
    calls: [(S, &str); N],
) -> Result<(), String> {
    match calls.into_iter().find(|(status, _)| *status != ok) {
        Some((status, call)) => Err(format!("{call} returned {status:?}")),
        None => Ok(()),
    }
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
    let inputs = (&input_vrs[..], &inputs[..n_inputs]);
    let (version, ms) = if args.iter().any(|a| a == "fmi3") {
        // Debug logging off, as in production runs.
        let Ok(fmu) = harness::fmi3::Fmu3::with(false) else {
            return Err("fmi3InstantiateCoSimulation refused".into());
        };
        let init = fmu.enter_init(None, 0.0, None);
        all_ok(
            fmi3Status::fmi3OK,
            [
                (init, "fmi3EnterInitializationMode"),
                (fmu.exit_init(), "fmi3ExitInitializationMode"),
            ],
        )?;
        let start = harness::thread_cpu_seconds();
        c_abi_points(&mut rows, fmi3_point(fmu.c, inputs))?;
        ("FMI 3.0", (harness::thread_cpu_seconds() - start) * 1e3)
    } else {
        let Ok(fmu) = harness::Fmu::<BearingFmu>::with("profile", GUID, false) else {
            return Err("fmi2Instantiate refused".into());
        };
        all_ok(
            fmi2Status::fmi2OK,
            [
                (fmu.setup(None, 0.0, None), "fmi2SetupExperiment"),
                (fmu.enter_init(), "fmi2EnterInitializationMode"),
                (fmu.exit_init(), "fmi2ExitInitializationMode"),
            ],
        )?;
        let start = harness::thread_cpu_seconds();
        c_abi_points(&mut rows, fmi2_point(fmu.c, inputs))?;
        ("FMI 2.0", (harness::thread_cpu_seconds() - start) * 1e3)
    };
    let digest = harness::output_hash(rows.iter().map(|r| &r[..]));
    println!("C ABI ({version}): {POINTS} points in {ms:.2} ms CPU, outputs hash {digest:016x}");
    Ok(())
}
