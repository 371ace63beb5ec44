//! Simulated identification data: a trajectory run with perfect tracking, torque and encoder
//! noise added, then low-pass filtered and differentiated as one does with a real robot.

use super::excitation::FourierTrajectory;
use crate::{friction, rnea, Data, Model, RobotError};
use nalgebra::DMatrix;
use trowel_rng::Draw;

/// Measured samples, one row per instant, one column per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// Joint positions, rad.
    pub q: DMatrix<f64>,
    /// Joint velocities, rad/s.
    pub v: DMatrix<f64>,
    /// Joint accelerations, rad/s².
    pub a: DMatrix<f64>,
    /// Joint torques, N·m.
    pub tau: DMatrix<f64>,
}

impl Samples {
    /// Samples from q, v, a and τ, one row per instant and one column per joint, which must all
    /// have q's shape.
    pub fn new(
        q: DMatrix<f64>,
        v: DMatrix<f64>,
        a: DMatrix<f64>,
        tau: DMatrix<f64>,
    ) -> Result<Samples, RobotError> {
        for (what, m) in [
            ("v (shaped as q)", &v),
            ("a (shaped as q)", &a),
            ("tau (shaped as q)", &tau),
        ] {
            if m.shape() != q.shape() {
                return Err(RobotError::Shape {
                    what,
                    got: m.shape(),
                    expected: q.shape(),
                });
            }
        }
        Ok(Samples { q, v, a, tau })
    }

    /// Samples of motion alone, for prediction, which never reads τ (left zero).
    pub fn motion(
        q: DMatrix<f64>,
        v: DMatrix<f64>,
        a: DMatrix<f64>,
    ) -> Result<Samples, RobotError> {
        let tau = DMatrix::zeros(q.nrows(), q.ncols());
        Samples::new(q, v, a, tau)
    }

    /// Number of instants.
    pub fn len(&self) -> usize {
        self.q.nrows()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.q.nrows() == 0
    }
}

/// Gaussian noise on the encoders and on the torque readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasurementNoise {
    /// Encoder noise σ, rad.
    pub q_sigma: f64,
    /// Torque noise σ per joint group: the first three joints, then the wrist, N·m.
    pub tau_sigma: [f64; 2],
    /// Low-pass cut-off applied to q and τ before differentiation, Hz; 0 for no filter (clean
    /// data). Filtering smooths the Coulomb step of τ at velocity reversals, which is where the
    /// fit's residual concentrates, as in the paper's Fig. 6.
    pub cutoff_hz: f64,
    /// Seed.
    pub seed: u64,
}

impl Default for MeasurementNoise {
    fn default() -> Self {
        Self {
            q_sigma: 1e-4,
            tau_sigma: [1.0, 0.2],
            cutoff_hz: 4.0,
            seed: 7,
        }
    }
}

/// Zero-phase second-order Butterworth low-pass (forward and backward pass, as filtfilt).
pub fn filtfilt_butterworth2(x: &[f64], cutoff_hz: f64, fs_hz: f64) -> Vec<f64> {
    let k = (std::f64::consts::PI * cutoff_hz / fs_hz).tan();
    let norm = 1.0 / (1.0 + std::f64::consts::SQRT_2 * k + k * k);
    let b0 = k * k * norm;
    let (b1, b2) = (2.0 * b0, b0);
    let a1 = 2.0 * (k * k - 1.0) * norm;
    let a2 = (1.0 - std::f64::consts::SQRT_2 * k + k * k) * norm;
    let pass = |input: &[f64]| -> Vec<f64> {
        let mut y = vec![0.0; input.len()];
        // Start at rest on the first value so the filter has no start-up transient.
        let (mut x1, mut x2, mut y1, mut y2) = (input[0], input[0], input[0], input[0]);
        for (i, &xi) in input.iter().enumerate() {
            let yi = b0 * xi + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            y[i] = yi;
            (x2, x1, y2, y1) = (x1, xi, y1, yi);
        }
        y
    };
    if x.is_empty() {
        return Vec::new();
    }
    let mut forward = pass(x);
    forward.reverse();
    let mut back = pass(&forward);
    back.reverse();
    back
}

/// Runs `traj` for `periods` periods at `fs_hz` under perfect tracking, takes torques from the
/// true model (RNEA + friction), adds `noise`, then filters q and τ and differentiates q by
/// central differences. The first and last 5 % are dropped (filter edges).
pub fn simulate_measurements(
    model: &Model,
    traj: &FourierTrajectory,
    fs_hz: f64,
    periods: f64,
    noise: &MeasurementNoise,
) -> Result<Samples, RobotError> {
    let n = model.nv();
    let count = (traj.period() * periods * fs_hz).round() as usize;
    if !(fs_hz > 0.0 && fs_hz.is_finite()) {
        return Err(RobotError::BadArgument {
            what: "fs_hz",
            value: fs_hz,
            why: "the sampling rate must be positive and finite",
        });
    }
    if count < 20 {
        return Err(RobotError::TooFewSamples {
            what: "simulate_measurements: samples (period x periods x rate)",
            got: count,
            needed: 20,
        });
    }
    let dt = 1.0 / fs_hz;
    let mut data = Data::new(model);
    let mut rng = trowel_rng::seeded(noise.seed);
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut q_meas = DMatrix::zeros(count, n);
    let mut tau_meas = DMatrix::zeros(count, n);
    for k in 0..count {
        traj.sample(k as f64 * dt, &mut q, &mut qd, &mut qdd);
        let mut tau = rnea(model, &mut data, &q, &qd, &qdd)?.clone();
        tau += friction(model, &mut data, &qd, 0.0)?;
        for i in 0..n {
            let sigma = if i < 3 {
                noise.tau_sigma[0]
            } else {
                noise.tau_sigma[1]
            };
            q_meas[(k, i)] = q[i] + noise.q_sigma * rng.gauss();
            tau_meas[(k, i)] = tau[i] + sigma * rng.gauss();
        }
    }
    let mut out_q = DMatrix::zeros(count, n);
    let mut out_tau = DMatrix::zeros(count, n);
    for i in 0..n {
        let (q_col, tau_col) = (q_meas.column(i), tau_meas.column(i));
        if noise.cutoff_hz > 0.0 {
            let fq = filtfilt_butterworth2(q_col.as_slice(), noise.cutoff_hz, fs_hz);
            let ft = filtfilt_butterworth2(tau_col.as_slice(), noise.cutoff_hz, fs_hz);
            out_q.set_column(i, &nalgebra::DVector::from_vec(fq));
            out_tau.set_column(i, &nalgebra::DVector::from_vec(ft));
        } else {
            out_q.set_column(i, &q_col);
            out_tau.set_column(i, &tau_col);
        }
    }
    let edge = (count / 20).max(2);
    let rows = count - 2 * edge;
    let mut s = Samples {
        q: DMatrix::zeros(rows, n),
        v: DMatrix::zeros(rows, n),
        a: DMatrix::zeros(rows, n),
        tau: DMatrix::zeros(rows, n),
    };
    for r in 0..rows {
        let k = r + edge;
        for i in 0..n {
            s.q[(r, i)] = out_q[(k, i)];
            s.v[(r, i)] = (out_q[(k + 1, i)] - out_q[(k - 1, i)]) / (2.0 * dt);
            s.a[(r, i)] = (out_q[(k + 1, i)] - 2.0 * out_q[(k, i)] + out_q[(k - 1, i)]) / (dt * dt);
            s.tau[(r, i)] = out_tau[(k, i)];
        }
    }
    Ok(s)
}
