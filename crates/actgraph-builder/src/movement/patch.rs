//! The movement graph of a posterior world state from the prior one, when
//! the change is local (Algorithm 3 without a full rebuild), for every kind
//! of change: obstacles removed, moved, or changed in shape.
//!
//! Removing obstacles never makes a free node or a free edge collide, so
//! every node and edge of the prior graph stays valid. What is missing is
//! the skeleton of the space the removed objects freed: a local movement
//! graph is built in a window around them (on
//! [`ObstacleSet::windowed`], whose wall makes it conservative), merged in,
//! and stitched to the prior nodes by the Delaunay edges between the two
//! whose swept footprint is free.
//!
//! An obstacle that appears (an object moved there, a door leaf swung
//! open) can make prior nodes and edges collide. Before merging, the prior
//! nodes whose recorded clearance reaches a new obstacle's box get their
//! clearance measured again and are dropped below the footprint radius,
//! and the prior edges whose swept box reaches a new obstacle are swept
//! again; the window then covers both the freed and the occupied boxes.

use super::{MoveEdgeKind, MovementGraph, build_movement_graph, free_by_clearance};
use crate::settings::MovementSettings;
use actgraph_geometry::delaunay::triangulate;
use actgraph_geometry::{Aabb, Footprint, ObstacleSet, Point};
use std::collections::BTreeSet;

/// Local nodes closer than this to a prior node are merged into it, metres.
const MERGE: f64 = 0.05;

/// The window the local graph is built in: the freed boxes grown by the
/// footprint radius and `settings.patch_margin`, cut to the set's extent.
pub fn patch_window(
    set: &ObstacleSet,
    freed: &[Aabb],
    footprint: &Footprint,
    settings: &MovementSettings,
) -> Option<Aabb> {
    let margin = footprint.radius() + settings.patch_margin.max(0.0);
    let w = freed.iter().map(|b| b.inflated(margin)).reduce(|a, b| a.union(&b))?;
    let e = set.extent();
    let cut = Aabb::new(
        Point::new(w.min.x.max(e.min.x), w.min.y.max(e.min.y)),
        Point::new(w.max.x.min(e.max.x), w.max.y.min(e.max.y)),
    );
    (cut.width() > 0.0 && cut.height() > 0.0).then_some(cut)
}

/// `prior` (the graph of a set with more obstacles) completed for `set`,
/// where the objects whose boxes are `freed` are gone. None when the
/// window is more than `settings.patch_max_fraction` of the extent (a full
/// build is then as cheap) or empty.
pub fn patch_movement_graph(
    prior: &MovementGraph,
    set: &ObstacleSet,
    freed: &[Aabb],
    footprint: &Footprint,
    settings: &MovementSettings,
) -> Option<MovementGraph> {
    patch_movement_graph_change(prior, set, freed, &[], footprint, settings)
}

