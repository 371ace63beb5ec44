//! A press scenario: every setting with the paper's defaults (Sec. 3.4.2). Scenario files and
//! CLI flags speak the paper's units with the unit in the name; `to_si` is the one place they
//! become SI.

use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::PressConfig;
use trowel_mortar::Identified;
use trowel_profile::PressLimits;
use trowel_robot::identification::SeededRng;

/// Which plant presses the brick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum PlantKind {
    /// Perfect velocity tracking along the press axis (reproduces Fig. 9).
    Axis,
    /// The 6-DOF arm integrated with ABA under joint control.
    Arm,
}

/// How mortar thickness is drawn per brick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ThicknessDistribution {
    /// Always `thickness_mm`.
    Fixed,
    /// Uniform in [thickness_min_mm, thickness_max_mm].
    Uniform,
    /// Normal with mean `thickness_mm` and `thickness_sigma_mm`, cut to [min, max].
    Normal,
}

/// A sensor fault to inject.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// `dropout` (readings stop), `spike` (one reading of `magnitude_n`), `nan`, or `drift`
    /// (bias grows by `magnitude_n` per second).
    pub kind: FaultKind,
    /// When it starts, s after the press starts.
    pub at_s: f64,
    /// How long it lasts, s (dropout and drift).
    #[serde(default)]
    pub duration_s: f64,
    /// Size, N or N/s.
    #[serde(default)]
    pub magnitude_n: f64,
}

/// The kinds of injectable load-cell fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum FaultKind {
    /// No new readings: the driver's watchdog reports NaN after three periods.
    Dropout,
    /// One wild reading.
    Spike,
    /// A NaN reading.
    Nan,
    /// A bias that grows linearly.
    Drift,
}

/// Everything a press needs, paper units at the edge. Defaults: the paper's simulation
/// settings with sensor noise on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Mortar a, N·s/mm² (paper 0.305).
    pub mortar_a: f64,
    /// Mortar b, N/mm (paper 3.25).
    pub mortar_b: f64,
    /// Plant mortar parameters differ from the controller's by up to this fraction (uniform,
    /// per brick): model mismatch.
    pub mortar_mismatch: f64,
    /// Nominal (and fixed / mean) mortar thickness, mm (paper 2.3); feedforward plans with it.
    pub thickness_mm: f64,
    /// Thickness distribution per brick.
    pub thickness_distribution: ThicknessDistribution,
    /// Lower end of the thickness draw, mm.
    pub thickness_min_mm: f64,
    /// Upper end of the thickness draw, mm.
    pub thickness_max_mm: f64,
    /// Standard deviation of a normal draw, mm.
    pub thickness_sigma_mm: f64,
    /// Final joint gap between the bricks, mm (paper 0.5).
    pub gap_mm: f64,
    /// Distance above first contact where a press starts, mm.
    pub clearance_mm: f64,
    /// Contact velocity v0, mm/s (paper 1).
    pub v0_mm_s: f64,
    /// Lowest cruise speed, mm/s (paper 0.2).
    pub vmin_mm_s: f64,
    /// Highest speed, mm/s (paper 8).
    pub vmax_mm_s: f64,
    /// Maximum acceleration A_m, mm/s² (paper 100).
    pub accel_mm_s2: f64,
    /// Rated acceleration A_r, mm/s² (paper 80).
    pub rated_accel_mm_s2: f64,
    /// Force-regulating coefficient k_f, N (paper 1).
    pub k_f_n: f64,
    /// Activation force, N (paper 0.5).
    pub activation_n: f64,
    /// Case 2 creep speed, mm/s.
    pub creep_mm_s: f64,
    /// Over-force abort, N.
    pub abort_n: f64,
    /// Never command past x_d.
    pub overshoot_guard: bool,
    /// Constant-velocity baseline speed, mm/s (paper 1).
    pub constant_speed_mm_s: f64,
    /// Control rate, Hz (paper 1000).
    pub control_hz: f64,
    /// Arm integration substep, ms.
    pub substep_ms: f64,
    /// Load-cell resolution, N (paper 0.08).
    pub sensor_resolution_n: f64,
    /// Load-cell noise σ, N.
    pub sensor_noise_n: f64,
    /// Load-cell bias (removed by zero calibration), N.
    pub sensor_bias_n: f64,
    /// Load-cell rate, Hz (1000, or the paper's 100).
    pub sensor_rate_hz: f64,
    /// Injected faults.
    pub faults: Vec<FaultSpec>,
    /// Relative error of the arm model used for feedforward (the "identified" model).
    pub model_error: f64,
    /// Time the arm holds the target after a press before the final position is read, s.
    pub settle_s: f64,
    /// Longest press, s.
    pub max_time_s: f64,
    /// Which plant.
    pub plant: PlantKind,
    /// Seed of every random draw.
    pub seed: u64,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            mortar_a: 0.305,
            mortar_b: 3.25,
            mortar_mismatch: 0.0,
            thickness_mm: 2.3,
            thickness_distribution: ThicknessDistribution::Uniform,
            thickness_min_mm: 2.3,
            thickness_max_mm: 2.7,
            thickness_sigma_mm: 0.1,
            gap_mm: 0.5,
            clearance_mm: 0.2,
            v0_mm_s: 1.0,
            vmin_mm_s: 0.2,
            vmax_mm_s: 8.0,
            accel_mm_s2: 100.0,
            rated_accel_mm_s2: 80.0,
            k_f_n: 1.0,
            activation_n: 0.5,
            creep_mm_s: 0.05,
            abort_n: 20.0,
            overshoot_guard: true,
            constant_speed_mm_s: 1.0,
            control_hz: 1000.0,
            substep_ms: 0.1,
            sensor_resolution_n: 0.08,
            sensor_noise_n: 0.02,
            sensor_bias_n: 0.3,
            sensor_rate_hz: 1000.0,
            faults: Vec::new(),
            model_error: 0.05,
            settle_s: 0.3,
            max_time_s: 30.0,
            plant: PlantKind::Axis,
            seed: 1,
        }
    }
}

