//! The robot model, its dynamics and identification (trowel-robot), numpy in and out. Joint
//! vectors are in the model's order, which is Pinocchio's (see `Robot.q_from` for named ones).

use crate::convert::{matrix, vector, Matrix, Vector};
use crate::errors::{bad, robot};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trowel_robot::identification::{self as id, ExcitationConfig, IdentifySettings, Samples};
use trowel_robot::ik::{self, IkSettings};
use trowel_robot::spatial::Se3;
use trowel_robot::{Data, JacobianFrame, Model};

fn dense<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(r, c)| m[(r, c)]).to_pyarray(py)
}

fn to_dmatrix(a: &Array2<f64>) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_fn(a.nrows(), a.ncols(), |r, c| a[(r, c)])
}

/// Samples (rows per instant) of q, v, a and τ (`None`: motion only, for prediction), each
/// with one column per joint.
fn samples(
    n: usize,
    q: &Matrix<'_>,
    v: &Matrix<'_>,
    a: &Matrix<'_>,
    tau: Option<&Matrix<'_>>,
) -> PyResult<Samples> {
    let m = |x: &Matrix<'_>, what: &str| matrix(x, n, what).map(|x| to_dmatrix(&x));
    let (q, v, a) = (m(q, "q")?, m(v, "v")?, m(a, "a")?);
    match tau {
        Some(t) => Samples::new(q, v, a, m(t, "tau")?),
        None => Samples::motion(q, v, a),
    }
    .map_err(robot)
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

impl Robot {
    fn with(model: Model, source: (Option<String>, bool)) -> Self {
        Self {
            data: Data::new(&model),
            model,
            source,
        }
    }
}

#[pymethods]
impl Robot {
    /// Loads a URDF file (fixed joints are merged into their parent body).
    #[staticmethod]
    fn from_urdf(path: std::path::PathBuf) -> PyResult<Self> {
        let model = Model::from_urdf_file(&path).map_err(robot)?;
        Ok(Self::with(model, (Some(path.display().to_string()), false)))
    }
    /// The shipped 6-DOF arm, with the paper's brick in its gripper when `with_brick`.
    #[staticmethod]
    #[pyo3(signature = (with_brick=true))]
    fn arm(with_brick: bool) -> PyResult<Self> {
        let model = if with_brick {
            trowel_robot::arm::model_with_brick().map_err(robot)?.0
        } else {
            trowel_robot::arm::model().map_err(robot)?
        };
        Ok(Self::with(model, (None, with_brick)))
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
    /// q in model order from a named joint state (names the model lacks are ignored).
    fn q_from<'py>(
        &self,
        py: Python<'py>,
        names: Vec<String>,
        values: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let values = vector(&values, names.len(), "values")?;
        Ok(self
            .model
            .q_from(&names, &values)
            .map_err(robot)?
            .into_pyarray(py))
    }
    /// Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + g(q) (Eq. 23), N·m.
    fn rnea<'py>(
        &mut self,
        py: Python<'py>,
        q: Vector<'py>,
        v: Vector<'py>,
        a: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.model.nv();
        let (q, v, a) = (
            vector(&q, n, "q")?,
            vector(&v, n, "v")?,
            vector(&a, n, "a")?,
        );
        let t = trowel_robot::rnea(&self.model, &mut self.data, &q, &v, &a).map_err(robot)?;
        Ok(t.as_slice().to_vec().into_pyarray(py))
    }
    /// The joint-space inertia matrix M(q), nv × nv.
    fn crba<'py>(
        &mut self,
        py: Python<'py>,
        q: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector(&q, self.model.nv(), "q")?;
        let m = trowel_robot::crba(&self.model, &mut self.data, &q).map_err(robot)?;
        Ok(dense(py, m))
    }
    /// Forward dynamics q̈ for torques `tau`, rad/s².
    fn aba<'py>(
        &mut self,
        py: Python<'py>,
        q: Vector<'py>,
        v: Vector<'py>,
        tau: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.model.nv();
        let (q, v, tau) = (
            vector(&q, n, "q")?,
            vector(&v, n, "v")?,
            vector(&tau, n, "tau")?,
        );
        let a = trowel_robot::aba(&self.model, &mut self.data, &q, &v, &tau).map_err(robot)?;
        Ok(a.as_slice().to_vec().into_pyarray(py))
    }
    /// The 4 × 4 placement of `frame` in the base at q.
    #[pyo3(signature = (q, frame="gripper_tip"))]
    fn forward_kinematics<'py>(
        &mut self,
        py: Python<'py>,
        q: Vector<'py>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector(&q, self.model.nv(), "q")?;
        let f = self.model.frame_id(frame).map_err(robot)?;
        trowel_robot::forward_kinematics(&self.model, &mut self.data, &q).map_err(robot)?;
        let x = trowel_robot::frame_placement(&self.model, &self.data, f).map_err(robot)?;
        let h = x.to_homogeneous();
        Ok(Array2::from_shape_fn((4, 4), |(r, c)| h[(r, c)]).to_pyarray(py))
    }
    /// Joint positions that put `frame` at the 4 × 4 pose `target`, by damped least squares
    /// from `q0` (default: the middle of the joint limits, or 0), within the joint limits.
    /// Raises `ConvergenceError` when the pose is out of reach.
    #[pyo3(signature = (target, frame="gripper_tip", q0=None, max_iterations=200, tolerance=1e-10))]
    fn inverse_kinematics<'py>(
        &mut self,
        py: Python<'py>,
        target: Matrix<'py>,
        frame: &str,
        q0: Option<Vector<'py>>,
        max_iterations: usize,
        tolerance: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.model.nv();
        let h = matrix(&target, 4, "target")?;
        if h.nrows() != 4 {
            return Err(bad(format!(
                "`target` must be a 4 x 4 pose, got {} rows",
                h.nrows()
            )));
        }
        let pose = Se3::from_homogeneous(&nalgebra::Matrix4::from_fn(|r, c| h[(r, c)]));
        let f = self.model.frame_id(frame).map_err(robot)?;
        let seed = q0.map(|x| vector(&x, n, "q0")).transpose()?;
        let settings = IkSettings {
            max_iterations,
            tolerance,
            ..IkSettings::default()
        };
        let q = ik::solve(
            &self.model,
            &mut self.data,
            f,
            &pose,
            seed.as_deref(),
            &settings,
        )
        .map_err(robot)?;
        Ok(q.into_pyarray(py))
    }
    /// The 6 × nv Jacobian of `frame`, rows [linear; angular], in base axes at the frame's
    /// origin (or in the frame's own axes with `local`).
    #[pyo3(signature = (q, frame="gripper_tip", local=false))]
    fn frame_jacobian<'py>(
        &mut self,
        py: Python<'py>,
        q: Vector<'py>,
        frame: &str,
        local: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.nv();
        let q = vector(&q, n, "q")?;
        let f = self.model.frame_id(frame).map_err(robot)?;
        let axes = if local {
            JacobianFrame::Local
        } else {
            JacobianFrame::World
        };
        let j = trowel_robot::frame_jacobian(&self.model, &mut self.data, &q, f, axes)
            .map_err(robot)?;
        Ok(Array2::from_shape_fn((6, n), |(r, c)| j[(r, c)]).to_pyarray(py))
    }
    /// W(q, q̇, q̈) with τ = W π (Eq. 25): 10 inertial parameters per body, then (f_c, f_v) per
    /// joint.
    fn joint_torque_regressor<'py>(
        &mut self,
        py: Python<'py>,
        q: Vector<'py>,
        v: Vector<'py>,
        a: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.nv();
        let (q, v, a) = (
            vector(&q, n, "q")?,
            vector(&v, n, "v")?,
            vector(&a, n, "a")?,
        );
        let w = trowel_robot::joint_torque_regressor(&self.model, &mut self.data, &q, &v, &a)
            .map_err(robot)?;
        Ok(dense(py, w))
    }
    /// The model's own parameter vector π in regressor order.
    fn parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        trowel_robot::model_parameters(&self.model)
            .as_slice()
            .to_vec()
            .into_pyarray(py)
    }
    /// Numerical base parameters by pivoted QR: ``independent``, ``dependent``, ``rank``,
    /// ``condition`` and ``k`` (β = π[independent] + K π[dependent]).
    #[pyo3(signature = (states=40, seed=1))]
    fn base_parameters<'py>(
        &self,
        py: Python<'py>,
        states: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = py
            .detach(|| id::base_parameters(&self.model, states, seed))
            .map_err(robot)?;
        let d = PyDict::new(py);
        d.set_item("independent", b.independent.clone())?;
        d.set_item("dependent", b.dependent.clone())?;
        d.set_item("rank", b.rank)?;
        d.set_item("condition", b.condition)?;
        d.set_item("k", dense(py, &b.k))?;
        Ok(d)
    }
    /// A Fourier excitation (Eq. 26) optimised for the base regressor's condition number within
    /// the joint limits, sampled over one period: ``t``, ``q``, ``v``, ``a``, ``condition``,
    /// ``a_coeffs``, ``b_coeffs``.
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
        let cfg = ExcitationConfig {
            harmonics,
            omega_f: std::f64::consts::TAU * fundamental_hz,
            iterations,
            seed,
            ..ExcitationConfig::default()
        };
        let ex = py
            .detach(|| id::plan_excitation(&self.model, &cfg, rate_hz))
            .map_err(robot)?;
        let (traj, s) = (&ex.trajectory, &ex.samples);
        let d = PyDict::new(py);
        d.set_item("t", s.t.clone().into_pyarray(py))?;
        d.set_item("q", dense(py, &s.q))?;
        d.set_item("v", dense(py, &s.v))?;
        d.set_item("a", dense(py, &s.a))?;
        d.set_item("condition", ex.condition)?;
        d.set_item(
            "a_coeffs",
            PyArray2::from_vec2(py, &traj.a).map_err(|e| bad(e.to_string()))?,
        )?;
        d.set_item(
            "b_coeffs",
            PyArray2::from_vec2(py, &traj.b).map_err(|e| bad(e.to_string()))?,
        )?;
        Ok(d)
    }
    /// Identifies the dynamics from samples (rows per instant): ``least_squares`` gives ``beta``
    /// on the base parameters ``independent`` and the per-joint ``rmse`` (N·m);
    /// ``physically_consistent`` (wheel built with the ``sdp`` feature) also gives the full
    /// parameters ``pi`` with every body realisable, pulled toward ``prior`` with ``weight``.
    #[pyo3(signature = (q, v, a, tau, method="least_squares", seed=1, prior=None, weight=1e-4))]
    #[allow(clippy::too_many_arguments)]
    fn identify<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
        v: Matrix<'py>,
        a: Matrix<'py>,
        tau: Matrix<'py>,
        method: &str,
        seed: u64,
        prior: Option<Vector<'py>>,
        weight: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let s = samples(self.model.nv(), &q, &v, &a, Some(&tau))?;
        let settings = IdentifySettings {
            method: method.parse().map_err(robot)?,
            seed,
            // Unchecked here: only a physically consistent fit reads it, and checks it.
            prior: prior.map(|x| {
                let x = x.as_array();
                nalgebra::DVector::from_iterator(x.len(), x.iter().copied())
            }),
            weight,
            ..IdentifySettings::default()
        };
        let fit = py
            .detach(|| id::identify(&self.model, &s, &settings))
            .map_err(robot)?;
        let d = PyDict::new(py);
        d.set_item("independent", fit.base.independent.clone())?;
        if let Some(pi) = &fit.pi {
            d.set_item("pi", pi.as_slice().to_vec().into_pyarray(py))?;
        }
        d.set_item("beta", fit.beta.as_slice().to_vec().into_pyarray(py))?;
        d.set_item("rmse", fit.rmse)?;
        Ok(d)
    }
    /// Torques predicted by an `identify` result at samples (rows per instant), N·m.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
        v: Matrix<'py>,
        a: Matrix<'py>,
        fit: &Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.model.nv();
        let s = samples(n, &q, &v, &a, None)?;
        let get = |k: &str| {
            fit.get_item(k)?
                .ok_or_else(|| bad(format!("`fit` has no `{k}`: pass what identify returned")))
        };
        let independent: Vec<usize> = get("independent")?.extract()?;
        let beta: Vec<f64> = get("beta")?.extract()?;
        let pred = id::predict(
            &self.model,
            &independent,
            &nalgebra::DVector::from_vec(beta),
            &s,
        )
        .map_err(robot)?;
        let rows = s.len();
        Ok(Array2::from_shape_fn((rows, n), |(r, c)| pred[r * n + c]).to_pyarray(py))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduce<'py>> {
        let s = slf.borrow().source.clone();
        Ok((slf.get_type().getattr("_rebuild")?, s))
    }
    #[staticmethod]
    fn _rebuild(path: Option<String>, with_brick: bool) -> PyResult<Self> {
        match path {
            Some(p) => Self::from_urdf(p.into()),
            None => Self::arm(with_brick),
        }
    }
    fn __repr__(&self) -> String {
        format!(
            "Robot(nv={}, mass={:.3} kg)",
            self.model.nv(),
            self.model.total_mass()
        )
    }
}

/// `IdentifySettings::default()` as the keywords of `Robot.identify`: the signature repeats
/// them as literals (stubtest reads literals), and a test holds the two equal.
pub fn identify_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = IdentifySettings::default();
    let out = PyDict::new(py);
    out.set_item("method", d.method.name())?;
    out.set_item("seed", d.seed)?;
    out.set_item("prior", d.prior.map(|p| p.as_slice().to_vec()))?;
    out.set_item("weight", d.weight)?;
    Ok(out)
}
