//! The messages of the `trowel.*` channels as types, written as JSON. Each channel's JSON Schema
//! is generated from its type (`schemars`), so a schema cannot drift from the messages written
//! under it. The `foxglove.*` channels (`/tf`, `/scene`) use the Foxglove SDK's own message types
//! instead (`foxglove::messages`), encoded as protobuf by the SDK.

use crate::row::PressRow;
use schemars::JsonSchema;
use serde::Serialize;
use trowel_fpc::Stage;

/// A `trowel.*` message type and the channel it is written on.
pub trait Channel: Serialize + JsonSchema {
    /// The topic.
    const TOPIC: &'static str;
    /// The schema name.
    const SCHEMA: &'static str;
}

/// Forces of one tick (`/press/force`).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct PressForce {
    /// Brick index.
    pub brick: u64,
    /// The compensated load-cell force F_c, N (null while the reading is invalid).
    pub measured_n: Option<f64>,
    /// The true contact force, N.
    pub true_n: f64,
    /// The controller's peak-force estimate F_hat, N (null when not regulating).
    pub estimated_n: Option<f64>,
    /// The desired peak force F_d, N.
    pub desired_n: f64,
}

impl Channel for PressForce {
    const TOPIC: &'static str = "/press/force";
    const SCHEMA: &'static str = "trowel.PressForce";
}

/// Motion of one tick along the press axis (`/press/state`).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct PressState {
    /// Brick index.
    pub brick: u64,
    /// Position, mm (target 0).
    pub x_mm: f64,
    /// Velocity, mm/s.
    pub v_mm_s: f64,
    /// Reference position x̃, mm.
    pub x_ref_mm: f64,
    /// Reference velocity v_r, mm/s.
    pub v_ref_mm_s: f64,
    /// Commanded acceleration, mm/s².
    pub a_ref_mm_s2: f64,
    /// Stage after the tick.
    pub stage: Stage,
}

impl Channel for PressState {
    const TOPIC: &'static str = "/press/state";
    const SCHEMA: &'static str = "trowel.PressState";
}

/// Joint positions and velocities (`/joint_states`).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct JointStates {
    /// Brick index.
    pub brick: u64,
    /// Joint names, in model order.
    pub name: Vec<String>,
    /// Positions, rad or m.
    pub position: Vec<f64>,
    /// Velocities, rad/s or m/s.
    pub velocity: Vec<f64>,
}

impl Channel for JointStates {
    const TOPIC: &'static str = "/joint_states";
    const SCHEMA: &'static str = "trowel.JointStates";
}

/// What an event reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum EventKind {
    /// The press entered a stage (detail: its name).
    Stage,
    /// A fault stopped the press (detail: the fault).
    Fault,
    /// F_d was outside the reachable range by the controller's verdict (detail: the range).
    Unreachable,
}

/// A discrete event of a press (`/events`).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Event {
    /// Brick index.
    pub brick: u64,
    /// What happened.
    pub kind: EventKind,
    /// The details.
    pub detail: String,
}

impl Channel for Event {
    const TOPIC: &'static str = "/events";
    const SCHEMA: &'static str = "trowel.Event";
}

/// The result of one press (`/summary`): the same row as the campaign's Parquet table.
pub type Summary = PressRow;

impl Channel for PressRow {
    const TOPIC: &'static str = "/summary";
    const SCHEMA: &'static str = "trowel.PressRow";
}
