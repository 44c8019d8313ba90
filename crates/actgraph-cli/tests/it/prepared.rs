//! Prepared maps on the command line (issue 14): `plan --queries` prints
//! one report a line, each the fresh `plan --json` of the scene with that
//! start and goal; `graph --save` and `plan --graph` give the fresh plan;
//! stale, foreign and bad inputs exit 2 naming the file and the reason.

use crate::common::{TempDir, actgraph, json, json_without_timing, root, s, stdout_of};
use serde_json::Value;

const HOUSE: &str = "fixtures/scenes/small-house.json";

/// The small house with another start and goal, written to `dir`.
fn house_with(dir: &TempDir, name: &str, start: [f64; 3], goal: [f64; 2]) -> std::path::PathBuf {
    let mut v = json(&std::fs::read_to_string(root().join(HOUSE)).expect("fixture"));
    let map = root().join("fixtures/maps/aws_small_house/map.yaml");
    v["occupancy"] = Value::String(s(&std::fs::canonicalize(map).expect("map")).to_string());
    v["robot"]["pose"] = serde_json::json!(start);
    v["task"]["goal"]["position"] = serde_json::json!(goal);
    dir.write(name, v.to_string())
}

fn without_timing(mut v: Value) -> Value {
    v.as_object_mut().expect("a report").remove("timing_ms").expect("timing_ms");
    v
}

#[test]
fn every_query_line_is_the_fresh_plan_of_that_start_and_goal() {
    let dir = TempDir::new("queries");
    let queries: [([f64; 3], [f64; 2]); 3] =
        [([0.0, 0.0, 0.0], [6.0, 2.5]), ([6.0, 2.5, 1.0], [0.0, 0.0]), ([-3.0, 1.0, 0.0], [6.0, 2.5])];
    let mut lines = String::new();
    for (st, g) in &queries {
        lines.push_str(&format!("{{\"start\": {st:?}, \"goal\": {g:?}}}\n\n"));
    }
    let file = dir.write("q.jsonl", lines);
    let out = stdout_of(&["plan", HOUSE, "--queries", s(&file)], 0);
    let reports: Vec<&str> = out.lines().collect();
    assert_eq!(reports.len(), 3, "one line a query (blank lines skipped):\n{out}");
    for (i, ((st, g), line)) in queries.iter().zip(reports).enumerate() {
        let scene = house_with(&dir, &format!("s{i}.json"), *st, *g);
        let fresh = json_without_timing(&stdout_of(&["plan", s(&scene), "--json"], 0));
        assert_eq!(without_timing(json(line)), fresh, "query {i}");
    }
}

