//! Outcomes of valid scenes: exit 0 / 3, the contract's report fields, the
//! figures, the graph report, YAML = JSON, the linked plugins.

use crate::common::{TempDir, actgraph, json, json_without_timing, root, s, stdout_of};
use serde_json::Value;

/// `v[key]`, which must be there.
fn get<'a>(v: &'a Value, key: &str) -> &'a Value {
    v.get(key).unwrap_or_else(|| panic!("no field `{key}` in {v}"))
}

/// `v[key]` as a number.
fn num(v: &Value, key: &str) -> f64 {
    get(v, key).as_f64().unwrap_or_else(|| panic!("`{key}` is not a number in {v}"))
}

/// `v[key]` as a non-negative integer.
fn count(v: &Value, key: &str) -> u64 {
    get(v, key).as_u64().unwrap_or_else(|| panic!("`{key}` is not a count in {v}"))
}

/// `v[key]` as an array.
fn arr<'a>(v: &'a Value, key: &str) -> &'a [Value] {
    get(v, key).as_array().unwrap_or_else(|| panic!("`{key}` is not an array in {v}"))
}

/// A `[x, y]` value.
fn point(v: &Value) -> [f64; 2] {
    match v.as_array().map(Vec::as_slice) {
        Some([x, y]) => [x.as_f64().expect("x"), y.as_f64().expect("y")],
        _ => panic!("not an [x, y] point: {v}"),
    }
}

/// Whether two points agree within 1e-9.
fn same_point(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
}

#[test]
fn enclosed_goal_exits_3_with_a_report() {
    let run = actgraph(["plan", "fixtures/scenes/enclosed-goal.json", "--json"]);
    assert_eq!(run.code, Some(3), "{run:#?}");
    let r = json(&run.stdout);
    assert_eq!(get(&r, "scene"), "enclosed-goal");
    assert!(get(&r, "best").is_null(), "best must be null: {r}");
    let strategies = arr(&r, "strategies");
    assert!(!strategies.is_empty(), "the report still lists the strategies");
    for st in strategies {
        assert_eq!(get(st, "feasible"), &Value::Bool(false), "{st}");
        assert!(get(st, "cost").is_null(), "an infeasible strategy has cost null: {st}");
        assert!(arr(st, "steps").is_empty(), "{st}");
    }
    assert_eq!(get(&strategies[0], "id"), 1);
    let line = run.stderr.strip_suffix('\n').expect("a message");
    assert!(!line.contains('\n') && line.contains("fixtures/scenes/enclosed-goal.json"), "{line}");
    assert!(line.contains("no strategy reaches the goal"), "{line}");
}

#[test]
fn enclosed_goal_text_report_also_exits_3() {
    let run = actgraph(["plan", "fixtures/scenes/enclosed-goal.json"]);
    assert_eq!(run.code, Some(3), "{run:#?}");
    assert!(run.stdout.contains("best: none"), "{run:#?}");
}

/// Checks a feasible strategy: the steps chain from `start` to `goal` and
/// the cost is their sum.
fn check_feasible(st: &Value, start: [f64; 2], goal: [f64; 2]) {
    let steps = arr(st, "steps");
    assert!(!steps.is_empty(), "a feasible strategy has steps: {st}");
    let mut at = start;
    let mut sum = 0.0;
    for (i, step) in steps.iter().enumerate() {
        let action = get(step, "action").as_str().expect("action is a string");
        assert!(!action.is_empty());
        let c = num(step, "cost");
        assert!(c.is_finite() && c >= 0.0, "step {i}: cost {c}");
        sum += c;
        count(step, "layer");
        if let Some(from) = step.get("from") {
            let from = point(from);
            assert!(same_point(from, at), "step {i} starts at {from:?}, the previous step ended at {at:?}");
            at = point(get(step, "to"));
        } else {
            // an action in place
            let here = point(get(step, "at"));
            assert!(same_point(here, at), "step {i} ({action}) at {here:?}, the robot is at {at:?}");
        }
        if action == "movement" {
            assert!(step.get("from").is_some() && step.get("to").is_some(), "step {i}: {step}");
        }
    }
    assert!(same_point(at, goal), "the last step ends at {at:?}, not at the goal {goal:?}");
    let cost = num(st, "cost");
    assert!((cost - sum).abs() <= 1e-6, "cost {cost} is not the sum of the step costs {sum}");
}

