//! What the safety property tests share: the four strategies in f32 and f64, and a press on a
//! perfectly tracking axis whose readings can be corrupted tick by tick.
#![allow(dead_code)]

use trowel_fpc::{
    Adaptive, AdaptiveConfig, ConstantVelocity, Feedback, FeedforwardPlayback, Measurement, Output,
    PressConfig, PressParams, PressState, PressStrategy, Real,
};
use trowel_mortar::Identified;

/// The strategies by index: 0 constant, 1 feedforward, 2 feedback, 3 adaptive.
pub const NAMES: [&str; 4] = ["constant", "feedforward", "feedback", "adaptive"];

/// Receives one strategy of either float type.
pub trait Visit<T: Real> {
    /// What the visit returns.
    type Out;
    /// Called with the strategy.
    fn visit<S: PressStrategy<T>>(&mut self, s: &S) -> Self::Out;
}

/// Builds strategy `which` on `cfg` (feedforward planned for the nominal 2.3 mm, at the nearest
/// reachable force; adaptive told of a 100 Hz cell behind a 50 Hz filter and 2 ms of delay)
/// and hands it to `v`.
pub fn with_strategy<T: Real, V: Visit<T>>(which: usize, cfg: PressConfig<T>, v: &mut V) -> V::Out {
    let params = PressParams::new(cfg).expect("a valid test configuration");
    let model = Identified::<T>::paper();
    match which {
        0 => v.visit(&ConstantVelocity::at_v0(params)),
        1 => v.visit(
            &FeedforwardPlayback::nearest(params, &model, T::lit(2.3e-3), T::lit(0.5e-3))
                .expect("the nominal plan"),
        ),
        2 => v.visit(&Feedback::new(params, model)),
        _ => {
            let a = AdaptiveConfig {
                sensor_delay: T::lit(2e-3),
                sensor_filter_hz: T::lit(50.0),
                sensor_rate_hz: T::lit(100.0),
                ..AdaptiveConfig::for_period(T::lit(1e-3))
            };
            v.visit(&Adaptive::new(params, model, a).expect("a valid adaptive configuration"))
        }
    }
}

/// What corrupts a reading, from tick `at` on.
#[derive(Debug, Clone, Copy)]
pub enum Inject {
    /// The position reads `offset` m off for `len` ticks (an encoder glitch, a foreign frame).
    Glitch { at: usize, len: usize, offset: f64 },
    /// The position reads off by `rate` m more every tick from `at` on.
    Drift { at: usize, rate: f64 },
    /// A NaN position.
    NanX { at: usize },
    /// A NaN force.
    NanF { at: usize },
    /// One wild force reading.
    Spike { at: usize, force: f64 },
    /// The force reads NaN for `len` ticks (a dropout the driver's watchdog reports).
    Dropout { at: usize, len: usize },
    /// The tick's period is `dt` (zero, negative for a clock that ran backward, NaN, huge).
    BadDt { at: usize, dt: f64 },
}

impl Inject {
    /// The measurement of tick `k` given the truth, with this corruption applied.
    pub fn apply(&self, k: usize, m: &mut (f64, f64, f64)) {
        match *self {
            Inject::Glitch { at, len, offset } if k >= at && k < at + len => m.0 += offset,
            Inject::Drift { at, rate } if k >= at => m.0 += rate * (k - at + 1) as f64,
            Inject::NanX { at } if k == at => m.0 = f64::NAN,
            Inject::NanF { at } if k == at => m.1 = f64::NAN,
            Inject::Spike { at, force } if k == at => m.1 = force,
            Inject::Dropout { at, len } if k >= at && k < at + len => m.1 = f64::NAN,
            Inject::BadDt { at, dt } if k == at => m.2 = dt,
            _ => {}
        }
    }
}

/// The mortar under the brick: contact at `x_contact`, the rate law F = (a v + b) p with the
/// paper's a and b scaled by `scale`.
#[derive(Debug, Clone, Copy)]
pub struct Mortar {
    pub x_contact: f64,
    pub scale: (f64, f64),
}

