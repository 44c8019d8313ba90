//! Robot footprints and the rule for what a moving robot sweeps.
//!
//! Rule (documented in `docs/geometry.md`): at a graph node the robot may
//! turn in place, so a node needs the footprint's circumscribed disc about
//! the robot origin to be free. Along an edge the robot translates facing
//! the direction of travel, so an edge needs the convex hull of the
//! footprint at both ends (oriented along the edge) to be free; for a
//! circular footprint that is the capsule of its radius.

use crate::distance::convex_hull;
use crate::{GeometryError, Point, Pose2, Shape};

/// A robot footprint: a shape in the robot frame (x forward).
#[derive(Debug, Clone, PartialEq)]
pub struct Footprint {
    shape: Shape,
    radius: f64,
    hull: Vec<Point>,
}

impl Footprint {
    /// A footprint from a validated shape.
    pub fn new(shape: Shape) -> Result<Self, GeometryError> {
        shape.validate()?;
        let radius = shape.circumradius();
        let hull = match &shape {
            Shape::Circle(_) => Vec::new(),
            other => match other.placed(&Pose2::identity()) {
                crate::PlacedShape::Polygon { vertices } => convex_hull(&vertices),
                crate::PlacedShape::Circle { .. } => Vec::new(),
            },
        };
        Ok(Self { shape, radius, hull })
    }

    /// A circular footprint of radius `r`.
    pub fn circle(r: f64) -> Result<Self, GeometryError> {
        Self::new(Shape::Circle(r))
    }

    /// The footprint's shape.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// The circumscribed radius about the robot origin: the clearance a node needs.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Whether the footprint is a disc.
    pub fn is_circle(&self) -> bool {
        matches!(self.shape, Shape::Circle(_))
    }

    /// The footprint's convex hull in the robot frame (empty for a disc).
    pub fn local_hull(&self) -> &[Point] {
        &self.hull
    }

    /// The footprint's convex hull placed at `pose` (empty for a disc).
    pub fn hull_at(&self, pose: &Pose2) -> Vec<Point> {
        self.hull.iter().map(|p| pose.transform_point(p)).collect()
    }

    /// The convex hull swept when translating from `a` to `b` facing the
    /// direction of travel (empty for a disc: use the capsule of [`Self::radius`]).
    pub fn swept_hull(&self, a: &Point, b: &Point) -> Vec<Point> {
        if self.is_circle() {
            return Vec::new();
        }
        let d = b - a;
        let yaw = if d.norm() > 1e-12 { d.y.atan2(d.x) } else { 0.0 };
        let pa = Pose2::new(a.x, a.y, yaw);
        let pb = Pose2::new(b.x, b.y, yaw);
        let mut pts: Vec<Point> = self.hull.iter().map(|p| pa.transform_point(p)).collect();
        pts.extend(self.hull.iter().map(|p| pb.transform_point(p)));
        convex_hull(&pts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_footprint_radius_and_sweep() {
        let f = Footprint::new(Shape::Box([0.4, 0.2])).unwrap();
        assert!((f.radius() - 0.5 * (0.4f64).hypot(0.2)).abs() < 1e-12);
        let hull = f.swept_hull(&Point::new(0.0, 0.0), &Point::new(0.0, 1.0));
        let aabb = crate::Aabb::from_points(hull.iter()).unwrap();
        // travelling along +y the 0.2 m side is across the motion
        assert!((aabb.width() - 0.2).abs() < 1e-9);
        assert!((aabb.height() - 1.4).abs() < 1e-9);
    }

    #[test]
    fn rejects_invalid_footprint() {
        assert!(Footprint::circle(0.0).is_err());
    }
}
