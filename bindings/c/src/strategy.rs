//! The strategies a `TrowelController` holds and the states a `TrowelState` holds: the core's
//! [`AnyStrategy`] and [`AnyState`], stepped without `dyn` (static calls let the optimiser see,
//! and the `no-panic` build prove, that no path unwinds). A state of another strategy's kind is
//! reported (`try_step` gives `None`), not silently restarted.

use trowel_fpc::{AnyState, AnyStrategy};

/// The strategies behind [`crate::TrowelController`].
pub(crate) type Controller = AnyStrategy<f64>;

/// What [`crate::TrowelState`] holds: the press state every strategy has, or the adaptive
/// strategy's, which carries its estimator too.
pub(crate) type ControllerState = AnyState<f64>;
