//! Rendering: the tables a person reads, the JSON a program reads, the progress bar, and the
//! MCAP, live and PNG outputs. Every number printed comes from a report type of `trowel-sim`.

mod outputs;
mod progress;
mod tables;

pub use outputs::Outputs;
pub use progress::{progress, spinner};
pub use tables::*;
