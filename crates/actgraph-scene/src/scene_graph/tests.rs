//! Unit tests of the scene graph on hand-built scenes.

use super::*;
use crate::{Object, Relation, Robot, Scene, Task};
use actgraph_geometry::{Footprint, Pose2, Shape};
use std::path::PathBuf;
use std::sync::Arc;

fn object(id: &str, label: &str, pose: [f64; 3], shape: Shape) -> Object {
    Object::new(id, label, Pose2::from(pose), shape)
}

fn relation(s: &str, p: &str, o: &str) -> Relation {
    Relation { subject: s.into(), predicate: p.into(), object: o.into() }
}

fn scene(objects: Vec<Object>, relations: Vec<Relation>, holding: Option<&str>) -> Scene {
    Scene {
        name: "t".into(),
        source: PathBuf::from("t.json"),
        bounds: None,
        occupancy: None,
        obstacles: Vec::new(),
        objects,
        relations,
        robot: Robot {
            name: "hsr".into(),
            pose: Pose2::new(0.0, 0.0, 0.0),
            footprint: Footprint::circle(0.22).unwrap(),
            subsystems: vec!["mobile_base".into(), "speaker".into(), "manipulator".into()],
            holding: holding.map(String::from),
        },
        knowledge: None,
        task: Task::default(),
        hri: None,
        limits: crate::Limits::default(),
    }
}

/// Table A at (0, 3), table B at (3, 3), a bottle on A, a person, a chair.
fn kitchen(holding: bool) -> Scene {
    let mut objects = vec![
        object("tableA", "table", [0.0, 3.0, 0.0], Shape::Box([1.2, 0.6])),
        object("tableB", "table", [3.0, 3.0, 0.0], Shape::Box([1.2, 0.6])),
        object("bottle1", "bottle", [0.1, 3.0, 0.0], Shape::Circle(0.04)),
        object("person1", "person", [0.0, 3.6, 0.0], Shape::Circle(0.3)),
        object("chair1", "chair", [-1.5, 1.0, 0.0], Shape::Circle(0.25)),
    ];
    if holding {
        objects[2].pose = Pose2::new(0.0, 0.0, 0.0);
    }
    scene(objects, Vec::new(), holding.then_some("bottle1"))
}

fn has(s: &WorldState, a: &str, p: &str, b: &str) -> bool {
    s.holds_relation(&relation(a, p, b))
}

#[test]
fn initial_scene_graph_has_the_relations_of_fig_3_2() {
    let m = WorldModel::from_scene(&kitchen(false), &SceneGraphSettings::default()).unwrap();
    let s = m.initial_state();
    // objects: 5 environment objects, the robot, 3 subsystems, sorted by id
    assert_eq!(m.len(), 9);
    let names: Vec<&str> = m.objects().iter().map(|o| o.name.as_str()).collect();
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted);
    assert_eq!(m.object(m.find("robot").unwrap()).kind, ObjectKind::Robot);
    assert_eq!(m.object(m.find("speaker").unwrap()).kind, ObjectKind::Subsystem);
    // on from geometry: the bottle's centre is inside table A
    assert!(has(&s, "bottle1", "on", "tableA"));
    assert!(has(&s, "manipulator", "free", "manipulator"));
    // boundary distance: the person is 0.0 m from table A's long side
    assert!(has(&s, "person1", "beside", "tableA") && has(&s, "tableA", "beside", "person1"));
    // table A – table B gap 1.8 m: around
    assert!(has(&s, "tableA", "around", "tableB"));
    assert!(!has(&s, "tableA", "beside", "tableB"));
    // chair is far from table B
    assert!(!has(&s, "chair1", "around", "tableB") && !has(&s, "chair1", "beside", "tableB"));
    // robot parts have no geometric relations
    let manip = m.find("manipulator").unwrap();
    assert!(s.relations_of(manip).iter().all(|t| !t.predicate.is_geometric()));
    assert_eq!(s.location(manip), Location::Robot);
    assert_eq!(s.holding(), None);
    assert_eq!(s.non_obstacles(), vec!["bottle1"]);
}

#[test]
fn centre_distance_rule_is_configurable() {
    let o = SceneGraphSettings { distance: DistanceRule::Centre, ..SceneGraphSettings::default() };
    let s = WorldModel::from_scene(&kitchen(false), &o).unwrap().initial_state();
    // centres 0.6 m apart: still beside; tables' centres 3.0 m apart: nothing
    assert!(has(&s, "person1", "beside", "tableA"));
    assert!(!has(&s, "tableA", "around", "tableB"));
    let bad = SceneGraphSettings { yaw_grid: -1.0, ..SceneGraphSettings::default() };
    let e = WorldModel::from_scene(&kitchen(false), &bad).unwrap_err();
    assert_eq!(e.field, "scene_graph.yaw_grid");
}

