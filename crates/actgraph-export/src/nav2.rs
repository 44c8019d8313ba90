//! Nav2 Route Server graphs: the action graph, or one strategy's route, as
//! the GeoJSON `FeatureCollection` that nav2_route's `GeoJsonGraphFileLoader`
//! reads.
//!
//! * Nodes are `Point` features: `properties.id` (the node's index in the
//!   [`ActionGraph`], so ids are stable across runs: the build is
//!   deterministic), `frame` (`map`, REP 105) and `metadata` (`layer`,
//!   `kind`, and `start` / `goal` on those nodes). With the best strategy's
//!   sight lines ([`route_graph_with`]) its bends that are no graph node
//!   follow, ids from the graph's node count on, `kind` = `bend`.
//! * Edges are `LineString` features in the direction of travel:
//!   `properties.id`, `startid`, `endid`, `cost` and `metadata`. A movement
//!   edge of the action graph is undirected and becomes two edges, ids
//!   `2 e` and `2 e + 1` (`e` = its index); an action edge is one edge,
//!   id `2 e`, whose `operations` hold one operation named after the action
//!   (`type` = the label, `trigger` = `ON_ENTER`, `metadata` = target,
//!   influenced object, layer from and to, expected cost), the way Nav2's
//!   sample graph carries `open_door`. Action and arrival edges are not
//!   `overridable` (their cost is not a distance an edge scorer may
//!   replace); movement edges are.
//!
//! Coordinates are metres in the scene's map frame (REP 103: x forward,
//! y left); costs are the action graph's (metres for movement, the
//! knowledge's cost for actions), rounded to micrometres.

use crate::ExportError;
use actgraph_builder::{ActionGraph, EdgeKind, NodeKind};
use actgraph_planner::{StepKind, Strategy};
use serde_json::{Map, Value, json};

/// The frame every node is in (REP 105's global frame).
pub const FRAME: &str = "map";

/// The operation trigger of action edges: the action is executed on
/// entering the edge, at its start node.
pub const TRIGGER: &str = "ON_ENTER";

fn r6(v: f64) -> f64 {
    actgraph_planner::strategy::round6(v)
}

fn node_kind(k: NodeKind) -> &'static str {
    match k {
        NodeKind::Gvd => "gvd",
        NodeKind::Corner => "corner",
        NodeKind::Start => "start",
        NodeKind::Goal => "goal",
        NodeKind::ActionPosition => "action_position",
    }
}

fn edge_kind(k: EdgeKind) -> &'static str {
    match k {
        EdgeKind::Gvd => "gvd",
        EdgeKind::Shortcut => "shortcut",
        EdgeKind::Link => "link",
        EdgeKind::Action => "action",
        EdgeKind::Arrival => "arrival",
    }
}

fn point_feature(id: usize, at: [f64; 2], metadata: Map<String, Value>) -> Value {
    json!({
        "type": "Feature",
        "geometry": {"type": "Point", "coordinates": [r6(at[0]), r6(at[1])]},
        "properties": {"id": id, "frame": FRAME, "metadata": metadata},
    })
}

struct EdgeOut {
    id: usize,
    from: (usize, [f64; 2]),
    to: (usize, [f64; 2]),
    cost: f64,
    overridable: bool,
    metadata: Map<String, Value>,
    operation: Option<(String, Map<String, Value>)>,
}

fn edge_feature(e: EdgeOut) -> Value {
    let mut props = json!({
        "id": e.id,
        "startid": e.from.0,
        "endid": e.to.0,
        "cost": r6(e.cost),
        "overridable": e.overridable,
        "metadata": e.metadata,
    });
    if let Some((label, metadata)) = e.operation {
        props["operations"] =
            json!({label.clone(): {"type": label, "trigger": TRIGGER, "metadata": metadata}});
    }
    let (a, b) = (e.from.1, e.to.1);
    json!({
        "type": "Feature",
        "geometry": {"type": "LineString", "coordinates": [[r6(a[0]), r6(a[1])], [r6(b[0]), r6(b[1])]]},
        "properties": props,
    })
}

/// The metadata of an action's operation: target, influenced object (when
/// it has one), layers from and to, expected cost.
fn operation_metadata(
    target: Option<&str>,
    influenced: Option<&str>,
    from: u32,
    to: u32,
    cost: f64,
) -> Map<String, Value> {
    let mut m = Map::new();
    if let Some(t) = target {
        m.insert("target".into(), json!(t));
    }
    if let Some(i) = influenced {
        m.insert("influenced".into(), json!(i));
    }
    m.insert("layer_from".into(), json!(from));
    m.insert("layer_to".into(), json!(to));
    m.insert("cost".into(), json!(r6(cost)));
    m
}

