//! Small exact planar predicates and distances on points, segments and
//! polygons, named `distance_<a>_<b>` / `<a>_<b>_intersect`.
//!
//! They are the hot inner loop of clearance and sweep checks against
//! polygon edges; parry handles the shape-level queries in
//! [`crate::parry_bridge`].

use crate::Point;

/// Distance from `p` to the closed segment `ab`.
pub fn distance_point_segment(p: &Point, a: &Point, b: &Point) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 <= 0.0 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

fn orient(a: &Point, b: &Point, c: &Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Whether the closed segments `ab` and `cd` share a point.
pub fn segments_intersect(a: &Point, b: &Point, c: &Point, d: &Point) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: &Point, q: &Point, r: &Point, o: f64| {
        o == 0.0 && r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

/// Distance between the closed segments `ab` and `cd` (0 when they cross).
pub fn distance_segment_segment(a: &Point, b: &Point, c: &Point, d: &Point) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    distance_point_segment(a, c, d)
        .min(distance_point_segment(b, c, d))
        .min(distance_point_segment(c, a, b))
        .min(distance_point_segment(d, a, b))
}

/// Whether `p` lies inside the simple polygon `poly` (crossing number;
/// points exactly on the boundary may go either way).
pub fn point_in_polygon(p: &Point, poly: &[Point]) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (pi, pj) = (&poly[i], &poly[j]);
        if (pi.y > p.y) != (pj.y > p.y) {
            let x = pj.x + (p.y - pj.y) * (pi.x - pj.x) / (pi.y - pj.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Distance from `p` to the boundary of `poly` (closed ring).
pub fn distance_point_ring(p: &Point, poly: &[Point]) -> f64 {
    let n = poly.len();
    (0..n).map(|i| distance_point_segment(p, &poly[i], &poly[(i + 1) % n])).fold(f64::INFINITY, f64::min)
}

/// Signed area of a ring (positive when counter-clockwise).
pub fn signed_area(poly: &[Point]) -> f64 {
    let n = poly.len();
    let mut s = 0.0;
    for i in 0..n {
        let (a, b) = (&poly[i], &poly[(i + 1) % n]);
        s += a.x * b.y - b.x * a.y;
    }
    0.5 * s
}

/// Whether the ring crosses itself (non-adjacent edges share a point).
pub fn ring_self_intersects(poly: &[Point]) -> bool {
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (&poly[i], &poly[(i + 1) % n]);
        for j in (i + 1)..n {
            if j == i || (j + 1) % n == i || j == (i + 1) % n {
                continue;
            }
            let (c, d) = (&poly[j], &poly[(j + 1) % n]);
            if segments_intersect(a, b, c, d) {
                return true;
            }
        }
    }
    false
}

/// Convex hull (counter-clockwise, no collinear points) by the monotone chain.
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup_by(|a, b| (*a - *b).norm() < 1e-12);
    if pts.len() < 3 {
        return pts;
    }
    let mut lower: Vec<Point> = Vec::new();
    for p in &pts {
        while lower.len() >= 2 && orient(&lower[lower.len() - 2], &lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(*p);
    }
    let mut upper: Vec<Point> = Vec::new();
    for p in pts.iter().rev() {
        while upper.len() >= 2 && orient(&upper[upper.len() - 2], &upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(*p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn segment_distances() {
        assert!((distance_point_segment(&p(0.5, 1.0), &p(0.0, 0.0), &p(1.0, 0.0)) - 1.0).abs() < 1e-12);
        assert!((distance_point_segment(&p(2.0, 0.0), &p(0.0, 0.0), &p(1.0, 0.0)) - 1.0).abs() < 1e-12);
        assert_eq!(distance_segment_segment(&p(0.0, -1.0), &p(0.0, 1.0), &p(-1.0, 0.0), &p(1.0, 0.0)), 0.0);
        assert!(
            (distance_segment_segment(&p(0.0, 0.0), &p(1.0, 0.0), &p(0.0, 2.0), &p(1.0, 2.0)) - 2.0).abs()
                < 1e-12
        );
    }

    #[test]
    fn polygon_predicates() {
        let sq = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        assert!(point_in_polygon(&p(0.5, 0.5), &sq));
        assert!(!point_in_polygon(&p(1.5, 0.5), &sq));
        assert!((signed_area(&sq) - 1.0).abs() < 1e-12);
        assert!(!ring_self_intersects(&sq));
        let bow = [p(0.0, 0.0), p(1.0, 1.0), p(1.0, 0.0), p(0.0, 1.0)];
        assert!(ring_self_intersects(&bow));
    }

    #[test]
    fn hull_of_square_with_inner_point() {
        let h = convex_hull(&[p(0.0, 0.0), p(1.0, 0.0), p(0.5, 0.5), p(1.0, 1.0), p(0.0, 1.0)]);
        assert_eq!(h.len(), 4);
        assert!(signed_area(&h) > 0.0);
    }
}
