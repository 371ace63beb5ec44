//! What the commands report, as types: the JSON a caller reads and the tables a person reads
//! are both rendered from these, with the output units (mm, mm/s) converted here, once.

use crate::bond::{BondModel, BondPrediction};
use crate::campaign::CellStats;
use crate::config::{NominalPress, PlantKind};
use crate::paper::{PaperRow, PAPER_PRESSES_PER_CELL, PAPER_TABLE3};
use crate::press::PressSummary;
use crate::wall::WallSummary;
use crate::SimError;
use serde::Serialize;
use trowel_profile::{feedforward, reachability, Shape};

/// The reachable peak-force range of the nominal press (Eq. 6, 7, 10).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReachReport {
    /// Lowest reachable peak force, N.
    pub f_low_n: f64,
    /// Highest reachable peak force, N.
    pub f_high_n: f64,
    /// Cruise speed at the low end, mm/s.
    pub v_s_low_mm_s: f64,
    /// Cruise speed at the high end, mm/s.
    pub v_s_high_mm_s: f64,
    /// Nominal mortar thickness, mm.
    pub thickness_mm: f64,
    /// Final joint gap, mm.
    pub gap_mm: f64,
}

impl ReachReport {
    /// The range for the nominal press `p` (its thickness, gap, limits and mortar model).
    pub fn of(p: &NominalPress) -> Result<Self, SimError> {
        let r = reachability(&p.model, &p.limits, &p.travel)?;
        Ok(Self {
            f_low_n: r.low,
            f_high_n: r.high,
            v_s_low_mm_s: r.v_s_low * 1e3,
            v_s_high_mm_s: r.v_s_high * 1e3,
            thickness_mm: p.thickness * 1e3,
            gap_mm: p.gap * 1e3,
        })
    }
}

/// The feedforward profile for a desired peak force (Eq. 11, 12).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeedforwardReport {
    /// Cruise speed v_s, mm/s.
    pub v_s_mm_s: f64,
    /// Cruise time, s.
    pub cruise_s: f64,
    /// Duration from first contact to rest, s.
    pub duration_s: f64,
    /// Estimated peak force of the profile, N.
    pub f_hat_n: f64,
    /// Root-finding iterations.
    pub iterations: u32,
    /// `trapezoid` or `triangle`.
    pub shape: &'static str,
}

impl FeedforwardReport {
    /// Solves the profile for `f_d` (N) over the nominal press `p`.
    pub fn of(p: &NominalPress, f_d: f64) -> Result<Self, SimError> {
        let ff = feedforward(&p.model, &p.limits, &p.travel, f_d)?;
        let p = ff.profile;
        Ok(Self {
            v_s_mm_s: p.v_s() * 1e3,
            cruise_s: p.cruise_time(),
            duration_s: p.duration(),
            f_hat_n: ff.f_hat,
            iterations: ff.iterations,
            shape: match p.shape() {
                Shape::Trapezoid => "trapezoid",
                Shape::Triangle => "triangle",
            },
        })
    }
}

/// A campaign's table with what it ran on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignReport {
    /// The scenario's name (a shipped one, a file, or `default`).
    pub scenario: String,
    /// The plant.
    pub plant: PlantKind,
    /// Bricks per (method, force).
    pub runs: usize,
    /// The seed.
    pub seed: u64,
    /// One row per (method, force).
    pub cells: Vec<CellStats>,
    /// The paper's Table 3, to compare with.
    pub paper_table3: Vec<PaperRow>,
    /// The shear-bond-strength model fitted to the paper's figures (Sec. 3.5, Table 4).
    pub bond_model: BondModel,
    /// Each cell's predicted shear bond strength, in the order of `cells`.
    pub bond: Vec<BondPrediction>,
    /// Bricks whose presses all ran: the rows cover bricks 0..bricks_done.
    pub bricks_done: u64,
    /// Whether the campaign stopped before its last brick (time limit or Ctrl-C).
    pub partial: bool,
    /// Simulated press time, s: every press's `duration_s`, summed.
    pub simulated_s: f64,
    /// Wall-clock time the presses took, s (elapsed, not summed over threads), when measured.
    pub wall_s: Option<f64>,
    /// Simulated seconds per wall-clock second, `simulated_s / wall_s`, when measured.
    pub realtime_factor: Option<f64>,
}

impl CampaignReport {
    /// The report with its timing: `simulated_s` of presses in `wall_s` of wall-clock time.
    pub fn timed(mut self, simulated_s: f64, wall_s: f64) -> CampaignReport {
        self.simulated_s = simulated_s;
        self.wall_s = Some(wall_s);
        self.realtime_factor = (wall_s > 0.0).then(|| simulated_s / wall_s);
        self
    }

    /// The report of `cells`, with the paper's Table 3 and every cell's predicted bond strength.
    pub fn new(
        scenario: String,
        plant: PlantKind,
        seed: u64,
        outcome: crate::CampaignOutcome,
        runs: usize,
    ) -> Result<CampaignReport, SimError> {
        let bond_model = BondModel::paper(PAPER_PRESSES_PER_CELL)?;
        let bond = outcome
            .cells
            .iter()
            .map(|c| bond_model.predict(c.f_max_mean_n, c.f_max_std_n))
            .collect();
        Ok(CampaignReport {
            scenario,
            plant,
            runs,
            seed,
            cells: outcome.cells,
            paper_table3: PAPER_TABLE3.to_vec(),
            bond_model,
            bond,
            bricks_done: outcome.bricks,
            partial: outcome.partial,
            simulated_s: 0.0,
            wall_s: None,
            realtime_factor: None,
        })
    }
}

