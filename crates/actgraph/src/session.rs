//! The application layer: a [`Planner`] holds the plugins and settings; a
//! [`Session`] holds one scene with its knowledge, loaded and checked
//! **once**, and runs `build`, `plan`, the HRI field and the approach loop
//! on it as often as asked. The command line, the xtask and the
//! benchmarks all go through here, so they measure the same thing.
//!
//! Which graph a scene gets depends on its knowledge and the method:
//!
//! | knowledge | `full` | `prior-only` | `geometric` | `association`, `namo` |
//! |---|---|---|---|---|
//! | none | movement | movement | movement | movement |
//! | Chapter 2 (ASTRON) | prior + posterior layers | prior layer | movement | Com. 1.2 / 2.1 |
//! | Chapter 3 (WDAG) | world states up to the bound | the initial state | movement | refused (bad input) |

use crate::plugins::Plugins;
use crate::prepared::{PrepareSettings, PreparedMap, Use};
use actgraph_builder::{
    ActionBuild, ActionGraph, BuildError, BuildInput, Method, MovementSettings, StateSettings, StatesInfo,
    build_action_graph,
};
use actgraph_geometry::ObstacleSet;
use actgraph_hri::{ApproachReport, HriSetup};
use actgraph_knowledge::{Knowledge, KnowledgeKind, load_knowledge};
use actgraph_planner::{
    PlanSettings, PreparedGraph, Strategy, best_strategy, plan_strategies, plan_strategies_prepared,
};
use actgraph_scene::limits::{DEFAULT_MAX_GRAPH_NODES, DEFAULT_MAX_WORLD_STATES};
use actgraph_scene::scene_graph::WorldState;
use actgraph_scene::{
    LimitOverrides, LoadOptions, RegistryError, Scene, SceneError, WorldGeometry, WorldGeometrySettings,
    load_scene_with_limits,
};
use std::path::Path;
use std::time::{Duration, Instant};

/// Why a scene cannot be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Bad input: the scene, its knowledge or a setting is wrong (names the
    /// file and the field; the command line exits with code 2).
    #[error(transparent)]
    BadInput(#[from] SceneError),
    /// The plugin registries could not be built (a name registered twice).
    #[error("plugins: {0}")]
    Plugins(#[from] RegistryError),
}

/// Plugins and settings; makes [`Session`]s.
#[derive(Debug, Clone)]
pub struct Planner {
    plugins: Plugins,
    /// Movement-graph settings.
    pub movement: MovementSettings,
    /// Search and shortening settings.
    pub planning: PlanSettings,
    /// World-state search settings (and the scene graph's).
    pub states: StateSettings,
    /// How a scene becomes obstacles (the virtual bounds of an open scene).
    pub geometry: WorldGeometrySettings,
}

impl Planner {
    /// A planner with these plugins and default settings.
    pub fn new(plugins: Plugins) -> Self {
        Self {
            plugins,
            movement: MovementSettings::default(),
            planning: PlanSettings::default(),
            states: StateSettings::default(),
            geometry: WorldGeometrySettings::default(),
        }
    }

    /// A planner with the built-in plugins ([`Plugins::builtin`]).
    pub fn builtin() -> Result<Self, Error> {
        Ok(Self::new(Plugins::builtin()?))
    }

    /// The plugins.
    pub fn plugins(&self) -> &Plugins {
        &self.plugins
    }

    /// Reads and validates a scene file (start and goal checked for
    /// collisions) and its knowledge.
    pub fn load(&self, path: &Path) -> Result<Session<'_>, Error> {
        self.load_with_limits(path, &LimitOverrides::default())
    }

    /// [`Planner::load`] with resource limits raised (or lowered) over the
    /// scene's own `limits` block (the command line's `--limit`).
    pub fn load_with_limits(&self, path: &Path, limits: &LimitOverrides) -> Result<Session<'_>, Error> {
        let options = LoadOptions { subsystems: &self.plugins.subsystems, check_positions: true };
        self.session(load_scene_with_limits(path, &options, limits)?)
    }

    /// Prepares `scene`'s map for many queries: builds its movement graph
    /// once ([`PreparedMap::plan`] then answers each query). Only
    /// movement-only scenes (without knowledge) can be prepared; a scene
    /// with knowledge is bad input saying so (see [`Session::prepare`] for
    /// `--method geometric`).
    pub fn prepare(&self, scene: &Scene) -> Result<PreparedMap, Error> {
        if scene.knowledge.is_some() {
            return Err(not_preparable(scene, Method::Full).into());
        }
        let mut cap = self.states.max_graph_nodes;
        if scene.limits.max_graph_nodes != DEFAULT_MAX_GRAPH_NODES {
            cap = scene.limits.max_graph_nodes;
        }
        Ok(PreparedMap::build(scene.clone(), &self.prepare_settings(cap), Use::Queries))
    }

    /// The settings of this planner's prepared maps, with a node cap.
    fn prepare_settings(&self, max_graph_nodes: usize) -> PrepareSettings<'_> {
        PrepareSettings {
            movement: &self.movement,
            planning: &self.planning,
            geometry: &self.geometry,
            max_graph_nodes,
        }
    }

    /// A session on an already validated scene: reads its knowledge and
    /// checks that every record's plugin is registered.
    pub fn session(&self, scene: Scene) -> Result<Session<'_>, Error> {
        let knowledge = match &scene.knowledge {
            None => None,
            Some(source) => {
                let mut k = load_knowledge(source, &scene.source)?;
                k.check_plugins(&self.plugins.actions)?;
                crate::action_models::resolve_action_models(&mut k, &self.plugins.models)?;
                Some(k)
            }
        };
        let mut capabilities: Vec<&'static str> = Vec::new();
        for (i, name) in scene.robot.subsystems.iter().enumerate() {
            let s = self.plugins.subsystems.create(name).map_err(|e| {
                SceneError::new(&scene.source, format!("robot.subsystems[{i}]"), e.to_string())
            })?;
            capabilities.extend(s.capabilities());
        }
        capabilities.sort_unstable();
        capabilities.dedup();
        Ok(Session { planner: self, scene, knowledge, capabilities })
    }
}

