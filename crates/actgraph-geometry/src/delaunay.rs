//! Delaunay triangulations and their Voronoi duals.
//!
//! Both are computed with `delaunator` (robust predicates), in the patched
//! copy of `vendor/delaunator` (the same triangulation, without the hull
//! walk that made a map free to its edges slow). spade was the first
//! choice of the design card; on the inputs here (thousands of regularly
//! sampled wall points, rings of nodes) its bulk load measured 2-4x slower
//! and was the largest part of graph building, so it is not used (see
//! `docs/dependencies.md`).

use crate::Point;

/// A Delaunay triangulation over input points, by input index.
#[derive(Debug, Clone, Default)]
pub struct Triangulation {
    /// Undirected edges `[i, j]` with `i < j` (indices into the input).
    pub edges: Vec<[u32; 2]>,
    /// Triangles (indices into the input), counter-clockwise.
    pub triangles: Vec<[u32; 3]>,
}

/// One Voronoi edge: the dual of a Delaunay edge between two triangles.
#[derive(Debug, Clone, Copy)]
pub struct VoronoiEdge {
    /// Index of the first Voronoi vertex (a Delaunay triangle).
    pub a: u32,
    /// Index of the second Voronoi vertex.
    pub b: u32,
    /// The two sites (input indices) the edge separates.
    pub sites: [u32; 2],
}

/// The bounded part of the Voronoi diagram of a point set.
#[derive(Debug, Clone, Default)]
pub struct Voronoi {
    /// Voronoi vertices: triangle circumcentres.
    pub vertices: Vec<Point>,
    /// Circumradius of each vertex: its distance to the nearest sites.
    pub radii: Vec<f64>,
    /// Edges between two finite vertices.
    pub edges: Vec<VoronoiEdge>,
}

/// Delaunator's triangulation of the finite points, with the map from its
/// point indices back to the input's.
fn delaunator_of(points: &[Point]) -> (delaunator::Triangulation, Vec<u32>) {
    let finite: Vec<u32> = (0..points.len() as u32)
        .filter(|&i| points[i as usize].x.is_finite() && points[i as usize].y.is_finite())
        .collect();
    let pts: Vec<delaunator::Point> = finite
        .iter()
        .map(|&i| delaunator::Point { x: points[i as usize].x, y: points[i as usize].y })
        .collect();
    (delaunator::triangulate(&pts), finite)
}

/// The Delaunay triangulation of `points`. Duplicate points get no edges
/// of their own; non-finite points are skipped.
pub fn triangulate(points: &[Point]) -> Triangulation {
    let (t, finite) = delaunator_of(points);
    let triangles: Vec<[u32; 3]> =
        t.triangles.chunks_exact(3).map(|c| [finite[c[0]], finite[c[1]], finite[c[2]]]).collect();
    let mut edges = Vec::with_capacity(t.halfedges.len() / 2 + t.hull.len());
    for e in 0..t.halfedges.len() {
        let o = t.halfedges[e];
        if o != delaunator::EMPTY && o < e {
            continue;
        }
        let next = if e % 3 == 2 { e - 2 } else { e + 1 };
        let (i, j) = (finite[t.triangles[e]], finite[t.triangles[next]]);
        edges.push([i.min(j), i.max(j)]);
    }
    edges.sort_unstable();
    edges.dedup();
    Triangulation { edges, triangles }
}

/// The centre and radius of the circle through `a`, `b` and `c` (not
/// finite when the three are collinear).
pub fn circumcircle(a: &Point, b: &Point, c: &Point) -> (Point, f64) {
    let (bx, by) = (b.x - a.x, b.y - a.y);
    let (cx, cy) = (c.x - a.x, c.y - a.y);
    let d = 2.0 * (bx * cy - by * cx);
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    (Point::new(a.x + ux, a.y + uy), ux.hypot(uy))
}

