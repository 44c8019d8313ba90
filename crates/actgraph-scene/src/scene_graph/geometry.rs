//! Distances between placed shapes, for `around`, `beside`, `on` and `in`.

use actgraph_geometry::distance::{distance_segment_segment, point_in_polygon};
use actgraph_geometry::{PlacedShape, Point};

/// The gap between two placed shapes: 0 when they touch, overlap or one
/// contains the other.
pub(crate) fn shape_gap(a: &PlacedShape, b: &PlacedShape) -> f64 {
    match (a, b) {
        (PlacedShape::Circle { center: ca, radius: ra }, PlacedShape::Circle { center: cb, radius: rb }) => {
            ((ca - cb).norm() - ra - rb).max(0.0)
        }
        (PlacedShape::Circle { center, radius }, poly @ PlacedShape::Polygon { .. })
        | (poly @ PlacedShape::Polygon { .. }, PlacedShape::Circle { center, radius }) => {
            (poly.distance_to_point(center) - radius).max(0.0)
        }
        (PlacedShape::Polygon { vertices: va }, PlacedShape::Polygon { vertices: vb }) => {
            if va.iter().any(|p| point_in_polygon(p, vb)) || vb.iter().any(|p| point_in_polygon(p, va)) {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for i in 0..va.len() {
                let (a0, a1) = (&va[i], &va[(i + 1) % va.len()]);
                for j in 0..vb.len() {
                    let (b0, b1) = (&vb[j], &vb[(j + 1) % vb.len()]);
                    best = best.min(distance_segment_segment(a0, a1, b0, b1));
                    if best == 0.0 {
                        return 0.0;
                    }
                }
            }
            best
        }
    }
}

/// Whether the point lies inside (or on) the shape.
pub(crate) fn shape_contains(shape: &PlacedShape, p: &Point) -> bool {
    shape.distance_to_point(p) <= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Pose2, Shape};

    #[test]
    fn gaps_between_shapes() {
        let table = Shape::Box([1.2, 0.6]).placed(&Pose2::new(0.0, 0.0, 0.0));
        let person = Shape::Circle(0.3).placed(&Pose2::new(0.0, 0.9, 0.0));
        assert!((shape_gap(&table, &person) - 0.3).abs() < 1e-12);
        assert!((shape_gap(&person, &table) - 0.3).abs() < 1e-12);
        let far = Shape::Circle(0.5).placed(&Pose2::new(3.0, 0.0, 0.0));
        assert!((shape_gap(&person, &far) - (3.0f64.hypot(0.9) - 0.8)).abs() < 1e-12);
        let table2 = Shape::Box([1.0, 1.0]).placed(&Pose2::new(2.1, 0.0, 0.0));
        assert!((shape_gap(&table, &table2) - 1.0).abs() < 1e-12);
        let inner = Shape::Box([0.1, 0.1]).placed(&Pose2::new(0.1, 0.0, 0.3));
        assert_eq!(shape_gap(&table, &inner), 0.0);
        assert!(shape_contains(&table, &Point::new(0.5, 0.2)));
        assert!(!shape_contains(&table, &Point::new(0.7, 0.2)));
    }
}
