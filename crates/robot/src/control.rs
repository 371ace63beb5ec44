//! Joint control of Sec. 3.2: a P-PI cascade (position P -> velocity PI -> torque) with
//! velocity feedforward and torque feedforward τ_ff = τ_r + Jᵀ F_e (Eq. 27) from a model.

use crate::spatial::Force;
use crate::{crba, friction, rnea_with_external, Data, Model, RobotError};

/// Per-joint gains of the cascade.
#[derive(Debug, Clone, PartialEq)]
pub struct PpiGains {
    /// Position gain K_p, 1/s (velocity command per rad of error).
    pub kp: Vec<f64>,
    /// Velocity proportional gain K_v, N·m·s/rad.
    pub kv: Vec<f64>,
    /// Velocity integral gain K_i, N·m/rad.
    pub ki: Vec<f64>,
}

impl PpiGains {
    /// Gains that give every joint the same loop bandwidths at pose `q`: K_v = ω_v M_ii,
    /// K_i = K_v ω_v / 4, K_p = ω_p (rad/s), the usual way to tune a cascade per axis.
    pub fn from_bandwidths(
        model: &Model,
        q: &[f64],
        omega_v: f64,
        omega_p: f64,
    ) -> Result<PpiGains, RobotError> {
        let mut data = Data::new(model);
        let m = crba(model, &mut data, q)?;
        let kv: Vec<f64> = (0..model.nv()).map(|i| omega_v * m[(i, i)]).collect();
        Ok(PpiGains {
            kp: vec![omega_p; model.nv()],
            ki: kv.iter().map(|k| k * omega_v / 4.0).collect(),
            kv,
        })
    }
}

/// A joint reference: position, velocity and acceleration, each length nv.
#[derive(Debug, Clone, Copy)]
pub struct JointReference<'a> {
    /// q_r, rad.
    pub q: &'a [f64],
    /// q̇_r, rad/s.
    pub v: &'a [f64],
    /// q̈_r, rad/s².
    pub a: &'a [f64],
}

/// The cascade with its integrator state and an optional feedforward model (typically an
/// identified one, so the feedforward carries realistic model error).
#[derive(Debug, Clone)]
pub struct JointController {
    gains: PpiGains,
    integral: Vec<f64>,
    feedforward: Option<(Model, Data)>,
    tau: Vec<f64>,
    effort: Vec<f64>,
    friction_smoothing: f64,
}

impl JointController {
    /// A controller for `model`'s joints; with `feedforward` it adds velocity and torque
    /// feedforward from that model, without it it is a plain P-PI.
    pub fn new(
        model: &Model,
        gains: PpiGains,
        feedforward: Option<Model>,
    ) -> Result<JointController, RobotError> {
        let n = model.nv();
        for (what, g) in [("kp", &gains.kp), ("kv", &gains.kv), ("ki", &gains.ki)] {
            if g.len() != n {
                return Err(RobotError::Dimension {
                    what,
                    got: g.len(),
                    expected: n,
                });
            }
        }
        if let Some(ff) = &feedforward {
            if ff.nv() != n {
                return Err(RobotError::Dimension {
                    what: "feedforward model",
                    got: ff.nv(),
                    expected: n,
                });
            }
        }
        Ok(JointController {
            gains,
            integral: vec![0.0; n],
            feedforward: feedforward.map(|m| {
                let d = Data::new(&m);
                (m, d)
            }),
            tau: vec![0.0; n],
            effort: model.joints.iter().map(|j| j.limits.effort).collect(),
            friction_smoothing: 1e-3,
        })
    }

    /// The velocity (rad/s) below which the feedforward's Coulomb term is smoothed as
    /// tanh(q̇/ε) (default 1e-3): match it to the friction model that was identified.
    pub fn with_friction_smoothing(mut self, epsilon: f64) -> Self {
        self.friction_smoothing = epsilon.max(0.0);
        self
    }

    /// Clears the integrators.
    pub fn reset(&mut self) {
        self.integral.iter_mut().for_each(|x| *x = 0.0);
    }

    /// One control tick: measured `q`, `v`, the reference, the external wrenches per body
    /// (body frames; e.g. the contact force on the brick) for the Jᵀ F_e term, and the period.
    /// Returns the joint torques, saturated at the effort limits (the integrator does not wind up
    /// while saturated). Allocation-free.
    pub fn step(
        &mut self,
        q: &[f64],
        v: &[f64],
        r: &JointReference<'_>,
        f_ext: Option<&[Force]>,
        dt: f64,
    ) -> Result<&[f64], RobotError> {
        let n = self.tau.len();
        for (what, x) in [
            ("q", q),
            ("v", v),
            ("q_ref", r.q),
            ("v_ref", r.v),
            ("a_ref", r.a),
        ] {
            if x.len() != n {
                return Err(RobotError::Dimension {
                    what,
                    got: x.len(),
                    expected: n,
                });
            }
        }
        let with_ff = self.feedforward.is_some();
        if let Some((model, data)) = &mut self.feedforward {
            let tau = match f_ext {
                Some(f) => rnea_with_external(model, data, (r.q, r.v, r.a), f)?,
                None => crate::rnea(model, data, r.q, r.v, r.a)?,
            };
            self.tau.copy_from_slice(tau.as_slice());
            let fr = friction(model, data, r.v, self.friction_smoothing)?;
            for i in 0..n {
                self.tau[i] += fr[i];
            }
        } else {
            self.tau.iter_mut().for_each(|x| *x = 0.0);
        }
        let g = &self.gains;
        for i in 0..n {
            let v_ff = if with_ff { r.v[i] } else { 0.0 };
            let v_cmd = v_ff + g.kp[i] * (r.q[i] - q[i]);
            let e_v = v_cmd - v[i];
            let unsat = self.tau[i] + g.kv[i] * e_v + self.integral[i] + g.ki[i] * e_v * dt;
            let lim = self.effort[i];
            if unsat.abs() < lim {
                self.integral[i] += g.ki[i] * e_v * dt;
            }
            self.tau[i] = (self.tau[i] + g.kv[i] * e_v + self.integral[i]).clamp(-lim, lim);
        }
        Ok(&self.tau)
    }
}
