//! Boundary sampling: the Voronoi sites of an obstacle set.

use crate::{ObstacleSet, PlacedShape, Point};

/// Points on every obstacle boundary, the bounds rectangle and the map's
/// blocked cells (those within the set's extent), spaced at most `spacing` apart along straight boundaries.
///
/// * polygon edges and the bounds rectangle: `ceil(len / spacing)` equal pieces;
/// * circles: `max(8, ceil(2 pi r / spacing))` points on the circle;
/// * maps: centres of blocked cells with a free 8-neighbour, and of the
///   virtual cells just outside the map next to free edge cells.
pub fn boundary_sites(set: &ObstacleSet, spacing: f64) -> Vec<Point> {
    let spacing = spacing.max(1e-3);
    let mut out = Vec::new();
    for o in set.obstacles() {
        match &o.shape {
            PlacedShape::Circle { center, radius } => {
                let n = ((std::f64::consts::TAU * radius / spacing).ceil() as usize).max(8);
                for k in 0..n {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    out.push(Point::new(center.x + radius * a.cos(), center.y + radius * a.sin()));
                }
            }
            PlacedShape::Polygon { vertices } => sample_ring(vertices, spacing, &mut out),
        }
    }
    if let Some(b) = set.bounds() {
        let ring = [b.min, Point::new(b.max.x, b.min.y), b.max, Point::new(b.min.x, b.max.y)];
        sample_ring(&ring, spacing, &mut out);
    }
    if let Some(g) = set.grid() {
        // map sites beyond the bounds wall are never nearer than the wall
        // (a windowed set cuts a large map down to the window)
        let keep = set.extent().inflated(2.0 * g.grid().resolution());
        // (both read only the rows and columns near `keep`: a local patch's
        // windowed set samples its window, not the whole map)
        out.extend(g.boundary_cell_centers_within(&keep));
        out.extend(g.grid().edge_sites_within(&keep));
    }
    out
}

/// Samples a closed ring at most `spacing` apart (vertices included).
pub fn sample_ring(ring: &[Point], spacing: f64, out: &mut Vec<Point>) {
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let len = (b - a).norm();
        let pieces = ((len / spacing).ceil() as usize).max(1);
        for k in 0..pieces {
            out.push(a + (b - a) * (k as f64 / pieces as f64));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Aabb, Obstacle, ObstacleKind, Pose2, Shape};

    #[test]
    fn samples_are_on_boundaries_and_dense() {
        let c =
            Obstacle::new("c", ObstacleKind::Object, Shape::Circle(0.5).placed(&Pose2::new(2.0, 2.0, 0.0)));
        let set =
            ObstacleSet::new(vec![c], Some(Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 4.0))), None, 1.0);
        let sites = boundary_sites(&set, 0.1);
        // 16 m of wall at 0.1 m plus a circle of ~3.14 m
        assert!(sites.len() >= 160 + 31);
        for s in &sites {
            let on_circle = ((s - Point::new(2.0, 2.0)).norm() - 0.5).abs() < 1e-9;
            let on_wall =
                s.x.abs() < 1e-9 || s.y.abs() < 1e-9 || (s.x - 4.0).abs() < 1e-9 || (s.y - 4.0).abs() < 1e-9;
            assert!(on_circle || on_wall);
        }
    }
}
