//! Object and obstacle shapes: the closed set circle, box, polygon.

use crate::distance::{ring_self_intersects, signed_area};
use crate::{Aabb, GeometryError, Point, Pose2};
use serde::{Deserialize, Serialize};

/// A 2-D shape in its own frame, written as in the scene format:
/// `{"circle": r}`, `{"box": [size_x, size_y]}` (centred, turned by the
/// pose's yaw) or `{"polygon": [[x, y], ...]}` (in the object's frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", try_from = "ShapeRepr")]
pub enum Shape {
    /// A disc of the given radius centred on the pose.
    Circle(f64),
    /// A rectangle of the given full sizes along the pose's x and y.
    Box([f64; 2]),
    /// A simple polygon in the object's frame.
    Polygon(Vec<[f64; 2]>),
}

/// The written form of a shape: a map with exactly one of the keys. A
/// plain struct (not an externally tagged enum) so YAML reads it as a map
/// too, and a wrong key is named in the error.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShapeRepr {
    circle: Option<f64>,
    #[serde(rename = "box")]
    rect: Option<[f64; 2]>,
    polygon: Option<Vec<[f64; 2]>>,
}

impl TryFrom<ShapeRepr> for Shape {
    type Error = String;
    fn try_from(r: ShapeRepr) -> Result<Self, Self::Error> {
        match (r.circle, r.rect, r.polygon) {
            (Some(c), None, None) => Ok(Shape::Circle(c)),
            (None, Some(b), None) => Ok(Shape::Box(b)),
            (None, None, Some(p)) => Ok(Shape::Polygon(p)),
            (None, None, None) => Err("a shape needs one of `circle`, `box`, `polygon`".into()),
            _ => Err("a shape has exactly one of `circle`, `box`, `polygon`".into()),
        }
    }
}

impl Shape {
    /// Checks sizes (finite, positive) and polygons (at least 3 vertices,
    /// non-zero area, not self-intersecting).
    pub fn validate(&self) -> Result<(), GeometryError> {
        match self {
            Shape::Circle(r) => check_positive("circle radius", *r),
            Shape::Box([sx, sy]) => {
                check_positive("box size_x", *sx)?;
                check_positive("box size_y", *sy)
            }
            Shape::Polygon(pts) => validate_polygon(pts),
        }
    }

    /// The largest distance from the frame origin to the shape.
    pub fn circumradius(&self) -> f64 {
        match self {
            Shape::Circle(r) => *r,
            Shape::Box([sx, sy]) => 0.5 * sx.hypot(*sy),
            Shape::Polygon(pts) => pts.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max),
        }
    }

    /// The shape placed at a pose in the map frame.
    pub fn placed(&self, pose: &Pose2) -> PlacedShape {
        match self {
            Shape::Circle(r) => PlacedShape::Circle { center: pose.position(), radius: *r },
            Shape::Box([sx, sy]) => {
                let (hx, hy) = (0.5 * sx, 0.5 * sy);
                let local = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)];
                PlacedShape::Polygon {
                    vertices: local.iter().map(|&(x, y)| pose.transform_point(&Point::new(x, y))).collect(),
                }
            }
            Shape::Polygon(pts) => {
                let mut vertices: Vec<Point> =
                    pts.iter().map(|p| pose.transform_point(&Point::new(p[0], p[1]))).collect();
                if signed_area(&vertices) < 0.0 {
                    vertices.reverse();
                }
                PlacedShape::Polygon { vertices }
            }
        }
    }
}

fn check_finite(what: &'static str, v: f64) -> Result<(), GeometryError> {
    if v.is_finite() { Ok(()) } else { Err(GeometryError::NonFinite { what, value: v }) }
}

fn check_positive(what: &'static str, v: f64) -> Result<(), GeometryError> {
    check_finite(what, v)?;
    if v > 0.0 { Ok(()) } else { Err(GeometryError::NonPositive { what, value: v }) }
}

