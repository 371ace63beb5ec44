//! Profiles and presses: reachability, the feedforward solve, a steppable controller, and whole
//! presses and campaigns from the simulator (trowel-profile, trowel-fpc, trowel-sim).

use crate::errors::{bad, to_py};
use crate::mortar::IdentifiedMortar;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trowel_fpc::{
    ConstantVelocity, Feedback, FeedforwardPlayback, Measurement, PressParams, PressState,
    PressStrategy,
};
use trowel_mortar::Identified;
use trowel_profile::{PressLimits, TrapezoidProfile, Travel};
use trowel_sim::campaign::{run_campaign, CampaignSpec};
use trowel_sim::press::{run_press, stage_name, BrickSpec, Method};
use trowel_sim::scenario::Scenario;

/// A scenario from keyword overrides of the paper's defaults (the keys of scenarios/paper.toml).
pub fn scenario(overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Scenario> {
    let mut value = serde_json::to_value(Scenario::default()).map_err(to_py)?;
    if let Some(d) = overrides {
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            if value.get(&key).is_none() {
                return Err(bad(format!("unknown scenario key `{key}`")));
            }
            let json: serde_json::Value = if let Ok(b) = v.extract::<bool>() {
                b.into()
            } else if v.is_instance_of::<pyo3::types::PyInt>() {
                v.extract::<i64>()
                    .map_err(|_| bad(format!("`{key}` is out of range")))?
                    .into()
            } else if let Ok(x) = v.extract::<f64>() {
                serde_json::Number::from_f64(x)
                    .map(Into::into)
                    .ok_or_else(|| bad(format!("`{key}` must be finite")))?
            } else {
                v.extract::<String>()
                    .map_err(|_| bad(format!("`{key}` must be a number, a bool or a string")))?
                    .into()
            };
            value[&key] = json;
        }
    }
    let s: Scenario = serde_json::from_value(value).map_err(to_py)?;
    s.validate().map_err(to_py)?;
    Ok(s)
}

fn method(name: &str) -> PyResult<Method> {
    match name {
        "constant" => Ok(Method::Constant),
        "feedforward" => Ok(Method::Feedforward),
        "feedback" => Ok(Method::Feedback),
        other => Err(bad(format!(
            "unknown method `{other}` (constant, feedforward, feedback)"
        ))),
    }
}

/// [F_low, F_high] (Eq. 7) for a travel of thickness − gap, SI units.
#[pyfunction]
#[pyo3(signature = (thickness, gap, v0, v_min, v_max, accel, mortar=None))]
pub fn reachability(
    thickness: f64,
    gap: f64,
    v0: f64,
    v_min: f64,
    v_max: f64,
    accel: f64,
    mortar: Option<PyRef<'_, IdentifiedMortar>>,
) -> PyResult<(f64, f64)> {
    let m = mortar.map_or(Identified::paper(), |m| m.model);
    let limits = PressLimits::new(v0, v_min, v_max, accel).map_err(to_py)?;
    let r = trowel_profile::reachability(
        &m,
        &limits,
        &Travel::from_contact(thickness, gap).map_err(to_py)?,
    )
    .map_err(to_py)?;
    Ok((r.low, r.high))
}

/// Three numpy arrays (p, v, a).
type Arrays3<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

/// A multi-stage trapezoidal press profile (Eq. 8).
#[pyclass(module = "trowel._trowel", frozen)]
#[derive(Clone)]
pub struct Profile {
    profile: TrapezoidProfile<f64>,
    f_hat: f64,
    args: (f64, f64, f64, f64, f64),
}

#[pymethods]
impl Profile {
    /// A profile v0 -> v_s -> 0 over `distance` (SI); `f_hat` is NaN unless solved.
    #[new]
    fn new(v0: f64, v_s: f64, accel: f64, distance: f64, f_hat: f64) -> PyResult<Self> {
        Ok(Self {
            profile: TrapezoidProfile::new(v0, v_s, accel, 0.0, distance).map_err(to_py)?,
            f_hat,
            args: (v0, v_s, accel, distance, f_hat),
        })
    }
    #[getter]
    fn v_s(&self) -> f64 {
        self.profile.v_s()
    }
    #[getter]
    fn cruise_time(&self) -> f64 {
        self.profile.cruise_time()
    }
    #[getter]
    fn duration(&self) -> f64 {
        self.profile.duration()
    }
    #[getter]
    fn f_hat(&self) -> f64 {
        self.f_hat
    }
    /// (p, v, a) at times `t`.
    fn sample_arrays<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Arrays3<'py>> {
        let t = t.as_slice().map_err(to_py)?;
        let s: Vec<_> = t.iter().map(|&t| self.profile.sample(t)).collect();
        Ok((
            s.iter().map(|x| x.p).collect::<Vec<_>>().into_pyarray(py),
            s.iter().map(|x| x.v).collect::<Vec<_>>().into_pyarray(py),
            s.iter().map(|x| x.a).collect::<Vec<_>>().into_pyarray(py),
        ))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> (Bound<'py, PyAny>, (f64, f64, f64, f64, f64)) {
        (slf.get_type().into_any(), slf.get().args)
    }
}

