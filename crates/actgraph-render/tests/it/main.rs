//! Integration tests of actgraph-render: real scenes, graphs built by the
//! builder and strategies from the planner, rendered and checked for being
//! well-formed SVG.
//!
//! Set `ACTGRAPH_RENDER_DUMP=/some/folder` to also write the figures there
//! (to look at them).

use actgraph_plugin_mobile_base as _;

use actgraph_builder::movement::link_candidates;
use actgraph_builder::{
    ActionGraph, Edge, EdgeKind, Layer, MovementSettings, NodeKind, build_movement_graph,
};
use actgraph_geometry::Point;
use actgraph_planner::{Strategy, best_strategy, plan_strategies};
use actgraph_render::{FigureOptions, graph_svg, plan_svg, write_atomically};
use actgraph_scene::{
    LoadOptions, Scene, SubsystemRegistry, WorldGeometry, WorldGeometrySettings, parse_scene_str,
};
use std::path::{Path, PathBuf};

/// A 6 x 4 m room split by a wall with a gap at the bottom; the gap at the
/// top is blocked by person1.
const ROOM: &str = r#"{
  "name": "split room",
  "bounds": {"min": [0.0, 0.0], "max": [6.0, 4.0]},
  "obstacles": [{"polygon": [[2.9, 0.9], [3.1, 0.9], [3.1, 3.3], [2.9, 3.3]]}],
  "objects": [
    {"id": "table1", "label": "table", "pose": [1.5, 1.5, 0.0], "shape": {"box": [1.0, 0.6]}},
    {"id": "bottle1", "label": "bottle", "pose": [1.6, 1.5, 0.0], "shape": {"circle": 0.04}},
    {"id": "chair1", "label": "chair", "pose": [1.5, 2.25, 0.0], "shape": {"circle": 0.22}},
    {"id": "person1", "label": "person", "pose": [3.0, 3.65, 0.0], "shape": {"circle": 0.3}},
    {"id": "desk1", "label": "desk", "pose": [4.8, 2.0, 0.3], "shape": {"box": [0.8, 0.5]}},
    {"id": "lamp<1>", "label": "lamp", "pose": [4.6, 0.5, 0.0], "shape": {"circle": 0.15}}
  ],
  "relations": [["bottle1", "on", "table1"]],
  "robot": {"name": "disc", "pose": [0.6, 3.4, 0.0], "footprint": {"circle": 0.2}, "subsystems": ["mobile_base"]},
  "task": {"goal": {"position": [5.4, 3.4]}}
}"#;

fn load(text: &str, path: &Path) -> Scene {
    let registry = SubsystemRegistry::from_inventory().unwrap();
    parse_scene_str(text, false, path, &LoadOptions { subsystems: &registry, check_positions: true }).unwrap()
}

/// Writes a figure to `$ACTGRAPH_RENDER_DUMP/name` when that is set.
fn dump(name: &str, svg: &str) {
    if let Some(dir) = std::env::var_os("ACTGRAPH_RENDER_DUMP") {
        write_atomically(&PathBuf::from(dir).join(name), svg.as_bytes()).unwrap();
    }
}

/// Checks that tags nest properly and the document is one `<svg>` element.
fn assert_well_formed(svg: &str) {
    assert!(svg.starts_with("<svg"), "starts with {:?}", &svg[..svg.len().min(40)]);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<svg").count(), 1);
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let tail = &rest[i + 1..];
        let end = tail.find('>').expect("unclosed tag");
        let tag = &tail[..end];
        assert!(!tag.contains('<'), "'<' inside a tag: {tag}");
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop(), Some(name.trim()), "mismatched </{name}>");
        } else if !tag.ends_with('/') {
            let name = tag.split_whitespace().next().unwrap();
            stack.push(name);
        }
        rest = &tail[end + 1..];
        if stack.is_empty() {
            assert!(rest.trim().is_empty(), "content after </svg>");
        }
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
    // Text between tags has no raw '&' that is not an entity.
    for (i, _) in svg.match_indices('&') {
        let ent = &svg[i..(i + 7).min(svg.len())];
        assert!(
            ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"].iter().any(|e| ent.starts_with(e)),
            "raw & at {i}: {ent}"
        );
    }
    assert!(!svg.contains("NaN"));
}

fn plan(scene: &Scene, g: &ActionGraph, sets: &[&actgraph_geometry::ObstacleSet]) -> Vec<Strategy> {
    plan_strategies(g, sets, &scene.robot.footprint, &Default::default())
}

#[test]
fn geometric_graph_figures_are_well_formed() {
    let scene = load(ROOM, Path::new("test.json"));
    let world = WorldGeometry::new(&scene, &WorldGeometrySettings::default());
    let graph = actgraph_builder::build_geometric(&scene, &world, &Default::default());
    let strategies = plan(&scene, &graph, &[world.initial()]);
    let best = best_strategy(&strategies);
    assert_eq!(best, Some(1));
    let highlight = strategies.iter().find(|s| Some(s.id) == best);
    let opts = FigureOptions::default();

    let svg = graph_svg(&scene, &world, &graph, highlight, &opts);
    dump("geometric-graph.svg", &svg);
    assert_well_formed(&svg);
    assert_eq!(svg.matches("<circle").count(), graph.nodes.len());
    for id in ["table1", "bottle1", "chair1", "person1", "desk1", "lamp&lt;1&gt;"] {
        assert!(svg.contains(&format!(">{id}</text>")), "object id {id}");
    }
    assert!(svg.contains("class=\"strategy\""));
    assert!(svg.contains("class=\"edge-gvd\""));
    assert!(svg.contains("class=\"legend\""));
    assert!(svg.contains(">1 m</text>"));
    assert_eq!(svg, graph_svg(&scene, &world, &graph, highlight, &opts), "deterministic");

    let svg = plan_svg(&scene, &world, &graph, &strategies, best, &opts);
    dump("geometric-plan.svg", &svg);
    assert_well_formed(&svg);
    assert_eq!(svg.matches("<circle").count(), graph.nodes.len());
    assert_eq!(svg.matches("class=\"panel\"").count(), 1);
    assert!(svg.contains(">layer 0</text>"));
}

