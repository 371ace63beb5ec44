//! Mortar models, the least-squares fit and RLS (trowel-mortar), per sample over numpy arrays.

use crate::convert::Vector;
use crate::errors::{bad, input};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use trowel_mortar::identify::{RecursiveLeastSquares, StreamingLeastSquares};
use trowel_mortar::{HuntCrossley, Identified, LinearInParams, MortarModel};

/// Evaluates `f(p_i, v_i)` over paired samples into a new numpy array.
fn map_pairs<'py>(
    py: Python<'py>,
    p: Vector<'py>,
    v: Vector<'py>,
    f: impl Fn(f64, f64) -> f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (p, v) = (p.as_array(), v.as_array());
    if p.len() != v.len() {
        return Err(bad(format!(
            "p and v must have the same length, got {} and {}",
            p.len(),
            v.len()
        )));
    }
    Ok(p.iter()
        .zip(v.iter())
        .map(|(&p, &v)| f(p, v))
        .collect::<Vec<_>>()
        .into_pyarray(py))
}

/// The identified model F = (a v + b) p (Eq. 28), SI units.
#[pyclass(module = "trowel._trowel", frozen)]
#[derive(Clone)]
pub struct IdentifiedMortar {
    pub(crate) model: Identified<f64>,
}

#[pymethods]
impl IdentifiedMortar {
    #[new]
    fn new(a: f64, b: f64) -> PyResult<Self> {
        Ok(Self {
            model: Identified::new(a, b).map_err(input)?,
        })
    }
    #[staticmethod]
    fn paper() -> Self {
        Self {
            model: Identified::paper(),
        }
    }
    #[getter]
    fn a(&self) -> f64 {
        self.model.a()
    }
    #[getter]
    fn b(&self) -> f64 {
        self.model.b()
    }
    fn force<'py>(
        &self,
        py: Python<'py>,
        p: Vector<'py>,
        v: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map_pairs(py, p, v, |p, v| self.model.force(p, v))
    }
    fn dfdp<'py>(
        &self,
        py: Python<'py>,
        p: Vector<'py>,
        v: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map_pairs(py, p, v, |p, v| self.model.dfdp(p, v))
    }
    fn dfdv<'py>(
        &self,
        py: Python<'py>,
        p: Vector<'py>,
        v: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map_pairs(py, p, v, |p, v| self.model.dfdv(p, v))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> (Bound<'py, PyAny>, (f64, f64)) {
        let m = slf.get().model;
        (slf.get_type().into_any(), (m.a(), m.b()))
    }
    fn __repr__(&self) -> String {
        format!(
            "IdentifiedMortar(a={}, b={})",
            self.model.a(),
            self.model.b()
        )
    }
}

/// The Hunt-Crossley-type model F = (k + c v) pⁿ.
#[pyclass(module = "trowel._trowel", frozen)]
#[derive(Clone)]
pub struct HuntCrossleyMortar {
    model: HuntCrossley<f64>,
}

#[pymethods]
impl HuntCrossleyMortar {
    #[new]
    fn new(k: f64, c: f64, n: f64) -> PyResult<Self> {
        Ok(Self {
            model: HuntCrossley::new(k, c, n).map_err(input)?,
        })
    }
    fn force<'py>(
        &self,
        py: Python<'py>,
        p: Vector<'py>,
        v: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map_pairs(py, p, v, |p, v| self.model.force(p, v))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> (Bound<'py, PyAny>, (f64, f64, f64)) {
        let m = slf.get().model;
        (slf.get_type().into_any(), (m.k(), m.c(), m.n()))
    }
}

/// A least-squares fit of the identified model (Sec. 3.3): a, b (SI) and R².
#[pyfunction]
pub fn fit_mortar_arrays(p: Vector<'_>, v: Vector<'_>, f: Vector<'_>) -> PyResult<(f64, f64, f64)> {
    let (p, v, f) = (p.as_array(), v.as_array(), f.as_array());
    if p.len() != v.len() || p.len() != f.len() {
        return Err(bad(format!(
            "p, v and f must have the same length, got {}, {} and {}",
            p.len(),
            v.len(),
            f.len()
        )));
    }
    let template = Identified::<f64>::paper();
    let mut ls = StreamingLeastSquares::<f64, 2>::new();
    for i in 0..p.len() {
        if !ls.push_model(&template, p[i], v[i], f[i]) {
            return Err(bad(format!(
                "sample {i} is not finite (p={}, v={}, f={})",
                p[i], v[i], f[i]
            )));
        }
    }
    let (m, r2) = ls.solve_model(&template).map_err(input)?;
    Ok((m.a(), m.b(), r2))
}

/// Recursive least squares with forgetting for the identified model's (a, b).
#[pyclass(module = "trowel._trowel")]
#[derive(Clone)]
pub struct MortarRls {
    rls: RecursiveLeastSquares<f64, 2>,
}

/// The pickled state of an estimator: θ, P row by row, λ.
type RlsState = ([f64; 2], [[f64; 2]; 2], f64);

#[pymethods]
impl MortarRls {
    #[new]
    #[pyo3(signature = (a0, b0, variance_a, variance_b, forgetting=0.995))]
    fn new(a0: f64, b0: f64, variance_a: f64, variance_b: f64, forgetting: f64) -> PyResult<Self> {
        Ok(Self {
            rls: RecursiveLeastSquares::new([a0, b0], [variance_a, variance_b], forgetting)
                .map_err(input)?,
        })
    }
    fn update(&mut self, p: f64, v: f64, f: f64) -> PyResult<f64> {
        self.rls
            .update(Identified::<f64>::paper().regressor(p, v), f)
            .ok_or_else(|| bad("p, v and f must be finite"))
    }
    #[getter]
    fn a(&self) -> f64 {
        self.rls.theta()[0]
    }
    #[getter]
    fn b(&self) -> f64 {
        self.rls.theta()[1]
    }
    #[getter]
    fn covariance(&self) -> [[f64; 2]; 2] {
        self.rls.covariance()
    }
    #[staticmethod]
    fn _from_state(state: RlsState) -> PyResult<Self> {
        Ok(Self {
            rls: RecursiveLeastSquares::from_state(state.0, state.1, state.2).map_err(input)?,
        })
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (RlsState,))> {
        // The running state, so a copy continues exactly where this estimator is.
        let r = slf.borrow().rls;
        let state = (r.theta(), r.covariance(), r.forgetting());
        Ok((slf.get_type().getattr("_from_state")?, (state,)))
    }
}
