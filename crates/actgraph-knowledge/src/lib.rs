//! Prior knowledge of actions for actgraph, and the one action model every
//! knowledge kind is lowered into ([`Knowledge`], [`Action`], [`Match`]):
//!
//! * Chapter 2: the subsystem-level affordance (Table 2.1: which
//!   capabilities make which action possible on which set of objects) and
//!   the action records (Table 2.2 with the costs of Table 2.5), in
//!   [`load`], [`record`], [`affordance`];
//! * Chapter 3: roles, precondition and effect scene-subgraph patterns and
//!   prohibitions (Table 3.1, Fig. 4.12), in [`wdag`];
//! * action models (Fig. 4.12: the expected reliability of an action at a
//!   position, checked over its valid range) in [`action_model`];
//! * the [`ActionPlugin`] trait, its registration and registry ([`plugin`]);
//! * association of actions with a world state and prediction of the next
//!   state ([`Knowledge::associate`], [`Knowledge::predict`]).
//!
//! Loaded from a file or inline object named by the scene's `knowledge`
//! field ([`load_knowledge`]); the formats are in `docs/formats.md` and
//! `docs/wdag.md`.
//!
//! Depends on geometry and scene only; knows nothing of graphs or planners.

pub mod action_model;
pub mod affordance;
pub mod error;
pub mod load;
pub mod model;
pub mod plugin;
pub mod ranges;
pub mod record;
pub mod wdag;

pub use action_model::{ActionModel, ModelForm, ModelRange, Reliability};
pub use affordance::{Affordance, NearCondition, ObjectSet, label_matches};
pub use error::KnowledgeError;
pub use load::{AffordanceKnowledge, Origin, load_affordance_knowledge};
pub use model::{
    Action, ActionKind, Association, DeclaredEffect, Influenced, Knowledge, KnowledgeKind, Match, Placement,
    Trigger, load_knowledge,
};
pub use plugin::{
    ActionPlugin, ActionRegistration, ActionRegistry, ExecutionPose, MatchContext, PoseRequest,
    default_execution_poses, evenly_spaced_poses, pose_toward,
};
pub use record::{ActionKnowledge, Effect};
pub use wdag::{Prohibition, ProhibitionSettings, WdagKnowledge, is_wdag_knowledge, load_wdag_knowledge};

/// Re-exported so action plugins can `inventory::submit!` without naming the crate.
pub use inventory;
