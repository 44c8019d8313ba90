//! Shortest paths over a compressed sparse row graph (petgraph's `Csr`).
//!
//! Two kinds of search share one core:
//!
//! * [`SearchGraph::dijkstra`] (and [`SearchGraph::dijkstra_into`]) settle
//!   every node reachable from the source: the tree that one search per plan
//!   needs when every layer's goal is wanted and nothing else is known.
//! * [`SearchGraph::shortest_path`] (one goal) and
//!   [`SearchGraph::shortest_paths_to`] (several goals) are **A\*** queries
//!   that stop as soon as every goal is settled.
//!
//! # The heuristic, and why it is admissible
//!
//! A\* returns exact shortest paths when the heuristic never overestimates
//! the remaining cost, and it settles every node once when the heuristic is
//! also *consistent*: `h(u) <= c(u, v) + h(v)` for every arc `u -> v`. The
//! goal queries use, for a goal `t`,
//!
//! ```text
//! h(v) = w * |t - v| + L(layer(v), layer(t))
//! ```
//!
//! (the minimum over the goals when there are several):
//!
//! * `w` ([`SearchGraph::heuristic_weight`]) is the smallest ratio
//!   `cost / length` over all arcs of non-zero length, capped at 1, so every
//!   arc costs at least `w` times the straight-line distance it spans;
//! * `L(a, b)` is the cheapest way from layer `a` into layer `b` over the
//!   arcs that change the layer, each counted at its cost minus `w` times its
//!   length (>= 0 by the choice of `w`), and 0 inside a layer; infinite when
//!   no arc sequence leads from `a` to `b`, and then a node of layer `a` can
//!   never reach the goal and is not queued at all.
//!
//! Consistency: for an arc inside a layer, the triangle inequality gives
//! `h(u) - h(v) <= w * |u - v| <= c(u, v)`. For an arc from layer `a` into
//! layer `b`, `L(a, t) <= c(u, v) - w * |u - v| + L(b, t)` by the definition
//! of `L`, so again `h(u) - h(v) <= c(u, v)`. And `h(t) = 0`.
//!
//! In the action graph the builder makes:
//!
//! * movement edges (GVD, shortcuts, links) cost their Euclidean length, so
//!   their ratio is exactly 1 (the same `(b - a).norm()` is computed here);
//! * action edges are self-loops (an action in place; dropped, they are never
//!   on a shortest path) or jumps of length zero from an execution position to
//!   the node at the same position in a posterior layer, with a cost >= 0:
//!   length zero puts no bound on `w`, and `L` is the sum of the action
//!   costs that any path into the goal's layer has to pay.
//!
//! So `w = 1` on every graph the builder makes: the query is A\* with the
//! Euclidean distance plus the cheapest action costs still ahead. Should an
//! edge ever be cheaper than its length (an action that carries the robot, a
//! hand-made graph), `w` drops below 1 by itself and the query stays exact,
//! only slower; `w = 0` with one layer is Dijkstra that stops at the goal. A
//! node reached again at a lower cost after it was settled is re-opened, so
//! the last-bit rounding of the heuristic's square roots cannot end a query
//! early by more than that rounding. Costs must be >= 0 (and not NaN), as for
//! any Dijkstra.
//!
//! # The exit bound (used by default)
//!
//! `L` pays the actions still ahead but not the way to where they are
//! taken: from the start, a goal behind three actions looks as near as its
//! straight line plus three action costs, and A\* fans out over the first
//! layer. The goal queries therefore use the sharper bound of
//! [`crate::exit_bound`]: in a layer other than the goal's, the straight
//! line to one of the layer's *exits* (the tails of the arcs that leave it:
//! execution positions) plus a lower bound from that exit on, found per
//! query by a small Dijkstra over the arcs between layers. It is consistent
//! and dominates `L`; the bound by layers is kept for graphs where that
//! small Dijkstra would cost more than a pass over the arcs.
//!
//! # Layout
//!
//! Costs stay `f64` throughout; indices are `u32`. The open list is an
//! indexed 4-ary min-heap over 128-bit keys (the bits of a cost >= 0 order
//! like the cost, the node index below them breaks ties): half the depth of
//! a binary heap, four children in one cache line, one integer comparison
//! per child, and a cheaper path to a queued node moves it up
//! (decrease-key) instead of queueing a second entry. A [`SearchScratch`]
//! keeps the per-node labels and the heap between queries: it is never
//! cleared, each query bumps a generation stamp instead, so a replan costs
//! only the nodes it touches. Ties are broken by node index as in the first
//! (binary-heap) version, so [`SearchGraph::dijkstra`] settles nodes in the
//! same order as before and picks the same predecessors.

use crate::exit_bound::{ExitArcs, ExitBound};
use actgraph_builder::{ActionGraph, NodeId};
use actgraph_geometry::Point;
use petgraph::csr::Csr;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

type CsrGraph = Csr<(), Arc, petgraph::Directed, u32>;

/// No predecessor.
const NONE: u32 = u32::MAX;

/// A CSR graph of `n` nodes: arcs bucketed by tail (counting sort, linear),
/// each node's few arcs sorted by head; of parallel arcs the cheapest is
/// kept, self-loops are dropped. `Csr::add_edge` inserts into a
/// sorted array and is quadratic overall; a global sort is n log n.
fn csr_from_arcs(arcs: &[(u32, u32, Arc)], n: usize) -> CsrGraph {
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
        sorted[start[i]..start[i + 1]].sort_unstable_by(arc_order);
    }
    drop_parallel_and_loops(&mut sorted);
    let mut csr: CsrGraph =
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

/// The action graph as a directed CSR graph (undirected edges both ways),
/// with what the goal queries' heuristic needs: node positions, node
/// layers and the arcs between layers.
///
/// A search graph is its *core* (the rows of one graph, shared behind an
/// `Arc`) plus an *overlay*: the arcs and nodes that
/// [`SearchGraph::extended`] appended for one query. [`SearchGraph::new`]
/// has an empty overlay.
#[derive(Debug, Clone)]
pub struct SearchGraph {
    core: std::sync::Arc<Core>,
    overlay: Overlay,
    /// Whether the goal queries use the exit bound (the core's arcs between
    /// layers, within the budget of this graph's arc count).
    exits_usable: bool,
}

/// The rows of one graph and what its heuristic needs.
#[derive(Debug)]
struct Core {
    csr: CsrGraph,
    reverse: CsrGraph,
    positions: Vec<Point>,
    /// The graph's distinct node layers, sorted (dense layer `i` is `layers[i]`).
    layers: Vec<u32>,
    /// Dense layer index of each node.
    layer_of: Vec<u32>,
    /// Per dense layer `b`: the layers `a` with an arc `a -> b`, and the
    /// cheapest such arc's cost minus `w` times its length.
    layer_in: Vec<Vec<(u32, f64)>>,
    /// The arcs between layers, for the exit bound.
    exits: ExitArcs,
    /// The exit bound's budget override (tests), see [`ExitArcs::usable_within`].
    exit_budget: Option<usize>,
    heuristic_weight: f64,
    /// How many edges of the action graph the rows were built from.
    edge_count: usize,
}

