//! Fourier excitation trajectories (Eq. 26) optimised for the condition number of the stacked
//! base regressor, within joint position, velocity and acceleration limits.

use super::base::{base_parameters, BaseParameters, BASE_STATES};
use crate::{joint_torque_regressor, Data, Model, RobotError};
use nalgebra::DMatrix;
use trowel_rng::Draw;

/// q_i(t) = q_i0 + Σ_l a_il/(ω_f l) sin(ω_f l t) − b_il/(ω_f l) cos(ω_f l t) (Eq. 26).
#[derive(Debug, Clone, PartialEq)]
pub struct FourierTrajectory {
    /// Fundamental frequency ω_f, rad/s (paper: 2π · 0.1).
    pub omega_f: f64,
    /// Offsets q_i0, rad.
    pub q0: Vec<f64>,
    /// Sine amplitudes a_il (nv rows of K), rad/s.
    pub a: Vec<Vec<f64>>,
    /// Cosine amplitudes b_il (nv rows of K), rad/s.
    pub b: Vec<Vec<f64>>,
}

impl FourierTrajectory {
    /// Number of harmonics K.
    pub fn harmonics(&self) -> usize {
        self.a.first().map_or(0, Vec::len)
    }

    /// The period 2π/ω_f, s.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega_f
    }

    /// Position, velocity and acceleration at time `t` into the three slices (length nv).
    pub fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        for i in 0..self.q0.len() {
            let (mut p, mut v, mut acc) = (self.q0[i], 0.0, 0.0);
            for l in 0..self.harmonics() {
                let w = self.omega_f * (l + 1) as f64;
                let (s, c) = (w * t).sin_cos();
                let (a, b) = (self.a[i][l], self.b[i][l]);
                p += a / w * s - b / w * c;
                v += a * c + b * s;
                acc += -a * w * s + b * w * c;
            }
            q[i] = p;
            qd[i] = v;
            qdd[i] = acc;
        }
    }

    /// One period sampled at `rate_hz` from t = 0: round(period · rate) instants k / rate, so the
    /// sampled trajectory can be repeated end to end without a doubled instant.
    pub fn sample_period(&self, rate_hz: f64) -> Result<TrajectorySamples, RobotError> {
        check_rate(rate_hz)?;
        let n = self.q0.len();
        let count = (self.period() * rate_hz).round() as usize;
        let mut out = TrajectorySamples {
            t: (0..count).map(|k| k as f64 / rate_hz).collect(),
            q: DMatrix::zeros(count, n),
            v: DMatrix::zeros(count, n),
            a: DMatrix::zeros(count, n),
        };
        let (mut q, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (k, &t) in out.t.iter().enumerate() {
            self.sample(t, &mut q, &mut v, &mut a);
            for i in 0..n {
                out.q[(k, i)] = q[i];
                out.v[(k, i)] = v[i];
                out.a[(k, i)] = a[i];
            }
        }
        Ok(out)
    }

    /// Bounds on max |q − q0|, |q̇|, |q̈| of joint `i` over all time (sums of harmonic magnitudes).
    fn bounds(&self, i: usize) -> (f64, f64, f64) {
        let (mut bq, mut bv, mut ba) = (0.0, 0.0, 0.0);
        for l in 0..self.harmonics() {
            let w = self.omega_f * (l + 1) as f64;
            let m = self.a[i][l].hypot(self.b[i][l]);
            bq += m / w;
            bv += m;
            ba += m * w;
        }
        (bq, bv, ba)
    }
}

/// A trajectory at sampled instants: one row per instant, one column per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySamples {
    /// The instants, s.
    pub t: Vec<f64>,
    /// Joint positions, rad.
    pub q: DMatrix<f64>,
    /// Joint velocities, rad/s.
    pub v: DMatrix<f64>,
    /// Joint accelerations, rad/s².
    pub a: DMatrix<f64>,
}

fn check_rate(rate_hz: f64) -> Result<(), RobotError> {
    if !(rate_hz > 0.0 && rate_hz.is_finite()) {
        return Err(RobotError::BadArgument {
            what: "rate_hz",
            value: rate_hz,
            why: "the sampling rate must be positive and finite",
        });
    }
    Ok(())
}

/// Settings of [`optimize_excitation`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationConfig {
    /// Harmonics K (paper: 5).
    pub harmonics: usize,
    /// Fundamental frequency ω_f, rad/s (paper: 2π · 0.1).
    pub omega_f: f64,
    /// Regressor samples per period used in the condition number.
    pub samples: usize,
    /// Optimiser iterations.
    pub iterations: usize,
    /// Seed of the optimiser.
    pub seed: u64,
    /// Joint acceleration limit, rad/s² (URDF has none).
    pub acceleration_limit: f64,
    /// Fraction of each limit the trajectory may use.
    pub margin: f64,
}

impl Default for ExcitationConfig {
    fn default() -> Self {
        Self {
            harmonics: 5,
            omega_f: std::f64::consts::TAU * 0.1,
            samples: 60,
            iterations: 300,
            seed: 1,
            acceleration_limit: 6.0,
            margin: 0.9,
        }
    }
}

