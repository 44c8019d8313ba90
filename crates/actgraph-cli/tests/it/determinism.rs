//! The same scene gives byte-identical reports (apart from `timing_ms`):
//! across runs, across `RAYON_NUM_THREADS`, and between a JSON scene and
//! its YAML twin, on every fixture scene.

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

/// Runs `actgraph COMMAND SCENE --json` with `RAYON_NUM_THREADS=threads`
/// and returns the exit code and the report without its timing block.
fn report(command: &str, scene: &std::path::Path, threads: &str) -> (Option<i32>, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_actgraph"))
        .args([command, crate::common::s(scene), "--json"])
        .current_dir(crate::common::root())
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("the actgraph binary runs");
    let code = out.status.code();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        matches!(code, Some(0 | 3)),
        "{command} {} (RAYON_NUM_THREADS={threads}): exit {code:?}: {}",
        scene.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    (code, without_timing(&stdout))
}

/// The first line where two reports differ, for the message.
fn first_difference(a: &str, b: &str) -> String {
    let (n, (la, lb)) = a
        .lines()
        .zip(b.lines())
        .enumerate()
        .find(|(_, (x, y))| x != y)
        .unwrap_or((a.lines().count().min(b.lines().count()), ("(end)", "(end)")));
    format!("first at line {}:\n  {la}\n  {lb}", n + 1)
}

/// Every scene of `fixtures/scenes/`, parsed (YAML ones too).
fn fixture_scenes() -> Vec<(std::path::PathBuf, serde_json::Value)> {
    let dir = crate::common::root().join("fixtures/scenes");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .expect("fixtures/scenes")
        .map(|e| e.expect("a dir entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "yaml" || x == "yml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 20, "too few fixture scenes: {paths:?}");
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("read a fixture");
            let v: serde_json::Value = if p.extension().is_some_and(|x| x == "json") {
                serde_json::from_str(&text).expect("a JSON fixture")
            } else {
                serde_yaml_ng::from_str(&text).expect("a YAML fixture")
            };
            (p, v)
        })
        .collect()
}

/// The scene with its relative file paths (map, knowledge, HRI knowledge)
/// made absolute, so that a copy in another folder reads the same files.
fn with_absolute_paths(scene: &std::path::Path, mut v: serde_json::Value) -> serde_json::Value {
    let folder = scene.parent().expect("a folder").to_path_buf();
    let abs = |rel: &serde_json::Value| {
        rel.as_str().map(|r| {
            let p = std::fs::canonicalize(folder.join(r)).unwrap_or_else(|e| panic!("{r}: {e}"));
            serde_json::Value::String(p.to_string_lossy().into_owned())
        })
    };
    for pointer in ["/occupancy", "/knowledge", "/hri/knowledge"] {
        if let Some(slot) = v.pointer_mut(pointer)
            && let Some(a) = abs(slot)
        {
            *slot = a;
        }
    }
    v
}

/// What each fixture is run with: `plan` when it has a goal, `field` when
/// it has people.
fn commands_for(v: &serde_json::Value) -> Vec<&'static str> {
    let goal =
        v.pointer("/task/goal").is_some_and(|g| g.get("position").is_some() || g.get("relations").is_some());
    let people = v["objects"].as_array().is_some_and(|o| {
        o.iter().any(|o| o["label"].as_str().is_some_and(|l| l.eq_ignore_ascii_case("person")))
    });
    let mut c = Vec::new();
    if goal {
        c.push("plan");
    }
    if people {
        c.push("field");
    }
    c
}

/// `plan --json` and `field --json` on every fixture scene: byte-identical
/// apart from `timing_ms` across two runs, across `RAYON_NUM_THREADS=1` and
/// `2`, and between a JSON scene and its YAML twin.
#[test]
fn every_fixture_is_deterministic_across_runs_threads_and_formats() {
    let dir = crate::common::TempDir::new("twins");
    let mut checked = 0;
    let mut failures = Vec::new();
    for (path, v) in fixture_scenes() {
        let stem = path.file_stem().expect("a stem").to_string_lossy().into_owned();
        let v = with_absolute_paths(&path, v);
        // twins in one folder with the same stem, so a default name is the same too
        let json_twin = dir.write(&format!("{stem}.json"), serde_json::to_string_pretty(&v).expect("JSON"));
        let yaml_twin = dir.write(&format!("{stem}.yaml"), serde_yaml_ng::to_string(&v).expect("YAML"));
        for command in commands_for(&v) {
            let base = report(command, &path, "2");
            let runs = [
                ("a second run", report(command, &path, "2")),
                ("RAYON_NUM_THREADS=1", report(command, &path, "1")),
            ];
            for (what, other) in runs {
                if other != base {
                    let diff = first_difference(&base.1, &other.1);
                    failures.push(format!(
                        "{command} {stem}: {what} differs (exit {:?} / {:?}), {diff}",
                        base.0, other.0
                    ));
                }
            }
            let (j, y) = (report(command, &json_twin, "2"), report(command, &yaml_twin, "2"));
            if j != y {
                failures.push(format!(
                    "{command} {stem}: the JSON and YAML twins differ, {}",
                    first_difference(&j.1, &y.1)
                ));
            }
            assert!(base.1.len() > 100, "{command} {stem}: suspiciously short report:\n{}", base.1);
            checked += 1;
        }
    }
    assert!(failures.is_empty(), "{} of {checked} checks failed:\n{}", failures.len(), failures.join("\n"));
    // 17 scenes have a goal and 15 have people
    assert!(checked >= 30, "only {checked} command runs were checked");
}
