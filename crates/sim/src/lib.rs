//! The bricklaying simulator (Zhou et al. 2025, Sec. 3.4-3.5): presses on an axis plant or on
//! the 6-DOF arm with mortar contact and a load cell, campaigns that reproduce Table 3 and
//! Fig. 9 and 13, MCAP logs and PNG plots. The `trowel` binary is its CLI.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod campaign;
mod error;
pub mod log;
pub mod plant;
pub mod plot;
pub mod press;
pub mod scenario;
pub mod sensor;
pub mod wall;

pub use error::SimError;
