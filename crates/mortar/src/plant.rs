//! Plant forms: a mortar model turned into something a simulator steps once per substep.
//!
//! * [`Algebraic`]: F = g(p, v) at every instant; a velocity drop lowers the force at once.
//! * [`Rate`]: dF = (∂g/∂p) dp, the form the paper's simulation assumes (Eq. 30): force only
//!   grows while the brick advances, so the peak force is the final force.
//! * [`Relaxing`]: the rate form while the brick moves, and stress relaxation toward a fraction
//!   of the load once it stops, as wet mortar does under a held brick.

use crate::models::{finite, non_negative, positive};
use crate::{ModelError, MortarModel, Real};

/// A mortar plant that a simulator advances by substeps.
pub trait MortarPlant<T: Real> {
    /// Advances to penetration `p` (m) and velocity `v` (m/s) after `dt` (s) and returns the
    /// contact force in N.
    fn step(&mut self, p: T, v: T, dt: T) -> T;
    /// The contact force after the last step, in N.
    fn force(&self) -> T;
    /// Returns to the unloaded state before a new brick.
    fn reset(&mut self);
}

/// F = g(p, v): the model evaluated at the current state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Algebraic<M, T> {
    /// The mortar model.
    pub model: M,
    force: T,
}

impl<T: Real, M: MortarModel<T>> Algebraic<M, T> {
    /// An unloaded algebraic plant.
    pub fn new(model: M) -> Self {
        Self {
            model,
            force: T::zero(),
        }
    }
}

impl<T: Real, M: MortarModel<T>> MortarPlant<T> for Algebraic<M, T> {
    fn step(&mut self, p: T, v: T, _dt: T) -> T {
        self.force = self.model.force(p, v);
        self.force
    }
    fn force(&self) -> T {
        self.force
    }
    fn reset(&mut self) {
        self.force = T::zero();
    }
}

/// dF = (∂g/∂p) dp (Eq. 30): the force accumulates the stiffness seen at each increment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rate<M, T> {
    /// The mortar model.
    pub model: M,
    force: T,
    p_prev: T,
}

impl<T: Real, M: MortarModel<T>> Rate<M, T> {
    /// An unloaded rate-form plant.
    pub fn new(model: M) -> Self {
        Self {
            model,
            force: T::zero(),
            p_prev: T::zero(),
        }
    }

    /// The increment from `p_prev` to `p`, with ∂g/∂p taken at the midpoint (second order).
    #[inline]
    fn advance(&mut self, p: T, v: T) {
        let p_new = p.max(T::zero());
        let p_old = self.p_prev;
        if p_new <= T::zero() {
            self.force = T::zero();
        } else {
            let mid = (p_old + p_new) / T::lit(2.0);
            let df = self.model.dfdp(mid, v) * (p_new - p_old);
            self.force = (self.force + df).max(T::zero());
        }
        self.p_prev = p_new;
    }
}

impl<T: Real, M: MortarModel<T>> MortarPlant<T> for Rate<M, T> {
    fn step(&mut self, p: T, v: T, _dt: T) -> T {
        self.advance(p, v);
        self.force
    }
    fn force(&self) -> T {
        self.force
    }
    fn reset(&mut self) {
        self.force = T::zero();
        self.p_prev = T::zero();
    }
}

/// The rate form while moving; at rest the force relaxes as F = F_stop (ρ + (1 − ρ) e^{−t/τ}).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relaxing<M, T> {
    rate: Rate<M, T>,
    tau: T,
    ratio: T,
    v_rest: T,
    floor: T,
}

impl<T: Real, M: MortarModel<T>> Relaxing<M, T> {
    /// `tau` (s) > 0 is the relaxation time constant, `ratio` in [0, 1] the fraction of the
    /// load that remains for ever, and the brick counts as at rest below `v_rest` (m/s).
    pub fn new(model: M, tau: T, ratio: T, v_rest: T) -> Result<Self, ModelError> {
        let ratio = finite("ratio", ratio)?;
        if !(ratio >= T::zero() && ratio <= T::one()) {
            return Err(ModelError::OutOfRange {
                field: "ratio",
                value: ratio.to_f64_lossless(),
                low: 0.0,
                high: 1.0,
            });
        }
        Ok(Self {
            rate: Rate::new(model),
            tau: positive("tau", tau)?,
            ratio,
            v_rest: non_negative("v_rest", v_rest)?,
            floor: T::zero(),
        })
    }
}

impl<T: Real, M: MortarModel<T>> MortarPlant<T> for Relaxing<M, T> {
    fn step(&mut self, p: T, v: T, dt: T) -> T {
        if v.abs() > self.v_rest {
            self.rate.advance(p, v);
            self.floor = self.ratio * self.rate.force;
        } else {
            // Exact exponential decay of the relaxing part over this substep.
            let decay = (-dt / self.tau).exp();
            self.rate.force = self.floor + (self.rate.force - self.floor) * decay;
            self.rate.p_prev = p.max(T::zero());
        }
        self.rate.force
    }
    fn force(&self) -> T {
        self.rate.force
    }
    fn reset(&mut self) {
        self.rate.reset();
        self.floor = T::zero();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Identified;

    #[test]
    fn rate_form_at_constant_velocity_equals_algebraic_form() {
        // At constant v, ∫(a v + b) dp = (a v + b) p exactly: the two forms must agree.
        let m = Identified::<f64>::paper();
        let (mut rate, mut alg) = (Rate::new(m), Algebraic::new(m));
        let (v, dt) = (2e-3, 1e-4);
        let mut p = 0.0;
        for _ in 0..9000 {
            p += v * dt;
            rate.step(p, v, dt);
            alg.step(p, v, dt);
        }
        assert!((rate.force() - alg.force()).abs() < 1e-9);
        assert!((alg.force() - (3.05e5 * v + 3.25e3) * p).abs() < 1e-12);
    }

    #[test]
    fn rate_form_keeps_the_force_when_the_brick_decelerates() {
        // The algebraic form loses a·Δv·p when the brick slows; the rate form keeps it.
        let m = Identified::<f64>::paper();
        let (mut rate, mut alg) = (Rate::new(m), Algebraic::new(m));
        rate.step(1e-3, 5e-3, 1e-3);
        alg.step(1e-3, 5e-3, 1e-3);
        let f_rate = rate.step(1e-3, 0.0, 1e-3);
        let f_alg = alg.step(1e-3, 0.0, 1e-3);
        assert!((f_rate - (3.05e5 * 5e-3 + 3.25e3) * 1e-3).abs() < 1e-12);
        assert!((f_alg - 3.25).abs() < 1e-12);
    }

    #[test]
    fn relaxation_follows_the_exponential() {
        let m = Identified::<f64>::paper();
        let mut plant = Relaxing::new(m, 0.5, 0.6, 1e-6).unwrap();
        let f0 = plant.step(1.8e-3, 1e-3, 1e-3);
        let dt = 1e-3;
        for _ in 0..500 {
            plant.step(1.8e-3, 0.0, dt);
        }
        let expected = f0 * (0.6 + 0.4 * (-1.0f64).exp());
        assert!(
            (plant.force() - expected).abs() < 1e-9 * f0,
            "{} vs {expected}",
            plant.force()
        );
        assert!(Relaxing::new(m, 0.5, 1.5, 0.0).is_err());
    }
}
