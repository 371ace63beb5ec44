//! The paper's Fig. 9 families as data: a named list of (F_d, thickness) presses of one method,
//! run one after another with their time series.

use crate::config::SimConfig;
use crate::press::{run_press, PressRun};
use crate::strategy::Method;
use crate::SimError;
use serde::Serialize;

/// Which family of presses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepKind {
    /// Fig. 9 (a): F_d = 8 N at mortar 2.3 ... 2.7 mm.
    Thickness,
    /// Fig. 9 (b): F_d = 6 ... 9 N at the nominal thickness.
    Force,
    /// Campaigns over the mortar mismatch, 0 to 30 %: how each method's error and spread grow
    /// as the mortar departs from the model.
    Mismatch,
    /// Campaigns over a grid of scenario keys (`--grid KEY=v1,v2,...`): the robustness envelope.
    Envelope,
}

impl SweepKind {
    /// The name the CLI uses.
    pub fn name(self) -> &'static str {
        match self {
            SweepKind::Thickness => "thickness",
            SweepKind::Force => "force",
            SweepKind::Mismatch => "mismatch",
            SweepKind::Envelope => "envelope",
        }
    }
}

impl std::str::FromStr for SweepKind {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Self, SimError> {
        match s {
            "thickness" => Ok(SweepKind::Thickness),
            "force" => Ok(SweepKind::Force),
            "mismatch" => Ok(SweepKind::Mismatch),
            "envelope" => Ok(SweepKind::Envelope),
            _ => Err(SimError::UnknownName {
                what: "sweep",
                given: s.to_string(),
                known: "thickness, force, mismatch, envelope",
            }),
        }
    }
}

/// One press of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Mortar thickness, m.
    pub thickness: f64,
}

/// A family of presses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// Which family.
    pub kind: SweepKind,
    /// Plot title.
    pub title: String,
    /// The strategy every press uses.
    pub method: Method,
    /// The presses, in order.
    pub points: Vec<SweepPoint>,
}

impl Sweep {
    /// Fig. 9 (a): feedback at F_d = 8 N over mortar of 2.3, 2.4, 2.5, 2.6, 2.7 mm.
    pub fn fig9a() -> Self {
        Self {
            kind: SweepKind::Thickness,
            title: "Fig. 9 (a): F_d = 8 N at mortar 2.3-2.7 mm".into(),
            method: Method::Feedback,
            points: [2.3e-3, 2.4e-3, 2.5e-3, 2.6e-3, 2.7e-3]
                .iter()
                .map(|&thickness| SweepPoint {
                    f_d_n: trowel_fpc::PressConfig::<f64>::paper().f_d,
                    thickness,
                })
                .collect(),
        }
    }

    /// Fig. 9 (b): feedback at F_d = 6, 7, 8, 9 N over the nominal `thickness` (m).
    pub fn fig9b(thickness: f64) -> Self {
        Self {
            kind: SweepKind::Force,
            title: format!(
                "Fig. 9 (b): F_d = 6-9 N at mortar {:.1} mm",
                thickness * 1e3
            ),
            method: Method::Feedback,
            points: [6.0, 7.0, 8.0, 9.0]
                .iter()
                .map(|&f_d_n| SweepPoint { f_d_n, thickness })
                .collect(),
        }
    }

    /// The press family of `kind` for `cfg` (Fig. 9 (b) at its nominal thickness), or `None`
    /// for the mismatch sweep, which runs campaigns ([`MismatchSweep`]).
    pub fn of(kind: SweepKind, cfg: &SimConfig) -> Option<Self> {
        match kind {
            SweepKind::Thickness => Some(Sweep::fig9a()),
            SweepKind::Force => Some(Sweep::fig9b(cfg.mortar().nominal_thickness)),
            SweepKind::Mismatch | SweepKind::Envelope => None,
        }
    }
}

/// One press of a sweep with its time series.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRun {
    /// Where it was pressed.
    pub point: SweepPoint,
    /// The press, recorded.
    pub run: PressRun,
    /// The seed of the brick it was pressed on.
    pub seed: u64,
}

/// Runs every press of `sweep` on `cfg`'s plant, press `k` on brick `k` of the scenario (its
/// plant mortar and noise) with the sweep's thickness.
pub fn run_sweep(cfg: &SimConfig, sweep: &Sweep) -> Result<Vec<SweepRun>, SimError> {
    let calibration = crate::Calibration::for_methods(cfg, &[sweep.method])?;
    sweep
        .points
        .iter()
        .enumerate()
        .map(|(k, point)| {
            let brick = crate::config::BrickSpec {
                thickness: point.thickness,
                ..cfg.brick(k as u64)?
            };
            let run = run_press(cfg, &calibration, sweep.method, point.f_d_n, &brick, true)?;
            Ok(SweepRun {
                point: *point,
                run,
                seed: brick.seed,
            })
        })
        .collect()
}

/// Campaigns over the mortar mismatch: every method at one F_d on the same bricks, once per
/// mismatch level.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MismatchSweep {
    /// Mismatch levels, fractions.
    pub levels: Vec<f64>,
    /// The campaign run at every level.
    pub campaign: crate::CampaignSpec,
}

impl MismatchSweep {
    /// 0 to 30 % in steps of 5 %, all four methods at 8 N on 20 bricks.
    pub fn paper() -> Self {
        Self {
            levels: (0..=6).map(|k| 0.05 * k as f64).collect(),
            campaign: crate::CampaignSpec {
                methods: Method::ALL.to_vec(),
                forces_n: vec![trowel_fpc::PressConfig::<f64>::paper().f_d],
                runs: 20,
            },
        }
    }
}

/// One level of a mismatch sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MismatchRow {
    /// The mismatch, %.
    pub mismatch_pct: f64,
    /// The campaign's cells at that level.
    pub cells: Vec<crate::CellStats>,
}

/// Runs the campaign of `sweep` at every mismatch level of it on `cfg`; `progress` as for a
/// campaign, counted over the whole sweep.
pub fn run_mismatch_sweep(
    cfg: &SimConfig,
    sweep: &MismatchSweep,
    progress: &(dyn Fn(usize, usize) -> std::ops::ControlFlow<()> + Sync),
) -> Result<Vec<MismatchRow>, SimError> {
    sweep.campaign.validate()?;
    let per_level = sweep.campaign.presses();
    let total = per_level * sweep.levels.len();
    sweep
        .levels
        .iter()
        .enumerate()
        .map(|(k, &m)| {
            let level = cfg.with_mismatch(m)?;
            let offset = k * per_level;
            let result = crate::run_campaign(
                &level,
                &sweep.campaign,
                &crate::RunOptions::SUMMARIES,
                &|n, _| progress(offset + n, total),
            )?;
            Ok(MismatchRow {
                mismatch_pct: m * 100.0,
                cells: result.cells,
            })
        })
        .collect()
}
