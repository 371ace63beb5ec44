//! RRT and RRT-Connect in joint space, seeded and reproducible, with random shortcutting.

use super::collision::{CollisionModel, Scene};
use crate::{Model, RobotError};
use trowel_rng::Draw;

/// Which tree search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planner {
    /// One tree from the start with goal bias (LaValle 1998).
    Rrt,
    /// Two trees grown toward each other (Kuffner and LaValle 2000).
    RrtConnect,
}

/// Settings of [`plan`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerSettings {
    /// The search.
    pub planner: Planner,
    /// Largest joint-space step of a tree extension, rad (∞-norm).
    pub step: f64,
    /// Joint-space resolution of edge collision checks, rad (∞-norm).
    pub resolution: f64,
    /// Iteration cap.
    pub max_iterations: usize,
    /// Fraction of samples drawn at the goal (RRT).
    pub goal_bias: f64,
    /// Seed.
    pub seed: u64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            planner: Planner::RrtConnect,
            step: 0.2,
            resolution: 0.01,
            max_iterations: 20_000,
            goal_bias: 0.1,
            seed: 1,
        }
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn toward(a: &[f64], b: &[f64], step: f64) -> Vec<f64> {
    let d = dist(a, b);
    if d <= step {
        return b.to_vec();
    }
    a.iter()
        .zip(b)
        .map(|(x, y)| x + (y - x) * step / d)
        .collect()
}

/// Whether the straight joint-space segment a -> b is free at `resolution`.
pub(crate) fn edge_free(
    model: &Model,
    cm: &mut CollisionModel,
    scene: &Scene,
    a: &[f64],
    b: &[f64],
    resolution: f64,
) -> Result<bool, RobotError> {
    let n = ((dist(a, b) / resolution).ceil() as usize).max(1);
    let mut q = vec![0.0; a.len()];
    for k in 0..=n {
        let t = k as f64 / n as f64;
        for i in 0..a.len() {
            q[i] = a[i] + (b[i] - a[i]) * t;
        }
        if !cm.is_free(model, scene, &q)? {
            return Ok(false);
        }
    }
    Ok(true)
}

struct Tree {
    nodes: Vec<Vec<f64>>,
    parent: Vec<usize>,
}

impl Tree {
    fn nearest(&self, q: &[f64]) -> usize {
        (0..self.nodes.len())
            .min_by(|&i, &j| dist(&self.nodes[i], q).total_cmp(&dist(&self.nodes[j], q)))
            .unwrap_or(0)
    }
    fn path_to_root(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut p = vec![self.nodes[i].clone()];
        while i != 0 {
            i = self.parent[i];
            p.push(self.nodes[i].clone());
        }
        p
    }
}

