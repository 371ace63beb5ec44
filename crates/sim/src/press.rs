//! One simulated press: load cell -> press strategy -> plant, every control tick.

use crate::plant::{ArmPlant, AxisPlant, PlantState, G_ALONG_AXIS};
use crate::scenario::{PlantKind, Scenario};
use crate::sensor::LoadCell;
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::{
    ConstantVelocity, Feedback, FeedforwardPlayback, Measurement, Output, PressParams, PressState,
    PressStrategy, Stage,
};
use trowel_mortar::Identified;
use trowel_robot::arm::Brick;

/// A press strategy, by the names the CLI uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Constant-velocity pressing (the 1 mm/s baseline).
    Constant,
    /// Feedforward playback of the profile solved for the nominal thickness.
    Feedforward,
    /// Force-position feedback control.
    Feedback,
}

impl Method {
    /// The CLI name.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Constant => "constant",
            Method::Feedforward => "feedforward",
            Method::Feedback => "feedback",
        }
    }
}

/// The three strategies behind one static dispatch.
enum Strategy {
    Constant(ConstantVelocity<f64>),
    Feedforward(FeedforwardPlayback<f64>),
    Feedback(Feedback<f64, Identified<f64>>),
}

impl Strategy {
    fn build(s: &Scenario, method: Method, f_d: f64) -> Result<Strategy, SimError> {
        let params = PressParams::new(s.press_config(f_d))?;
        let mortar = s.mortar()?;
        Ok(match method {
            Method::Constant => {
                Strategy::Constant(ConstantVelocity::new(params, s.constant_speed_mm_s * 1e-3)?)
            }
            Method::Feedforward => Strategy::Feedforward(FeedforwardPlayback::new(
                params,
                &mortar,
                s.thickness_mm * 1e-3,
                s.gap_mm * 1e-3,
            )?),
            Method::Feedback => Strategy::Feedback(Feedback::new(params, mortar)),
        })
    }

    fn initial_state(&self) -> PressState<f64> {
        match self {
            Strategy::Constant(x) => x.initial_state(),
            Strategy::Feedforward(x) => x.initial_state(),
            Strategy::Feedback(x) => x.initial_state(),
        }
    }

    fn step(&self, state: &mut PressState<f64>, m: &Measurement<f64>) -> Output<f64> {
        match self {
            Strategy::Constant(x) => x.step(state, m),
            Strategy::Feedforward(x) => x.step(state, m),
            Strategy::Feedback(x) => x.step(state, m),
        }
    }
}

/// The plant a press runs on.
enum Plant {
    Axis(AxisPlant),
    Arm(Box<ArmPlant>),
}

impl Plant {
    fn state(&self) -> PlantState {
        match self {
            Plant::Axis(p) => p.state(),
            Plant::Arm(p) => p.state(),
        }
    }
}

/// One brick: what is pressed, into what.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrickSpec {
    /// Index within a campaign (0 for a single press).
    pub index: u64,
    /// Mortar thickness under it, m.
    pub thickness: f64,
    /// The plant's mortar (may differ from the controller's model).
    pub mortar: Identified<f64>,
    /// Seed of its sensor noise and model perturbation.
    pub seed: u64,
}

/// One control tick of a press, for logs and plots.
#[derive(Debug, Clone, Serialize)]
pub struct TraceRow {
    /// Time since the press started, s.
    pub t: f64,
    /// Brick position on the press axis, m (target 0).
    pub x: f64,
    /// Brick velocity, m/s.
    pub v: f64,
    /// Reference position x̃, m.
    pub x_ref: f64,
    /// Reference velocity v_r, m/s.
    pub v_ref: f64,
    /// Commanded acceleration, m/s².
    pub a_ref: f64,
    /// True contact force, N.
    pub f_true: f64,
    /// Compensated load-cell force F_c, N.
    pub f_measured: f64,
    /// Estimated peak force F_hat, N (when regulating).
    pub f_hat: Option<f64>,
    /// Stage name.
    pub stage: &'static str,
    /// Joint positions (arm plant).
    pub q: Option<[f64; 6]>,
    /// Joint velocities (arm plant).
    pub qd: Option<[f64; 6]>,
}

/// What a press achieved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PressSummary {
    /// Strategy.
    pub method: Method,
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Mortar thickness, mm.
    pub thickness_mm: f64,
    /// Peak true contact force, N.
    pub f_max_n: f64,
    /// Final position minus target after settling, mm.
    pub position_error_mm: f64,
    /// Final velocity after settling, mm/s.
    pub final_velocity_mm_s: f64,
    /// Time from first contact to the end of the press, s.
    pub duration_s: f64,
    /// Faults that stopped the press.
    pub faults: Vec<String>,
    /// The reachable range at activation when F_d was outside it, N.
    pub unreachable: Option<(f64, f64)>,
    /// Whether the press ended at the target (Done).
    pub completed: bool,
}

/// Runs one press of `brick` with `method` toward `f_d` (N). With `record`, returns every tick.
pub fn run_press(
    s: &Scenario,
    method: Method,
    f_d: f64,
    brick: &BrickSpec,
    record: bool,
) -> Result<(PressSummary, Vec<TraceRow>), SimError> {
    run_press_at(s, method, f_d, brick, record, None)
}

