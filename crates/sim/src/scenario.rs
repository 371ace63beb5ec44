//! A press scenario as people write it: every setting in the paper's units with the unit in its
//! name (`thickness_mm`, `accel_mm_s2`), as TOML files (`scenarios/*.toml`), CLI flags or Python
//! keywords. [`Scenario::to_si`] is the one place these become SI, and where every value is
//! checked against what a real press could have.

use crate::config::{
    ArmConfig, FaultKind, GripperConfig, MortarConfig, MortarLaw, PlantKind, SensorConfig,
    SensorFault, SimConfig, ThicknessDraw,
};
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::axis::AxisScenario;
use trowel_fpc::{PressConfig, PressParams};
use trowel_mortar::Identified;
use trowel_profile::PressLimits;

/// mm (and mm/s, mm/s²) per m.
const MM: f64 = 1e-3;
/// N·s/mm² per N·s/m², N/mm per N/m.
const PER_MM: f64 = 1e3;
const PER_MM2: f64 = 1e6;

/// How mortar thickness is drawn per brick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ThicknessDistribution {
    /// Always `thickness_mean_mm`.
    Fixed,
    /// Uniform in [`thickness_min_mm`, `thickness_max_mm`].
    Uniform,
    /// Normal with `thickness_mean_mm` and `thickness_std_mm`, truncated to
    /// [`thickness_min_mm`, `thickness_max_mm`].
    Normal,
}

/// Which law the plant's mortar follows (`plant_mortar`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantMortarKind {
    /// The controller's own law F = (a v + b) p in the rate form (Eq. 30).
    Identified,
    /// F = (k + c v) pⁿ with `hunt_crossley_exponent`, equal to the identified law at the
    /// nominal travel.
    HuntCrossley,
    /// A standard linear solid on the identified law (`relaxation_time_s`,
    /// `relaxation_equilibrium`): the force relaxes while the brick rests.
    Relaxing,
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

