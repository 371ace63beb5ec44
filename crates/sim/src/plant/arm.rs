//! The shipped arm pressing the brick along the tool axis, integrated with ABA at a substep
//! under the 1 kHz P-PI joint controller, whose feedforward comes from a perturbed
//! ("identified") copy of the model. Nothing here assumes the arm's number of joints.

use super::{Contact, PlantState};
use crate::config::{BrickSpec, BrickStream, SimConfig};
use crate::sensor::{calibrate_payload, LoadCell};
use crate::SimError;
use nalgebra::{DVector, Vector3};
use trowel_fpc::Command;
use trowel_rng::Draw;
use trowel_robot::control::{JointController, JointReference, PpiGains};
use trowel_robot::ik::PressLine;
use trowel_robot::spatial::{Force, Se3};
use trowel_robot::{
    aba_from_kinematics, aba_with_armature, arm, forward_kinematics,
    frame_jacobian_from_kinematics, frame_placement, friction, friction_linearised,
    model_parameters, with_parameters, Data, FrameId, JacobianFrame, Model,
};

/// Coulomb friction is smoothed as tanh(q̇/ε) in the plant, ε in rad/s: small enough to act at
/// press speeds, large enough for explicit integration at 0.1 ms on the lightest wrist joint.
pub const FRICTION_SMOOTHING: f64 = 0.05;

/// Velocity and position loop bandwidths of the joint cascade, rad/s (`PpiGains::from_bandwidths`).
pub const JOINT_BANDWIDTHS: (f64, f64) = (120.0, 30.0);

/// Tilts of the wrist joint for the static payload calibration, rad; reads per pose before
/// averaging starts (the cell's filter and transport settle), and reads averaged.
const CALIBRATION_TILTS: [f64; 5] = [-0.6, -0.3, 0.0, 0.3, 0.6];
const CALIBRATION_SETTLE: usize = 100;
const CALIBRATION_SAMPLES: usize = 50;

/// Where the brick is placed by default: 0.42 m in front of the base, 0.12 m up, tool down.
pub fn target_pose() -> Se3 {
    Se3::new(
        *nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI).matrix(),
        Vector3::new(0.42, 0.027, 0.12),
    )
}

/// The arm press plant and its joint controller.
#[derive(Debug, Clone)]
pub struct ArmPlant {
    truth: Model,
    data: Data,
    /// Kinematics of the tick's joint reference, apart from `data`, which keeps the joints'.
    reference_data: Data,
    /// Whether `data`, `axis_row` and the contact hold the kinematics at the current q (the
    /// implicit substep ends with them), so the next substep need not compute them again.
    kinematics_current: bool,
    brick: FrameId,
    last_body: usize,
    brick_in_body: Se3,
    line: PressLine,
    controller: JointController,
    contact: Contact,
    x_contact: f64,
    axis: Vector3<f64>,
    p_target: Vector3<f64>,
    substeps: usize,
    h: f64,
    implicit: bool,
    /// h ∂τ_friction/∂q̇ per joint, the armature of the implicit step (∂τ_f/∂q̇ until scaled).
    armature: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    refs: [Vec<f64>; 3],
    tau: Vec<f64>,
    applied: Vec<f64>,
    axis_row: Vec<f64>,
    f_ext: Vec<Force>,
    setpoint: Option<f64>,
    state: PlantState,
    /// Payload mass below the load cell from the static-pose calibration, kg.
    pub payload_mass: f64,
}

