//! The two figures: the action graph over the scene (Fig. 2.3(e) style)
//! and one panel per layer with the best strategy (Fig. 2.12 style).
//! Layout only; the drawing is in the layer modules.

use crate::canvas::{Svg, fit_text};
use crate::legend::{self, LEGEND_WIDTH, cost_text};
use crate::options::FigureOptions;
use crate::palette;
use crate::panel::{Panel, defs, draw_panel};
use crate::scale_bar::{self, SCALE_HEIGHT};
use crate::view::view;
use actgraph_builder::ActionGraph;
use actgraph_planner::Strategy;
use actgraph_scene::{Scene, WorldGeometry};

/// Outer margin (px).
const MARGIN: f64 = 16.0;
/// Gap between panels and between the panels and the legend (px).
const GAP: f64 = 18.0;
/// Height of the figure title block (px).
const TITLE_HEIGHT: f64 = 42.0;
/// Height of a panel's title block in the layered figure (px).
const PANEL_HEADER: f64 = 36.0;
/// At most this many panels side by side.
const MAX_COLUMNS: usize = 3;

/// The figure title and a grey subtitle line.
fn draw_title(svg: &mut Svg, title: &str, subtitle: &str, max_width: f64) {
    svg.text(
        (MARGIN, MARGIN + 14.0),
        &fit_text(title, max_width, 16.0),
        &format!("font-size=\"16\" font-weight=\"bold\" fill=\"{}\"", palette::TEXT),
    );
    svg.text(
        (MARGIN, MARGIN + 31.0),
        &fit_text(subtitle, max_width, 11.0),
        "font-size=\"11\" fill=\"#555555\"",
    );
}

/// Fig. 2.3(e) style: all layers of the graph over the scene in one panel.
pub(crate) fn graph_svg(
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    highlight: Option<&Strategy>,
    opts: &FigureOptions,
) -> String {
    let v = view(scene, world, graph, opts);
    let entries = legend::legend_entries(scene, world, graph, highlight, false);
    let map_top = MARGIN + TITLE_HEIGHT;
    let legend_h = legend::legend_height(entries.len());
    let width = MARGIN + v.width + GAP + LEGEND_WIDTH + MARGIN;
    let height = (map_top + v.height + SCALE_HEIGHT).max(map_top + legend_h) + MARGIN;
    let mut svg = Svg::new(width, height);
    defs(&mut svg, world, &v);
    let title = opts.title.clone().unwrap_or_else(|| format!("{} \u{2014} action graph", scene.name));
    let mut subtitle = format!(
        "{} nodes, {} edges, {} layer{}",
        graph.nodes.len(),
        graph.edges.len(),
        graph.layers.len(),
        if graph.layers.len() == 1 { "" } else { "s" }
    );
    if let Some(s) = highlight {
        subtitle.push_str(&format!("; highlighted {}", cost_text(s)));
    }
    draw_title(&mut svg, &title, &subtitle, width - 2.0 * MARGIN);
    let panel = Panel {
        filter: None,
        removed: &[],
        replaced: &[],
        strategy: highlight,
        execution_rings: false,
        emphasis: false,
    };
    draw_panel(&mut svg, scene, world, graph, &v, (MARGIN, map_top), &panel);
    scale_bar::draw_scale_bar(&mut svg, v.ppm, (MARGIN, map_top + v.height + 14.0));
    legend::draw_legend(&mut svg, &entries, (MARGIN + v.width + GAP, map_top));
    svg.finish()
}

