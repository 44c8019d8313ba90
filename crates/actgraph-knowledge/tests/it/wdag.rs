//! WDAG knowledge on scenes: the shipped `wdag.json`, association by
//! subgraph matching, PredictWorldState with dedupe, the don't-disturb
//! prohibition and the Fig. 4.12 importer.

use actgraph_knowledge::wdag::{
    ActionKind, ActionMatch, ProhibitionSettings, SourceFormat, WdagKnowledge, is_wdag_knowledge,
    load_wdag_file, load_wdag_knowledge,
};
use actgraph_scene::scene_graph::{
    Location, Predicate, SceneGraphSettings, StateSet, WorldModel, WorldState,
};
use actgraph_scene::{
    KnowledgeSource, LoadOptions, Relation, Scene, Subsystem, SubsystemRegistration, SubsystemRegistry,
    parse_scene_str,
};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Stand-ins for the three subsystem plugins (this crate does not depend on them).
#[derive(Debug)]
struct Part(#[allow(dead_code)] &'static str);

impl Subsystem for Part {
    fn capabilities(&self) -> &'static [&'static str] {
        &[]
    }
}

fn base() -> Box<dyn Subsystem> {
    Box::new(Part("mobile_base"))
}
fn speaker() -> Box<dyn Subsystem> {
    Box::new(Part("speaker"))
}
fn manipulator() -> Box<dyn Subsystem> {
    Box::new(Part("manipulator"))
}

static PARTS: [SubsystemRegistration; 3] = [
    SubsystemRegistration::new("mobile_base", "test", base),
    SubsystemRegistration::new("speaker", "test", speaker),
    SubsystemRegistration::new("manipulator", "test", manipulator),
];

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn knowledge() -> WdagKnowledge {
    load_wdag_file(&fixtures().join("knowledge/wdag.json")).unwrap()
}

/// Table A and table B, a bottle on A (or in the hand), a chair, a
/// person, and optionally a desk with a second person working at it.
fn scene(holding: bool, desk: bool) -> Scene {
    let bottle_on = if holding { "" } else { r#"["bottle1", "on", "tableA"]"# };
    let desk_objects = if desk {
        r#", {"id": "desk1", "label": "desk", "pose": [2.5, 1.0, 0.0], "shape": {"box": [1.2, 0.6]}},
           {"id": "person2", "label": "person", "pose": [2.5, 1.65, -1.57], "shape": {"circle": 0.3}}"#
    } else {
        ""
    };
    let text = format!(
        r#"{{"name": "wdag-kitchen", "bounds": {{"min": [-3.0, 0.0], "max": [4.0, 6.0]}},
  "objects": [
    {{"id": "tableA", "label": "table", "pose": [-1.5, 4.5, 0.0], "shape": {{"box": [1.2, 0.6]}}}},
    {{"id": "tableB", "label": "table", "pose": [2.0, 4.5, 0.0], "shape": {{"box": [1.2, 0.6]}}}},
    {{"id": "bottle1", "label": "bottle", "pose": [-1.4, 4.5, 0.0], "shape": {{"circle": 0.04}}}},
    {{"id": "chair1", "label": "chair", "pose": [0.5, 2.5, 0.0], "shape": {{"circle": 0.25}}}},
    {{"id": "person1", "label": "person", "pose": [-1.5, 1.5, 1.57], "shape": {{"circle": 0.3}}}}{desk_objects}
  ],
  "relations": [{bottle_on}],
  "robot": {{"name": "hsr", "pose": [0.0, 0.5, 1.57], "footprint": {{"circle": 0.22}},
            "subsystems": ["mobile_base", "speaker", "manipulator"], "holding": {holding}}},
  "task": {{"goal": {{"relations": [["bottle1", "on", "tableB"]]}}}}}}"#,
        holding = if holding { r#""bottle1""# } else { "null" },
    );
    let reg = SubsystemRegistry::from_registrations(PARTS.iter()).unwrap();
    parse_scene_str(
        &text,
        false,
        Path::new("wdag-kitchen.json"),
        &LoadOptions { subsystems: &reg, check_positions: true },
    )
    .unwrap()
}

