//! Identification of linear-in-parameter mortar models from streaming samples (Sec. 3.3).
//!
//! [`StreamingLeastSquares`] keeps only the N×N normal equations, so a million samples cost
//! no memory; [`RecursiveLeastSquares`] with a forgetting factor tracks drifting mortar online.
//! Columns are equilibrated before the solve because the paper's regressor (v p, p) spans six
//! orders of magnitude in SI units.

use crate::models::{finite, positive};
use crate::{LinearInParams, ModelError, Real};
use core::fmt;

/// Why an identification could not produce parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IdentifyError {
    /// Fewer samples than parameters.
    TooFewSamples {
        /// Samples pushed.
        got: u64,
        /// Samples needed at least.
        need: u64,
    },
    /// The normal equations are singular: the data do not excite every parameter
    /// (for example, all presses at one velocity cannot separate a from b).
    RankDeficient,
    /// The fitted parameters are not admissible for the model.
    Inadmissible(ModelError),
    /// A forgetting factor outside (0, 1].
    BadForgetting(f64),
    /// A restored covariance that is not finite and symmetric.
    BadCovariance,
}

impl fmt::Display for IdentifyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::TooFewSamples { got, need } => {
                write!(f, "identification needs at least {need} samples, got {got}")
            }
            Self::RankDeficient => write!(
                f,
                "the samples do not excite every parameter (press at two or more velocities)"
            ),
            Self::Inadmissible(e) => write!(f, "fitted parameters are not admissible: {e}"),
            Self::BadForgetting(l) => write!(f, "forgetting factor must lie in (0, 1], got {l}"),
            Self::BadCovariance => write!(f, "a covariance must be finite and symmetric"),
        }
    }
}

impl core::error::Error for IdentifyError {}

/// Parameters found by a fit, with the coefficient of determination R².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit<T, const N: usize> {
    /// The linear parameters θ.
    pub theta: [T; N],
    /// R² = 1 − SSE/SST over the samples pushed (the paper reports 99.51 %).
    pub r2: T,
    /// Number of samples used.
    pub samples: u64,
}

/// Least squares through fixed-size normal equations ΦᵀΦ θ = Φᵀy, accumulated sample by sample.
#[derive(Debug, Clone, Copy)]
pub struct StreamingLeastSquares<T, const N: usize> {
    ata: [[T; N]; N],
    aty: [T; N],
    yy: T,
    y_sum: T,
    n: u64,
}

impl<T: Real, const N: usize> Default for StreamingLeastSquares<T, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const N: usize> StreamingLeastSquares<T, N> {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self {
            ata: [[T::zero(); N]; N],
            aty: [T::zero(); N],
            yy: T::zero(),
            y_sum: T::zero(),
            n: 0,
        }
    }

    /// Adds one sample y ≈ φᵀθ; non-finite samples are skipped and reported `false`.
    pub fn push(&mut self, phi: [T; N], y: T) -> bool {
        if !y.is_finite() || phi.iter().any(|x| !x.is_finite()) {
            return false;
        }
        for i in 0..N {
            for j in 0..N {
                self.ata[i][j] = self.ata[i][j] + phi[i] * phi[j];
            }
            self.aty[i] = self.aty[i] + phi[i] * y;
        }
        self.yy = self.yy + y * y;
        self.y_sum = self.y_sum + y;
        self.n += 1;
        true
    }

    /// Adds a force sample `f` at penetration `p` and velocity `v` for `model`'s regressor.
    pub fn push_model<M: LinearInParams<T, N>>(&mut self, model: &M, p: T, v: T, f: T) -> bool {
        self.push(model.regressor(p, v), f)
    }

    /// Number of samples accumulated.
    pub fn samples(&self) -> u64 {
        self.n
    }

    /// Solves the equilibrated normal equations by Cholesky and reports R².
    pub fn solve(&self) -> Result<Fit<T, N>, IdentifyError> {
        if self.n < N as u64 {
            return Err(IdentifyError::TooFewSamples {
                got: self.n,
                need: N as u64,
            });
        }
        // Jacobi scaling D = diag(ΦᵀΦ)^(-1/2): solve (D A D) z = D b, θ = D z.
        let mut d = [T::zero(); N];
        for (i, di) in d.iter_mut().enumerate() {
            if self.ata[i][i] <= T::zero() {
                return Err(IdentifyError::RankDeficient);
            }
            *di = T::one() / self.ata[i][i].square_root();
        }
        let mut a = [[T::zero(); N]; N];
        let mut rhs = [T::zero(); N];
        for i in 0..N {
            for j in 0..N {
                a[i][j] = d[i] * self.ata[i][j] * d[j];
            }
            rhs[i] = d[i] * self.aty[i];
        }
        let z = cholesky_solve(&mut a, rhs).ok_or(IdentifyError::RankDeficient)?;
        let mut theta = [T::zero(); N];
        for i in 0..N {
            theta[i] = d[i] * z[i];
        }
        // SSE = yᵀy − 2 θᵀΦᵀy + θᵀΦᵀΦθ, from the accumulators alone.
        let mut sse = self.yy;
        for i in 0..N {
            sse = sse - T::lit(2.0) * theta[i] * self.aty[i];
            for j in 0..N {
                sse = sse + theta[i] * self.ata[i][j] * theta[j];
            }
        }
        let n = T::lit(self.n as f64);
        let sst = self.yy - self.y_sum * self.y_sum / n;
        let r2 = if sst > T::zero() {
            T::one() - sse.at_least(T::zero()) / sst
        } else {
            T::one()
        };
        Ok(Fit {
            theta,
            r2,
            samples: self.n,
        })
    }

    /// Solves and builds the fitted model from `template` (which fixes any non-linear parameter).
    pub fn solve_model<M: LinearInParams<T, N>>(
        &self,
        template: &M,
    ) -> Result<(M, T), IdentifyError> {
        let fit = self.solve()?;
        let model = template
            .with_params(fit.theta)
            .map_err(IdentifyError::Inadmissible)?;
        Ok((model, fit.r2))
    }
}