/// Everything a press needs, paper units at the edge. Defaults: the paper's simulation
/// settings (Sec. 3.4.2), taken from the control core's own `paper()` constructors, with the
/// load cell of Sec. 3.1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// The controller's mortar a, N·s/mm² (paper 0.305, Eq. 28).
    pub mortar_a_n_s_per_mm2: f64,
    /// The controller's mortar b, N/mm (paper 3.25).
    pub mortar_b_n_per_mm: f64,
    /// The plant's a and b each differ from the controller's by a uniform factor within
    /// ± this fraction, drawn per brick (default 0).
    pub mortar_mismatch: f64,
    /// The law the plant's mortar follows (default `identified`).
    pub plant_mortar: PlantMortarKind,
    /// Exponent n of the Hunt-Crossley plant (default 1.5).
    pub hunt_crossley_exponent: f64,
    /// Relaxation time τ of the relaxing plant, s (default 3).
    pub relaxation_time_s: f64,
    /// Fraction ρ of the elastic stiffness the relaxing plant never loses (default 0.6).
    pub relaxation_equilibrium: f64,
    /// Nominal mortar thickness, mm (paper 2.3); the feedforward plan uses it.
    pub thickness_mm: f64,
    /// How each brick's thickness is drawn (default uniform).
    pub thickness_distribution: ThicknessDistribution,
    /// Lower end of the draw (and of the truncated normal), mm (default 2.3).
    pub thickness_min_mm: f64,
    /// Upper end of the draw (and of the truncated normal), mm (default 2.7).
    pub thickness_max_mm: f64,
    /// Mean of a normal draw, and the thickness of a fixed one, mm (default 2.5).
    pub thickness_mean_mm: f64,
    /// Standard deviation of a normal draw, mm (default 0.1).
    pub thickness_std_mm: f64,
    /// Every brick's thickness instead of a drawn one, mm (default: drawn).
    pub brick_thickness_mm: Option<f64>,
    /// Final joint gap between the bricks, mm (paper 0.5).
    pub gap_mm: f64,
    /// Distance above first contact where a press starts, mm (default 0.2).
    pub clearance_mm: f64,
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
    /// press stops with "no contact", mm (default: derived from the thinnest mortar the draw
    /// allows; see scenarios/README.md).
    pub contact_margin_mm: Option<f64>,
    /// Range of the load cell, N; 98 % of it counts as saturated (default 200, assumed).
    pub sensor_range_n: f64,
    /// Largest plausible reading before contact, N (default 0.32: four resolutions).
    pub zero_tolerance_n: f64,
    /// How long a load-cell fault must last before the press stops, ms (default 30).
    pub sensor_debounce_ms: f64,
    /// Check the load cell for no contact, saturation, a bad zero and a lost force (default on).
    pub sensor_guard: bool,
    /// Constant-velocity baseline speed, mm/s (paper 1, the contact speed).
    pub constant_speed_mm_s: f64,
    /// Width k_f of the adaptive strategy's tanh law, N (default 0.25; its estimate is smooth
    /// where the paper's raw reading needs k_f_n).
    pub adaptive_k_f_n: f64,
    /// Memory of the adaptive strategy's estimator, s (default 10).
    pub adaptive_memory_s: f64,
    /// Control rate, Hz (paper 1000).
    pub control_hz: f64,
    /// Arm integration substep, ms (default 0.1).
    pub substep_ms: f64,
    /// Load-cell resolution, N (paper 0.08).
    pub sensor_resolution_n: f64,
    /// Load-cell noise σ, N (default 0.02).
    pub sensor_noise_n: f64,
    /// Load-cell bias (removed by zero calibration), N (default 0.3).
    pub sensor_bias_n: f64,
    /// Load-cell rate, Hz (default 1000; the paper's cell runs at 100).
    pub sensor_rate_hz: f64,
    /// Transport delay of a reading to the controller, ms (default 0).
    pub sensor_delay_ms: f64,
    /// Cut-off of the load cell's anti-aliasing low-pass, Hz (default 0: none).
    pub sensor_filter_hz: f64,
    /// Gripper stiffness between the flange and the brick along the press axis, N/mm
    /// (default 0: rigid).
    pub gripper_stiffness_n_per_mm: f64,
    /// Injected faults.
    pub faults: Vec<FaultSpec>,
    /// Relative error of the arm model used for feedforward (default 0.05).
    pub model_error: f64,
    /// Time the arm holds the target after a press before the final position is read, s.
    pub settle_s: f64,
    /// Longest press, s (default 30).
    pub max_time_s: f64,
    /// Which plant (default arm; `axis` for the 1-D plant of Fig. 9).
    pub plant: PlantKind,
    /// Seed of every random draw (default 1).
    pub seed: u64,
}

impl Default for Scenario {
    fn default() -> Self {
        let p = PressConfig::<f64>::paper();
        let m = Identified::PAPER;
        let axis = AxisScenario::<f64>::paper();
        Self {
            mortar_a_n_s_per_mm2: m.a() / PER_MM2,
            mortar_b_n_per_mm: m.b() / PER_MM,
            mortar_mismatch: 0.0,
            plant_mortar: PlantMortarKind::Identified,
            hunt_crossley_exponent: 1.5,
            relaxation_time_s: 3.0,
            relaxation_equilibrium: 0.6,
            thickness_mm: axis.thickness / MM,
            thickness_distribution: ThicknessDistribution::Uniform,
            thickness_min_mm: 2.3,
            thickness_max_mm: 2.7,
            thickness_mean_mm: 2.5,
            thickness_std_mm: 0.1,
            brick_thickness_mm: None,
            gap_mm: axis.gap / MM,
            clearance_mm: axis.clearance / MM,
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
            sensor_range_n: p.sensor_range,
            zero_tolerance_n: p.zero_tolerance,
            sensor_debounce_ms: p.sensor_debounce * 1e3,
            sensor_guard: p.sensor_guard,
            constant_speed_mm_s: p.v0 / MM,
            adaptive_k_f_n: 0.25,
            adaptive_memory_s: 10.0,
            control_hz: 1.0 / p.dt,
            substep_ms: 0.1,
            sensor_resolution_n: 0.08,
            sensor_noise_n: 0.02,
            sensor_bias_n: 0.3,
            sensor_rate_hz: 1000.0,
            sensor_delay_ms: 0.0,
            sensor_filter_hz: 0.0,
            gripper_stiffness_n_per_mm: 0.0,
            faults: Vec::new(),
            model_error: 0.05,
            settle_s: 0.3,
            max_time_s: axis.max_time,
            plant: PlantKind::Arm,
            seed: 1,
        }
    }
}

