//! Shortening a run of movement steps inside one layer.
//!
//! 1. **String pulling**: from each kept node, jump to the farthest later
//!    node of the run that the footprint reaches in one straight
//!    collision-free sweep.
//! 2. **Bend relaxation**: each remaining bend may move to any node of its
//!    layer within [`RELAX_RADIUS`] of it (the nodes close around obstacles
//!    sit where a shortest path bends) when that shortens the two segments
//!    beside it and both still sweep free; then string pulling runs again.
//!
//! Every new segment passes the same sweep test as graph edges, so a
//! shortened run is as safe as a graph path, and never longer.

use actgraph_builder::{ActionGraph, NodeId};
use actgraph_geometry::{Footprint, ObstacleSet, Point};

/// How far a bend may move in one relaxation step, metres.
pub const RELAX_RADIUS: f64 = 1.5;

/// The nodes of one layer bucketed in square cells of [`RELAX_RADIUS`].
///
/// The buckets of one graph are shared behind an `Arc`; those of a graph
/// with nodes appended ([`NodeBuckets::extended`]) add the appended nodes
/// of the layer on top, without copying the shared ones.
#[derive(Debug, Clone)]
pub struct NodeBuckets {
    cells: std::sync::Arc<std::collections::HashMap<(i64, i64), Vec<NodeId>>>,
    layer: u32,
    /// How many nodes the graph of `cells` had.
    nodes: usize,
    /// Appended nodes of the layer with their cells.
    extra: Vec<((i64, i64), NodeId)>,
}

impl NodeBuckets {
    /// Buckets the nodes of `layer`.
    pub fn new(graph: &ActionGraph, layer: u32) -> Self {
        let mut cells: std::collections::HashMap<(i64, i64), Vec<NodeId>> = std::collections::HashMap::new();
        for (i, n) in graph.nodes.iter().enumerate() {
            if n.layer == layer {
                cells.entry(Self::key(&n.position)).or_default().push(i as NodeId);
            }
        }
        Self { cells: std::sync::Arc::new(cells), layer, nodes: graph.nodes.len(), extra: Vec::new() }
    }

    /// The buckets of `graph`'s layer when `graph` is the graph these
    /// buckets were made from with nodes appended: the shared buckets plus
    /// the appended nodes of the layer (the same set of nodes per cell as
    /// [`NodeBuckets::new`]`(graph, layer)`). Appended nodes of `self` are
    /// dropped first; a graph with fewer nodes than the shared buckets' is
    /// bucketed anew.
    pub fn extended(&self, graph: &ActionGraph) -> Self {
        if graph.nodes.len() < self.nodes {
            return Self::new(graph, self.layer);
        }
        let extra = (self.nodes..graph.nodes.len())
            .filter(|&i| graph.nodes[i].layer == self.layer)
            .map(|i| (Self::key(&graph.nodes[i].position), i as NodeId))
            .collect();
        Self { cells: self.cells.clone(), layer: self.layer, nodes: self.nodes, extra }
    }

    /// The layer bucketed.
    pub fn layer(&self) -> u32 {
        self.layer
    }

    fn key(p: &Point) -> (i64, i64) {
        ((p.x / RELAX_RADIUS).floor() as i64, (p.y / RELAX_RADIUS).floor() as i64)
    }

    /// Nodes within [`RELAX_RADIUS`] of `p` (and a few more from the same cells).
    fn near(&self, p: &Point) -> impl Iterator<Item = NodeId> + '_ {
        let (cx, cy) = Self::key(p);
        (-1..=1).flat_map(move |dy| (-1..=1).map(move |dx| (cx + dx, cy + dy))).flat_map(move |k| {
            let shared = self.cells.get(&k).into_iter().flatten().copied();
            shared.chain(self.extra.iter().filter(move |(c, _)| *c == k).map(|&(_, n)| n))
        })
    }
}

/// What shortening needs to see of the graph and the world.
pub struct ShortenContext<'a> {
    /// The graph (node positions and layers).
    pub graph: &'a ActionGraph,
    /// The layer's obstacles.
    pub obstacles: &'a ObstacleSet,
    /// The robot footprint.
    pub footprint: &'a Footprint,
    /// The layer's nodes by position.
    pub buckets: &'a NodeBuckets,
}

