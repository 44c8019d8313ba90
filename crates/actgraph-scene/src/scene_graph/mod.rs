//! World states as scene graphs (Chapter 3, eqs. 3.1–3.5, Fig. 3.2).
//!
//! A [`WorldModel`] interns the objects of one scene once: the environment
//! objects, the robot and its subsystems (which are objects located at the
//! robot, eq. 3.2). A [`WorldState`] is a scene graph over that table:
//! sorted [`Triple`]s (`around`, `beside`, `in`, `on`, `held`, `free` and
//! any given relation), the deleted objects and the pose overrides of
//! objects that moved. States are small and derived ones are made by
//! [`WorldState::apply`] from a parent without recomputing everything.
//!
//! Equality of world states (for the dedupe of Algorithm 4) compares the
//! [`StateKey`]: symbolic relations, deleted objects and the poses of
//! free-standing objects rounded to a grid; `docs/wdag.md` states the rule.
//!
//! [`Pattern`] / [`EffectPattern`] are the scene-subgraph patterns of
//! action knowledge: [`Pattern::matches`] is the association by subgraph
//! matching, [`EffectPattern::apply`] is PredictWorldState.
//!
//! ```text
//! let model = WorldModel::from_scene(&scene, &SceneGraphSettings::default())?;
//! let w0 = model.initial_state();
//! let mut states = StateSet::new();
//! states.insert(w0.clone());
//! for b in pattern.matches(&w0) {
//!     let (layer, new) = states.insert(effect.apply(&pattern, &b, &w0));
//! }
//! ```

mod geometry;
mod model;
mod options;
mod pattern;
mod relation;
mod set;
mod state;

#[cfg(test)]
mod tests;

pub use model::{ObjectInfo, ObjectKind, WorldModel};
pub use options::{DistanceBand, DistanceRule, SceneGraphSettings};
pub use pattern::{Binding, EffectPattern, Pattern, PatternError, PatternRelation, RoleSpec, StateRule};
pub use relation::{ObjectId, Predicate, Triple};
pub use set::StateSet;
pub use state::{Location, ObjectState, StateChange, StateKey, WorldState};
