//! Loading a scene for a command, with every error turned into exit 2.

use crate::cli::exit::CliError;
use crate::{Planner, Session};
use actgraph_scene::LimitOverrides;
use std::path::Path;

/// A command's scene file and its `--limit NAME=VALUE` overrides.
pub(crate) struct Input<'a> {
    /// The scene file.
    pub(crate) path: &'a Path,
    /// The `--limit` assignments, in order (a later one wins).
    pub(crate) limits: &'a [String],
}

/// Loads and validates a scene (start and goal checked for collisions,
/// the limits of its `limits` block with the `--limit` overrides) and its
/// knowledge, checked against the plugins, so a wrong file is exit 2
/// whatever the command.
pub(crate) fn load<'p>(planner: &'p Planner, input: &Input<'_>) -> Result<Session<'p>, CliError> {
    let mut overrides = LimitOverrides::default();
    for a in input.limits {
        overrides.set_assignment(a).map_err(|e| CliError::BadInput(format!("--limit: {e}")))?;
    }
    planner.load_with_limits(input.path, &overrides).map_err(CliError::from)
}
