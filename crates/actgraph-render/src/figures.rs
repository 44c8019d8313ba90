//! The two figures: the action graph over the scene (Fig. 2.3(e) style)
//! and one panel per layer with the best strategy (Fig. 2.12 style).
//! Layout only; the drawing is in the layer modules.

use crate::candidates::Candidate;
use crate::canvas::{GAP, MARGIN, Svg, TITLE_HEIGHT, draw_title, fit_text};
use crate::legend::{self, Entry, LEGEND_WIDTH, Swatch, cost_text};
use crate::options::{FigureOptions, GRID_WIDTH, Layout};
use crate::palette;
use crate::panel::{Panel, defs, draw_panel};
use crate::scale_bar::{self, SCALE_HEIGHT};
use crate::view::{View, view};
use actgraph_builder::ActionGraph;
use actgraph_planner::Strategy;
use actgraph_scene::{Scene, WorldGeometry};

/// Height of a panel's title block in the layered figure (px).
const PANEL_HEADER: f64 = 36.0;
/// At most this many panels side by side.
const MAX_COLUMNS: usize = 3;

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
        strategy_steps: None,
        strategy_colour: palette::PATH,
        candidates: &[],
        execution_rings: false,
        emphasis: false,
    };
    draw_panel(&mut svg, scene, world, graph, &v, (MARGIN, map_top), &panel);
    scale_bar::draw_scale_bar(&mut svg, v.ppm, (MARGIN, map_top + v.height + 14.0));
    legend::draw_legend(&mut svg, &entries, (MARGIN + v.width + GAP, map_top));
    svg.finish()
}

/// The colour of a layer's own strategy when it is not the best one.
pub(crate) const OWN_STRATEGY: &str = "#111111";

/// The cheapest feasible strategy ending in `layer` (ties: the lower id).
fn own_strategy(strategies: &[Strategy], layer: u32) -> Option<&Strategy> {
    strategies.iter().filter(|s| s.layer == layer && s.feasible && s.cost.is_some_and(f64::is_finite)).min_by(
        |a, b| {
            a.cost.unwrap_or(f64::INFINITY).total_cmp(&b.cost.unwrap_or(f64::INFINITY)).then(a.id.cmp(&b.id))
        },
    )
}

/// Columns and view of the plan figure: in the grid layout the number of
/// columns (1 to 3) that gives the largest scale with the figure at most
/// [`GRID_WIDTH`] wide and not much taller than wide (more columns on a
/// tie); in the row layout every panel in one row at the asked scale.
fn arrange(v: View, panels: usize, layout: Layout) -> (usize, View) {
    let panels = panels.max(1);
    if layout == Layout::Row {
        return (panels, v);
    }
    let fixed = 2.0 * MARGIN + GAP + LEGEND_WIDTH;
    let scaled = |cols: usize| {
        let avail = (GRID_WIDTH - fixed - (cols - 1) as f64 * GAP) / cols as f64;
        let ppm = v.ppm.min(avail / v.area.width()).max(1.0);
        let rows = panels.div_ceil(cols) as f64;
        let height = rows * (PANEL_HEADER + v.area.height() * ppm) + (rows - 1.0) * GAP;
        (ppm, height)
    };
    let options: Vec<(usize, f64, f64)> =
        (1..=panels.min(MAX_COLUMNS)).map(|c| (c, scaled(c).0, scaled(c).1)).collect();
    let tall = 1.5 * GRID_WIDTH;
    let pick = options
        .iter()
        .filter(|o| o.2 <= tall)
        .max_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .or_else(|| options.iter().min_by(|a, b| a.2.total_cmp(&b.2)))
        .copied()
        .unwrap_or((1, v.ppm, 0.0));
    let ppm = pick.1;
    (pick.0, View { area: v.area, ppm, width: v.area.width() * ppm, height: v.area.height() * ppm })
}

