//! Fitting a plant to measured presses (`trowel calibrate`): the listed scenario keys are moved
//! until the simulated cells match the targets' means and spreads, by least squares on z-scores
//! (each residual over its sampling error, [`Targets::sigmas`]). Every evaluation presses the same
//! bricks (common random numbers: one seed for the whole fit), so the objective moves with the
//! keys, not with the draws. The uncertainty of each fitted key is the Gauss-Newton covariance
//! (JᵀJ)⁻¹ at the minimum: what the targets' sampling errors allow. The candidate points of a
//! step (the Jacobian's columns) are evaluated together: on rayon's threads by [`fit`], or by any
//! evaluator given to [`fit_with`] (Python's `trowel.calibrate(..., client=)` sends them to Dask).

pub mod lm;
pub mod targets;

use crate::campaign::CampaignSpec;
use crate::runner::run_campaign;
use crate::scenario::Scenario;
use crate::strategy::Method;
use crate::SimError;
use serde::Serialize;
pub use targets::{cells_of, peaks_of, PressFile, RecordedPeak, TargetCell, Targets};

/// What to fit and how hard.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitSettings {
    /// The scenario keys to fit (`thickness.mean_mm`, or flat `thickness_mean_mm`).
    pub keys: Vec<String>,
    /// Simulated bricks per target cell and evaluation.
    pub runs: usize,
    /// The seed of every evaluation.
    pub seed: u64,
    /// Accepted Levenberg–Marquardt steps at most.
    pub max_iterations: usize,
}

impl FitSettings {
    /// `keys` with 40 bricks per cell, seed 1 and 20 steps.
    pub fn new(keys: Vec<String>) -> FitSettings {
        FitSettings {
            keys,
            runs: 40,
            seed: 1,
            max_iterations: 20,
        }
    }
}

/// One fitted key.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct FittedKey {
    /// The key as given.
    pub key: String,
    /// Its value in the base scenario.
    pub start: f64,
    /// The fitted value.
    pub value: f64,
    /// Its standard error.
    pub se: f64,
}

/// How one target is met.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Residual {
    /// Strategy.
    pub method: Method,
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// `mean` or `std` of the peak force.
    pub statistic: &'static str,
    /// The target, N.
    pub target_n: f64,
    /// The fitted plant's value, N.
    pub predicted_n: f64,
    /// The sampling error it is held to, N.
    pub sigma_n: f64,
    /// (predicted − target) / sigma.
    pub z: f64,
}

/// A finished fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct FitReport {
    /// Every fitted key.
    pub keys: Vec<FittedKey>,
    /// Every target's residual.
    pub residuals: Vec<Residual>,
    /// Σ z² at the fit.
    pub chi2: f64,
    /// Targets minus keys.
    pub dof: usize,
    /// Simulated campaigns run.
    pub evaluations: usize,
    /// The residuals of validation targets the fit did not use, predicted by the fitted plant
    /// (empty when none were given).
    pub validation: Vec<Residual>,
    /// Σ z² of the validation residuals.
    pub validation_chi2: f64,
    /// The fitted scenario.
    #[serde(skip)]
    pub scenario: Scenario,
}

/// A numeric key's value in `s`.
pub fn key_value(s: &Scenario, key: &str) -> Result<f64, SimError> {
    let unknown = || SimError::UnknownName {
        what: "scenario key to fit",
        given: key.to_string(),
        known: "the numeric keys of scenarios/README.md, as section.key or flat",
    };
    let (section, k) = crate::scenario::keys::locate(key).ok_or_else(unknown)?;
    let value = serde_json::to_value(s).map_err(|e| SimError::Parse {
        path: "scenario".into(),
        reason: e.to_string(),
    })?;
    value
        .get(section)
        .and_then(|v| v.get(&k))
        .and_then(serde_json::Value::as_f64)
        .ok_or_else(unknown)
}

/// `s` with `keys` set to `values`.
pub fn with_values(s: &Scenario, keys: &[String], values: &[f64]) -> Result<Scenario, SimError> {
    let overrides = keys
        .iter()
        .zip(values)
        .map(|(k, v)| (k.clone(), serde_json::json!(v)))
        .collect();
    s.with_overrides(&overrides)
}

/// The simulated (mean, std) of every target cell on scenario `s`: one campaign per method,
/// `runs` bricks, seed `seed`.
pub fn predict(
    s: &Scenario,
    cells: &[TargetCell],
    runs: usize,
    seed: u64,
) -> Result<Vec<(f64, f64)>, SimError> {
    let mut s = s.clone();
    s.run.seed = seed;
    predict_on(&s.to_si()?, cells, runs)
}

/// Each target cell's predicted (mean, std) of the peak force, N.
pub type Prediction = Vec<(f64, f64)>;

