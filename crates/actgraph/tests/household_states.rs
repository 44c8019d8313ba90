//! Doors and containers that open and close (`fixtures/knowledge/household-states.json`):
//! a two-room flat with a door between the rooms and a fridge in the far
//! room. The plans follow from the rules (an item in a closed container is
//! out of reach, open and close need a free hand); where there is no plan,
//! the reason names the goal part and its cause.

use actgraph::{Method, Planned, Planner, Scene};
use actgraph_scene::{LoadOptions, parse_scene_str};
use std::path::Path;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// How the flat is set up.
struct Flat {
    door: &'static str,
    fridge: &'static str,
    /// Goal states besides `milk1 on table`.
    goal_states: &'static str,
    /// Walls round the table with a gap too narrow for the robot.
    table_walled_in: bool,
    /// The knowledge without these action labels.
    without: &'static [&'static str],
}

impl Default for Flat {
    fn default() -> Self {
        Flat { door: "closed", fridge: "closed", goal_states: "", table_walled_in: false, without: &[] }
    }
}

fn knowledge(without: &[&str]) -> String {
    let path = root().join("fixtures/knowledge/household-states.json");
    let mut k: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("knowledge")).unwrap();
    k["actions"]
        .as_array_mut()
        .unwrap()
        .retain(|a| !without.contains(&a["label"].as_str().unwrap_or_default()));
    k.to_string()
}

fn scene(f: &Flat) -> Scene {
    // a wall at x = 4 with a 1 m doorway at y = 2..3
    let mut obstacles = vec![
        "[[4.0, 0.0], [4.1, 0.0], [4.1, 2.0], [4.0, 2.0]]".to_string(),
        "[[4.0, 3.0], [4.1, 3.0], [4.1, 5.0], [4.0, 5.0]]".to_string(),
    ];
    if f.table_walled_in {
        // 0.2 m from the table's outline all round, 0.2 m thick, a 0.2 m gap at the top
        obstacles.push("[[0.3, 1.6], [1.7, 1.6], [1.7, 1.8], [0.3, 1.8]]".into());
        obstacles.push("[[0.3, 3.2], [0.9, 3.2], [0.9, 3.4], [0.3, 3.4]]".into());
        obstacles.push("[[1.1, 3.2], [1.7, 3.2], [1.7, 3.4], [1.1, 3.4]]".into());
        obstacles.push("[[0.3, 1.8], [0.5, 1.8], [0.5, 3.2], [0.3, 3.2]]".into());
        obstacles.push("[[1.5, 1.8], [1.7, 1.8], [1.7, 3.2], [1.5, 3.2]]".into());
    }
    let obstacles: Vec<String> = obstacles.iter().map(|p| format!(r#"{{"polygon": {p}}}"#)).collect();
    let text = format!(
        r#"{{"name": "flat", "bounds": {{"min": [0.0, 0.0], "max": [8.0, 5.0]}},
            "obstacles": [{obstacles}],
            "objects": [
              {{"id": "table", "label": "surface", "pose": [1.0, 2.5, 0.0], "shape": {{"box": [0.6, 1.0]}}}},
              {{"id": "door1", "label": "door", "pose": [4.05, 2.5, 0.0], "shape": {{"box": [0.1, 1.0]}},
                "states": {{"open": {{"obstacle": false}}, "closed": {{}}, "locked": {{}}}}, "state": "{door}"}},
              {{"id": "fridge", "label": "container", "pose": [7.3, 2.5, 0.0], "shape": {{"box": [0.6, 0.8]}},
                "states": {{"open": {{"hides_contents": false}}, "closed": {{}}, "locked": {{}}}}, "state": "{fridge}"}},
              {{"id": "milk1", "label": "item", "pose": [7.3, 2.5, 0.0], "shape": {{"circle": 0.04}}}}
            ],
            "relations": [["milk1", "in", "fridge"]],
            "robot": {{"name": "hsr", "pose": [2.5, 2.5, 0.0], "footprint": {{"circle": 0.22}},
                      "subsystems": ["mobile_base", "manipulator"], "holding": null}},
            "knowledge": {knowledge},
            "task": {{"goal": {{"relations": [["milk1", "on", "table"]], "states": {{{states}}}}}}}}}"#,
        obstacles = obstacles.join(","),
        door = f.door,
        fridge = f.fridge,
        knowledge = knowledge(f.without),
        states = f.goal_states,
    );
    let planner = Planner::builtin().expect("plugins");
    let opts = LoadOptions { subsystems: &planner.plugins().subsystems, check_positions: true };
    parse_scene_str(&text, false, &root().join("flat.json"), &opts).expect("a valid flat")
}

