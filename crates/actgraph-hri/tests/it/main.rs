//! Integration tests of actgraph-hri with the built-in reliability plugins
//! linked: the registry, the fixtures of Table 4.2 with their expectations
//! (`fixtures/expect/hri-*.json`), the field against the Python peer's
//! numbers, fitting, and load-time errors.

use actgraph_hri::expect::{Expectation, check};
use actgraph_hri::fit::{Sample, fit};
use actgraph_hri::{ApproachReport, HriSetup, ModelRegistry, run_approach};
use actgraph_plugin_expression_reliability as _;
use actgraph_plugin_image_reliability as _;
use actgraph_plugin_voice_reliability as _;
use actgraph_scene::{LoadOptions, Scene, SubsystemRegistry, load_scene, parse_scene_str};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scene(path: &Path) -> Scene {
    let _ = (actgraph_plugin_mobile_base::CAPABILITIES, actgraph_plugin_speaker::CAPABILITIES);
    let _ = actgraph_plugin_manipulator::CAPABILITIES;
    let reg = SubsystemRegistry::from_inventory().unwrap();
    load_scene(path, &LoadOptions { subsystems: &reg, check_positions: true }).unwrap()
}

fn models() -> ModelRegistry {
    ModelRegistry::from_inventory().unwrap()
}

#[test]
fn every_builtin_model_plugin_is_registered() {
    assert_eq!(models().names(), ["expression", "image", "voice"]);
}

#[test]
fn fixture_expectations_hold() {
    let dir = root().join("fixtures/expect");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_str().unwrap().starts_with("hri-"))
        .collect();
    files.sort();
    // scenarios 1.1-4.2 (4.x with the default camera), 4.x with the wide
    // view, and two people at a table
    assert_eq!(files.len(), 11, "{files:?}");
    let mut runs: BTreeMap<String, (Expectation, ApproachReport, f64)> = BTreeMap::new();
    for f in &files {
        let e: Expectation = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        assert_eq!(e.command, "approach");
        let s = scene(&f.parent().unwrap().join(&e.scene));
        let setup = HriSetup::new(&s, &models()).unwrap();
        let r = run_approach(&s.name, &setup, s.robot.pose, &s.robot.footprint, e.seed);
        let limit = setup.knowledge.approach.max_duration;
        runs.insert(f.file_stem().unwrap().to_str().unwrap().to_string(), (e, r, limit));
    }
    let mut problems = Vec::new();
    for (name, (e, r, limit)) in &runs {
        let other = e.nearer_than.as_ref().and_then(|n| runs.get(n)).map(|(_, r, _)| r);
        for p in check(e, r, other, *limit) {
            problems.push(format!("{name}: {p}"));
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn field_matches_the_python_peer_on_room_l10_n20() {
    let s = scene(&root().join("fixtures/scenes/room-L10-n20.json"));
    let setup = HriSetup::new(&s, &models()).unwrap();
    let po = setup.obstacle_potential();
    let f = actgraph_hri::field::evaluate(&po, &setup.kernel(), &setup.people, setup.w_s);
    let m = f.min_position();
    // Peer on the same scene: -0.518475189 at (1.025, 0.625).
    assert!((m.x - 1.025).abs() < 1e-6 && (m.y - 0.625).abs() < 1e-6, "{m}");
    assert!((f64::from(f.min_value()) + 0.518475).abs() < 1e-4, "{}", f.min_value());
}

#[test]
fn fitting_recovers_the_image_model_constants() {
    let truth = models()
        .create("image", &serde_json::json!({"peak": 0.44, "peak_distance": 1.3, "angle_coefficient": 0.003}))
        .unwrap();
    let mut data = Vec::new();
    for i in 0..10 {
        for k in 0..10 {
            let (d, phi) = (0.3 + 0.35 * i as f64, (k as f64 * 15.0).to_radians());
            data.push(Sample { d, phi, r: truth.evaluate(d, phi) });
        }
    }
    let start = models().create("image", &serde_json::json!({})).unwrap();
    let f = fit(start.as_ref(), &data, 200).unwrap();
    let p: Vec<f64> = f.model.parameters().iter().map(|q| q.value).collect();
    assert!((p[0] - 0.44).abs() < 1e-5 && (p[1] - 1.3).abs() < 1e-5 && (p[2] - 0.003).abs() < 1e-6, "{p:?}");
    // The expression model fits its constants too.
    let e = models()
        .create(
            "expression",
            &serde_json::json!({"expression": "1/(1+exp(s*(d-h)))", "constants": {"s": 1.0, "h": 3.0}}),
        )
        .unwrap();
    let voice = models().create("voice", &serde_json::json!({"d_half": 5.8, "slope": 1.2})).unwrap();
    let data: Vec<Sample> = (0..17)
        .map(|i| 0.2 + 0.3 * i as f64)
        .map(|d| Sample { d, phi: 0.0, r: voice.evaluate(d, 0.0) })
        .collect();
    let f = fit(e.as_ref(), &data, 300).unwrap();
    let p: Vec<f64> = f.model.parameters().iter().map(|q| q.value).collect();
    assert!((p[0] - 5.8).abs() < 1e-3 && (p[1] - 1.2).abs() < 1e-3, "{p:?}");
}

fn inline_scene(hri: &str) -> Scene {
    let text = format!(
        r#"{{"name": "t", "bounds": {{"min": [0, 0], "max": [4, 4]}},
        "objects": [{{"id": "p1", "label": "Person", "pose": [2, 3, -1.57], "shape": {{"circle": 0.3}}}}],
        "robot": {{"name": "r", "pose": [1, 1, 0], "footprint": {{"circle": 0.2}}, "subsystems": ["mobile_base"]}},
        "hri": {hri}}}"#
    );
    let reg = SubsystemRegistry::from_inventory().unwrap();
    parse_scene_str(
        &text,
        false,
        Path::new("scene.json"),
        &LoadOptions { subsystems: &reg, check_positions: true },
    )
    .unwrap()
}

