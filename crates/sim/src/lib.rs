//! The bricklaying simulator (Zhou et al. 2025, Sec. 3.4-3.6) as a library: presses on an axis
//! plant or on the 6-DOF arm with the brick's own mortar and a load cell, campaigns that
//! reproduce and extend Table 3, the Fig. 9 sweeps, the corner wall of Sec. 3.6, Foxglove logs
//! (MCAP files, feature `mcap`; a live WebSocket view, feature `live`) and PNG plots (feature
//! `plot`). The `trowel` CLI (crate `trowel-cli`) and
//! the Python wheel are thin shells over it.
//!
//! A run starts from a [`Scenario`] in the paper's units, converted once by
//! [`Scenario::to_si`] into a validated [`SimConfig`] that everything else takes.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod anti_alias;
pub mod bond;
pub mod calibration;
pub mod campaign;
pub mod config;
pub mod envelope;
#[cfg(feature = "plot")]
pub mod envelope_plot;
mod error;
pub mod fault;
pub mod hold_test;
pub mod loading_test;
#[cfg(feature = "mcap")]
pub mod log;
pub mod paper;
pub mod plant;
pub mod plant_fit;
pub mod plausible;
#[cfg(feature = "plot")]
pub mod plot;
pub mod press;
pub mod reach;
pub mod reach_bound;
pub mod report;
pub mod row;
pub mod runner;
pub mod scenario;
#[cfg(feature = "schema")]
pub mod schema;
pub mod sensor;
pub mod setup;
pub mod stats;
pub mod strategy;
pub mod sweep;
#[cfg(feature = "parquet")]
pub mod table;
pub mod wall;

pub use calibration::Calibration;
pub use campaign::{fold_cells, CampaignPress, CampaignResult, CampaignSpec, CellStats, Cells};
pub use config::{BrickSpec, PlantKind, SimConfig};
pub use error::SimError;
pub use fault::PressFault;
pub use press::{run_press, run_press_at, PressRun, PressSummary, TraceRow};
pub use reach_bound::ReachBound;
pub use runner::{
    run_campaign, silent, stream_campaign, stream_campaign_bricks, stream_campaign_bricks_with,
    CampaignOutcome, RunOptions,
};
pub use scenario::Scenario;
pub use setup::CampaignSetup;
pub use strategy::{Method, Strategy};
pub use sweep::{run_mismatch_sweep, run_sweep, MismatchRow, MismatchSweep, Sweep, SweepKind};
