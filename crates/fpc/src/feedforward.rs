//! Playback of a solved feedforward profile (Sec. 2.2, Eq. 11-12).

use crate::guard::Wish;
use crate::{
    Command, Measurement, Output, ParamError, PressParams, PressState, PressStrategy, Real, Stage,
    Unreachable,
};
use trowel_mortar::MortarModel;
use trowel_profile::{feedforward, reachability, Feedforward, Travel};

/// Approaches at v0 to the nominal contact point x_0 = x_d − (thickness − gap), then plays the
/// trapezoid solved for F_d. It is open loop in force: when the real mortar is thicker or
/// thinner than planned the peak force misses F_d, which is the paper's case for feedback.
#[derive(Debug, Clone, Copy)]
pub struct FeedforwardPlayback<T> {
    params: PressParams<T>,
    plan: Feedforward<T>,
    x_0: T,
    unreachable: Option<Unreachable<T>>,
}

impl<T: Real> FeedforwardPlayback<T> {
    /// Solves the profile for `params`' F_d over the nominal `thickness` and `gap` (m) with
    /// `model`; fails with the reachable range when F_d is outside it.
    pub fn new<M: MortarModel<T>>(
        params: PressParams<T>,
        model: &M,
        thickness: T,
        gap: T,
    ) -> Result<Self, ParamError> {
        let travel = Travel::from_contact(thickness, gap)?;
        let plan = feedforward(model, &params.limits(), &travel, params.config().f_d)?;
        Ok(Self {
            x_0: params.config().x_d - travel.distance,
            params,
            plan,
            unreachable: None,
        })
    }

    /// As [`Self::new`], but when F_d is outside the nominal reachable range (Eq. 10) it plans
    /// the nearest end of that range and reports F_d as unreachable when playback starts, so
    /// a campaign still presses and counts the brick.
    pub fn nearest<M: MortarModel<T>>(
        params: PressParams<T>,
        model: &M,
        thickness: T,
        gap: T,
    ) -> Result<Self, ParamError> {
        let travel = Travel::from_contact(thickness, gap)?;
        let reach = reachability(model, &params.limits(), &travel)?;
        let f_d = params.config().f_d;
        if reach.contains(f_d) {
            return Self::new(params, model, thickness, gap);
        }
        let nearest = f_d.at_least(reach.low).at_most(reach.high);
        let plan = feedforward(model, &params.limits(), &travel, nearest)?;
        Ok(Self {
            x_0: params.config().x_d - travel.distance,
            params,
            plan,
            unreachable: Some(Unreachable {
                desired: f_d,
                low: reach.low,
                high: reach.high,
            }),
        })
    }

    /// The solved plan.
    pub fn plan(&self) -> &Feedforward<T> {
        &self.plan
    }

    /// The nominal contact position x_0 where playback starts, m.
    pub fn x_0(&self) -> T {
        self.x_0
    }
}

impl<T: Real> PressStrategy<T> for FeedforwardPlayback<T> {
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
        if state.stage == Stage::Approach {
            if m.x < self.x_0 {
                return self.params.finish(state, m, Wish::approach(cfg.v0));
            }
            // The approach runs at v0, the profile's own start speed: join it where x_c is.
            state.t = (m.x - self.x_0) / cfg.v0;
            state.unreachable = self.unreachable;
        }
        state.t = state.t + m.dt;
        let profile = &self.plan.profile;
        let s = profile.sample(state.t);
        let command = Command {
            x_ref: self.x_0 + s.p,
            v_ref: s.v,
            a_ref: s.a,
        };
        let joined = state.stage == Stage::Approach;
        let mut out = self
            .params
            .playback(state, m, command, state.t >= profile.duration());
        if joined {
            out.unreachable = self.unreachable;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PressConfig;
    use trowel_mortar::Identified;
    use trowel_profile::ProfileError;

    #[test]
    fn a_negative_gap_or_an_unreachable_force_is_refused_at_construction() {
        let params = PressParams::new(PressConfig::<f64>::paper()).unwrap();
        let m = Identified::paper();
        assert_eq!(
            FeedforwardPlayback::new(params, &m, 2.3e-3, -0.1e-3).unwrap_err(),
            ParamError::Profile(ProfileError::Negative {
                field: "gap",
                value: -0.1e-3
            })
        );
        let too_high = params.with_f_d(10.0).unwrap();
        assert!(matches!(
            FeedforwardPlayback::new(too_high, &m, 2.3e-3, 0.5e-3),
            Err(ParamError::Profile(ProfileError::Unreachable { desired, .. })) if desired == 10.0
        ));
    }
}
