//! The same scene gives byte-identical reports (apart from `timing_ms`).

use crate::common::{stdout_of, without_timing};

/// Runs `actgraph COMMAND SCENE --json` twice and compares the reports
/// without their timing block.
fn twice(command: &str, scene: &str) {
    let args = [command, scene, "--json"];
    let a = without_timing(&stdout_of(&args, 0));
    let b = without_timing(&stdout_of(&args, 0));
    assert!(a.len() > 100, "{command} {scene}: suspiciously short report:\n{a}");
    if a != b {
        let (n, (la, lb)) =
            a.lines().zip(b.lines()).enumerate().find(|(_, (x, y))| x != y).unwrap_or((0, ("", "")));
        panic!("{command} {scene}: the reports differ, first at line {}:\n  {la}\n  {lb}", n + 1);
    }
}

#[test]
fn plan_default_is_deterministic() {
    twice("plan", "fixtures/scenes/default.json");
}

#[test]
fn plan_small_house_is_deterministic() {
    twice("plan", "fixtures/scenes/small-house.json");
}

#[test]
fn plan_room_l5_n5_is_deterministic() {
    twice("plan", "fixtures/scenes/room-L5-n5.json");
}

#[test]
fn graph_default_is_deterministic() {
    twice("graph", "fixtures/scenes/default.json");
}

#[test]
fn graph_small_house_is_deterministic() {
    twice("graph", "fixtures/scenes/small-house.json");
}

#[test]
fn graph_room_l5_n5_is_deterministic() {
    twice("graph", "fixtures/scenes/room-L5-n5.json");
}
