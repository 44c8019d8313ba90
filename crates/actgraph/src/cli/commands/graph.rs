//! `actgraph graph`: builds the graph, describes and/or draws it.

use super::common::write_figure;
use crate::cli::context::{Input, load};
use crate::cli::exit::CliError;
use crate::cli::report::ms;
use actgraph_builder::Method;
use actgraph_planner::{PlanSettings, best_strategy, plan_strategies};
use std::path::Path;

pub(crate) fn run(
    planner: &crate::Planner,
    input: &Input<'_>,
    method: Method,
    json: bool,
    svg: Option<&Path>,
    save: Option<&Path>,
) -> Result<i32, CliError> {
    let session = load(planner, input)?;
    let scene = session.scene();
    let built = match save {
        Some(file) => super::prepared::save(&session, method, file)?,
        None => session.build(method)?,
    };
    if let Some(svg_path) = svg {
        let sets = [built.world.initial()];
        let strategies =
            plan_strategies(&built.graph, &sets, &scene.robot.footprint, &PlanSettings::default());
        let best = best_strategy(&strategies).and_then(|b| strategies.iter().find(|s| s.id == b));
        let fig = actgraph_render::graph_svg(scene, &built.world, &built.graph, best, &Default::default());
        write_figure(svg_path, fig.as_bytes())?;
    }
    let g = &built.graph;
    if json {
        crate::cli::output::emit(&crate::cli::json::graph_report(&session, &built, method));
    } else {
        use std::fmt::Write as _;
        let mut o = String::new();
        let _ = writeln!(
            o,
            "scene {}: {} layer(s), {} nodes, {} edges, build {:.1} ms",
            scene.name,
            g.layers.len(),
            g.nodes.len(),
            g.edges.len(),
            ms(built.build_time)
        );
        for l in &g.layers {
            let m = &l.movement;
            let _ = writeln!(
                o,
                "  layer {}: {} sites, {} voronoi vertices, {} valid, {} gvd nodes, {} corner nodes, {} gvd edges, {} shortcuts (of {} delaunay edges tested)",
                l.index,
                m.gvd.sites,
                m.gvd.voronoi_vertices,
                m.gvd.valid_vertices,
                m.gvd_nodes,
                m.corner_nodes,
                m.gvd_edges,
                m.shortcut_edges,
                m.delaunay_candidates
            );
        }
        crate::cli::output::emit(&o);
    }
    Ok(0)
}
