//! The adaptive estimator's 5×5 covariance stored as its upper triangle (15 numbers, not 25),
//! with the recursive-least-squares step on that storage: P stays exactly symmetric, the
//! controller's state is 40 B smaller in f32 (it is copied whole by the Cortex-M4F harness),
//! and the rank-one update touches 15 entries instead of 25. The arithmetic per entry is
//! `trowel_mortar::identify::rls_update`'s.

use crate::Real;

/// Rows and columns.
pub const N: usize = 5;
/// Stored entries: N (N + 1) / 2.
pub const LEN: usize = N * (N + 1) / 2;

/// Where entry (i, j) lives, for either order of i and j.
const AT: [[usize; N]; N] = [
    [0, 1, 2, 3, 4],
    [1, 5, 6, 7, 8],
    [2, 6, 9, 10, 11],
    [3, 7, 10, 12, 13],
    [4, 8, 11, 13, 14],
];

/// Where entry (i, j) lives, in either order (the matrix is symmetric).
pub const fn index(i: usize, j: usize) -> usize {
    AT[i][j]
}

/// Where the diagonal entries live.
pub const DIAGONAL: [usize; N] = [0, 5, 9, 12, 14];

/// A symmetric N×N matrix as its upper triangle, row by row.
pub type Packed<T> = [T; LEN];

/// Entry (i, j).
#[cfg(test)]
fn at<T: Copy>(p: &Packed<T>, i: usize, j: usize) -> T {
    p[index(i, j)]
}

/// D P D for the diagonal D = diag(`s`): a congruence, so P stays positive semidefinite.
#[inline]
pub fn scale<T: Real>(p: &mut Packed<T>, s: &[T; N]) {
    for i in 0..N {
        for j in i..N {
            let k = AT[i][j];
            p[k] = p[k] * s[i] * s[j];
        }
    }
}

/// P φ.
#[inline]
pub fn p_phi<T: Real>(p: &Packed<T>, phi: &[T; N]) -> [T; N] {
    let mut out = [T::zero(); N];
    for (i, o) in out.iter_mut().enumerate() {
        for (j, &f) in phi.iter().enumerate() {
            *o = *o + p[AT[i][j]] * f;
        }
    }
    out
}

/// One recursive-least-squares step with forgetting λ (and 1/λ) on a sample φ with residual
/// r = y − φᵀθ, given `pphi` = P φ: θ ← θ + P φ r / (λ + φᵀ P φ),
/// P ← (P − P φ φᵀ P / (λ + φᵀ P φ)) / λ.
#[inline]
pub fn rls_update<T: Real>(
    theta: &mut [T; N],
    p: &mut Packed<T>,
    lambda: T,
    inv_lambda: T,
    phi: &[T; N],
    pphi: &[T; N],
    residual: T,
) {
    let inv_denom = trowel_mortar::identify::rls_theta_update(theta, lambda, phi, pphi, residual);
    for i in 0..N {
        let scaled = pphi[i] * inv_denom;
        for j in i..N {
            let k = AT[i][j];
            p[k] = (p[k] - scaled * pphi[j]) * inv_lambda;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_packed_step_satisfies_the_rls_identities() {
        // A symmetric positive-definite P and a sample. The step is checked against the RLS
        // identities in forms other than the one it computes: the information form
        // P' (λ I + φ φᵀ P) = P (Sherman-Morrison on P'⁻¹ = λ P⁻¹ + φ φᵀ), and the gain P' φ
        // (θ' = θ + P' φ (y − φᵀθ)), both by plain matrix products.
        let full0 = [
            [4.0, 0.5, -0.3, 0.1, 0.2],
            [0.5, 2.0, 0.2, -0.4, -0.1],
            [-0.3, 0.2, 3.0, 0.6, 0.3],
            [0.1, -0.4, 0.6, 1.5, -0.2],
            [0.2, -0.1, 0.3, -0.2, 2.5],
        ];
        let mut packed = [0.0f64; LEN];
        for i in 0..N {
            for j in i..N {
                packed[AT[i][j]] = full0[i][j];
            }
        }
        let phi = [1.0, 0.7, -1.2, 0.4, 0.9];
        let (lambda, y) = (0.99, 2.5);
        let theta0 = [0.1, -0.2, 0.3, 0.05, -0.15];
        let mut theta = theta0;
        let before = packed;
        let pphi = p_phi(&packed, &phi);
        for i in 0..N {
            let direct: f64 = (0..N).map(|j| full0[i][j] * phi[j]).sum();
            assert!((pphi[i] - direct).abs() < 1e-12);
        }
        let residual = y - (0..N).map(|k| phi[k] * theta0[k]).sum::<f64>();
        rls_update(
            &mut theta,
            &mut packed,
            lambda,
            1.0 / lambda,
            &phi,
            &pphi,
            residual,
        );
        // φᵀ P, a row.
        let phit_p: [f64; N] = core::array::from_fn(|j| (0..N).map(|k| phi[k] * full0[k][j]).sum());
        for i in 0..N {
            for j in 0..N {
                let lhs: f64 = (0..N)
                    .map(|k| {
                        let m = if k == j { lambda } else { 0.0 } + phi[k] * phit_p[j];
                        at(&packed, i, k) * m
                    })
                    .sum();
                assert!((lhs - full0[i][j]).abs() < 1e-12, "({i}, {j}): {lhs}");
            }
        }
        for i in 0..N {
            let gain: f64 = (0..N).map(|k| at(&packed, i, k) * phi[k]).sum();
            assert!(
                (theta[i] - (theta0[i] + gain * residual)).abs() < 1e-12,
                "θ[{i}]"
            );
        }
        for (i, &k) in DIAGONAL.iter().enumerate() {
            assert_eq!(AT[i][i], k);
        }
        let mut p = before;
        scale(&mut p, &[2.0, 1.0, 1.0, 0.5, 3.0]);
        assert_eq!(at(&p, 0, 3), at(&before, 0, 3) * 2.0 * 0.5);
        assert_eq!(at(&p, 1, 2), at(&before, 1, 2));
        assert_eq!(at(&p, 4, 4), at(&before, 4, 4) * 9.0);
    }
}
