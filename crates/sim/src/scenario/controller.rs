//! `[controller]`: the press limits, the regulator's parameters and guards, the baseline and
//! adaptive strategies' own settings, and the control rate.

use super::check::{range, rule, MM};
use super::mortar::MortarSi;
use super::sensor::SensorSi;
use super::thickness::ThicknessSi;
use crate::config::SensorBelief;
use crate::plausible::{ACCEL_MM_S2, FORCE_N, RATE_HZ, SPEED_MM_S};
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::{AdaptiveConfig, PressConfig, PressParams};
use trowel_profile::PressLimits;

/// The controller (defaults: the core's `PressConfig::paper()`, Sec. 3.4.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerSection {
    /// Contact velocity v0, mm/s (paper 1).
    pub v0_mm_s: f64,
    /// Lowest cruise speed, mm/s (paper 0.2).
    pub vmin_mm_s: f64,
    /// Highest speed, mm/s (paper 8).
    pub vmax_mm_s: f64,
    /// Maximum acceleration A_m, mm/s² (paper 100).
    pub accel_mm_s2: f64,
    /// Rated acceleration A_r, mm/s² (default: the paper's 80, or accel_mm_s2 when that is lower).
    pub rated_accel_mm_s2: Option<f64>,
    /// Force-regulating coefficient k_f, N (paper 1).
    pub k_f_n: f64,
    /// Activation force, N (paper 0.5).
    pub activation_n: f64,
    /// Case 2 creep speed, mm/s (default: 0.05, or accel_mm_s2 / control_hz when that is lower).
    pub creep_mm_s: Option<f64>,
    /// Over-force abort, N (default 20).
    pub abort_n: f64,
    /// Never command past x_d (default on).
    pub overshoot_guard: bool,
    /// Largest plausible distance between the position read and the last reference, mm
    /// (default 0.05: the paper's arm repeats to 0.02 mm; one tick's motion is below 0.008).
    pub tracking_tolerance_mm: f64,
    /// Check every position against the last reference and move the reference by at most one
    /// tick's motion (default on; off runs Eq. 22 as printed).
    pub tracking_guard: bool,
    /// Travel past the planned contact with no reading above the activation force before the
    /// press stops with "no contact", mm (default: derived; see scenarios/README.md).
    pub contact_margin_mm: Option<f64>,
    /// Constant-velocity baseline speed, mm/s (paper 1, the contact speed).
    pub constant_speed_mm_s: f64,
    /// Width k_f of the adaptive strategy's tanh law, N (default 0.25; its estimate is smooth
    /// where the paper's raw reading needs k_f_n).
    pub adaptive_k_f_n: f64,
    /// Memory of the adaptive strategy's estimator, s (default 10).
    pub adaptive_memory_s: f64,
    /// Prior correlation of the adaptive estimator's equilibrium stiffness and stiffening, in
    /// (−1, 1), used when the loading test finds the batch stiffening (default 0.9).
    pub adaptive_stiffening_correlation: f64,
    /// Control rate, Hz (paper 1000).
    pub control_hz: f64,
    /// The load cell's transport delay the controller is told, ms (default: `sensor.delay_ms`).
    pub sensor_delay_ms: Option<f64>,
    /// The anti-aliasing cut-off the controller is told, Hz; it assumes a second-order
    /// Butterworth (default: `sensor.filter_hz`, 0 for none).
    pub sensor_filter_hz: Option<f64>,
    /// The sample rate the controller is told, Hz (default: `sensor.rate_hz`).
    pub sensor_rate_hz: Option<f64>,
    /// The reading noise σ the controller is told, N (default: the cell's noise with its
    /// quantisation, √(noise_n² + resolution_n²/12)).
    pub sensor_noise_n: Option<f64>,
}

