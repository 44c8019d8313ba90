//! The one layered builder of the action graph `G*` for every knowledge
//! kind (Algorithms 1-4): one layer per world state, found breadth-first
//! from the initial state by executing the allowed matches of the
//! knowledge and predicting the state after each, with world states
//! deduplicated by [`StateSet`].
//!
//! Chapter 2 (ASTRON, Algorithms 1-3) is the case of depth 1: the initial
//! layer's state-changing actions lead into posterior layers, whose own
//! actions are drawn as self-loops ([`MovementSettings::posterior_actions`])
//! and never expanded; every action and position has its own execution
//! node. Chapter 3 (the WDAG, Algorithm 4) expands every reached state up
//! to [`StateSettings::max_world_states`]; execution nodes are shared by
//! position within a layer. [`StateSettings::max_depth`] sets the depth for
//! either.
//!
//! Per world state `W_j` (layer `j`):
//!
//! * **obstacles** ([`configuration`]): the initial geometry without the
//!   objects that are no obstacles in `W_j` (removed, held, on / in
//!   something) and with the objects whose placement changed (moved, or in
//!   another state with another shape) at their new place, plus one disc
//!   per keep-out zone of a prohibition; the movement graph is shared by
//!   every state with the same obstacles and patched from the BFS parent's
//!   graph when the change is local ([`patch_movement_graph_change`]);
//! * **execution positions** ([`placement`]): for each allowed match, the
//!   plugin's poses ([`ActionPlugin::execution_poses`]: eq. 2.3 towards the
//!   target's Delaunay neighbours, or `N^p` poses around it), kept when the
//!   footprint fits (a blocked eq. 2.3 pose slides round its target) and a
//!   movement node is reachable;
//! * **action edges**: from each execution node to the node at the same
//!   position in the layer of the predicted state (a self-loop when the
//!   prediction is `W_j` itself or the match is not expanded).
//!
//! Goals: a layer is a goal layer when its state satisfies every
//! `task.goal.relations` triple. With a goal position its goal node is the
//! position linked into the layer; without one it is reached at zero cost
//! from each of the layer's entry nodes by an [`EdgeKind::Arrival`] edge.
//!
//! [`ActionPlugin::execution_poses`]: actgraph_knowledge::ActionPlugin::execution_poses
//! [`patch_movement_graph_change`]: crate::movement::patch_movement_graph_change
//! [`EdgeKind::Arrival`]: crate::EdgeKind::Arrival

pub(crate) mod configuration;
mod expand;
mod explain;
mod lazy;
mod namo;
pub(crate) mod placement;
pub(crate) mod positions;

use crate::graph::ActionGraph;
use crate::method::Method;
use crate::settings::MovementSettings;
use actgraph_geometry::ObstacleSet;
use actgraph_knowledge::{ActionRegistry, Knowledge, KnowledgeError, KnowledgeKind};
use actgraph_scene::scene_graph::{SceneGraphSettings, StateSet, WorldState};
use actgraph_scene::{Scene, SceneError, WorldGeometry};
use serde::{Deserialize, Serialize};

/// Default bound on the number of world states: the layers the
/// goal-directed search builds, or the layers of the breadth-first search.
pub const DEFAULT_MAX_WORLD_STATES: usize = actgraph_scene::limits::DEFAULT_MAX_WORLD_STATES;

/// How the world states of Chapter 3 knowledge are searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StateSearch {
    /// A\* over world states and robot positions with an admissible lower
    /// bound; a state's layer is built when the search reaches it, and the
    /// graph holds the layers of the best plan's states (issue 15).
    #[default]
    GoalDirected,
    /// Every reachable state, level by level, up to the bound; the graph
    /// holds them all (the dissertation's Algorithm 4, Figs. 3.8-3.12).
    BreadthFirst,
}

impl StateSearch {
    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            StateSearch::GoalDirected => "goal-directed",
            StateSearch::BreadthFirst => "breadth-first",
        }
    }
}

/// Which budget stopped the goal-directed search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// [`StateSettings::max_world_states`] layers were built.
    MaxWorldStates,
    /// [`StateSettings::time_budget_ms`] ran out.
    TimeBudget,
}

