//! The adaptive strategy's online mortar estimate. The controller knows from a hold test of the
//! mortar batch how wet mortar relaxes (a time constant τ, and a share ρ of its elastic
//! stiffness that never relaxes, found on one calibration brick: a standard linear solid); it
//! does not know a, b and ρ of the mortar under this brick. It fits them online to the integral
//! form of the law,
//!
//! ```text
//! F(t) = c₀ + a Ψ₁(t) + b_e Δp + b_m Ψ₂(t) + q Δp²,
//! dΨ₁ = v dp − Ψ₁ / τ dt,      dΨ₂ = dp − Ψ₂ / τ dt,
//! ```
//!
//! by recursive least squares with forgetting, from the identified model as its prior
//! (b_e = ρ b, b_m = (1 − ρ) b). The equilibrium and relaxing stiffnesses are fitted apart, so
//! a brick whose mortar keeps more or less of its stiffness than the hold test's batch (its own
//! ρ) is learned, not only its a and b. The stiffening q is not in the identified law: it is
//! how fast the equilibrium stiffness grows with penetration (b_e + 2 q Δp), zero for the
//! paper's mortar and positive for a law that stiffens as a Hunt-Crossley pⁿ with n > 1 does.
//! Its prior q₀ comes from the batch's loading test. A straight loading curve gives q₀ = 0, and
//! then q is neither estimated nor predicted with. A stiffening one lets the prediction of the
//! remaining rise know from activation on that the mortar is stiffer at the end of the press
//! than at its start, which a straight stiffness fitted to the press so far cannot. When the
//! loading test's power law is given (`power.rs`), Δp² becomes that law's shape g(Δp) beyond
//! its tangent at activation, and Ψ₁ weighs the motion by w(Δp) = (1 + Δp / p_a)ⁿ⁻¹
//! (dΨ₁ = v w dp − Ψ₁ / τ dt): the curvature falls along the press as the law's does. Without
//! relaxation and stiffening (τ = ∞, ρ = 1, b_m = q = 0) this is the rate form of Eq. (30):
//! F = c₀ + a ∫ v dp + b Δp. The force is
//! never differentiated: the regressors are integrals of the measured motion. A reading left
//! the load cell's filter and bus a while ago, so it is regressed on the regressors passed
//! through the same filter and delayed by the same time; the fitted law at the current
//! regressors is then the force now, ahead of the reading, without its noise and quantisation.
//!
//! Safeguards: the covariance never grows past the prior's, a sample updates only when the
//! brick has moved since the last update (excitation) and when its residual is within the gate
//! (outliers), and a, b_e, b_m and q stay within bounds around the prior (a bound that holds
//! one moves the others to their fit with it fixed there).

use crate::filter::Butterworth2;
use crate::packed::{self, Packed, DIAGONAL};
use crate::power::PowerShape;
use crate::predict::{ShapeAt, SolidForce, SolidLaw};
use crate::Real;
use trowel_mortar::identify::rls_prediction;

/// Capacity of the regressor delay line: the longest sensor delay the estimator can align, in
/// control ticks.
pub const DELAY_TICKS_MAX: usize = 15;
const RING: usize = DELAY_TICKS_MAX + 1;
/// Parameters: c₀, a, b_e, b_m, q.
const N: usize = packed::N;
/// Regressors passed through the filter and the delay line: Ψ₁, Δp, Ψ₂. The stiffening's
/// regressor is the square of the aligned Δp (or the power shape's g of it, as near a square). A delay commutes with squaring. At a constant
/// speed so does the second-order Butterworth, up to its discretisation: the filtered square
/// exceeds the square of the filtered Δp by v² (m₂ − m₁²), and for ω² / (s² + √2 ω s + ω²) the
/// impulse response's moments are m₁ = √2 / ω and m₂ = 2 / ω². The two differ only while the
/// brick accelerates, and squaring keeps the delay line and the filter states one regressor
/// shorter.
const R: usize = 3;
/// Where the covariance of b_e (parameter 2) and q (parameter 4) lives.
const B_E_Q: usize = packed::index(2, 4);
/// Consecutive outliers after which a residual counts as a change of the mortar, not a spike.
const OUTLIER_STREAK: u8 = 3;

