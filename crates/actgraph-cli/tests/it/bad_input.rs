//! Bad input: exit 2, one line on stderr naming the file and the field (or
//! line), nothing on stdout, no figure left behind. One test per case; the
//! scene files are in `fixtures/bad/` (named after the case) or built in a
//! temp dir when they need one.

use crate::common::{Run, TempDir, actgraph, json_without_timing, root, s, stdout_of};
use std::path::Path;

/// The names in a folder, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("list the temp dir")
        .map(|e| e.expect("dir entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Checks one run against the bad-input rules and returns the message line.
fn check_run(run: &Run, what: &str, file: &str, field: &str, needles: &[&str]) {
    assert_eq!(run.code, Some(2), "{what}: exit code: {run:#?}");
    assert!(run.stdout.is_empty(), "{what}: stdout must be empty: {run:#?}");
    let line = run.stderr.strip_suffix('\n').unwrap_or_else(|| panic!("{what}: no message line: {run:#?}"));
    assert!(!line.contains('\n'), "{what}: the message must be one line: {run:#?}");
    for bad in ["panicked", "backtrace", "RUST_BACKTRACE", "thread '"] {
        assert!(!line.contains(bad), "{what}: a panic on bad input: {line}");
    }
    let prefix =
        if field.is_empty() { format!("actgraph: {file}: ") } else { format!("actgraph: {file}: {field}: ") };
    assert!(
        line.starts_with(&prefix),
        "{what}: expected the message to start with\n  {prefix}\ngot\n  {line}"
    );
    let message = &line[prefix.len()..];
    assert!(!message.trim().is_empty(), "{what}: no explanation after the field: {line}");
    for n in needles {
        assert!(message.contains(n), "{what}: expected {n:?} in the message: {line}");
    }
}

/// Runs `plan SCENE --json --svg OUT` and `graph SCENE --svg OUT` and
/// checks both: exit 2, nothing on stdout, one line on stderr that starts
/// with `actgraph: FILE: FIELD: ` (FILE is the file that is wrong, as the
/// user would write it; FIELD the exact field path or `line L column C`)
/// and contains every needle, and OUT (nor anything else) left in the
/// output folder.
fn bad_naming(scene: &str, file: &str, field: &str, needles: &[&str]) {
    let out_dir = TempDir::new("bad-out");
    let svg = out_dir.join("out.svg");
    let commands: [&[&str]; 2] =
        [&["plan", scene, "--json", "--svg", s(&svg)], &["graph", scene, "--svg", s(&svg)]];
    for args in commands {
        let what = format!("actgraph {}", args.join(" "));
        check_run(&actgraph(args), &what, file, field, needles);
        assert!(!svg.exists(), "{what}: the figure must not be written");
        assert!(listing(out_dir.path()).is_empty(), "{what}: files left: {:?}", listing(out_dir.path()));
    }
}

/// [`bad_naming`] where the wrong file is the scene itself.
fn bad(scene: &str, field: &str, needles: &[&str]) {
    bad_naming(scene, scene, field, needles);
}

/// A scene of `fixtures/bad/`, relative to the workspace root.
fn fixture(name: &str) -> String {
    let rel = format!("fixtures/bad/{name}");
    assert!(root().join(&rel).is_file(), "missing fixture {rel}");
    rel
}

/// A valid scene around the given JSON members (bounds, a disc robot at
/// (0, 0.5), a goal), for cases built in a temp dir.
fn scene_with(members: &str) -> String {
    format!(
        r#"{{"name": "t", "bounds": {{"min": [-2.0, 0.0], "max": [2.0, 6.0]}},
 "robot": {{"pose": [0.0, 0.5, 0.0], "footprint": {{"circle": 0.2}}, "subsystems": ["mobile_base"]}},
 "task": {{"goal": {{"position": [0.0, 5.0]}}}}{members}}}"#
    )
}

#[test]
fn the_valid_base_scene_of_the_temp_cases_loads() {
    // Guards the temp-dir cases below: their only defect is the one they add.
    let dir = TempDir::new("base");
    let scene = dir.write("base.json", scene_with(""));
    let run = actgraph(["plan", s(&scene), "--json"]);
    assert_eq!(run.code, Some(0), "{run:#?}");
}

