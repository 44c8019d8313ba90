//! Errors of geometric validation.

use thiserror::Error;

/// Why a shape, footprint or grid is not acceptable.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A number is NaN or infinite.
    #[error("{what} must be a finite number, got {value}")]
    NonFinite {
        /// What the number is.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A size is zero or negative.
    #[error("{what} must be positive, got {value}")]
    NonPositive {
        /// What the number is.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A polygon has too few vertices, no area, or crosses itself.
    #[error("degenerate polygon: {reason}")]
    DegeneratePolygon {
        /// What is wrong with it.
        reason: String,
    },
    /// A grid's cell array does not match its size.
    #[error("grid has {cells} cells but {width} x {height} were declared")]
    GridSize {
        /// Declared width.
        width: usize,
        /// Declared height.
        height: usize,
        /// Number of cells given.
        cells: usize,
    },
}
