//! The measurement programme, run once per strategy: the press, its per-tick counts, the
//! per-class counts, the hostile-input worst case and the stack high-water marks.
//!
//! It is written against [`Board`] (a counter plus stack painting), so the firmware runs it
//! with SysTick under `-icount` and the host reference runs the very same code with
//! [`NoCounter`], where every count is zero but every press result is real.

use crate::classes::{Class, Probe, Sample};
use crate::count::{count_step, step_once, Counter, NoCounter};
use crate::hostile;
use crate::press::{press, PressRecord, StrategyVisitor};
use crate::report::{Kernels, Report, StackUse, StrategyReport};
use trowel_fpc::axis::PressSummary;
use trowel_fpc::{Measurement, PressStrategy};

/// Hostile inputs drawn per strategy (the 10⁴).
pub const HOSTILE_INPUTS: u32 = 10_000;
/// Seed of the hostile draws.
pub const HOSTILE_SEED: u64 = 0x7207_e1f0_2025_0011;

/// What a board offers the measurement: an instruction counter and a stack gauge.
pub trait Board: Counter {
    /// Runs `f` and returns its result, the bytes of stack it used below the caller's stack
    /// pointer, and the bytes that were painted for the measurement.
    fn stack_of<R>(&self, f: impl FnOnce() -> R) -> (R, u32, u32);
}

impl Board for NoCounter {
    fn stack_of<R>(&self, f: impl FnOnce() -> R) -> (R, u32, u32) {
        (f(), 0, 0)
    }
}

/// Random f32 bit patterns on which the FPU's square root is compared with libm's, after the
/// [`SQUARE_ROOT_EDGES`]; three draws in four have their sign bit cleared, so most exercise a
/// root rather than NaN against NaN.
pub const SQUARE_ROOT_DRAWS: u32 = 4096;

/// The inputs random bits almost never hit: both zeros (√−0 is −0), both infinities, the
/// subnormal and normal extremes, exact squares, and a quiet and a signalling NaN.
const SQUARE_ROOT_EDGES: [u32; 14] = [
    0x0000_0000, // +0
    0x8000_0000, // −0
    0x7f80_0000, // +inf
    0xff80_0000, // −inf
    0x0000_0001, // smallest subnormal
    0x007f_ffff, // largest subnormal
    0x0080_0000, // f32::MIN_POSITIVE
    0x7f7f_ffff, // f32::MAX
    0x3f80_0000, // 1
    0x4080_0000, // 4
    0x3f7f_ffff, // just below 1
    0xbf80_0000, // −1
    0x7fc0_0000, // quiet NaN
    0x7fa0_0000, // signalling NaN
];

/// Inputs on which the square roots are compared: the edges, then the draws.
pub const SQUARE_ROOT_INPUTS: u32 = SQUARE_ROOT_EDGES.len() as u32 + SQUARE_ROOT_DRAWS;

/// Counts each kernel once on an opaque argument, and compares `Real::square_root` with
/// libm's `sqrtf` bit for bit on the [`SQUARE_ROOT_EDGES`] and [`SQUARE_ROOT_DRAWS`] draws.
pub fn kernels<C: Counter>(counter: &C) -> Kernels {
    use core::hint::black_box;
    use num_traits::Float;
    use trowel_fpc::Real;
    let (x, y) = (black_box(0.3f32), black_box(3.2e-5f32));
    Kernels {
        tanh: counter.count(&mut || {
            black_box(Float::tanh(black_box(x)));
        }),
        sqrt: counter.count(&mut || {
            black_box(Float::sqrt(black_box(y)));
        }),
        square_root: counter.count(&mut || {
            black_box(Real::square_root(black_box(y)));
        }),
        max: counter.count(&mut || {
            black_box(Float::max(black_box(x), black_box(y)));
        }),
        div: counter.count(&mut || {
            black_box(black_box(x) / black_box(y));
        }),
        square_root_differs: square_root_differs(),
    }
}