fn w0(holding: bool, desk: bool) -> WorldState {
    WorldModel::from_scene(&scene(holding, desk), &SceneGraphSettings::default()).unwrap().initial_state()
}

/// `label(target: role objects...)` of each match, for readable asserts.
fn show(k: &WdagKnowledge, s: &WorldState, ms: &[ActionMatch]) -> Vec<String> {
    let m = s.model();
    ms.iter()
        .map(|x| {
            let objs: Vec<&str> = x.binding.objects.iter().map(|&o| m.name(o)).collect();
            format!("{}({}: {})", k.action_of(x).label, m.name(x.target), objs.join(" "))
        })
        .collect()
}

fn of(k: &WdagKnowledge, s: &WorldState, label: &str) -> Vec<String> {
    let ms: Vec<ActionMatch> = k.matches(s).into_iter().filter(|x| k.action_of(x).label == label).collect();
    show(k, s, &ms)
}

#[test]
fn the_shipped_knowledge_has_table_3_1() {
    let k = knowledge();
    let labels: Vec<&str> = k.actions.iter().map(|a| a.label.as_str()).collect();
    assert_eq!(labels, ["movement", "pick_up", "place", "push", "speech", "handover", "dont_disturb"]);
    let d = |l: &str| k.action(l).unwrap().appropriate_distance;
    assert_eq!(
        [d("pick_up"), d("place"), d("push"), d("speech"), d("handover")],
        [0.5, 0.5, 0.7, 0.4, 1.0].map(Some)
    );
    for l in ["pick_up", "place", "push", "speech", "handover"] {
        let a = k.action(l).unwrap();
        assert_eq!((a.kind, a.cost, a.action_positions), (ActionKind::Action, 0.3, 4), "{l}");
        assert!(a.changes_state(), "{l}");
    }
    assert_eq!(k.action("dont_disturb").unwrap().kind, ActionKind::Prohibition);
    assert_eq!(k.movement().unwrap().label, "movement");
    assert_eq!(k.movement_cost(), 1.0);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixtures().join("knowledge/wdag.json")).unwrap())
            .unwrap();
    assert!(is_wdag_knowledge(&v));
    // the same knowledge inline in a scene names the scene file and `knowledge.`
    let mut bad = v.clone();
    bad["actions"][1]["appropriate_distance"] = serde_json::json!(-0.5);
    let e = load_wdag_knowledge(&KnowledgeSource::Inline(bad), Path::new("scene.json")).unwrap_err();
    assert_eq!(
        (e.file.as_path(), e.field.as_str()),
        (Path::new("scene.json"), "knowledge.actions[1].appropriate_distance")
    );
}

#[test]
fn pick_up_matches_the_bottle_on_table_a() {
    let k = knowledge();
    let s = w0(false, false);
    assert_eq!(of(&k, &s, "pick_up"), ["pick_up(bottle1: manipulator bottle1 tableA)"]);
    assert!(of(&k, &s, "place").is_empty());
    assert!(of(&k, &s, "handover").is_empty());
}

#[test]
fn holding_the_bottle_place_matches_each_table() {
    let k = knowledge();
    let s = w0(true, false);
    assert!(of(&k, &s, "pick_up").is_empty());
    assert_eq!(
        of(&k, &s, "place"),
        ["place(tableA: manipulator bottle1 tableA)", "place(tableB: manipulator bottle1 tableB)"]
    );
    assert_eq!(of(&k, &s, "handover"), ["handover(person1: bottle1 speaker manipulator person1)"]);
    let m = s.model();
    let place_b = k.matches(&s).into_iter().find(|x| m.name(x.target) == "tableB").unwrap();
    let after = k.predict(&s, &place_b);
    let goal = [Relation { subject: "bottle1".into(), predicate: "on".into(), object: "tableB".into() }];
    assert!(!s.satisfies(&goal) && after.satisfies(&goal));
    let bottle = m.find("bottle1").unwrap();
    assert_eq!(after.location(bottle), Location::Environment);
    assert!(after.holds(m.find("manipulator").unwrap(), &Predicate::Free, m.find("manipulator").unwrap()));
    assert_eq!(
        after.pose(bottle).unwrap().position(),
        m.object(m.find("tableB").unwrap()).pose.unwrap().position()
    );
}

