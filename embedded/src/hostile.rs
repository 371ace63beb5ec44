//! Hostile inputs on the target, drawn as `crates/fpc/tests/hostile.rs` draws them.
//!
//! The property tests' distribution, in f32: positions and forces are a mixture of weight
//! 4 uniform in ±5 mm, 2 uniform in ±50, and 1 each of NaN, +inf, −inf, 0, +huge, −huge and an
//! arbitrary bit pattern; δt is 6 × 1 ms, 2 × uniform in [1 µs, 10 ms), and 1 each of 0, −1 ms,
//! NaN and 1 s. "Huge" is ±1e30 (the tests' 1e300 does not exist in f32; it would be one more
//! infinity). Proptest is std-only, so a seeded SplitMix64 draws them here, and every draw
//! starts from a state met along a real press, so every stage is exercised.

use crate::classes::Class;
use crate::count::{count_step_in_place, Counter};
use trowel_fpc::{Measurement, PressStrategy, Stage};

/// SplitMix64 (Steele, Lea, Flood 2014): 64 bits of state, full period, no division.
#[derive(Debug, Clone, Copy)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator started at `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n by multiply-and-shift (Lemire), so no division and no panic path.
    pub fn below(&mut self, n: u32) -> u32 {
        (((self.next_u64() >> 32) * u64::from(n)) >> 32) as u32
    }

    /// Uniform in [lo, hi) from 24 random bits.
    pub fn uniform(&mut self, lo: f32, hi: f32) -> f32 {
        let unit = (self.next_u64() >> 40) as f32 * (1.0 / 16_777_216.0);
        lo + (hi - lo) * unit
    }
}

/// A hostile position or force (the tests' `hostile_f64`, in f32).
pub fn hostile_value(rng: &mut SplitMix64) -> f32 {
    match rng.below(13) {
        0..=3 => rng.uniform(-5e-3, 5e-3),
        4 | 5 => rng.uniform(-50.0, 50.0),
        6 => f32::NAN,
        7 => f32::INFINITY,
        8 => f32::NEG_INFINITY,
        9 => 0.0,
        10 => 1e30,
        11 => -1e30,
        _ => f32::from_bits(rng.next_u64() as u32),
    }
}

/// A hostile tick period (the tests' `hostile_dt`, in f32).
pub fn hostile_dt(rng: &mut SplitMix64) -> f32 {
    match rng.below(12) {
        0..=5 => 1e-3,
        6 | 7 => rng.uniform(1e-6, 1e-2),
        8 => 0.0,
        9 => -1e-3,
        10 => f32::NAN,
        _ => 1.0,
    }
}

/// One hostile measurement.
pub fn measurement(rng: &mut SplitMix64) -> Measurement<f32> {
    Measurement {
        x: hostile_value(rng),
        f_c: hostile_value(rng),
        dt: hostile_dt(rng),
    }
}

/// The costliest hostile input found, and how the draws spread over the classes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Worst {
    /// Inputs drawn.
    pub inputs: u32,
    /// Seed of the generator.
    pub seed: u64,
    /// Most instructions one `step` took.
    pub instructions: u32,
    /// Stage before the costliest tick.
    pub before: Stage,
    /// Stage after it.
    pub after: Stage,
    /// The costliest input.
    pub input: Measurement<f32>,
    /// How many draws fell in each class ([`Class::ALL`] order); the rest went nowhere named
    /// (e.g. a safe stop continuing, or a done press holding).
    pub per_class: [u32; Class::COUNT],
    /// Most instructions per class.
    pub max_per_class: [u32; Class::COUNT],
}

/// Draws `inputs` hostile measurements, each applied to a state picked from the `n_states`
/// that `state(i)` returns for `i` in `0..n_states` (a copy: every draw starts from a state met
/// in a real press), counts each `step` and keeps the worst. Returns `None` when there are no
/// states. The states are read through a function rather than a slice so that a pool of large
/// states (the adaptive strategy's) is not copied into a second array first.
pub fn worst<S: PressStrategy<f32>, C: Counter>(
    strategy: &S,
    n_states: u32,
    state: impl Fn(u32) -> Option<S::State>,
    inputs: u32,
    seed: u64,
    counter: &C,
) -> Option<Worst> {
    if n_states == 0 {
        return None;
    }
    let mut rng = SplitMix64::new(seed);
    let mut worst: Option<Worst> = None;
    let mut per_class = [0u32; Class::COUNT];
    let mut max_per_class = [0u32; Class::COUNT];
    for _ in 0..inputs {
        let mut state = state(rng.below(n_states))?;
        let before = state.as_ref().stage;
        let m = measurement(&mut rng);
        let (after, n) = count_step_in_place(counter, strategy, &mut state, &m);
        if let Some(class) = Class::of(before, after) {
            if let (Some(k), Some(mx)) = (
                per_class.get_mut(class.index()),
                max_per_class.get_mut(class.index()),
            ) {
                *k += 1;
                *mx = (*mx).max(n);
            }
        }
        if worst.is_none_or(|w| n > w.instructions) {
            worst = Some(Worst {
                inputs,
                seed,
                instructions: n,
                before,
                after,
                input: m,
                per_class,
                max_per_class,
            });
        }
    }
    worst.map(|w| Worst {
        per_class,
        max_per_class,
        ..w
    })
}
