//! Builds actgraph's graphs: the movement action possibility graph of a
//! world state (GVD considering obstacle shapes, valid nodes for the
//! footprint, simplification, Delaunay shortcuts; Fig. 2.3) and the layered
//! action graph `G*` the planners search, for every knowledge kind, by one
//! builder ([`layered`]).
//!
//! Depends on geometry, scene and knowledge; must not depend on planners,
//! hri, rendering or the command line.

pub mod build;
pub mod graph;
pub mod layered;
pub mod method;
pub mod movement;
pub mod refine;
pub mod settings;

pub use build::build_geometric;
pub use graph::{
    ARRIVAL, ActionGraph, Edge, EdgeKind, Layer, LayerAction, MOVEMENT, Node, NodeId, NodeKind,
    ReplacedObject,
};
pub use layered::{
    ActionBuild, BuildError, BuildInput, DEFAULT_MAX_WORLD_STATES, SearchReport, StateInfo, StateSearch,
    StateSettings, StatesInfo, StopReason, build_action_graph,
};
pub use method::Method;
pub use movement::{MovementGraph, build_movement_graph};
pub use refine::{
    Kept, RefineError, RefineProblem, RefineSettings, Refined, ReliabilityAt, StepInput, StepRefinement,
    refine_position, refine_step,
};
pub use settings::MovementSettings;
