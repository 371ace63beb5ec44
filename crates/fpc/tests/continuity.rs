//! The command never jumps: for every strategy in f32 and f64, over first ticks, whole presses
//! and every injected fault (position glitches and drift, NaN, spikes, dropouts, bad and
//! backward clocks), the reference moves by at most v_max δt + ½ A_m δt² a tick; a safe stop
//! never speeds up and passes its entry by at most the braking distance; with no finite
//! position ever read the reference stays at x_0; and a position further than the tracking
//! tolerance from the last reference is always reported.
//! Cases: `PROPTEST_CASES` (256 by default; `scripts/test.sh` runs 10⁵).

mod common;

use common::{effective_dt, one_tick, press, with_strategy, Inject, Mortar, Tick, Visit};
use proptest::prelude::*;
use trowel_fpc::{Fault, Measurement, PressConfig, PressStrategy, Real, Stage};

/// Checks the continuity promises tick by tick; `seen_x` says whether a finite position has
/// been read before this tick.
struct Continuity {
    entry: Option<(f64, f64)>,
    seen_x: bool,
    error: Option<String>,
}

impl Continuity {
    fn new() -> Self {
        Self {
            entry: None,
            seen_x: false,
            error: None,
        }
    }

    fn fail(&mut self, why: String) -> bool {
        self.error.get_or_insert(why);
        false
    }

    /// One tick's checks; false (with the reason kept) on the first broken promise.
    fn tick<T: Real>(&mut self, cfg: &PressConfig<T>, t: &Tick<T>) -> bool {
        let c = t.out.command;
        let (x_ref, v_ref) = (c.x_ref.to_f64_lossless(), c.v_ref.to_f64_lossless());
        let dt = effective_dt(cfg, t.m.dt);
        let x_d = cfg.x_d.to_f64_lossless();
        let x = t.m.x.to_f64_lossless();
        let prev = t.x_ref_prev.to_f64_lossless();
        self.seen_x |= x.is_finite();
        if !x_ref.is_finite() {
            return self.fail(format!("tick {}: non-finite x_ref", t.k));
        }
        // The point the reference may move from: the last reference, or on the first tick the
        // reading (x_d at most, the overshoot guard) or, with no reading, x_0.
        let from = if prev.is_finite() {
            prev
        } else if x.is_finite() && t.m.dt.to_f64_lossless() > 0.0 {
            x.min(x_d)
        } else {
            cfg.x_start.to_f64_lossless()
        };
        let step = one_tick(cfg, dt, from);
        let stop_on_first = !prev.is_finite() && t.out.stage == Stage::SafeStop;
        if stop_on_first {
            // A fault before any command holds still: this tick's reading when only its period
            // or force was bad, else x_0.
            let about_x = matches!(
                t.out.fault,
                Some(Fault::NonFinite(trowel_fpc::Signal::Position) | Fault::TrackingError { .. })
            );
            let held = if x.is_finite() && !about_x {
                x.min(x_d)
            } else {
                cfg.x_start.to_f64_lossless()
            };
            if x_ref != held || v_ref != 0.0 {
                return self.fail(format!(
                    "tick {}: first-tick stop commands x_ref {x_ref}, v_ref {v_ref}, not a hold at {held}",
                    t.k
                ));
            }
        } else if (x_ref - from).abs() > step {
            return self.fail(format!(
                "tick {}: x_ref jumps {:.3e} m (from {from} to {x_ref}; at most {step:.3e}) on {:?}",
                t.k,
                x_ref - from,
                t.m
            ));
        }
        if !self.seen_x && x_ref != cfg.x_start.to_f64_lossless() {
            return self.fail(format!("tick {}: no position read, yet x_ref {x_ref}", t.k));
        }
        if t.out.stage == Stage::SafeStop {
            let v_prev = t.v_prev.to_f64_lossless();
            match self.entry {
                None => self.entry = Some((x_ref, v_prev)),
                Some((entry, v_entry)) => {
                    if v_ref > v_prev {
                        return self.fail(format!("tick {}: safe stop speeds up", t.k));
                    }
                    let ulp = T::epsilon().to_f64_lossless() * 4.0 * x_ref.abs().max(1e-3);
                    let moved = x_ref - prev;
                    if moved < -ulp || (moved - v_ref * dt).abs() > ulp && x_ref < x_d {
                        return self.fail(format!(
                            "tick {}: the stop reference moved {moved:e}, not v_ref δt",
                            t.k
                        ));
                    }
                    let a_m = cfg.a_m.to_f64_lossless();
                    if x_ref - entry > v_entry * v_entry / (2.0 * a_m) + ulp {
                        return self.fail(format!(
                            "tick {}: the stop passes its entry by {:e} m, beyond the braking distance",
                            t.k,
                            x_ref - entry
                        ));
                    }
                }
            }
        }
        true
    }
}