/// `prior` (the graph of another obstacle configuration) made valid and
/// complete for `set`, where the boxes `freed` lost obstacles and the boxes
/// `occupied` gained some (moved or reshaped objects). With no occupied box
/// this is [`patch_movement_graph`]. None when the window over both is more
/// than `settings.patch_max_fraction` of the extent, or empty.
pub fn patch_movement_graph_change(
    prior: &MovementGraph,
    set: &ObstacleSet,
    freed: &[Aabb],
    occupied: &[Aabb],
    footprint: &Footprint,
    settings: &MovementSettings,
) -> Option<MovementGraph> {
    let changed: Vec<Aabb> = freed.iter().chain(occupied).copied().collect();
    let window = patch_window(set, &changed, footprint, settings)?;
    let e = set.extent();
    if window.width() * window.height() > settings.patch_max_fraction * e.width() * e.height() {
        return None;
    }
    let local = build_movement_graph(&set.windowed(&window), footprint, settings);
    let mut g =
        if occupied.is_empty() { prior.clone() } else { without_blocked(prior, set, occupied, footprint) };
    let n0 = g.points.len() as u32;
    // local node -> merged index
    let mut map: Vec<u32> = Vec::with_capacity(local.points.len());
    for (i, p) in local.points.iter().enumerate() {
        let near = (0..n0).find(|&j| (g.points[j as usize] - p).norm() < MERGE);
        map.push(near.unwrap_or_else(|| {
            g.points.push(*p);
            g.clearance.push(local.clearance[i]);
            g.kinds.push(local.kinds[i]);
            g.points.len() as u32 - 1
        }));
    }
    let mut existing: BTreeSet<(u32, u32)> = g.edges.iter().map(|e| (e.0, e.1)).collect();
    for &(la, lb, kind) in &local.edges {
        let (a, b) = (map[la as usize], map[lb as usize]);
        let key = (a.min(b), a.max(b));
        if a == b || existing.contains(&key) {
            continue;
        }
        // an end merged into a prior node moved a little: sweep the edge again
        let moved = a < n0 || b < n0;
        if moved && !set.sweep_free(&g.points[a as usize], &g.points[b as usize], footprint) {
            continue;
        }
        existing.insert(key);
        g.edges.push((key.0, key.1, kind));
    }
    // stitch the new nodes to their Delaunay neighbours
    let tri = triangulate(&g.points);
    let r = footprint.radius();
    let mut stitched = 0;
    for [a, b] in tri.edges {
        if (a < n0 && b < n0) || existing.contains(&(a, b)) {
            continue;
        }
        let (pa, pb) = (g.points[a as usize], g.points[b as usize]);
        let (ca, cb) = (g.clearance[a as usize], g.clearance[b as usize]);
        if free_by_clearance(ca, cb, (pb - pa).norm(), r) || set.sweep_free(&pa, &pb, footprint) {
            existing.insert((a, b));
            g.edges.push((a, b, MoveEdgeKind::Shortcut));
            stitched += 1;
        }
    }
    g.edges.sort_unstable_by_key(|e| (e.0, e.1));
    g.stats.reused_nodes = n0 as usize;
    g.stats.gvd_nodes += local.stats.gvd_nodes;
    g.stats.corner_nodes += local.stats.corner_nodes;
    g.stats.gvd_edges += local.stats.gvd_edges;
    g.stats.delaunay_candidates += local.stats.delaunay_candidates;
    g.stats.shortcut_edges += local.stats.shortcut_edges + stitched;
    Some(g)
}