/// The geometric graph plus a second layer without person1, reached by a
/// `remove_object` action at an execution position left of the person.
fn two_layer_graph(scene: &Scene, world: &WorldGeometry) -> ActionGraph {
    let settings = MovementSettings::default();
    let fp = &scene.robot.footprint;
    let mut g = actgraph_builder::build_geometric(scene, world, &settings);
    let at = Point::new(2.4, 3.6);
    let layer0: Vec<Point> = g
        .nodes
        .iter()
        .filter(|n| n.layer == 0 && matches!(n.kind, NodeKind::Gvd | NodeKind::Corner))
        .map(|n| n.position)
        .collect();
    let a0 = g.add_node(at, 0, NodeKind::ActionPosition);
    for (i, _) in link_candidates(world.initial(), fp, &layer0, &at, settings.link_k) {
        g.add_link(a0, i);
    }
    let set1 = world.without(&["person1"]);
    let mg = build_movement_graph(&set1, fp, &settings);
    let base = g.add_movement_layer(1, &mg);
    let a1 = g.add_node(at, 1, NodeKind::ActionPosition);
    for (i, _) in link_candidates(&set1, fp, &mg.points, &at, settings.link_k) {
        g.add_link(a1, base + i);
    }
    let goal = scene.task.goal.position.unwrap();
    let g1 = g.add_node(goal, 1, NodeKind::Goal);
    for (i, _) in link_candidates(&set1, fp, &mg.points, &goal, settings.link_k) {
        g.add_link(g1, base + i);
    }
    g.edges.push(Edge {
        from: a0,
        to: a1,
        cost: 1.0,
        kind: EdgeKind::Action,
        action: "remove_object".into(),
        target: Some("person1".into()),
        undirected: false,
        reliability: None,
        objects: None,
    });
    g.layers.push(Layer {
        index: 1,
        removed: vec!["person1".into()],
        goal: Some(g1),
        movement: mg.stats,
        actions: Vec::new(),
        replaced: Vec::new(),
    });
    g
}

#[test]
fn layered_plan_figure_has_a_panel_per_layer() {
    let scene = load(ROOM, Path::new("test.json"));
    let world = WorldGeometry::new(&scene, &WorldGeometrySettings::default());
    let graph = two_layer_graph(&scene, &world);
    let set1 = world.without(&["person1"]);
    let strategies = plan(&scene, &graph, &[world.initial(), &set1]);
    assert_eq!(strategies.len(), 2);
    let best = best_strategy(&strategies);
    assert_eq!(best, Some(2), "going through the person's gap is cheaper: {strategies:?}");
    let opts = FigureOptions { title: Some("Fig. 2.12 & co".into()), ..Default::default() };

    let svg = plan_svg(&scene, &world, &graph, &strategies, best, &opts);
    dump("layered-plan.svg", &svg);
    assert_well_formed(&svg);
    assert_eq!(svg.matches("<circle").count(), graph.nodes.len());
    assert_eq!(svg.matches("class=\"panel\"").count(), 2);
    assert!(svg.contains("layer 1 \u{2014} person1 removed"));
    assert!(svg.contains(">remove_object person1</text>"), "the action step is labelled");
    assert!(svg.contains("Fig. 2.12 &amp; co"));
    assert!(svg.contains("class=\"execution-positions\""));
    assert!(svg.contains("action: remove_object"));
    assert_eq!(svg, plan_svg(&scene, &world, &graph, &strategies, best, &opts), "deterministic");

    let highlight = strategies.iter().find(|s| Some(s.id) == best);
    let svg = graph_svg(&scene, &world, &graph, highlight, &opts);
    dump("layered-graph.svg", &svg);
    assert_well_formed(&svg);
    assert_eq!(svg.matches("<circle").count(), graph.nodes.len());
}

#[test]
fn occupancy_map_is_drawn_once_and_reused() {
    let maps = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/maps/turtlebot3_world");
    let text = r#"{
      "name": "turtlebot3 world",
      "occupancy": "map.yaml",
      "robot": {"name": "burger", "pose": [-2.0, -0.5, 0.0], "footprint": {"circle": 0.1}, "subsystems": ["mobile_base"]},
      "task": {"goal": {"position": [1.8, 0.5]}}
    }"#;
    let scene = load(text, &maps.join("scene.json"));
    let world = WorldGeometry::new(&scene, &WorldGeometrySettings::default());
    let graph = actgraph_builder::build_geometric(&scene, &world, &Default::default());
    let strategies = plan(&scene, &graph, &[world.initial()]);
    let best = best_strategy(&strategies);
    let opts = FigureOptions::default();
    let svg = plan_svg(&scene, &world, &graph, &strategies, best, &opts);
    dump("turtlebot3-plan.svg", &svg);
    assert_well_formed(&svg);
    assert_eq!(svg.matches("class=\"occupancy\"").count(), 1);
    assert_eq!(svg.matches("<use xlink:href=\"#occupancy-map\"/>").count(), 1);
    assert_eq!(svg.matches("<circle").count(), graph.nodes.len());
    assert!(svg.len() < 5_000_000, "{} bytes", svg.len());
    let svg = graph_svg(&scene, &world, &graph, None, &opts);
    dump("turtlebot3-graph.svg", &svg);
    assert_well_formed(&svg);
    assert!(svg.contains("unknown (map)"));
}