#[test]
fn malformed_json_names_the_line() {
    bad(&fixture("malformed.json"), "line 6 column 5", &["expected `,` or `]`"]);
}

#[test]
fn malformed_yaml_names_the_line() {
    bad(&fixture("malformed.yaml"), "line 5 column 12", &["flow sequence", "line 4 column 9"]);
}

#[test]
fn empty_file() {
    bad(&fixture("empty.json"), "", &["the file is empty"]);
}

#[test]
fn whitespace_only_yaml_file() {
    let dir = TempDir::new("blank");
    let scene = dir.write("blank.yaml", "  \n\n");
    bad(s(&scene), "", &["the file is empty"]);
}

#[test]
fn missing_file() {
    let scene = "fixtures/bad/no-such-scene.json";
    assert!(!root().join(scene).exists());
    bad(scene, "", &["cannot read the file"]);
}

#[test]
fn wrong_type_pose_string() {
    bad(&fixture("wrong-type.json"), "objects[0].pose", &["invalid type: string \"a\""]);
}

#[test]
fn missing_required_field_robot() {
    bad(&fixture("missing-robot.json"), "robot", &["missing required field"]);
}

#[test]
fn missing_nested_field() {
    let dir = TempDir::new("nested");
    let scene = dir.write("no-footprint.json", r#"{"robot": {"pose": [0.0, 0.0, 0.0]}}"#);
    bad(s(&scene), "robot.footprint", &["missing required field"]);
}

#[test]
fn unknown_top_level_field() {
    bad(&fixture("unknown-field.json"), "obstacels", &["unknown field `obstacels`", "`obstacles`"]);
}

#[test]
fn unknown_shape() {
    bad(&fixture("unknown-shape.json"), "objects[1].shape", &["unknown shape `triangle`", "`circle`"]);
}

#[test]
fn negative_circle_radius() {
    bad(&fixture("negative-radius.json"), "objects[0].shape", &["radius must be positive", "-0.25"]);
}

#[test]
fn zero_circle_radius() {
    bad(&fixture("zero-radius.json"), "objects[0].shape", &["radius must be positive, got 0"]);
}

#[test]
fn nan_in_a_pose() {
    bad(&fixture("nan-pose.yaml"), "objects[0].pose", &["finite", "NaN"]);
}

#[test]
fn infinity_in_a_size() {
    bad(&fixture("inf-size.yaml"), "objects[0].shape", &["size_y", "finite", "inf"]);
}

#[test]
fn nan_in_the_goal() {
    bad(&fixture("nan-goal.yaml"), "task.goal.position", &["finite", "NaN"]);
}

#[test]
fn infinity_in_the_robot_pose() {
    let dir = TempDir::new("inf-robot");
    let scene = dir.write("inf-robot.yaml", "robot: {pose: [-.inf, 0.5, 0.0], footprint: {circle: 0.2}}\n");
    bad(s(&scene), "robot.pose", &["finite", "-inf"]);
}

#[test]
fn huge_coordinate() {
    // 1e30 is finite but no building: it would make the builder sample a
    // boundary of astronomical length.
    let dir = TempDir::new("huge");
    let scene = dir.write(
        "huge.json",
        r#"{"bounds": {"min": [-1e30, 0.0], "max": [2.0, 6.0]}, "robot": {"pose": [0.0, 0.5, 0.0], "footprint": {"circle": 0.2}}}"#,
    );
    bad(s(&scene), "bounds.min", &["out of range"]);
}

#[test]
fn obstacle_polygon_with_two_vertices() {
    bad(
        &fixture("obstacle-two-vertices.json"),
        "obstacles[0].polygon",
        &["degenerate polygon", "2 vertices"],
    );
}

#[test]
fn obstacle_polygon_with_zero_area() {
    bad(&fixture("obstacle-zero-area.json"), "obstacles[0].polygon", &["degenerate polygon", "zero area"]);
}

#[test]
fn obstacle_polygon_bow_tie() {
    bad(&fixture("obstacle-bow-tie.json"), "obstacles[0].polygon", &["degenerate polygon", "cross"]);
}

#[test]
fn object_polygon_with_two_vertices() {
    bad(&fixture("object-two-vertices.json"), "objects[1].shape", &["degenerate polygon", "2 vertices"]);
}

#[test]
fn object_polygon_with_zero_area() {
    bad(&fixture("object-zero-area.json"), "objects[1].shape", &["degenerate polygon", "zero area"]);
}

#[test]
fn object_polygon_bow_tie() {
    bad(&fixture("object-bow-tie.json"), "objects[1].shape", &["degenerate polygon", "cross"]);
}

#[test]
fn duplicate_object_ids() {
    bad(&fixture("duplicate-id.json"), "objects[1].id", &["duplicate id 'chair1'", "objects[0]"]);
}

#[test]
fn bounds_min_equal_to_max() {
    bad(&fixture("bounds-min-max.json"), "bounds", &["min must be below max"]);
}

#[test]
fn bounds_min_above_max() {
    let dir = TempDir::new("bounds");
    let scene = dir.write(
        "bounds.json",
        r#"{"bounds": {"min": [3.0, 0.0], "max": [-3.0, 6.0]}, "robot": {"pose": [0.0, 0.5, 0.0], "footprint": {"circle": 0.2}}}"#,
    );
    bad(s(&scene), "bounds", &["min must be below max"]);
}

#[test]
fn start_inside_an_obstacle() {
    bad(&fixture("start-in-obstacle.json"), "robot.pose", &["start (0.000, 0.500)", "obstacle 'sofa1'"]);
}

#[test]
fn start_inside_a_plain_polygon() {
    let dir = TempDir::new("start-poly");
    let scene = dir.write(
        "start-poly.json",
        scene_with(r#", "obstacles": [{"polygon": [[-0.5, 0.2], [0.5, 0.2], [0.5, 0.8], [-0.5, 0.8]]}]"#),
    );
    bad(s(&scene), "robot.pose", &["obstacle 'obstacles[0]'"]);
}

#[test]
fn start_outside_the_bounds() {
    bad(&fixture("start-outside-bounds.json"), "robot.pose", &["start (0.000, 0.500)", "outside the bounds"]);
}

#[test]
fn goal_inside_an_obstacle() {
    bad(
        &fixture("goal-in-obstacle.json"),
        "task.goal.position",
        &["goal (0.000, 5.000)", "obstacle 'table1'"],
    );
}

#[test]
fn start_in_an_occupied_map_cell() {
    // turtlebot3_world's centre pillar stands at (0, 0).
    bad(&fixture("start-in-map-cell.json"), "robot.pose", &["start (0.000, 0.000)", "occupied"]);
}

/// A temp dir holding turtlebot3_world's map.yaml (not its image) and a
/// scene `scene.json` using it.
fn map_dir(name: &str) -> TempDir {
    let dir = TempDir::new(name);
    let yaml = std::fs::read(root().join("fixtures/maps/turtlebot3_world/map.yaml")).expect("map yaml");
    dir.write("map.yaml", yaml);
    dir.write(
        "scene.json",
        r#"{"occupancy": "map.yaml", "robot": {"pose": [-2.0, -0.5, 0.0], "footprint": {"circle": 0.11}}, "task": {"goal": {"position": [1.9, 0.5]}}}"#,
    );
    dir
}

#[test]
fn missing_map_image() {
    let dir = map_dir("no-image");
    let image = dir.join("map.pgm");
    bad_naming(s(&dir.join("scene.json")), s(&image), "image", &["cannot read the map image"]);
}

#[test]
fn unreadable_map_image() {
    let dir = map_dir("bad-image");
    let image = dir.write("map.pgm", "P5\n384 384\n255\nthis is not the pixel data");
    bad_naming(s(&dir.join("scene.json")), s(&image), "image", &["map image"]);
}

#[test]
fn missing_map_yaml() {
    bad(&fixture("missing-map.json"), "occupancy", &["map file not found", "no_such_map/map.yaml"]);
}

#[test]
fn missing_knowledge_file() {
    bad(&fixture("missing-knowledge.json"), "knowledge", &["not found", "no-such-knowledge.json"]);
}

#[test]
fn knowledge_file_with_a_wrong_field() {
    bad_naming(
        &fixture("knowledge-wrong-field.json"),
        "fixtures/bad/knowledge/wrong-field.json",
        "actions[0].efect",
        &["unknown field `efect`"],
    );
}

#[test]
fn inline_knowledge_with_a_wrong_value() {
    let dir = TempDir::new("inline-knowledge");
    let scene = dir.write(
        "inline.json",
        scene_with(
            r#", "knowledge": {"actions": [{"label": "speech1", "target": "person", "appropriate_distance": 0.8, "cost": -1.0}]}"#,
        ),
    );
    bad(s(&scene), "knowledge.actions[0].cost", &["finite number in [0, 1000000]"]);
}

#[test]
fn knowledge_distances_and_costs_have_upper_bounds() {
    let dir = TempDir::new("knowledge-upper-bounds");
    let cases = [
        (
            r#""appropriate_distance": 800.0, "cost": 1.0"#,
            "knowledge.actions[0].appropriate_distance",
            "[0, 100] m",
        ),
        (r#""appropriate_distance": 0.8, "cost": 1e300"#, "knowledge.actions[0].cost", "[0, 1000000]"),
    ];
    for (i, (numbers, field, words)) in cases.into_iter().enumerate() {
        let knowledge = format!(
            r#", "knowledge": {{"actions": [{{"label": "speech1", "target": "person", {numbers}}}]}}"#
        );
        let scene = dir.write(&format!("upper-{i}.json"), scene_with(&knowledge));
        bad(s(&scene), field, &[words]);
    }
    let near = r#", "knowledge": {"actions": [{"label": "speech1", "target": "person", "appropriate_distance": 0.8, "cost": 1.0}],
        "affordances": [{"action": "speech1", "requires": ["speech"], "object_set": {"label": "person", "near": {"label": "chair", "range": [0.5, 1000.0]}}}]}"#;
    let scene = dir.write("upper-near.json", scene_with(near));
    bad(s(&scene), "knowledge.affordances[0].object_set.near.range", &["<= 100 m"]);
}

#[test]
fn unknown_subsystem_lists_the_known_ones() {
    bad(
        &fixture("unknown-subsystem.json"),
        "robot.subsystems[1]",
        &["unknown subsystem 'laser_pointer'", "known: manipulator, mobile_base, speaker"],
    );
}

#[test]
fn relation_naming_an_unknown_id() {
    bad(&fixture("unknown-relation-id.json"), "relations[0][2]", &["unknown object id 'table2'"]);
}

#[test]
fn hri_w_s_out_of_range() {
    bad(&fixture("hri-w_s-out-of-range.json"), "hri.w_s", &["must be in [0, 1]", "1.5"]);
}

#[test]
fn unknown_method_is_clap_s_error() {
    let dir = TempDir::new("method");
    let svg = dir.join("out.svg");
    let run = actgraph(["plan", "fixtures/scenes/default.json", "--method", "fastest", "--svg", s(&svg)]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stdout.is_empty(), "{run:#?}");
    assert!(run.stderr.contains("invalid value 'fastest' for '--method <METHOD>'"), "{run:#?}");
    for m in ["full", "geometric", "association", "namo", "prior-only"] {
        assert!(run.stderr.contains(m), "{m} not offered: {run:#?}");
    }
    assert!(!run.stderr.contains("panicked"), "{run:#?}");
    assert!(!svg.exists());
}

#[test]
fn inline_knowledge_naming_an_unknown_action_plugin() {
    let dir = TempDir::new("unknown-action");
    let scene = dir.write(
        "inline.json",
        scene_with(
            r#", "knowledge": {"actions": [{"label": "dance", "target": "person", "appropriate_distance": 0.8, "cost": 0.3}]}"#,
        ),
    );
    bad(
        s(&scene),
        "knowledge.actions[0].label",
        &[
            "unknown action 'dance'",
            "known: close, dont_disturb, handover, manipulation, open, pick_up, place, push, speech, speech1, speech2",
        ],
    );
}

#[test]
fn affordance_naming_an_unknown_action_label() {
    let dir = TempDir::new("unknown-affordance");
    let scene = dir.write(
        "inline.json",
        scene_with(
            r#", "knowledge": {"actions": [{"label": "speech1", "target": "person", "appropriate_distance": 0.5, "effect": "removed", "cost": 0.3}],
                 "affordances": [{"action": "speech9", "requires": ["speech"], "object_set": {"label": "person"}}]}"#,
        ),
    );
    bad(s(&scene), "knowledge.affordances[0].action", &["unknown action label 'speech9'", "known: speech1"]);
}

#[test]
fn affordance_range_that_is_not_a_range() {
    let dir = TempDir::new("bad-range");
    let scene = dir.write(
        "inline.json",
        scene_with(
            r#", "knowledge": {"actions": [{"label": "speech2", "target": "person", "appropriate_distance": 0.5, "influenced": "chair", "effect": "removed", "cost": 0.3}],
                 "affordances": [{"action": "speech2", "object_set": {"label": "person", "near": {"label": "chair", "range": [2.0, "far"]}}}]}"#,
        ),
    );
    bad(s(&scene), "knowledge.affordances[0].object_set.near.range[1]", &["invalid type"]);
}

