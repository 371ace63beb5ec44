//! The one seam between the portable measurement code and the board's timer.
//!
//! On the target, [`Counter`] is SysTick read under QEMU's `-icount` (`src/main.rs`): QEMU's
//! virtual clock then advances by executed instructions, so a timer difference *is* an
//! instruction count, deterministic from run to run. On the host the counter is [`NoCounter`],
//! and the same code runs with every count at zero.

use core::hint::black_box;
use trowel_fpc::{Measurement, Output, PressStrategy, Stage};

/// Counts the instructions a closure executes.
pub trait Counter {
    /// Runs `f` once and returns the number of instructions it took.
    fn count<F: FnMut()>(&self, f: &mut F) -> u32;
}

/// A counter that counts nothing: the host reference runs the measurement code with it.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoCounter;

impl Counter for NoCounter {
    #[inline]
    fn count<F: FnMut()>(&self, f: &mut F) -> u32 {
        f();
        0
    }
}

/// One control tick as a real loop makes it: an out-of-line call of `step`.
#[inline(never)]
pub fn step_once<S: PressStrategy<f32>>(
    strategy: &S,
    state: &mut S::State,
    m: &Measurement<f32>,
) -> Output<f32> {
    strategy.step(state, m)
}

/// Counts one tick on `state` (advanced in place) and `m`, and returns its output.
///
/// The counted window holds one call of `step` on a copy of the state, whose output stays in
/// the caller's return slot (a real loop reads it there): copying the 80-byte [`Output`] out
/// of the window would add a `memcpy` that no control loop pays. The tick is then made again,
/// uncounted, on the real state; `step` is a pure function of its inputs, so the two agree.
#[inline(always)]
pub fn count_step<S: PressStrategy<f32>, C: Counter>(
    counter: &C,
    strategy: &S,
    state: &mut S::State,
    m: &Measurement<f32>,
) -> (Output<f32>, u32) {
    let mut scratch = *state;
    let (_, n) = count_step_in_place(counter, strategy, &mut scratch, m);
    (step_once(strategy, state, m), n)
}

/// Counts one tick made on `state` itself and returns the stage it leaves the state in: for
/// callers that throw the state away after the tick (the hostile draws, each on its own copy of
/// a pool state), so no second copy of a large state sits on the stack. [`count_step`] counts
/// through it, on a scratch copy.
#[inline(always)]
pub fn count_step_in_place<S: PressStrategy<f32>, C: Counter>(
    counter: &C,
    strategy: &S,
    state: &mut S::State,
    m: &Measurement<f32>,
) -> (Stage, u32) {
    let n = counter.count(&mut || {
        let out = strategy.step(state, black_box(m));
        black_box(&out);
    });
    (state.as_ref().stage, n)
}
