//! Loading a scene for a command, with every error turned into exit 2.

use crate::exit::CliError;
use actgraph_scene::{LoadOptions, Scene, SubsystemRegistry, load_scene};
use std::path::Path;

/// The registry of linked subsystem plugins.
pub(crate) fn subsystems() -> Result<SubsystemRegistry, CliError> {
    SubsystemRegistry::from_inventory().map_err(|e| CliError::Other(format!("plugin registry: {e}")))
}

/// Loads and validates a scene (start and goal checked for collisions).
pub(crate) fn load(path: &Path) -> Result<Scene, CliError> {
    let registry = subsystems()?;
    let scene = load_scene(path, &LoadOptions { subsystems: &registry, check_positions: true })?;
    // the knowledge is read and checked against the linked action plugins up
    // front, so a wrong file is exit 2 whatever the command
    actgraph_planner::scene_knowledge(&scene).map_err(crate::commands::common::pipeline_error)?;
    Ok(scene)
}
