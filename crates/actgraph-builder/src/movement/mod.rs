//! The movement action possibility graph `G^m` (Fig. 2.3): GVD considering
//! obstacle shapes, valid nodes for the footprint, simplification, nodes
//! around obstacles, and Delaunay shortcuts whose swept footprint is free.

mod corners;
mod gvd;
mod link;
mod nearest;
mod patch;
mod simplify;

pub use crate::settings::MovementSettings;
pub use corners::{CORNER_EPSILON, corner_nodes};
pub use gvd::{Gvd, GvdStats, generalized_voronoi};
pub use link::{link_candidates, link_candidates_near};
pub use nearest::NearestNodes;
pub use patch::{patch_movement_graph, patch_movement_graph_change, patch_window};
pub use simplify::{Simplified, simplify};

use actgraph_geometry::delaunay::triangulate;
use actgraph_geometry::{Footprint, ObstacleSet, Point};
use std::collections::BTreeSet;

/// Where a movement node comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MoveNodeKind {
    /// A vertex of the simplified GVD.
    Gvd,
    /// A node close around an obstacle.
    Corner,
}

/// Where a movement edge comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MoveEdgeKind {
    /// A piece of the simplified GVD.
    Gvd,
    /// A Delaunay shortcut.
    Shortcut,
}

/// Counts of one movement graph.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct MovementStats {
    /// GVD construction counts.
    pub gvd: GvdStats,
    /// Nodes after simplification.
    pub gvd_nodes: usize,
    /// Nodes around obstacles.
    pub corner_nodes: usize,
    /// Edges of the simplified GVD.
    pub gvd_edges: usize,
    /// Delaunay edges tested for a shortcut.
    pub delaunay_candidates: usize,
    /// Delaunay shortcuts added.
    pub shortcut_edges: usize,
    /// Nodes taken over from the prior layer's graph (0: built from scratch;
    /// see [`patch_movement_graph`]).
    pub reused_nodes: usize,
}

/// The movement graph of one obstacle set.
#[derive(Debug, Clone, Default)]
pub struct MovementGraph {
    /// Node positions.
    pub points: Vec<Point>,
    /// Lower bounds of the node clearances (distance to the nearest
    /// obstacle), each at least the footprint radius.
    pub clearance: Vec<f64>,
    /// Node origins.
    pub kinds: Vec<MoveNodeKind>,
    /// Undirected edges `(a, b, kind)`, `a < b`, sorted.
    pub edges: Vec<(u32, u32, MoveEdgeKind)>,
    /// Counts.
    pub stats: MovementStats,
}

/// Builds `G^m` for `set` and `footprint`. Every node's clearance is at
/// least the footprint's circumscribed radius and every edge is swept
/// collision-free.
pub fn build_movement_graph(
    set: &ObstacleSet,
    footprint: &Footprint,
    settings: &MovementSettings,
) -> MovementGraph {
    let r = footprint.radius();
    let gvd = generalized_voronoi(set, r, settings);
    let simple = simplify(&gvd, set, footprint, settings);
    let mut g = MovementGraph {
        points: simple.points,
        clearance: simple.clearance,
        kinds: Vec::new(),
        edges: simple.edges.iter().map(|e| (e[0], e[1], MoveEdgeKind::Gvd)).collect(),
        stats: MovementStats::default(),
    };
    g.kinds = vec![MoveNodeKind::Gvd; g.points.len()];
    g.stats.gvd = gvd.stats;
    g.stats.gvd_nodes = g.points.len();
    g.stats.gvd_edges = g.edges.len();
    for (p, c) in corner_nodes(set, r, settings) {
        g.points.push(p);
        g.clearance.push(c);
        g.kinds.push(MoveNodeKind::Corner);
    }
    g.stats.corner_nodes = g.points.len() - g.stats.gvd_nodes;
    if settings.delaunay_shortcuts {
        add_shortcuts(&mut g, set, footprint);
    }
    g.edges.sort_unstable_by_key(|e| (e.0, e.1));
    g
}