#[test]
fn holding_puts_the_object_at_the_robot() {
    let m = WorldModel::from_scene(&kitchen(true), &SceneGraphSettings::default()).unwrap();
    let s = m.initial_state();
    let bottle = m.find("bottle1").unwrap();
    assert!(has(&s, "bottle1", "held", "manipulator"));
    assert!(has(&s, "bottle1", "held", "robot"));
    assert!(!has(&s, "manipulator", "free", "manipulator"));
    assert_eq!(s.location(bottle), Location::Robot);
    assert_eq!(s.pose(bottle), None);
    assert!(s.relations_of(bottle).iter().all(|t| !t.predicate.is_geometric()));
    assert!(!has(&s, "bottle1", "on", "tableA"));
    assert_eq!(s.holding(), Some(bottle));
}

#[test]
fn given_relations_complete_the_graph_and_bad_ids_are_named() {
    let mut sc = kitchen(false);
    sc.relations = vec![relation("bottle1", "on", "tableB"), relation("person1", "working_at", "tableA")];
    let s = WorldModel::from_scene(&sc, &SceneGraphSettings::default()).unwrap().initial_state();
    // a given support wins over geometry
    assert!(has(&s, "bottle1", "on", "tableB") && !has(&s, "bottle1", "on", "tableA"));
    assert!(has(&s, "person1", "working_at", "tableA"));
    sc.relations = vec![relation("bottle1", "on", "nowhere")];
    let e = WorldModel::from_scene(&sc, &SceneGraphSettings::default()).unwrap_err();
    assert_eq!(e.field, "relations[0][2]");
    let mut sc = kitchen(false);
    sc.objects[0].id = "speaker".into();
    let e = WorldModel::from_scene(&sc, &SceneGraphSettings::default()).unwrap_err();
    assert_eq!(e.field, "robot.subsystems[1]");
}

fn change(m: &WorldModel, add: &[[&str; 3]], remove: &[[&str; 3]], delete: &[&str]) -> StateChange {
    let t = |r: &[&str; 3]| Triple::new(m.find(r[0]).unwrap(), Predicate::parse(r[1]), m.find(r[2]).unwrap());
    StateChange {
        add: add.iter().map(t).collect(),
        remove: remove.iter().map(t).collect(),
        delete: delete.iter().map(|d| m.find(d).unwrap()).collect(),
        ..StateChange::default()
    }
}

