//! Action plugins of the world-state-dependent action graph (Chapter 3,
//! Table 3.1 and the hand-over of Fig. 4.12): `pick_up`, `place`, `push`,
//! `speech`, `handover`, the prohibition `dont_disturb`, and `open` /
//! `close` for doors and containers with named states.
//!
//! What an action *means* (roles, precondition, effect, `d^a`, `N^p`,
//! cost) is the knowledge's, and so are the default execution poses (`N^p`
//! poses evenly spaced in angle at `d^a` from the target's outline, facing
//! it) and the effect. What is a plugin's own is its veto
//! ([`ActionPlugin::allows`]): the arm picks up only small items
//! ([`MAX_GRASP_RADIUS`]) and pushes only what it can move
//! ([`MAX_PUSH_RADIUS`]); `dont_disturb` is never executed and gives the
//! keep-out disc of the protected object ([`ActionPlugin::keep_out_discs`]).
//! Registered with inventory under the labels of `fixtures/knowledge/wdag.json`
//! (and `open` / `close`, which the household knowledge uses).

use actgraph_knowledge::{ActionPlugin, ExecutionPose, MatchContext, PoseRequest, register_action};

/// The names this crate registers.
pub const NAMES: &[&str] =
    &["close", "dont_disturb", "handover", "open", "pick_up", "place", "push", "speech"];

/// Largest circumscribed radius (m) of an item the gripper picks up.
pub const MAX_GRASP_RADIUS: f64 = 0.15;

/// Largest circumscribed radius (m) of an object the robot pushes away.
pub const MAX_PUSH_RADIUS: f64 = 0.5;

/// `pick_up`: take a small item from a support; executed where its record
/// says (around the item, or at the support it is taken from).
#[derive(Debug, Default, Clone, Copy)]
pub struct PickUp;

impl ActionPlugin for PickUp {
    /// Only items the gripper can hold: the object the effect makes held
    /// (the target for records without one).
    fn allows(&self, ctx: &MatchContext<'_>) -> bool {
        match ctx.picked_up() {
            Some(item) => ctx.object_within(item, MAX_GRASP_RADIUS),
            None => ctx.target_within(MAX_GRASP_RADIUS),
        }
    }
}

/// `place`: put the held item on a support; executed around the support.
#[derive(Debug, Default, Clone, Copy)]
pub struct Place;

impl ActionPlugin for Place {}

/// `push`: push a movable obstacle out of the way (it is deleted from where it was).
#[derive(Debug, Default, Clone, Copy)]
pub struct Push;

impl ActionPlugin for Push {
    /// Only objects the robot can move.
    fn allows(&self, ctx: &MatchContext<'_>) -> bool {
        ctx.target_within(MAX_PUSH_RADIUS)
    }
}

/// `open`: open a door or a container (its record says which states it
/// needs and which it makes; the object must declare them).
#[derive(Debug, Default, Clone, Copy)]
pub struct Open;

impl ActionPlugin for Open {}

/// `close`: close a door or a container, as its record says.
#[derive(Debug, Default, Clone, Copy)]
pub struct Close;

impl ActionPlugin for Close {}

/// `speech`: "Let me through"; the person steps aside.
#[derive(Debug, Default, Clone, Copy)]
pub struct Speech;

impl ActionPlugin for Speech {}

/// `handover`: hand the held item to a person (Fig. 4.12).
#[derive(Debug, Default, Clone, Copy)]
pub struct Handover;

impl ActionPlugin for Handover {}

/// `dont_disturb`: a prohibition; never executed, it keeps the robot's
/// footprint out of a disc covering the protected object's keep-out zone
/// (the default [`ActionPlugin::keep_out_discs`]).
#[derive(Debug, Default, Clone, Copy)]
pub struct DontDisturb;