/// The prediction of `cells` at one candidate point `x` of `settings.keys` on `base`, with the
/// fit's seed; `None` where the scenario refuses the values or a prediction is not finite.
/// Deterministic: the same point gives the same prediction bit for bit, in any process.
pub fn evaluate(
    base: &Scenario,
    cells: &[TargetCell],
    settings: &FitSettings,
    x: &[f64],
) -> Result<Option<Prediction>, SimError> {
    let mut s = with_values(base, &settings.keys, x)?;
    s.run.seed = settings.seed;
    // A value outside its plausible range (or inconsistent with another) is refused.
    let Ok(cfg) = s.to_si() else {
        return Ok(None);
    };
    let predicted = predict_on(&cfg, cells, settings.runs)?;
    Ok(predicted
        .iter()
        .all(|(m, s)| m.is_finite() && s.is_finite())
        .then_some(predicted))
}

/// [`evaluate`] at every point of a batch, in parallel on rayon's threads, in order.
pub fn evaluate_parallel(
    base: &Scenario,
    cells: &[TargetCell],
    settings: &FitSettings,
    points: &[Vec<f64>],
) -> Result<Vec<Option<Prediction>>, SimError> {
    use rayon::prelude::*;
    points
        .par_iter()
        .map(|x| evaluate(base, cells, settings, x))
        .collect()
}

/// Evaluates a batch of candidate points: [`evaluate`] at each, in order.
pub type BatchEvaluator<'a> =
    dyn FnMut(&[Vec<f64>]) -> Result<Vec<Option<Prediction>>, SimError> + 'a;

/// [`predict`] on a configuration already validated, with its own seed.
fn predict_on(
    cfg: &crate::SimConfig,
    cells: &[TargetCell],
    runs: usize,
) -> Result<Vec<(f64, f64)>, SimError> {
    let mut methods: Vec<Method> = Vec::new();
    for c in cells {
        if !methods.contains(&c.method) {
            methods.push(c.method);
        }
    }
    let mut out = vec![(f64::NAN, f64::NAN); cells.len()];
    for m in methods {
        let forces: Vec<f64> = cells
            .iter()
            .filter(|c| c.method == m)
            .map(|c| c.f_d_n)
            .collect();
        let spec = CampaignSpec {
            methods: vec![m],
            forces_n: forces,
            runs,
        };
        let result = run_campaign(cfg, &spec, &crate::RunOptions::SUMMARIES, &crate::silent)?;
        for (i, c) in cells.iter().enumerate().filter(|(_, c)| c.method == m) {
            if let Some(cell) = result
                .cells
                .iter()
                .find(|x| x.f_d_n.to_bits() == c.f_d_n.to_bits())
            {
                out[i] = (cell.f_max_mean_n, cell.f_max_std_n);
            }
        }
    }
    Ok(out)
}

/// The residuals (z-scores) of `predicted` against the targets, mean then std per cell.
pub fn residuals(targets: &Targets, predicted: &[(f64, f64)], runs: usize) -> Vec<Residual> {
    let mut out = Vec::new();
    for (c, &(mean, std)) in targets.cells.iter().zip(predicted) {
        let (s_mean, s_std) = Targets::sigmas(c, runs);
        for (statistic, target, value, sigma) in [
            ("mean", c.mean_n, mean, s_mean),
            ("std", c.std_n, std, s_std),
        ] {
            out.push(Residual {
                method: c.method,
                f_d_n: c.f_d_n,
                statistic,
                target_n: target,
                predicted_n: value,
                sigma_n: sigma,
                z: (value - target) / sigma,
            });
        }
    }
    out
}

/// Fits `settings.keys` of `base` to `targets`, evaluating each step's candidate points in
/// parallel on rayon's threads. `progress(evaluations)` is told after each batch.
pub fn fit(
    base: &Scenario,
    targets: &Targets,
    settings: &FitSettings,
    progress: &mut dyn FnMut(usize),
) -> Result<FitReport, SimError> {
    fit_with(base, targets, settings, progress, &mut |points| {
        evaluate_parallel(base, &targets.cells, settings, points)
    })
}

