//! The paper's own figures (Zhou et al. 2025, Sec. 3.5, Tables 3, 4 and 6), as printed: what
//! reports set beside trowel's results and what fits are anchored to.

use crate::strategy::Method;
use serde::Serialize;

/// One entry of the paper's Table 3 (the real robot on real mortar, Sec. 3.5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperRow {
    /// Strategy.
    pub method: Method,
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Table 3's "relative error" of the peak force, %: the bias |mean − F_d| / F_d (a mean
    /// of |F_max − F_d| is ruled out by the table's own spreads; see the README).
    pub bias_pct: f64,
    /// Standard deviation of the actual peak force, N.
    pub f_max_std_n: f64,
}

const fn paper_row(method: Method, f_d_n: f64, bias: f64, std: f64) -> PaperRow {
    PaperRow {
        method,
        f_d_n,
        bias_pct: bias,
        f_max_std_n: std,
    }
}

/// The paper's Table 3, as printed.
pub const PAPER_TABLE3: [PaperRow; 8] = [
    paper_row(Method::Feedforward, 6.0, 16.83, 0.9016),
    paper_row(Method::Feedforward, 7.0, 21.24, 0.7965),
    paper_row(Method::Feedforward, 8.0, 18.72, 1.2362),
    paper_row(Method::Feedforward, 9.0, 13.53, 1.6739),
    paper_row(Method::Feedback, 6.0, 0.88, 0.0483),
    paper_row(Method::Feedback, 7.0, 0.62, 0.0588),
    paper_row(Method::Feedback, 8.0, 0.09, 0.0817),
    paper_row(Method::Feedback, 9.0, 0.63, 0.0958),
];

/// The paper's constant 1 mm/s baseline (Sec. 3.5): mean and standard deviation of the peak
/// force, N.
pub const PAPER_CONSTANT_BASELINE: (f64, f64) = (8.1333, 1.4946);

/// The paper's Table 3 entry for a method and force, if it has one.
pub fn paper_entry(method: Method, f_d_n: f64) -> Option<PaperRow> {
    PAPER_TABLE3
        .iter()
        .copied()
        .find(|r| r.method == method && r.f_d_n == f_d_n)
}

/// The paper's shear bond strength at the constant 1 mm/s press (Sec. 3.5): mean and standard
/// deviation, MPa, at the peak force of the same presses, 8.1333 ± 1.4946 N.
pub const PAPER_CONSTANT_TAU_S: (f64, f64) = (0.124, 1.66e-2);

/// Table 4: standard deviation of τ_s, MPa, at F_d = 6, 7, 8, 9 N, feedforward then feedback.
pub const PAPER_TABLE4: [(Method, f64, f64); 8] = [
    (Method::Feedforward, 6.0, 2.16e-2),
    (Method::Feedforward, 7.0, 1.25e-2),
    (Method::Feedforward, 8.0, 3.16e-2),
    (Method::Feedforward, 9.0, 1.08e-2),
    (Method::Feedback, 6.0, 4.80e-3),
    (Method::Feedback, 7.0, 6.84e-3),
    (Method::Feedback, 8.0, 7.02e-3),
    (Method::Feedback, 9.0, 4.72e-3),
];

/// Table 4's τ_s spread for a method and force, MPa, if it has one.
pub fn paper_tau_s_std(method: Method, f_d_n: f64) -> Option<f64> {
    PAPER_TABLE4
        .iter()
        .find(|r| r.0 == method && r.1 == f_d_n)
        .map(|r| r.2)
}

/// Presses assumed behind each of the paper's figures, which gives no count: the sampling
/// uncertainty that fits and comparisons are held to.
pub const PAPER_PRESSES_PER_CELL: usize = 10;
