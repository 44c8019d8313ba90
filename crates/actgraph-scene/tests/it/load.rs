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

#[test]
fn hri_block_rejects_unknown_keys() {
    // a typo used to fall back to the defaults silently
    let e = err("k.json", &scene_with(r#", "hri": {"w_S": 0.3}"#), "hri.w_S");
    assert!(e.message.contains("unknown field `w_S`") && e.message.contains("`w_s`"), "{e}");
    err("k.json", &scene_with(r#", "hri": {"held_reliabilty": {}}"#), "hri.held_reliabilty");
    let yaml = "robot: {pose: [0, 0.5, 0], footprint: {circle: 0.2}}\nhri: {grid_resolutoin: 0.1}\n";
    err("k.yaml", yaml, "hri.grid_resolutoin");
    // the known keys still load, `knowledge` as a path or an object
    let s = parse("ok.json", &scene_with(r#", "hri": {"knowledge": {"approach": {"seed": 3}}, "w_s": 0.2}"#))
        .unwrap();
    assert!(s.hri.as_ref().unwrap().knowledge.as_ref().unwrap().is_object());
    let e = err("k.json", &scene_with(r#", "hri": {"knowledge": 3}"#), "hri.knowledge");
    assert!(e.message.contains("a file path or an object"), "{e}");
}

#[test]
fn issue_13_grid_resolution_is_range_checked() {
    // 2^63 and 1e308 panicked in the field, 1e-308 and 1e9 asked for 1.1 TB
    for g in ["9223372036854775808", "1e308", "1e-308", "1e9", "0.0005", "10.5", "-0.05"] {
        let e = err(
            "g.json",
            &scene_with(&format!(r#", "hri": {{"grid_resolution": {g}}}"#)),
            "hri.grid_resolution",
        );
        assert!(e.message.contains("must be in [0.001, 10] m"), "{g}: {e}");
        assert!(e.message.len() < 80, "{g}: the number is shown short: {e}");
    }
    for g in ["0.001", "0.05", "10"] {
        parse("g.json", &scene_with(&format!(r#", "hri": {{"grid_resolution": {g}}}"#))).unwrap();
    }
}

#[test]
fn yaw_and_sizes_are_range_checked() {
    let e = err("y.json", &scene_with("").replace("[0.0, 0.5, 0.0]", "[0.0, 0.5, 90.0]"), "robot.pose");
    assert!(e.message.contains("yaw 90 is out of range") && e.message.contains("2 pi"), "{e}");
    let obj = one_object(r#"{"circle": 0.25}"#).replace("[1.0, 3.0, 0.0]", "[1.0, 3.0, -7.0]");
    err("y.json", &scene_with(&obj), "objects[0].pose");
    parse("y.json", &scene_with("").replace("[0.0, 0.5, 0.0]", "[0.0, 0.5, -6.283]")).unwrap();
    let e = err("r.json", &scene_with(&one_object(r#"{"circle": 1e-9}"#)), "objects[0].shape");
    assert!(e.message.contains("below the smallest size, 0.001 m"), "{e}");
    err("r.json", &scene_with(&one_object(r#"{"box": [1.0, 0.0005]}"#)), "objects[0].shape");
    err("r.json", &scene_with("").replace("0.2}", "0.0001}"), "robot.footprint");
}

/// `n` objects in a row along y = 3 (discs of 0.01 m, 0.05 m apart).
fn many_objects(n: usize) -> String {
    let objects: Vec<String> = (0..n)
        .map(|i| {
            let x = -1.5 + 0.05 * (i % 60) as f64;
            let y = 2.0 + 0.05 * (i / 60) as f64;
            format!(r#"{{"id": "o{i}", "label": "pin", "pose": [{x:.2}, {y:.2}, 0.0], "shape": {{"circle": 0.01}}}}"#)
        })
        .collect();
    format!(r#", "objects": [{}]"#, objects.join(", "))
}

#[test]
fn the_limits_block_is_parsed_and_checked() {
    let s = parse("l.json", &scene_with("")).unwrap();
    assert_eq!(s.limits, actgraph_scene::Limits::default());
    let s = parse(
        "l.json",
        &scene_with(
            r#", "limits": {"max_grid_cells": 9000000, "max_world_states": 3, "max_graph_nodes": 500}"#,
        ),
    )
    .unwrap();
    assert_eq!(
        (s.limits.max_grid_cells, s.limits.max_world_states, s.limits.max_graph_nodes),
        (9_000_000, 3, 500)
    );
    assert_eq!(s.limits.max_objects, actgraph_scene::limits::DEFAULT_MAX_OBJECTS);
    let e = err("l.json", &scene_with(r#", "limits": {"max_object": 5}"#), "limits.max_object");
    assert!(e.message.contains("`max_objects`"), "{e}");
    err("l.json", &scene_with(r#", "limits": {"max_objects": -1}"#), "limits.max_objects");
    err("l.json", &scene_with(r#", "limits": {"max_objects": 1.5}"#), "limits.max_objects");
    let e = err("l.json", &scene_with(r#", "limits": {"max_map_pixels": 0}"#), "limits.max_map_pixels");
    assert!(e.message.contains("at least 1"), "{e}");
}

#[test]
fn too_many_objects_names_the_limit_and_how_to_raise_it() {
    let text = scene_with(&format!(r#"{}, "limits": {{"max_objects": 10}}"#, many_objects(11)));
    let e = err("o.json", &text, "objects");
    assert!(e.message.contains("11 objects exceed the limit max_objects = 10"), "{e}");
    assert!(e.message.contains(r#""limits": {"max_objects": N}"#), "{e}");
    parse("o.json", &scene_with(&format!(r#"{}, "limits": {{"max_objects": 11}}"#, many_objects(11))))
        .unwrap();
    // the default cap
    let n = actgraph_scene::limits::DEFAULT_MAX_OBJECTS + 1;
    let e = err("o.json", &scene_with(&many_objects(n)), "objects");
    assert!(e.message.contains(&format!("{n} objects exceed the limit max_objects = {}", n - 1)), "{e}");
    // obstacles are capped by the same number
    let obstacle = r#"{"polygon": [[1.5, 1.0], [1.9, 1.0], [1.9, 1.4]]}"#;
    let text =
        scene_with(&format!(r#", "obstacles": [{obstacle}, {obstacle}], "limits": {{"max_objects": 1}}"#));
    err("o.json", &text, "obstacles");
}

#[test]
fn overrides_win_over_the_scene_s_limits() {
    let reg = registry();
    let opts = LoadOptions { subsystems: &reg, check_positions: true };
    let text = scene_with(&format!(r#"{}, "limits": {{"max_objects": 3}}"#, many_objects(5)));
    let mut o = actgraph_scene::LimitOverrides::default();
    o.set_assignment("max_objects=5").unwrap();
    let s =
        actgraph_scene::parse_scene_str_with_limits(&text, false, Path::new("o.json"), &opts, &o).unwrap();
    assert_eq!(s.limits.max_objects, 5);
    o.set_assignment("max_objects=4").unwrap();
    let e = actgraph_scene::parse_scene_str_with_limits(&text, false, Path::new("o.json"), &opts, &o)
        .map(|s| s.name)
        .unwrap_err();
    assert_eq!(e.field, "objects", "{e}");
}

#[test]
fn issue_13_deep_yaml_nesting_is_refused_quickly() {
    // 100 000 levels took the YAML parser 44 s before serde's recursion limit
    let robot = "robot: {pose: [0, 0.5, 0], footprint: {circle: 0.2}}\n";
    let deep = format!("{robot}meta: {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
    let t0 = std::time::Instant::now();
    let e = err("d.yaml", &deep, "line 2 column 135");
    assert!(e.message.contains("nest deeper than 128 levels"), "{e}");
    assert!(t0.elapsed().as_secs_f64() < 1.0, "took {:?}", t0.elapsed());
    // brackets in quoted strings and comments do not count; 100 levels are fine
    let quoted = format!(
        "{robot}meta: {{a: '{}', b: \"{}\"}} # {}\n",
        "[".repeat(200),
        "{".repeat(200),
        "[".repeat(200)
    );
    parse("q.yaml", &quoted).unwrap();
    parse("n.yaml", &format!("{robot}meta: {}{}\n", "[".repeat(100), "]".repeat(100))).unwrap();
}
