//! The validated simulation configuration in SI units. Only [`crate::scenario::Scenario::to_si`]
//! builds one, so every simulator function trusts its fields and converts nothing.

pub use crate::plant::PlantMortar;
use crate::SimError;
use trowel_fpc::{PressConfig, PressParams};
use trowel_mortar::{HuntCrossley, Identified, Papanastasiou};
use trowel_profile::{PressLimits, Travel};
use trowel_rng::{Draw, Rng, RngCore};

/// Which plant presses the brick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlantKind {
    /// Perfect velocity tracking along the press axis (reproduces Fig. 9).
    Axis,
    /// The 6-DOF arm integrated with ABA under joint control.
    Arm,
}

impl PlantKind {
    /// Every plant, in the order the CLI lists them.
    pub const ALL: [PlantKind; 2] = [PlantKind::Axis, PlantKind::Arm];

    /// The name used in scenario files, flags and logs.
    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Axis => "axis",
            PlantKind::Arm => "arm",
        }
    }
}

impl std::str::FromStr for PlantKind {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Self, SimError> {
        PlantKind::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| SimError::UnknownName {
                what: "plant",
                given: s.to_string(),
                known: "axis, arm",
            })
    }
}

/// How the mortar thickness under each brick is drawn, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThicknessDraw {
    /// Every brick has this thickness.
    Fixed(f64),
    /// Uniform in [min, max].
    Uniform {
        /// Lower end, m.
        min: f64,
        /// Upper end, m.
        max: f64,
    },
    /// Normal, redrawn until it falls in [min, max] (a truncated normal, so no pile-up at the
    /// bounds).
    Normal {
        /// Mean, m.
        mean: f64,
        /// Standard deviation, m.
        std: f64,
        /// Physical lower bound, m.
        min: f64,
        /// Physical upper bound, m.
        max: f64,
    },
}

/// Redraws of a truncated normal before falling back to a uniform draw in its bounds: with the
/// bounds validated to hold the mean, each redraw succeeds with probability above 1/2.
const TRUNCATED_NORMAL_TRIES: usize = 64;

impl ThicknessDraw {
    /// The draw's centre, m: the fixed value, the uniform midpoint or the normal's mean.
    pub fn mean(&self) -> f64 {
        match *self {
            ThicknessDraw::Fixed(t) => t,
            ThicknessDraw::Uniform { min, max } => 0.5 * (min + max),
            ThicknessDraw::Normal { mean, .. } => mean,
        }
    }

    /// The thickest mortar this draw can give, m.
    pub fn max(&self) -> f64 {
        match *self {
            ThicknessDraw::Fixed(t) => t,
            ThicknessDraw::Uniform { max, .. } | ThicknessDraw::Normal { max, .. } => max,
        }
    }

    /// One brick's thickness, m.
    pub fn draw(&self, rng: &mut Rng) -> f64 {
        match *self {
            ThicknessDraw::Fixed(t) => t,
            ThicknessDraw::Uniform { min, max } => rng.range(min, max),
            ThicknessDraw::Normal {
                mean,
                std,
                min,
                max,
            } => (0..TRUNCATED_NORMAL_TRIES)
                .map(|_| mean + std * rng.gauss())
                .find(|t| (min..=max).contains(t))
                .unwrap_or_else(|| rng.range(min, max)),
        }
    }

    /// The thinnest mortar this draw can give, m.
    pub fn min(&self) -> f64 {
        match *self {
            ThicknessDraw::Fixed(t) => t,
            ThicknessDraw::Uniform { min, .. } | ThicknessDraw::Normal { min, .. } => min,
        }
    }
}

