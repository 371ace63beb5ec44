//! The load cell's anti-aliasing low-pass as the controller knows it from the datasheet: a
//! second-order Butterworth, discretised by the bilinear transform with pre-warping at the rate
//! it is stepped. The adaptive strategy passes its regressors through the same filter, so a
//! filtered reading and its regressors keep the same linear relation.

use crate::Real;

/// A second-order Butterworth low-pass (transposed direct form II).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Butterworth2<T> {
    b: [T; 3],
    a: [T; 2],
    z: [T; 2],
}

impl<T: Real> Butterworth2<T> {
    /// Cut-off `cutoff_hz` when stepped at `rate_hz`; needs 0 < cutoff < rate / 2 (checked by
    /// the caller's parameter validation).
    pub fn new(cutoff_hz: T, rate_hz: T) -> Self {
        let k = (T::lit(core::f64::consts::PI) * cutoff_hz / rate_hz).tan_first_quadrant();
        let sqrt2 = T::lit(core::f64::consts::SQRT_2);
        let norm = T::one() / (T::one() + sqrt2 * k + k * k);
        let b0 = k * k * norm;
        Self {
            b: [b0, T::lit(2.0) * b0, b0],
            a: [
                T::lit(2.0) * (k * k - T::one()) * norm,
                (T::one() - sqrt2 * k + k * k) * norm,
            ],
            z: [T::zero(); 2],
        }
    }

    /// Puts the filter at rest on a constant input `x` (its output is then `x`).
    pub fn settle(&mut self, x: T) {
        self.z = self.rest(x);
    }

    /// One step: the output for input `x`.
    #[inline]
    pub fn step(&mut self, x: T) -> T {
        let mut z = self.z;
        let y = self.step_on(&mut z, x);
        self.z = z;
        y
    }

    /// The delay states at rest on a constant input `x`, for [`Self::step_on`].
    pub fn rest(&self, x: T) -> [T; 2] {
        [x * (T::one() - self.b[0]), x * (self.b[2] - self.a[1])]
    }

    /// One step of this filter's coefficients on delay states `z` kept elsewhere: several
    /// signals through one filter share its coefficients (the adaptive estimator's regressors).
    #[inline]
    pub fn step_on(&self, z: &mut [T; 2], x: T) -> T {
        let y = self.b[0] * x + z[0];
        z[0] = self.b[1] * x - self.a[0] * y + z[1];
        z[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_has_the_butterworth_magnitude() {
        // |H(j ω_c)| = 1/√2 at the cut-off (pre-warping makes it exact), 1 at DC: measured on sines
        // at 1 kHz after the transient.
        let gain = |f_hz: f64| {
            let mut bw = Butterworth2::new(50.0, 1000.0);
            let mut peak: f64 = 0.0;
            for k in 0..4000 {
                let y = bw.step((core::f64::consts::TAU * f_hz * k as f64 / 1000.0).sin());
                if k > 2000 {
                    peak = peak.max(y.abs());
                }
            }
            peak
        };
        assert!((gain(0.5) - 1.0).abs() < 1e-3);
        assert!((gain(50.0) - core::f64::consts::FRAC_1_SQRT_2).abs() < 2e-3);
        // Pre-warped bilinear: the analog |H(j 2π f)| = 1/√(1 + (f/fc)⁴) holds at fc exactly and
        // to a few per cent one octave above.
        assert!((gain(100.0) - 1.0 / 17f64.sqrt()).abs() < 0.02);
        let mut bw = Butterworth2::<f32>::new(50.0, 1000.0);
        bw.settle(3.0);
        // At rest on 3: every later output is 3, which checks both delay states, not only the
        // first output's.
        for _ in 0..50 {
            assert!((bw.step(3.0) - 3.0).abs() < 1e-5);
        }
    }
}
