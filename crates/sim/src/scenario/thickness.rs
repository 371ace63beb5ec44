//! `[thickness]`: the mortar under a brick, the joint gap and the start of a press.

use super::check::{range, rule, MM};
use crate::config::ThicknessDraw;
use crate::plausible::{GAP_MM, THICKNESS_MM};
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::axis::AxisScenario;

/// How mortar thickness is drawn per brick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ThicknessDistribution {
    /// Always `mean_mm`.
    Fixed,
    /// Uniform in [`min_mm`, `max_mm`].
    Uniform,
    /// Normal with `mean_mm` and `std_mm`, truncated to [`min_mm`, `max_mm`].
    Normal,
}

/// The mortar thickness, gap and clearance, mm (defaults: the paper's Fig. 9 axis scenario).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThicknessSection {
    /// Nominal mortar thickness, mm (paper 2.3); the feedforward plan uses it.
    pub nominal_mm: f64,
    /// How each brick's thickness is drawn (default uniform).
    pub distribution: ThicknessDistribution,
    /// Lower end of the draw (and of the truncated normal), mm (default 2.3).
    pub min_mm: f64,
    /// Upper end of the draw (and of the truncated normal), mm (default 2.7).
    pub max_mm: f64,
    /// Mean of a normal draw, and the thickness of a fixed one, mm (default 2.5).
    pub mean_mm: f64,
    /// Standard deviation of a normal draw, mm (default 0.1).
    pub std_mm: f64,
    /// Every brick's thickness instead of a drawn one, mm (default: drawn).
    pub brick_mm: Option<f64>,
    /// Final joint gap between the bricks, mm (paper 0.5).
    pub gap_mm: f64,
    /// Distance above first contact where a press starts, mm (default 0.2).
    pub clearance_mm: f64,
}

impl Default for ThicknessSection {
    fn default() -> Self {
        let axis = AxisScenario::<f64>::paper();
        Self {
            nominal_mm: axis.thickness / MM,
            distribution: ThicknessDistribution::Uniform,
            min_mm: 2.3,
            max_mm: 2.7,
            mean_mm: 2.5,
            std_mm: 0.1,
            brick_mm: None,
            gap_mm: axis.gap / MM,
            clearance_mm: axis.clearance / MM,
        }
    }
}

/// `[thickness]` in SI, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThicknessSi {
    /// Nominal thickness, m.
    pub nominal: f64,
    /// The per-brick draw.
    pub draw: ThicknessDraw,
    /// Joint gap, m.
    pub gap: f64,
    /// Clearance above first contact, m.
    pub clearance: f64,
}

impl ThicknessSection {
    /// The section in SI: every value in its plausible range, min ≤ max, a normal mean inside
    /// [min, max], and the gap below the nominal and the thinnest drawn mortar.
    pub fn to_si(&self) -> Result<ThicknessSi, SimError> {
        let mm = " mm";
        let gap = range("thickness.gap_mm", self.gap_mm, GAP_MM, mm)? * MM;
        let nominal = range("thickness.nominal_mm", self.nominal_mm, THICKNESS_MM, mm)? * MM;
        let min = range("thickness.min_mm", self.min_mm, THICKNESS_MM, mm)? * MM;
        let max = range("thickness.max_mm", self.max_mm, THICKNESS_MM, mm)? * MM;
        let mean = range("thickness.mean_mm", self.mean_mm, THICKNESS_MM, mm)? * MM;
        let std = range("thickness.std_mm", self.std_mm, (0.0, 10.0), mm)? * MM;
        rule(
            "thickness.min_mm",
            self.min_mm,
            min <= max,
            "must not exceed thickness.max_mm",
        )?;
        let draw = match (self.brick_mm, self.distribution) {
            (Some(t), _) => {
                ThicknessDraw::Fixed(range("thickness.brick_mm", t, THICKNESS_MM, mm)? * MM)
            }
            (None, ThicknessDistribution::Fixed) => ThicknessDraw::Fixed(mean),
            (None, ThicknessDistribution::Uniform) => ThicknessDraw::Uniform { min, max },
            (None, ThicknessDistribution::Normal) => {
                rule(
                    "thickness.mean_mm",
                    self.mean_mm,
                    (min..=max).contains(&mean),
                    "the mean of a truncated normal must lie in [thickness.min_mm, thickness.max_mm]",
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
            "thickness.gap_mm",
            self.gap_mm,
            gap < nominal.min(draw.min()),
            "the gap must be smaller than the nominal and the thinnest drawn mortar",
        )?;
        let clearance = range("thickness.clearance_mm", self.clearance_mm, (0.0, 50.0), mm)? * MM;
        Ok(ThicknessSi {
            nominal,
            draw,
            gap,
            clearance,
        })
    }
}
