//! Unit tests: validation messages of both formats, and matching on a
//! hand-built scene.

use super::*;
use actgraph_geometry::{Footprint, Point, Pose2, Shape};
use actgraph_scene::scene_graph::{Location, Predicate, SceneGraphSettings, WorldModel};
use actgraph_scene::{Object, Robot, Scene, Task};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

fn parse(v: Value) -> Result<WdagKnowledge, actgraph_scene::SceneError> {
    parse_wdag_knowledge(&v, Path::new("k.json"), "")
}

fn field(v: Value) -> String {
    let e = parse(v).expect_err("must be refused");
    assert_eq!(e.file, Path::new("k.json"));
    assert!(!e.message.is_empty() && !e.message.contains('\n'), "{e}");
    e.field
}

fn pick_up() -> Value {
    json!({"label": "pick_up",
           "roles": [{"name": "hand", "label": "manipulator", "at": "robot"},
                     {"name": "item", "label": "bottle"}, {"name": "table", "label": "table"}],
           "target": "item",
           "precondition": [["hand", "free", "hand"], ["item", "on", "table"]],
           "effect": {"relations": [["item", "held", "hand"]], "at": {"item": "robot"}},
           "appropriate_distance": 0.5, "action_positions": 4, "cost": 0.3})
}

fn with(mut base: Value, key: &str, v: Value) -> Value {
    base[key] = v;
    base
}

#[test]
fn own_format_errors_name_the_field() {
    let ok = parse(json!({"format": "wdag", "actions": [pick_up()]})).unwrap();
    assert_eq!(ok.actions[0].roles.len(), 3);
    assert_eq!(ok.keep_out, DEFAULT_KEEP_OUT);
    let one = |a: Value| json!({"actions": [a]});
    assert_eq!(field(one(with(pick_up(), "colour", json!(1)))), "actions[0].colour");
    assert_eq!(field(one(with(pick_up(), "cost", json!(-1.0)))), "actions[0].cost");
    assert_eq!(field(one(with(pick_up(), "target", json!("nobody")))), "actions[0].target");
    assert_eq!(field(one(with(pick_up(), "target", json!("hand")))), "actions[0].target");
    assert_eq!(
        field(one(with(pick_up(), "precondition", json!([["item", "on", "desk"]])))),
        "actions[0].precondition[0][2]"
    );
    assert_eq!(
        field(one(with(pick_up(), "precondition", json!([["item", "", "table"]])))),
        "actions[0].precondition[0][1]"
    );
    assert_eq!(
        field(one(with(pick_up(), "effect", json!({"relations": [["item", "beside", "table"]]})))),
        "actions[0].effect.relations[0][1]"
    );
    assert_eq!(
        field(one(with(pick_up(), "effect", json!({"delete": ["hand"]})))),
        "actions[0].effect.delete[0]"
    );
    // stated at the robot, but nothing holds it there
    let mut lost = with(pick_up(), "effect", json!({"at": {"item": "robot"}}));
    lost["roles"][1]["at"] = json!("environment");
    assert_eq!(field(one(lost)), "actions[0].effect.at.item");
    // stated in the environment, but held by the hand
    let held = with(
        pick_up(),
        "effect",
        json!({"relations": [["item", "held", "hand"]], "at": {"item": "environment"}}),
    );
    assert_eq!(field(one(held)), "actions[0].effect.at.item");
    assert_eq!(field(one(with(pick_up(), "effect", json!({"smell": 1})))), "actions[0].effect.smell");
    assert_eq!(
        field(one(with(pick_up(), "roles", json!([{"name": "a", "label": "x", "at": "moon"}])))),
        "actions[0].roles[0].at"
    );
    assert_eq!(field(one(with(pick_up(), "action_positions", json!(0)))), "actions[0].action_positions");
    assert_eq!(field(one(with(pick_up(), "keep_out", json!(1.0)))), "actions[0].keep_out");
    let mut no_d = pick_up();
    no_d.as_object_mut().unwrap().remove("appropriate_distance");
    assert_eq!(field(one(no_d)), "actions[0].appropriate_distance");
    assert_eq!(field(json!({"actions": [pick_up(), pick_up()]})), "actions[1].label");
    assert_eq!(field(json!({"format": "pddl", "actions": []})), "format");
    assert_eq!(
        field(json!({"actions": [{"label": "movement", "kind": "movement", "cost": 1.0, "target": "x"}]})),
        "actions[0].target"
    );
    assert_eq!(
        field(
            json!({"actions": [{"label": "dd", "kind": "prohibition", "roles": [{"name": "p", "label": "person"}],
                                  "target": "p", "effect": {"delete": ["p"]}}]})
        ),
        "actions[0].effect"
    );
    let e = parse_wdag_knowledge(
        &json!({"actions": [with(pick_up(), "cost", json!("x"))]}),
        Path::new("s.json"),
        "knowledge.",
    )
    .unwrap_err();
    assert_eq!(e.field, "knowledge.actions[0].cost");
}

