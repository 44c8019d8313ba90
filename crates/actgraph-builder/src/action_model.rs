//! Execution positions of actions with an action model (Section 4.6,
//! issue 10): the candidates of the field of the action's target person or
//! group ([`actgraph_hri::action_field`]), and the reliability term of the
//! action edge's cost.
//!
//! Which method uses the model how is [`ModelUse`]: the dissertation's
//! Exp. 2 compares Com. 1 (no model: the record's positions at `d^a`),
//! Com. 2 (the model's one best position) and the proposed method (several
//! candidates in the graph). The edge cost of an action executed at a
//! position with expected reliability `r` is `cost + lambda (1 - r)`
//! ([`ActionModelSettings::reliability_weight`]); `docs/hri.md`, "Action
//! models in the action graph", says why.

use actgraph_geometry::{ObstacleSet, Pose2};
use actgraph_hri::action_field::{ActionField, ActionFieldSettings, action_field_within, grid_around};
use actgraph_knowledge::{ActionModel, Match};
use actgraph_scene::scene_graph::{ObjectId, WorldState};
use serde::{Deserialize, Serialize};

/// How actions with an action model are placed and costed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelUse {
    /// Com. 1: the model is ignored for placement and cost (the record's
    /// positions at `d^a`); the reliability is still reported.
    Ignore,
    /// Com. 2: the field's best feasible position only.
    Best,
    /// The proposed method: several candidates (local minima with
    /// non-maximum suppression), the edge cost trading path against reliability.
    #[default]
    Candidates,
}

impl ModelUse {
    /// The name in reports.
    pub fn name(self) -> &'static str {
        match self {
            ModelUse::Ignore => "ignore",
            ModelUse::Best => "best",
            ModelUse::Candidates => "candidates",
        }
    }
}

/// Settings of actions with an action model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActionModelSettings {
    /// How the model is used.
    pub use_model: ModelUse,
    /// `lambda`: metre-equivalents per unit of reliability lost; the edge
    /// cost is `cost + lambda (1 - r)`.
    pub reliability_weight: f64,
    /// The field's grid and the candidates' threshold and suppression.
    pub field: ActionFieldSettings,
}

impl Default for ActionModelSettings {
    fn default() -> Self {
        Self {
            use_model: ModelUse::default(),
            reliability_weight: 2.0,
            field: ActionFieldSettings::default(),
        }
    }
}

impl ActionModelSettings {
    /// Whether the positions of an action with a model come from its field.
    pub fn places_by_field(&self) -> bool {
        self.use_model != ModelUse::Ignore
    }

    /// The reliability term of the edge cost at reliability `r` (0 when
    /// the model is ignored).
    pub fn penalty(&self, r: f64) -> f64 {
        if self.places_by_field() {
            self.reliability_weight.max(0.0) * (1.0 - r).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// The people an action with a model concerns in `state`: its target and,
/// with a `group_radius`, every present object of the target's label within
/// that distance of the target (centre to centre), in scene order.
pub fn target_people(state: &WorldState, m: &Match, model: &ActionModel) -> Vec<Pose2> {
    group_around(state, m.target, model)
}

/// The poses of `target` and, with the model's `group_radius`, of every
/// present object of its label within that distance of it (centre to
/// centre), target first, then in scene order; empty when `target` is not
/// present in `state`.
pub fn group_around(state: &WorldState, target: ObjectId, model: &ActionModel) -> Vec<Pose2> {
    group_members(state, target, model).into_iter().map(|(_, p)| p).collect()
}

/// [`group_around`] with each member's object id.
pub fn group_members(state: &WorldState, target: ObjectId, model: &ActionModel) -> Vec<(ObjectId, Pose2)> {
    let Some(pose) = state.pose(target) else { return Vec::new() };
    let mut out = vec![(target, pose)];
    if model.group_radius <= 0.0 {
        return out;
    }
    let sm = state.model();
    let label = sm.label(target);
    for &o in sm.scene_order() {
        if o == target || sm.label(o) != label {
            continue;
        }
        if let Some(p) = state.pose(o)
            && (p.position() - pose.position()).norm() <= model.group_radius
        {
            out.push((o, p));
        }
    }
    out
}

/// The field of `model` around `people` over the obstacles `set` (`walls`:
/// its bounds are a real wall), on a grid covering the model's valid
/// distance around each person, clipped to the set's extent; `None` when
/// there are no people or the model is an unresolved registered one.
pub fn model_field(
    model: &ActionModel,
    people: &[Pose2],
    (set, walls): (&ObstacleSet, bool),
    settings: &ActionFieldSettings,
) -> Option<ActionField> {
    if people.is_empty() || !model.is_resolved() {
        return None;
    }
    let grid = grid_around(people, model.range.d[1], settings.resolution, Some(set.extent()));
    let r = |d: f64, t: f64| model.reliability(d, t).unwrap_or(0.0);
    Some(action_field_within(people, &r, model.range.d, set, walls, &grid, settings))
}

/// The candidate poses of an action with a model from its field over the
/// obstacles `set` (`walls`: its bounds are a real wall; candidates need
/// `clearance` around their centre), with their reliability, best first;
/// one with [`ModelUse::Best`].
pub fn field_poses(
    model: &ActionModel,
    people: &[Pose2],
    world: (&ObstacleSet, bool),
    clearance: f64,
    settings: &ActionModelSettings,
) -> Vec<(Pose2, f64)> {
    let Some(field) = model_field(model, people, world, &settings.field) else { return Vec::new() };
    let mut c = field.candidates(&settings.field, clearance);
    if settings.use_model == ModelUse::Best {
        c.truncate(1);
    }
    // the reported reliability is the model's exact value at the pose
    c.into_iter()
        .map(|c| (c.pose, model.group_reliability(&c.pose.position(), people).unwrap_or(c.reliability)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_penalty_is_zero_at_full_reliability_and_when_the_model_is_ignored() {
        let s = ActionModelSettings::default();
        assert_eq!(s.penalty(1.0), 0.0);
        assert!((s.penalty(0.4) - 1.2).abs() < 1e-12);
        let off = ActionModelSettings { use_model: ModelUse::Ignore, ..s };
        assert_eq!(off.penalty(0.4), 0.0);
        assert!(!off.places_by_field());
    }
}