impl ShortenContext<'_> {
    fn pos(&self, n: NodeId) -> Point {
        self.graph.nodes[n as usize].position
    }

    fn free(&self, a: NodeId, b: NodeId) -> bool {
        self.obstacles.sweep_free(&self.pos(a), &self.pos(b), self.footprint)
    }

    fn dist(&self, a: NodeId, b: NodeId) -> f64 {
        (self.pos(b) - self.pos(a)).norm()
    }
}

/// String pulling over node ids (first and last kept).
pub fn pull_string(run: &[NodeId], ctx: &ShortenContext<'_>) -> Vec<NodeId> {
    if run.len() <= 2 {
        return run.to_vec();
    }
    let mut keep = vec![run[0]];
    let mut i = 0;
    while i < run.len() - 1 {
        let mut next = i + 1;
        for j in (i + 2..run.len()).rev() {
            if ctx.free(run[i], run[j]) {
                next = j;
                break;
            }
        }
        keep.push(run[next]);
        i = next;
    }
    keep
}

/// Moves bends to nearby graph nodes while that shortens the run.
fn relax_bends(run: &mut [NodeId], ctx: &ShortenContext<'_>) -> bool {
    let mut improved = false;
    let mut cands: Vec<(f64, NodeId)> = Vec::new();
    for i in 1..run.len().saturating_sub(1) {
        let (prev, cur, next) = (run[i - 1], run[i], run[i + 1]);
        let current = ctx.dist(prev, cur) + ctx.dist(cur, next);
        cands.clear();
        let pc = ctx.pos(cur);
        for n in ctx.buckets.near(&pc) {
            if n == cur || (ctx.pos(n) - pc).norm() > RELAX_RADIUS {
                continue;
            }
            let c = ctx.dist(prev, n) + ctx.dist(n, next);
            if c < current - 1e-9 {
                cands.push((c, n));
            }
        }
        cands.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        cands.dedup_by_key(|c| c.1);
        if let Some(&(_, n)) = cands.iter().take(12).find(|&&(_, n)| ctx.free(prev, n) && ctx.free(n, next)) {
            run[i] = n;
            improved = true;
        }
    }
    improved
}

/// String pulling, then up to `rounds` rounds of bend relaxation each
/// followed by string pulling.
pub fn shorten_run(run: &[NodeId], ctx: &ShortenContext<'_>, rounds: usize) -> Vec<NodeId> {
    let mut path = pull_string(run, ctx);
    for _ in 0..rounds {
        if !relax_bends(&mut path, ctx) {
            break;
        }
        path = pull_string(&path, ctx);
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_builder::NodeKind;
    use actgraph_geometry::{Aabb, Obstacle, ObstacleKind, PlacedShape};

    #[test]
    fn pulls_a_zigzag_straight_and_keeps_the_bend_around_an_obstacle() {
        let mut g = ActionGraph::default();
        for (x, y) in [(0.5, 0.5), (1.0, 0.9), (1.5, 0.5), (2.0, 0.9), (2.5, 0.5)] {
            g.add_node(Point::new(x, y), 0, NodeKind::Gvd);
        }
        let bounds = Some(Aabb::new(Point::new(0.0, 0.0), Point::new(3.0, 3.0)));
        let empty = ObstacleSet::new(vec![], bounds, None, 1.0);
        let fp = Footprint::circle(0.2).unwrap();
        let buckets = NodeBuckets::new(&g, 0);
        let ctx = ShortenContext { graph: &g, obstacles: &empty, footprint: &fp, buckets: &buckets };
        assert_eq!(shorten_run(&[0, 1, 2, 3, 4], &ctx, 2), vec![0, 4]);
        // a disc between the ends forces a bend
        let disc = Obstacle::new(
            "d",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(1.5, 0.45), radius: 0.1 },
        );
        let blocked = ObstacleSet::new(vec![disc], bounds, None, 1.0);
        let ctx = ShortenContext { graph: &g, obstacles: &blocked, footprint: &fp, buckets: &buckets };
        let run = shorten_run(&[0, 1, 3, 4], &ctx, 2);
        assert_eq!(run.first(), Some(&0));
        assert_eq!(run.last(), Some(&4));
        assert!(run.len() >= 3);
        for w in run.windows(2) {
            assert!(blocked.sweep_free(
                &g.nodes[w[0] as usize].position,
                &g.nodes[w[1] as usize].position,
                &fp
            ));
        }
    }
}