/// Nodes and arcs on top of a core: a query's start and goal and their links.
#[derive(Debug, Clone, Default)]
struct Overlay {
    /// Positions of the nodes after the core's.
    positions: Vec<Point>,
    /// Their dense layers.
    layer_of: Vec<u32>,
    /// Arcs `(tail, head, weight)` sorted by tail, then head, as a CSR row is.
    out: Vec<(u32, u32, Arc)>,
    /// The same arcs reversed, `(head, tail, weight)`, sorted likewise.
    inn: Vec<(u32, u32, Arc)>,
}

/// The arcs of `list` (sorted by tail) whose tail is `u`.
#[inline]
fn overlay_row(list: &[(u32, u32, Arc)], u: u32) -> &[(u32, u32, Arc)] {
    if list.is_empty() {
        return list;
    }
    let lo = list.partition_point(|a| a.0 < u);
    let len = list[lo..].partition_point(|a| a.0 == u);
    &list[lo..lo + len]
}

/// The arcs of the edges `edges` (index offset `first`), both ways for
/// undirected ones: `(tail, head, weight)`.
fn arcs_of(edges: &[actgraph_builder::Edge], first: usize) -> Vec<(u32, u32, Arc)> {
    let mut arcs: Vec<(u32, u32, Arc)> = Vec::with_capacity(edges.len() * 2);
    for (i, e) in edges.iter().enumerate() {
        let a = Arc { cost: e.cost, edge: (first + i) as u32 };
        arcs.push((e.from, e.to, a));
        if e.undirected {
            arcs.push((e.to, e.from, a));
        }
    }
    arcs
}

/// The order of arcs in a CSR row: by tail, head, cost, then edge.
fn arc_order(a: &(u32, u32, Arc), b: &(u32, u32, Arc)) -> std::cmp::Ordering {
    a.0.cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cost.total_cmp(&b.2.cost)).then(a.2.edge.cmp(&b.2.edge))
}

/// Of arcs in [`arc_order`], keeps the cheapest of parallel arcs (only it
/// can be on a shortest path) and drops self-loops (never on one).
fn drop_parallel_and_loops(arcs: &mut Vec<(u32, u32, Arc)>) {
    arcs.dedup_by(|later, kept| later.0 == kept.0 && later.1 == kept.1);
    arcs.retain(|a| a.0 != a.1);
}

/// Sorts arcs as a CSR row is and applies [`drop_parallel_and_loops`]:
/// `csr_from_arcs`'s rule for a list that is not bucketed by tail.
fn normalise_arcs(arcs: &mut Vec<(u32, u32, Arc)>) {
    arcs.sort_unstable_by(arc_order);
    drop_parallel_and_loops(arcs);
}

/// The exit bound's budget for a graph of `arcs` arcs: one query's
/// relaxation should cost no more than a pass over the arcs.
fn exit_budget(arcs: usize) -> usize {
    4096 + arcs
}

impl SearchGraph {
    /// Builds the CSR graph and measures what the heuristic needs (see the
    /// module documentation).
    pub fn new(g: &ActionGraph) -> Self {
        Self::with_exit_budget(g, None)
    }

    /// [`SearchGraph::new`] with the budget of the exit bound's relaxation
    /// set (None: a pass over the arcs, see [`crate::exit_bound`]'s docs).
    fn with_exit_budget(g: &ActionGraph, budget: Option<usize>) -> Self {
        let arcs = arcs_of(&g.edges, 0);
        let n = g.nodes.len();
        let csr = csr_from_arcs(&arcs, n);
        let rev: Vec<(u32, u32, Arc)> = arcs.iter().map(|&(a, b, w)| (b, a, w)).collect();
        let reverse = csr_from_arcs(&rev, n);
        let positions: Vec<Point> = g.nodes.iter().map(|n| n.position).collect();
        let heuristic_weight = admissible_weight(&csr, &positions);
        let mut layers: Vec<u32> = g.nodes.iter().map(|n| n.layer).collect();
        layers.sort_unstable();
        layers.dedup();
        let layer_of: Vec<u32> = g
            .nodes
            .iter()
            .map(|n| layers.binary_search(&n.layer).expect("every node's layer is listed") as u32)
            .collect();
        let layer_count = layers.len();
        let mut layer_in: Vec<Vec<(u32, f64)>> = vec![Vec::new(); layer_count];
        let mut between = Vec::new();
        for u in 0..n as u32 {
            let a = layer_of[u as usize];
            for (&v, arc) in csr.neighbors_slice(u).iter().zip(csr.edges_slice(u)) {
                let b = layer_of[v as usize];
                if a == b {
                    continue;
                }
                between.push((positions[u as usize], positions[v as usize], arc.cost, a, b));
                let len = (positions[v as usize] - positions[u as usize]).norm();
                let reduced = if heuristic_weight > 0.0 {
                    (arc.cost - heuristic_weight * len).max(0.0)
                } else {
                    arc.cost.max(0.0)
                };
                let row = &mut layer_in[b as usize];
                match row.iter_mut().find(|(from, _)| *from == a) {
                    Some(slot) => slot.1 = slot.1.min(reduced),
                    None => row.push((a, reduced)),
                }
            }
        }
        let exits = ExitArcs::new(layer_count, between);
        let exits_usable = exits.usable_within(budget.unwrap_or(exit_budget(csr.edge_count())));
        let core = Core {
            csr,
            reverse,
            positions,
            layers,
            layer_of,
            layer_in,
            exits,
            exit_budget: budget,
            heuristic_weight,
            edge_count: g.edges.len(),
        };
        Self { core: std::sync::Arc::new(core), overlay: Overlay::default(), exits_usable }
    }

