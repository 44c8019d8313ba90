//! Action plugins of the world-state-dependent action graph (Chapter 3,
//! Table 3.1 and the hand-over of Fig. 4.12): `pick_up`, `place`, `push`,
//! `speech`, `handover` and the prohibition `dont_disturb`.
//!
//! A WDAG knowledge record is executed by the plugin registered under its
//! label. What the action *means* (roles, precondition, effect, `d^a`,
//! `N^p`, cost) is the knowledge's; a plugin decides where it is executed
//! ([`ActionPlugin::wdag_execution_poses`]: the default, `N^p` poses evenly
//! spaced in angle at `d^a` from the target's outline, facing it) and may
//! veto a match ([`ActionPlugin::wdag_allows`]): the arm picks up only small
//! items ([`MAX_GRASP_RADIUS`]) and pushes only what it can move
//! ([`MAX_PUSH_RADIUS`]). `dont_disturb` is never executed; it gives the
//! keep-out disc of the protected object ([`ActionPlugin::keep_out_discs`]).
//!
//! The Chapter 2 methods (`bind`, `execution_poses`, `removes`) follow the
//! record as the ASTRON plugins do, so an ASTRON knowledge file may name
//! these plugins too. Registered with inventory; a binary that wants them
//! must link this crate (`use actgraph_plugin_wdag_actions as _;`).

use actgraph_geometry::{Point, Pose2};
use actgraph_knowledge::wdag::{ActionMatch, WdagAction};
use actgraph_knowledge::{
    ActionKnowledge, ActionPlugin, ActionRegistration, Binding, Candidate, bind_by_record, positions_eq_2_3,
    removed_by_record,
};
use actgraph_scene::Object;
use actgraph_scene::scene_graph::WorldState;

/// The names this crate registers (the labels of `fixtures/knowledge/wdag.json`).
pub const NAMES: &[&str] = &["dont_disturb", "handover", "pick_up", "place", "push", "speech"];

/// Largest circumscribed radius (m) of an item the gripper picks up.
pub const MAX_GRASP_RADIUS: f64 = 0.15;

/// Largest circumscribed radius (m) of an object the robot pushes away.
pub const MAX_PUSH_RADIUS: f64 = 0.5;

/// Whether the object bound to the match's target is at most `r` across
/// (circumradius); objects without a placed shape pass.
fn target_within(m: &ActionMatch, state: &WorldState, r: f64) -> bool {
    state.placed_shape(m.target).is_none_or(|s| {
        let c = s.center();
        match s.as_ref() {
            actgraph_geometry::PlacedShape::Circle { radius, .. } => *radius <= r,
            actgraph_geometry::PlacedShape::Polygon { vertices } => {
                vertices.iter().map(|v| (v - c).norm()).fold(0.0, f64::max) <= r
            }
        }
    })
}

macro_rules! chapter2_methods {
    () => {
        fn bind(&self, c: &Candidate<'_>) -> Vec<Binding> {
            bind_by_record(c)
        }
        fn execution_poses(&self, record: &ActionKnowledge, target: &Object, toward: &[Point]) -> Vec<Pose2> {
            positions_eq_2_3(record.appropriate_distance, &target.pose.position(), toward)
        }
        fn removes(&self, record: &ActionKnowledge, binding: &Binding) -> Vec<String> {
            removed_by_record(record, binding)
        }
    };
}

/// `pick_up`: take a small item from a support; executed around the item.
#[derive(Debug, Default, Clone, Copy)]
pub struct PickUp;

impl ActionPlugin for PickUp {
    fn name(&self) -> &'static str {
        "pick_up"
    }
    fn description(&self) -> &'static str {
        "pick up an item (a bottle) from a table"
    }
    chapter2_methods!();
    /// Only items the gripper can hold.
    fn wdag_allows(&self, _action: &WdagAction, m: &ActionMatch, state: &WorldState) -> bool {
        target_within(m, state, MAX_GRASP_RADIUS)
    }
}

/// `place`: put the held item on a support; executed around the support.
#[derive(Debug, Default, Clone, Copy)]
pub struct Place;

impl ActionPlugin for Place {
    fn name(&self) -> &'static str {
        "place"
    }
    fn description(&self) -> &'static str {
        "place the held item on a table"
    }
    chapter2_methods!();
}

/// `push`: push a movable obstacle out of the way (it is deleted from where it was).
#[derive(Debug, Default, Clone, Copy)]
pub struct Push;

impl ActionPlugin for Push {
    fn name(&self) -> &'static str {
        "push"
    }
    fn description(&self) -> &'static str {
        "push a chair out of the way"
    }
    chapter2_methods!();
    /// Only objects the robot can move.
    fn wdag_allows(&self, _action: &WdagAction, m: &ActionMatch, state: &WorldState) -> bool {
        target_within(m, state, MAX_PUSH_RADIUS)
    }
}

/// `speech`: "Let me through"; the person steps aside.
#[derive(Debug, Default, Clone, Copy)]
pub struct Speech;

impl ActionPlugin for Speech {
    fn name(&self) -> &'static str {
        "speech"
    }
    fn description(&self) -> &'static str {
        "ask a person to step aside (\"Let me through\")"
    }
    chapter2_methods!();
}

/// `handover`: hand the held item to a person (Fig. 4.12).
#[derive(Debug, Default, Clone, Copy)]
pub struct Handover;

impl ActionPlugin for Handover {
    fn name(&self) -> &'static str {
        "handover"
    }
    fn description(&self) -> &'static str {
        "hand the held item over to a person"
    }
    chapter2_methods!();
}

