//! What a campaign cell could be at best, given each brick's oracle reach [low, high]: its
//! statistics with every brick at the force nearest F_d in its reach, and floors under the
//! bias and the spread of *any* choice of one force per brick within the reaches. A diagnostic
//! from the oracle (`--oracle-reach`), which no controller sees; it filters nothing.

use crate::reach::BrickReach;
use crate::stats::Welford;
use serde::{Deserialize, Serialize};

/// A cell's bound from its bricks' oracle reaches ([`ReachBoundFold`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ReachBound {
    /// Mean of the nearest reachable forces ([`BrickReach::nearest`]), N.
    pub f_max_mean_n: f64,
    /// Their standard deviation, N: 0 when every brick is in reach.
    pub f_max_std_n: f64,
    /// Their |mean − F_d| / F_d, %.
    pub bias_pct: f64,
    /// Their mean |nearest − F_d| / F_d, %: the least mean absolute error of any choice within
    /// the reaches.
    pub mae_pct: f64,
    /// The least bias of any choice within the reaches, %: the distance from F_d to
    /// [mean low, mean high], over F_d.
    pub bias_floor_pct: f64,
    /// A floor under the spread of any choice within the reaches, N: the least sample deviation
    /// of clamp(t, low, high) over a grid of targets t, less the grid's largest error. None when
    /// a reach lies outside the grid or the cell has fewer than two bricks.
    pub std_floor_n: Option<f64>,
    /// The largest |F_max − nearest| over the cell's presses, N: how far the method landed from
    /// its own bound on its worst brick.
    pub gap_max_n: f64,
}

/// Targets of the spread floor's grid, over [0, GRID_SPAN F_d].
const GRID_POINTS: usize = 4097;
/// The grid's span in units of F_d.
const GRID_SPAN: f64 = 4.0;

/// The running sums of a [`ReachBound`], folded brick by brick in constant memory (the spread
/// floor keeps Σ and Σ² of the clamps at each of its grid's targets).
#[derive(Debug, Clone)]
pub struct ReachBoundFold {
    f_d: f64,
    n: usize,
    nearest: Welford,
    nearest_sum: f64,
    abs_error_sum: f64,
    low_sum: f64,
    high_sum: f64,
    gap_max: f64,
    in_grid: bool,
    /// Σ clamp and Σ clamp² at each target, allocated at the first brick.
    grid: Vec<[f64; 2]>,
}

impl ReachBoundFold {
    /// An empty fold for a cell at `f_d` (N).
    pub fn new(f_d: f64) -> Self {
        Self {
            f_d,
            n: 0,
            nearest: Welford::default(),
            nearest_sum: 0.0,
            abs_error_sum: 0.0,
            low_sum: 0.0,
            high_sum: 0.0,
            gap_max: 0.0,
            in_grid: true,
            grid: Vec::new(),
        }
    }

    /// The grid's spacing, N.
    fn step(&self) -> f64 {
        GRID_SPAN * self.f_d / (GRID_POINTS - 1) as f64
    }

    /// Folds in one brick's reach and the peak force its press reached, N.
    pub fn push(&mut self, reach: BrickReach, f_max: f64) {
        let nearest = reach.nearest(self.f_d);
        self.n += 1;
        self.nearest.push(nearest);
        self.nearest_sum += nearest;
        self.abs_error_sum += (nearest - self.f_d).abs();
        self.low_sum += reach.low;
        self.high_sum += reach.high;
        self.gap_max = self.gap_max.max((f_max - nearest).abs());
        let top = GRID_SPAN * self.f_d;
        self.in_grid &= reach.low >= 0.0 && reach.high <= top;
        if self.grid.is_empty() {
            self.grid = vec![[0.0; 2]; GRID_POINTS];
        }
        let step = self.step();
        for (k, s) in self.grid.iter_mut().enumerate() {
            let c = (k as f64 * step).max(reach.low).min(reach.high);
            s[0] += c;
            s[1] += c * c;
        }
    }