/// The law the plant's mortar follows; its a and b are the controller's scaled per brick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MortarLaw {
    /// The controller's own law F = (a v + b) p in the rate form (Eq. 30).
    Identified,
    /// F = (k + c v) pⁿ, equal to the identified law at penetration `p_ref` for every speed.
    HuntCrossley {
        /// The exponent n.
        n: f64,
        /// Penetration where the two laws agree, m (the nominal travel).
        p_ref: f64,
    },
    /// A standard linear solid (relaxation time `tau`, s; equilibrium fraction `ratio` of the
    /// elastic stiffness) whose springs are fitted so that pressing at 1-5 mm/s gives the
    /// identified law's forces, as the paper's identification presses did.
    Relaxing {
        /// Relaxation time τ, s.
        tau: f64,
        /// Fraction ρ of the elastic stiffness that never relaxes.
        ratio: f64,
        /// Each brick's τ is τ (1 + s u) with u uniform in [−1, 1]: s, a fraction.
        tau_spread: f64,
        /// Each brick's ρ is ρ (1 + s u), likewise.
        ratio_spread: f64,
    },
    /// A generalised Maxwell solid with two arms on F = (a v + b) p: the relaxing part is shared
    /// between τ (weight 1 − `weight2`) and `tau2` (weight `weight2`); a and b fitted as for
    /// [`MortarLaw::Relaxing`].
    Relaxing2 {
        /// Relaxation time of the first arm, s.
        tau: f64,
        /// Relaxation time of the second arm, s.
        tau2: f64,
        /// Share of the relaxing part the second arm carries.
        weight2: f64,
        /// Fraction ρ of the elastic stiffness that never relaxes.
        ratio: f64,
    },
    /// F = (a v + b (1 − e^(−v/v_y))) p, its a and b fitted so that pressing at 1-5 mm/s gives
    /// the identified law's forces (least squares on Fig. 7's speeds).
    Papanastasiou {
        /// Yield speed v_y, m/s.
        v_y: f64,
    },
}

/// The mortar under the bricks, and what the controller believes about it.
#[derive(Debug, Clone, PartialEq)]
pub struct MortarConfig {
    /// The controller's identified model (Eq. 28).
    pub model: Identified<f64>,
    /// The law the plant's mortar follows.
    pub law: MortarLaw,
    /// Nominal thickness the feedforward plan uses, m.
    pub nominal_thickness: f64,
    /// Final joint gap, m.
    pub gap: f64,
    /// Distance above first contact where a press starts, m.
    pub clearance: f64,
    /// Per-brick thickness.
    pub thickness: ThicknessDraw,
    /// The plant's a and b each differ from the model's by a uniform factor in
    /// [1 − mismatch, 1 + mismatch], drawn per brick.
    pub mismatch: f64,
    /// A brick's whole law is scaled by 1 − softening · (h − h̄), per m of thickness h above the
    /// draw's mean h̄: a wetter batch is both thicker and softer.
    pub softening: f64,
}

/// The kinds of injectable load-cell fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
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
    /// The reading stays at `magnitude` (0: unplugged, a broken cable, a cell that died).
    Stuck,
    /// The reading never exceeds `magnitude` (a range too small, an overloaded cell).
    Saturate,
    /// An offset of `magnitude` the zero calibration did not see (the cell was not zeroed).
    Offset,
}

/// A load-cell fault in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorFault {
    /// What happens.
    pub kind: FaultKind,
    /// When it starts, s after the press starts.
    pub at: f64,
    /// How long it lasts, s (dropout, drift, stuck, saturate and offset).
    pub duration: f64,
    /// Size: N for a spike, a stuck or saturated reading and an offset, N/s for a drift.
    pub magnitude: f64,
}

impl SensorFault {
    /// Whether the fault is on at `t` (s after the press starts): for its duration, and for a
    /// fault without one for an instant.
    pub fn active_at(&self, t: f64) -> bool {
        t >= self.at && t < self.at + self.duration.max(1e-9)
    }
}

