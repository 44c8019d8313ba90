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
