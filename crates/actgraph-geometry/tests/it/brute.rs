//! Brute-force planar geometry written independently of the crate (no call
//! into `actgraph_geometry::distance`), used as the reference of the tests.

use actgraph_geometry::{Aabb, OccupancyGrid, PlacedShape, Point, Pose2};

/// Twice the signed area of the triangle `abc` (positive when counter-clockwise).
pub(crate) fn orient(a: &Point, b: &Point, c: &Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Distance from `p` to the closed segment `ab`.
pub(crate) fn point_segment(p: &Point, a: &Point, b: &Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((p.x - a.x) * dx + (p.y - a.y) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p.x - (a.x + t * dx)).hypot(p.y - (a.y + t * dy))
}

/// Whether the closed segments `ab` and `cd` share a point.
pub(crate) fn segments_cross(a: &Point, b: &Point, c: &Point, d: &Point) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    let within = |p: &Point, q: &Point, r: &Point| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    (o1 == 0.0 && within(a, b, c))
        || (o2 == 0.0 && within(a, b, d))
        || (o3 == 0.0 && within(c, d, a))
        || (o4 == 0.0 && within(c, d, b))
}

/// Distance between the closed segments `ab` and `cd`.
pub(crate) fn segment_segment(a: &Point, b: &Point, c: &Point, d: &Point) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    point_segment(a, c, d).min(point_segment(b, c, d)).min(point_segment(c, a, b)).min(point_segment(d, a, b))
}

