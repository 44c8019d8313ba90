//! The action graph over the scene: edges as thin lines grouped by kind
//! (action edges by action label), nodes as small dots by kind, execution
//! positions as rings, and a strategy's path drawn thick on top.

use crate::canvas::{PathData, Svg, Transform, num};
use crate::palette;
use crate::scene_layer::HALO;
use actgraph_builder::{ActionGraph, EdgeKind, NodeKind};
use actgraph_geometry::Point;
use actgraph_planner::Strategy;
use std::collections::BTreeMap;

/// Which layer a panel shows: `None` draws every layer on top of each other.
pub(crate) type LayerFilter = Option<u32>;

fn in_layer(filter: LayerFilter, layer: u32) -> bool {
    filter.is_none_or(|l| l == layer)
}

/// Ring radius (px) of execution positions and in-place actions.
pub(crate) fn ring_radius(t: &Transform) -> f64 {
    (0.12 * t.ppm()).clamp(4.5, 9.0)
}

/// Movement edges by kind (shortcuts below GVD edges), then action edges by
/// action label. An action edge between two places is a dashed line; an
/// action that keeps the robot in place is a ring in the action's colour.
pub(crate) fn draw_edges(svg: &mut Svg, g: &ActionGraph, filter: LayerFilter, t: &Transform) {
    let mut movement: BTreeMap<u8, PathData> = BTreeMap::new();
    let mut actions: BTreeMap<&str, (PathData, PathData)> = BTreeMap::new();
    let rank = |k: EdgeKind| match k {
        EdgeKind::Shortcut => 0u8,
        EdgeKind::Gvd => 1,
        EdgeKind::Link => 2,
        EdgeKind::Action | EdgeKind::Arrival => 3,
    };
    let ring = ring_radius(t);
    for e in &g.edges {
        let (Some(a), Some(b)) = (g.nodes.get(e.from as usize), g.nodes.get(e.to as usize)) else {
            continue;
        };
        // arrivals into a relation-only goal are bookkeeping, not a way to go
        if !in_layer(filter, a.layer) || e.kind == EdgeKind::Arrival {
            continue;
        }
        let (pa, pb) = (t.apply(&a.position), t.apply(&b.position));
        if e.kind == EdgeKind::Action {
            let entry = actions.entry(e.action.as_ref()).or_default();
            if (a.position - b.position).norm() > 1e-6 {
                entry.0.move_to(pa).line_to(pb);
            } else {
                entry.1.disc(pa, ring);
            }
        } else {
            if !in_layer(filter, b.layer) {
                continue;
            }
            movement.entry(rank(e.kind)).or_default().move_to(pa).line_to(pb);
        }
    }
    svg.open_group("class=\"edges\" fill=\"none\" stroke-linecap=\"round\"");
    for (r, d) in &movement {
        let kind = [EdgeKind::Shortcut, EdgeKind::Gvd, EdgeKind::Link][*r as usize];
        let (colour, width, dash) = palette::edge_style(kind);
        let dash = dash.map(|d| format!(" stroke-dasharray=\"{d}\"")).unwrap_or_default();
        svg.path(
            d,
            &format!(
                "class=\"edge-{}\" stroke=\"{colour}\" stroke-width=\"{}\"{dash}",
                palette::edge_kind_name(kind),
                num(width)
            ),
        );
    }
    for (action, (lines, rings)) in &actions {
        let colour = palette::action_color(action);
        let (_, width, dash) = palette::edge_style(EdgeKind::Action);
        let dash = dash.unwrap_or("5 2");
        svg.path(
            lines,
            &format!(
                "class=\"edge-action\" stroke=\"{colour}\" stroke-width=\"{}\" stroke-dasharray=\"{dash}\"",
                num(width)
            ),
        );
        svg.path(rings, &format!("class=\"edge-action\" stroke=\"{colour}\" stroke-width=\"2\""));
    }
    svg.close_group();
}

/// Radius (px) of a node dot of this kind.
pub(crate) fn node_radius(kind: NodeKind, t: &Transform) -> f64 {
    let small = (0.028 * t.ppm()).clamp(1.3, 2.4);
    match kind {
        NodeKind::Gvd => small,
        NodeKind::Corner => small * 0.85,
        NodeKind::Start | NodeKind::Goal | NodeKind::ActionPosition => small * 1.6,
    }
}