/// The wrist load cell and its driver.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorConfig {
    /// Resolution, N (0: unquantised).
    pub resolution: f64,
    /// Noise standard deviation, N.
    pub noise: f64,
    /// Bias, N (removed by the zero calibration before each press).
    pub bias: f64,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Transport delay of a reading, s.
    pub delay: f64,
    /// Cut-off of the anti-aliasing low-pass, Hz (`None`: none).
    pub filter_hz: Option<f64>,
    /// The kind of that low-pass.
    pub filter_kind: crate::anti_alias::FilterKind,
    /// Each sample's transport delay is the delay plus a uniform draw within ± this, s, in whole
    /// ticks; a reading never overtakes the one before it (so close samples lean late).
    pub delay_jitter: f64,
    /// Injected faults.
    pub faults: Vec<SensorFault>,
}

/// What the controller is told about its load cell (`[controller] sensor_*`): its datasheet's
/// values, which need not be the cell's own (`[sensor]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorBelief {
    /// Transport delay, s.
    pub delay: f64,
    /// Cut-off of a second-order Butterworth anti-aliasing filter, Hz (`None`: none).
    pub filter_hz: Option<f64>,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Standard deviation of one reading, N.
    pub noise: f64,
}

impl SensorBelief {
    /// How long a reading takes to reach the controller, s, as the controller reckons it: the
    /// delay, two sample periods and the filter's time constant.
    pub fn latency(&self) -> f64 {
        self.delay + 2.0 / self.rate_hz + self.filter_hz.map_or(0.0, |f| 1.0 / f)
    }
}

impl SensorConfig {
    /// The standard deviation of one reading, N: noise and the quantisation's resolution/√12.
    pub fn effective_noise(&self) -> f64 {
        (self.noise.powi(2) + self.resolution.powi(2) / 12.0).sqrt()
    }
}

/// The arm plant's integration and model error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmConfig {
    /// How the joint dynamics are integrated over a substep.
    pub integrator: ArmIntegrator,
    /// Integration substep, s.
    pub substep: f64,
    /// Relative error of every body and friction coefficient of the feedforward model.
    pub model_error: f64,
    /// Time the arm holds the target after a press before the final position is read, s.
    pub settle: f64,
}

/// How the arm plant integrates its joint dynamics (`arm.integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmIntegrator {
    /// Semi-implicit Euler on ABA's accelerations, the state read at each substep's start: the
    /// reference, at 0.1 ms substeps.
    Explicit,
    /// Linearly implicit in the joint friction: each substep solves (M + h D) q̈ = τ − …, with
    /// D = ∂τ_friction/∂q̇ (the smoothed Coulomb term's slope, which is stiff at rest, and the
    /// viscous term), by ABA with h D as joint armature, and reports the state at its end; the
    /// default, at one 1 ms substep per tick.
    #[default]
    Implicit,
}

/// The gripper between the tool and the brick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripperConfig {
    /// Stiffness along the press axis, N/m (`None`: rigid).
    pub stiffness: Option<f64>,
}

/// The nominal press of Eq. 6-12, validated on its own: the mortar model, the four profile
/// limits and the travel over the nominal thickness. The reachability query and the
/// feedforward solve need nothing else, so they are not refused for a setting they do not use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalPress {
    /// The controller's identified model.
    pub model: Identified<f64>,
    /// v0, v_min, v_max and A_m.
    pub limits: PressLimits<f64>,
    /// First contact to the gap over the nominal thickness.
    pub travel: Travel<f64>,
    /// Nominal thickness, m.
    pub thickness: f64,
    /// Joint gap, m.
    pub gap: f64,
}

/// Everything a simulated press needs, validated, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    pub(crate) mortar: MortarConfig,
    pub(crate) press: PressConfig<f64>,
    pub(crate) constant_speed: f64,
    pub(crate) adaptive_k_f: f64,
    pub(crate) adaptive_memory: f64,
    pub(crate) adaptive_stiffening_correlation: f64,
    pub(crate) sensor: SensorConfig,
    pub(crate) belief: SensorBelief,
    pub(crate) arm: ArmConfig,
    pub(crate) gripper: GripperConfig,
    pub(crate) max_time: f64,
    pub(crate) plant: PlantKind,
    pub(crate) seed: u64,
}