/// What the estimator is told and allowed, derived once from the validated configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EstimatorSettings<T> {
    /// Forgetting factor per update λ and 1/λ.
    pub lambda: T,
    pub inv_lambda: T,
    /// a stays in [prior / bound, prior · bound], b_e in [prior / bound, prior b · bound] and
    /// b_m in [0, prior b · bound], where prior b = b_e + b_m.
    pub bound: T,
    /// q stays in [0, q_max], N/m².
    pub q_max: T,
    /// 1 / bound, so the lower bounds take no division per update.
    pub inv_bound: T,
    /// The prior a, b_e = ρ b, b_m = (1 − ρ) b and q₀.
    pub prior: [T; 4],
    /// The prior variances of c₀ (N²), a ((N·s/m²)²), b_e and b_m ((N/m)²) and q ((N/m²)²),
    /// before scaling by the noise.
    pub p0: [T; N],
    /// Residuals beyond this many standard deviations of the prediction are outliers.
    pub gate: T,
    /// The reading's noise variance the controller is told, N²: the least a press assumes.
    pub noise_var: T,
    /// Least change that makes a reading a new sample, N.
    pub fresh: T,
    /// Control ticks per load-cell sample.
    pub sample_ticks: u16,
    /// Least Δp between updates, m.
    pub min_excitation: T,
    /// Ticks between a sample leaving the filter and reaching the controller.
    pub delay_ticks: usize,
    /// The load cell's filter at the control rate, if it has one.
    pub filter: Option<Butterworth2<T>>,
    /// Time after activation before samples are used, s.
    pub settle: T,
    /// Largest plausible motion in one tick, m: a larger jump is a glitch, not integrated.
    pub max_step: T,
    /// Relaxation rate 1/τ (1/s, 0: none); the hold test's ρ lives on in the prior b_e, b_m.
    pub relax_rate: T,
    /// e^{−δt/τ} at the nominal period δt.
    pub decay: T,
    pub dt: T,
    /// The stiffening's power shape (`power.rs`), when the loading test found one: g(Δp) and a
    /// weighted Ψ₁ replace Δp² and the plain one.
    pub shape: Option<PowerShape<T>>,
    /// The prior covariance of b_e and q before scaling by the noise, N²/m³ (0 without a power
    /// shape).
    pub p0_be_q: T,
}

impl<T: Real> EstimatorSettings<T> {
    /// Whether a tick integrates the motion `dx` (m): within [`Self::max_step`], not a glitch.
    #[inline(always)]
    fn takes(&self, dx: T) -> bool {
        dx.abs() <= self.max_step
    }
}

/// The running estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize + Real",
        deserialize = "T: serde::Deserialize<'de> + Real"
    ))
)]
pub struct MortarEstimator<T> {
    /// [c₀ (N), a (N·s/m²), b_e (N/m), b_m (N/m), q (N/m²)].
    theta: [T; N],
    /// P, symmetric, as its upper triangle.
    p: Packed<T>,
    /// Ψ₁ (m²/s), Ψ₂ (m) and Δp (m) since activation.
    psi: [T; 3],
    /// The delay states of each regressor's pass through the settings' filter (its
    /// coefficients are the settings', not copied into every state).
    filter_z: [[T; 2]; R],
    ring: [[T; R]; RING],
    head: u8,
    /// The last reading taken as a sample, N (NaN before the first).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_nan"))]
    last_reading: T,
    last_update_dp: T,
    age: T,
    /// The regressors where the estimated force was highest, so the peak is re-evaluated with
    /// the latest a and b instead of ratcheting up on estimation noise.
    peak_at: [T; R],
    /// The stiffening's regressor there (Δp² without a power shape).
    #[cfg_attr(feature = "serde", serde(default))]
    peak_g: T,
    /// The power shape's viscous weight w and regressor g at the current Δp (1 and 0 without
    /// one, and unused).
    #[cfg_attr(feature = "serde", serde(default = "one"))]
    w: T,
    #[cfg_attr(feature = "serde", serde(default))]
    g: T,
    /// The power shape at the target, fixed at activation (none without a shape, and in a
    /// state saved before it was kept: the prediction then computes it each tick).
    #[cfg_attr(feature = "serde", serde(default))]
    target: Option<ShapeAt<T>>,
    /// The reading's noise variance this press assumes, N² (see [`Self::start`]).
    noise_var: T,
    updates: u32,
    rejected: u32,
    streak: u8,
    since_sample: u16,
}

