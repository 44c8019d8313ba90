//! `parse_scene_str` / `load_scene` on valid scenes and on bad input: the
//! error names the file (`SceneError.file`) and the exact field
//! (`SceneError.field`, or `line L column C`).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use actgraph_scene::{LoadOptions, Scene, SceneError, SubsystemRegistry, load_scene, parse_scene_str};

// The plugin crates register the subsystems; a crate no code names is
// dropped by the linker, so each one is referenced.
use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;

/// The registry of the three built-in plugins.
fn registry() -> SubsystemRegistry {
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
    );
    SubsystemRegistry::from_inventory().expect("no duplicate plugins")
}

/// The workspace's `fixtures/` folder.
fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// Parses `text` as the file `name` (YAML when it ends in `.yaml`), with
/// the start and goal checks on.
fn parse(name: &str, text: &str) -> Result<Scene, SceneError> {
    let reg = registry();
    parse_scene_str(
        text,
        name.ends_with(".yaml"),
        Path::new(name),
        &LoadOptions { subsystems: &reg, check_positions: true },
    )
}

/// Loads a file with the start and goal checks on.
fn load(path: &Path) -> Result<Scene, SceneError> {
    let reg = registry();
    load_scene(path, &LoadOptions { subsystems: &reg, check_positions: true })
}

/// The error of parsing `text` as `name`, which must name `name` and `field`.
fn err(name: &str, text: &str, field: &str) -> SceneError {
    let e = parse(name, text).map(|s| s.name).expect_err("bad input must be refused");
    assert_eq!(e.file, Path::new(name), "{e}");
    assert_eq!(e.field, field, "{e}");
    assert!(!e.message.is_empty() && !e.message.contains('\n'), "{e}");
    e
}

/// A valid scene around the given JSON members.
fn scene_with(members: &str) -> String {
    format!(
        r#"{{"bounds": {{"min": [-2.0, 0.0], "max": [2.0, 6.0]}},
 "robot": {{"pose": [0.0, 0.5, 0.0], "footprint": {{"circle": 0.2}}, "subsystems": ["mobile_base"]}},
 "task": {{"goal": {{"position": [0.0, 5.0]}}}}{members}}}"#
    )
}

/// An object member list with one object of the given shape at (1, 3).
fn one_object(shape: &str) -> String {
    format!(r#", "objects": [{{"id": "a", "label": "box", "pose": [1.0, 3.0, 0.0], "shape": {shape}}}]"#)
}

/// A fresh, empty folder under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let n = N.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("actgraph-scene-load-it-{}-{tag}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_shipped_scenes_load() {
    for name in
        ["default.json", "narrow-door.yaml", "small-house.json", "enclosed-goal.json", "room-L5-n5.json"]
    {
        let s = load(&fixtures().join("scenes").join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!s.robot.subsystems.is_empty(), "{name}");
    }
    let d = load(&fixtures().join("scenes/default.json")).unwrap();
    assert_eq!(d.name, "default-room");
    assert_eq!(d.objects.len(), 5);
    assert_eq!(d.objects[1].id, "chair1");
    assert_eq!(d.relations.len(), 1);
    assert_eq!(d.robot.subsystems, ["mobile_base", "speaker", "manipulator"]);
    assert_eq!(d.carried_or_supported(), ["bottle1"]);
    assert!(d.task.goal.position.is_some());
    let h = load(&fixtures().join("scenes/small-house.json")).unwrap();
    assert!(h.occupancy.is_some());
}