/// In-place Cholesky factorisation and solve of a symmetric positive definite system; `None`
/// when a pivot is not positive at a relative tolerance of N·ε.
fn cholesky_solve<T: Real, const N: usize>(a: &mut [[T; N]; N], mut b: [T; N]) -> Option<[T; N]> {
    let tol = T::epsilon() * T::lit(N as f64 * 16.0);
    for j in 0..N {
        let mut s = a[j][j];
        for k in 0..j {
            s = s - a[j][k] * a[j][k];
        }
        if !(s > tol) {
            return None;
        }
        let l = s.square_root();
        a[j][j] = l;
        for i in j + 1..N {
            let mut s = a[i][j];
            for k in 0..j {
                s = s - a[i][k] * a[j][k];
            }
            a[i][j] = s / l;
        }
    }
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s = s - a[i][k] * b[k];
        }
        b[i] = s / a[i][i];
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s = s - a[k][i] * b[k];
        }
        b[i] = s / a[i][i];
    }
    Some(b)
}

/// One recursive least-squares step with forgetting on (θ, P) in place: the gain
/// k = P φ / (λ + φᵀ P φ), θ ← θ + k (y − φᵀ θ), P ← (P − P φ φᵀ P / (λ + φᵀ P φ)) / λ, with
/// `inv_lambda` = 1/λ given so the covariance update multiplies instead of dividing. Returns the prior
/// residual y − φᵀ θ. The caller checks that φ and y are finite; P stays symmetric.
#[inline]
pub fn rls_step<T: Real, const N: usize>(
    theta: &mut [T; N],
    p: &mut [[T; N]; N],
    inv_lambda: T,
    phi: &[T; N],
    y: T,
) -> T {
    let pphi = p_phi(p, phi);
    rls_update(theta, p, T::one() / inv_lambda, inv_lambda, phi, &pphi, y)
}

/// P φ, the product [`rls_update`] takes: a caller that also needs φᵀ P φ (an outlier gate)
/// computes it once.
#[inline]
pub fn p_phi<T: Real, const N: usize>(p: &[[T; N]; N], phi: &[T; N]) -> [T; N] {
    let mut pphi = [T::zero(); N];
    for i in 0..N {
        for j in 0..N {
            pphi[i] = pphi[i] + p[i][j] * phi[j];
        }
    }
    pphi
}

/// The estimate's half of an RLS step, θ ← θ + P φ r / (λ + φᵀ P φ), given `pphi` = P φ and
/// the residual r = y − φᵀθ (a caller with an outlier gate has it already): returns
/// 1 / (λ + φᵀ P φ) for the covariance's half, so a covariance stored another way (a packed
/// triangle) shares the same bits.
#[inline]
pub fn rls_theta_update<T: Real, const N: usize>(
    theta: &mut [T; N],
    lambda: T,
    phi: &[T; N],
    pphi: &[T; N],
    residual: T,
) -> T {
    let mut denom = lambda;
    for i in 0..N {
        denom = denom + phi[i] * pphi[i];
    }
    let inv_denom = T::one() / denom;
    for i in 0..N {
        theta[i] = theta[i] + pphi[i] * inv_denom * residual;
    }
    inv_denom
}