impl ArmPlant {
    /// The arm holding `brick` above its mortar, pressing onto the placement `target` (brick
    /// centre at the end of the press, tool axis along the press direction). Its feedforward
    /// model has every body and friction coefficient off by up to `cfg`'s model error, drawn
    /// from the brick's own stream; its load cell's payload comes from a static calibration.
    pub fn new(cfg: &SimConfig, brick: &BrickSpec, target: Se3) -> Result<Self, SimError> {
        let (truth, brick_frame) = arm::model_with_brick()?;
        let n = truth.nv();
        let mut rng = brick.stream(BrickStream::ArmModel);
        let pi = model_parameters(&truth);
        let mut perturbed = pi.clone();
        let per_body = trowel_robot::PARAMS_PER_BODY;
        let body_params = per_body * truth.nbodies();
        for b in 0..truth.nbodies() {
            let f = 1.0 + cfg.arm.model_error * rng.range(-1.0, 1.0);
            for k in 0..per_body {
                perturbed[per_body * b + k] = pi[per_body * b + k] * f;
            }
        }
        for k in body_params..pi.len() {
            perturbed[k] = pi[k] * (1.0 + cfg.arm.model_error * rng.range(-1.0, 1.0));
        }
        let identified = with_parameters(&truth, perturbed.as_slice())?;
        let axis = target.rotation * Vector3::z();
        let line = PressLine::new(&truth, brick_frame, target, axis, &arm::Q_PRESS)?;
        let mut data = Data::new(&truth);
        let q_target = joints_at(&line, &truth, 0.0)?;
        let (omega_v, omega_p) = JOINT_BANDWIDTHS;
        let gains = PpiGains::from_bandwidths(&truth, &q_target, omega_v, omega_p)?;
        let controller = JointController::new(&truth, gains, Some(identified))?
            .with_friction_smoothing(FRICTION_SMOOTHING);
        let last_body = truth.frames[brick_frame].parent.unwrap_or(n - 1);
        let brick_in_body = truth.frames[brick_frame].placement;
        let payload_mass = calibrate_tool(cfg, brick, &truth, &mut data, &q_target)?;
        let dt = cfg.dt();
        let substeps = (dt / cfg.arm.substep).round().max(1.0) as usize;
        let x_contact = -(brick.thickness - cfg.mortar.gap);
        // The press starts at rest above the mortar; the press loop holds it there while the
        // load cell is zeroed.
        let x0 = x_contact - cfg.mortar.clearance;
        let q0 = joints_at(&line, &truth, x0)?;
        let contact = Contact::new(brick.mortar.plant()?, cfg.gripper.stiffness);
        Ok(ArmPlant {
            reference_data: data.clone(),
            data,
            kinematics_current: false,
            brick: brick_frame,
            last_body,
            brick_in_body,
            line,
            controller,
            contact,
            x_contact,
            axis,
            p_target: target.translation,
            substeps,
            h: dt / substeps as f64,
            implicit: cfg.arm.integrator == crate::config::ArmIntegrator::Implicit,
            armature: vec![0.0; n],
            q: q0,
            v: vec![0.0; n],
            refs: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            tau: vec![0.0; n],
            applied: vec![0.0; n],
            axis_row: vec![0.0; n],
            f_ext: vec![Force::zero(); truth.nbodies()],
            setpoint: None,
            state: PlantState {
                x: x0,
                x_brick: x0,
                ..PlantState::default()
            },
            payload_mass,
            truth,
        })
    }

    /// The joint configuration at the end of the press (the press line's target).
    pub fn target_joints(&self) -> Result<Vec<f64>, SimError> {
        joints_at(&self.line, &self.truth, 0.0)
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
        // x̃ (Eq. 22) is where the tool must be at the end of this tick; over the tick the
        // reference runs from the previous set-point at v_r. Tracking x̃ itself from the tick's
        // start would lead by v_r δt, and the position gain would add K_p v_r δt to the speed:
        // the arm would press ~3 % faster than commanded and overshoot F_d.
        let start = self.setpoint.unwrap_or(self.state.x);
        self.setpoint = Some(cmd.x_ref);
        self.line
            .reference(&self.truth, (start, cmd.v_ref, cmd.a_ref), (q_r, v_r, a_r))?;
        // The contact wrench on the brick, as a body force on the last body (body frame).
        forward_kinematics(&self.truth, &mut self.reference_data, q_r)?;
        let r = self.reference_data.kinematics.o_m_i[self.last_body].rotation;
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
        // Held over the tick's substeps, as a drive holds its torque command.
        self.tau.copy_from_slice(tau);
        for _ in 0..self.substeps {
            if self.implicit {
                self.implicit_substep()?;
            } else {
                self.explicit_substep()?;
            }
        }
        Ok(())
    }

    /// Forward kinematics at q, the press-axis row of the brick Jacobian into `axis_row`, and
    /// the brick's press-axis position and velocity (m, m/s).
    fn axis_kinematics(&mut self) -> Result<(f64, f64), SimError> {
        // One kinematics pass serves the Jacobian, the contact and ABA.
        forward_kinematics(&self.truth, &mut self.data, &self.q)?;
        let j = frame_jacobian_from_kinematics(
            &self.truth,
            &mut self.data,
            self.brick,
            JacobianFrame::World,
        )?;
        for (i, r) in self.axis_row.iter_mut().enumerate() {
            *r = self.axis.x * j[(0, i)] + self.axis.y * j[(1, i)] + self.axis.z * j[(2, i)];
        }
        let xdot: f64 = self.axis_row.iter().zip(&self.v).map(|(r, v)| r * v).sum();
        let p = frame_placement(&self.truth, &self.data, self.brick)?.translation;
        Ok((self.axis.dot(&(p - self.p_target)), xdot))
    }

    /// The held τ minus the contact force f (Jᵀ F, F = −f along the axis at the brick) minus the
    /// friction at q̇, into `applied`.
    fn applied_torque(&mut self, f: f64) -> Result<(), SimError> {
        let fr = friction(&self.truth, &mut self.data, &self.v, FRICTION_SMOOTHING)?;
        subtract_loads(&mut self.applied, &self.tau, &self.axis_row, f, fr);
        Ok(())
    }

    /// Semi-implicit Euler on ABA's accelerations; the state reported is the substep's start.
    fn explicit_substep(&mut self) -> Result<(), SimError> {
        let h = self.h;
        let (x, xdot) = self.axis_kinematics()?;
        let f = self.contact.step(x - self.x_contact, h);
        let x_brick = self.contact.brick_position(x, self.x_contact);
        self.applied_torque(f)?;
        let acc = aba_from_kinematics(&self.truth, &mut self.data, &self.v, &self.applied)?;
        let a_x = advance(&mut self.q, &mut self.v, &self.axis_row, acc, h);
        self.kinematics_current = false;
        self.state = PlantState {
            x,
            x_brick,
            v: xdot,
            a: a_x,
            f_contact: f,
        };
        Ok(())
    }