impl StopReason {
    /// What stopped the search and how to raise it, for reports.
    pub fn explain(self, states: &StateSettings) -> String {
        match self {
            StopReason::MaxWorldStates => format!(
                "the search stopped at the budget of {} world states (max_world_states) before it reached the goal; \
                 raise it with --max-world-states N or the scene's \"limits\": {{\"max_world_states\": N}}, \
                 or search faster and bounded-suboptimal with --weight 1.5",
                states.max_world_states
            ),
            StopReason::TimeBudget => format!(
                "the search stopped at the time budget of {} ms (time_budget_ms) before it reached the goal; \
                 raise it with --time-budget-ms MS, or search faster and bounded-suboptimal with --weight 1.5",
                states.time_budget_ms.unwrap_or_default()
            ),
        }
    }
}

/// What the goal-directed search did, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchReport {
    /// `goal-directed`.
    pub search: &'static str,
    /// The weight `w` of the bound (1: optimal; the plan costs at most `w`
    /// times the optimum).
    pub weight: f64,
    /// World states whose layer was built (association, positions).
    pub states_expanded: usize,
    /// World states seen (expanded or waiting).
    pub states_generated: usize,
    /// (world state, robot position) pairs expanded.
    pub pairs_expanded: usize,
    /// Distinct obstacle configurations whose movement graph was made.
    pub layers_built: usize,
    /// The plan's cost in the search's metric (movement-graph paths), if a
    /// plan was returned.
    pub cost: Option<f64>,
    /// Other plans within [`StateSettings::alternatives_margin`] of the
    /// best whose states the graph holds too.
    pub alternatives: usize,
    /// A proven lower bound on every plan's cost in the same metric: the
    /// cost itself when the search finished with weight 1; with a larger
    /// weight, or stopped by a budget, the least unweighted `g + h` still
    /// open (or the plan's cost, if lower).
    pub lower_bound: Option<f64>,
    /// Which budget stopped the search, if one did.
    pub stopped_by: Option<StopReason>,
    /// Whether the bound sums the needed actions' costs (else their maximum).
    pub bound_sums_actions: bool,
    /// Whether the bound counts actions at all (every plugin follows its record).
    pub bound_uses_actions: bool,
    /// When the search ended without a plan and without a budget stop:
    /// the goal part no reached world state holds, and why (`docs/wdag.md`,
    /// "Why there is no plan").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why_no_plan: Option<String>,
    /// Wall time of the search, milliseconds (not in the JSON report, which
    /// is byte-identical across runs apart from `timing_ms`).
    #[serde(skip)]
    pub time_ms: f64,
}

/// Settings of the search over world states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StateSettings {
    /// At most this many world states (layers, the initial one included);
    /// a match that would create one more is not expanded.
    pub max_world_states: usize,
    /// At most this many actions that change the world state in a row
    /// (None: the knowledge kind's default, 1 for Chapter 2 knowledge and
    /// unbounded for Chapter 3 knowledge).
    pub max_depth: Option<u32>,
    /// Keep-out distance of every prohibition, metres from the protected
    /// object's boundary (None: the knowledge's).
    pub keep_out: Option<f64>,
    /// At most this many nodes in the whole graph (all layers); more is an
    /// error ([`BuildError::Limit`]) rather than an out-of-memory abort.
    pub max_graph_nodes: usize,
    /// How the world states are searched (Chapter 3 knowledge, `full`).
    pub search: StateSearch,
    /// Weight `w >= 1` of the goal-directed search's bound: 1 is optimal,
    /// larger is faster and costs at most `w` times the optimum.
    pub weight: f64,
    /// Stop the goal-directed search after this many milliseconds (None:
    /// no time budget).
    pub time_budget_ms: Option<u64>,
    /// After the best plan, the goal-directed search (weight 1) goes on to
    /// the plans whose cost along the graph's edges is within this fraction
    /// of the best, and the graph holds their states too, so that the
    /// any-angle search and the shortening pick among them (0: the best
    /// plan's states only).
    pub alternatives_margin: f64,
    /// When a budget stops the goal-directed search, return the best plan
    /// found so far (with its cost and the proven lower bound) instead of none.
    pub anytime: bool,
    /// How the scene graph of a world state is made (the `around` /
    /// `beside` bands, the pose grid of world-state equality).
    #[serde(skip)]
    pub scene_graph: SceneGraphSettings,
}

impl Default for StateSettings {
    fn default() -> Self {
        Self {
            max_world_states: DEFAULT_MAX_WORLD_STATES,
            max_depth: None,
            keep_out: None,
            max_graph_nodes: actgraph_scene::limits::DEFAULT_MAX_GRAPH_NODES,
            search: StateSearch::GoalDirected,
            weight: 1.0,
            time_budget_ms: None,
            alternatives_margin: 0.1,
            anytime: false,
            scene_graph: SceneGraphSettings::default(),
        }
    }
}

