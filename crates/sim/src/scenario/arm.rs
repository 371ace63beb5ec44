//! `[arm]`: the arm plant's integration, its model error, the settle time and the gripper.

use super::check::{range, rule, PER_MM};
use crate::config::{ArmConfig, ArmIntegrator, GripperConfig};
use crate::SimError;
use serde::{Deserialize, Serialize};

/// The arm plant (defaults: one friction-implicit 1 ms substep per tick, a 5 % feedforward
/// model error, a rigid gripper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ArmSection {
    /// How the joint dynamics are integrated: `implicit` (default) or `explicit`.
    pub integrator: ArmIntegrator,
    /// Integration substep, ms (default 1; the explicit reference needs 0.1).
    pub substep_ms: f64,
    /// Relative error of the arm model used for feedforward (default 0.05).
    pub model_error: f64,
    /// Time the arm holds the target after a press before the final position is read, s.
    pub settle_s: f64,
    /// Gripper stiffness between the flange and the brick along the press axis, N/mm
    /// (default 0: rigid).
    pub gripper_stiffness_n_per_mm: f64,
}

impl Default for ArmSection {
    fn default() -> Self {
        Self {
            integrator: ArmIntegrator::Implicit,
            substep_ms: 1.0,
            model_error: 0.05,
            settle_s: 0.3,
            gripper_stiffness_n_per_mm: 0.0,
        }
    }
}

impl ArmSection {
    /// The section in SI for control period `dt` (a substep is at most one period).
    pub fn to_si(&self, dt: f64) -> Result<(ArmConfig, GripperConfig), SimError> {
        let substep = range("arm.substep_ms", self.substep_ms, (1e-3, 1e3), " ms")? * 1e-3;
        rule(
            "arm.substep_ms",
            self.substep_ms,
            substep <= dt * (1.0 + 1e-12),
            "must be at most one control period",
        )?;
        let k_g = range(
            "arm.gripper_stiffness_n_per_mm",
            self.gripper_stiffness_n_per_mm,
            (0.0, 1e6),
            " N/mm",
        )?;
        Ok((
            ArmConfig {
                integrator: self.integrator,
                substep,
                model_error: range("arm.model_error", self.model_error, (0.0, 0.49), "")?,
                settle: range("arm.settle_s", self.settle_s, (0.0, 60.0), " s")?,
            },
            GripperConfig {
                stiffness: Some(k_g * PER_MM).filter(|k| *k > 0.0),
            },
        ))
    }
}
