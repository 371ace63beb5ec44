//! Mortar force models F = g(p, v) (Eq. 1-3, 28) and their validated parameters.

use crate::Real;
use core::fmt;

/// A mortar contact model F = g_s(p, v) (Eq. 2) with its partial derivatives (Eq. 3).
///
/// `p` is the penetration in m (zero at first contact, positive into the mortar) and `v` the
/// pressing velocity in m/s. Every model returns zero force at `p <= 0`.
pub trait MortarModel<T: Real> {
    /// Contact force g(p, v) in N.
    fn force(&self, p: T, v: T) -> T;
    /// Partial derivative ∂g/∂p in N/m (Eq. 3).
    fn dfdp(&self, p: T, v: T) -> T;
    /// Partial derivative ∂g/∂v in N·s/m (Eq. 3).
    fn dfdv(&self, p: T, v: T) -> T;

    /// Closed form of ∫ ∂g/∂p · v dt over a phase of constant acceleration `accel` that starts
    /// at penetration `p0` with velocity `v0` and lasts `duration` (the rate-form increment of
    /// Eq. 30-31); `None` where the model has none, and the caller uses quadrature instead.
    #[inline]
    fn rate_integral_closed_form(&self, _p0: T, _v0: T, _accel: T, _duration: T) -> Option<T> {
        None
    }

    /// Penetration at which the model gives force `f` at velocity `v`, so a controller can place
    /// itself on the model from a force reading. The default brackets and bisects with a fixed
    /// cap of 64 + 64 iterations; `None` if `f` is not finite or no penetration up to 1 km gives it.
    fn penetration(&self, f: T, v: T) -> Option<T> {
        if !(f.is_finite() && v.is_finite()) {
            return None;
        }
        if f <= T::zero() {
            return Some(T::zero());
        }
        let two = T::lit(2.0);
        let mut hi = T::lit(1e-6);
        let mut bracketed = false;
        for _ in 0..64 {
            if self.force(hi, v) >= f {
                bracketed = true;
                break;
            }
            hi = hi * two;
            if hi > T::lit(1e3) {
                break;
            }
        }
        if !bracketed {
            return None;
        }
        let mut lo = T::zero();
        for _ in 0..64 {
            let mid = (lo + hi) / two;
            if mid <= lo || mid >= hi {
                break;
            }
            if self.force(mid, v) < f {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some((lo + hi) / two)
    }
}

/// A model that is linear in `N` of its parameters, F = φ(p, v)ᵀ θ, so it can be identified by
/// least squares (Sec. 3.3). Parameters that enter non-linearly (the Hunt-Crossley exponent)
/// stay those of `self`.
pub trait LinearInParams<T: Real, const N: usize>: Sized {
    /// The regressor φ(p, v), so that `force(p, v) = φ · θ` for `p > 0`.
    fn regressor(&self, p: T, v: T) -> [T; N];
    /// The linear parameters θ of this model, in the order of [`Self::regressor`].
    fn params(&self) -> [T; N];
    /// This model with its linear parameters replaced by `theta`, validated.
    fn with_params(&self, theta: [T; N]) -> Result<Self, ModelError>;
}

/// Why a set of model parameters was rejected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelError {
    /// A parameter was NaN or infinite.
    NonFinite(&'static str),
    /// A parameter that must be positive was not.
    NonPositive {
        /// The parameter's name.
        field: &'static str,
        /// Its value, in SI units.
        value: f64,
    },
    /// A parameter that must be non-negative was negative.
    Negative {
        /// The parameter's name.
        field: &'static str,
        /// Its value, in SI units.
        value: f64,
    },
    /// A parameter was outside its admissible interval.
    OutOfRange {
        /// The parameter's name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Lowest admissible value.
        low: f64,
        /// Highest admissible value.
        high: f64,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NonFinite(field) => write!(f, "mortar parameter `{field}` is not finite"),
            Self::NonPositive { field, value } => {
                write!(f, "mortar parameter `{field}` must be > 0, got {value}")
            }
            Self::Negative { field, value } => {
                write!(f, "mortar parameter `{field}` must be >= 0, got {value}")
            }
            Self::OutOfRange {
                field,
                value,
                low,
                high,
            } => write!(
                f,
                "mortar parameter `{field}` must lie in [{low}, {high}], got {value}"
            ),
        }
    }
}

impl core::error::Error for ModelError {}

pub(crate) fn finite<T: Real>(field: &'static str, x: T) -> Result<T, ModelError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ModelError::NonFinite(field))
    }
}

pub(crate) fn positive<T: Real>(field: &'static str, x: T) -> Result<T, ModelError> {
    finite(field, x)?;
    if x > T::zero() {
        Ok(x)
    } else {
        Err(ModelError::NonPositive {
            field,
            value: x.to_f64_lossless(),
        })
    }
}

