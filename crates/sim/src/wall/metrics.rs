//! How well a wall was built (Tables 5-6): deviation of every brick corner from the design, and
//! the spread of the peak press force.

use super::layout::Layout;
use super::result::BrickResult;
use crate::strategy::Method;
use nalgebra::Vector3;
use serde::Serialize;

/// The built wall against its design.
#[derive(Debug, Clone, Serialize)]
pub struct WallSummary {
    /// Strategy.
    pub method: Method,
    /// Bricks laid.
    pub bricks: usize,
    /// Bricks whose press reported F_d outside its reach (by the strategy's own verdict after
    /// the press, `PressStrategy::verdict`); they are pressed as close as the limits allow and stay in the statistics,
    /// as every brick does in the paper's Table 6.
    pub unreach: usize,
    /// Largest deviation of a brick corner from the design, mm.
    pub shape_max_deviation_mm: f64,
    /// RMS deviation over all brick corners, mm.
    pub shape_rmse_mm: f64,
    /// Mean peak contact force, N.
    pub f_max_mean_n: f64,
    /// Standard deviation of the peak contact force, N.
    pub f_max_std_n: f64,
    /// The desired peak force every brick was pressed at, N.
    pub f_d_n: f64,
    /// Bias |mean F_max − F_d| / F_d, % (Table 3's metric).
    pub bias_pct: f64,
    /// Mean |F_max − F_d| / F_d, %.
    pub mae_pct: f64,
    /// Total planned travel time, s.
    pub travel_s: f64,
}

/// Corner deviations of the built wall against the design, and the force statistics.
pub fn summarize(method: Method, layout: &Layout, results: &[&BrickResult]) -> WallSummary {
    let mut devs = Vec::new();
    for r in results {
        let (c, s) = (r.design.yaw.cos(), r.design.yaw.sin());
        for corner in 0..8 {
            let l = Vector3::new(
                if corner & 1 == 0 { -0.5 } else { 0.5 } * layout.size.x,
                if corner & 2 == 0 { -0.5 } else { 0.5 } * layout.size.y,
                if corner & 4 == 0 { -0.5 } else { 0.5 } * layout.size.z,
            );
            let rot = Vector3::new(c * l.x - s * l.y, s * l.x + c * l.y, l.z);
            let design =
                Vector3::new(r.design.center[0], r.design.center[1], r.design.center[2]) + rot;
            let actual = Vector3::new(r.actual[0], r.actual[1], r.actual[2]) + rot;
            devs.push((actual - design).norm() * 1e3);
        }
    }
    let f: Vec<f64> = results.iter().map(|r| r.press.f_max_n).collect();
    let n = f.len() as f64;
    let mean = f.iter().sum::<f64>() / n;
    let std = if f.len() > 1 {
        (f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    let f_d = results.first().map_or(f64::NAN, |r| r.press.f_d_n);
    let mae = f.iter().map(|x| (x - f_d).abs()).sum::<f64>() / n / f_d * 100.0;
    WallSummary {
        method,
        bricks: results.len(),
        unreach: results
            .iter()
            .filter(|r| r.press.unreachable.is_some())
            .count(),
        shape_max_deviation_mm: devs.iter().cloned().fold(0.0, f64::max),
        shape_rmse_mm: (devs.iter().map(|d| d * d).sum::<f64>() / devs.len().max(1) as f64).sqrt(),
        f_max_mean_n: mean,
        f_max_std_n: std,
        f_d_n: f_d,
        bias_pct: (mean - f_d).abs() / f_d * 100.0,
        mae_pct: mae,
        travel_s: results.iter().map(|r| r.travel_s).sum(),
    }
}
