//! One panel: the map area of a figure with the scene, one layer (or all
//! layers) of the graph and a strategy, clipped to the area and framed.

use crate::canvas::{Svg, num};
use crate::graph_layer::{self, LayerFilter};
use crate::occupancy;
use crate::palette;
use crate::scene_layer;
use crate::view::View;
use actgraph_builder::ActionGraph;
use actgraph_geometry::Point;
use actgraph_planner::Strategy;
use actgraph_scene::{Scene, WorldGeometry};

/// Ids of shared definitions.
const MAP_ID: &str = "occupancy-map";
const CLIP_ID: &str = "map-area";

/// `<defs>`: the clip of a panel's map area and the occupancy map, drawn
/// once and reused by every panel.
pub(crate) fn defs(svg: &mut Svg, world: &WorldGeometry, v: &View) {
    svg.raw("<defs>\n");
    svg.raw(&format!(
        "<clipPath id=\"{CLIP_ID}\"><rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\"/></clipPath>\n",
        num(v.width),
        num(v.height)
    ));
    if let Some(g) = world.initial().grid() {
        svg.raw(&format!("<g id=\"{MAP_ID}\">\n"));
        svg.raw(&occupancy::grid_markup(g.grid(), &v.transform(), occupancy::MAX_PATH_BYTES));
        svg.raw("</g>\n");
    }
    svg.raw("</defs>\n");
}

/// What one panel shows.
pub(crate) struct Panel<'a> {
    /// The layer shown, or every layer.
    pub(crate) filter: LayerFilter,
    /// Objects removed in this layer (drawn dashed and faded).
    pub(crate) removed: &'a [String],
    /// Objects moved or reshaped in this layer (their initial shape dashed
    /// and faded, their shape here solid).
    pub(crate) replaced: &'a [actgraph_builder::ReplacedObject],
    /// The strategy drawn thick.
    pub(crate) strategy: Option<&'a Strategy>,
    /// Which of its steps: those of this layer, or all (`None`).
    pub(crate) strategy_steps: LayerFilter,
    /// The strategy's colour.
    pub(crate) strategy_colour: &'a str,
    /// Model-based candidates (those of the panel's layer are drawn).
    pub(crate) candidates: &'a [crate::candidates::Candidate],
    /// Whether execution positions get rings.
    pub(crate) execution_rings: bool,
    /// Whether the frame is drawn in the path colour.
    pub(crate) emphasis: bool,
}

/// Draws one panel's map area with its top-left corner at `(x, y)`.
pub(crate) fn draw_panel(
    svg: &mut Svg,
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    v: &View,
    (x, y): (f64, f64),
    p: &Panel<'_>,
) {
    let t = v.transform();
    let set = world.initial();
    svg.open_group(&format!("class=\"panel\" transform=\"translate({} {})\"", num(x), num(y)));
    svg.open_group(&format!("clip-path=\"url(#{CLIP_ID})\""));
    // Outside a real wall is not free space: tint it.
    let walled = set.bounds().is_some() && !world.has_virtual_bounds();
    let bg = if walled { "#eeeeee" } else { "#ffffff" };
    svg.rect((0.0, 0.0), (v.width, v.height), &format!("fill=\"{bg}\""));
    if let (true, Some(b)) = (walled, set.bounds()) {
        let (x0, y0) = t.apply(&Point::new(b.min.x, b.max.y));
        let (x1, y1) = t.apply(&Point::new(b.max.x, b.min.y));
        svg.rect((x0, y0), (x1 - x0, y1 - y0), "fill=\"#ffffff\"");
    }
    if set.grid().is_some() {
        svg.raw(&format!("<use xlink:href=\"#{MAP_ID}\"/>\n"));
    }
    scene_layer::draw_plain_obstacles(svg, set, &t);
    scene_layer::draw_objects(svg, scene, p.removed, p.replaced, &t);
    scene_layer::draw_bounds(svg, set, world.has_virtual_bounds(), &t);
    graph_layer::draw_edges(svg, graph, p.filter, &t);
    if p.execution_rings {
        graph_layer::draw_execution_rings(svg, graph, p.filter, &t);
    }
    graph_layer::draw_nodes(svg, graph, p.filter, &t);
    scene_layer::draw_object_ids(svg, scene, p.removed, &t);
    let start_layer = graph.nodes.get(graph.start as usize).map_or(0, |n| n.layer);
    let show_start = p.filter.is_none_or(|l| l == start_layer);
    if show_start {
        scene_layer::draw_start(svg, scene, &scene.robot.pose, &t);
    }
    if let Some(g) = scene.task.goal.position {
        scene_layer::draw_goal(svg, &g, &t);
    }
    crate::candidates::draw_candidates(svg, p.candidates, p.filter, &t);
    if let Some(s) = p.strategy {
        graph_layer::draw_strategy(svg, s, p.strategy_steps, p.strategy_colour, &t);
    }
    if show_start {
        scene_layer::draw_start_goal_captions(svg, scene, &t);
    }
    svg.close_group();
    let (stroke, width) = if p.emphasis { (palette::PATH, "2") } else { ("#b0b0b0", "1") };
    svg.rect(
        (0.0, 0.0),
        (v.width, v.height),
        &format!("fill=\"none\" stroke=\"{stroke}\" stroke-width=\"{width}\""),
    );
    svg.close_group();
}