fn plan(f: &Flat) -> Planned {
    let planner = Planner::builtin().expect("plugins");
    planner.session(scene(f)).expect("a valid scene").plan(Method::Full).expect("plans")
}

fn actions(p: &Planned) -> Vec<String> {
    let best = p.best.expect("a plan");
    p.strategies[best - 1]
        .steps
        .iter()
        .filter(|s| s.kind == actgraph::planner::StepKind::Action)
        .map(|s| s.action.clone())
        .collect()
}

fn reason(p: &Planned) -> String {
    assert!(p.best.is_none(), "expected no plan, got {:?}", actions(p));
    let search = p.built.states.as_ref().and_then(|s| s.search.clone()).expect("a search report");
    assert!(search.stopped_by.is_none(), "no budget stop: {search:?}");
    let why = search.why_no_plan.expect("a reason");
    assert_eq!(p.built.states.as_ref().and_then(|s| s.why_no_goal.as_deref()), Some(why.as_str()));
    why
}

#[test]
fn the_door_and_the_fridge_are_opened_before_the_milk_is_taken_out() {
    let p = plan(&Flat::default());
    assert_eq!(actions(&p), ["open_door", "open_container", "take_out", "place"]);
}

#[test]
fn a_goal_state_closes_the_fridge_with_a_free_hand() {
    // close_container needs the hand free: the milk goes onto the table
    // first, and the robot comes back to close the fridge
    let p = plan(&Flat { goal_states: r#""fridge": "closed""#, ..Flat::default() });
    assert_eq!(actions(&p), ["open_door", "open_container", "take_out", "place", "close_container"]);
}

#[test]
fn an_open_door_and_an_open_fridge_need_no_action() {
    let p = plan(&Flat { door: "open", fridge: "open", ..Flat::default() });
    assert_eq!(actions(&p), ["take_out", "place"]);
}

#[test]
fn a_locked_fridge_says_nothing_unlocks_it() {
    let why = reason(&plan(&Flat { fridge: "locked", ..Flat::default() }));
    assert_eq!(why, "milk1 on table: milk1 is in fridge, which is locked and nothing unlocks it");
}

#[test]
fn a_fridge_nothing_opens_says_so() {
    let why = reason(&plan(&Flat { without: &["open_container"], ..Flat::default() }));
    assert_eq!(why, "milk1 on table: milk1 is in the closed fridge, and no action opens it");
}

#[test]
fn a_locked_door_names_the_door() {
    let why = reason(&plan(&Flat { door: "locked", ..Flat::default() }));
    assert!(why.starts_with("milk1 on table: "), "{why}");
    assert!(why.contains("door1, which is locked and nothing unlocks it"), "{why}");
}

#[test]
fn a_walled_in_table_has_no_free_execution_position() {
    let why = reason(&plan(&Flat { door: "open", fridge: "open", table_walled_in: true, ..Flat::default() }));
    assert_eq!(why, "milk1 on table: milk1 (place): no free execution position within 0.5 m of table");
}

#[test]
fn a_goal_state_no_action_reaches_says_why() {
    let why = reason(&plan(&Flat { door: "locked", goal_states: r#""door1": "open""#, ..Flat::default() }));
    // the first goal part the robot never reaches is the milk (behind the door)
    assert!(why.contains("locked and nothing unlocks it"), "{why}");
}

#[test]
fn the_breadth_first_search_gives_the_same_reason() {
    let mut planner = Planner::builtin().expect("plugins");
    planner.states.search = actgraph::builder::StateSearch::BreadthFirst;
    let f = Flat { fridge: "locked", ..Flat::default() };
    let p = planner.session(scene(&f)).expect("a valid scene").plan(Method::Full).expect("plans");
    assert!(p.best.is_none());
    let info = p.built.states.as_ref().expect("states");
    assert!(!info.bound_hit);
    assert_eq!(
        info.why_no_goal.as_deref(),
        Some("milk1 on table: milk1 is in fridge, which is locked and nothing unlocks it")
    );
}