/// The profile whose F_hat equals `force` (Eq. 11, 12), SI units.
#[pyfunction]
#[pyo3(signature = (force, thickness, gap, v0, v_min, v_max, accel, mortar=None))]
#[allow(clippy::too_many_arguments)]
pub fn feedforward(
    force: f64,
    thickness: f64,
    gap: f64,
    v0: f64,
    v_min: f64,
    v_max: f64,
    accel: f64,
    mortar: Option<PyRef<'_, IdentifiedMortar>>,
) -> PyResult<Profile> {
    let m = mortar.map_or(Identified::paper(), |m| m.model);
    let limits = PressLimits::new(v0, v_min, v_max, accel).map_err(to_py)?;
    let travel = Travel::from_contact(thickness, gap).map_err(to_py)?;
    let ff = trowel_profile::feedforward(&m, &limits, &travel, force).map_err(to_py)?;
    Ok(Profile {
        profile: ff.profile,
        f_hat: ff.f_hat,
        args: (v0, ff.profile.v_s(), accel, travel.distance, ff.f_hat),
    })
}

enum Strategy {
    Constant(ConstantVelocity<f64>),
    Feedforward(FeedforwardPlayback<f64>),
    Feedback(Feedback<f64, Identified<f64>>),
}

/// A press strategy stepped one control tick at a time.
#[pyclass(module = "trowel._trowel")]
pub struct PressController {
    strategy: Strategy,
    state: PressState<f64>,
    args: (String, f64, Scenario),
}

#[pymethods]
impl PressController {
    #[new]
    #[pyo3(signature = (method, force, **scenario_overrides))]
    fn new(
        method: &str,
        force: f64,
        scenario_overrides: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        Self::build(method, force, crate::press::scenario(scenario_overrides)?)
    }
    /// One tick: position x (m, target 0), contact force f_c (N), period dt (s).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        x: f64,
        f_c: f64,
        dt: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let m = Measurement { x, f_c, dt };
        let out = match &self.strategy {
            Strategy::Constant(s) => s.step(&mut self.state, &m),
            Strategy::Feedforward(s) => s.step(&mut self.state, &m),
            Strategy::Feedback(s) => s.step(&mut self.state, &m),
        };
        let d = PyDict::new(py);
        d.set_item("x_ref", out.command.x_ref)?;
        d.set_item("v_ref", out.command.v_ref)?;
        d.set_item("a_ref", out.command.a_ref)?;
        d.set_item("stage", stage_name(out.stage))?;
        d.set_item("f_hat", out.f_hat)?;
        d.set_item("x_b", out.x_b)?;
        d.set_item("delta_x", out.delta_x)?;
        d.set_item("fault", out.fault.map(|f| f.to_string()))?;
        d.set_item("unreachable", out.unreachable.map(|u| (u.low, u.high)))?;
        Ok(d)
    }
    /// Back to the start of a press.
    fn reset(&mut self) {
        self.state = match &self.strategy {
            Strategy::Constant(s) => s.initial_state(),
            Strategy::Feedforward(s) => s.initial_state(),
            Strategy::Feedback(s) => s.initial_state(),
        };
    }
    /// Rebuilds a controller from its pickled configuration.
    #[staticmethod]
    fn _from_json(method: &str, force: f64, scenario_json: &str) -> PyResult<Self> {
        let s: Scenario = serde_json::from_str(scenario_json).map_err(to_py)?;
        Self::build(method, force, s)
    }
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (String, f64, String))> {
        // Pickles the configuration: the copy starts a fresh press, as a fan-out needs.
        let (m, f, s) = slf.borrow().args.clone();
        let json = serde_json::to_string(&s).map_err(to_py)?;
        Ok((slf.get_type().getattr("_from_json")?, (m, f, json)))
    }
}

