//! The robot model and identification (trowel-robot): numpy arrays in and out.

use crate::errors::{bad, to_py};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trowel_robot::identification::{
    self as id, BaseParameters, ExcitationConfig, FourierTrajectory, Samples,
};
use trowel_robot::{Data, JacobianFrame, Model};

fn slice<'a>(x: &'a PyReadonlyArray1<'_, f64>, n: usize, what: &str) -> PyResult<&'a [f64]> {
    let s = x.as_slice().map_err(to_py)?;
    if s.len() != n {
        return Err(bad(format!(
            "`{what}` has length {}, expected {n}",
            s.len()
        )));
    }
    if s.iter().any(|v| !v.is_finite()) {
        return Err(bad(format!("`{what}` contains NaN or infinity")));
    }
    Ok(s)
}

fn matrix<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|r| m.row(r).iter().copied().collect())
        .collect();
    PyArray2::from_vec2(py, &rows).map_err(to_py)
}

fn samples(
    q: &PyReadonlyArray2<'_, f64>,
    v: &PyReadonlyArray2<'_, f64>,
    a: &PyReadonlyArray2<'_, f64>,
    tau: &PyReadonlyArray2<'_, f64>,
    n: usize,
) -> PyResult<Samples> {
    let to = |x: &PyReadonlyArray2<'_, f64>, what: &str| -> PyResult<nalgebra::DMatrix<f64>> {
        let a = x.as_array();
        if a.ncols() != n {
            return Err(bad(format!(
                "`{what}` must have {n} columns (one per joint), got {}",
                a.ncols()
            )));
        }
        if a.iter().any(|x| !x.is_finite()) {
            return Err(bad(format!("`{what}` contains NaN or infinity")));
        }
        Ok(nalgebra::DMatrix::from_fn(a.nrows(), n, |r, c| a[(r, c)]))
    };
    let s = Samples {
        q: to(q, "q")?,
        v: to(v, "v")?,
        a: to(a, "a")?,
        tau: to(tau, "tau")?,
    };
    let rows = s.q.nrows();
    if s.v.nrows() != rows || s.a.nrows() != rows || s.tau.nrows() != rows {
        return Err(bad("q, v, a and tau must have the same number of rows"));
    }
    Ok(s)
}

/// What `__reduce__` returns: a constructor and its arguments (URDF path or the shipped arm).
type Reduce<'py> = (Bound<'py, PyAny>, (Option<String>, bool));

/// A robot model with its workspace.
#[pyclass(module = "trowel._trowel")]
pub struct Robot {
    model: Model,
    data: Data,
    source: (Option<String>, bool),
}