/// Runs `field SCENE --json --png OUT` and `approach SCENE --json --svg OUT`
/// and checks both as [`bad_naming`] does.
fn bad_hri(scene: &str, field: &str, needles: &[&str]) {
    let out_dir = TempDir::new("bad-hri-out");
    let (png, svg) = (out_dir.join("out.png"), out_dir.join("out.svg"));
    let commands: [&[&str]; 2] =
        [&["field", scene, "--json", "--png", s(&png)], &["approach", scene, "--json", "--svg", s(&svg)]];
    for args in commands {
        let what = format!("actgraph {}", args.join(" "));
        check_run(&actgraph(args), &what, scene, field, needles);
        assert!(listing(out_dir.path()).is_empty(), "{what}: files left: {:?}", listing(out_dir.path()));
    }
}

/// [`bad`] and [`bad_hri`]: every command refuses the scene the same way.
fn bad_everywhere(scene: &str, field: &str, needles: &[&str]) {
    bad(scene, field, needles);
    bad_hri(scene, field, needles);
}

#[test]
fn issue_13_hri_block_rejects_unknown_keys() {
    bad_everywhere(&fixture("hri-unknown-key.json"), "hri.w_S", &["unknown field `w_S`", "`w_s`"]);
}

#[test]
fn issue_13_grid_resolution_that_crashed_the_field() {
    // 2^63 and 1e308 panicked in field.rs; 1e-308 and 1e9 asked for 1.1 TB and aborted
    for (name, shown) in [
        ("hri-grid-resolution-2e63.json", "9.223372036854776e18"),
        ("hri-grid-resolution-1e308.json", "1e308"),
        ("hri-grid-resolution-1e-308.json", "1e-308"),
        ("hri-grid-resolution-1e9.json", "1e9"),
    ] {
        bad_everywhere(&fixture(name), "hri.grid_resolution", &["must be in [0.001, 10] m", shown]);
    }
}