fn fig_4_12() -> Value {
    json!({"label": "handover", "cost": 0.3,
           "related_objects": ["bottle", "speaker", "manipulator", "person"],
           "precondition": [["Robot", 0, "held", 0], [0, "Robot", 0, 0], [0, 0, "Robot", 0], [0, 0, 0, 1]],
           "effect": [[1, 0, 0, "held"], [0, "Robot", 0, 0], [0, 0, "free", 0], [0, 0, 0, 1]],
           "appropriate_distance": 1.0, "number_of_action_position": 4,
           "action_model": "0.9 - 0.1 * d"})
}

#[test]
fn matrix_record_reads_as_the_text_says() {
    let a = import_matrix_record(&fig_4_12(), Path::new("f.json")).unwrap();
    assert_eq!(a.format, SourceFormat::Matrix);
    let names: Vec<&str> = a.roles.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["bottle", "speaker", "manipulator", "person"]);
    let at: Vec<Option<Location>> = a.roles.iter().map(|r| r.at).collect();
    assert_eq!(
        at,
        [Some(Location::Robot), Some(Location::Robot), Some(Location::Robot), Some(Location::Environment)]
    );
    assert_eq!(a.target, Some(3));
    let pre: Vec<(usize, &str, usize)> =
        a.precondition.relations().iter().map(|r| (r.subject, r.predicate.as_str(), r.object)).collect();
    assert_eq!(pre, [(0, "held", 2)]);
    let e = a.effect.as_ref().unwrap();
    let eff: Vec<(usize, &str, usize)> =
        e.pattern.relations.iter().map(|r| (r.subject, r.predicate.as_str(), r.object)).collect();
    assert_eq!(eff, [(0, "held", 3), (2, "free", 2)]);
    assert!(e.at.contains(&(0, Location::Environment)) && e.at.contains(&(2, Location::Robot)));
    assert_eq!((a.appropriate_distance, a.action_positions, a.cost), (Some(1.0), 4, 0.3));
    let model = a.action_model.as_ref().expect("an action model");
    assert!((model.reliability(1.0, 0.0).unwrap() - 0.8).abs() < 1e-12);
}

#[test]
fn matrix_errors_name_the_entry() {
    let imp = |v: Value| import_matrix_record(&v, Path::new("f.json")).unwrap_err().field;
    let mut v = fig_4_12();
    v["precondition"][0][1] = json!(1);
    assert_eq!(imp(v), "precondition[0][1]");
    let mut v = fig_4_12();
    v["effect"][1][1] = json!("chair");
    assert_eq!(imp(v), "effect[1][1]");
    let mut v = fig_4_12();
    v["effect"][0][3] = json!("beside");
    assert_eq!(imp(v), "effect[0][3]");
    let mut v = fig_4_12();
    v["effect"].as_array_mut().unwrap().pop();
    assert_eq!(imp(v), "effect");
    let mut v = fig_4_12();
    v["precondition"][2] = json!([0, 0]);
    assert_eq!(imp(v), "precondition[2]");
    // the bottle stays "Robot" although it is handed to the person: contradiction
    let mut v = fig_4_12();
    v["effect"][0][0] = json!("Robot");
    assert_eq!(imp(v), "effect[0][0]");
    let mut v = fig_4_12();
    v["number_of_action_position"] = json!(0);
    assert_eq!(imp(v), "number_of_action_position");
    let mut v = fig_4_12();
    v["colour"] = json!("red");
    assert_eq!(imp(v), "colour");
    // inside a file, the prefix names the record
    let e = parse(json!({"actions": [with(fig_4_12(), "cost", json!(null))]})).unwrap_err();
    assert_eq!(e.field, "actions[0].cost");
}