impl<T: Real> MortarEstimator<T> {
    /// Unused until [`Self::start`].
    pub(crate) fn idle() -> Self {
        Self {
            theta: [T::zero(); N],
            p: [T::zero(); packed::LEN],
            psi: [T::zero(); 3],
            filter_z: [[T::zero(); 2]; R],
            ring: [[T::zero(); R]; RING],
            head: 0,
            last_reading: T::nan(),
            last_update_dp: T::zero(),
            age: T::zero(),
            peak_at: [T::zero(); R],
            peak_g: T::zero(),
            w: T::one(),
            g: T::zero(),
            target: None,
            noise_var: T::one(),
            updates: 0,
            rejected: 0,
            streak: 0,
            since_sample: 0,
        }
    }

    /// Starts at activation with the reading `f_act` (N), the settings' prior, the reading's
    /// noise variance `noise_var` (N²: the told one, or what the approach measured) and the
    /// `travel` left to the target x_d (m), where a power shape is fixed once.
    pub(crate) fn start(s: &EstimatorSettings<T>, f_act: T, noise_var: T, travel: T) -> Self {
        let rest = s.filter.map_or([T::zero(); 2], |f| f.rest(T::zero()));
        let mut e = Self {
            filter_z: [rest; R],
            last_reading: f_act,
            noise_var,
            target: s.shape.as_ref().map(|shape| ShapeAt::of(shape, travel)),
            ..Self::idle()
        };
        e.reset_to_prior(s, f_act);
        e
    }

    /// The prior estimate with c₀ = `c0` and the prior covariance. P is kept in units of the
    /// reading's noise variance (the covariance is σ² P), so the prior and the samples weigh
    /// what they are worth.
    fn reset_to_prior(&mut self, s: &EstimatorSettings<T>, c0: T) {
        self.theta = [c0, s.prior[0], s.prior[1], s.prior[2], s.prior[3]];
        let inv_noise = T::one() / self.noise_var;
        // In place: a restart mid-press runs on the hostile path, where the stack peaks.
        self.p = [T::zero(); packed::LEN];
        for i in 0..N {
            self.p[DIAGONAL[i]] = s.p0[i] * inv_noise;
        }
        self.p[B_E_Q] = s.p0_be_q * inv_noise;
    }

    /// The estimated a (N·s/m²), equilibrium stiffness b_e = ρ b and relaxing stiffness
    /// b_m = (1 − ρ) b (N/m).
    pub fn stiffness(&self) -> (T, T, T) {
        (self.theta[1], self.theta[2], self.theta[3])
    }

    /// The estimated stiffening q, N/m²: the equilibrium stiffness at Δp is b_e + q g'(Δp),
    /// b_e + 2 q Δp without a power shape.
    pub fn stiffening(&self) -> T {
        self.theta[4]
    }

    /// The estimated law the regulator predicts with: a, b_e, b_m and q, with the batch's
    /// relaxation rate.
    pub(crate) fn law<'a>(&'a self, s: &'a EstimatorSettings<T>) -> SolidLaw<'a, T> {
        let [_, a, b_e, b_m, q] = self.theta;
        SolidLaw::new([a, b_e, b_m, q], s.relax_rate, s.shape.as_ref())
            .with_target(self.target.as_ref())
    }

    /// The power shape where Case 1's cruise ends, `distance` (m) past the Δp the next
    /// [`Self::tick`] over `dx` (m) reaches: bit for bit the end the prediction computes after
    /// the tick, which it needs no estimate for. None without a shape. Not on the firmware
    /// (`adaptive.rs` says why).
    #[cfg(not(target_os = "none"))]
    #[inline]
    pub(crate) fn cruise_end(
        &self,
        s: &EstimatorSettings<T>,
        dx: T,
        distance: T,
    ) -> Option<ShapeAt<T>> {
        let dp = if s.takes(dx) {
            self.psi[2] + dx
        } else {
            self.psi[2]
        };
        s.shape
            .as_ref()
            .map(|shape| ShapeAt::of(shape, dp + distance))
    }