#[test]
fn speech_matches_a_person_and_push_a_chair() {
    let k = knowledge();
    let s = w0(false, false);
    assert_eq!(of(&k, &s, "speech"), ["speech(person1: speaker person1)"]);
    assert_eq!(of(&k, &s, "push"), ["push(chair1: manipulator chair1)"]);
    let m = s.model();
    for (label, gone) in [("speech", "person1"), ("push", "chair1")] {
        let x = k.matches(&s).into_iter().find(|x| k.action_of(x).label == label).unwrap();
        let after = k.predict(&s, &x);
        assert!(after.is_deleted(m.find(gone).unwrap()), "{label}");
        assert!(after.non_obstacles().contains(&gone), "{label}");
        assert_eq!(after.changes_from(&s), [format!("{gone} removed")], "{label}");
        assert!(of(&k, &after, label).is_empty(), "{label}: nothing left to act on");
    }
}

/// Algorithm 4's loop without geometry: breadth-first over world states,
/// every allowed match predicted, dedupe by the equality rule.
fn closure(k: &WdagKnowledge, w: WorldState) -> StateSet {
    let mut set = StateSet::new();
    set.insert(w);
    let mut j = 0;
    while j < set.len() {
        let s = set.get(j).unwrap().clone();
        for x in k.associate(&s, &ProhibitionSettings::default()).allowed {
            set.insert(k.predict(&s, &x));
        }
        j += 1;
        assert!(set.len() < 1000, "the closure must be finite");
    }
    set
}

#[test]
fn predicted_states_dedupe_by_hash() {
    let k = knowledge();
    let s = w0(false, false);
    let m = s.model().clone();
    let pick = k.matches(&s).into_iter().find(|x| k.action_of(x).label == "pick_up").unwrap();
    let held = k.predict(&s, &pick);
    assert_ne!(held, s);
    let back = k.matches(&held).into_iter().find(|x| m.name(x.target) == "tableA").unwrap();
    let back = k.predict(&held, &back);
    assert_eq!(back, s, "pick up, then place back on the same table == the initial state");
    assert_eq!(back.fingerprint(), s.fingerprint());
    assert_eq!(back.canonical_text(), s.canonical_text());
    // every state reachable: bottle on A / on B / held / with the person
    // (or gone with them), chair there or pushed, person there or not
    let set = closure(&k, s.clone());
    assert_eq!(set.len(), 16);
    assert_eq!(set.find(&s), Some(0));
    let keys: std::collections::BTreeSet<_> = set.iter().map(WorldState::key).collect();
    assert_eq!(keys.len(), 16, "distinct under the rule");
    assert!(Arc::ptr_eq(set.get(15).unwrap().model(), &m));
}

#[test]
fn dont_disturb_protects_a_person_at_a_desk() {
    let k = knowledge();
    let s = w0(true, true);
    let m = s.model();
    let a = k.associate(&s, &ProhibitionSettings::default());
    let p2 = m.find("person2").unwrap();
    assert_eq!(a.prohibitions.iter().map(|p| m.name(p.object)).collect::<Vec<_>>(), ["person2"]);
    assert_eq!(a.prohibitions[0].keep_out, 1.0);
    assert_eq!(k.actions[a.prohibitions[0].by].label, "dont_disturb");
    // no action on person2; person1 (not at a desk) may still be spoken to
    assert!(a.allowed.iter().all(|x| !x.binding.objects.contains(&p2)));
    assert_eq!(
        show(&k, &s, &a.prohibited),
        ["speech(person2: speaker person2)", "handover(person2: bottle1 speaker manipulator person2)"]
    );
    assert!(show(&k, &s, &a.allowed).contains(&"speech(person1: speaker person1)".to_string()));
    // the keep-out zone: 1.0 m from the person's boundary by default, configurable
    let c = m.object(p2).pose.unwrap().position();
    assert!(a.in_keep_out(&(c + actgraph_geometry::Vector::new(1.2, 0.0))));
    assert!(!a.in_keep_out(&(c + actgraph_geometry::Vector::new(1.4, 0.0))));
    let narrow = k.associate(&s, &ProhibitionSettings { keep_out: Some(0.2) });
    assert!(!narrow.in_keep_out(&(c + actgraph_geometry::Vector::new(0.6, 0.0))));
}

