//! The control tick of a whole arm press allocates nothing: strategy step, press line IK, joint
//! controller with feedforward, and the ABA substeps with contact.
// A global allocator is an unsafe trait by definition; this file is the only unsafe code.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use trowel_fpc::{Feedback, Measurement, PressParams, PressStrategy, Stage};
use trowel_sim::plant::ArmPlant;
use trowel_sim::scenario::Scenario;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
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

#[test]
fn an_arm_press_control_loop_allocates_nothing() {
    let s = Scenario::default();
    let mortar = s.mortar().unwrap();
    let mut plant = ArmPlant::new(&s, mortar, 2.5e-3, 1).unwrap();
    let fb = Feedback::new(PressParams::new(s.press_config(8.0)).unwrap(), mortar);
    let mut state = fb.initial_state();
    let dt = 1e-3;
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let mut ticks = 0;
    for _ in 0..5000 {
        let ps = plant.state();
        let out = fb.step(
            &mut state,
            &Measurement {
                x: ps.x,
                f_c: ps.f_contact,
                dt,
            },
        );
        plant.tick(&out.command, ps.f_contact, dt).unwrap();
        ticks += 1;
        if out.stage == Stage::Done {
            break;
        }
    }
    COUNTING.with(|c| c.set(false));
    let n = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert!(
        ticks > 500 && state.stage == Stage::Done,
        "{ticks} ticks, {:?}",
        state.stage
    );
    assert_eq!(n, 0, "{n} allocations over {ticks} ticks");
}
