//! The scene file exactly as written (serde shapes of the contract). Only
//! [`crate::load`] turns these into the validated [`crate::Scene`].

use crate::limits::LimitOverrides;
use actgraph_geometry::{Pose2, Shape};
use serde::Deserialize;
use std::collections::BTreeMap;

/// The top level of a scene file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScene {
    /// Scene name (defaults to the file stem).
    #[serde(default)]
    pub name: Option<String>,
    /// The room's outer wall.
    #[serde(default)]
    pub bounds: Option<RawBounds>,
    /// A ROS map_server YAML, relative to the scene file.
    #[serde(default)]
    pub occupancy: Option<String>,
    /// Plain polygon obstacles in the map frame.
    #[serde(default)]
    pub obstacles: Vec<RawObstacle>,
    /// Objects with semantics.
    #[serde(default)]
    pub objects: Vec<RawObject>,
    /// Given relations `[subject, predicate, object]`.
    #[serde(default)]
    pub relations: Vec<[String; 3]>,
    /// The robot.
    pub robot: RawRobot,
    /// Knowledge file path or inline object.
    #[serde(default)]
    pub knowledge: Option<serde_json::Value>,
    /// The task.
    #[serde(default)]
    pub task: Option<RawTask>,
    /// Approaching-people settings.
    #[serde(default)]
    pub hri: Option<RawHri>,
    /// Resource limits raised or lowered for this scene.
    #[serde(default)]
    pub limits: Option<LimitOverrides>,
    /// Free-form metadata, ignored by actgraph.
    #[serde(default)]
    pub meta: Option<serde_json::Value>,
}

/// `{"min": [x, y], "max": [x, y]}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBounds {
    /// Lower-left corner.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
}

/// `{"polygon": [[x, y], ...]}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawObstacle {
    /// Vertices in the map frame.
    pub polygon: Vec<[f64; 2]>,
}

/// One object.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawObject {
    /// Unique id.
    pub id: String,
    /// Free-text label matched by the knowledge.
    pub label: String,
    /// `[x, y, yaw]`.
    pub pose: Pose2,
    /// The shape (in every state that does not declare its own).
    pub shape: Shape,
    /// The named state it starts in.
    #[serde(default)]
    pub state: Option<String>,
    /// The named states it can be in: a list of names, or a map from name
    /// to what the state means.
    #[serde(default)]
    pub states: Option<RawStates>,
    /// Where the robot stands to act on it, `[[x, y, yaw], ...]`.
    #[serde(default)]
    pub execution_poses: Vec<Pose2>,
}

/// `["open", "closed"]` or `{"open": {"obstacle": false}, "closed": {}}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(
    untagged,
    expecting = "a list of state names or a map from state name to {shape, obstacle, hides_contents}"
)]
pub enum RawStates {
    /// Names only: every state keeps the object's shape, blocks, and hides
    /// the contents when it is `closed` or `locked`.
    Names(Vec<String>),
    /// Names with their meaning.
    Map(BTreeMap<String, RawStateDecl>),
}

/// What one named state means.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStateDecl {
    /// The object's shape in this state (default: its `shape`).
    #[serde(default)]
    pub shape: Option<Shape>,
    /// Whether it blocks the base in this state (default true).
    #[serde(default)]
    pub obstacle: Option<bool>,
    /// Whether what is in it is out of reach (default: true for `closed`
    /// and `locked`).
    #[serde(default)]
    pub hides_contents: Option<bool>,
}

/// The robot.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobot {
    /// Robot name.
    #[serde(default)]
    pub name: Option<String>,
    /// Start pose.
    pub pose: Pose2,
    /// Footprint shape in the robot frame.
    pub footprint: Shape,
    /// Subsystem plugin names.
    #[serde(default)]
    pub subsystems: Vec<String>,
    /// Id of the held object.
    #[serde(default)]
    pub holding: Option<String>,
}

/// The task.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTask {
    /// The goal.
    pub goal: RawGoal,
}

/// The goal: a position and/or relations that must hold.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGoal {
    /// `[x, y]`.
    #[serde(default)]
    pub position: Option<[f64; 2]>,
    /// Relations that must all hold at the end.
    #[serde(default)]
    pub relations: Vec<[String; 3]>,
    /// Named states objects must be in at the end, by object id.
    #[serde(default)]
    pub states: BTreeMap<String, String>,
}

/// The `hri` block.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawHri {
    /// `taking_orders` or `serving_drinks`.
    #[serde(default)]
    pub task: Option<String>,
    /// Task weight in [0, 1].
    #[serde(default)]
    pub w_s: Option<f64>,
    /// Held reliability per person id.
    #[serde(default)]
    pub held_reliability: BTreeMap<String, f64>,
    /// Grid spacing of the field in metres.
    #[serde(default)]
    pub grid_resolution: Option<f64>,
    /// The HRI knowledge: a file path (relative to the scene) or an inline object.
    #[serde(default)]
    pub knowledge: Option<serde_json::Value>,
}