/// `prior` without the nodes and edges that the obstacles in the
/// `occupied` boxes block for the footprint; the clearance of the nodes
/// near them measured again.
fn without_blocked(
    prior: &MovementGraph,
    set: &ObstacleSet,
    occupied: &[Aabb],
    footprint: &Footprint,
) -> MovementGraph {
    let r = footprint.radius();
    let near = |p: &Point, reach: f64| occupied.iter().any(|b| b.distance_to_point(p) < reach);
    let mut keep: Vec<Option<u32>> = Vec::with_capacity(prior.points.len());
    let mut g = MovementGraph {
        points: Vec::new(),
        clearance: Vec::new(),
        kinds: Vec::new(),
        edges: Vec::new(),
        stats: prior.stats,
    };
    for (i, p) in prior.points.iter().enumerate() {
        let mut c = prior.clearance[i];
        if near(p, c) {
            c = set.clearance(p, c);
            if c < r {
                keep.push(None);
                continue;
            }
        }
        keep.push(Some(g.points.len() as u32));
        g.points.push(*p);
        g.clearance.push(c);
        g.kinds.push(prior.kinds[i]);
    }
    for &(a, b, kind) in &prior.edges {
        let (Some(na), Some(nb)) = (keep[a as usize], keep[b as usize]) else { continue };
        let (pa, pb) = (prior.points[a as usize], prior.points[b as usize]);
        let swept =
            Aabb::new(Point::new(pa.x.min(pb.x), pa.y.min(pb.y)), Point::new(pa.x.max(pb.x), pa.y.max(pb.y)));
        let reaches = occupied.iter().any(|o| o.inflated(r).intersects(&swept));
        if reaches && !set.sweep_free(&pa, &pb, footprint) {
            continue;
        }
        g.edges.push((na, nb, kind));
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Obstacle, ObstacleKind, PlacedShape};

    /// A 4 x 3 m room split by a wall at x = 2 with a 0.6 m gap plugged by a chair.
    fn room() -> ObstacleSet {
        let wall = |name: &str, y0: f64, y1: f64| {
            Obstacle::new(
                name,
                ObstacleKind::Object,
                PlacedShape::Polygon {
                    vertices: vec![
                        Point::new(1.9, y0),
                        Point::new(2.1, y0),
                        Point::new(2.1, y1),
                        Point::new(1.9, y1),
                    ],
                },
            )
        };
        let chair = Obstacle::new(
            "chair",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(2.0, 1.5), radius: 0.25 },
        );
        ObstacleSet::new(
            vec![wall("w1", 0.0, 1.2), wall("w2", 1.8, 3.0), chair],
            Some(Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 3.0))),
            None,
            1.0,
        )
    }

    #[test]
    fn patched_graph_is_valid_and_crosses_the_freed_gap() {
        let fp = Footprint::circle(0.2).unwrap();
        let settings = MovementSettings::default();
        let prior_set = room();
        let prior = build_movement_graph(&prior_set, &fp, &settings);
        let post = prior_set.without(&["chair"]);
        let freed = [Aabb::new(Point::new(1.75, 1.25), Point::new(2.25, 1.75))];
        let g = patch_movement_graph(&prior, &post, &freed, &fp, &settings).expect("a local change");
        assert_eq!(g.stats.reused_nodes, prior.points.len());
        for (i, p) in g.points.iter().enumerate() {
            assert!(post.clearance(p, 1.0) >= 0.2 - 1e-9, "node {i} at {p:?}");
            assert!(g.clearance[i] <= post.clearance(p, 10.0) + 1e-9, "clearance bound of node {i}");
        }
        let mut crossing = false;
        for w in g.edges.windows(2) {
            assert!(w[0].0 < w[1].0 || (w[0].0 == w[1].0 && w[0].1 < w[1].1), "sorted, no repeats");
        }
        for &(a, b, _) in &g.edges {
            let (pa, pb) = (g.points[a as usize], g.points[b as usize]);
            assert!(post.sweep_free(&pa, &pb, &fp));
            crossing |= (pa.x < 2.0) != (pb.x < 2.0);
        }
        assert!(crossing, "some edge crosses the opened gap");
        // the prior graph cannot cross: the chair plugs the gap
        assert!(
            prior
                .edges
                .iter()
                .all(|&(a, b, _)| (prior.points[a as usize].x < 2.0) == (prior.points[b as usize].x < 2.0))
        );
    }

    #[test]
    fn a_moved_obstacle_blocks_prior_edges_and_frees_its_old_place() {
        let fp = Footprint::circle(0.2).unwrap();
        // the room is small: allow a window over most of it
        let settings = MovementSettings { patch_max_fraction: 1.0, ..MovementSettings::default() };
        let prior_set = room();
        let prior = build_movement_graph(&prior_set, &fp, &settings);
        // the chair moves from the gap (2.0, 1.5) to the left half (1.0, 1.5)
        let chair = Obstacle::new(
            "chair",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(1.0, 1.5), radius: 0.25 },
        );
        let post = prior_set.without(&["chair"]).with_extra(vec![chair]);
        let freed = [Aabb::new(Point::new(1.75, 1.25), Point::new(2.25, 1.75))];
        let occupied = [Aabb::new(Point::new(0.75, 1.25), Point::new(1.25, 1.75))];
        let g = patch_movement_graph_change(&prior, &post, &freed, &occupied, &fp, &settings).expect("local");
        let mut crossing = false;
        for (i, p) in g.points.iter().enumerate() {
            assert!(post.clearance(p, 1.0) >= 0.2 - 1e-9, "node {i} at {p:?}");
            assert!(g.clearance[i] <= post.clearance(p, 10.0) + 1e-9, "clearance bound of node {i}");
        }
        for &(a, b, _) in &g.edges {
            let (pa, pb) = (g.points[a as usize], g.points[b as usize]);
            assert!(post.sweep_free(&pa, &pb, &fp), "edge {pa:?} - {pb:?}");
            crossing |= (pa.x < 2.0) != (pb.x < 2.0);
        }
        assert!(crossing, "some edge crosses the gap the chair left");
        // the full build of the same set agrees on connectivity across the gap
        let full = build_movement_graph(&post, &fp, &settings);
        assert!(
            full.edges
                .iter()
                .any(|&(a, b, _)| (full.points[a as usize].x < 2.0) != (full.points[b as usize].x < 2.0))
        );
    }

    #[test]
    fn a_window_over_most_of_the_room_asks_for_a_full_build() {
        let fp = Footprint::circle(0.2).unwrap();
        let settings = MovementSettings::default();
        let set = room();
        let prior = build_movement_graph(&set, &fp, &settings);
        let freed = [Aabb::new(Point::new(0.5, 0.5), Point::new(3.5, 2.5))];
        assert!(patch_movement_graph(&prior, &set, &freed, &fp, &settings).is_none());
    }
}
