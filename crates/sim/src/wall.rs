//! Building a wall (Sec. 3.6, Fig. 16-18, Tables 5-6): a layout of brick poses, the work cell
//! (basket, mortar tray, wall base) as boxes, and the job: per brick, pick, dip and scrape (the
//! mortar thickness is drawn here), plan to above the target (RRT-Connect, shortcut, cubic
//! spline, time-optimal parameterisation), press with the chosen strategy on the arm plant,
//! release and retract. Travel moves are played back kinematically (the planner guarantees the
//! limits); presses run the full arm dynamics.

use crate::press::{run_press_at, BrickSpec, Method, PressSummary, TraceRow};
use crate::scenario::{brick_seed, Scenario};
use crate::SimError;
use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use trowel_robot::identification::SeededRng;
use trowel_robot::ik::{inverse_kinematics, IkSettings};
use trowel_robot::planning::{
    parameterize, plan, shortcut, smooth, BoxObstacle, CollisionModel, PlannerSettings, Scene,
    TimedPath,
};
use trowel_robot::spatial::Se3;
use trowel_robot::{arm, Data, Model};

/// A generated corner wall: two perpendicular legs meeting at `origin`, in running bond.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerSpec {
    /// Courses (rows).
    pub courses: usize,
    /// Bricks per leg and course.
    pub bricks_per_leg: usize,
}

/// A wall layout file. Positions are the brick centres after placement in the robot base frame,
/// mm; yaw about the vertical, degrees (0: long side along x). Either `bricks` or `corner`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutFile {
    /// Name.
    pub name: String,
    /// Brick edge lengths, mm (default: the paper's 1:6 scale brick).
    #[serde(default)]
    pub brick_size_mm: Option<[f64; 3]>,
    /// Corner of the wall (outer corner of the first course), mm.
    #[serde(default)]
    pub origin_mm: [f64; 3],
    /// Head joint between bricks of a course, mm.
    #[serde(default = "default_head")]
    pub head_joint_mm: f64,
    /// Explicit brick placements [x, y, z, yaw_deg].
    #[serde(default)]
    pub bricks: Vec<[f64; 4]>,
    /// A generated corner wall.
    #[serde(default)]
    pub corner: Option<CornerSpec>,
}

fn default_head() -> f64 {
    1.0
}

/// One brick of the design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BrickPlacement {
    /// Centre after placement, m.
    pub center: [f64; 3],
    /// Yaw, rad.
    pub yaw: f64,
}

/// A validated wall layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Name.
    pub name: String,
    /// Brick edge lengths, m.
    pub size: Vector3<f64>,
    /// Placements in build order (course by course).
    pub bricks: Vec<BrickPlacement>,
}

/// The paper's corner wall (Fig. 16), shipped as `layouts/corner.toml`.
pub const CORNER_TOML: &str = include_str!("../../../layouts/corner.toml");

impl Layout {
    /// Reads a layout: `corner` names the shipped one, anything else is a TOML file path.
    pub fn load(name_or_path: &str, bed_joint: f64) -> Result<Layout, SimError> {
        let text = if name_or_path == "corner" {
            CORNER_TOML.to_string()
        } else {
            std::fs::read_to_string(name_or_path).map_err(|e| SimError::ScenarioFile {
                path: name_or_path.into(),
                reason: e.to_string(),
            })?
        };
        let file: LayoutFile = toml::from_str(&text).map_err(|e| SimError::ScenarioFile {
            path: name_or_path.into(),
            reason: e.to_string(),
        })?;
        Layout::from_file(&file, bed_joint)
    }