fn check(field: &'static str, value: f64, ok: bool, why: &'static str) -> Result<(), SimError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SimError::Scenario { field, value, why })
    }
}

impl Scenario {
    /// Reads a TOML scenario; unknown keys are errors.
    pub fn from_toml_file(path: &str) -> Result<Scenario, SimError> {
        let text = std::fs::read_to_string(path).map_err(|e| SimError::ScenarioFile {
            path: path.into(),
            reason: e.to_string(),
        })?;
        let s: Scenario = toml::from_str(&text).map_err(|e| SimError::ScenarioFile {
            path: path.into(),
            reason: e.to_string(),
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Checks the values the controller crates do not see (they check theirs themselves).
    pub fn validate(&self) -> Result<(), SimError> {
        check(
            "thickness_mm",
            self.thickness_mm,
            self.thickness_mm > 0.0,
            "mortar thickness must be positive",
        )?;
        check(
            "gap_mm",
            self.gap_mm,
            self.gap_mm >= 0.0,
            "the gap must be >= 0",
        )?;
        check(
            "gap_mm",
            self.gap_mm,
            self.gap_mm < self.thickness_min_mm.min(self.thickness_mm),
            "the gap must be smaller than the thinnest mortar",
        )?;
        check(
            "thickness_min_mm",
            self.thickness_min_mm,
            self.thickness_min_mm > 0.0 && self.thickness_min_mm <= self.thickness_max_mm,
            "needs 0 < min <= max",
        )?;
        check(
            "thickness_sigma_mm",
            self.thickness_sigma_mm,
            self.thickness_sigma_mm >= 0.0,
            "must be >= 0",
        )?;
        check(
            "clearance_mm",
            self.clearance_mm,
            self.clearance_mm >= 0.0,
            "must be >= 0",
        )?;
        check(
            "mortar_mismatch",
            self.mortar_mismatch,
            (0.0..0.9).contains(&self.mortar_mismatch),
            "must lie in [0, 0.9)",
        )?;
        check(
            "control_hz",
            self.control_hz,
            self.control_hz >= 10.0,
            "must be >= 10 Hz",
        )?;
        check(
            "substep_ms",
            self.substep_ms,
            self.substep_ms > 0.0 && self.substep_ms <= 1000.0 / self.control_hz,
            "must be > 0 and at most one control period",
        )?;
        check(
            "sensor_resolution_n",
            self.sensor_resolution_n,
            self.sensor_resolution_n >= 0.0,
            "must be >= 0",
        )?;
        check(
            "sensor_noise_n",
            self.sensor_noise_n,
            self.sensor_noise_n >= 0.0,
            "must be >= 0",
        )?;
        check(
            "sensor_rate_hz",
            self.sensor_rate_hz,
            self.sensor_rate_hz > 0.0 && self.sensor_rate_hz <= self.control_hz,
            "must be > 0 and at most the control rate",
        )?;
        check(
            "model_error",
            self.model_error,
            (0.0..0.5).contains(&self.model_error),
            "must lie in [0, 0.5)",
        )?;
        check(
            "constant_speed_mm_s",
            self.constant_speed_mm_s,
            self.constant_speed_mm_s > 0.0,
            "must be positive",
        )?;
        check(
            "max_time_s",
            self.max_time_s,
            self.max_time_s > 0.0,
            "must be positive",
        )?;
        check(
            "mortar_a",
            self.mortar_a,
            self.mortar_a >= 0.0,
            "must be >= 0",
        )?;
        check(
            "mortar_b",
            self.mortar_b,
            self.mortar_b > 0.0,
            "must be positive",
        )?;
        Ok(())
    }

    /// The controller's mortar model in SI.
    pub fn mortar(&self) -> Result<Identified<f64>, SimError> {
        Ok(Identified::new(self.mortar_a * 1e6, self.mortar_b * 1e3)?)
    }

    /// The profile limits in SI.
    pub fn limits(&self) -> PressLimits<f64> {
        PressLimits {
            v0: self.v0_mm_s * 1e-3,
            v_min: self.vmin_mm_s * 1e-3,
            v_max: self.vmax_mm_s * 1e-3,
            a_m: self.accel_mm_s2 * 1e-3,
        }
    }

    /// The press-controller configuration in SI for desired force `f_d_n` (x_d = 0).
    pub fn press_config(&self, f_d_n: f64) -> PressConfig<f64> {
        PressConfig {
            x_d: 0.0,
            f_d: f_d_n,
            v0: self.v0_mm_s * 1e-3,
            v_min: self.vmin_mm_s * 1e-3,
            v_max: self.vmax_mm_s * 1e-3,
            a_m: self.accel_mm_s2 * 1e-3,
            a_r: self.rated_accel_mm_s2 * 1e-3,
            k_f: self.k_f_n,
            f_activation: self.activation_n,
            v_creep: self.creep_mm_s * 1e-3,
            f_abort: self.abort_n,
            dt: 1.0 / self.control_hz,
            overshoot_guard: self.overshoot_guard,
        }
    }

    /// Draws one brick's mortar thickness, m.
    pub fn draw_thickness(&self, rng: &mut SeededRng) -> f64 {
        let mm = match self.thickness_distribution {
            ThicknessDistribution::Fixed => self.thickness_mm,
            ThicknessDistribution::Uniform => {
                rng.range(self.thickness_min_mm, self.thickness_max_mm)
            }
            ThicknessDistribution::Normal => (self.thickness_mm
                + self.thickness_sigma_mm * rng.gauss())
            .clamp(self.thickness_min_mm, self.thickness_max_mm),
        };
        mm * 1e-3
    }

    /// Draws one brick's plant mortar: the controller's model scaled within the mismatch.
    pub fn draw_plant_mortar(&self, rng: &mut SeededRng) -> Result<Identified<f64>, SimError> {
        let m = self.mortar()?;
        if self.mortar_mismatch == 0.0 {
            return Ok(m);
        }
        let (sa, sb) = (
            1.0 + self.mortar_mismatch * rng.range(-1.0, 1.0),
            1.0 + self.mortar_mismatch * rng.range(-1.0, 1.0),
        );
        Ok(Identified::new(m.a() * sa, m.b() * sb)?)
    }
}

/// A deterministic per-brick seed: the same brick gets the same draws whatever the thread count.
pub fn brick_seed(seed: u64, brick: u64) -> u64 {
    let mut z = seed
        ^ brick
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