/// The prediction φᵀθ, summed in the order [`rls_residual`] and its callers rely on.
#[inline]
pub fn rls_prediction<T: Real, const N: usize>(theta: &[T; N], phi: &[T; N]) -> T {
    let mut pred = T::zero();
    for i in 0..N {
        pred = pred + phi[i] * theta[i];
    }
    pred
}

/// The residual y − φᵀθ, summed in the order [`rls_theta_update`]'s callers rely on.
#[inline]
pub fn rls_residual<T: Real, const N: usize>(theta: &[T; N], phi: &[T; N], y: T) -> T {
    y - rls_prediction(theta, phi)
}

/// [`rls_step`] with λ, 1/λ and `pphi` = P φ ([`p_phi`]) given, so a hot loop pays neither
/// the division for λ nor the product twice; the same arithmetic, so the same bits.
#[inline]
pub fn rls_update<T: Real, const N: usize>(
    theta: &mut [T; N],
    p: &mut [[T; N]; N],
    lambda: T,
    inv_lambda: T,
    phi: &[T; N],
    pphi: &[T; N],
    y: T,
) -> T {
    let residual = rls_residual(theta, phi, y);
    let inv_denom = rls_theta_update(theta, lambda, phi, pphi, residual);
    for i in 0..N {
        let scaled = pphi[i] * inv_denom;
        for j in 0..N {
            p[i][j] = (p[i][j] - scaled * pphi[j]) * inv_lambda;
        }
    }
    residual
}

/// Recursive least squares with exponential forgetting λ: an online estimate that weighs a
/// sample k steps old by λᵏ, so it follows mortar that stiffens as it sets.
#[derive(Debug, Clone, Copy)]
pub struct RecursiveLeastSquares<T, const N: usize> {
    theta: [T; N],
    p: [[T; N]; N],
    lambda: T,
}

impl<T: Real, const N: usize> RecursiveLeastSquares<T, N> {
    /// Starts at `theta0` with covariance diag(`variance0`) and forgetting factor `lambda` in (0, 1].
    pub fn new(theta0: [T; N], variance0: [T; N], lambda: T) -> Result<Self, IdentifyError> {
        if !(lambda > T::zero() && lambda <= T::one()) {
            return Err(IdentifyError::BadForgetting(lambda.to_f64_lossless()));
        }
        let mut p = [[T::zero(); N]; N];
        for i in 0..N {
            p[i][i] = positive("variance0", variance0[i]).map_err(IdentifyError::Inadmissible)?;
            finite("theta0", theta0[i]).map_err(IdentifyError::Inadmissible)?;
        }
        Ok(Self {
            theta: theta0,
            p,
            lambda,
        })
    }

    /// Folds in one sample y ≈ φᵀθ and returns the prior residual; non-finite samples are
    /// skipped and return `None`.
    pub fn update(&mut self, phi: [T; N], y: T) -> Option<T> {
        if !y.is_finite() || phi.iter().any(|x| !x.is_finite()) {
            return None;
        }
        Some(rls_step(
            &mut self.theta,
            &mut self.p,
            T::one() / self.lambda,
            &phi,
            y,
        ))
    }

    /// Restores an estimator from a saved state ([`Self::theta`], [`Self::covariance`],
    /// [`Self::forgetting`]): the covariance must be symmetric with a positive diagonal.
    pub fn from_state(
        theta: [T; N],
        covariance: [[T; N]; N],
        lambda: T,
    ) -> Result<Self, IdentifyError> {
        let mut rls = Self::new(theta, core::array::from_fn(|i| covariance[i][i]), lambda)?;
        for i in 0..N {
            for j in 0..N {
                let (a, b) = (covariance[i][j], covariance[j][i]);
                if !(a.is_finite() && a == b) {
                    return Err(IdentifyError::BadCovariance);
                }
            }
        }
        rls.p = covariance;
        Ok(rls)
    }

    /// The covariance P, for saving the estimator's state.
    pub fn covariance(&self) -> [[T; N]; N] {
        self.p
    }

    /// The forgetting factor λ.
    pub fn forgetting(&self) -> T {
        self.lambda
    }

    /// The current estimate θ.
    pub fn theta(&self) -> [T; N] {
        self.theta
    }

