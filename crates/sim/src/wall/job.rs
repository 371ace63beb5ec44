//! The wall-building job (Sec. 3.6, Tables 5-6, Fig. 18): per brick, pick, dip and scrape (the
//! mortar thickness is drawn here), plan to above the target (RRT-Connect, shortcut, cubic
//! spline, time-optimal parameterisation), press with the chosen strategy on the arm plant,
//! release and retract. Travel moves are played back kinematically (the planner guarantees the
//! limits); presses run the full arm dynamics.

use super::cell::WorkCell;
use super::layout::Layout;
use super::metrics::{summarize, WallSummary};
use super::result::BrickResult;
use crate::config::{BrickStream, SimConfig};
use crate::press::{run_press_at, TraceRow};
use crate::strategy::Method;
use crate::SimError;
use nalgebra::{Rotation3, Vector3};
use trowel_rng::Draw;
use trowel_robot::ik::{inverse_kinematics, IkSettings};
use trowel_robot::planning::{
    parameterize, plan, shortcut, smooth, BoxObstacle, CollisionModel, PlannerSettings, TimedPath,
};
use trowel_robot::spatial::Se3;
use trowel_robot::{arm, Data, FrameId, Model, RobotError};

/// How the job plans and where its errors come from; [`WallSettings::paper`] is the corner-wall
/// job of the paper's set-up.
#[derive(Debug, Clone, PartialEq)]
pub struct WallSettings {
    /// Height above the placement where the press line starts, m (0.06).
    pub approach_height: f64,
    /// IK iterations per pose (200).
    pub ik_iterations: usize,
    /// RRT-Connect settings; the seed is replaced by each brick's own.
    pub planner: PlannerSettings,
    /// Random shortcut attempts per path (50).
    pub shortcut_attempts: usize,
    /// Collision samples per spline segment while smoothing (40).
    pub smoothing_samples: usize,
    /// Grid points of the time-optimal parameterisation (100).
    pub topp_grid: usize,
    /// Fraction of each joint's URDF velocity limit the moves may use (0.5).
    pub speed_fraction: f64,
    /// Joint acceleration limit of the moves, rad/s² (2).
    pub joint_acceleration: f64,
    /// Clearance kept from every obstacle, m (0.005), and the tool capsule's radius, m (0.035).
    pub clearance: f64,
    /// Injected gripping error: standard deviation per horizontal axis, m (0.4 mm, sized to
    /// Table 5, see [`WallSettings::paper`]).
    pub grip_std: f64,
    /// Injected error of the brick's position in the basket: standard deviation per horizontal
    /// axis, m (0.6 mm, sized to Table 5, see [`WallSettings::paper`]).
    pub basket_std: f64,
}

impl WallSettings {
    /// The corner-wall job. Its gripping and basket errors are injected noise sized to reproduce
    /// Table 5 (the paper gives no sizes): σ = √(0.4² + 0.6²) = 0.72 mm per horizontal axis.
    pub fn paper() -> Self {
        // The paper names the sources of its shape error (basket misalignment, brick shape,
        // gripping; Sec. 3.6) but sizes none of them; its robot's 0.02 mm repeatability (Sec.
        // 3.1) is far too small to explain ~1 mm. So only their combined size is fixed, by
        // Table 5: a wall's expected corner RMSE is √2 σ = 1.02 mm against Table 5's 0.95-0.96
        // mm, within the 10 % a 24-brick wall's RMSE scatters by. Only σ reaches the metrics;
        // the 0.4 / 0.6 split is not from the paper, and brick shape is not modelled apart.
        // The errors are drawn per brick, not accumulated: the robot places absolutely (Sec. 3.6).
        Self {
            approach_height: 0.06,
            ik_iterations: 200,
            planner: PlannerSettings::default(),
            shortcut_attempts: 50,
            smoothing_samples: 40,
            topp_grid: 100,
            speed_fraction: 0.5,
            joint_acceleration: 2.0,
            clearance: 0.005,
            grip_std: 0.4e-3,
            basket_std: 0.6e-3,
        }
    }
}

/// The three planned travel moves that bring a brick to its press.
#[derive(Debug, Clone)]
pub struct BrickMoves {
    /// To above the basket (pick).
    pub to_basket: TimedPath,
    /// To above the mortar tray (dip and scrape).
    pub to_tray: TimedPath,
    /// To above the placement, where the press starts.
    pub to_wall: TimedPath,
}

impl BrickMoves {
    /// The moves in the order they are driven.
    pub fn in_order(&self) -> [&TimedPath; 3] {
        [&self.to_basket, &self.to_tray, &self.to_wall]
    }
}

/// Everything one brick of the build produced.
#[derive(Debug, Clone)]
pub struct BrickBuild {
    /// Its result.
    pub result: BrickResult,
    /// The moves that brought it to the wall.
    pub moves: BrickMoves,
    /// Its press's time series.
    pub trace: Vec<TraceRow>,
    /// The brick's own seed (its mortar, sensor noise, placement and planner streams).
    pub seed: u64,
}

/// A built wall.
#[derive(Debug, Clone)]
pub struct WallBuild {
    /// Per brick, in build order.
    pub bricks: Vec<BrickBuild>,
    /// Shape error and force statistics.
    pub summary: WallSummary,
}

/// Tool-down pose at `p` with yaw.
fn tool_down(p: Vector3<f64>, yaw: f64) -> Se3 {
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    Se3::new(*r.matrix(), p)
}