/// Fig. 2.12 style: one panel per layer, rows of at most three.
pub(crate) fn plan_svg(
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    strategies: &[Strategy],
    best: Option<usize>,
    opts: &FigureOptions,
) -> String {
    let v = view(scene, world, graph, opts);
    let best_s = best.and_then(|id| strategies.iter().find(|s| s.id == id));
    let entries = legend::legend_entries(scene, world, graph, best_s, true);
    type Shown<'g> = (u32, &'g [String], &'g [actgraph_builder::ReplacedObject]);
    let layers: Vec<Shown<'_>> = if graph.layers.is_empty() {
        vec![(0, &[][..], &[][..])]
    } else {
        graph.layers.iter().map(|l| (l.index, l.removed.as_slice(), l.replaced.as_slice())).collect()
    };
    let cols = layers.len().clamp(1, MAX_COLUMNS);
    let rows = layers.len().div_ceil(cols);
    let cell_h = PANEL_HEADER + v.height;
    let grid_w = cols as f64 * v.width + (cols - 1) as f64 * GAP;
    let grid_h = rows as f64 * cell_h + (rows - 1) as f64 * GAP;
    let top = MARGIN + TITLE_HEIGHT;
    let legend_h = legend::legend_height(entries.len());
    let width = MARGIN + grid_w + GAP + LEGEND_WIDTH + MARGIN;
    let height = (top + grid_h + SCALE_HEIGHT).max(top + legend_h) + MARGIN;
    let mut svg = Svg::new(width, height);
    defs(&mut svg, world, &v);

    let title = opts.title.clone().unwrap_or_else(|| format!("{} \u{2014} strategies per layer", scene.name));
    let feasible = strategies.iter().filter(|s| s.feasible).count();
    let mut subtitle = format!("{} strategies, {feasible} feasible", strategies.len());
    match best_s {
        Some(s) => subtitle.push_str(&format!("; best {}", cost_text(s))),
        None => subtitle.push_str("; no best strategy"),
    }
    draw_title(&mut svg, &title, &subtitle, width - 2.0 * MARGIN);

    for (i, (index, removed, replaced)) in layers.iter().enumerate() {
        let (col, row) = (i % cols, i / cols);
        let x = MARGIN + col as f64 * (v.width + GAP);
        let y = top + row as f64 * (cell_h + GAP);
        let mut head = format!("layer {index}");
        let mut r: Vec<String> = removed.iter().map(|r| format!("{r} removed")).collect();
        r.extend(replaced.iter().map(|o| match &o.state {
            Some(s) => format!("{} {s}", o.id),
            None => format!("{} moved", o.id),
        }));
        if !r.is_empty() {
            head.push_str(&format!(" \u{2014} {}", r.join(", ")));
        }
        svg.text(
            (x, y + 14.0),
            &fit_text(&head, v.width, 13.0),
            &format!("font-size=\"13\" font-weight=\"bold\" fill=\"{}\"", palette::TEXT),
        );
        let here: Vec<&Strategy> = strategies.iter().filter(|s| s.layer == *index).collect();
        let is_best_goal = best_s.is_some_and(|b| b.layer == *index);
        let mut sub: Vec<String> = here.iter().map(|s| cost_text(s)).collect();
        if is_best_goal {
            sub.push("best".to_string());
        }
        let sub_fill = if is_best_goal { palette::PATH } else { "#555555" };
        svg.text(
            (x, y + 29.0),
            &fit_text(&sub.join(" \u{b7} "), v.width, 11.0),
            &format!("font-size=\"11\" fill=\"{sub_fill}\""),
        );
        let panel = Panel {
            filter: Some(*index),
            removed,
            replaced,
            strategy: best_s,
            execution_rings: true,
            emphasis: is_best_goal,
        };
        draw_panel(&mut svg, scene, world, graph, &v, (x, y + PANEL_HEADER), &panel);
    }
    scale_bar::draw_scale_bar(&mut svg, v.ppm, (MARGIN, top + grid_h + 14.0));
    legend::draw_legend(&mut svg, &entries, (MARGIN + grid_w + GAP, top));
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_builder::{Edge, EdgeKind, Layer, Node, NodeKind};
    use actgraph_geometry::{Aabb, Point};
    use actgraph_geometry::{Footprint, Pose2, Shape};
    use actgraph_planner::Step;
    use actgraph_scene::{Goal, Object, Robot, Task, WorldGeometrySettings};
    use std::path::PathBuf;

    fn scene() -> Scene {
        Scene {
            name: "tiny <room>".into(),
            source: PathBuf::from("<inline>"),
            bounds: Some(Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 3.0))),
            occupancy: None,
            obstacles: vec![vec![Point::new(3.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 0.5)]],
            objects: vec![
                Object {
                    id: "chair1".into(),
                    label: "chair".into(),
                    pose: Pose2::new(2.0, 1.5, 0.0),
                    shape: Shape::Circle(0.25),
                },
                Object {
                    id: "t&1".into(),
                    label: "table".into(),
                    pose: Pose2::new(1.0, 2.4, 0.3),
                    shape: Shape::Box([0.8, 0.4]),
                },
            ],
            relations: vec![],
            robot: Robot {
                name: "r".into(),
                pose: Pose2::new(0.5, 0.5, 0.0),
                footprint: Footprint::circle(0.2).unwrap(),
                subsystems: vec![],
                holding: None,
            },
            knowledge: None,
            task: Task { goal: Goal { position: Some(Point::new(3.5, 2.5)), relations: vec![] } },
            hri: None,
            limits: Default::default(),
        }
    }

    fn node(x: f64, y: f64, layer: u32, kind: NodeKind) -> Node {
        Node { position: Point::new(x, y), layer, kind, collides: false }
    }

    fn edge(from: u32, to: u32, kind: EdgeKind, action: &str) -> Edge {
        Edge {
            from,
            to,
            cost: 1.0,
            kind,
            action: action.into(),
            target: None,
            undirected: kind != EdgeKind::Action,
            reliability: None,
        }
    }

    /// Two layers: in layer 1 chair1 is gone.
    fn graph() -> ActionGraph {
        let stats = Default::default();
        ActionGraph {
            layers: vec![
                Layer {
                    index: 0,
                    removed: vec![],
                    goal: Some(2),
                    movement: stats,
                    actions: vec![],
                    replaced: vec![],
                },
                Layer {
                    index: 1,
                    removed: vec!["chair1".into()],
                    goal: Some(5),
                    movement: stats,
                    actions: vec![],
                    replaced: Vec::new(),
                },
            ],
            nodes: vec![
                node(0.5, 0.5, 0, NodeKind::Start),
                node(1.5, 1.0, 0, NodeKind::ActionPosition),
                node(3.5, 2.5, 0, NodeKind::Goal),
                node(1.5, 1.0, 1, NodeKind::Gvd),
                node(2.0, 1.6, 1, NodeKind::Corner),
                node(3.5, 2.5, 1, NodeKind::Goal),
            ],
            edges: vec![
                edge(0, 1, EdgeKind::Link, "movement"),
                edge(1, 2, EdgeKind::Gvd, "movement"),
                edge(1, 3, EdgeKind::Action, "remove_object"),
                edge(3, 4, EdgeKind::Shortcut, "movement"),
                edge(4, 5, EdgeKind::Link, "movement"),
            ],
            start: 0,
        }
    }

    fn strategies() -> Vec<Strategy> {
        let mv = |a: [f64; 2], b: [f64; 2], layer| Step {
            kind: actgraph_planner::StepKind::Movement,
            action: "movement".into(),
            from: Some(a),
            to: Some(b),
            at: None,
            target: None,
            cost: 1.0,
            layer,
            reliability: None,
            reliability_cost: None,
        };
        vec![
            Strategy {
                id: 1,
                feasible: false,
                cost: None,
                state_changes: vec![],
                steps: vec![],
                layer: 0,
                collision_free: true,
            },
            Strategy {
                id: 2,
                feasible: true,
                cost: Some(4.2),
                state_changes: vec!["chair1 removed".into()],
                steps: vec![
                    mv([0.5, 0.5], [1.5, 1.0], 0),
                    Step {
                        kind: actgraph_planner::StepKind::Action,
                        action: "remove_object".into(),
                        from: None,
                        to: None,
                        at: Some([1.5, 1.0]),
                        target: Some("chair1".into()),
                        cost: 2.0,
                        layer: 0,
                        reliability: None,
                        reliability_cost: None,
                    },
                    mv([1.5, 1.0], [2.0, 1.6], 1),
                    mv([2.0, 1.6], [3.5, 2.5], 1),
                ],
                layer: 1,
                collision_free: true,
            },
        ]
    }

    fn well_formed(svg: &str) {
        assert!(svg.starts_with("<svg "), "{}", &svg[..60]);
        assert!(svg.ends_with("</svg>\n"));
        assert_eq!(svg.matches("<g").count(), svg.matches("</g>").count());
        assert!(!svg.contains("NaN") && !svg.contains("=\"inf"));
    }

    #[test]
    fn graph_figure_has_a_dot_per_node_and_escapes_text() {
        let s = scene();
        let w = WorldGeometry::new(&s, &WorldGeometrySettings::default());
        let g = graph();
        let st = strategies();
        let svg = graph_svg(&s, &w, &g, Some(&st[1]), &FigureOptions::default());
        well_formed(&svg);
        assert_eq!(svg.matches("<circle").count(), g.nodes.len());
        assert!(svg.contains("tiny &lt;room&gt;"));
        assert!(svg.contains(">t&amp;1<"));
        assert!(svg.contains("remove_object chair1"));
        assert!(svg.contains("1 m"));
    }

    #[test]
    fn plan_figure_has_a_panel_per_layer() {
        let s = scene();
        let w = WorldGeometry::new(&s, &WorldGeometrySettings::default());
        let g = graph();
        let st = strategies();
        let opts = FigureOptions { title: Some("Fig".into()), ..Default::default() };
        let svg = plan_svg(&s, &w, &g, &st, Some(2), &opts);
        well_formed(&svg);
        assert_eq!(svg.matches("class=\"panel\"").count(), 2);
        assert_eq!(svg.matches("<circle").count(), g.nodes.len());
        assert!(svg.contains(">layer 0<"));
        assert!(svg.contains("layer 1 \u{2014} chair1 removed"));
        assert!(svg.contains("strategy 2: cost 4.20"));
        assert!(svg.contains("strategy 1: infeasible"));
        assert!(svg.contains("stroke-dasharray=\"4 3\""), "removed chair is dashed");
        assert!(svg.contains("class=\"execution-positions\""));
        // Deterministic.
        assert_eq!(svg, plan_svg(&s, &w, &g, &st, Some(2), &opts));
    }

    #[test]
    fn panels_wrap_after_three() {
        let s = scene();
        let w = WorldGeometry::new(&s, &WorldGeometrySettings::default());
        let mut s = s;
        s.robot.footprint = Footprint::new(Shape::Box([0.4, 0.3])).unwrap();
        let mut g = graph();
        for k in 2..5 {
            g.layers.push(Layer {
                index: k,
                removed: vec![],
                goal: None,
                movement: Default::default(),
                actions: vec![],
                replaced: Vec::new(),
            });
        }
        let svg = plan_svg(&s, &w, &g, &[], None, &FigureOptions::default());
        well_formed(&svg);
        let ys: Vec<&str> = svg
            .lines()
            .filter(|l| l.starts_with("<g class=\"panel\""))
            .map(|l| l.split(' ').nth(3).unwrap_or(""))
            .collect();
        assert_eq!(ys.len(), 5);
        assert_eq!(ys[0], ys[2]);
        assert_ne!(ys[2], ys[3]);
        assert_eq!(ys[3], ys[4]);
    }

    #[test]
    fn big_scale_is_clamped() {
        let s = scene();
        let w = WorldGeometry::new(&s, &WorldGeometrySettings::default());
        let g = graph();
        let v = view(&s, &w, &g, &FigureOptions { pixels_per_metre: 10_000.0, title: None });
        assert!(v.width <= 2400.0 + 1e-9 && v.height <= 2400.0 + 1e-9);
        assert!(v.area.min.x < 0.0 && v.area.max.x > 4.0);
    }
}
