//! Planar poses `[x, y, yaw]` (REP-103: x forward, y left, yaw counter-clockwise).

use crate::{Point, Vector, na};
use serde::{Deserialize, Serialize};

/// A planar pose: position in metres and heading in radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 3]", into = "[f64; 3]")]
pub struct Pose2 {
    /// x in metres.
    pub x: f64,
    /// y in metres.
    pub y: f64,
    /// heading in radians, counter-clockwise from +x.
    pub yaw: f64,
}

impl From<[f64; 3]> for Pose2 {
    fn from(v: [f64; 3]) -> Self {
        Self { x: v[0], y: v[1], yaw: v[2] }
    }
}

impl From<Pose2> for [f64; 3] {
    fn from(p: Pose2) -> Self {
        [p.x, p.y, p.yaw]
    }
}

impl Pose2 {
    /// A pose from its three components.
    pub fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self { x, y, yaw }
    }

    /// The identity pose at the origin.
    pub fn identity() -> Self {
        Self::new(0.0, 0.0, 0.0)
    }

    /// The position part.
    pub fn position(&self) -> Point {
        Point::new(self.x, self.y)
    }

    /// Whether every component is a finite number.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.yaw.is_finite()
    }

    /// Maps a point given in this pose's frame into the parent frame.
    pub fn transform_point(&self, local: &Point) -> Point {
        let (s, c) = self.yaw.sin_cos();
        Point::new(self.x + c * local.x - s * local.y, self.y + s * local.x + c * local.y)
    }

    /// Rotates a vector given in this pose's frame into the parent frame.
    pub fn rotate_vector(&self, local: &Vector) -> Vector {
        let (s, c) = self.yaw.sin_cos();
        Vector::new(c * local.x - s * local.y, s * local.x + c * local.y)
    }

    /// Maps a point of the parent frame into this pose's frame.
    pub fn inverse_transform_point(&self, world: &Point) -> Point {
        let (s, c) = self.yaw.sin_cos();
        let dx = world.x - self.x;
        let dy = world.y - self.y;
        Point::new(c * dx + s * dy, -s * dx + c * dy)
    }

    /// The nalgebra isometry of this pose (used by the parry boundary).
    pub fn isometry(&self) -> na::Isometry2<f64> {
        na::Isometry2::new(Vector::new(self.x, self.y), self.yaw)
    }
}

/// Normalises an angle to `(-pi, pi]`.
pub fn normalize_angle(a: f64) -> f64 {
    let mut r = a % std::f64::consts::TAU;
    if r <= -std::f64::consts::PI {
        r += std::f64::consts::TAU;
    } else if r > std::f64::consts::PI {
        r -= std::f64::consts::TAU;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transform_round_trip() {
        let p = Pose2::new(1.0, -2.0, 0.7);
        let local = Point::new(0.3, 0.4);
        let w = p.transform_point(&local);
        let back = p.inverse_transform_point(&w);
        assert!((back - local).norm() < 1e-12);
    }

    #[test]
    fn quarter_turn_maps_x_to_y() {
        let p = Pose2::new(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let w = p.transform_point(&Point::new(1.0, 0.0));
        assert!((w - Point::new(0.0, 1.0)).norm() < 1e-12);
    }

    #[test]
    fn normalize_angle_range() {
        for a in [-10.0, -3.2, 0.0, 3.2, 7.0, std::f64::consts::PI] {
            let n = normalize_angle(a);
            assert!(n > -std::f64::consts::PI - 1e-12 && n <= std::f64::consts::PI + 1e-12);
            assert!(
                ((n - a) / std::f64::consts::TAU).fract().abs() < 1e-9
                    || ((n - a) / std::f64::consts::TAU).fract().abs() > 1.0 - 1e-9
            );
        }
    }
}
