//! The layered action graph (Algorithms 1-3) on the ASTRON fixtures and on
//! random rooms: execution positions fit the footprint in their layer,
//! action edges join equal positions and lead into the layer of the state
//! they predict, every movement edge is free in its own layer, plans are
//! collision-free layer by layer, and posterior layers patched from the
//! prior graph plan as well as rebuilt ones.

use crate::common::{fixture, registry};
use crate::exact_reference::reference_without;
use crate::pipeline::{plan_scene, robot_capabilities, scene_knowledge};
use actgraph_builder::{
    ActionBuild, BuildInput, EdgeKind, Method, MovementSettings, NodeKind, StateSettings, build_action_graph,
};
use actgraph_geometry::{Point, Pose2};
use actgraph_planner::{PlanSettings, plan_strategies};
use actgraph_scene::{LoadOptions, Scene, WorldGeometry, WorldGeometrySettings, parse_scene_str};
use proptest::prelude::*;
use std::path::Path;

const FIXTURES: [&str; 6] = [
    "astron-env1-robot3.json",
    "astron-env1-robot4.json",
    "astron-exp3-3.1.json",
    "astron-exp3-3.2.json",
    "astron-exp3-3.3.json",
    "astron-exp3-3.4.json",
];

fn build(scene: &Scene, method: Method, settings: &MovementSettings) -> ActionBuild {
    let (knowledge, plugins) = scene_knowledge(scene).expect("knowledge loads").expect("scene has knowledge");
    let capabilities = robot_capabilities(scene).expect("subsystems known");
    let world = WorldGeometry::new(scene, &WorldGeometrySettings::default());
    let input = BuildInput {
        scene,
        world: &world,
        knowledge: &knowledge,
        plugins: &plugins,
        capabilities,
        settings,
        states: &StateSettings::default(),
    };
    build_action_graph(&input, method).expect("plugins linked")
}

/// The invariants every built action graph keeps.
fn check_invariants(scene: &Scene, b: &ActionBuild, what: &str) {
    let g = &b.graph;
    let fp = &scene.robot.footprint;
    assert_eq!(b.obstacles.len(), g.layers.len(), "{what}: one obstacle set per layer");
    for (k, layer) in g.layers.iter().enumerate() {
        assert_eq!(layer.index as usize, k, "{what}");
        for id in &layer.removed {
            assert!(
                b.obstacles[0].obstacles().any(|o| o.name == *id),
                "{what}: {id} is an obstacle at first"
            );
            assert!(!b.obstacles[k].obstacles().any(|o| o.name == *id), "{what}: {id} is gone in layer {k}");
        }
    }
    for (i, e) in g.edges.iter().enumerate() {
        let (a, z) = (&g.nodes[e.from as usize], &g.nodes[e.to as usize]);
        match e.kind {
            EdgeKind::Action => {
                assert!((a.position - z.position).norm() < 1e-9, "{what}: action edge {i} jumps");
                assert!(!e.undirected && e.cost >= 0.0, "{what}: action edge {i}");
                if a.layer != z.layer {
                    assert_eq!(a.layer, 0, "{what}: one level of state change");
                    let target = e.target.as_deref().expect("actions name their target");
                    let summary = g.layers[0]
                        .actions
                        .iter()
                        .find(|s| s.action == e.action && s.target == target && s.leads_to == z.layer)
                        .unwrap_or_else(|| panic!("{what}: edge {i} has no associated action leading there"));
                    let influenced =
                        summary.influenced.as_deref().expect("a state change influences something");
                    assert!(
                        g.layers[z.layer as usize].removed.iter().any(|r| r == influenced),
                        "{what}: edge {i}"
                    );
                }
            }
            _ => {
                assert_eq!(a.layer, z.layer, "{what}: movement edge {i} stays in its layer");
                if a.collides || z.collides {
                    continue; // `association` links its unchecked positions unchecked
                }
                let set = &b.obstacles[a.layer as usize];
                assert!(
                    set.sweep_free(&a.position, &z.position, fp),
                    "{what}: movement edge {i} ({:?}, layer {}) {:?} {:?} -> {:?} {:?} collides",
                    e.kind,
                    a.layer,
                    a.kind,
                    a.position,
                    z.kind,
                    z.position
                );
            }
        }
    }
    for (n, node) in g.nodes.iter().enumerate() {
        if node.kind != NodeKind::ActionPosition || node.collides {
            continue;
        }
        let set = &b.obstacles[node.layer as usize];
        // an execution position faces its target
        let target = g
            .edges
            .iter()
            .filter(|e| e.kind == EdgeKind::Action && (e.from as usize == n || e.to as usize == n))
            .find_map(|e| e.target.as_deref())
            .unwrap_or_else(|| panic!("{what}: execution node {n} without an action"));
        let t = scene.object(target).expect("a scene object").pose.position();
        let d = t - node.position;
        let pose = Pose2::new(node.position.x, node.position.y, d.y.atan2(d.x));
        assert!(set.pose_free(&pose, fp), "{what}: execution node {n} at {:?} collides", node.position);
    }
}

