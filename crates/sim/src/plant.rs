//! The two press plants. Both measure x along the press axis from the target (x_d = 0, first
//! contact at −(thickness − gap)) and apply the rate-form mortar of Eq. (30).

use crate::scenario::Scenario;
use crate::SimError;
use nalgebra::Vector3;
use trowel_fpc::Command;
use trowel_mortar::plant::{MortarPlant, Rate};
use trowel_mortar::Identified;
use trowel_robot::control::{JointController, JointReference, PpiGains};
use trowel_robot::identification::SeededRng;
use trowel_robot::ik::PressLine;
use trowel_robot::spatial::{Force, Se3};
use trowel_robot::{
    aba, arm, forward_kinematics, frame_jacobian, frame_placement, friction, model_parameters,
    with_parameters, Data, FrameId, JacobianFrame, Model,
};

/// Gravity along the press axis (pointing down), m/s².
pub const G_ALONG_AXIS: f64 = 9.81;

/// Coulomb friction is smoothed as tanh(q̇/ε) in the plant, ε in rad/s: small enough to act at
/// press speeds, large enough for explicit integration at 0.1 ms on the lightest wrist joint.
pub const FRICTION_SMOOTHING: f64 = 0.05;

/// The plant's state after a tick.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlantState {
    /// Brick position on the press axis, m.
    pub x: f64,
    /// Brick velocity on the press axis, m/s.
    pub v: f64,
    /// Brick acceleration on the press axis, m/s².
    pub a: f64,
    /// True contact force, N.
    pub f_contact: f64,
}

/// Perfect velocity tracking: the brick follows x̃ exactly.
#[derive(Debug, Clone)]
pub struct AxisPlant {
    mortar: Rate<Identified<f64>, f64>,
    x_contact: f64,
    state: PlantState,
}

impl AxisPlant {
    /// A brick at rest `clearance` above mortar of `thickness` (m) with final `gap`.
    pub fn new(mortar: Identified<f64>, thickness: f64, gap: f64, clearance: f64) -> Self {
        let x_contact = -(thickness - gap);
        Self {
            mortar: Rate::new(mortar),
            x_contact,
            state: PlantState {
                x: x_contact - clearance,
                v: 0.0,
                a: 0.0,
                f_contact: 0.0,
            },
        }
    }

    /// Applies one tick's command over `dt`.
    pub fn tick(&mut self, cmd: &Command<f64>, dt: f64) {
        self.state.a = cmd.a_ref;
        self.state.x = cmd.x_ref;
        self.state.v = cmd.v_ref;
        self.state.f_contact = self
            .mortar
            .step(self.state.x - self.x_contact, self.state.v, dt);
    }

    /// The current state.
    pub fn state(&self) -> PlantState {
        self.state
    }
}

/// The shipped arm pressing the brick straight down, integrated with ABA at a substep under the
/// 1 kHz P-PI joint controller with feedforward from an identified (perturbed) model.
#[derive(Debug, Clone)]
pub struct ArmPlant {
    truth: Model,
    data: Data,
    brick: FrameId,
    last_body: usize,
    brick_in_body: Se3,
    line: PressLine,
    controller: JointController,
    mortar: Rate<Identified<f64>, f64>,
    x_contact: f64,
    axis: Vector3<f64>,
    p_target: Vector3<f64>,
    substeps: usize,
    h: f64,
    q: Vec<f64>,
    v: Vec<f64>,
    refs: [Vec<f64>; 3],
    applied: Vec<f64>,
    f_ext: Vec<Force>,
    state: PlantState,
    /// Payload mass below the load cell from the static-pose calibration, kg.
    pub payload_mass: f64,
}

/// Where the brick is placed: 0.42 m in front of the base, 0.12 m up, tool axis down.
pub fn target_pose() -> Se3 {
    Se3::new(
        *nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI).matrix(),
        Vector3::new(0.42, 0.027, 0.12),
    )
}

/// A configuration near the press pose: shoulder and elbow bent so the tool points down.
const Q_GUESS: [f64; 6] = [0.0, 0.7, 1.5, 0.0, 0.94, 0.0];

impl ArmPlant {
    /// The arm with its brick and a feedforward model whose every body and friction coefficient
    /// is off by up to `scenario.model_error` (seeded), ready to press mortar of `thickness`.
    pub fn new(
        s: &Scenario,
        mortar: Identified<f64>,
        thickness: f64,
        seed: u64,
    ) -> Result<Self, SimError> {
        Self::new_at(s, mortar, thickness, seed, target_pose())
    }

