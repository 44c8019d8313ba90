//! The action graph `G*`: nodes are positions in one layer (world state),
//! edges are movements inside a layer or actions (possibly into another layer).

use crate::movement::{MoveEdgeKind, MoveNodeKind, MovementGraph, MovementStats};
use actgraph_geometry::Point;
use serde::Serialize;

/// Index of a node in [`ActionGraph::nodes`].
pub type NodeId = u32;

/// What a node is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    /// A simplified GVD vertex.
    Gvd,
    /// A node close around an obstacle.
    Corner,
    /// The robot's start.
    Start,
    /// The goal position of a layer.
    Goal,
    /// An execution position of an action.
    ActionPosition,
}

impl From<MoveNodeKind> for NodeKind {
    fn from(k: MoveNodeKind) -> Self {
        match k {
            MoveNodeKind::Gvd => NodeKind::Gvd,
            MoveNodeKind::Corner => NodeKind::Corner,
        }
    }
}

/// What an edge is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EdgeKind {
    /// A piece of the simplified GVD.
    Gvd,
    /// A Delaunay shortcut.
    Shortcut,
    /// A link from a start, goal or action position into the graph.
    Link,
    /// An action (non-movement).
    Action,
    /// A zero-cost directed edge from an entry node of a goal layer into
    /// its relation-only goal node (never a step of a plan).
    Arrival,
}

impl EdgeKind {
    /// Whether the edge is movement inside a layer (GVD, shortcut, link).
    pub fn is_movement(self) -> bool {
        matches!(self, EdgeKind::Gvd | EdgeKind::Shortcut | EdgeKind::Link)
    }
}

/// The `action` text of movement edges (and of movement steps of a plan).
pub const MOVEMENT: &str = "movement";

/// The `action` text of arrival edges ([`EdgeKind::Arrival`]).
pub const ARRIVAL: &str = "arrive";

impl From<MoveEdgeKind> for EdgeKind {
    fn from(k: MoveEdgeKind) -> Self {
        match k {
            MoveEdgeKind::Gvd => EdgeKind::Gvd,
            MoveEdgeKind::Shortcut => EdgeKind::Shortcut,
        }
    }
}

/// A node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Node {
    /// Position in the map frame.
    #[serde(serialize_with = "ser_point")]
    pub position: Point,
    /// Layer (world state) index.
    pub layer: u32,
    /// What it is.
    pub kind: NodeKind,
    /// An action position placed without the footprint check (method
    /// `association`) that the footprint does not fit.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub collides: bool,
}

/// An edge. Movement edges are undirected; action edges go `from -> to`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Edge {
    /// Tail.
    pub from: NodeId,
    /// Head.
    pub to: NodeId,
    /// Cost (metres for movement, the knowledge's cost for actions).
    pub cost: f64,
    /// What it is.
    pub kind: EdgeKind,
    /// The action label ([`MOVEMENT`] for movement edges, [`ARRIVAL`] for
    /// arrivals). Those two are borrowed, not allocated, so copying a graph
    /// of movement edges (every query on a prepared map does) copies no
    /// strings; an action's label is owned.
    pub action: std::borrow::Cow<'static, str>,
    /// The action's target object, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    /// Whether it can be used both ways (movement).
    pub undirected: bool,
    /// An action with an action model: the expected reliability at the
    /// execution position and the term it adds to `cost`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reliability: Option<EdgeReliability>,
    /// An action edge: the objects bound to the action's roles, as
    /// `(role, object id)` in the record's role order (shared by the
    /// edges of one match; not in the graph's JSON).
    #[serde(skip)]
    pub objects: Option<RoleObjects>,
}

/// The objects bound to an action's roles: `(role, object id)` pairs.
pub type RoleObjects = std::sync::Arc<[(Box<str>, Box<str>)]>;

/// The expected reliability of an action edge (actions with an action
/// model, `docs/hri.md`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EdgeReliability {
    /// The model's expected reliability `r` at the execution position.
    pub value: f64,
    /// The part of the edge's cost for it, `lambda (1 - r)` (0 when the
    /// method ignores the model).
    pub cost: f64,
}

/// One layer: the action possibility graph of one world state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Layer {
    /// Index (0 = the initial state).
    pub index: u32,
    /// Objects removed relative to the initial state.
    pub removed: Vec<String>,
    /// The layer's goal node, when the goal is reachable from within it.
    pub goal: Option<NodeId>,
    /// Counts of the layer's movement graph.
    pub movement: MovementStats,
    /// The actions associated in this layer's world state.
    pub actions: Vec<LayerAction>,
    /// Objects that stand somewhere else or are in another state than in
    /// the initial one, with their shape here (for figures; not in the
    /// graph's JSON, whose `removed` and the world-state report say it).
    #[serde(skip)]
    pub replaced: Vec<ReplacedObject>,
}

/// An object of a layer that moved or changed its state and shape.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplacedObject {
    /// The object's id.
    pub id: String,
    /// Its named state (`open`), None when it only moved.
    pub state: Option<String>,
    /// Its shape in the layer, in the map frame.
    pub shape: actgraph_geometry::PlacedShape,
}