/// The influenced object of `action` on `target` associated in `layer`.
fn influenced_of<'g>(g: &'g ActionGraph, layer: u32, action: &str, target: Option<&str>) -> Option<&'g str> {
    let l = g.layers.iter().find(|l| l.index == layer)?;
    l.actions
        .iter()
        .find(|a| a.action == action && Some(a.target.as_str()) == target)
        .and_then(|a| a.influenced.as_deref())
}

/// Writes a feature collection with one feature per line (readable, and
/// diffs of two exports stay small).
fn collection(name: &str, features: &[Value]) -> String {
    let mut out = String::from("{\n\"type\": \"FeatureCollection\",\n");
    out.push_str(&format!("\"name\": {},\n\"features\": [\n", json!(name)));
    for (i, f) in features.iter().enumerate() {
        out.push_str(&f.to_string());
        out.push_str(if i + 1 < features.len() { ",\n" } else { "\n" });
    }
    out.push_str("]\n}\n");
    out
}

/// The whole action graph as a Nav2 route graph: every layer's movement
/// graph, the action edges with their operations, the arrival edges into
/// relation-only goals. `name` is the collection's name (the scene's).
pub fn route_graph(g: &ActionGraph, name: &str) -> String {
    route_graph_with(g, name, None)
}

/// The node of `layer` at `at` (a plan's rounded position), if any.
fn node_at(g: &ActionGraph, layer: u32, at: [f64; 2]) -> Option<u32> {
    g.nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| {
            n.layer == layer && (n.position.x - at[0]).abs() < 1e-5 && (n.position.y - at[1]).abs() < 1e-5
        })
        .map(|(i, _)| i as u32)
        .next()
}

/// A plan's bend that is no graph node: its position and layer.
type Bend = ([f64; 2], u32);

/// A sight line: export node ids from and to, length, layer.
type SightLine = (usize, usize, f64, u32);

/// The straight movement steps of `strategy` as sight lines between export
/// nodes (ids: a graph node's index, or after the graph's nodes a bend of
/// the plan that is no graph node: the planner pulls runs taut off the
/// nodes), with those bends (position, layer). After the any-angle search,
/// the shortening and the pulling they join points that the graph's edges
/// do not (each swept collision-free by the planner).
fn sight_lines(g: &ActionGraph, strategy: &Strategy) -> (Vec<Bend>, Vec<SightLine>) {
    let mut bends: Vec<Bend> = Vec::new();
    let mut end = |at: [f64; 2], layer: u32| -> (usize, [f64; 2]) {
        if let Some(n) = node_at(g, layer, at) {
            let p = g.nodes[n as usize].position;
            return (n as usize, [p.x, p.y]);
        }
        let k = bends.iter().position(|b| *b == (at, layer)).unwrap_or_else(|| {
            bends.push((at, layer));
            bends.len() - 1
        });
        (g.nodes.len() + k, at)
    };
    let mut lines = Vec::new();
    for st in strategy.steps.iter().filter(|st| st.kind == StepKind::Movement) {
        let (Some(from), Some(to)) = (st.from, st.to) else { continue };
        let ((a, pa), (b, pb)) = (end(from, st.layer), end(to, st.layer));
        let length = ((pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2)).sqrt();
        if a != b {
            lines.push((a, b, length, st.layer));
        }
    }
    (bends, lines)
}

