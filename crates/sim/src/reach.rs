//! What a strategy can reach on a brick. The reachable range of Eq. (10) assumes the A_m
//! trapezoid and the controller's own mortar model; a regulator brakes at other rates, creeps,
//! and presses mortar that is not its model. So a brick's range for a method is measured: the
//! peak forces the method gives on that brick's own plant mortar, thickness and gripper when it
//! aims as low and as high as its parameters allow, on the axis plant with an ideal load cell.
//! That is an oracle no work cell has (it presses the brick's *true* mortar), so it is only a
//! diagnostic: campaigns report it as `oracle_unreach`, and no statistic is filtered by it. What
//! a press counts as out of reach is what its controller reported (its verdict after the press).

use crate::calibration::Calibration;
use crate::config::{BrickSpec, PlantKind, SensorBelief, SensorConfig, SimConfig};
use crate::press::run_press;
use crate::strategy::Method;
use crate::SimError;
use serde::{Deserialize, Serialize};

/// The peak forces a method can give on one brick, N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BrickReach {
    /// Peak force when aiming as low as the parameters allow, N.
    pub low: f64,
    /// Peak force when aiming as high as the parameters allow, N.
    pub high: f64,
}

impl BrickReach {
    /// Whether `f_d` lies in [low, high].
    pub fn contains(&self, f_d: f64) -> bool {
        f_d >= self.low && f_d <= self.high
    }

    /// The force in [low, high] nearest `f_d`, N: F_d itself when it is in reach; NaN for a
    /// reach that is not an interval (NaN, or low above high).
    pub fn nearest(&self, f_d: f64) -> f64 {
        if self.low <= self.high {
            f_d.max(self.low).min(self.high)
        } else {
            f64::NAN
        }
    }
}

/// How far inside (activation, abort) the probes aim: relative margin.
const PROBE_MARGIN: f64 = 1e-3;

/// The axis plant with an ideal load cell that reaches are measured on, built once per
/// configuration with its own calibration (the hold test reads the probe's ideal cell).
#[derive(Debug, Clone)]
pub struct ReachProbe {
    cfg: SimConfig,
    calibration: Calibration,
}

impl ReachProbe {
    /// The probe for bricks of `cfg` pressed by `methods`, calibrated for them.
    pub fn new(cfg: &SimConfig, methods: &[Method]) -> Result<Self, SimError> {
        let mut probe = cfg.with_plant(PlantKind::Axis);
        probe.sensor = SensorConfig {
            resolution: 0.0,
            noise: 0.0,
            bias: 0.0,
            rate_hz: 1.0 / cfg.dt(),
            delay: 0.0,
            filter_hz: None,
            filter_kind: Default::default(),
            delay_jitter: 0.0,
            faults: Vec::new(),
        };
        // The oracle's controllers know its ideal sensor exactly.
        probe.belief = SensorBelief {
            delay: 0.0,
            filter_hz: None,
            rate_hz: 1.0 / cfg.dt(),
            noise: 0.0,
        };
        let calibration = Calibration::for_methods(&probe, methods)?;
        Ok(ReachProbe {
            cfg: probe,
            calibration,
        })
    }

    /// The range of `method` on `brick`, or `None` for a method that does not aim at a force
    /// per brick (constant velocity, feedforward playback).
    pub fn reach(&self, method: Method, brick: &BrickSpec) -> Result<Option<BrickReach>, SimError> {
        if !method.regulates_force() {
            return Ok(None);
        }
        let (f_act, f_abort) = (self.cfg.press.f_activation, self.cfg.press.f_abort);
        let span = f_abort - f_act;
        let aim = |f_d: f64| -> Result<f64, SimError> {
            Ok(
                run_press(&self.cfg, &self.calibration, method, f_d, brick, false)?
                    .summary
                    .f_max_n,
            )
        };
        Ok(Some(BrickReach {
            low: aim(f_act + PROBE_MARGIN * span)?,
            high: aim(f_abort - PROBE_MARGIN * span)?,
        }))
    }
}

/// The range of `method` on one `brick` of `cfg` ([`ReachProbe::reach`] on a probe built for
/// this call; a campaign builds its probe once).
pub fn brick_reach(
    cfg: &SimConfig,
    method: Method,
    brick: &BrickSpec,
) -> Result<Option<BrickReach>, SimError> {
    ReachProbe::new(cfg, &[method])?.reach(method, brick)
}