impl Default for ControllerSection {
    fn default() -> Self {
        let p = PressConfig::<f64>::paper();
        Self {
            v0_mm_s: p.v0 / MM,
            vmin_mm_s: p.v_min / MM,
            vmax_mm_s: p.v_max / MM,
            accel_mm_s2: p.a_m / MM,
            rated_accel_mm_s2: None,
            k_f_n: p.k_f,
            activation_n: p.f_activation,
            creep_mm_s: None,
            abort_n: p.f_abort,
            overshoot_guard: p.overshoot_guard,
            tracking_tolerance_mm: p.tracking_tolerance / MM,
            tracking_guard: p.tracking_guard,
            contact_margin_mm: None,
            sensor_delay_ms: None,
            sensor_filter_hz: None,
            sensor_rate_hz: None,
            sensor_noise_n: None,
            constant_speed_mm_s: p.v0 / MM,
            adaptive_k_f_n: 0.25,
            adaptive_memory_s: 10.0,
            adaptive_stiffening_correlation: AdaptiveConfig::<f64>::for_period(p.dt)
                .stiffening_correlation,
            control_hz: 1.0 / p.dt,
        }
    }
}

/// `[controller]` in SI, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerSi {
    /// The press every strategy runs with (F_d set per press).
    pub press: PressConfig<f64>,
    /// The constant-velocity baseline's speed, m/s.
    pub constant_speed: f64,
    /// The adaptive strategy's k_f, N.
    pub adaptive_k_f: f64,
    /// The adaptive strategy's memory, s.
    pub adaptive_memory: f64,
    /// The adaptive strategy's prior b_e–q correlation.
    pub adaptive_stiffening_correlation: f64,
}

impl ControllerSection {
    /// The control rate, Hz, validated (other sections are checked against it).
    pub fn control_hz(&self) -> Result<f64, SimError> {
        range(
            "controller.control_hz",
            self.control_hz,
            (10.0, RATE_HZ.1),
            " Hz",
        )
    }

    /// The four limits of the trapezoid (Eq. 6-10) alone, all the reachability query needs.
    pub fn limits(&self) -> Result<PressLimits<f64>, SimError> {
        let mm_s = " mm/s";
        Ok(PressLimits::new(
            range("controller.v0_mm_s", self.v0_mm_s, SPEED_MM_S, mm_s)? * MM,
            range("controller.vmin_mm_s", self.vmin_mm_s, SPEED_MM_S, mm_s)? * MM,
            range("controller.vmax_mm_s", self.vmax_mm_s, SPEED_MM_S, mm_s)? * MM,
            range(
                "controller.accel_mm_s2",
                self.accel_mm_s2,
                ACCEL_MM_S2,
                " mm/s²",
            )? * MM,
        )?)
    }

