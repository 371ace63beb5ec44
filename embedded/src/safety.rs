//! The safety cases on the target: a fault on the first tick, a one-tick encoder glitch, the
//! four faulty load cells, seeded hostile sequences, and seeded random presses on quiet and
//! saturating cells, for every strategy in f32.
//!
//! Each case is checked here, on the board, against the guarantees of `crates/fpc` (the
//! reference moves by at most v_max δt + ½ A_m δt² a tick; a first-tick stop holds still; with
//! no position read the reference stays at x_0; each faulty cell ends in its fault), and every
//! command of every tick is folded into a digest, so the host reference can hold the firmware
//! to the same commands bit for bit without the firmware printing them.

use crate::hostile::{measurement, SplitMix64};
use crate::press::{params, saturating_params, strategies, StrategyVisitor, MAX_STRATEGIES};
use trowel_fpc::ParamError;
use trowel_fpc::{Fault, Measurement, Output, PressConfig, PressStrategy, Stage};

/// Hostile sequences drawn per strategy.
pub const SEQUENCES: u32 = 1_000;
/// Longest hostile sequence, ticks.
pub const SEQUENCE_TICKS: u32 = 16;
/// Seed of the hostile sequences.
pub const SEED: u64 = 0x5afe_57a9_2026_1217;

/// The cases whose last output the report names, in order.
pub const CASES: [&str; 7] = [
    "first_tick_bad_dt",
    "first_tick_nan_x",
    "glitch",
    "stuck_at_0",
    "saturates_at_4_n",
    "offset_minus_5_n",
    "dies_after_contact",
];

/// What one strategy's safety cases gave.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SafetyRecord {
    /// FNV-1a over every tick's x_ref, v_ref, fault and stage, in case order.
    pub digest: u64,
    /// Guarantees found broken (0 when all hold).
    pub broken: u32,
    /// Ticks stepped.
    pub ticks: u32,
    /// The fault each case ended in, [`CASES`] order.
    pub faults: [Option<Fault>; 7],
}

/// The fault's number (the C ABI's `TrowelFault`, 0 for none).
pub fn fault_code(f: Option<Fault>) -> u32 {
    f.map_or(0, |f| f.code().into())
}

/// Steps a strategy from its initial state, checks every tick and folds it into the record.
struct Runner<'a, S: PressStrategy<f32>> {
    s: &'a S,
    cfg: PressConfig<f32>,
    state: S::State,
    seen_x: bool,
    rec: &'a mut SafetyRecord,
}

impl<'a, S: PressStrategy<f32>> Runner<'a, S> {
    fn new(s: &'a S, rec: &'a mut SafetyRecord) -> Self {
        Self {
            s,
            cfg: *s.params().config(),
            state: s.initial_state(),
            seen_x: false,
            rec,
        }
    }