/// One scene with its knowledge, loaded once.
#[derive(Debug, Clone)]
pub struct Session<'p> {
    planner: &'p Planner,
    scene: Scene,
    knowledge: Option<Knowledge>,
    capabilities: Vec<&'static str>,
}

/// A built graph with its world geometry.
#[derive(Debug, Clone)]
pub struct Built {
    /// Obstacles of the initial state.
    pub world: WorldGeometry,
    /// The layered graph.
    pub graph: ActionGraph,
    /// `obstacles[k]` is the obstacle set of layer `k`.
    pub obstacles: Vec<ObstacleSet>,
    /// `world_states[k]` is the world state of layer `k` (empty for the
    /// movement graph alone).
    pub world_states: Vec<WorldState>,
    /// What the search over world states found (reported for Chapter 3
    /// knowledge).
    pub states: Option<StatesInfo>,
    /// The knowledge kind the graph was built from, if any.
    pub kind: Option<KnowledgeKind>,
    /// From the parsed scene (map decoded, knowledge read) to the finished graph.
    pub build_time: Duration,
}

/// A planned scene.
#[derive(Debug, Clone)]
pub struct Planned {
    /// The graph.
    pub built: Built,
    /// One strategy per goal-satisfying world state (strategy 1: the initial one).
    pub strategies: Vec<Strategy>,
    /// The id of the cheapest feasible strategy.
    pub best: Option<usize>,
    /// Associated actions that got no execution position, with the reason.
    pub warnings: Vec<String>,
    /// Time of the search and shortening.
    pub plan_time: Duration,
}

