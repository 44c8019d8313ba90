//! Convex hull, point in polygon, segment predicates and footprint hulls.

use crate::brute;
use crate::rooms::arb_shape;
use actgraph_geometry::distance::{
    convex_hull, distance_point_segment, distance_segment_segment, point_in_polygon, segments_intersect,
    signed_area,
};
use actgraph_geometry::{Footprint, PlacedShape, Point, Shape};
use proptest::prelude::*;

fn arb_point() -> impl Strategy<Value = Point> {
    (-2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y)| Point::new(x, y))
}

/// Points on a few lines and a lattice too (collinear and repeated inputs).
fn arb_points() -> impl Strategy<Value = Vec<Point>> {
    let lattice = (-3i32..3, -3i32..3).prop_map(|(x, y)| Point::new(0.5 * x as f64, 0.5 * y as f64));
    prop::collection::vec(prop_oneof![arb_point(), lattice], 1..40)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The hull is counter-clockwise and strictly convex, its vertices are
    /// input points, and it contains every input point.
    #[test]
    fn convex_hull_contains_inputs_and_is_strictly_convex(pts in arb_points()) {
        let h = convex_hull(&pts);
        for v in &h {
            prop_assert!(pts.iter().any(|p| (p - v).norm() < 1e-12), "hull vertex {:?} is not an input", v);
        }
        if h.len() >= 3 {
            let n = h.len();
            for i in 0..n {
                let (a, b, c) = (&h[i], &h[(i + 1) % n], &h[(i + 2) % n]);
                prop_assert!(brute::orient(a, b, c) > 0.0, "hull not strictly convex at {:?}", b);
            }
            for p in &pts {
                for i in 0..n {
                    prop_assert!(brute::orient(&h[i], &h[(i + 1) % n], p) >= -1e-9, "{:?} outside the hull", p);
                }
            }
            prop_assert!((signed_area(&h) - signed_area(&convex_hull(&h))).abs() < 1e-12);
        } else {
            // fewer than 3 hull vertices: every point lies on the segment (or point) they span
            let (a, b) = (h[0], *h.last().unwrap());
            for p in &pts {
                prop_assert!(brute::point_segment(p, &a, &b) < 1e-9, "{:?} off the degenerate hull", p);
            }
        }
    }

    /// Point in polygon agrees with the winding number away from the boundary.
    #[test]
    fn point_in_polygon_matches_winding_number(
        shape in arb_shape(1.0),
        queries in prop::collection::vec((-1.0..2.0f64, -1.0..2.0f64), 48),
    ) {
        if let PlacedShape::Polygon { vertices } = &shape {
            for (x, y) in queries {
                let p = Point::new(x, y);
                if brute::ring_distance(&p, vertices) < 1e-9 {
                    continue;
                }
                prop_assert_eq!(point_in_polygon(&p, vertices), brute::winding(&p, vertices) != 0, "at {:?}", p);
            }
        }
    }

    /// Segment predicates agree with the independent versions.
    #[test]
    fn segment_distances_match_independent_reference(
        a in arb_point(), b in arb_point(), c in arb_point(), d in arb_point(), p in arb_point(),
    ) {
        prop_assert!((distance_point_segment(&p, &a, &b) - brute::point_segment(&p, &a, &b)).abs() < 1e-12);
        let dd = distance_segment_segment(&a, &b, &c, &d);
        prop_assert!((dd - brute::segment_segment(&a, &b, &c, &d)).abs() < 1e-12);
        prop_assert!((dd - distance_segment_segment(&c, &d, &a, &b)).abs() < 1e-12, "not symmetric");
        prop_assert_eq!(segments_intersect(&a, &b, &c, &d), brute::segments_cross(&a, &b, &c, &d));
        // no sampled pair of points is closer than the distance
        for i in 0..=20 {
            let q = a + (b - a) * (i as f64 / 20.0);
            prop_assert!(brute::point_segment(&q, &c, &d) >= dd - 1e-12);
        }
    }

    /// A box footprint: the circumscribed radius covers it, and the swept
    /// hull contains the footprint placed at both ends facing along the move.
    #[test]
    fn footprint_swept_hull_contains_both_ends(
        sx in 0.1..1.0f64, sy in 0.1..1.0f64, a in arb_point(), b in arb_point(),
    ) {
        let fp = Footprint::new(Shape::Box([sx, sy])).unwrap();
        prop_assert!((fp.radius() - 0.5 * sx.hypot(sy)).abs() < 1e-12);
        let hull = fp.swept_hull(&a, &b);
        prop_assert!(signed_area(&hull) > 0.0);
        let expected = sx * sy + sy * (b - a).norm();
        prop_assert!((signed_area(&hull) - expected).abs() < 1e-9, "area {} vs {}", signed_area(&hull), expected);
        let d = b - a;
        let yaw = if d.norm() > 1e-12 { d.y.atan2(d.x) } else { 0.0 };
        for end in [a, b] {
            let pose = actgraph_geometry::Pose2::new(end.x, end.y, yaw);
            for (x, y) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
                let q = pose.transform_point(&Point::new(x * sx, y * sy));
                prop_assert!((q - end).norm() <= fp.radius() + 1e-12);
                let n = hull.len();
                for i in 0..n {
                    prop_assert!(brute::orient(&hull[i], &hull[(i + 1) % n], &q) >= -1e-9);
                }
            }
        }
    }
}

/// Fixed cases of the polygon predicates.
#[test]
fn hull_of_collinear_and_repeated_points() {
    let line: Vec<Point> = (0..5).map(|i| Point::new(i as f64, 2.0 * i as f64)).collect();
    let h = convex_hull(&line);
    assert_eq!(h.len(), 2, "{h:?}");
    let square = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
    let mut pts = square.to_vec();
    pts.extend(square);
    pts.push(Point::new(0.5, 0.0)); // on an edge: not a hull vertex
    let h = convex_hull(&pts);
    assert_eq!(h.len(), 4, "{h:?}");
    assert!((signed_area(&h) - 1.0).abs() < 1e-12);
}
