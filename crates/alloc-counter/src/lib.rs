//! Test support for "never allocates": linking this crate installs a global allocator that
//! counts the allocations made on the current thread while [`count`] runs a closure (the test
//! harness allocates on its own threads, which are not counted).
// A global allocator is an unsafe trait by definition; this crate is the only unsafe code.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    // Per thread, so two tests counting at once in one binary never see each other's.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.with(|n| n.set(n.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` and returns its result with the number of allocations it made on this thread.
pub fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = ALLOCATIONS.with(Cell::get);
    COUNTING.with(|c| c.set(true));
    let r = f();
    COUNTING.with(|c| c.set(false));
    (r, ALLOCATIONS.with(Cell::get) - before)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_counter_sees_an_allocation_and_nothing_else() {
        let (b, n) = super::count(|| Box::new(7u64));
        assert_eq!((*b, n), (7, 1));
        assert_eq!(super::count(|| 1 + 1).1, 0);
    }

    #[test]
    fn a_count_does_not_see_another_threads_count() {
        // The other thread allocates twice, counting, inside this thread's count: a count
        // shared between threads would give this one 2.
        use std::sync::{Arc, Barrier};
        let (inside, done) = (Arc::new(Barrier::new(2)), Arc::new(Barrier::new(2)));
        let other = {
            let (inside, done) = (inside.clone(), done.clone());
            std::thread::spawn(move || {
                let (_, n) = super::count(|| {
                    inside.wait();
                    let kept = (Box::new(1u8), vec![0u8; 64]);
                    done.wait();
                    kept
                });
                n
            })
        };
        let ((), mine) = super::count(|| {
            inside.wait();
            done.wait();
        });
        assert_eq!((mine, other.join().unwrap()), (0, 2));
    }
}
