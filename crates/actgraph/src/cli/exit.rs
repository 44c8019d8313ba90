//! Errors of the command line and their exit codes.

use std::fmt;

/// A failure of a command with its exit code.
#[derive(Debug)]
pub(crate) enum CliError {
    /// Bad input: exit 2.
    BadInput(String),
    /// Valid input but no strategy reaches the goal: exit 3.
    NoPlan(String),
    /// Anything else (an output file that cannot be written): exit 1.
    Other(String),
}

impl CliError {
    pub(crate) fn code(&self) -> i32 {
        match self {
            CliError::BadInput(_) => 2,
            CliError::NoPlan(_) => 3,
            CliError::Other(_) => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::BadInput(m) | CliError::NoPlan(m) | CliError::Other(m) => write!(f, "{m}"),
        }
    }
}

impl From<crate::Error> for CliError {
    fn from(e: crate::Error) -> Self {
        match e {
            crate::Error::BadInput(e) => CliError::BadInput(e.to_string()),
            crate::Error::Plugins(e) => CliError::Other(format!("plugins: {e}")),
        }
    }
}

impl From<actgraph_scene::SceneError> for CliError {
    fn from(e: actgraph_scene::SceneError) -> Self {
        CliError::BadInput(e.to_string())
    }
}