pub use crate::plausible;

fn range(
    field: &'static str,
    value: f64,
    (low, high): (f64, f64),
    unit: &'static str,
) -> Result<f64, SimError> {
    if value.is_finite() && value >= low && value <= high {
        Ok(value)
    } else {
        Err(SimError::Implausible {
            field,
            value,
            low,
            high,
            unit,
        })
    }
}

fn rule(field: &'static str, value: f64, ok: bool, why: &'static str) -> Result<(), SimError> {
    if ok {
        Ok(())
    } else {
        Err(SimError::Scenario { field, value, why })
    }
}

/// The scenario the main job (campaigns, the mismatch sweep) runs on unless told otherwise.
pub const MAIN_JOB_SCENARIO: &str = "realistic";

/// The shipped scenario files, by name (`--config realistic` reads `scenarios/realistic.toml`
/// as it was built in).
pub const SHIPPED: [(&str, &str); 5] = [
    ("paper", include_str!("../../../scenarios/paper.toml")),
    (
        "paper_experiment",
        include_str!("../../../scenarios/paper_experiment.toml"),
    ),
    (
        "realistic",
        include_str!("../../../scenarios/realistic.toml"),
    ),
    ("faults", include_str!("../../../scenarios/faults.toml")),
    (
        "dead_cell",
        include_str!("../../../scenarios/dead_cell.toml"),
    ),
];

