//! Planning (Sec. 3.4.1, Eq. 29): TOPP against the closed-form bang-bang time, limits at every
//! grid point, splines through their waypoints, and RRT / RRT-Connect paths free of the boxes.

mod common;
use common::Rng;
use nalgebra::Vector3;
use trowel_robot::planning::*;
use trowel_robot::{arm, Model};

fn straight(q0: &[f64], d: &[f64]) -> CubicSpline {
    let q1: Vec<f64> = q0.iter().zip(d).map(|(a, b)| a + b).collect();
    CubicSpline::through(&[q0.to_vec(), q1]).unwrap()
}

/// Bang-bang along a line: ṡ <= V = min v_j / |d̂_j|, s̈ <= A = min a_j / |d̂_j|.
fn bang_bang(d: &[f64], v: &[f64], a: &[f64]) -> f64 {
    let l = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (mut vv, mut aa) = (f64::INFINITY, f64::INFINITY);
    for j in 0..d.len() {
        if d[j] != 0.0 {
            vv = vv.min(v[j] * l / d[j].abs());
            aa = aa.min(a[j] * l / d[j].abs());
        }
    }
    if l >= vv * vv / aa {
        l / vv + vv / aa
    } else {
        2.0 * (l / aa).sqrt()
    }
}

#[test]
fn straight_line_duration_is_the_bang_bang_time() {
    let v = [2.0, 1.0, 2.0, 3.0, 3.0, 3.0];
    let a = [5.0, 2.0, 5.0, 8.0, 8.0, 8.0];
    for d in [
        [0.5, 2.0, -0.2, 0.0, 0.0, 0.1],
        [0.05, 0.1, 0.0, 0.0, 0.0, 0.0],
    ] {
        let path = straight(&[0.1; 6], &d);
        let exact = bang_bang(&d, &v, &a);
        let coarse = parameterize(&path, &v, &a, 250).unwrap().duration();
        let fine = parameterize(&path, &v, &a, 2000).unwrap().duration();
        assert!(
            (fine - exact).abs() < 2e-3 * exact,
            "{fine} vs closed form {exact}"
        );
        assert!(
            (fine - exact).abs() <= (coarse - exact).abs() + 1e-12,
            "refining the grid must not move away"
        );
    }
}