#[test]
fn a_saved_graph_gives_the_fresh_plan_and_a_stale_or_foreign_one_is_refused() {
    let dir = TempDir::new("saved");
    let saved = dir.join("house.graph");
    let described = stdout_of(&["graph", HOUSE, "--json", "--save", s(&saved)], 0);
    assert_eq!(
        json_without_timing(&described),
        json_without_timing(&stdout_of(&["graph", HOUSE, "--json"], 0)),
        "--save describes the same graph"
    );
    let fresh = json_without_timing(&stdout_of(&["plan", HOUSE, "--json"], 0));
    let loaded = json_without_timing(&stdout_of(&["plan", HOUSE, "--json", "--graph", s(&saved)], 0));
    assert_eq!(loaded, fresh);
    // batch on the saved graph too
    let q = dir.write("q.jsonl", "{\"start\": [0, 0], \"goal\": [6.0, 2.5]}\n");
    let line = stdout_of(&["plan", HOUSE, "--queries", s(&q), "--graph", s(&saved)], 0);
    assert_eq!(without_timing(json(line.trim())), fresh);

    // another map: stale
    let run = actgraph(["plan", "fixtures/scenes/turtlebot3-world.json", "--graph", s(&saved)]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains(s(&saved)) && run.stderr.contains("stale"), "{}", run.stderr);
    assert!(run.stdout.is_empty());
    // other settings (another footprint) are stale too
    let mut v = json(&std::fs::read_to_string(root().join(HOUSE)).expect("fixture"));
    v["occupancy"] = Value::String(
        s(&std::fs::canonicalize(root().join("fixtures/maps/aws_small_house/map.yaml")).expect("map"))
            .to_string(),
    );
    v["robot"]["footprint"] = serde_json::json!({"circle": 0.2});
    let thin = dir.write("thin.json", v.to_string());
    let run = actgraph(["plan", s(&thin), "--graph", s(&saved)]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("stale"), "{}", run.stderr);
    // not ours
    let foreign = dir.write("foreign.graph", "{\"format\": \"something else\"}");
    let run = actgraph(["plan", HOUSE, "--graph", s(&foreign)]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(
        run.stderr.contains(s(&foreign)) && run.stderr.contains("not a saved actgraph graph"),
        "{}",
        run.stderr
    );
    // missing
    let run = actgraph(["plan", HOUSE, "--graph", s(&dir.join("none.graph"))]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("cannot read the saved graph"), "{}", run.stderr);
}

#[test]
fn a_person_change_is_planned_around_and_bad_query_lines_exit_2_naming_the_line() {
    let dir = TempDir::new("changes");
    let q = dir.write(
        "q.jsonl",
        "{\"start\": [0, 0, 0], \"goal\": [6.0, 2.5], \"changes\": [{\"add\": {\"id\": \"visitor\", \"label\": \"person\", \"pose\": [3.0, 1.5], \"shape\": {\"circle\": 0.3}}}]}\n",
    );
    let out = stdout_of(&["plan", HOUSE, "--queries", s(&q)], 0);
    assert_eq!(json(out.trim())["best"], 1, "{out}");
    for (text, field) in [
        ("{\"start\": [0, \"a\"], \"goal\": [6.0, 2.5]}", "start"),
        ("{\"start\": [0, 0], \"goal\": [6.0, 2.5], \"speed\": 1}", "speed"),
        ("{\"start\": [0, 0]}", "goal"),
        (
            "{\"start\": [0, 0], \"goal\": [6.0, 2.5], \"changes\": [{\"remove\": \"nobody\"}]}",
            "changes[0].id",
        ),
        ("{\"start\": [0, 0], \"goal\": [6.0, 2.5], \"changes\": [{\"teleport\": {}}]}", "teleport"),
        (
            "{\"start\": [0, 0], \"goal\": [6.0, 2.5], \"changes\": [{\"add\": {\"id\": \"p\", \"pose\": [6.0, 2.5], \"shape\": {\"circle\": 0.3}}}]}",
            "goal",
        ),
        (
            "{\"start\": [0, 0], \"goal\": [6.0, 2.5], \"changes\": [{\"add\": {\"id\": \"p\", \"pose\": [1, 1], \"shape\": {\"circle\": -1}}}]}",
            "changes[0].add.shape",
        ),
        ("{\"start\": [-100, 0], \"goal\": [6.0, 2.5]}", "start"),
        ("not json", "line 2"),
    ] {
        let q = dir.write("bad.jsonl", format!("{{\"start\": [0, 0], \"goal\": [6.0, 2.5]}}\n{text}\n"));
        let run = actgraph(["plan", HOUSE, "--queries", s(&q)]);
        assert_eq!(run.code, Some(2), "{text}: {run:#?}");
        assert!(run.stdout.is_empty(), "{text}: no partial output");
        let err = run.stderr.trim();
        assert_eq!(err.lines().count(), 1, "{text}: one line: {err}");
        assert!(err.contains(s(&q)) && err.contains("line 2") && err.contains(field), "{text}: {err}");
    }
    // a knowledge scene prepares only its movement graph
    let run = actgraph(["plan", "fixtures/scenes/astron-exp3-3.3.json", "--queries", s(&q)]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("movement-only"), "{}", run.stderr);
}

#[test]
fn a_changed_query_leaves_the_next_ones_as_fresh_and_costs_no_less() {
    let dir = TempDir::new("changed-between");
    let plain = "{\"start\": [0, 0, 0], \"goal\": [6.0, 2.5]}";
    let person = "{\"start\": [0, 0, 0], \"goal\": [6.0, 2.5], \"changes\": [{\"add\": {\"id\": \"visitor\", \"label\": \"person\", \"pose\": [3.0, 1.5], \"shape\": {\"circle\": 0.3}}}]}";
    let q = dir.write("q.jsonl", format!("{plain}\n{person}\n{plain}\n"));
    let out = stdout_of(&["plan", HOUSE, "--queries", s(&q)], 0);
    let lines: Vec<Value> = out.lines().map(|l| without_timing(json(l))).collect();
    assert_eq!(lines.len(), 3, "{out}");
    assert_eq!(lines[0], lines[2], "the change of line 2 does not stay in the prepared map");
    let cost = |v: &Value| v["strategies"][0]["cost"].as_f64().expect("a feasible plan");
    assert!(cost(&lines[1]) >= cost(&lines[0]) - 1e-9, "a person in the way cannot shorten the path");
    assert_ne!(lines[1]["graph"], lines[0]["graph"], "the changed query has its own (patched) graph");
}
