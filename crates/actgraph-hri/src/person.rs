//! Person state from body keypoints (dissertation 4.3.1): 25 OpenPose
//! BODY_25 joints with pixel coordinates, confidence and depth, a pinhole
//! camera, the person's 3-D position (mean of the back-projected joints) and
//! facing (from shoulders and hips); the observation reliability (eq. 4.1)
//! and the held reliability with decay and refresh (eq. 4.2).

use crate::settings::{CameraSettings, ReliabilitySettings};
use actgraph_geometry::na::{Point3, Rotation3, Vector3};
use actgraph_geometry::{Point, Pose2};

/// Number of OpenPose BODY_25 joints.
pub const NUM_JOINTS: usize = 25;

/// BODY_25 joint indices used for the facing.
pub mod joint {
    /// Right shoulder.
    pub const R_SHOULDER: usize = 2;
    /// Left shoulder.
    pub const L_SHOULDER: usize = 5;
    /// Right hip.
    pub const R_HIP: usize = 9;
    /// Left hip.
    pub const L_HIP: usize = 12;
    /// Nose.
    pub const NOSE: usize = 0;
}

/// One detected joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keypoint {
    /// Pixel column.
    pub u: f64,
    /// Pixel row.
    pub v: f64,
    /// Detector confidence in `[0, 1]` (0: not detected).
    pub confidence: f64,
    /// Depth along the optical axis (m); not finite or <= 0: no depth.
    pub depth: f64,
}

/// A pinhole camera with its pose in the map frame. The optical frame has
/// `z` forward, `x` right, `y` down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Intrinsics and mounting.
    pub settings: CameraSettings,
    /// Optical-frame to map-frame rotation.
    rotation: Rotation3<f64>,
    /// Camera centre in the map frame.
    origin: Point3<f64>,
}

impl Camera {
    /// The camera mounted on a robot at `robot` (yaw turns the head with the base).
    pub fn on_robot(settings: CameraSettings, robot: &Pose2) -> Self {
        let [mx, my, mz] = settings.position;
        let p = robot.transform_point(&Point::new(mx, my));
        // Body frame (x forward, y left, z up) from the optical frame.
        let optical_to_body = Rotation3::from_matrix_unchecked(actgraph_geometry::na::Matrix3::new(
            0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0,
        ));
        let body_to_map = Rotation3::from_euler_angles(0.0, settings.pitch, robot.yaw);
        Self { settings, rotation: body_to_map * optical_to_body, origin: Point3::new(p.x, p.y, mz) }
    }

    /// The map-frame point seen at pixel `(u, v)` with depth `z`.
    pub fn back_project(&self, u: f64, v: f64, z: f64) -> Point3<f64> {
        let s = &self.settings;
        let pc = Vector3::new((u - s.cx) * z / s.fx, (v - s.cy) * z / s.fy, z);
        self.origin + self.rotation * pc
    }

    /// Pixel and depth of a map-frame point, or `None` behind the camera.
    pub fn project(&self, p: &Point3<f64>) -> Option<(f64, f64, f64)> {
        let pc = self.rotation.inverse() * (p - self.origin);
        if pc.z <= 1e-9 {
            return None;
        }
        let s = &self.settings;
        Some((s.fx * pc.x / pc.z + s.cx, s.fy * pc.y / pc.z + s.cy, pc.z))
    }

    /// Whether a pixel lies inside the image.
    pub fn in_image(&self, u: f64, v: f64) -> bool {
        (0.0..self.settings.width).contains(&u) && (0.0..self.settings.height).contains(&v)
    }
}

/// What one detection says about a person.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PersonEstimate {
    /// Mean of the back-projected joints (map frame).
    pub position: Point3<f64>,
    /// Facing (yaw, rad), when shoulders or hips were seen.
    pub facing: Option<f64>,
    /// Observation reliability `r_obs` (eq. 4.1).
    pub reliability: f64,
}

fn usable(k: &Keypoint, s: &ReliabilitySettings) -> bool {
    k.confidence >= s.min_joint_confidence && k.depth.is_finite() && k.depth > 0.0
}

/// Eq. 4.1: `r_obs = (1/25) sum_k c_k / (1 + (depth_k / C^ph)^2)`; a joint
/// without depth contributes nothing.
pub fn observation_reliability(joints: &[Keypoint; NUM_JOINTS], s: &ReliabilitySettings) -> f64 {
    let sum: f64 = joints
        .iter()
        .filter(|k| k.depth.is_finite() && k.depth > 0.0)
        .map(|k| k.confidence.clamp(0.0, 1.0) / (1.0 + (k.depth / s.depth_scale).powi(2)))
        .sum();
    sum / NUM_JOINTS as f64
}

