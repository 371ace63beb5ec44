//! The float abstraction shared by the no_std crates.

use core::fmt::{Debug, Display};
use num_traits::Float;

/// A float type the control core runs on: `f32` on a Cortex-M4F, `f64` on a PC.
///
/// `lit` converts an `f64` literal without a fallible `NumCast`, so hot paths hold no `unwrap`.
pub trait Real: Float + Debug + Display + Default + Send + Sync + 'static {
    /// Converts an `f64` constant to this type (rounding to nearest for `f32`).
    fn lit(x: f64) -> Self;
    /// Widens to `f64` for reporting.
    fn to_f64_lossless(self) -> f64;
}

impl Real for f32 {
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64_lossless(self) -> f64 {
        self as f64
    }
}

impl Real for f64 {
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64_lossless(self) -> f64 {
        self
    }
}