/// [`route_graph`] with the best strategy's straight movement steps added
/// as edges of kind `sight_line` (ids after the graph's, both directions):
/// a route planner on the export then finds routes as short as `plan`'s,
/// where the graph's own edges detour (open rooms, `docs/ecosystem.md`).
pub fn route_graph_with(g: &ActionGraph, name: &str, best: Option<&Strategy>) -> String {
    let goals: Vec<u32> = g.layers.iter().filter_map(|l| l.goal).collect();
    let mut features = Vec::with_capacity(g.nodes.len() + 2 * g.edges.len());
    for (i, n) in g.nodes.iter().enumerate() {
        let mut m = Map::new();
        m.insert("layer".into(), json!(n.layer));
        m.insert("kind".into(), json!(node_kind(n.kind)));
        if i as u32 == g.start {
            m.insert("start".into(), json!(true));
        }
        if goals.contains(&(i as u32)) {
            m.insert("goal".into(), json!(true));
        }
        features.push(point_feature(i, [n.position.x, n.position.y], m));
    }
    let (bends, lines) = best.map(|s| sight_lines(g, s)).unwrap_or_default();
    for (k, (p, layer)) in bends.iter().enumerate() {
        let mut m = Map::new();
        m.insert("layer".into(), json!(layer));
        m.insert("kind".into(), json!("bend"));
        features.push(point_feature(g.nodes.len() + k, *p, m));
    }
    let at = |i: u32| {
        let p = g.nodes[i as usize].position;
        (i as usize, [p.x, p.y])
    };
    let at_export = |i: usize| match i.checked_sub(g.nodes.len()) {
        Some(k) => (i, bends[k].0),
        None => at(i as u32),
    };
    for (e, edge) in g.edges.iter().enumerate() {
        let (from, to) = (g.nodes[edge.from as usize].layer, g.nodes[edge.to as usize].layer);
        let mut m = Map::new();
        m.insert("kind".into(), json!(edge_kind(edge.kind)));
        if edge.kind.is_movement() {
            m.insert("layer".into(), json!(from));
            for (k, (a, b)) in [(edge.from, edge.to), (edge.to, edge.from)].into_iter().enumerate() {
                features.push(edge_feature(EdgeOut {
                    id: 2 * e + k,
                    from: at(a),
                    to: at(b),
                    cost: edge.cost,
                    overridable: true,
                    metadata: m.clone(),
                    operation: None,
                }));
            }
            continue;
        }
        m.insert("layer_from".into(), json!(from));
        m.insert("layer_to".into(), json!(to));
        let operation = (edge.kind == EdgeKind::Action).then(|| {
            let target = edge.target.as_deref();
            let influenced = influenced_of(g, from, &edge.action, target);
            (edge.action.to_string(), operation_metadata(target, influenced, from, to, edge.cost))
        });
        features.push(edge_feature(EdgeOut {
            id: 2 * e,
            from: at(edge.from),
            to: at(edge.to),
            cost: edge.cost,
            overridable: false,
            metadata: m,
            operation,
        }));
    }
    for (k, (a, b, length, layer)) in lines.into_iter().enumerate() {
        let mut m = Map::new();
        m.insert("kind".into(), json!("sight_line"));
        m.insert("layer".into(), json!(layer));
        for (d, (x, y)) in [(a, b), (b, a)].into_iter().enumerate() {
            features.push(edge_feature(EdgeOut {
                id: 2 * g.edges.len() + 2 * k + d,
                from: at_export(x),
                to: at_export(y),
                cost: length,
                overridable: true,
                metadata: m.clone(),
                operation: None,
            }));
        }
    }
    collection(name, &features)
}

