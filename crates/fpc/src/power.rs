//! The stiffening's shape after a loading test that found a power law F = K pⁿ (`sim`'s
//! `loading_test`). From the penetration at activation p_a on, the law's elastic part is its
//! tangent there plus
//!
//! ```text
//! q g(Δp),   g(Δp) = 2 p_a² / (n (n − 1)) · [(1 + z)ⁿ − 1 − n z],   z = Δp / p_a,
//! ```
//!
//! with q = ½ n (n − 1) K p_aⁿ⁻² the half-curvature at activation (g ≈ Δp² near 0, g''(0) = 2),
//! and its viscous part, c v pⁿ in the rate form, grows with the weight w = (1 + z)ⁿ⁻¹. A
//! constant curvature (g = Δp², w = 1) learned early in a press, where the power law bends most,
//! over-predicts the rest of it; this shape bends as the loading test's law does.
//!
//! (1 + z)^m, m = n − 1, costs no `powf` in the tick: 1 + z = b_k (1 + y) with |y| ≤ 0.172 in
//! half-octave k of [1, 256), b_k = 2^(k/2) (1 + √2) / 2, so (1 + z)^m = b_k^m (1 + y)^m, the
//! first factor tabulated at construction and the second the binomial series to y⁵ (its
//! remainder below 7.4·10⁻⁷ of the value for every n in (1, 3]): the octave from the exponent
//! bits, one compare for its half, a table read and the polynomial by Estrin's scheme, whose
//! dependency chain is two multiply-adds deep where Horner's is five. The regressor g then errs
//! by less than 1.5·10⁻⁶ of the elastic force (g subtracts nearly equal terms near activation,
//! where that force is small).

use crate::Real;

/// Terms of the binomial series after the constant.
const DEGREE: usize = 5;
/// Octaves of 1 + z the series covers, each in two halves: z < 2⁸ − 1. Above, the tangent at 2⁸
/// continues it (a brick 255 activation penetrations deep is past any abort force).
const OCTAVES: usize = 8;
const LN_2: f64 = core::f64::consts::LN_2;
const TOP: f64 = 256.0;
/// (1 + √2) / 2: the base of half-octave [L, √2 L) is this times L, so |y| ≤ (√2 − 1) / (√2 + 1).
const MID: f64 = 1.207_106_781_186_547_5;
/// ln MID.
const LN_MID: f64 = 0.188_226_406_459_597_65;
/// Below this width of a phase (in z) its mean weight is the trapezoid's: the closed form
/// divides a difference of nearly equal values there.
const TRAPEZOID_BELOW: f64 = 0.1;

/// The loading test's power-law shape of the stiffening, from the penetration at activation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerShape<T> {
    n: T,
    m: T,
    inv_origin: T,
    /// 1 / n and 2 / (n (n − 1)).
    inv_n: T,
    two_over_nm: T,
    /// 2 p_a² / (n (n − 1)), m².
    scale: T,
    /// The binomial coefficients C(m, j), j = 0..=5.
    series: [T; DEGREE + 1],
    /// Per octave, its lower and upper half: b_k^m and 1 / b_k.
    octave: [[(T, T); 2]; OCTAVES],
    /// 256^m and m 256^(m − 1): the tangent above the top half-octave.
    top: (T, T),
}

impl<T: Real> PowerShape<T> {
    /// The shape of exponent `n` (1 < n ≤ 3) from the penetration at activation `origin` (m,
    /// positive); the caller validates both. Its powers are [`exp_series`] of m ln b_k:
    /// libm's `powf` indexes tables, and the firmware's link admits no panic path.
    pub(crate) fn new(n: T, origin: T) -> Self {
        let m = n - T::one();
        let mut series = [T::one(); DEGREE + 1];
        let mut c = T::one();
        for (j, s) in series.iter_mut().enumerate().skip(1) {
            let jt = T::lit(j as f64);
            c = c * (m - jt + T::one()) / jt;
            *s = c;
        }
        let mut octave = [[(T::one(), T::one()); 2]; OCTAVES];
        let (mut base, mut ln_base) = (T::lit(MID), T::lit(LN_MID));
        let (ln_2, half_ln_2) = (T::lit(LN_2), T::lit(0.5 * LN_2));
        for o in octave.iter_mut() {
            let upper = base * T::lit(core::f64::consts::SQRT_2);
            *o = [
                (exp_series(m * ln_base), T::one() / base),
                (exp_series(m * (ln_base + half_ln_2)), T::one() / upper),
            ];
            base = base * T::lit(2.0);
            ln_base = ln_base + ln_2;
        }
        let top_m = exp_series(m * T::lit(8.0 * core::f64::consts::LN_2));
        Self {
            n,
            m,
            inv_origin: T::one() / origin,
            inv_n: T::one() / n,
            two_over_nm: T::lit(2.0) / (n * m),
            scale: T::lit(2.0) * origin * origin / (n * m),
            series,
            octave,
            top: (top_m, m * top_m / T::lit(TOP)),
        }
    }

