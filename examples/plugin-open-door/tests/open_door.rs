//! The example binary plans through the closed door: opening it (0.5) and
//! going nearly straight (about 4 m) beats the way round the wall (5.6 m).

use std::path::Path;
use std::process::Command;

fn plan(scene: &Path, method: &str) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_actgraph-open-door"))
        .args(["plan", scene.to_str().expect("utf-8 path"), "--json", "--method", method])
        .output()
        .expect("the example binary runs");
    assert!(out.status.code() == Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON report")
}

fn scene() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scene.json")
}

#[test]
fn the_best_plan_opens_the_closed_door() {
    let r = plan(&scene(), "full");
    let strategies = r["strategies"].as_array().expect("strategies");
    assert_eq!(strategies.len(), 2, "the initial state and the one with the door open");
    let best = r["best"].as_u64().expect("a best strategy") as usize;
    let s = &strategies[best - 1];
    assert_eq!(s["state_changes"], serde_json::json!(["door1 open"]));
    let actions: Vec<&str> =
        s["steps"].as_array().unwrap().iter().filter_map(|st| st["action"].as_str()).collect();
    assert!(actions.contains(&"open_door"), "{actions:?}");
    let (open, around) = (s["cost"].as_f64().unwrap(), strategies[0]["cost"].as_f64().unwrap());
    assert!(open < 5.0 && around > 5.5 && open < around, "through the door {open}, round the wall {around}");
}

#[test]
fn without_opening_the_robot_goes_round_the_wall() {
    let r = plan(&scene(), "prior-only");
    let best = r["best"].as_u64().expect("the way round") as usize;
    assert_eq!(best, 1);
    assert!(r["strategies"][0]["cost"].as_f64().unwrap() > 5.5);
}

#[test]
fn the_plugin_is_listed_with_the_built_ins() {
    let out = Command::new(env!("CARGO_BIN_EXE_actgraph-open-door")).arg("plugins").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("open_door") && text.contains("open a closed door") && text.contains("speech1"),
        "{text}"
    );
}
