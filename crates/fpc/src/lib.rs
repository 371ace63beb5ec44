//! Press strategies for robotic bricklaying (Zhou et al. 2025, Sec. 2.3, Eq. 13-22, Table 1).
//!
//! Every control tick a strategy reads a [`Measurement`] (position along the press axis, contact
//! force, elapsed time) and returns an [`Output`]: the reshaped reference x̃, v_r, A_n (Eq. 15,
//! 16, 22) and everything a logger wants (stage, F_hat, x_b, Δx, faults), so nothing has to be
//! recomputed to plot a press:
//!
//! ```
//! use trowel_fpc::{Feedback, Measurement, PressConfig, PressParams, PressStrategy};
//! use trowel_mortar::Identified;
//!
//! let params = PressParams::new(PressConfig::<f64>::paper()).unwrap();
//! let controller = Feedback::new(params, Identified::paper());
//! let mut state = controller.initial_state();
//! let out = controller.step(&mut state, &Measurement { x: -1.9e-3, f_c: 0.0, dt: 1e-3 });
//! assert!(out.command.v_ref > 0.0);
//! ```
//!
//! Four strategies implement [`PressStrategy`]: [`ConstantVelocity`] (the 1 mm/s baseline),
//! [`FeedforwardPlayback`] of a solved profile (Eq. 11-12), the force-position [`Feedback`]
//! controller, and [`Adaptive`], the same regulator on an online mortar estimate. They share one guard (`guard.rs`): velocity and acceleration clamps, the landing
//! on x_d without overshoot, the over-force abort, the plausibility checks of the position
//! (tracking) and of the load cell (no contact, saturation, zero, lost force), and the safe stop
//! that holds where the brick was.
//!
//! Axis convention: x grows in the pressing direction, so the distance left is Δx = x_d − x_c
//! (the paper presses downward and writes Δx = x_c − x_d; the sign is the only difference).
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "schemars")]
extern crate alloc;
#[cfg(test)]
extern crate std;

mod adaptive;
mod any;
pub mod axis;
mod constant;
pub mod estimator;
mod feedback;
mod feedforward;
pub mod filter;
mod guard;
mod io;
pub mod noise;
mod packed;
mod params;
mod power;
mod predict;
#[cfg(feature = "serde")]
mod record;
#[cfg(feature = "serde")]
mod serde_nan;

pub use adaptive::{Adaptive, AdaptiveConfig, AdaptiveState};
pub use any::{AnyState, AnyStrategy, Method, UnknownMethod};
pub use constant::ConstantVelocity;
pub use feedback::Feedback;
pub use feedforward::FeedforwardPlayback;
pub use io::{Case, Command, Fault, Measurement, Output, PressState, Signal, Stage, Unreachable};
pub use params::{ParamError, PressConfig, PressParams};
pub use trowel_mortar::{MortarModel, Real};

/// A press strategy: immutable validated parameters in `self`, small `Copy` state outside.
pub trait PressStrategy<T: Real> {
    /// What the strategy carries from tick to tick: [`PressState`] itself, or a state that
    /// contains it (the adaptive strategy's estimator), readable through `AsRef`.
    type State: Copy + core::fmt::Debug + AsRef<PressState<T>> + AsMut<PressState<T>>;
    /// The state before the first tick: at rest, nothing commanded, not in contact.
    fn initial_state(&self) -> Self::State;
    /// One control tick (O(1), no allocation, no panic): reads `m`, advances `state`.
    fn step(&self, state: &mut Self::State, m: &Measurement<T>) -> Output<T>;
    /// The validated parameters (target x_d, limits, period) this strategy runs with.
    fn params(&self) -> &PressParams<T>;
    /// Whether F_d was out of reach (Eq. 10), asked after the press, outside the control loop:
    /// the report made at activation, unless the strategy has learned better since (the
    /// adaptive one judges again by the law its press identified).
    fn verdict(&self, state: &Self::State) -> Option<Unreachable<T>> {
        state.as_ref().unreachable
    }
}
