//! "Never allocates", shown on a std target: a counting global allocator sees zero allocations
//! over whole simulated presses of every strategy (the thumbv7em build shows it a second way).

// A global allocator is an unsafe trait by definition; this test file is the only unsafe code.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use trowel_fpc::axis::{run_axis_press, AxisScenario};
use trowel_fpc::{
    ConstantVelocity, Feedback, FeedforwardPlayback, PressConfig, PressParams, PressStrategy,
};
use trowel_mortar::plant::Rate;
use trowel_mortar::{HuntCrossley, Identified};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    // Count only on the thread under test: the harness allocates on its own threads.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let r = f();
    COUNTING.with(|c| c.set(false));
    (r, ALLOCATIONS.load(Ordering::Relaxed) - before)
}

fn press_allocations<S: PressStrategy<f64>>(s: &S) -> (u32, usize) {
    let scenario = AxisScenario::with_thickness(2.6e-3);
    let (summary, n) = count(|| {
        let mut plant = Rate::new(Identified::paper());
        run_axis_press(s, &mut plant, &scenario, |_| {})
    });
    (summary.ticks, n)
}

#[test]
fn whole_presses_allocate_nothing() {
    // The counter itself must see an allocation, or the test could not fail.
    let (_, n) = count(|| Box::new(7u64));
    assert_eq!(n, 1);

    let params = PressParams::new(PressConfig::<f64>::paper()).unwrap();
    let hc = HuntCrossley::matched(&Identified::paper(), 1.5, 1.8e-3).unwrap();
    let ff = FeedforwardPlayback::new(params, &Identified::paper(), 2.3e-3, 0.5e-3).unwrap();
    for (name, (ticks, n)) in [
        (
            "feedback",
            press_allocations(&Feedback::new(params, Identified::paper())),
        ),
        (
            "feedback, Hunt-Crossley estimate",
            press_allocations(&Feedback::new(params, hc)),
        ),
        ("feedforward", press_allocations(&ff)),
        (
            "constant",
            press_allocations(&ConstantVelocity::at_v0(params)),
        ),
    ] {
        assert!(ticks > 300, "{name}: only {ticks} ticks");
        assert_eq!(n, 0, "{name} allocated {n} times over {ticks} ticks");
    }
}
