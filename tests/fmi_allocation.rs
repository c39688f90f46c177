//! No heap allocation in steady state inside fmi2DoStep, fmi2GetReal, fmi2GetInteger, or
//! fmi2SetReal of all four inputs at every step (what fmpy does with an input table), nor inside
//! fmi3SetFloat64, fmi3DoStep, fmi3GetFloat64 (every Real output and the ball_loads array) and
//! fmi3GetInt32, and an instance's memory under 64 KiB in either FMI version. Measured with a
//! counting global allocator that counts only each test's own thread (the harness's threads
//! allocate on their own schedule); a binary of its own because the allocator is global.

#[path = "fmi/harness/mod.rs"]
mod harness;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use bearing::fmu::variables::vr;
use bearing::fmu::{
    fmi3DoStep, fmi3GetFloat64, fmi3GetInt32, fmi3SetFloat64, BearingFmu, REAL_OUTPUTS,
};
use harness::fmi3::{fmi3Status::fmi3OK, fmi3True, Fmu3};
use harness::*;

struct Counting;

thread_local! {
    /// Allocations and reallocations on this thread.
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    /// Bytes allocated and not yet freed on this thread.
    static LIVE_BYTES: Cell<isize> = const { Cell::new(0) };
}

fn count(allocations: u64, bytes: isize) {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + allocations));
    let _ = LIVE_BYTES.try_with(|c| c.set(c.get() + bytes));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(1, layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(0, -(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(1, new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Debug logging off, as in production runs: a logged call formats its message.
fn initialized() -> Fmu<BearingFmu> {
    let f = Fmu::<BearingFmu>::new();
    f.ok(f.setup(None, 0.0, None), "setup");
    f.ok(f.enter_init(), "enter");
    f.ok(f.exit_init(), "exit");
    f
}

/// The allocations in 2,400 calls of `step` after 200 to warm up.
fn allocations_in_steady_state(mut step: impl FnMut(usize)) -> u64 {
    for k in 0..200 {
        step(k);
    }
    let before = ALLOCATIONS.with(Cell::get);
    for k in 200..2_600 {
        step(k);
    }
    ALLOCATIONS.with(Cell::get) - before
}

/// An instance made by `make` and the bytes it holds on this thread.
fn with_its_size<T>(make: impl FnOnce() -> T) -> (T, isize) {
    let live_before = LIVE_BYTES.with(Cell::get);
    let instance = make();
    (instance, LIVE_BYTES.with(Cell::get) - live_before)
}

/// Prints and checks the figures of a steady-state loop of `calls` that ended with the ring
/// at `x` [m] on `loaded_balls` balls.
fn assert_no_allocation_and_small(
    calls: &str,
    (instance_bytes, allocations): (isize, u64),
    (x, loaded_balls): (f64, i32),
) {
    println!(
        "instance memory {instance_bytes} bytes; {allocations} allocations in 2,400 steady-state \
         {calls} calls"
    );
    assert_eq!(allocations, 0, "{calls} allocated");
    assert!(
        x > 2e-5 && loaded_balls > 0,
        "x {x}, loaded balls {loaded_balls}"
    );
    assert!(
        instance_bytes < 64 * 1024,
        "instance uses {instance_bytes} bytes (target < 64 KiB)"
    );
}

#[test]
fn steady_state_steps_do_not_allocate_and_an_instance_is_small() {
    // The instance, its callbacks copy and the test's own log box: all of it counts.
    let (f, instance_bytes) = with_its_size(initialized);
    let mut values = [0.0; REAL_OUTPUTS.len()];
    let mut balls = [0; 1];
    let allocations = allocations_in_steady_state(|k| unsafe {
        assert_eq!((f.fns.do_step)(f.c, k as f64 * H, H, fmi2True), OK);
        let (outputs, n) = (REAL_OUTPUTS.as_ptr(), REAL_OUTPUTS.len());
        assert_eq!((f.fns.get_real)(f.c, outputs, n, values.as_mut_ptr()), OK);
        let loaded = [vr::LOADED_BALLS].as_ptr();
        assert_eq!((f.fns.get_integer)(f.c, loaded, 1, balls.as_mut_ptr()), OK);
    });
    assert_no_allocation_and_small(
        "fmi2DoStep + fmi2GetReal + fmi2GetInteger",
        (instance_bytes, allocations),
        (values[0], balls[0]),
    );
}

#[test]
fn fmi3_steady_state_steps_do_not_allocate_and_an_instance_is_small() {
    // Debug logging off, as in production runs: a logged call formats its message.
    let (f, instance_bytes) = with_its_size(|| {
        let f = Fmu3::with(false).unwrap_or_else(|log| panic!("refused: {:?}", log.entries()));
        assert_eq!(f.enter_init(None, 0.0, None), fmi3OK);
        assert_eq!(f.exit_init(), fmi3OK);
        f
    });
    // Every Real output, then the 9 ball loads.
    let mut vrs = REAL_OUTPUTS.to_vec();
    vrs.push(vr::BALL_LOADS);
    let n_values = REAL_OUTPUTS.len() + 9;
    let mut values = vec![0.0; n_values];
    let mut balls = [0i32; 1];
    let inputs = [vr::LOAD_X, vr::LOAD_Y];
    let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0f64);
    let allocations = allocations_in_steady_state(|k| unsafe {
        let load = [300.0 + (k % 7) as f64, 10.0];
        let s = fmi3SetFloat64(f.c, inputs.as_ptr(), 2, load.as_ptr(), 2);
        assert_eq!(s, fmi3OK);
        let s = fmi3DoStep(
            f.c,
            k as f64 * H,
            H,
            fmi3True,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        assert_eq!(s, fmi3OK);
        let s = fmi3GetFloat64(f.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), n_values);
        assert_eq!(s, fmi3OK);
        let s = fmi3GetInt32(f.c, [vr::LOADED_BALLS].as_ptr(), 1, balls.as_mut_ptr(), 1);
        assert_eq!(s, fmi3OK);
    });
    assert_no_allocation_and_small(
        "fmi3SetFloat64 + fmi3DoStep + fmi3GetFloat64 (with ball_loads) + fmi3GetInt32",
        (instance_bytes, allocations),
        (values[0], balls[0]),
    );
}

#[test]
fn setting_every_input_every_step_does_not_allocate() {
    let f = initialized();
    let inputs = [vr::LOAD_X, vr::LOAD_Y, vr::SHAFT_SPEED, vr::DEFECT_WIDTH];
    let outputs = [vr::X, vr::AX];
    let mut values = [0.0; 2];
    let allocations = allocations_in_steady_state(|k| unsafe {
        // A run-up: load and speed change every step, the defect width stays.
        let k = k as f64;
        let u = [300.0 + k * 0.01, -20.0, 52.36 + k * 0.02, 0.1778e-3];
        assert_eq!((f.fns.set_real)(f.c, inputs.as_ptr(), 4, u.as_ptr()), OK);
        assert_eq!((f.fns.do_step)(f.c, k * H, H, fmi2True), OK);
        assert_eq!(
            (f.fns.get_real)(f.c, outputs.as_ptr(), 2, values.as_mut_ptr()),
            OK
        );
    });
    println!(
        "{allocations} allocations in 2,400 steps of fmi2SetReal(4 inputs) + fmi2DoStep + \
         fmi2GetReal"
    );
    assert_eq!(allocations, 0);
    assert!(values[0] > 2e-5 && values[1].is_finite());
}