/// One brick of a campaign: what is pressed, into what.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrickSpec {
    /// Index within a campaign (0 for a single press).
    pub index: u64,
    /// Mortar thickness under it, m.
    pub thickness: f64,
    /// The plant's mortar: its law and parameters (differ from the controller's model).
    pub mortar: PlantMortar,
    /// Seed of its own streams (sensor noise, arm model perturbation, calibration).
    pub seed: u64,
}

/// The independent random streams of one brick, by purpose.
#[derive(Debug, Clone, Copy)]
pub enum BrickStream {
    /// Load-cell noise during the press.
    LoadCell = 1,
    /// The feedforward model's perturbation of the arm.
    ArmModel = 2,
    /// Load-cell noise during the static payload calibration.
    Calibration = 3,
    /// Gripping and basket placement errors (wall building).
    Placement = 4,
    /// Load-cell noise during the loading test of the calibration brick.
    Loading = 5,
}

impl BrickSpec {
    /// The generator for one purpose of this brick.
    pub fn stream(&self, purpose: BrickStream) -> Rng {
        trowel_rng::stream(self.seed, purpose as u64)
    }
}

impl SimConfig {
    /// The plant the presses run on.
    pub fn plant(&self) -> PlantKind {
        self.plant
    }

    /// The seed of every draw.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The mortar configuration.
    pub fn mortar(&self) -> &MortarConfig {
        &self.mortar
    }

    /// The press-controller configuration (its `f_d` is the paper's default; presses set their
    /// own).
    pub fn press(&self) -> &PressConfig<f64> {
        &self.press
    }

    /// The load cell.
    pub fn sensor(&self) -> &SensorConfig {
        &self.sensor
    }

    /// What the controller is told about the load cell.
    pub fn belief(&self) -> &SensorBelief {
        &self.belief
    }

    /// The arm plant's settings.
    pub fn arm(&self) -> &ArmConfig {
        &self.arm
    }

    /// The gripper.
    pub fn gripper(&self) -> &GripperConfig {
        &self.gripper
    }

    /// Longest press before it is cut off, s.
    pub fn max_time(&self) -> f64 {
        self.max_time
    }

    /// Speed of the constant-velocity baseline, m/s.
    pub fn constant_speed(&self) -> f64 {
        self.constant_speed
    }

    /// Control period δt, s.
    pub fn dt(&self) -> f64 {
        self.press.dt
    }

    /// The profile limits (v0, v_min, v_max, A_m).
    pub fn limits(&self) -> PressLimits<f64> {
        PressLimits {
            v0: self.press.v0,
            v_min: self.press.v_min,
            v_max: self.press.v_max,
            a_m: self.press.a_m,
        }
    }

    /// The nominal press: what the reachability query and the feedforward solve use.
    pub fn nominal_press(&self) -> Result<NominalPress, SimError> {
        Ok(NominalPress {
            model: self.mortar.model,
            limits: self.limits(),
            travel: self.nominal_travel()?,
            thickness: self.mortar.nominal_thickness,
            gap: self.mortar.gap,
        })
    }

    /// The travel from first contact over the nominal thickness to the gap.
    pub fn nominal_travel(&self) -> Result<Travel<f64>, SimError> {
        Ok(Travel::from_contact(
            self.mortar.nominal_thickness,
            self.mortar.gap,
        )?)
    }

    /// The controller's parameters for desired peak force `f_d` (N), validated.
    pub fn press_params(&self, f_d: f64) -> Result<PressParams<f64>, SimError> {
        Ok(PressParams::new(PressConfig { f_d, ..self.press })?)
    }