    fn fold(&mut self, word: u32) {
        for byte in word.to_le_bytes() {
            self.rec.digest ^= u64::from(byte);
            self.rec.digest = self.rec.digest.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// One tick, checked: the reference moves one tick's motion at most from the last one
    /// (from the reading, or x_0, on the first tick); a first-tick stop holds still; with no
    /// position ever read the reference is x_0.
    fn step(&mut self, x: f32, f_c: f32, dt: f32) -> Output<f32> {
        let cfg = self.cfg;
        let before = *self.state.as_ref();
        let m = Measurement { x, f_c, dt };
        let out = self.s.step(&mut self.state, &m);
        self.rec.ticks = self.rec.ticks.wrapping_add(1);
        self.seen_x |= x.is_finite();
        let c = out.command;
        let dt_ok = dt > 0.0 && dt <= cfg.dt * 10.0;
        let dt_eff = if dt_ok { dt } else { cfg.dt };
        let ok = if before.x_ref.is_finite() {
            let step = cfg.v_max * dt_eff + 0.5 * cfg.a_m * dt_eff * dt_eff;
            let slack = f32::EPSILON * 8.0 * before.x_ref.abs().max(1e-3);
            (c.x_ref - before.x_ref).abs() <= step + slack
        } else if out.stage == Stage::SafeStop {
            c.v_ref == 0.0
                && (c.x_ref == cfg.x_start || (x.is_finite() && c.x_ref == x.min(cfg.x_d)))
        } else {
            let step = cfg.v_max * dt_eff + 0.5 * cfg.a_m * dt_eff * dt_eff;
            (c.x_ref - x.min(cfg.x_d)).abs() <= step + f32::EPSILON * 8.0 * x.abs().max(1e-3)
        };
        let held = self.seen_x || c.x_ref == cfg.x_start;
        if !(ok && held && c.x_ref.is_finite()) {
            self.rec.broken = self.rec.broken.wrapping_add(1);
        }
        self.fold(c.x_ref.to_bits());
        self.fold(c.v_ref.to_bits());
        self.fold(fault_code(out.fault));
        self.fold(out.stage.code().into());
        out
    }

    fn expect(&mut self, ok: bool) {
        if !ok {
            self.rec.broken = self.rec.broken.wrapping_add(1);
        }
    }
}

/// Where the paper's nominal press starts and first touches the mortar, m.
const X_CONTACT: f32 = -(2.3e-3 - 0.5e-3);

/// What a faulty cell reads of the true force `f`: stuck at 0, saturating at 4 N, a −5 N
/// offset, dead after 0.3 mm on 3.4 N/mm mortar.
fn faulty(row: usize, f: f32) -> f32 {
    match row {
        0 => 0.0,
        1 => f.min(4.0),
        2 => f - 5.0,
        _ => {
            if f < 3.4e3 * 0.3e-3 {
                f
            } else {
                0.0
            }
        }
    }
}

/// A press 0.4 mm above contact on 3.4 N/mm mortar, tracked perfectly, read through cell
/// `row`; returns the fault it ended in.
fn faulty_press<S: PressStrategy<f32>>(s: &S, rec: &mut SafetyRecord, row: usize) -> Option<Fault> {
    let mut r = Runner::new(s, rec);
    let mut x = X_CONTACT - 0.4e-3;
    let dt = r.cfg.dt;
    for _ in 0..40_000 {
        let f = if x > X_CONTACT {
            3.4e3 * (x - X_CONTACT)
        } else {
            0.0
        };
        let out = r.step(x, faulty(row, f), dt);
        x = out.command.x_ref;
        if matches!(out.stage, Stage::Done | Stage::SafeStop) && out.command.v_ref == 0.0 {
            r.expect(out.stage == Stage::SafeStop && x <= 0.0);
            return out.fault;
        }
    }
    r.expect(false);
    None
}

/// Random presses per strategy and property: quiet cells, and cells saturating at 4 N.
pub const RANDOM_PRESSES: u32 = 20;

/// A press from 0.2 mm above contact with a random mortar thickness: `quiet` reads a cell that
/// never passes the activation force (within the zero tolerance at rest), which must end in
/// `NoContact`; otherwise the cell saturates at 4 N on a random stiffness, which must end in
/// `SensorSaturated`.
fn random_press<S: PressStrategy<f32>>(
    s: &S,
    rec: &mut SafetyRecord,
    rng: &mut SplitMix64,
    quiet: bool,
) {
    let stiffness = rng.uniform(1.0, 2.0);
    let x_contact = -(rng.uniform(2.0e-3, 3.0e-3) - 0.5e-3);
    let mut r = Runner::new(s, rec);
    let dt = r.cfg.dt;
    let mut x = x_contact - 0.2e-3;
    for k in 0..40_000u32 {
        let f = if x > x_contact {
            3.555e3 * stiffness * (x - x_contact)
        } else {
            0.0
        };
        let reading = if quiet {
            rng.uniform(-0.28, if k < 60 { 0.28 } else { 0.45 })
        } else {
            f.min(4.0)
        };
        let out = r.step(x, reading, dt);
        x = out.command.x_ref;
        if matches!(out.stage, Stage::Done | Stage::SafeStop) && out.command.v_ref == 0.0 {
            let want = if quiet {
                matches!(out.fault, Some(Fault::NoContact { .. }))
            } else {
                matches!(out.fault, Some(Fault::SensorSaturated { .. }))
            };
            r.expect(out.stage == Stage::SafeStop && want);
            return;
        }
    }
    r.expect(false);
}

/// Runs the cases on each strategy it is shown, into `records` in visit order: on the paper's
/// settings every case but the saturating cell, on a 4 N `sensor_range` that one.
struct Cases<'a> {
    records: &'a mut [SafetyRecord],
    next: usize,
    saturating: bool,
}

impl StrategyVisitor for Cases<'_> {
    fn visit<S: PressStrategy<f32>>(&mut self, _name: &'static str, s: &S) {
        let Some(rec) = self.records.get_mut(self.next) else {
            return;
        };
        self.next += 1;
        if self.saturating {
            rec.faults[4] = faulty_press(s, rec, 1);
            let mut rng = SplitMix64::new(SEED ^ 0x5a7);
            for _ in 0..RANDOM_PRESSES {
                random_press(s, rec, &mut rng, false);
            }
            return;
        }
        let dt = s.params().config().dt;
        let x_start = s.params().config().x_start;
        // A zero period on the first tick, and no position on it.
        let out = Runner::new(s, rec).step(-2e-3, 0.0, 0.0);
        rec.faults[0] = out.fault;
        let mut r = Runner::new(s, rec);
        let mut out = r.step(f32::NAN, 0.0, dt);
        for _ in 0..5 {
            out = r.step(-1e-3, 0.0, dt);
        }
        r.expect(out.command.x_ref == x_start && out.command.v_ref == 0.0);
        rec.faults[1] = out.fault;
        // 100 good ticks, then +1 mm and −1 mm readings.
        let mut r = Runner::new(s, rec);
        let mut x = x_start;
        for _ in 0..100 {
            x = r.step(x, 0.0, dt).command.x_ref;
        }
        r.step(x + 1e-3, 0.0, dt);
        let out = r.step(x - 1e-3, 0.0, dt);
        rec.faults[2] = out.fault;
        for (slot, row) in [(3, 0), (5, 2), (6, 3)] {
            let fault = faulty_press(s, rec, row);
            if let Some(f) = rec.faults.get_mut(slot) {
                *f = fault;
            }
        }
        // Hostile sequences from the initial state, and quiet cells.
        let mut rng = SplitMix64::new(SEED);
        for _ in 0..RANDOM_PRESSES {
            random_press(s, rec, &mut rng, true);
        }
        for _ in 0..SEQUENCES {
            let mut r = Runner::new(s, rec);
            let n = 1 + rng.below(SEQUENCE_TICKS);
            for _ in 0..n {
                let m = measurement(&mut rng);
                r.step(m.x, m.f_c, m.dt);
            }
        }
    }
}

/// The fault each case must end in ([`CASES`] order).
pub const EXPECTED: [u32; 7] = [3, 1, 5, 6, 7, 8, 9];

/// Runs every safety case on every strategy of the firmware into `records` (visit order).
pub fn run(records: &mut [SafetyRecord; MAX_STRATEGIES]) -> Result<(), ParamError> {
    for (params, saturating) in [(params()?, false), (saturating_params()?, true)] {
        let mut cases = Cases {
            records,
            next: 0,
            saturating,
        };
        strategies(params, &mut cases)?;
    }
    Ok(())
}