impl Session<'_> {
    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The knowledge, lowered into the one action model.
    pub fn knowledge(&self) -> Option<&Knowledge> {
        self.knowledge.as_ref()
    }

    /// The capabilities of the robot's subsystems (each once, sorted).
    pub fn capabilities(&self) -> &[&'static str] {
        &self.capabilities
    }

    /// The world-state search settings in force: the planner's, with the
    /// scene's `limits` (`max_world_states`, `max_graph_nodes`) where the
    /// scene (or `--limit`) sets them to other than their defaults.
    pub fn states(&self) -> StateSettings {
        let mut s = self.planner.states.clone();
        let l = &self.scene.limits;
        if l.max_world_states != DEFAULT_MAX_WORLD_STATES {
            s.max_world_states = l.max_world_states;
        }
        if l.max_graph_nodes != DEFAULT_MAX_GRAPH_NODES {
            s.max_graph_nodes = l.max_graph_nodes;
        }
        s
    }

    /// Builds the graph of `method`. Without knowledge the robot only
    /// moves, so every method builds the movement graph (a prepared map
    /// with the scene's own start and goal linked, see [`PreparedMap`]).
    pub fn build(&self, method: Method) -> Result<Built, Error> {
        let scene = &self.scene;
        let t0 = Instant::now();
        let knowledge = self.knowledge.as_ref().filter(|_| method != Method::Geometric);
        let Some(knowledge) = knowledge else {
            let once = PreparedMap::build(scene.clone(), &self.prepare_settings(), Use::OneShot);
            let mut built = once.into_graph(scene.robot.pose, scene.task.goal.position)?;
            built.build_time = t0.elapsed();
            return Ok(built);
        };
        let world = WorldGeometry::new(scene, &self.planner.geometry);
        let states = self.states();
        let input = BuildInput {
            scene,
            world: &world,
            knowledge,
            plugins: &self.planner.plugins.actions,
            capabilities: self.capabilities.clone(),
            settings: &self.planner.movement,
            states: &states,
        };
        let ActionBuild { graph, obstacles, world_states, info } =
            build_action_graph(&input, method).map_err(|e: BuildError| e.to_scene_error(scene))?;
        let states = (knowledge.kind == KnowledgeKind::Relational).then_some(info);
        let build_time = t0.elapsed();
        Ok(Built { world, graph, obstacles, world_states, states, kind: Some(knowledge.kind), build_time })
    }

    /// The scene's map prepared for many queries ([`PreparedMap`]) under
    /// `method`: only movement-only graphs can be prepared (a scene without
    /// knowledge, or any scene under [`Method::Geometric`]); otherwise bad
    /// input saying so.
    pub fn prepare(&self, method: Method) -> Result<PreparedMap, Error> {
        if self.knowledge.is_some() && method != Method::Geometric {
            return Err(not_preparable(&self.scene, method).into());
        }
        Ok(PreparedMap::build(self.scene.clone(), &self.prepare_settings(), Use::Queries))
    }

    /// [`Session::prepare`] with the movement graph saved in `bytes` (read
    /// from `file`, written by `graph --save`) instead of a build: the file
    /// is checked against the scene's map hash, and no graph is built.
    pub fn prepare_saved(&self, method: Method, bytes: &[u8], file: &Path) -> Result<PreparedMap, Error> {
        if self.knowledge.is_some() && method != Method::Geometric {
            return Err(not_preparable(&self.scene, method).into());
        }
        PreparedMap::load(self.scene.clone(), &self.prepare_settings(), bytes, file)
    }

    /// The settings of this session's prepared maps.
    fn prepare_settings(&self) -> PrepareSettings<'_> {
        self.planner.prepare_settings(self.states().max_graph_nodes)
    }

    /// Builds and plans: strategy 1 is the initial layer (feasible only
    /// when `W_0` satisfies the goal), then one per other goal-satisfying
    /// world state, each the cheapest way into that state (and to the goal
    /// position, when there is one); `state_changes` are the state's
    /// differences from `W_0`. A movement-only plan is a [`PreparedMap`]
    /// queried once with the scene's start and goal.
    pub fn plan(&self, method: Method) -> Result<Planned, Error> {
        let built = self.build(method)?;
        Ok(plan_built(built, &self.scene, &self.planner.planning, None))
    }

    /// The HRI setup of the scene (people, reliability models, grid).
    pub fn hri(&self) -> Result<HriSetup, Error> {
        HriSetup::new(&self.scene, &self.planner.plugins.models)
            .map_err(|e| Error::BadInput(SceneError::new(e.file, e.field, e.message)))
    }

    /// Runs the approaching-people loop in simulation (`seed` overrides the
    /// knowledge's noise seed).
    pub fn approach(&self, setup: &HriSetup, seed: Option<u64>) -> ApproachReport {
        let s = &self.scene;
        actgraph_hri::run_approach(&s.name, setup, s.robot.pose, &s.robot.footprint, seed)
    }
}

/// Plans every strategy of a built graph (the search and shortening);
/// shared by [`Session::plan`] and [`PreparedMap::plan`], so both answer
/// the same graph the same way. `prepared`: the planning structures of the
/// graph `built.graph` extends (a prepared map's, for a query without
/// changes), which give the same strategies as building them anew.
pub(crate) fn plan_built(
    built: Built,
    scene: &Scene,
    planning: &PlanSettings,
    prepared: Option<&PreparedGraph>,
) -> Planned {
    let t0 = Instant::now();
    let sets: Vec<&ObstacleSet> = built.obstacles.iter().collect();
    let fp = &scene.robot.footprint;
    let mut strategies = match prepared {
        Some(p) => plan_strategies_prepared(p, &built.graph, &sets, fp, planning),
        None => plan_strategies(&built.graph, &sets, fp, planning),
    };
    if let Some(w0) = built.world_states.first() {
        let goal = &scene.task.goal;
        strategies.retain(|s| s.layer == 0 || built.world_states[s.layer as usize].satisfies_goal(goal));
        for (i, s) in strategies.iter_mut().enumerate() {
            s.id = i + 1;
            s.state_changes = built.world_states[s.layer as usize].changes_from(w0);
        }
    }
    let best = best_strategy(&strategies);
    let plan_time = t0.elapsed();
    let warnings = warnings(&built.graph);
    Planned { built, strategies, best, warnings, plan_time }
}

/// Why a scene's map cannot be prepared under `method`.
fn not_preparable(scene: &Scene, method: Method) -> SceneError {
    SceneError::new(
        &scene.source,
        "knowledge",
        format!(
            "a prepared map (--queries, --graph, --save) answers movement-only graphs, and this scene has \
             knowledge whose {} layers depend on the start; use --method geometric, or plan it without preparing",
            method.name()
        ),
    )
}

/// One line per associated action of the graph that has no execution
/// position: which action, where, and why.
pub fn warnings(g: &ActionGraph) -> Vec<String> {
    let mut out = Vec::new();
    for l in &g.layers {
        for a in l.actions.iter().filter(|a| a.positions == 0) {
            let why = if a.rejected == 0 {
                "its plugin gave no execution pose".to_string()
            } else {
                format!(
                    "all {} candidate execution poses were rejected (the footprint does not fit there or no movement node can be reached)",
                    a.rejected
                )
            };
            out.push(format!("{} (layer {}): no execution position: {why}", a.binding_text(), l.index));
        }
    }
    out
}
