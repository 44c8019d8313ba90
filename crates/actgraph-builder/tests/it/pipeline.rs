//! What the tests need of the application layer, from the builder and the
//! planner alone (the facade crate sits above the builder): a scene's
//! knowledge with the linked action plugins, the robot's capabilities, and
//! build + plan.

use actgraph_builder::{
    ActionGraph, BuildInput, Method, MovementSettings, StateSettings, build_action_graph, build_geometric,
};
use actgraph_geometry::ObstacleSet;
use actgraph_knowledge::{ActionRegistry, Knowledge, load_knowledge};
use actgraph_planner::{PlanSettings, Strategy, best_strategy, plan_strategies};
use actgraph_scene::{Scene, SubsystemRegistry, WorldGeometry, WorldGeometrySettings};

/// The scene's knowledge, checked against the linked action plugins, with
/// the registry (None without knowledge).
pub(crate) fn scene_knowledge(scene: &Scene) -> Result<Option<(Knowledge, ActionRegistry)>, String> {
    let Some(source) = &scene.knowledge else { return Ok(None) };
    let knowledge = load_knowledge(source, &scene.source).map_err(|e| e.to_string())?;
    let plugins = ActionRegistry::from_inventory().map_err(|e| e.to_string())?;
    knowledge.check_plugins(&plugins).map_err(|e| e.to_string())?;
    Ok(Some((knowledge, plugins)))
}

/// The capabilities of the robot's subsystems (each once).
pub(crate) fn robot_capabilities(scene: &Scene) -> Result<Vec<&'static str>, String> {
    let registry = SubsystemRegistry::from_inventory().map_err(|e| e.to_string())?;
    let mut caps: Vec<&'static str> = Vec::new();
    for name in &scene.robot.subsystems {
        caps.extend(registry.create(name).map_err(|e| e.to_string())?.capabilities());
    }
    caps.sort_unstable();
    caps.dedup();
    Ok(caps)
}

/// A built graph with its geometry.
pub(crate) struct Built {
    pub(crate) world: WorldGeometry,
    pub(crate) graph: ActionGraph,
}

/// A planned scene.
pub(crate) struct Planned {
    pub(crate) built: Built,
    pub(crate) strategies: Vec<Strategy>,
    pub(crate) best: Option<usize>,
}

/// Builds the graph of `method` and plans every strategy.
pub(crate) fn plan_scene(
    scene: &Scene,
    method: Method,
    movement: &MovementSettings,
    planning: &PlanSettings,
) -> Result<Planned, String> {
    let world = WorldGeometry::new(scene, &WorldGeometrySettings::default());
    let knowledge = if method == Method::Geometric { None } else { scene_knowledge(scene)? };
    let (graph, obstacles) = match &knowledge {
        None => (build_geometric(scene, &world, movement), vec![world.initial().clone()]),
        Some((knowledge, plugins)) => {
            let input = BuildInput {
                scene,
                world: &world,
                knowledge,
                plugins,
                capabilities: robot_capabilities(scene)?,
                settings: movement,
                states: &StateSettings::default(),
            };
            let b = build_action_graph(&input, method).map_err(|e| e.to_string())?;
            (b.graph, b.obstacles)
        }
    };
    let sets: Vec<&ObstacleSet> = obstacles.iter().collect();
    let strategies = plan_strategies(&graph, &sets, &scene.robot.footprint, planning);
    let best = best_strategy(&strategies);
    Ok(Planned { built: Built { world, graph }, strategies, best })
}
