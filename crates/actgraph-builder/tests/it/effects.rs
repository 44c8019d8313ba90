//! Effects other than removal through the one builder: a plugin that moves
//! an object (push it aside) leads into a layer whose obstacles have the
//! object at its new place, with a movement graph patched locally; the plan
//! goes through the place the object left.

use actgraph_builder::{
    BuildInput, EdgeKind, Method, MovementSettings, NodeKind, StateSettings, build_action_graph,
};
use actgraph_geometry::Pose2;
use actgraph_knowledge::{ActionPlugin, ActionRegistry, MatchContext, load_knowledge};
use actgraph_planner::{PlanSettings, best_strategy, plan_strategies};
use actgraph_scene::scene_graph::StateChange;
use actgraph_scene::{KnowledgeSource, LoadOptions, SubsystemRegistry, WorldGeometry, parse_scene_str};
use std::path::Path;

/// Pushes its target to a fixed place in the right half of the room.
#[derive(Debug)]
struct PushAside;

impl ActionPlugin for PushAside {
    fn effect(&self, ctx: &MatchContext<'_>, mut declared: StateChange) -> StateChange {
        declared.moves.push((ctx.target(), Pose2::new(3.0, 0.5, 0.0)));
        declared
    }
}

const SCENE: &str = r#"{
  "name": "push-aside", "bounds": {"min": [0.0, 0.0], "max": [6.0, 3.0]},
  "obstacles": [
    {"polygon": [[1.9, 0.0], [2.1, 0.0], [2.1, 1.2], [1.9, 1.2]]},
    {"polygon": [[1.9, 1.8], [2.1, 1.8], [2.1, 3.0], [1.9, 3.0]]}
  ],
  "objects": [{"id": "chair1", "label": "chair", "pose": [2.0, 1.5, 0.0], "shape": {"circle": 0.25}}],
  "robot": {"name": "r", "pose": [0.5, 1.5, 0.0], "footprint": {"circle": 0.2}, "subsystems": []},
  "task": {"goal": {"position": [5.5, 1.5]}}
}"#;

#[test]
fn a_moved_object_leads_into_a_patched_layer_and_the_plan_uses_the_freed_gap() {
    let subs = SubsystemRegistry::empty();
    let scene = parse_scene_str(
        SCENE,
        false,
        Path::new("push.json"),
        &LoadOptions { subsystems: &subs, check_positions: true },
    )
    .expect("scene");
    let knowledge = load_knowledge(
        &KnowledgeSource::Inline(serde_json::json!({"actions": [{"label": "push_aside", "target": "chair",
            "appropriate_distance": 0.25, "influenced": "target", "effect": "changed", "cost": 0.5}]})),
        &scene.source,
    )
    .expect("knowledge");
    let plugins = ActionRegistry::empty().with("push_aside", "push an object aside", PushAside).unwrap();
    let world = WorldGeometry::new(&scene, &Default::default());
    let settings = MovementSettings::default();
    let input = BuildInput {
        scene: &scene,
        world: &world,
        knowledge: &knowledge,
        plugins: &plugins,
        capabilities: Vec::new(),
        settings: &settings,
        states: &StateSettings::default(),
    };
    let b = build_action_graph(&input, Method::Full).expect("builds");
    assert_eq!(b.world_states.len(), 2);
    assert_eq!(b.info.movement_graphs, ["built", "patched"]);
    assert_eq!(b.world_states[1].changes_from(&b.world_states[0]), ["chair1 moved to [3, 0.5, 0]"]);
    // layer 1: the chair stands at its new place and nothing collides with it
    let fp = &scene.robot.footprint;
    let moved = b.obstacles[1].obstacles().find(|o| o.name == "chair1").expect("the moved chair");
    assert!((moved.shape.center() - actgraph_geometry::Point::new(3.0, 0.5)).norm() < 1e-12);
    for n in b.graph.nodes.iter().filter(|n| n.layer == 1 && n.kind != NodeKind::Goal) {
        assert!(b.obstacles[1].footprint_collision(&n.position, fp).is_none(), "{:?}", n.position);
    }
    for e in b.graph.edges.iter().filter(|e| e.kind.is_movement()) {
        let (p, q) = (&b.graph.nodes[e.from as usize], &b.graph.nodes[e.to as usize]);
        assert!(b.obstacles[p.layer as usize].sweep_free(&p.position, &q.position, fp));
    }
    assert!(b.graph.edges.iter().any(|e| e.kind == EdgeKind::Action && e.action == "push_aside"));
    // the plan: the gap is shut in layer 0, open after the push
    let sets: Vec<_> = b.obstacles.iter().collect();
    let s = plan_strategies(&b.graph, &sets, fp, &PlanSettings::default());
    assert!(!s[0].feasible, "the chair plugs the only gap");
    assert_eq!(best_strategy(&s), Some(2));
    let cost = s[1].cost.unwrap();
    assert!(cost > 5.0 + 0.5 && cost < 6.5, "straight 5 m + the push, got {cost}");
    assert!(s[1].steps.iter().any(|st| st.action == "push_aside"));
}