    /// The search graph of `g` when `g` is the graph this one's core was
    /// built from with nodes and edges **appended** (a prepared map's graph
    /// with one query's start and goal linked to it): the core's rows are
    /// shared, and only the appended arcs are sorted into an overlay, so it
    /// costs what the appended part costs, not what the graph costs.
    ///
    /// It is the same search graph as [`SearchGraph::new`]`(g)`: the same
    /// arcs leave and enter every node in the same order, with the same
    /// heuristic. When the appended part could change more than the rows
    /// (an edge between two of the core's nodes, which could be parallel to
    /// one of its arcs; an arc between layers; a node in a layer the core
    /// has not; an arc cheaper than its length, which could lower the
    /// heuristic's weight; a position that is not finite) it is built as
    /// [`SearchGraph::new`]`(g)` instead. Any overlay of `self` is ignored.
    ///
    /// The caller guarantees that `g` starts with the core's graph (its
    /// first nodes and edges are those the core was built from); with
    /// fewer nodes or edges than that, `g` is built anew.
    pub fn extended(&self, g: &ActionGraph) -> SearchGraph {
        let core = &self.core;
        let (n0, e0) = (core.positions.len(), core.edge_count);
        let rebuild = || Self::with_exit_budget(g, core.exit_budget);
        if g.nodes.len() < n0 || g.edges.len() < e0 {
            return rebuild();
        }
        debug_assert!(
            g.nodes[..n0]
                .iter()
                .zip(&core.positions)
                .all(|(n, p)| n.position == *p || !p.x.is_finite() || !p.y.is_finite()),
            "the graph does not start with the core's nodes"
        );
        let mut overlay = Overlay::default();
        for node in &g.nodes[n0..] {
            let p = node.position;
            let Ok(dense) = core.layers.binary_search(&node.layer) else { return rebuild() };
            if !(p.x.is_finite() && p.y.is_finite()) {
                return rebuild();
            }
            overlay.positions.push(p);
            overlay.layer_of.push(dense as u32);
        }
        let appended = &g.edges[e0..];
        let mut out = arcs_of(appended, e0);
        for &(a, b, arc) in &out {
            let old = |v: u32| (v as usize) < n0;
            if old(a) && old(b) {
                return rebuild();
            }
            let (pa, pb) = (self.position_in(&overlay, a), self.position_in(&overlay, b));
            let (la, lb) = (self.dense_layer_in(&overlay, a), self.dense_layer_in(&overlay, b));
            if la != lb {
                return rebuild();
            }
            let len = (pb - pa).norm();
            if len > 0.0 && arc.cost < len {
                return rebuild();
            }
        }
        let mut inn: Vec<(u32, u32, Arc)> = out.iter().map(|&(a, b, w)| (b, a, w)).collect();
        normalise_arcs(&mut out);
        normalise_arcs(&mut inn);
        overlay.out = out;
        overlay.inn = inn;
        let arcs = core.csr.edge_count() + overlay.out.len();
        let exits_usable = core.exits.usable_within(core.exit_budget.unwrap_or(exit_budget(arcs)));
        SearchGraph { core: self.core.clone(), overlay, exits_usable }
    }

    /// The position of node `v` of a graph with this core and `overlay`
    /// (`v` must be a node of it).
    fn position_in(&self, overlay: &Overlay, v: u32) -> Point {
        let n0 = self.core.positions.len();
        let v = v as usize;
        if v < n0 { self.core.positions[v] } else { overlay.positions[v - n0] }
    }

    /// The dense layer of node `v` of a graph with this core and `overlay`.
    fn dense_layer_in(&self, overlay: &Overlay, v: u32) -> u32 {
        let n0 = self.core.layer_of.len();
        let v = v as usize;
        if v < n0 { self.core.layer_of[v] } else { overlay.layer_of[v - n0] }
    }

    /// The dense layer of `node`.
    fn dense_layer(&self, node: NodeId) -> u32 {
        self.dense_layer_in(&self.overlay, node)
    }

