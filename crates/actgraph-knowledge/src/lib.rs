//! Prior knowledge of actions for actgraph: the subsystem-level affordance
//! (Table 2.1: which capabilities make which action possible on which set
//! of objects), the action records (Table 2.2 with the costs of Table 2.5),
//! the action-plugin trait and registry, and the association of actions
//! with an environment state. Loaded from a file or inline object named by
//! the scene's `knowledge` field; the format is in `docs/formats.md`.
//!
//! Depends on geometry and scene only; knows nothing of graphs or planners.

pub mod affordance;
pub mod association;
pub mod load;
pub mod plugin;
pub mod record;
pub mod wdag;

pub use affordance::{Affordance, NearCondition, ObjectSet, label_matches};
pub use association::associate;
pub use load::{Knowledge, Origin, load_knowledge};
pub use plugin::{
    ActionPlugin, ActionRegistration, ActionRegistry, Binding, Candidate, bind_by_record,
    evenly_spaced_poses, positions_eq_2_3, removed_by_record,
};
pub use record::{ActionKnowledge, Effect};
pub use wdag::{WdagKnowledge, is_wdag_knowledge, load_wdag_knowledge};

/// Re-exported so action plugins can `inventory::submit!` without naming the crate.
pub use inventory;
