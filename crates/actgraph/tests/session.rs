//! The front door: the built-in plugins, one's own plugin added by hand, a
//! session that loads a scene and its knowledge once and plans as often as
//! asked.

use actgraph::{ActionPlugin, Method, Planner, Plugins, RegistryError};
use std::path::Path;

fn fixture(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes").join(name)
}

#[test]
fn the_builtin_plugins_are_all_there() {
    let p = Plugins::builtin().unwrap();
    assert_eq!(p.subsystems.names(), ["manipulator", "mobile_base", "speaker"]);
    assert_eq!(
        p.actions.names(),
        [
            "close",
            "dont_disturb",
            "handover",
            "manipulation",
            "open",
            "pick_up",
            "place",
            "push",
            "speech",
            "speech1",
            "speech2"
        ]
    );
    assert_eq!(p.models.names(), ["expression", "image", "voice"]);
    assert!(p.actions.entries().all(|e| !e.description.is_empty()));
}

#[derive(Debug)]
struct Wave;
impl ActionPlugin for Wave {}

#[test]
fn own_plugins_are_added_by_hand_and_names_stay_unique() {
    let p = Plugins::builtin().unwrap().with_action("wave", "wave at a person", Wave).unwrap();
    assert!(p.actions.contains("wave"));
    let e = p.with_action("speech1", "again", Wave).unwrap_err();
    assert_eq!(e, RegistryError::Duplicate { kind: "action", name: "speech1".into() });
}

#[test]
fn a_session_loads_once_and_plans_every_method() {
    let planner = Planner::builtin().unwrap();
    let session = planner.load(&fixture("astron-exp3-3.3.json")).unwrap();
    assert!(session.knowledge().is_some());
    assert_eq!(session.capabilities(), ["carry", "grasp", "locomotion", "place", "push", "speech"]);
    let full = session.plan(Method::Full).unwrap();
    assert_eq!(full.strategies.len(), 6);
    assert_eq!(full.best, Some(5));
    assert!(full.warnings.is_empty(), "{:?}", full.warnings);
    let again = session.plan(Method::Full).unwrap();
    assert_eq!(again.strategies, full.strategies, "the same session plans the same");
    for m in Method::ALL {
        assert!(session.plan(m).is_ok(), "{}", m.name());
    }
}

#[test]
fn bad_knowledge_and_refused_methods_are_bad_input() {
    let planner = Planner::builtin().unwrap();
    let session = planner.load(&fixture("wdag-d-speech.json")).unwrap();
    let e = session.plan(Method::Namo).unwrap_err();
    assert!(matches!(e, actgraph::Error::BadInput(ref s) if s.field == "knowledge"), "{e}");
    let empty = Planner::new(Plugins::empty());
    let e = empty.load(&fixture("default.json")).unwrap_err();
    assert!(e.to_string().contains("unknown subsystem"), "{e}");
}
