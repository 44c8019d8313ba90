//! Figures of actgraph as SVG text, written by hand: the action graph over
//! its scene (Fig. 2.3(e) style, [`graph_svg`]) and the layered graph with
//! the best strategy, one panel per layer (Fig. 2.12 style, [`plan_svg`]),
//! plus [`write_atomically`] to save them without ever leaving a partial
//! file.
//!
//! Figures are in the map frame with the y axis up (flipped when converted
//! to SVG pixels), have a legend and a scale bar, and are deterministic: the
//! same input gives byte-identical SVG (numbers have two decimals, nothing
//! depends on hash-map order). Text from the scene (ids, labels, names) is
//! XML-escaped. `<circle>` elements are used for graph node dots only, one
//! per node drawn, so they can be counted.
//!
//! Layer rule: this crate depends on geometry, scene, builder and planner
//! (and `image` for a PNG fallback of very large occupancy maps). It must
//! not depend on the command line, and nothing but the command line and
//! xtask may depend on it.

mod atomic;
mod canvas;
mod figures;
mod graph_layer;
mod legend;
mod occupancy;
mod options;
mod palette;
mod panel;
mod scale_bar;
mod scene_layer;
mod view;

pub use atomic::write_atomically;
pub use options::{DEFAULT_PIXELS_PER_METRE, FigureOptions, MAX_PANEL_PIXELS};

use actgraph_builder::ActionGraph;
use actgraph_planner::Strategy;
use actgraph_scene::{Scene, WorldGeometry};

/// Fig. 2.3(e)-style picture of the graph over the scene, every layer in
/// one panel: the occupancy map (grey cells) and plain obstacles, the wall,
/// objects coloured by label with their ids, graph edges as thin lines by
/// kind (GVD darker, Delaunay shortcuts light, links dashed, actions by
/// action label), nodes as small dots by kind, the start (robot footprint at
/// its pose) and the goal (a star), and `highlight`'s path drawn thick on
/// top (action steps as labelled diamonds). With a legend and a scale bar.
pub fn graph_svg(
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    highlight: Option<&Strategy>,
    opts: &FigureOptions,
) -> String {
    figures::graph_svg(scene, world, graph, highlight, opts)
}

/// Fig. 2.12-style: one panel per layer of the graph, side by side in rows
/// of at most three. Each panel is titled `layer k` with the objects removed
/// in it (`chair1 removed`) and the cost of the strategy ending in it;
/// removed objects are drawn dashed and faded, action edges coloured by
/// action, execution positions ringed. The best strategy, the one whose
/// [`Strategy::id`] is `best` (as returned by
/// [`actgraph_planner::best_strategy`]), is drawn thick in the panels of the
/// layers its steps run in, its action steps as labelled markers at `at`,
/// and its goal layer's panel is framed in the path colour.
pub fn plan_svg(
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    strategies: &[Strategy],
    best: Option<usize>,
    opts: &FigureOptions,
) -> String {
    figures::plan_svg(scene, world, graph, strategies, best, opts)
}