/// The person's position, facing and observation reliability from one
/// detection, or `None` when no joint is usable.
pub fn estimate_person(
    joints: &[Keypoint; NUM_JOINTS],
    camera: &Camera,
    s: &ReliabilitySettings,
) -> Option<PersonEstimate> {
    let pts: Vec<Option<Point3<f64>>> =
        joints.iter().map(|k| usable(k, s).then(|| camera.back_project(k.u, k.v, k.depth))).collect();
    let seen: Vec<&Point3<f64>> = pts.iter().flatten().collect();
    if seen.is_empty() {
        return None;
    }
    let mean = seen.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / seen.len() as f64;
    // The person's left: from the right to the left shoulder / hip.
    let mut left = Vector3::zeros();
    for (r, l) in [(joint::R_SHOULDER, joint::L_SHOULDER), (joint::R_HIP, joint::L_HIP)] {
        if let (Some(pr), Some(pl)) = (&pts[r], &pts[l]) {
            left += pl - pr;
        }
    }
    let facing = (left.x.hypot(left.y) > 1e-6).then(|| (-left.x).atan2(left.y));
    Some(PersonEstimate {
        position: Point3::from(mean),
        facing,
        reliability: observation_reliability(joints, s),
    })
}

/// A standing person's joints in their own frame (x forward, y left, z up),
/// BODY_25 order: a stick figure for simulation and tests.
pub fn body_template() -> [Point3<f64>; NUM_JOINTS] {
    let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
    [
        p(0.08, 0.0, 1.60),    // 0 nose
        p(0.0, 0.0, 1.45),     // 1 neck
        p(0.0, -0.20, 1.42),   // 2 right shoulder
        p(0.0, -0.25, 1.15),   // 3 right elbow
        p(0.05, -0.25, 0.90),  // 4 right wrist
        p(0.0, 0.20, 1.42),    // 5 left shoulder
        p(0.0, 0.25, 1.15),    // 6 left elbow
        p(0.05, 0.25, 0.90),   // 7 left wrist
        p(0.0, 0.0, 0.95),     // 8 mid hip
        p(0.0, -0.12, 0.95),   // 9 right hip
        p(0.0, -0.12, 0.50),   // 10 right knee
        p(0.0, -0.12, 0.08),   // 11 right ankle
        p(0.0, 0.12, 0.95),    // 12 left hip
        p(0.0, 0.12, 0.50),    // 13 left knee
        p(0.0, 0.12, 0.08),    // 14 left ankle
        p(0.07, -0.04, 1.65),  // 15 right eye
        p(0.07, 0.04, 1.65),   // 16 left eye
        p(0.0, -0.08, 1.62),   // 17 right ear
        p(0.0, 0.08, 1.62),    // 18 left ear
        p(0.15, 0.14, 0.02),   // 19 left big toe
        p(0.13, 0.18, 0.02),   // 20 left small toe
        p(-0.05, 0.12, 0.02),  // 21 left heel
        p(0.15, -0.14, 0.02),  // 22 right big toe
        p(0.13, -0.18, 0.02),  // 23 right small toe
        p(-0.05, -0.12, 0.02), // 24 right heel
    ]
}

/// Projects a person standing at `pose` into the camera with the given
/// joint confidence: what an ideal detector would report.
pub fn render_person(pose: &Pose2, camera: &Camera, confidence: f64) -> [Keypoint; NUM_JOINTS] {
    let none = Keypoint { u: 0.0, v: 0.0, confidence: 0.0, depth: f64::NAN };
    let mut out = [none; NUM_JOINTS];
    for (k, j) in body_template().iter().enumerate() {
        let q = pose.transform_point(&Point::new(j.x, j.y));
        if let Some((u, v, z)) = camera.project(&Point3::new(q.x, q.y, j.z))
            && camera.in_image(u, v)
        {
            out[k] = Keypoint { u, v, confidence, depth: z };
        }
    }
    out
}

/// Held recognition reliability of one person (eq. 4.2, Fig. 4.2): the
/// last accepted observation decayed by `exp(-C^r (t - t_obs))`, refreshed
/// by a new observation when it is higher than the decayed value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldReliability {
    r_obs: f64,
    t_obs: f64,
    decay_rate: f64,
}

impl HeldReliability {
    /// A held value `initial` at time `t`.
    pub fn new(initial: f64, t: f64, decay_rate: f64) -> Self {
        Self { r_obs: initial, t_obs: t, decay_rate }
    }

