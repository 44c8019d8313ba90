//! The world-state-dependent action graph (Algorithm 4) on generated rooms:
//! world states are deduplicated and bounded, every execution node fits the
//! footprint in its own layer, every action edge joins equal positions and
//! leads into the layer of the state it predicts, and keep-out zones hold
//! no node.

use crate::common::registry;
use actgraph_builder::{
    ActionBuild, BuildInput, EdgeKind, Method, MovementSettings, NodeKind, StateSearch, StateSettings,
    build_action_graph,
};
use actgraph_knowledge::{ActionRegistry, load_knowledge};
use actgraph_scene::KnowledgeSource;
use actgraph_scene::{LoadOptions, Scene, WorldGeometry, WorldGeometrySettings, parse_scene_str};
use proptest::prelude::*;
use std::path::Path;

use actgraph_plugin_wdag_actions as _;

fn knowledge_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/knowledge/wdag.json")
}

/// A 10 x 8 m room: `bottles` bottles on three tables, a chair, a person
/// (optionally working beside a desk), the robot at (1, 1).
fn room(bottles: usize, chair: [f64; 2], person: [f64; 2], desk: bool) -> Scene {
    let mut objects = vec![];
    let mut relations = vec![];
    for t in 0..3 {
        objects.push(format!(
            r#"{{"id": "table{}", "label": "table", "pose": [{}, 6.0, 0.0], "shape": {{"box": [1.2, 0.6]}}}}"#,
            t + 1,
            2.0 + 3.0 * t as f64
        ));
    }
    for b in 0..bottles {
        objects.push(format!(
            r#"{{"id": "bottle{}", "label": "bottle", "pose": [{}, 5.75, 0.0], "shape": {{"circle": 0.04}}}}"#,
            b + 1,
            2.0 + 3.0 * (b % 3) as f64 + 0.2 * (b / 3) as f64
        ));
        relations.push(format!(r#"["bottle{}", "on", "table{}"]"#, b + 1, b % 3 + 1));
    }
    objects.push(format!(
        r#"{{"id": "chair1", "label": "chair", "pose": [{}, {}, 0.0], "shape": {{"circle": 0.25}}}}"#,
        chair[0], chair[1]
    ));
    objects.push(format!(
        r#"{{"id": "person1", "label": "person", "pose": [{}, {}, 0.0], "shape": {{"circle": 0.25}}}}"#,
        person[0], person[1]
    ));
    if desk {
        objects.push(format!(
            r#"{{"id": "desk1", "label": "desk", "pose": [{}, {}, 0.0], "shape": {{"box": [1.2, 0.6]}}}}"#,
            person[0],
            person[1] + 0.6
        ));
    }
    let text = format!(
        r#"{{"name": "wdag-room", "bounds": {{"min": [0.0, 0.0], "max": [10.0, 8.0]}},
            "objects": [{}], "relations": [{}],
            "robot": {{"pose": [1.0, 1.0, 0.0], "footprint": {{"circle": 0.22}},
                       "subsystems": ["mobile_base", "speaker", "manipulator"]}},
            "knowledge": {:?},
            "task": {{"goal": {{"relations": [["bottle1", "on", "table3"]]}}}}}}"#,
        objects.join(", "),
        relations.join(", "),
        knowledge_path().display().to_string()
    );
    let reg = registry();
    parse_scene_str(
        &text,
        false,
        Path::new("wdag-room.json"),
        &LoadOptions { subsystems: reg, check_positions: false },
    )
    .expect("scene loads")
}

fn build(scene: &Scene, max: usize) -> ActionBuild {
    let knowledge =
        load_knowledge(&KnowledgeSource::File(knowledge_path()), &scene.source).expect("knowledge loads");
    let plugins = ActionRegistry::from_inventory().expect("plugins");
    let world = WorldGeometry::new(scene, &WorldGeometrySettings::default());
    let states =
        StateSettings { max_world_states: max, search: StateSearch::BreadthFirst, ..Default::default() };
    let settings = MovementSettings::default();
    let input = BuildInput {
        scene,
        world: &world,
        knowledge: &knowledge,
        plugins: &plugins,
        capabilities: Vec::new(),
        settings: &settings,
        states: &states,
    };
    build_action_graph(&input, Method::Full).expect("builds")
}

