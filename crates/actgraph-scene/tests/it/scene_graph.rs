//! The scene graph of loaded scenes, derived states, and the canonical
//! hash's independence of the order of the input (proptest).

use actgraph_geometry::{Footprint, Pose2, Shape};
use actgraph_scene::scene_graph::{
    Location, ObjectKind, Predicate, SceneGraphSettings, StateChange, StateSet, Triple, WorldModel,
};
use actgraph_scene::{
    LoadOptions, Object, Relation, Robot, Scene, SubsystemRegistry, Task, WorldState, load_scene,
};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;

fn registry() -> SubsystemRegistry {
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
    );
    SubsystemRegistry::from_inventory().expect("no duplicate plugins")
}

fn default_scene() -> Scene {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes/default.json");
    load_scene(&p, &LoadOptions { subsystems: &registry(), check_positions: true }).unwrap()
}

fn holds(s: &WorldState, a: &str, p: &str, b: &str) -> bool {
    s.holds_relation(&Relation { subject: a.into(), predicate: p.into(), object: b.into() })
}

#[test]
fn the_default_scene_as_a_scene_graph() {
    let scene = default_scene();
    let m = WorldModel::from_scene(&scene, &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    // 5 objects + the robot + 3 subsystems (eqs. 3.1–3.3)
    assert_eq!(m.len(), 9);
    let parts: Vec<&str> =
        m.objects().iter().filter(|o| o.kind == ObjectKind::Subsystem).map(|o| o.name.as_str()).collect();
    assert_eq!(parts, ["manipulator", "mobile_base", "speaker"]);
    for p in ["hsr", "manipulator", "speaker", "mobile_base"] {
        assert_eq!(w0.location(m.find(p).unwrap()), Location::Robot, "{p}");
    }
    assert!(holds(&w0, "bottle1", "on", "table1"));
    assert!(holds(&w0, "manipulator", "free", "manipulator"));
    // chair2 (r 0.22) at 0.25 m from the table's edge, chair1 further away
    assert!(holds(&w0, "chair2", "beside", "table1") && holds(&w0, "table1", "beside", "chair2"));
    assert!(holds(&w0, "person1", "around", "table1") || holds(&w0, "person1", "beside", "table1"));
    assert!(w0.satisfies(&scene.relations));
    assert_eq!(w0.non_obstacles(), scene.carried_or_supported());
    assert!(w0.moved().is_empty());
    // the canonical text lists symbolic facts and the rounded free-standing poses
    let text = w0.canonical_text();
    assert!(text.contains("bottle1 on table1\n") && text.contains("chair1 at (28, 42, 0)\n"), "{text}");
    assert!(!text.contains("beside"), "{text}");
}

#[test]
fn derived_states_are_small_and_dedupe() {
    let m = WorldModel::from_scene(&default_scene(), &SceneGraphSettings::default()).unwrap();
    let w0 = m.initial_state();
    let id = |n: &str| m.find(n).unwrap();
    let t = |a: &str, p: &str, b: &str| Triple::new(id(a), Predicate::parse(p), id(b));
    let pick = StateChange {
        add: vec![t("bottle1", "held", "manipulator")],
        remove: vec![t("bottle1", "on", "table1"), t("manipulator", "free", "manipulator")],
        delete: vec![],
        ..StateChange::default()
    };
    let place = StateChange {
        add: vec![t("bottle1", "on", "table1")],
        remove: vec![t("bottle1", "held", "manipulator")],
        delete: vec![],
        ..StateChange::default()
    };
    let speech = StateChange { delete: vec![id("person1")], ..StateChange::default() };
    let mut set = StateSet::new();
    set.insert(w0.clone());
    let w1 = w0.apply(&pick);
    let w2 = w0.apply(&speech);
    let w12 = w1.apply(&speech);
    let w21 = w2.apply(&pick);
    assert_eq!(w12, w21, "the order of independent actions does not matter");
    assert_eq!(w12.fingerprint(), w21.fingerprint());
    for s in [&w1, &w2, &w12] {
        assert!(set.insert(s.clone()).1);
    }
    assert_eq!(set.insert(w21), (3, false));
    assert_eq!(set.insert(w1.apply(&place)), (0, false));
    assert_eq!(set.find(&w12.apply(&place)), Some(2));
    assert_eq!(set.len(), 4);
    assert!(w2.non_obstacles().contains(&"person1"));
    assert!(w12.relations().len() < w0.relations().len());
}

fn labels() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec!["table", "chair", "person", "bottle", "box", "desk"])
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.03f64..0.6).prop_map(Shape::Circle),
        ((0.1f64..1.5), (0.1f64..1.0)).prop_map(|(a, b)| Shape::Box([a, b])),
    ]
}