#[test]
fn pick_up_and_place_back_is_the_initial_state() {
    let m = WorldModel::from_scene(&kitchen(false), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let w1 = w0.apply(&change(
        &m,
        &[["bottle1", "held", "manipulator"]],
        &[["bottle1", "on", "tableA"], ["manipulator", "free", "manipulator"]],
        &[],
    ));
    assert_ne!(w0, w1);
    assert!(!has(&w1, "manipulator", "free", "manipulator"));
    assert_eq!(w1.pose(m.find("bottle1").unwrap()), None);
    assert_eq!(
        w1.changes_from(&w0),
        vec!["-bottle1 on tableA", "-manipulator free manipulator", "+bottle1 held manipulator"]
    );
    let back =
        w1.apply(&change(&m, &[["bottle1", "on", "tableA"]], &[["bottle1", "held", "manipulator"]], &[]));
    assert_eq!(back, w0);
    assert_eq!(back.fingerprint(), w0.fingerprint());
    assert_eq!(back.relations(), w0.relations(), "even around/beside are the same");
    let there =
        w1.apply(&change(&m, &[["bottle1", "on", "tableB"]], &[["bottle1", "held", "manipulator"]], &[]));
    assert_ne!(there, w0);
    let bottle = m.find("bottle1").unwrap();
    assert_eq!(there.pose(bottle).unwrap().position(), Pose2::new(3.0, 3.0, 0.0).position());
    assert!(has(&there, "bottle1", "beside", "tableB") && !has(&there, "bottle1", "beside", "tableA"));
    assert!(has(&there, "manipulator", "free", "manipulator"));
    let mut set = StateSet::new();
    assert_eq!(set.insert(w0.clone()), (0, true));
    assert_eq!(set.insert(w1), (1, true));
    assert_eq!(set.insert(there), (2, true));
    assert_eq!(set.insert(back), (0, false));
    assert_eq!(set.len(), 3);
}

#[test]
fn deleting_cascades_and_drops_relations() {
    let mut sc = kitchen(false);
    sc.objects.push(object("cup1", "cup", [0.0, 3.6, 0.0], Shape::Circle(0.04)));
    sc.relations = vec![relation("cup1", "held", "person1")];
    let m = WorldModel::from_scene(&sc, &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let (person, cup) = (m.find("person1").unwrap(), m.find("cup1").unwrap());
    assert_eq!(w0.location(cup), Location::Environment);
    let w1 = w0.apply(&change(&m, &[], &[], &["person1", "manipulator"]));
    assert!(w1.is_deleted(person) && w1.is_deleted(cup));
    assert!(!w1.is_deleted(m.find("manipulator").unwrap()), "robot parts are never deleted");
    assert!(w1.relations().iter().all(|t| !t.touches(person) && !t.touches(cup)));
    assert_eq!(w1.changes_from(&w0), vec!["cup1 removed", "person1 removed"]);
    assert!(w1.non_obstacles().contains(&"person1"));
    assert_eq!(w1.pose(person), None);
    assert!(w1.canonical_text().contains("person1 removed\n"));
}

#[test]
fn geometric_relations_are_not_settable_and_free_follows_held() {
    let m = WorldModel::from_scene(&kitchen(false), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let w1 = w0.apply(&change(
        &m,
        &[["chair1", "beside", "tableB"]],
        &[["manipulator", "free", "manipulator"], ["person1", "beside", "tableA"]],
        &[],
    ));
    assert_eq!(w1.relations(), w0.relations());
    assert_eq!(w1, w0);
}

#[test]
fn key_rounds_free_standing_poses_to_the_grid() {
    let m = WorldModel::from_scene(&kitchen(false), &SceneGraphSettings::default()).unwrap();
    let mut sc = kitchen(false);
    sc.objects[4].pose = Pose2::new(-1.51, 1.01, 0.3); // chair1, a circle: yaw ignored
    let m2 = WorldModel::from_scene(&sc, &SceneGraphSettings::default()).unwrap();
    assert_eq!(m.initial_state().key(), m2.initial_state().key());
    assert_eq!(m.initial_state().fingerprint(), m2.initial_state().fingerprint());
    assert_ne!(m.initial_state(), m2.initial_state(), "states of different models never compare equal");
    sc.objects[4].pose = Pose2::new(-1.4, 1.0, 0.0);
    let m3 = WorldModel::from_scene(&sc, &SceneGraphSettings::default()).unwrap();
    assert_ne!(m.initial_state().key(), m3.initial_state().key());
    // the heading of a box counts (5° cells)
    let mut sc = kitchen(false);
    sc.objects[1].pose.yaw = 0.5;
    let m4 = WorldModel::from_scene(&sc, &SceneGraphSettings::default()).unwrap();
    assert_ne!(m.initial_state().key(), m4.initial_state().key());
    let _ = Arc::strong_count(&m4);
}

#[test]
fn patterns_match_by_label_location_and_relations() {
    let m = WorldModel::from_scene(&kitchen(false), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let role = |label: &str, at: Option<Location>| RoleSpec::new(label, at);
    let rel = |s, p: &str, o| PatternRelation { subject: s, predicate: Predicate::parse(p), object: o };
    let pick = Pattern::new(
        vec![role("manipulator", Some(Location::Robot)), role("bottle", None), role("table", None)],
        vec![rel(0, "free", 0), rel(1, "on", 2)],
    )
    .unwrap();
    let found = pick.matches(&w0);
    let names: Vec<Vec<&str>> =
        found.iter().map(|b| b.objects.iter().map(|&o| m.name(o)).collect()).collect();
    assert_eq!(names, vec![vec!["manipulator", "bottle1", "tableA"]]);
    let tables =
        Pattern::new(vec![role("table", Some(Location::Environment)), role("table", None)], vec![]).unwrap();
    let names: Vec<Vec<&str>> =
        tables.matches(&w0).iter().map(|b| b.objects.iter().map(|&o| m.name(o)).collect()).collect();
    assert_eq!(names, vec![vec!["tableA", "tableB"], vec!["tableB", "tableA"]], "injective, ordered");
    assert!(Pattern::new(vec![role("x", None)], vec![rel(0, "on", 1)]).is_err());
    let none = Pattern::new(vec![], vec![]).unwrap();
    assert_eq!(none.matches(&w0).len(), 1);
    let effect = EffectPattern { relations: vec![rel(1, "held", 0)], ..EffectPattern::default() };
    let w1 = effect.apply(&pick, &found[0], &w0);
    assert!(has(&w1, "bottle1", "held", "manipulator") && !has(&w1, "bottle1", "on", "tableA"));
    assert!(!has(&w1, "manipulator", "free", "manipulator"));
    assert!(pick.matches(&w1).is_empty());
}

#[test]
fn a_move_changes_the_obstacle_the_key_and_the_relations_of_the_moved_object() {
    let m = WorldModel::from_scene(&kitchen(false), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let chair = m.find("chair1").unwrap();
    assert!(w0.replaced_obstacles().is_empty());
    // pushed next to table B: beside it now
    let to = Pose2::new(3.0, 2.2, 0.0);
    let w1 = w0.apply(&StateChange { moves: vec![(chair, to)], ..StateChange::default() });
    assert_ne!(w1, w0);
    assert_eq!(w1.pose(chair), Some(to));
    assert!(has(&w1, "chair1", "beside", "tableB") && !has(&w0, "chair1", "beside", "tableB"));
    let replaced = w1.replaced_obstacles();
    assert_eq!(replaced.len(), 1);
    assert_eq!(replaced[0].0, chair);
    assert!((replaced[0].1.center() - to.position()).norm() < 1e-12);
    assert_eq!(w1.changes_from(&w0), ["chair1 moved to [3, 2.2, 0]"]);
    // moving it back is the initial state again
    let back =
        w1.apply(&StateChange { moves: vec![(chair, Pose2::new(-1.5, 1.0, 0.0))], ..StateChange::default() });
    assert_eq!(back, w0);
    assert!(back.replaced_obstacles().is_empty());
}

#[test]
fn an_object_state_changes_its_shape_and_is_part_of_the_key() {
    let m = WorldModel::from_scene(&kitchen(false), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let table = m.find("tableB").unwrap();
    let folded = ObjectState::with_shape("folded", Shape::Box([0.6, 0.6]));
    let w1 = w0.apply(&StateChange { states: vec![(table, folded.clone())], ..StateChange::default() });
    assert_ne!(w1, w0);
    assert_ne!(w1.fingerprint(), w0.fingerprint());
    assert_eq!(w1.object_state(table), Some(&folded));
    assert_eq!(w1.shape(table), Some(&Shape::Box([0.6, 0.6])));
    assert!((w1.placed_shape(table).unwrap().aabb().width() - 0.6).abs() < 1e-12);
    assert!(w1.canonical_text().contains("tableB is folded\n"));
    assert_eq!(w1.changes_from(&w0), ["tableB folded"]);
    assert_eq!(w1.replaced_obstacles().len(), 1);
    // the same change again is the same state
    let again = w0.apply(&StateChange { states: vec![(table, folded)], ..StateChange::default() });
    assert_eq!(again, w1);
    // removing it drops its state
    let gone = w1.apply(&StateChange::removing([table]));
    assert!(gone.object_state(table).is_none() && gone.is_deleted(table));
}

/// A kitchen with a fridge (closed, hides its contents) holding a bottle,
/// and a door whose open state blocks nothing.
fn kitchen_with_states() -> Scene {
    let decl = |name: &str, shape: Shape, obstacle: bool, hides: bool| crate::DeclaredState {
        name: name.into(),
        shape,
        obstacle,
        hides_contents: hides,
    };
    let mut fridge = object("fridge", "fridge", [2.0, 0.0, 0.0], Shape::Box([0.8, 0.8]));
    fridge.state = Some("closed".into());
    fridge.states = vec![
        decl("open", Shape::Box([0.8, 0.8]), true, false),
        decl("closed", Shape::Box([0.8, 0.8]), true, true),
    ];
    let mut door = object("door1", "door", [0.0, 2.0, 0.0], Shape::Box([0.9, 0.05]));
    door.state = Some("closed".into());
    door.states = vec![
        decl("closed", Shape::Box([0.9, 0.05]), true, false),
        decl("open", Shape::Box([0.05, 0.9]), false, false),
        decl("locked", Shape::Box([0.9, 0.05]), true, false),
    ];
    let milk = object("milk", "bottle", [2.0, 0.0, 0.0], Shape::Circle(0.04));
    scene(vec![fridge, door, milk], vec![relation("milk", "in", "fridge")], None)
}

#[test]
fn opening_and_closing_returns_to_the_same_state() {
    let m = WorldModel::from_scene(&kitchen_with_states(), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let door = m.find("door1").unwrap();
    assert_eq!(w0.state_name(door), Some("closed"));
    assert!(w0.object_state(door).is_none(), "the initial state is no override");
    assert!(!w0.non_obstacles().contains(&"door1"));
    let open =
        w0.apply(&StateChange { states: vec![(door, ObjectState::named("open"))], ..Default::default() });
    assert_ne!(open, w0);
    assert!(open.is_in_state(door, "open"));
    assert_eq!(open.shape(door), Some(&Shape::Box([0.05, 0.9])), "the declared shape");
    assert!(open.non_obstacles().contains(&"door1"), "an open door blocks nothing");
    assert!(open.replaced_obstacles().is_empty());
    assert_eq!(open.changes_from(&w0), ["door1 open"]);
    assert!(open.canonical_text().contains("door1 is open\n"));
    let closed =
        open.apply(&StateChange { states: vec![(door, ObjectState::named("closed"))], ..Default::default() });
    assert_eq!(closed, w0, "open then closed is W_0 again");
    assert_eq!(closed.fingerprint(), w0.fingerprint());
    assert_eq!(closed.canonical_text(), w0.canonical_text());
    assert_eq!(closed.changes_from(&open), ["door1 closed"]);
    let locked =
        w0.apply(&StateChange { states: vec![(door, ObjectState::named("locked"))], ..Default::default() });
    assert_eq!(locked.replaced_obstacles().len(), 1, "a locked door blocks, in its declared shape");
}

#[test]
fn a_closed_container_hides_what_is_in_it() {
    let m = WorldModel::from_scene(&kitchen_with_states(), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let (fridge, milk) = (m.find("fridge").unwrap(), m.find("milk").unwrap());
    assert!(has(&w0, "milk", "in", "fridge"));
    assert_eq!(w0.hidden_by(milk), Some(fridge));
    assert_eq!(w0.hidden_by(fridge), None);
    let pick = Pattern::new(
        vec![RoleSpec::new("manipulator", Some(Location::Robot)), RoleSpec::new("bottle", None)],
        vec![PatternRelation { subject: 0, predicate: Predicate::Free, object: 0 }],
    )
    .unwrap();
    assert!(pick.matches(&w0).is_empty(), "out of reach in the closed fridge");
    let open =
        w0.apply(&StateChange { states: vec![(fridge, ObjectState::named("open"))], ..Default::default() });
    assert_eq!(open.hidden_by(milk), None);
    assert_eq!(pick.matches(&open).len(), 1);
}

#[test]
fn state_rules_require_forbid_and_need_declared_states() {
    let m = WorldModel::from_scene(&kitchen_with_states(), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let door = m.find("door1").unwrap();
    let rule = |any: &[&str], none: &[&str], declares: &[&str]| StateRule {
        any_of: any.iter().map(|s| s.to_string()).collect(),
        none_of: none.iter().map(|s| s.to_string()).collect(),
        declares: declares.iter().map(|s| s.to_string()).collect(),
    };
    assert!(rule(&["closed"], &[], &[]).admits(&w0, door));
    assert!(!rule(&["open"], &[], &[]).admits(&w0, door));
    assert!(!rule(&[], &["closed", "locked"], &[]).admits(&w0, door));
    assert!(rule(&[], &["locked"], &["open"]).admits(&w0, door));
    assert!(!rule(&[], &[], &["ajar"]).admits(&w0, door), "the door cannot be put into an undeclared state");
    let milk = m.find("milk").unwrap();
    assert!(!rule(&["open"], &[], &[]).admits(&w0, milk), "an object without states is in none");
    assert!(rule(&[], &["locked"], &[]).admits(&w0, milk));
}

#[test]
fn goals_on_states_are_satisfied_by_the_state_name() {
    let m = WorldModel::from_scene(&kitchen_with_states(), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let fridge = m.find("fridge").unwrap();
    let goal = |state: &str| crate::Goal {
        states: vec![crate::GoalState { object: "fridge".into(), state: state.into() }],
        ..Default::default()
    };
    assert!(w0.satisfies_goal(&goal("closed")));
    assert!(!w0.satisfies_goal(&goal("open")));
    let open =
        w0.apply(&StateChange { states: vec![(fridge, ObjectState::named("open"))], ..Default::default() });
    assert!(open.satisfies_goal(&goal("open")) && !open.satisfies_goal(&goal("closed")));
}

#[test]
fn a_rule_admits_what_it_names_and_not_what_it_forbids() {
    let open_only = StateRule { any_of: vec!["closed".into()], ..StateRule::default() };
    assert!(open_only.admits_state_name(Some("closed")));
    assert!(!open_only.admits_state_name(Some("locked")));
    let not_locked = StateRule { none_of: vec!["locked".into()], ..StateRule::default() };
    assert!(not_locked.admits_state_name(Some("closed")));
    assert!(!not_locked.admits_state_name(Some("locked")));
}
