//! **actgraph-export**: actgraph's graphs and plans in the formats of the
//! robot's own stack (`docs/ecosystem.md`):
//!
//! * [`nav2`]: the action graph, or one strategy's route, as a Nav2 Route
//!   Server graph (GeoJSON), action edges as edges with `operations`;
//! * [`recording`]: a Foxglove MCAP recording of the scene's objects per
//!   layer, the graph, the plan, the potential field and the frames
//!   (`foxglove.SceneUpdate`, `foxglove.Grid`, `foxglove.PosesInFrame`,
//!   `foxglove.FrameTransform`), and of an approach run over time;
//! * [`pddl`]: the symbolic side of Chapter 3 knowledge as a PDDL domain
//!   and problem, for a classical planner to check the WDAG against.
//!
//! Every exporter returns the bytes or text of the file; writing them
//! (atomically) is the caller's. Frames and units follow REP 103 / REP 105:
//! metres, radians, seconds, x forward / y left, everything in `map`.
//!
//! Layer rule: this crate reads what the library crates produce (scene,
//! knowledge, action graph, strategies, field); it must not depend on
//! render, the facade or the command line, and nothing but the facade
//! depends on it.

pub mod nav2;
pub mod pddl;
pub mod recording;

/// Why an export cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    /// The input cannot be exported in this format (names the field and
    /// what is wrong: no goal, knowledge of the wrong chapter).
    #[error("{field}: {message}")]
    BadInput {
        /// The scene field at fault (`task.goal`, `knowledge`).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// There is no route to export (no feasible strategy).
    #[error("no route: {0}")]
    NoRoute(String),
    /// The MCAP writer failed.
    #[error("mcap: {0}")]
    Mcap(String),
}

impl ExportError {
    pub(crate) fn bad(field: impl Into<String>, message: impl Into<String>) -> Self {
        ExportError::BadInput { field: field.into(), message: message.into() }
    }
}
