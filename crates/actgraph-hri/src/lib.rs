//! Approaching people for human-robot interaction (dissertation Chapter 4):
//! recognition-reliability models, the person state estimated from body
//! keypoints, the multimodal potential field (eqs. 4.5-4.11) and the
//! simulated approaching-people loop (5 Hz perception, 10 Hz replanning).
//!
//! * [`model`]: the [`ReliabilityModel`] trait and the inventory registry of
//!   sensor-model plugins (`plugins/actgraph-plugin-*-reliability`).
//! * [`person`]: keypoints, pinhole camera, observation reliability (eq. 4.1)
//!   and held reliability (eq. 4.2).
//! * [`field`]: the grid, the obstacle potential (computed once per map) and
//!   the fast evaluation of the multimodal potential with radial look-up tables.
//! * [`action_field`]: the field of an action's target person or group with
//!   the action model as the HRI term, and its candidate execution positions.
//! * [`view`]: who fits into the camera's view from where (the people's
//!   enclosing arc of bearings, per cell of the grid).
//! * [`approach`]: the simulation loop with its own grid path planner.
//! * [`fit`]: least-squares fitting of a model's constants (faer).
//! * [`expect`]: the fixture expectations of `fixtures/expect/hri-*.json`.
//!
//! This crate depends on `actgraph-geometry` and `actgraph-scene` only; it
//! must not know about knowledge files of actions, action graphs, the
//! builder, the planners, the renderer or the command line.

pub mod action_field;
pub mod approach;
pub mod error;
pub mod expect;
pub mod field;
pub mod figure;
pub mod fit;
pub mod model;
mod obstacle;
pub mod person;
pub mod plan;
pub mod rng;
pub mod settings;
pub mod setup;
pub mod view;

pub use action_field::{ActionCandidate, ActionField, ActionFieldSettings};
pub use approach::{ApproachReport, run_approach};
pub use error::HriError;
pub use field::{Field, FieldGrid, FieldKernel, FieldPerson, ObstaclePotential};
pub use model::{ModelError, ModelRegistration, ModelRegistry, Parameter, ReliabilityModel};
pub use settings::HriKnowledge;
pub use setup::HriSetup;

/// Re-exported so reliability-model plugins need only this crate.
pub use inventory;