#[test]
fn detection_by_shape() {
    assert!(is_wdag_knowledge(&json!({"format": "wdag", "actions": []})));
    assert!(is_wdag_knowledge(&fig_4_12()));
    assert!(is_wdag_knowledge(&json!({"actions": [pick_up()]})));
    assert!(!is_wdag_knowledge(&json!({"actions": [{"label": "speech1", "target": "person"}]})));
    assert!(!is_wdag_knowledge(&json!([1, 2])));
    // a single record and a mixed file both load
    let k = parse(fig_4_12()).unwrap();
    assert_eq!(k.actions[0].label, "handover");
    let k = parse(json!({"actions": [pick_up(), fig_4_12()]})).unwrap();
    assert_eq!(k.actions[1].format, SourceFormat::Matrix);
    assert!(parse(json!({"format": "matrix", "actions": [pick_up()]})).is_err());
}

fn scene() -> Scene {
    let o = |id: &str, label: &str, p: [f64; 3], s: Shape| Object::new(id, label, Pose2::from(p), s);
    Scene {
        name: "t".into(),
        source: PathBuf::from("t.json"),
        bounds: None,
        occupancy: None,
        obstacles: Vec::new(),
        objects: vec![
            o("desk1", "desk", [0.0, 3.0, 0.0], Shape::Box([1.2, 0.6])),
            o("person1", "person", [0.0, 3.7, 0.0], Shape::Circle(0.3)),
            o("person2", "person", [3.0, 1.0, 0.0], Shape::Circle(0.3)),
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

#[test]
fn prohibition_splits_the_association() {
    let k = parse(json!({"keep_out": 0.8, "actions": [
        {"label": "speech", "roles": [{"name": "s", "label": "speaker", "at": "robot"}, {"name": "p", "label": "person", "at": "environment"}],
         "target": "p", "effect": {"delete": ["p"]}, "appropriate_distance": 0.4, "cost": 0.3},
        {"label": "dont_disturb", "kind": "prohibition",
         "roles": [{"name": "p", "label": "person"}, {"name": "d", "label": "desk"}],
         "target": "p", "precondition": [["p", "beside", "d"]]}]}))
    .unwrap();
    let m = WorldModel::from_scene(&scene(), &SceneGraphSettings::default()).unwrap();
    let w = m.initial_state();
    let a = k.associate(&w, &ProhibitionSettings::default());
    let p1 = m.find("person1").unwrap();
    let p2 = m.find("person2").unwrap();
    assert_eq!(a.prohibitions.len(), 1);
    assert_eq!(a.prohibitions[0].object, p1);
    assert_eq!(a.prohibitions[0].keep_out, 0.8);
    assert!(a.protects(p1) && !a.protects(p2));
    assert_eq!(a.allowed.iter().map(|x| x.target).collect::<Vec<_>>(), [p2]);
    assert_eq!(a.prohibited.iter().map(|x| x.target).collect::<Vec<_>>(), [p1]);
    // the zone: within 0.8 m of the person's boundary
    assert!(a.in_keep_out(&Point::new(0.0, 4.7)) && !a.in_keep_out(&Point::new(0.0, 4.9)));
    let d = a.prohibitions[0].zone_disc();
    assert!((d.center - Point::new(0.0, 3.7)).norm() < 1e-12 && (d.radius - 1.1).abs() < 1e-12);
    let a = k.associate(&w, &ProhibitionSettings { keep_out: Some(0.1) });
    assert_eq!(a.prohibitions[0].keep_out, 0.1);
    // speech deletes the person it is said to
    let after = k.predict(&w, &a.allowed[0]);
    assert!(after.is_deleted(p2));
    assert!(!after.holds(p1, &Predicate::Held, p2));
}