    /// The row of `node`: its arcs in the core's `csr` (none for an overlay
    /// node), then those of `extra`, as `(other end, weight)`.
    #[inline]
    fn row<'a>(
        &'a self,
        csr: &'a CsrGraph,
        extra: &'a [(u32, u32, Arc)],
        node: NodeId,
    ) -> impl Iterator<Item = (NodeId, Arc)> + 'a {
        let (heads, weights): (&[u32], &[Arc]) = if (node as usize) < self.core.positions.len() {
            (csr.neighbors_slice(node), csr.edges_slice(node))
        } else {
            (&[], &[])
        };
        let extra = overlay_row(extra, node);
        heads.iter().copied().zip(weights.iter().copied()).chain(extra.iter().map(|&(_, v, a)| (v, a)))
    }

    /// The arcs leaving `node` as `(head, weight)`.
    pub fn arcs(&self, node: NodeId) -> impl Iterator<Item = (NodeId, Arc)> + '_ {
        self.row(&self.core.csr, &self.overlay.out, node)
    }

    /// The arcs entering `node` as `(tail, weight)`.
    pub fn in_arcs(&self, node: NodeId) -> impl Iterator<Item = (NodeId, Arc)> + '_ {
        self.row(&self.core.reverse, &self.overlay.inn, node)
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.core.positions.len() + self.overlay.positions.len()
    }

    /// The heads of the arcs leaving `node`.
    pub fn neighbors(&self, node: NodeId) -> impl Iterator<Item = NodeId> + '_ {
        self.arcs(node).map(|(v, _)| v)
    }

    /// Position of `node` (from [`ActionGraph::nodes`]).
    pub fn position(&self, node: NodeId) -> Point {
        self.position_in(&self.overlay, node)
    }

    /// The factor `w` in `[0, 1]` of the goal queries' heuristic: the
    /// smallest `cost / length` over all arcs of non-zero length, capped at
    /// 1 (1 when every arc costs at least the straight-line distance it
    /// spans, as every graph the builder makes does; 0 when a node position
    /// is not finite).
    pub fn heuristic_weight(&self) -> f64 {
        self.core.heuristic_weight
    }

    /// Dijkstra from `source` over every node.
    ///
    /// # Panics
    /// When `source` is not a node.
    pub fn dijkstra(&self, source: NodeId) -> ShortestPaths {
        let mut scratch = SearchScratch::with_capacity(self.node_count());
        self.dijkstra_into(source, &mut scratch);
        ShortestPaths { scratch }
    }

    /// Dijkstra from `source` over every node, into a scratch that the
    /// caller keeps between searches (no allocation once it has grown to the
    /// graph). Afterwards [`SearchScratch::cost`] is the shortest cost of
    /// every reachable node.
    ///
    /// # Panics
    /// When `source` is not a node.
    pub fn dijkstra_into(&self, source: NodeId, scratch: &mut SearchScratch) {
        self.search(source, &[], scratch);
    }

    /// The cost of a shortest path from `source` to `goal`, or None when
    /// `goal` is unreachable: an A\* query that stops when `goal` is settled
    /// (see the module documentation for the heuristic). The path is
    /// [`SearchScratch::edges_to`]`(g, goal)`; `scratch` can be kept between
    /// queries, on this graph or another.
    ///
    /// The cost is the same as `self.dijkstra(source).cost(goal)` (up to the
    /// last bits of `f64` rounding when two paths tie); the path may differ
    /// from Dijkstra's when several paths have the same cost.
    ///
    /// # Panics
    /// When `source` or `goal` is not a node.
    pub fn shortest_path(&self, source: NodeId, goal: NodeId, scratch: &mut SearchScratch) -> Option<f64> {
        self.search(source, &[goal], scratch);
        scratch.cost(goal)
    }

    /// Shortest paths from `source` to every node of `goals` in one A\*
    /// search, guided by the nearest goal, that stops when all of them are
    /// settled (or nothing more is reachable). Returns how many distinct
    /// goals are reachable; read each with [`SearchScratch::cost`] and
    /// [`SearchScratch::edges_to`]. An empty `goals` settles every node, as
    /// [`SearchGraph::dijkstra_into`].
    ///
    /// # Panics
    /// When `source` or a goal is not a node.
    pub fn shortest_paths_to(&self, source: NodeId, goals: &[NodeId], scratch: &mut SearchScratch) -> usize {
        self.search(source, goals, scratch);
        let mut reached = 0;
        for (i, &t) in goals.iter().enumerate() {
            if !goals[..i].contains(&t) {
                reached += usize::from(scratch.is_settled(t));
            }
        }
        reached
    }

    /// `L(·, layer)` of the module documentation: the cheapest reduced cost
    /// from every dense layer into `layer`, written to `out` (Dijkstra over
    /// the few layers, backwards).
    fn layer_bounds(&self, layer: u32, out: &mut [f64]) {
        out.fill(f64::INFINITY);
        out[layer as usize] = 0.0;
        if self.core.layers.len() == 1 {
            return;
        }
        let mut heap = BinaryHeap::new();
        heap.push(Reverse((0u64, layer)));
        while let Some(Reverse((bits, b))) = heap.pop() {
            let d = f64::from_bits(bits);
            if d > out[b as usize] {
                continue;
            }
            for &(a, c) in &self.core.layer_in[b as usize] {
                let da = d + c;
                if da < out[a as usize] {
                    out[a as usize] = da;
                    heap.push(Reverse((da.to_bits(), a)));
                }
            }
        }
    }

    /// The one search: A\* towards `goals` (Dijkstra over everything when
    /// empty), with re-opening, stopping when every goal is settled.
    fn search(&self, source: NodeId, goals: &[NodeId], s: &mut SearchScratch) {
        let n = self.node_count();
        assert!((source as usize) < n, "source {source} is not a node of a {n}-node graph");
        for &t in goals {
            assert!((t as usize) < n, "goal {t} is not a node of a {n}-node graph");
        }
        s.begin(n, source);
        let mut remaining = 0usize;
        for (i, &t) in goals.iter().enumerate() {
            remaining += usize::from(!goals[..i].contains(&t));
        }
        let stop_at_goals = !goals.is_empty();
        let (w, lc) = (self.core.heuristic_weight, self.core.layers.len());
        let exit_bound = stop_at_goals && self.exits_usable;
        if exit_bound {
            s.exit_bound.prepare(
                &self.core.exits,
                w,
                goals.iter().map(|&t| (self.dense_layer(t), self.position(t))),
            );
        } else {
            // per goal: its position and its row of layer bounds
            s.goal_pos.extend(goals.iter().map(|&t| self.position(t)));
            s.bounds.resize(goals.len() * lc, 0.0);
            for (i, &t) in goals.iter().enumerate() {
                self.layer_bounds(self.dense_layer(t), &mut s.bounds[i * lc..(i + 1) * lc]);
            }
        }
        let (goal_pos, bounds, through_exits): (&[Point], &[f64], &ExitBound) =
            (&s.goal_pos, &s.bounds, &s.exit_bound);
        // the heuristic of a node, computed once per node and query
        let h = |v: u32| -> f64 {
            if !stop_at_goals {
                return 0.0;
            }
            let (p, layer) = (self.position(v), self.dense_layer(v) as usize);
            if exit_bound {
                return through_exits.at(layer, &p);
            }
            let mut best = f64::INFINITY;
            for (gp, row) in goal_pos.iter().zip(bounds.chunks_exact(lc)) {
                let l = row[layer];
                if l < best {
                    // (w = 0 also stands for non-finite positions: no distance then)
                    let d = if w > 0.0 { w * (gp - p).norm() } else { 0.0 };
                    best = best.min(d + l);
                }
            }
            best
        };
        let open = s.generation << 1;
        let closed = open | 1;
        let labels = &mut s.labels[..];
        let heap = &mut s.heap;
        let h0 = h(source);
        labels[source as usize] = Label { g: 0.0, h: h0, pred: NONE, mark: open, slot: NONE };
        if h0 < f64::INFINITY {
            heap.push(h0, source, labels);
        }
        let mut expanded = 0usize;
        while let Some(node) = heap.pop(labels) {
            let label = &mut labels[node as usize];
            label.mark = closed;
            expanded += 1;
            let g = label.g;
            if stop_at_goals && goals.contains(&node) {
                remaining -= 1;
                if remaining == 0 {
                    break;
                }
            }
            for (next, a) in self.arcs(node) {
                let c = g + a.cost;
                let l = &mut labels[next as usize];
                // a label of an earlier search counts as unreached
                let fresh = l.mark < open;
                let known = if fresh { f64::INFINITY } else { l.g };
                if c < known {
                    if fresh {
                        *l = Label { g: f64::INFINITY, h: h(next), pred: NONE, mark: open, slot: NONE };
                    }
                    if l.h == f64::INFINITY {
                        // no goal can be reached from there: never queued
                        continue;
                    }
                    l.g = c;
                    l.pred = a.edge;
                    let f = c + l.h;
                    if l.slot != NONE {
                        let slot = l.slot;
                        heap.decrease(slot, f, next, labels);
                    } else {
                        // new, or settled before and re-opened
                        l.mark = open;
                        heap.push(f, next, labels);
                    }
                }
            }
        }
        s.expanded = expanded;
    }
}

/// The heuristic weight of a graph: min over arcs of non-zero length of
/// `cost / length`, in `[0, 1]`.
fn admissible_weight(csr: &CsrGraph, positions: &[Point]) -> f64 {
    if positions.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) {
        return 0.0;
    }
    let mut w = 1.0f64;
    for u in 0..csr.node_count() as u32 {
        let pu = positions[u as usize];
        for (&v, a) in csr.neighbors_slice(u).iter().zip(csr.edges_slice(u)) {
            let len = (positions[v as usize] - pu).norm();
            if len > 0.0 && a.cost < w * len {
                // NaN costs compare false and are never relaxed either
                w = a.cost / len;
            }
        }
    }
    w.max(0.0)
}

/// Per-node label of a search.
#[derive(Debug, Clone, Copy, Default)]
struct Label {
    /// Best cost found from the source.
    g: f64,
    /// Heuristic towards the goals.
    h: f64,
    /// The action-graph edge into the node on the best path.
    pred: u32,
    /// `generation << 1` when reached in the current search, `| 1` when
    /// settled; anything smaller is a label of an earlier search.
    mark: u32,
    /// Index in the open list while the node is in it, else `NONE`.
    slot: u32,
}

/// An indexed 4-ary min-heap of `(f, node)` packed into one `u128`: the
/// bits of `f` (>= 0, so they order like the value) above the node, which
/// breaks ties. Each node's [`Label::slot`] follows its place, so a cheaper
/// path moves the node up (decrease-key) instead of adding a second entry.
#[derive(Debug, Clone, Default)]
struct QuadHeap {
    v: Vec<u128>,
}

#[inline]
fn heap_key(f: f64, node: u32) -> u128 {
    // `+ 0.0` turns a -0.0 into +0.0, whose bits order right
    (u128::from((f + 0.0).to_bits()) << 32) | u128::from(node)
}

impl QuadHeap {
    fn clear(&mut self) {
        self.v.clear();
    }