/// [`fit`] with the candidate points evaluated by `batch`, which must return what [`evaluate`]
/// returns at each point (a cluster's workers, for one): the fit is then the same bit for bit.
pub fn fit_with(
    base: &Scenario,
    targets: &Targets,
    settings: &FitSettings,
    progress: &mut dyn FnMut(usize),
    batch: &mut BatchEvaluator<'_>,
) -> Result<FitReport, SimError> {
    if settings.keys.is_empty() {
        return Err(SimError::Scenario {
            field: "fit",
            value: 0.0,
            why: "name at least one scenario key to fit (--fit KEY,KEY)",
        });
    }
    if settings.runs < 2 {
        return Err(SimError::Scenario {
            field: "runs",
            value: settings.runs as f64,
            why: "a fit needs at least 2 simulated bricks per cell",
        });
    }
    let start: Vec<f64> = settings
        .keys
        .iter()
        .map(|k| key_value(base, k))
        .collect::<Result<_, _>>()?;
    // The base scenario must itself be valid: its errors are the user's to fix first.
    base.to_si()?;
    let steps: Vec<f64> = start.iter().map(|v| 0.02 * v.abs().max(1e-3)).collect();
    let mut count = 0;
    // Every finite prediction, by its point: the solution's is among them, so the report
    // needs no campaign of its own.
    let mut seen: Vec<(Vec<f64>, Prediction)> = Vec::new();
    let mut evaluate = |points: &[Vec<f64>]| -> Result<Vec<Option<Vec<f64>>>, SimError> {
        let predictions = batch(points)?;
        if predictions.len() != points.len() {
            return Err(SimError::Scenario {
                field: "fit",
                value: predictions.len() as f64,
                why: "the evaluator must return one prediction per candidate point",
            });
        }
        count += points.len();
        progress(count);
        let mut out = Vec::with_capacity(points.len());
        for (x, predicted) in points.iter().zip(predictions) {
            out.push(match predicted {
                Some(p) if p.len() == targets.cells.len() => {
                    let z = residuals(targets, &p, settings.runs)
                        .iter()
                        .map(|r| r.z)
                        .collect();
                    seen.push((x.clone(), p));
                    Some(z)
                }
                Some(p) => {
                    return Err(SimError::Scenario {
                        field: "fit",
                        value: p.len() as f64,
                        why: "the evaluator must predict every target cell",
                    })
                }
                None => None,
            });
        }
        Ok(out)
    };
    let solution = lm::minimise(&start, &steps, settings.max_iterations, &mut evaluate)?.ok_or(
        SimError::Scenario {
            field: "fit",
            value: 0.0,
            why: "the base scenario gives no finite prediction of the targets",
        },
    )?;
    let scenario = with_values(base, &settings.keys, &solution.x)?;
    // Common random numbers: the prediction at the solution is the one its evaluation made.
    let (predicted, again) = match seen.iter().rev().find(|(x, _)| *x == solution.x) {
        Some((_, p)) => (p.clone(), 0),
        None => (
            predict(&scenario, &targets.cells, settings.runs, settings.seed)?,
            1,
        ),
    };
    let keys = settings
        .keys
        .iter()
        .enumerate()
        .map(|(i, k)| FittedKey {
            key: k.clone(),
            start: start[i],
            value: solution.x[i],
            se: solution.covariance[(i, i)].sqrt(),
        })
        .collect();
    let residuals = residuals(targets, &predicted, settings.runs);
    Ok(FitReport {
        chi2: residuals.iter().map(|r| r.z * r.z).sum(),
        dof: residuals.len().saturating_sub(settings.keys.len()),
        keys,
        residuals,
        evaluations: solution.evaluations + again,
        validation: Vec::new(),
        validation_chi2: 0.0,
        scenario,
    })
}

/// `report` with the fitted plant's prediction of `validation`, targets the fit did not use.
pub fn validate(
    mut report: FitReport,
    validation: &Targets,
    settings: &FitSettings,
) -> Result<FitReport, SimError> {
    let predicted = predict(
        &report.scenario,
        &validation.cells,
        settings.runs,
        settings.seed,
    )?;
    report.validation = residuals(validation, &predicted, settings.runs);
    report.validation_chi2 = report.validation.iter().map(|r| r.z * r.z).sum();
    Ok(report)
}

/// The fitted scenario as TOML with its provenance: targets, command, date and commit.
pub fn fitted_toml(
    report: &FitReport,
    targets_path: &str,
    command: &str,
) -> Result<String, SimError> {
    let body = toml::to_string(&report.scenario).map_err(|e| SimError::Parse {
        path: "fitted scenario".into(),
        reason: e.to_string(),
    })?;
    let mut head = vec![
        "# Fitted by `trowel calibrate`: a plant whose simulated presses match measured ones."
            .to_string(),
        format!("# targets: {targets_path}"),
        format!("# command: {command}"),
        format!("# date: {} (UTC)", today()),
        format!("# commit: {}", env!("TROWEL_GIT_HASH")),
        format!(
            "# chi2 {:.2} on {} degrees of freedom",
            report.chi2, report.dof
        ),
    ];
    if !report.validation.is_empty() {
        head.push(format!(
            "# validation (not fitted): chi2 {:.2} over {} figures",
            report.validation_chi2,
            report.validation.len()
        ));
    }
    for k in &report.keys {
        head.push(format!(
            "# {} = {:.6} ± {:.6} (from {:.6})",
            k.key, k.value, k.se, k.start
        ));
    }
    Ok(format!("{}\n\n{body}", head.join("\n")))
}

/// Writes [`fitted_toml`] to `out` as `out.partial`, renamed when complete.
pub fn save_fitted(
    report: &FitReport,
    targets_path: &str,
    command: &str,
    out: &std::path::Path,
) -> Result<String, SimError> {
    let text = fitted_toml(report, targets_path, command)?;
    let partial = SimError::partial_path(out);
    std::fs::write(&partial, &text).map_err(|e| SimError::output(out, e))?;
    std::fs::rename(&partial, out).map_err(|e| SimError::output(out, e))?;
    Ok(text)
}

/// Today's date from the system clock, as YYYY-MM-DD (civil from days since 1970).
fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}
