//! Campaigns: many bricks, several methods and forces, in parallel with rayon, reduced in a fixed
//! order so a given seed gives bit-identical results whatever the thread count (Table 3, Fig. 13).

use crate::press::{PressSummary, TraceRow};
use crate::reach::BrickReach;
use crate::reach_bound::{ReachBound, ReachBoundFold};
use crate::scenario::Scenario;
use crate::strategy::Method;
use crate::SimError;
use serde::{Deserialize, Serialize};

/// What a campaign runs: every method at every desired force on the same `runs` bricks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSpec {
    /// Strategies to compare.
    pub methods: Vec<Method>,
    /// Desired peak forces, N.
    pub forces_n: Vec<f64>,
    /// Bricks per (method, force); every method presses the same bricks.
    pub runs: usize,
}

impl CampaignSpec {
    /// The main job: every method at the forces of Table 3, 6-9 N, on 20 bricks (run on the
    /// realistic scenario, `scenarios/realistic.toml`).
    pub fn paper() -> Self {
        Self {
            methods: Method::ALL.to_vec(),
            forces_n: vec![6.0, 7.0, 8.0, 9.0],
            runs: 20,
        }
    }

    /// Checks that there is something to run and that every force is plausible.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.runs == 0 {
            return Err(SimError::Scenario {
                field: "runs",
                value: 0.0,
                why: "a campaign needs at least one brick",
            });
        }
        if self.methods.is_empty() || self.forces_n.is_empty() {
            return Err(SimError::Scenario {
                field: if self.methods.is_empty() {
                    "methods"
                } else {
                    "forces_n"
                },
                value: 0.0,
                why: "a campaign needs at least one method and one force",
            });
        }
        for &f in &self.forces_n {
            Scenario::check_force("forces_n", f)?;
        }
        Ok(())
    }

    /// Presses in the whole campaign (saturating: `runs` may be far more than can be run, and
    /// a time or count limit then ends the campaign).
    pub fn presses(&self) -> usize {
        self.runs
            .saturating_mul(self.methods.len())
            .saturating_mul(self.forces_n.len())
    }
}

/// Statistics of one (method, force) cell: a row of Table 3. Every brick pressed counts in
/// every statistic, as in the paper: those out of reach and those that faulted too.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CellStats {
    /// Strategy.
    pub method: Method,
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Bricks pressed, every one of them in the statistics.
    pub runs: usize,
    /// Presses whose controller reported F_d outside its reach by its own check (Eq. 7, 10):
    /// its verdict after the press (`PressStrategy::verdict`: the adaptive strategy's by the law
    /// its press identified, the others' made at activation on their model); they are pressed
    /// as close as the limits allow.
    pub unreach: usize,
    /// Diagnostic only, when asked for (`RunOptions::oracle_reach`): presses whose F_d lies
    /// outside the reach measured by pressing the brick's true mortar on an ideal sensor, which
    /// no work cell knows. It filters nothing. None when not measured, and for open-loop methods.
    pub oracle_unreach: Option<usize>,
    /// Diagnostic only, with `oracle_unreach` when every press has its reach: the cell's
    /// statistics had every brick landed at the force nearest F_d that this method reaches on
    /// it with an ideal cell, and floors under the bias and spread of any forces within those
    /// reaches. No statistic is filtered by it.
    #[serde(default)]
    pub oracle_bound: Option<ReachBound>,
    /// Presses that ended in a fault (counted with the peak force they reached).
    pub faults: usize,
    /// Mean peak force, N.
    pub f_max_mean_n: f64,
    /// Standard deviation of the peak force, N.
    pub f_max_std_n: f64,
    /// Bias |mean F_max − F_d| / F_d, %: Table 3's "relative error" (its spreads rule out a
    /// mean of |F_max − F_d|, see the README).
    pub bias_pct: f64,
    /// Mean absolute relative error, mean |F_max − F_d| / F_d, %.
    pub mae_pct: f64,
    /// Mean |position error|, mm.
    pub position_error_mean_mm: f64,
    /// Largest |position error|, mm.
    pub position_error_max_mm: f64,
    /// Median peak force, N (quantile sketch, within 0.5 %).
    pub f_max_p50_n: f64,
    /// 95th percentile of the peak force, N (within 0.5 %).
    pub f_max_p95_n: f64,
    /// 99th percentile of the peak force, N (within 0.5 %).
    pub f_max_p99_n: f64,
}

