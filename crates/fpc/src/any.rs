//! Every strategy behind one enum: [`Method`] names them, [`AnyStrategy`] holds any of them
//! with static dispatch (a `match` per tick, no `dyn`, no allocation), so the simulator, the
//! Python and C bindings and the firmware step a strategy the same way.

use crate::adaptive::{Adaptive, AdaptiveState};
use crate::constant::ConstantVelocity;
use crate::feedback::Feedback;
use crate::feedforward::FeedforwardPlayback;
use crate::io::{Measurement, Output, PressState, Unreachable};
use crate::params::PressParams;
use crate::PressStrategy;
use trowel_mortar::{Identified, Real};

/// A press strategy, by the names flags, files, logs and Python use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
#[cfg_attr(feature = "schemars", derive(schemars::JsonSchema))]
pub enum Method {
    /// Constant-velocity pressing (the 1 mm/s baseline of Sec. 3.5).
    Constant,
    /// Feedforward playback of the profile solved for the nominal thickness (Eq. 11-12).
    Feedforward,
    /// The paper's force-position feedback control (Table 1).
    Feedback,
    /// The same regulator on an online mortar estimate (trowel's adaptive strategy).
    Adaptive,
}

impl Method {
    /// Every method, in the order tables list them.
    pub const ALL: [Method; 4] = [
        Method::Constant,
        Method::Feedforward,
        Method::Feedback,
        Method::Adaptive,
    ];

    /// The known names, as an error lists them.
    pub const NAMES: &'static str = "constant, feedforward, feedback, adaptive";

    /// The name used in flags, files, logs and Python.
    pub const fn name(self) -> &'static str {
        match self {
            Method::Constant => "constant",
            Method::Feedforward => "feedforward",
            Method::Feedback => "feedback",
            Method::Adaptive => "adaptive",
        }
    }

    /// The method called `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether the method aims at the desired peak force brick by brick (feedback), so a brick
    /// can be out of its reach; open-loop methods give what the mortar gives.
    pub fn regulates_force(self) -> bool {
        matches!(self, Method::Feedback | Method::Adaptive)
    }

    /// Whether the method is given the results of the cell's calibration experiments (the
    /// adaptive strategy takes the hold test's relaxation).
    pub fn uses_calibration(self) -> bool {
        matches!(self, Method::Adaptive)
    }
}

impl core::fmt::Display for Method {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A built strategy of any [`Method`].
#[derive(Debug, Clone, Copy)]
pub enum AnyStrategy<T: Real> {
    /// See [`Method::Constant`].
    Constant(ConstantVelocity<T>),
    /// See [`Method::Feedforward`].
    Feedforward(FeedforwardPlayback<T>),
    /// See [`Method::Feedback`].
    Feedback(Feedback<T, Identified<T>>),
    /// See [`Method::Adaptive`].
    Adaptive(Adaptive<T>),
}

/// The state of an [`AnyStrategy`]: the press, and the estimator when the strategy has one.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
// The estimator's state is a few hundred bytes held once per press; boxing it would need an
// allocation and lose the `Copy` that fixed-size storage, pickling and resets rely on.
#[allow(clippy::large_enum_variant)]
pub enum AnyState<T: Real> {
    /// Constant, feedforward and feedback carry only the press.
    Press(PressState<T>),
    /// The adaptive strategy carries its estimator too.
    Adaptive(AdaptiveState<T>),
}

impl<T: Real> AsRef<PressState<T>> for AnyState<T> {
    fn as_ref(&self) -> &PressState<T> {
        match self {
            AnyState::Press(s) => s,
            AnyState::Adaptive(s) => &s.press,
        }
    }
}

impl<T: Real> AsMut<PressState<T>> for AnyState<T> {
    fn as_mut(&mut self) -> &mut PressState<T> {
        match self {
            AnyState::Press(s) => s,
            AnyState::Adaptive(s) => &mut s.press,
        }
    }
}

impl<T: Real> AnyStrategy<T> {
    /// Which method this is.
    pub fn method(&self) -> Method {
        match self {
            AnyStrategy::Constant(_) => Method::Constant,
            AnyStrategy::Feedforward(_) => Method::Feedforward,
            AnyStrategy::Feedback(_) => Method::Feedback,
            AnyStrategy::Adaptive(_) => Method::Adaptive,
        }
    }

