//! The strategies a `TrowelController` holds and the states a `TrowelState` holds, stepped
//! without `dyn`.

use trowel_fpc::{
    Adaptive, AdaptiveState, ConstantVelocity, Feedback, FeedforwardPlayback, Measurement, Output,
    PressState, PressStrategy,
};
use trowel_mortar::Identified;

/// The strategies behind [`TrowelController`]; a new strategy is one more variant.
#[derive(Clone, Copy)]
pub(crate) enum Controller {
    Constant(ConstantVelocity<f64>),
    Feedforward(FeedforwardPlayback<f64>),
    Feedback(Feedback<f64, Identified<f64>>),
    Adaptive(Adaptive<f64>),
}

/// What [`TrowelState`] holds: the press state every strategy has, or the adaptive strategy's,
/// which carries its estimator too.
// It lives in the caller's fixed-size storage, sized for the larger variant: boxing is neither
// possible (no allocation) nor wanted.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy)]
pub(crate) enum ControllerState {
    Press(PressState<f64>),
    Adaptive(AdaptiveState<f64>),
}

impl Controller {
    /// One tick of the strategy on `state`.
    // A `match` per call rather than `dyn`: static calls let the optimiser see (and the
    // `no-panic` build prove) that no path unwinds. `None` when the state is another
    // strategy's.
    pub(crate) fn step(
        &self,
        state: &mut ControllerState,
        m: &Measurement<f64>,
    ) -> Option<Output<f64>> {
        match (self, state) {
            (Controller::Constant(s), ControllerState::Press(st)) => Some(s.step(st, m)),
            (Controller::Feedforward(s), ControllerState::Press(st)) => Some(s.step(st, m)),
            (Controller::Feedback(s), ControllerState::Press(st)) => Some(s.step(st, m)),
            (Controller::Adaptive(s), ControllerState::Adaptive(st)) => Some(s.step(st, m)),
            _ => None,
        }
    }

    /// The state before the first tick, of the strategy's own kind.
    pub(crate) fn initial_state(&self) -> ControllerState {
        match self {
            Controller::Constant(s) => ControllerState::Press(s.initial_state()),
            Controller::Feedforward(s) => ControllerState::Press(s.initial_state()),
            Controller::Feedback(s) => ControllerState::Press(s.initial_state()),
            Controller::Adaptive(s) => ControllerState::Adaptive(s.initial_state()),
        }
    }
}