/// Winding number of the closed ring around `p` (non-zero = inside).
pub(crate) fn winding(p: &Point, ring: &[Point]) -> i32 {
    let n = ring.len();
    let mut w = 0;
    for i in 0..n {
        let (a, b) = (&ring[i], &ring[(i + 1) % n]);
        if a.y <= p.y {
            if b.y > p.y && orient(a, b, p) > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && orient(a, b, p) < 0.0 {
            w -= 1;
        }
    }
    w
}

/// Distance from `p` to the boundary of the ring.
pub(crate) fn ring_distance(p: &Point, ring: &[Point]) -> f64 {
    let n = ring.len();
    (0..n).map(|i| point_segment(p, &ring[i], &ring[(i + 1) % n])).fold(f64::INFINITY, f64::min)
}

/// Distance from `p` to a placed shape (0 inside), independent of the crate.
pub(crate) fn shape_distance(shape: &PlacedShape, p: &Point) -> f64 {
    match shape {
        PlacedShape::Circle { center, radius } => ((p - center).norm() - radius).max(0.0),
        PlacedShape::Polygon { vertices } => {
            if winding(p, vertices) != 0 {
                0.0
            } else {
                ring_distance(p, vertices)
            }
        }
    }
}

/// Distance from the closed segment `ab` to a placed shape (0 when they meet).
pub(crate) fn segment_shape_distance(shape: &PlacedShape, a: &Point, b: &Point) -> f64 {
    match shape {
        PlacedShape::Circle { center, radius } => (point_segment(center, a, b) - radius).max(0.0),
        PlacedShape::Polygon { vertices } => {
            if winding(a, vertices) != 0 {
                return 0.0;
            }
            let n = vertices.len();
            (0..n)
                .map(|i| segment_segment(a, b, &vertices[i], &vertices[(i + 1) % n]))
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// Distance from `p` to the wall of the bounds (0 outside them).
pub(crate) fn bounds_distance(b: &Aabb, p: &Point) -> f64 {
    if p.x < b.min.x || p.x > b.max.x || p.y < b.min.y || p.y > b.max.y {
        return 0.0;
    }
    (p.x - b.min.x).min(b.max.x - p.x).min(p.y - b.min.y).min(b.max.y - p.y)
}

/// Whether the convex polygon `poly` and the shape share a point.
pub(crate) fn convex_meets_shape(poly: &[Point], shape: &PlacedShape) -> bool {
    let n = poly.len();
    match shape {
        PlacedShape::Circle { center, radius } => {
            let inside = winding(center, poly) != 0;
            inside || ring_distance(center, poly) <= *radius
        }
        PlacedShape::Polygon { vertices } => {
            let m = vertices.len();
            poly.iter().any(|p| winding(p, vertices) != 0)
                || vertices.iter().any(|v| winding(v, poly) != 0)
                || (0..n).any(|i| {
                    (0..m).any(|k| {
                        segments_cross(&poly[i], &poly[(i + 1) % n], &vertices[k], &vertices[(k + 1) % m])
                    })
                })
        }
    }
}

/// An occupancy grid seen cell by cell, with the outside of the grid blocked.
pub(crate) struct GridRef<'a> {
    /// The grid.
    pub(crate) grid: &'a OccupancyGrid,
}

impl GridRef<'_> {
    /// A map-frame point in the grid frame (own transform, not `Pose2`'s).
    pub(crate) fn to_grid(&self, p: &Point) -> Point {
        let o: Pose2 = self.grid.origin();
        let (s, c) = o.yaw.sin_cos();
        let (dx, dy) = (p.x - o.x, p.y - o.y);
        Point::new(c * dx + s * dy, -s * dx + c * dy)
    }

    fn size(&self) -> (f64, f64) {
        let res = self.grid.resolution();
        (self.grid.width() as f64 * res, self.grid.height() as f64 * res)
    }

    fn blocked_cells(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let (w, h) = (self.grid.width(), self.grid.height());
        (0..h)
            .flat_map(move |iy| (0..w).map(move |ix| (ix, iy)))
            .filter(|&(ix, iy)| self.grid.cell(ix, iy) != actgraph_geometry::CellState::Free)
    }

    fn square(&self, ix: usize, iy: usize) -> [Point; 4] {
        let res = self.grid.resolution();
        let (x0, y0) = (ix as f64 * res, iy as f64 * res);
        [
            Point::new(x0, y0),
            Point::new(x0 + res, y0),
            Point::new(x0 + res, y0 + res),
            Point::new(x0, y0 + res),
        ]
    }

    /// Distance from a map-frame point to the nearest blocked cell or the
    /// outside of the grid (0 inside either).
    pub(crate) fn point_distance(&self, p: &Point) -> f64 {
        let g = self.to_grid(p);
        let (w, h) = self.size();
        let outside = if g.x < 0.0 || g.y < 0.0 || g.x > w || g.y > h {
            0.0
        } else {
            g.x.min(w - g.x).min(g.y).min(h - g.y)
        };
        let res = self.grid.resolution();
        self.blocked_cells()
            .map(|(ix, iy)| {
                let (x0, y0) = (ix as f64 * res, iy as f64 * res);
                let dx = (x0 - g.x).max(0.0).max(g.x - x0 - res);
                let dy = (y0 - g.y).max(0.0).max(g.y - y0 - res);
                dx.hypot(dy)
            })
            .fold(outside, f64::min)
    }

    /// Distance from a map-frame segment to the nearest blocked cell or the
    /// outside of the grid.
    pub(crate) fn segment_distance(&self, a: &Point, b: &Point) -> f64 {
        let (ga, gb) = (self.to_grid(a), self.to_grid(b));
        let (w, h) = self.size();
        // the distance to the outside of a convex region is concave along
        // a segment inside it: its minimum is at an endpoint
        let wall = |g: &Point| {
            if g.x < 0.0 || g.y < 0.0 || g.x > w || g.y > h {
                0.0
            } else {
                g.x.min(w - g.x).min(g.y).min(h - g.y)
            }
        };
        let outside = wall(&ga).min(wall(&gb));
        self.blocked_cells()
            .map(|(ix, iy)| {
                let sq = self.square(ix, iy);
                if winding(&ga, &sq) != 0 {
                    return 0.0;
                }
                (0..4)
                    .map(|i| segment_segment(&ga, &gb, &sq[i], &sq[(i + 1) % 4]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(outside, f64::min)
    }

    /// Whether the convex map-frame polygon meets a blocked cell or the
    /// outside of the grid (touching counts).
    pub(crate) fn convex_meets(&self, poly: &[Point]) -> bool {
        let g: Vec<Point> = poly.iter().map(|p| self.to_grid(p)).collect();
        let (w, h) = self.size();
        if g.iter().any(|q| q.x <= 0.0 || q.y <= 0.0 || q.x >= w || q.y >= h) {
            return true;
        }
        self.blocked_cells().any(|(ix, iy)| {
            let sq = self.square(ix, iy);
            convex_meets_shape(&g, &PlacedShape::Polygon { vertices: sq.to_vec() })
        })
    }
}
