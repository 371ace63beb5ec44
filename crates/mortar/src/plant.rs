//! Plant forms: a mortar model turned into something a simulator steps once per substep.
//!
//! * [`Algebraic`]: F = g(p, v) at every instant; a velocity drop lowers the force at once.
//! * [`Rate`]: dF = (∂g/∂p) dp, the form the paper's simulation assumes (Eq. 30): force only
//!   grows while the brick advances, so the peak force is the final force.
//! * [`Relaxing`]: a standard linear solid on the rate form: part of the force relaxes with a
//!   time constant all the time, so the peak comes at or before the end of the motion and a held
//!   brick sees its load fall toward an equilibrium, as wet mortar shows.

use crate::models::{finite, positive};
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
        let p_new = p.at_least(T::zero());
        let p_old = self.p_prev;
        if p_new <= T::zero() {
            self.force = T::zero();
        } else {
            let mid = (p_old + p_new) / T::lit(2.0);
            let df = self.model.dfdp(mid, v) * (p_new - p_old);
            self.force = (self.force + df).at_least(T::zero());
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

/// A standard linear solid built on a model's rate form: the force relaxes all the time, not
/// only at rest, so a press's peak force comes before or at the end of the motion, as wet mortar
/// shows under a brick that has stopped.
///
/// The stiffness ∂g/∂p splits into an elastic part k_e = ∂g/∂p(p, 0) and a rate part
/// k_v = ∂g/∂p(p, v) − k_e (for F = (a v + b) p: k_e = b, k_v = a v). An equilibrium spring
/// keeps a fraction ρ of the elastic part; a Maxwell arm carries the rest and relaxes with time
/// constant τ:
///
/// ```text
/// dF_eq = ρ k_e dp            dF_m = ((1 − ρ) k_e + k_v) dp − F_m / τ dt       F = F_eq + F_m
/// ```
///
/// For τ → ∞ this is the rate form of Eq. (30). Each substep is integrated exactly for a
/// constant velocity over it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relaxing<M, T> {
    model: M,
    tau: T,
    ratio: T,
    f_eq: T,
    f_m: T,
    p_prev: T,
    /// The substep (dt, 1 − e^{−dt/τ}) last used: the substep rarely changes, exp_m1 costs.
    gain: (T, T),
}

impl<T: Real, M: MortarModel<T>> Relaxing<M, T> {
    /// `tau` (s) > 0 is the relaxation time of the Maxwell arm and `ratio` ρ in [0, 1] the
    /// fraction of the elastic stiffness that never relaxes.
    pub fn new(model: M, tau: T, ratio: T) -> Result<Self, ModelError> {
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
            model,
            tau: positive("tau", tau)?,
            ratio,
            f_eq: T::zero(),
            f_m: T::zero(),
            p_prev: T::zero(),
            gain: (T::zero(), T::zero()),
        })
    }

    /// The model whose rates the springs follow.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Relaxation time τ, s.
    pub fn tau(&self) -> T {
        self.tau
    }

    /// Fraction ρ of the elastic stiffness that never relaxes.
    pub fn ratio(&self) -> T {
        self.ratio
    }
}

impl<T: Real, M: MortarModel<T>> MortarPlant<T> for Relaxing<M, T> {
    fn step(&mut self, p: T, v: T, dt: T) -> T {
        let p_new = p.at_least(T::zero());
        if p_new <= T::zero() {
            self.f_eq = T::zero();
            self.f_m = T::zero();
            self.p_prev = T::zero();
            return T::zero();
        }
        let dp = p_new - self.p_prev;
        let mid = (self.p_prev + p_new) / T::lit(2.0);
        let k_e = self.model.dfdp(mid, T::zero());
        let k_v = self.model.dfdp(mid, v) - k_e;
        let k_m = (T::one() - self.ratio) * k_e + k_v;
        self.f_eq = (self.f_eq + self.ratio * k_e * dp).at_least(T::zero());
        // dF_m/dt = k_m ṗ − F_m/τ with ṗ = dp/dt constant over the substep, solved exactly:
        // F_m(dt) = F_m e^{−dt/τ} + k_m ṗ τ (1 − e^{−dt/τ}).
        if dt > T::zero() {
            if dt != self.gain.0 {
                // 1 − e^{−dt/τ} through exp_m1: exact even when dt ≪ τ.
                self.gain = (dt, -(-dt / self.tau).exp_m1());
            }
            let gain = self.gain.1;
            self.f_m = self.f_m * (T::one() - gain) + k_m * (dp / dt) * self.tau * gain;
        } else {
            self.f_m = self.f_m + k_m * dp;
        }
        self.p_prev = p_new;
        self.force()
    }
    fn force(&self) -> T {
        (self.f_eq + self.f_m).at_least(T::zero())
    }
    fn reset(&mut self) {
        self.f_eq = T::zero();
        self.f_m = T::zero();
        self.p_prev = T::zero();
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
    fn the_standard_linear_solid_follows_its_closed_form() {
        // Pressing at constant v from rest: F_eq = ρ b v t and F_m = k_m v τ (1 − e^{−t/τ}) with
        // k_m = (1 − ρ) b + a v (constant for F = (a v + b) p). Then held: F_m decays as e^{−t/τ}.
        let m = Identified::<f64>::paper();
        let (tau, rho, v) = (0.8, 0.6, 2e-3);
        let mut plant = Relaxing::new(m, tau, rho).unwrap();
        let (dt, steps) = (1e-4, 9000);
        let mut p = 0.0;
        for _ in 0..steps {
            p += v * dt;
            plant.step(p, v, dt);
        }
        let t = steps as f64 * dt;
        let k_m = (1.0 - rho) * 3.25e3 + 3.05e5 * v;
        let ramp = rho * 3.25e3 * v * t + k_m * v * tau * (1.0 - (-t / tau).exp());
        assert!(
            (plant.force() - ramp).abs() < 1e-9 * ramp,
            "{} vs {ramp}",
            plant.force()
        );
        let f_eq = rho * 3.25e3 * v * t;
        let f_m = ramp - f_eq;
        for _ in 0..5000 {
            plant.step(p, 0.0, dt);
        }
        let held = f_eq + f_m * (-0.5f64 / tau).exp();
        assert!(
            (plant.force() - held).abs() < 1e-9 * held,
            "{} vs {held}",
            plant.force()
        );
        // τ → ∞ is the rate form of Eq. (30): the peak force is (a v + b) p.
        let mut stiff = Relaxing::new(m, 1e12, 0.0).unwrap();
        let mut p = 0.0;
        for _ in 0..steps {
            p += v * dt;
            stiff.step(p, v, dt);
        }
        assert!((stiff.force() - (3.05e5 * v + 3.25e3) * p).abs() < 1e-6);
        assert!(Relaxing::new(m, 0.5, 1.5).is_err());
        assert!(Relaxing::new(m, 0.0, 0.5).is_err());
    }
}
