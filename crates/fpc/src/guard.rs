//! What every strategy shares: measurement screening (a position the arm cannot be at, a load
//! cell that is dead, saturated, off its zero or lost), the over-force abort, the safe stop that
//! holds where the brick was, velocity and acceleration clamps, the reference that moves by one
//! tick's motion at most, and the landing on x_d.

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
    /// The faults of one reading, in the order a stop names the first: the tick's period, a
    /// non-finite reading, a position the arm cannot be at, the over-force abort, then the
    /// load cell's plausibility. Advances the load-cell checks' debounce clocks.
    fn screen(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
        check_force: bool,
    ) -> Option<Fault> {
        let cfg = self.config();
        if !self.period_ok(m.dt) {
            return Some(Fault::BadDt(m.dt.to_f64_lossless()));
        }
        if !m.x.is_finite() {
            return Some(Fault::NonFinite(Signal::Position));
        }
        if !m.f_c.is_finite() {
            return Some(Fault::NonFinite(Signal::Force));
        }
        let pressing = matches!(
            state.stage,
            Stage::Approach | Stage::Playback | Stage::Regulating(_)
        );
        if cfg.tracking_guard && pressing && state.x_ref.is_finite() {
            // A late or early tick moves a velocity-fed arm on or short by v (δt − dt).
            let slack = state.v * (m.dt - cfg.dt).abs();
            if !((m.x - state.x_ref).abs() <= cfg.tracking_tolerance + slack) {
                return Some(Fault::TrackingError {
                    measured: m.x.to_f64_lossless(),
                    expected: state.x_ref.to_f64_lossless(),
                });
            }
        }
        if check_force && m.f_c > cfg.f_abort {
            return Some(Fault::OverForce {
                force: m.f_c.to_f64_lossless(),
                limit: cfg.f_abort.to_f64_lossless(),
            });
        }
        if cfg.sensor_guard && pressing {
            return self.screen_load_cell(state, m);
        }
        None
    }

    /// The load cell's plausibility (no contact, saturation, zero, lost force), each but the
    /// positional one debounced over `sensor_debounce`.
    fn screen_load_cell(&self, state: &mut PressState<T>, m: &Measurement<T>) -> Option<Fault> {
        let cfg = self.config();
        let f = m.f_c;
        let clock = |t: T, on: bool| if on { t + m.dt } else { T::zero() };
        state.t_saturated = clock(state.t_saturated, f >= self.f_saturated);
        if state.t_saturated > cfg.sensor_debounce {
            return Some(Fault::SensorSaturated {
                force: f.to_f64_lossless(),
                limit: self.f_saturated.to_f64_lossless(),
            });
        }
        if !(state.f_peak > cfg.f_activation) {
            // Before contact: in the press's first 2 debounce periods, at rest or barely moving,
            // the reading must sit on the zero; on the way to the mortar it may rise (contact
            // begins) but never fall below it.
            let at_rest = state.elapsed < self.t_at_rest;
            let off = f < cfg.f_zero - cfg.zero_tolerance
                || (at_rest && f > cfg.f_zero + cfg.zero_tolerance);
            state.t_off_zero = clock(state.t_off_zero, off);
            if state.t_off_zero > cfg.sensor_debounce {
                return Some(Fault::BadZero {
                    force: f.to_f64_lossless(),
                    zero: cfg.f_zero.to_f64_lossless(),
                });
            }
        }
        // A compare, not `max`: on the Cortex-M4F `fmaxf` is a call.
        if f > state.f_peak {
            state.f_peak = f;
        }
        let depth = m.x - cfg.x_contact;
        let activated = state.f_peak > cfg.f_activation && state.stage != Stage::Approach;
        if !activated && depth > cfg.contact_margin {
            return Some(Fault::NoContact {
                depth: depth.to_f64_lossless(),
            });
        }
        let lost = activated && f <= cfg.f_zero + cfg.zero_tolerance;
        state.t_lost = clock(state.t_lost, lost);
        if state.t_lost > cfg.sensor_debounce {
            return Some(Fault::ForceLost {
                force: f.to_f64_lossless(),
                peak: state.f_peak.to_f64_lossless(),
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
        let fault = self.screen(state, m, check_force);
        if m.dt > T::zero() && m.dt.is_finite() {
            state.elapsed = state.elapsed + m.dt.at_most(self.config().dt * T::lit(10.0));
        }
        match fault {
            Some(fault) => self.latch(state, m, fault),
            None => state.x_last = m.x,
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
        self.latch(state, m, fault);
        self.safe_stop(state, m)
    }

    /// Keeps the first fault and, on entering the stop, fixes where it holds: the last position
    /// that passed every check; else this tick's, when the fault is not about the position
    /// (its period or its force was bad); else the press's start x_0. A stop before any command
    /// brakes from rest.
    fn latch(&self, state: &mut PressState<T>, m: &Measurement<T>, fault: Fault) {
        if state.fault.is_none() {
            state.fault = Some(fault);
        }
        match state.stage {
            Stage::SafeStop => return,
            // A finished press already holds its landing, at rest.
            Stage::Done => {}
            _ => {
                let x_usable = m.x.is_finite()
                    && !matches!(
                        fault,
                        Fault::NonFinite(Signal::Position) | Fault::TrackingError { .. }
                    );
                let cfg = self.config();
                let held = if state.x_last.is_finite() {
                    state.x_last
                } else if x_usable {
                    m.x
                } else {
                    cfg.x_start
                };
                state.x_hold = if cfg.overshoot_guard {
                    held.at_most(cfg.x_d)
                } else {
                    held
                };
                if !state.x_ref.is_finite() {
                    state.v = T::zero();
                }
            }
        }
        state.stage = Stage::SafeStop;
    }

    /// Brakes at A_m from the last commanded velocity to rest, the reference integrated from
    /// the held position by the commanded velocity alone, so no reading can move it: it passes
    /// the held position by at most the braking distance v²/(2 A_m). With the tracking guard
    /// the first stop reference is, like every other, within one tick's motion of the last.
    fn safe_stop(&self, state: &mut PressState<T>, m: &Measurement<T>) -> Output<T> {
        let cfg = self.config();
        let dt = if self.period_ok(m.dt) { m.dt } else { cfg.dt };
        let v = (state.v - cfg.a_m * dt).at_least(T::zero());
        let a = (v - state.v) / dt;
        let mut x_ref = state.x_hold + v * dt;
        if cfg.tracking_guard && state.x_ref.is_finite() {
            // Entering the stop from a reading that lagged or led the last reference: one
            // tick's motion at most, as on every other tick.
            x_ref = self.within_one_tick(x_ref, state.x_ref, dt);
        }
        if cfg.overshoot_guard {
            x_ref = x_ref.at_most(cfg.x_d);
        }
        state.x_hold = x_ref;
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

    /// Whether a tick's period δt lies in (0, 10 dt].
    #[inline]
    fn period_ok(&self, dt: T) -> bool {
        dt > T::zero() && dt <= self.config().dt * T::lit(10.0)
    }

    /// `x_ref` moved from `from` by at most what a tick of `dt` allows: v_max δt + ½ A_m δt².
    #[inline]
    fn within_one_tick(&self, x_ref: T, from: T, dt: T) -> T {
        let cfg = self.config();
        let step = cfg.v_max * dt + T::lit(0.5) * cfg.a_m * dt * dt;
        x_ref.at_least(from - step).at_most(from + step)
    }

    /// The velocity band one tick may command: [max(v − A_m δt, 0), min(v + A_m δt, v_max)].
    #[inline]
    fn band(&self, state: &PressState<T>, dt: T) -> (T, T) {
        let cfg = self.config();
        (
            (state.v - cfg.a_m * dt).at_least(T::zero()),
            (state.v + cfg.a_m * dt).at_most(cfg.v_max),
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
        let mut v = wished
            .at_least(lo)
            .at_most(hi)
            .at_least(wish.v_floor.at_most(hi));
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
        let v = sample.v_ref.at_least(lo).at_most(hi);
        let x_ref = if cfg.overshoot_guard {
            sample.x_ref.at_most(cfg.x_d)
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

    /// Writes the command into the state and builds the tick's output. With the tracking guard
    /// the reference moves from the last one (or, on the first tick, from the reading) by at
    /// most v_max δt + ½ A_m δt², whatever the reading did; a press whose landing that holds
    /// back is not done yet.
    fn commit(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
        mut command: Command<T>,
        mut stage: Stage,
        (f_hat, x_b): (Option<T>, Option<T>),
    ) -> Output<T> {
        let cfg = self.config();
        if cfg.tracking_guard {
            // The overshoot guard wins: a reading past x_d counts as x_d.
            let from = if state.x_ref.is_finite() {
                state.x_ref
            } else if cfg.overshoot_guard {
                m.x.at_most(cfg.x_d)
            } else {
                m.x
            };
            let x_ref = self.within_one_tick(command.x_ref, from, m.dt);
            if x_ref != command.x_ref {
                command.x_ref = x_ref;
                if stage == Stage::Done {
                    stage = state.stage;
                }
            }
        }
        state.v = command.v_ref;
        state.stage = stage;
        if stage == Stage::Done {
            state.x_hold = command.x_ref;
        }
        self.output(state, m, command, f_hat, x_b)
    }

    /// Builds the tick's output and remembers its reference.
    fn output(
        &self,
        state: &mut PressState<T>,
        m: &Measurement<T>,
        command: Command<T>,
        f_hat: Option<T>,
        x_b: Option<T>,
    ) -> Output<T> {
        state.x_ref = command.x_ref;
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