    /// The same configuration with another mortar mismatch (a fraction in [0, 0.9)).
    pub fn with_mismatch(&self, mismatch: f64) -> Result<SimConfig, SimError> {
        let (low, high) = crate::plausible::MISMATCH;
        if !(low..high).contains(&mismatch) {
            return Err(SimError::Implausible {
                field: "mortar_mismatch",
                value: mismatch,
                low,
                high,
                unit: "",
            });
        }
        let mut cfg = self.clone();
        cfg.mortar.mismatch = mismatch;
        Ok(cfg)
    }

    /// The same configuration on another plant.
    pub fn with_plant(&self, plant: PlantKind) -> SimConfig {
        SimConfig {
            plant,
            ..self.clone()
        }
    }

    /// Brick `index` of a campaign: its thickness and plant mortar drawn from its own stream,
    /// so it depends on nothing but the seed and the index.
    pub fn brick(&self, index: u64) -> Result<BrickSpec, SimError> {
        let mut rng = trowel_rng::stream(self.seed, index);
        let seed = rng.next_u64();
        let thickness = self.mortar.thickness.draw(&mut rng);
        let mortar = self
            .draw_plant_mortar(&mut rng)?
            .scaled(self.softening_scale(thickness));
        Ok(BrickSpec {
            index,
            thickness,
            mortar,
            seed,
        })
    }

    /// Brick `index` with `thickness` (m) instead of its drawn one, checked like a scenario's
    /// thickness (plausible, and above the gap).
    pub fn brick_with_thickness(&self, index: u64, thickness: f64) -> Result<BrickSpec, SimError> {
        let (low_mm, high_mm) = crate::plausible::THICKNESS_MM;
        let low = (low_mm * 1e-3).max(self.mortar.gap);
        let high = high_mm * 1e-3;
        if !(thickness.is_finite() && thickness > low && thickness <= high) {
            return Err(SimError::Implausible {
                field: "thickness",
                value: thickness,
                low,
                high,
                unit: " m (above the gap)",
            });
        }
        let drawn = self.brick(index)?;
        // The drawn mortar's softening undone, and this thickness's applied.
        let scale = self.softening_scale(thickness) / self.softening_scale(drawn.thickness);
        Ok(BrickSpec {
            thickness,
            mortar: drawn.mortar.scaled(scale),
            ..drawn
        })
    }

    /// The factor 1 − softening · (h − h̄) on the law of a brick of thickness `h` (m); validated
    /// to stay at or above 0.1 over the draw's bounds.
    pub fn softening_scale(&self, h: f64) -> f64 {
        let m = &self.mortar;
        if m.softening == 0.0 {
            1.0
        } else {
            (1.0 - m.softening * (h - m.thickness.mean())).max(0.1)
        }
    }