/// How many of the [`SQUARE_ROOT_EDGES`] and [`SQUARE_ROOT_DRAWS`] random bit patterns
/// `Real::square_root` roots otherwise than libm's `sqrtf`, the host's reference (NaN for NaN
/// counts as agreeing: payloads may differ, and a NaN reading is a fault before any root).
fn square_root_differs() -> u32 {
    use core::hint::black_box;
    use num_traits::Float;
    use trowel_fpc::Real;
    let mut rng = hostile::SplitMix64::new(HOSTILE_SEED ^ 0x5a);
    let draws = (0..SQUARE_ROOT_DRAWS).map(|i| {
        let bits = rng.next_u64() as u32;
        if i % 4 == 0 {
            bits
        } else {
            bits & 0x7fff_ffff
        }
    });
    let mut differs = 0;
    for bits in SQUARE_ROOT_EDGES.into_iter().chain(draws) {
        let x = black_box(f32::from_bits(bits));
        let (fpu, libm) = (Real::square_root(x), Float::sqrt(x));
        if !(fpu.to_bits() == libm.to_bits() || (fpu.is_nan() && libm.is_nan())) {
            differs += 1;
        }
    }
    differs
}

/// Whether two press summaries agree bit for bit in what the report keeps.
fn same(a: &PressSummary<f32>, b: &PressSummary<f32>) -> bool {
    a.f_max.to_bits() == b.f_max.to_bits()
        && a.position_error.to_bits() == b.position_error.to_bits()
        && a.ticks == b.ticks
        && a.stage == b.stage
}

/// Room for the states the hostile draws start from besides the probe's pool: one per class,
/// the final state and a safe stop.
const EXTRA_STATES: usize = Class::COUNT + 2;

/// A [`StrategyVisitor`] that measures every strategy it is shown into a [`Report`].
pub struct Measure<'a, B> {
    board: &'a B,
    hostile_inputs: u32,
    next: usize,
    /// What has been measured so far.
    pub report: Report,
}

impl<'a, B: Board> Measure<'a, B> {
    /// Measures on `board`, drawing `hostile_inputs` hostile inputs per strategy.
    pub fn new(board: &'a B, hostile_inputs: u32) -> Self {
        Self {
            board,
            hostile_inputs,
            next: 0,
            report: Report::default(),
        }
    }
}

impl<B: Board> StrategyVisitor for Measure<'_, B> {
    fn visit<S: PressStrategy<f32>>(&mut self, name: &'static str, strategy: &S) {
        let board = self.board;
        // The press itself, uninstrumented: its result and its stack.
        let (summary, press_stack, painted) = board.stack_of(|| press(strategy));
        // The same press through the probe: per-tick counts and the states along the way.
        let probe = Probe::new(strategy, board);
        let probed = press(&probe);
        let mut record = PressRecord::new(name, &summary);
        (record.tick_max, record.tick_total) = probe.tick_counts();
        let mut r = StrategyReport::new(record);
        r.probe_agrees = same(&summary, &probed);

        // The fault class as benches/src/lib.rs makes it: a NaN position on the initial state.
        let fault: Sample<S::State> = (
            strategy.initial_state(),
            Measurement {
                x: f32::NAN,
                f_c: 1.0,
                dt: strategy.params().config().dt,
            },
        );
        // The hostile draws start from the probe's pool (read in place) followed by these, in
        // this order: the class states, the final state, a safe stop.
        let mut extra = [strategy.initial_state(); EXTRA_STATES];
        let mut len = 0;
        let mut push = |s: S::State| {
            if let Some(slot) = extra.get_mut(len) {
                *slot = s;
                len += 1;
            }
        };
        for (class, slot) in Class::ALL.iter().zip(r.classes.iter_mut()) {
            let sample = match class {
                Class::Fault => Some(fault),
                _ => probe.first(*class),
            };
            if let Some((mut state, m)) = sample {
                push(state);
                *slot = Some(count_step(board, strategy, &mut state, &m).1);
            }
        }
        if let Some(last) = probe.last() {
            push(last);
        }
        let (mut stopping, m) = fault;
        step_once(strategy, &mut stopping, &m);
        push(stopping);

        let pooled = probe.pool_len();
        let n_states = u32::try_from(pooled + len).unwrap_or(0);
        let state = |i: u32| {
            let i = i as usize;
            match i.checked_sub(pooled) {
                None => probe.pool_state(i),
                Some(k) => extra.get(k).copied(),
            }
        };
        let (hostile, hostile_stack, _) = board.stack_of(|| {
            hostile::worst(
                strategy,
                n_states,
                state,
                self.hostile_inputs,
                HOSTILE_SEED,
                board,
            )
        });
        r.hostile = hostile;
        r.stack = StackUse {
            press: press_stack,
            hostile: hostile_stack,
            painted,
        };
        if let Some(slot) = self.report.strategies.get_mut(self.next) {
            *slot = Some(r);
        }
        self.next += 1;
    }
}
