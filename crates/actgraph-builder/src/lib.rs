//! Builds actgraph's graphs: the movement action possibility graph of a
//! world state (GVD considering obstacle shapes, valid nodes for the
//! footprint, simplification, Delaunay shortcuts; Fig. 2.3) and the layered
//! action graph `G*` the planners search.
//!
//! Depends on geometry, scene and knowledge; must not depend on planners,
//! hri, rendering or the command line.

pub mod actions;
pub mod build;
pub mod graph;
pub mod method;
pub mod movement;
pub mod refine;
pub mod settings;
pub mod wdag;

pub use actions::{ActionBuild, ActionInput, build_action_graph};
pub use build::build_geometric;
pub use graph::{ActionGraph, Edge, EdgeKind, Layer, LayerAction, Node, NodeId, NodeKind};
pub use method::Method;
pub use movement::{MovementGraph, build_movement_graph};
pub use refine::{RefineProblem, RefineSettings, Refined, refine_position};
pub use settings::MovementSettings;
pub use wdag::{WdagBuild, WdagInfo, WdagInput, WdagSettings, build_wdag};
