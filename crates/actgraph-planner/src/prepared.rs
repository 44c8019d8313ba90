//! A graph prepared for many queries, each of which appends its own nodes
//! and edges to it (a prepared map's movement graph, to which every query
//! links its start and goal).
//!
//! What planning builds from a graph before it searches, the CSR rows of
//! the search ([`SearchGraph`]) and the node buckets of shortening
//! ([`NodeBuckets`]), depends on the whole graph; a query's own part is two
//! nodes and a few dozen links. [`PreparedGraph`] builds those structures
//! once, and [`plan_strategies_prepared`](crate::plan_strategies_prepared)
//! extends them by the query's part instead of building them again. The
//! extended structures are the ones a build from scratch would give (the
//! same arcs in the same order, the same nodes per bucket), so the plans
//! are identical to [`plan_strategies`](crate::plan_strategies)'s.

use crate::search::SearchGraph;
use crate::shorten::NodeBuckets;
use actgraph_builder::ActionGraph;

/// The search graph and node buckets of one graph, built once and extended
/// per query.
#[derive(Debug, Clone)]
pub struct PreparedGraph {
    search: SearchGraph,
    /// The node buckets of every layer that has nodes, by layer.
    buckets: Vec<NodeBuckets>,
}

impl PreparedGraph {
    /// Prepares `g`: its search graph, and the node buckets of each layer
    /// its nodes are in.
    pub fn new(g: &ActionGraph) -> Self {
        let mut layers: Vec<u32> = g.nodes.iter().map(|n| n.layer).collect();
        layers.sort_unstable();
        layers.dedup();
        let buckets = layers.into_iter().map(|l| NodeBuckets::new(g, l)).collect();
        Self { search: SearchGraph::new(g), buckets }
    }

    /// The search graph of the prepared graph.
    pub fn search_graph(&self) -> &SearchGraph {
        &self.search
    }

    /// The search graph of `g`, the prepared graph with nodes and edges
    /// appended ([`SearchGraph::extended`]).
    pub fn extended_search(&self, g: &ActionGraph) -> SearchGraph {
        self.search.extended(g)
    }

    /// The node buckets of `layer` of `g`, the prepared graph with nodes
    /// appended ([`NodeBuckets::extended`]; built anew for a layer the
    /// prepared graph has no nodes in).
    pub fn extended_buckets(&self, g: &ActionGraph, layer: u32) -> NodeBuckets {
        match self.buckets.binary_search_by_key(&layer, NodeBuckets::layer) {
            Ok(i) => self.buckets[i].extended(g),
            Err(_) => NodeBuckets::new(g, layer),
        }
    }
}
