//! The messages of every MCAP channel as types. Each channel's JSON Schema is generated from its
//! type (`schemars`), so a schema cannot drift from the messages written under it.

use crate::press::PressSummary;
use schemars::JsonSchema;
use serde::Serialize;
use trowel_fpc::Stage;

/// A message type and the channel it is written on.
pub trait Channel: Serialize + JsonSchema {
    /// The topic.
    const TOPIC: &'static str;
    /// The schema name (Foxglove recognises the `foxglove.*` ones).
    const SCHEMA: &'static str;
}

/// A point in time on the log's timeline (foxglove.Time).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Time {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds within the second.
    pub nsec: u32,
}

impl Time {
    /// `t` seconds (clamped at 0).
    pub fn from_secs(t: f64) -> Self {
        let ns = (t.max(0.0) * 1e9).round() as u64;
        Self {
            sec: (ns / 1_000_000_000) as u32,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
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

/// A 3-vector (foxglove.Vector3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// A unit quaternion (foxglove.Quaternion).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// One parent-to-child transform (foxglove.FrameTransform).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct FrameTransform {
    /// When it holds.
    pub timestamp: Time,
    /// Parent frame.
    pub parent_frame_id: String,
    /// Child frame.
    pub child_frame_id: String,
    /// Child origin in the parent, m.
    pub translation: Vector3,
    /// Child orientation in the parent.
    pub rotation: Quaternion,
}

/// The arm's link transforms (`/tf`, foxglove.FrameTransforms).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct FrameTransforms {
    /// One per joint.
    pub transforms: Vec<FrameTransform>,
}

impl Channel for FrameTransforms {
    const TOPIC: &'static str = "/tf";
    const SCHEMA: &'static str = "foxglove.FrameTransforms";
}

/// A pose (foxglove.Pose).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Pose {
    /// Position, m.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

/// An RGBA colour in [0, 1] (foxglove.Color).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Opacity.
    pub a: f64,
}

/// A box (foxglove.CubePrimitive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct CubePrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Edge lengths, m.
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// A key-value annotation of an entity (foxglove.KeyValuePair).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct KeyValuePair {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// An entity of the scene (foxglove.SceneEntity), here made of boxes.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SceneEntity {
    /// When it is shown.
    pub timestamp: Time,
    /// The frame its poses are in.
    pub frame_id: String,
    /// Identifier: an entity with the same id replaces this one.
    pub id: String,
    /// How long it stays (0: until replaced).
    pub lifetime: Time,
    /// Whether it moves with its frame.
    pub frame_locked: bool,
    /// Annotations (the brick index).
    pub metadata: Vec<KeyValuePair>,
    /// Arrows: none (the official schema requires every primitive array, empty or not).
    pub arrows: Vec<NoPrimitive>,
    /// Its boxes.
    pub cubes: Vec<CubePrimitive>,
    /// Spheres: none.
    pub spheres: Vec<NoPrimitive>,
    /// Cylinders: none.
    pub cylinders: Vec<NoPrimitive>,
    /// Lines: none.
    pub lines: Vec<NoPrimitive>,
    /// Triangle lists: none.
    pub triangles: Vec<NoPrimitive>,
    /// Texts: none.
    pub texts: Vec<NoPrimitive>,
    /// Models: none.
    pub models: Vec<NoPrimitive>,
}

/// A primitive kind the scene never draws: its arrays stay empty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub enum NoPrimitive {}

/// Removal of an entity (foxglove.SceneEntityDeletion).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SceneEntityDeletion {
    /// When.
    pub timestamp: Time,
    /// 0: the entity `id`; 1: all entities.
    #[serde(rename = "type")]
    pub kind: u8,
    /// The entity.
    pub id: String,
}

/// The bricks, mortar and wall (`/scene`, foxglove.SceneUpdate).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SceneUpdate {
    /// Entities removed.
    pub deletions: Vec<SceneEntityDeletion>,
    /// Entities added or replaced.
    pub entities: Vec<SceneEntity>,
}

impl Channel for SceneUpdate {
    const TOPIC: &'static str = "/scene";
    const SCHEMA: &'static str = "foxglove.SceneUpdate";
}

/// What an event reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum EventKind {
    /// The press entered a stage (detail: its name).
    Stage,
    /// A fault stopped the press (detail: the fault).
    Fault,
    /// F_d was outside the reachable range at activation (detail: the range).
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

/// The result of one press (`/summary`).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Summary {
    /// Brick index.
    pub brick: u64,
    /// What the press achieved.
    #[serde(flatten)]
    pub press: PressSummary,
}

impl Channel for Summary {
    const TOPIC: &'static str = "/summary";
    const SCHEMA: &'static str = "trowel.PressSummary";
}
