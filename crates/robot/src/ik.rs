//! Damped least-squares inverse kinematics and the Cartesian straight-line press of Sec. 3.4:
//! a press-axis position s(t) mapped to joint references.

use crate::spatial::Se3;
use crate::{
    forward_kinematics, frame_jacobian, frame_jacobian_from_kinematics, frame_placement, Data,
    FrameId, JacobianFrame, Model, RobotError,
};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Settings of [`inverse_kinematics`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSettings {
    /// Damping λ of (J Jᵀ + λ² 1)⁻¹, m.
    pub damping: f64,
    /// Stop when the pose error is below this (m and rad, 6-vector norm).
    pub tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            damping: 1e-3,
            tolerance: 1e-10,
            max_iterations: 100,
        }
    }
}

/// J Jᵀ + λ² 1 into a fixed 6×6, without the dynamic transpose a product would allocate.
fn damped_jjt(
    j: &nalgebra::OMatrix<f64, nalgebra::U6, nalgebra::Dyn>,
    lambda2: f64,
) -> Matrix6<f64> {
    let mut m = Matrix6::identity() * lambda2;
    for k in 0..j.ncols() {
        let c = j.column(k);
        for r in 0..6 {
            for s in 0..6 {
                m[(r, s)] += c[r] * c[s];
            }
        }
    }
    m
}

/// The rotation vector of R (log map), rad.
fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let cos = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    let angle = cos.acos();
    let w = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    if angle < 1e-9 {
        return w / 2.0;
    }
    if std::f64::consts::PI - angle < 1e-6 {
        // Near π the antisymmetric part vanishes: take the axis from the symmetric part.
        let b = (r + Matrix3::identity()) / 2.0;
        let k = (0..3)
            .max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)]))
            .unwrap_or(0);
        let axis = b.column(k) / b[(k, k)].max(1e-12).sqrt();
        return axis.normalize() * angle;
    }
    w * (angle / (2.0 * angle.sin()))
}

