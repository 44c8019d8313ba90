//! The whole job for one scene: obstacles, graph for a method, strategies,
//! best plan, with the timings the reports give. Used by the command line,
//! the xtask and the benchmarks so they all measure the same thing.

use crate::strategy::{PlanSettings, Strategy, best_strategy, plan_strategies};
use actgraph_builder::{ActionGraph, Method, MovementSettings, build_geometric};
use actgraph_scene::{Scene, WorldGeometry, WorldGeometryOptions};
use std::time::{Duration, Instant};

/// Why a scene cannot be planned with a method.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PipelineError {
    /// The method needs action layers that this version does not build.
    UnsupportedMethod(Method),
}

impl std::fmt::Display for PipelineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PipelineError::UnsupportedMethod(m) => write!(
                f,
                "--method {} needs the action layers, which this version does not build yet; use --method geometric",
                m.name()
            ),
        }
    }
}

/// A built graph with its world geometry.
#[derive(Debug, Clone)]
pub struct Built {
    /// Obstacles of the initial state.
    pub world: WorldGeometry,
    /// The layered graph.
    pub graph: ActionGraph,
    /// From the parsed scene (map decoded) to the finished graph.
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

/// Builds the graph of `method`. Without knowledge the robot only moves,
/// so every method builds the movement graph.
pub fn build(scene: &Scene, method: Method, settings: &MovementSettings) -> Result<Built, PipelineError> {
    if scene.knowledge.is_some() && method != Method::Geometric {
        return Err(PipelineError::UnsupportedMethod(method));
    }
    let t0 = Instant::now();
    let world = WorldGeometry::new(scene, &WorldGeometryOptions::default());
    let graph = build_geometric(scene, &world, settings);
    Ok(Built { world, graph, build_time: t0.elapsed() })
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
    let sets = [built.world.initial()];
    let strategies = plan_strategies(&built.graph, &sets, &scene.robot.footprint, planning);
    let best = best_strategy(&strategies);
    let plan_time = t0.elapsed();
    Ok(Planned { built, strategies, best, plan_time })
}
