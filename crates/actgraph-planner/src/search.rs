//! Dijkstra over a compressed sparse row graph (petgraph's `Csr`) with a
//! flat distance array and a binary heap: the layout that keeps searches
//! over 10 000-node graphs well below a millisecond.

use actgraph_builder::{ActionGraph, NodeId};
use petgraph::csr::Csr;
use petgraph::visit::EdgeRef;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A CSR graph of `n` nodes: arcs bucketed by tail (counting sort, linear),
/// each node's few arcs sorted by head; of parallel arcs the cheapest is
/// kept, self-loops are dropped. `Csr::add_edge` inserts into a
/// sorted array and is quadratic overall; a global sort is n log n.
fn csr_from_arcs(arcs: &[(u32, u32, Arc)], n: usize) -> Csr<(), Arc, petgraph::Directed, u32> {
    let mut start = vec![0usize; n + 1];
    for a in arcs {
        start[a.0 as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut sorted = vec![(0u32, 0u32, Arc::default()); arcs.len()];
    for &a in arcs {
        let slot = &mut fill[a.0 as usize];
        sorted[*slot] = a;
        *slot += 1;
    }
    for i in 0..n {
        sorted[start[i]..start[i + 1]].sort_unstable_by(|a, b| {
            a.1.cmp(&b.1).then(a.2.cost.total_cmp(&b.2.cost)).then(a.2.edge.cmp(&b.2.edge))
        });
    }
    // parallel arcs: only the cheapest can be on a shortest path; self-loops never are
    sorted.dedup_by(|later, kept| later.0 == kept.0 && later.1 == kept.1);
    sorted.retain(|a| a.0 != a.1);
    let mut csr: Csr<(), Arc, petgraph::Directed, u32> =
        Csr::from_sorted_edges(&sorted).expect("arcs are sorted by tail and head, without repeats");
    while csr.node_count() < n {
        csr.add_node(());
    }
    csr
}

/// Edge weight in the search graph: the cost and the action-graph edge it came from.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Arc {
    /// Cost of the edge.
    pub cost: f64,
    /// Index into [`ActionGraph::edges`].
    pub edge: u32,
}

/// The action graph as a directed CSR graph (undirected edges both ways).
#[derive(Debug, Clone)]
pub struct SearchGraph {
    csr: Csr<(), Arc, petgraph::Directed, u32>,
    reverse: Csr<(), Arc, petgraph::Directed, u32>,
}

impl SearchGraph {
    /// Builds the CSR graph.
    pub fn new(g: &ActionGraph) -> Self {
        let mut arcs: Vec<(u32, u32, Arc)> = Vec::with_capacity(g.edges.len() * 2);
        for (i, e) in g.edges.iter().enumerate() {
            let a = Arc { cost: e.cost, edge: i as u32 };
            arcs.push((e.from, e.to, a));
            if e.undirected {
                arcs.push((e.to, e.from, a));
            }
        }
        let n = g.nodes.len();
        let csr = csr_from_arcs(&arcs, n);
        let rev: Vec<(u32, u32, Arc)> = arcs.iter().map(|&(a, b, w)| (b, a, w)).collect();
        let reverse = csr_from_arcs(&rev, n);
        Self { csr, reverse }
    }

    /// The arcs leaving `node` as `(head, weight)`.
    pub fn arcs(&self, node: NodeId) -> impl Iterator<Item = (NodeId, Arc)> + '_ {
        self.csr.edges(node).map(|e| (e.target(), *e.weight()))
    }

    /// The arcs entering `node` as `(tail, weight)`.
    pub fn in_arcs(&self, node: NodeId) -> impl Iterator<Item = (NodeId, Arc)> + '_ {
        self.reverse.edges(node).map(|e| (e.target(), *e.weight()))
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.csr.node_count()
    }

    /// The heads of the arcs leaving `node`.
    pub fn neighbors(&self, node: NodeId) -> impl Iterator<Item = NodeId> + '_ {
        self.csr.neighbors_slice(node).iter().copied()
    }

    /// Dijkstra from `source` over every node.
    pub fn dijkstra(&self, source: NodeId) -> ShortestPaths {
        let n = self.csr.node_count();
        let mut dist = vec![f64::INFINITY; n];
        let mut pred: Vec<u32> = vec![u32::MAX; n];
        let mut heap = BinaryHeap::new();
        dist[source as usize] = 0.0;
        heap.push(Entry { cost: 0.0, node: source });
        while let Some(Entry { cost, node }) = heap.pop() {
            if cost > dist[node as usize] {
                continue;
            }
            for e in self.csr.edges(node) {
                let next = e.target();
                let c = cost + e.weight().cost;
                if c < dist[next as usize] {
                    dist[next as usize] = c;
                    pred[next as usize] = e.weight().edge;
                    heap.push(Entry { cost: c, node: next });
                }
            }
        }
        ShortestPaths { source, dist, pred }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    cost: f64,
    node: u32,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.cost.total_cmp(&self.cost).then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The result of one search.
#[derive(Debug, Clone)]
pub struct ShortestPaths {
    source: NodeId,
    dist: Vec<f64>,
    pred: Vec<u32>,
}

impl ShortestPaths {
    /// Cost from the source to `node` (infinite when unreachable).
    pub fn cost(&self, node: NodeId) -> f64 {
        self.dist[node as usize]
    }

    /// The action-graph edges from the source to `node`, in order, or None
    /// when `node` is unreachable.
    pub fn edges_to(&self, g: &ActionGraph, node: NodeId) -> Option<Vec<(u32, NodeId, NodeId)>> {
        if !self.dist[node as usize].is_finite() {
            return None;
        }
        let mut out = Vec::new();
        let mut v = node;
        while v != self.source {
            let e = self.pred[v as usize];
            let edge = &g.edges[e as usize];
            let u = if edge.to == v { edge.from } else { edge.to };
            out.push((e, u, v));
            v = u;
        }
        out.reverse();
        Some(out)
    }
}