    /// The estimated force now, in parts: equilibrium and relaxing (N), and the Δp since
    /// activation (m) and the power shape's weight and regressor g there, that the prediction
    /// goes on from.
    pub(crate) fn parts(&self, s: &EstimatorSettings<T>) -> SolidForce<T> {
        let [c0, a, b_e, b_m, q] = self.theta;
        let [psi1, psi2, dp] = self.psi;
        SolidForce {
            eq: if s.shape.is_some() {
                c0 + b_e * dp + q * self.g
            } else {
                c0 + (b_e + q * dp) * dp
            },
            relaxing: a * psi1 + b_m * psi2,
            dp,
            w: self.w,
            g: self.g,
        }
    }

    /// The fitted force at activation c₀, N.
    pub(crate) fn intercept(&self) -> T {
        self.theta[0]
    }

    /// The estimated force now, N: the fitted law at the current regressors.
    #[cfg(test)]
    pub(crate) fn force(&self, s: &EstimatorSettings<T>) -> T {
        let f = self.parts(s);
        f.eq + f.relaxing
    }

    /// The highest force so far in this press by the latest estimate, N.
    pub fn peak(&self) -> T {
        rls_prediction(&self.theta, &phi(&self.peak_at, self.peak_g))
    }

    /// The reading's noise variance this press assumes, N².
    pub fn noise_var(&self) -> T {
        self.noise_var
    }

    /// Samples used and samples rejected as outliers.
    pub fn counts(&self) -> (u32, u32) {
        (self.updates, self.rejected)
    }

    /// One control tick: the brick moved `dx` (m) in `dt` (s) and the load cell reads `f_c` (N).
    /// Fixed work: one filter step per regressor, one RLS step at most, and with a power shape
    /// one weight for Ψ₁ and, when a filter or delay puts the update's Δp elsewhere, one for its
    /// g. Returns what the regulator needs of the estimate after it, [`Self::parts`] and
    /// [`Self::peak`], which the tick computes anyway.
    pub(crate) fn tick(
        &mut self,
        s: &EstimatorSettings<T>,
        dx: T,
        dt: T,
        f_c: T,
    ) -> (SolidForce<T>, T) {
        self.age = self.age + dt;
        if s.takes(dx) {
            // Exact for a constant speed over the tick: Ψ ← Ψ e^{−δt/τ} + rate τ (1 − e^{−δt/τ}),
            // which is Ψ + rate δt without relaxation.
            let (keep, gain) = if s.relax_rate > T::zero() {
                let decay = if dt == s.dt {
                    s.decay
                } else {
                    T::one() / (T::one() + dt * s.relax_rate)
                };
                (decay, (T::one() - decay) / s.relax_rate)
            } else {
                (T::one(), dt)
            };
            let v = dx / dt;
            self.psi[2] = self.psi[2] + dx;
            let v2_gain = if let Some(shape) = &s.shape {
                v * v * gain * self.advance_shape(shape)
            } else {
                v * v * gain
            };
            self.psi[0] = self.psi[0] * keep + v2_gain;
            self.psi[1] = self.psi[1] * keep + v * gain;
        }
        let regressors = [self.psi[0], self.psi[2], self.psi[1]];
        let mut aligned = regressors;
        if let Some(f) = &s.filter {
            for (k, z) in self.filter_z.iter_mut().enumerate() {
                aligned[k] = f.step_on(z, regressors[k]);
            }
        }
        // Masked: a state restored by serde may carry any head, and the step must not panic.
        let head = self.head as usize % RING;
        self.ring[head] = aligned;
        // Without a delay the sample is the one just stored: taken from the registers, since
        // reading it back from the ring stalls on the store (a wide load over narrow stores
        // does not forward).
        let past = if s.delay_ticks == 0 {
            aligned
        } else {
            self.ring[(head + RING - s.delay_ticks) % RING]
        };
        self.head = ((head + 1) % RING) as u8;
        // A new sample is a reading that changed by more than the compensation's tick-to-tick
        // jitter, or one sample period after the last: a sample that quantises to the value of
        // the one before is still a sample (skipping it would keep only the readings that just
        // jumped a quantisation level, and bias the fit upward on a rising force).
        self.since_sample = self.since_sample.saturating_add(1);
        let fresh =
            (f_c - self.last_reading).abs() > s.fresh || self.since_sample >= s.sample_ticks;
        if fresh {
            self.last_reading = f_c;
            self.since_sample = 0;
        }
        let moved = (past[1] - self.last_update_dp).abs() >= s.min_excitation;
        if fresh && moved && self.age >= s.settle {
            let g = match &s.shape {
                // A load cell without filter and delay aligns the Δp this tick shaped: its g.
                Some(_) if past[1] == self.psi[2] => self.g,
                Some(shape) => shaped_g(shape, past[1]),
                None => past[1] * past[1],
            };
            let phi = phi(&past, g);
            let predicted = rls_prediction(&self.theta, &phi);
            // The gate widens with what the estimate does not know yet (φᵀ P φ) and gives way
            // to a residual that persists: one wild reading is dropped, a real change is not.
            // P φ and the residual serve the gate and the update.
            let pphi = packed::p_phi(&self.p, &phi);
            let mut var = T::one();
            for i in 0..N {
                var = var + phi[i] * pphi[i];
            }
            let var = var * self.noise_var;
            let r = f_c - predicted;
            let within = r * r <= s.gate * s.gate * var;
            if within || self.streak >= OUTLIER_STREAK {
                self.streak = 0;
                packed::rls_update(
                    &mut self.theta,
                    &mut self.p,
                    s.lambda,
                    s.inv_lambda,
                    &phi,
                    &pphi,
                    r,
                );
                if !self.accept(s) {
                    self.restart(s, predicted, &phi);
                }
                self.last_update_dp = past[1];
                self.updates = self.updates.saturating_add(1);
            } else {
                self.rejected = self.rejected.saturating_add(1);
                self.streak += 1;
            }
        }
        let parts = self.parts(s);
        let peak = self.peak();
        if parts.eq + parts.relaxing > peak {
            self.peak_at = regressors;
            self.peak_g = if s.shape.is_some() {
                self.g
            } else {
                regressors[1] * regressors[1]
            };
            (parts, self.peak())
        } else {
            (parts, peak)
        }
    }