    /// Builds the placements (generating a corner wall if asked) and checks that no two bricks
    /// overlap; `bed_joint` (m) is the mortar gap between courses.
    pub fn from_file(f: &LayoutFile, bed_joint: f64) -> Result<Layout, SimError> {
        let b = arm::Brick::paper().size;
        let size = f
            .brick_size_mm
            .map_or(b, |s| Vector3::new(s[0], s[1], s[2]) * 1e-3);
        if size.iter().any(|x| !(*x > 0.0)) {
            return Err(SimError::Scenario {
                field: "brick_size_mm",
                value: size.min() * 1e3,
                why: "brick edges must be positive",
            });
        }
        let o = Vector3::new(f.origin_mm[0], f.origin_mm[1], f.origin_mm[2]) * 1e-3;
        let head = f.head_joint_mm * 1e-3;
        let mut bricks: Vec<BrickPlacement> = f
            .bricks
            .iter()
            .map(|p| BrickPlacement {
                center: [p[0] * 1e-3, p[1] * 1e-3, p[2] * 1e-3],
                yaw: p[3].to_radians(),
            })
            .collect();
        if let Some(c) = f.corner {
            let pitch = size.x + head;
            for k in 0..c.courses {
                let z = o.z + size.z / 2.0 + k as f64 * (size.z + bed_joint);
                // Running bond: the corner brick belongs to leg A on even courses and to leg B on
                // odd ones, so the head joints of successive courses are offset.
                let (a_start, b_start) = if k % 2 == 0 {
                    (0.0, size.y + head)
                } else {
                    (size.y + head, 0.0)
                };
                for i in 0..c.bricks_per_leg {
                    let x = o.x + a_start + size.x / 2.0 + i as f64 * pitch;
                    bricks.push(BrickPlacement {
                        center: [x, o.y + size.y / 2.0, z],
                        yaw: 0.0,
                    });
                }
                for i in 0..c.bricks_per_leg {
                    let y = o.y + b_start + size.x / 2.0 + i as f64 * pitch;
                    bricks.push(BrickPlacement {
                        center: [o.x + size.y / 2.0, y, z],
                        yaw: std::f64::consts::FRAC_PI_2,
                    });
                }
            }
        }
        if bricks.is_empty() {
            return Err(SimError::Scenario {
                field: "bricks",
                value: 0.0,
                why: "a layout needs `bricks` or `corner`",
            });
        }
        let half = |p: &BrickPlacement| -> Vector3<f64> {
            let (c, s) = (p.yaw.cos().abs(), p.yaw.sin().abs());
            Vector3::new(c * size.x + s * size.y, s * size.x + c * size.y, size.z) / 2.0
        };
        for i in 0..bricks.len() {
            for j in i + 1..bricks.len() {
                let (a, b) = (&bricks[i], &bricks[j]);
                let (ha, hb) = (half(a), half(b));
                let overlap =
                    (0..3).all(|k| (a.center[k] - b.center[k]).abs() < ha[k] + hb[k] - 1e-6);
                if overlap {
                    return Err(SimError::Scenario {
                        field: "bricks",
                        value: i as f64,
                        why: "two bricks of the layout overlap (brick index in value)",
                    });
                }
            }
        }
        Ok(Layout {
            name: f.name.clone(),
            size,
            bricks,
        })
    }
}

/// The work cell: brick basket, mortar tray with scraper, wall base, as boxes; returns the scene
/// and the poses above the basket and above the tray.
pub fn work_cell() -> (Scene, Vector3<f64>, Vector3<f64>) {
    let basket = Vector3::new(0.05, -0.38, 0.05);
    let tray = Vector3::new(-0.25, -0.30, 0.03);
    let scene = Scene {
        boxes: vec![
            BoxObstacle {
                center: basket,
                half: Vector3::new(0.08, 0.06, 0.05),
            },
            BoxObstacle {
                center: tray,
                half: Vector3::new(0.08, 0.08, 0.03),
            },
        ],
    };
    (
        scene,
        basket + Vector3::new(0.0, 0.0, 0.12),
        tray + Vector3::new(0.0, 0.0, 0.12),
    )
}

/// What one brick gave.
#[derive(Debug, Clone, Serialize)]
pub struct BrickResult {
    /// Index in build order.
    pub index: usize,
    /// Design placement.
    pub design: BrickPlacement,
    /// Where it ended up, m.
    pub actual: [f64; 3],
    /// The press.
    pub press: PressSummary,
    /// Travel time of the planned moves before the press, s.
    pub travel_s: f64,
}