pub(crate) fn non_negative<T: Real>(field: &'static str, x: T) -> Result<T, ModelError> {
    finite(field, x)?;
    if x >= T::zero() {
        Ok(x)
    } else {
        Err(ModelError::Negative {
            field,
            value: x.to_f64_lossless(),
        })
    }
}

/// ∫ v² dt over a phase whose velocity runs linearly from `v0` to `v1` in `duration`.
#[inline(always)]
fn integral_v_squared<T: Real>(v0: T, v1: T, duration: T) -> T {
    duration * (v0 * v0 + v0 * v1 + v1 * v1) * T::lit(1.0 / 3.0)
}

/// The paper's identified mortar model F = (a v + b) p (Eq. 28); fields are private so every
/// instance went through [`Identified::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Identified<T> {
    a: T,
    b: T,
}

impl Identified<f64> {
    /// The paper's identified values (Sec. 3.3, Eq. 28), in SI units.
    pub const PAPER: Self = Self {
        a: 3.05e5,
        b: 3.25e3,
    };
}

impl<T: Real> Identified<T> {
    /// Validates a >= 0 and b > 0, both finite.
    pub fn new(a: T, b: T) -> Result<Self, ModelError> {
        Ok(Self {
            a: non_negative("a", a)?,
            b: positive("b", b)?,
        })
    }

    /// The paper's identified values (Eq. 28) in this float type.
    pub fn paper() -> Self {
        Self {
            a: T::lit(Identified::PAPER.a),
            b: T::lit(Identified::PAPER.b),
        }
    }

    /// Viscous coefficient a in N·s/m² (paper: 0.305 N·s/mm² = 3.05e5 N·s/m²).
    pub fn a(&self) -> T {
        self.a
    }

    /// Stiffness coefficient b in N/m (paper: 3.25 N/mm = 3.25e3 N/m).
    pub fn b(&self) -> T {
        self.b
    }
}

impl<T: Real> MortarModel<T> for Identified<T> {
    #[inline]
    fn force(&self, p: T, v: T) -> T {
        if p > T::zero() {
            (self.a * v + self.b) * p
        } else {
            T::zero()
        }
    }
    #[inline]
    fn dfdp(&self, _p: T, v: T) -> T {
        self.a * v + self.b
    }
    #[inline]
    fn dfdv(&self, p: T, _v: T) -> T {
        self.a * p.at_least(T::zero())
    }
    /// Eq. (31) per phase: b Δp + a ∫ v² dt, exact for a linear velocity ramp.
    #[inline]
    fn rate_integral_closed_form(&self, _p0: T, v0: T, accel: T, duration: T) -> Option<T> {
        let v1 = v0 + accel * duration;
        let dp = duration * (v0 + v1) * T::lit(0.5);
        Some(self.b * dp + self.a * integral_v_squared(v0, v1, duration))
    }
    #[inline]
    fn penetration(&self, f: T, v: T) -> Option<T> {
        let k = self.a * v + self.b;
        if f.is_finite() && k > T::zero() {
            Some((f / k).at_least(T::zero()))
        } else {
            None
        }
    }
}

impl<T: Real> LinearInParams<T, 2> for Identified<T> {
    fn regressor(&self, p: T, v: T) -> [T; 2] {
        [v * p, p]
    }
    fn params(&self) -> [T; 2] {
        [self.a, self.b]
    }
    fn with_params(&self, theta: [T; 2]) -> Result<Self, ModelError> {
        Self::new(theta[0], theta[1])
    }
}

/// A Hunt-Crossley-type nonlinear model F = (k + c v) pⁿ, for robustness studies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HuntCrossley<T> {
    k: T,
    c: T,
    n: T,
}

impl<T: Real> HuntCrossley<T> {
    /// Validates k > 0, c >= 0 and 1 <= n <= 3.
    pub fn new(k: T, c: T, n: T) -> Result<Self, ModelError> {
        let n = finite("n", n)?;
        if !(n >= T::one() && n <= T::lit(3.0)) {
            return Err(ModelError::OutOfRange {
                field: "n",
                value: n.to_f64_lossless(),
                low: 1.0,
                high: 3.0,
            });
        }
        Ok(Self {
            k: positive("k", k)?,
            c: non_negative("c", c)?,
            n,
        })
    }

    /// The model with exponent `n` that gives the same force as `model` at penetration `p_ref`
    /// for every velocity, so studies compare like with like around the nominal press.
    pub fn matched(model: &Identified<T>, n: T, p_ref: T) -> Result<Self, ModelError> {
        let p_ref = positive("p_ref", p_ref)?;
        let scale = p_ref.powf(T::one() - n);
        Self::new(model.b * scale, model.a * scale, n)
    }

    /// Stiffness k in N/mⁿ.
    pub fn k(&self) -> T {
        self.k
    }