#[test]
fn astron_fixtures_keep_the_invariants_with_every_method() {
    let settings = MovementSettings { posterior_actions: true, ..Default::default() };
    for name in FIXTURES {
        let scene = fixture(name);
        for m in [Method::Full, Method::Namo, Method::PriorOnly, Method::Association] {
            let b = build(&scene, m, &settings);
            check_invariants(&scene, &b, &format!("{name} {}", m.name()));
            let state_changes = b.graph.edges.iter().filter(|e| {
                e.kind == EdgeKind::Action
                    && b.graph.nodes[e.from as usize].layer != b.graph.nodes[e.to as usize].layer
            });
            match m {
                Method::PriorOnly => {
                    assert_eq!(state_changes.count(), 0, "{name}: prior-only has no posterior layers")
                }
                Method::Namo => assert!(b.graph.layers.len() <= 2, "{name}: NAMO expands one removal"),
                _ => {}
            }
        }
    }
}

#[test]
fn association_marks_exactly_the_colliding_positions() {
    let scene = fixture("astron-env1-robot3.json");
    let b = build(&scene, Method::Association, &MovementSettings::default());
    let fp = &scene.robot.footprint;
    let mut colliding = 0;
    for node in b.graph.nodes.iter().filter(|n| n.kind == NodeKind::ActionPosition) {
        let free = b.obstacles[node.layer as usize].footprint_collision(&node.position, fp).is_none();
        assert_eq!(node.collides, !free, "disc robot: marked iff it collides, at {:?}", node.position);
        colliding += usize::from(node.collides);
    }
    assert!(colliding > 0, "some unchecked position is inside the tables");
}

#[test]
fn patched_posterior_layers_plan_as_well_as_rebuilt_ones() {
    let rebuilt = MovementSettings { patch_max_fraction: 0.0, ..Default::default() };
    for name in FIXTURES {
        let scene = fixture(name);
        let a =
            plan_scene(&scene, Method::Full, &MovementSettings::default(), &PlanSettings::default()).unwrap();
        let b = plan_scene(&scene, Method::Full, &rebuilt, &PlanSettings::default()).unwrap();
        assert!(
            a.built.graph.layers.iter().skip(1).all(|l| l.movement.reused_nodes > 0),
            "{name}: posterior layers are patched"
        );
        assert!(b.built.graph.layers.iter().all(|l| l.movement.reused_nodes == 0), "{name}: rebuilt");
        for (s, t) in a.strategies.iter().zip(&b.strategies) {
            assert_eq!(s.feasible, t.feasible, "{name}: strategy {}", s.id);
            if let (Some(x), Some(y)) = (s.cost, t.cost) {
                assert!(
                    (x - y).abs() <= 0.02 * y,
                    "{name}: strategy {}: patched {x:.3}, rebuilt {y:.3}",
                    s.id
                );
            }
        }
    }
}

/// A 4 x 6 m room with a row of tables across it at y = 3 and `gaps`
/// (x centres) in it, a chair in each gap whose flag is set, and people.
fn room_json(gaps: &[(f64, bool)], people: &[(f64, f64)], open_end: bool) -> String {
    let knowledge = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/knowledge/astron.json");
    let mut objects = Vec::new();
    let right = if open_end { 1.2 } else { 2.0 };
    let mut x0 = -2.0;
    let mut edges: Vec<f64> = gaps.iter().map(|g| g.0).collect();
    edges.sort_by(f64::total_cmp);
    for (i, g) in edges.iter().chain(std::iter::once(&(right + 0.35))).enumerate() {
        let x1 = g - 0.35;
        if x1 - x0 > 0.05 {
            objects.push(format!(
                r#"{{"id": "table{i}", "label": "table", "pose": [{}, 3.0, 0.0], "shape": {{"box": [{}, 0.5]}}}}"#,
                0.5 * (x0 + x1),
                x1 - x0
            ));
        }
        x0 = g + 0.35;
    }
    for (i, (x, chair)) in gaps.iter().enumerate() {
        if *chair {
            objects.push(format!(r#"{{"id": "chair{i}", "label": "chair", "pose": [{x}, 3.0, 0.0], "shape": {{"circle": 0.25}}}}"#));
        }
    }
    for (i, (x, y)) in people.iter().enumerate() {
        objects.push(format!(
            r#"{{"id": "person{i}", "label": "person", "pose": [{x}, {y}, 0.0], "shape": {{"circle": 0.2}}}}"#
        ));
    }
    format!(
        r#"{{"name": "random-room", "bounds": {{"min": [-2.0, 0.0], "max": [2.0, 6.0]}}, "objects": [{}],
 "robot": {{"pose": [0.0, 0.6, 0.0], "footprint": {{"circle": 0.215}}, "subsystems": ["mobile_base", "speaker", "manipulator"]}},
 "knowledge": "{}", "task": {{"goal": {{"position": [0.0, 5.4]}}}}}}"#,
        objects.join(",\n"),
        knowledge.display()
    )
}

