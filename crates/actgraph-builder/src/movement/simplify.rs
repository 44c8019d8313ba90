//! Graph simplification (Fig. 2.3 d): dead-end branches shorter than a
//! threshold are pruned, and every chain of degree-2 vertices between two
//! junctions is replaced by a Douglas-Peucker polyline whose pieces are
//! short enough, stay within a tolerance of the chain, and are swept
//! collision-free by the footprint.

use super::{Gvd, MovementSettings};
use actgraph_geometry::distance::distance_point_segment;
use actgraph_geometry::{Footprint, ObstacleSet, Point};

/// A simplified graph: positions, clearances, undirected edges.
#[derive(Debug, Clone, Default)]
pub struct Simplified {
    /// Node positions.
    pub points: Vec<Point>,
    /// Node clearances.
    pub clearance: Vec<f64>,
    /// Undirected edges.
    pub edges: Vec<[u32; 2]>,
}

/// The alive edges at each vertex, in edge order (compressed rows: one
/// allocation, not one per vertex).
struct Adjacency {
    start: Vec<u32>,
    list: Vec<u32>,
}

impl Adjacency {
    fn new(n: usize, edges: &[[u32; 2]], alive: &[bool]) -> Self {
        let mut start = vec![0u32; n + 1];
        for (e, _) in edges.iter().zip(alive).filter(|(_, a)| **a) {
            start[e[0] as usize + 1] += 1;
            start[e[1] as usize + 1] += 1;
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut fill: Vec<u32> = start[..n].to_vec();
        let mut list = vec![0u32; start[n] as usize];
        for (k, (e, _)) in edges.iter().zip(alive).enumerate().filter(|(_, (_, a))| **a) {
            for v in *e {
                list[fill[v as usize] as usize] = k as u32;
                fill[v as usize] += 1;
            }
        }
        Self { start, list }
    }

    /// The alive edges at `v`.
    fn of(&self, v: u32) -> &[u32] {
        &self.list[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }

    fn degree(&self, v: u32) -> usize {
        (self.start[v as usize + 1] - self.start[v as usize]) as usize
    }
}

fn other(e: &[u32; 2], v: u32) -> u32 {
    if e[0] == v { e[1] } else { e[0] }
}

/// Removes dead-end branches (leaf to junction) shorter than `limit`.
fn prune(g: &Gvd, limit: f64, alive: &mut [bool]) {
    let n = g.points.len();
    let adj = Adjacency::new(n, &g.edges, alive);
    for leaf in 0..n {
        if adj.degree(leaf as u32) != 1 {
            continue;
        }
        let mut chain = Vec::new();
        let mut length = 0.0;
        let (mut v, mut prev_edge) = (leaf as u32, u32::MAX);
        loop {
            let next = adj.of(v).iter().copied().find(|&e| e != prev_edge && alive[e as usize]);
            let Some(e) = next else { break };
            let w = other(&g.edges[e as usize], v);
            length += (g.points[w as usize] - g.points[v as usize]).norm();
            chain.push(e);
            if length >= limit {
                chain.clear();
                break;
            }
            if adj.degree(w) != 2 {
                if adj.degree(w) < 3 {
                    chain.clear(); // an isolated piece: keep it
                }
                break;
            }
            prev_edge = e;
            v = w;
        }
        for e in chain {
            alive[e as usize] = false;
        }
    }
}

/// Simplifies the GVD as described in the module docs.
pub fn simplify(
    g: &Gvd,
    set: &ObstacleSet,
    footprint: &Footprint,
    settings: &MovementSettings,
) -> Simplified {
    let n = g.points.len();
    let mut alive = vec![true; g.edges.len()];
    // raster walls grow combs of short spurs: prune at least a few cells
    let limit = match set.grid() {
        Some(grid) => settings.prune_length.max(settings.map_prune_cells * grid.grid().resolution()),
        None => settings.prune_length,
    };
    if limit > 0.0 {
        // twice: removing a spur can turn a junction into a chain ending in another spur
        prune(g, limit, &mut alive);
        prune(g, limit, &mut alive);
    }
    let adj = Adjacency::new(n, &g.edges, &alive);
    // junctions and leaves: where chains start and end
    let key = |v: u32| adj.degree(v) != 2;
    let mut edge_done = vec![false; g.edges.len()];

    // the chains between junctions (and leaves), walked in index order
    let walk = |start: u32, first_edge: u32, edge_done: &mut Vec<bool>| -> Vec<u32> {
        let mut chain = vec![start];
        let (mut v, mut e) = (start, first_edge);
        loop {
            edge_done[e as usize] = true;
            let w = other(&g.edges[e as usize], v);
            chain.push(w);
            if key(w) || w == start {
                break;
            }
            let next = adj.of(w).iter().copied().find(|&x| !edge_done[x as usize]);
            match next {
                Some(x) => {
                    v = w;
                    e = x;
                }
                None => break,
            }
        }
        chain
    };
    let mut chains = Vec::new();
    for v in 0..n as u32 {
        if !key(v) {
            continue;
        }
        for &e in adj.of(v) {
            if !edge_done[e as usize] {
                chains.push(walk(v, e, &mut edge_done));
            }
        }
    }
    // pure cycles (no junction on them)
    for v in 0..n as u32 {
        for &e in adj.of(v) {
            if !edge_done[e as usize] {
                chains.push(walk(v, e, &mut edge_done));
            }
        }
    }

    // each chain's Douglas-Peucker pieces (their sweep tests on both cores
    // for large graphs), then the nodes and edges in chain order, so the
    // result does not depend on the number of threads
    let parallel = chains.iter().map(Vec::len).sum::<usize>() >= super::PARALLEL_SWEEPS;
    let pieces = super::map_in_order(&chains, parallel, |chain| {
        let pts: Vec<Point> = chain.iter().map(|&v| g.points[v as usize]).collect();
        let clr: Vec<f64> = chain.iter().map(|&v| g.clearance[v as usize]).collect();
        let mut keep = Vec::new();
        let chain_ref = Chain { pts: &pts, clearance: &clr };
        douglas_peucker(&chain_ref, 0, pts.len() - 1, set, footprint, settings, &mut keep);
        keep
    });
    let mut out_index = vec![u32::MAX; n];
    let mut out = Simplified::default();
    let mut node = |v: u32, out: &mut Simplified| -> u32 {
        if out_index[v as usize] == u32::MAX {
            out.points.push(g.points[v as usize]);
            out.clearance.push(g.clearance[v as usize]);
            out_index[v as usize] = (out.points.len() - 1) as u32;
        }
        out_index[v as usize]
    };
    for (chain, keep) in chains.iter().zip(pieces) {
        for (i, j) in keep {
            let (a, b) = (node(chain[i], &mut out), node(chain[j], &mut out));
            if a != b {
                out.edges.push([a.min(b), a.max(b)]);
            }
        }
    }
    out.edges.sort_unstable();
    out.edges.dedup();
    out
}

/// A chain's vertices with their clearance lower bounds.
struct Chain<'a> {
    pts: &'a [Point],
    clearance: &'a [f64],
}

impl Chain<'_> {
    fn free(&self, i: usize, j: usize, set: &ObstacleSet, footprint: &Footprint) -> bool {
        let (a, b) = (self.pts[i], self.pts[j]);
        super::free_by_clearance(self.clearance[i], self.clearance[j], (b - a).norm(), footprint.radius())
            || set.sweep_free(&a, &b, footprint)
    }
}