    /// The viscous weight w = (1 + Δp / p_a)ⁿ⁻¹ at `dp` (m). Below the origin, its tangent
    /// 1 + (n − 1) z. Out of line on the firmware: each of its four callers' inlined copy would
    /// cost flash it does not have. Inline elsewhere: no vector register survives a call in the
    /// x86-64 C ABI, so each call spilled its caller's.
    #[cfg_attr(target_os = "none", inline(never))]
    #[cfg_attr(not(target_os = "none"), inline)]
    pub fn w(&self, dp: T) -> T {
        let z = dp * self.inv_origin;
        let x = T::one() + z;
        if !(x > T::one()) {
            return T::one() + self.m * z;
        }
        if !(x < T::lit(TOP)) {
            return self.top.0 + self.top.1 * (x - T::lit(TOP));
        }
        // The octave from the exponent bits, and its half by the significand's: the same
        // octave and half as compares of x with 2^k and 2^k √2, without the chain of compares.
        // The index is masked, so it has no panic path for the no-panic link of the firmware.
        let (k, upper) = x.half_octave();
        let (factor, inv_base) = self.octave[(k as usize) & (OCTAVES - 1)][usize::from(upper)];
        let y = x * inv_base - T::one();
        let c = &self.series;
        let y2 = y * y;
        let high = (c[4] + c[5] * y) * y2 + (c[2] + c[3] * y);
        factor * (high * y2 + (c[0] + c[1] * y))
    }

    /// The stiffening's regressor g at `dp` (m) from the weight `w` there ([`Self::w`]), m²;
    /// Δp² below the origin.
    pub fn g(&self, dp: T, w: T) -> T {
        if !(dp > T::zero()) {
            return dp * dp;
        }
        let z = dp * self.inv_origin;
        self.scale * ((T::one() + z) * w - T::one() - self.n * z)
    }

    /// The factors that collapse the shape over a travel of `d` (m) from activation: g(d) / d²
    /// for q and the mean weight over [0, d] for a, (1, 1) within 1 % of p_a (and for NaN).
    /// With h = (1 + Z) W − 1, Z = d / p_a: g / d² = 2 (h − n Z) / (n (n − 1) Z²) and the mean
    /// weight h / (n Z), for one division.
    #[inline]
    pub fn collapse(&self, d: T) -> (T, T) {
        let z = d * self.inv_origin;
        if !(z > T::lit(0.01)) {
            return (T::one(), T::one());
        }
        let h = (T::one() + z) * self.w(d) - T::one();
        let inv_z = T::one() / z;
        (
            self.two_over_nm * (h - self.n * z) * inv_z * inv_z,
            h * inv_z * self.inv_n,
        )
    }

    /// The mean weight over a phase from `dp0` (weight `w0`) to `dp1` (weight `w1`), by
    /// distance: [(1 + z)ⁿ]₀¹ / (n Δz), exact for a phase at constant speed.
    pub fn mean_w(&self, dp0: T, w0: T, dp1: T, w1: T) -> T {
        let (z0, z1) = (dp0 * self.inv_origin, dp1 * self.inv_origin);
        let dz = z1 - z0;
        if dz > T::lit(TRAPEZOID_BELOW) && z0 >= T::zero() {
            ((T::one() + z1) * w1 - (T::one() + z0) * w0) / (self.n * dz)
        } else {
            T::lit(0.5) * (w0 + w1)
        }
    }
}