/// One strategy's route as a Nav2 route graph: a chain of nodes from the
/// start to the goal (ids from 0 in order, each with its layer), one edge
/// per step with the step's cost (so the edge costs sum to the strategy's
/// cost), and an operation on each action step's edge, which joins the
/// execution position in the layer the action starts in to the same
/// position in the layer it leads into. `g` gives the influenced objects.
pub fn route_of_strategy(
    g: &ActionGraph,
    strategy: &Strategy,
    start: [f64; 2],
    name: &str,
) -> Result<String, ExportError> {
    if !strategy.feasible {
        return Err(ExportError::NoRoute(format!("strategy {} does not reach the goal", strategy.id)));
    }
    let mut features = Vec::new();
    let mut edges = Vec::new();
    let node = |features: &mut Vec<Value>, at: [f64; 2], layer: u32, start: bool| {
        let id = features.len();
        let mut m = Map::new();
        m.insert("layer".into(), json!(layer));
        if start {
            m.insert("start".into(), json!(true));
        }
        features.push(point_feature(id, at, m));
        (id, at)
    };
    let first_layer = strategy.steps.first().map_or(strategy.layer, |s| s.layer);
    let mut here = node(&mut features, start, first_layer, true);
    for (i, st) in strategy.steps.iter().enumerate() {
        let next_layer = strategy.steps.get(i + 1).map_or(strategy.layer, |n| n.layer);
        let (to, operation, mut m) = match st.kind {
            StepKind::Movement => {
                let to =
                    st.to.ok_or_else(|| ExportError::NoRoute(format!("step {i}: movement without 'to'")))?;
                let mut m = Map::new();
                m.insert("kind".into(), json!("movement"));
                m.insert("layer".into(), json!(st.layer));
                (node(&mut features, to, st.layer, false), None, m)
            }
            StepKind::Action => {
                let at =
                    st.at.ok_or_else(|| ExportError::NoRoute(format!("step {i}: action without 'at'")))?;
                let target = st.target.as_deref();
                let influenced = influenced_of(g, st.layer, &st.action, target);
                let op = operation_metadata(target, influenced, st.layer, next_layer, st.cost);
                let mut m = Map::new();
                m.insert("kind".into(), json!("action"));
                m.insert("layer_from".into(), json!(st.layer));
                m.insert("layer_to".into(), json!(next_layer));
                (node(&mut features, at, next_layer, false), Some((st.action.clone(), op)), m)
            }
        };
        m.insert("step".into(), json!(i));
        let overridable = operation.is_none();
        edges.push(edge_feature(EdgeOut {
            id: edges.len(),
            from: here,
            to,
            cost: st.cost,
            overridable,
            metadata: m,
            operation,
        }));
        here = to;
    }
    if let Some(Value::Object(m)) = features.last_mut().and_then(|f| f.pointer_mut("/properties/metadata")) {
        m.insert("goal".into(), json!(true));
    }
    if edges.is_empty() {
        return Err(ExportError::NoRoute(format!(
            "strategy {} has no step (the start already satisfies the goal): a route graph needs an edge",
            strategy.id
        )));
    }
    features.extend(edges);
    Ok(collection(name, &features))
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_builder::{Layer, LayerAction};
    use actgraph_geometry::Point;
    use actgraph_planner::Step;

    /// Two layers: a movement edge in each, an action edge between them.
    fn two_layers() -> ActionGraph {
        let mut g = ActionGraph::default();
        let a = g.add_node(Point::new(0.0, 0.0), 0, NodeKind::Start);
        let b = g.add_node(Point::new(1.5, 0.0), 0, NodeKind::ActionPosition);
        let c = g.add_node(Point::new(1.5, 0.0), 1, NodeKind::ActionPosition);
        let d = g.add_node(Point::new(3.0, 0.0), 1, NodeKind::Goal);
        g.add_link(a, b);
        g.add_link(c, d);
        g.add_action(b, c, "push", "chair1", 0.3);
        g.start = a;
        for (index, goal) in [(0, None), (1, Some(d))] {
            g.layers.push(Layer {
                index,
                removed: vec![],
                goal,
                movement: Default::default(),
                actions: vec![],
                replaced: vec![],
            });
        }
        g.layers[0].actions.push(LayerAction {
            action: "push".into(),
            target: "chair1".into(),
            influenced: Some("chair1".into()),
            positions: 1,
            rejected: 0,
            colliding: 0,
            leads_to: 1,
        });
        g
    }

    fn features(text: &str) -> Vec<Value> {
        let v: Value = serde_json::from_str(text).expect("valid JSON");
        v["features"].as_array().expect("features").clone()
    }

    #[test]
    fn movement_edges_go_both_ways_and_action_edges_carry_their_operation() {
        let f = features(&route_graph(&two_layers(), "t"));
        assert_eq!(f.iter().filter(|x| x["geometry"]["type"] == "Point").count(), 4);
        let edges: Vec<&Value> = f.iter().filter(|x| x["geometry"]["type"] == "LineString").collect();
        assert_eq!(edges.len(), 5, "two movement edges both ways and one action edge");
        let ids: Vec<u64> = edges.iter().map(|e| e["properties"]["id"].as_u64().unwrap()).collect();
        assert_eq!(ids, [0, 1, 2, 3, 4]);
        let action = edges.iter().find(|e| e["properties"]["operations"].is_object()).unwrap();
        let op = &action["properties"]["operations"]["push"];
        assert_eq!(op["type"], "push");
        assert_eq!(op["trigger"], "ON_ENTER");
        assert_eq!(op["metadata"]["target"], "chair1");
        assert_eq!(op["metadata"]["influenced"], "chair1");
        assert_eq!(
            (op["metadata"]["layer_from"].as_u64(), op["metadata"]["layer_to"].as_u64()),
            (Some(0), Some(1))
        );
        assert_eq!(action["properties"]["overridable"], false);
        assert_eq!(f[0]["properties"]["metadata"]["start"], true);
        assert_eq!(f[3]["properties"]["metadata"]["goal"], true);
        assert!(f.iter().all(|x| x["geometry"]["type"] != "Point" || x["properties"]["frame"] == FRAME));
    }

    #[test]
    fn a_strategy_route_sums_to_its_cost_in_step_order() {
        let g = two_layers();
        let step = |kind, action: &str, layer, cost| Step {
            kind,
            action: action.into(),
            from: None,
            to: None,
            at: None,
            target: None,
            cost,
            layer,
            reliability: None,
            reliability_cost: None,
            objects: Default::default(),
        };
        let mut s1 = step(StepKind::Movement, "movement", 0, 1.5);
        (s1.from, s1.to) = (Some([0.0, 0.0]), Some([1.5, 0.0]));
        let mut s2 = step(StepKind::Action, "push", 0, 0.3);
        (s2.at, s2.target) = (Some([1.5, 0.0]), Some("chair1".into()));
        let mut s3 = step(StepKind::Movement, "movement", 1, 1.5);
        (s3.from, s3.to) = (Some([1.5, 0.0]), Some([3.0, 0.0]));
        let s = Strategy {
            id: 2,
            feasible: true,
            cost: Some(3.3),
            state_changes: vec![],
            steps: vec![s1, s2, s3],
            layer: 1,
            collision_free: true,
        };
        let f = features(&route_of_strategy(&g, &s, [0.0, 0.0], "t").unwrap());
        let edges: Vec<&Value> = f.iter().filter(|x| x["geometry"]["type"] == "LineString").collect();
        let sum: f64 = edges.iter().map(|e| e["properties"]["cost"].as_f64().unwrap()).sum();
        assert!((sum - 3.3).abs() < 1e-9);
        let layers: Vec<u64> = f
            .iter()
            .filter(|x| x["geometry"]["type"] == "Point")
            .map(|n| n["properties"]["metadata"]["layer"].as_u64().unwrap())
            .collect();
        assert_eq!(layers, [0, 0, 1, 1]);
        assert_eq!(edges[1]["properties"]["operations"]["push"]["metadata"]["layer_to"], 1);
        let infeasible = Strategy { feasible: false, cost: None, steps: vec![], ..s };
        assert!(matches!(route_of_strategy(&g, &infeasible, [0.0, 0.0], "t"), Err(ExportError::NoRoute(_))));
    }

    /// A plan bending off the graph's nodes (pulled taut): its bend is an
    /// extra node after the graph's, and the sight lines run through it.
    #[test]
    fn sight_lines_through_a_bend_off_the_nodes_add_a_bend_node() {
        let g = two_layers();
        let movement = |from: [f64; 2], to: [f64; 2]| Step {
            kind: StepKind::Movement,
            action: "movement".into(),
            from: Some(from),
            to: Some(to),
            at: None,
            target: None,
            cost: ((to[0] - from[0]).powi(2) + (to[1] - from[1]).powi(2)).sqrt(),
            layer: 1,
            reliability: None,
            reliability_cost: None,
            objects: Default::default(),
        };
        let s = Strategy {
            id: 2,
            feasible: true,
            cost: Some(2.0),
            state_changes: vec![],
            steps: vec![movement([1.5, 0.0], [2.25, 0.5]), movement([2.25, 0.5], [3.0, 0.0])],
            layer: 1,
            collision_free: true,
        };
        let f = features(&route_graph_with(&g, "t", Some(&s)));
        let points: Vec<&Value> = f.iter().filter(|x| x["geometry"]["type"] == "Point").collect();
        assert_eq!(points.len(), 5, "the graph's four nodes and the bend");
        assert_eq!(points[4]["properties"]["id"], 4);
        assert_eq!(points[4]["properties"]["metadata"]["kind"], "bend");
        assert_eq!(points[4]["geometry"]["coordinates"], json!([2.25, 0.5]));
        let lines: Vec<(u64, u64)> = f
            .iter()
            .filter(|x| x["properties"]["metadata"]["kind"] == "sight_line")
            .map(|e| {
                (e["properties"]["startid"].as_u64().unwrap(), e["properties"]["endid"].as_u64().unwrap())
            })
            .collect();
        assert_eq!(lines, [(2, 4), (4, 2), (4, 3), (3, 4)]);
    }
}
