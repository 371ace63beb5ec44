//! Levenberg–Marquardt on residuals that are z-scores, with a forward-difference Jacobian and
//! a model that may refuse a point (an implausible scenario value): a refused or worse step
//! raises the damping, so the fit stays inside the keys' plausible ranges. Written here rather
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

/// Minimises Σ r(x)² from `x0`. `residuals` returns `None` for a point the model refuses;
/// `steps` are the forward-difference steps per parameter.
pub fn minimise<E>(
    x0: &[f64],
    steps: &[f64],
    max_iterations: usize,
    residuals: &mut Residuals<'_, E>,
) -> Result<Option<Solution>, E> {
    let k = x0.len();
    let Some(mut r) = residuals(x0)? else {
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
            match residuals(&trial)? {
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

type Residuals<'a, E> = dyn FnMut(&[f64]) -> Result<Option<Vec<f64>>, E> + 'a;

/// The forward-difference Jacobian at `x` (a refused forward step is taken backward).
fn jacobian<E>(
    x: &[f64],
    r: &[f64],
    steps: &[f64],
    residuals: &mut Residuals<'_, E>,
    evaluations: &mut usize,
) -> Result<DMatrix<f64>, E> {
    let mut j = DMatrix::zeros(r.len(), x.len());
    for p in 0..x.len() {
        let mut trial = x.to_vec();
        let mut h = steps[p];
        trial[p] = x[p] + h;
        *evaluations += 1;
        let rp = match residuals(&trial)? {
            Some(rp) => rp,
            None => {
                h = -h;
                trial[p] = x[p] + h;
                *evaluations += 1;
                residuals(&trial)?.unwrap_or_else(|| r.to_vec())
            }
        };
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

    #[test]
    fn fits_a_line_and_its_covariance_is_the_closed_form() {
        // y = 2 + 3 t with unit errors: least squares has a closed form and (XᵀX)⁻¹.
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y: Vec<f64> = t
            .iter()
            .map(|t| 2.0 + 3.0 * t + 0.1 * (t * 7.0_f64).sin())
            .collect();
        let mut f = |x: &[f64]| -> Result<Option<Vec<f64>>, ()> {
            Ok(Some(
                t.iter().zip(&y).map(|(t, y)| x[0] + x[1] * t - y).collect(),
            ))
        };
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
        let mut f = |x: &[f64]| -> Result<Option<Vec<f64>>, ()> {
            Ok((x[0] <= 2.0).then(|| vec![x[0] - 3.0]))
        };
        let s = minimise(&[0.0], &[1e-3], 50, &mut f).unwrap().unwrap();
        assert!(s.x[0] <= 2.0 && s.x[0] > 1.9, "{:?}", s.x);
    }
}
