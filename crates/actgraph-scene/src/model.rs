//! The validated scene: what every later stage works with.

use crate::limits::Limits;
use actgraph_geometry::{Aabb, Footprint, OccupancyGrid, Point, Pose2, Shape};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

/// A loaded and validated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene's name.
    pub name: String,
    /// The file it was read from (for messages), or `<inline>`.
    pub source: PathBuf,
    /// The room's outer wall.
    pub bounds: Option<Aabb>,
    /// The decoded occupancy map and the path of its YAML.
    pub occupancy: Option<(PathBuf, Arc<OccupancyGrid>)>,
    /// Plain polygon obstacles (map frame, counter-clockwise).
    pub obstacles: Vec<Vec<Point>>,
    /// Objects with semantics, in file order.
    pub objects: Vec<Object>,
    /// Given relations.
    pub relations: Vec<Relation>,
    /// The robot.
    pub robot: Robot,
    /// Where the knowledge comes from, if any.
    pub knowledge: Option<KnowledgeSource>,
    /// The task.
    pub task: Task,
    /// Approaching-people settings.
    pub hri: Option<HriSettings>,
    /// The resource limits in force (defaults, the scene's `limits` block,
    /// then overrides given to the loader).
    pub limits: Limits,
}

/// One object of the environment.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// Unique id.
    pub id: String,
    /// Label matched by the knowledge (kept as written).
    pub label: String,
    /// Pose in the map frame.
    pub pose: Pose2,
    /// Shape in the object's frame, in its initial state (the initial
    /// named state's own shape when it declares one).
    pub shape: Shape,
    /// The named state it starts in (`closed`), one of `states`; None for
    /// an object without named states.
    pub state: Option<String>,
    /// The named states it can be in (a list: in file order; a map: by
    /// name), empty for none.
    pub states: Vec<DeclaredState>,
    /// Where the robot stands to act on it (map frame), when the world
    /// says so (pyrobosim's nav poses); empty: the knowledge's placement.
    pub execution_poses: Vec<Pose2>,
}

impl Object {
    /// An object without named states.
    pub fn new(id: impl Into<String>, label: impl Into<String>, pose: Pose2, shape: Shape) -> Self {
        Object {
            id: id.into(),
            label: label.into(),
            pose,
            shape,
            state: None,
            states: Vec::new(),
            execution_poses: Vec::new(),
        }
    }

    /// The declaration of one of its named states.
    pub fn declared_state(&self, name: &str) -> Option<&DeclaredState> {
        self.states.iter().find(|s| s.name == name)
    }

    /// Whether it blocks the base in its initial state (objects without
    /// named states do, unless something supports or carries them).
    pub fn blocks_initially(&self) -> bool {
        self.state.as_deref().and_then(|s| self.declared_state(s)).is_none_or(|s| s.obstacle)
    }
}

/// A named state an object can be in (`open`, `closed`, `locked`), with
/// what it means for the base and for what is inside the object.
#[derive(Debug, Clone, PartialEq)]
pub struct DeclaredState {
    /// The state's name.
    pub name: String,
    /// The object's shape in this state (its own frame): the state's own
    /// shape, else the object's `shape` as written.
    pub shape: Shape,
    /// Whether the object is an obstacle for the base in this state (an
    /// open doorway is not).
    pub obstacle: bool,
    /// Whether what is `in` the object is out of the robot's reach in this
    /// state (a closed fridge hides its contents).
    pub hides_contents: bool,
}

impl DeclaredState {
    /// The default of `hides_contents` for a state of this name: `closed`
    /// and `locked` hide what is inside, every other name does not.
    pub fn hides_by_default(name: &str) -> bool {
        matches!(name, "closed" | "locked")
    }

    /// Whether `name` can name a state: one word, not empty (scene files
    /// and knowledge records check their names by it).
    pub fn is_valid_name(name: &str) -> bool {
        !name.is_empty() && !name.chars().any(char::is_whitespace)
    }
}