/// Fig. 2.12 style: one panel per layer, each with the strategy ending in
/// it, and the model-based candidates of its layer.
pub(crate) fn plan_svg(
    scene: &Scene,
    world: &WorldGeometry,
    graph: &ActionGraph,
    strategies: &[Strategy],
    best: Option<usize>,
    candidates: &[Candidate],
    opts: &FigureOptions,
) -> String {
    let best_s = best.and_then(|id| strategies.iter().find(|s| s.id == id));
    type Shown<'g> = (u32, &'g [String], &'g [actgraph_builder::ReplacedObject]);
    let layers: Vec<Shown<'_>> = if graph.layers.is_empty() {
        vec![(0, &[][..], &[][..])]
    } else {
        graph.layers.iter().map(|l| (l.index, l.removed.as_slice(), l.replaced.as_slice())).collect()
    };
    let (cols, v) = arrange(view(scene, world, graph, opts), layers.len(), opts.layout);
    let mut entries = legend::legend_entries(scene, world, graph, best_s, true);
    let others = layers.iter().any(|(index, _, _)| {
        own_strategy(strategies, *index).is_some_and(|s| best_s.is_none_or(|b| b.id != s.id))
    });
    if others {
        entries
            .push(Entry { swatch: Swatch::Strategy(OWN_STRATEGY), text: "the layer's own strategy".into() });
    }
    if !candidates.is_empty() {
        entries.push(Entry { swatch: Swatch::Reliability, text: "candidate reliability 0\u{2013}1".into() });
        if candidates.iter().any(|c| c.chosen) {
            entries.push(Entry { swatch: Swatch::Chosen, text: "chosen candidate".into() });
        }
    }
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
    subtitle.push_str("; each panel: the cheapest strategy ending in its layer");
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
        let own = own_strategy(strategies, *index);
        let is_best_goal = best_s.is_some_and(|b| b.layer == *index);
        let shown = if is_best_goal { best_s } else { own };
        let sub = match shown {
            Some(s) if is_best_goal => format!("{} \u{b7} best", cost_text(s)),
            Some(s) => cost_text(s),
            None => match strategies.iter().find(|s| s.layer == *index) {
                Some(s) => cost_text(s),
                None => "no strategy ends here".to_string(),
            },
        };
        let sub_fill = if is_best_goal { palette::PATH } else { "#555555" };
        svg.text(
            (x, y + 29.0),
            &fit_text(&sub, v.width, 11.0),
            &format!("font-size=\"11\" fill=\"{sub_fill}\""),
        );
        let panel = Panel {
            filter: Some(*index),
            removed,
            replaced,
            strategy: shown,
            strategy_steps: None,
            strategy_colour: if is_best_goal { palette::PATH } else { OWN_STRATEGY },
            candidates,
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
                Object::new("chair1", "chair", Pose2::new(2.0, 1.5, 0.0), Shape::Circle(0.25)),
                Object::new("t&1", "table", Pose2::new(1.0, 2.4, 0.3), Shape::Box([0.8, 0.4])),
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
            task: Task { goal: Goal { position: Some(Point::new(3.5, 2.5)), ..Goal::default() } },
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
            action: action.to_string().into(),
            target: None,
            undirected: kind != EdgeKind::Action,
            reliability: None,
            objects: None,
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
            objects: Default::default(),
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
                        objects: Default::default(),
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
        let svg = plan_svg(&s, &w, &g, &st, Some(2), &[], &opts);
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
        assert_eq!(svg, plan_svg(&s, &w, &g, &st, Some(2), &[], &opts));
    }

    /// The `y` of each panel's `translate(x y)`, in order.
    fn panel_rows(svg: &str) -> Vec<String> {
        svg.lines()
            .filter(|l| l.starts_with("<g class=\"panel\""))
            .map(|l| l.split(' ').nth(3).unwrap_or("").to_string())
            .collect()
    }

    fn five_layers() -> (Scene, WorldGeometry, ActionGraph) {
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
        (s, w, g)
    }

    fn figure_width(svg: &str) -> f64 {
        let w = svg.split("width=\"").nth(1).and_then(|r| r.split('"').next()).unwrap();
        w.parse().unwrap()
    }

    #[test]
    fn grid_layout_fits_the_width_and_wraps() {
        let (s, w, g) = five_layers();
        let svg = plan_svg(&s, &w, &g, &[], None, &[], &FigureOptions::default());
        well_formed(&svg);
        let ys = panel_rows(&svg);
        assert_eq!(ys.len(), 5);
        // The small room fits two panels a row at the full scale.
        assert_eq!(ys[0], ys[1]);
        assert_ne!(ys[1], ys[2]);
        assert_eq!(ys[2], ys[3]);
        assert_ne!(ys[3], ys[4]);
        assert!(figure_width(&svg) <= GRID_WIDTH + 1e-9, "{}", figure_width(&svg));
        // A large scale is lowered to keep the width.
        let big = FigureOptions { pixels_per_metre: 400.0, ..Default::default() };
        let svg = plan_svg(&s, &w, &g, &[], None, &[], &big);
        assert!(figure_width(&svg) <= GRID_WIDTH + 1e-9, "{}", figure_width(&svg));
    }

    #[test]
    fn row_layout_puts_every_panel_in_one_row() {
        let (s, w, g) = five_layers();
        let opts = FigureOptions { layout: Layout::Row, ..Default::default() };
        let svg = plan_svg(&s, &w, &g, &[], None, &[], &opts);
        let ys = panel_rows(&svg);
        assert_eq!(ys.len(), 5);
        assert!(ys.iter().all(|y| *y == ys[0]));
        assert!(figure_width(&svg) > GRID_WIDTH);
    }

    #[test]
    fn each_panel_draws_its_own_strategy() {
        let s = scene();
        let w = WorldGeometry::new(&s, &WorldGeometrySettings::default());
        let g = graph();
        let mut st = strategies();
        // A feasible strategy ending in layer 0 (straight to the goal).
        st[0] = Strategy {
            id: 1,
            feasible: true,
            cost: Some(6.5),
            state_changes: vec![],
            steps: vec![Step {
                kind: actgraph_planner::StepKind::Movement,
                action: "movement".into(),
                from: Some([0.5, 0.5]),
                to: Some([3.5, 2.5]),
                at: None,
                target: None,
                cost: 6.5,
                layer: 0,
                reliability: None,
                reliability_cost: None,
                objects: Default::default(),
            }],
            layer: 0,
            collision_free: true,
        };
        let svg = plan_svg(&s, &w, &g, &st, Some(2), &[], &FigureOptions::default());
        well_formed(&svg);
        assert_eq!(svg.matches("class=\"strategy\" data-strategy=\"1\"").count(), 1);
        assert_eq!(svg.matches("class=\"strategy\" data-strategy=\"2\"").count(), 1);
        assert!(svg.contains(&format!("stroke=\"{OWN_STRATEGY}\" stroke-width=\"3.5\"")));
        assert!(svg.contains(&format!("stroke=\"{}\" stroke-width=\"3.5\"", palette::PATH)));
        assert!(svg.contains(">the layer&apos;s own strategy<"));
        // The best strategy's whole path is in its panel: its first step
        // (in layer 0) starts at the robot.
        let best = svg.split("data-strategy=\"2\"").nth(1).unwrap();
        assert!(best.contains("stroke-width=\"3.5\""));
        assert!(best.contains("remove_object chair1"));
    }

    #[test]
    fn candidates_are_shaded_in_their_layer() {
        let s = scene();
        let w = WorldGeometry::new(&s, &WorldGeometrySettings::default());
        let g = graph();
        let st = strategies();
        let c = |layer, x, reliability, chosen| Candidate { layer, position: [x, 1.0], reliability, chosen };
        let cands =
            [c(0, 1.0, 0.2, false), c(0, 1.5, 0.9, true), c(1, 2.5, 0.5, false), c(7, 0.0, 1.0, false)];
        let svg = plan_svg(&s, &w, &g, &st, Some(2), &cands, &FigureOptions::default());
        well_formed(&svg);
        assert!(svg.contains("class=\"candidates\" data-count=\"2\""));
        assert!(svg.contains("class=\"candidates\" data-count=\"1\""));
        assert!(svg.contains(&crate::candidates::shade(0.2)) && svg.contains(&crate::candidates::shade(0.9)));
        assert!(svg.contains(">candidate reliability 0\u{2013}1<") && svg.contains(">chosen candidate<"));
        // No candidates, no legend rows and no groups.
        let plain = plan_svg(&s, &w, &g, &st, Some(2), &[], &FigureOptions::default());
        assert!(!plain.contains("candidates") && !plain.contains("candidate,"));
    }

    #[test]
    fn big_scale_is_clamped() {
        let s = scene();
        let w = WorldGeometry::new(&s, &WorldGeometrySettings::default());
        let g = graph();
        let v = view(&s, &w, &g, &FigureOptions { pixels_per_metre: 10_000.0, ..Default::default() });
        assert!(v.width <= 2400.0 + 1e-9 && v.height <= 2400.0 + 1e-9);
        assert!(v.area.min.x < 0.0 && v.area.max.x > 4.0);
    }
}
