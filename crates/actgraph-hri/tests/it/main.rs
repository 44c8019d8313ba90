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
    assert_eq!(files.len(), 8, "scenarios 1.1-4.2");
    let mut runs: BTreeMap<String, (Expectation, ApproachReport)> = BTreeMap::new();
    for f in &files {
        let e: Expectation = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        assert_eq!(e.command, "approach");
        let s = scene(&f.parent().unwrap().join(&e.scene));
        let setup = HriSetup::new(&s, &models()).unwrap();
        let r = run_approach(&s.name, &setup, s.robot.pose, &s.robot.footprint, e.seed);
        runs.insert(f.file_stem().unwrap().to_str().unwrap().to_string(), (e, r));
    }
    let mut problems = Vec::new();
    for (name, (e, r)) in &runs {
        let other = e.nearer_than.as_ref().and_then(|n| runs.get(n)).map(|(_, r)| r);
        for p in check(e, r, other) {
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