/// Whether the segment between two nodes is free from their clearances
/// alone: a point at distance t from `a` keeps at least `ca - t` and
/// `cb - (len - t)`, so the whole segment keeps `(ca + cb - len) / 2`. The
/// footprint's circumscribed disc sweeps a superset of any footprint's sweep.
pub fn free_by_clearance(ca: f64, cb: f64, len: f64, radius: f64) -> bool {
    0.5 * (ca + cb - len) >= radius
}

/// Sweep tests (Delaunay shortcut candidates, the vertices of the chains
/// that Douglas-Peucker simplifies) from which they run on both cores. A
/// sweep test on a map costs about a microsecond; below a few hundred the
/// hand-over to the second thread costs more than it saves, so rooms and
/// the small fixture maps stay on one thread.
pub(crate) const PARALLEL_SWEEPS: usize = 1024;

/// GVD vertices whose clearance is needed from which those clearance
/// queries run on both cores (a query costs a tenth of a sweep test).
pub(crate) const PARALLEL_VERTICES: usize = 8192;

/// `keep(item)` for every item, on both cores (rayon) when `parallel` and
/// the pool has more than one thread; the answers in the items' order, so
/// the caller's result is the same on any number of threads.
fn map_in_order<T: Sync, R: Send>(
    items: &[T],
    parallel: bool,
    keep: impl Fn(&T) -> R + Sync + Send,
) -> Vec<R> {
    if parallel && rayon::current_num_threads() > 1 {
        #[cfg(test)]
        tests::PARALLEL_RUNS.with(|c| c.set(c.get() + 1));
        use rayon::prelude::*;
        items.par_iter().map(keep).collect()
    } else {
        items.iter().map(keep).collect()
    }
}