/// The built wall against its design (Tables 5-6).
#[derive(Debug, Clone, Serialize)]
pub struct WallSummary {
    /// Strategy.
    pub method: Method,
    /// Bricks laid.
    pub bricks: usize,
    /// Largest deviation of a brick corner from the design, mm.
    pub shape_max_deviation_mm: f64,
    /// RMS deviation over all brick corners, mm.
    pub shape_rmse_mm: f64,
    /// Mean peak contact force, N.
    pub f_max_mean_n: f64,
    /// Standard deviation of the peak contact force, N.
    pub f_max_std_n: f64,
    /// Total planned travel time, s.
    pub travel_s: f64,
}

/// A planned travel move, kept for the log.
#[derive(Debug, Clone)]
pub struct Move {
    /// The timed path.
    pub path: TimedPath,
}

/// Everything a wall build produced.
#[derive(Debug, Clone)]
pub struct WallBuild {
    /// Per-brick results in build order.
    pub results: Vec<BrickResult>,
    /// Shape error and force statistics.
    pub summary: WallSummary,
    /// The planned travel moves, three per brick (basket, mortar tray, above the target).
    pub moves: Vec<Move>,
    /// Each press's time series.
    pub traces: Vec<Vec<TraceRow>>,
}

/// Tool-down pose at `p` with yaw.
fn tool_down(p: Vector3<f64>, yaw: f64) -> Se3 {
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    Se3::new(*r.matrix(), p)
}

const Q_HOME: [f64; 6] = [0.0, 0.7, 1.5, 0.0, 0.94, 0.0];

/// IK for a tool-down pose from a warm start; an error names the unreachable brick.
fn solve(
    model: &Model,
    data: &mut Data,
    brick_frame: usize,
    pose: &Se3,
    warm: &[f64],
    what: &str,
) -> Result<Vec<f64>, SimError> {
    let mut q = warm.to_vec();
    // Face the target with the base joint first: damped least squares then only fine-tunes.
    q[0] = pose.translation.y.atan2(pose.translation.x);
    inverse_kinematics(
        model,
        data,
        brick_frame,
        pose,
        &mut q,
        &IkSettings {
            max_iterations: 200,
            ..IkSettings::default()
        },
    )
    .map_err(|_| SimError::Scenario {
        field: "bricks",
        value: pose.translation.norm(),
        why: if what.is_empty() {
            "a pose is out of reach"
        } else {
            "a brick placement is out of reach (distance from the base, m, in value)"
        },
    })?;
    Ok(q)
}

