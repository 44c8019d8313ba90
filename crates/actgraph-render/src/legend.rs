//! The legend: which rows a figure needs (only what it shows, in a fixed
//! order) and the box drawing them.

use crate::canvas::{PathData, Svg, fit_text, num};
use crate::palette;
use crate::scene_layer::star;
use actgraph_builder::{ActionGraph, EdgeKind, NodeKind};
use actgraph_planner::Strategy;
use actgraph_scene::{Scene, WorldGeometry};

/// How a legend entry is drawn.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Swatch {
    /// A node dot of a colour and radius.
    Dot(&'static str, f64),
    /// A line: colour, width, dash pattern.
    Line(&'static str, f64, Option<&'static str>),
    /// A filled area: fill, stroke, fill opacity, dashed outline.
    Area(&'static str, &'static str, f64, bool),
    /// A ring of a colour.
    Ring(&'static str),
    /// The goal star.
    Star,
    /// The start footprint.
    Footprint,
    /// The highlighted path.
    Path,
    /// An action marker of a colour.
    Diamond(&'static str),
    /// A person of a colour (disc with a facing arrow).
    Person(&'static str),
    /// A cross of a colour (a minimum, a destination).
    Cross(&'static str),
    /// The robot (ring with a heading line).
    Robot,
    /// Model-based candidates, shaded by reliability (low to high).
    Reliability,
    /// The chosen candidate.
    Chosen,
    /// A line of a colour drawn with a white casing (a layer's own strategy).
    Strategy(&'static str),
}

/// One legend row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    /// The swatch.
    pub(crate) swatch: Swatch,
    /// The text (escaped when written).
    pub(crate) text: String,
}

/// Legend layout constants (px).
pub(crate) const LEGEND_WIDTH: f64 = 215.0;
const ROW: f64 = 17.0;
const PAD: f64 = 8.0;
const HEADING: f64 = 20.0;
const FONT: f64 = 11.0;

/// Heights of a legend with `rows` entries.
pub(crate) fn legend_height(rows: usize) -> f64 {
    PAD + HEADING + rows as f64 * ROW + PAD
}

/// The text cut to fit a legend row.
fn fit(text: &str) -> String {
    fit_text(text, LEGEND_WIDTH - 2.0 * PAD - 34.0, FONT)
}

fn swatch(svg: &mut Svg, s: &Swatch, (x, y): (f64, f64)) {
    // The swatch spans x .. x + 24, centred on y.
    let c = (x + 12.0, y);
    match s {
        Swatch::Dot(colour, r) => {
            // A path disc, so legend dots are not counted as graph nodes.
            let mut d = PathData::new();
            d.disc(c, *r);
            svg.path(&d, &format!("fill=\"{colour}\""));
        }
        Swatch::Line(colour, w, dash) => {
            let dash = dash.map(|d| format!(" stroke-dasharray=\"{d}\"")).unwrap_or_default();
            svg.line(
                (x, y),
                (x + 24.0, y),
                &format!("stroke=\"{colour}\" stroke-width=\"{}\"{dash}", num(w.max(1.0))),
            );
        }
        Swatch::Area(fill, stroke, opacity, dashed) => {
            let dash = if *dashed { " stroke-dasharray=\"4 3\"" } else { "" };
            svg.rect(
                (x + 2.0, y - 5.5),
                (20.0, 11.0),
                &format!(
                    "fill=\"{fill}\" fill-opacity=\"{}\" stroke=\"{stroke}\" stroke-width=\"1.2\"{dash}",
                    num(*opacity)
                ),
            );
        }
        Swatch::Ring(colour) => {
            let mut d = PathData::new();
            d.disc(c, 5.5);
            svg.path(&d, &format!("fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.8\""));
        }
        Swatch::Star => {
            let mut d = PathData::new();
            star(&mut d, c, 7.0);
            svg.path(&d, &format!("fill=\"{}\" stroke=\"#7a5a00\" stroke-width=\"1\"", palette::GOAL));
        }
        Swatch::Footprint => {
            let mut d = PathData::new();
            d.disc(c, 6.0);
            let g = palette::START;
            svg.path(&d, &format!("fill=\"{g}\" fill-opacity=\"0.18\" stroke=\"{g}\" stroke-width=\"2\""));
            svg.line(
                c,
                (c.0 + 10.0, c.1),
                &format!("stroke=\"{g}\" stroke-width=\"2\" stroke-linecap=\"round\""),
            );
        }
        Swatch::Path => {
            svg.line(
                (x, y),
                (x + 24.0, y),
                &format!("stroke=\"{}\" stroke-width=\"3.5\" stroke-linecap=\"round\"", palette::PATH),
            );
        }
        Swatch::Diamond(colour) => {
            let mut d = PathData::new();
            crate::graph_layer::diamond(&mut d, c, 6.0);
            svg.path(&d, &format!("fill=\"{colour}\" stroke=\"{}\" stroke-width=\"1.5\"", palette::PATH));
        }
        Swatch::Person(colour) => {
            crate::marks::draw_person(svg, (x + 8.0, y), 0.0, 5.0, 14.0, colour, "");
        }
        Swatch::Cross(colour) => crate::marks::draw_cross(svg, c, 5.0, colour),
        Swatch::Robot => crate::marks::draw_robot(svg, (x + 8.0, y), 0.0, 6.0),
        Swatch::Reliability => {
            for (k, r) in [0.0, 0.5, 1.0].into_iter().enumerate() {
                crate::candidates::draw_candidate(svg, (x + 3.0 + 9.0 * k as f64, y), r, false);
            }
        }
        Swatch::Chosen => crate::candidates::draw_candidate(svg, c, 1.0, true),
        Swatch::Strategy(colour) => {
            svg.line((x, y), (x + 24.0, y), "stroke=\"#ffffff\" stroke-width=\"6\" stroke-linecap=\"round\"");
            svg.line(
                (x, y),
                (x + 24.0, y),
                &format!("stroke=\"{colour}\" stroke-width=\"3\" stroke-linecap=\"round\""),
            );
        }
    }
}

/// Draws the legend with its top-left corner at `(x, y)`.
pub(crate) fn draw_legend(svg: &mut Svg, entries: &[Entry], (x, y): (f64, f64)) {
    let h = legend_height(entries.len());
    svg.open_group("class=\"legend\"");
    svg.rect((x, y), (LEGEND_WIDTH, h), "fill=\"#ffffff\" stroke=\"#bbbbbb\" stroke-width=\"1\" rx=\"3\"");
    svg.text(
        (x + PAD, y + PAD + 11.0),
        "Legend",
        &format!("font-size=\"12\" font-weight=\"bold\" fill=\"{}\"", palette::TEXT),
    );
    for (i, e) in entries.iter().enumerate() {
        let cy = y + PAD + HEADING + (i as f64 + 0.5) * ROW;
        swatch(svg, &e.swatch, (x + PAD, cy));
        svg.text(
            (x + PAD + 32.0, cy + 0.36 * FONT),
            &fit(&e.text),
            &format!("font-size=\"{}\" fill=\"{}\"", num(FONT), palette::TEXT),
        );
    }
    svg.close_group();
}

/// `strategy k: cost c` or `strategy k: infeasible`.
pub(crate) fn cost_text(s: &Strategy) -> String {
    match s.cost {
        Some(c) if s.feasible => format!("strategy {}: cost {}", s.id, num(c)),
        _ => format!("strategy {}: infeasible", s.id),
    }
}

/// Legend rows for what the figure shows, in a fixed order.
pub(crate) fn legend_entries(
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    highlight: Option<&Strategy>,
    layered: bool,
) -> Vec<Entry> {
    let mut out = Vec::new();
    let mut push = |swatch: Swatch, text: &str| out.push(Entry { swatch, text: text.to_string() });
    let mut labels: Vec<&str> = Vec::new();
    for o in &scene.objects {
        if !labels.contains(&o.label.as_str()) {
            labels.push(&o.label);
        }
    }
    for l in labels {
        let c = palette::label_color(l);
        push(Swatch::Area(c, c, 0.55, false), l);
    }
    let set = world.initial();
    let counts = set.grid().map(|g| g.grid().counts());
    let plain = set.obstacles().any(|o| o.kind == actgraph_geometry::ObstacleKind::Polygon);
    if plain || counts.is_some_and(|c| c.1 > 0) {
        push(Swatch::Area(palette::OBSTACLE, palette::OBSTACLE, 1.0, false), "obstacle / occupied");
    }
    if counts.is_some_and(|c| c.2 > 0) {
        push(Swatch::Area(palette::UNKNOWN, palette::UNKNOWN, 1.0, false), "unknown (map)");
    }
    if set.bounds().is_some() {
        if world.has_virtual_bounds() {
            push(Swatch::Line(palette::WALL, 1.0, Some("6 4")), "virtual bounds");
        } else {
            push(Swatch::Line(palette::WALL, 3.0, None), "wall");
        }
    }
    if layered && graph.layers.iter().any(|l| !l.removed.is_empty()) {
        push(Swatch::Area("#999999", "#777777", 0.12, true), "removed in this layer");
    }
    for kind in [EdgeKind::Gvd, EdgeKind::Shortcut, EdgeKind::Link] {
        if graph.edges.iter().any(|e| e.kind == kind) {
            let (c, w, d) = palette::edge_style(kind);
            let text = match kind {
                EdgeKind::Gvd => "GVD edge",
                EdgeKind::Shortcut => "Delaunay shortcut",
                _ => "link (start / goal)",
            };
            push(Swatch::Line(c, w, d), text);
        }
    }
    let mut actions: Vec<&str> =
        graph.edges.iter().filter(|e| e.kind == EdgeKind::Action).map(|e| e.action.as_ref()).collect();
    actions.sort_unstable();
    actions.dedup();
    for a in actions {
        push(Swatch::Line(palette::action_color(a), 2.0, Some("5 2")), &format!("action: {a}"));
    }
    for (kind, text) in [(NodeKind::Gvd, "GVD node"), (NodeKind::Corner, "corner node")] {
        if graph.nodes.iter().any(|n| n.kind == kind) {
            push(Swatch::Dot(palette::node_color(kind), 2.5), text);
        }
    }
    if graph.nodes.iter().any(|n| n.kind == NodeKind::ActionPosition) {
        let c = palette::node_color(NodeKind::ActionPosition);
        if layered {
            push(Swatch::Ring(c), "execution position");
        } else {
            push(Swatch::Dot(c, 3.5), "execution position");
        }
    }
    push(Swatch::Footprint, "start (footprint)");
    if scene.task.goal.position.is_some() {
        push(Swatch::Star, "goal");
    }
    if let Some(s) = highlight {
        push(Swatch::Path, &format!("plan (strategy {})", s.id));
        if let Some(step) = s.steps.iter().find(|st| st.at.is_some()) {
            push(Swatch::Diamond(palette::action_color(&step.action)), "action step of the plan");
        }
    }
    out
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_legend_text_is_cut() {
        let s = fit(&"x".repeat(200));
        assert!(s.chars().count() < 40 && s.ends_with('\u{2026}'));
        assert_eq!(fit("chair"), "chair");
    }
}
