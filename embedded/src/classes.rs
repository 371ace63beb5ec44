//! The input classes of a control tick, captured along a real press.
//!
//! The per-tick cost is reported per class, as `benches/src/lib.rs` does on the host: the
//! first tick of each kind in a press — approach, activation, Case 1, Case 2, landing — and a
//! fault (a NaN position on the initial state). [`Probe`] wraps a strategy and records, while
//! the press runs, the state and input of each class's first tick, a spread of states along
//! the whole press (the starting points of the hostile draws), and the instructions each tick
//! took. It is generic over the strategy's state (`PressStrategy::State`), so a strategy that
//! carries more than a [`PressState`](trowel_fpc::PressState) (the adaptive one and its
//! estimator) is captured whole.

use crate::count::{count_step, Counter};
use core::cell::Cell;
use trowel_fpc::{Case, Measurement, Output, PressParams, PressStrategy, Stage};

/// One kind of control tick, named by the stages before and after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// Not yet in contact: Approach -> Approach.
    Approach,
    /// The tick that detects contact (Approach -> Regulating or Playback); the feedback
    /// controller places the brick on the model and checks reachability (Eq. 7).
    Activation,
    /// Case 1 (Fig. 3a): F_hat over cruise + brake at A_r, the tanh law.
    Case1,
    /// Case 2 (Fig. 3b, Eq. 21): F_hat over braking at A_0, the tanh law.
    Case2,
    /// Following a planned profile (constant velocity, feedforward).
    Playback,
    /// The tick that lands on x_d and stops (-> Done).
    Landing,
    /// A NaN position: the screen latches the safe stop.
    Fault,
}

impl Class {
    /// Every class, in report order.
    pub const ALL: [Class; 7] = [
        Class::Approach,
        Class::Activation,
        Class::Case1,
        Class::Case2,
        Class::Playback,
        Class::Landing,
        Class::Fault,
    ];
    /// Number of classes.
    pub const COUNT: usize = Self::ALL.len();

    /// The name the report and the JSON use.
    pub fn name(self) -> &'static str {
        match self {
            Class::Approach => "approach",
            Class::Activation => "activation",
            Class::Case1 => "case1",
            Class::Case2 => "case2",
            Class::Playback => "playback",
            Class::Landing => "landing",
            Class::Fault => "fault",
        }
    }

    /// Position in [`Class::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The class of a tick that went from stage `before` to `after` (benches/src/lib.rs's
    /// mapping, plus playback), or `None` for any other transition.
    pub fn of(before: Stage, after: Stage) -> Option<Class> {
        use Stage::*;
        match (before, after) {
            (Approach, Approach) => Some(Class::Approach),
            (Approach, Regulating(_)) | (Approach, Playback) => Some(Class::Activation),
            (Regulating(Case::Case1), Regulating(Case::Case1)) => Some(Class::Case1),
            (Regulating(Case::Case2), Regulating(Case::Case2)) => Some(Class::Case2),
            (Playback, Playback) => Some(Class::Playback),
            (Regulating(_), Done) | (Playback, Done) => Some(Class::Landing),
            (_, SafeStop) if before != SafeStop => Some(Class::Fault),
            _ => None,
        }
    }
}

/// A tick as it was met: the strategy's state `St` before it and its input.
pub type Sample<St> = (St, Measurement<f32>);

/// How many states along a press [`Probe`] keeps for the hostile draws.
pub const POOL: usize = 64;

/// A strategy with a recorder around it: behaves exactly like the strategy it wraps (same
/// outputs, bit for bit) and records samples and instruction counts on the way.
pub struct Probe<'a, S: PressStrategy<f32>, C> {
    inner: &'a S,
    counter: &'a C,
    first: [Cell<Option<Sample<S::State>>>; Class::COUNT],
    pool: [Cell<Option<S::State>>; POOL],
    pool_len: Cell<usize>,
    /// Sampling stride − 1 (strides are powers of two, so no division is needed).
    stride_mask: Cell<u32>,
    last: Cell<Option<S::State>>,
    ticks: Cell<u32>,
    tick_max: Cell<u32>,
    tick_total: Cell<u32>,
}

