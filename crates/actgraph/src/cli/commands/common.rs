//! What `plan` and `graph` share.

use crate::cli::exit::CliError;

/// Writes a figure (SVG or PNG bytes) atomically; a failure is exit 1
/// naming the file.
pub(crate) fn write_figure(path: &std::path::Path, bytes: &[u8]) -> Result<(), CliError> {
    actgraph_render::write_atomically(path, bytes)
        .map_err(|e| CliError::Other(format!("{}: cannot write the figure: {e}", path.display())))
}

/// Writes an exported file atomically; a failure is exit 1 naming the file.
pub(crate) fn write_file(path: &std::path::Path, bytes: &[u8]) -> Result<(), CliError> {
    actgraph_render::write_atomically(path, bytes)
        .map_err(|e| CliError::Other(format!("{}: cannot write the file: {e}", path.display())))
}
