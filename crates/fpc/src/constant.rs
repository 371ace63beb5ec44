//! Constant-velocity pressing: the paper's baseline (1 mm/s, Sec. 3.5).

use crate::guard::Wish;
use crate::{Measurement, Output, ParamError, PressParams, PressState, PressStrategy, Real, Stage};

/// Presses at a constant speed and brakes at the last moment at A_0 = −v²/(2Δx) (Eq. 21) so it
/// stops exactly at x_d, whatever the mortar does.
#[derive(Debug, Clone, Copy)]
pub struct ConstantVelocity<T> {
    params: PressParams<T>,
    v_press: T,
}

impl<T: Real> ConstantVelocity<T> {
    /// Presses at `v_press` (m/s), which must lie in (0, v_max].
    pub fn new(params: PressParams<T>, v_press: T) -> Result<Self, ParamError> {
        let v_max = params.config().v_max;
        if !v_press.is_finite() {
            return Err(ParamError::NonFinite("v_press"));
        }
        if !(v_press > T::zero()) {
            return Err(ParamError::NonPositive {
                field: "v_press",
                value: v_press.to_f64_lossless(),
            });
        }
        if v_press > v_max {
            return Err(ParamError::MustBeBelow {
                field: "v_press",
                value: v_press.to_f64_lossless(),
                limit_field: "v_max",
                limit: v_max.to_f64_lossless(),
            });
        }
        Ok(Self { params, v_press })
    }

    /// The paper's baseline: pressing at v0.
    pub fn at_v0(params: PressParams<T>) -> Self {
        Self {
            v_press: params.config().v0,
            params,
        }
    }
}

impl<T: Real> PressStrategy<T> for ConstantVelocity<T> {
    type State = PressState<T>;

    fn initial_state(&self) -> PressState<T> {
        PressState::at_rest()
    }

    fn params(&self) -> &PressParams<T> {
        &self.params
    }

    fn step(&self, state: &mut PressState<T>, m: &Measurement<T>) -> Output<T> {
        if let Err(out) = self.params.pre_step(state, m) {
            return out;
        }
        let cfg = self.params.config();
        let delta_x = cfg.x_d - m.x;
        let v = state.v;
        let braking = v * v / (T::lit(2.0) * cfg.a_m);
        let v_wish = if delta_x > T::zero() && braking >= delta_x {
            v - v * v / (T::lit(2.0) * delta_x) * m.dt
        } else {
            self.v_press
        };
        let stage = if m.f_c > cfg.f_activation {
            Stage::Playback
        } else {
            state.stage
        };
        let wish = Wish {
            stage,
            v: v_wish,
            v_floor: cfg.v_creep,
            f_hat: None,
            x_b: None,
        };
        self.params.finish(state, m, wish)
    }
}
