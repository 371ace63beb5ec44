//! `[mortar]`: the controller's identified law and the law the plant's mortar follows.

use super::check::{range, rule, MM, PER_MM, PER_MM2};
use super::thickness::ThicknessSi;
use crate::config::MortarLaw;
use crate::plausible::{MISMATCH, MORTAR_A, MORTAR_B};
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_mortar::{Identified, Papanastasiou};

/// The least R² over Fig. 7's speeds at which a plant law still reproduces the identification.
const FIG7_R2: f64 = 0.995;

/// Plausible yield speeds of the Papanastasiou plant, mm/s: below 0.01 mm/s it is the identified
/// law at every press speed, and well before 1 mm/s it bends Fig. 7's line (checked by R²).
const YIELD_SPEED_MM_S: (f64, f64) = (0.01, 1.0);

/// Which law the plant's mortar follows (`mortar.plant`).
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
    /// The relaxing plant with two Maxwell arms (`relaxation_time_s` and
    /// `relaxation_time2_s`, the second carrying `relaxation_weight2` of the relaxing part).
    Relaxing2,
    /// F = (a v + b (1 − e^(−v/v_y))) p with `yield_speed_mm_s` (a Papanastasiou-regularised
    /// Bingham flow), matched to the identified law over Fig. 7's 1-5 mm/s: below v_y the
    /// mortar creeps instead of building its yield force.
    Papanastasiou,
}

/// The mortar (defaults: the paper's identified law, Eq. 28, as the plant too).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MortarSection {
    /// The controller's mortar a, N·s/mm² (paper 0.305, Eq. 28).
    pub a_n_s_per_mm2: f64,
    /// The controller's mortar b, N/mm (paper 3.25).
    pub b_n_per_mm: f64,
    /// The plant's a and b each differ from the controller's by a uniform factor within
    /// ± this fraction, drawn per brick (default 0).
    pub mismatch: f64,
    /// The law the plant's mortar follows (default `identified`).
    pub plant: PlantMortarKind,
    /// Exponent n of the Hunt-Crossley plant (default 1.5).
    pub hunt_crossley_exponent: f64,
    /// Relaxation time τ of the relaxing plant, s (default 3).
    pub relaxation_time_s: f64,
    /// Fraction ρ of the elastic stiffness the relaxing plant never loses (default 0.6).
    pub relaxation_equilibrium: f64,
    /// Relaxation time of the second arm of the two-arm plant, s (default 0.3).
    pub relaxation_time2_s: f64,
    /// Share of the relaxing part the second arm carries, in (0, 1) (default 0.5).
    pub relaxation_weight2: f64,
    /// Each brick's relaxation time is τ (1 + s u), u uniform in [−1, 1]: s, a fraction
    /// (default 0).
    pub relaxation_time_spread: f64,
    /// Each brick's equilibrium share is ρ (1 + s u), likewise (default 0).
    pub relaxation_equilibrium_spread: f64,
    /// Yield speed v_y of the Papanastasiou plant, mm/s (default 0.25).
    pub yield_speed_mm_s: f64,
    /// A brick's plant law is softer by this fraction per mm of mortar above the thickness
    /// draw's mean, and stiffer below it: a wetter batch is both. Negative: a stiffer batch
    /// spreads less and stays thicker (default 0).
    pub softening_per_mm: f64,
}

impl Default for MortarSection {
    fn default() -> Self {
        let m = Identified::PAPER;
        Self {
            a_n_s_per_mm2: m.a() / PER_MM2,
            b_n_per_mm: m.b() / PER_MM,
            mismatch: 0.0,
            plant: PlantMortarKind::Identified,
            hunt_crossley_exponent: 1.5,
            relaxation_time_s: 3.0,
            relaxation_equilibrium: 0.6,
            relaxation_time2_s: 0.3,
            relaxation_weight2: 0.5,
            relaxation_time_spread: 0.0,
            relaxation_equilibrium_spread: 0.0,
            yield_speed_mm_s: 0.25,
            softening_per_mm: 0.0,
        }
    }
}

/// `[mortar]` in SI, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MortarSi {
    /// The controller's identified model.
    pub model: Identified<f64>,
    /// The plant's law.
    pub law: MortarLaw,
    /// The per-brick mismatch, a fraction.
    pub mismatch: f64,
    /// Softening per m of thickness above the draw's mean, 1/m.
    pub softening: f64,
}