impl Scenario {
    /// A shipped scenario by name (`paper`, `paper_experiment`, `realistic`, `faults`,
    /// `dead_cell`).
    pub fn named(name: &str) -> Result<Scenario, SimError> {
        let (_, text) =
            SHIPPED
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| SimError::UnknownName {
                    what: "scenario",
                    given: name.to_string(),
                    known: "paper, paper_experiment, realistic, faults, dead_cell, or a TOML file",
                })?;
        Scenario::from_toml_str(text).map_err(|e| match e {
            SimError::Parse { reason, .. } => SimError::Parse {
                path: format!("scenarios/{name}.toml"),
                reason,
            },
            other => other,
        })
    }

    /// A shipped scenario by name, or else a TOML file at that path.
    pub fn load(name_or_path: &str) -> Result<Scenario, SimError> {
        if SHIPPED.iter().any(|(n, _)| *n == name_or_path) {
            Scenario::named(name_or_path)
        } else {
            Scenario::from_toml_file(std::path::Path::new(name_or_path))
        }
    }

    /// The realistic scenario (`scenarios/realistic.toml`): the paper's experiment settings on a
    /// plant that differs from the controller's model as real mortar, load cells and grippers
    /// do. The main job runs on it.
    pub fn realistic() -> Scenario {
        // The file is part of the build and checked by a test; an error here is a build defect.
        Scenario::named("realistic").unwrap_or_default()
    }

    /// Reads a TOML scenario; unknown keys are errors, and the values are checked as by
    /// [`Scenario::to_si`].
    pub fn from_toml_file(path: &std::path::Path) -> Result<Scenario, SimError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SimError::read(path, e))?;
        let s = Scenario::from_toml_str(&text).map_err(|e| match e {
            SimError::Parse { reason, .. } => SimError::Parse {
                path: shown,
                reason,
            },
            other => other,
        })?;
        Ok(s)
    }

    /// Parses TOML text as a scenario and checks it.
    pub fn from_toml_str(text: &str) -> Result<Scenario, SimError> {
        let s: Scenario = toml::from_str(text).map_err(|e| SimError::Parse {
            path: "scenario".into(),
            reason: e.to_string(),
        })?;
        s.to_si()?;
        Ok(s)
    }

    /// The validated SI configuration: the only place paper units become SI. Every value is
    /// checked against [`plausible`] ranges and against the others it must agree with; the
    /// controller's parameters are validated by the control core itself.
    pub fn to_si(&self) -> Result<SimConfig, SimError> {
        use plausible::*;
        let mm = " mm";
        let mm_s = " mm/s";
        let n = " N";
        let gap = range("gap_mm", self.gap_mm, GAP_MM, mm)? * MM;
        let nominal = range("thickness_mm", self.thickness_mm, THICKNESS_MM, mm)? * MM;
        let min = range("thickness_min_mm", self.thickness_min_mm, THICKNESS_MM, mm)? * MM;
        let max = range("thickness_max_mm", self.thickness_max_mm, THICKNESS_MM, mm)? * MM;
        let mean = range(
            "thickness_mean_mm",
            self.thickness_mean_mm,
            THICKNESS_MM,
            mm,
        )? * MM;
        let std = range("thickness_std_mm", self.thickness_std_mm, (0.0, 10.0), mm)? * MM;
        rule(
            "thickness_min_mm",
            self.thickness_min_mm,
            min <= max,
            "must not exceed thickness_max_mm",
        )?;
        let thickness = match (self.brick_thickness_mm, self.thickness_distribution) {
            (Some(t), _) => {
                ThicknessDraw::Fixed(range("brick_thickness_mm", t, THICKNESS_MM, mm)? * MM)
            }
            (None, ThicknessDistribution::Fixed) => ThicknessDraw::Fixed(mean),
            (None, ThicknessDistribution::Uniform) => ThicknessDraw::Uniform { min, max },
            (None, ThicknessDistribution::Normal) => {
                rule(
                    "thickness_mean_mm",
                    self.thickness_mean_mm,
                    (min..=max).contains(&mean),
                    "the mean of a truncated normal must lie in [thickness_min_mm, thickness_max_mm]",
                )?;
                ThicknessDraw::Normal {
                    mean,
                    std,
                    min,
                    max,
                }
            }
        };
        rule(
            "gap_mm",
            self.gap_mm,
            gap < nominal.min(thickness.min()),
            "the gap must be smaller than the nominal and the thinnest drawn mortar",
        )?;
        let clearance = range("clearance_mm", self.clearance_mm, (0.0, 50.0), mm)? * MM;
        let mismatch = range("mortar_mismatch", self.mortar_mismatch, MISMATCH, "")?;
        rule(
            "mortar_mismatch",
            mismatch,
            mismatch < MISMATCH.1,
            "must be below 0.9 (a and b stay positive)",
        )?;
        let law = match self.plant_mortar {
            PlantMortarKind::Identified => MortarLaw::Identified,
            PlantMortarKind::HuntCrossley => MortarLaw::HuntCrossley {
                n: range(
                    "hunt_crossley_exponent",
                    self.hunt_crossley_exponent,
                    (1.0, 3.0),
                    "",
                )?,
                p_ref: nominal - gap,
            },
            PlantMortarKind::Relaxing => MortarLaw::Relaxing {
                tau: range(
                    "relaxation_time_s",
                    self.relaxation_time_s,
                    (1e-3, 1e4),
                    " s",
                )?,
                ratio: range(
                    "relaxation_equilibrium",
                    self.relaxation_equilibrium,
                    (0.0, 1.0),
                    "",
                )?,
            },
        };
        let a = range(
            "mortar_a_n_s_per_mm2",
            self.mortar_a_n_s_per_mm2,
            MORTAR_A,
            " N·s/mm²",
        )?;
        let b = range(
            "mortar_b_n_per_mm",
            self.mortar_b_n_per_mm,
            MORTAR_B,
            " N/mm",
        )?;
        let model = Identified::new(a * PER_MM2, b * PER_MM)?;
        let control_hz = range("control_hz", self.control_hz, (10.0, RATE_HZ.1), " Hz")?;
        let dt = 1.0 / control_hz;
        let accel_mm_s2 = range("accel_mm_s2", self.accel_mm_s2, ACCEL_MM_S2, " mm/s²")?;
        let press = PressConfig {
            x_d: 0.0,
            f_d: PressConfig::<f64>::paper().f_d,
            v0: range("v0_mm_s", self.v0_mm_s, SPEED_MM_S, mm_s)? * MM,
            v_min: range("vmin_mm_s", self.vmin_mm_s, SPEED_MM_S, mm_s)? * MM,
            v_max: range("vmax_mm_s", self.vmax_mm_s, SPEED_MM_S, mm_s)? * MM,
            a_m: accel_mm_s2 * MM,
            a_r: match self.rated_accel_mm_s2 {
                Some(a_r) => {
                    range("rated_accel_mm_s2", a_r, ACCEL_MM_S2, " mm/s²")?;
                    rule(
                        "rated_accel_mm_s2",
                        a_r,
                        a_r <= accel_mm_s2,
                        "must not exceed accel_mm_s2; leave it unset to follow accel_mm_s2",
                    )?;
                    a_r * MM
                }
                // The paper's A_r, or A_m itself when that is lower.
                None => PressConfig::<f64>::paper().a_r.min(accel_mm_s2 * MM),
            },
            k_f: range("k_f_n", self.k_f_n, FORCE_N, n)?,
            f_activation: range("activation_n", self.activation_n, FORCE_N, n)?,
            v_creep: match self.creep_mm_s {
                Some(creep) => {
                    let v = range("creep_mm_s", creep, SPEED_MM_S, mm_s)? * MM;
                    rule(
                        "creep_mm_s",
                        creep,
                        v <= accel_mm_s2 * MM * dt * (1.0 + 1e-12),
                        "must be at most accel_mm_s2 / control_hz, so the last step from creep to \
                         rest stays within the acceleration limit; leave it unset to follow \
                         accel_mm_s2",
                    )?;
                    v
                }
                // The paper's creep speed, or what A_m allows in one control period when that
                // is less: a lower accel_mm_s2 alone stays valid (0.02 mm/s at 20 mm/s²).
                None => PressConfig::<f64>::paper()
                    .v_creep
                    .min(accel_mm_s2 * MM * dt),
            },
            f_abort: range("abort_n", self.abort_n, FORCE_N, n)?,
            dt,
            overshoot_guard: self.overshoot_guard,
            x_start: -(nominal - gap) - clearance,
            x_contact: -(nominal - gap),
            contact_margin: match self.contact_margin_mm {
                Some(m) => range("contact_margin_mm", m, (1e-3, 20.0), mm)? * MM,
                None => {
                    self.default_contact_margin(&model, nominal, gap, thickness.min(), mismatch)
                }
            },
            tracking_tolerance: range(
                "tracking_tolerance_mm",
                self.tracking_tolerance_mm,
                (1e-4, 10.0),
                mm,
            )? * MM,
            tracking_guard: self.tracking_guard,
            sensor_range: range("sensor_range_n", self.sensor_range_n, FORCE_N, n)?,
            f_zero: 0.0,
            zero_tolerance: range("zero_tolerance_n", self.zero_tolerance_n, FORCE_N, n)?,
            sensor_debounce: range(
                "sensor_debounce_ms",
                self.sensor_debounce_ms,
                (0.0, 1e4),
                " ms",
            )? * 1e-3,
            sensor_guard: self.sensor_guard,
        };
        PressLimits::new(press.v0, press.v_min, press.v_max, press.a_m)?;
        // Everything but F_d, which each press sets: validate with one F_d the rules allow.
        PressParams::new(PressConfig {
            f_d: 0.5 * (press.f_activation + press.f_abort),
            ..press
        })?;
        let constant_speed = range(
            "constant_speed_mm_s",
            self.constant_speed_mm_s,
            SPEED_MM_S,
            mm_s,
        )? * MM;
        rule(
            "constant_speed_mm_s",
            self.constant_speed_mm_s,
            constant_speed <= press.v_max,
            "must not exceed vmax_mm_s",
        )?;
        let adaptive_k_f = range("adaptive_k_f_n", self.adaptive_k_f_n, FORCE_N, n)?;
        let adaptive_memory = range(
            "adaptive_memory_s",
            self.adaptive_memory_s,
            (1e-3, 1e4),
            " s",
        )?;
        let substep = range("substep_ms", self.substep_ms, (1e-3, 1e3), " ms")? * 1e-3;
        rule(
            "substep_ms",
            self.substep_ms,
            substep <= dt * (1.0 + 1e-12),
            "must be at most one control period",
        )?;
        let rate_hz = range("sensor_rate_hz", self.sensor_rate_hz, RATE_HZ, " Hz")?;
        rule(
            "sensor_rate_hz",
            rate_hz,
            rate_hz <= control_hz,
            "must not exceed control_hz",
        )?;
        let delay = range("sensor_delay_ms", self.sensor_delay_ms, (0.0, 100.0), " ms")? * 1e-3;
        let filter_hz = range(
            "sensor_filter_hz",
            self.sensor_filter_hz,
            (0.0, RATE_HZ.1),
            " Hz",
        )?;
        rule(
            "sensor_filter_hz",
            filter_hz,
            filter_hz < 0.5 * control_hz,
            "the anti-aliasing cut-off must lie below half the control rate (0 for none)",
        )?;
        let k_g = range(
            "gripper_stiffness_n_per_mm",
            self.gripper_stiffness_n_per_mm,
            (0.0, 1e6),
            " N/mm",
        )?;
        let max_time = range("max_time_s", self.max_time_s, TIME_S, " s")?;
        rule("max_time_s", max_time, max_time > 0.0, "must be positive")?;
        let faults = self
            .faults
            .iter()
            .map(|f| {
                Ok(SensorFault {
                    kind: f.kind,
                    at: range("faults.at_s", f.at_s, TIME_S, " s")?,
                    duration: range("faults.duration_s", f.duration_s, TIME_S, " s")?,
                    magnitude: range("faults.magnitude_n", f.magnitude_n, (-1e6, 1e6), n)?,
                })
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        Ok(SimConfig {
            mortar: MortarConfig {
                model,
                law,
                nominal_thickness: nominal,
                gap,
                clearance,
                thickness,
                mismatch,
            },
            press,
            constant_speed,
            adaptive_k_f,
            adaptive_memory,
            sensor: SensorConfig {
                resolution: range(
                    "sensor_resolution_n",
                    self.sensor_resolution_n,
                    (0.0, 100.0),
                    n,
                )?,
                noise: range("sensor_noise_n", self.sensor_noise_n, (0.0, 100.0), n)?,
                bias: range("sensor_bias_n", self.sensor_bias_n, (-1e4, 1e4), n)?,
                rate_hz,
                delay,
                filter_hz: Some(filter_hz).filter(|f| *f > 0.0),
                faults,
            },
            arm: ArmConfig {
                substep,
                model_error: range("model_error", self.model_error, (0.0, 0.49), "")?,
                settle: range("settle_s", self.settle_s, (0.0, 60.0), " s")?,
            },
            gripper: GripperConfig {
                stiffness: Some(k_g * PER_MM).filter(|k| *k > 0.0),
            },
            max_time,
            plant: self.plant,
            seed: self.seed,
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
        model: &Identified<f64>,
        nominal: f64,
        gap: f64,
        thinnest: f64,
        mismatch: f64,
    ) -> f64 {
        let v0 = self.v0_mm_s * MM;
        let p_act = self.activation_n / ((model.a() * v0 + model.b()) * (1.0 - mismatch));
        let per_s = |hz: f64| {
            if hz.is_finite() && hz > 0.0 {
                1.0 / hz
            } else {
                0.0
            }
        };
        let latency = self.sensor_delay_ms.max(0.0) * 1e-3
            + 2.0 * per_s(self.sensor_rate_hz)
            + per_s(self.sensor_filter_hz);
        let margin = (nominal - thinnest).max(0.0) + 3.0 * p_act + v0 * latency + 0.2e-3;
        margin.min(nominal - gap)
    }

    /// This scenario with the keys of `overrides` replaced (values as in a scenario file), checked
    /// like a file: an unknown key is an error that names it.
    pub fn with_overrides(
        &self,
        overrides: &serde_json::Map<String, serde_json::Value>,
    ) -> Result<Scenario, SimError> {
        let mut value = serde_json::to_value(self).map_err(|e| SimError::Parse {
            path: "scenario".into(),
            reason: e.to_string(),
        })?;
        let fields = value.as_object_mut().ok_or(SimError::Parse {
            path: "scenario".into(),
            reason: "a scenario is a table of keys".into(),
        })?;
        for (key, v) in overrides {
            match fields.get_mut(key) {
                Some(slot) => *slot = v.clone(),
                None => {
                    return Err(SimError::UnknownName {
                        what: "scenario key",
                        given: key.clone(),
                        known: "the keys of scenarios/paper.toml and scenarios/README.md",
                    })
                }
            }
        }
        let s: Scenario = serde_json::from_value(value).map_err(|e| SimError::Parse {
            path: "scenario".into(),
            reason: e.to_string(),
        })?;
        s.to_si()?;
        Ok(s)
    }

    /// A desired peak force checked like every scenario force, N.
    pub fn check_force(field: &'static str, f_d_n: f64) -> Result<f64, SimError> {
        range(field, f_d_n, plausible::FORCE_N, " N")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_cores_paper_settings() {
        let cfg = Scenario::default().to_si().unwrap();
        let paper = PressConfig::<f64>::paper();
        let p = cfg.press();
        // The mm round trip may move the last ulp; nothing more.
        for (x, y) in [
            (p.v0, paper.v0),
            (p.v_min, paper.v_min),
            (p.v_max, paper.v_max),
            (p.a_m, paper.a_m),
            (p.a_r, paper.a_r),
            (p.v_creep, paper.v_creep),
            (p.dt, paper.dt),
            (cfg.mortar().model.a(), Identified::PAPER.a()),
            (cfg.mortar().model.b(), Identified::PAPER.b()),
        ] {
            assert!((x - y).abs() <= 4.0 * f64::EPSILON * y.abs(), "{x} vs {y}");
        }
        assert_eq!(
            (p.k_f, p.f_activation, p.f_abort),
            (paper.k_f, paper.f_activation, paper.f_abort)
        );
    }

    #[test]
    fn implausible_values_are_refused_with_the_range() {
        let bad = Scenario {
            thickness_max_mm: 1e308,
            ..Scenario::default()
        };
        let e = bad.to_si().unwrap_err().to_string();
        assert!(
            e.contains("thickness_max_mm") && e.contains("[0.05, 20] mm"),
            "{e}"
        );
        let bad = Scenario {
            gap_mm: 2.5,
            ..Scenario::default()
        };
        assert!(matches!(
            bad.to_si(),
            Err(SimError::Scenario {
                field: "gap_mm",
                ..
            })
        ));
        let bad = Scenario {
            sensor_rate_hz: 2000.0,
            ..Scenario::default()
        };
        assert!(bad
            .to_si()
            .unwrap_err()
            .to_string()
            .contains("sensor_rate_hz"));
        let bad = Scenario {
            rated_accel_mm_s2: Some(200.0),
            ..Scenario::default()
        };
        assert!(bad
            .to_si()
            .unwrap_err()
            .to_string()
            .contains("rated_accel_mm_s2"));
    }

    #[test]
    fn every_key_is_documented_in_the_scenarios_readme() {
        let readme = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/README.md"),
        )
        .unwrap();
        let keys = serde_json::to_value(Scenario::default()).unwrap();
        for key in keys.as_object().unwrap().keys() {
            assert!(
                readme.contains(&format!("| `{key}` |")),
                "scenarios/README.md lacks `{key}`"
            );
        }
    }

    #[test]
    fn overrides_replace_keys_and_name_unknown_ones() {
        let mut o = serde_json::Map::new();
        o.insert("gap_mm".into(), 0.4.into());
        assert_eq!(Scenario::default().with_overrides(&o).unwrap().gap_mm, 0.4);
        o.insert("colour".into(), 3.into());
        let e = Scenario::default()
            .with_overrides(&o)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown scenario key `colour`"), "{e}");
    }

    #[test]
    fn the_shipped_scenarios_parse_and_the_experiment_file_is_the_cores_preset() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                Scenario::from_toml_file(&path)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            }
        }
        let exp = Scenario::from_toml_file(&dir.join("paper_experiment.toml"))
            .unwrap()
            .to_si()
            .unwrap();
        let core = PressConfig::<f64>::paper_experiment();
        let p = exp.press();
        for (x, y) in [
            (p.a_m, core.a_m),
            (p.a_r, core.a_r),
            (p.k_f, core.k_f),
            (p.v_creep, core.v_creep),
        ] {
            assert!((x - y).abs() <= 4.0 * f64::EPSILON * y.abs(), "{x} vs {y}");
        }
    }
}
