//! Loading a scene for a command, with every error turned into exit 2.

use crate::cli::exit::CliError;
use crate::{Planner, Session};
use std::path::Path;

/// Loads and validates a scene (start and goal checked for collisions) and
/// its knowledge, checked against the plugins, so a wrong file is exit 2
/// whatever the command.
pub(crate) fn load<'p>(planner: &'p Planner, path: &Path) -> Result<Session<'p>, CliError> {
    planner.load(path).map_err(CliError::from)
}