impl MortarSection {
    /// The section in SI; a Hunt-Crossley plant matches the identified law at the nominal
    /// travel of `thickness`.
    pub fn to_si(&self, thickness: &ThicknessSi) -> Result<MortarSi, SimError> {
        let mismatch = range("mortar.mismatch", self.mismatch, MISMATCH, "")?;
        rule(
            "mortar.mismatch",
            mismatch,
            mismatch < MISMATCH.1,
            "must be below 0.9 (a and b stay positive)",
        )?;
        let law = match self.plant {
            PlantMortarKind::Identified => MortarLaw::Identified,
            PlantMortarKind::HuntCrossley => MortarLaw::HuntCrossley {
                n: range(
                    "mortar.hunt_crossley_exponent",
                    self.hunt_crossley_exponent,
                    (1.0, 3.0),
                    "",
                )?,
                p_ref: thickness.nominal - thickness.gap,
            },
            PlantMortarKind::Relaxing => {
                let ratio = range(
                    "mortar.relaxation_equilibrium",
                    self.relaxation_equilibrium,
                    (0.0, 1.0),
                    "",
                )?;
                let ratio_spread = range(
                    "mortar.relaxation_equilibrium_spread",
                    self.relaxation_equilibrium_spread,
                    (0.0, 0.9),
                    "",
                )?;
                MortarLaw::Relaxing {
                    tau: range(
                        "mortar.relaxation_time_s",
                        self.relaxation_time_s,
                        (1e-3, 1e4),
                        " s",
                    )?,
                    ratio,
                    tau_spread: range(
                        "mortar.relaxation_time_spread",
                        self.relaxation_time_spread,
                        (0.0, 0.9),
                        "",
                    )?,
                    // A share above 1 would be clipped at 1: refused instead, so every brick is
                    // drawn as the keys say.
                    ratio_spread: {
                        rule(
                            "mortar.relaxation_equilibrium_spread",
                            ratio_spread,
                            ratio * (1.0 + ratio_spread) <= 1.0,
                            "takes the largest equilibrium share above 1: lower it or relaxation_equilibrium",
                        )?;
                        ratio_spread
                    },
                }
            }
            PlantMortarKind::Relaxing2 => MortarLaw::Relaxing2 {
                tau: range(
                    "mortar.relaxation_time_s",
                    self.relaxation_time_s,
                    (1e-3, 1e4),
                    " s",
                )?,
                tau2: range(
                    "mortar.relaxation_time2_s",
                    self.relaxation_time2_s,
                    (1e-3, 1e4),
                    " s",
                )?,
                weight2: {
                    let w = range(
                        "mortar.relaxation_weight2",
                        self.relaxation_weight2,
                        (0.0, 1.0),
                        "",
                    )?;
                    rule(
                        "mortar.relaxation_weight2",
                        w,
                        w > 0.0 && w < 1.0,
                        "must lie strictly between 0 and 1 (0 or 1 is the one-arm plant, `relaxing`)",
                    )?;
                    w
                },
                ratio: range(
                    "mortar.relaxation_equilibrium",
                    self.relaxation_equilibrium,
                    (0.0, 1.0),
                    "",
                )?,
            },
            PlantMortarKind::Papanastasiou => MortarLaw::Papanastasiou {
                v_y: range(
                    "mortar.yield_speed_mm_s",
                    self.yield_speed_mm_s,
                    YIELD_SPEED_MM_S,
                    " mm/s",
                )? * 1e-3,
            },
        };
        // The spreads draw a one-arm solid's τ and ρ per brick; on any other law they would do
        // nothing, so they are refused there.
        if !matches!(law, MortarLaw::Relaxing { .. }) {
            for (key, spread) in [
                ("mortar.relaxation_time_spread", self.relaxation_time_spread),
                (
                    "mortar.relaxation_equilibrium_spread",
                    self.relaxation_equilibrium_spread,
                ),
            ] {
                rule(
                    key,
                    spread,
                    spread == 0.0,
                    "applies only to mortar.plant = \"relaxing\": set it to 0 or change the plant",
                )?;
            }
        }
        let a = range(
            "mortar.a_n_s_per_mm2",
            self.a_n_s_per_mm2,
            MORTAR_A,
            " N·s/mm²",
        )?;
        let b = range("mortar.b_n_per_mm", self.b_n_per_mm, MORTAR_B, " N/mm")?;
        let softening = range(
            "mortar.softening_per_mm",
            self.softening_per_mm,
            (-0.5, 0.5),
            " per mm",
        )?;
        // The scale 1 − softening · (h − h̄) stays at or above 0.1 on every brick drawn.
        let d = &thickness.draw;
        let far = if softening >= 0.0 { d.max() } else { d.min() };
        rule(
            "mortar.softening_per_mm",
            softening,
            softening * (far - d.mean()) / MM <= 0.9,
            "leaves the thickest (or, negative, the thinnest) brick's mortar with under 10 % of its force: bring it nearer 0 or the thickness bounds nearer the mean",
        )?;
        let model = Identified::new(a * PER_MM2, b * PER_MM)?;
        if let MortarLaw::Papanastasiou { v_y } = law {
            // Sec. 3.3 identified the linear law from presses at 1-5 mm/s: the plant must still
            // give it there.
            let r2 = Papanastasiou::matched(&model, v_y)?.r_squared(&model);
            rule(
                "mortar.yield_speed_mm_s",
                self.yield_speed_mm_s,
                r2 >= FIG7_R2,
                "bends Fig. 7's line below R² 0.995 over 1-5 mm/s: lower it (at most about 0.29 mm/s on the paper's law)",
            )?;
        }
        Ok(MortarSi {
            model,
            law,
            mismatch,
            softening: softening / MM,
        })
    }
}