#[test]
fn the_fig_4_12_record_imports_and_means_what_the_text_says() {
    let imported = load_wdag_file(&fixtures().join("knowledge/handover-fig4.12.json")).unwrap();
    assert_eq!(imported.actions.len(), 1);
    let h = &imported.actions[0];
    assert_eq!((h.label.as_str(), h.format), ("handover", SourceFormat::Matrix));
    assert_eq!((h.appropriate_distance, h.action_positions, h.cost), (Some(1.0), 4, 0.3));
    // the expression is checked at load time and evaluated: 0.46 at 1.1 m in front
    let model = h.action_model.as_ref().expect("Fig. 4.12 carries an action model");
    assert!((model.reliability(1.1, 0.0).unwrap() - 0.46).abs() < 1e-9);
    assert_eq!(h.roles[h.target.unwrap()].label, "person");
    // before: the bottle is held by the manipulator (so it only matches when holding)
    assert!(imported.matches(&w0(false, false)).is_empty());
    let s = w0(true, false);
    let ms = imported.matches(&s);
    assert_eq!(show(&imported, &s, &ms), ["handover(person1: bottle1 speaker manipulator person1)"]);
    let m = s.model();
    let (bottle, manip, person) =
        (m.find("bottle1").unwrap(), m.find("manipulator").unwrap(), m.find("person1").unwrap());
    assert!(s.holds(bottle, &Predicate::Held, manip) && s.location(bottle) == Location::Robot);
    // after: the bottle is in the environment, held by the person; the manipulator is free
    let after = imported.predict(&s, &ms[0]);
    assert!(after.holds(bottle, &Predicate::Held, person));
    assert!(!after.holds(bottle, &Predicate::Held, manip));
    assert_eq!(after.location(bottle), Location::Environment);
    assert!(after.holds(manip, &Predicate::Free, manip));
    assert_eq!(
        after.changes_from(&s),
        ["-bottle1 held manipulator", "+bottle1 held person1", "+manipulator free manipulator"]
    );
    // the same state as the shipped own-format handover predicts
    let k = knowledge();
    let own = k.matches(&s).into_iter().find(|x| k.action_of(x).label == "handover").unwrap();
    assert_eq!(k.predict(&s, &own), after);
    // and a file of the own format may carry matrix records too
    let mixed = serde_json::json!({"format": "wdag", "actions": [
        serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(fixtures().join("knowledge/handover-fig4.12.json")).unwrap()).unwrap()
    ]});
    let mixed = load_wdag_knowledge(&KnowledgeSource::Inline(mixed), Path::new("scene.json")).unwrap();
    assert_eq!(mixed.actions[0], *h);
}

#[test]
fn file_errors_name_the_file_and_field() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("actgraph-knowledge-wdag-it-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bad.json");
    std::fs::write(&p, r#"{"actions": [{"label": "x", "roles": [{"name": "p", "label": "person"}], "target": "q", "appropriate_distance": 1, "cost": 1}]}"#).unwrap();
    let e = load_wdag_file(&p).unwrap_err();
    assert_eq!((e.file.as_path(), e.field.as_str()), (p.as_path(), "actions[0].target"));
    assert!(e.message.contains("unknown role 'q'"), "{e}");
    std::fs::write(&p, "{\"actions\": [\n  1,\n}").unwrap();
    let e = load_wdag_file(&p).unwrap_err();
    assert!(e.field.starts_with("line 3"), "{e}");
    let y = dir.join("k.yaml");
    std::fs::write(&y, "actions:\n  - {label: movement, kind: movement, cost: 1.0}\n").unwrap();
    assert_eq!(load_wdag_file(&y).unwrap().movement_cost(), 1.0);
}