/// Everything the action graph is built from.
#[derive(Debug, Clone)]
pub struct BuildInput<'a> {
    /// The scene (objects, relations, robot, goal).
    pub scene: &'a Scene,
    /// Its obstacle geometry (initial state).
    pub world: &'a WorldGeometry,
    /// The knowledge, lowered into the one action model.
    pub knowledge: &'a Knowledge,
    /// The action plugins.
    pub plugins: &'a ActionRegistry,
    /// Capabilities of the robot's subsystems.
    pub capabilities: Vec<&'a str>,
    /// Movement-graph settings.
    pub settings: &'a MovementSettings,
    /// World-state search settings.
    pub states: &'a StateSettings,
}

/// Why an action graph cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// The knowledge cannot be used (a plugin is not registered).
    #[error(transparent)]
    Knowledge(#[from] KnowledgeError),
    /// The scene graph of the initial state cannot be made (names the
    /// scene file and field).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The method is one of Chapter 2's comparisons and the knowledge is
    /// Chapter 3 knowledge.
    #[error(
        "method '{}' is a Chapter 2 comparison; WDAG knowledge plans with 'full', 'prior-only' or 'geometric'",
        .0.name()
    )]
    Method(Method),
    /// The graph grew past [`StateSettings::max_graph_nodes`] (the message
    /// says how to raise the limit).
    #[error("{0}")]
    Limit(String),
}

impl BuildError {
    /// The error as a [`SceneError`] naming a file and a field (the
    /// command line prints it and exits with code 2).
    pub fn to_scene_error(&self, scene: &Scene) -> SceneError {
        match self {
            BuildError::Knowledge(e) => e.to_scene_error(),
            BuildError::Scene(e) => e.clone(),
            BuildError::Method(_) => SceneError::new(&scene.source, "knowledge", self.to_string()),
            BuildError::Limit(m) => SceneError::new(&scene.source, "limits.max_graph_nodes", m.clone()),
        }
    }
}

/// One world state of the graph, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateInfo {
    /// Its layer.
    pub layer: u32,
    /// The layer it was first reached from (None for the initial state).
    pub parent: Option<u32>,
    /// What differs from the initial state (`bottle1 removed`,
    /// `-bottle1 on table1`, `+bottle1 held manipulator`, `door1 open`).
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
    /// Index into [`StatesInfo::movement_graphs`] of the state's movement graph.
    pub movement_graph: usize,
}

/// What the search over world states found, beside the graph.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StatesInfo {
    /// Number of world states (= layers).
    pub world_states: usize,
    /// The bound in force.
    pub max_world_states: usize,
    /// Whether some match was not expanded because of the bound on world
    /// states or on the depth.
    pub bound_hit: bool,
    /// How many matches were not expanded because of a bound.
    pub unexpanded: usize,
    /// Layers whose state satisfies the goal relations.
    pub goal_layers: Vec<u32>,
    /// How each distinct obstacle configuration's movement graph was made:
    /// `built`, `patched` (from a parent's), `reused` — one entry per configuration.
    pub movement_graphs: Vec<String>,
    /// Action edges dropped because the footprint does not fit at the same
    /// position in the predicted state.
    pub dropped_arrivals: usize,
    /// Per layer.
    pub states: Vec<StateInfo>,
    /// What the goal-directed search did (None for the breadth-first one).
    pub search: Option<SearchReport>,
    /// When the search saw every world state the robot can reach and none
    /// satisfies the goal: the goal part none holds, and why (`docs/wdag.md`,
    /// "Why there is no plan"; the goal-directed search's report carries
    /// the same text as [`SearchReport::why_no_plan`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why_no_goal: Option<String>,
}

/// A built action graph.
#[derive(Debug, Clone)]
pub struct ActionBuild {
    /// The layered graph (layer `k` = world state `k`).
    pub graph: ActionGraph,
    /// `obstacles[k]`: the obstacle set of layer `k` (keep-out discs included).
    pub obstacles: Vec<ObstacleSet>,
    /// `world_states[k]`: the world state of layer `k`.
    pub world_states: Vec<WorldState>,
    /// What the search over world states found.
    pub info: StatesInfo,
}