/// Keeps pieces `(i, j)` of the chain `pts[lo..=hi]`.
fn douglas_peucker(
    chain: &Chain<'_>,
    lo: usize,
    hi: usize,
    set: &ObstacleSet,
    footprint: &Footprint,
    settings: &MovementSettings,
    keep: &mut Vec<(usize, usize)>,
) {
    let pts = chain.pts;
    if hi == lo + 1 {
        if chain.free(lo, hi, set, footprint) {
            keep.push((lo, hi));
        }
        return;
    }
    let (a, b) = (pts[lo], pts[hi]);
    let mut worst = (0.0, (lo + hi) / 2);
    for (k, p) in pts.iter().enumerate().take(hi).skip(lo + 1) {
        let d = distance_point_segment(p, &a, &b);
        if d > worst.0 {
            worst = (d, k);
        }
    }
    let length = (b - a).norm();
    if worst.0 <= settings.chain_tolerance
        && length <= settings.max_chain_segment
        && chain.free(lo, hi, set, footprint)
    {
        keep.push((lo, hi));
        return;
    }
    let split = if worst.0 > settings.chain_tolerance { worst.1 } else { (lo + hi) / 2 };
    douglas_peucker(chain, lo, split, set, footprint, settings, keep);
    douglas_peucker(chain, split, hi, set, footprint, settings, keep);
}