    /// One tick on `state`, or `None` when `state` is another strategy's kind (an adaptive
    /// state given to feedback, say): what a caller holding foreign state must be told.
    pub fn try_step(&self, state: &mut AnyState<T>, m: &Measurement<T>) -> Option<Output<T>> {
        match (self, state) {
            (AnyStrategy::Constant(s), AnyState::Press(st)) => Some(s.step(st, m)),
            (AnyStrategy::Feedforward(s), AnyState::Press(st)) => Some(s.step(st, m)),
            (AnyStrategy::Feedback(s), AnyState::Press(st)) => Some(s.step(st, m)),
            (AnyStrategy::Adaptive(s), AnyState::Adaptive(st)) => Some(s.step(st, m)),
            _ => None,
        }
    }

    /// [`PressStrategy::verdict`] on `state`, or `None` when `state` is another strategy's
    /// kind, as [`Self::try_step`] reports it.
    pub fn try_verdict(&self, state: &AnyState<T>) -> Option<Option<Unreachable<T>>> {
        match (self, state) {
            (AnyStrategy::Adaptive(_), AnyState::Adaptive(_))
            | (
                AnyStrategy::Constant(_) | AnyStrategy::Feedforward(_) | AnyStrategy::Feedback(_),
                AnyState::Press(_),
            ) => Some(self.verdict(state)),
            _ => None,
        }
    }
}

impl<T: Real> PressStrategy<T> for AnyStrategy<T> {
    type State = AnyState<T>;

    fn initial_state(&self) -> AnyState<T> {
        match self {
            AnyStrategy::Constant(s) => AnyState::Press(s.initial_state()),
            AnyStrategy::Feedforward(s) => AnyState::Press(s.initial_state()),
            AnyStrategy::Feedback(s) => AnyState::Press(s.initial_state()),
            AnyStrategy::Adaptive(s) => AnyState::Adaptive(s.initial_state()),
        }
    }

    /// One tick; a state of another strategy's kind starts this strategy's own press rather
    /// than guess at it.
    fn step(&self, state: &mut AnyState<T>, m: &Measurement<T>) -> Output<T> {
        fn press<T: Real, S: PressStrategy<T, State = PressState<T>>>(
            s: &S,
            state: &mut AnyState<T>,
            m: &Measurement<T>,
        ) -> Output<T> {
            if let AnyState::Press(st) = state {
                return s.step(st, m);
            }
            let mut fresh = s.initial_state();
            let out = s.step(&mut fresh, m);
            *state = AnyState::Press(fresh);
            out
        }
        match self {
            AnyStrategy::Constant(s) => press(s, state, m),
            AnyStrategy::Feedforward(s) => press(s, state, m),
            AnyStrategy::Feedback(s) => press(s, state, m),
            AnyStrategy::Adaptive(s) => {
                if let AnyState::Adaptive(st) = state {
                    return s.step(st, m);
                }
                let mut fresh = s.initial_state();
                let out = s.step(&mut fresh, m);
                *state = AnyState::Adaptive(fresh);
                out
            }
        }
    }

    fn params(&self) -> &PressParams<T> {
        match self {
            AnyStrategy::Constant(s) => s.params(),
            AnyStrategy::Feedforward(s) => s.params(),
            AnyStrategy::Feedback(s) => s.params(),
            AnyStrategy::Adaptive(s) => s.params(),
        }
    }
    /// The adaptive strategy's verdict for its own state; every other pairing, the report the
    /// state holds.
    fn verdict(&self, state: &AnyState<T>) -> Option<Unreachable<T>> {
        match (self, state) {
            (AnyStrategy::Adaptive(s), AnyState::Adaptive(st)) => s.verdict(st),
            _ => state.as_ref().unreachable,
        }
    }
}

/// A name that is not a [`Method`]'s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownMethod;

impl core::fmt::Display for UnknownMethod {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "unknown method (known: {})", Method::NAMES)
    }
}

impl core::error::Error for UnknownMethod {}

impl core::str::FromStr for Method {
    type Err = UnknownMethod;
    fn from_str(s: &str) -> Result<Self, UnknownMethod> {
        Method::from_name(s).ok_or(UnknownMethod)
    }
}