/// One action associated in a layer: its binding and its execution positions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerAction {
    /// The action label.
    pub action: String,
    /// The target object's id.
    pub target: String,
    /// The influenced object's id, for a state-changing action.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub influenced: Option<String>,
    /// Execution positions kept (nodes of this layer).
    pub positions: usize,
    /// Candidate positions dropped: the footprint collides there or no
    /// movement node can be reached from there.
    pub rejected: usize,
    /// Kept positions where the footprint collides (method `association` only).
    pub colliding: usize,
    /// The layer its action edges lead into (its own index when the action
    /// does not change the world or the method has no posterior layers).
    pub leads_to: u32,
}

impl LayerAction {
    /// `action target`, or `action target -> influenced` when it changes
    /// another object (`speech2 person2 -> chair1`).
    pub fn binding_text(&self) -> String {
        match &self.influenced {
            Some(i) if *i != self.target => format!("{} {} -> {i}", self.action, self.target),
            _ => format!("{} {}", self.action, self.target),
        }
    }
}

/// The whole layered graph.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ActionGraph {
    /// Layers in order.
    pub layers: Vec<Layer>,
    /// Nodes.
    pub nodes: Vec<Node>,
    /// Edges.
    pub edges: Vec<Edge>,
    /// The start node (layer 0).
    pub start: NodeId,
}

fn ser_point<S: serde::Serializer>(p: &Point, s: S) -> Result<S::Ok, S::Error> {
    [p.x, p.y].serialize(s)
}

impl ActionGraph {
    /// Appends a movement graph as nodes and edges of `layer`; returns the
    /// id of its first node.
    pub fn add_movement_layer(&mut self, layer: u32, g: &MovementGraph) -> NodeId {
        let base = self.nodes.len() as NodeId;
        for (p, k) in g.points.iter().zip(&g.kinds) {
            self.nodes.push(Node { position: *p, layer, kind: (*k).into(), collides: false });
        }
        for &(a, b, kind) in &g.edges {
            let (pa, pb) = (g.points[a as usize], g.points[b as usize]);
            self.edges.push(Edge {
                from: base + a,
                to: base + b,
                cost: (pb - pa).norm(),
                kind: kind.into(),
                action: MOVEMENT.into(),
                target: None,
                undirected: true,
                reliability: None,
                objects: None,
            });
        }
        base
    }

    /// Adds a node and returns its id.
    pub fn add_node(&mut self, position: Point, layer: u32, kind: NodeKind) -> NodeId {
        self.nodes.push(Node { position, layer, kind, collides: false });
        (self.nodes.len() - 1) as NodeId
    }

    /// Adds an undirected movement link between two nodes.
    pub fn add_link(&mut self, a: NodeId, b: NodeId) {
        self.push_link(a, b, true);
    }

    /// Adds a directed action edge (a self-loop when `from == to`).
    pub fn add_action(&mut self, from: NodeId, to: NodeId, action: &str, target: &str, cost: f64) {
        self.add_model_action(from, to, action, target, cost, None);
    }

    /// [`ActionGraph::add_action`] for an action with an action model:
    /// `cost` includes the reliability's term. Returns the edge, for what
    /// the caller knows beside (the objects bound to the roles).
    pub fn add_model_action(
        &mut self,
        from: NodeId,
        to: NodeId,
        action: &str,
        target: &str,
        cost: f64,
        reliability: Option<EdgeReliability>,
    ) -> &mut Edge {
        self.edges.push(Edge {
            from,
            to,
            cost,
            kind: EdgeKind::Action,
            action: action.to_string().into(),
            target: Some(target.to_string()),
            undirected: false,
            reliability,
            objects: None,
        });
        self.edges.last_mut().expect("just pushed")
    }

    /// Adds a one-way link out of the node `a` an action edge arrives at
    /// into the movement node `b`: the robot leaves from there, but no
    /// other path passes through it, so a layer's paths do not depend on
    /// which other layers lead into it.
    pub fn add_exit_link(&mut self, a: NodeId, b: NodeId) {
        self.push_link(a, b, false);
    }

    /// A movement link of the nodes' distance, both ways or from `a` only.
    fn push_link(&mut self, a: NodeId, b: NodeId, undirected: bool) {
        let cost = (self.nodes[b as usize].position - self.nodes[a as usize].position).norm();
        self.edges.push(Edge {
            from: a,
            to: b,
            cost,
            kind: EdgeKind::Link,
            action: MOVEMENT.into(),
            target: None,
            undirected,
            reliability: None,
            objects: None,
        });
    }

    /// Adds a zero-cost directed arrival edge into a relation-only goal node.
    pub fn add_arrival(&mut self, from: NodeId, goal: NodeId) {
        self.edges.push(Edge {
            from,
            to: goal,
            cost: 0.0,
            kind: EdgeKind::Arrival,
            action: ARRIVAL.into(),
            target: None,
            undirected: false,
            reliability: None,
            objects: None,
        });
    }

    /// Number of nodes in a layer.
    pub fn layer_node_count(&self, layer: u32) -> usize {
        self.nodes.iter().filter(|n| n.layer == layer).count()
    }
}
