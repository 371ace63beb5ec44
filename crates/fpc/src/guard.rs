//! What every strategy shares: measurement screening, the over-force abort, the safe stop,
//! velocity and acceleration clamps and the landing on x_d.

use crate::{Command, Fault, Measurement, Output, PressParams, PressState, Real, Signal, Stage};

/// What a strategy asks of the guard for one tick.
pub(crate) struct Wish<T> {
    /// The stage the strategy is in after this tick.
    pub stage: Stage,
    /// Desired velocity v_r before clamping, m/s.
    pub v: T,
    /// Lowest velocity to hold while the target is not reached, m/s.
    pub v_floor: T,
    /// Diagnostics to pass through.
    pub f_hat: Option<T>,
    /// Diagnostics to pass through.
    pub x_b: Option<T>,
}

impl<T: Real> Wish<T> {
    /// Keep approaching at `v0`: no regulation, no diagnostics.
    pub fn approach(v0: T) -> Self {
        Self {
            stage: Stage::Approach,
            v: v0,
            v_floor: T::zero(),
            f_hat: None,
            x_b: None,
        }
    }
}

impl<T: Real> PressParams<T> {
    fn screen(&self, m: &Measurement<T>, check_force: bool) -> Option<Fault> {
        let cfg = self.config();
        if !(m.dt > T::zero() && m.dt <= cfg.dt * T::lit(10.0)) {
            return Some(Fault::BadDt(m.dt.to_f64_lossless()));
        }
        if !m.x.is_finite() {
            return Some(Fault::NonFinite(Signal::Position));
        }
        if !m.f_c.is_finite() {
            return Some(Fault::NonFinite(Signal::Force));
        }
        if check_force && m.f_c > cfg.f_abort {
            return Some(Fault::OverForce {
                force: m.f_c.to_f64_lossless(),
                limit: cfg.f_abort.to_f64_lossless(),
            });
        }
        None
    }

    /// Runs before a strategy plans: faults latch the safe stop, a finished press holds.
    /// `Err` carries this tick's whole output; `Ok` means the strategy should plan.
    pub(crate) fn pre_step(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
    ) -> Result<(), Output<T>> {
        self.pre_step_with(state, m, true)
    }

    /// [`Self::pre_step`], with the over-force abort left to the strategy when `check_force`
    /// is false (the adaptive strategy debounces it).
    pub(crate) fn pre_step_with(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
        check_force: bool,
    ) -> Result<(), Output<T>> {
        if let Some(fault) = self.screen(m, check_force) {
            if state.fault.is_none() {
                state.fault = Some(fault);
            }
            state.stage = Stage::SafeStop;
        } else {
            state.x_last = m.x;
        }
        match state.stage {
            Stage::SafeStop => Err(self.safe_stop(state, m)),
            Stage::Done => {
                let hold = Command {
                    x_ref: state.x_hold,
                    v_ref: T::zero(),
                    a_ref: T::zero(),
                };
                Err(self.output(state, m, hold, None, None))
            }
            _ => Ok(()),
        }
    }

    /// Latches `fault` and brakes to a safe stop: what a strategy's own check (a debounced
    /// abort) calls.
    pub(crate) fn abort(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
        fault: Fault,
    ) -> Output<T> {
        if state.fault.is_none() {
            state.fault = Some(fault);
        }
        state.stage = Stage::SafeStop;
        self.safe_stop(state, m)
    }

    /// Brakes at A_m from the last commanded velocity to rest, from the last finite position.
    fn safe_stop(&self, state: &mut PressState<T>, m: &Measurement<T>) -> Output<T> {
        let cfg = self.config();
        let dt = if m.dt > T::zero() && m.dt <= cfg.dt * T::lit(10.0) {
            m.dt
        } else {
            cfg.dt
        };
        let v = (state.v - cfg.a_m * dt).max(T::zero());
        let a = (v - state.v) / dt;
        // With no position ever read there is nothing better to hold than the target itself.
        let x0 = if state.x_last.is_finite() {
            state.x_last
        } else {
            cfg.x_d
        };
        let mut x_ref = x0 + v * dt;
        if cfg.overshoot_guard {
            x_ref = x_ref.min(cfg.x_d);
        }
        state.v = v;
        self.output(
            state,
            m,
            Command {
                x_ref,
                v_ref: v,
                a_ref: a,
            },
            None,
            None,
        )
    }

