//! Figures of actgraph as SVG text, written by hand: the action graph over
//! its scene (Fig. 2.3(e) style, [`graph_svg`]), the layered graph with
//! each layer's own strategy, one panel per layer (Fig. 2.12 style,
//! [`plan_svg`], with model-based candidates [`plan_svg_with_candidates`]),
//! any scalar grid field as a heat map ([`field_svg`]), the approach
//! ([`approach_svg`]) and line/scatter charts ([`chart_svg`]); plus
//! [`svg_to_png`], the one way a figure becomes a PNG (resvg with the
//! DejaVu Sans subset in `fonts/`, so text is in every PNG and the pixels
//! are the same on every machine), and [`write_atomically`] to save them
//! without ever leaving a partial file.
//!
//! Every figure has a title, a legend and a scale: a scale bar in metres
//! for maps, a colour bar with values for fields, labelled axes for charts.
//!
//! Figures are in the map frame with the y axis up (flipped when converted
//! to SVG pixels), have a legend and a scale bar, and are deterministic: the
//! same input gives byte-identical SVG (numbers have two decimals, nothing
//! depends on hash-map order). Text from the scene (ids, labels, names) is
//! XML-escaped. `<circle>` elements are used for graph node dots only, one
//! per node drawn, so they can be counted.
//!
//! Layer rule: this crate depends on geometry, scene, builder and planner
//! (and `resvg`). The HRI figures take plain data (slices, arrays), so it
//! does not depend on hri. It must not depend on the command line, and
//! nothing but the command line and xtask may depend on it.

mod approach_figure;
mod atomic;
mod candidates;
mod canvas;
mod chart;
mod field_figure;
mod figures;
mod graph_layer;
mod legend;
mod marks;
mod occupancy;
mod options;
mod palette;
mod panel;
mod png;
mod scale_bar;
mod scene_layer;
mod view;

pub use approach_figure::{ApproachFigure, approach_svg};
pub use atomic::write_atomically;
pub use candidates::Candidate;
pub use chart::{ChartFigure, Series, chart_svg};
pub use field_figure::{FieldFigure, GridFrame, PersonMark, field_svg};
pub use options::{DEFAULT_PIXELS_PER_METRE, FigureOptions, GRID_WIDTH, Layout, MAX_PANEL_PIXELS};
pub use png::{PngError, svg_to_png};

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

/// Fig. 2.12-style: one panel per layer of the graph, arranged by
/// [`FigureOptions::layout`] (the grid layout keeps the figure at most
/// [`GRID_WIDTH`] px wide). Each panel is titled `layer k` with the objects
/// removed in it (`chair1 removed`) and draws that layer's own strategy:
/// the cheapest feasible one ending in it, its whole path with its action
/// steps as labelled markers at `at`. The best strategy, the one whose
/// [`Strategy::id`] is `best` (as returned by
/// [`actgraph_planner::best_strategy`]), is drawn in the path colour in its
/// goal layer's panel, which is framed in that colour; other layers' own
/// strategies are drawn black. Removed objects are drawn dashed and faded,
/// action edges coloured by action, execution positions ringed.
pub fn plan_svg(
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    strategies: &[Strategy],
    best: Option<usize>,
    opts: &FigureOptions,
) -> String {
    figures::plan_svg(scene, world, graph, strategies, best, &[], opts)
}

/// [`plan_svg`] with model-based execution-position candidates: each drawn
/// in its layer's panel as a disc shaded by its reliability (white 0 to
/// dark purple 1), the chosen ones ringed, with legend rows for both.
pub fn plan_svg_with_candidates(
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    strategies: &[Strategy],
    best: Option<usize>,
    candidates: &[Candidate],
    opts: &FigureOptions,
) -> String {
    figures::plan_svg(scene, world, graph, strategies, best, candidates, opts)
}