/// Checks that a ring of `[x, y]` pairs is a usable simple polygon.
pub fn validate_polygon(pts: &[[f64; 2]]) -> Result<(), GeometryError> {
    for p in pts {
        check_finite("polygon vertex", p[0])?;
        check_finite("polygon vertex", p[1])?;
    }
    if pts.len() < 3 {
        return Err(GeometryError::DegeneratePolygon {
            reason: format!("{} vertices, at least 3 are needed", pts.len()),
        });
    }
    let ring: Vec<Point> = pts.iter().map(|p| Point::new(p[0], p[1])).collect();
    let area = signed_area(&ring).abs();
    if area < 1e-9 {
        return Err(GeometryError::DegeneratePolygon { reason: "zero area".into() });
    }
    if ring_self_intersects(&ring) {
        return Err(GeometryError::DegeneratePolygon { reason: "edges cross each other".into() });
    }
    Ok(())
}

/// A disc in the map frame: a keep-out zone, a size bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Centre in the map frame.
    pub center: Point,
    /// Radius, metres.
    pub radius: f64,
}

impl Disc {
    /// A disc.
    pub fn new(center: Point, radius: f64) -> Self {
        Self { center, radius }
    }

    /// The disc as a placed shape.
    pub fn to_shape(&self) -> PlacedShape {
        PlacedShape::Circle { center: self.center, radius: self.radius }
    }
}

/// A shape placed in the map frame: a disc, or a counter-clockwise polygon.
#[derive(Debug, Clone, PartialEq)]
pub enum PlacedShape {
    /// A disc.
    Circle {
        /// Centre in the map frame.
        center: Point,
        /// Radius.
        radius: f64,
    },
    /// A simple polygon, counter-clockwise, in the map frame.
    Polygon {
        /// Vertices, counter-clockwise.
        vertices: Vec<Point>,
    },
}

impl PlacedShape {
    /// The bounding box.
    pub fn aabb(&self) -> Aabb {
        match self {
            PlacedShape::Circle { center, radius } => Aabb::new(
                Point::new(center.x - radius, center.y - radius),
                Point::new(center.x + radius, center.y + radius),
            ),
            PlacedShape::Polygon { vertices } => {
                Aabb::from_points(vertices.iter()).expect("validated polygons have vertices")
            }
        }
    }

    /// Distance from `p` to the shape (0 inside).
    pub fn distance_to_point(&self, p: &Point) -> f64 {
        match self {
            PlacedShape::Circle { center, radius } => ((p - center).norm() - radius).max(0.0),
            PlacedShape::Polygon { vertices } => {
                if crate::distance::point_in_polygon(p, vertices) {
                    0.0
                } else {
                    crate::distance::distance_point_ring(p, vertices)
                }
            }
        }
    }

    /// The circumscribed radius about [`PlacedShape::center`]: the disc's
    /// radius, or the largest distance from the vertex centroid to a
    /// vertex. (parry's bounding sphere is centred on the bounding box, not
    /// on this centre, so it is not used here: keep-out discs and size
    /// limits are defined about the centre.)
    pub fn circumradius(&self) -> f64 {
        match self {
            PlacedShape::Circle { radius, .. } => *radius,
            PlacedShape::Polygon { vertices } => {
                let c = self.center();
                vertices.iter().map(|v| (v - c).norm()).fold(0.0, f64::max)
            }
        }
    }

    /// The disc about the centre that contains the shape, grown by `margin`.
    pub fn enclosing_disc(&self, margin: f64) -> Disc {
        Disc { center: self.center(), radius: self.circumradius() + margin }
    }