/// Builds the wall with `method`, returning the per-brick results, the summary and the planned
/// travel moves. Every pose is checked for reach before anything moves.
pub fn build_wall(
    s: &Scenario,
    layout: &Layout,
    method: Method,
    f_d: f64,
) -> Result<WallBuild, SimError> {
    let (model, brick_frame) = arm::model_with_brick()?;
    let mut data = Data::new(&model);
    let (mut scene, above_basket, above_tray) = work_cell();
    let approach = 0.06;
    let mut targets = Vec::new();
    let mut warm = Q_HOME.to_vec();
    for b in &layout.bricks {
        let c = Vector3::new(b.center[0], b.center[1], b.center[2]);
        let q_place = solve(
            &model,
            &mut data,
            brick_frame,
            &tool_down(c, b.yaw),
            &warm,
            "brick",
        )?;
        let q_above = solve(
            &model,
            &mut data,
            brick_frame,
            &tool_down(c + Vector3::new(0.0, 0.0, approach), b.yaw),
            &q_place,
            "brick",
        )?;
        warm = q_above.clone();
        targets.push((q_above, tool_down(c, b.yaw)));
    }
    let q_basket = solve(
        &model,
        &mut data,
        brick_frame,
        &tool_down(above_basket, 0.0),
        &Q_HOME,
        "",
    )?;
    let q_tray = solve(
        &model,
        &mut data,
        brick_frame,
        &tool_down(above_tray, 0.0),
        &Q_HOME,
        "",
    )?;
    let mut cm = CollisionModel::new(&model, brick_frame, 0.035, 0.005);
    // Shoulder to wrist, then the thin gripper segment that carries the brick.
    cm.radii = vec![0.06, 0.05, 0.045, 0.035, 0.035, 0.02, 0.02];
    let v_max: Vec<f64> = model
        .joints
        .iter()
        .map(|j| 0.5 * j.limits.velocity)
        .collect();
    let a_max = vec![2.0; model.nv()];
    let mut q = Q_HOME.to_vec();
    let mut moves = Vec::new();
    let mut results = Vec::new();
    let mut traces = Vec::new();
    for (i, (b, (q_above, pose))) in layout.bricks.iter().zip(&targets).enumerate() {
        let seed = brick_seed(s.seed, i as u64);
        let mut rng = SeededRng::new(seed);
        let mut travel = 0.0;
        for goal in [&q_basket, &q_tray, q_above] {
            let settings = PlannerSettings {
                seed,
                ..PlannerSettings::default()
            };
            let raw = plan(&model, &mut cm, &scene, &q, goal, &settings)?;
            let short = shortcut(&model, &mut cm, &scene, &raw, 50, settings.resolution, seed)?;
            let path = parameterize(
                &smooth(&model, &mut cm, &scene, &short, 40)?,
                &v_max,
                &a_max,
                100,
            )?;
            travel += path.duration();
            moves.push(Move { path });
            q = goal.clone();
        }
        // Dip and scrape: this brick's mortar thickness; gripping and basket errors move it.
        let thickness = s.draw_thickness(&mut rng);
        let grip = Vector3::new(0.4e-3 * rng.gauss(), 0.4e-3 * rng.gauss(), 0.0);
        let basket = Vector3::new(0.6e-3 * rng.gauss(), 0.6e-3 * rng.gauss(), 0.0);
        let spec = BrickSpec {
            index: i as u64,
            thickness,
            mortar: s.draw_plant_mortar(&mut rng)?,
            seed,
        };
        let (press, trace) = run_press_at(s, method, f_d, &spec, true, Some(*pose))?;
        let lateral = grip + basket;
        // The press ends at x = position_error along the press axis (down).
        let actual = [
            b.center[0] + lateral.x,
            b.center[1] + lateral.y,
            b.center[2] - press.position_error_mm * 1e-3,
        ];
        results.push(BrickResult {
            index: i,
            design: *b,
            actual,
            press,
            travel_s: travel,
        });
        traces.push(trace);
        // The laid brick becomes an obstacle for the moves that follow.
        scene.boxes.push(BoxObstacle {
            center: Vector3::new(actual[0], actual[1], actual[2]),
            half: layout.size * 0.5,
        });
        q = q_above.clone();
    }
    let summary = summarize(method, layout, &results);
    Ok(WallBuild {
        results,
        summary,
        moves,
        traces,
    })
}

/// Corner deviations of the built wall against the design, and the force statistics.
fn summarize(method: Method, layout: &Layout, results: &[BrickResult]) -> WallSummary {
    let mut devs = Vec::new();
    for r in results {
        let (c, s) = (r.design.yaw.cos(), r.design.yaw.sin());
        for corner in 0..8 {
            let l = Vector3::new(
                if corner & 1 == 0 { -0.5 } else { 0.5 } * layout.size.x,
                if corner & 2 == 0 { -0.5 } else { 0.5 } * layout.size.y,
                if corner & 4 == 0 { -0.5 } else { 0.5 } * layout.size.z,
            );
            let rot = Vector3::new(c * l.x - s * l.y, s * l.x + c * l.y, l.z);
            let design =
                Vector3::new(r.design.center[0], r.design.center[1], r.design.center[2]) + rot;
            let actual = Vector3::new(r.actual[0], r.actual[1], r.actual[2]) + rot;
            devs.push((actual - design).norm() * 1e3);
        }
    }
    let f: Vec<f64> = results.iter().map(|r| r.press.f_max_n).collect();
    let n = f.len() as f64;
    let mean = f.iter().sum::<f64>() / n;
    let std = if f.len() > 1 {
        (f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    WallSummary {
        method,
        bricks: results.len(),
        shape_max_deviation_mm: devs.iter().cloned().fold(0.0, f64::max),
        shape_rmse_mm: (devs.iter().map(|d| d * d).sum::<f64>() / devs.len().max(1) as f64).sqrt(),
        f_max_mean_n: mean,
        f_max_std_n: std,
        travel_s: results.iter().map(|r| r.travel_s).sum(),
    }
}
