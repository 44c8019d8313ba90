//! The world-state-dependent action graph `G^w` (Chapter 3, Fig. 3.1,
//! Algorithm 4): one layer per world state, found breadth-first from the
//! initial state by executing every allowed action match and predicting
//! the state after it, with world states deduplicated by
//! [`StateSet`] (equal known state = its layer).
//!
//! Per world state `W_j` (layer `j`):
//!
//! * **obstacles**: the initial geometry without the objects that are not
//!   obstacles in `W_j` ([`WorldState::non_obstacles`]: deleted, held, on /
//!   in something), plus one disc per keep-out zone of a prohibition
//!   ([`ActionPlugin::keep_out_discs`]) so the footprint stays out of it;
//! * **movement graph**: shared by every state with the same obstacles (a
//!   bottle moving from table to hand to table changes no obstacle), patched
//!   from the BFS parent's graph when objects only disappeared
//!   ([`patch_movement_graph`]), built from scratch otherwise;
//! * **execution positions**: for each allowed match (not prohibited, not
//!   vetoed by its plugin), the plugin's `N^p` poses around the target
//!   ([`ActionPlugin::wdag_execution_poses`]), kept when the footprint is
//!   free there ([`ObstacleSet::pose_free`]) and some movement node is
//!   reachable by a swept-free link ([`links_of`]);
//! * **action edges**: from each execution node of layer `j` to the node
//!   at the same position in the layer of the predicted state (a copy
//!   linked into that layer's movement graph, shared by every edge arriving
//!   there; dropped when the footprint does not fit there); a self-loop when
//!   the prediction is `W_j` itself.
//!
//! A match whose predicted state is new while [`WdagSettings::max_world_states`]
//! states exist is not expanded and the bound is reported as hit.
//!
//! Goals ([`Goal`](actgraph_scene::Goal)): a layer is a goal layer when its state satisfies
//! every `task.goal.relations` triple. With a goal position, a goal layer's
//! goal node is the position linked into the layer; without one, it is a
//! node reached at zero cost from each of the layer's entry nodes (the
//! start in layer 0, the arrival copies elsewhere) by a directed
//! [`ARRIVAL`] edge, so the cheapest way into the state is the cheapest way
//! to the goal. Layer 0 always has a goal node in that case (unreachable
//! when `W_0` is no goal), which keeps the planner on Dijkstra when several
//! layers have goals.

mod build;

pub use build::build_wdag;

use crate::settings::MovementSettings;
use actgraph_geometry::ObstacleSet;
use actgraph_knowledge::ActionRegistry;
use actgraph_knowledge::wdag::WdagKnowledge;
use actgraph_scene::scene_graph::WorldState;
use actgraph_scene::{Scene, WorldGeometry};
use serde::{Deserialize, Serialize};

/// The action label of the zero-cost edges into a relation-only goal node
/// (never a step of a reported plan).
pub const ARRIVAL: &str = "arrive";

/// Default bound on the number of world states (layers).
pub const DEFAULT_MAX_WORLD_STATES: usize = 64;

/// Settings of the WDAG construction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WdagSettings {
    /// At most this many world states (layers, the initial one included);
    /// a match that would create one more is not expanded.
    pub max_world_states: usize,
    /// Keep-out distance of every prohibition, metres from the protected
    /// object's boundary (None: the knowledge's).
    pub keep_out: Option<f64>,
}

impl Default for WdagSettings {
    fn default() -> Self {
        Self { max_world_states: DEFAULT_MAX_WORLD_STATES, keep_out: None }
    }
}

/// Everything the WDAG is built from.
#[derive(Debug, Clone)]
pub struct WdagInput<'a> {
    /// The scene (objects, relations, robot, goal).
    pub scene: &'a Scene,
    /// Its obstacle geometry (initial state).
    pub world: &'a WorldGeometry,
    /// The WDAG knowledge.
    pub knowledge: &'a WdagKnowledge,
    /// The linked action plugins (one per record label).
    pub plugins: &'a ActionRegistry,
    /// Movement-graph settings.
    pub settings: &'a MovementSettings,
    /// WDAG settings.
    pub wdag: &'a WdagSettings,
}

/// One world state of the WDAG, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WdagState {
    /// Its layer.
    pub layer: u32,
    /// The layer it was first reached from (None for the initial state).
    pub parent: Option<u32>,
    /// What differs from the initial state (`bottle1 deleted`,
    /// `-bottle1 on table1`, `+bottle1 held manipulator`).
    pub changes: Vec<String>,
    /// Whether it satisfies every goal relation.
    pub satisfies_goal: bool,
    /// Matches left out because a prohibition protects an object they
    /// bind (`speech person2`).
    pub prohibited: Vec<String>,
    /// Matches vetoed by their plugin (`pick_up bottle9`).
    pub vetoed: Vec<String>,
    /// Keep-out discs `[x, y, radius]` of the state's prohibitions.
    pub keep_out: Vec<[f64; 3]>,
    /// Index into [`WdagInfo::movement_graphs`] of the state's movement graph.
    pub movement_graph: usize,
}

/// What the WDAG construction found, beside the graph.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WdagInfo {
    /// Number of world states (= layers).
    pub world_states: usize,
    /// The bound in force.
    pub max_world_states: usize,
    /// Whether some match was not expanded because of the bound.
    pub bound_hit: bool,
    /// How many matches were not expanded because of the bound.
    pub unexpanded: usize,
    /// Layers whose state satisfies the goal relations.
    pub goal_layers: Vec<u32>,
    /// How each distinct obstacle configuration's movement graph was made:
    /// `built`, `patched` (from a parent's) — one entry per configuration.
    pub movement_graphs: Vec<String>,
    /// Action edges dropped because the footprint does not fit at the same
    /// position in the predicted state.
    pub dropped_arrivals: usize,
    /// Per layer.
    pub states: Vec<WdagState>,
}

/// A built WDAG.
#[derive(Debug, Clone)]
pub struct WdagBuild {
    /// The layered graph (layer `k` = world state `k`).
    pub graph: crate::ActionGraph,
    /// `obstacles[k]`: the obstacle set of layer `k` (keep-out discs included).
    pub obstacles: Vec<ObstacleSet>,
    /// `states[k]`: the world state of layer `k`.
    pub world_states: Vec<WorldState>,
    /// What was found.
    pub info: WdagInfo,
}
