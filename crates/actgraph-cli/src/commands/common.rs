//! What `plan` and `graph` share.

use crate::exit::CliError;

/// Writes a figure (SVG or PNG bytes) atomically; a failure is exit 1
/// naming the file.
pub(crate) fn write_figure(path: &std::path::Path, bytes: &[u8]) -> Result<(), CliError> {
    actgraph_render::write_atomically(path, bytes)
        .map_err(|e| CliError::Other(format!("{}: cannot write the figure: {e}", path.display())))
}

/// A pipeline error as bad input naming the scene file.
pub(crate) fn pipeline_error(scene: &actgraph_scene::Scene, e: actgraph_planner::PipelineError) -> CliError {
    CliError::BadInput(format!("{}: knowledge: {e}", scene.source.display()))
}