    /// The power shape's weight and regressor at the new Δp, and the weight's mean over the
    /// tick (the trapezoid's). Out of line on the firmware, as [`shaped_g`] is: a batch without
    /// a shape keeps the common tick's code and frame as they were. Inline elsewhere, for the
    /// reason [`PowerShape::w`] is.
    #[cfg_attr(target_os = "none", inline(never))]
    fn advance_shape(&mut self, shape: &PowerShape<T>) -> T {
        let w = shape.w(self.psi[2]);
        let mean = T::lit(0.5) * (self.w + w);
        self.w = w;
        self.g = shape.g(self.psi[2], w);
        mean
    }

    /// Restarts from the prior after an overflowed update, with c₀ set so that it predicts at
    /// `phi` what the estimate before the update did (`predicted`): the force does not jump.
    /// Out of line: only hostile inputs reach it, and it keeps the common tick's frame small.
    #[cold]
    #[inline(never)]
    fn restart(&mut self, s: &EstimatorSettings<T>, predicted: T, phi: &[T; N]) {
        let [a, b_e, b_m, q] = s.prior;
        let prior = rls_prediction(&[T::zero(), a, b_e, b_m, q], phi);
        let c0 = predicted - prior;
        self.reset_to_prior(s, if c0.is_finite() { c0 } else { T::zero() });
    }