/// `dont_disturb`: a prohibition; never executed, it keeps the robot's
/// footprint out of a disc covering the protected object's keep-out zone.
#[derive(Debug, Default, Clone, Copy)]
pub struct DontDisturb;

impl ActionPlugin for DontDisturb {
    fn name(&self) -> &'static str {
        "dont_disturb"
    }
    fn description(&self) -> &'static str {
        "do not disturb a busy person: no action on them, keep out of their zone"
    }
    chapter2_methods!();
    /// A prohibition is never executed.
    fn wdag_allows(&self, _action: &WdagAction, _m: &ActionMatch, _state: &WorldState) -> bool {
        false
    }
    fn wdag_execution_poses(
        &self,
        _action: &WdagAction,
        _pose: &Pose2,
        _shape: &actgraph_geometry::PlacedShape,
    ) -> Vec<Pose2> {
        Vec::new()
    }
}

actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("pick_up", "pick up an item from a table (WDAG)", || Box::new(PickUp))
}
actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("place", "place the held item on a table (WDAG)", || Box::new(Place))
}
actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("push", "push a chair out of the way (WDAG)", || Box::new(Push))
}
actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("speech", "ask a person to step aside (WDAG)", || Box::new(Speech))
}
actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("handover", "hand the held item to a person (WDAG)", || Box::new(Handover))
}
actgraph_knowledge::inventory::submit! {
    ActionRegistration::new("dont_disturb", "do not disturb a busy person (WDAG prohibition)", || Box::new(DontDisturb))
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Footprint, Shape};
    use actgraph_knowledge::ActionRegistry;
    use actgraph_knowledge::wdag::{ProhibitionOptions, load_wdag_file};
    use actgraph_scene::scene_graph::{SceneGraphOptions, WorldModel};
    use actgraph_scene::{Robot, Scene, Task};
    use std::path::{Path, PathBuf};

    #[test]
    fn all_are_registered() {
        let reg = ActionRegistry::from_inventory().unwrap();
        for n in NAMES {
            assert_eq!(reg.get(n).unwrap().name(), *n);
        }
    }

    fn scene(bottle_radius: f64) -> Scene {
        let o = |id: &str, label: &str, p: [f64; 3], s: Shape| Object {
            id: id.into(),
            label: label.into(),
            pose: Pose2::from(p),
            shape: s,
        };
        Scene {
            name: "t".into(),
            source: PathBuf::from("t.json"),
            bounds: None,
            occupancy: None,
            obstacles: Vec::new(),
            objects: vec![
                o("table1", "table", [0.0, 3.0, 0.0], Shape::Box([1.2, 0.6])),
                o("bottle1", "bottle", [0.0, 3.0, 0.0], Shape::Circle(bottle_radius)),
                o("chair1", "chair", [2.0, 1.0, 0.0], Shape::Circle(0.25)),
                o("desk1", "desk", [-3.0, 3.0, 0.0], Shape::Box([1.2, 0.6])),
                o("person1", "person", [-3.0, 3.7, 0.0], Shape::Circle(0.3)),
            ],
            relations: Vec::new(),
            robot: Robot {
                name: "hsr".into(),
                pose: Pose2::new(0.0, 0.0, 0.0),
                footprint: Footprint::circle(0.22).unwrap(),
                subsystems: vec!["speaker".into(), "manipulator".into()],
                holding: None,
            },
            knowledge: None,
            task: Task::default(),
            hri: None,
            limits: Default::default(),
        }
    }

    fn knowledge() -> actgraph_knowledge::WdagKnowledge {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/knowledge/wdag.json");
        load_wdag_file(&root).unwrap()
    }

    #[test]
    fn vetoes_follow_the_object_size_and_prohibitions_are_never_executed() {
        let k = knowledge();
        let reg = ActionRegistry::from_inventory().unwrap();
        for (radius, allowed) in [(0.04, true), (0.18, false)] {
            let w = WorldModel::from_scene(&scene(radius), &SceneGraphOptions::default())
                .unwrap()
                .initial_state();
            let a = k.associate(&w, &ProhibitionOptions::default());
            let pick = a.allowed.iter().find(|m| k.action_of(m).label == "pick_up").expect("bottle on table");
            let plugin = reg.get("pick_up").unwrap();
            assert_eq!(plugin.wdag_allows(k.action_of(pick), pick, &w), allowed);
            let push = a.allowed.iter().find(|m| k.action_of(m).label == "push").expect("a chair");
            assert!(reg.get("push").unwrap().wdag_allows(k.action_of(push), push, &w));
            // the person beside the desk is protected: speech to them is prohibited
            assert_eq!(a.prohibitions.len(), 1);
            assert!(a.prohibited.iter().any(|m| k.action_of(m).label == "speech"));
            let dd = reg.get("dont_disturb").unwrap();
            let discs = dd.keep_out_discs(&a.prohibitions[0]);
            assert_eq!(discs.len(), 1);
            assert!((discs[0].1 - 1.3).abs() < 1e-12);
            assert!(!dd.wdag_allows(k.action_of(pick), pick, &w));
        }
    }

    #[test]
    fn execution_poses_are_evenly_spaced_at_the_appropriate_distance() {
        let k = knowledge();
        let place = k.action("place").unwrap();
        let pose = Pose2::new(0.0, 3.0, 0.0);
        let table = Shape::Box([1.2, 0.6]).placed(&pose);
        let ps = Place.wdag_execution_poses(place, &pose, &table);
        assert_eq!(ps.len(), place.action_positions as usize);
        for p in &ps {
            assert!((table.distance_to_point(&p.position()) - 0.5).abs() < 1e-6);
        }
        assert!(DontDisturb.wdag_execution_poses(place, &pose, &table).is_empty());
    }
}
