//! Building a wall (Sec. 3.6, Fig. 16-18, Tables 5-6): the layout, the work cell, the job that
//! lays every brick, each brick's result, and the metrics of the wall. Dependencies run one
//! way: layout <- result <- metrics <- job.

mod cell;
mod job;
mod layout;
mod metrics;
mod result;

pub use cell::WorkCell;
pub use job::{build_wall, BrickBuild, BrickMoves, WallBuild, WallSettings};
pub use layout::{BrickPlacement, CornerSpec, Layout, LayoutFile, CORNER_TOML};
pub use metrics::{summarize, WallSummary};
pub use result::BrickResult;
