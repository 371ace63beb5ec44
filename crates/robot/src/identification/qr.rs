//! Householder QR with column pivoting (Businger-Golub): the rank-revealing factorisation
//! behind numerical base parameters. Written here because the pivot rule (largest remaining
//! column norm, recomputed each step) is what decides the base set, and it must be explicit.

use nalgebra::DMatrix;

/// W P = Q R with |R_00| >= |R_11| >= ...; returns (R (min(m, n) × n), the column order P).
pub(crate) fn col_piv_qr(w: &DMatrix<f64>) -> (DMatrix<f64>, Vec<usize>) {
    let (m, n) = w.shape();
    let mut a = w.clone();
    let mut perm: Vec<usize> = (0..n).collect();
    let steps = m.min(n);
    for k in 0..steps {
        let mut best = k;
        let mut best_norm = -1.0;
        for j in k..n {
            let norm = a.view((k, j), (m - k, 1)).norm_squared();
            if norm > best_norm {
                best_norm = norm;
                best = j;
            }
        }
        a.swap_columns(k, best);
        perm.swap(k, best);
        let x = a.view((k, k), (m - k, 1)).clone_owned();
        let norm = x.norm();
        if norm == 0.0 {
            continue;
        }
        let alpha = if x[0] > 0.0 { -norm } else { norm };
        let mut v = x;
        v[0] -= alpha;
        let vnorm = v.norm();
        if vnorm == 0.0 {
            continue;
        }
        v /= vnorm;
        // A[k.., k..] -= 2 v (vᵀ A[k.., k..])
        for j in k..n {
            let d = 2.0 * v.dot(&a.view((k, j), (m - k, 1)));
            for r in 0..m - k {
                a[(k + r, j)] -= d * v[r];
            }
        }
    }
    let r = a.rows(0, steps).upper_triangle();
    (r, perm)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factorisation_reconstructs_and_orders_the_diagonal() {
        // A rank-2 matrix of 3 columns: column 2 = column 0 + 2 column 1.
        let w = DMatrix::from_row_slice(
            5,
            3,
            &[1., 0., 1., 2., 1., 4., 0., 3., 6., 1., 1., 3., 4., 0., 4.],
        );
        let (r, perm) = col_piv_qr(&w);
        let d: Vec<f64> = (0..3).map(|i| r[(i, i)].abs()).collect();
        assert!(d[0] >= d[1] && d[1] >= d[2]);
        assert!(d[2] < 1e-12 * d[0], "rank 2 must show: {d:?}");
        // RᵀR = (WP)ᵀ(WP), since Q is orthogonal.
        let mut wp = DMatrix::zeros(5, 3);
        for (k, &j) in perm.iter().enumerate() {
            wp.set_column(k, &w.column(j));
        }
        assert!((r.transpose() * &r - wp.transpose() * &wp).amax() < 1e-10);
    }
}
