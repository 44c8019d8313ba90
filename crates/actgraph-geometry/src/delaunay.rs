//! Delaunay triangulations (through spade) and their Voronoi duals.

use crate::Point;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation as _};

#[derive(Clone, Copy)]
struct Site {
    pos: Point2<f64>,
    index: u32,
}

impl HasPosition for Site {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.pos
    }
}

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

fn build(points: &[Point]) -> Option<DelaunayTriangulation<Site>> {
    let sites: Vec<Site> = points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.x.is_finite() && p.y.is_finite())
        .map(|(i, p)| Site { pos: Point2::new(p.x, p.y), index: i as u32 })
        .collect();
    DelaunayTriangulation::<Site>::bulk_load(sites).ok()
}

/// The Delaunay triangulation of `points`. Duplicate points are merged (the
/// later copies get no edges); non-finite points are skipped.
pub fn triangulate(points: &[Point]) -> Triangulation {
    let Some(t) = build(points) else {
        return Triangulation::default();
    };
    let edges = t
        .undirected_edges()
        .map(|e| {
            let [a, b] = e.vertices();
            let (i, j) = (a.data().index, b.data().index);
            [i.min(j), i.max(j)]
        })
        .collect();
    let triangles = t
        .inner_faces()
        .map(|f| {
            let [a, b, c] = f.vertices();
            [a.data().index, b.data().index, c.data().index]
        })
        .collect();
    Triangulation { edges, triangles }
}

/// The Voronoi diagram of `sites` through their Delaunay triangulation:
/// vertices are circumcentres, edges join the circumcentres of the two
/// triangles beside each inner Delaunay edge.
///
/// This is the hot path of graph building (thousands of boundary samples
/// per scene), so it uses `delaunator`, measured 2-4x faster than spade's
/// bulk load on sampled room boundaries; spade triangulates graph nodes.
pub fn voronoi(sites: &[Point]) -> Voronoi {
    let finite: Vec<u32> =
        (0..sites.len() as u32).filter(|&i| sites[i as usize].x.is_finite() && sites[i as usize].y.is_finite()).collect();
    let pts: Vec<delaunator::Point> =
        finite.iter().map(|&i| delaunator::Point { x: sites[i as usize].x, y: sites[i as usize].y }).collect();
    let t = delaunator::triangulate(&pts);
    let ntri = t.triangles.len() / 3;
    let mut vertices = Vec::with_capacity(ntri);
    let mut radii = Vec::with_capacity(ntri);
    for k in 0..ntri {
        let [a, b, c] = [t.triangles[3 * k], t.triangles[3 * k + 1], t.triangles[3 * k + 2]].map(|i| &pts[i]);
        let (bx, by) = (b.x - a.x, b.y - a.y);
        let (cx, cy) = (c.x - a.x, c.y - a.y);
        let d = 2.0 * (bx * cy - by * cx);
        let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
        let ux = (cy * b2 - by * c2) / d;
        let uy = (bx * c2 - cx * b2) / d;
        vertices.push(Point::new(a.x + ux, a.y + uy));
        radii.push(ux.hypot(uy));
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