fn objects() -> impl Strategy<Value = Vec<Object>> {
    prop::collection::vec((labels(), shape(), -4.0f64..4.0, -4.0f64..4.0, -3.0f64..3.0), 1..9).prop_map(|v| {
        v.into_iter()
            .enumerate()
            .map(|(i, (label, shape, x, y, yaw))| {
                Object::new(format!("{label}{i}"), label.to_string(), Pose2::new(x, y, yaw), shape)
            })
            .collect()
    })
}

fn scene(objects: Vec<Object>, relations: Vec<Relation>, holding: Option<String>) -> Scene {
    Scene {
        name: "p".into(),
        source: PathBuf::from("p.json"),
        bounds: None,
        occupancy: None,
        obstacles: Vec::new(),
        objects,
        relations,
        robot: Robot {
            name: "robot".into(),
            pose: Pose2::new(0.0, 0.0, 0.0),
            footprint: Footprint::circle(0.2).unwrap(),
            subsystems: vec!["speaker".into(), "manipulator".into()],
            holding,
        },
        knowledge: None,
        task: Task::default(),
        hri: None,
        limits: Default::default(),
    }
}

/// A permutation of `0..n` from a seed (Fisher–Yates with a small LCG).
fn permutation(n: usize, mut seed: u64) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        p.swap(i, (seed >> 33) as usize % (i + 1));
    }
    p
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The canonical form and hash do not depend on the order of objects
    /// or relations in the input, for the initial state and for a state
    /// derived by the same change.
    #[test]
    fn canonical_hash_ignores_input_order(
        objs in objects(),
        rel_picks in prop::collection::vec((any::<prop::sample::Index>(), any::<prop::sample::Index>(),
                                            prop::sample::select(vec!["on", "in", "held", "working_at"])), 0..5),
        hold in any::<Option<prop::sample::Index>>(),
        seed_o in any::<u64>(),
        seed_r in any::<u64>(),
        del in any::<prop::sample::Index>(),
    ) {
        let ids: Vec<String> = objs.iter().map(|o| o.id.clone()).collect();
        let relations: Vec<Relation> = rel_picks
            .iter()
            .map(|(a, b, p)| Relation { subject: a.get(&ids).clone(), predicate: p.to_string(), object: b.get(&ids).clone() })
            .filter(|r| r.subject != r.object)
            .collect();
        let holding = hold.map(|h| h.get(&ids).clone());
        let a = scene(objs.clone(), relations.clone(), holding.clone());
        let po = permutation(objs.len(), seed_o);
        let pr = permutation(relations.len(), seed_r);
        let b = scene(
            po.iter().map(|&i| objs[i].clone()).collect(),
            pr.iter().map(|&i| relations[i].clone()).collect(),
            holding,
        );
        let o = SceneGraphSettings::default();
        let (ma, mb) = (WorldModel::from_scene(&a, &o).unwrap(), WorldModel::from_scene(&b, &o).unwrap());
        let (wa, wb) = (ma.initial_state(), mb.initial_state());
        prop_assert_eq!(wa.key(), wb.key());
        prop_assert_eq!(wa.fingerprint(), wb.fingerprint());
        prop_assert_eq!(wa.canonical_text(), wb.canonical_text());
        prop_assert_eq!(wa.relations(), wb.relations());
        // the same change on both gives equal hashes again
        let victim = del.get(&ids);
        let ca = StateChange { delete: vec![ma.find(victim).unwrap()], ..StateChange::default() };
        let cb = StateChange { delete: vec![mb.find(victim).unwrap()], ..StateChange::default() };
        let (da, db) = (wa.apply(&ca), wb.apply(&cb));
        prop_assert_eq!(da.fingerprint(), db.fingerprint());
        prop_assert_eq!(da.canonical_text(), db.canonical_text());
        // and applying an empty change keeps the state
        prop_assert_eq!(wa.apply(&StateChange::default()), wa);
    }
}
