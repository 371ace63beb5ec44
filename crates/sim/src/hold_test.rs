//! The hold test an integrator runs once per mortar batch: press a calibration brick, drawn like
//! any other (its own mortar within the mismatch, softened for its drawn thickness), at the
//! baseline speed to the nominal travel past first contact, as the integrator commands it, hold it in the gripper, and watch the load cell
//! through its real chain (filter, rate, noise, delay). A relaxing mortar's
//! force decays toward what its equilibrium spring keeps; fitting F(t) = F_∞ + C e^{−t/τ} to the
//! noisy, quantised readings gives the relaxation time τ and the equilibrium share ρ that the
//! adaptive strategy assumes. The fit sees only readings, so its τ and ρ carry the sensor's
//! errors, as a real hold test's do.

use crate::config::SimConfig;
use crate::plant::{Contact, PlantMortar};
use crate::sensor::LoadCell;
use crate::SimError;

/// How long the brick is held, s.
const HOLD_S: f64 = 30.0;
/// How long the unloaded cell is read to zero it, s.
const ZERO_S: f64 = 0.5;
/// Relaxation times tried by the fit, s: a log grid from 0.1 s to 100 s.
const TAU_GRID: usize = 240;

/// What the hold test found.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Relaxation {
    /// Relaxation time τ, s.
    pub tau: f64,
    /// Share ρ of the identified elastic stiffness b that stays.
    pub equilibrium: f64,
}

/// The calibration brick's index: its own stream, apart from every campaign's bricks.
pub const CALIBRATION_BRICK: u64 = u64::MAX;

/// The press of the calibration brick ([`CALIBRATION_BRICK`]) that the hold and loading tests
/// make: its drawn brick, its contact behind the gripper, and the nominal travel past first
/// contact at the baseline speed.
pub(crate) struct CalibrationPress {
    pub brick: crate::config::BrickSpec,
    pub contact: Contact,
    /// m.
    pub travel: f64,
    /// The baseline speed, m/s.
    pub v: f64,
    /// The control period, s.
    pub dt: f64,
}

impl CalibrationPress {
    pub fn new(cfg: &SimConfig) -> Result<Self, SimError> {
        let brick = cfg.brick(CALIBRATION_BRICK)?;
        let law: PlantMortar = brick.mortar;
        Ok(Self {
            contact: Contact::new(law.plant()?, cfg.gripper.stiffness),
            brick,
            travel: cfg.mortar.nominal_thickness - cfg.mortar.gap,
            v: cfg.constant_speed,
            dt: cfg.dt(),
        })
    }

    /// The cell that reads this press on `stream`, zeroed unloaded for [`ZERO_S`] first, as
    /// before every press; the zeroing ends at time `at` (s) of the cell's clock.
    pub fn zeroed_cell(
        &self,
        cfg: &SimConfig,
        stream: crate::config::BrickStream,
        at: f64,
    ) -> LoadCell {
        let mut cell = LoadCell::new(&cfg.sensor, self.brick.stream(stream), self.dt);
        let zero_ticks = (ZERO_S / self.dt).round() as usize;
        for k in 0..zero_ticks {
            let r = cell.read((k as f64 - zero_ticks as f64) * self.dt + at, 0.0);
            cell.calibrate_zero(r);
        }
        cell
    }
}

/// Runs the hold test on `cfg`'s calibration brick ([`CALIBRATION_BRICK`]: the scenario's law,
/// thickness and mismatch drawn for it) in its gripper, read by its load cell; `None` when the
/// force does not measurably relax. Its τ and ρ may be off, as a real hold test's are: one
/// brick's mortar, the cell's errors, and ρ read against the identified b.
pub fn hold_test(cfg: &SimConfig) -> Result<Option<Relaxation>, SimError> {
    let mut press = CalibrationPress::new(cfg)?;
    let (travel, v, dt) = (press.travel, press.v, press.dt);
    let press_ticks = (travel / v / dt).round() as usize;
    // The force when the press stops, before it relaxes: a sanity check of the test.
    let mut f0 = 0.0;
    for k in 1..=press_ticks {
        f0 = press.contact.step(v * dt * k as f64, dt);
    }
    let mut cell = press.zeroed_cell(cfg, crate::config::BrickStream::Calibration, -HOLD_S);
    let (mut t, mut y) = (Vec::new(), Vec::new());
    let hold_ticks = (HOLD_S / dt).round() as usize;
    let mut last = f64::NAN;
    for k in 0..hold_ticks {
        let f = press.contact.step(travel, dt);
        let raw = cell.read(k as f64 * dt, f);
        let r = cell.contact_force(raw, 0.0, 0.0);
        if r.is_finite() && r != last {
            t.push(k as f64 * dt);
            y.push(r);
            last = r;
        }
    }
    // For each τ on the grid, F_∞ and C solve a 2×2 least squares; keep the best τ.
    let mut best = (f64::INFINITY, 0.0, 0.0, 0.0);
    for g in 0..TAU_GRID {
        let tau = 0.1 * 1000f64.powf(g as f64 / (TAU_GRID - 1) as f64);
        let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (&ti, &yi) in t.iter().zip(&y) {
            let e = (-ti / tau).exp();
            s11 += 1.0;
            s12 += e;
            s22 += e * e;
            r1 += yi;
            r2 += yi * e;
        }
        let det = s11 * s22 - s12 * s12;
        if det.abs() < 1e-12 {
            continue;
        }
        let (f_inf, c) = ((r1 * s22 - r2 * s12) / det, (r2 * s11 - r1 * s12) / det);
        let sse: f64 = t
            .iter()
            .zip(&y)
            .map(|(&ti, &yi)| (yi - f_inf - c * (-ti / tau).exp()).powi(2))
            .sum();
        if sse < best.0 {
            best = (sse, tau, f_inf, c);
        }
    }
    let (_, tau, f_inf, c) = best;
    let noise = cfg.belief.noise;
    if !(c > 3.0 * noise.max(1e-3)) || !(f0 > 0.0) {
        return Ok(None);
    }
    let b = cfg.mortar.model.b();
    Ok(Some(Relaxation {
        tau,
        equilibrium: (f_inf / (b * travel)).clamp(0.0, 1.0),
    }))
}
