//! The movement action possibility graph `G^m` (Fig. 2.3): GVD considering
//! obstacle shapes, valid nodes for the footprint, simplification, nodes
//! around obstacles, and Delaunay shortcuts whose swept footprint is free.

mod corners;
mod gvd;
mod link;
mod patch;
mod simplify;

pub use crate::settings::MovementSettings;
pub use corners::{CORNER_EPSILON, corner_nodes};
pub use gvd::{Gvd, GvdStats, generalized_voronoi};
pub use link::link_candidates;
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

fn add_shortcuts(g: &mut MovementGraph, set: &ObstacleSet, footprint: &Footprint) {
    let existing: BTreeSet<(u32, u32)> = g.edges.iter().map(|e| (e.0, e.1)).collect();
    let tri = triangulate(&g.points);
    let mut added = 0;
    let mut tested = 0;
    for [a, b] in tri.edges {
        if existing.contains(&(a, b)) {
            continue;
        }
        tested += 1;
        let (pa, pb) = (g.points[a as usize], g.points[b as usize]);
        let (ca, cb) = (g.clearance[a as usize], g.clearance[b as usize]);
        if free_by_clearance(ca, cb, (pb - pa).norm(), footprint.radius())
            || set.sweep_free(&pa, &pb, footprint)
        {
            g.edges.push((a, b, MoveEdgeKind::Shortcut));
            added += 1;
        }
    }
    g.stats.delaunay_candidates = tested;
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

    #[test]
    fn no_corner_nodes_when_disabled() {
        let settings = MovementSettings { corner_margin: -1.0, ..Default::default() };
        let g = build_movement_graph(&corridor(), &Footprint::circle(0.2).unwrap(), &settings);
        assert_eq!(g.stats.corner_nodes, 0);
        assert!(g.kinds.iter().all(|k| *k == MoveNodeKind::Gvd));
    }
}