    /// A plant mortar: the scenario's law on the controller's a and b, each scaled by its own
    /// uniform factor within the mismatch.
    pub fn draw_plant_mortar(&self, rng: &mut Rng) -> Result<PlantMortar, SimError> {
        let m = self.mortar.model;
        let k = self.mortar.mismatch;
        let (sa, sb) = if k == 0.0 {
            (1.0, 1.0)
        } else {
            (
                1.0 + k * rng.range(-1.0, 1.0),
                1.0 + k * rng.range(-1.0, 1.0),
            )
        };
        let (a, b) = (m.a() * sa, m.b() * sb);
        let mortar = match self.mortar.law {
            MortarLaw::Identified => PlantMortar::Identified { a, b },
            MortarLaw::HuntCrossley { n, p_ref } => {
                let hc = HuntCrossley::matched(&Identified::new(a, b)?, n, p_ref)?;
                PlantMortar::HuntCrossley {
                    k: hc.k(),
                    c: hc.c(),
                    n,
                }
            }
            MortarLaw::Relaxing {
                tau,
                ratio,
                tau_spread,
                ratio_spread,
            } => {
                // Drawn only when spread, so a scenario without spreads keeps its streams.
                let mut spread = |s: f64| {
                    if s > 0.0 {
                        1.0 + s * rng.range(-1.0, 1.0)
                    } else {
                        1.0
                    }
                };
                let tau = tau * spread(tau_spread);
                let ratio = ratio * spread(ratio_spread);
                let (a, b) = relaxing_fit(
                    &Identified::new(a, b)?,
                    tau,
                    ratio,
                    self.nominal_travel()?.distance,
                );
                PlantMortar::Relaxing { a, b, tau, ratio }
            }
            MortarLaw::Relaxing2 {
                tau,
                tau2,
                weight2,
                ratio,
            } => {
                let arms = [(tau, 1.0 - weight2), (tau2, weight2)];
                let travel = self.nominal_travel()?.distance;
                let (a, b) = relaxing_fit_arms(&Identified::new(a, b)?, &arms, ratio, travel);
                PlantMortar::Relaxing2 {
                    a,
                    b,
                    tau,
                    tau2,
                    weight2,
                    ratio,
                }
            }
            MortarLaw::Papanastasiou { v_y } => {
                let law = Papanastasiou::matched(&Identified::new(a, b)?, v_y)?;
                PlantMortar::Papanastasiou {
                    a: law.a(),
                    b: law.b(),
                    v_y,
                }
            }
        };
        mortar.plant()?;
        Ok(mortar)
    }
}

/// Speeds of the paper's identification presses (Sec. 3.3), m/s.
const IDENTIFICATION_SPEEDS: [f64; 5] = [1e-3, 2e-3, 3e-3, 4e-3, 5e-3];
/// Penetrations sampled per identification press.
const IDENTIFICATION_SAMPLES: usize = 40;

/// The (a, b) of a standard linear solid with relaxation time `tau` and equilibrium fraction
/// `ratio` whose constant-speed presses over `travel` at 1-5 mm/s match `model`'s forces in
/// least squares: what identifying F = (a v + b) p on that mortar would have returned. At
/// constant speed v the solid gives F = b φ_b + a φ_a with (τ' = v τ)
/// φ_b = ρ p + (1 − ρ) τ' (1 − e^{−p/τ'}) and φ_a = v τ' (1 − e^{−p/τ'}), linear in (a, b).
pub fn relaxing_fit(model: &Identified<f64>, tau: f64, ratio: f64, travel: f64) -> (f64, f64) {
    relaxing_fit_arms(model, &[(tau, 1.0)], ratio, travel)
}

/// [`relaxing_fit`] for Maxwell arms `(τ_i, w_i)` that share the relaxing part by weights
/// w_i (summing to 1): φ_b = ρ p + (1 − ρ) Σ w_i τ'_i (1 − e^{−p/τ'_i}), φ_a = v Σ w_i τ'_i (…).
pub fn relaxing_fit_arms(
    model: &Identified<f64>,
    arms: &[(f64, f64)],
    ratio: f64,
    travel: f64,
) -> (f64, f64) {
    let (mut aa, mut ab, mut bb, mut ya, mut yb) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &v in &IDENTIFICATION_SPEEDS {
        for j in 1..=IDENTIFICATION_SAMPLES {
            let p = travel * j as f64 / IDENTIFICATION_SAMPLES as f64;
            let relaxed: f64 = arms
                .iter()
                .map(|&(tau, w)| {
                    let tv = v * tau;
                    w * tv * -(-p / tv).exp_m1()
                })
                .sum();
            let (phi_b, phi_a) = (ratio * p + (1.0 - ratio) * relaxed, v * relaxed);
            let y = (model.a() * v + model.b()) * p;
            aa += phi_a * phi_a;
            ab += phi_a * phi_b;
            bb += phi_b * phi_b;
            ya += phi_a * y;
            yb += phi_b * y;
        }
    }
    let det = aa * bb - ab * ab;
    ((ya * bb - yb * ab) / det, (yb * aa - ya * ab) / det)
}
