//! Renders a scene's geometric action graph and its plan as SVG figures.
//!
//! `cargo run -p actgraph-render --example render -- SCENE OUT.svg [PLAN.svg]`
//! writes the graph figure to OUT.svg and, when given, the per-layer plan
//! figure to PLAN.svg.

use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;

use actgraph_render::{FigureOptions, graph_svg, plan_svg, write_atomically};
use actgraph_scene::{LoadOptions, SubsystemRegistry, WorldGeometry, WorldGeometrySettings, load_scene};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(scene_path), Some(out)) = (args.first(), args.get(1)) else {
        eprintln!("usage: render SCENE OUT.svg [PLAN.svg]");
        std::process::exit(2);
    };
    let registry = SubsystemRegistry::from_inventory()?;
    let scene = load_scene(
        &PathBuf::from(scene_path),
        &LoadOptions { subsystems: &registry, check_positions: true },
    )?;
    let world = WorldGeometry::new(&scene, &WorldGeometrySettings::default());
    let t0 = std::time::Instant::now();
    let graph = actgraph_builder::build_geometric(&scene, &world, &Default::default());
    let strategies = actgraph_planner::plan_strategies(
        &graph,
        &[world.initial()],
        &scene.robot.footprint,
        &Default::default(),
    );
    let best = actgraph_planner::best_strategy(&strategies);
    eprintln!(
        "{} nodes, {} edges, best {:?} in {:.2?}",
        graph.nodes.len(),
        graph.edges.len(),
        best,
        t0.elapsed()
    );
    let opts = FigureOptions::default();
    let highlight = best.and_then(|id| strategies.iter().find(|s| s.id == id));
    let svg = graph_svg(&scene, &world, &graph, highlight, &opts);
    write_atomically(&PathBuf::from(out), svg.as_bytes())?;
    eprintln!("wrote {out} ({} bytes)", svg.len());
    if let Some(plan) = args.get(2) {
        let svg = plan_svg(&scene, &world, &graph, &strategies, best, &opts);
        write_atomically(&PathBuf::from(plan), svg.as_bytes())?;
        eprintln!("wrote {plan} ({} bytes)", svg.len());
    }
    Ok(())
}