    /// Linearly implicit in the friction: τ_f(q̇ + h q̈) ≈ τ_f(q̇) + D h q̈, so each substep
    /// solves (M + h D) q̈ = τ − τ_f(q̇) − …, D = Fc sech²(q̇/ε)/ε + Fv ≥ 0 per joint, by ABA
    /// with h D as armature. The contact force is held from the substep's start, and the state
    /// reported, the contact committed, at its end: at one substep per tick a state read at the
    /// start would be a whole tick old.
    fn implicit_substep(&mut self) -> Result<(), SimError> {
        let h = self.h;
        if !self.kinematics_current {
            self.axis_kinematics()?;
        }
        let fr = friction_linearised(
            &self.truth,
            &mut self.data,
            &self.v,
            FRICTION_SMOOTHING,
            &mut self.armature,
        )?;
        subtract_loads(
            &mut self.applied,
            &self.tau,
            &self.axis_row,
            self.state.f_contact,
            fr,
        );
        for d in self.armature.iter_mut() {
            *d *= h;
        }
        let acc = aba_with_armature(
            &self.truth,
            &mut self.data,
            &self.v,
            &self.applied,
            &self.armature,
        )?;
        let a_x = advance(&mut self.q, &mut self.v, &self.axis_row, acc, h);
        let (x, xdot) = self.axis_kinematics()?;
        self.kinematics_current = true;
        let f = self.contact.step(x - self.x_contact, h);
        self.state = PlantState {
            x,
            x_brick: self.contact.brick_position(x, self.x_contact),
            v: xdot,
            a: a_x,
            f_contact: f,
        };
        Ok(())
    }
}

/// `applied` = τ − Jᵀ F − τ_f: the held torque less the contact force f along the axis (Jᵀ F,
/// F = −f along the axis at the brick, `row` the Jacobian's press-axis row) and the friction.
fn subtract_loads(applied: &mut [f64], tau: &[f64], row: &[f64], f: f64, fr: &DVector<f64>) {
    for i in 0..applied.len() {
        applied[i] = tau[i] - row[i] * f - fr[i];
    }
}

/// One semi-implicit Euler step of the joints with accelerations `acc` over `h`: q̇ first, then
/// q with the new q̇. Returns the press-axis acceleration J q̈ (`row` is J's press-axis row; the
/// J̇ q̇ term is negligible at press speeds).
fn advance(q: &mut [f64], v: &mut [f64], row: &[f64], acc: &DVector<f64>, h: f64) -> f64 {
    for i in 0..q.len() {
        v[i] += acc[i] * h;
        q[i] += v[i] * h;
    }
    row.iter().zip(acc.iter()).map(|(r, a)| r * a).sum()
}

/// The joints that put the brick at press-axis position `x` (m) on `line`.
fn joints_at(line: &PressLine, model: &Model, x: f64) -> Result<Vec<f64>, SimError> {
    let mut l = line.clone();
    let n = model.nv();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    l.reference(model, (x, 0.0, 0.0), (&mut q, &mut qd, &mut qdd))?;
    Ok(q)
}

/// The static-pose payload calibration of the load cell (tool tilted by the wrist), returning
/// the mass below the cell; an error if the poses cannot separate mass from bias.
fn calibrate_tool(
    cfg: &SimConfig,
    brick: &BrickSpec,
    model: &Model,
    data: &mut Data,
    q: &[f64],
) -> Result<f64, SimError> {
    let cell = model.frame_id("load_cell")?;
    let true_mass = arm::payload_below_cell();
    let quiet = crate::config::SensorConfig {
        faults: Vec::new(),
        ..cfg.sensor.clone()
    };
    let dt = cfg.dt();
    let mut sensor = LoadCell::new(&quiet, brick.stream(BrickStream::Calibration), dt);
    let mut poses = Vec::new();
    for (k, tilt) in CALIBRATION_TILTS.iter().enumerate() {
        let mut qt = q.to_vec();
        qt[arm::TILT_JOINT] += tilt;
        forward_kinematics(model, data, &qt)?;
        let axis = frame_placement(model, data, cell)?.rotation * Vector3::z();
        let g_along = model.gravity.dot(&axis);
        // Static: the cell carries the tool's weight, read as compression positive along the axis.
        let (mut sum, mut count) = (0.0, 0);
        for i in 0..CALIBRATION_SETTLE + CALIBRATION_SAMPLES {
            let r = sensor.read(k as f64 + i as f64 * dt, -true_mass * g_along);
            if i >= CALIBRATION_SETTLE && r.is_finite() {
                sum += r;
                count += 1;
            }
        }
        poses.push((g_along, sum / count.max(1) as f64));
    }
    calibrate_payload(&poses)
        .map(|(m, _)| m)
        .ok_or(SimError::Scenario {
            field: "sensor",
            value: 0.0,
            why: "payload calibration poses are degenerate",
        })
}