    /// How far from the centre, along the unit direction `dir`, a point is
    /// `distance` from the outline (on the outside): `radius + distance` for
    /// a disc; for a polygon found by bisection to 1e-9 m (exact for convex
    /// shapes, where the distance grows along the ray).
    pub fn ray_to_offset(&self, dir: &crate::Vector, distance: f64) -> f64 {
        let distance = distance.max(0.0);
        match self {
            PlacedShape::Circle { radius, .. } => radius + distance,
            PlacedShape::Polygon { .. } => {
                let c = self.center();
                let (mut lo, mut hi) = (0.0, self.circumradius() + distance + 1e-6);
                while hi - lo > 1e-9 {
                    let mid = 0.5 * (lo + hi);
                    if self.distance_to_point(&(c + dir * mid)) < distance {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                hi
            }
        }
    }

    /// A representative centre (disc centre or vertex centroid).
    pub fn center(&self) -> Point {
        match self {
            PlacedShape::Circle { center, .. } => *center,
            PlacedShape::Polygon { vertices } => {
                let n = vertices.len() as f64;
                let s = vertices.iter().fold(crate::Vector::zeros(), |acc, v| acc + v.coords);
                Point::from(s / n)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_contract_shapes() {
        let c: Shape = serde_json::from_str(r#"{"circle": 0.25}"#).unwrap();
        assert_eq!(c, Shape::Circle(0.25));
        let b: Shape = serde_json::from_str(r#"{"box": [1.2, 0.6]}"#).unwrap();
        assert_eq!(b, Shape::Box([1.2, 0.6]));
        let e = serde_json::from_str::<Shape>(r#"{"triangle": 1}"#).unwrap_err().to_string();
        assert!(e.contains("unknown field `triangle`"), "{e}");
        assert!(serde_json::from_str::<Shape>(r#"{"circle": 1, "box": [1, 1]}"#).is_err());
        assert_eq!(serde_json::to_string(&Shape::Circle(0.5)).unwrap(), r#"{"circle":0.5}"#);
    }

    #[test]
    fn rejects_bad_sizes() {
        assert!(Shape::Circle(-1.0).validate().is_err());
        assert!(Shape::Circle(f64::NAN).validate().is_err());
        assert!(Shape::Box([1.0, 0.0]).validate().is_err());
        assert!(Shape::Polygon(vec![[0.0, 0.0], [1.0, 0.0]]).validate().is_err());
        assert!(Shape::Polygon(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).validate().is_err());
        assert!(Shape::Polygon(vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]).validate().is_err());
    }

    #[test]
    fn circumradius_and_ray_offsets_are_about_the_centre() {
        let b = Shape::Box([2.0, 1.0]).placed(&Pose2::new(1.0, 1.0, 0.3));
        assert!((b.circumradius() - 1.25_f64.sqrt()).abs() < 1e-12);
        let d = b.enclosing_disc(0.5);
        assert!(
            (d.radius - 1.25_f64.sqrt() - 0.5).abs() < 1e-12
                && (d.center - Point::new(1.0, 1.0)).norm() < 1e-12
        );
        let c = Shape::Circle(0.2).placed(&Pose2::new(0.0, 0.0, 0.0));
        assert_eq!(c.circumradius(), 0.2);
        assert_eq!(c.ray_to_offset(&crate::Vector::new(0.0, 1.0), 0.3), 0.5);
        let dir = crate::Vector::new(0.3_f64.cos(), 0.3_f64.sin());
        let t = b.ray_to_offset(&dir, 0.4);
        assert!((b.distance_to_point(&(b.center() + dir * t)) - 0.4).abs() < 1e-6);
    }

    #[test]
    fn box_is_turned_by_yaw() {
        let s = Shape::Box([2.0, 1.0]).placed(&Pose2::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
        let a = s.aabb();
        assert!((a.width() - 1.0).abs() < 1e-12 && (a.height() - 2.0).abs() < 1e-12);
        assert_eq!(s.distance_to_point(&Point::new(0.0, 0.0)), 0.0);
        assert!((s.distance_to_point(&Point::new(1.5, 0.0)) - 1.0).abs() < 1e-12);
    }
}