    /// Moves `key` up from slot `i` to its place.
    #[inline]
    fn sift_up(&mut self, mut i: usize, key: u128, labels: &mut [Label]) {
        while i > 0 {
            let p = (i - 1) / 4;
            let parent = self.v[p];
            if parent <= key {
                break;
            }
            self.v[i] = parent;
            labels[parent as u32 as usize].slot = i as u32;
            i = p;
        }
        self.v[i] = key;
        labels[key as u32 as usize].slot = i as u32;
    }

    #[inline]
    fn push(&mut self, f: f64, node: u32, labels: &mut [Label]) {
        let i = self.v.len();
        self.v.push(0);
        self.sift_up(i, heap_key(f, node), labels);
    }

    /// Lowers the key of the node in `slot` to `f`.
    #[inline]
    fn decrease(&mut self, slot: u32, f: f64, node: u32, labels: &mut [Label]) {
        self.sift_up(slot as usize, heap_key(f, node), labels);
    }

    /// Removes the node with the smallest key.
    #[inline]
    fn pop(&mut self, labels: &mut [Label]) -> Option<u32> {
        let last = self.v.pop()?;
        let top = if self.v.is_empty() {
            last
        } else {
            let top = self.v[0];
            // move the hole at the root down to a leaf along the smallest
            // children, then sift `last` up from there (it usually belongs low)
            let len = self.v.len();
            let mut i = 0;
            loop {
                let first = 4 * i + 1;
                if first + 4 <= len {
                    let k = &self.v[first..first + 4];
                    let (ab, iab) = if k[1] < k[0] { (k[1], 1) } else { (k[0], 0) };
                    let (cd, icd) = if k[3] < k[2] { (k[3], 3) } else { (k[2], 2) };
                    let (m, im) = if cd < ab { (cd, icd) } else { (ab, iab) };
                    self.v[i] = m;
                    labels[m as u32 as usize].slot = i as u32;
                    i = first + im;
                } else {
                    if first < len {
                        let (mut m, mut im) = (self.v[first], first);
                        for (j, &k) in self.v.iter().enumerate().take(len).skip(first + 1) {
                            if k < m {
                                (m, im) = (k, j);
                            }
                        }
                        self.v[i] = m;
                        labels[m as u32 as usize].slot = i as u32;
                        i = im;
                    }
                    break;
                }
            }
            self.sift_up(i, last, labels);
            top
        };
        let node = top as u32;
        labels[node as usize].slot = NONE;
        Some(node)
    }
}

/// Buffers of a search, kept by the caller between searches (replans) so
/// a query touches only the nodes it reaches: per-node labels stamped with
/// a generation (never cleared), the open list and the goals. One scratch
/// serves graphs of any size; it grows to the largest.
///
/// After a search it holds the result: [`cost`](Self::cost) and
/// [`edges_to`](Self::edges_to) of every settled node.
#[derive(Debug, Clone)]
pub struct SearchScratch {
    labels: Vec<Label>,
    heap: QuadHeap,
    goal_pos: Vec<Point>,
    /// Per goal, the layer bounds `L(·, layer(goal))`.
    bounds: Vec<f64>,
    /// The exit bound of the current query.
    exit_bound: ExitBound,
    /// Current search; labels with an older mark are stale. Fresh labels
    /// (mark 0) are stale for every generation >= 1.
    generation: u32,
    source: NodeId,
    expanded: usize,
}

impl Default for SearchScratch {
    fn default() -> Self {
        Self::new()
    }
}

impl SearchScratch {
    /// An empty scratch; the first search sizes it.
    pub fn new() -> Self {
        Self::with_capacity(0)
    }

    /// A scratch sized for graphs of `nodes` nodes.
    pub fn with_capacity(nodes: usize) -> Self {
        Self {
            labels: vec![Label::default(); nodes],
            heap: QuadHeap::default(),
            goal_pos: Vec::new(),
            bounds: Vec::new(),
            exit_bound: ExitBound::default(),
            generation: 0,
            source: NONE,
            expanded: 0,
        }
    }

    /// Starts a search: a new generation, labels for `n` nodes.
    fn begin(&mut self, n: usize, source: NodeId) {
        if self.generation >= (u32::MAX >> 1) {
            // the stamps would overflow: forget every label once
            for l in &mut self.labels {
                l.mark = 0;
            }
            self.generation = 0;
        }
        self.generation += 1;
        if self.labels.len() < n {
            self.labels.resize(n, Label::default());
        }
        self.heap.clear();
        self.source = source;
        self.goal_pos.clear();
        self.bounds.clear();
        self.expanded = 0;
    }

    /// Whether `node` was settled by the last search (its cost is final).
    pub fn is_settled(&self, node: NodeId) -> bool {
        self.generation > 0
            && self.labels.get(node as usize).is_some_and(|l| l.mark == (self.generation << 1 | 1))
    }

    /// The shortest cost from the last search's source to `node` when the
    /// search settled it, else None (unreachable, or a goal query stopped
    /// before it).
    pub fn cost(&self, node: NodeId) -> Option<f64> {
        self.is_settled(node).then(|| self.labels[node as usize].g)
    }

    /// The last search's source (None before the first search).
    pub fn source(&self) -> Option<NodeId> {
        (self.generation > 0).then_some(self.source)
    }

    /// How many node expansions the last search made (a node re-opened
    /// after it was settled counts again): the work a goal query saves
    /// against a full search.
    pub fn expanded(&self) -> usize {
        self.expanded
    }

    /// The action-graph edges `(edge, from, to)` from the source to `node`,
    /// in order, or None when the last search did not settle `node`. `g` is
    /// the graph the [`SearchGraph`] was built from.
    pub fn edges_to(&self, g: &ActionGraph, node: NodeId) -> Option<Vec<(u32, NodeId, NodeId)>> {
        if !self.is_settled(node) {
            return None;
        }
        let mut out = Vec::new();
        let mut v = node;
        while v != self.source {
            let e = self.labels[v as usize].pred;
            let edge = &g.edges[e as usize];
            let u = if edge.to == v { edge.from } else { edge.to };
            out.push((e, u, v));
            v = u;
        }
        out.reverse();
        Some(out)
    }
}

/// The result of one full search ([`SearchGraph::dijkstra`]).
#[derive(Debug, Clone)]
pub struct ShortestPaths {
    scratch: SearchScratch,
}

impl ShortestPaths {
    /// Cost from the source to `node` (infinite when unreachable).
    pub fn cost(&self, node: NodeId) -> f64 {
        self.scratch.cost(node).unwrap_or(f64::INFINITY)
    }

