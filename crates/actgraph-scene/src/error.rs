//! Errors of scene loading: always naming the file and the field or line.

use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a scene (or a file it refers to) cannot be used. Displayed as
/// `FILE: FIELD: what is wrong`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}: {}{}", file.display(), if field.is_empty() { String::new() } else { format!("{field}: ") }, message)]
pub struct SceneError {
    /// The file that is wrong (the scene, a map YAML, a map image, a knowledge file).
    pub file: PathBuf,
    /// The field path (`objects[2].shape`) or `line L column C`; may be empty.
    pub field: String,
    /// What is wrong, lower case, no trailing dot.
    pub message: String,
}

impl SceneError {
    /// An error about `field` of `file`.
    pub fn new(file: impl AsRef<Path>, field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { file: file.as_ref().to_path_buf(), field: field.into(), message: message.into() }
    }
}
