//! Errors of the HRI crate.

use std::path::PathBuf;

/// Bad HRI input: names the file and the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {field}: {message}", file.display())]
pub struct HriError {
    /// The file (scene or HRI knowledge) the problem is in.
    pub file: PathBuf,
    /// The field, dotted (`models.image.params.expression`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl HriError {
    /// An error for `file`, `field`.
    pub fn new(file: impl Into<PathBuf>, field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { file: file.into(), field: field.into(), message: message.into() }
    }
}
