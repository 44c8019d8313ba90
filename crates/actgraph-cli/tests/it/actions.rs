//! `plan` with action knowledge: strategies through posterior layers, the
//! methods of the dissertation's comparisons, exit 3 when no strategy
//! reaches the goal, and the per-layer figure.

use crate::common::{TempDir, actgraph, json_without_timing, s, stdout_of};

#[test]
fn speech_strategies_of_scenario_3_4() {
    let out = stdout_of(&["plan", "fixtures/scenes/astron-exp3-3.4.json", "--json"], 0);
    let r = json_without_timing(&out);
    assert_eq!(r["method"], "full");
    assert_eq!(r["graph"]["layers"], 4);
    let strategies = r["strategies"].as_array().unwrap();
    let feasible: Vec<bool> = strategies.iter().map(|s| s["feasible"].as_bool().unwrap()).collect();
    assert_eq!(feasible, [false, true, true, false]);
    assert_eq!(strategies[1]["state_changes"], serde_json::json!(["person1 removed"]));
    assert_eq!(strategies[3]["state_changes"], serde_json::json!(["chair1 removed"]));
    // the best strategy asks person1 to step aside, then moves on in layer 1
    assert_eq!(r["best"], 2);
    let steps = strategies[1]["steps"].as_array().unwrap();
    let speech: Vec<&serde_json::Value> = steps.iter().filter(|s| s["action"] != "movement").collect();
    assert_eq!(speech.len(), 1);
    assert_eq!(speech[0]["action"], "speech1");
    assert_eq!(speech[0]["target"], "person1");
    assert_eq!(speech[0]["layer"], 0);
    assert!(steps.last().unwrap()["layer"] == 1);
    // costs add up
    let sum: f64 = steps.iter().map(|s| s["cost"].as_f64().unwrap()).sum();
    assert!((sum - strategies[1]["cost"].as_f64().unwrap()).abs() < 1e-4);
}

#[test]
fn prior_only_cannot_pass_and_exits_3_with_a_report() {
    let run =
        actgraph(["plan", "fixtures/scenes/astron-env1-robot4.json", "--method", "prior-only", "--json"]);
    assert_eq!(run.code, Some(3), "{run:#?}");
    let r: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(r["best"], serde_json::Value::Null);
    assert_eq!(r["strategies"].as_array().unwrap().len(), 1);
    assert!(r["graph"]["action_positions"].as_u64().unwrap() > 0, "prior-only still has action positions");
}

#[test]
fn namo_removes_the_person_on_the_shortest_path() {
    let r = json_without_timing(&stdout_of(
        &["plan", "fixtures/scenes/astron-env1-robot4.json", "--method", "namo", "--json"],
        0,
    ));
    assert_eq!(r["graph"]["layers"], 2);
    assert_eq!(r["strategies"][1]["state_changes"], serde_json::json!(["person1 removed"]));
}

#[test]
fn association_keeps_colliding_positions_and_full_does_not() {
    let count = |method: &str| {
        let r = json_without_timing(&stdout_of(
            &["plan", "fixtures/scenes/astron-env1-robot3.json", "--method", method, "--json"],
            0,
        ));
        r["graph"]["colliding_positions"].as_u64().unwrap()
    };
    assert!(count("association") > 0);
    assert_eq!(count("full"), 0);
}

#[test]
fn text_output_prints_the_action_sequence() {
    let out = stdout_of(&["plan", "fixtures/scenes/astron-exp3-3.3.json"], 0);
    assert!(out.contains("strategy 5: cost"), "{out}");
    assert!(out.contains("(chair2 removed)  <- best"), "{out}");
    assert!(out.contains("-> manipulation to chair2 at ("), "{out}");
    assert!(out.contains("  Start (-1.50, 0.50)") && out.contains("  Goal (1.50, 0.50)"), "{out}");
}

#[test]
fn plan_svg_draws_one_panel_per_layer() {
    let dir = TempDir::new("astron-svg");
    let svg = dir.join("plan.svg");
    stdout_of(&["plan", "fixtures/scenes/astron-exp3-3.3.json", "--svg", s(&svg)], 0);
    let text = std::fs::read_to_string(&svg).unwrap();
    for k in 0..6 {
        assert!(text.contains(&format!("layer {k}")), "panel of layer {k} missing");
    }
    assert!(text.contains("chair2 removed") && text.contains("action: manipulation"));
}

#[test]
fn an_associated_action_without_execution_position_is_a_warning_with_the_reason() {
    // the person stands in a corner: every eq. 2.3 pose 4.2 m from their centre is outside the room
    let dir = TempDir::new("no-position");
    let scene = dir.write(
        "scene.json",
        r#"{"name": "corner", "bounds": {"min": [0.0, 0.0], "max": [3.0, 3.0]},
            "objects": [{"id": "person1", "label": "person", "pose": [0.4, 0.4, 0.0], "shape": {"circle": 0.2}}],
            "robot": {"pose": [2.5, 2.5, 0.0], "footprint": {"circle": 0.2}, "subsystems": ["speaker"]},
            "knowledge": {"actions": [{"label": "speech1", "requires": ["speech"], "target": "person",
               "appropriate_distance": 4.0, "influenced": "target", "effect": "removed", "cost": 0.3}]},
            "task": {"goal": {"position": [2.5, 0.5]}}}"#,
    );
    let r = json_without_timing(&stdout_of(&["plan", s(&scene), "--json"], 0));
    let warnings = r["warnings"].as_array().expect("a warnings list");
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = warnings[0].as_str().unwrap();
    assert!(w.starts_with("speech1 person1 (layer 0): no execution position: all "), "{w}");
    assert!(w.contains("rejected"), "{w}");
    let text = stdout_of(&["plan", s(&scene)], 0);
    assert!(text.contains("warning: speech1 person1 (layer 0): no execution position"), "{text}");
    // with a reachable distance there is no warning
    let ok = json_without_timing(&stdout_of(&["plan", "fixtures/scenes/astron-exp3-3.4.json", "--json"], 0));
    assert_eq!(ok["warnings"], serde_json::json!([]));
}

