//! The whole job for one scene: obstacles, graph for a method, strategies,
//! best plan, with the timings the reports give. Used by the command line,
//! the xtask and the benchmarks so they all measure the same thing.
//!
//! Which graph a scene gets depends on its knowledge and the method:
//!
//! | knowledge | `full` | `prior-only` | `geometric` | `association`, `namo` |
//! |---|---|---|---|---|
//! | none | movement | movement | movement | movement |
//! | Chapter 2 (ASTRON) | prior + posterior layers | prior layer | movement | Com. 1.2 / 2.1 |
//! | Chapter 3 (WDAG, [`is_wdag_source`]) | the WDAG (Algorithm 4) | the WDAG bounded to `W_0` | movement | refused (bad input) |

use crate::strategy::{PlanSettings, Strategy, best_strategy, plan_strategies};
use actgraph_builder::wdag::ARRIVAL;
use actgraph_builder::{
    ActionGraph, ActionInput, Method, MovementSettings, WdagInfo, WdagInput, WdagSettings,
    build_action_graph, build_geometric, build_wdag,
};
use actgraph_geometry::ObstacleSet;
use actgraph_knowledge::wdag::{ActionKind, WdagKnowledge, is_wdag_source};
use actgraph_knowledge::{ActionRegistry, Knowledge, load_knowledge, load_wdag_knowledge};
use actgraph_scene::{Scene, SceneError, SubsystemRegistry, WorldGeometry, WorldGeometryOptions};
use std::time::{Duration, Instant};

/// Why a scene cannot be planned.
#[derive(Debug, Clone, PartialEq)]
pub enum PipelineError {
    /// The knowledge file is unreadable or wrong, or names an action plugin
    /// that is not linked (names the file and the field).
    Knowledge(SceneError),
    /// The plugin registries could not be built (a name registered twice).
    Plugins(String),
}

impl std::fmt::Display for PipelineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PipelineError::Knowledge(e) => write!(f, "{e}"),
            PipelineError::Plugins(m) => write!(f, "plugins: {m}"),
        }
    }
}

impl From<SceneError> for PipelineError {
    fn from(e: SceneError) -> Self {
        PipelineError::Knowledge(e)
    }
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
    /// From the parsed scene (map decoded, knowledge read) to the finished graph.
    pub build_time: Duration,
    /// What the WDAG construction found (WDAG knowledge only).
    pub wdag: Option<WdagInfo>,
}

/// A planned scene.
#[derive(Debug, Clone)]
pub struct Planned {
    /// The graph.
    pub built: Built,
    /// One strategy per layer.
    pub strategies: Vec<Strategy>,
    /// The cheapest feasible strategy.
    pub best: Option<usize>,
    /// Time of the search and shortening.
    pub plan_time: Duration,
}

/// The scene's knowledge, loaded and checked against the linked action
/// plugins, with the registry; None when the scene has no knowledge or
/// WDAG knowledge (which is loaded and checked by [`scene_wdag_knowledge`]).
pub fn scene_knowledge(scene: &Scene) -> Result<Option<(Knowledge, ActionRegistry)>, PipelineError> {
    let Some(source) = &scene.knowledge else { return Ok(None) };
    if is_wdag_source(source) {
        // checked here too, so a bad WDAG file is reported wherever the knowledge is checked
        scene_wdag_knowledge(scene)?;
        return Ok(None);
    }
    let knowledge = load_knowledge(source, &scene.source)?;
    let plugins = ActionRegistry::from_inventory().map_err(PipelineError::Plugins)?;
    knowledge.check_plugins(&plugins)?;
    Ok(Some((knowledge, plugins)))
}

/// The scene's WDAG knowledge (Chapter 3) with the registry, checked so
/// every action and prohibition record has a linked plugin of its label;
/// None when the scene has no knowledge or Chapter 2 knowledge.
pub fn scene_wdag_knowledge(scene: &Scene) -> Result<Option<(WdagKnowledge, ActionRegistry)>, PipelineError> {
    let Some(source) = &scene.knowledge else { return Ok(None) };
    if !is_wdag_source(source) {
        return Ok(None);
    }
    let knowledge = load_wdag_knowledge(source, &scene.source)?;
    let plugins = ActionRegistry::from_inventory().map_err(PipelineError::Plugins)?;
    for (i, a) in knowledge.actions.iter().enumerate() {
        if a.kind != ActionKind::Movement
            && let Err(e) = plugins.get(&a.label)
        {
            return Err(SceneError::new(&knowledge.file, format!("actions[{i}].label"), e).into());
        }
    }
    Ok(Some((knowledge, plugins)))
}