#[test]
fn bad_models_are_load_time_errors_naming_file_and_field() {
    let s = inline_scene(
        r#"{"task": "serving_drinks", "knowledge": {"models": {"image": {"model": "expression", "params": {"expression": "d*("}}}}}"#,
    );
    let e = HriSetup::new(&s, &models()).unwrap_err();
    assert_eq!(e.field, "hri.knowledge.models.image.params.expression", "{e}");
    assert!(
        e.to_string().starts_with("scene.json: hri.knowledge.models.image.params.expression: cannot parse")
    );
    let s = inline_scene(r#"{"knowledge": {"models": {"voice": {"model": "sonar"}}}}"#);
    let e = HriSetup::new(&s, &models()).unwrap_err();
    assert_eq!(e.field, "hri.knowledge.models.voice.model");
    assert!(e.message.contains("known: expression, image, voice"), "{e}");
    let s = inline_scene(r#"{"knowledge": "missing.json"}"#);
    assert_eq!(HriSetup::new(&s, &models()).unwrap_err().field, "hri.knowledge");
    // A person label in any case; w_s from the default.
    let s = inline_scene("{}");
    let setup = HriSetup::new(&s, &models()).unwrap();
    assert_eq!(setup.people.len(), 1);
    assert_eq!(setup.w_s_source, "default");
}

#[test]
fn knowledge_file_action_models_are_checked() {
    let k = actgraph_hri::HriKnowledge::load(&root().join("fixtures/knowledge/hri.json")).unwrap();
    assert_eq!(k.task_weights.tasks["serving_drinks"], 0.1);
    let spec = &k.action_models["hand_over"];
    let m = models().create(&spec.model, &spec.params).unwrap();
    assert!((m.evaluate(0.6, 0.0) - 0.46).abs() < 1e-9);
}

#[test]
fn issue_13_the_grid_is_capped_by_max_grid_cells() {
    // 4 m x 4 m at 1 mm: 16 million cells, above the default 4 million
    let s = inline_scene(r#"{"grid_resolution": 0.001}"#);
    let e = HriSetup::new(&s, &models()).unwrap_err();
    assert_eq!(e.field, "hri.grid_resolution", "{e}");
    assert!(e.message.contains("16000000 grid cells (4000 x 4000 at 0.001 m)"), "{e}");
    assert!(
        e.message.contains(
            r#"exceed the limit max_grid_cells = 4000000; raise it with "limits": {"max_grid_cells": N}"#
        ),
        "{e}"
    );
    // the scene's limits block raises (or lowers) the cap
    let s = inline_scene(r#"{"grid_resolution": 0.01}, "limits": {"max_grid_cells": 159999}"#);
    let e = HriSetup::new(&s, &models()).unwrap_err();
    assert!(e.message.contains("160000 grid cells"), "{e}");
    let s = inline_scene(r#"{"grid_resolution": 0.01}, "limits": {"max_grid_cells": 160000}"#);
    let setup = HriSetup::new(&s, &models()).unwrap();
    assert_eq!((setup.grid.width, setup.grid.height), (400, 400));
}

#[test]
fn limited_grid_never_overflows() {
    use actgraph_geometry::{Aabb, Point};
    use actgraph_hri::setup::limited_grid;
    let area = Aabb::new(Point::new(-1e4, -1e4), Point::new(1e4, 1e4));
    for res in [1e-308, 1e-9, f64::MIN_POSITIVE] {
        let e = limited_grid(&area, res, usize::MAX).unwrap_err();
        assert!(e.contains("exceed the limit max_grid_cells"), "{res}: {e}");
    }
    for res in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(limited_grid(&area, res, usize::MAX).unwrap_err().contains("positive"), "{res}");
    }
    let g = limited_grid(&area, 1e308, 1).unwrap();
    assert_eq!((g.width, g.height), (1, 1));
}

#[test]
fn hri_knowledge_numbers_are_range_checked() {
    use actgraph_hri::HriKnowledge;
    for (text, field) in [
        // a tiny step would have made the approach loop run for ever
        (r#"{"approach": {"dt": 1e-300}}"#, "approach.dt"),
        (r#"{"approach": {"dt": 0.001, "max_duration": 3600}}"#, "approach.dt"),
        (r#"{"approach": {"max_duration": 1e9}}"#, "approach.max_duration"),
        (r#"{"approach": {"max_speed": 1e6}}"#, "approach.max_speed"),
        (r#"{"approach": {"noise_std": 2}}"#, "approach.noise_std"),
        (r#"{"obstacle": {"cutoff": 1e300}}"#, "obstacle.cutoff"),
        (r#"{"camera": {"pitch": 3}}"#, "camera.pitch"),
        (r#"{"camera": {"cx": -1}}"#, "camera.cx"),
        (r#"{"camera": {"position": [0, 0, 1e9]}}"#, "camera.position[2]"),
        (r#"{"reliability": {"decay_rate": 1e9}}"#, "reliability.decay_rate"),
    ] {
        let e = HriKnowledge::parse(text, Path::new("k.json")).unwrap_err();
        assert_eq!(e.field, field, "{text}: {e}");
        assert!(e.message.len() < 120, "{text}: {e}");
    }
    let k = HriKnowledge::parse(r#"{"approach": {"dt": 0.01, "max_duration": 600}}"#, Path::new("k.json"));
    assert!(k.is_ok(), "{k:?}");
}

fn run_scene(path: &Path, seed: Option<u64>) -> (HriSetup, ApproachReport) {
    let s = scene(path);
    let setup = HriSetup::new(&s, &models()).unwrap();
    let r = run_approach(&s.name, &setup, s.robot.pose, &s.robot.footprint, seed);
    (setup, r)
}

/// Issue 10, item 6: two people at a table, about 88 deg apart from the
/// plain field minimum, more than the default camera's view. The loop
/// used to turn from one to the other for 60 s; now it stands where both
/// fit into the view, faces them and converges, for every seed tried.
#[test]
fn issue_10_two_people_at_a_table_are_reached_with_the_default_camera() {
    let path = root().join("fixtures/scenes/hri-table-pair.json");
    let s = scene(&path);
    let setup = HriSetup::new(&s, &models()).unwrap();
    let cam = setup.knowledge.camera;
    assert_eq!(cam, actgraph_hri::settings::CameraSettings::default(), "the default camera");
    // the plain free minimum of the field has them farther apart than the view
    let po = setup.obstacle_potential();
    let f = actgraph_hri::field::evaluate(&po, &setup.kernel(), &setup.people, setup.w_s);
    let radius = setup.footprint_radius + setup.knowledge.approach.clearance_margin;
    let plain = setup.grid.center_of(f.min_where_clear(&po, radius).unwrap());
    let positions: Vec<_> = setup.people.iter().map(|p| p.position).collect();
    let spread = actgraph_hri::view::enclosing_arc(&plain, &positions).unwrap().width;
    assert!(spread > cam.fov() + 0.2, "{} deg at {plain}", spread.to_degrees());
    for seed in [1, 2, 3, 4, 5] {
        let r = run_approach(&s.name, &setup, s.robot.pose, &s.robot.footprint, Some(seed));
        assert!(r.reached && r.collision_free, "seed {seed}: {:?} {}", r.reason, r.stop_reason);
        assert!(r.reason.is_none());
        assert!(r.people.iter().all(|p| p.in_view), "seed {seed}: {:?}", r.people);
        assert!(r.final_state.view_spread_deg <= r.view.max_spread_deg + 2.0, "{:?}", r.final_state);
        assert!(r.view.fits_somewhere && r.duration_s < 59.0);
        // the robot faces the middle of the two: their bearings are mirror images
        let b: Vec<f64> = r.people.iter().map(|p| p.bearing_deg).collect();
        assert!((b[0] + b[1]).abs() < 8.0, "seed {seed}: bearings {b:?}");
    }
}

/// Scenario 4 (a group of two and a group of three) with the default
/// camera is reached with all five people in view at the end.
#[test]
fn issue_10_scenario_4_with_the_default_camera_sees_all_five() {
    for name in ["hri-4.1", "hri-4.2"] {
        let (setup, r) = run_scene(&root().join(format!("fixtures/scenes/{name}.json")), None);
        assert_eq!(setup.knowledge.camera, actgraph_hri::settings::CameraSettings::default());
        assert!(r.reached, "{name}: {:?}", r.reason);
        assert_eq!(r.people.len(), 5);
        assert!(r.people.iter().all(|p| p.in_view), "{name}: {:?}", r.people);
    }
}

/// A run that cannot reach says why: people in the four corners of a small
/// room span more than 180 deg from every cell inside, so no camera holds
/// them together; and a short time limit stops any run.
#[test]
fn issue_10_an_approach_that_does_not_reach_gives_its_reason() {
    let text = |hri: &str| {
        format!(
            r#"{{"name": "ring", "bounds": {{"min": [0, 0], "max": [4, 4]}},
            "objects": [
              {{"id": "p1", "label": "person", "pose": [0.5, 0.5, 0.785], "shape": {{"circle": 0.3}}}},
              {{"id": "p2", "label": "person", "pose": [3.5, 0.5, 2.356], "shape": {{"circle": 0.3}}}},
              {{"id": "p3", "label": "person", "pose": [3.5, 3.5, -2.356], "shape": {{"circle": 0.3}}}},
              {{"id": "p4", "label": "person", "pose": [0.5, 3.5, -0.785], "shape": {{"circle": 0.3}}}}],
            "robot": {{"name": "r", "pose": [2, 1.2, 0], "footprint": {{"circle": 0.2}}, "subsystems": ["mobile_base"]}},
            "hri": {hri}}}"#
        )
    };
    let reg = SubsystemRegistry::from_inventory().unwrap();
    let opts = LoadOptions { subsystems: &reg, check_positions: true };
    let run = |hri: &str| {
        let s = parse_scene_str(&text(hri), false, Path::new("ring.json"), &opts).unwrap();
        let setup = HriSetup::new(&s, &models()).unwrap();
        run_approach(&s.name, &setup, s.robot.pose, &s.robot.footprint, None)
    };
    let r = run("{}");
    assert!(!r.reached && !r.view.fits_somewhere);
    let reason = r.reason.as_deref().unwrap();
    assert!(reason.starts_with("time limit 60 s: no free cell has all 4 people within 54.3 deg"), "{reason}");
    assert!(reason.contains("cannot be seen at once"), "{reason}");
    // stopped by the time limit on the way
    let r = run(r#"{"knowledge": {"approach": {"max_duration": 1}}}"#);
    assert!(!r.reached);
    let reason = r.reason.unwrap();
    assert!(reason.starts_with("time limit 1 s: "), "{reason}");
    assert!(reason.contains("from the destination") || reason.contains("held reliability"), "{reason}");
    // the JSON has the reason only when not reached
    let v = serde_json::to_value(run("{}")).unwrap();
    assert!(v["reason"].is_string());
    let (_, ok) = run_scene(&root().join("fixtures/scenes/hri-1.1.json"), None);
    assert!(ok.reached);
    assert!(serde_json::to_value(ok).unwrap().get("reason").is_none());
}