#[test]
fn the_base_scene_of_these_tests_is_valid() {
    let s = parse("base.json", &scene_with(&one_object(r#"{"circle": 0.25}"#))).unwrap();
    assert_eq!(s.objects.len(), 1);
    assert_eq!(s.name, "base", "the name defaults to the file stem");
}

#[test]
fn malformed_json_names_the_line() {
    let e = err("m.json", "{\n  \"robot\": {\n    \"pose\": [0, 0, 0],\n  }\n}\n", "line 4 column 3");
    assert!(e.message.contains("trailing comma"), "{e}");
}

#[test]
fn malformed_yaml_names_the_line() {
    // an unclosed flow sequence: a syntax error, not "0 footprint" as a number
    let e = err("m.yaml", "robot:\n  pose: [0, 0, 0\n  footprint: {circle: 0.2}\n", "line 3 column 12");
    assert!(e.message.contains("flow sequence"), "{e}");
    assert!(!e.message.contains("line 3 column 12"), "the place is said once: {e}");
}

#[test]
fn text_after_the_json_value_is_refused() {
    let text = format!("{}\n}}", scene_with(""));
    let e = err("t.json", &text, "line 4 column 1");
    assert!(e.message.contains("trailing characters"), "{e}");
}

#[test]
fn the_top_level_must_be_a_map() {
    for (name, text) in
        [("l.json", "[1, 2]"), ("n.json", "3"), ("l.yaml", "- robot\n"), ("s.yaml", "robot\n")]
    {
        let e = err(name, text, "");
        assert!(e.message.contains("must be a map"), "{name}: {e}");
    }
}

#[test]
fn empty_text() {
    let e = err("e.json", " \n\t\n", "");
    assert_eq!(e.message, "the file is empty");
}

#[test]
fn missing_file() {
    let p = fixtures().join("bad/no-such-scene.json");
    let e = load(&p).map(|s| s.name).unwrap_err();
    assert_eq!((e.file.as_path(), e.field.as_str()), (p.as_path(), ""));
    assert!(e.message.contains("cannot read the file"), "{e}");
}

#[test]
fn wrong_type() {
    let e = err("w.json", r#"{"robot": {"pose": "a", "footprint": {"circle": 0.2}}}"#, "robot.pose");
    assert!(e.message.contains("invalid type: string \"a\""), "{e}");
}

#[test]
fn pose_with_four_numbers() {
    let e = err(
        "p.json",
        &scene_with(&one_object(r#"{"circle": 0.2}"#).replace("0.0]", "0.0, 1.0]")),
        "objects[0].pose",
    );
    assert_eq!(e.message, "too many elements");
}

#[test]
fn missing_fields_are_named_by_their_path() {
    let e = err("r.json", r#"{"objects": []}"#, "robot");
    assert_eq!(e.message, "missing required field");
    err("r.yaml", "robot: {pose: [0, 0, 0]}\n", "robot.footprint");
    err(
        "r.json",
        &scene_with(r#", "objects": [{"id": "a", "pose": [1, 3, 0], "shape": {"circle": 0.1}}]"#),
        "objects[0].label",
    );
}

#[test]
fn a_field_given_twice() {
    let e = err(
        "d.yaml",
        "robot: {pose: [0, 0, 0], footprint: {circle: 0.2}}\nrobot: {pose: [0, 0, 0]}\n",
        "robot",
    );
    assert_eq!(e.message, "the field is given twice");
    let e =
        err("d.yaml", "robot: {pose: [0, 0, 0], pose: [1, 1, 0], footprint: {circle: 0.2}}\n", "robot.pose");
    assert_eq!(e.message, "the field is given twice");
    err("d.json", r#"{"robot": {"pose": [0, 0, 0], "footprint": {"circle": 0.2}}, "robot": {}}"#, "robot");
    // a free map's repeated key
    let text =
        "robot: {pose: [0, 0, 0], footprint: {circle: 0.2}}\nhri: {held_reliability: {a: 0.1, a: 0.2}}\n";
    let e = parse("h.yaml", text).map(|s| s.name).unwrap_err();
    assert!(
        e.field.starts_with("line 2 column") && e.message.contains("duplicate entry with key \"a\""),
        "{e}"
    );
}

#[test]
fn unknown_top_level_field() {
    let e = err("u.json", &scene_with(r#", "obstacels": []"#), "obstacels");
    assert!(e.message.contains("unknown field `obstacels`"), "{e}");
}

#[test]
fn unknown_shape() {
    let e = err("s.json", &scene_with(&one_object(r#"{"triangle": 1}"#)), "objects[0].shape");
    assert!(e.message.starts_with("unknown shape `triangle`, expected one of"), "{e}");
    let e = err("f.yaml", "robot: {pose: [0, 0.5, 0], footprint: {hexagon: 0.2}}\n", "robot.footprint");
    assert!(e.message.starts_with("unknown shape `hexagon`"), "{e}");
    err("t.json", &scene_with(&one_object(r#"{"circle": 0.2, "box": [1, 1]}"#)), "objects[0].shape");
}

#[test]
fn unknown_field_inside_an_object_is_not_called_a_shape() {
    let text = scene_with(
        r#", "objects": [{"id": "a", "label": "b", "pose": [1, 3, 0], "shape": {"circle": 0.1}, "colour": 1}]"#,
    );
    let e = err("c.json", &text, "objects[0].colour");
    assert!(e.message.starts_with("unknown field `colour`"), "{e}");
}

#[test]
fn non_positive_radius() {
    let e = err("n.json", &scene_with(&one_object(r#"{"circle": -0.1}"#)), "objects[0].shape");
    assert!(e.message.contains("must be positive"), "{e}");
    err("z.json", &scene_with(&one_object(r#"{"circle": 0}"#)), "objects[0].shape");
    err("f.json", &scene_with("").replace("0.2}", "0.0}"), "robot.footprint");
}

#[test]
fn non_finite_numbers_in_yaml() {
    let robot = "robot: {pose: [0, 0.5, 0], footprint: {circle: 0.2}}\n";
    let e = err("p.yaml", "robot: {pose: [0, .nan, 0], footprint: {circle: 0.2}}\n", "robot.pose");
    assert!(e.message.contains("finite") && e.message.contains("NaN"), "{e}");
    let objects = "objects: [{id: a, label: b, pose: [1, 1, 0], shape: {box: [.inf, 1]}}]\n";
    err("s.yaml", &format!("{objects}{robot}"), "objects[0].shape");
    err("g.yaml", &format!("{robot}task: {{goal: {{position: [1, -.inf]}}}}\n"), "task.goal.position");
    err("b.yaml", &format!("bounds: {{min: [0, 0], max: [.nan, 1]}}\n{robot}"), "bounds.max");
}

#[test]
fn out_of_range_coordinates() {
    let e = err("h.json", &scene_with("").replace("[0.0, 5.0]", "[0.0, 5e12]"), "task.goal.position");
    assert!(e.message.contains("out of range"), "{e}");
    err("h.json", &scene_with(&one_object(r#"{"circle": 1e9}"#)), "objects[0].shape");
}

#[test]
fn degenerate_polygons() {
    for (poly, what) in [
        ("[[0, 3], [1, 4]]", "2 vertices"),
        ("[[0, 3], [0.5, 3.5], [1, 4]]", "zero area"),
        ("[[0, 3], [1, 4], [1, 3], [0, 3.5]]", "cross"),
    ] {
        let e = err(
            "o.json",
            &scene_with(&format!(r#", "obstacles": [{{"polygon": {poly}}}]"#)),
            "obstacles[0].polygon",
        );
        assert!(e.message.contains(what), "{poly}: {e}");
        let e =
            err("p.json", &scene_with(&one_object(&format!(r#"{{"polygon": {poly}}}"#))), "objects[0].shape");
        assert!(e.message.contains(what), "{poly}: {e}");
    }
}

#[test]
fn duplicate_ids() {
    let two = r#", "objects": [{"id": "a", "label": "b", "pose": [1, 3, 0], "shape": {"circle": 0.1}},
                                {"id": "a", "label": "b", "pose": [-1, 3, 0], "shape": {"circle": 0.1}}]"#;
    let e = err("d.json", &scene_with(two), "objects[1].id");
    assert!(e.message.contains("duplicate id 'a'"), "{e}");
}

#[test]
fn bounds_min_not_below_max() {
    err("b.json", &scene_with("").replace("[2.0, 6.0]", "[2.0, 0.0]"), "bounds");
    err("b.json", &scene_with("").replace("[2.0, 6.0]", "[-3.0, 6.0]"), "bounds");
}

#[test]
fn start_and_goal_positions() {
    let sofa = one_object(r#"{"box": [1.0, 1.0]}"#).replace("[1.0, 3.0, 0.0]", "[0.0, 0.5, 0.0]");
    let e = err("s.json", &scene_with(&sofa), "robot.pose");
    assert!(e.message.contains("obstacle 'a'"), "{e}");
    let table = one_object(r#"{"box": [1.0, 1.0]}"#).replace("[1.0, 3.0, 0.0]", "[0.0, 5.0, 0.0]");
    let e = err("g.json", &scene_with(&table), "task.goal.position");
    assert!(e.message.contains("obstacle 'a'"), "{e}");
    let e = err("o.json", &scene_with("").replace("[0.0, 0.5, 0.0]", "[0.0, -3.0, 0.0]"), "robot.pose");
    assert!(e.message.contains("outside the bounds"), "{e}");
    let e = err("o.json", &scene_with("").replace("[0.0, 5.0]", "[9.0, 5.0]"), "task.goal.position");
    assert!(e.message.contains("outside the bounds"), "{e}");
    // without the checks the same scene loads
    let reg = registry();
    let opts = LoadOptions { subsystems: &reg, check_positions: false };
    assert!(parse_scene_str(&scene_with(&sofa), false, Path::new("s.json"), &opts).is_ok());
}

#[test]
fn start_in_an_occupied_map_cell() {
    let p = fixtures().join("bad/start-in-map-cell.json");
    let e = load(&p).map(|s| s.name).unwrap_err();
    assert_eq!((e.file.as_path(), e.field.as_str()), (p.as_path(), "robot.pose"));
    assert!(e.message.contains("occupied or unknown map cell"), "{e}");
}

#[test]
fn map_problems() {
    let dir = temp_dir("map");
    let yaml = std::fs::read(fixtures().join("maps/turtlebot3_world/map.yaml")).unwrap();
    std::fs::write(dir.join("map.yaml"), yaml).unwrap();
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"occupancy": "map.yaml", "robot": {"pose": [-2.0, -0.5, 0.0], "footprint": {"circle": 0.11}}}"#,
    )
    .unwrap();
    // the image is missing
    let e = load(&scene).map(|s| s.name).unwrap_err();
    assert_eq!((e.file, e.field.as_str()), (dir.join("map.pgm"), "image"), "{}", e.message);
    // with the image the scene loads
    std::fs::copy(fixtures().join("maps/turtlebot3_world/map.pgm"), dir.join("map.pgm")).unwrap();
    assert!(load(&scene).is_ok());
    // outside the map
    let far = dir.join("far.json");
    std::fs::write(
        &far,
        r#"{"occupancy": "map.yaml", "robot": {"pose": [50.0, 0.0, 0.0], "footprint": {"circle": 0.11}}}"#,
    )
    .unwrap();
    let e = load(&far).map(|s| s.name).unwrap_err();
    assert_eq!((e.file.as_path(), e.field.as_str()), (far.as_path(), "robot.pose"));
    assert!(e.message.contains("outside the map"), "{e}");
    // no map yaml
    let e = err("n.json", &scene_with(r#", "occupancy": "nowhere/map.yaml""#), "occupancy");
    assert!(e.message.contains("map file not found"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn knowledge_file_must_exist() {
    let e = err("k.json", &scene_with(r#", "knowledge": "nowhere/astron.json""#), "knowledge");
    assert!(e.message.contains("knowledge file not found"), "{e}");
    err("k.json", &scene_with(r#", "knowledge": 3"#), "knowledge");
}

#[test]
fn unknown_subsystem_lists_the_known_ones() {
    let text = scene_with("").replace(r#"["mobile_base"]"#, r#"["mobile_base", "laser"]"#);
    let e = err("u.json", &text, "robot.subsystems[1]");
    assert!(
        e.message.starts_with("unknown subsystem 'laser', known: manipulator, mobile_base, speaker ("),
        "{e}"
    );
}

#[test]
fn relations_name_known_ids() {
    let e = err(
        "r.json",
        &scene_with(&format!(
            "{}, \"relations\": [[\"a\", \"on\", \"table9\"]]",
            one_object(r#"{"circle": 0.1}"#)
        )),
        "relations[0][2]",
    );
    assert!(e.message.contains("unknown object id 'table9'"), "{e}");
    let goal = scene_with(&one_object(r#"{"circle": 0.1}"#))
        .replace(r#""position": [0.0, 5.0]"#, r#""relations": [["ghost", "on", "a"]]"#);
    err("g.json", &goal, "task.goal.relations[0][0]");
    let e = err(
        "h.json",
        &scene_with("").replace("\"subsystems\"", "\"holding\": \"cup\", \"subsystems\""),
        "robot.holding",
    );
    assert!(e.message.contains("'cup'"), "{e}");
}

#[test]
fn hri_settings() {
    let e = err("w.json", &scene_with(r#", "hri": {"w_s": 1.5}"#), "hri.w_s");
    assert!(e.message.contains("[0, 1]"), "{e}");
    err("w.json", &scene_with(r#", "hri": {"w_s": -0.1}"#), "hri.w_s");
    err("t.json", &scene_with(r#", "hri": {"task": "dancing"}"#), "hri.task");
    err("g.json", &scene_with(r#", "hri": {"grid_resolution": 0}"#), "hri.grid_resolution");
    err(
        "p.json",
        &scene_with(r#", "hri": {"held_reliability": {"nobody": 0.5}}"#),
        "hri.held_reliability.nobody",
    );
}