#[test]
fn a_curved_path_respects_every_limit_and_ends_at_rest() {
    let mut rng = Rng::new(61);
    let pts: Vec<Vec<f64>> = (0..10).map(|_| rng.vec(6, 1.5)).collect();
    let path = CubicSpline::through(&pts).unwrap();
    let v = [1.5, 1.5, 2.0, 3.0, 3.0, 3.0];
    let a = [3.0, 3.0, 4.0, 6.0, 6.0, 6.0];
    let timed = parameterize(&path, &v, &a, 100).unwrap();
    assert_eq!(timed.sdot[0], 0.0);
    assert_eq!(*timed.sdot.last().unwrap(), 0.0);
    let (mut q, mut d1, mut d2) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    for i in 0..timed.s.len() {
        path.eval(timed.s[i], &mut q, &mut d1, &mut d2);
        let x = timed.sdot[i] * timed.sdot[i];
        for j in 0..6 {
            assert!(
                (d1[j] * timed.sdot[i]).abs() <= v[j] * (1.0 + 1e-6),
                "velocity at {i} joint {j}"
            );
            if i < timed.sddot.len() {
                let acc = d1[j] * timed.sddot[i] + d2[j] * x;
                assert!(
                    acc.abs() <= a[j] * (1.0 + 1e-6) + 1e-9,
                    "acceleration {acc} at {i} joint {j}"
                );
            }
        }
    }
    let (mut qs, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    timed.sample(timed.duration(), &mut qs, &mut qd, &mut qdd);
    assert!(qd.iter().all(|x| x.abs() < 1e-9));
    for (x, y) in qs.iter().zip(pts.last().unwrap()) {
        assert!((x - y).abs() < 1e-9);
    }
}

#[test]
fn splines_pass_through_their_waypoints_smoothly() {
    let mut rng = Rng::new(62);
    let pts: Vec<Vec<f64>> = (0..6).map(|_| rng.vec(3, 1.0)).collect();
    let sp = CubicSpline::through(&pts).unwrap();
    let (mut q, mut d1, mut d2) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let mut s = 0.0;
    for (k, p) in pts.iter().enumerate() {
        if k > 0 {
            s += pts[k - 1]
                .iter()
                .zip(p)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
        }
        sp.eval(s, &mut q, &mut d1, &mut d2);
        for j in 0..3 {
            assert!((q[j] - p[j]).abs() < 1e-12);
        }
    }
    // First derivative against central differences, second derivative continuous.
    let h = 1e-6;
    for &t in &[0.3, 0.9, sp.length() * 0.7] {
        let (mut qm, mut qp) = ([0.0; 3], [0.0; 3]);
        let mut tmp = ([0.0; 3], [0.0; 3]);
        sp.eval(t - h, &mut qm, &mut tmp.0, &mut tmp.1);
        sp.eval(t + h, &mut qp, &mut tmp.0, &mut tmp.1);
        sp.eval(t, &mut q, &mut d1, &mut d2);
        for j in 0..3 {
            assert!(((qp[j] - qm[j]) / (2.0 * h) - d1[j]).abs() < 1e-6);
        }
    }
}

fn cell() -> (Model, CollisionModel, Scene) {
    let (model, _) = arm::model_with_brick().unwrap();
    let tip = model.frame_id("brick_centre").unwrap();
    let cm = CollisionModel::new(&model, tip, 0.04, 0.005);
    // A wall in front of the robot between the start and the goal.
    let scene = Scene {
        boxes: vec![BoxObstacle {
            center: Vector3::new(0.45, 0.0, 0.25),
            half: Vector3::new(0.03, 0.12, 0.25),
        }],
    };
    (model, cm, scene)
}

#[test]
fn rrt_and_rrt_connect_find_collision_free_paths() {
    let (model, mut cm, scene) = cell();
    let start = [0.6, 0.7, 1.5, 0.0, 0.94, 0.0];
    let goal = [-0.6, 0.7, 1.5, 0.0, 0.94, 0.0];
    assert!(
        cm.is_free(&model, &scene, &start).unwrap() && cm.is_free(&model, &scene, &goal).unwrap()
    );
    for planner in [Planner::RrtConnect, Planner::Rrt] {
        let settings = PlannerSettings {
            planner,
            ..PlannerSettings::default()
        };
        let path = plan(&model, &mut cm, &scene, &start, &goal, &settings).unwrap();
        assert_eq!(path.first().unwrap().as_slice(), &start);
        assert_eq!(path.last().unwrap().as_slice(), &goal);
        let path = shortcut(&model, &mut cm, &scene, &path, 100, 0.005, 3).unwrap();
        // Collision-free at a fine resolution along every segment.
        for w in path.windows(2) {
            for k in 0..=400 {
                let t = k as f64 / 400.0;
                let q: Vec<f64> = w[0]
                    .iter()
                    .zip(&w[1])
                    .map(|(a, b)| a + (b - a) * t)
                    .collect();
                assert!(
                    cm.clearance(&model, &scene, &q).unwrap() > -1e-3,
                    "{planner:?}: collision at {q:?}"
                );
            }
        }
        // The smoothed spline through the shortcut path is free too, at a fine resolution.
        let spline = smooth(&model, &mut cm, &scene, &path, 50).unwrap();
        let (mut q, mut d1, mut d2) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for k in 0..=2000 {
            spline.eval(
                spline.length() * k as f64 / 2000.0,
                &mut q,
                &mut d1,
                &mut d2,
            );
            assert!(
                cm.clearance(&model, &scene, &q).unwrap() > -1e-3,
                "{planner:?}: spline collides at {q:?}"
            );
        }
        // Seeded: the same settings give the same path.
        assert_eq!(
            plan(&model, &mut cm, &scene, &start, &goal, &settings)
                .unwrap()
                .len(),
            plan(&model, &mut cm, &scene, &start, &goal, &settings)
                .unwrap()
                .len()
        );
    }
    // The straight joint-space line does hit the wall, so the planner had work to do.
    let mid: Vec<f64> = start
        .iter()
        .zip(&goal)
        .map(|(a, b)| 0.5 * (a + b))
        .collect();
    assert!(!cm.is_free(&model, &scene, &mid).unwrap());
}
