//! Wet-mortar contact models for robotic bricklaying (Zhou et al. 2025, Sec. 2.1 and 3.3).
//!
//! A model gives the contact force F = g(p, v) of a brick pressed into mortar at penetration
//! `p` (m) and velocity `v` (m/s), with its partial derivatives (Eq. 1-3). The identified model
//! of the paper is F = (a v + b) p (Eq. 28), shipped as [`Identified::PAPER`].
//! Plant forms ([`plant`]) turn a model into something a simulator can step, and
//! [`identify`] fits linear-in-parameter models from streaming samples.
//!
//! Everything is `no_std`, allocation-free and generic over [`Real`] (`f32` or `f64`).
#![no_std]
// One `unsafe` block in the crate: the FPU square root of `Real::square_root` on Arm (real.rs).
#![deny(unsafe_code)]
#![warn(missing_docs)]

mod herschel_bulkley;
pub mod identify;
mod models;
mod papanastasiou;
pub mod plant;
mod real;

pub use herschel_bulkley::{HerschelBulkley, FIG7_SPEEDS, V_REF};
pub use models::{HuntCrossley, Identified, KelvinVoigt, LinearInParams, ModelError, MortarModel};
pub use papanastasiou::Papanastasiou;
pub use real::Real;