#[test]
fn default_plan_report_has_the_contract_fields() {
    let r = json(&stdout_of(&["plan", "fixtures/scenes/default.json", "--json"], 0));
    assert_eq!(get(&r, "scene"), "default-room");
    assert_eq!(get(&r, "method"), "full");
    let g = get(&r, "graph");
    assert!(count(g, "layers") >= 1, "{g}");
    assert!(count(g, "world_states") >= 1, "{g}");
    assert!(count(g, "nodes") > 2, "{g}");
    assert!(count(g, "edges") > 1, "{g}");
    let t = get(&r, "timing_ms");
    assert!(num(t, "build") >= 0.0 && num(t, "plan") >= 0.0, "{t}");

    let strategies = arr(&r, "strategies");
    assert!(!strategies.is_empty());
    let (start, goal) = ([0.0, 0.5], [-0.2, 5.5]);
    let mut cheapest: Option<(f64, u64)> = None;
    for (i, st) in strategies.iter().enumerate() {
        let id = count(st, "id");
        assert_eq!(id, i as u64 + 1, "ids are 1, 2, ... in order");
        arr(st, "state_changes");
        arr(st, "steps");
        let feasible = get(st, "feasible").as_bool().expect("feasible is a bool");
        if feasible {
            check_feasible(st, start, goal);
            let c = num(st, "cost");
            if cheapest.is_none_or(|(best, _)| c < best) {
                cheapest = Some((c, id));
            }
        } else {
            assert!(get(st, "cost").is_null(), "{st}");
        }
    }
    assert_eq!(
        get(&strategies[0], "state_changes").as_array().map(Vec::len),
        Some(0),
        "strategy 1 changes nothing"
    );
    let (_, best) = cheapest.expect("default.json is feasible");
    assert_eq!(count(&r, "best"), best, "best is the cheapest feasible strategy");
}

#[test]
fn every_method_plans_default() {
    for m in ["full", "geometric", "association", "namo", "prior-only"] {
        let r = json(&stdout_of(&["plan", "fixtures/scenes/default.json", "--json", "--method", m], 0));
        assert_eq!(get(&r, "method"), m);
        let best = count(&r, "best");
        let st = arr(&r, "strategies").iter().find(|s| count(s, "id") == best).expect("best is listed");
        check_feasible(st, [0.0, 0.5], [-0.2, 5.5]);
    }
}

#[test]
fn plan_text_report_names_the_best_strategy() {
    let out = stdout_of(&["plan", "fixtures/scenes/default.json"], 0);
    assert!(out.starts_with("scene default-room, method full:"), "{out}");
    assert!(out.contains("best: strategy 1"), "{out}");
}

/// Checks that `file` is a complete SVG document.
fn check_svg(file: &std::path::Path) {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    assert!(text.starts_with("<svg"), "{}: starts with {:?}", file.display(), &text[..text.len().min(40)]);
    assert!(text.trim_end().ends_with("</svg>"), "{}: not a complete SVG", file.display());
}

#[test]
fn svg_figures_are_written() {
    let dir = TempDir::new("svg");
    let plan = dir.join("plan.svg");
    let graph = dir.join("graph.svg");
    let out = stdout_of(&["plan", "fixtures/scenes/default.json", "--json", "--svg", s(&plan)], 0);
    json(&out); // the report is still printed
    check_svg(&plan);
    stdout_of(&["graph", "fixtures/scenes/narrow-door.yaml", "--svg", s(&graph)], 0);
    check_svg(&graph);
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["graph.svg", "plan.svg"], "no temporary files left behind");
}

#[test]
fn graph_json_lists_every_node_and_edge() {
    for scene in ["fixtures/scenes/default.json", "fixtures/scenes/small-house.json"] {
        let g = json(&stdout_of(&["graph", scene, "--json"], 0));
        let counts = get(&g, "graph");
        let nodes = arr(&g, "nodes");
        let edges = arr(&g, "edges");
        assert_eq!(nodes.len() as u64, count(counts, "nodes"), "{scene}");
        assert_eq!(edges.len() as u64, count(counts, "edges"), "{scene}");
        assert_eq!(arr(&g, "layers").len() as u64, count(counts, "layers"), "{scene}");
        for (i, n) in nodes.iter().enumerate() {
            assert_eq!(count(n, "id"), i as u64, "{scene}: node ids are their indices");
            point(get(n, "position"));
        }
        for e in edges {
            assert!(count(e, "from") < nodes.len() as u64 && count(e, "to") < nodes.len() as u64, "{e}");
            assert!(num(e, "cost") >= 0.0, "{e}");
        }
        assert!(count(&g, "start") < nodes.len() as u64);
        // the plan report counts the same graph
        let p = json(&stdout_of(&["plan", scene, "--json"], 0));
        assert_eq!(get(&p, "graph"), counts, "{scene}: plan and graph count the same graph");
    }
}

