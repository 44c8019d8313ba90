//! The `manipulation` action plugin (Table 1.1, "remove object"): the robot
//! moves the target out of the way with its own arm. The target must be
//! small enough for the arm ([`MAX_LIFT_RADIUS`]: a chair is, a table is
//! not); the influenced object is the target itself.
//!
//! Executed at the record's appropriate distance from the target's centre,
//! on the line towards each reachable node (eq. 2.3), facing the target.
//! Registered with inventory under `manipulation`; a binary that wants it
//! must link this crate (`use actgraph_plugin_manipulation_actions as _;`).

use actgraph_geometry::{Point, Pose2};
use actgraph_knowledge::{
    ActionKnowledge, ActionPlugin, ActionRegistration, Binding, Candidate, bind_by_record, positions_eq_2_3,
    removed_by_record,
};
use actgraph_scene::Object;

/// The names this crate registers.
pub const NAMES: &[&str] = &["manipulation"];

/// Largest circumscribed radius (metres) of an object the arm can move
/// (an HSR carries objects up to about a chair's size).
pub const MAX_LIFT_RADIUS: f64 = 0.5;

/// `manipulation`: remove the target object with the robot's arm.
#[derive(Debug, Default, Clone, Copy)]
pub struct RemoveObject;

impl ActionPlugin for RemoveObject {
    fn name(&self) -> &'static str {
        "manipulation"
    }
    fn description(&self) -> &'static str {
        "remove an object from the way with the arm"
    }
    /// Binds objects the arm can lift; the influenced object must be the target.
    fn bind(&self, c: &Candidate<'_>) -> Vec<Binding> {
        if !c.record.influences_target() || c.target.shape.circumradius() > MAX_LIFT_RADIUS {
            return Vec::new();
        }
        bind_by_record(c)
    }
    fn execution_poses(&self, record: &ActionKnowledge, target: &Object, toward: &[Point]) -> Vec<Pose2> {
        positions_eq_2_3(record.appropriate_distance, &target.pose.position(), toward)
    }
    fn removes(&self, record: &ActionKnowledge, binding: &Binding) -> Vec<String> {
        removed_by_record(record, binding)
    }
}

actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("manipulation", "remove an object from the way with the arm", || Box::new(RemoveObject))
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::Shape;
    use actgraph_knowledge::ActionRegistry;

    #[test]
    fn lifts_chairs_but_not_tables() {
        let r: ActionKnowledge = serde_json::from_value(serde_json::json!({
            "label": "manipulation", "target": "chair", "appropriate_distance": 0.6, "effect": "removed", "cost": 0.3
        }))
        .unwrap();
        let chair = Object {
            id: "c".into(),
            label: "chair".into(),
            pose: Pose2::new(0.0, 0.0, 0.0),
            shape: Shape::Circle(0.25),
        };
        let table = Object { shape: Shape::Box([1.2, 0.8]), ..chair.clone() };
        let b = RemoveObject.bind(&Candidate { record: &r, target: &chair, near: vec![] });
        assert_eq!(RemoveObject.removes(&r, &b[0]), ["c"]);
        assert!(RemoveObject.bind(&Candidate { record: &r, target: &table, near: vec![] }).is_empty());
        assert_eq!(
            ActionRegistry::from_inventory().unwrap().get("manipulation").unwrap().name(),
            "manipulation"
        );
    }
}