/// The capabilities of the robot's subsystems (each offered once).
pub fn robot_capabilities(scene: &Scene) -> Result<Vec<&'static str>, PipelineError> {
    let registry = SubsystemRegistry::from_inventory().map_err(|e| PipelineError::Plugins(e.to_string()))?;
    let mut caps: Vec<&'static str> = Vec::new();
    for name in &scene.robot.subsystems {
        let s = registry.create(name).map_err(PipelineError::Plugins)?;
        caps.extend(s.capabilities());
    }
    caps.sort_unstable();
    caps.dedup();
    Ok(caps)
}

/// Builds the graph of `method`. Without knowledge the robot only moves,
/// so every method builds the movement graph.
pub fn build(scene: &Scene, method: Method, settings: &MovementSettings) -> Result<Built, PipelineError> {
    build_with(scene, method, settings, &WdagSettings::default())
}

/// [`build`] with WDAG settings (used when the scene's knowledge is WDAG
/// knowledge; see the module documentation for what each method builds).
pub fn build_with(
    scene: &Scene,
    method: Method,
    settings: &MovementSettings,
    wdag: &WdagSettings,
) -> Result<Built, PipelineError> {
    if method != Method::Geometric
        && let Some((knowledge, plugins)) = scene_wdag_knowledge(scene)?
    {
        let bounded;
        let wdag = match method {
            Method::Full => wdag,
            Method::PriorOnly => {
                bounded = WdagSettings { max_world_states: 1, ..wdag.clone() };
                &bounded
            }
            _ => {
                return Err(PipelineError::Knowledge(SceneError::new(
                    &scene.source,
                    "knowledge",
                    format!(
                        "method '{}' is a Chapter 2 comparison; WDAG knowledge plans with 'full', 'prior-only' or 'geometric'",
                        method.name()
                    ),
                )));
            }
        };
        let t0 = Instant::now();
        let world = WorldGeometry::new(scene, &WorldGeometryOptions::default());
        let input =
            WdagInput { scene, world: &world, knowledge: &knowledge, plugins: &plugins, settings, wdag };
        let b = build_wdag(&input).map_err(PipelineError::Plugins)?;
        return Ok(Built {
            world,
            graph: b.graph,
            obstacles: b.obstacles,
            build_time: t0.elapsed(),
            wdag: Some(b.info),
        });
    }
    let knowledge = if method == Method::Geometric { None } else { scene_knowledge(scene)? };
    let capabilities = robot_capabilities(scene)?;
    let t0 = Instant::now();
    let world = WorldGeometry::new(scene, &WorldGeometryOptions::default());
    let (graph, obstacles) = match &knowledge {
        None => (build_geometric(scene, &world, settings), vec![world.initial().clone()]),
        Some((knowledge, plugins)) => {
            let input = ActionInput { scene, world: &world, knowledge, plugins, capabilities, settings };
            let b = build_action_graph(&input, method).map_err(PipelineError::Plugins)?;
            (b.graph, b.obstacles)
        }
    };
    Ok(Built { world, graph, obstacles, build_time: t0.elapsed(), wdag: None })
}

/// Builds and plans.
pub fn plan_scene(
    scene: &Scene,
    method: Method,
    movement: &MovementSettings,
    planning: &PlanSettings,
) -> Result<Planned, PipelineError> {
    plan_scene_with(scene, method, movement, planning, &WdagSettings::default())
}

/// [`plan_scene`] with WDAG settings. For a WDAG the strategies are the
/// initial layer's (strategy 1, feasible only when `W_0` satisfies the
/// goal) and one per other goal-satisfying world state, each the cheapest
/// way into that state (and to the goal position, when there is one);
/// `state_changes` are the state's differences from `W_0`.
pub fn plan_scene_with(
    scene: &Scene,
    method: Method,
    movement: &MovementSettings,
    planning: &PlanSettings,
    wdag: &WdagSettings,
) -> Result<Planned, PipelineError> {
    let built = build_with(scene, method, movement, wdag)?;
    let t0 = Instant::now();
    let sets: Vec<&ObstacleSet> = built.obstacles.iter().collect();
    let mut strategies = plan_strategies(&built.graph, &sets, &scene.robot.footprint, planning);
    if let Some(info) = &built.wdag {
        strategies.retain(|s| s.layer == 0 || info.goal_layers.contains(&s.layer));
        for (i, s) in strategies.iter_mut().enumerate() {
            s.id = i + 1;
            s.state_changes = info.states[s.layer as usize].changes.clone();
            s.steps.retain(|st| st.action != ARRIVAL);
        }
    }
    let best = best_strategy(&strategies);
    let plan_time = t0.elapsed();
    Ok(Planned { built, strategies, best, plan_time })
}
