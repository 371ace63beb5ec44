//! Physically consistent identification (Wensing, Kim and Slotine 2017): least squares on the
//! full standard parameters with every body's 4×4 pseudo-inertia kept positive semidefinite and
//! friction non-negative, solved as a semidefinite program with clarabel.

use super::fit::{rmse_per_joint, stack};
use super::measure::Samples;
use crate::{Model, RobotError, PARAMS_PER_BODY};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};

/// A physically consistent parameter estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct ConsistentFit {
    /// Full standard parameters π (regressor order): every body realisable.
    pub pi: DVector<f64>,
    /// Per-joint RMSE on the fitting samples, N·m.
    pub rmse: Vec<f64>,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// Dense → compressed sparse column, keeping the upper triangle only when `upper` (clarabel
/// takes the upper triangle of P).
fn csc(m: &DMatrix<f64>, upper: bool) -> CscMatrix<f64> {
    let (rows, cols) = m.shape();
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for c in 0..cols {
        for r in 0..rows {
            if upper && r > c {
                break;
            }
            let x = m[(r, c)];
            if x != 0.0 {
                rowval.push(r);
                nzval.push(x);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows, cols, colptr, rowval, nzval)
}

/// Cone rows per body: the 4·5/2 entries of its pseudo-inertia's upper triangle. Also 10, like
/// [`PARAMS_PER_BODY`], but counting constraint rows, not parameter columns.
const PSD_ROWS: usize = 10;

/// Rows mapping one body's 10 parameters to the scaled upper-triangle vectorisation of its
/// pseudo-inertia J = [[½ tr(I) 1 − I, h], [hᵀ, m]] (clarabel's PSD triangle order: columns
/// of the upper triangle, off-diagonals times √2).
fn pseudo_inertia_rows() -> [[f64; PARAMS_PER_BODY]; PSD_ROWS] {
    let r2 = std::f64::consts::SQRT_2;
    // params: m, hx, hy, hz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz
    let mut rows = [[0.0; PARAMS_PER_BODY]; PSD_ROWS];
    rows[0][4..10].copy_from_slice(&[-0.5, 0.0, 0.5, 0.0, 0.0, 0.5]); // J00 = ½(−Ixx + Iyy + Izz)
    rows[1][5] = -r2; // J01 = −Ixy
    rows[2][4..10].copy_from_slice(&[0.5, 0.0, -0.5, 0.0, 0.0, 0.5]); // J11
    rows[3][7] = -r2; // J02 = −Ixz
    rows[4][8] = -r2; // J12 = −Iyz
    rows[5][4..10].copy_from_slice(&[0.5, 0.0, 0.5, 0.0, 0.0, -0.5]); // J22
    rows[6][1] = r2; // J03 = hx
    rows[7][2] = r2; // J13 = hy
    rows[8][3] = r2; // J23 = hz
    rows[9][0] = 1.0; // J33 = m
    rows
}

/// Minimises ‖W π − τ‖²/N + λ ‖π − π_prior‖² subject to J_i(π_i) ⪰ 0 for every body and
/// f_c, f_v >= 0. The small pull toward a prior (e.g. CAD values) fixes the directions the data
/// cannot see; `weight` λ is relative to the mean diagonal of WᵀW/N.
pub fn physically_consistent(
    model: &Model,
    samples: &Samples,
    prior: &DVector<f64>,
    weight: f64,
) -> Result<ConsistentFit, RobotError> {
    let nb = model.nbodies();
    let p = model.n_params();
    if prior.len() != p {
        return Err(RobotError::Dimension {
            what: "prior",
            got: prior.len(),
            expected: p,
        });
    }
    if let Some(&x) = prior.iter().find(|x| !x.is_finite()) {
        return Err(RobotError::BadArgument {
            what: "prior",
            value: x,
            why: "every prior parameter must be finite",
        });
    }
    if !(weight >= 0.0 && weight.is_finite()) {
        return Err(RobotError::BadArgument {
            what: "weight",
            value: weight,
            why: "the prior weight must be finite and >= 0",
        });
    }
    let columns: Vec<usize> = (0..p).collect();
    let (w, tau) = stack(model, &columns, samples)?;
    let rows = w.nrows() as f64;
    let wtw = w.transpose() * &w / rows;
    let lambda = weight * wtw.trace() / p as f64;
    let p_mat = (&wtw + DMatrix::identity(p, p) * lambda) * 2.0;
    let q_vec = -(w.transpose() * &tau / rows + prior * lambda) * 2.0;

    // s = b − A x in the cones: a PSD triangle per body, then 2 n non-negative frictions.
    let nf = 2 * model.nv();
    let mut a = DMatrix::zeros(PSD_ROWS * nb + nf, p);
    let block = pseudo_inertia_rows();
    for i in 0..nb {
        for (r, row) in block.iter().enumerate() {
            for (c, x) in row.iter().enumerate() {
                a[(PSD_ROWS * i + r, PARAMS_PER_BODY * i + c)] = -x;
            }
        }
    }
    for k in 0..nf {
        a[(PSD_ROWS * nb + k, PARAMS_PER_BODY * nb + k)] = -1.0;
    }
    let b = vec![0.0; PSD_ROWS * nb + nf];
    let mut cones: Vec<SupportedConeT<f64>> = (0..nb)
        .map(|_| SupportedConeT::PSDTriangleConeT(4))
        .collect();
    cones.push(SupportedConeT::NonnegativeConeT(nf));
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .map_err(|e| RobotError::Solver {
            solver: "clarabel (settings)",
            status: format!("{e:?}"),
        })?;
    let mut solver = DefaultSolver::new(
        &csc(&p_mat, true),
        q_vec.as_slice(),
        &csc(&a, false),
        &b,
        &cones,
        settings,
    )
    .map_err(|e| RobotError::Solver {
        solver: "clarabel (setup)",
        status: format!("{e:?}"),
    })?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        other => {
            return Err(RobotError::Solver {
                solver: "clarabel (physically consistent SDP)",
                status: format!("{other:?}"),
            })
        }
    }
    let pi = DVector::from_column_slice(&solver.solution.x);
    let rmse = rmse_per_joint(model.nv(), &(&w * &pi), &tau);
    Ok(ConsistentFit {
        pi,
        rmse,
        iterations: solver.solution.iterations,
    })
}
