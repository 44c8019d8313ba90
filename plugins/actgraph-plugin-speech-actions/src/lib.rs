//! Speech action plugins (Table 1.1): `speech1` "Let me through" asks a
//! person in the way to step aside (the person is the influenced object),
//! `speech2` "Please remove the chair" asks a person near a chair to move
//! it (the chair is the influenced object, one binding per chair the
//! affordance's `near` condition admits).
//!
//! Both are executed facing the person at the record's appropriate
//! distance, on the line from the person towards each reachable node
//! (eq. 2.3). Registered with inventory under `speech1` and `speech2`; a
//! binary that wants them must link this crate
//! (`use actgraph_plugin_speech_actions as _;`).

use actgraph_geometry::{Point, Pose2};
use actgraph_knowledge::{
    ActionKnowledge, ActionPlugin, ActionRegistration, Binding, Candidate, bind_by_record, positions_eq_2_3,
    removed_by_record,
};
use actgraph_scene::Object;

/// The names this crate registers.
pub const NAMES: &[&str] = &["speech1", "speech2"];

/// `speech1`: "Let me through". The person addressed steps aside.
#[derive(Debug, Default, Clone, Copy)]
pub struct LetMeThrough;

/// `speech2`: "Please remove the chair". The person addressed moves a chair
/// near them.
#[derive(Debug, Default, Clone, Copy)]
pub struct PleaseRemove;

/// Speech is addressed to a person face to face at the appropriate distance.
fn facing_positions(record: &ActionKnowledge, target: &Object, toward: &[Point]) -> Vec<Pose2> {
    positions_eq_2_3(record.appropriate_distance, &target.pose.position(), toward)
}

impl ActionPlugin for LetMeThrough {
    fn name(&self) -> &'static str {
        "speech1"
    }
    fn description(&self) -> &'static str {
        "ask a person in the way to step aside (\"Let me through\")"
    }
    /// The addressed person is the one who moves: the record's influenced
    /// object must be the target (anything else binds nothing).
    fn bind(&self, c: &Candidate<'_>) -> Vec<Binding> {
        if !c.record.influences_target() {
            return Vec::new();
        }
        bind_by_record(c)
    }
    fn execution_poses(&self, record: &ActionKnowledge, target: &Object, toward: &[Point]) -> Vec<Pose2> {
        facing_positions(record, target, toward)
    }
    fn removes(&self, record: &ActionKnowledge, binding: &Binding) -> Vec<String> {
        removed_by_record(record, binding)
    }
}

impl ActionPlugin for PleaseRemove {
    fn name(&self) -> &'static str {
        "speech2"
    }
    fn description(&self) -> &'static str {
        "ask a person to remove an object near them (\"Please remove the chair\")"
    }
    /// One binding per near object of the influenced label; the person
    /// addressed is never the object removed.
    fn bind(&self, c: &Candidate<'_>) -> Vec<Binding> {
        if c.record.influences_target() {
            return Vec::new();
        }
        bind_by_record(c)
    }
    fn execution_poses(&self, record: &ActionKnowledge, target: &Object, toward: &[Point]) -> Vec<Pose2> {
        facing_positions(record, target, toward)
    }
    fn removes(&self, record: &ActionKnowledge, binding: &Binding) -> Vec<String> {
        removed_by_record(record, binding)
    }
}

actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("speech1", "ask a person in the way to step aside", || Box::new(LetMeThrough))
}

actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("speech2", "ask a person to remove an object near them", || Box::new(PleaseRemove))
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::Shape;
    use actgraph_knowledge::{ActionRegistry, Effect};

    fn object(id: &str, label: &str, x: f64, y: f64) -> Object {
        Object { id: id.into(), label: label.into(), pose: Pose2::new(x, y, 0.0), shape: Shape::Circle(0.2) }
    }

    fn record(label: &str, influenced: &str) -> ActionKnowledge {
        ActionKnowledge {
            label: label.into(),
            description: String::new(),
            plugin: None,
            requires: vec!["speech".into()],
            target: "person".into(),
            appropriate_distance: 0.5,
            influenced: influenced.into(),
            effect: Effect::Removed,
            cost: 0.3,
        }
    }

    #[test]
    fn both_are_registered() {
        let reg = ActionRegistry::from_inventory().unwrap();
        for n in NAMES {
            assert_eq!(reg.get(n).unwrap().name(), *n);
        }
    }

    #[test]
    fn speech1_removes_the_person_and_speech2_the_chair() {
        let (p, c) = (object("person1", "person", 0.0, 0.0), object("chair1", "chair", 1.0, 0.0));
        let r1 = record("speech1", "target");
        let b = LetMeThrough.bind(&Candidate { record: &r1, target: &p, near: vec![] });
        assert_eq!(LetMeThrough.removes(&r1, &b[0]), ["person1"]);
        let r2 = record("speech2", "chair");
        let b = PleaseRemove.bind(&Candidate { record: &r2, target: &p, near: vec![&c] });
        assert_eq!(PleaseRemove.removes(&r2, &b[0]), ["chair1"]);
        // mismatched records bind nothing rather than doing the other action
        assert!(PleaseRemove.bind(&Candidate { record: &r1, target: &p, near: vec![&c] }).is_empty());
        assert!(LetMeThrough.bind(&Candidate { record: &r2, target: &p, near: vec![&c] }).is_empty());
    }

    #[test]
    fn positions_face_the_person_at_the_appropriate_distance() {
        let p = object("person1", "person", 1.0, 2.0);
        let poses = LetMeThrough.execution_poses(&record("speech1", "target"), &p, &[Point::new(1.0, 0.0)]);
        assert_eq!(poses.len(), 1);
        assert!((poses[0].position() - Point::new(1.0, 1.5)).norm() < 1e-12);
        assert!((poses[0].yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}