    /// The bound of the bricks folded so far, or None before the first.
    pub fn bound(&self) -> Option<ReachBound> {
        if self.n == 0 {
            return None;
        }
        let n = self.n as f64;
        let mean = self.nearest_sum / n;
        let (low, high) = (self.low_sum / n, self.high_sum / n);
        let shortfall = (low - self.f_d).max(self.f_d - high).max(0.0);
        Some(ReachBound {
            f_max_mean_n: mean,
            f_max_std_n: self.nearest.std(),
            bias_pct: (mean - self.f_d).abs() / self.f_d * 100.0,
            mae_pct: self.abs_error_sum / n / self.f_d * 100.0,
            bias_floor_pct: shortfall / self.f_d * 100.0,
            std_floor_n: self.std_floor(),
            gap_max_n: self.gap_max,
        })
    }

    /// The least variance of one force per brick within the reaches is that of
    /// clamp(t, low, high) for some target t (the problem's optimality conditions), and t lies
    /// in [min low, max high], inside the grid when `in_grid`. Every clamp is 1-Lipschitz in t,
    /// so the sample deviation moves by at most √(n / (n − 1)) per newton of t; the nearest grid
    /// target is half a step away.
    fn std_floor(&self) -> Option<f64> {
        if self.n < 2 || !self.in_grid {
            return None;
        }
        let n = self.n as f64;
        let least_var = self
            .grid
            .iter()
            .map(|[s, s2]| ((s2 - s * s / n) / (n - 1.0)).max(0.0))
            .fold(f64::INFINITY, f64::min);
        let error = 0.5 * self.step() * (n / (n - 1.0)).sqrt();
        Some((least_var.sqrt() - error).max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reach(low: f64, high: f64) -> BrickReach {
        BrickReach { low, high }
    }

    #[test]
    fn the_nearest_force_is_f_d_clamped_to_the_reach() {
        let r = reach(5.0, 8.0);
        assert_eq!(
            (r.nearest(4.0), r.nearest(6.5), r.nearest(9.0)),
            (5.0, 6.5, 8.0)
        );
    }

    #[test]
    fn the_floors_are_the_closed_forms_of_two_disjoint_reaches() {
        // Reaches [1, 2] and [3, 4] at F_d = 2.5: the least spread picks 2 and 3, whose sample
        // deviation is 1/√2; the means of the ends are 2 and 3, which hold 2.5, so any bias can
        // be 0; the nearest forces are 2 and 3.
        let mut fold = ReachBoundFold::new(2.5);
        fold.push(reach(1.0, 2.0), 2.1);
        fold.push(reach(3.0, 4.0), 3.5);
        let b = fold.bound().unwrap();
        assert_eq!(
            (b.f_max_mean_n, b.bias_pct, b.bias_floor_pct),
            (2.5, 0.0, 0.0)
        );
        assert!((b.f_max_std_n - 0.5f64.sqrt()).abs() < 1e-12);
        assert!((b.mae_pct - 20.0).abs() < 1e-12);
        assert!((b.gap_max_n - 0.5).abs() < 1e-12);
        let floor = b.std_floor_n.unwrap();
        let step = GRID_SPAN * 2.5 / (GRID_POINTS - 1) as f64;
        assert!(
            floor <= 0.5f64.sqrt() && floor >= 0.5f64.sqrt() - step,
            "{floor}"
        );
        // At F_d = 5 both reaches end below it: the least bias is (5 − 3) / 5.
        let mut fold = ReachBoundFold::new(5.0);
        fold.push(reach(1.0, 2.0), 2.0);
        fold.push(reach(3.0, 4.0), 4.0);
        assert!((fold.bound().unwrap().bias_floor_pct - 40.0).abs() < 1e-12);
    }

    #[test]
    fn the_spread_floor_is_zero_where_the_reaches_overlap_and_none_off_the_grid() {
        let mut fold = ReachBoundFold::new(6.0);
        for (low, high) in [(5.0, 9.0), (6.5, 12.0), (4.0, 7.0)] {
            fold.push(reach(low, high), 6.0);
        }
        assert_eq!(fold.bound().unwrap().std_floor_n, Some(0.0));
        fold.push(reach(7.0, 30.0), 7.0);
        assert_eq!(fold.bound().unwrap().std_floor_n, None);
        assert_eq!(ReachBoundFold::new(6.0).bound(), None);
    }
}
