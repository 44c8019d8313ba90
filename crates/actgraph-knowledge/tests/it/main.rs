//! Integration tests of knowledge loading from files.

mod wdag;

use actgraph_knowledge::{DeclaredEffect, Influenced, KnowledgeKind, Placement, Trigger, load_knowledge};
use actgraph_scene::KnowledgeSource;
use std::path::{Path, PathBuf};

fn temp_file(name: &str, text: &str) -> PathBuf {
    // inside target/ (cargo's scratch folder for integration tests), not /tmp
    let dir =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("actgraph-knowledge-it-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn loads_json_and_yaml_files() {
    let json = temp_file(
        "k.json",
        r#"{"description": "test", "actions": [{"label": "speech1", "requires": ["speech"], "target": "person",
            "appropriate_distance": 0.5, "effect": "removed", "cost": 0.3}]}"#,
    );
    let k = load_knowledge(&KnowledgeSource::File(json), Path::new("scene.json")).unwrap();
    assert_eq!(k.actions.len(), 1);
    assert_eq!(k.kind, KnowledgeKind::Affordance);
    assert_eq!(k.actions[0].effect, DeclaredEffect::RemoveInfluenced);
    assert_eq!(k.actions[0].trigger, Trigger::Affordance { influenced: Influenced::Target });
    assert_eq!(k.actions[0].placement, Placement::TowardReachable);
    assert_eq!(k.actions[0].plugin, "speech1");
    let yaml = temp_file(
        "k.yaml",
        "actions:\n  - {label: manipulation, target: chair, appropriate_distance: 1.0, effect: removed, cost: 0.3}\n",
    );
    let k = load_knowledge(&KnowledgeSource::File(yaml), Path::new("scene.json")).unwrap();
    assert_eq!(k.actions[0].label, "manipulation");
}

#[test]
fn errors_name_the_knowledge_file_and_field() {
    let p = temp_file(
        "bad.json",
        r#"{"actions": [{"label": "a", "target": "person", "appropriate_distance": 0.5, "cost": 1, "colour": 1}]}"#,
    );
    let e = load_knowledge(&KnowledgeSource::File(p.clone()), Path::new("scene.json")).unwrap_err();
    assert_eq!(e.file, p);
    assert_eq!(e.field, "actions[0].colour");
    assert!(e.message.contains("colour"), "{}", e.message);
    let p = temp_file(
        "dup.json",
        r#"{"actions": [{"label": "a", "target": "x", "appropriate_distance": 0.5, "cost": 1},
                        {"label": "a", "target": "y", "appropriate_distance": 0.5, "cost": 1}]}"#,
    );
    let e = load_knowledge(&KnowledgeSource::File(p), Path::new("scene.json")).unwrap_err();
    assert_eq!(e.field, "actions[1].label");
    let p = temp_file("empty.json", "  \n");
    let e = load_knowledge(&KnowledgeSource::File(p), Path::new("scene.json")).unwrap_err();
    assert_eq!(e.message, "the file is empty");
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/knowledge").join(name)
}

#[test]
fn both_chapters_lower_into_one_action_model() {
    let k = load_knowledge(&KnowledgeSource::File(fixture("astron.json")), Path::new("s.json")).unwrap();
    assert_eq!(k.kind, KnowledgeKind::Affordance);
    let labels: Vec<&str> = k.actions.iter().map(|a| a.label.as_str()).collect();
    assert_eq!(labels, ["speech1", "speech2", "manipulation"]);
    // the affordance rows in table order, each with its action
    let rows: Vec<(&str, usize)> = k.affordances.iter().map(|(a, i)| (a.action.as_str(), *i)).collect();
    assert_eq!(rows, [("speech1", 0), ("speech2", 1), ("manipulation", 2)]);
    assert_eq!(k.actions[1].trigger, Trigger::Affordance { influenced: Influenced::Near("chair".into()) });
    // distances from the outline: Table 2.5's 0.5 m and 1.0 m from the centre
    assert_eq!(k.actions[0].appropriate_distance + 0.2, 0.5);
    assert_eq!(k.actions[2].appropriate_distance + 0.25, 1.0);
    assert_eq!(k.movement_cost, 1.0);

    let w = load_knowledge(&KnowledgeSource::File(fixture("wdag.json")), Path::new("s.json")).unwrap();
    assert_eq!(w.kind, KnowledgeKind::Relational);
    assert!(w.action("movement").is_none(), "movement is the cost per metre, not an action");
    assert_eq!(w.movement_cost, 1.0);
    let place = w.action("place").unwrap();
    assert_eq!(place.placement, Placement::Around(4));
    assert_eq!(place.plugin, "place");
    assert!(matches!(place.effect, DeclaredEffect::Pattern(_)));
    let dd = w.action("dont_disturb").unwrap();
    assert_eq!(dd.kind, actgraph_knowledge::ActionKind::Prohibition);
    // fields name the record in the file (movement is record 0)
    assert_eq!(w.action("pick_up").unwrap().field, "actions[1]");
}

#[test]
fn chapter_3_records_may_name_their_plugin_and_an_unlinked_one_is_named_in_the_message() {
    let v = serde_json::json!({"format": "wdag", "actions": [
        {"label": "fetch", "plugin": "pick_up", "roles": [{"name": "b", "label": "bottle"}], "target": "b",
         "appropriate_distance": 0.5, "cost": 0.3}]});
    let k = load_knowledge(&KnowledgeSource::Inline(v), Path::new("scene.json")).unwrap();
    assert_eq!(k.actions[0].plugin, "pick_up");
    let e = k.check_plugins(&actgraph_knowledge::ActionRegistry::empty()).unwrap_err();
    assert_eq!(e.field, "knowledge.actions[0].plugin");
    assert!(e.message.starts_with("unknown action 'pick_up', known: none"), "{}", e.message);
    assert!(e.message.contains("writing-a-plugin"), "{}", e.message);
}

#[test]
fn the_number_of_action_positions_is_bounded() {
    let record = |n: u64| {
        serde_json::json!({"format": "wdag", "actions": [
            {"label": "pick_up", "roles": [{"name": "b", "label": "bottle"}], "target": "b",
             "appropriate_distance": 0.5, "action_positions": n, "cost": 0.3}]})
    };
    let load = |n| load_knowledge(&KnowledgeSource::Inline(record(n)), Path::new("scene.json"));
    assert!(load(64).is_ok());
    for n in [0, 65, 1_000_000_000] {
        let e = load(n).unwrap_err();
        assert_eq!(e.field, "knowledge.actions[0].action_positions", "{n}");
        assert_eq!(e.message, "must be 1 to 64");
    }
}
