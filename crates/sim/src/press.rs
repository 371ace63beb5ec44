//! One simulated press: load cell -> press strategy -> plant, every control tick.

use crate::calibration::Calibration;
use crate::config::{BrickSpec, BrickStream, PlantKind, SimConfig};
use crate::plant::{target_pose, ArmPlant, AxisPlant, Contact, PlantState, G_ALONG_AXIS};
use crate::sensor::LoadCell;
use crate::strategy::Method;
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::{Measurement, PressStrategy, Stage};
use trowel_robot::arm;
use trowel_robot::spatial::Se3;

/// Time the brick rests above the mortar while the load cell is zeroed, s.
const ZERO_CALIBRATION_S: f64 = 0.1;

/// The plant a press runs on.
enum Plant {
    Axis(Box<AxisPlant>),
    Arm(Box<ArmPlant>),
}

impl Plant {
    fn state(&self) -> PlantState {
        match self {
            Plant::Axis(p) => p.state(),
            Plant::Arm(p) => p.state(),
        }
    }

    fn tick(&mut self, cmd: &trowel_fpc::Command<f64>, f_c: f64, dt: f64) -> Result<(), SimError> {
        match self {
            Plant::Axis(p) => p.tick(cmd, dt),
            Plant::Arm(p) => p.tick(cmd, if f_c.is_finite() { f_c } else { 0.0 }, dt)?,
        }
        Ok(())
    }
}

/// One control tick of a press, for logs and plots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceRow {
    /// Time since the press started, s.
    pub t: f64,
    /// Tool position on the press axis, m (target 0): what the controller reads.
    pub x: f64,
    /// Brick position on the press axis, m: behind the tool by the gripper's deflection.
    pub x_brick: f64,
    /// Tool velocity, m/s.
    pub v: f64,
    /// Reference position x̃, m.
    pub x_ref: f64,
    /// Reference velocity v_r, m/s.
    pub v_ref: f64,
    /// Commanded acceleration, m/s².
    pub a_ref: f64,
    /// True contact force, N.
    pub f_true: f64,
    /// Compensated load-cell force F_c, N (NaN while the reading is invalid).
    pub f_measured: f64,
    /// Estimated peak force F_hat, N (when regulating).
    pub f_hat: Option<f64>,
    /// Stage.
    pub stage: Stage,
    /// Joint positions, rad (arm plant).
    pub q: Option<Vec<f64>>,
    /// Joint velocities, rad/s (arm plant).
    pub qd: Option<Vec<f64>>,
}

/// What a press achieved.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PressSummary {
    /// Strategy.
    pub method: Method,
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Mortar thickness, mm.
    pub thickness_mm: f64,
    /// The brick's plant mortar: its law and parameters (SI).
    pub mortar: crate::plant::PlantMortar,
    /// Peak true contact force, N.
    pub f_max_n: f64,
    /// Final brick position minus target after settling, mm.
    pub position_error_mm: f64,
    /// Final velocity after settling, mm/s.
    pub final_velocity_mm_s: f64,
    /// Time from first contact to the end of the press, s.
    pub duration_s: f64,
    /// Faults that stopped the press.
    pub faults: Vec<crate::fault::PressFault>,
    /// The reachable range [low, high] when F_d was outside it, N: the strategy's verdict after
    /// the press (the adaptive strategy's by the law its press identified; the others' is the
    /// activation report).
    pub unreachable: Option<(f64, f64)>,
    /// Whether the press ended at the target (Done).
    pub completed: bool,
}

/// A press's summary and, when recorded, its ticks.
#[derive(Debug, Clone, PartialEq)]
pub struct PressRun {
    /// What it achieved.
    pub summary: PressSummary,
    /// Every tick (empty unless recorded).
    pub trace: Vec<TraceRow>,
}

/// Runs one press of `brick` with `method` toward `f_d` (N) at the default placement, the
/// strategy given what `calibration` found. With `record`, keeps every tick.
pub fn run_press(
    cfg: &SimConfig,
    calibration: &Calibration,
    method: Method,
    f_d: f64,
    brick: &BrickSpec,
    record: bool,
) -> Result<PressRun, SimError> {
    run_press_at(cfg, calibration, method, f_d, brick, record, target_pose())
}

/// As [`run_press`], with the arm pressing onto `target` (brick centre at the end of the press,
/// tool axis along the press); the axis plant ignores it.
pub fn run_press_at(
    cfg: &SimConfig,
    calibration: &Calibration,
    method: Method,
    f_d: f64,
    brick: &BrickSpec,
    record: bool,
    target: Se3,
) -> Result<PressRun, SimError> {
    let strategy = crate::strategy::build_strategy(cfg, calibration, method, f_d)?;
    run_press_with(cfg, &strategy, brick, record, target)
}