    /// Damping c in N·s/mⁿ⁺¹.
    pub fn c(&self) -> T {
        self.c
    }

    /// Exponent n, at least 1 (1 gives the identified model).
    pub fn n(&self) -> T {
        self.n
    }
}

impl<T: Real> MortarModel<T> for HuntCrossley<T> {
    #[inline]
    fn force(&self, p: T, v: T) -> T {
        if p > T::zero() {
            (self.k + self.c * v) * p.powf(self.n)
        } else {
            T::zero()
        }
    }
    #[inline]
    fn dfdp(&self, p: T, v: T) -> T {
        if p > T::zero() {
            self.n * (self.k + self.c * v) * p.powf(self.n - T::one())
        } else if self.n == T::one() {
            self.k + self.c * v
        } else {
            T::zero()
        }
    }
    #[inline]
    fn dfdv(&self, p: T, _v: T) -> T {
        if p > T::zero() {
            self.c * p.powf(self.n)
        } else {
            T::zero()
        }
    }
    #[inline]
    fn penetration(&self, f: T, v: T) -> Option<T> {
        let k = self.k + self.c * v;
        if f.is_finite() && k > T::zero() {
            Some((f.at_least(T::zero()) / k).powf(T::one() / self.n))
        } else {
            None
        }
    }
}

impl<T: Real> LinearInParams<T, 2> for HuntCrossley<T> {
    fn regressor(&self, p: T, v: T) -> [T; 2] {
        let pn = if p > T::zero() {
            p.powf(self.n)
        } else {
            T::zero()
        };
        [pn, pn * v]
    }
    fn params(&self) -> [T; 2] {
        [self.k, self.c]
    }
    fn with_params(&self, theta: [T; 2]) -> Result<Self, ModelError> {
        Self::new(theta[0], theta[1], self.n)
    }
}

/// A Kelvin-Voigt spring-damper F = k p + c v in contact (never pulling), for robustness studies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KelvinVoigt<T> {
    k: T,
    c: T,
}

impl<T: Real> KelvinVoigt<T> {
    /// Validates k > 0 and c >= 0.
    pub fn new(k: T, c: T) -> Result<Self, ModelError> {
        Ok(Self {
            k: positive("k", k)?,
            c: non_negative("c", c)?,
        })
    }

    /// Stiffness k in N/m.
    pub fn k(&self) -> T {
        self.k
    }

    /// Damping c in N·s/m.
    pub fn c(&self) -> T {
        self.c
    }
}

impl<T: Real> MortarModel<T> for KelvinVoigt<T> {
    #[inline]
    fn force(&self, p: T, v: T) -> T {
        if p > T::zero() {
            (self.k * p + self.c * v).at_least(T::zero())
        } else {
            T::zero()
        }
    }
    #[inline]
    fn dfdp(&self, _p: T, _v: T) -> T {
        self.k
    }
    #[inline]
    fn dfdv(&self, p: T, _v: T) -> T {
        if p > T::zero() {
            self.c
        } else {
            T::zero()
        }
    }
    #[inline]
    fn rate_integral_closed_form(&self, _p0: T, v0: T, accel: T, duration: T) -> Option<T> {
        Some(self.k * duration * (v0 + v0 + accel * duration) * T::lit(0.5))
    }
    #[inline]
    fn penetration(&self, f: T, v: T) -> Option<T> {
        if f.is_finite() && v.is_finite() {
            Some(((f - self.c * v) / self.k).at_least(T::zero()))
        } else {
            None
        }
    }
}

impl<T: Real> LinearInParams<T, 2> for KelvinVoigt<T> {
    fn regressor(&self, p: T, v: T) -> [T; 2] {
        [p, v]
    }
    fn params(&self) -> [T; 2] {
        [self.k, self.c]
    }
    fn with_params(&self, theta: [T; 2]) -> Result<Self, ModelError> {
        Self::new(theta[0], theta[1])
    }
}