#[pymethods]
impl Robot {
    /// Loads a URDF file.
    #[staticmethod]
    fn from_urdf(path: &str) -> PyResult<Self> {
        let model = Model::from_urdf_file(path).map_err(to_py)?;
        Ok(Self {
            data: Data::new(&model),
            model,
            source: (Some(path.to_string()), false),
        })
    }
    /// The shipped 6-DOF arm, with the paper's brick in its gripper when `with_brick`.
    #[staticmethod]
    #[pyo3(signature = (with_brick=true))]
    fn arm(with_brick: bool) -> PyResult<Self> {
        let model = if with_brick {
            trowel_robot::arm::model_with_brick().map_err(to_py)?.0
        } else {
            trowel_robot::arm::model().map_err(to_py)?
        };
        Ok(Self {
            data: Data::new(&model),
            model,
            source: (None, with_brick),
        })
    }
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joints.iter().map(|j| j.name.clone()).collect()
    }
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames.iter().map(|f| f.name.clone()).collect()
    }
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }
    fn rnea<'py>(
        &mut self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        v: PyReadonlyArray1<'py, f64>,
        a: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.model.nv();
        let t = trowel_robot::rnea(
            &self.model,
            &mut self.data,
            slice(&q, n, "q")?,
            slice(&v, n, "v")?,
            slice(&a, n, "a")?,
        )
        .map_err(to_py)?;
        Ok(t.as_slice().to_vec().into_pyarray(py))
    }
    fn crba<'py>(
        &mut self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.nv();
        let m = trowel_robot::crba(&self.model, &mut self.data, slice(&q, n, "q")?)
            .map_err(to_py)?
            .clone();
        matrix(py, &m)
    }
    fn aba<'py>(
        &mut self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        v: PyReadonlyArray1<'py, f64>,
        tau: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.model.nv();
        let a = trowel_robot::aba(
            &self.model,
            &mut self.data,
            slice(&q, n, "q")?,
            slice(&v, n, "v")?,
            slice(&tau, n, "tau")?,
        )
        .map_err(to_py)?;
        Ok(a.as_slice().to_vec().into_pyarray(py))
    }
    /// The 4×4 placement of frame `frame` at q.
    fn forward_kinematics<'py>(
        &mut self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.nv();
        let f = self.model.frame_id(frame).map_err(to_py)?;
        trowel_robot::forward_kinematics(&self.model, &mut self.data, slice(&q, n, "q")?)
            .map_err(to_py)?;
        let x = trowel_robot::frame_placement(&self.model, &self.data, f).map_err(to_py)?;
        let mut h = nalgebra::DMatrix::identity(4, 4);
        h.view_mut((0, 0), (3, 3)).copy_from(&x.rotation);
        h.view_mut((0, 3), (3, 1)).copy_from(&x.translation);
        matrix(py, &h)
    }
    /// The 6×nv Jacobian of `frame`, rows [linear; angular], in world axes or the frame's own.
    #[pyo3(signature = (q, frame, local=false))]
    fn frame_jacobian<'py>(
        &mut self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        frame: &str,
        local: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.nv();
        let f = self.model.frame_id(frame).map_err(to_py)?;
        let axes = if local {
            JacobianFrame::Local
        } else {
            JacobianFrame::World
        };
        let j =
            trowel_robot::frame_jacobian(&self.model, &mut self.data, slice(&q, n, "q")?, f, axes)
                .map_err(to_py)?;
        let m = nalgebra::DMatrix::from_fn(6, n, |r, c| j[(r, c)]);
        matrix(py, &m)
    }
    fn joint_torque_regressor<'py>(
        &mut self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        v: PyReadonlyArray1<'py, f64>,
        a: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.nv();
        let w = trowel_robot::joint_torque_regressor(
            &self.model,
            &mut self.data,
            slice(&q, n, "q")?,
            slice(&v, n, "v")?,
            slice(&a, n, "a")?,
        )
        .map_err(to_py)?
        .clone();
        matrix(py, &w)
    }
    /// The model's standard parameters in regressor order (10 per body, then f_c, f_v per joint).
    fn parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        trowel_robot::model_parameters(&self.model)
            .as_slice()
            .to_vec()
            .into_pyarray(py)
    }
    /// Base parameters from `states` seeded random states: dict with `independent`, `rank`,
    /// `condition`, and `k` (β = π[independent] + K π[dependent]).
    #[pyo3(signature = (states=40, seed=1))]
    fn base_parameters<'py>(
        &self,
        py: Python<'py>,
        states: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = py
            .detach(|| id::base_parameters(&self.model, states, seed))
            .map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("independent", b.independent.clone())?;
        d.set_item("dependent", b.dependent.clone())?;
        d.set_item("rank", b.rank)?;
        d.set_item("condition", b.condition)?;
        d.set_item("k", matrix(py, &b.k)?)?;
        Ok(d)
    }
    /// An optimised Fourier excitation (Eq. 26) sampled at `rate_hz` over one period: dict with
    /// `t`, `q`, `v`, `a` (rows per instant), `condition`, `a_coeffs`, `b_coeffs`.
    #[pyo3(signature = (harmonics=5, fundamental_hz=0.1, iterations=200, seed=1, rate_hz=100.0))]
    fn excitation_trajectory<'py>(
        &self,
        py: Python<'py>,
        harmonics: usize,
        fundamental_hz: f64,
        iterations: usize,
        seed: u64,
        rate_hz: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(rate_hz > 0.0 && fundamental_hz > 0.0) {
            return Err(bad("rate_hz and fundamental_hz must be positive"));
        }
        let cfg = ExcitationConfig {
            harmonics,
            omega_f: std::f64::consts::TAU * fundamental_hz,
            iterations,
            seed,
            ..ExcitationConfig::default()
        };
        let (traj, cond) = py
            .detach(
                || -> Result<(FourierTrajectory, f64), trowel_robot::RobotError> {
                    let base = id::base_parameters(&self.model, 40, seed)?;
                    id::optimize_excitation(&self.model, &base, &cfg)
                },
            )
            .map_err(to_py)?;
        let n = self.model.nv();
        let count = (traj.period() * rate_hz).round() as usize;
        let (mut q, mut v, mut a) = (
            nalgebra::DMatrix::zeros(count, n),
            nalgebra::DMatrix::zeros(count, n),
            nalgebra::DMatrix::zeros(count, n),
        );
        let (mut qs, mut vs, mut as_) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for k in 0..count {
            traj.sample(k as f64 / rate_hz, &mut qs, &mut vs, &mut as_);
            for i in 0..n {
                q[(k, i)] = qs[i];
                v[(k, i)] = vs[i];
                a[(k, i)] = as_[i];
            }
        }
        let d = PyDict::new(py);
        d.set_item(
            "t",
            (0..count)
                .map(|k| k as f64 / rate_hz)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        d.set_item("q", matrix(py, &q)?)?;
        d.set_item("v", matrix(py, &v)?)?;
        d.set_item("a", matrix(py, &a)?)?;
        d.set_item("condition", cond)?;
        d.set_item("a_coeffs", PyArray2::from_vec2(py, &traj.a).map_err(to_py)?)?;
        d.set_item("b_coeffs", PyArray2::from_vec2(py, &traj.b).map_err(to_py)?)?;
        Ok(d)
    }
    /// Identifies the dynamics from samples (rows per instant). "least_squares": base
    /// parameters β (`beta` on columns `independent`) and the fit's `rmse`.
    /// "physically_consistent" (builds with the `sdp` feature): full parameters `pi` with every
    /// body realisable, pulled toward `prior` (default: the model's own) with relative `weight`;
    /// also its base projection `beta` and `rmse`.
    #[pyo3(signature = (q, v, a, tau, method="least_squares", seed=1, prior=None, weight=1e-4))]
    #[allow(clippy::too_many_arguments)]
    fn identify<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
        v: PyReadonlyArray2<'py, f64>,
        a: PyReadonlyArray2<'py, f64>,
        tau: PyReadonlyArray2<'py, f64>,
        method: &str,
        seed: u64,
        prior: Option<PyReadonlyArray1<'py, f64>>,
        weight: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let s = samples(&q, &v, &a, &tau, self.model.nv())?;
        let base: BaseParameters = py
            .detach(|| id::base_parameters(&self.model, 40, seed))
            .map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("independent", base.independent.clone())?;
        match method {
            "least_squares" => {
                let fit: id::BaseFit = py
                    .detach(|| id::least_squares(&self.model, &base, &s))
                    .map_err(to_py)?;
                d.set_item("beta", fit.beta.as_slice().to_vec().into_pyarray(py))?;
                d.set_item("rmse", fit.rmse)?;
            }
            "physically_consistent" => {
                let prior = match prior {
                    Some(p) => nalgebra::DVector::from_column_slice(p.as_slice().map_err(to_py)?),
                    None => trowel_robot::model_parameters(&self.model),
                };
                self.consistent(py, &d, &base, &s, &prior, weight)?;
            }
            other => {
                return Err(bad(format!(
                    "unknown method `{other}` (least_squares, physically_consistent)"
                )))
            }
        }
        Ok(d)
    }
    /// Predicted torques W(q, v, a)[:, independent] β for samples (rows per instant).
    fn predict<'py>(
        &mut self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
        v: PyReadonlyArray2<'py, f64>,
        a: PyReadonlyArray2<'py, f64>,
        beta: PyReadonlyArray1<'py, f64>,
        independent: Vec<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.nv();
        let beta = beta.as_slice().map_err(to_py)?;
        if beta.len() != independent.len() {
            return Err(bad("beta and independent must have the same length"));
        }
        let (q, v, a) = (q.as_array(), v.as_array(), a.as_array());
        if q.ncols() != n
            || v.ncols() != n
            || a.ncols() != n
            || q.nrows() != v.nrows()
            || q.nrows() != a.nrows()
        {
            return Err(bad(format!(
                "q, v and a must be arrays of shape (samples, {n}) with the same rows"
            )));
        }
        let mut out = nalgebra::DMatrix::zeros(q.nrows(), n);
        for k in 0..q.nrows() {
            let row = |m: &numpy::ndarray::ArrayView2<f64>| m.row(k).to_vec();
            let w = trowel_robot::joint_torque_regressor(
                &self.model,
                &mut self.data,
                &row(&q),
                &row(&v),
                &row(&a),
            )
            .map_err(to_py)?;
            for i in 0..n {
                out[(k, i)] = independent
                    .iter()
                    .zip(beta)
                    .map(|(&j, b)| w[(i, j)] * b)
                    .sum();
            }
        }
        matrix(py, &out)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduce<'py>> {
        let s = slf.borrow().source.clone();
        Ok((slf.get_type().getattr("_rebuild")?, s))
    }
    #[staticmethod]
    fn _rebuild(path: Option<String>, with_brick: bool) -> PyResult<Self> {
        match path {
            Some(p) => Self::from_urdf(&p),
            None => Self::arm(with_brick),
        }
    }
}