fn gap_strategy() -> impl Strategy<Value = Vec<(f64, bool)>> {
    // up to three gaps, 1 m apart, x in [-1.5, 0.5] (the open end is x > 1.2)
    prop::collection::vec((0usize..3, any::<bool>()), 1..4).prop_map(|v| {
        let mut slots: Vec<(usize, bool)> = v;
        slots.sort();
        slots.dedup_by_key(|s| s.0);
        slots.into_iter().map(|(s, c)| (-1.5 + s as f64, c)).collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, .. ProptestConfig::default() })]

    #[test]
    fn random_rooms_keep_the_invariants_and_plan_collision_free(
        gaps in gap_strategy(),
        people in prop::collection::vec((-1.7f64..1.7, 1.2f64..2.4), 0..3),
        open_end in any::<bool>(),
    ) {
        let text = room_json(&gaps, &people, open_end);
        // people too close to each other or to the start are not a room we test
        let spread = people.iter().enumerate().all(|(i, a)| {
            (Point::new(a.0, a.1) - Point::new(0.0, 0.6)).norm() > 0.7
                && people[..i].iter().all(|b| (Point::new(a.0, a.1) - Point::new(b.0, b.1)).norm() > 0.5)
        });
        prop_assume!(spread);
        let scene = parse_scene_str(&text, false, Path::new("random-room.json"), &LoadOptions { subsystems: registry(), check_positions: true });
        let scene = scene.map_err(|e| TestCaseError::fail(e.to_string()))?;
        let b = build(&scene, Method::Full, &MovementSettings::default());
        check_invariants(&scene, &b, "random room");
        let sets: Vec<_> = b.obstacles.iter().collect();
        let strategies = plan_strategies(&b.graph, &sets, &scene.robot.footprint, &PlanSettings::default());
        let r = scene.robot.footprint.radius();
        for s in strategies.iter().filter(|s| s.feasible) {
            for st in s.steps.iter().filter(|st| st.action == "movement") {
                let (a, z) = (st.from.unwrap(), st.to.unwrap());
                let set = &b.obstacles[st.layer as usize];
                prop_assert!(set.capsule_free(&Point::new(a[0], a[1]), &Point::new(z[0], z[1]), r - 1e-5),
                    "strategy {} step {a:?} -> {z:?} collides in layer {}", s.id, st.layer);
            }
        }
        // the exact reference (the disc robot's free space) says whether the
        // initial world has a way; 1 cm either side of the radius absorbs
        // tangent cases
        let reachable = |without: &[&str], r: f64| {
            let goal = scene.task.goal.position.expect("a goal position");
            reference_without(&scene, without, r).shortest(&scene.robot.pose.position(), &goal).is_some()
        };
        if reachable(&[], r + 0.01) {
            prop_assert!(strategies[0].feasible, "the reference has a way, the plan has none");
        }
        if !reachable(&[], r - 0.01) {
            prop_assert!(!strategies[0].feasible, "the reference has no way, the plan has one");
        }
        // a closed row whose chairs stand clear of the people: removing a
        // chair must open a way (its execution positions cannot all be taken)
        let clear = people.iter().all(|p| gaps.iter().all(|g| (Point::new(p.0, p.1) - Point::new(g.0, 3.0)).norm() > 1.0));
        let chairs: Vec<String> = gaps.iter().enumerate().filter(|(_, g)| g.1).map(|(i, _)| format!("chair{i}")).collect();
        if !reachable(&[], r - 0.01) && clear && chairs.iter().any(|c| reachable(&[c.as_str()], r + 0.01)) {
            prop_assert!(strategies.iter().skip(1).any(|s| s.feasible), "manipulating a chair opens a gap");
        }
    }
}
