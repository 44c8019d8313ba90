//! `plan --refine`: the Clarabel refinement of the best strategy's
//! execution positions, on a Chapter 2 fixture (speech and manipulation)
//! and a Chapter 4 one (a hand-over to a person).

use crate::common::{json_without_timing, stdout_of};
use serde_json::Value;

const KEPT: [&str; 8] = [
    "at-target",
    "infeasible",
    "unsolved",
    "collides",
    "out-of-band",
    "no-improvement",
    "unreachable",
    "shared-position",
];

fn pt(v: &Value) -> [f64; 2] {
    [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()]
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Runs `plan SCENE --refine --json` and checks the refinement section
/// against the plan: every action step of the best strategy is there,
/// before is the plan's own step, costs chain, a kept step stays put and a
/// refined one moved within the band and the shift box. Returns the report.
fn check_refinement(scene: &str, da_from_centre: &dyn Fn(&str) -> f64) -> Value {
    let r = json_without_timing(&stdout_of(&["plan", scene, "--refine", "--json"], 0));
    let best = r["best"].as_u64().expect("a best strategy") as usize;
    let strategy = &r["strategies"][best - 1];
    let refinement = &r["refinement"];
    assert_eq!(refinement["strategy"].as_u64(), Some(best as u64), "{refinement:#}");
    let steps = strategy["steps"].as_array().unwrap();
    let actions: Vec<(usize, &Value)> =
        steps.iter().enumerate().filter(|(_, s)| s["action"] != "movement").collect();
    let refined = refinement["steps"].as_array().unwrap();
    assert!(!actions.is_empty(), "{scene}: the best strategy has action steps");
    assert_eq!(refined.len(), actions.len(), "{scene}: one entry per action step: {refinement:#}");
    let cost = strategy["cost"].as_f64().unwrap();
    assert!((refinement["cost"][0].as_f64().unwrap() - cost).abs() < 1e-6);
    let mut running = cost;
    for ((i, st), rs) in actions.iter().zip(refined) {
        assert_eq!(rs["step"].as_u64(), Some(*i as u64));
        assert_eq!(rs["action"], st["action"]);
        assert_eq!(rs["target"], st["target"]);
        assert_eq!(rs["layer"], st["layer"]);
        let (before, after) = (&rs["before"], &rs["after"]);
        assert_eq!(pt(&before["position"]), pt(&st["at"]), "before is the planned position");
        assert!((before["cost"].as_f64().unwrap() - running).abs() < 1e-5, "{rs:#}");
        // no action model on these actions yet: the reliability is null
        assert!(before["reliability"].is_null() && after["reliability"].is_null(), "{rs:#}");
        match rs["kept"].as_str() {
            Some(k) => {
                assert!(KEPT.contains(&k), "{k}");
                assert_eq!(before, after, "a kept step keeps its position and cost");
            }
            None => {
                assert!(rs["kept"].is_null());
                let (b, a) = (pt(&before["position"]), pt(&after["position"]));
                assert!(dist(a, b) > 1e-4 && dist(a, b) <= 0.5 * 2f64.sqrt() + 1e-6, "{rs:#}");
                let da = da_from_centre(st["target"].as_str().unwrap());
                assert!((after["distance"].as_f64().unwrap() - da).abs() <= 0.15 + 1e-5, "{rs:#}");
                // both robots' footprints are discs of at least 0.215 m
                assert!(after["clearance"].as_f64().unwrap() >= 0.215 - 1e-6, "{rs:#}");
                if let Some(angle) = after["facing_angle_deg"].as_f64()
                    && rs["field_of_view"] == true
                {
                    assert!(angle <= 60.0 + 1e-5, "{rs:#}");
                }
                running = after["cost"].as_f64().unwrap();
            }
        }
    }
    assert!((refinement["cost"][1].as_f64().unwrap() - running).abs() < 1e-5, "{refinement:#}");
    r
}

#[test]
fn refine_reports_every_action_step_of_chapter_2_scenario_3_3() {
    // knowledge: speech at 0.3 m from a person's outline (radius 0.2 in
    // the fixture), manipulation at 0.75 m from a chair's (radius 0.25)
    let r = check_refinement("fixtures/scenes/astron-exp3-3.3.json", &|t| {
        if t.starts_with("person") { 0.3 + 0.2 } else { 0.75 + 0.25 }
    });
    // the refinement adds a section and changes nothing else
    let mut plain =
        json_without_timing(&stdout_of(&["plan", "fixtures/scenes/astron-exp3-3.3.json", "--json"], 0));
    assert!(plain.get("refinement").is_none());
    let mut with = r;
    with.as_object_mut().unwrap().remove("refinement");
    plain.as_object_mut().unwrap().remove("refinement");
    assert_eq!(with, plain);
}

#[test]
fn refine_reports_the_hand_over_of_the_chapter_4_room() {
    // the hand-over's d^a is 1.0 m from the outline of person1 (radius 0.3)
    let r = check_refinement("fixtures/scenes/hri-handover.json", &|_| 1.3);
    let steps = r["refinement"]["steps"].as_array().unwrap();
    let handover = steps.iter().find(|s| s["action"] == "handover").expect("a hand-over step");
    assert_eq!(handover["target"], "person1");
    assert!(handover["before"]["facing_angle_deg"].is_number(), "a person has a facing: {handover:#}");
}

#[test]
fn refine_prints_a_before_and_after_table() {
    let out = stdout_of(&["plan", "fixtures/scenes/hri-handover.json", "--refine"], 0);
    let at = out.find("refinement of strategy").expect("the refinement table");
    let table: Vec<&str> = out[at..].lines().collect();
    assert!(table[1].contains("before") && table[1].contains("after") && table[1].contains("reliability"));
    assert!(table[2..].iter().any(|l| l.contains("handover") && l.contains("person1")), "{out}");
}
