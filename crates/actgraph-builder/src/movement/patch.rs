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
//!
//! The work follows the window, not the map: the local graph samples only
//! the window's map cells (`GridClearance::boundary_cell_centers_within`),
//! a local node is merged only against the prior nodes near the window, a
//! local edge is checked only against the prior edges between those, and
//! the stitching triangulates only the nodes near the window (checked to
//! give the whole set's Delaunay edges at the new nodes, see
//! `new_node_delaunay_edges`). What stays linear in the graph is copying
//! its arrays and one pass over its nodes and edges with a box test.

use super::{MoveEdgeKind, MovementGraph, build_movement_graph, free_by_clearance};
use crate::settings::MovementSettings;
use actgraph_geometry::delaunay::{circumcircle, triangulate};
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
    let PatchStart { window, local, mut g } = patch_start(prior, set, freed, occupied, footprint, settings)?;
    let n0 = g.points.len() as u32;
    let m0 = g.edges.len();
    // the prior nodes a local node (inside the window) can merge into, by index
    let reach = window.inflated(MERGE);
    let near: Vec<u32> = (0..n0).filter(|&j| reach.contains(&g.points[j as usize])).collect();
    // local node -> merged index
    let mut map: Vec<u32> = Vec::with_capacity(local.points.len());
    for (i, p) in local.points.iter().enumerate() {
        let merged = near.iter().copied().find(|&j| (g.points[j as usize] - p).norm() < MERGE);
        map.push(merged.unwrap_or_else(|| {
            g.points.push(*p);
            g.clearance.push(local.clearance[i]);
            g.kinds.push(local.kinds[i]);
            g.points.len() as u32 - 1
        }));
    }
    // the prior edges a local edge can repeat: both ends merged, so both near
    // (the prior edges are sorted by their first end)
    let mut existing: BTreeSet<(u32, u32)> = BTreeSet::new();
    for &a in &near {
        let from = g.edges.partition_point(|e| e.0 < a);
        for e in g.edges[from..].iter().take_while(|e| e.0 == a) {
            if near.binary_search(&e.1).is_ok() {
                existing.insert((e.0, e.1));
            }
        }
    }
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
    let r = footprint.radius();
    let mut stitched = 0;
    for [a, b] in new_node_delaunay_edges(&g.points, n0, &window) {
        if existing.contains(&(a, b)) {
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
    // the prior edges are sorted and the added ones new: merge them in
    let mut added = g.edges.split_off(m0);
    added.sort_unstable_by_key(|e| (e.0, e.1));
    let prior_edges = std::mem::take(&mut g.edges);
    g.edges = merge_sorted(prior_edges, added);
    g.stats.reused_nodes = n0 as usize;
    g.stats.gvd_nodes += local.stats.gvd_nodes;
    g.stats.corner_nodes += local.stats.corner_nodes;
    g.stats.gvd_edges += local.stats.gvd_edges;
    g.stats.delaunay_candidates += local.stats.delaunay_candidates;
    g.stats.shortcut_edges += local.stats.shortcut_edges + stitched;
    Some(g)
}

/// What a patch starts from: its window, the graph built in it, and the
/// prior graph without what the occupied boxes block.
struct PatchStart {
    window: Aabb,
    local: MovementGraph,
    g: MovementGraph,
}

/// The window over the changed boxes (None when it is empty or more than
/// `settings.patch_max_fraction` of the extent), the movement graph of the
/// set in it, and `prior` without the nodes and edges that `occupied`
/// blocks.
fn patch_start(
    prior: &MovementGraph,
    set: &ObstacleSet,
    freed: &[Aabb],
    occupied: &[Aabb],
    footprint: &Footprint,
    settings: &MovementSettings,
) -> Option<PatchStart> {
    let changed: Vec<Aabb> = freed.iter().chain(occupied).copied().collect();
    let window = patch_window(set, &changed, footprint, settings)?;
    let e = set.extent();
    if window.width() * window.height() > settings.patch_max_fraction * e.width() * e.height() {
        return None;
    }
    let local = build_movement_graph(&set.windowed(&window), footprint, settings);
    let g =
        if occupied.is_empty() { prior.clone() } else { without_blocked(prior, set, occupied, footprint) };
    Some(PatchStart { window, local, g })
}

/// Two edge lists sorted by their ends, with no edge in both, as one.
fn merge_sorted(
    a: Vec<(u32, u32, MoveEdgeKind)>,
    b: Vec<(u32, u32, MoveEdgeKind)>,
) -> Vec<(u32, u32, MoveEdgeKind)> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if (a[i].0, a[i].1) <= (b[j].0, b[j].1) {
            out.push(a[i]);
            i += 1;
        } else {
            out.push(b[j]);
            j += 1;
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

/// The edges `[a, b]` (`a < b`, sorted) of the Delaunay triangulation of
/// all `points` that end at a new node (index `>= n0`; the new nodes lie
/// in `window`), found from the triangulation of the points near the
/// window only. A triangle of that smaller triangulation is one of the
/// whole set's when its circumcircle holds none of the points left out,
/// which is sure when the circle lies inside the area whose points were
/// all taken. So the new nodes' triangles are checked for that (and for a
/// closed fan: a new node on the small triangulation's hull may have
/// neighbours outside), and the area doubles until they pass; at worst it
/// is the whole set, triangulated as it is. The work is proportional to
/// the points near the window, not to the graph.
fn new_node_delaunay_edges(points: &[Point], n0: u32, window: &Aabb) -> Vec<[u32; 2]> {
    let n = points.len() as u32;
    if n0 == n {
        return Vec::new();
    }
    let all = Aabb::from_points(points.iter()).expect("new nodes");
    let mut margin = 2.0 * window.width().max(window.height()).max(1.0);
    loop {
        let area = window.inflated(margin);
        let whole = area.contains(&all.min) && area.contains(&all.max);
        let subset: Vec<u32> = if whole {
            (0..n).collect()
        } else {
            (0..n).filter(|&i| i >= n0 || area.contains(&points[i as usize])).collect()
        };
        let pts: Vec<Point> = subset.iter().map(|&i| points[i as usize]).collect();
        let tri = triangulate(&pts);
        let first_new = subset.partition_point(|&i| i < n0) as u32;
        if !whole && !stars_are_delaunay(&pts, &tri, first_new, &area) {
            margin *= 2.0;
            continue;
        }
        let mut out: Vec<[u32; 2]> = tri
            .edges
            .iter()
            .filter(|[a, b]| *a >= first_new || *b >= first_new)
            .map(|&[a, b]| {
                let (ga, gb) = (subset[a as usize], subset[b as usize]);
                [ga.min(gb), ga.max(gb)]
            })
            .collect();
        out.sort_unstable();
        return out;
    }
}

/// Whether every triangle at a point `>= first_new` of `tri` has its
/// circumcircle inside `area`, and every edge at such a point has a
/// triangle on both sides (the point is not on the hull).
fn stars_are_delaunay(
    pts: &[Point],
    tri: &actgraph_geometry::delaunay::Triangulation,
    first_new: u32,
    area: &Aabb,
) -> bool {
    let mut sides: std::collections::HashMap<[u32; 2], u8> = std::collections::HashMap::new();
    for t in &tri.triangles {
        if !t.iter().any(|&v| v >= first_new) {
            continue;
        }
        let [a, b, c] = t.map(|v| pts[v as usize]);
        let (centre, radius) = circumcircle(&a, &b, &c);
        if !radius.is_finite() {
            return false;
        }
        let radius = radius * (1.0 + 1e-9) + 1e-9;
        let disc = Aabb::new(
            Point::new(centre.x - radius, centre.y - radius),
            Point::new(centre.x + radius, centre.y + radius),
        );
        if !(area.contains(&disc.min) && area.contains(&disc.max)) {
            return false;
        }
        for k in 0..3 {
            let (u, v) = (t[k], t[(k + 1) % 3]);
            if u >= first_new || v >= first_new {
                *sides.entry([u.min(v), u.max(v)]).or_insert(0) += 1;
            }
        }
    }
    // every edge at a new point (in the triangulation's edge list) has two triangles
    tri.edges.iter().filter(|[a, b]| *a >= first_new || *b >= first_new).all(|e| sides.get(e) == Some(&2))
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
            // `c` bounds the prior clearance from below, and the bounds and the
            // map are the same here: only the obstacles can bring it lower
            // (what `set.clearance(p, c)` gives, without scanning map cells)
            c = set.obstacle_clearance(p, c);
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

    /// The new nodes' Delaunay edges from the triangulation near the
    /// window are those of the whole set's triangulation.
    #[test]
    fn the_local_stitching_triangulation_agrees_with_the_whole_one() {
        let mut k = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            k = k.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (k >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..20 {
            // prior nodes scattered over 40 x 30 m (some cases sparse), new ones in a window
            let n0 = if case % 4 == 0 { 40 } else { 2000 };
            let mut pts: Vec<Point> = (0..n0).map(|_| Point::new(40.0 * next(), 30.0 * next())).collect();
            let (wx, wy) = (3.0 + 30.0 * next(), 3.0 + 20.0 * next());
            let window = Aabb::new(Point::new(wx, wy), Point::new(wx + 2.0, wy + 1.5));
            for _ in 0..25 {
                pts.push(Point::new(wx + 2.0 * next(), wy + 1.5 * next()));
            }
            let n0 = n0 as u32;
            let whole: Vec<[u32; 2]> =
                triangulate(&pts).edges.into_iter().filter(|[a, b]| *a >= n0 || *b >= n0).collect();
            assert!(!whole.is_empty());
            assert_eq!(new_node_delaunay_edges(&pts, n0, &window), whole, "case {case}");
        }
        assert!(
            new_node_delaunay_edges(
                &[Point::new(0.0, 0.0)],
                1,
                &Aabb::new(Point::new(0.0, 0.0), Point::new(1.0, 1.0))
            )
            .is_empty()
        );
    }

    /// The patch as it was before its work was made local (linear merge
    /// scan, every prior edge in the set, the whole set triangulated): the
    /// local version must give exactly this graph.
    fn reference_patch(
        prior: &MovementGraph,
        set: &ObstacleSet,
        freed: &[Aabb],
        occupied: &[Aabb],
        footprint: &Footprint,
        settings: &MovementSettings,
    ) -> Option<MovementGraph> {
        let PatchStart { local, mut g, .. } = patch_start(prior, set, freed, occupied, footprint, settings)?;
        let n0 = g.points.len() as u32;
        let mut map = Vec::new();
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
            let moved = a < n0 || b < n0;
            if moved && !set.sweep_free(&g.points[a as usize], &g.points[b as usize], footprint) {
                continue;
            }
            existing.insert(key);
            g.edges.push((key.0, key.1, kind));
        }
        let r = footprint.radius();
        for [a, b] in triangulate(&g.points).edges {
            if (a < n0 && b < n0) || existing.contains(&(a, b)) {
                continue;
            }
            let (pa, pb) = (g.points[a as usize], g.points[b as usize]);
            let (ca, cb) = (g.clearance[a as usize], g.clearance[b as usize]);
            if free_by_clearance(ca, cb, (pb - pa).norm(), r) || set.sweep_free(&pa, &pb, footprint) {
                existing.insert((a, b));
                g.edges.push((a, b, MoveEdgeKind::Shortcut));
            }
        }
        g.edges.sort_unstable_by_key(|e| (e.0, e.1));
        Some(g)
    }

    /// A 24 x 18 m map at 0.05 m: rooms with doors and scattered clutter.
    fn map() -> ObstacleSet {
        use actgraph_geometry::{CellState, GridClearance, OccupancyGrid, Pose2};
        let (w, h) = (480usize, 360usize);
        let mut cells = vec![CellState::Free; w * h];
        for iy in 0..h {
            for ix in 0..w {
                let wall = ix < 2 || iy < 2 || ix >= w - 2 || iy >= h - 2;
                let partition = (ix % 120 == 0 && iy % 90 > 16) || (iy == 180 && ix % 120 > 18);
                let clutter = (ix * 7919 + iy * 104_729) % 1009 < 2;
                cells[iy * w + ix] =
                    if wall || partition || clutter { CellState::Occupied } else { CellState::Free };
            }
        }
        let grid = OccupancyGrid::new(w, h, 0.05, Pose2::new(-2.0, -1.0, 0.0), cells).unwrap();
        ObstacleSet::new(Vec::new(), None, Some(std::sync::Arc::new(GridClearance::new(grid))), 1.0)
    }

    #[test]
    fn the_local_patch_is_the_patch_of_before() {
        let fp = Footprint::circle(0.22).unwrap();
        let settings = MovementSettings::default();
        let base = map();
        let prior = build_movement_graph(&base, &fp, &settings);
        let e = base.extent();
        let mut patched = 0;
        for k in 0..12 {
            let (u, v) =
                (0.05 + 0.9 * ((k * 37 % 12) as f64 / 12.0), 0.05 + 0.9 * ((k * 5 % 12) as f64 / 12.0));
            let c = Point::new(e.min.x + u * e.width(), e.min.y + v * e.height());
            let person = Obstacle::new(
                "person",
                ObstacleKind::Object,
                PlacedShape::Circle { center: c, radius: 0.25 },
            );
            let occupied = [person.aabb];
            let set = base.with_extra(vec![person]);
            // the re-measured clearances (obstacles only) are the full ones
            for (p, &c) in prior.points.iter().zip(&prior.clearance) {
                if occupied[0].distance_to_point(p) < c {
                    assert_eq!(
                        set.obstacle_clearance(p, c),
                        set.clearance(p, c),
                        "person {k}, node at {p:?}"
                    );
                }
            }
            let got = patch_movement_graph_change(&prior, &set, &[], &occupied, &fp, &settings);
            let want = reference_patch(&prior, &set, &[], &occupied, &fp, &settings);
            let (Some(got), Some(want)) = (got, want) else { panic!("person {k}: a local change") };
            assert_eq!(got.points, want.points, "person {k}: nodes");
            assert_eq!(got.clearance, want.clearance, "person {k}: clearances");
            assert_eq!(got.edges, want.edges, "person {k}: edges");
            assert!(got.points.len() > prior.points.len() / 2);
            patched += 1;
        }
        assert_eq!(patched, 12);
    }

    #[test]
    fn merging_keeps_the_order() {
        let e = |a, b| (a, b, MoveEdgeKind::Gvd);
        let merged = merge_sorted(vec![e(0, 1), e(0, 5), e(3, 4)], vec![e(0, 2), e(1, 9), e(7, 8)]);
        assert_eq!(merged, vec![e(0, 1), e(0, 2), e(0, 5), e(1, 9), e(3, 4), e(7, 8)]);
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