/// Pose error of `current` to `target`: [position error; rotation vector] in base axes.
fn pose_error(current: &Se3, target: &Se3) -> Vector6<f64> {
    let dp = target.translation - current.translation;
    let dr = log3(&(target.rotation * current.rotation.transpose()));
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Solves for q with frame `frame` at `target`, from `q` (overwritten with the solution), by
/// damped least squares Δq = Jᵀ (J Jᵀ + λ² 1)⁻¹ e, clamped to the joint limits. Returns the
/// iterations used; `Err` when the tolerance is not met within the cap (unreachable pose).
pub fn inverse_kinematics(
    model: &Model,
    data: &mut Data,
    frame: FrameId,
    target: &Se3,
    q: &mut [f64],
    settings: &IkSettings,
) -> Result<usize, RobotError> {
    let n = model.nv();
    let mut err_norm = f64::INFINITY;
    for it in 0..settings.max_iterations {
        forward_kinematics(model, data, q)?;
        let e = pose_error(&frame_placement(model, data, frame)?, target);
        err_norm = e.norm();
        if err_norm < settings.tolerance {
            return Ok(it);
        }
        // The placements at q are the ones just computed for the error.
        let j = frame_jacobian_from_kinematics(model, data, frame, JacobianFrame::World)?;
        let jjt = damped_jjt(j, settings.damping.powi(2));
        let y = jjt
            .cholesky()
            .ok_or(RobotError::Singular("the damped IK matrix J Jᵀ + λ² I"))?
            .solve(&e);
        for i in 0..n {
            let dq = j.column(i).dot(&y);
            let lim = &model.joints[i].limits;
            q[i] = (q[i] + dq).clamp(lim.lower, lim.upper);
        }
    }
    // Out of reach, or held against a joint limit.
    Err(RobotError::NotConverged {
        what: "inverse kinematics",
        iterations: settings.max_iterations,
        residual: err_norm,
    })
}

/// Where [`solve`] starts without a caller's guess: the middle of each joint's position limits,
/// or 0 for a joint without finite ones (continuous), so the clamp to the limits never binds at
/// the start.
pub fn default_seed(model: &Model) -> Vec<f64> {
    model
        .joints
        .iter()
        .map(|j| {
            let (l, u) = (j.limits.lower, j.limits.upper);
            if l.is_finite() && u.is_finite() {
                0.5 * (l + u)
            } else {
                0.0
            }
        })
        .collect()
}

/// Joint positions that put `frame` at `target`: [`inverse_kinematics`] from `seed`, or from
/// [`default_seed`] without one.
pub fn solve(
    model: &Model,
    data: &mut Data,
    frame: FrameId,
    target: &Se3,
    seed: Option<&[f64]>,
    settings: &IkSettings,
) -> Result<Vec<f64>, RobotError> {
    let mut q = match seed {
        Some(s) if s.len() != model.nv() => {
            return Err(RobotError::Dimension {
                what: "seed",
                got: s.len(),
                expected: model.nv(),
            })
        }
        Some(s) => s.to_vec(),
        None => default_seed(model),
    };
    inverse_kinematics(model, data, frame, target, &mut q, settings)?;
    Ok(q)
}

/// A straight-line press along a fixed axis from a start pose, keeping the orientation: maps
/// the press-axis position, velocity and acceleration (m, m/s, m/s²) to joint references.
#[derive(Debug, Clone)]
pub struct PressLine {
    frame: FrameId,
    start: Se3,
    axis: Vector3<f64>,
    data: Data,
    q: Vec<f64>,
    settings: IkSettings,
    jacobian: nalgebra::OMatrix<f64, nalgebra::U6, nalgebra::Dyn>,
    q_step: Vec<f64>,
}

impl PressLine {
    /// A press of frame `frame` from pose `start` along the unit `axis` (base axes), with `q0`
    /// a joint configuration near the start (the IK warm start).
    pub fn new(
        model: &Model,
        frame: FrameId,
        start: Se3,
        axis: Vector3<f64>,
        q0: &[f64],
    ) -> Result<PressLine, RobotError> {
        let norm = axis.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(RobotError::BadArgument {
                what: "press axis norm",
                value: norm,
                why: "the press axis must be a non-zero finite vector",
            });
        }
        if q0.len() != model.nv() {
            return Err(RobotError::Dimension {
                what: "q0",
                got: q0.len(),
                expected: model.nv(),
            });
        }
        let mut line = PressLine {
            frame,
            start,
            axis: axis / norm,
            data: Data::new(model),
            q: q0.to_vec(),
            settings: IkSettings::default(),
            jacobian: nalgebra::OMatrix::<f64, nalgebra::U6, nalgebra::Dyn>::zeros(model.nv()),
            q_step: vec![0.0; model.nv()],
        };
        let mut q = line.q.clone();
        inverse_kinematics(model, &mut line.data, frame, &start, &mut q, &line.settings)?;
        line.q = q;
        Ok(line)
    }

    /// The pose at press position `s`.
    pub fn pose(&self, s: f64) -> Se3 {
        Se3::new(self.start.rotation, self.start.translation + self.axis * s)
    }

    /// Joint references (q, q̇, q̈) for press position, velocity and acceleration (s, v, a): q by IK
    /// (warm-started from the last call), q̇ = J⁺ (v axis) and q̈ = J⁺ (a axis − J̇ q̇), with J̇ q̇ by
    /// a directional difference of the Jacobian. Allocation-free after `new`.
    pub fn reference(
        &mut self,
        model: &Model,
        (s, v, a): (f64, f64, f64),
        (q, qd, qdd): (&mut [f64], &mut [f64], &mut [f64]),
    ) -> Result<(), RobotError> {
        let n = model.nv();
        let target = self.pose(s);
        let mut qw = std::mem::take(&mut self.q);
        let result = inverse_kinematics(
            model,
            &mut self.data,
            self.frame,
            &target,
            &mut qw,
            &self.settings,
        );
        self.q = qw;
        result?;
        q.copy_from_slice(&self.q);
        let twist = Vector6::new(
            self.axis.x * v,
            self.axis.y * v,
            self.axis.z * v,
            0.0,
            0.0,
            0.0,
        );
        let solve = |j: &nalgebra::OMatrix<f64, nalgebra::U6, nalgebra::Dyn>,
                     rhs: &Vector6<f64>,
                     out: &mut [f64]|
         -> Result<(), RobotError> {
            let jjt = damped_jjt(j, 1e-10);
            let y = jjt
                .cholesky()
                .ok_or(RobotError::Singular("the press line's Jacobian J Jᵀ"))?
                .solve(rhs);
            for (i, o) in out.iter_mut().enumerate() {
                *o = j.column(i).dot(&y);
            }
            Ok(())
        };
        // The IK converged on the placements at q, so its kinematics pass serves this Jacobian.
        self.jacobian.copy_from(frame_jacobian_from_kinematics(
            model,
            &mut self.data,
            self.frame,
            JacobianFrame::World,
        )?);
        solve(&self.jacobian, &twist, qd)?;
        let h = 1e-6;
        for i in 0..n {
            self.q_step[i] = q[i] + qd[i] * h;
        }
        let jh = frame_jacobian(
            model,
            &mut self.data,
            &self.q_step,
            self.frame,
            JacobianFrame::World,
        )?;
        let mut jdot_qd = Vector6::zeros();
        for i in 0..n {
            jdot_qd += (jh.column(i) - self.jacobian.column(i)) * (qd[i] / h);
        }
        let acc = Vector6::new(
            self.axis.x * a,
            self.axis.y * a,
            self.axis.z * a,
            0.0,
            0.0,
            0.0,
        ) - jdot_qd;
        solve(&self.jacobian, &acc, qdd)
    }
}