#[test]
fn plan_svg_marks_the_model_candidates_and_the_chosen_one() {
    // Exp. 2: the hand-over's execution positions come from its action model's field
    let dir = TempDir::new("exp2-svg");
    let svg = dir.join("plan.svg");
    let out = stdout_of(&["plan", "fixtures/scenes/exp2-handover-p4.json", "--svg", s(&svg)], 0);
    assert!(out.contains("reliability 0."), "{out}");
    let text = std::fs::read_to_string(&svg).unwrap();
    let groups: Vec<usize> = text
        .match_indices("class=\"candidates\" data-count=\"")
        .map(|(i, m)| {
            let rest = &text[i + m.len()..];
            rest[..rest.find('"').unwrap()].parse().unwrap()
        })
        .collect();
    assert!(!groups.is_empty() && groups.iter().sum::<usize>() > 1, "candidates per panel: {groups:?}");
    // one chosen candidate is ringed (the plan hands over once), and the legend shows the ring
    assert_eq!(text.matches("stroke=\"#000000\" stroke-width=\"2.5\"").count(), 2);
    assert!(text.contains("chosen candidate"));
    // a plan without action models draws none
    let plain = dir.join("plain.svg");
    stdout_of(&["plan", "fixtures/scenes/astron-exp3-3.3.json", "--svg", s(&plain)], 0);
    assert!(!std::fs::read_to_string(&plain).unwrap().contains("class=\"candidates\""));
}

#[test]
fn a_chapter_2_record_with_an_action_model_stands_where_the_model_is_reliable() {
    // Chapter 2's speech1 ("let me through") with the image model's shape:
    // its positions come from the field around the person, not from d^a.
    let dir = TempDir::new("ch2-model");
    let root = crate::common::root();
    let mut knowledge: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("fixtures/knowledge/astron.json")).unwrap())
            .unwrap();
    let model = serde_json::json!({"expression": "0.46*d*exp(1-d)*(1-0.0036*abs(theta)*180/pi)",
        "range": {"d": [0.3, 3.0], "theta": [-3.0, 3.0]}});
    let speech1 =
        knowledge["actions"].as_array_mut().unwrap().iter_mut().find(|a| a["label"] == "speech1").unwrap();
    speech1["action_model"] = model;
    let mut scene: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("fixtures/scenes/astron-env1-robot4.json")).unwrap(),
    )
    .unwrap();
    scene["knowledge"] = knowledge;
    let file = dir.write("scene.json", scene.to_string());
    let speech1_step = |out: &str| -> Option<serde_json::Value> {
        let v: serde_json::Value = serde_json::from_str(out).unwrap();
        v["strategies"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|s| s["steps"].as_array().unwrap().clone())
            .find(|s| s["action"] == "speech1")
    };
    let with =
        speech1_step(&stdout_of(&["plan", file.to_str().unwrap(), "--json"], 0)).expect("a speech1 strategy");
    let without = speech1_step(&stdout_of(&["plan", "fixtures/scenes/astron-env1-robot4.json", "--json"], 0))
        .expect("a speech1 strategy");
    assert!(without.get("reliability").is_none_or(|r| r.is_null()), "{without}");
    let r = with["reliability"].as_f64().expect("the step reports its reliability");
    // the model peaks at 0.46 (1 m in front); the field's best is close to it
    assert!(r > 0.3 && r <= 0.46, "{with}");
    assert_ne!(with["at"], without["at"], "the model moved the execution position");
    let penalty = with["reliability_cost"].as_f64().unwrap();
    assert!((penalty - 2.0 * (1.0 - r)).abs() < 1e-3, "lambda (1 - r) with lambda 2: {with}");
}

#[test]
fn both_world_state_searches_place_exp2s_hand_over_alike() {
    // the goal-directed search and the breadth-first builder share the
    // model's candidates (PlacementCache): the same best plan
    for scene in ["fixtures/scenes/exp2-handover-p4.json", "fixtures/scenes/exp2-handover-p5.json"] {
        let best = |search: &str| {
            let v: serde_json::Value =
                serde_json::from_str(&stdout_of(&["plan", scene, "--json", "--search", search], 0)).unwrap();
            let b = v["best"].as_u64().expect("a best strategy") as usize;
            let s = v["strategies"][b - 1].clone();
            let step = s["steps"].as_array().unwrap().iter().find(|x| x["action"] == "handover").cloned();
            (s["cost"].as_f64().unwrap(), step.map(|x| (x["at"].clone(), x["reliability"].clone())))
        };
        let (lazy, bfs) = (best("goal-directed"), best("breadth-first"));
        assert!((lazy.0 - bfs.0).abs() < 1e-6, "{scene}: {lazy:?} vs {bfs:?}");
        assert_eq!(lazy.1, bfs.1, "{scene}");
        assert!(lazy.1.is_some(), "{scene}: no hand-over");
    }
}