use actgraph_builder::movement::{build_movement_graph, patch_movement_graph_change};
use actgraph_geometry::{Aabb, Footprint, Obstacle, ObstacleKind, ObstacleSet, PlacedShape, Point};
use proptest::prelude::*;

/// A 6 x 3 m room split by a wall at x = 2 with a gap plugged by a chair.
fn split_room() -> ObstacleSet {
    let wall = |name: &str, y0: f64, y1: f64| {
        let v = vec![Point::new(1.9, y0), Point::new(2.1, y0), Point::new(2.1, y1), Point::new(1.9, y1)];
        Obstacle::new(name, ObstacleKind::Object, PlacedShape::Polygon { vertices: v })
    };
    let chair = Obstacle::new(
        "chair",
        ObstacleKind::Object,
        PlacedShape::Circle { center: Point::new(2.0, 1.5), radius: 0.25 },
    );
    ObstacleSet::new(
        vec![wall("w1", 0.0, 1.2), wall("w2", 1.8, 3.0), chair],
        Some(Aabb::new(Point::new(0.0, 0.0), Point::new(6.0, 3.0))),
        None,
        1.0,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Wherever the chair is moved, the patched graph keeps every node's
    /// clearance and every edge's sweep free in the new set.
    #[test]
    fn a_patched_graph_after_a_move_is_collision_free(x in 0.4f64..5.6, y in 0.4f64..2.6, r in 0.1f64..0.45) {
        let fp = Footprint::circle(0.2).unwrap();
        let settings = MovementSettings { patch_max_fraction: 1.0, ..MovementSettings::default() };
        let prior_set = split_room();
        let prior = build_movement_graph(&prior_set, &fp, &settings);
        let moved = Obstacle::new("chair", ObstacleKind::Object, PlacedShape::Circle { center: Point::new(x, y), radius: r });
        let occupied = [moved.aabb];
        let post = prior_set.without(&["chair"]).with_extra(vec![moved]);
        let freed = [Aabb::new(Point::new(1.75, 1.25), Point::new(2.25, 1.75))];
        let g = patch_movement_graph_change(&prior, &post, &freed, &occupied, &fp, &settings)
            .expect("a window of the whole room is allowed");
        prop_assert!(!g.edges.is_empty());
        for (i, p) in g.points.iter().enumerate() {
            prop_assert!(post.clearance(p, 1.0) >= 0.2 - 1e-9, "node {} at {:?}", i, p);
            prop_assert!(g.clearance[i] <= post.clearance(p, 10.0) + 1e-9);
        }
        for &(a, b, _) in &g.edges {
            let (pa, pb) = (g.points[a as usize], g.points[b as usize]);
            prop_assert!(post.sweep_free(&pa, &pb, &fp), "edge {:?} - {:?}", pa, pb);
        }
    }
}