    /// Keeps an update within the safeguards: a, b_e, b_m and q within bounds, the covariance no
    /// larger than the prior's on each axis (a congruence D P D keeps it positive
    /// semidefinite), and nothing non-finite: an update that overflowed (only hostile inputs
    /// make one) is reported by `false`, and the caller restarts the estimate from the prior:
    /// no copy of the last estimate is kept on the stack.
    fn accept(&mut self, s: &EstimatorSettings<T>) -> bool {
        let (theta, p) = (&mut self.theta, &mut self.p);
        // The bounds are [`bounds`]'s. Held by projection, not a plain clamp: the update moves the parameters together
        // (lowering b_e raises b_m where their regressors overlap), and keeping the others'
        // share of a move the bound undid lets the estimate run away, as it did on a brick that
        // relaxes faster than the batch (F_hat from 8 N to 15.6 N while the force fell).
        if project_all(theta, p, &bounds(s)) {
            clamp_to_bounds(theta, s);
        }
        // P is in units of the noise variance: its prior diagonal is p0 / σ². Compared as
        // σ² P_ii > p0, so the common update divides nothing.
        let mut scale = [T::one(); N];
        let mut capped = false;
        for i in 0..N {
            let covariance = p[DIAGONAL[i]] * self.noise_var;
            if covariance > s.p0[i] {
                scale[i] = (s.p0[i] / covariance).square_root();
                capped = true;
            }
        }
        // Scaling by ones changes no bit: skipped, as it is on most updates.
        if capped {
            packed::scale(p, &scale);
        }
        all_finite(theta, p)
    }
}

/// Whether every entry of θ and P is finite. x · 0 is ±0 for a finite x and NaN for an infinite
/// or NaN one, and a sum of ±0 is ±0, so the sum of the products is zero exactly when all are
/// finite: one multiply-accumulate per entry, where a test of each entry is a compare and a
/// branch (about 80 instructions for the 20 entries on the Cortex-M4F).
#[inline(always)]
fn all_finite<T: Real>(theta: &[T; N], p: &Packed<T>) -> bool {
    let mut zeros = T::zero();
    for &x in theta {
        zeros = zeros + x * T::zero();
    }
    for &x in p {
        zeros = zeros + x * T::zero();
    }
    zeros == T::zero()
}

/// The sample of the fitted law at the aligned regressors `r` = [Ψ₁, Δp, Ψ₂] and the
/// stiffening's regressor `g` there (Δp², or the power shape's): [1, Ψ₁, Δp, Ψ₂, g], for
/// θ = [c₀, a, b_e, b_m, q].
#[inline]
fn phi<T: Real>(r: &[T; R], g: T) -> [T; N] {
    [T::one(), r[0], r[1], r[2], g]
}

/// The power shape's regressor g at `dp`, m².
#[inline(never)]
fn shaped_g<T: Real>(shape: &PowerShape<T>, dp: T) -> T {
    shape.g(dp, shape.w(dp))
}

/// 1, serde's default for the weight of a state saved before the power shape.
#[cfg(feature = "serde")]
fn one<T: Real>() -> T {
    T::one()
}

/// The bounds of a, b_e, b_m and q (θ₁..θ₄). Each share of b may grow to the whole prior b
/// times the bound, so a brick that keeps more or relaxes more of its stiffness than the hold
/// test's calibration brick is learned; the relaxing share may fall to 0, the equilibrium one
/// to its prior / bound.
#[inline(always)]
fn bounds<T: Real>(s: &EstimatorSettings<T>) -> [(T, T); N - 1] {
    let b_max = (s.prior[1] + s.prior[2]) * s.bound;
    [
        (s.prior[0] * s.inv_bound, s.prior[0] * s.bound),
        (s.prior[1] * s.inv_bound, b_max),
        (T::zero(), b_max),
        (T::zero(), s.q_max),
    ]
}

/// [`project`] for θ₁..θ₄ in turn, written out so that each indexes P by constants; `true` when
/// any was held.
#[inline(always)]
fn project_all<T: Real>(theta: &mut [T; N], p: &Packed<T>, limits: &[(T, T); N - 1]) -> bool {
    let [l1, l2, l3, l4] = *limits;
    project(theta, p, 1, l1.0, l1.1)
        | project(theta, p, 2, l2.0, l2.1)
        | project(theta, p, 3, l3.0, l3.1)
        | project(theta, p, 4, l4.0, l4.1)
}

/// θ₁..θ₄ put back within their bounds after a projection: a later projection moves the
/// parameters an earlier one checked or held (P is not conditioned between them). Out of line
/// and from the settings again: most updates hold nothing, and the tick that does costs the
/// Cortex-M4F about 25 instructions less than with the bounds kept live across the projections.
#[cold]
#[inline(never)]
fn clamp_to_bounds<T: Real>(theta: &mut [T; N], s: &EstimatorSettings<T>) {
    clamp_within(theta, &bounds(s));
}

