//! Profiles and presses: reachability, the feedforward solve, a steppable controller, and a
//! whole simulated press (trowel-profile, trowel-fpc, trowel-sim).

use crate::convert::{self, to_py};
use crate::errors::{input, sim};
use crate::mortar::IdentifiedMortar;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trowel_fpc::{Measurement, PressStrategy};
use trowel_mortar::Identified;
use trowel_profile::{PressLimits, TrapezoidProfile, Travel};
use trowel_sim::strategy::StrategyState;
use trowel_sim::{Calibration, Method, Scenario, Strategy};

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
    let limits = PressLimits::new(v0, v_min, v_max, accel).map_err(input)?;
    let travel = Travel::from_contact(thickness, gap).map_err(input)?;
    let r = trowel_profile::reachability(&m, &limits, &travel).map_err(input)?;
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
            profile: TrapezoidProfile::new(v0, v_s, accel, 0.0, distance).map_err(input)?,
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
        t: convert::Vector<'py>,
    ) -> PyResult<Arrays3<'py>> {
        let s: Vec<_> = t
            .as_array()
            .iter()
            .map(|&t| self.profile.sample(t))
            .collect();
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
    let limits = PressLimits::new(v0, v_min, v_max, accel).map_err(input)?;
    let travel = Travel::from_contact(thickness, gap).map_err(input)?;
    let ff = trowel_profile::feedforward(&m, &limits, &travel, force).map_err(input)?;
    Ok(Profile {
        profile: ff.profile,
        f_hat: ff.f_hat,
        args: (v0, ff.profile.v_s(), accel, travel.distance, ff.f_hat),
    })
}

/// A press strategy stepped one control tick at a time.
#[pyclass(module = "trowel._trowel")]
pub struct PressController {
    strategy: Strategy,
    state: StrategyState,
    scenario: Scenario,
    calibration: Calibration,
    force: f64,
}

/// The cell's calibration experiments (the mortar batch's hold test, 30 simulated seconds, and
/// the loading test of the same press) on the scenario; the GIL is released while they run.
#[pyfunction]
#[pyo3(signature = (config=None, **scenario))]
pub fn calibrate_cell<'py>(
    py: Python<'py>,
    config: Option<&str>,
    scenario: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let cfg = convert::config(config, scenario)?;
    let c = py.detach(|| Calibration::run(&cfg)).map_err(sim)?;
    to_py(py, &c)
}

/// `given` as a [`Calibration`], or, when absent, the experiments `method` needs run now.
fn calibration_for(
    given: Option<&Bound<'_, PyAny>>,
    cfg: &trowel_sim::SimConfig,
    method: Method,
) -> PyResult<Calibration> {
    match given {
        Some(c) => pythonize::depythonize(c).map_err(|e| {
            crate::errors::bad(format!(
                "calibration: {e} (pass what trowel.calibrate_cell returned, or omit it)"
            ))
        }),
        None => Calibration::for_methods(cfg, &[method]).map_err(sim),
    }
}