/// A mismatch sweep: per level, the campaign's cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MismatchReport {
    /// The scenario's name.
    pub scenario: String,
    /// The plant.
    pub plant: PlantKind,
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Bricks per method and level.
    pub runs: usize,
    /// One entry per mismatch level.
    pub levels: Vec<crate::MismatchRow>,
}

/// A robustness envelope: the grid's keys and, per point, the campaign's cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeReport {
    /// The scenario's name.
    pub scenario: String,
    /// The plant.
    pub plant: PlantKind,
    /// Bricks per method, force and point.
    pub runs: usize,
    /// The grid's keys, in the order of each row's point.
    pub keys: Vec<String>,
    /// One entry per grid point.
    pub rows: Vec<crate::envelope::EnvelopeRow>,
}

/// One press of a sweep, for the table and JSON: where, what it gave, and its time series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Mortar thickness, mm.
    pub thickness_mm: f64,
    /// What the press achieved.
    pub summary: PressSummary,
    /// Time of each tick, s.
    pub t_s: Vec<f64>,
    /// True contact force at each tick, N.
    pub force_n: Vec<f64>,
    /// Velocity at each tick, mm/s.
    pub velocity_mm_s: Vec<f64>,
}

/// A sweep's presses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    /// `thickness` or `force`.
    pub sweep: &'static str,
    /// Its presses.
    pub runs: Vec<SweepRow>,
}

impl SweepReport {
    /// The report of `runs` of the sweep `kind`.
    pub fn of(kind: crate::sweep::SweepKind, runs: &[crate::sweep::SweepRun]) -> Self {
        Self {
            sweep: kind.name(),
            runs: runs
                .iter()
                .map(|r| SweepRow {
                    f_d_n: r.point.f_d_n,
                    thickness_mm: r.point.thickness * 1e3,
                    summary: r.run.summary.clone(),
                    t_s: r.run.trace.iter().map(|x| x.t).collect(),
                    force_n: r.run.trace.iter().map(|x| x.f_true).collect(),
                    velocity_mm_s: r.run.trace.iter().map(|x| x.v * 1e3).collect(),
                })
                .collect(),
        }
    }
}

/// The walls built from one layout.
#[derive(Debug, Clone, Serialize)]
pub struct WallReport {
    /// Layout name.
    pub layout: String,
    /// Bricks per wall.
    pub bricks: usize,
    /// One per method.
    pub walls: Vec<WallSummary>,
    /// The shear-bond-strength model fitted to the paper's figures (Sec. 3.5, Table 4).
    pub bond_model: BondModel,
    /// Each wall's predicted shear bond strength, in the order of `walls`.
    pub bond: Vec<BondPrediction>,
}

impl WallReport {
    /// The report of `walls` built from a layout of `bricks` bricks, with their bond strength.
    pub fn new(
        layout: String,
        bricks: usize,
        walls: Vec<WallSummary>,
    ) -> Result<WallReport, SimError> {
        let bond_model = BondModel::paper(PAPER_PRESSES_PER_CELL)?;
        let bond = walls
            .iter()
            .map(|w| bond_model.predict(w.f_max_mean_n, w.f_max_std_n))
            .collect();
        Ok(WallReport {
            layout,
            bricks,
            walls,
            bond_model,
            bond,
        })
    }
}

/// One joint of a URDF model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointReport {
    /// Joint name.
    pub name: String,
    /// `revolute`, `continuous` or `prismatic`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The link it moves.
    pub link: String,
    /// Lower position limit (null if unlimited).
    pub lower: Option<f64>,
    /// Upper position limit (null if unlimited).
    pub upper: Option<f64>,
    /// Velocity limit (null if none).
    pub velocity: Option<f64>,
    /// Effort limit (null if none).
    pub effort: Option<f64>,
}

/// What a URDF model holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UrdfReport {
    /// Robot name.
    pub name: String,
    /// Degrees of freedom.
    pub dof: usize,
    /// Mass of the moving bodies, kg.
    pub total_mass_kg: f64,
    /// Moving bodies, in joint order.
    pub bodies: Vec<String>,
    /// Joints, in the order of q (Pinocchio's).
    pub joints: Vec<JointReport>,
    /// Named frames.
    pub frames: Vec<String>,
}

impl UrdfReport {
    /// The report of a loaded model.
    pub fn of(m: &trowel_robot::Model) -> Self {
        let finite = |x: f64| Some(x).filter(|x| x.is_finite());
        Self {
            name: m.name.clone(),
            dof: m.nv(),
            total_mass_kg: m.total_mass(),
            bodies: m.joints.iter().map(|j| j.link.clone()).collect(),
            joints: m
                .joints
                .iter()
                .map(|j| JointReport {
                    name: j.name.clone(),
                    kind: match j.kind {
                        trowel_robot::JointKind::Revolute => "revolute",
                        trowel_robot::JointKind::Continuous => "continuous",
                        trowel_robot::JointKind::Prismatic => "prismatic",
                    },
                    link: j.link.clone(),
                    lower: finite(j.limits.lower),
                    upper: finite(j.limits.upper),
                    velocity: finite(j.limits.velocity),
                    effort: finite(j.limits.effort),
                })
                .collect(),
            frames: m.frames.iter().map(|f| f.name.clone()).collect(),
        }
    }
}