/// Whether tick `t` read a position the tracking guard must report: the press was pressing,
/// the period and force were fine, and the reading lay clearly beyond the tolerance (the
/// margin keeps f32 rounding at the boundary out).
fn beyond_tolerance<T: Real>(cfg: &PressConfig<T>, t: &Tick<T>) -> bool {
    let dt = t.m.dt.to_f64_lossless();
    let nominal = cfg.dt.to_f64_lossless();
    let pressing = matches!(
        t.stage_prev,
        Stage::Approach | Stage::Playback | Stage::Regulating(_)
    );
    let prev = t.x_ref_prev.to_f64_lossless();
    let x = t.m.x.to_f64_lossless();
    let limit = cfg.tracking_tolerance.to_f64_lossless()
        + t.v_prev.to_f64_lossless() * (dt - nominal).abs();
    pressing
        && prev.is_finite()
        && x.is_finite()
        && t.m.f_c.is_finite()
        && dt > 0.0
        && dt <= 10.0 * nominal * 0.999
        && (x - prev).abs() > limit * 1.001 + 1e-9
}

struct WholePress<'a> {
    start: f64,
    mortar: Mortar,
    inject: &'a [Inject],
}

impl<T: Real> Visit<T> for WholePress<'_> {
    type Out = Result<(), String>;
    fn visit<S: PressStrategy<T>>(&mut self, s: &S) -> Self::Out {
        let cfg = *s.params().config();
        let mut check = Continuity::new();
        let mut result = Ok(());
        press(
            s,
            self.start,
            self.mortar,
            self.inject,
            6000,
            |_| 0.0,
            |_, f| f,
            |t: &Tick<T>| {
                if !check.tick(&cfg, t) {
                    return false;
                }
                if beyond_tolerance(&cfg, t) {
                    let reported = t.out.stage == Stage::SafeStop
                        && match t.fault_prev {
                            None => matches!(t.out.fault, Some(Fault::TrackingError { .. })),
                            Some(_) => t.out.fault.is_some(),
                        };
                    if !reported {
                        result = Err(format!(
                            "tick {}: reading {:?} beyond the tolerance of x_ref {:?} went unreported",
                            t.k, t.m.x, t.x_ref_prev
                        ));
                        return false;
                    }
                }
                let c = t.out.command;
                !(matches!(t.out.stage, Stage::Done | Stage::SafeStop) && c.v_ref == T::zero())
            },
        );
        if let Some(e) = check.error {
            return Err(e);
        }
        result
    }
}

struct FirstTicks<'a>(&'a [(f64, f64, f64)]);

impl<T: Real> Visit<T> for FirstTicks<'_> {
    type Out = Result<(), String>;
    fn visit<S: PressStrategy<T>>(&mut self, s: &S) -> Self::Out {
        let cfg = *s.params().config();
        let mut state = s.initial_state();
        let mut check = Continuity::new();
        for (k, &(x, f_c, dt)) in self.0.iter().enumerate() {
            let m = Measurement {
                x: T::lit(x),
                f_c: T::lit(f_c),
                dt: T::lit(dt),
            };
            let before = *state.as_ref();
            let out = s.step(&mut state, &m);
            let t = Tick::new(k, m, out, &before);
            if !check.tick(&cfg, &t) {
                break;
            }
        }
        check.error.map_or(Ok(()), Err)
    }
}

fn run<V: Visit<f32, Out = Result<(), String>> + Visit<f64, Out = Result<(), String>>>(
    which: usize,
    single: bool,
    v: &mut V,
) -> Result<(), TestCaseError> {
    let r = if single {
        with_strategy(which, PressConfig::<f32>::paper(), v)
    } else {
        with_strategy(which, PressConfig::<f64>::paper(), v)
    };
    r.map_err(|e| {
        TestCaseError::fail(format!(
            "{} ({}): {e}",
            common::NAMES[which],
            if single { "f32" } else { "f64" }
        ))
    })
}

