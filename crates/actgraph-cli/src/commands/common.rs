//! What `plan` and `graph` share.

use crate::exit::CliError;

/// Writes a figure (SVG or PNG bytes) atomically; a failure is exit 1
/// naming the file.
pub(crate) fn write_figure(path: &std::path::Path, bytes: &[u8]) -> Result<(), CliError> {
    actgraph_render::write_atomically(path, bytes)
        .map_err(|e| CliError::Other(format!("{}: cannot write the figure: {e}", path.display())))
}

/// A pipeline error: wrong knowledge is bad input (the message names the
/// knowledge file and field), a broken plugin registry is an internal error.
pub(crate) fn pipeline_error(e: actgraph_planner::PipelineError) -> CliError {
    match e {
        actgraph_planner::PipelineError::Knowledge(e) => CliError::BadInput(e.to_string()),
        actgraph_planner::PipelineError::Plugins(m) => CliError::Other(format!("plugin registry: {m}")),
    }
}
