//! The one boundary to parry2d: builds parry shapes from our shapes and
//! runs parry's narrow-phase queries.
//!
//! parry2d-f64 0.25 uses nalgebra 0.34 with `f64`, the same types as this
//! crate ([`crate::Point`] is `nalgebra::Point2<f64>`), so points cross this
//! boundary unchanged; only shapes are translated here. The decision and its
//! reasons are written in `docs/geometry.md`.

use crate::distance::{point_in_polygon, signed_area};
use crate::{PlacedShape, Point, Vector, na};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, Capsule, ConvexPolygon, Polyline, SharedShape};

/// A parry shape with its placement in the map frame.
#[derive(Clone)]
pub struct ParryShape {
    shape: SharedShape,
    iso: na::Isometry2<f64>,
    /// For a non-convex polygon parry holds only the boundary; the ring is
    /// kept to answer "is the query shape inside".
    concave_ring: Option<Vec<Point>>,
}

impl std::fmt::Debug for ParryShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParryShape").field("concave", &self.concave_ring.is_some()).finish()
    }
}

fn is_convex(vertices: &[Point]) -> bool {
    let n = vertices.len();
    let sign = signed_area(vertices).signum();
    (0..n).all(|i| {
        let (a, b, c) = (&vertices[i], &vertices[(i + 1) % n], &vertices[(i + 2) % n]);
        let cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
        cross * sign >= -1e-12
    })
}

impl ParryShape {
    /// The parry shape of a placed obstacle shape: a ball, a convex
    /// polygon, or (non-convex) the boundary polyline.
    pub fn from_placed(shape: &PlacedShape) -> Self {
        match shape {
            PlacedShape::Circle { center, radius } => Self {
                shape: SharedShape::new(Ball::new(*radius)),
                iso: na::Isometry2::translation(center.x, center.y),
                concave_ring: None,
            },
            PlacedShape::Polygon { vertices } => {
                if is_convex(vertices)
                    && let Some(cp) = ConvexPolygon::from_convex_hull(vertices)
                {
                    return Self {
                        shape: SharedShape::new(cp),
                        iso: na::Isometry2::identity(),
                        concave_ring: None,
                    };
                }
                let n = vertices.len() as u32;
                let indices: Vec<[u32; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
                Self {
                    shape: SharedShape::new(Polyline::new(vertices.clone(), Some(indices))),
                    iso: na::Isometry2::identity(),
                    concave_ring: Some(vertices.clone()),
                }
            }
        }
    }

    /// Whether the capsule of radius `r` around segment `ab` overlaps the
    /// shape (touching counts as overlap).
    pub fn hits_capsule(&self, a: &Point, b: &Point, r: f64) -> bool {
        if let Some(ring) = &self.concave_ring
            && (point_in_polygon(a, ring) || point_in_polygon(b, ring))
        {
            return true;
        }
        let capsule = Capsule::new(*a, *b, r);
        query::intersection_test(&na::Isometry2::identity(), &capsule, &self.iso, self.shape.as_ref())
            .unwrap_or(true)
    }

    /// Whether the convex polygon `hull` (counter-clockwise, map frame)
    /// overlaps the shape.
    pub fn hits_convex(&self, hull: &[Point]) -> bool {
        if let Some(ring) = &self.concave_ring {
            if hull.iter().any(|p| point_in_polygon(p, ring)) {
                return true;
            }
            if ring.iter().any(|p| point_in_polygon(p, hull)) {
                return true;
            }
        }
        let Some(cp) = ConvexPolygon::from_convex_hull(hull) else {
            return true;
        };
        query::intersection_test(&na::Isometry2::identity(), &cp, &self.iso, self.shape.as_ref())
            .unwrap_or(true)
    }

    /// Distance between the disc of radius `r` at `p` and the shape.
    pub fn distance_to_disc(&self, p: &Point, r: f64) -> f64 {
        let ball = Ball::new(r);
        let iso = na::Isometry2::new(Vector::new(p.x, p.y), 0.0);
        query::distance(&iso, &ball, &self.iso, self.shape.as_ref()).unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsule_against_box_and_ball() {
        let boxed = ParryShape::from_placed(&crate::Shape::Box([1.0, 1.0]).placed(&crate::Pose2::identity()));
        assert!(boxed.hits_capsule(&Point::new(-2.0, 0.0), &Point::new(2.0, 0.0), 0.1));
        assert!(!boxed.hits_capsule(&Point::new(-2.0, 1.0), &Point::new(2.0, 1.0), 0.4));
        assert!(boxed.hits_capsule(&Point::new(-2.0, 1.0), &Point::new(2.0, 1.0), 0.6));
        let ball =
            ParryShape::from_placed(&PlacedShape::Circle { center: Point::new(0.0, 0.0), radius: 0.5 });
        assert!(!ball.hits_capsule(&Point::new(-2.0, 1.0), &Point::new(2.0, 1.0), 0.4));
        assert!((ball.distance_to_disc(&Point::new(2.0, 0.0), 0.5) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn concave_polygon_contains_capsule() {
        let l = PlacedShape::Polygon {
            vertices: vec![
                Point::new(0.0, 0.0),
                Point::new(3.0, 0.0),
                Point::new(3.0, 1.0),
                Point::new(1.0, 1.0),
                Point::new(1.0, 3.0),
                Point::new(0.0, 3.0),
            ],
        };
        let s = ParryShape::from_placed(&l);
        // a short capsule deep inside the L touches no edge but is inside
        assert!(s.hits_capsule(&Point::new(0.5, 0.4), &Point::new(0.5, 0.6), 0.05));
        // in the notch of the L: free
        assert!(!s.hits_capsule(&Point::new(2.0, 2.0), &Point::new(2.5, 2.5), 0.3));
    }
}
