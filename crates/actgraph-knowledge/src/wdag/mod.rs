//! Action knowledge of the world-state-dependent action graph (Chapter 3,
//! Table 3.1): each action has roles bound by label, a precondition
//! scene-subgraph pattern `G^s_pre`, an effect pattern `G^s_eff` that
//! replaces the matched part, the appropriate distance `d^a`, the number
//! of action positions `N^p` and a cost. `dont_disturb` is a prohibition.
//!
//! Two file formats, detected by shape (`docs/wdag.md`): the project's own
//! (`fixtures/knowledge/wdag.json`) and the dissertation's matrix format
//! of Fig. 4.12 (`fixtures/knowledge/handover-fig4.12.json`), imported.
//!
//! What a WDAG builder calls, per world state `W_j`:
//!
//! ```text
//! let k = load_wdag_knowledge(&source, &scene.source)?;
//! let assoc = k.associate(&w_j, &ProhibitionSettings::default());
//! // assoc.prohibitions: no action edges on these objects, keep the path out of each zone
//! for m in &assoc.allowed {
//!     let a = k.action_of(m);               // d^a, N^p, cost, label
//!     let target = m.target;                // action positions around this object
//!     let w_new = k.predict(&w_j, m);       // PredictWorldState
//!     let (layer, is_new) = states.insert(w_new);   // StateSet dedupe
//! }
//! ```
//!
//! Matching and prediction themselves live in
//! [`actgraph_scene::scene_graph`] ([`Pattern`](actgraph_scene::scene_graph::Pattern),
//! [`EffectPattern`](actgraph_scene::scene_graph::EffectPattern)); this
//! module holds the knowledge, its formats and the prohibitions.

mod action;
pub(crate) mod associate;
mod format;
mod load;
mod matrix;

#[cfg(test)]
mod tests;

pub use action::{
    ActionEffect, ActionKind, DEFAULT_ACTION_POSITIONS, DEFAULT_KEEP_OUT, MAX_ACTION_POSITIONS, Role,
    SourceFormat, WdagAction, WdagKnowledge,
};
pub use associate::{ActionMatch, Association, Prohibition, ProhibitionSettings};
pub use load::{
    import_matrix_record, is_wdag_knowledge, is_wdag_source, load_wdag_file, load_wdag_knowledge,
    parse_wdag_knowledge, read_knowledge_value,
};
