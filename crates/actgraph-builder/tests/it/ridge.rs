//! The GVD of a map from the ridge of its distance transform against the
//! Voronoi diagram of boundary samples it replaced (`MapGvd`), on every
//! real map of `fixtures/maps`: the same robot, the same start and goal
//! pairs, the planner's path lengths compared (issue 14: "no speed bought
//! with longer paths"), and every node and edge valid for the footprint.

use super::common::registry;
use actgraph_builder::{
    MapGvd, MovementGraph, MovementSettings, build_movement_graph, geometric_base, link_geometric,
};
use actgraph_geometry::{Footprint, Point};
use actgraph_planner::{PlanSettings, best_strategy, plan_strategies};
use actgraph_scene::{LoadOptions, Scene, WorldGeometry, WorldGeometrySettings, parse_scene_str};
use std::path::Path;

/// The maps of `fixtures/maps` (map file under the map's folder).
const MAPS: [(&str, &str); 5] = [
    ("aws_small_house", "map.yaml"),
    ("aws_small_warehouse", "map.yaml"),
    ("pal_small_office", "map.yaml"),
    ("turtlebot3_world", "map.yaml"),
    ("willow_garage", "willow-2010-02-18-0.10.yaml"),
];

/// The scene of a map with the side-by-side runs' disc (no objects, so
/// the ridge applies).
fn map_scene(name: &str, file: &str) -> Scene {
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/maps").join(name).join(file);
    let scene = serde_json::json!({
        "name": name, "occupancy": map, "objects": [],
        "robot": {"name": "disc", "pose": [0.0, 0.0, 0.0], "footprint": {"circle": 0.22},
                  "subsystems": ["mobile_base"]},
        "task": {"goal": {"position": [0.0, 0.0]}},
    });
    let opts = LoadOptions { subsystems: registry(), check_positions: false };
    parse_scene_str(&scene.to_string(), false, &map, &opts).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The planned path length from `start` to `goal` on `mg`, if any.
fn length(
    scene: &Scene,
    world: &WorldGeometry,
    mg: &MovementGraph,
    start: Point,
    goal: Point,
) -> Option<f64> {
    let s = MovementSettings::default();
    let mut g = geometric_base(mg);
    link_geometric(&mut g, mg, world.initial(), &scene.robot.footprint, start, Some(goal), &s);
    let strategies =
        plan_strategies(&g, &[world.initial()], &scene.robot.footprint, &PlanSettings::default());
    best_strategy(&strategies).and_then(|b| strategies.iter().find(|s| s.id == b)).and_then(|s| s.cost)
}

#[test]
fn the_ridge_gvd_plans_as_short_as_the_sampled_one_on_every_real_map() {
    let fp = Footprint::circle(0.22).unwrap();
    let (mut ratios, mut refused) = (Vec::new(), 0);
    for (name, file) in MAPS {
        let scene = map_scene(name, file);
        let world = WorldGeometry::new(&scene, &WorldGeometrySettings::default());
        let set = world.initial();
        let on =
            |map_gvd| build_movement_graph(set, &fp, &MovementSettings { map_gvd, ..Default::default() });
        let (ridge, samples) = (on(MapGvd::Ridge), on(MapGvd::Samples));
        assert_eq!(ridge.stats.gvd.construction, MapGvd::Ridge, "{name}");
        assert_eq!(samples.stats.gvd.construction, MapGvd::Samples, "{name}");
        // every node fits the footprint, every edge is swept free
        for (p, c) in ridge.points.iter().zip(&ridge.clearance) {
            assert!(*c >= 0.22 && set.clearance(p, 10.0) >= *c - 1e-9, "{name}: node {p:?} of clearance {c}");
        }
        for &(a, b, _) in &ridge.edges {
            assert!(
                set.sweep_free(&ridge.points[a as usize], &ridge.points[b as usize], &fp),
                "{name}: edge {a}-{b}"
            );
        }
        // 16 pairs of the sampled graph's nodes (positions both can start
        // from), spread over the map by a fixed stride
        let n = samples.points.len();
        for k in 0..16 {
            let (i, j) = ((k * 7919 + 13) % n, (k * 104_729 + n / 2) % n);
            let (s, g) = (samples.points[i], samples.points[j]);
            match (length(&scene, &world, &ridge, s, g), length(&scene, &world, &samples, s, g)) {
                (Some(a), Some(b)) if b > 1.0 => ratios.push((a / b, name, s, g)),
                (None, None) | (Some(_), Some(_)) => {}
                (a, b) => {
                    refused += 1;
                    eprintln!("{name}: {s:?} -> {g:?}: ridge {a:?}, samples {b:?}");
                }
            }
        }
    }
    ratios.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mean = ratios.iter().map(|r| r.0).sum::<f64>() / ratios.len() as f64;
    let worst = ratios.last().unwrap();
    eprintln!(
        "{} pairs: ridge / samples length best {:.4}, median {:.4}, mean {mean:.4}, worst {:.4} ({} {:?} -> {:?})",
        ratios.len(),
        ratios[0].0,
        ratios[ratios.len() / 2].0,
        worst.0,
        worst.1,
        worst.2,
        worst.3
    );
    assert!(ratios.len() >= 60, "{} comparable pairs", ratios.len());
    assert_eq!(refused, 0, "pairs planned by one construction only");
    // neither graph is exact: a search on either may pick another way
    // round an obstacle (2026-12-21: best 0.859, worst 1.073 over 74
    // pairs), but on the whole the ridge's paths must not be longer
    assert!(mean <= 1.0, "mean ratio {mean}");
    assert!(worst.0 <= 1.10, "worst ratio {}", worst.0);
}