/// As [`run_press_at`] with a strategy already built by
/// [`build_strategy`](crate::strategy::build_strategy) for `cfg` (a campaign builds one per
/// method and F_d, not one per press); its method and F_d are the press's.
pub fn run_press_with(
    cfg: &SimConfig,
    strategy: &crate::strategy::Strategy,
    brick: &BrickSpec,
    record: bool,
    target: Se3,
) -> Result<PressRun, SimError> {
    let (method, f_d) = (strategy.method(), strategy.params().config().f_d);
    let dt = cfg.dt();
    let mortar = &cfg.mortar;
    let mut plant = match cfg.plant {
        PlantKind::Axis => Plant::Axis(Box::new(AxisPlant::new(
            Contact::new(brick.mortar.plant()?, cfg.gripper.stiffness),
            brick.thickness,
            mortar.gap,
            mortar.clearance,
        ))),
        PlantKind::Arm => Plant::Arm(Box::new(ArmPlant::new(cfg, brick, target)?)),
    };
    // Mass below the cell: gripper + brick; on the arm, as its static-pose calibration found it.
    let true_payload = arm::payload_below_cell();
    let payload = match &plant {
        Plant::Arm(p) => p.payload_mass,
        Plant::Axis(_) => true_payload,
    };
    let mut cell = LoadCell::new(&cfg.sensor, brick.stream(BrickStream::LoadCell), dt);
    // Pre-roll at rest above the mortar while the cell is zeroed (gravity of the payload and
    // bias), as before every press on the real robot. Faults are timed from the press start.
    let hold = trowel_fpc::Command {
        x_ref: plant.state().x,
        v_ref: 0.0,
        a_ref: 0.0,
    };
    let zero_ticks = (ZERO_CALIBRATION_S / dt).round() as usize;
    for k in 0..zero_ticks {
        let ps = plant.state();
        let t = (k as f64 - zero_ticks as f64) * dt;
        let reading = cell.read(t, ps.f_contact + true_payload * (ps.a - G_ALONG_AXIS));
        cell.calibrate_zero(reading);
        plant.tick(&hold, 0.0, dt)?;
    }
    // The brick starts at rest, as every strategy's initial state has it: it ramps to v0 at A_m.
    let mut state = strategy.initial_state();
    let mut trace = Vec::new();
    let (mut f_max, mut t, mut t_contact, mut t_end) = (0.0f64, 0.0, None, None);
    let mut a_cmd = 0.0;
    let max_ticks = (cfg.max_time / dt) as usize;
    let settle_ticks = match plant {
        Plant::Axis(_) => 0,
        Plant::Arm(_) => (cfg.arm.settle / dt).round() as usize,
    };
    let mut after = 0usize;
    for _ in 0..max_ticks {
        let ps = plant.state();
        // The cell carries the contact force plus the payload's weight and inertia (Eq. 14).
        let f_cell = ps.f_contact + true_payload * (ps.a - G_ALONG_AXIS);
        let reading = cell.read(t, f_cell);
        let f_c = cell.contact_force(reading, payload, a_cmd);
        let out = strategy.step(&mut state, &Measurement { x: ps.x, f_c, dt });
        a_cmd = out.command.a_ref;
        plant.tick(&out.command, f_c, dt)?;
        t += dt;
        let ns = plant.state();
        f_max = f_max.max(ns.f_contact);
        if t_contact.is_none() && ns.f_contact > 0.0 {
            t_contact = Some(t);
        }
        if record {
            let (q, qd) = match &plant {
                Plant::Arm(p) => {
                    let (q, v) = p.joints();
                    (Some(q.to_vec()), Some(v.to_vec()))
                }
                Plant::Axis(_) => (None, None),
            };
            trace.push(TraceRow {
                t,
                x: ns.x,
                x_brick: ns.x_brick,
                v: ns.v,
                x_ref: out.command.x_ref,
                v_ref: out.command.v_ref,
                a_ref: out.command.a_ref,
                f_true: ns.f_contact,
                f_measured: f_c,
                f_hat: out.f_hat,
                stage: out.stage,
                q,
                qd,
            });
        }
        let finished =
            matches!(out.stage, Stage::Done | Stage::SafeStop) && out.command.v_ref == 0.0;
        if finished {
            t_end.get_or_insert(t);
            after += 1;
            if after > settle_ticks {
                break;
            }
        }
    }
    let mut faults = Vec::new();
    let verdict = strategy.verdict(&state);
    let state = *state.as_ref();
    if let Some(f) = state.fault {
        faults.push(f.into());
    }
    if t_end.is_none() {
        faults.push(crate::fault::PressFault::Timeout {
            max_time_s: cfg.max_time,
        });
    }
    let end = plant.state();
    Ok(PressRun {
        summary: PressSummary {
            method,
            f_d_n: f_d,
            thickness_mm: brick.thickness * 1e3,
            mortar: brick.mortar,
            f_max_n: f_max,
            position_error_mm: end.x_brick * 1e3,
            final_velocity_mm_s: end.v * 1e3,
            duration_s: t_end.unwrap_or(t) - t_contact.unwrap_or(0.0),
            faults,
            unreachable: verdict.map(|u| (u.low, u.high)),
            completed: state.stage == Stage::Done,
        },
        trace,
    })
}
