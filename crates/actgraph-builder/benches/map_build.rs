//! Criterion benchmarks of the one-shot build on the real ROS maps, phase by
//! phase: "where the time goes" in `docs/performance.md` (issue 14).
//!
//! For each map of `xtask/grid-astar/queries.json` (the queries of `cargo
//! xtask peer --grid-astar`) that is present, on its first query:
//!
//! * `distance_transform`: `WorldGeometry::new`, which decodes nothing (the
//!   map is decoded with the scene) and builds the map's `GridClearance`
//!   (the exact distance and feature transform and the boundary cells);
//! * `ridge`: the ridge of the transform (`GridClearance::ridge`), the
//!   GVD's raw points and edges on a map without objects;
//! * `gvd`: the GVD the builder uses (`generalized_voronoi`: the ridge and
//!   the filter to the points where the footprint fits);
//! * `sampling`, `voronoi`, `gvd_samples`: the boundary-sample
//!   construction it replaced (`MapGvd::Samples`), for comparison: the
//!   samples, their Delaunay triangulation and dual, and the whole GVD;
//! * `simplify`: pruning and the Douglas-Peucker chains (sweep tests);
//! * `movement_graph`: the whole movement graph (GVD, simplification,
//!   Delaunay shortcuts); the shortcuts are this less `gvd` and `simplify`;
//! * `build`: `WorldGeometry::new` + `build_geometric`, the span of
//!   `timing_ms.build` (linking start and goal is this less the two above);
//! * `plan`: the search and shortening on the built graph (`timing_ms.plan`);
//! * `one_shot`: `build` + `plan`, what the side by side compares.
//!
//! `cargo bench -p actgraph-builder --bench map_build` (a filter such as
//! `-- servicesim` runs one map). Maps under `../shared/data/maps` are
//! skipped with a note when that folder is absent.

use actgraph_builder::movement::{generalized_voronoi, simplify};
use actgraph_builder::{MapGvd, MovementSettings, build_geometric, build_movement_graph};
use actgraph_geometry::delaunay::voronoi;
use actgraph_geometry::sampling::boundary_sites;
use actgraph_planner::{PlanSettings, plan_strategies};
use actgraph_scene::{
    LoadOptions, Scene, SubsystemRegistry, WorldGeometry, WorldGeometrySettings, parse_scene_str,
};
use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use actgraph_plugin_mobile_base as _;

/// The workspace root (two folders above this crate).
fn workspace() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::canonicalize(&p).unwrap_or(p)
}

/// `(map name, scene)` of each present map's first query.
fn scenes() -> Vec<(String, Scene)> {
    let root = workspace();
    let text = std::fs::read_to_string(root.join("xtask/grid-astar/queries.json")).expect("the query file");
    let file: serde_json::Value = serde_json::from_str(&text).expect("the query file parses");
    let reg = SubsystemRegistry::from_inventory().expect("the subsystem registry");
    let opts = LoadOptions { subsystems: &reg, check_positions: true };
    let mut out = Vec::new();
    for m in file["maps"].as_array().expect("maps") {
        let name = m["name"].as_str().expect("name").to_string();
        let map = root.join(m["map"].as_str().expect("map"));
        if !map.is_file() {
            eprintln!("note: skipping {name}: no map at {}", map.display());
            continue;
        }
        let q = &m["queries"][0];
        let scene = serde_json::json!({
            "name": name, "occupancy": map, "objects": [],
            "robot": {"name": "disc", "pose": [q["start"][0], q["start"][1], 0.0],
                      "footprint": {"circle": m["radius"]}, "subsystems": ["mobile_base"]},
            "task": {"goal": {"position": q["goal"]}},
        });
        let scene =
            parse_scene_str(&scene.to_string(), false, &map, &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
        out.push((name, scene));
    }
    out
}

fn map_build(c: &mut Criterion) {
    let settings = MovementSettings::default();
    let plan = PlanSettings::default();
    let geometry = WorldGeometrySettings::default();
    for (name, scene) in scenes() {
        let mut group = c.benchmark_group(format!("map_build/{name}"));
        group.sampling_mode(SamplingMode::Flat);
        group.sample_size(10);
        group.warm_up_time(Duration::from_millis(300));
        group.measurement_time(Duration::from_secs(2));
        let fp = &scene.robot.footprint;
        let r = fp.radius();
        let world = WorldGeometry::new(&scene, &geometry);
        let set = world.initial();
        group.bench_function("distance_transform", |b| {
            b.iter(|| black_box(WorldGeometry::new(black_box(&scene), &geometry)))
        });
        if let Some(grid) = set.grid() {
            // the separation the builder uses on this map (as `gvd.rs`)
            let spacing = settings.sample_spacing.max(1.5 * grid.grid().resolution());
            let separation = (settings.gvd_site_separation * spacing).min(1.2 * r);
            group.bench_function("ridge", |b| b.iter(|| black_box(grid.ridge(black_box(separation)))));
        }
        group.bench_function("gvd", |b| b.iter(|| black_box(generalized_voronoi(set, r, &settings))));
        group.bench_function("sampling", |b| {
            b.iter(|| black_box(boundary_sites(set, settings.sample_spacing)))
        });
        let sites = boundary_sites(set, settings.sample_spacing);
        group.bench_function("voronoi", |b| b.iter(|| black_box(voronoi(black_box(&sites)))));
        let samples = MovementSettings { map_gvd: MapGvd::Samples, ..settings.clone() };
        group.bench_function("gvd_samples", |b| b.iter(|| black_box(generalized_voronoi(set, r, &samples))));
        let gvd = generalized_voronoi(set, r, &settings);
        group.bench_function("simplify", |b| b.iter(|| black_box(simplify(&gvd, set, fp, &settings))));
        group.bench_function("movement_graph", |b| {
            b.iter(|| black_box(build_movement_graph(set, fp, &settings)))
        });
        group.bench_function("build", |b| {
            b.iter(|| {
                let world = WorldGeometry::new(&scene, &geometry);
                black_box(build_geometric(&scene, &world, &settings))
            })
        });
        let graph = build_geometric(&scene, &world, &settings);
        group.bench_function("plan", |b| b.iter(|| black_box(plan_strategies(&graph, &[set], fp, &plan))));
        group.bench_function("one_shot", |b| {
            b.iter(|| {
                let world = WorldGeometry::new(&scene, &geometry);
                let graph = build_geometric(&scene, &world, &settings);
                black_box(plan_strategies(&graph, &[world.initial()], fp, &plan))
            })
        });
        group.finish();
    }
}

criterion_group!(benches, map_build);
criterion_main!(benches);
