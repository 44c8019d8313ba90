//! The whole job for one scene: obstacles, graph for a method, strategies,
//! best plan, with the timings the reports give. Used by the command line,
//! the xtask and the benchmarks so they all measure the same thing.

use crate::strategy::{PlanSettings, Strategy, best_strategy, plan_strategies};
use actgraph_builder::{ActionGraph, ActionInput, Method, MovementSettings, build_action_graph, build_geometric};
use actgraph_geometry::ObstacleSet;
use actgraph_knowledge::{ActionRegistry, Knowledge, load_knowledge};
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
/// plugins, with the registry; None when the scene has no knowledge.
pub fn scene_knowledge(scene: &Scene) -> Result<Option<(Knowledge, ActionRegistry)>, PipelineError> {
    let Some(source) = &scene.knowledge else { return Ok(None) };
    let knowledge = load_knowledge(source, &scene.source)?;
    let plugins = ActionRegistry::from_inventory().map_err(PipelineError::Plugins)?;
    knowledge.check_plugins(&plugins)?;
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
    Ok(Built { world, graph, obstacles, build_time: t0.elapsed() })
}

/// Builds and plans.
pub fn plan_scene(
    scene: &Scene,
    method: Method,
    movement: &MovementSettings,
    planning: &PlanSettings,
) -> Result<Planned, PipelineError> {
    let built = build(scene, method, movement)?;
    let t0 = Instant::now();
    let sets: Vec<&ObstacleSet> = built.obstacles.iter().collect();
    let strategies = plan_strategies(&built.graph, &sets, &scene.robot.footprint, planning);
    let best = best_strategy(&strategies);
    let plan_time = t0.elapsed();
    Ok(Planned { built, strategies, best, plan_time })
}
