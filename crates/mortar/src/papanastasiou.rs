//! A squeeze flow whose yield part fades below a speed, F = (a v + b (1 − e^(−v/v_y))) p: the
//! Papanastasiou regularisation of a Bingham law (Papanastasiou 1987, τ = τ_y (1 − e^(−m γ̇)) +
//! μ γ̇) written in the press's speed. Above a few v_y it is the identified law (Eq. 28); pressed
//! slower, the paste creeps instead of building its yield force, which Fig. 7's speeds (1-5 mm/s)
//! cannot see. [`Papanastasiou::matched`] fits it to an identified law over those speeds.

use crate::herschel_bulkley::{fig7_r_squared, FIG7_SPEEDS};
use crate::models::{finite, non_negative, positive};
use crate::{Identified, ModelError, MortarModel, Real};

/// F = (a v + b (1 − e^(−v/v_y))) p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Papanastasiou<T> {
    a: T,
    b: T,
    v_y: T,
}

impl<T: Real> Papanastasiou<T> {
    /// Validates a >= 0 (N·s/m²), b > 0 (N/m) and v_y > 0 (m/s).
    pub fn new(a: T, b: T, v_y: T) -> Result<Self, ModelError> {
        Ok(Self {
            a: non_negative("a", a)?,
            b: positive("b", b)?,
            v_y: positive("v_y", v_y)?,
        })
    }

    /// The law with yield speed `v_y` closest to `model`'s stiffness a v + b over Fig. 7's speeds
    /// (least squares on the five speeds, linear in a and b); an error when no a >= 0, b > 0 fits.
    pub fn matched(model: &Identified<T>, v_y: T) -> Result<Self, ModelError> {
        let v_y = positive("v_y", finite("v_y", v_y)?)?;
        // Normal equations of y = a v + b φ(v), φ = 1 − e^(−v/v_y).
        let (mut vv, mut vp, mut pp, mut vy, mut py) =
            (T::zero(), T::zero(), T::zero(), T::zero(), T::zero());
        for v in FIG7_SPEEDS {
            let v = T::lit(v);
            let phi = T::one() - (-v / v_y).exp();
            let y = model.a() * v + model.b();
            vv = vv + v * v;
            vp = vp + v * phi;
            pp = pp + phi * phi;
            vy = vy + v * y;
            py = py + phi * y;
        }
        let det = vv * pp - vp * vp;
        let a = (pp * vy - vp * py) / det;
        let b = (vv * py - vp * vy) / det;
        Self::new(a, b, v_y)
    }

    /// R² of this law's stiffness against `model`'s over Fig. 7's speeds: how well it
    /// reproduces the identification (Sec. 3.3).
    pub fn r_squared(&self, model: &Identified<T>) -> T {
        fig7_r_squared(model, |v| self.stiffness(v))
    }

    /// ∂F/∂p = a v + b (1 − e^(−v/v_y)) at speed `v` (m/s; zero at rest).
    #[inline]
    pub fn stiffness(&self, v: T) -> T {
        if v > T::zero() {
            self.a * v + self.b * (T::one() - (-v / self.v_y).exp())
        } else {
            T::zero()
        }
    }

    /// Rate coefficient a, N·s/m².
    pub fn a(&self) -> T {
        self.a
    }

    /// Yield stiffness b reached well above v_y, N/m.
    pub fn b(&self) -> T {
        self.b
    }

    /// Yield speed v_y, m/s: below it the yield part fades.
    pub fn v_y(&self) -> T {
        self.v_y
    }
}

impl<T: Real> MortarModel<T> for Papanastasiou<T> {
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
            (self.a + self.b * (-v / self.v_y).exp() / self.v_y) * p
        } else {
            T::zero()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_yield_speed_keeps_fig_7_and_loses_force_when_slow() {
        let id = Identified::<f64>::PAPER;
        let law = Papanastasiou::matched(&id, 0.25e-3).unwrap();
        // e^(−4) = 1.8 % of b is the largest departure from the line on 1-5 mm/s.
        assert!(law.r_squared(&id) > 0.995, "{}", law.r_squared(&id));
        // At 0.2 mm/s: φ = 1 − e^(−0.8) = 0.5507, against the line's full b.
        let expected =
            (law.a() * 0.2e-3 + law.b() * (1.0 - (-0.8f64).exp())) / (id.a() * 0.2e-3 + id.b());
        let slow = law.stiffness(0.2e-3) / id.dfdp(1e-3, 0.2e-3);
        assert!((slow - expected).abs() < 1e-12 && slow < 0.6, "{slow}");
        // A finite-difference check of ∂F/∂v.
        let (p, v, h) = (1.5e-3, 0.4e-3, 1e-10);
        let fd = (law.force(p, v + h) - law.force(p, v - h)) / (2.0 * h);
        assert!((law.dfdv(p, v) - fd).abs() < 1e-6 * fd.abs());
        assert!(Papanastasiou::new(1.0, 1.0, 0.0).is_err());
    }

    #[test]
    fn a_vanishing_yield_speed_is_the_identified_law() {
        let id = Identified::<f64>::PAPER;
        let law = Papanastasiou::matched(&id, 1e-9).unwrap();
        assert!((law.a() - id.a()).abs() < 1e-9 * id.a());
        assert!((law.b() - id.b()).abs() < 1e-9 * id.b());
    }
}