/// e^x for 0 ≤ x ≤ 12 (here at most 2 ln b₁₅ = 10.8) by its Taylor series at x / 4, whose
/// terms are all positive, squared twice: within a few ulp, with no table and no branch. Out of
/// line: construction calls it seventeen times, and each inlined copy would cost flash.
#[inline(never)]
fn exp_series<T: Real>(x: T) -> T {
    let y = x / T::lit(4.0);
    let mut term = T::one();
    let mut sum = T::one();
    for j in 1..=30 {
        term = term * y / T::lit(j as f64);
        sum = sum + term;
    }
    let sum = sum * sum;
    sum * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_exponential_is_libms() {
        for i in 0..=120 {
            let x = i as f64 / 10.0;
            assert!((exp_series(x) - x.exp()).abs() <= 1e-14 * x.exp(), "{x}");
            let x32 = x as f32;
            let truth = (x32 as f64).exp();
            assert!(
                (exp_series(x32) as f64 - truth).abs() <= 1e-6 * truth,
                "{x}"
            );
        }
    }

    #[test]
    fn the_weight_follows_powf_within_the_series_remainder_in_f64_and_f32() {
        for n in [1.05, 1.15, 1.3, 1.5, 1.6, 2.0, 2.5, 3.0] {
            let origin = 2.2e-4;
            let shape = PowerShape::<f64>::new(n, origin);
            let shape32 = PowerShape::<f32>::new(n as f32, origin as f32);
            for i in 0..=20_000 {
                let z = 255.0 * (i as f64 / 20_000.0).powi(3);
                let dp = z * origin;
                let truth = (1.0 + z).powf(n - 1.0);
                let got = shape.w(dp);
                assert!(
                    (got - truth).abs() <= 8e-7 * truth,
                    "n {n} z {z}: {got} against {truth}"
                );
                let got32 = shape32.w(dp as f32) as f64;
                assert!(
                    (got32 - truth).abs() <= 4e-6 * truth,
                    "f32 n {n} z {z}: {got32}"
                );
            }
            // Above the top half-octave, the tangent: continuous and below the concave truth.
            let top = 255.0 * origin;
            assert!((shape.w(top * (1.0 + 1e-12)) - shape.w(top)).abs() < 1e-6);
            if n < 2.0 {
                assert!(shape.w(1e3 * origin) >= 1001.0f64.powf(n - 1.0));
            }
        }
    }

    #[test]
    fn the_regressor_is_the_power_law_beyond_its_tangent_and_curves_as_dp_squared_at_zero() {
        // q g(Δp) with q the half-curvature at p_a is K [(p_a + Δp)ⁿ − p_aⁿ − n p_aⁿ⁻¹ Δp].
        let (k, n, p_a): (f64, f64, f64) = (1.2e5, 1.5, 2.2e-4);
        let shape = PowerShape::<f64>::new(n, p_a);
        let q = 0.5 * n * (n - 1.0) * k * p_a.powf(n - 2.0);
        for dp in [1e-7, 1e-5, 1e-4, 5e-4, 1.3e-3, 4e-3] {
            let truth = k * ((p_a + dp).powf(n) - p_a.powf(n) - n * p_a.powf(n - 1.0) * dp);
            let got = q * shape.g(dp, shape.w(dp));
            assert!(
                (got - truth).abs() <= 1.5e-6 * k * (p_a + dp).powf(n),
                "Δp {dp}: {got} against {truth}"
            );
        }
        // At z = 0.05, g/Δp² is 1 + (n − 2) z / 3 = 0.9917 by the series of (1 + z)ⁿ.
        let small = 0.05 * p_a;
        let ratio = shape.g(small, shape.w(small)) / (small * small);
        assert!(
            (ratio - (1.0 + (n - 2.0) * 0.05 / 3.0)).abs() < 5e-3,
            "{ratio}"
        );
        let behind = -1e-5;
        assert_eq!(shape.g(behind, shape.w(behind)), behind * behind);
    }

    #[test]
    fn the_mean_weight_is_the_weights_average_over_the_distance() {
        // Against a 10⁴-point midpoint rule of (1 + z)ⁿ⁻¹ over each span.
        let (n, p_a) = (1.5, 2.2e-4);
        let shape = PowerShape::<f64>::new(n, p_a);
        for (z0, z1) in [
            (0.0, 5.0),
            (1.0, 1.05),
            (2.0, 2.3),
            (0.0, 0.01),
            (6.0, 14.0),
        ] {
            let steps = 10_000;
            let mut sum = 0.0;
            for i in 0..steps {
                let z = z0 + (z1 - z0) * (i as f64 + 0.5) / steps as f64;
                sum += (1.0f64 + z).powf(n - 1.0);
            }
            let truth = sum / steps as f64;
            let (dp0, dp1) = (z0 * p_a, z1 * p_a);
            let got = shape.mean_w(dp0, shape.w(dp0), dp1, shape.w(dp1));
            assert!(
                (got - truth).abs() < 2e-4 * truth,
                "[{z0}, {z1}]: {got} against {truth}"
            );
        }
    }
}