/// A relation `subject predicate object` (`bottle1 on table1`).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Relation {
    /// The subject id.
    pub subject: String,
    /// The predicate (`on`, `in`, `held`, `around`, `beside`, ...).
    pub predicate: String,
    /// The object id.
    pub object: String,
}

impl std::fmt::Display for Relation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} {}", self.subject, self.predicate, self.object)
    }
}

/// The robot.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Name.
    pub name: String,
    /// Start pose.
    pub pose: Pose2,
    /// Footprint.
    pub footprint: Footprint,
    /// Subsystem names, each a registered plugin.
    pub subsystems: Vec<String>,
    /// The held object's id.
    pub holding: Option<String>,
}

/// Where the knowledge is.
#[derive(Debug, Clone, PartialEq)]
pub enum KnowledgeSource {
    /// A file (resolved against the scene's folder; existence checked).
    File(PathBuf),
    /// An inline JSON object.
    Inline(serde_json::Value),
}

/// The task.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Task {
    /// The goal.
    pub goal: Goal,
}

/// The goal condition.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Goal {
    /// Where the robot must end.
    pub position: Option<Point>,
    /// Relations that must all hold at the end.
    pub relations: Vec<Relation>,
    /// Named states objects must be in at the end (`fridge closed`), by
    /// object id.
    pub states: Vec<GoalState>,
}

impl Goal {
    /// Whether the goal asks for nothing (no position, relation or state).
    pub fn is_empty(&self) -> bool {
        self.position.is_none() && self.relations.is_empty() && self.states.is_empty()
    }

    /// Whether the goal has a symbolic part (relations or states): then
    /// only world states that satisfy it end a plan.
    pub fn is_symbolic(&self) -> bool {
        !self.relations.is_empty() || !self.states.is_empty()
    }
}

/// One object state a goal asks for: `object` must be in `state`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct GoalState {
    /// The object's id.
    pub object: String,
    /// The named state (one the object declares).
    pub state: String,
}

impl std::fmt::Display for GoalState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {}", self.object, self.state)
    }
}

/// Approaching-people settings of the `hri` block, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct HriSettings {
    /// `taking_orders` / `serving_drinks` when given.
    pub task: Option<String>,
    /// Explicit task weight.
    pub w_s: Option<f64>,
    /// Held reliability per person id, each in [0, 1].
    pub held_reliability: BTreeMap<String, f64>,
    /// Grid spacing in metres.
    pub grid_resolution: Option<f64>,
    /// The HRI knowledge as written: a file path (relative to the scene
    /// file) or an inline object; `None`: the defaults.
    pub knowledge: Option<serde_json::Value>,
}

impl Scene {
    /// The object with this id.
    pub fn object(&self, id: &str) -> Option<&Object> {
        self.objects.iter().find(|o| o.id == id)
    }

    /// Ids of objects that are no obstacles for the base in the initial
    /// state: those [`Scene::carried_or_supported`], and those whose
    /// initial named state does not block (an open door).
    pub fn not_blocking_initially(&self) -> Vec<&str> {
        let mut v = self.carried_or_supported();
        v.extend(self.objects.iter().filter(|o| !o.blocks_initially()).map(|o| o.id.as_str()));
        v.sort_unstable();
        v.dedup();
        v
    }

    /// Ids of objects that are not obstacles for the base: subjects of an
    /// `on`, `in` or `held` relation, and the held object.
    pub fn carried_or_supported(&self) -> Vec<&str> {
        let mut v: Vec<&str> = self
            .relations
            .iter()
            .filter(|r| matches!(r.predicate.as_str(), "on" | "in" | "held"))
            .map(|r| r.subject.as_str())
            .collect();
        if let Some(h) = &self.robot.holding {
            v.push(h.as_str());
        }
        v.sort_unstable();
        v.dedup();
        v
    }
}