    /// The action-graph edges from the source to `node`, in order, or None
    /// when `node` is unreachable.
    pub fn edges_to(&self, g: &ActionGraph, node: NodeId) -> Option<Vec<(u32, NodeId, NodeId)>> {
        self.scratch.edges_to(g, node)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_builder::{Edge, EdgeKind, NodeKind};
    use proptest::prelude::*;

    fn movement(g: &ActionGraph, a: u32, b: u32, stretch: f64) -> Edge {
        let len = (g.nodes[b as usize].position - g.nodes[a as usize].position).norm();
        Edge {
            from: a,
            to: b,
            cost: len * stretch,
            kind: EdgeKind::Shortcut,
            action: "movement".into(),
            target: None,
            undirected: true,
            reliability: None,
            objects: None,
        }
    }

    fn action(from: u32, to: u32, cost: f64) -> Edge {
        Edge {
            from,
            to,
            cost,
            kind: EdgeKind::Action,
            action: "remove_object".into(),
            target: Some("chair1".into()),
            undirected: false,
            reliability: None,
            objects: None,
        }
    }

    /// A layered graph like the builder's: `layers` copies of `points`,
    /// movement edges (cost = length times a stretch >= 1) inside each
    /// layer, actions as zero-length jumps to the same point one layer up
    /// and as self-loops.
    fn layered(
        points: &[(f64, f64)],
        layers: usize,
        moves: &[(usize, usize, usize, f64)],
        actions: &[(usize, usize, f64)],
    ) -> ActionGraph {
        let m = points.len();
        let mut g = ActionGraph::default();
        for layer in 0..layers {
            for &(x, y) in points {
                g.add_node(Point::new(x, y), layer as u32, NodeKind::Gvd);
            }
        }
        for &(layer, a, b, stretch) in moves {
            let base = (layer % layers * m) as u32;
            let e = movement(&g, base + (a % m) as u32, base + (b % m) as u32, stretch);
            g.edges.push(e);
        }
        for &(layer, a, cost) in actions {
            let layer = layer % layers;
            let from = (layer * m + a % m) as u32;
            let to = if layer + 1 < layers { from + m as u32 } else { from };
            g.edges.push(action(from, to, cost));
        }
        g
    }

    fn check_path(
        g: &ActionGraph,
        s: &SearchScratch,
        source: NodeId,
        goal: NodeId,
    ) -> Result<(), TestCaseError> {
        let path = s.edges_to(g, goal).expect("a settled goal has a path");
        let mut at = source;
        let mut sum = 0.0;
        for &(e, u, v) in &path {
            prop_assert_eq!(u, at);
            let edge = &g.edges[e as usize];
            prop_assert!(
                (edge.from == u && edge.to == v) || (edge.undirected && edge.from == v && edge.to == u)
            );
            sum += edge.cost;
            at = v;
        }
        prop_assert_eq!(at, goal);
        let cost = s.cost(goal).unwrap();
        prop_assert!((sum - cost).abs() <= 1e-9 * (1.0 + cost), "path sums to {sum}, cost {cost}");
        Ok(())
    }

    fn same_cost(a: Option<f64>, b: f64) -> bool {
        match a {
            Some(a) => (a - b).abs() <= 1e-9 * (1.0 + b),
            None => b.is_infinite(),
        }
    }

    fn arb_points() -> impl Strategy<Value = Vec<(f64, f64)>> {
        prop::collection::vec((0.0f64..10.0, 0.0f64..10.0), 2..40)
    }

    fn arb_moves() -> impl Strategy<Value = Vec<(usize, usize, usize, f64)>> {
        // stretch 1 (a straight movement edge) half of the time
        let stretch = prop_oneof![Just(1.0), 1.0f64..3.0];
        prop::collection::vec((0usize..4, 0usize..40, 0usize..40, stretch), 0..160)
    }

    fn arb_actions() -> impl Strategy<Value = Vec<(usize, usize, f64)>> {
        let cost = prop_oneof![Just(0.0), 0.0f64..5.0];
        prop::collection::vec((0usize..4, 0usize..40, cost), 0..20)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]

        /// The goal query gives the full Dijkstra's cost for every goal, with
        /// one scratch reused over all queries, and a valid path.
        #[test]
        fn goal_query_matches_full_dijkstra(
            points in arb_points(),
            layers in 1usize..4,
            moves in arb_moves(),
            actions in arb_actions(),
            sources in prop::collection::vec(0usize..160, 1..4),
        ) {
            let g = layered(&points, layers, &moves, &actions);
            // with the exit bound, and with the bound by layers alone
            for sg in [SearchGraph::new(&g), SearchGraph::with_exit_budget(&g, Some(0))] {
            // movement costs >= length, actions of length zero: the heuristic is full strength
            prop_assert_eq!(sg.heuristic_weight(), 1.0);
            let n = g.nodes.len() as u32;
            let mut scratch = SearchScratch::new();
            for source in &sources {
                let source = *source;
                let source = source as u32 % n;
                let full = sg.dijkstra(source);
                for goal in 0..n {
                    let cost = sg.shortest_path(source, goal, &mut scratch);
                    prop_assert!(same_cost(cost, full.cost(goal)), "{source} -> {goal}: {cost:?} vs {}", full.cost(goal));
                    if cost.is_some() {
                        check_path(&g, &scratch, source, goal)?;
                        prop_assert!(scratch.expanded() <= n as usize + 8);
                    }
                }
            }
            }
        }

        /// A graph extended by appended nodes and edges (a query's start and
        /// goal, linked to the graph, as a prepared map's queries are) is the
        /// search graph built from scratch: the same arcs out of and into
        /// every node in the same order, the same positions and weight, and
        /// the same goal queries. Appended parts that could change more than
        /// the rows (an edge between two old nodes, across layers, cheaper
        /// than its length) fall back to the build and are just as equal.
        #[test]
        fn an_extended_graph_is_the_graph_built_anew(
            points in arb_points(),
            layers in 1usize..4,
            moves in arb_moves(),
            actions in arb_actions(),
            ends in prop::collection::vec(((0.0f64..10.0, 0.0f64..10.0), 0usize..4), 1..3),
            links in prop::collection::vec(
                (0usize..3, 0usize..160, prop_oneof![8 => Just(1.0), 8 => 1.0f64..2.0, 1 => 0.2f64..1.0]),
                0..12,
            ),
            old_pair in prop::option::weighted(0.2, (0usize..160, 0usize..160)),
            sources in prop::collection::vec(0usize..170, 1..3),
        ) {
            let base = layered(&points, layers, &moves, &actions);
            let prepared = SearchGraph::new(&base);
            let n0 = base.nodes.len();
            let mut g = base.clone();
            for &((x, y), layer) in &ends {
                g.add_node(Point::new(x, y), (layer % layers) as u32, NodeKind::Gvd);
            }
            let n = g.nodes.len();
            for &(end, to, stretch) in &links {
                let from = (n0 + end % (n - n0)) as u32;
                let e = movement(&g, from, (to % n) as u32, stretch);
                g.edges.push(e);
            }
            if let Some((a, b)) = old_pair {
                let e = movement(&g, (a % n0) as u32, (b % n0) as u32, 1.0);
                g.edges.push(e);
            }
            let fresh = SearchGraph::new(&g);
            let extended = prepared.extended(&g);
            // the overlay is used exactly when the appended part only adds rows
            let appended = &g.edges[base.edges.len()..];
            let adds_rows = old_pair.is_none()
                && appended.iter().all(|e| {
                    let (a, b) = (&g.nodes[e.from as usize], &g.nodes[e.to as usize]);
                    let len = (b.position - a.position).norm();
                    a.layer == b.layer && !(len > 0.0 && e.cost < len)
                });
            prop_assert_eq!(std::sync::Arc::ptr_eq(&extended.core, &prepared.core), adds_rows);
            prop_assert_eq!(extended.node_count(), fresh.node_count());
            prop_assert_eq!(extended.heuristic_weight().to_bits(), fresh.heuristic_weight().to_bits());
            prop_assert_eq!(extended.exits_usable, fresh.exits_usable);
            for v in 0..n as u32 {
                prop_assert_eq!(extended.position(v), fresh.position(v));
                prop_assert_eq!(extended.dense_layer(v), fresh.dense_layer(v));
                let (a, b): (Vec<_>, Vec<_>) = (extended.arcs(v).collect(), fresh.arcs(v).collect());
                prop_assert_eq!(a, b, "arcs out of {}", v);
                let (a, b): (Vec<_>, Vec<_>) = (extended.in_arcs(v).collect(), fresh.in_arcs(v).collect());
                prop_assert_eq!(a, b, "arcs into {}", v);
            }
            let (mut se, mut sf) = (SearchScratch::new(), SearchScratch::new());
            for &source in &sources {
                let source = (source % n) as u32;
                for goal in [n as u32 - 1, 0, source] {
                    let (ce, cf) = (extended.shortest_path(source, goal, &mut se), fresh.shortest_path(source, goal, &mut sf));
                    prop_assert_eq!(ce.map(f64::to_bits), cf.map(f64::to_bits));
                    prop_assert_eq!(se.edges_to(&g, goal), sf.edges_to(&g, goal));
                }
            }
        }

        /// Edges cheaper than their length lower the heuristic weight, and
        /// the query stays exact.
        #[test]
        fn cheap_edges_lower_the_weight(
            points in arb_points(),
            moves in arb_moves(),
            cheap in prop::collection::vec((0usize..40, 0usize..40, 0.0f64..1.0), 1..10),
            source in 0usize..40,
        ) {
            let mut g = layered(&points, 1, &moves, &[]);
            let m = points.len();
            for &(a, b, shrink) in &cheap {
                let e = movement(&g, (a % m) as u32, (b % m) as u32, shrink);
                g.edges.push(e);
            }
            let sg = SearchGraph::new(&g);
            let w = sg.heuristic_weight();
            prop_assert!((0.0..=1.0).contains(&w));
            for e in &g.edges {
                let len = (g.nodes[e.to as usize].position - g.nodes[e.from as usize].position).norm();
                if e.from != e.to {
                    prop_assert!(e.cost >= w * len * (1.0 - 1e-12), "weight {w} overestimates edge {e:?}");
                }
            }
            let source = (source % m) as u32;
            let full = sg.dijkstra(source);
            let mut scratch = SearchScratch::with_capacity(m);
            for goal in 0..m as u32 {
                let cost = sg.shortest_path(source, goal, &mut scratch);
                prop_assert!(same_cost(cost, full.cost(goal)), "{source} -> {goal}: {cost:?} vs {}", full.cost(goal));
                if cost.is_some() {
                    check_path(&g, &scratch, source, goal)?;
                }
            }
        }

        /// Several goals in one search: each gets the full Dijkstra's cost.
        #[test]
        fn multi_goal_query_matches_full_dijkstra(
            points in arb_points(),
            layers in 1usize..4,
            moves in arb_moves(),
            actions in arb_actions(),
            goals in prop::collection::vec(0usize..160, 0..6),
        ) {
            let g = layered(&points, layers, &moves, &actions);
            for sg in [SearchGraph::new(&g), SearchGraph::with_exit_budget(&g, Some(0))] {
            let n = g.nodes.len();
            let goals: Vec<u32> = goals.iter().map(|&t| (t % n) as u32).collect();
            let full = sg.dijkstra(0);
            let mut scratch = SearchScratch::new();
            let reached = sg.shortest_paths_to(0, &goals, &mut scratch);
            let mut distinct = goals.clone();
            distinct.sort_unstable();
            distinct.dedup();
            prop_assert_eq!(reached, distinct.iter().filter(|&&t| full.cost(t).is_finite()).count());
            for &t in &goals {
                prop_assert!(same_cost(scratch.cost(t), full.cost(t)));
                if scratch.cost(t).is_some() {
                    check_path(&g, &scratch, 0, t)?;
                }
            }
            if goals.is_empty() {
                for t in 0..n as u32 {
                    prop_assert!(same_cost(scratch.cost(t), full.cost(t)));
                }
            }
            }
        }

        /// `dijkstra_into` with a reused scratch is `dijkstra`, bit for bit.
        #[test]
        fn dijkstra_into_matches_dijkstra(
            points in arb_points(),
            layers in 1usize..4,
            moves in arb_moves(),
            actions in arb_actions(),
        ) {
            let g = layered(&points, layers, &moves, &actions);
            let sg = SearchGraph::new(&g);
            let mut scratch = SearchScratch::new();
            // dirty it with a goal query first
            sg.shortest_path(0, (g.nodes.len() - 1) as u32, &mut scratch);
            sg.dijkstra_into(0, &mut scratch);
            let full = sg.dijkstra(0);
            for t in 0..g.nodes.len() as u32 {
                prop_assert_eq!(scratch.cost(t).unwrap_or(f64::INFINITY).to_bits(), full.cost(t).to_bits());
                prop_assert_eq!(scratch.edges_to(&g, t), full.edges_to(&g, t));
            }
        }
    }