    /// The section in SI for the mortar and thickness given, with the load cell's checks.
    pub fn to_si(
        &self,
        thickness: &ThicknessSi,
        mortar: &MortarSi,
        belief: &SensorBelief,
        sensor_si: &SensorSi,
    ) -> Result<ControllerSi, SimError> {
        let (mm, n) = (" mm", " N");
        let limits = self.limits()?;
        let dt = 1.0 / self.control_hz()?;
        let a_m = limits.a_m;
        let ThicknessSi {
            nominal,
            gap,
            clearance,
            draw,
        } = *thickness;
        let press = PressConfig {
            x_d: 0.0,
            f_d: PressConfig::<f64>::paper().f_d,
            v0: limits.v0,
            v_min: limits.v_min,
            v_max: limits.v_max,
            a_m,
            a_r: match self.rated_accel_mm_s2 {
                Some(a_r) => {
                    range("controller.rated_accel_mm_s2", a_r, ACCEL_MM_S2, " mm/s²")?;
                    rule(
                        "controller.rated_accel_mm_s2",
                        a_r,
                        a_r * MM <= a_m,
                        "must not exceed controller.accel_mm_s2; leave it unset to follow it",
                    )?;
                    a_r * MM
                }
                // The paper's A_r, or A_m itself when that is lower.
                None => PressConfig::<f64>::paper().a_r.min(a_m),
            },
            k_f: range("controller.k_f_n", self.k_f_n, FORCE_N, n)?,
            f_activation: range("controller.activation_n", self.activation_n, FORCE_N, n)?,
            v_creep: match self.creep_mm_s {
                Some(creep) => {
                    let v = range("controller.creep_mm_s", creep, SPEED_MM_S, " mm/s")? * MM;
                    rule(
                        "controller.creep_mm_s",
                        creep,
                        v <= a_m * dt * (1.0 + 1e-12),
                        "must be at most controller.accel_mm_s2 / controller.control_hz, so the \
                         last step from creep to rest stays within the acceleration limit; leave \
                         it unset to follow controller.accel_mm_s2",
                    )?;
                    v
                }
                // The paper's creep speed, or what A_m allows in one control period when that
                // is less: a lower accel_mm_s2 alone stays valid (0.02 mm/s at 20 mm/s²).
                None => PressConfig::<f64>::paper().v_creep.min(a_m * dt),
            },
            f_abort: range("controller.abort_n", self.abort_n, FORCE_N, n)?,
            dt,
            overshoot_guard: self.overshoot_guard,
            x_start: -(nominal - gap) - clearance,
            x_contact: -(nominal - gap),
            contact_margin: match self.contact_margin_mm {
                Some(m) => range("controller.contact_margin_mm", m, (1e-3, 20.0), mm)? * MM,
                None => self.default_contact_margin(thickness, draw.min(), mortar, belief),
            },
            tracking_tolerance: range(
                "controller.tracking_tolerance_mm",
                self.tracking_tolerance_mm,
                (1e-4, 10.0),
                mm,
            )? * MM,
            tracking_guard: self.tracking_guard,
            sensor_range: sensor_si.range,
            f_zero: 0.0,
            zero_tolerance: sensor_si.zero_tolerance,
            sensor_debounce: sensor_si.debounce,
            sensor_guard: sensor_si.guard,
        };
        // Everything but F_d, which each press sets: validate with one F_d the rules allow.
        PressParams::new(PressConfig {
            f_d: 0.5 * (press.f_activation + press.f_abort),
            ..press
        })?;
        let constant_speed = range(
            "controller.constant_speed_mm_s",
            self.constant_speed_mm_s,
            SPEED_MM_S,
            " mm/s",
        )? * MM;
        rule(
            "controller.constant_speed_mm_s",
            self.constant_speed_mm_s,
            constant_speed <= press.v_max,
            "must not exceed controller.vmax_mm_s",
        )?;
        let correlation = range(
            "controller.adaptive_stiffening_correlation",
            self.adaptive_stiffening_correlation,
            (-1.0, 1.0),
            "",
        )?;
        // ±1 would make the prior covariance singular and the update's gain unbounded.
        rule(
            "controller.adaptive_stiffening_correlation",
            correlation,
            correlation.abs() < 1.0,
            "must lie strictly between -1 and 1",
        )?;
        Ok(ControllerSi {
            press,
            constant_speed,
            adaptive_k_f: range("controller.adaptive_k_f_n", self.adaptive_k_f_n, FORCE_N, n)?,
            adaptive_memory: range(
                "controller.adaptive_memory_s",
                self.adaptive_memory_s,
                (1e-3, 1e4),
                " s",
            )?,
            adaptive_stiffening_correlation: correlation,
        })
    }

    /// The travel past the planned contact after which a press with no reading above the
    /// activation force stops, m: how much later than planned the thinnest mortar the draw
    /// allows is met, plus three times the penetration at which the softest mortar the
    /// mismatch allows reaches the activation force at v0, plus the distance covered while a
    /// reading crosses the load cell's filter, sample period and delay, plus 0.2 mm; at most
    /// the travel to x_d.
    fn default_contact_margin(
        &self,
        thickness: &ThicknessSi,
        thinnest: f64,
        mortar: &MortarSi,
        belief: &SensorBelief,
    ) -> f64 {
        let v0 = self.v0_mm_s * MM;
        let m = &mortar.model;
        let p_act = self.activation_n / ((m.a() * v0 + m.b()) * (1.0 - mortar.mismatch));
        let margin =
            (thickness.nominal - thinnest).max(0.0) + 3.0 * p_act + v0 * belief.latency() + 0.2e-3;
        margin.min(thickness.nominal - thickness.gap)
    }
}