fn hostile() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -2.5e-3..0.5e-3f64,
        2 => -50.0..50.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => any::<f64>(),
    ]
}

fn hostile_dt() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => Just(1e-3),
        2 => 1e-6..1.2e-2f64,
        1 => Just(0.0),
        1 => Just(-1e-3),
        1 => Just(f64::NAN),
    ]
}

fn inject() -> impl Strategy<Value = Inject> {
    let at = 0usize..2500;
    prop_oneof![
        3 => (at.clone(), 1usize..5, prop_oneof![-2e-3..2e-3f64, -0.06e-3..0.06e-3f64])
            .prop_map(|(at, len, offset)| Inject::Glitch { at, len, offset }),
        1 => (at.clone(), -2e-6..2e-6f64).prop_map(|(at, rate)| Inject::Drift { at, rate }),
        1 => at.clone().prop_map(|at| Inject::NanX { at }),
        1 => at.clone().prop_map(|at| Inject::NanF { at }),
        1 => (at.clone(), -50.0..50.0f64).prop_map(|(at, force)| Inject::Spike { at, force }),
        1 => (at.clone(), 1usize..40).prop_map(|(at, len)| Inject::Dropout { at, len }),
        1 => (at, prop_oneof![Just(0.0), Just(-1e-3), Just(f64::NAN), Just(5e-3), Just(0.5)])
            .prop_map(|(at, dt)| Inject::BadDt { at, dt }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::default())]

    /// The first ticks of a press, hostile from the start.
    #[test]
    fn first_ticks_never_jump(
        which in 0usize..4, single in any::<bool>(),
        seq in prop::collection::vec((hostile(), hostile(), hostile_dt()), 1..12),
    ) {
        run(which, single, &mut FirstTicks(&seq))?;
    }

    /// Whole presses on random mortar and thickness with up to four injected faults.
    #[test]
    fn whole_presses_with_faults_never_jump(
        which in 0usize..4, single in any::<bool>(),
        thickness in 2.0e-3..3.0e-3f64, sa in 0.7..1.3f64, sb in 0.7..1.3f64,
        above in 0.05e-3..0.3e-3f64,
        inject in prop::collection::vec(inject(), 0..4),
    ) {
        let mortar = Mortar::new(thickness, (sa, sb));
        let mut v = WholePress { start: mortar.x_contact - above, mortar, inject: &inject };
        run(which, single, &mut v)?;
    }
}

/// A press whose arm falls short of x̃ by a share `jitter` of each tick's step, as a servo
/// following a moving reference does, run with the tracking guard on and off: identical
/// commands, so the guard costs a healthy press nothing. (A reading that leads the reference
/// while the press runs at v_max is the one case the two differ: the reference then moves
/// v_max δt + ½ A_m δt², not the reading's lead on top.)
struct Jitter {
    jitter: Vec<f64>,
    mortar: Mortar,
}