/// How execution nodes are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum NodeSharing {
    /// One node per match and position, and one arrival copy per action
    /// edge (Chapter 2, Algorithm 2).
    PerMatch,
    /// One node per position of a layer, shared by every match and every
    /// action edge arriving there (Chapter 3, Algorithm 4).
    ByPosition,
}

/// What a method and the knowledge kind ask of the builder.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Policy {
    /// Whether execution positions are checked for the footprint.
    pub feasibility: positions::Feasibility,
    /// Expansion depth (None: up to the bound on world states).
    pub max_depth: Option<u32>,
    /// Execution-node sharing.
    pub nodes: NodeSharing,
    /// Expand only the removal NAMO chooses (Com. 2.1).
    pub namo: bool,
}

impl Policy {
    fn of(kind: KnowledgeKind, method: Method, states: &StateSettings) -> Result<Policy, BuildError> {
        use positions::Feasibility::{Checked, Unchecked};
        let nodes = match kind {
            KnowledgeKind::Affordance => NodeSharing::PerMatch,
            KnowledgeKind::Relational => NodeSharing::ByPosition,
        };
        let default_depth = match kind {
            KnowledgeKind::Affordance => Some(1),
            KnowledgeKind::Relational => None,
        };
        let depth = states.max_depth.or(default_depth);
        let (feasibility, max_depth, namo) = match (kind, method) {
            (_, Method::Full) => (Checked, depth, false),
            (_, Method::PriorOnly) => (Checked, Some(0), false),
            (KnowledgeKind::Affordance, Method::Association) => (Unchecked, depth, false),
            (KnowledgeKind::Affordance, Method::Namo) => (Checked, Some(1), true),
            (KnowledgeKind::Relational, m @ (Method::Association | Method::Namo)) => {
                return Err(BuildError::Method(m));
            }
            (_, Method::Geometric) => (Checked, Some(0), false),
        };
        Ok(Policy { feasibility, max_depth, nodes, namo })
    }
}

/// Builds `G*` for `method` (see [`Method`]): `geometric` has movement
/// only (use [`crate::build_geometric`]); `prior-only` has the actions of
/// the initial state as self-loops; `namo` expands only the removal NAMO
/// chooses; `full` expands every state-changing match that has an
/// execution position, up to the bounds; `association` does the same with
/// execution positions that are not checked for the footprint (marked
/// [`crate::Node::collides`]). `association` and `namo` are Chapter 2
/// comparisons and refused for Chapter 3 knowledge.
pub fn build_action_graph(input: &BuildInput<'_>, method: Method) -> Result<ActionBuild, BuildError> {
    // a registered model must have been resolved (the facade does it on load)
    let k = input.knowledge;
    if let Some(a) = k.actions.iter().find(|a| a.action_model.as_ref().is_some_and(|m| !m.is_resolved())) {
        let msg = "the registered reliability model is not resolved (load the scene through actgraph::Planner, \
                   or call ActionModel::resolve with a model from the registry)";
        return Err(BuildError::Knowledge(k.error(format!("{}.action_model.model", a.field), msg).into()));
    }
    let policy = Policy::of(input.knowledge.kind, method, input.states)?;
    let goal_directed = input.knowledge.kind == KnowledgeKind::Relational
        && method == Method::Full
        && input.states.search == StateSearch::GoalDirected;
    if !goal_directed {
        let mut built = expand::build(input, policy, None)?;
        // breadth first over every reachable state (Chapter 3 knowledge):
        // with no goal layer and no bound hit, say which goal part no state holds
        let finished = !built.info.bound_hit && built.info.goal_layers.is_empty();
        if input.knowledge.kind == KnowledgeKind::Relational && finished && !built.world_states.is_empty() {
            let none = std::collections::BTreeSet::new();
            let explored =
                explain::Explored { reached: &built.world_states, no_position: &none, out_of_reach: &none };
            let why = explain::why_no_plan(input, built.world_states[0].model(), &explored);
            built.info.why_no_goal = Some(why);
        }
        return Ok(built);
    }
    let found = lazy::search(input, policy)?;
    let path = found.path.clone().unwrap_or_else(|| vec![found.model.initial_state()]);
    let mut allowed = StateSet::new();
    for w in path.into_iter().chain(found.alternatives.iter().flatten().cloned()) {
        allowed.insert(w);
    }
    let seed = expand::Seed { allowed, configs: found.configs, model: found.model };
    let mut built = expand::build(input, policy, Some(seed))?;
    built.info.why_no_goal = found.report.why_no_plan.clone();
    built.info.search = Some(found.report);
    Ok(built)
}
