//! The knowledge crate's error type.

use actgraph_scene::SceneError;
use actgraph_scene::registry::RegistryError;
use std::path::PathBuf;

/// Why knowledge cannot be loaded or used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KnowledgeError {
    /// The knowledge file is unreadable or wrong (names the file and the field).
    #[error(transparent)]
    Invalid(#[from] SceneError),
    /// A record names an action plugin that is not registered.
    #[error("{}: {field}: {source}", file.display())]
    Plugin {
        /// The knowledge file (the scene file for inline knowledge).
        file: PathBuf,
        /// The record's field (`actions[2]`).
        field: String,
        /// What the registry said.
        source: RegistryError,
    },
}

impl KnowledgeError {
    /// The error as a [`SceneError`] naming the file and the field (for
    /// the command line's one-line messages and exit code 2).
    pub fn to_scene_error(&self) -> SceneError {
        match self {
            KnowledgeError::Invalid(e) => e.clone(),
            KnowledgeError::Plugin { file, field, source } => {
                SceneError::new(file, field, source.to_string())
            }
        }
    }
}