impl<'a, S: PressStrategy<f32>, C: Counter> Probe<'a, S, C> {
    /// A probe around `inner` that counts with `counter`.
    pub fn new(inner: &'a S, counter: &'a C) -> Self {
        Self {
            inner,
            counter,
            first: [const { Cell::new(None) }; Class::COUNT],
            pool: [const { Cell::new(None) }; POOL],
            pool_len: Cell::new(0),
            stride_mask: Cell::new(0),
            last: Cell::new(None),
            ticks: Cell::new(0),
            tick_max: Cell::new(0),
            tick_total: Cell::new(0),
        }
    }

    /// The first tick of `class` met so far.
    pub fn first(&self, class: Class) -> Option<Sample<S::State>> {
        self.first.get(class.index()).and_then(Cell::get)
    }

    /// The states kept along the press: evenly spaced in ticks (the spacing doubles whenever
    /// the pool fills), so a press of any length is covered from approach to rest.
    pub fn pool(&self) -> impl Iterator<Item = S::State> + '_ {
        self.pool.iter().filter_map(Cell::get)
    }

    /// How many states [`Self::pool`] holds: they sit at indices `0..pool_len()`.
    pub fn pool_len(&self) -> usize {
        self.pool_len.get()
    }

    /// The `i`-th state of [`Self::pool`]; read in place, because a pool of the adaptive
    /// strategy's states (about 0.4 KB each) is too large to copy on a 128 KiB part.
    pub fn pool_state(&self, i: usize) -> Option<S::State> {
        self.pool.get(i).and_then(Cell::get)
    }

    /// The state after the last tick (Done at the end of a press that finished).
    pub fn last(&self) -> Option<S::State> {
        self.last.get()
    }

    /// Most instructions of one tick, and all ticks' instructions together.
    pub fn tick_counts(&self) -> (u32, u32) {
        (self.tick_max.get(), self.tick_total.get())
    }

    fn keep(&self, state: S::State) {
        let tick = self.ticks.get();
        if tick & self.stride_mask.get() != 0 {
            return;
        }
        if self.pool_len.get() == POOL {
            // Keep every other state and halve the sampling rate.
            for i in 0..POOL / 2 {
                let kept = self.pool.get(2 * i).and_then(Cell::get);
                if let Some(slot) = self.pool.get(i) {
                    slot.set(kept);
                }
            }
            for slot in self.pool.iter().skip(POOL / 2) {
                slot.set(None);
            }
            self.pool_len.set(POOL / 2);
            self.stride_mask
                .set(self.stride_mask.get().wrapping_mul(2) | 1);
            if tick & self.stride_mask.get() != 0 {
                return;
            }
        }
        if let Some(slot) = self.pool.get(self.pool_len.get()) {
            slot.set(Some(state));
            self.pool_len.set(self.pool_len.get() + 1);
        }
    }
}

impl<S: PressStrategy<f32>, C: Counter> PressStrategy<f32> for Probe<'_, S, C> {
    type State = S::State;

    fn initial_state(&self) -> S::State {
        self.inner.initial_state()
    }

    fn params(&self) -> &PressParams<f32> {
        self.inner.params()
    }

    fn step(&self, state: &mut S::State, m: &Measurement<f32>) -> Output<f32> {
        let before = *state;
        self.keep(before);
        let (out, n) = count_step(self.counter, self.inner, state, m);
        self.last.set(Some(*state));
        self.ticks.set(self.ticks.get().wrapping_add(1));
        self.tick_max.set(self.tick_max.get().max(n));
        self.tick_total.set(self.tick_total.get().saturating_add(n));
        if let Some(slot) =
            Class::of(before.as_ref().stage, out.stage).and_then(|c| self.first.get(c.index()))
        {
            if slot.get().is_none() {
                slot.set(Some((before, *m)));
            }
        }
        out
    }
}