/// As [`run_press`], with the arm pressing onto `target` (brick centre at the end of the press,
/// tool axis along the press) instead of the default placement.
pub fn run_press_at(
    s: &Scenario,
    method: Method,
    f_d: f64,
    brick: &BrickSpec,
    record: bool,
    target: Option<trowel_robot::spatial::Se3>,
) -> Result<(PressSummary, Vec<TraceRow>), SimError> {
    s.validate()?;
    let strategy = Strategy::build(s, method, f_d)?;
    let dt = 1.0 / s.control_hz;
    let mut plant = match s.plant {
        PlantKind::Axis => Plant::Axis(AxisPlant::new(
            brick.mortar,
            brick.thickness,
            s.gap_mm * 1e-3,
            s.clearance_mm * 1e-3,
        )),
        PlantKind::Arm => Plant::Arm(Box::new(match target {
            Some(t) => ArmPlant::new_at(s, brick.mortar, brick.thickness, brick.seed, t)?,
            None => ArmPlant::new(s, brick.mortar, brick.thickness, brick.seed)?,
        })),
    };
    // Mass below the cell: gripper + brick; on the arm, as its static-pose calibration found it.
    let payload = match &plant {
        Plant::Arm(p) => p.payload_mass,
        Plant::Axis(_) => 0.55 + Brick::paper().mass,
    };
    let true_payload = 0.55 + Brick::paper().mass;
    let mut cell = LoadCell::new(s, brick.seed ^ 0x5E45);
    // Pre-roll: 0.1 s at rest above the mortar while the cell is zeroed (gravity of the payload
    // and bias), as before every press on the real robot. Faults are timed from the press start.
    let hold = trowel_fpc::Command {
        x_ref: plant.state().x,
        v_ref: 0.0,
        a_ref: 0.0,
    };
    for k in 0..(0.1 / dt).round() as usize {
        let ps = plant.state();
        let reading = cell.read(
            -0.1 + k as f64 * dt,
            ps.f_contact + true_payload * (ps.a - G_ALONG_AXIS),
        );
        cell.calibrate_zero(reading);
        match &mut plant {
            Plant::Axis(p) => p.tick(&hold, dt),
            Plant::Arm(p) => p.tick(&hold, 0.0, dt)?,
        }
    }
    let mut state = strategy.initial_state();
    // The brick starts at rest: the strategy ramps to v0 at A_m.
    state.v = 0.0;
    let mut trace = Vec::new();
    let (mut f_max, mut t, mut t_contact, mut t_end) = (0.0f64, 0.0, None, None);
    let mut a_cmd = 0.0;
    let mut faults = Vec::new();
    let max_ticks = (s.max_time_s / dt) as usize;
    let settle_ticks = (s.settle_s / dt).round() as usize;
    let mut after = 0usize;
    for _ in 0..max_ticks {
        let ps = plant.state();
        // The cell carries the contact force plus the payload's weight and inertia (Eq. 14).
        let f_cell = ps.f_contact + true_payload * (ps.a - G_ALONG_AXIS);
        let reading = cell.read(t, f_cell);
        let f_c = cell.contact_force(reading, payload, a_cmd);
        let out = strategy.step(&mut state, &Measurement { x: ps.x, f_c, dt });
        a_cmd = out.command.a_ref;
        match &mut plant {
            Plant::Axis(p) => p.tick(&out.command, dt),
            Plant::Arm(p) => p.tick(&out.command, if f_c.is_finite() { f_c } else { 0.0 }, dt)?,
        }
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
                    let mut a = [0.0; 6];
                    let mut b = [0.0; 6];
                    a.copy_from_slice(q);
                    b.copy_from_slice(v);
                    (Some(a), Some(b))
                }
                Plant::Axis(_) => (None, None),
            };
            trace.push(TraceRow {
                t,
                x: ns.x,
                v: ns.v,
                x_ref: out.command.x_ref,
                v_ref: out.command.v_ref,
                a_ref: out.command.a_ref,
                f_true: ns.f_contact,
                f_measured: f_c,
                f_hat: out.f_hat,
                stage: stage_name(out.stage),
                q,
                qd,
            });
        }
        let finished =
            matches!(out.stage, Stage::Done | Stage::SafeStop) && out.command.v_ref == 0.0;
        if finished {
            t_end.get_or_insert(t);
            after += 1;
            let settled = match plant {
                Plant::Axis(_) => true,
                Plant::Arm(_) => after > settle_ticks,
            };
            if settled {
                break;
            }
        }
    }
    if let Some(f) = state.fault {
        faults.push(f.to_string());
    }
    if t_end.is_none() {
        faults.push(format!("press did not finish within {} s", s.max_time_s));
    }
    let end = plant.state();
    Ok((
        PressSummary {
            method,
            f_d_n: f_d,
            thickness_mm: brick.thickness * 1e3,
            f_max_n: f_max,
            position_error_mm: end.x * 1e3,
            final_velocity_mm_s: end.v * 1e3,
            duration_s: t_end.unwrap_or(t) - t_contact.unwrap_or(0.0),
            faults,
            unreachable: state.unreachable.map(|u| (u.low, u.high)),
            completed: state.stage == Stage::Done,
        },
        trace,
    ))
}

/// A stage's log name.
pub fn stage_name(stage: Stage) -> &'static str {
    match stage {
        Stage::Approach => "approach",
        Stage::Playback => "playback",
        Stage::Regulating(trowel_fpc::Case::Case1) => "case1",
        Stage::Regulating(trowel_fpc::Case::Case2) => "case2",
        Stage::Done => "done",
        Stage::SafeStop => "safe_stop",
    }
}
