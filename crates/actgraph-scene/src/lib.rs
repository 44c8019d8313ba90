//! The scene model of actgraph: scene files (JSON or YAML, see
//! `docs/formats.md` and the contract), ROS map_server occupancy maps, the
//! robot with its subsystem plugins, and the obstacle set of a world state.
//!
//! Loading validates everything a later stage relies on and reports bad
//! input as a [`SceneError`] naming the file and the field. It never panics
//! on user input.
//!
//! This crate depends on `actgraph-geometry` only; it must not know about
//! knowledge, actions, graphs, planners or the command line.

pub mod error;
pub mod limits;
pub mod load;
pub mod model;
pub mod raw;
pub mod registry;
pub mod ros_map;
pub mod scene_graph;
pub mod subsystem;
pub mod world;

pub use error::SceneError;
pub use limits::{LimitOverrides, Limits};
pub use load::{
    LoadOptions, load_scene, load_scene_with_limits, parse_scene_str, parse_scene_str_with_limits,
};
pub use model::{
    DeclaredState, Goal, GoalState, HriSettings, KnowledgeSource, Object, Relation, Robot, Scene, Task,
};
pub use registry::{Registration, Registry, RegistryError};
pub use scene_graph::{SceneGraphSettings, StateSet, WorldModel, WorldState};
pub use subsystem::{Subsystem, SubsystemRegistration, SubsystemRegistry};
pub use world::{WorldGeometry, WorldGeometrySettings};

/// Re-exported so plugin crates need only this crate to register subsystems.
pub use inventory;
