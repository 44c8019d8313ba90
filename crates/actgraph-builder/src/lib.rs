//! Builds actgraph's graphs: the movement action possibility graph of a
//! world state (GVD considering obstacle shapes, valid nodes for the
//! footprint, simplification, Delaunay shortcuts; Fig. 2.3) and the layered
//! action graph `G*` the planners search, for every knowledge kind, by one
//! builder ([`layered`]).
//!
//! Depends on geometry, scene, knowledge and hri (the field of an action's
//! target people, for actions with an action model); must not depend on
//! planners, rendering or the command line.

pub mod action_model;
pub mod build;
pub mod graph;
pub mod layered;
pub mod method;
pub mod movement;
pub mod refine;
pub mod settings;

pub use action_model::{ActionModelSettings, ModelUse};
pub use build::{build_geometric, geometric_base, link_geometric, link_geometric_near};
pub use graph::{
    ARRIVAL, ActionGraph, Edge, EdgeKind, EdgeReliability, Layer, LayerAction, MOVEMENT, Node, NodeId,
    NodeKind, ReplacedObject,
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
pub use settings::{MapGvd, MovementSettings};
