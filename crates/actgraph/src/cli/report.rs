//! The JSON reports of `plan` and `graph` (contract.md shapes plus extras).

use actgraph_builder::{ActionGraph, EdgeKind, NodeKind};
use actgraph_planner::Strategy;
use actgraph_planner::strategy::round6;
use serde::Serialize;

/// `graph` counts as in the contract.
#[derive(Debug, Serialize)]
pub(crate) struct GraphCounts {
    pub(crate) layers: usize,
    pub(crate) world_states: usize,
    pub(crate) nodes: usize,
    pub(crate) edges: usize,
    /// Execution positions kept, over all layers.
    pub(crate) action_positions: usize,
    /// Candidate execution positions dropped (footprint collides, or unreachable).
    pub(crate) rejected_positions: usize,
    /// Kept execution positions where the footprint collides (`association`).
    pub(crate) colliding_positions: usize,
    /// The actions associated in the initial state, with the layer each leads into.
    pub(crate) associated: Vec<String>,
    /// WDAG: the bound on world states in force.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) max_world_states: Option<usize>,
    /// WDAG: whether a match was not expanded because of the bound.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) bound_hit: Option<bool>,
    /// WDAG: the layers whose world state satisfies the goal relations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) goal_layers: Option<Vec<u32>>,
    /// WDAG: matches left out by a prohibition, over all layers (`speech person2`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) prohibited: Option<Vec<String>>,
    /// WDAG, goal-directed: what the search did (states expanded, layers
    /// built, the bound, the budget that stopped it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) search: Option<actgraph_builder::SearchReport>,
}

impl GraphCounts {
    pub(crate) fn of(g: &ActionGraph) -> Self {
        Self {
            layers: g.layers.len(),
            world_states: g.layers.len(),
            nodes: g.nodes.len(),
            edges: g.edges.len(),
            action_positions: g.layers.iter().flat_map(|l| &l.actions).map(|a| a.positions).sum(),
            rejected_positions: g.layers.iter().flat_map(|l| &l.actions).map(|a| a.rejected).sum(),
            colliding_positions: g.layers.iter().flat_map(|l| &l.actions).map(|a| a.colliding).sum(),
            associated: g
                .layers
                .first()
                .map(|l| l.actions.iter().map(describe_action).collect())
                .unwrap_or_default(),
            max_world_states: None,
            bound_hit: None,
            goal_layers: None,
            prohibited: None,
            search: None,
        }
    }

    /// The counts with the WDAG's extras (`world_states`, the bound, goal
    /// layers, prohibited matches), when the graph is a WDAG.
    pub(crate) fn with_states(mut self, info: Option<&actgraph_builder::StatesInfo>) -> Self {
        if let Some(info) = info {
            self.world_states = info.world_states;
            self.max_world_states = Some(info.max_world_states);
            self.bound_hit = Some(info.bound_hit);
            self.goal_layers = Some(info.goal_layers.clone());
            let mut p: Vec<String> = info.states.iter().flat_map(|s| s.prohibited.iter().cloned()).collect();
            p.sort();
            p.dedup();
            self.prohibited = Some(p);
            self.search = info.search.clone();
        }
        self
    }
}

/// `speech2 person2 -> chair1 (layer 3)`: an associated action, what it
/// changes and where it leads.
pub(crate) fn describe_action(a: &actgraph_builder::LayerAction) -> String {
    format!("{} ({} positions, layer {})", a.binding_text(), a.positions, a.leads_to)
}

/// `timing_ms`.
#[derive(Debug, Serialize)]
pub(crate) struct Timing {
    pub(crate) build: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) plan: Option<f64>,
}

/// Milliseconds, rounded to microseconds.
pub(crate) fn ms(d: std::time::Duration) -> f64 {
    (d.as_secs_f64() * 1e6).round() / 1e3
}

/// The `plan --json` report.
#[derive(Debug, Serialize)]
pub(crate) struct PlanReport<'a> {
    pub(crate) scene: &'a str,
    pub(crate) method: &'a str,
    pub(crate) graph: GraphCounts,
    pub(crate) strategies: &'a [Strategy],
    pub(crate) best: Option<usize>,
    /// Associated actions that got no execution position, with the reason.
    pub(crate) warnings: &'a [String],
    pub(crate) timing_ms: Timing,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) reason: Option<String>,
    /// `--refine`: the best strategy's refined execution positions.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) refinement: Option<&'a crate::refine::PlanRefinement>,
}

/// One node in `graph --json`.
#[derive(Debug, Serialize)]
pub(crate) struct NodeOut {
    pub(crate) id: u32,
    pub(crate) position: [f64; 2],
    pub(crate) layer: u32,
    pub(crate) kind: NodeKind,
}

/// One edge in `graph --json`.
#[derive(Debug, Serialize)]
pub(crate) struct EdgeOut<'a> {
    pub(crate) from: u32,
    pub(crate) to: u32,
    pub(crate) cost: f64,
    pub(crate) kind: EdgeKind,
    pub(crate) action: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) target: Option<&'a str>,
    pub(crate) undirected: bool,
}

/// The `graph --json` report.
#[derive(Debug, Serialize)]
pub(crate) struct GraphReport<'a> {
    pub(crate) scene: &'a str,
    pub(crate) method: &'a str,
    pub(crate) graph: GraphCounts,
    pub(crate) layers: &'a [actgraph_builder::Layer],
    pub(crate) start: u32,
    pub(crate) nodes: Vec<NodeOut>,
    pub(crate) edges: Vec<EdgeOut<'a>>,
    pub(crate) virtual_bounds: bool,
    /// WDAG: every world state (changes from `W_0`, goal, prohibitions).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) wdag: Option<&'a actgraph_builder::StatesInfo>,
    pub(crate) timing_ms: Timing,
}

impl<'a> GraphReport<'a> {
    pub(crate) fn new(
        scene: &'a str,
        method: &'a str,
        g: &'a ActionGraph,
        virtual_bounds: bool,
        timing: Timing,
    ) -> Self {
        let nodes = g
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| NodeOut {
                id: i as u32,
                position: [round6(n.position.x), round6(n.position.y)],
                layer: n.layer,
                kind: n.kind,
            })
            .collect();
        let edges = g
            .edges
            .iter()
            .map(|e| EdgeOut {
                from: e.from,
                to: e.to,
                cost: round6(e.cost),
                kind: e.kind,
                action: &e.action,
                target: e.target.as_deref(),
                undirected: e.undirected,
            })
            .collect();
        Self {
            scene,
            method,
            graph: GraphCounts::of(g),
            layers: &g.layers,
            start: g.start,
            nodes,
            edges,
            virtual_bounds,
            wdag: None,
            timing_ms: timing,
        }
    }
}
