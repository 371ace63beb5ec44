//! After `Data::new`, the algorithms allocate nothing: a counting global allocator watches.
// A global allocator is an unsafe trait by definition; this file is the only unsafe code.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use trowel_robot::*;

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
fn algorithms_allocate_nothing_after_data_new() {
    let (model, brick) = arm::model_with_brick().unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, -0.4, 0.9, 0.2, 0.6, -0.3];
    let v = [0.2, 0.1, -0.3, 0.5, -0.2, 0.1];
    let a = [1.0, -0.5, 0.3, 0.0, 2.0, -1.0];
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    for _ in 0..10 {
        forward_kinematics(&model, &mut data, &q).unwrap();
        update_frame_placements(&model, &mut data);
        frame_jacobian(&model, &mut data, &q, brick, JacobianFrame::World).unwrap();
        rnea(&model, &mut data, &q, &v, &a).unwrap();
        nonlinear_effects(&model, &mut data, &q, &v).unwrap();
        gravity(&model, &mut data, &q).unwrap();
        crba(&model, &mut data, &q).unwrap();
        aba(&model, &mut data, &q, &v, &a).unwrap();
        friction(&model, &mut data, &v, 1e-3).unwrap();
        joint_torque_regressor(&model, &mut data, &q, &v, &a).unwrap();
    }
    COUNTING.with(|c| c.set(false));
    let n = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(n, 0, "{n} allocations");
    // The counter works: an allocation under it is seen.
    COUNTING.with(|c| c.set(true));
    let b = Box::new(1u8);
    COUNTING.with(|c| c.set(false));
    assert!(ALLOCATIONS.load(Ordering::Relaxed) > before, "{b}");
}
