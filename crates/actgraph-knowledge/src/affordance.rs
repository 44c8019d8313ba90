//! Subsystem-level affordance (Table 2.1): which capabilities of the
//! robot's subsystems make an action possible on which set of objects.
//! An object set is a label, optionally with a spatial condition ("a person
//! within 0.5-2.0 m of a chair" for speech2).

use serde::{Deserialize, Serialize};

/// One row of the affordance table: `capabilities x object set -> action`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Affordance {
    /// The label of the action record it makes possible.
    pub action: String,
    /// Capabilities the robot's subsystems must offer (all of them).
    #[serde(default)]
    pub requires: Vec<String>,
    /// Capabilities the robot must *not* have: speech2 ("please remove the
    /// chair") is offered only to a robot that cannot remove the chair itself.
    #[serde(default)]
    pub unless: Vec<String>,
    /// The objects the action applies to.
    pub object_set: ObjectSet,
}

/// A set of objects: every object of a label, optionally only those near
/// an object of another label.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSet {
    /// The label of the member objects (the action's target).
    pub label: String,
    /// A spatial condition on the members.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub near: Option<NearCondition>,
}

/// "Within `range` of an object labelled `label`", measured between the
/// object centres (Table 2.5's affordance range of speech2).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NearCondition {
    /// Label of the other object.
    pub label: String,
    /// `[min, max]` centre distance in metres, inclusive.
    pub range: [f64; 2],
}

impl NearCondition {
    /// Whether a centre distance satisfies the condition.
    pub fn holds(&self, distance: f64) -> bool {
        distance >= self.range[0] && distance <= self.range[1]
    }
}

/// Whether two labels match (ASCII case-insensitive, so `Chair` in a scene
/// matches `chair` in the knowledge).
pub fn label_matches(a: &str, b: &str) -> bool {
    a.eq_ignore_ascii_case(b)
}

impl Affordance {
    /// Whether a robot with these capabilities has this affordance.
    pub fn offered_to<'a>(&self, capabilities: impl IntoIterator<Item = &'a str> + Clone) -> bool {
        let has = |c: &String| capabilities.clone().into_iter().any(|k| k == c);
        self.requires.iter().all(has) && !self.unless.iter().any(has)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unless_excludes_capable_robots() {
        let a = Affordance {
            action: "speech2".into(),
            requires: vec!["speech".into()],
            unless: vec!["grasp".into()],
            object_set: ObjectSet { label: "person".into(), near: None },
        };
        assert!(a.offered_to(["locomotion", "speech"]));
        assert!(!a.offered_to(["locomotion", "speech", "grasp"]));
        assert!(!a.offered_to(["locomotion"]));
    }

    #[test]
    fn near_range_is_inclusive() {
        let n = NearCondition { label: "chair".into(), range: [0.5, 2.0] };
        assert!(n.holds(0.5) && n.holds(2.0) && !n.holds(0.49) && !n.holds(2.01));
        assert!(label_matches("Chair", "chair"));
    }
}