    /// The held reliability at time `t >= t_obs`.
    pub fn at(&self, t: f64) -> f64 {
        self.r_obs * (-self.decay_rate * (t - self.t_obs).max(0.0)).exp()
    }

    /// Feeds an observation at `t`; returns whether it refreshed the value.
    pub fn observe(&mut self, t: f64, r_obs: f64) -> bool {
        if r_obs >= self.at(t) {
            self.r_obs = r_obs;
            self.t_obs = t;
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera_at(x: f64, y: f64, yaw: f64) -> Camera {
        Camera::on_robot(CameraSettings::default(), &Pose2::new(x, y, yaw))
    }

    #[test]
    fn projection_round_trips() {
        let c =
            Camera::on_robot(CameraSettings { pitch: 0.2, ..Default::default() }, &Pose2::new(1.0, 2.0, 0.7));
        let p = Point3::new(3.0, 3.5, 0.6);
        let (u, v, z) = c.project(&p).unwrap();
        let q = c.back_project(u, v, z);
        assert!((p - q).norm() < 1e-9);
        // Straight ahead at camera height: the principal point.
        let c = camera_at(0.0, 0.0, 0.0);
        let (u, v, z) = c.project(&Point3::new(2.0, 0.0, 1.0)).unwrap();
        assert!((u - 320.0).abs() < 1e-9 && (v - 240.0).abs() < 1e-9 && (z - 2.0).abs() < 1e-12);
        // Left of the camera is the left of the image (smaller u); up is smaller v.
        let (u, v, _) = c.project(&Point3::new(2.0, 0.5, 1.5)).unwrap();
        assert!(u < 320.0 && v < 240.0);
        assert!(c.project(&Point3::new(-1.0, 0.0, 1.0)).is_none());
    }

    #[test]
    fn estimates_position_and_facing_from_keypoints() {
        let s = ReliabilitySettings::default();
        let cam = camera_at(0.0, 0.0, 0.0);
        for yaw in [std::f64::consts::PI, 2.5, -2.6, 1.9] {
            let pose = Pose2::new(2.5, 0.3, yaw);
            let joints = render_person(&pose, &cam, 0.9);
            let e = estimate_person(&joints, &cam, &s).unwrap();
            let planar_mean = {
                let t = body_template();
                let c = t.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / 25.0;
                pose.transform_point(&Point::new(c.x, c.y))
            };
            assert!(
                (e.position.x - planar_mean.x).abs() < 1e-6 && (e.position.y - planar_mean.y).abs() < 1e-6
            );
            let f = e.facing.unwrap();
            let err = actgraph_geometry::pose::normalize_angle(f - yaw).abs();
            assert!(err < 1e-6, "yaw {yaw}: facing {f}");
        }
    }

    #[test]
    fn observation_reliability_follows_eq_4_1() {
        let s = ReliabilitySettings { depth_scale: 2.0, ..Default::default() };
        let k = Keypoint { u: 1.0, v: 1.0, confidence: 0.8, depth: 2.0 };
        let mut joints = [k; NUM_JOINTS];
        assert!((observation_reliability(&joints, &s) - 0.4).abs() < 1e-12);
        joints[0].depth = f64::NAN;
        assert!((observation_reliability(&joints, &s) - 0.4 * 24.0 / 25.0).abs() < 1e-12);
        // Farther joints count less.
        let far = [Keypoint { depth: 4.0, ..k }; NUM_JOINTS];
        assert!(observation_reliability(&far, &s) < observation_reliability(&[k; NUM_JOINTS], &s));
        // Nothing usable: no estimate.
        let none = [Keypoint { confidence: 0.0, ..k }; NUM_JOINTS];
        assert!(estimate_person(&none, &camera_at(0.0, 0.0, 0.0), &s).is_none());
    }

    #[test]
    fn held_reliability_decays_and_refreshes() {
        let mut h = HeldReliability::new(0.0, 0.0, 0.4);
        assert!(h.observe(0.0, 0.45));
        assert!((h.at(1.0) - 0.45 * (-0.4f64).exp()).abs() < 1e-12);
        // A lower observation than the decayed value does not refresh it.
        assert!(!h.observe(0.2, 0.3));
        assert!((h.at(0.2) - 0.45 * (-0.08f64).exp()).abs() < 1e-12);
        // A higher one does.
        assert!(h.observe(2.0, 0.35));
        assert_eq!(h.at(2.0), 0.35);
        assert!(h.at(10.0) < 0.02);
    }
}