impl PressController {
    fn build(method_name: &str, force: f64, s: Scenario) -> PyResult<Self> {
        let params = PressParams::new(s.press_config(force)).map_err(to_py)?;
        let mortar = s.mortar().map_err(to_py)?;
        let strategy = match method(method_name)? {
            Method::Constant => Strategy::Constant(
                ConstantVelocity::new(params, s.constant_speed_mm_s * 1e-3).map_err(to_py)?,
            ),
            Method::Feedforward => Strategy::Feedforward(
                FeedforwardPlayback::new(params, &mortar, s.thickness_mm * 1e-3, s.gap_mm * 1e-3)
                    .map_err(to_py)?,
            ),
            Method::Feedback => Strategy::Feedback(Feedback::new(params, mortar)),
        };
        let state = match &strategy {
            Strategy::Constant(x) => x.initial_state(),
            Strategy::Feedforward(x) => x.initial_state(),
            Strategy::Feedback(x) => x.initial_state(),
        };
        Ok(Self {
            strategy,
            state,
            args: (method_name.to_string(), force, s),
        })
    }
}

/// One simulated press: summary dict and per-tick arrays (t, x, v, x_ref, v_ref, f_true,
/// f_measured, f_hat). The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (method, force, thickness, **scenario_overrides))]
pub fn simulate_press<'py>(
    py: Python<'py>,
    method: &str,
    force: f64,
    thickness: f64,
    scenario_overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario(scenario_overrides)?;
    let m = self::method(method)?;
    let brick = BrickSpec {
        index: 0,
        thickness,
        mortar: s.mortar().map_err(to_py)?,
        seed: s.seed,
    };
    let (summary, trace) = py
        .detach(|| run_press(&s, m, force, &brick, true))
        .map_err(to_py)?;
    let d = PyDict::new(py);
    let summary_json = serde_json::to_string(&summary).map_err(to_py)?;
    d.set_item(
        "summary",
        py.import("json")?.call_method1("loads", (summary_json,))?,
    )?;
    let col =
        |f: &dyn Fn(&trowel_sim::press::TraceRow) -> f64| trace.iter().map(f).collect::<Vec<f64>>();
    d.set_item("t", col(&|r| r.t).into_pyarray(py))?;
    d.set_item("x", col(&|r| r.x).into_pyarray(py))?;
    d.set_item("v", col(&|r| r.v).into_pyarray(py))?;
    d.set_item("x_ref", col(&|r| r.x_ref).into_pyarray(py))?;
    d.set_item("v_ref", col(&|r| r.v_ref).into_pyarray(py))?;
    d.set_item("f_true", col(&|r| r.f_true).into_pyarray(py))?;
    d.set_item("f_measured", col(&|r| r.f_measured).into_pyarray(py))?;
    d.set_item(
        "f_hat",
        col(&|r| r.f_hat.unwrap_or(f64::NAN)).into_pyarray(py),
    )?;
    Ok(d)
}

/// A campaign (Table 3): the per-(method, force) statistics as a list of dicts and the peak
/// force of every press. `progress(done, total)` is called from Python as presses finish
/// (every 1 %); the GIL is released between calls.
#[pyfunction]
#[pyo3(signature = (methods, forces, runs, progress=None, **scenario_overrides))]
pub fn campaign<'py>(
    py: Python<'py>,
    methods: Vec<String>,
    forces: Vec<f64>,
    runs: usize,
    progress: Option<Py<PyAny>>,
    scenario_overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario(scenario_overrides)?;
    let ms = methods
        .iter()
        .map(|m| method(m))
        .collect::<PyResult<Vec<_>>>()?;
    let spec = CampaignSpec {
        methods: ms,
        forces_n: forces,
        runs,
    };
    let total = runs * spec.methods.len() * spec.forces_n.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let step = (total / 100).max(1);
    let tick = || {
        let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        if let Some(cb) = &progress {
            if n % step == 0 || n == total {
                Python::attach(|py| {
                    let _ = cb.call1(py, (n, total));
                });
            }
        }
    };
    let (cells, presses) = py
        .detach(|| run_campaign(&s, &spec, false, &tick))
        .map_err(to_py)?;
    let d = PyDict::new(py);
    let json = py.import("json")?;
    d.set_item(
        "cells",
        json.call_method1("loads", (serde_json::to_string(&cells).map_err(to_py)?,))?,
    )?;
    d.set_item(
        "presses",
        json.call_method1("loads", (serde_json::to_string(&presses).map_err(to_py)?,))?,
    )?;
    Ok(d)
}