#[pymethods]
impl PressController {
    #[new]
    #[pyo3(signature = (method, force, config=None, calibration=None, **scenario))]
    fn new(
        method: &str,
        force: f64,
        config: Option<&str>,
        calibration: Option<&Bound<'_, PyAny>>,
        scenario: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let s = convert::scenario(config, scenario)?;
        let method = trowel_sim::strategy::method_named(method).map_err(sim)?;
        let cfg = s.to_si().map_err(sim)?;
        let calibration = calibration_for(calibration, &cfg, method)?;
        Self::build(method, force, s, calibration)
    }
    /// One tick: position x (m, target 0), contact force f_c (N), period dt (s).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        x: f64,
        f_c: f64,
        dt: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let out = self
            .strategy
            .step(&mut self.state, &Measurement { x, f_c, dt });
        let d = PyDict::new(py);
        d.set_item("x_ref", out.command.x_ref)?;
        d.set_item("v_ref", out.command.v_ref)?;
        d.set_item("a_ref", out.command.a_ref)?;
        d.set_item("stage", out.stage.name())?;
        d.set_item("f_hat", out.f_hat)?;
        d.set_item("x_b", out.x_b)?;
        d.set_item("delta_x", out.delta_x)?;
        d.set_item("fault", out.fault.map(|f| f.to_string()))?;
        d.set_item("fault_kind", out.fault.map(|f| f.name()))?;
        d.set_item("unreachable", out.unreachable.map(|u| (u.low, u.high)))?;
        Ok(d)
    }
    /// Back to the start of a press.
    fn reset(&mut self) {
        self.state = self.strategy.initial_state();
    }
    #[getter]
    fn method(&self) -> &'static str {
        self.strategy.method().name()
    }
    #[getter]
    fn stage(&self) -> &'static str {
        self.state.as_ref().stage.name()
    }
    /// F_d out of reach, as the reachable range (low, high) in N, or None: the strategy's
    /// verdict, after the press by the adaptive strategy's identified law, else the activation
    /// report.
    #[getter]
    fn verdict(&self) -> Option<(f64, f64)> {
        self.strategy.verdict(&self.state).map(|u| (u.low, u.high))
    }
    /// Rebuilds a controller, and the state of its running press, from a pickle.
    #[staticmethod]
    fn _from_state(
        method: &str,
        force: f64,
        scenario: &Bound<'_, PyAny>,
        calibration: &Bound<'_, PyAny>,
        state: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let s: Scenario = pythonize::depythonize(scenario).map_err(input)?;
        let calibration: Calibration = pythonize::depythonize(calibration).map_err(input)?;
        let mut c = Self::build(
            trowel_sim::strategy::method_named(method).map_err(sim)?,
            force,
            s,
            calibration,
        )?;
        c.state = pythonize::depythonize(state).map_err(input)?;
        Ok(c)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Reduced<'py>)> {
        // The configuration and the running state, as Python objects (pythonize): the
        // copy continues the same press.
        let py = slf.py();
        let c = slf.borrow();
        let args = (
            c.strategy.method().name().to_string(),
            c.force,
            to_py(py, &c.scenario)?,
            to_py(py, &c.calibration)?,
            to_py(py, &c.state)?,
        );
        Ok((slf.get_type().getattr("_from_state")?, args))
    }
}

/// What a pickled controller is rebuilt from: method, F_d, scenario, calibration and state.
type Reduced<'py> = (
    String,
    f64,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
);

impl PressController {
    fn build(
        method: Method,
        force: f64,
        scenario: Scenario,
        calibration: Calibration,
    ) -> PyResult<Self> {
        let cfg = scenario.to_si().map_err(sim)?;
        let strategy =
            trowel_sim::strategy::build_strategy(&cfg, &calibration, method, force).map_err(sim)?;
        Ok(Self {
            state: strategy.initial_state(),
            strategy,
            scenario,
            calibration,
            force,
        })
    }
}

/// One simulated press of brick `brick` (its thickness `thickness` in m when given): the summary
/// and per-tick arrays. The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (method, force, thickness=None, brick=0, config=None, calibration=None, **scenario))]
#[allow(clippy::too_many_arguments)] // Python's keywords, one each.
pub fn simulate_press<'py>(
    py: Python<'py>,
    method: &str,
    force: f64,
    thickness: Option<f64>,
    brick: u64,
    config: Option<&str>,
    calibration: Option<&Bound<'py, PyAny>>,
    scenario: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = convert::config(config, scenario)?;
    let method = trowel_sim::strategy::method_named(method).map_err(sim)?;
    let calibration = calibration_for(calibration, &cfg, method)?;
    let spec = match thickness {
        Some(t) => cfg.brick_with_thickness(brick, t),
        None => cfg.brick(brick),
    }
    .map_err(sim)?;
    let run = py
        .detach(|| trowel_sim::run_press(&cfg, &calibration, method, force, &spec, true))
        .map_err(sim)?;
    let d = PyDict::new(py);
    d.set_item("summary", to_py(py, &run.summary)?)?;
    let col =
        |f: &dyn Fn(&trowel_sim::TraceRow) -> f64| run.trace.iter().map(f).collect::<Vec<f64>>();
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

/// The paper's settings in SI, from the control core's own constructors: the defaults of the
/// Python functions.
pub fn paper<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let cfg = Scenario::default().to_si().map_err(sim)?;
    let p = cfg.press();
    let d = PyDict::new(py);
    d.set_item("thickness", cfg.mortar().nominal_thickness)?;
    d.set_item("gap", cfg.mortar().gap)?;
    d.set_item("v0", p.v0)?;
    d.set_item("v_min", p.v_min)?;
    d.set_item("v_max", p.v_max)?;
    d.set_item("accel", p.a_m)?;
    d.set_item("rated_accel", p.a_r)?;
    d.set_item("k_f", p.k_f)?;
    d.set_item("f_d", p.f_d)?;
    d.set_item("a", cfg.mortar().model.a())?;
    d.set_item("b", cfg.mortar().model.b())?;
    Ok(d)
}