    /// As [`ArmPlant::new`], pressing onto the brick placement `target` (brick centre at the end
    /// of the press, tool axis along the press direction).
    pub fn new_at(
        s: &Scenario,
        mortar: Identified<f64>,
        thickness: f64,
        seed: u64,
        target: Se3,
    ) -> Result<Self, SimError> {
        let (truth, brick) = arm::model_with_brick()?;
        let mut rng = SeededRng::new(seed);
        let pi = model_parameters(&truth);
        let mut perturbed = pi.clone();
        for b in 0..truth.nbodies() {
            let f = 1.0 + s.model_error * rng.range(-1.0, 1.0);
            for k in 0..10 {
                perturbed[10 * b + k] = pi[10 * b + k] * f;
            }
        }
        for k in 10 * truth.nbodies()..pi.len() {
            perturbed[k] = pi[k] * (1.0 + s.model_error * rng.range(-1.0, 1.0));
        }
        let identified = with_parameters(&truth, perturbed.as_slice())?;
        let axis = target.rotation * Vector3::z();
        let line = PressLine::new(&truth, brick, target, axis, &Q_GUESS)?;
        let mut data = Data::new(&truth);
        let q_target = {
            let mut l = line.clone();
            let (mut q, mut qd, mut qdd) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
            l.reference(&truth, (0.0, 0.0, 0.0), (&mut q, &mut qd, &mut qdd))?;
            q
        };
        let gains = PpiGains::from_bandwidths(&truth, &q_target, 120.0, 30.0)?;
        let controller = JointController::new(&truth, gains, Some(identified))?
            .with_friction_smoothing(FRICTION_SMOOTHING);
        let last_body = truth.frames[brick].parent.unwrap_or(truth.nv() - 1);
        let brick_in_body = truth.frames[brick].placement;
        forward_kinematics(&truth, &mut data, &q_target)?;
        let payload_mass = calibrate_tool(s, &truth, &mut data, &q_target, seed)?;
        let dt = 1.0 / s.control_hz;
        let substeps = (dt / (s.substep_ms * 1e-3)).round().max(1.0) as usize;
        let x_contact = -(thickness - s.gap_mm * 1e-3);
        let mut plant = ArmPlant {
            data,
            brick,
            last_body,
            brick_in_body,
            line,
            controller,
            mortar: Rate::new(mortar),
            x_contact,
            axis,
            p_target: target.translation,
            substeps,
            h: dt / substeps as f64,
            q: vec![0.0; 6],
            v: vec![0.0; 6],
            refs: [vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]],
            applied: vec![0.0; 6],
            f_ext: vec![Force::zero(); truth.nbodies()],
            state: PlantState::default(),
            payload_mass,
            truth,
        };
        // The press starts at rest above the mortar; the sim holds it there while the cell zeroes.
        let x0 = x_contact - s.clearance_mm * 1e-3;
        let [q, qd, qdd] = &mut plant.refs;
        plant
            .line
            .reference(&plant.truth, (x0, 0.0, 0.0), (q, qd, qdd))?;
        plant.q.copy_from_slice(q);
        plant.state = PlantState {
            x: x0,
            v: 0.0,
            a: 0.0,
            f_contact: 0.0,
        };
        Ok(plant)
    }

    /// The joint configuration at the end of the press (the press line's target).
    pub fn target_joints(&self) -> Result<Vec<f64>, SimError> {
        let mut l = self.line.clone();
        let (mut q, mut qd, mut qdd) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
        l.reference(&self.truth, (0.0, 0.0, 0.0), (&mut q, &mut qd, &mut qdd))?;
        Ok(q)
    }

    /// Joint positions and velocities.
    pub fn joints(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.v)
    }

    /// The true model (for logging frames).
    pub fn model(&self) -> &Model {
        &self.truth
    }

    /// The current state.
    pub fn state(&self) -> PlantState {
        self.state
    }

    /// One control tick: press reference -> IK -> P-PI with τ_ff = τ_r + Jᵀ F_e (Eq. 27, F_e
    /// the measured contact force `f_measured`) -> ABA substeps with contact as Jᵀ F.
    pub fn tick(&mut self, cmd: &Command<f64>, f_measured: f64, dt: f64) -> Result<(), SimError> {
        let [q_r, v_r, a_r] = &mut self.refs;
        self.line.reference(
            &self.truth,
            (cmd.x_ref, cmd.v_ref, cmd.a_ref),
            (q_r, v_r, a_r),
        )?;
        // The contact wrench on the brick, as a body force on the last body (body frame).
        forward_kinematics(&self.truth, &mut self.data, q_r)?;
        let r = self.data.kinematics.o_m_i[self.last_body].rotation;
        let f_body = r.transpose() * (-self.axis * f_measured.max(0.0));
        self.f_ext[self.last_body] = Force {
            linear: f_body,
            angular: self.brick_in_body.translation.cross(&f_body),
        };
        let reference = JointReference {
            q: q_r,
            v: v_r,
            a: a_r,
        };
        let tau = self
            .controller
            .step(&self.q, &self.v, &reference, Some(&self.f_ext), dt)?;
        let h = self.h;
        for _ in 0..self.substeps {
            // The press-axis row of the brick Jacobian: x-velocity per joint velocity.
            let mut row = [0.0; 6];
            {
                let j = frame_jacobian(
                    &self.truth,
                    &mut self.data,
                    &self.q,
                    self.brick,
                    JacobianFrame::World,
                )?;
                for (i, r) in row.iter_mut().enumerate() {
                    *r =
                        self.axis.x * j[(0, i)] + self.axis.y * j[(1, i)] + self.axis.z * j[(2, i)];
                }
            }
            let xdot: f64 = (0..6).map(|i| row[i] * self.v[i]).sum();
            let p = frame_placement(&self.truth, &self.data, self.brick)?.translation;
            let x = self.axis.dot(&(p - self.p_target));
            let f = self.mortar.step(x - self.x_contact, xdot, h);
            // Contact pushes the brick back along −axis: Jᵀ F with F = −f axis at the brick.
            for i in 0..6 {
                self.applied[i] = tau[i] - row[i] * f;
            }
            let fr = friction(&self.truth, &mut self.data, &self.v, FRICTION_SMOOTHING)?;
            for i in 0..6 {
                self.applied[i] -= fr[i];
            }
            let acc = aba(&self.truth, &mut self.data, &self.q, &self.v, &self.applied)?;
            // Press-axis acceleration J q̈ (the J̇ q̇ term is negligible at press speeds).
            let a_x: f64 = (0..6).map(|i| row[i] * acc[i]).sum();
            for i in 0..6 {
                self.v[i] += acc[i] * h;
                self.q[i] += self.v[i] * h;
            }
            self.state = PlantState {
                x,
                v: xdot,
                a: a_x,
                f_contact: f,
            };
        }
        Ok(())
    }
}