#[test]
fn issue_13_too_many_grid_cells_names_the_limit() {
    bad_hri(
        &fixture("too-many-grid-cells.json"),
        "hri.grid_resolution",
        &[
            "6000000 grid cells (2000 x 3000 at 0.002 m)",
            "exceed the limit max_grid_cells = 4000000",
            r#"raise it with "limits": {"max_grid_cells": N} in the scene file"#,
        ],
    );
}

#[test]
fn issue_13_raising_max_grid_cells_lets_the_field_run() {
    let text = std::fs::read_to_string(root().join(fixture("too-many-grid-cells.json"))).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["limits"] = serde_json::json!({"max_grid_cells": 6_000_000});
    let dir = TempDir::new("raised");
    let scene = dir.write("raised.json", v.to_string());
    let run = actgraph(["field", s(&scene), "--json"]);
    assert_eq!(run.code, Some(0), "{run:#?}");
    let report = crate::common::json(&run.stdout);
    assert_eq!(report["grid"]["width"], 2000, "{report}");
    assert_eq!(report["grid"]["height"], 3000, "{report}");
}

#[test]
fn issue_13_limits_block_is_checked() {
    bad_everywhere(
        &fixture("limits-unknown-key.json"),
        "limits.max_grid_cell",
        &["unknown field `max_grid_cell`", "`max_grid_cells`"],
    );
    bad_everywhere(&fixture("limits-zero.json"), "limits.max_objects", &["must be at least 1"]);
}