/// One `<circle>` per node of the layer (the only `<circle>` elements of a
/// figure), small kinds first so starts, goals and execution positions
/// stay on top.
pub(crate) fn draw_nodes(svg: &mut Svg, g: &ActionGraph, filter: LayerFilter, t: &Transform) {
    let rank = |k: NodeKind| match k {
        NodeKind::Corner => 0u8,
        NodeKind::Gvd => 1,
        NodeKind::ActionPosition => 2,
        NodeKind::Goal => 3,
        NodeKind::Start => 4,
    };
    let mut order: Vec<usize> = (0..g.nodes.len()).filter(|&i| in_layer(filter, g.nodes[i].layer)).collect();
    order.sort_by_key(|&i| (rank(g.nodes[i].kind), i));
    svg.open_group("class=\"nodes\"");
    for i in order {
        let n = &g.nodes[i];
        let r = node_radius(n.kind, t);
        let big = !matches!(n.kind, NodeKind::Gvd | NodeKind::Corner);
        let stroke = if big { " stroke=\"#ffffff\" stroke-width=\"0.8\"" } else { "" };
        svg.circle(
            t.apply(&n.position),
            r,
            &format!(
                "class=\"node node-{}\" fill=\"{}\"{stroke}",
                palette::node_kind_name(n.kind),
                palette::node_color(n.kind)
            ),
        );
    }
    svg.close_group();
}

/// A ring around every execution position (NodeKind::ActionPosition).
pub(crate) fn draw_execution_rings(svg: &mut Svg, g: &ActionGraph, filter: LayerFilter, t: &Transform) {
    let mut d = PathData::new();
    let r = ring_radius(t) + 2.5;
    for n in g.nodes.iter().filter(|n| n.kind == NodeKind::ActionPosition && in_layer(filter, n.layer)) {
        d.disc(t.apply(&n.position), r);
    }
    svg.path(
        &d,
        &format!(
            "class=\"execution-positions\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"",
            palette::node_color(NodeKind::ActionPosition)
        ),
    );
}

fn pt(xy: &[f64; 2]) -> Point {
    Point::new(xy[0], xy[1])
}

/// A diamond marker path.
pub(crate) fn diamond(d: &mut PathData, (x, y): (f64, f64), r: f64) {
    d.polygon(&[(x, y - r), (x + r, y), (x, y + r), (x - r, y)]);
}

/// The strategy's steps of the layer: movements as one thick line (with a
/// white casing), actions as a labelled diamond at `at`.
/// Draws `s`'s steps of the `filter` layer (every step for `None`) thick in
/// `colour` with a white casing; action steps as labelled diamonds.
pub(crate) fn draw_strategy(svg: &mut Svg, s: &Strategy, filter: LayerFilter, colour: &str, t: &Transform) {
    let mut d = PathData::new();
    let mut last: Option<[f64; 2]> = None;
    let mut actions = Vec::new();
    for step in s.steps.iter().filter(|s| in_layer(filter, s.layer)) {
        match (step.from, step.to, step.at) {
            (Some(a), Some(b), _) => {
                if last != Some(a) {
                    d.move_to(t.apply(&pt(&a)));
                }
                d.line_to(t.apply(&pt(&b)));
                last = Some(b);
            }
            (_, _, Some(at)) => {
                actions.push((at, step));
                last = None;
            }
            _ => {}
        }
    }
    svg.open_group(&format!("class=\"strategy\" data-strategy=\"{}\"", s.id));
    let base = "fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\"";
    svg.path(&d, &format!("{base} stroke=\"#ffffff\" stroke-width=\"7\" stroke-opacity=\"0.85\""));
    svg.path(&d, &format!("{base} stroke=\"{colour}\" stroke-width=\"3.5\""));
    let fs = (0.14 * t.ppm()).clamp(8.0, 11.0);
    let r = ring_radius(t) + 1.5;
    for (at, step) in actions {
        let p = t.apply(&pt(&at));
        let mut m = PathData::new();
        diamond(&mut m, p, r);
        let fill = palette::action_color(&step.action);
        svg.path(&m, &format!("fill=\"{fill}\" stroke=\"{colour}\" stroke-width=\"2\""));
        let label = match &step.target {
            Some(target) => format!("{} {target}", step.action),
            None => step.action.clone(),
        };
        svg.text(
            (p.0 + r + 3.0, p.1 - r),
            &label,
            &format!("font-size=\"{}\" font-weight=\"bold\" fill=\"{colour}\" {HALO}", num(fs)),
        );
    }
    svg.close_group();
}
