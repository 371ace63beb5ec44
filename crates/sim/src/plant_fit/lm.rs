//! Levenberg–Marquardt on residuals that are z-scores, with a forward-difference Jacobian and
//! a model that may refuse a point (an implausible scenario value): a refused or worse step
//! raises the damping, so the fit stays inside the keys' plausible ranges. The residuals are asked
//! for a batch of points at a time (the Jacobian's columns together), so a caller may evaluate
//! them in parallel, on threads or on a cluster. Written here rather
//! than taken from a crate because each residual evaluation is a simulated campaign that can
//! fail, and the few-parameter dense case needs nothing more than nalgebra's solve.

use nalgebra::{DMatrix, DVector};

/// How the solver ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The parameters at the minimum.
    pub x: Vec<f64>,
    /// The residuals there.
    pub r: Vec<f64>,
    /// Σ r² there.
    pub chi2: f64,
    /// (JᵀJ)⁻¹ there: the parameters' covariance when the residuals are z-scores.
    pub covariance: DMatrix<f64>,
    /// Residual evaluations made.
    pub evaluations: usize,
    /// Accepted steps.
    pub iterations: usize,
}

/// Minimises Σ r(x)² from `x0`. `residuals` maps a batch of points to their residuals, `None`
/// for a point the model refuses; `steps` are the forward-difference steps per parameter.
pub fn minimise<E>(
    x0: &[f64],
    steps: &[f64],
    max_iterations: usize,
    residuals: &mut Residuals<'_, E>,
) -> Result<Option<Solution>, E> {
    let k = x0.len();
    let Some(mut r) = one(residuals, x0)? else {
        return Ok(None);
    };
    let mut evaluations = 1;
    let mut x = x0.to_vec();
    let mut chi2 = sum_sq(&r);
    let mut lambda = 1e-2;
    let mut iterations = 0;
    let mut j = jacobian(&x, &r, steps, residuals, &mut evaluations)?;
    for _ in 0..max_iterations {
        let jt = j.transpose();
        let jtj = &jt * &j;
        let g = &jt * DVector::from_column_slice(&r);
        let (mut improved, mut moved) = (false, false);
        for _ in 0..8 {
            let mut a = jtj.clone();
            for d in 0..k {
                a[(d, d)] += lambda * jtj[(d, d)].max(1e-12);
            }
            let Some(delta) = a.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = x.iter().zip(delta.iter()).map(|(a, b)| a + b).collect();
            evaluations += 1;
            match one(residuals, &trial)? {
                Some(rt) if sum_sq(&rt) < chi2 => {
                    let relative = (chi2 - sum_sq(&rt)) / chi2.max(1e-300);
                    x = trial;
                    r = rt;
                    chi2 = sum_sq(&r);
                    lambda = (lambda / 10.0).max(1e-7);
                    improved = relative > 1e-4;
                    moved = true;
                    iterations += 1;
                    break;
                }
                _ => lambda *= 10.0,
            }
        }
        // Where no step was taken the Jacobian still holds: the covariance uses it as it is.
        if moved {
            j = jacobian(&x, &r, steps, residuals, &mut evaluations)?;
        }
        if !improved {
            break;
        }
    }
    let covariance = (j.transpose() * &j)
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(k, k, f64::INFINITY));
    Ok(Some(Solution {
        x,
        r,
        chi2,
        covariance,
        evaluations,
        iterations,
    }))
}

/// The residuals of each point of a batch, in order; `None` where the model refuses a point.
pub type Residuals<'a, E> = dyn FnMut(&[Vec<f64>]) -> Result<Vec<Option<Vec<f64>>>, E> + 'a;

/// The residuals at one point.
fn one<E>(residuals: &mut Residuals<'_, E>, x: &[f64]) -> Result<Option<Vec<f64>>, E> {
    Ok(residuals(&[x.to_vec()])?.pop().flatten())
}

