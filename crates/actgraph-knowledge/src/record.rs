//! One record of the prior knowledge of action (Table 2.2 with the costs of
//! Table 2.5): label, target, appropriate distance, influenced object,
//! effect and cost.

use serde::{Deserialize, Serialize};

/// What an action does to its influenced object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    /// Nothing changes in the world.
    None,
    /// The influenced object leaves the place where it was.
    Removed,
    /// The influenced object changes in a way its plugin computes (moved
    /// to a pose, put into another state with another shape: a door that
    /// opens); see `ActionPlugin::effect`.
    Changed,
}

/// One action record.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ActionKnowledge {
    /// The label used in plans (`speech1`).
    pub label: String,
    /// What the action is, for people ("Let me through").
    #[serde(default)]
    pub description: String,
    /// The action plugin that executes it; defaults to the label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plugin: Option<String>,
    /// Subsystem capabilities the robot must have (all of them). Used when
    /// the knowledge has no `affordances` table; see
    /// [`crate::AffordanceKnowledge::effective_affordances`].
    #[serde(default)]
    pub requires: Vec<String>,
    /// Label of the target object `o^t`.
    pub target: String,
    /// Appropriate distance `d^a` from the target's **outline**, metres
    /// (the same meaning as in Chapter 3 knowledge; before December 2026
    /// it was measured from the centre: subtract the target's radius).
    pub appropriate_distance: f64,
    /// The influenced object `o^i`: `"target"` (the target itself) or the
    /// label of the object named by the affordance's `near` condition.
    #[serde(default = "default_influenced")]
    pub influenced: String,
    /// The effect `e^a` on the influenced object.
    #[serde(default = "default_effect")]
    pub effect: Effect,
    /// Cost in metre-equivalents.
    pub cost: f64,
    /// The action model (Fig. 4.12) as written: an expression in `d` and
    /// `theta` or a registered model with its parameters, with its valid
    /// `range` ([`crate::ActionModel::from_value`]); checked when the
    /// knowledge loads. With it the action's execution positions come from
    /// the model's field around its target (`docs/hri.md`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action_model: Option<serde_json::Value>,
}

fn default_influenced() -> String {
    TARGET.into()
}

fn default_effect() -> Effect {
    Effect::None
}

/// The `influenced` value meaning "the target itself".
pub const TARGET: &str = "target";

impl ActionKnowledge {
    /// The name of the action plugin that executes this action.
    pub fn plugin_name(&self) -> &str {
        self.plugin.as_deref().unwrap_or(&self.label)
    }

    /// Whether executing the action changes the world state.
    pub fn changes_state(&self) -> bool {
        self.effect != Effect::None
    }

    /// Whether the influenced object is the target itself.
    pub fn influences_target(&self) -> bool {
        self.influenced == TARGET
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_influence_the_target_without_effect() {
        let a: ActionKnowledge = serde_json::from_value(serde_json::json!({
            "label": "wave", "target": "person", "appropriate_distance": 1.0, "cost": 0.1
        }))
        .unwrap();
        assert!(a.influences_target() && !a.changes_state());
        assert_eq!(a.plugin_name(), "wave");
    }
}
