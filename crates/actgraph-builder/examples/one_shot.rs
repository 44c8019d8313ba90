//! One one-shot build and plan of a real ROS map's first query, phase by
//! phase, for instruction counts: "where the time goes" in
//! `docs/performance.md` is `valgrind --tool=callgrind` of this binary.
//!
//! `cargo run --release -p actgraph-builder --example one_shot -- MAP [RUNS] [GVD]`,
//! `MAP` a name of `xtask/grid-astar/queries.json` (`servicesim_office`);
//! `RUNS` one-shot runs after the first (default 0); `GVD` `ridge` (the
//! default) or `samples` (`MovementSettings::map_gvd`). It prints the counts
//! of the graph and the path length, so a change that is meant to keep the
//! graph can be checked at a glance. Run it with `RAYON_NUM_THREADS=1` for
//! one core's instructions (callgrind runs threads one at a time anyway).
//!
//! The phases are separate functions (`#[inline(never)]`), so callgrind's
//! inclusive costs name them: `world_geometry` (the map's distance
//! transform and boundary cells), `movement_graph`
//! (`build_movement_graph`: sampling, Voronoi, the GVD filter, pruning and
//! Douglas-Peucker, corner nodes, Delaunay shortcuts), `link` (the start
//! and goal) and `plan` (search and shortening).

use actgraph_builder::{
    MapGvd, MovementGraph, MovementSettings, build_movement_graph, geometric_base, link_geometric,
};
use actgraph_planner::{PlanSettings, best_strategy, plan_strategies};
use actgraph_scene::{
    LoadOptions, Scene, SubsystemRegistry, WorldGeometry, WorldGeometrySettings, parse_scene_str,
};
use std::hint::black_box;
use std::path::{Path, PathBuf};

use actgraph_plugin_mobile_base as _;

fn workspace() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::canonicalize(&p).unwrap_or(p)
}

/// The scene of `name`'s first query in `xtask/grid-astar/queries.json`.
fn scene(name: &str) -> Scene {
    let root = workspace();
    let text = std::fs::read_to_string(root.join("xtask/grid-astar/queries.json")).expect("the query file");
    let file: serde_json::Value = serde_json::from_str(&text).expect("the query file parses");
    let maps = file["maps"].as_array().expect("maps");
    let m =
        maps.iter().find(|m| m["name"] == name).unwrap_or_else(|| panic!("no map {name} in the query file"));
    let map = root.join(m["map"].as_str().expect("map"));
    let q = &m["queries"][0];
    let scene = serde_json::json!({
        "name": name, "occupancy": map, "objects": [],
        "robot": {"name": "disc", "pose": [q["start"][0], q["start"][1], 0.0],
                  "footprint": {"circle": m["radius"]}, "subsystems": ["mobile_base"]},
        "task": {"goal": {"position": q["goal"]}},
    });
    let reg = SubsystemRegistry::from_inventory().expect("the subsystem registry");
    let opts = LoadOptions { subsystems: &reg, check_positions: true };
    parse_scene_str(&scene.to_string(), false, &map, &opts).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[inline(never)]
fn world_geometry(scene: &Scene) -> WorldGeometry {
    WorldGeometry::new(scene, &WorldGeometrySettings::default())
}

#[inline(never)]
fn movement_graph(scene: &Scene, world: &WorldGeometry, s: &MovementSettings) -> MovementGraph {
    build_movement_graph(world.initial(), &scene.robot.footprint, s)
}

#[inline(never)]
fn link(
    scene: &Scene,
    world: &WorldGeometry,
    mg: &MovementGraph,
    s: &MovementSettings,
) -> actgraph_builder::ActionGraph {
    let mut g = geometric_base(mg);
    let fp = &scene.robot.footprint;
    link_geometric(&mut g, mg, world.initial(), fp, scene.robot.pose.position(), scene.task.goal.position, s);
    g
}

#[inline(never)]
fn plan(scene: &Scene, world: &WorldGeometry, g: &actgraph_builder::ActionGraph) -> Option<f64> {
    let strategies = plan_strategies(g, &[world.initial()], &scene.robot.footprint, &PlanSettings::default());
    best_strategy(&strategies).and_then(|b| strategies.iter().find(|s| s.id == b)).and_then(|s| s.cost)
}

fn main() {
    let _ = actgraph_plugin_mobile_base::CAPABILITIES;
    let mut args = std::env::args().skip(1);
    let name = args.next().expect("usage: one_shot MAP [RUNS]");
    let runs: usize = args.next().map_or(0, |r| r.parse().expect("RUNS is a number"));
    let map_gvd = match args.next().as_deref() {
        None | Some("ridge") => MapGvd::Ridge,
        Some("samples") => MapGvd::Samples,
        Some(other) => panic!("the GVD is `ridge` or `samples`, not `{other}`"),
    };
    let scene = scene(&name);
    let s = MovementSettings { map_gvd, ..MovementSettings::default() };
    // the fastest run of each phase, ms
    let mut best = [f64::INFINITY; 4];
    let mut lap = |k: usize, t: &mut std::time::Instant| {
        let now = std::time::Instant::now();
        best[k] = best[k].min((now - *t).as_secs_f64() * 1e3);
        *t = now;
    };
    for run in 0..=runs {
        let mut t = std::time::Instant::now();
        let world = world_geometry(&scene);
        lap(0, &mut t);
        let mg = movement_graph(&scene, &world, &s);
        lap(1, &mut t);
        let g = link(&scene, &world, &mg, &s);
        lap(2, &mut t);
        let cost = plan(&scene, &world, &g);
        lap(3, &mut t);
        if run == 0 {
            let st = mg.stats;
            println!(
                "{name}: sites {} voronoi vertices {} valid {} gvd nodes {} corner nodes {} edges {} \
                 (gvd {} shortcuts {} of {} candidates); graph {} nodes {} edges; path {}",
                st.gvd.sites,
                st.gvd.voronoi_vertices,
                st.gvd.valid_vertices,
                st.gvd_nodes,
                st.corner_nodes,
                mg.edges.len(),
                st.gvd_edges,
                st.shortcut_edges,
                st.delaunay_candidates,
                g.nodes.len(),
                g.edges.len(),
                cost.map_or("none".to_string(), |c| format!("{c:.6} m")),
            );
        }
        black_box(cost);
    }
    println!(
        "fastest of {} runs (ms): world geometry {:.2}, movement graph {:.2}, link {:.2}, plan {:.2}",
        runs + 1,
        best[0],
        best[1],
        best[2],
        best[3]
    );
}