/// The forward-difference Jacobian at `x` (a refused forward step is taken backward): the
/// forward points in one batch, then the backward ones in another.
fn jacobian<E>(
    x: &[f64],
    r: &[f64],
    steps: &[f64],
    residuals: &mut Residuals<'_, E>,
    evaluations: &mut usize,
) -> Result<DMatrix<f64>, E> {
    let step = |p: usize, h: f64| {
        let mut trial = x.to_vec();
        trial[p] = x[p] + h;
        trial
    };
    let forward: Vec<Vec<f64>> = (0..x.len()).map(|p| step(p, steps[p])).collect();
    *evaluations += forward.len();
    let mut columns: Vec<(f64, Option<Vec<f64>>)> =
        steps.iter().copied().zip(residuals(&forward)?).collect();
    let refused: Vec<usize> = (0..x.len()).filter(|&p| columns[p].1.is_none()).collect();
    if !refused.is_empty() {
        let backward: Vec<Vec<f64>> = refused.iter().map(|&p| step(p, -steps[p])).collect();
        *evaluations += backward.len();
        for (&p, rp) in refused.iter().zip(residuals(&backward)?) {
            columns[p] = (-steps[p], rp);
        }
    }
    let mut j = DMatrix::zeros(r.len(), x.len());
    for (p, (h, rp)) in columns.iter().enumerate() {
        // Refused both ways: a zero column, which leaves the covariance infinite in that key.
        let rp = rp.as_deref().unwrap_or(r);
        for i in 0..r.len() {
            j[(i, p)] = (rp[i] - r[i]) / h;
        }
    }
    Ok(j)
}

fn sum_sq(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each point's residuals, or `None` where refused.
    type Batch = Result<Vec<Option<Vec<f64>>>, ()>;

    /// A batch evaluator from a point-wise one.
    fn each(f: impl Fn(&[f64]) -> Option<Vec<f64>>) -> impl FnMut(&[Vec<f64>]) -> Batch {
        move |points| Ok(points.iter().map(|x| f(x)).collect())
    }

    #[test]
    fn fits_a_line_and_its_covariance_is_the_closed_form() {
        // y = 2 + 3 t with unit errors: least squares has a closed form and (XᵀX)⁻¹.
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y: Vec<f64> = t
            .iter()
            .map(|t| 2.0 + 3.0 * t + 0.1 * (t * 7.0_f64).sin())
            .collect();
        let mut f =
            each(|x: &[f64]| Some(t.iter().zip(&y).map(|(t, y)| x[0] + x[1] * t - y).collect()));
        let s = minimise(&[0.0, 0.0], &[1e-6, 1e-6], 20, &mut f)
            .unwrap()
            .unwrap();
        let n = t.len() as f64;
        let (st, stt) = (t.iter().sum::<f64>(), t.iter().map(|t| t * t).sum::<f64>());
        let (sy, sty) = (
            y.iter().sum::<f64>(),
            t.iter().zip(&y).map(|(t, y)| t * y).sum::<f64>(),
        );
        let det = n * stt - st * st;
        let b = (n * sty - st * sy) / det;
        let a = (sy - b * st) / n;
        assert!(
            (s.x[0] - a).abs() < 1e-6 && (s.x[1] - b).abs() < 1e-6,
            "{:?}",
            s.x
        );
        assert!((s.covariance[(1, 1)] - n / det).abs() < 1e-6);
    }

    #[test]
    fn a_refused_region_is_not_entered() {
        // The minimum of (x - 3)² lies where the model refuses (x > 2): the fit stops inside.
        let mut f = each(|x: &[f64]| (x[0] <= 2.0).then(|| vec![x[0] - 3.0]));
        let s = minimise(&[0.0], &[1e-3], 50, &mut f).unwrap().unwrap();
        assert!(s.x[0] <= 2.0 && s.x[0] > 1.9, "{:?}", s.x);
    }

    #[test]
    fn the_jacobian_comes_in_one_batch_and_a_refused_step_is_taken_backward() {
        // r = (x0 − 1, 2 x1 − 4, x2²) with x2 refused above 0: every Jacobian asks for its three
        // columns at once, and the x2 column, refused forward at x2 = 0, is still 2 x2 = 0 backward.
        let mut sizes = Vec::new();
        let mut f = |points: &[Vec<f64>]| -> Batch {
            sizes.push(points.len());
            Ok(points
                .iter()
                .map(|x| (x[2] <= 0.0).then(|| vec![x[0] - 1.0, 2.0 * x[1] - 4.0, x[2] * x[2]]))
                .collect())
        };
        let s = minimise(&[0.0, 0.0, 0.0], &[1e-4; 3], 20, &mut f)
            .unwrap()
            .unwrap();
        assert!(
            (s.x[0] - 1.0).abs() < 1e-6 && (s.x[1] - 2.0).abs() < 1e-6,
            "{:?}",
            s.x
        );
        assert_eq!(
            sizes[..3],
            [1, 3, 1],
            "start, forward columns, backward column"
        );
        assert!(sizes.iter().all(|&n| n == 1 || n == 3), "{sizes:?}");
        assert_eq!(s.evaluations, sizes.iter().sum::<usize>());
        // d r / d x1 = 2 exactly (linear): (JᵀJ)⁻¹ holds 1/4 there.
        assert!((s.covariance[(1, 1)] - 0.25).abs() < 1e-6);
    }
}