/// Every execution node fits in its layer; action edges join equal positions
/// and lead into a layer whose state differs (or are self-loops).
fn check_invariants(scene: &Scene, b: &ActionBuild) {
    let g = &b.graph;
    let fp = &scene.robot.footprint;
    for (i, n) in g.nodes.iter().enumerate() {
        let set = &b.obstacles[n.layer as usize];
        if n.kind == NodeKind::ActionPosition {
            assert!(
                set.footprint_collision(&n.position, fp).is_none(),
                "execution node {i} collides in layer {}",
                n.layer
            );
        }
        for z in &b.info.states[n.layer as usize].keep_out {
            let d = (n.position - actgraph_geometry::Point::new(z[0], z[1])).norm();
            assert!(
                n.kind == NodeKind::Goal || d >= z[2] + fp.radius() - 1e-9,
                "node {i} in a keep-out zone"
            );
        }
    }
    for e in g.edges.iter().filter(|e| e.kind == EdgeKind::Action) {
        let (a, c) = (&g.nodes[e.from as usize], &g.nodes[e.to as usize]);
        assert!((a.position - c.position).norm() < 1e-12, "{} joins different positions", e.action);
        assert!(a.kind == NodeKind::ActionPosition && c.kind == NodeKind::ActionPosition);
        if a.layer != c.layer {
            assert_ne!(b.world_states[a.layer as usize], b.world_states[c.layer as usize]);
        }
    }
    for e in g.edges.iter().filter(|e| e.kind.is_movement()) {
        let (a, c) = (&g.nodes[e.from as usize], &g.nodes[e.to as usize]);
        assert_eq!(a.layer, c.layer);
        let set = &b.obstacles[a.layer as usize];
        assert!(set.sweep_free(&a.position, &c.position, fp), "movement edge collides in layer {}", a.layer);
    }
}

#[test]
fn three_bottles_three_tables_a_chair_and_a_person_give_over_fifty_states() {
    let scene = room(3, [5.0, 3.0], [8.0, 2.5], false);
    let b = build(&scene, 1000);
    // 27 bottle configurations on tables + 27 with one held, x chair x person (216),
    // plus the hand-overs to the person (and the person leaving with the bottle)
    assert_eq!(b.info.world_states, 448);
    assert!(!b.info.bound_hit);
    // a bottle's place changes no obstacle: four obstacle configurations only
    assert_eq!(b.info.movement_graphs.len(), 4);
    assert_eq!(b.info.movement_graphs.iter().filter(|h| *h == "built").count(), 1);
    check_invariants(&scene, &b);
    let bounded = build(&scene, 64);
    assert_eq!(bounded.info.world_states, 64);
    assert!(bounded.info.bound_hit && bounded.info.unexpanded > 0);
    assert_eq!(bounded.graph.layers.len(), 64);
}

#[test]
fn picking_up_and_placing_back_is_the_initial_state() {
    let scene = room(1, [5.0, 3.0], [8.0, 2.5], false);
    let b = build(&scene, 1000);
    // bottle on one of 3 tables or held (4) x chair x person (16), plus
    // handed over to the person (x chair) and gone with them (x chair)
    assert_eq!(b.info.world_states, 20);
    let g = &b.graph;
    // some place edge leads back into layer 0
    assert!(g.edges.iter().any(|e| e.action == "place" && g.nodes[e.to as usize].layer == 0));
    assert_eq!(b.info.states[0].changes, Vec::<String>::new());
}

#[test]
fn a_protected_person_gets_no_action_and_no_node_nearby() {
    let scene = room(1, [5.0, 3.0], [8.0, 2.5], true);
    let b = build(&scene, 1000);
    assert!(b.graph.edges.iter().all(|e| e.target.as_deref() != Some("person1")));
    assert!(b.info.states.iter().all(|s| s.prohibited.iter().any(|p| p == "speech person1")));
    assert!(b.info.states.iter().all(|s| s.keep_out.len() == 1));
    // the person never leaves: bottle (4) x chair (2)
    assert_eq!(b.info.world_states, 8);
    check_invariants(&scene, &b);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn execution_nodes_fit_and_action_edges_join_equal_positions(
        cx in 1.0f64..9.0, cy in 1.0f64..4.5, px in 1.0f64..9.0, py in 1.5f64..4.5, desk in any::<bool>(),
    ) {
        prop_assume!((cx - px).hypot(cy - py) > 0.6 && (cx - 1.0).hypot(cy - 1.0) > 0.6 && (px - 1.0).hypot(py - 1.0) > 1.5);
        let scene = room(2, [cx, cy], [px, py], desk);
        let b = build(&scene, 48);
        check_invariants(&scene, &b);
    }
}
