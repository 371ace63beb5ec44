//! Building a wall (Sec. 3.6, Fig. 16-18, Tables 5-6): the layout, the work cell, the job that
//! lays every brick, and the metrics of the result.

mod cell;
mod job;
mod layout;
mod metrics;

pub use cell::WorkCell;
pub use job::{build_wall, BrickBuild, BrickMoves, BrickResult, WallBuild, WallSettings};
pub use layout::{BrickPlacement, CornerSpec, Layout, LayoutFile, CORNER_TOML};
pub use metrics::{summarize, WallSummary};
