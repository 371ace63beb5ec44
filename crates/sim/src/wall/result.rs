//! What one brick of a wall gave: its design, where it ended up, its press and its travel. The
//! job produces these and the metrics read them, so neither needs the other's module.

use super::layout::BrickPlacement;
use crate::press::PressSummary;
use serde::Serialize;

/// What one brick gave.
#[derive(Debug, Clone, Serialize)]
pub struct BrickResult {
    /// Index in build order.
    pub index: usize,
    /// Design placement.
    pub design: BrickPlacement,
    /// Where it ended up, m.
    pub actual: [f64; 3],
    /// The press.
    pub press: PressSummary,
    /// Travel time of the planned moves before the press, s.
    pub travel_s: f64,
}
