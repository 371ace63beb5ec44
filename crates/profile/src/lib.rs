//! Press profiles and the peak-force estimate F_hat (Zhou et al. 2025, Sec. 2.1-2.2, Eq. 5-12).
//!
//! A press starts at first contact with velocity v0 and must stop exactly at the target. The
//! paper parameterises it as a multi-stage trapezoid ([`TrapezoidProfile`], Eq. 8): v0 -> v_s
//! at ±A_m, cruise, v_s -> 0 at A_m. Over a profile the peak force is estimated by the
//! rate-form integral F_hat = ∫ ∂g/∂p · v dt ([`f_hat`], Eq. 5, 31). The reachable range of
//! peak force is [h_f(v_min), h_f(v_s,max)] ([`reachability`], Eq. 6, 7, 10) and the
//! feedforward profile for a desired force is a bracketed root of h_f ([`feedforward`], Eq. 11-12).
//!
//! Everything is `no_std`, allocation-free, generic over `f32`/`f64`, and every iteration has a
//! fixed cap.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(test)]
extern crate std;

mod error;
mod f_hat;
mod feedforward;
mod limits;
mod phase;
mod reach;
mod trapezoid;

pub use error::ProfileError;
pub use f_hat::{f_hat, f_hat_phase, GL_ORDER};
pub use feedforward::{feedforward, Feedforward, FEEDFORWARD_MAX_ITERATIONS};
pub use limits::PressLimits;
pub use phase::{Phase, Sample};
pub use reach::{reachability, reachability_by, Reach, Travel, PAPER_GAP, PAPER_THICKNESS};
pub use trapezoid::{Shape, TrapezoidProfile};
pub use trowel_mortar::{MortarModel, Real};