#[test]
fn issue_13_too_many_objects_names_the_limit() {
    bad_everywhere(
        &fixture("too-many-objects.json"),
        "objects",
        &["3 objects exceed the limit max_objects = 2", r#""limits": {"max_objects": N}"#],
    );
}

#[test]
fn issue_13_yaw_and_radius_ranges() {
    bad_everywhere(&fixture("yaw-in-degrees.json"), "robot.pose", &["yaw 90 is out of range", "2 pi"]);
    bad_everywhere(
        &fixture("radius-below-1mm.json"),
        "objects[0].shape",
        &["the circle radius 1e-9 m is below the smallest size, 0.001 m"],
    );
}

#[test]
fn issue_13_map_resolution_out_of_range() {
    bad_naming(
        &fixture("map-resolution-out-of-range.json"),
        "fixtures/bad/maps/coarse.yaml",
        "resolution",
        &["in [0.001, 10]", "not 50"],
    );
}

#[test]
fn issue_13_too_many_map_pixels_names_the_limit() {
    bad_naming(
        &fixture("too-many-map-pixels.json"),
        "fixtures/bad/maps/free-40x20.pgm",
        "image",
        &["800 pixels (40 x 20) exceed the limit max_map_pixels = 100", r#""limits": {"max_map_pixels": N}"#],
    );
}

#[test]
fn limits_on_the_command_line_override_the_scene_and_name_themselves() {
    // a graph-node cap below what the default scene needs
    let run = actgraph(["plan", "fixtures/scenes/default.json", "--limit", "max_graph_nodes=10"]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("limits.max_graph_nodes"), "{}", run.stderr);
    assert!(run.stderr.contains("--limit max_graph_nodes=N"), "{}", run.stderr);
    // the same through the one builder (Chapter 2 knowledge)
    let run = actgraph(["graph", "fixtures/scenes/astron-exp3-3.3.json", "--limit", "max_graph_nodes=100"]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("exceed the limit max_graph_nodes = 100"), "{}", run.stderr);
    // a bad assignment
    let run = actgraph(["plan", "fixtures/scenes/default.json", "--limit", "max_nodes=10"]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("--limit: unknown limit 'max_nodes'"), "{}", run.stderr);
    // max_world_states is the goal-directed search's budget: exit 3, and the reason says so
    for flags in [["--limit", "max_world_states=2"], ["--max-world-states", "2"]] {
        let mut args = vec!["plan", "fixtures/scenes/wdag-c-push-chair.json", "--json"];
        args.extend(flags);
        let r = json_without_timing(&stdout_of(&args, 3));
        assert_eq!(r["graph"]["search"]["stopped_by"], "max_world_states");
        assert_eq!(r["graph"]["search"]["states_expanded"], 2);
        let reason = r["reason"].as_str().unwrap();
        assert!(
            reason.contains("budget of 2 world states") && reason.contains("--max-world-states N"),
            "{reason}"
        );
    }
    // and the breadth-first search's bound on layers
    let r = json_without_timing(&stdout_of(
        &[
            "plan",
            "fixtures/scenes/wdag-c-push-chair.json",
            "--json",
            "--search",
            "breadth-first",
            "--max-world-states",
            "2",
        ],
        3,
    ));
    assert_eq!(r["graph"]["world_states"], 2);
    assert_eq!(r["graph"]["bound_hit"], true);
    assert!(r["reason"].as_str().unwrap().contains("built breadth-first"), "{}", r["reason"]);
    // a weight out of range is bad input
    let run = actgraph(["plan", "fixtures/scenes/wdag-c-push-chair.json", "--weight", "0.5"]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("--weight: must be a number in [1, 100]"), "{}", run.stderr);
}

#[test]
fn action_models_with_an_unknown_variable_a_division_by_zero_or_values_outside_0_1() {
    let dir = TempDir::new("action-model");
    let record = |model: &str| {
        format!(
            r#", "knowledge": {{"format": "wdag", "actions": [{{"label": "handover",
            "roles": [{{"name": "item", "label": "bottle", "at": "robot"}}, {{"name": "person", "label": "person", "at": "environment"}}],
            "target": "person", "appropriate_distance": 0.5, "cost": 0.3, "action_model": {model}}}]}}"#
        )
    };
    let cases = [
        (r#""0.4 * k""#, "knowledge.actions[0].action_model", "unknown variable 'k'"),
        (r#"{"expression": "0.1 / d"}"#, "knowledge.actions[0].action_model.expression", "division by zero"),
        (
            r#"{"expression": "0.5 * d", "range": {"d": [0.3, 3.0]}}"#,
            "knowledge.actions[0].action_model.expression",
            "[0, 1]",
        ),
        (
            r#"{"expression": "0.5", "range": {"d": [3.0, 0.3]}}"#,
            "knowledge.actions[0].action_model.range.d",
            "min < max",
        ),
        (
            r#"{"model": "sonar"}"#,
            "knowledge.actions[0].action_model.model",
            "unknown reliability model 'sonar'",
        ),
        (
            r#"{"model": "image", "params": {"peek": 0.4}}"#,
            "knowledge.actions[0].action_model.params.peek",
            "unknown",
        ),
    ];
    for (i, (model, field, words)) in cases.into_iter().enumerate() {
        let scene = dir.write(&format!("model-{i}.json"), scene_with(&record(model)));
        bad(s(&scene), field, &[words]);
    }
}

/// A scene with a door that declares `open` and `closed`, the given extra
/// door members and task, for the named-state cases.
fn door_scene(door: &str, task: &str) -> String {
    format!(
        r#"{{"name": "t", "bounds": {{"min": [-2.0, 0.0], "max": [2.0, 6.0]}},
 "robot": {{"pose": [0.0, 0.5, 0.0], "footprint": {{"circle": 0.2}}, "subsystems": ["mobile_base"]}},
 "objects": [{{"id": "door1", "label": "door", "pose": [0.0, 3.0, 0.0], "shape": {{"box": [1.0, 0.1]}},
   "states": {{"open": {{"obstacle": false}}, "closed": {{}}}}{door}}}],
 "task": {task}}}"#
    )
}

