//! Times each phase of the movement-graph build on one scene.
//!
//! `cargo run --release -p actgraph-planner --example phases -- SCENE`

use actgraph_builder::MovementSettings;
use actgraph_builder::movement::{build_movement_graph, corner_nodes, generalized_voronoi, simplify};
use actgraph_geometry::delaunay::voronoi;
use actgraph_geometry::sampling::boundary_sites;
use actgraph_scene::{LoadOptions, SubsystemRegistry, WorldGeometry, WorldGeometrySettings, load_scene};
use std::time::Instant;

use actgraph_plugin_mobile_base as _;

fn time<T>(label: &str, f: impl Fn() -> T) -> T {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..5 {
        let t0 = Instant::now();
        let v = f();
        best = best.min(t0.elapsed().as_secs_f64() * 1e3);
        out = Some(v);
    }
    println!("{label:<24} {best:>8.3} ms");
    out.unwrap()
}

fn main() {
    let _ = actgraph_plugin_mobile_base::CAPABILITIES;
    let reg = SubsystemRegistry::from_inventory().expect("registry");
    let arg = std::env::args().nth(1).expect("scene path");
    let scene =
        load_scene(std::path::Path::new(&arg), &LoadOptions { subsystems: &reg, check_positions: true })
            .unwrap_or_else(|e| panic!("{e}"));
    let s = MovementSettings::default();
    let fp = &scene.robot.footprint;
    let world = time("world geometry", || WorldGeometry::new(&scene, &WorldGeometrySettings::default()));
    let set = world.initial();
    let sites = time("sampling", || boundary_sites(set, s.sample_spacing));
    time("voronoi", || voronoi(&sites));
    time("triangulate", || actgraph_geometry::delaunay::triangulate(&sites));
    let jitter: Vec<_> = sites
        .iter()
        .enumerate()
        .map(|(i, p)| {
            actgraph_geometry::Point::new(
                p.x + 1e-7 * ((i * 7919 % 1000) as f64),
                p.y + 1e-7 * ((i * 104729 % 1000) as f64),
            )
        })
        .collect();
    time("triangulate jittered", || actgraph_geometry::delaunay::triangulate(&jitter));
    let gvd = time("gvd (incl. voronoi)", || generalized_voronoi(set, fp.radius(), &s));
    time("simplify", || simplify(&gvd, set, fp, &s));
    time("corner nodes", || corner_nodes(set, fp.radius(), &s));
    time("whole movement graph", || build_movement_graph(set, fp, &s));
}
