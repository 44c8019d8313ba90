//! What `plan` and `graph` share: building the graph for a method, timed.

use crate::cli::Method;
use crate::exit::CliError;
use actgraph_builder::{ActionGraph, MovementSettings, build_geometric};
use actgraph_scene::{Scene, WorldGeometry, WorldGeometryOptions};
use std::time::{Duration, Instant};

/// A built graph with what planning and drawing need.
pub(crate) struct Built {
    pub(crate) world: WorldGeometry,
    pub(crate) graph: ActionGraph,
    pub(crate) build_time: Duration,
}

/// Builds the graph of `method` for a loaded scene. The time runs from the
/// parsed scene (map decoded) to the finished graph.
pub(crate) fn build(scene: &Scene, method: Method) -> Result<Built, CliError> {
    if scene.knowledge.is_some() && method != Method::Geometric {
        return Err(CliError::BadInput(format!(
            "{}: knowledge: --method {} needs the action layers, which this version does not build yet; use --method geometric",
            scene.source.display(),
            method.name()
        )));
    }
    let t0 = Instant::now();
    let world = WorldGeometry::new(scene, &WorldGeometryOptions::default());
    let graph = build_geometric(scene, &world, &MovementSettings::default());
    let build_time = t0.elapsed();
    Ok(Built { world, graph, build_time })
}

/// Writes an SVG file atomically; a failure is exit 1 naming the file.
pub(crate) fn write_svg(path: &std::path::Path, svg: &str) -> Result<(), CliError> {
    actgraph_render::write_atomically(path, svg.as_bytes())
        .map_err(|e| CliError::Other(format!("{}: cannot write the figure: {e}", path.display())))
}