impl<T: Real> Visit<T> for Jitter {
    type Out = Vec<trowel_fpc::Output<T>>;
    fn visit<S: PressStrategy<T>>(&mut self, s: &S) -> Self::Out {
        let mut outs = Vec::new();
        let n = self.jitter.len();
        press(
            s,
            self.mortar.x_contact - 0.2e-3,
            self.mortar,
            &[],
            40_000,
            |k| self.jitter[k % n],
            |_, f| f,
            |t: &Tick<T>| {
                outs.push(t.out);
                !(matches!(t.out.stage, Stage::Done | Stage::SafeStop)
                    && t.out.command.v_ref == T::zero())
            },
        );
        outs
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The arm's own tracking error (a few µm a tick) neither trips the guard nor changes the
    /// press: the same commands as Eq. 22 as printed.
    #[test]
    fn tracking_inside_the_tolerance_changes_nothing(
        which in 0usize..4,
        thickness in 2.2e-3..3.0e-3f64, sa in 0.7..1.3f64, sb in 0.7..1.3f64,
        jitter in prop::collection::vec(0.0..0.5f64, 1..50),
    ) {
        let mut v = Jitter { jitter, mortar: Mortar::new(thickness, (sa, sb)) };
        let on = with_strategy(which, PressConfig::<f64>::paper(), &mut v);
        let off = with_strategy(which, PressConfig { tracking_guard: false, ..PressConfig::paper() }, &mut v);
        prop_assert!(on.iter().all(|o| o.fault.is_none()), "{}: a fault on a healthy press", common::NAMES[which]);
        prop_assert_eq!(on.len(), off.len());
        prop_assert!(on == off, "{}: the guard changed a healthy press", common::NAMES[which]);
        prop_assert_eq!(on.last().map(|o| o.stage), Some(Stage::Done));
    }
}

/// The first-tick and glitch tables of the safety issues, exactly: a zero period holds the
/// reading, no position holds x_0, at rest; a +1 mm then −1 mm reading after 100 good ticks is
/// a tracking error and the reference brakes from where it was.
struct Tables;

impl<T: Real> Visit<T> for Tables {
    type Out = Result<(), String>;
    fn visit<S: PressStrategy<T>>(&mut self, s: &S) -> Self::Out {
        let cfg = *s.params().config();
        let m = |x: f64, dt: f64| Measurement {
            x: T::lit(x),
            f_c: T::zero(),
            dt: T::lit(dt),
        };
        let mut st = s.initial_state();
        let o = s.step(&mut st, &m(-2e-3, 0.0));
        if !(o.command.x_ref == T::lit(-2e-3)
            && o.command.v_ref == T::zero()
            && matches!(o.fault, Some(Fault::BadDt(_))))
        {
            return Err(format!("dt = 0 on the first tick: {o:?}"));
        }
        let mut st = s.initial_state();
        for x in [f64::NAN, -1e-3, -1.9e-3, 0.0] {
            let o = s.step(&mut st, &m(x, 1e-3));
            if !(o.command.x_ref == cfg.x_start && o.command.v_ref == T::zero()) {
                return Err(format!("no position on the first tick, then {x}: {o:?}"));
            }
        }
        // x_0 is the paper's press start: 2.3 mm of mortar, 0.5 mm gap, 0.2 mm clearance.
        if (cfg.x_start.to_f64_lossless() + 2.0e-3).abs() > 1e-9 {
            return Err(format!("x_0 {:?}", cfg.x_start));
        }
        let mut st = s.initial_state();
        let mut x = T::lit(-2e-3);
        let mut last = None;
        for _ in 0..100 {
            let o = s.step(
                &mut st,
                &Measurement {
                    x,
                    f_c: T::zero(),
                    dt: cfg.dt,
                },
            );
            x = o.command.x_ref;
            last = Some(o.command);
        }
        let before = last.ok_or("no tick")?;
        let up = s.step(
            &mut st,
            &Measurement {
                x: x + T::lit(1e-3),
                f_c: T::zero(),
                dt: cfg.dt,
            },
        );
        let down = s.step(
            &mut st,
            &Measurement {
                x: x - T::lit(1e-3),
                f_c: T::zero(),
                dt: cfg.dt,
            },
        );
        let a_m_dt = (cfg.a_m * cfg.dt).to_f64_lossless();
        let eps = T::epsilon().to_f64_lossless();
        let f = |t: T| t.to_f64_lossless();
        let near = |a: f64, b: f64, scale: f64| (a - b).abs() <= 8.0 * eps * scale;
        let ok = matches!(up.fault, Some(Fault::TrackingError { .. }))
            && up.stage == Stage::SafeStop
            && near(
                f(up.command.v_ref),
                (f(before.v_ref) - a_m_dt).max(0.0),
                1e-3,
            )
            && (f(up.command.x_ref) - f(before.x_ref)).abs() <= f(cfg.v_max * cfg.dt)
            && near(
                f(down.command.v_ref),
                (f(up.command.v_ref) - a_m_dt).max(0.0),
                1e-3,
            )
            && near(
                f(down.command.x_ref) - f(up.command.x_ref),
                f(down.command.v_ref) * f(cfg.dt),
                2e-3,
            );
        if !ok {
            return Err(format!(
                "the glitch: before {before:?}, then {up:?}, then {down:?}"
            ));
        }
        Ok(())
    }
}

#[test]
fn the_issue_tables_hold_still_in_every_strategy() {
    for which in 0..4 {
        for single in [false, true] {
            if let Err(e) = run(which, single, &mut Tables) {
                panic!("{e:?}");
            }
        }
    }
}
