//! An exact shortest-path reference for a disc robot of radius `r` among
//! discs and convex polygons inside rectangular bounds, written for the
//! tests and independent of the builder.
//!
//! Every obstacle is grown by `r` into a convex polygon whose vertices lie
//! on the true grown boundary (64 vertices per full circle of arc, plus the
//! ends of every arc): the **inscribed** approximation, so each polygon lies
//! inside the true grown obstacle and the free space here contains the true
//! one. The bounds are shrunk by `r`. A shortest path in that polygonal
//! domain runs straight between start, goal and polygon vertices, so A*
//! over the visibility graph gives it; the result is a lower bound of the
//! true shortest path (a few tenths of a millimetre per bend below it).
//!
//! A segment is admissible when it does not pass through the interior of a
//! grown polygon (touching along edges or at vertices is allowed) and its
//! ends lie in the shrunk bounds (convex, so the segment does too). Only
//! segments tangent to the polygons at their polygon ends are tried: a
//! shortest path never turns at a vertex it does not wrap around.

use actgraph_geometry::{Aabb, PlacedShape, Point, Vector};
use std::f64::consts::TAU;

/// Vertices per full circle of grown arc.
pub(crate) const ARC_VERTICES: usize = 64;

/// Distance tolerance of the predicates, metres.
const EPS: f64 = 1e-9;

fn cross(a: &Vector, b: &Vector) -> f64 {
    a.x * b.y - a.y * b.x
}

/// A convex polygon, counter-clockwise, with its bounding box.
#[derive(Debug, Clone)]
pub(crate) struct Grown {
    /// Vertices, counter-clockwise.
    pub(crate) verts: Vec<Point>,
    aabb: Aabb,
}

impl Grown {
    fn new(verts: Vec<Point>) -> Self {
        let aabb = Aabb::from_points(verts.iter()).expect("vertices");
        Self { verts, aabb }
    }

    /// Signed distances to the edge lines are all above `EPS`.
    fn strictly_contains(&self, p: &Point) -> bool {
        let n = self.verts.len();
        (0..n).all(|i| {
            let (a, b) = (&self.verts[i], &self.verts[(i + 1) % n]);
            let e = b - a;
            cross(&e, &(p - a)) > EPS * e.norm()
        })
    }

    /// Whether the open segment `ab` enters the interior deeper than `EPS`
    /// (clipping the segment against every edge's inner half-plane).
    fn segment_enters(&self, a: &Point, b: &Point) -> bool {
        let d = b - a;
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let n = self.verts.len();
        for i in 0..n {
            let (v, w) = (&self.verts[i], &self.verts[(i + 1) % n]);
            let e = w - v;
            // f(t) = cross(e, a + t d - v) must exceed EPS |e|
            let alpha = cross(&e, &(a - v)) - EPS * e.norm();
            let beta = cross(&e, &d);
            if beta.abs() < 1e-300 {
                if alpha <= 0.0 {
                    return false;
                }
                continue;
            }
            let t = -alpha / beta;
            if beta > 0.0 {
                lo = lo.max(t);
            } else {
                hi = hi.min(t);
            }
            if lo >= hi {
                return false;
            }
        }
        lo < hi
    }
}

/// The points `c + r (cos a, sin a)` for `a` from `a0` to `a0 + sweep`
/// (counter-clockwise), ends included, at most `TAU / ARC_VERTICES` apart.
fn arc(c: &Point, r: f64, a0: f64, sweep: f64, out: &mut Vec<Point>) {
    let k = ((sweep / (TAU / ARC_VERTICES as f64)) - 1e-9).ceil().max(1.0) as usize;
    for j in 0..=k {
        let a = a0 + sweep * j as f64 / k as f64;
        out.push(Point::new(c.x + r * a.cos(), c.y + r * a.sin()));
    }
}

/// A disc of radius `radius` grown by `r`: a regular 64-gon on the grown circle.
pub(crate) fn grow_disc(c: &Point, radius: f64, r: f64) -> Vec<Point> {
    let rr = radius + r;
    (0..ARC_VERTICES)
        .map(|k| {
            let a = TAU * k as f64 / ARC_VERTICES as f64;
            Point::new(c.x + rr * a.cos(), c.y + rr * a.sin())
        })
        .collect()
}

/// A convex counter-clockwise polygon grown by `r`: its edges moved out by
/// `r` joined by arcs around the vertices, every vertex on the true boundary.
pub(crate) fn grow_convex(verts: &[Point], r: f64) -> Vec<Point> {
    let n = verts.len();
    let normal = |i: usize| {
        let e = verts[(i + 1) % n] - verts[i];
        Vector::new(e.y, -e.x).normalize()
    };
    let mut out = Vec::new();
    for (i, v) in verts.iter().enumerate() {
        let (n_in, n_out) = (normal((i + n - 1) % n), normal(i));
        let a0 = n_in.y.atan2(n_in.x);
        let mut sweep = n_out.y.atan2(n_out.x) - a0;
        while sweep < 0.0 {
            sweep += TAU;
        }
        if sweep > TAU - 1e-12 {
            sweep = 0.0;
        }
        arc(v, r, a0, sweep, &mut out);
    }
    // the end of one arc and the start of the next are distinct points (the
    // moved edge between them); drop exact repeats of degenerate arcs
    out.dedup_by(|a, b| (*a - *b).norm() < 1e-12);
    out
}