impl<T: Real, M: MortarModel<T>> MortarModel<T> for &M {
    fn force(&self, p: T, v: T) -> T {
        (**self).force(p, v)
    }
    fn dfdp(&self, p: T, v: T) -> T {
        (**self).dfdp(p, v)
    }
    fn dfdv(&self, p: T, v: T) -> T {
        (**self).dfdv(p, v)
    }
    fn rate_integral_closed_form(&self, p0: T, v0: T, accel: T, duration: T) -> Option<T> {
        (**self).rate_integral_closed_form(p0, v0, accel, duration)
    }
    fn penetration(&self, f: T, v: T) -> Option<T> {
        (**self).penetration(f, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences at a step near the cube root of epsilon, an oracle independent of the
    /// analytic derivatives.
    fn check_partials<M: MortarModel<f64>>(m: &M, p: f64, v: f64) {
        let hp = 1e-8;
        let hv = 1e-6;
        let dp = (m.force(p + hp, v) - m.force(p - hp, v)) / (2.0 * hp);
        let dv = (m.force(p, v + hv) - m.force(p, v - hv)) / (2.0 * hv);
        assert!(
            (dp - m.dfdp(p, v)).abs() <= 1e-6 * dp.abs().max(1.0),
            "dfdp {dp} vs {}",
            m.dfdp(p, v)
        );
        assert!(
            (dv - m.dfdv(p, v)).abs() <= 1e-6 * dv.abs().max(1.0),
            "dfdv {dv} vs {}",
            m.dfdv(p, v)
        );
    }

    #[test]
    fn paper_model_matches_eq_28_in_paper_units() {
        // 0.305 N·s/mm² · 1 mm/s + 3.25 N/mm = 3.555 N/mm; at 2 mm that is 7.11 N.
        let m = Identified::<f64>::paper();
        assert!((m.force(2e-3, 1e-3) - 7.11).abs() < 1e-12);
        assert_eq!(m.force(-1e-3, 1e-3), 0.0);
    }

    #[test]
    fn partial_derivatives_match_finite_differences() {
        let id = Identified::<f64>::paper();
        let hc = HuntCrossley::matched(&id, 1.5, 1.8e-3).unwrap();
        let kv = KelvinVoigt::new(3.25e3, 50.0).unwrap();
        for &(p, v) in &[(0.3e-3, 1e-3), (1.0e-3, 4e-3), (1.8e-3, 8e-3)] {
            check_partials(&id, p, v);
            check_partials(&hc, p, v);
            check_partials(&kv, p, v);
        }
    }

    #[test]
    fn matched_hunt_crossley_agrees_at_reference_penetration() {
        let id = Identified::<f64>::paper();
        let hc = HuntCrossley::matched(&id, 1.5, 1.8e-3).unwrap();
        for v in [0.0, 1e-3, 5e-3] {
            let (a, b) = (id.force(1.8e-3, v), hc.force(1.8e-3, v));
            assert!((a - b).abs() < 1e-9 * a.max(1.0));
        }
    }

    #[test]
    fn penetration_inverts_force() {
        let id = Identified::<f64>::paper();
        let hc = HuntCrossley::matched(&id, 2.0, 1.8e-3).unwrap();
        let kv = KelvinVoigt::new(3.25e3, 50.0).unwrap();
        let p = 0.7e-3;
        let v = 2e-3;
        assert!((id.penetration(id.force(p, v), v).unwrap() - p).abs() < 1e-15);
        assert!((hc.penetration(hc.force(p, v), v).unwrap() - p).abs() < 1e-12);
        assert!((kv.penetration(kv.force(p, v), v).unwrap() - p).abs() < 1e-15);
        // The default bracketing bisection against the closed form.
        struct Generic(HuntCrossley<f64>);
        impl MortarModel<f64> for Generic {
            fn force(&self, p: f64, v: f64) -> f64 {
                self.0.force(p, v)
            }
            fn dfdp(&self, p: f64, v: f64) -> f64 {
                self.0.dfdp(p, v)
            }
            fn dfdv(&self, p: f64, v: f64) -> f64 {
                self.0.dfdv(p, v)
            }
        }
        let g = Generic(hc);
        assert!((g.penetration(hc.force(p, v), v).unwrap() - p).abs() < 1e-12);
        assert_eq!(g.penetration(f64::NAN, v), None);
    }

    #[test]
    fn closed_form_rate_integral_matches_midpoint_quadrature() {
        // An independent integration: 200 000 midpoint steps of ∂g/∂p · v.
        let id = Identified::<f64>::paper();
        let (v0, acc, tau) = (1e-3, 0.08, 0.05);
        let n = 200_000;
        let h = tau / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            let t = (i as f64 + 0.5) * h;
            let v = v0 + acc * t;
            sum += id.dfdp(0.0, v) * v * h;
        }
        let closed = id.rate_integral_closed_form(0.0, v0, acc, tau).unwrap();
        assert!((closed - sum).abs() < 1e-9 * closed, "{closed} vs {sum}");
    }

    #[test]
    fn bad_parameters_are_rejected_with_the_field() {
        assert_eq!(
            Identified::new(-1.0, 3.0),
            Err(ModelError::Negative {
                field: "a",
                value: -1.0
            })
        );
        assert_eq!(
            Identified::new(1.0, f64::NAN),
            Err(ModelError::NonFinite("b"))
        );
        assert!(matches!(
            HuntCrossley::new(1.0, 0.0, 0.5),
            Err(ModelError::OutOfRange { field: "n", .. })
        ));
        assert!(matches!(
            KelvinVoigt::new(0.0, 1.0),
            Err(ModelError::NonPositive { field: "k", .. })
        ));
    }
}