#[test]
fn a_state_the_object_does_not_declare_names_the_field() {
    let dir = TempDir::new("bad-state");
    let scene =
        dir.write("s.json", door_scene(r#", "state": "ajar""#, r#"{"goal": {"position": [0.0, 5.0]}}"#));
    bad(s(&scene), "objects[0].state", &["unknown state 'ajar' of 'door1'", "closed, open"]);
}

#[test]
fn a_goal_state_the_object_does_not_declare_names_the_field() {
    let dir = TempDir::new("bad-goal-state");
    let scene = dir
        .write("s.json", door_scene(r#", "state": "closed""#, r#"{"goal": {"states": {"door1": "ajar"}}}"#));
    bad(s(&scene), "task.goal.states.door1", &["unknown state 'ajar' of 'door1'"]);
}

#[test]
fn a_goal_state_of_an_unknown_object_names_the_field() {
    let dir = TempDir::new("bad-goal-object");
    let scene = dir
        .write("s.json", door_scene(r#", "state": "closed""#, r#"{"goal": {"states": {"door9": "open"}}}"#));
    bad(s(&scene), "task.goal.states.door9", &["unknown object id 'door9'"]);
}

#[test]
fn a_state_of_an_object_without_states_names_the_field() {
    let dir = TempDir::new("bad-stateless");
    let text = scene_with(
        r#", "objects": [{"id": "door1", "label": "door", "pose": [0.0, 3.0, 0.0], "shape": {"box": [1.0, 0.1]}, "state": "open"}]"#,
    );
    let scene = dir.write("s.json", text);
    bad(s(&scene), "objects[0].state", &["declares no states"]);
}