/// The Voronoi diagram of `sites` through their Delaunay triangulation:
/// vertices are circumcentres, edges join the circumcentres of the two
/// triangles beside each inner Delaunay edge.
pub fn voronoi(sites: &[Point]) -> Voronoi {
    let (t, finite) = delaunator_of(sites);
    let ntri = t.triangles.len() / 3;
    let mut vertices = Vec::with_capacity(ntri);
    let mut radii = Vec::with_capacity(ntri);
    for k in 0..ntri {
        let [a, b, c] = [t.triangles[3 * k], t.triangles[3 * k + 1], t.triangles[3 * k + 2]]
            .map(|i| &sites[finite[i] as usize]);
        let (centre, radius) = circumcircle(a, b, c);
        vertices.push(centre);
        radii.push(radius);
    }
    let mut edges = Vec::with_capacity(t.halfedges.len() / 2);
    for e in 0..t.halfedges.len() {
        let o = t.halfedges[e];
        if o == delaunator::EMPTY || o < e {
            continue;
        }
        let next = if e % 3 == 2 { e - 2 } else { e + 1 };
        let (sa, sb) = (finite[t.triangles[e]], finite[t.triangles[next]]);
        edges.push(VoronoiEdge { a: (e / 3) as u32, b: (o / 3) as u32, sites: [sa, sb] });
    }
    Voronoi { vertices, radii, edges }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_triangulation() {
        let pts = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
        let t = triangulate(&pts);
        assert_eq!(t.triangles.len(), 2);
        assert_eq!(t.edges.len(), 5);
    }

    /// Sites like a map free to its edges: a lattice of cells inside and
    /// long straight rows of edge sites around it, the hull that made
    /// delaunator's hull walk slow (`vendor/delaunator`). The triangulation
    /// is Delaunay (no site strictly inside a circumcircle), and in debug
    /// builds the patched hull lookup asserts on every hull flip that it
    /// found the entry the upstream walk finds.
    #[test]
    fn a_map_free_to_its_edges_triangulates_delaunay() {
        let (w, h) = (60i32, 45i32);
        let mut pts = Vec::new();
        for iy in 0..h {
            for ix in 0..w {
                // scattered blocked cells, and walls with gaps
                let k = (ix * 7919 + iy * 104_729) % 97;
                if k < 9 || (ix == 20 && iy % 15 != 7) {
                    pts.push(Point::new(0.05 * (f64::from(ix) + 0.5), 0.05 * (f64::from(iy) + 0.5)));
                }
            }
        }
        for ix in 0..w {
            pts.push(Point::new(0.05 * (f64::from(ix) + 0.5), -0.025));
            pts.push(Point::new(0.05 * (f64::from(ix) + 0.5), 0.05 * f64::from(h) + 0.025));
        }
        for iy in 0..h {
            pts.push(Point::new(-0.025, 0.05 * (f64::from(iy) + 0.5)));
            pts.push(Point::new(0.05 * f64::from(w) + 0.025, 0.05 * (f64::from(iy) + 0.5)));
        }
        let v = voronoi(&pts);
        assert!(v.vertices.len() > pts.len());
        for (c, r) in v.vertices.iter().zip(&v.radii) {
            let inside = pts.iter().filter(|p| (*p - c).norm() < r - 1e-9 * (1.0 + r)).count();
            assert_eq!(inside, 0, "a site inside the circle at {c:?}");
        }
    }

    #[test]
    fn voronoi_vertices_are_equidistant() {
        let pts: Vec<Point> =
            (0..30).map(|i| Point::new((i * 7 % 11) as f64, (i * 5 % 13) as f64 + 0.1 * i as f64)).collect();
        let v = voronoi(&pts);
        assert!(!v.vertices.is_empty());
        for (c, r) in v.vertices.iter().zip(&v.radii) {
            let nearest = pts.iter().map(|p| (p - c).norm()).fold(f64::INFINITY, f64::min);
            assert!((nearest - r).abs() < 1e-6 * (1.0 + r));
        }
        for e in &v.edges {
            let (a, b) = (v.vertices[e.a as usize], v.vertices[e.b as usize]);
            let s = pts[e.sites[0] as usize];
            assert!(((a - s).norm() - v.radii[e.a as usize]).abs() < 1e-6 * (1.0 + v.radii[e.a as usize]));
            assert!(((b - s).norm() - v.radii[e.b as usize]).abs() < 1e-6 * (1.0 + v.radii[e.b as usize]));
        }
    }
}
