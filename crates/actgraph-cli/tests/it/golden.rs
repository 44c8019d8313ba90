//! `graph --json` (without `timing_ms`) against `fixtures/golden/<stem>.graph.json`.
//! `UPDATE_EXPECT=1 cargo test -p actgraph-cli` writes the files instead.

use crate::common::{json, root, stdout_of, without_timing};

/// Compares (or, with `UPDATE_EXPECT=1`, writes) the golden file of `scene`:
/// the exact `graph --json` text without its timing block.
fn golden(scene: &str) {
    let stem = std::path::Path::new(scene).file_stem().and_then(|s| s.to_str()).expect("a file stem");
    let rel = format!("fixtures/golden/{stem}.graph.json");
    let file = root().join(&rel);
    let actual = without_timing(&stdout_of(&["graph", scene, "--json"], 0));
    let report = json(&actual); // still valid JSON
    assert!(report["nodes"].as_array().is_some_and(|n| !n.is_empty()), "{scene}: no nodes");
    if std::env::var_os("UPDATE_EXPECT").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(file.parent().expect("a folder")).expect("create fixtures/golden");
        std::fs::write(&file, &actual).unwrap_or_else(|e| panic!("{rel}: {e}"));
        return;
    }
    let expected = std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{rel}: {e}; bless it with `UPDATE_EXPECT=1 cargo test -p actgraph-cli`"));
    if expected != actual {
        let (n, (e, a)) = expected
            .lines()
            .chain(std::iter::repeat("<end of file>"))
            .zip(actual.lines().chain(std::iter::repeat("<end of output>")))
            .enumerate()
            .find(|(_, (e, a))| e != a)
            .expect("texts that differ differ in some line");
        panic!(
            "graph --json of {scene} differs from {rel}, first at line {}:\n  expected: {e}\n  actual:   {a}\n\
             If the change is intended, bless it with `UPDATE_EXPECT=1 cargo test -p actgraph-cli` and review the diff.",
            n + 1
        );
    }
}

#[test]
fn golden_default() {
    golden("fixtures/scenes/default.json");
}

#[test]
fn golden_narrow_door() {
    golden("fixtures/scenes/narrow-door.yaml");
}

#[test]
fn golden_room_l5_n5() {
    golden("fixtures/scenes/room-L5-n5.json");
}

#[test]
fn golden_turtlebot3_world() {
    golden("fixtures/scenes/turtlebot3-world.json");
}

#[test]
fn golden_astron_env1_robot4() {
    golden("fixtures/scenes/astron-env1-robot4.json");
}