impl ActionPlugin for DontDisturb {
    /// A prohibition is never executed.
    fn allows(&self, _ctx: &MatchContext<'_>) -> bool {
        false
    }
    /// Nowhere to stand for an action that is never executed.
    fn execution_poses(&self, _req: &PoseRequest<'_>) -> Vec<ExecutionPose> {
        Vec::new()
    }
}

register_action!("pick_up", "pick up an item (a bottle) from a table", PickUp);
register_action!("place", "place the held item on a table", Place);
register_action!("push", "push a chair out of the way", Push);
register_action!("open", "open a door or a container (a named state the object declares)", Open);
register_action!("close", "close a door or a container (a named state the object declares)", Close);
register_action!("speech", "ask a person to step aside (\"Let me through\")", Speech);
register_action!("handover", "hand the held item over to a person", Handover);
register_action!(
    "dont_disturb",
    "do not disturb a busy person: no action on them, keep out of their zone",
    DontDisturb
);

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Footprint, Pose2, Shape};
    use actgraph_knowledge::{ActionRegistry, Knowledge, ProhibitionSettings, load_knowledge};
    use actgraph_scene::scene_graph::{SceneGraphSettings, WorldModel};
    use actgraph_scene::{KnowledgeSource, Object, Robot, Scene, Task};
    use std::path::{Path, PathBuf};

    #[test]
    fn all_are_registered() {
        let reg = ActionRegistry::from_inventory().unwrap();
        for n in NAMES {
            assert!(reg.get(n).is_ok(), "{n}");
        }
    }

    fn scene(bottle_radius: f64) -> Scene {
        let o = |id: &str, label: &str, p: [f64; 3], s: Shape| Object::new(id, label, Pose2::from(p), s);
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

    fn knowledge() -> Knowledge {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/knowledge/wdag.json");
        load_knowledge(&KnowledgeSource::File(root), Path::new("t.json")).unwrap()
    }

    #[test]
    fn vetoes_follow_the_object_size_and_prohibitions_are_never_executed() {
        let k = knowledge();
        let reg = ActionRegistry::from_inventory().unwrap();
        for (radius, allowed) in [(0.04, true), (0.18, false)] {
            let w = WorldModel::from_scene(&scene(radius), &SceneGraphSettings::default())
                .unwrap()
                .initial_state();
            let a = k.associate(&w, &[], &reg, &ProhibitionSettings::default()).unwrap();
            let label = |m: &actgraph_knowledge::Match| k.action_of(m).label.clone();
            assert_eq!(a.allowed.iter().any(|m| label(m) == "pick_up"), allowed);
            assert_eq!(a.vetoed.iter().any(|m| label(m) == "pick_up"), !allowed);
            assert!(a.allowed.iter().any(|m| label(m) == "push"), "the chair can be pushed");
            // the person beside the desk is protected: speech to them is prohibited
            assert_eq!(a.prohibitions.len(), 1);
            assert!(a.prohibited.iter().any(|m| label(m) == "speech"));
            let discs = DontDisturb.keep_out_discs(&a.prohibitions[0]);
            assert_eq!(discs.len(), 1);
            assert!((discs[0].radius - 1.3).abs() < 1e-12);
        }
    }

    #[test]
    fn execution_poses_are_evenly_spaced_at_the_appropriate_distance() {
        let k = knowledge();
        let place = k.action("place").unwrap();
        let w = WorldModel::from_scene(&scene(0.04), &SceneGraphSettings::default()).unwrap().initial_state();
        let table = w.model().find("table1").unwrap();
        let pose = w.pose(table).unwrap();
        let shape = w.placed_shape(table).unwrap();
        let req = PoseRequest { action: place, state: &w, target: table, pose, shape: &shape, toward: &[] };
        let ps = Place.execution_poses(&req);
        assert_eq!(ps.len(), 4);
        for p in &ps {
            assert!((shape.distance_to_point(&p.pose.position()) - 0.5).abs() < 1e-6);
            assert_eq!(p.via, None);
        }
        assert!(DontDisturb.execution_poses(&req).is_empty());
    }
}