fn add_shortcuts(g: &mut MovementGraph, set: &ObstacleSet, footprint: &Footprint) {
    let existing: BTreeSet<(u32, u32)> = g.edges.iter().map(|e| (e.0, e.1)).collect();
    let tri = triangulate(&g.points);
    let candidates: Vec<[u32; 2]> =
        tri.edges.into_iter().filter(|[a, b]| !existing.contains(&(*a, *b))).collect();
    let (points, clearance) = (&g.points, &g.clearance);
    let free = map_in_order(&candidates, candidates.len() >= PARALLEL_SWEEPS, |&[a, b]| {
        let (pa, pb) = (points[a as usize], points[b as usize]);
        let (ca, cb) = (clearance[a as usize], clearance[b as usize]);
        free_by_clearance(ca, cb, (pb - pa).norm(), footprint.radius()) || set.sweep_free(&pa, &pb, footprint)
    });
    let mut added = 0;
    for (&[a, b], free) in candidates.iter().zip(free) {
        if free {
            g.edges.push((a, b, MoveEdgeKind::Shortcut));
            added += 1;
        }
    }
    g.stats.delaunay_candidates = candidates.len();
    g.stats.shortcut_edges = added;
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Aabb, Obstacle, ObstacleKind, PlacedShape};

    fn corridor() -> ObstacleSet {
        // a 6 x 1 m corridor with a pillar in the middle of the far half
        let pillar = Obstacle::new(
            "pillar",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(4.5, 0.5), radius: 0.1 },
        );
        ObstacleSet::new(vec![pillar], Some(Aabb::new(Point::new(0.0, 0.0), Point::new(6.0, 1.0))), None, 1.0)
    }

    #[test]
    fn clearance_bound_is_conservative() {
        assert!(free_by_clearance(0.5, 0.5, 0.4, 0.3));
        assert!(!free_by_clearance(0.5, 0.5, 0.5, 0.3));
    }

    #[test]
    fn corridor_graph_runs_along_the_middle_and_around_the_pillar() {
        let set = corridor();
        let fp = Footprint::circle(0.2).unwrap();
        let g = build_movement_graph(&set, &fp, &MovementSettings::default());
        assert!(g.stats.gvd_nodes >= 2 && g.stats.corner_nodes > 0);
        // the GVD of the empty half is the corridor's centre line
        let gvd_left: Vec<&Point> = g
            .points
            .iter()
            .zip(&g.kinds)
            .filter(|(p, k)| **k == MoveNodeKind::Gvd && p.x > 1.0 && p.x < 3.0)
            .map(|(p, _)| p)
            .collect();
        assert!(!gvd_left.is_empty());
        assert!(gvd_left.iter().all(|p| (p.y - 0.5).abs() < 0.05), "{gvd_left:?}");
        for (i, p) in g.points.iter().enumerate() {
            assert!(set.clearance(p, 1.0) >= 0.2 - 1e-9, "node {i} at {p:?}");
        }
        for &(a, b, _) in &g.edges {
            assert!(set.sweep_free(&g.points[a as usize], &g.points[b as usize], &fp));
        }
    }

    thread_local! {
        /// How many times [`map_in_order`] took the parallel branch on this thread.
        pub(super) static PARALLEL_RUNS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    }

    /// A 40 x 30 m map at 0.05 m (480 000 cells, a ServiceSim office's
    /// third): walls, rooms with doors, scattered clutter and an unknown corner.
    fn office_map() -> ObstacleSet {
        use actgraph_geometry::{CellState, GridClearance, OccupancyGrid, Pose2};
        let (w, h) = (800usize, 600usize);
        let mut cells = vec![CellState::Free; w * h];
        for iy in 0..h {
            for ix in 0..w {
                let wall = ix < 2 || iy < 2 || ix >= w - 2 || iy >= h - 2;
                let partition = (ix % 80 == 0 && iy % 60 > 12) || (iy % 120 == 0 && ix % 80 > 14);
                let clutter = (ix * 7919 + iy * 104_729) % 1009 < 3;
                cells[iy * w + ix] = if ix > 700 && iy > 500 {
                    CellState::Unknown
                } else if wall || partition || clutter {
                    CellState::Occupied
                } else {
                    CellState::Free
                };
            }
        }
        let grid = OccupancyGrid::new(w, h, 0.05, Pose2::new(-3.0, -2.0, 0.0), cells).unwrap();
        ObstacleSet::new(Vec::new(), None, Some(std::sync::Arc::new(GridClearance::new(grid))), 1.0)
    }

    #[test]
    fn a_map_graph_is_the_same_on_one_thread_and_on_two() {
        let fp = Footprint::circle(0.22).unwrap();
        let settings = MovementSettings::default();
        let set = office_map();
        // the graph and how often the parallel branch ran, on a pool of `threads`
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                PARALLEL_RUNS.with(|c| c.set(0));
                let g = build_movement_graph(&set, &fp, &settings);
                (g, PARALLEL_RUNS.with(|c| c.get()))
            })
        };
        let ((one, runs1), (two, runs2)) = (on(1), on(2));
        // the map is large enough for all three parallel parts: GVD vertex
        // clearances, Douglas-Peucker chains, Delaunay shortcuts
        assert_eq!((runs1, runs2), (0, 3), "parallel runs on one thread and on two");
        assert!(one.stats.delaunay_candidates >= PARALLEL_SWEEPS, "{:?}", one.stats);
        assert!(one.points.len() > 1000, "{} nodes", one.points.len());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let xy =
            |g: &MovementGraph| g.points.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect::<Vec<_>>();
        assert_eq!(xy(&one), xy(&two), "node positions");
        assert_eq!(bits(&one.clearance), bits(&two.clearance), "node clearances");
        assert_eq!(one.kinds, two.kinds, "node kinds");
        assert_eq!(one.edges, two.edges, "edges");
        assert_eq!(one.stats, two.stats, "counts");
    }

    #[test]
    fn small_graphs_stay_on_one_thread() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let runs = pool.install(|| {
            PARALLEL_RUNS.with(|c| c.set(0));
            build_movement_graph(&corridor(), &Footprint::circle(0.2).unwrap(), &MovementSettings::default());
            PARALLEL_RUNS.with(|c| c.get())
        });
        assert_eq!(runs, 0);
    }

    #[test]
    fn no_corner_nodes_when_disabled() {
        let settings = MovementSettings { corner_margin: -1.0, ..Default::default() };
        let g = build_movement_graph(&corridor(), &Footprint::circle(0.2).unwrap(), &settings);
        assert_eq!(g.stats.corner_nodes, 0);
        assert!(g.kinds.iter().all(|k| *k == MoveNodeKind::Gvd));
    }
}
