//! Nodes close around obstacles: around each disc and at each convex
//! polygon corner, at the footprint radius plus [`CORNER_EPSILON`] (plus
//! the optional `corner_margin`), where the exact shortest path of a disc
//! passes. Nodes lie on the polygon circumscribing the grown disc or corner
//! arc, so the straight chord between two neighbouring nodes never dips
//! below the offset.
//!
//! The GVD runs through the middle of free space, so a path through GVD
//! nodes alone keeps away from obstacles and is longer than needed (the
//! peer is 3-10 % above the exact shortest path). The exact shortest path of
//! a disc robot bends only around grown obstacles; nodes there let the
//! Delaunay shortcuts follow it closely. Documented in `docs/gvd.md`.

use super::MovementSettings;
use actgraph_geometry::{ObstacleSet, PlacedShape, Point, Vector};

/// How much farther than the footprint radius the corner nodes' chords
/// pass the obstacles, metres: a numerical margin only, so that a chord
/// between neighbouring nodes, whose closest approach is the offset
/// computed in floating point, still passes the sweep test (which counts
/// touching at exactly r as free). The exact shortest path passes at r.
pub const CORNER_EPSILON: f64 = 1e-6;

/// Candidate nodes around the obstacles of `set` whose clearance is at
/// least `radius` (the others are dropped), with their clearances.
pub fn corner_nodes(set: &ObstacleSet, radius: f64, settings: &MovementSettings) -> Vec<(Point, f64)> {
    if settings.corner_margin < 0.0 {
        return Vec::new();
    }
    let offset = radius + CORNER_EPSILON + settings.corner_margin;
    let mut cands = Vec::new();
    for o in set.obstacles() {
        match &o.shape {
            PlacedShape::Circle { center, radius: rc } => {
                let ring = rc + offset;
                let n = ((std::f64::consts::TAU * ring / settings.corner_spacing).ceil() as usize).max(6);
                for k in 0..n {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    // on the circumscribed polygon: chords between neighbours keep the offset
                    let out = ring / (std::f64::consts::PI / n as f64).cos();
                    cands.push(center + Vector::new(a.cos(), a.sin()) * out);
                }
            }
            PlacedShape::Polygon { vertices } => {
                let n = vertices.len();
                for i in 0..n {
                    let (p, v, q) = (vertices[(i + n - 1) % n], vertices[i], vertices[(i + 1) % n]);
                    let (e1, e2) = ((v - p).normalize(), (q - v).normalize());
                    let turn = e1.x * e2.y - e1.y * e2.x;
                    if turn <= 1e-9 {
                        continue; // reflex or straight corner (polygons are counter-clockwise)
                    }
                    let n1 = Vector::new(e1.y, -e1.x);
                    let n2 = Vector::new(e2.y, -e2.x);
                    // the grown corner is an arc from n1 to n2: cover it with
                    // pieces of at most `corner_arc_step`, nodes on the
                    // circumscribed polygon so chords between them keep the offset
                    let turn = n1.angle(&n2);
                    let pieces = ((turn / settings.corner_arc_step).ceil() as usize).max(1);
                    let step = turn / pieces as f64;
                    let reach = offset / (0.5 * step).cos();
                    let a0 = n1.y.atan2(n1.x);
                    for j in 0..=pieces {
                        let a = a0 + step * j as f64;
                        cands.push(v + Vector::new(a.cos(), a.sin()) * reach);
                    }
                }
            }
        }
    }
    let extent = set.extent();
    cands
        .into_iter()
        .filter(|p| extent.contains(p))
        .filter_map(|p| {
            let c = set.clearance(&p, offset + 1.0);
            (c >= radius).then_some((p, c))
        })
        .collect()
}