    /// The velocity band one tick may command: [max(v − A_m δt, 0), min(v + A_m δt, v_max)].
    #[inline]
    fn band(&self, state: &PressState<T>, dt: T) -> (T, T) {
        let cfg = self.config();
        (
            (state.v - cfg.a_m * dt).max(T::zero()),
            (state.v + cfg.a_m * dt).min(cfg.v_max),
        )
    }

    /// Clamps the wish to [0, v_max] and to ±A_m δt around the last command, keeps the floor
    /// while the target is ahead, and lands on x_d: with the guard on, a tick that would reach
    /// x_d commands x_d itself and brakes as hard as A_m allows, so x̃ never passes x_d. With
    /// the guard off (Table 1 as printed) the press ends once Δx <= 0, braking at A_m.
    pub(crate) fn finish(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
        wish: Wish<T>,
    ) -> Output<T> {
        let cfg = self.config();
        let dt = m.dt;
        let (lo, hi) = self.band(state, dt);
        let wished = if wish.v.is_finite() { wish.v } else { lo };
        let mut v = wished.max(lo).min(hi).max(wish.v_floor.min(hi));
        let delta_x = cfg.x_d - m.x;
        let mut stage = wish.stage;
        let x_ref;
        if cfg.overshoot_guard && delta_x <= v * dt {
            x_ref = cfg.x_d;
            v = lo;
        } else if !cfg.overshoot_guard && delta_x <= T::zero() {
            v = lo;
            x_ref = m.x + v * dt;
        } else {
            x_ref = m.x + v * dt;
        }
        let arrived = if cfg.overshoot_guard {
            delta_x <= v * dt
        } else {
            delta_x <= T::zero()
        };
        if arrived && v == T::zero() {
            stage = Stage::Done;
        }
        self.commit(
            state,
            m,
            Command {
                x_ref,
                v_ref: v,
                a_ref: (v - state.v) / dt,
            },
            stage,
            (wish.f_hat, wish.x_b),
        )
    }

    /// Follows a planned profile sample; its velocity still passes the A_m band, so a position
    /// reading that jumps ahead of the plan cannot make the reference jump.
    pub(crate) fn playback(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
        sample: Command<T>,
        finished: bool,
    ) -> Output<T> {
        let cfg = self.config();
        let (lo, hi) = self.band(state, m.dt);
        let v = sample.v_ref.max(lo).min(hi);
        let x_ref = if cfg.overshoot_guard {
            sample.x_ref.min(cfg.x_d)
        } else {
            sample.x_ref
        };
        let stage = if finished && v == T::zero() {
            Stage::Done
        } else {
            Stage::Playback
        };
        self.commit(
            state,
            m,
            Command {
                x_ref,
                v_ref: v,
                a_ref: (v - state.v) / m.dt,
            },
            stage,
            (None, None),
        )
    }

    /// Writes the command into the state and builds the tick's output.
    fn commit(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
        command: Command<T>,
        stage: Stage,
        (f_hat, x_b): (Option<T>, Option<T>),
    ) -> Output<T> {
        state.v = command.v_ref;
        state.stage = stage;
        if stage == Stage::Done {
            state.x_hold = command.x_ref;
        }
        self.output(state, m, command, f_hat, x_b)
    }

    fn output(
        &self,
        state: &PressState<T>,
        m: &Measurement<T>,
        command: Command<T>,
        f_hat: Option<T>,
        x_b: Option<T>,
    ) -> Output<T> {
        Output {
            command,
            stage: state.stage,
            f_hat,
            x_b,
            delta_x: self.config().x_d - m.x,
            fault: state.fault,
            unreachable: None,
        }
    }
}