/// One press of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CampaignPress {
    /// Brick index.
    pub brick: u64,
    /// The brick's own seed (its sensor noise and arm perturbation streams).
    pub seed: u64,
    /// Diagnostic only: the method's reach on this brick measured on its true mortar with an
    /// ideal sensor, N (none for open-loop methods). No statistic is filtered by it.
    pub oracle_reach: Option<BrickReach>,
    /// The press.
    pub summary: PressSummary,
    /// Its time series (kept only when asked for).
    #[serde(skip)]
    pub trace: Vec<TraceRow>,
}

/// A finished campaign held in memory: the table and every press, in (method, force, brick)
/// order. For campaigns too large to hold, [`crate::stream_campaign`] streams the presses.
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignResult {
    /// One row per (method, force).
    pub cells: Vec<CellStats>,
    /// Every press.
    pub presses: Vec<CampaignPress>,
}

impl CampaignResult {
    /// The result of `presses` given in the order a campaign streams them, (brick, method,
    /// force), as from one run or from chunks concatenated in brick order: the cells folded in
    /// that order ([`fold_cells`]), the presses reported in (method, force, brick) order, as
    /// the table reads. Press k of the stream belongs to cell k mod (methods × forces).
    pub fn from_streamed(
        spec: &CampaignSpec,
        presses: Vec<CampaignPress>,
    ) -> Result<CampaignResult, SimError> {
        let cells = fold_cells(spec, &presses)?;
        Ok(CampaignResult::of_cells(spec, cells, presses))
    }

    /// `cells` with `presses`, given in stream order, reported in (method, force, brick) order.
    pub fn of_cells(
        spec: &CampaignSpec,
        cells: Vec<CellStats>,
        presses: Vec<CampaignPress>,
    ) -> CampaignResult {
        let per_brick = spec.methods.len() * spec.forces_n.len();
        let mut order: Vec<(usize, CampaignPress)> = presses
            .into_iter()
            .enumerate()
            .map(|(k, p)| (k % per_brick, p))
            .collect();
        // Stable: within a cell, the stream's brick order.
        order.sort_by_key(|(cell, _)| *cell);
        CampaignResult {
            cells,
            presses: order.into_iter().map(|(_, p)| p).collect(),
        }
    }
}

/// The (method, force) cells of a campaign, in (method, force) order and indexed by position,
/// never by comparing forces.
#[derive(Debug, Clone)]
pub struct Cells {
    cells: Vec<CellAccumulator>,
    forces: usize,
}

impl Cells {
    /// Empty cells for every (method, force) of `spec`.
    pub fn for_spec(spec: &CampaignSpec) -> Cells {
        let cells = spec
            .methods
            .iter()
            .flat_map(|&m| {
                spec.forces_n
                    .iter()
                    .map(move |&f| CellAccumulator::new(m, f))
            })
            .collect();
        Cells {
            cells,
            forces: spec.forces_n.len(),
        }
    }

    /// The cell of method `mi` and force `fi` (positions in the spec's lists).
    pub fn at(&mut self, mi: usize, fi: usize) -> &mut CellAccumulator {
        &mut self.cells[mi * self.forces + fi]
    }

    /// Every cell's row, in (method, force) order.
    pub fn stats(&self) -> Vec<CellStats> {
        self.cells.iter().map(CellAccumulator::stats).collect()
    }
}

/// The cells of `spec` folded from `presses` in the order a campaign streams them, (brick,
/// method, force): press k belongs to cell k mod (methods × forces), so the statistics come out
/// bit for bit however the bricks were split into chunks to run them (Python's
/// `trowel.distributed` merges that way). A press out of that order is an error naming it.
pub fn fold_cells<'a>(
    spec: &CampaignSpec,
    presses: impl IntoIterator<Item = &'a CampaignPress>,
) -> Result<Vec<CellStats>, SimError> {
    let mut cells = Cells::for_spec(spec);
    let (nm, nf) = (spec.methods.len(), spec.forces_n.len());
    for (k, p) in presses.into_iter().enumerate() {
        let (mi, fi) = ((k / nf) % nm, k % nf);
        let s = &p.summary;
        // The same f64 the spec handed the press: compared by its bits, not as a number.
        if s.method != spec.methods[mi] || s.f_d_n.to_bits() != spec.forces_n[fi].to_bits() {
            return Err(SimError::Scenario {
                field: "presses",
                value: k as f64,
                why: "press k is not of the method and force a campaign streams at position k \
                      (concatenate chunks in brick order)",
            });
        }
        cells.at(mi, fi).push(p);
    }
    Ok(cells.stats())
}