    /// The current covariance diagonal, a measure of how well each parameter is known.
    pub fn variance(&self) -> [T; N] {
        let mut d = [T::zero(); N];
        for (i, di) in d.iter_mut().enumerate() {
            *di = self.p[i][i];
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Identified, MortarModel};

    /// SplitMix64 with Box-Muller: a seeded noise source with no dependency.
    struct Noise(u64);
    impl Noise {
        fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn gauss(&mut self) -> f64 {
            let u = self.uniform().max(1e-300);
            let v = self.uniform();
            (-2.0 * u.ln()).sqrt() * libm_cos(2.0 * core::f64::consts::PI * v)
        }
    }
    fn libm_cos(x: f64) -> f64 {
        num_traits::Float::cos(x)
    }

    /// Constant-velocity presses at 1..5 mm/s to 1.8 mm, 1 kHz samples, σ = 0.05 N noise and
    /// the load cell's 0.08 N resolution, as in Sec. 3.3.
    fn presses(mut each: impl FnMut(f64, f64, f64)) {
        let truth = Identified::<f64>::paper();
        let mut noise = Noise(7);
        for v_mm_s in 1..=5 {
            let v = v_mm_s as f64 * 1e-3;
            let steps = (1.8e-3 / v / 1e-3) as usize;
            for k in 1..=steps {
                let p = v * k as f64 * 1e-3;
                let f = truth.force(p, v) + 0.05 * noise.gauss();
                each(p, v, (f / 0.08).round() * 0.08);
            }
        }
    }

    #[test]
    fn least_squares_recovers_the_paper_model_within_one_percent() {
        let template = Identified::<f64>::paper();
        let mut ls = StreamingLeastSquares::<f64, 2>::new();
        presses(|p, v, f| {
            ls.push_model(&template, p, v, f);
        });
        let (m, r2) = ls.solve_model(&template).unwrap();
        assert!((m.a() / 3.05e5 - 1.0).abs() < 0.01, "a = {}", m.a());
        assert!((m.b() / 3.25e3 - 1.0).abs() < 0.01, "b = {}", m.b());
        assert!(r2 > 0.99 && r2 <= 1.0, "R² = {r2}");
    }

    #[test]
    fn one_velocity_cannot_separate_a_from_b() {
        // At a single v the columns v p and p are parallel.
        let template = Identified::<f64>::paper();
        let mut ls = StreamingLeastSquares::<f64, 2>::new();
        for k in 1..100 {
            let p = k as f64 * 1e-5;
            ls.push_model(&template, p, 2e-3, template.force(p, 2e-3));
        }
        assert_eq!(ls.solve().unwrap_err(), IdentifyError::RankDeficient);
        assert!(matches!(
            StreamingLeastSquares::<f64, 2>::new().solve(),
            Err(IdentifyError::TooFewSamples { got: 0, need: 2 })
        ));
    }

    #[test]
    fn exact_data_gives_r2_of_one_and_exact_parameters() {
        let template = Identified::<f64>::paper();
        let mut ls = StreamingLeastSquares::<f64, 2>::new();
        for k in 1..50 {
            let v = (1 + k % 5) as f64 * 1e-3;
            let p = k as f64 * 3e-5;
            ls.push_model(&template, p, v, template.force(p, v));
        }
        let fit = ls.solve().unwrap();
        assert!((fit.theta[0] / 3.05e5 - 1.0).abs() < 1e-9);
        assert!((fit.theta[1] / 3.25e3 - 1.0).abs() < 1e-9);
        assert!((fit.r2 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn recursive_least_squares_converges_and_tracks_a_change() {
        let template = Identified::<f64>::paper();
        // Regressor scaled to O(1) so the prior variance is meaningful: θ' = (a·1e-6, b·1e-3).
        let mut rls = RecursiveLeastSquares::<f64, 2>::new([0.0, 0.0], [1e2, 1e2], 0.995).unwrap();
        let mut k = 0;
        let mut feed = |rls: &mut RecursiveLeastSquares<f64, 2>, truth: Identified<f64>| {
            for _ in 0..3000 {
                k += 1;
                let v = (1 + k % 5) as f64 * 1e-3;
                let p = (k % 97) as f64 * 2e-5;
                let phi = template.regressor(p, v);
                rls.update([phi[0] * 1e6, phi[1] * 1e3], truth.force(p, v));
            }
        };
        feed(&mut rls, template);
        let th = rls.theta();
        assert!(
            (th[0] * 1e6 / 3.05e5 - 1.0).abs() < 1e-3 && (th[1] * 1e3 / 3.25e3 - 1.0).abs() < 1e-3
        );
        // The mortar stiffens by 20 %: with forgetting the estimate follows.
        feed(&mut rls, Identified::new(3.05e5, 1.2 * 3.25e3).unwrap());
        let th = rls.theta();
        assert!(
            (th[1] * 1e3 / (1.2 * 3.25e3) - 1.0).abs() < 1e-3,
            "b tracked to {}",
            th[1] * 1e3
        );
        assert!(RecursiveLeastSquares::<f64, 2>::new([0.0; 2], [1.0; 2], 1.5).is_err());
    }
}
