//! A squeeze flow with a power-law rate term, F = (b_y + k (v / v_ref)^m) p: the yield part b_y
//! and the Herschel-Bulkley viscous part. For m = 1 it is the identified law (Eq. 28) with
//! b_y = b and k = a v_ref; for m < 1 the force falls faster than linearly as the press slows,
//! which the paper's speeds (Fig. 7, 1-5 mm/s) cannot see. [`HerschelBulkley::matched`] fits it
//! to an identified law over those speeds, so a plant can differ from the controller's model
//! only where the identification had no data.

use crate::models::{finite, non_negative, positive};
use crate::{Identified, ModelError, MortarModel, Real};

/// The reference speed of the rate term, m/s (1 mm/s, the paper's slowest identified press).
pub const V_REF: f64 = 1e-3;

/// Fig. 7's pressing speeds, m/s: the identification's data.
pub const FIG7_SPEEDS: [f64; 5] = [1e-3, 2e-3, 3e-3, 4e-3, 5e-3];

/// R² of a stiffness law `s(v)` against `model`'s a v + b over Fig. 7's speeds: how well a
/// plant law reproduces the identification (Sec. 3.3).
pub(crate) fn fig7_r_squared<T: Real>(model: &Identified<T>, s: impl Fn(T) -> T) -> T {
    let n = T::lit(FIG7_SPEEDS.len() as f64);
    let line = |v: T| model.a() * v + model.b();
    let mean = FIG7_SPEEDS
        .iter()
        .fold(T::zero(), |acc, &v| acc + line(T::lit(v)))
        / n;
    let (mut ss_res, mut ss_tot) = (T::zero(), T::zero());
    for v in FIG7_SPEEDS {
        let v = T::lit(v);
        ss_res = ss_res + (line(v) - s(v)).powi(2);
        ss_tot = ss_tot + (line(v) - mean).powi(2);
    }
    T::one() - ss_res / ss_tot
}

/// F = (b_y + k (v / v_ref)^m) p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HerschelBulkley<T> {
    b_y: T,
    k: T,
    m: T,
}

impl<T: Real> HerschelBulkley<T> {
    /// Validates b_y >= 0 (N/m), k > 0 (N/m) and 0 < m <= 1.
    pub fn new(b_y: T, k: T, m: T) -> Result<Self, ModelError> {
        let m = finite("m", m)?;
        if !(m > T::zero() && m <= T::one()) {
            return Err(ModelError::OutOfRange {
                field: "m",
                value: m.to_f64_lossless(),
                low: 0.0,
                high: 1.0,
            });
        }
        Ok(Self {
            b_y: non_negative("b_y", b_y)?,
            k: positive("k", k)?,
            m,
        })
    }

    /// The law with exponent `m` closest to `model`'s stiffness a v + b over Fig. 7's speeds
    /// (least squares on the five speeds); an error when no yield part b_y >= 0 fits.
    pub fn matched(model: &Identified<T>, m: T) -> Result<Self, ModelError> {
        let m = finite("m", m)?;
        let n = T::lit(FIG7_SPEEDS.len() as f64);
        let (mut sx, mut sy, mut sxx, mut sxy) = (T::zero(), T::zero(), T::zero(), T::zero());
        for v in FIG7_SPEEDS {
            let v = T::lit(v);
            let x = (v / T::lit(V_REF)).powf(m);
            let y = model.a() * v + model.b();
            sx = sx + x;
            sy = sy + y;
            sxx = sxx + x * x;
            sxy = sxy + x * y;
        }
        let k = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        let b_y = (sy - k * sx) / n;
        Self::new(b_y, k, m)
    }

    /// R² of this law's stiffness against `model`'s over Fig. 7's speeds: how well it
    /// reproduces the identification (Sec. 3.3).
    pub fn r_squared(&self, model: &Identified<T>) -> T {
        fig7_r_squared(model, |v| self.stiffness(v))
    }

    /// ∂F/∂p = b_y + k (v / v_ref)^m at speed `v` (m/s; a speed ≤ 0 leaves the yield part).
    #[inline]
    pub fn stiffness(&self, v: T) -> T {
        if v > T::zero() {
            self.b_y + self.k * (v / T::lit(V_REF)).powf(self.m)
        } else {
            self.b_y
        }
    }

    /// Yield part b_y, N/m.
    pub fn b_y(&self) -> T {
        self.b_y
    }

    /// Rate coefficient k at v_ref, N/m.
    pub fn k(&self) -> T {
        self.k
    }

    /// Rate exponent m, in (0, 1].
    pub fn m(&self) -> T {
        self.m
    }
}

impl<T: Real> MortarModel<T> for HerschelBulkley<T> {
    #[inline]
    fn force(&self, p: T, v: T) -> T {
        if p > T::zero() {
            self.stiffness(v) * p
        } else {
            T::zero()
        }
    }
    #[inline]
    fn dfdp(&self, _p: T, v: T) -> T {
        self.stiffness(v)
    }
    #[inline]
    fn dfdv(&self, p: T, v: T) -> T {
        if p > T::zero() && v > T::zero() {
            self.k * self.m * (v / T::lit(V_REF)).powf(self.m - T::one()) / T::lit(V_REF) * p
        } else {
            T::zero()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn m_one_is_the_identified_law() {
        let id = Identified::<f64>::PAPER;
        let hb = HerschelBulkley::matched(&id, 1.0).unwrap();
        assert!((hb.b_y() - id.b()).abs() < 1e-9 * id.b());
        assert!((hb.k() - id.a() * V_REF).abs() < 1e-9 * id.b());
        assert!((hb.r_squared(&id) - 1.0).abs() < 1e-12);
        for v in [0.2e-3, 1e-3, 8e-3] {
            assert!((hb.force(1e-3, v) - id.force(1e-3, v)).abs() < 1e-9);
        }
    }

    #[test]
    fn a_lower_exponent_keeps_fig_7_and_loses_force_when_slow() {
        let id = Identified::<f64>::PAPER;
        let hb = HerschelBulkley::matched(&id, 0.7).unwrap();
        assert!(hb.r_squared(&id) >= 0.995, "{}", hb.r_squared(&id));
        // Below the identified speeds it is softer than the linear law: 94.4 % of it at
        // 0.2 mm/s (least squares of b_y + k x on x = v^0.7 over 1-5 mm/s, by hand).
        let slow = hb.force(1e-3, 0.2e-3) / id.force(1e-3, 0.2e-3);
        assert!((slow - 0.944).abs() < 0.001, "{slow}");
        // A lower exponent loses more when slow but no longer reproduces Fig. 7's line.
        assert!(HerschelBulkley::matched(&id, 0.3).unwrap().r_squared(&id) < 0.98);
        // A finite-difference check of ∂F/∂v.
        let (p, v, h) = (1.5e-3, 2e-3, 1e-9);
        let fd = (hb.force(p, v + h) - hb.force(p, v - h)) / (2.0 * h);
        assert!((hb.dfdv(p, v) - fd).abs() < 1e-6 * fd.abs());
        // Too low an exponent needs a negative yield part.
        assert!(HerschelBulkley::matched(&id, 0.05).is_err());
        assert!(HerschelBulkley::new(1.0, 1.0, 1.5).is_err());
    }
}