/// IK for a tool-down pose from a warm start; an error names the unreachable brick.
fn solve(
    model: &Model,
    data: &mut Data,
    frame: FrameId,
    pose: &Se3,
    warm: &[f64],
    settings: &WallSettings,
) -> Result<Vec<f64>, SimError> {
    let mut q = warm.to_vec();
    // Face the target with the base joint first: damped least squares then only fine-tunes.
    q[0] = pose.translation.y.atan2(pose.translation.x);
    match inverse_kinematics(
        model,
        data,
        frame,
        pose,
        &mut q,
        &IkSettings {
            max_iterations: settings.ik_iterations,
            ..IkSettings::default()
        },
    ) {
        Ok(_) => Ok(q),
        Err(RobotError::NotConverged { .. }) => Err(SimError::Scenario {
            field: "bricks",
            value: pose.translation.norm(),
            why: "a pose of the job is out of reach (distance from the base, m, in value)",
        }),
        Err(e) => Err(e.into()),
    }
}

/// Builds the wall with `method` at desired force `f_d` (N). Every pose is checked for reach
/// before anything moves.
pub fn build_wall(
    cfg: &SimConfig,
    layout: &Layout,
    method: Method,
    f_d: f64,
    settings: &WallSettings,
) -> Result<WallBuild, SimError> {
    let (model, brick_frame) = arm::model_with_brick()?;
    let mut data = Data::new(&model);
    let cell = WorkCell::corner_wall();
    let mut scene = cell.scene.clone();
    let mut targets = Vec::new();
    let mut warm = arm::Q_PRESS.to_vec();
    for b in &layout.bricks {
        let c = Vector3::new(b.center[0], b.center[1], b.center[2]);
        let place = tool_down(c, b.yaw);
        let q_place = solve(&model, &mut data, brick_frame, &place, &warm, settings)?;
        let above = tool_down(c + Vector3::new(0.0, 0.0, settings.approach_height), b.yaw);
        let q_above = solve(&model, &mut data, brick_frame, &above, &q_place, settings)?;
        warm = q_above.clone();
        targets.push((q_above, place));
    }
    let home = arm::Q_PRESS;
    let q_basket = solve(
        &model,
        &mut data,
        brick_frame,
        &tool_down(cell.above_basket, 0.0),
        &home,
        settings,
    )?;
    let q_tray = solve(
        &model,
        &mut data,
        brick_frame,
        &tool_down(cell.above_tray, 0.0),
        &home,
        settings,
    )?;
    let mut cm = CollisionModel::new(&model, brick_frame, 0.035, settings.clearance);
    cm.radii = arm::CAPSULE_RADII.to_vec();
    let v_max: Vec<f64> = model
        .joints
        .iter()
        .map(|j| settings.speed_fraction * j.limits.velocity)
        .collect();
    let a_max = vec![settings.joint_acceleration; model.nv()];
    let mut q = home.to_vec();
    let mut bricks = Vec::new();
    let calibration = crate::Calibration::for_methods(cfg, &[method])?;
    for (i, (b, (q_above, pose))) in layout.bricks.iter().zip(&targets).enumerate() {
        // Dip and scrape: this brick's mortar thickness and plant mortar.
        let spec = cfg.brick(i as u64)?;
        let planner = PlannerSettings {
            seed: spec.seed,
            ..settings.planner
        };
        let mut travel = |goal: &[f64], q: &mut Vec<f64>| -> Result<TimedPath, SimError> {
            let raw = plan(&model, &mut cm, &scene, q, goal, &planner)?;
            let short = shortcut(
                &model,
                &mut cm,
                &scene,
                &raw,
                settings.shortcut_attempts,
                planner.resolution,
                spec.seed,
            )?;
            let smooth = smooth(&model, &mut cm, &scene, &short, settings.smoothing_samples)?;
            let path = parameterize(&smooth, &v_max, &a_max, settings.topp_grid)?;
            *q = goal.to_vec();
            Ok(path)
        };
        let moves = BrickMoves {
            to_basket: travel(&q_basket, &mut q)?,
            to_tray: travel(&q_tray, &mut q)?,
            to_wall: travel(q_above, &mut q)?,
        };
        let travel_s = moves.in_order().iter().map(|m| m.duration()).sum();
        // The injected gripping and basket errors move the brick sideways, without turning it.
        let mut rng = spec.stream(BrickStream::Placement);
        let lateral = Vector3::new(
            settings.grip_std * rng.gauss() + settings.basket_std * rng.gauss(),
            settings.grip_std * rng.gauss() + settings.basket_std * rng.gauss(),
            0.0,
        );
        let run = run_press_at(cfg, &calibration, method, f_d, &spec, true, *pose)?;
        // The press ends at x = position_error along the press axis (down).
        let actual = [
            b.center[0] + lateral.x,
            b.center[1] + lateral.y,
            b.center[2] - run.summary.position_error_mm * 1e-3,
        ];
        // The laid brick becomes an obstacle for the moves that follow.
        scene.boxes.push(BoxObstacle {
            center: Vector3::new(actual[0], actual[1], actual[2]),
            half: layout.size * 0.5,
        });
        bricks.push(BrickBuild {
            result: BrickResult {
                index: i,
                design: *b,
                actual,
                press: run.summary,
                travel_s,
            },
            moves,
            trace: run.trace,
            seed: spec.seed,
        });
        q = q_above.clone();
    }
    let results: Vec<&BrickResult> = bricks.iter().map(|b| &b.result).collect();
    let summary = summarize(method, layout, &results);
    Ok(WallBuild { bricks, summary })
}