/// A collision-free joint-space path from `start` to `goal` (waypoints, both ends included),
/// sampling within the joint limits (continuous joints within ±π).
pub fn plan(
    model: &Model,
    cm: &mut CollisionModel,
    scene: &Scene,
    start: &[f64],
    goal: &[f64],
    s: &PlannerSettings,
) -> Result<Vec<Vec<f64>>, RobotError> {
    let n = model.nv();
    if start.len() != n || goal.len() != n {
        return Err(RobotError::Dimension {
            what: "start/goal",
            got: start.len().min(goal.len()),
            expected: n,
        });
    }
    for (what, q) in [("start", start), ("goal", goal)] {
        if !cm.is_free(model, scene, q)? {
            return Err(RobotError::InCollision(what));
        }
    }
    if edge_free(model, cm, scene, start, goal, s.resolution)? {
        return Ok(vec![start.to_vec(), goal.to_vec()]);
    }
    let mut rng = trowel_rng::seeded(s.seed);
    let bounds: Vec<(f64, f64)> = model
        .joints
        .iter()
        .map(|j| {
            (
                j.limits.lower.max(-std::f64::consts::PI),
                j.limits.upper.min(std::f64::consts::PI),
            )
        })
        .collect();
    let sample = |rng: &mut trowel_rng::Rng| -> Vec<f64> {
        bounds.iter().map(|&(lo, hi)| rng.range(lo, hi)).collect()
    };
    let mut a = Tree {
        nodes: vec![start.to_vec()],
        parent: vec![0],
    };
    let mut b = Tree {
        nodes: vec![goal.to_vec()],
        parent: vec![0],
    };
    let mut swapped = false;
    for _ in 0..s.max_iterations {
        let target = if s.planner == Planner::Rrt && rng.uniform() < s.goal_bias {
            goal.to_vec()
        } else {
            sample(&mut rng)
        };
        let i = a.nearest(&target);
        let q_new = toward(&a.nodes[i], &target, s.step);
        if !edge_free(model, cm, scene, &a.nodes[i], &q_new, s.resolution)? {
            continue;
        }
        a.nodes.push(q_new.clone());
        a.parent.push(i);
        let new_a = a.nodes.len() - 1;
        match s.planner {
            Planner::Rrt => {
                if dist(&q_new, goal) <= s.step
                    && edge_free(model, cm, scene, &q_new, goal, s.resolution)?
                {
                    let mut path = a.path_to_root(new_a);
                    path.reverse();
                    path.push(goal.to_vec());
                    return Ok(path);
                }
            }
            Planner::RrtConnect => {
                // Connect: grow the other tree toward q_new until it arrives or is blocked.
                let mut j = b.nearest(&q_new);
                loop {
                    let q_next = toward(&b.nodes[j], &q_new, s.step);
                    if !edge_free(model, cm, scene, &b.nodes[j], &q_next, s.resolution)? {
                        break;
                    }
                    b.nodes.push(q_next.clone());
                    b.parent.push(j);
                    j = b.nodes.len() - 1;
                    if dist(&q_next, &q_new) == 0.0 {
                        let (mut from_a, from_b) = (a.path_to_root(new_a), b.path_to_root(j));
                        from_a.reverse();
                        from_a.extend(from_b.into_iter().skip(1));
                        if swapped {
                            from_a.reverse();
                        }
                        return Ok(from_a);
                    }
                }
                std::mem::swap(&mut a, &mut b);
                swapped = !swapped;
            }
        }
    }
    Err(RobotError::NoPath {
        iterations: s.max_iterations,
    })
}

/// How often [`smooth`] doubles the waypoints before it gives up (64x the original density).
pub const SMOOTHING_ROUNDS: usize = 6;

/// Random shortcutting: `attempts` times, joins two random waypoints directly when the segment
/// between them is free, dropping the ones in between. Seeded.
pub fn shortcut(
    model: &Model,
    cm: &mut CollisionModel,
    scene: &Scene,
    path: &[Vec<f64>],
    attempts: usize,
    resolution: f64,
    seed: u64,
) -> Result<Vec<Vec<f64>>, RobotError> {
    let mut p = path.to_vec();
    let mut rng = trowel_rng::seeded(seed);
    for _ in 0..attempts {
        if p.len() < 3 {
            break;
        }
        let i = (rng.uniform() * p.len() as f64) as usize % p.len();
        let j = (rng.uniform() * p.len() as f64) as usize % p.len();
        let (i, j) = (i.min(j), i.max(j));
        if j - i < 2 {
            continue;
        }
        if edge_free(model, cm, scene, &p[i], &p[j], resolution)? {
            p.drain(i + 1..j);
        }
    }
    Ok(p)
}

/// A cubic spline through `path` that is itself collision-free at `samples` points per
/// segment: where the smooth curve cuts a corner into an obstacle, the waypoints are densified
/// (midpoints inserted) so the spline hugs the checked polyline, up to 6 times.
pub fn smooth(
    model: &Model,
    cm: &mut CollisionModel,
    scene: &Scene,
    path: &[Vec<f64>],
    samples: usize,
) -> Result<super::CubicSpline, RobotError> {
    let mut pts = path.to_vec();
    for _ in 0..SMOOTHING_ROUNDS {
        let spline = super::CubicSpline::through(&pts)?;
        let n = pts[0].len();
        let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let total = samples.max(2) * (pts.len() - 1);
        let mut free = true;
        for k in 0..=total {
            spline.eval(
                spline.length() * k as f64 / total as f64,
                &mut q,
                &mut d1,
                &mut d2,
            );
            if !cm.is_free(model, scene, &q)? {
                free = false;
                break;
            }
        }
        if free {
            return Ok(spline);
        }
        let mut dense = Vec::with_capacity(2 * pts.len());
        for w in pts.windows(2) {
            dense.push(w[0].clone());
            dense.push(w[0].iter().zip(&w[1]).map(|(a, b)| 0.5 * (a + b)).collect());
        }
        dense.push(pts[pts.len() - 1].clone());
        pts = dense;
    }
    Err(RobotError::SmoothingFailed {
        rounds: SMOOTHING_ROUNDS,
    })
}