impl Robot {
    #[cfg(feature = "sdp")]
    fn consistent(
        &self,
        py: Python<'_>,
        d: &Bound<'_, PyDict>,
        base: &BaseParameters,
        s: &Samples,
        prior: &nalgebra::DVector<f64>,
        weight: f64,
    ) -> PyResult<()> {
        let fit = py
            .detach(|| id::physically_consistent(&self.model, s, prior, weight))
            .map_err(to_py)?;
        d.set_item("pi", fit.pi.as_slice().to_vec().into_pyarray(py))?;
        d.set_item(
            "beta",
            base.project(&fit.pi).as_slice().to_vec().into_pyarray(py),
        )?;
        d.set_item("rmse", fit.rmse)?;
        Ok(())
    }

    #[cfg(not(feature = "sdp"))]
    fn consistent(
        &self,
        _py: Python<'_>,
        _d: &Bound<'_, PyDict>,
        _base: &BaseParameters,
        _s: &Samples,
        _prior: &nalgebra::DVector<f64>,
        _weight: f64,
    ) -> PyResult<()> {
        Err(bad("this wheel was built without the `sdp` feature that physically consistent identification needs: reinstall with MATURIN_PEP517_ARGS=\"--features sdp\" pip install ./bindings/python (needs libopenblas-dev)"))
    }
}
