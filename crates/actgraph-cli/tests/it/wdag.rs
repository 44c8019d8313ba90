//! `plan` / `graph` with WDAG knowledge (Chapter 3): relation-only goals,
//! the report's world states and state changes, targets on every action
//! step, prohibitions, the methods WDAG knowledge refuses, determinism.

use crate::common::{TempDir, actgraph, json_without_timing, root, s, stdout_of};

#[test]
fn relation_goal_bottle_from_table_a_to_table_b() {
    let r = json_without_timing(&stdout_of(
        &["plan", "fixtures/scenes/wdag-a-bottle-to-table.json", "--json"],
        0,
    ));
    assert_eq!(r["graph"]["world_states"], 3);
    assert_eq!(r["graph"]["layers"], 3);
    assert_eq!(r["graph"]["bound_hit"], false);
    assert_eq!(r["graph"]["goal_layers"], serde_json::json!([2]));
    let strategies = r["strategies"].as_array().unwrap();
    assert_eq!(strategies.len(), 2);
    assert_eq!(strategies[0]["feasible"], false);
    assert_eq!(r["best"], 2);
    let best = &strategies[1];
    assert_eq!(best["state_changes"], serde_json::json!(["-bottle1 on tableA", "+bottle1 on tableB"]));
    let steps = best["steps"].as_array().unwrap();
    let actions: Vec<(String, String)> = steps
        .iter()
        .filter(|st| st["action"] != "movement")
        .map(|st| (st["action"].as_str().unwrap().into(), st["target"].as_str().unwrap().into()))
        .collect();
    assert_eq!(actions, [("pick_up".into(), "bottle1".into()), ("place".into(), "tableB".into())]);
    // movement steps chain, costs add up, the last step is the place in layer 1
    let sum: f64 = steps.iter().map(|st| st["cost"].as_f64().unwrap()).sum();
    assert!((sum - best["cost"].as_f64().unwrap()).abs() < 1e-4);
    assert_eq!(steps.last().unwrap()["action"], "place");
    assert_eq!(steps.last().unwrap()["layer"], 1);
}

#[test]
fn text_report_names_targets_and_changes() {
    let out = stdout_of(&["plan", "fixtures/scenes/wdag-c-push-chair.json"], 0);
    assert!(out.contains("push to chair1"), "{out}");
    assert!(out.contains("pick_up to bottle1"), "{out}");
    assert!(out.contains("chair1 removed"), "{out}");
    assert!(out.contains("best: strategy 2"), "{out}");
    // breadth first, every state is a layer and a strategy
    let out = stdout_of(&["plan", "fixtures/scenes/wdag-c-push-chair.json", "--search", "breadth-first"], 0);
    assert!(out.contains("best: strategy 3"), "{out}");
}

#[test]
fn dont_disturb_goes_round_and_graph_json_lists_world_states() {
    let r =
        json_without_timing(&stdout_of(&["plan", "fixtures/scenes/wdag-e-dont-disturb.json", "--json"], 0));
    assert_eq!(r["graph"]["prohibited"], serde_json::json!(["speech person2"]));
    assert_eq!(r["best"], 1);
    let g =
        json_without_timing(&stdout_of(&["graph", "fixtures/scenes/wdag-e-dont-disturb.json", "--json"], 0));
    assert_eq!(g["wdag"]["world_states"], 1);
    assert_eq!(g["wdag"]["states"][0]["keep_out"].as_array().unwrap().len(), 1);
    assert!(g["edges"].as_array().unwrap().iter().all(|e| e["target"] != "person2"));
}

#[test]
fn chapter_2_methods_are_refused_for_wdag_knowledge() {
    let run = actgraph(["plan", "fixtures/scenes/wdag-d-speech.json", "--method", "namo"]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("knowledge") && run.stderr.contains("namo"), "{}", run.stderr);
    // prior-only: the initial world state only, where the person blocks the way
    let run = actgraph(["plan", "fixtures/scenes/wdag-d-speech.json", "--method", "prior-only", "--json"]);
    assert_eq!(run.code, Some(3), "{run:#?}");
    let r: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(r["graph"]["world_states"], 1);
    assert_eq!(r["graph"]["bound_hit"], true);
}

#[test]
fn a_wdag_record_without_plugin_is_bad_input() {
    let dir = TempDir::new("wdag-no-plugin");
    let k = dir.write(
        "k.json",
        r#"{"format": "wdag", "actions": [
             {"label": "juggle", "roles": [{"name": "b", "label": "bottle"}], "target": "b",
              "appropriate_distance": 0.5, "cost": 0.3}]}"#,
    );
    let scene = std::fs::read_to_string(root().join("fixtures/scenes/wdag-a-bottle-to-table.json"))
        .unwrap()
        .replace("../knowledge/wdag.json", s(&k));
    let path = dir.write("scene.json", scene);
    let run = actgraph(["plan", s(&path)]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("actions[0].label") && run.stderr.contains("juggle"), "{}", run.stderr);
}

#[test]
fn wdag_reports_are_deterministic() {
    let a =
        json_without_timing(&stdout_of(&["graph", "fixtures/scenes/wdag-c-push-chair.json", "--json"], 0));
    let b =
        json_without_timing(&stdout_of(&["graph", "fixtures/scenes/wdag-c-push-chair.json", "--json"], 0));
    assert_eq!(a, b);
}

#[test]
fn a_time_budget_stops_the_search_and_says_so() {
    // ten items at weight 1 take far longer than 1 ms
    let scene = "fixtures/scenes/household-clear-table.json";
    let r = json_without_timing(&stdout_of(&["plan", scene, "--json", "--time-budget-ms", "1"], 3));
    assert_eq!(r["graph"]["search"]["stopped_by"], "time_budget");
    let reason = r["reason"].as_str().unwrap();
    assert!(reason.contains("time budget of 1 ms") && reason.contains("--time-budget-ms MS"), "{reason}");
    assert!(r["graph"]["search"]["lower_bound"].as_f64().unwrap() > 0.0);
    // weighted, the same task is planned: 2n actions
    let r = json_without_timing(&stdout_of(&["plan", scene, "--json", "--weight", "1.5"], 0));
    let b = r["best"].as_u64().unwrap() as usize - 1;
    let actions =
        r["strategies"][b]["steps"].as_array().unwrap().iter().filter(|s| s["action"] != "movement").count();
    assert_eq!(actions, 20);
    assert_eq!(r["graph"]["search"]["weight"], 1.5);
}
