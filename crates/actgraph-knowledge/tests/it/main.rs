//! Integration tests of knowledge loading from files.

mod wdag;

use actgraph_knowledge::{DeclaredEffect, Influenced, KnowledgeKind, Placement, Trigger, load_knowledge};
use actgraph_scene::KnowledgeSource;
use std::path::{Path, PathBuf};

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("actgraph-knowledge-it-{}", std::process::id()));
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
