//! **actgraph** lets a service robot plan *what to do, in which order and
//! where* in one search: an action graph whose nodes are execution
//! positions in the map and whose edges are actions; actions that change
//! the world lead into layers built for the predicted world.
//!
//! This crate is the front door, the one dependency a user adds:
//!
//! * [`Plugins`]: the subsystem, action and reliability-model plugins,
//!   built once (`Plugins::builtin()`, plus `.with_action(...)` for one's own);
//! * [`Planner`] and [`Session`]: a scene and its knowledge loaded **once**,
//!   then `build`, `plan`, `hri` (the potential field's setup) and `approach`;
//! * [`PreparedMap`] (`Planner::prepare(&scene)`): a map's movement graph
//!   built once, then `.plan(start, goal, &changes)` per query;
//! * [`refine::refine_strategy`]: the Clarabel refinement of a plan's
//!   execution positions (`plan --refine`);
//! * re-exports of the types a plugin author or user needs, and the member
//!   crates under their short names ([`geometry`], [`scene`], [`knowledge`],
//!   [`builder`], [`planner`](mod@planner), [`hri`], [`render`], [`export`]);
//! * with the default feature `cli`, the `actgraph` command line as a
//!   library function ([`cli::main_with`]), so a binary that adds its own
//!   plugin is a few lines:
//!
//! ```no_run
//! # #[derive(Debug, Default)] struct OpenDoor;
//! # impl actgraph::ActionPlugin for OpenDoor {}
//! fn main() {
//!     let plugins = actgraph::Plugins::builtin().and_then(|p| p.with_action("open_door", "open a door", OpenDoor));
//!     std::process::exit(actgraph::cli::main_with(plugins));
//! }
//! ```
//!
//! `docs/writing-a-plugin.md` walks through a plugin; `docs/architecture.md`
//! maps the crates. This crate holds no algorithm of its own: it depends on
//! every library crate and built-in plugin, and nothing but binaries and
//! examples depends on it.

mod action_models;
#[cfg(feature = "cli")]
pub mod cli;
mod plugins;
mod prepared;
pub mod refine;
mod saved;
mod session;

pub use plugins::Plugins;
pub use prepared::{Change, PreparedMap};
pub use saved::{SAVED_FORMAT, SAVED_VERSION, SavedGraph, map_hash};
pub use session::{Built, Error, Planned, Planner, Session, warnings};

/// The movement graph and the layered action graph.
pub use actgraph_builder as builder;
/// Nav2 route graphs, Foxglove MCAP recordings, PDDL.
pub use actgraph_export as export;
/// Geometry: points, poses, shapes, footprints, obstacle sets.
pub use actgraph_geometry as geometry;
/// Approaching people: reliability models, the potential field, the approach loop.
pub use actgraph_hri as hri;
/// Knowledge, the one action model and the action-plugin trait.
pub use actgraph_knowledge as knowledge;
/// Search, strategies, path shortening.
pub use actgraph_planner as planner;
/// SVG figures.
pub use actgraph_render as render;
/// Scenes, world states, the scene graph, subsystem plugins, registries.
pub use actgraph_scene as scene;

pub use actgraph_builder::{ActionGraph, Method, MovementSettings, StateSettings};
pub use actgraph_geometry::{Disc, PlacedShape, Point, Pose2, Shape};
pub use actgraph_knowledge::{
    Action, ActionPlugin, ExecutionPose, Knowledge, Match, MatchContext, Placement, PoseRequest,
    default_execution_poses, register_action,
};
pub use actgraph_planner::{PlanSettings, Step, StepKind, Strategy};
pub use actgraph_scene::scene_graph::{ObjectId, ObjectState, StateChange, WorldState};
pub use actgraph_scene::{RegistryError, Scene, SceneError, Subsystem};