#[test]
fn yaml_and_json_versions_give_the_same_plan() {
    let dir = TempDir::new("yaml-json");
    // narrow-door is written in YAML, default in JSON: convert each.
    let yaml_text = std::fs::read_to_string(root().join("fixtures/scenes/narrow-door.yaml")).unwrap();
    let v: Value = serde_yaml_ng::from_str(&yaml_text).unwrap();
    let as_json = dir.write("narrow-door.json", serde_json::to_string_pretty(&v).unwrap());
    let json_text = std::fs::read_to_string(root().join("fixtures/scenes/default.json")).unwrap();
    let v: Value = serde_json::from_str(&json_text).unwrap();
    let as_yaml = dir.write("default.yaml", serde_yaml_ng::to_string(&v).unwrap());
    for (original, converted) in
        [("fixtures/scenes/narrow-door.yaml", s(&as_json)), ("fixtures/scenes/default.json", s(&as_yaml))]
    {
        let a = json_without_timing(&stdout_of(&["plan", original, "--json"], 0));
        let b = json_without_timing(&stdout_of(&["plan", converted, "--json"], 0));
        assert_eq!(a, b, "{original} and its conversion {converted} plan differently");
        assert!(count(&a, "best") >= 1);
    }
}

#[test]
fn plugins_lists_the_built_in_subsystems() {
    let out = stdout_of(&["plugins"], 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.first(), Some(&"subsystems:"), "{out}");
    for (name, capability) in [("manipulator", "grasp"), ("mobile_base", "locomotion"), ("speaker", "speech")]
    {
        let line = lines
            .iter()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("{name} is not linked into the binary:\n{out}"));
        assert!(line.contains(capability), "{name} lacks {capability}: {line}");
    }
}

/// Issue 10, item 6: an approach that does not reach exits 3, prints its
/// report with a `reason` and says why on stderr; one that reaches exits 0
/// without a `reason`.
#[test]
fn issue_10_approach_not_reached_exits_3_with_a_reason() {
    let dir = TempDir::new("approach-not-reached");
    let scene = dir.write(
        "short.json",
        r#"{"name": "short", "bounds": {"min": [0, 0], "max": [5, 5]},
            "objects": [{"id": "p1", "label": "person", "pose": [4, 4, -2.356], "shape": {"circle": 0.3}}],
            "robot": {"name": "r", "pose": [0.6, 0.6, 0], "footprint": {"circle": 0.2}, "subsystems": ["mobile_base"]},
            "hri": {"knowledge": {"approach": {"max_duration": 2}}}}"#,
    );
    let svg = dir.join("run.svg");
    let run = actgraph(["approach", s(&scene), "--json", "--svg", s(&svg)]);
    assert_eq!(run.code, Some(3), "{run:#?}");
    let report = json(&run.stdout);
    assert_eq!(get(&report, "reached"), &Value::Bool(false));
    let reason = get(&report, "reason").as_str().expect("a reason");
    assert!(reason.starts_with("time limit 2 s: the robot is "), "{reason}");
    assert!(reason.contains("from the destination"), "{reason}");
    assert!(
        run.stderr.starts_with(&format!("actgraph: {}: not reached: time limit 2 s", s(&scene))),
        "{run:#?}"
    );
    assert_eq!(run.stderr.lines().count(), 1, "{run:#?}");
    // the report and the figure are outcomes, written as for a reached run
    assert!(svg.exists());
    let text = actgraph(["approach", s(&scene)]);
    assert_eq!(text.code, Some(3));
    assert!(text.stdout.contains("not reached: time limit 2 s"), "{text:#?}");
    let ok = json(&stdout_of(&["approach", "fixtures/scenes/hri-table-pair.json", "--json"], 0));
    assert_eq!(get(&ok, "reached"), &Value::Bool(true));
    assert!(ok.get("reason").is_none(), "{ok}");
    assert!(arr(&ok, "people").iter().all(|p| get(p, "in_view") == &Value::Bool(true)), "{ok}");
}