impl Mortar {
    /// Mortar of `thickness` (m) under the paper's 0.5 mm gap.
    pub fn new(thickness: f64, scale: (f64, f64)) -> Self {
        Self {
            x_contact: -(thickness - 0.5e-3),
            scale,
        }
    }
}

/// One tick as the test saw it.
pub struct Tick<T> {
    pub k: usize,
    pub m: Measurement<T>,
    pub out: Output<T>,
    /// The state's velocity, reference and stage before the tick.
    pub v_prev: T,
    pub x_ref_prev: T,
    pub stage_prev: trowel_fpc::Stage,
    pub fault_prev: Option<trowel_fpc::Fault>,
}

impl<T: Real> Tick<T> {
    /// Tick `k`: reading `m` turned `before` into `out`.
    pub fn new(k: usize, m: Measurement<T>, out: Output<T>, before: &PressState<T>) -> Self {
        Self {
            k,
            m,
            out,
            v_prev: before.v,
            x_ref_prev: before.x_ref,
            stage_prev: before.stage,
            fault_prev: before.fault,
        }
    }
}

/// Runs a press from `start` (m) on `mortar` with the arm moving to x̃ each tick, short of it
/// by the share `lag(k)` of the step (0: perfect tracking), the force read through
/// `read(k, true force)` and corrupted by `inject`; `on_tick` sees every tick and may stop the
/// press by returning false. At most `ticks` ticks.
#[allow(clippy::too_many_arguments)]
pub fn press<T: Real, S: PressStrategy<T>>(
    s: &S,
    start: f64,
    mortar: Mortar,
    inject: &[Inject],
    ticks: usize,
    mut lag: impl FnMut(usize) -> f64,
    mut read: impl FnMut(usize, f64) -> f64,
    mut on_tick: impl FnMut(&Tick<T>) -> bool,
) {
    let cfg = *s.params().config();
    let mut state = s.initial_state();
    let (a, b) = (3.05e5 * mortar.scale.0, 3.25e3 * mortar.scale.1);
    let (mut x, mut f) = (start, 0.0f64);
    for k in 0..ticks {
        let mut raw = (x, read(k, f), cfg.dt.to_f64_lossless());
        for i in inject {
            i.apply(k, &mut raw);
        }
        let m = Measurement {
            x: T::lit(raw.0),
            f_c: T::lit(raw.1),
            dt: T::lit(raw.2),
        };
        let before = *state.as_ref();
        let out = s.step(&mut state, &m);
        let tick = Tick::new(k, m, out, &before);
        if !on_tick(&tick) {
            return;
        }
        let x_ref = out.command.x_ref.to_f64_lossless();
        let x_new = x + (1.0 - lag(k)) * (x_ref - x);
        let v = out.command.v_ref.to_f64_lossless();
        if x_new > mortar.x_contact {
            f += (a * v + b) * (x_new - x.max(mortar.x_contact));
        }
        x = x_new;
    }
}

/// The farthest a reference may move in a tick of `dt`: v_max δt + ½ A_m δt², with room for
/// the float type's rounding at positions of `scale` m.
pub fn one_tick<T: Real>(cfg: &PressConfig<T>, dt: f64, scale: f64) -> f64 {
    let (v_max, a_m) = (cfg.v_max.to_f64_lossless(), cfg.a_m.to_f64_lossless());
    let ulp = T::epsilon().to_f64_lossless() * scale.abs().max(1e-3);
    v_max * dt + 0.5 * a_m * dt * dt + 8.0 * ulp
}

/// The period a tick ran with: its own when valid, else the nominal one (what a stop uses).
pub fn effective_dt<T: Real>(cfg: &PressConfig<T>, dt: T) -> f64 {
    let nominal = cfg.dt.to_f64_lossless();
    let dt = dt.to_f64_lossless();
    if dt > 0.0 && dt <= 10.0 * nominal {
        dt
    } else {
        nominal
    }
}