/// Scales each joint's harmonics so the trajectory stays within `margin` of its position,
/// velocity and acceleration limits for all time (the bounds are sums of magnitudes, so this is
/// a guarantee, not a check at samples); offsets sit at the centre of the range.
fn make_feasible(model: &Model, cfg: &ExcitationConfig, traj: &mut FourierTrajectory) {
    for (i, joint) in model.joints.iter().enumerate() {
        let lim = &joint.limits;
        let (lo, hi) = (
            lim.lower.max(-std::f64::consts::PI),
            lim.upper.min(std::f64::consts::PI),
        );
        traj.q0[i] = 0.5 * (lo + hi);
        let (bq, bv, ba) = traj.bounds(i);
        let mut s: f64 = 1.0;
        if bq > 0.0 {
            s = s.min(cfg.margin * 0.5 * (hi - lo) / bq);
        }
        if bv > 0.0 && lim.velocity.is_finite() {
            s = s.min(cfg.margin * lim.velocity / bv);
        }
        if ba > 0.0 {
            s = s.min(cfg.margin * cfg.acceleration_limit / ba);
        }
        for l in 0..traj.harmonics() {
            traj.a[i][l] *= s;
            traj.b[i][l] *= s;
        }
    }
}

/// Condition number of the base regressor stacked over `samples` instants of one period.
fn condition(
    model: &Model,
    data: &mut Data,
    base: &BaseParameters,
    traj: &FourierTrajectory,
    samples: usize,
) -> Result<f64, RobotError> {
    let n = model.nv();
    let mut wb = DMatrix::zeros(samples * n, base.rank);
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for s in 0..samples {
        traj.sample(
            traj.period() * s as f64 / samples as f64,
            &mut q,
            &mut qd,
            &mut qdd,
        );
        let w = joint_torque_regressor(model, data, &q, &qd, &qdd)?;
        for (c, &j) in base.independent.iter().enumerate() {
            for r in 0..n {
                wb[(s * n + r, c)] = w[(r, j)];
            }
        }
    }
    let sv = wb.singular_values();
    let min = sv.min();
    Ok(if min > 0.0 {
        sv.max() / min
    } else {
        f64::INFINITY
    })
}

/// Optimises Fourier coefficients for the condition number of the stacked base regressor with
/// a seeded (1+1) evolution strategy (derivative-free, 1/5 success rule), keeping every
/// candidate within the limits. Returns the trajectory and its condition number.
pub fn optimize_excitation(
    model: &Model,
    base: &BaseParameters,
    cfg: &ExcitationConfig,
) -> Result<(FourierTrajectory, f64), RobotError> {
    if cfg.harmonics == 0 {
        return Err(RobotError::BadArgument {
            what: "harmonics",
            value: 0.0,
            why: "an excitation needs at least one harmonic",
        });
    }
    if !(cfg.omega_f > 0.0 && cfg.omega_f.is_finite()) {
        return Err(RobotError::BadArgument {
            what: "omega_f",
            value: cfg.omega_f,
            why: "the fundamental frequency must be positive and finite",
        });
    }
    if cfg.samples * model.nv() < base.rank {
        return Err(RobotError::TooFewSamples {
            what: "excitation: samples x joints",
            got: cfg.samples * model.nv(),
            needed: base.rank,
        });
    }
    let n = model.nv();
    let mut rng = trowel_rng::seeded(cfg.seed);
    let mut data = Data::new(model);
    let random = |rng: &mut trowel_rng::Rng| -> Vec<Vec<f64>> {
        (0..n)
            .map(|_| (0..cfg.harmonics).map(|_| rng.range(-1.0, 1.0)).collect())
            .collect()
    };
    let mut best = FourierTrajectory {
        omega_f: cfg.omega_f,
        q0: vec![0.0; n],
        a: random(&mut rng),
        b: random(&mut rng),
    };
    make_feasible(model, cfg, &mut best);
    let mut best_cond = condition(model, &mut data, base, &best, cfg.samples)?;
    let mut sigma = 0.3;
    for _ in 0..cfg.iterations {
        let mut cand = best.clone();
        for i in 0..n {
            for l in 0..cfg.harmonics {
                cand.a[i][l] += sigma * rng.gauss();
                cand.b[i][l] += sigma * rng.gauss();
            }
        }
        make_feasible(model, cfg, &mut cand);
        let c = condition(model, &mut data, base, &cand, cfg.samples)?;
        if c < best_cond {
            best = cand;
            best_cond = c;
            sigma *= 1.5;
        } else {
            sigma *= 0.9;
        }
        sigma = sigma.clamp(1e-3, 2.0);
    }
    Ok((best, best_cond))
}

/// An optimised excitation ready to run: what [`plan_excitation`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// The optimised trajectory.
    pub trajectory: FourierTrajectory,
    /// Condition number of its stacked base regressor.
    pub condition: f64,
    /// One period of it sampled at the requested rate.
    pub samples: TrajectorySamples,
}

/// An excitation for `model` without base parameters at hand: finds them from [`BASE_STATES`]
/// random states seeded by `cfg.seed`, optimises for them ([`optimize_excitation`]), and samples
/// one period at `rate_hz` ([`FourierTrajectory::sample_period`]). The rate is checked before the
/// optimisation, which is the slow part.
pub fn plan_excitation(
    model: &Model,
    cfg: &ExcitationConfig,
    rate_hz: f64,
) -> Result<Excitation, RobotError> {
    check_rate(rate_hz)?;
    let base = base_parameters(model, BASE_STATES, cfg.seed)?;
    let (trajectory, condition) = optimize_excitation(model, &base, cfg)?;
    let samples = trajectory.sample_period(rate_hz)?;
    Ok(Excitation {
        trajectory,
        condition,
        samples,
    })
}
