//! The robustness envelope (`trowel sweep envelope`): one campaign per point of a grid of
//! scenario keys, every brick counted, so each method's bias and spread can be read off against
//! how far the plant is from what the controller assumes.

use crate::campaign::{CampaignSpec, CellStats};
use crate::scenario::Scenario;
use crate::SimError;
use serde::Serialize;
use serde_json::{Map, Value};

/// One axis of the grid: a scenario key and the values it takes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeAxis {
    /// The scenario key, flat or `section.key`.
    pub key: String,
    /// Its values, as a scenario file writes them.
    pub values: Vec<Value>,
}

/// A grid of keys and the campaign run at every point of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Envelope {
    /// The axes; the grid is their Cartesian product, the last axis fastest.
    pub axes: Vec<EnvelopeAxis>,
    /// The campaign at every point.
    pub campaign: CampaignSpec,
    /// Measure each brick's oracle reach, so every cell has its `oracle_bound` (a diagnostic).
    pub oracle_reach: bool,
}

/// One point of the grid and its campaign's cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeRow {
    /// The value of each axis at this point, in the axes' order.
    pub point: Vec<Value>,
    /// One cell per (method, F_d).
    pub cells: Vec<CellStats>,
}

impl EnvelopeRow {
    /// The methods of this row's cells, in their order.
    pub fn methods(&self) -> Vec<crate::Method> {
        let mut m: Vec<crate::Method> = Vec::new();
        for c in &self.cells {
            if !m.contains(&c.method) {
                m.push(c.method);
            }
        }
        m
    }
}

impl Envelope {
    /// Every point of the grid, the last axis fastest.
    pub fn points(&self) -> Vec<Vec<Value>> {
        self.axes.iter().fold(vec![Vec::new()], |points, axis| {
            points
                .iter()
                .flat_map(|p| {
                    axis.values.iter().map(move |v| {
                        let mut q = p.clone();
                        q.push(v.clone());
                        q
                    })
                })
                .collect()
        })
    }

    /// The scenario at grid point `point` on `base`.
    pub fn scenario_at(&self, base: &Scenario, point: &[Value]) -> Result<Scenario, SimError> {
        let overrides: Map<String, Value> = self
            .axes
            .iter()
            .zip(point)
            .map(|(axis, v)| (axis.key.clone(), v.clone()))
            .collect();
        base.with_overrides(&overrides)
    }

    /// Checks the campaign and every point of the grid before anything runs, so a bad value is
    /// one error naming its key and value, not a failure halfway through.
    pub fn validate(&self, base: &Scenario) -> Result<(), SimError> {
        self.campaign.validate()?;
        if self.axes.is_empty() || self.axes.iter().any(|a| a.values.is_empty()) {
            return Err(SimError::Parse {
                path: "--grid".into(),
                reason: "give at least one --grid KEY=v1,v2,... with at least one value".into(),
            });
        }
        // The report names one plant; a grid over it would mislabel every row.
        if let Some(axis) = self.axes.iter().find(|a| {
            crate::scenario::keys::locate(&a.key).is_some_and(|(s, k)| s == "run" && k == "plant")
        }) {
            return Err(SimError::Parse {
                path: format!("--grid {}", axis.key),
                reason: "the plant is not a grid key: run one envelope per --plant".into(),
            });
        }
        for point in self.points() {
            self.scenario_at(base, &point)?.to_si()?;
        }
        Ok(())
    }
}

/// Runs the campaign of `envelope` at every grid point on `base`; `progress` as for a campaign,
/// counted over the whole envelope.
pub fn run_envelope(
    base: &Scenario,
    envelope: &Envelope,
    progress: &(dyn Fn(usize, usize) -> std::ops::ControlFlow<()> + Sync),
) -> Result<Vec<EnvelopeRow>, SimError> {
    envelope.validate(base)?;
    let points = envelope.points();
    let per_point = envelope.campaign.presses();
    let total = per_point * points.len();
    points
        .into_iter()
        .enumerate()
        .map(|(k, point)| {
            let cfg = envelope.scenario_at(base, &point)?.to_si()?;
            let offset = k * per_point;
            let result = crate::run_campaign(
                &cfg,
                &envelope.campaign,
                &if envelope.oracle_reach {
                    crate::RunOptions::ORACLE
                } else {
                    crate::RunOptions::SUMMARIES
                },
                &|n, _| progress(offset + n, total),
            )?;
            Ok(EnvelopeRow {
                point,
                cells: result.cells,
            })
        })
        .collect()
}