    /// The first version's Dijkstra (std's binary heap, ties by node
    /// index): the reference for costs and predecessor edges.
    fn reference_dijkstra(sg: &SearchGraph, source: NodeId) -> (Vec<f64>, Vec<u32>) {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        #[derive(PartialEq)]
        struct Key(f64);
        impl Eq for Key {}
        impl PartialOrd for Key {
            fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Key {
            fn cmp(&self, o: &Self) -> std::cmp::Ordering {
                self.0.total_cmp(&o.0)
            }
        }
        let n = sg.node_count();
        let mut dist = vec![f64::INFINITY; n];
        let mut pred = vec![NONE; n];
        let mut heap = BinaryHeap::new();
        dist[source as usize] = 0.0;
        heap.push(Reverse((Key(0.0), source)));
        while let Some(Reverse((Key(cost), node))) = heap.pop() {
            if cost > dist[node as usize] {
                continue;
            }
            for (next, a) in sg.arcs(node) {
                let c = cost + a.cost;
                if c < dist[next as usize] {
                    dist[next as usize] = c;
                    pred[next as usize] = a.edge;
                    heap.push(Reverse((Key(c), next)));
                }
            }
        }
        (dist, pred)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// `dijkstra` gives the first version's costs and predecessor edges
        /// bit for bit (graph-only plans do not change), also with ties.
        #[test]
        fn dijkstra_is_the_binary_heap_version(
            points in prop::collection::vec((0u8..4, 0u8..4), 2..30),
            layers in 1usize..3,
            moves in arb_moves(),
            actions in arb_actions(),
        ) {
            // integer points: many equal-cost paths
            let points: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x as f64, y as f64)).collect();
            let g = layered(&points, layers, &moves, &actions);
            let sg = SearchGraph::new(&g);
            let full = sg.dijkstra(0);
            let (dist, pred) = reference_dijkstra(&sg, 0);
            for t in 0..g.nodes.len() as u32 {
                prop_assert_eq!(full.cost(t).to_bits(), dist[t as usize].to_bits());
                if t != 0 && dist[t as usize].is_finite() {
                    prop_assert_eq!(full.scratch.labels[t as usize].pred, pred[t as usize]);
                }
            }
        }
    }

    /// The 3 x 3 grid of unit squares with diagonals.
    fn grid3() -> ActionGraph {
        let pts: Vec<(f64, f64)> = (0..9).map(|i| ((i % 3) as f64, (i / 3) as f64)).collect();
        let mut moves = Vec::new();
        for j in 0..3 {
            for i in 0..3 {
                let c = j * 3 + i;
                if i < 2 {
                    moves.push((0, c, c + 1, 1.0));
                }
                if j < 2 {
                    moves.push((0, c, c + 3, 1.0));
                }
                if i < 2 && j < 2 {
                    moves.push((0, c, c + 4, 1.0));
                    moves.push((0, c + 1, c + 3, 1.0));
                }
            }
        }
        layered(&pts, 1, &moves, &[])
    }

    #[test]
    fn goal_query_on_a_grid() {
        let g = grid3();
        let sg = SearchGraph::new(&g);
        assert_eq!(sg.heuristic_weight(), 1.0);
        let mut s = SearchScratch::new();
        assert_eq!(s.source(), None);
        assert_eq!(s.cost(0), None);
        let cost = sg.shortest_path(0, 8, &mut s).unwrap();
        assert!((cost - 2.0 * 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(s.source(), Some(0));
        let path: Vec<_> = s.edges_to(&g, 8).unwrap().iter().map(|&(_, u, v)| (u, v)).collect();
        assert_eq!(path, vec![(0, 4), (4, 8)]);
        // the straight diagonal: only the nodes on it are expanded
        assert_eq!(s.expanded(), 3);
        // the source itself
        assert_eq!(sg.shortest_path(4, 4, &mut s), Some(0.0));
        assert_eq!(s.edges_to(&g, 4), Some(Vec::new()));
        // a goal query leaves far nodes unsettled, and says so
        sg.shortest_path(0, 1, &mut s);
        assert_eq!(s.cost(8), None);
        assert_eq!(s.edges_to(&g, 8), None);
    }

    #[test]
    fn unreachable_goals_and_one_way_actions() {
        let mut g = grid3();
        g.add_node(Point::new(5.0, 5.0), 1, NodeKind::Goal);
        g.add_node(Point::new(9.0, 9.0), 0, NodeKind::Gvd);
        // an action from node 8 into layer 1 (other position, costlier than the distance)
        let a = action(8, 9, 10.0);
        g.edges.push(a);
        let sg = SearchGraph::new(&g);
        let mut s = SearchScratch::new();
        assert_eq!(sg.shortest_path(0, 10, &mut s), None, "node 10 is isolated");
        let c = sg.shortest_path(0, 9, &mut s).unwrap();
        assert!((c - (2.0 * 2f64.sqrt() + 10.0)).abs() < 1e-12);
        assert_eq!(sg.shortest_path(9, 0, &mut s), None, "actions are one-way");
        assert_eq!(sg.shortest_paths_to(0, &[9, 10, 9], &mut s), 1);
    }

    #[test]
    fn a_scratch_serves_graphs_of_any_size() {
        let small = grid3();
        let big = layered(&(0..50).map(|i| (i as f64, 0.0)).collect::<Vec<_>>(), 1, &[(0, 0, 49, 1.0)], &[]);
        let (ss, sb) = (SearchGraph::new(&small), SearchGraph::new(&big));
        let mut s = SearchScratch::new();
        assert_eq!(sb.shortest_path(0, 49, &mut s), Some(49.0));
        assert!((ss.shortest_path(0, 8, &mut s).unwrap() - 2.0 * 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(s.cost(49), None, "labels of the big graph's search are stale");
        assert_eq!(sb.shortest_path(0, 49, &mut s), Some(49.0));
    }

    #[test]
    fn generation_stamps_wrap_around() {
        let g = grid3();
        let sg = SearchGraph::new(&g);
        let mut s = SearchScratch::new();
        sg.dijkstra_into(0, &mut s);
        s.generation = (u32::MAX >> 1) - 1;
        for _ in 0..4 {
            assert_eq!(sg.shortest_path(0, 1, &mut s), Some(1.0));
            assert_eq!(s.cost(8), None, "no label of an earlier search looks current");
        }
        assert!(s.generation < 8);
        sg.dijkstra_into(0, &mut s);
        assert!(s.cost(8).is_some());
    }

    #[test]
    fn non_finite_positions_switch_the_heuristic_off() {
        let mut g = grid3();
        g.nodes[4].position = Point::new(f64::NAN, 0.0);
        let sg = SearchGraph::new(&g);
        assert_eq!(sg.heuristic_weight(), 0.0);
        let mut s = SearchScratch::new();
        assert_eq!(sg.shortest_path(0, 8, &mut s).map(|c| c.is_finite()), Some(true));
    }

    #[test]
    fn quad_heap_pops_in_order() {
        let mut h = QuadHeap::default();
        let keys = [5.0, 1.0, 3.0, 3.0, 0.0, 9.0, 2.5, 7.0, 1.0, 4.0, 8.0, 6.0, 0.5, 3.0, 2.0, 0.25];
        let mut labels = vec![Label { slot: NONE, ..Label::default() }; keys.len()];
        for (i, &f) in keys.iter().enumerate() {
            h.push(f, i as u32, &mut labels);
        }
        // decrease-key: node 5 from 9.0 to 0.75, node 13 from 3.0 to 3.0 (no change)
        let mut keys = keys;
        keys[5] = 0.75;
        h.decrease(labels[5].slot, 0.75, 5, &mut labels);
        h.decrease(labels[13].slot, 3.0, 13, &mut labels);
        for (i, l) in labels.iter().enumerate() {
            assert_eq!(h.v[l.slot as usize] as u32, i as u32, "slots follow the entries");
        }
        let mut out = Vec::new();
        while let Some(node) = h.pop(&mut labels) {
            assert_eq!(labels[node as usize].slot, NONE);
            out.push(node);
        }
        let mut want: Vec<u32> = (0..keys.len() as u32).collect();
        want.sort_by(|&a, &b| keys[a as usize].total_cmp(&keys[b as usize]).then(a.cmp(&b)));
        assert_eq!(out, want);
    }
}
