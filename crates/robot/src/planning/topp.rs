//! Time-optimal path parameterisation (Eq. 29) by reachability analysis (Pham and Pham 2018):
//! on a grid of N stages, with x = ṡ² and u = s̈ piecewise constant, a backward pass computes
//! each stage's controllable set of x, and a forward pass takes the largest admissible u.
//! Constraints: |q' ṡ| <= v_max and |q' s̈ + q'' ṡ²| <= a_max per joint.

use super::spline::CubicSpline;
use crate::RobotError;

/// A time-parameterised path: the spline and ṡ at every grid point, with the times.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    /// The geometric path.
    pub spline: CubicSpline,
    /// Grid points s_i.
    pub s: Vec<f64>,
    /// ṡ at the grid points (0 at both ends: rest to rest).
    pub sdot: Vec<f64>,
    /// s̈ on each stage (piecewise constant).
    pub sddot: Vec<f64>,
    /// Time at each grid point, s.
    pub t: Vec<f64>,
}

impl TimedPath {
    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        *self.t.last().unwrap_or(&0.0)
    }

    /// Joint position, velocity and acceleration at time `time` into the three slices.
    pub fn sample(&self, time: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let time = time.clamp(0.0, self.duration());
        let i = match self.t.binary_search_by(|x| x.total_cmp(&time)) {
            Ok(i) => i.min(self.t.len() - 2),
            Err(i) => (i.max(1) - 1).min(self.t.len() - 2),
        };
        let tau = time - self.t[i];
        let u = self.sddot[i];
        let s = (self.s[i] + self.sdot[i] * tau + 0.5 * u * tau * tau).min(self.s[i + 1]);
        let sd = (self.sdot[i] + u * tau).max(0.0);
        let n = q.len();
        let (mut d1, mut d2) = (vec![0.0; n], vec![0.0; n]);
        self.spline.eval(s, q, &mut d1, &mut d2);
        for j in 0..n {
            qd[j] = d1[j] * sd;
            qdd[j] = d1[j] * u + d2[j] * sd * sd;
        }
    }
}

struct Stage {
    d1: Vec<f64>,
    d2: Vec<f64>,
    x_max: f64,
}

impl Stage {
    /// The admissible u at x: [max lower, min upper] over the acceleration constraints.
    fn u_bounds(&self, x: f64, a_max: &[f64]) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for j in 0..self.d1.len() {
            let (qp, qpp, a) = (self.d1[j], self.d2[j], a_max[j]);
            if qp.abs() > 1e-12 {
                let (l, h) = ((-a - qpp * x) / qp, (a - qpp * x) / qp);
                lo = lo.max(l.min(h));
                hi = hi.min(l.max(h));
            } else if (qpp * x).abs() > a {
                return (f64::INFINITY, f64::NEG_INFINITY);
            }
        }
        (lo, hi)
    }
}

/// Largest and smallest x in [0, x_max] from which some admissible u reaches [lo, hi] at the
/// next stage: g(x) = min(U(x), (hi − x)/2Δ) − max(L(x), (lo − x)/2Δ) is concave, so its
/// non-negative set is an interval, found by ternary search (60 steps, (2/3)^60 ≈ 3e-11 of the
/// range) and bisection (50 steps).
fn controllable(stage: &Stage, a_max: &[f64], delta: f64, next: (f64, f64)) -> Option<(f64, f64)> {
    let g = |x: f64| {
        let (l, u) = stage.u_bounds(x, a_max);
        u.min((next.1 - x) / (2.0 * delta)) - l.max((next.0 - x) / (2.0 * delta))
    };
    let (mut a, mut b) = (0.0, stage.x_max);
    for _ in 0..60 {
        let (m1, m2) = (a + (b - a) / 3.0, b - (b - a) / 3.0);
        if g(m1) < g(m2) {
            a = m1;
        } else {
            b = m2;
        }
    }
    let peak = 0.5 * (a + b);
    if !(g(peak) >= -1e-12) {
        return None;
    }
    let edge = |mut inside: f64, mut outside: f64| {
        if g(outside) >= 0.0 {
            return outside;
        }
        for _ in 0..50 {
            let mid = 0.5 * (inside + outside);
            if g(mid) >= 0.0 {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        inside
    };
    Some((edge(peak, 0.0), edge(peak, stage.x_max)))
}

/// Time-optimal, rest-to-rest parameterisation of `spline` on `grid` stages under per-joint
/// velocity limits `v_max` (rad/s) and acceleration limits `a_max` (rad/s²).
pub fn parameterize(
    spline: &CubicSpline,
    v_max: &[f64],
    a_max: &[f64],
    grid: usize,
) -> Result<TimedPath, RobotError> {
    let n = v_max.len();
    if a_max.len() != n {
        return Err(RobotError::Dimension {
            what: "a_max",
            got: a_max.len(),
            expected: n,
        });
    }
    if grid < 2 {
        return Err(RobotError::BadArgument {
            what: "grid",
            value: grid as f64,
            why: "the parameterisation needs a grid of at least 2 intervals",
        });
    }
    if let Some(x) = v_max.iter().chain(a_max).find(|x| !(**x > 0.0)) {
        return Err(RobotError::BadArgument {
            what: "joint velocity or acceleration limit",
            value: *x,
            why: "every limit must be positive",
        });
    }
    let length = spline.length();
    let delta = length / grid as f64;
    let s: Vec<f64> = (0..=grid).map(|i| i as f64 * delta).collect();
    let mut q = vec![0.0; n];
    let stages: Vec<Stage> = s
        .iter()
        .map(|&si| {
            let (mut d1, mut d2) = (vec![0.0; n], vec![0.0; n]);
            spline.eval(si, &mut q, &mut d1, &mut d2);
            let x_max = (0..n)
                .filter(|&j| d1[j].abs() > 1e-12)
                .map(|j| (v_max[j] / d1[j]).powi(2))
                .fold(1e12, f64::min);
            Stage { d1, d2, x_max }
        })
        .collect();
    let mut sets = vec![(0.0, 0.0); grid + 1];
    for i in (0..grid).rev() {
        sets[i] = controllable(&stages[i], a_max, delta, sets[i + 1]).ok_or_else(|| {
            RobotError::Infeasible {
                s: s[i],
                why: "no admissible path speed",
            }
        })?;
    }
    if sets[0].0 > 0.0 {
        return Err(RobotError::Infeasible {
            s: 0.0,
            why: "the path cannot start from rest",
        });
    }
    let mut x = vec![0.0; grid + 1];
    let mut u = vec![0.0; grid];
    for i in 0..grid {
        let (_, hi) = stages[i].u_bounds(x[i], a_max);
        let ui = hi.min((sets[i + 1].1 - x[i]) / (2.0 * delta));
        x[i + 1] = (x[i] + 2.0 * delta * ui)
            .clamp(sets[i + 1].0, sets[i + 1].1)
            .max(0.0);
        u[i] = (x[i + 1] - x[i]) / (2.0 * delta);
    }
    let sdot: Vec<f64> = x.iter().map(|v| v.max(0.0).sqrt()).collect();
    let mut t = vec![0.0; grid + 1];
    for i in 0..grid {
        let v = sdot[i] + sdot[i + 1];
        if !(v > 0.0) {
            return Err(RobotError::Infeasible {
                s: s[i],
                why: "the path speed stalls at zero",
            });
        }
        t[i + 1] = t[i] + 2.0 * delta / v;
    }
    Ok(TimedPath {
        spline: spline.clone(),
        s,
        sdot,
        sddot: u,
        t,
    })
}
