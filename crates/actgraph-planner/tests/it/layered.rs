//! Strategies over a hand-built two-layer graph, and any-angle search on a
//! real scene against plain graph search.

use actgraph_builder::{ActionGraph, Edge, EdgeKind, Layer, NodeKind};
use actgraph_geometry::{Aabb, Footprint, ObstacleSet, Point};
use actgraph_planner::{PlanSettings, best_strategy, plan_strategies};

fn link(g: &mut ActionGraph, a: u32, b: u32) {
    g.add_link(a, b);
}

/// Layer 0: start -> blocked corridor (no way to the goal); an action at
/// node 1 leads into layer 1, where the goal is reachable.
fn two_layers() -> (ActionGraph, ObstacleSet) {
    let mut g = ActionGraph::default();
    let s = g.add_node(Point::new(0.5, 0.5), 0, NodeKind::Start);
    let a = g.add_node(Point::new(1.5, 0.5), 0, NodeKind::ActionPosition);
    let goal0 = g.add_node(Point::new(4.5, 0.5), 0, NodeKind::Goal);
    let a1 = g.add_node(Point::new(1.5, 0.5), 1, NodeKind::ActionPosition);
    let goal1 = g.add_node(Point::new(4.5, 0.5), 1, NodeKind::Goal);
    g.start = s;
    link(&mut g, s, a);
    link(&mut g, a1, goal1);
    g.edges.push(Edge {
        from: a,
        to: a1,
        cost: 0.3,
        kind: EdgeKind::Action,
        action: "speech1".into(),
        target: Some("person1".into()),
        undirected: false,
        reliability: None,
        objects: None,
    });
    g.layers.push(Layer {
        index: 0,
        removed: vec![],
        goal: Some(goal0),
        movement: Default::default(),
        actions: vec![],
        replaced: Vec::new(),
    });
    g.layers.push(Layer {
        index: 1,
        removed: vec!["person1".into()],
        goal: Some(goal1),
        movement: Default::default(),
        actions: vec![],
        replaced: Vec::new(),
    });
    let set =
        ObstacleSet::new(vec![], Some(Aabb::new(Point::new(0.0, 0.0), Point::new(5.0, 1.0))), None, 1.0);
    (g, set)
}

#[test]
fn strategies_per_layer_with_action_steps() {
    let (g, set) = two_layers();
    let fp = Footprint::circle(0.2).unwrap();
    for any_angle in [false, true] {
        let settings = PlanSettings { any_angle, ..Default::default() };
        let s = plan_strategies(&g, &[&set, &set], &fp, &settings);
        assert_eq!(s.len(), 2);
        assert!(!s[0].feasible && s[0].cost.is_none() && s[0].steps.is_empty());
        assert!(s[1].feasible);
        assert_eq!(s[1].state_changes, vec!["person1 removed".to_string()]);
        let actions: Vec<&str> = s[1].steps.iter().map(|st| st.action.as_str()).collect();
        assert_eq!(actions, ["movement", "speech1", "movement"]);
        assert_eq!(s[1].steps[1].target.as_deref(), Some("person1"));
        assert_eq!(s[1].steps[1].at, Some([1.5, 0.5]));
        assert_eq!(s[1].steps[2].layer, 1);
        assert!((s[1].cost.unwrap() - (1.0 + 0.3 + 3.0)).abs() < 1e-9);
        assert_eq!(best_strategy(&s), Some(2));
    }
}

#[test]
fn any_angle_is_never_longer_than_graph_search_on_rooms() {
    use actgraph_planner::plan_strategies;
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
    );
    let reg = actgraph_scene::SubsystemRegistry::from_inventory().unwrap();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenes/");
    for name in ["default.json", "room-L5-n5.json", "room-L10-n20.json", "small-house.json"] {
        let path = std::path::PathBuf::from(root).join(name);
        let scene = actgraph_scene::load_scene(
            &path,
            &actgraph_scene::LoadOptions { subsystems: &reg, check_positions: true },
        )
        .unwrap();
        let world = actgraph_scene::WorldGeometry::new(&scene, &Default::default());
        let g = actgraph_builder::build_geometric(&scene, &world, &Default::default());
        let sets = [world.initial()];
        let plan = |s: &PlanSettings| plan_strategies(&g, &sets, &scene.robot.footprint, s);
        let plain = PlanSettings { any_angle: false, shorten: false, ..Default::default() };
        let (graph_only, full) = (plan(&plain), plan(&PlanSettings::default()));
        let (a, b) = (graph_only[0].cost.unwrap(), full[0].cost.unwrap());
        assert!(b <= a + 1e-6, "{name}: any-angle {b} > graph {a}");
        let straight = (scene.task.goal.position.unwrap() - scene.robot.pose.position()).norm();
        assert!(b >= straight - 1e-6, "{name}: cost {b} below the straight line {straight}");
    }
}