/// θ₁..θ₄ clamped to `limits`.
#[inline(always)]
fn clamp_within<T: Real>(theta: &mut [T; N], limits: &[(T, T); N - 1]) {
    for (k, &(low, high)) in limits.iter().enumerate() {
        theta[k + 1] = clamp(theta[k + 1], low, high);
    }
}

/// θ_c held to [`low`, `high`], and the other parameters moved by their regression on θ_c in
/// the covariance, P_ic / P_cc times the move: the fit of the others with θ_c fixed at the
/// bound (the estimate projection of a constrained Kalman filter). Nothing moves within bounds;
/// `true` when θ_c was held.
#[inline(always)]
fn project<T: Real>(theta: &mut [T; N], p: &Packed<T>, c: usize, low: T, high: T) -> bool {
    let held = clamp(theta[c], low, high);
    if held != theta[c] {
        let pcc = p[DIAGONAL[c]];
        if pcc > T::zero() {
            let d = (held - theta[c]) / pcc;
            for i in 0..N {
                if i != c {
                    theta[i] = theta[i] + p[packed::index(i, c)] * d;
                }
            }
        }
        theta[c] = held;
        true
    } else {
        false
    }
}

/// `x` held to [`low`, `high`] by compares and selects: on the Cortex-M4F `fmaxf` and `fminf` are
/// library calls of about 25 instructions each, and the update clamps five parameters. A NaN
/// passes through, and [`MortarEstimator::accept`]'s finiteness test then restarts the estimate.
#[inline]
fn clamp<T: Real>(x: T, low: T, high: T) -> T {
    if x < low {
        low
    } else if x > high {
        high
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The solution of A x = b by Gauss-Jordan elimination with partial pivoting.
    fn solve<const K: usize>(mut a: [[f64; K]; K], mut b: [f64; K]) -> [f64; K] {
        for col in 0..K {
            let pivot = (col..K)
                .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
                .unwrap();
            a.swap(col, pivot);
            b.swap(col, pivot);
            for row in 0..K {
                if row != col {
                    let f = a[row][col] / a[col][col];
                    for k in 0..K {
                        a[row][k] -= f * a[col][k];
                    }
                    b[row] -= f * b[col];
                }
            }
        }
        core::array::from_fn(|i| b[i] / a[i][i])
    }

    /// Data for θ = [c₀, a, b_e, b_m, q] with regressors that overlap, as Ψ₂ and Δp do: the rows,
    /// the ordinary fit θ̂ and P = (ΦᵀΦ)⁻¹, which is what RLS holds without forgetting.
    #[allow(clippy::type_complexity)]
    fn overlapping_fit() -> (std::vec::Vec<([f64; N], f64)>, [f64; N], [f64; packed::LEN]) {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let rows: std::vec::Vec<([f64; N], f64)> = (0..40)
            .map(|k| {
                let dp = 1e-3 * k as f64 / 40.0;
                let psi2 = 0.8 * dp + 2e-5 * uniform();
                let phi = [1.0, 1e-3 * uniform(), dp, psi2, dp * dp];
                let y = 0.5 + 1e3 * phi[1] + 900.0 * dp + 1.7e3 * psi2 + 2e5 * phi[4];
                (phi, y + 0.01 * (uniform() - 0.5))
            })
            .collect();
        let mut a = [[0.0; N]; N];
        let mut rhs = [0.0; N];
        for (phi, y) in &rows {
            for i in 0..N {
                rhs[i] += phi[i] * y;
                for j in 0..N {
                    a[i][j] += phi[i] * phi[j];
                }
            }
        }
        let theta_hat = solve(a, rhs);
        let mut p = [0.0; packed::LEN];
        for j in 0..N {
            let column = solve(a, core::array::from_fn(|i| (i == j) as u8 as f64));
            for i in j..N {
                p[packed::index(i, j)] = column[i];
            }
        }
        (rows, theta_hat, p)
    }

    #[test]
    fn a_held_parameter_moves_the_others_to_the_least_squares_fit_with_it_fixed() {
        // Holding b_e at a bound above θ̂ must give the least-squares fit of the other four
        // with b_e fixed there, solved here from their own normal equations: a plain clamp
        // would keep θ̂'s other four, which were fitted with b_e free.
        let (rows, theta_hat, p) = overlapping_fit();
        let c = 2;
        let held = theta_hat[c] + 50.0;
        let mut theta = theta_hat;
        project(&mut theta, &p, c, held, f64::INFINITY);

        let keep = [0usize, 1, 3, 4];
        let mut reduced = [[0.0; 4]; 4];
        let mut reduced_rhs = [0.0; 4];
        for (phi, y) in &rows {
            for (i, &ki) in keep.iter().enumerate() {
                reduced_rhs[i] += phi[ki] * (y - phi[c] * held);
                for (j, &kj) in keep.iter().enumerate() {
                    reduced[i][j] += phi[ki] * phi[kj];
                }
            }
        }
        let fixed = solve(reduced, reduced_rhs);
        assert_eq!(theta[c], held);
        for (i, &ki) in keep.iter().enumerate() {
            let scale = fixed[i].abs().max(1.0);
            assert!(
                (theta[ki] - fixed[i]).abs() <= 1e-6 * scale,
                "θ[{ki}] {} against the fixed-b_e fit {}",
                theta[ki],
                fixed[i]
            );
        }
        // Within its bounds nothing moves.
        let mut inside = theta_hat;
        project(&mut inside, &p, c, f64::NEG_INFINITY, f64::INFINITY);
        assert_eq!(inside, theta_hat);
    }

    #[test]
    fn the_finiteness_test_is_a_test_of_every_entry() {
        // Against `is_finite` entry by entry, in f64 and f32: each non-finite value in each of
        // the 20 places is caught, and finite extremes (the largest, the smallest subnormal,
        // −0) are not.
        fn each_place<T: Real>(values: &[T]) {
            for place in 0..N + packed::LEN {
                for &x in values {
                    let mut theta = [T::lit(0.5); N];
                    let mut p = [T::lit(-2.0); packed::LEN];
                    if place < N {
                        theta[place] = x;
                    } else {
                        p[place - N] = x;
                    }
                    let each = theta.iter().chain(&p).all(|v| v.is_finite());
                    assert_eq!(all_finite(&theta, &p), each, "{x} at {place}");
                }
            }
        }
        let (inf, nan) = (f64::INFINITY, f64::NAN);
        each_place(&[inf, -inf, nan, f64::MAX, -f64::MAX, 4.9e-324, -0.0, 1.0]);
        let (inf, nan) = (f32::INFINITY, f32::NAN);
        each_place(&[inf, -inf, nan, f32::MAX, -f32::MAX, 1e-45, -0.0, 1.0]);
    }

    #[test]
    fn bounds_held_one_after_another_all_hold() {
        // Holding b_e up moves b_m down, here below a floor set between where b_e's projection
        // puts it and θ̂'s value; holding b_m there moves b_e back down past its own floor (the
        // two overlap). Every parameter must end within its bounds.
        let (_, theta_hat, p) = overlapping_fit();
        let be_floor = theta_hat[2] + 50.0;
        let mut after_b_e = theta_hat;
        project(&mut after_b_e, &p, 2, be_floor, f64::INFINITY);
        assert!(
            after_b_e[3] < theta_hat[3],
            "b_m moves down with b_e held up"
        );
        let bm_floor = 0.5 * (after_b_e[3] + theta_hat[3]);
        let wide = (f64::NEG_INFINITY, f64::INFINITY);
        let limits = [
            wide,
            (be_floor, f64::INFINITY),
            (bm_floor, f64::INFINITY),
            wide,
        ];
        // What `accept` does: every projection, then the clamp.
        let mut theta = theta_hat;
        if project_all(&mut theta, &p, &limits) {
            clamp_within(&mut theta, &limits);
        }
        for (k, &(low, high)) in limits.iter().enumerate() {
            assert!(
                theta[k + 1] >= low && theta[k + 1] <= high,
                "θ[{}] = {} outside [{low}, {high}]",
                k + 1,
                theta[k + 1]
            );
        }
        // Projections alone leave b_e below its floor: the clamp after them is what holds it.
        let mut projected = theta_hat;
        assert!(project_all(&mut projected, &p, &limits));
        assert!(projected[2] < be_floor);
    }
}
