//! Any-angle search over the action graph (Lazy Theta*, Nash, Koenig &
//! Tovey 2010, on a general graph instead of a grid).
//!
//! A node reached by a movement edge may take its predecessor's parent as
//! its own parent when the footprint sweeps the straight segment between
//! them collision-free, so paths are not forced to zig-zag along graph
//! edges. The check is lazy: a node is assumed visible from the parent when
//! it is queued and checked once when it is expanded; if the sweep fails,
//! the node falls back to its best expanded graph neighbour (the plain
//! graph edge, which is always collision-free). Action edges are taken as
//! they are and start a new straight run in their head's layer.
//!
//! Every movement segment of a result is either a graph edge or a segment
//! that passed the sweep test, so paths are as safe as graph paths and
//! never longer. With a goal position the search is A* with the Euclidean
//! heuristic (admissible: movement costs are lengths, action costs >= 0).

use crate::search::SearchGraph;
use actgraph_builder::{ActionGraph, NodeId};
use actgraph_geometry::{Footprint, ObstacleSet, Point};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

const NONE: u32 = u32::MAX;

/// How a node was reached from its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Link {
    /// Not reached.
    Unreached,
    /// The source.
    Source,
    /// A straight movement segment from the parent (same layer).
    Straight,
    /// The action edge with this index.
    Action(u32),
}

/// The search tree of one any-angle search.
#[derive(Debug, Clone)]
pub struct AnyAngleTree {
    /// Cost from the source.
    pub cost: Vec<f64>,
    /// Parent node.
    pub parent: Vec<u32>,
    /// How each node hangs off its parent.
    pub link: Vec<Link>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    f: f64,
    node: u32,
}
impl Eq for Entry {}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.f.total_cmp(&self.f).then_with(|| other.node.cmp(&self.node))
    }
}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Runs the search from `source`. `layer_sets[k]` are layer k's obstacles.
/// With `goal = Some((node, position))` the search stops when that node is
/// expanded (A*); otherwise it expands every node (Dijkstra order).
pub fn any_angle_search(
    g: &ActionGraph,
    sg: &SearchGraph,
    source: NodeId,
    goal: Option<(NodeId, Point)>,
    layer_sets: &[&ObstacleSet],
    footprint: &Footprint,
) -> AnyAngleTree {
    let n = g.nodes.len();
    let pos = |v: u32| g.nodes[v as usize].position;
    let h = |v: u32| goal.map_or(0.0, |(_, gp)| (gp - pos(v)).norm());
    let mut cost = vec![f64::INFINITY; n];
    let mut parent = vec![NONE; n];
    let mut link = vec![Link::Unreached; n];
    let mut closed = vec![false; n];
    let mut heap = BinaryHeap::new();
    cost[source as usize] = 0.0;
    link[source as usize] = Link::Source;
    heap.push(Entry { f: h(source), node: source });
    while let Some(Entry { node: s, .. }) = heap.pop() {
        if closed[s as usize] {
            continue;
        }
        // lazy visibility check of the assumed straight segment
        if link[s as usize] == Link::Straight {
            let p = parent[s as usize];
            let layer = g.nodes[s as usize].layer as usize;
            let direct_edge = sg.arcs(p).any(|(t, a)| t == s && g.edges[a.edge as usize].kind.is_movement());
            if !direct_edge && !layer_sets[layer].sweep_free(&pos(p), &pos(s), footprint) {
                // fall back to the best expanded movement neighbour
                let mut best = (f64::INFINITY, NONE);
                for (t, a) in sg.in_arcs(s) {
                    if closed[t as usize] && g.edges[a.edge as usize].kind.is_movement() {
                        let c = cost[t as usize] + a.cost;
                        if c < best.0 || (c == best.0 && t < best.1) {
                            best = (c, t);
                        }
                    }
                }
                if best.1 == NONE {
                    continue; // cannot happen: s was queued from an expanded neighbour
                }
                cost[s as usize] = best.0;
                parent[s as usize] = best.1;
            }
        }
        closed[s as usize] = true;
        if goal.is_some_and(|(gn, _)| gn == s) {
            break;
        }
        let gs = cost[s as usize];
        for (t, a) in sg.arcs(s) {
            if closed[t as usize] {
                continue;
            }
            let edge = &g.edges[a.edge as usize];
            let (c, p, l) = if !edge.kind.is_movement() {
                (gs + a.cost, s, Link::Action(a.edge))
            } else {
                let ps = parent[s as usize];
                if link[s as usize] == Link::Straight
                    && g.nodes[ps as usize].layer == g.nodes[t as usize].layer
                {
                    (cost[ps as usize] + (pos(t) - pos(ps)).norm(), ps, Link::Straight)
                } else {
                    (gs + a.cost, s, Link::Straight)
                }
            };
            if c < cost[t as usize] {
                cost[t as usize] = c;
                parent[t as usize] = p;
                link[t as usize] = l;
                heap.push(Entry { f: c + h(t), node: t });
            }
        }
    }
    // nodes queued but never expanded keep unverified links: forget them
    for v in 0..n {
        if !closed[v] {
            cost[v] = f64::INFINITY;
            parent[v] = NONE;
            link[v] = Link::Unreached;
        }
    }
    AnyAngleTree { cost, parent, link }
}

impl AnyAngleTree {
    /// The chain of `(parent, node, link)` from the source to `node`, or
    /// None when `node` was not reached.
    pub fn chain_to(&self, node: NodeId) -> Option<Vec<(NodeId, NodeId, Link)>> {
        if !self.cost[node as usize].is_finite() {
            return None;
        }
        let mut out = Vec::new();
        let mut v = node;
        while self.link[v as usize] != Link::Source {
            let p = self.parent[v as usize];
            out.push((p, v, self.link[v as usize]));
            v = p;
        }
        out.reverse();
        Some(out)
    }
}