/// The static-pose payload calibration of the load cell (tool tilted by joint 5), returning the
/// mass below the cell; an error if the poses cannot separate mass from bias.
fn calibrate_tool(
    s: &Scenario,
    model: &Model,
    data: &mut Data,
    q: &[f64],
    seed: u64,
) -> Result<f64, SimError> {
    let cell = model.frame_id("load_cell")?;
    let true_mass: f64 = 0.55 + arm::Brick::paper().mass;
    let mut sensor = crate::sensor::LoadCell::new(
        &Scenario {
            faults: Vec::new(),
            ..s.clone()
        },
        seed ^ 0xCA11,
    );
    let mut poses = Vec::new();
    for (k, tilt) in [-0.6, -0.3, 0.0, 0.3, 0.6].iter().enumerate() {
        let mut qt = q.to_vec();
        qt[4] += tilt;
        forward_kinematics(model, data, &qt)?;
        let axis = frame_placement(model, data, cell)?.rotation * Vector3::z();
        let g_along = Vector3::new(0.0, 0.0, -9.81).dot(&axis);
        // Static: the cell carries the tool's weight, read as compression positive along the axis.
        let mut sum = 0.0;
        for i in 0..50 {
            sum += sensor.read(k as f64 + i as f64 * 1e-3, -true_mass * g_along);
        }
        poses.push((g_along, sum / 50.0));
    }
    crate::sensor::calibrate_payload(&poses)
        .map(|(m, _)| m)
        .ok_or(SimError::Scenario {
            field: "sensor",
            value: 0.0,
            why: "payload calibration poses are degenerate",
        })
}