/// The running statistics of one (method, force) cell, folded press by press in brick order.
#[derive(Debug, Clone)]
pub struct CellAccumulator {
    method: Method,
    f_d: f64,
    runs: usize,
    unreach: usize,
    oracle_unreach: usize,
    oracle_measured: usize,
    bound: ReachBoundFold,
    faults: usize,
    f_max: crate::stats::Welford,
    f_max_sum: f64,
    sketch: crate::stats::QuantileSketch,
    abs_error_sum: f64,
    position_error_sum: f64,
    position_error_max: f64,
}

impl CellAccumulator {
    /// An empty cell.
    pub fn new(method: Method, f_d: f64) -> Self {
        Self {
            method,
            f_d,
            runs: 0,
            unreach: 0,
            oracle_unreach: 0,
            oracle_measured: 0,
            bound: ReachBoundFold::new(f_d),
            faults: 0,
            f_max: Default::default(),
            f_max_sum: 0.0,
            sketch: Default::default(),
            abs_error_sum: 0.0,
            position_error_sum: 0.0,
            position_error_max: 0.0,
        }
    }

    /// Folds in one press of this cell. Every press counts; those the controller found out of
    /// reach, those out of the oracle's reach and faulted ones are also counted apart.
    pub fn push(&mut self, p: &CampaignPress) {
        let s = &p.summary;
        self.runs += 1;
        self.unreach += usize::from(s.unreachable.is_some());
        self.oracle_unreach += usize::from(p.oracle_reach.is_some_and(|r| !r.contains(self.f_d)));
        self.oracle_measured += usize::from(p.oracle_reach.is_some());
        if let Some(reach) = p.oracle_reach {
            self.bound.push(reach, s.f_max_n);
        }
        self.faults += usize::from(!s.faults.is_empty());
        self.f_max.push(s.f_max_n);
        self.f_max_sum += s.f_max_n;
        self.sketch.push(s.f_max_n);
        self.abs_error_sum += (s.f_max_n - self.f_d).abs();
        self.position_error_sum += s.position_error_mm.abs();
        self.position_error_max = self.position_error_max.max(s.position_error_mm.abs());
    }

    /// The oracle bound, when every press of the cell had its reach measured: a cell folded
    /// from presses of which only some carry one has `oracle_unreach` over those, and no bound.
    fn bound(&self) -> Option<ReachBound> {
        if self.oracle_measured == self.runs {
            self.bound.bound()
        } else {
            None
        }
    }

    /// The cell's row. Means are sums over the count (as a two-pass mean would give them), the
    /// standard deviation is Welford's.
    pub fn stats(&self) -> CellStats {
        let n = self.f_max.count();
        let mean = |sum: f64| if n == 0 { f64::NAN } else { sum / n as f64 };
        let f_max_mean = mean(self.f_max_sum);
        CellStats {
            method: self.method,
            f_d_n: self.f_d,
            runs: self.runs,
            unreach: self.unreach,
            oracle_unreach: (self.oracle_measured > 0).then_some(self.oracle_unreach),
            oracle_bound: self.bound(),
            faults: self.faults,
            f_max_mean_n: f_max_mean,
            f_max_std_n: self.f_max.std(),
            bias_pct: (f_max_mean - self.f_d).abs() / self.f_d * 100.0,
            mae_pct: mean(self.abs_error_sum) / self.f_d * 100.0,
            position_error_mean_mm: mean(self.position_error_sum),
            position_error_max_mm: self.position_error_max,
            f_max_p50_n: self.sketch.quantile(0.5),
            f_max_p95_n: self.sketch.quantile(0.95),
            f_max_p99_n: self.sketch.quantile(0.99),
        }
    }
}
