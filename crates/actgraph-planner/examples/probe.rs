//! Builds and plans one or more scenes (movement only) and prints counts,
//! costs and timings: a quick look without the CLI.
//!
//! `cargo run --release -p actgraph-planner --example probe -- SCENE...`

use actgraph_builder::{MovementSettings, build_geometric};
use actgraph_planner::{PlanSettings, plan_strategies};
use actgraph_scene::{LoadOptions, SubsystemRegistry, WorldGeometry, WorldGeometrySettings, load_scene};
use std::time::Instant;

use actgraph_plugin_mobile_base as _;

fn main() {
    let _ = actgraph_plugin_mobile_base::CAPABILITIES;
    let reg = SubsystemRegistry::from_inventory().expect("registry");
    for arg in std::env::args().skip(1) {
        let path = std::path::Path::new(&arg);
        let scene = match load_scene(path, &LoadOptions { subsystems: &reg, check_positions: true }) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        let reps: usize = std::env::var("PROBE_REPS").ok().and_then(|v| v.parse().ok()).unwrap_or(5);
        let mut best_build = f64::INFINITY;
        let mut graph = None;
        let mut world = None;
        for _ in 0..reps {
            let t0 = Instant::now();
            let w = WorldGeometry::new(&scene, &WorldGeometrySettings::default());
            let g = build_geometric(&scene, &w, &MovementSettings::default());
            best_build = best_build.min(t0.elapsed().as_secs_f64() * 1e3);
            graph = Some(g);
            world = Some(w);
        }
        let (g, w) = (graph.unwrap(), world.unwrap());
        let t0 = Instant::now();
        let s = plan_strategies(&g, &[w.initial()], &scene.robot.footprint, &PlanSettings::default());
        let plan_ms = t0.elapsed().as_secs_f64() * 1e3;
        let raw = plan_strategies(
            &g,
            &[w.initial()],
            &scene.robot.footprint,
            &PlanSettings { shorten: false, ..Default::default() },
        );
        let m = &g.layers[0].movement;
        println!(
            "{:<28} sites {:>6} vor {:>6} valid {:>6} gvd {:>5} corner {:>5} edges {:>6} | cost {:>8.3} raw {:>8.3} | build {:>8.2} ms plan {:>6.3} ms",
            scene.name,
            m.gvd.sites,
            m.gvd.voronoi_vertices,
            m.gvd.valid_vertices,
            m.gvd_nodes,
            m.corner_nodes,
            g.edges.len(),
            s[0].cost.unwrap_or(f64::NAN),
            raw[0].cost.unwrap_or(f64::NAN),
            best_build,
            plan_ms
        );
    }
}