/// Whether a counter-clockwise ring is convex (tolerating collinear vertices).
pub(crate) fn is_convex(verts: &[Point]) -> bool {
    let n = verts.len();
    (0..n).all(|i| {
        let (a, b, c) = (&verts[i], &verts[(i + 1) % n], &verts[(i + 2) % n]);
        cross(&(b - a), &(c - b)) >= -1e-12
    })
}

/// The grown scene: polygons and the shrunk bounds.
#[derive(Debug, Clone)]
pub(crate) struct Reference {
    /// Grown obstacles.
    pub(crate) polys: Vec<Grown>,
    /// Bounds shrunk by the radius.
    pub(crate) inner: Aabb,
}

/// One node of the visibility graph: a position and, for a polygon vertex,
/// its polygon and index.
#[derive(Debug, Clone, Copy)]
struct Node {
    p: Point,
    owner: Option<(usize, usize)>,
}

impl Reference {
    /// Grows `shapes` (discs and convex polygons) by `r` inside `bounds`.
    /// Panics on a non-convex polygon: the reference does not handle them.
    pub(crate) fn new<'a>(shapes: impl IntoIterator<Item = &'a PlacedShape>, bounds: &Aabb, r: f64) -> Self {
        let polys = shapes
            .into_iter()
            .map(|s| match s {
                PlacedShape::Circle { center, radius } => Grown::new(grow_disc(center, *radius, r)),
                PlacedShape::Polygon { vertices } => {
                    assert!(is_convex(vertices), "the reference needs convex polygons: {vertices:?}");
                    Grown::new(grow_convex(vertices, r))
                }
            })
            .collect();
        let inner = bounds.inflated(-r);
        Self { polys, inner }
    }

    /// Whether `p` lies in the free space of the grown scene.
    pub(crate) fn is_free(&self, p: &Point) -> bool {
        self.inner.inflated(EPS).contains(p)
            && self.polys.iter().all(|g| !g.aabb.contains(p) || !g.strictly_contains(p))
    }

    /// Whether the segment `ab` (ends free) is admissible.
    pub(crate) fn visible(&self, a: &Point, b: &Point) -> bool {
        let seg = Aabb::from_points([a, b]).expect("two points");
        self.polys.iter().all(|g| !g.aabb.intersects(&seg) || !g.segment_enters(a, b))
    }

    /// Whether the line through `u` (a vertex of its polygon) and `w`
    /// supports that polygon at `u` (both neighbours on one closed side).
    fn tangent(&self, node: &Node, w: &Point) -> bool {
        let Some((k, i)) = node.owner else {
            return true;
        };
        let v = &self.polys[k].verts;
        let n = v.len();
        let (prev, next) = (&v[(i + n - 1) % n], &v[(i + 1) % n]);
        let d = w - node.p;
        let len = d.norm();
        if len < 1e-12 {
            return true;
        }
        let s1 = cross(&d, &(prev - node.p)) / len;
        let s2 = cross(&d, &(next - node.p)) / len;
        !((s1 > EPS && s2 < -EPS) || (s1 < -EPS && s2 > EPS))
    }

    /// The length of the shortest admissible path from `start` to `goal`,
    /// or None when there is none (or an end is not free).
    pub(crate) fn shortest(&self, start: &Point, goal: &Point) -> Option<f64> {
        self.shortest_path(start, goal).map(|(d, _)| d)
    }

    /// The shortest admissible path: its length and its points.
    pub(crate) fn shortest_path(&self, start: &Point, goal: &Point) -> Option<(f64, Vec<Point>)> {
        if !self.is_free(start) || !self.is_free(goal) {
            return None;
        }
        let mut nodes = vec![Node { p: *start, owner: None }, Node { p: *goal, owner: None }];
        for (k, g) in self.polys.iter().enumerate() {
            for (i, v) in g.verts.iter().enumerate() {
                if self.is_free(v) {
                    nodes.push(Node { p: *v, owner: Some((k, i)) });
                }
            }
        }
        // A* with the Euclidean heuristic on the implicit dense graph
        let n = nodes.len();
        let h: Vec<f64> = nodes.iter().map(|v| (goal - v.p).norm()).collect();
        let mut dist = vec![f64::INFINITY; n];
        let mut pred = vec![usize::MAX; n];
        let mut done = vec![false; n];
        dist[0] = 0.0;
        loop {
            let mut u = usize::MAX;
            let mut best = f64::INFINITY;
            for v in 0..n {
                if !done[v] && dist[v] + h[v] < best {
                    best = dist[v] + h[v];
                    u = v;
                }
            }
            if u == usize::MAX {
                return None;
            }
            if u == 1 {
                let mut path = vec![nodes[1].p];
                let mut v = 1;
                while pred[v] != usize::MAX {
                    v = pred[v];
                    path.push(nodes[v].p);
                }
                path.reverse();
                return Some((dist[1], path));
            }
            done[u] = true;
            let pu = nodes[u].p;
            for v in 0..n {
                if done[v] {
                    continue;
                }
                let pv = nodes[v].p;
                let c = dist[u] + (pv - pu).norm();
                if c >= dist[v] {
                    continue;
                }
                if !self.tangent(&nodes[u], &pv) || !self.tangent(&nodes[v], &pu) || !self.visible(&pu, &pv) {
                    continue;
                }
                dist[v] = c;
                pred[v] = u;
            }
        }
    }
}
