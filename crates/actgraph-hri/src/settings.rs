//! The HRI knowledge: every constant of Chapter 4 in one settings tree with
//! defaults (`fixtures/knowledge/hri.json` writes the same values out).
//! Loaded from the file named by a scene's `hri.knowledge`, or the defaults.

use crate::HriError;
use actgraph_scene::load::show_number;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Which registered model to use and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// The registered model name (`image`, `voice`, `expression`).
    pub model: String,
    /// The model's parameters (plugin-specific object).
    #[serde(default)]
    pub params: serde_json::Value,
}

impl ModelSpec {
    fn named(name: &str) -> Self {
        Self { model: name.into(), params: serde_json::Value::Object(Default::default()) }
    }
}

/// The sensor models of the field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Models {
    /// Expected image recognition reliability `r^I(d, phi)` (eq. 4.3).
    pub image: ModelSpec,
    /// Expected voice recognition reliability `r^v(d)` (eq. 4.4).
    pub voice: ModelSpec,
}

impl Default for Models {
    fn default() -> Self {
        Self { image: ModelSpec::named("image"), voice: ModelSpec::named("voice") }
    }
}

/// The obstacle shape potential `P^O`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObstacleSettings {
    /// Decay length (m): `P^O = exp(-dist / decay)` outside, 1 inside.
    pub decay: f64,
    /// Distance (m) beyond which `P^O` is taken as 0 (`exp(-cutoff/decay)`).
    pub cutoff: f64,
}

impl Default for ObstacleSettings {
    fn default() -> Self {
        // exp(-1.5 / 0.1) = 3e-7: below anything that moves the minimum.
        Self { decay: 0.1, cutoff: 1.5 }
    }
}

/// Task weights `w^s` (Table 4.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskWeights {
    /// `w^s` per task name.
    pub tasks: BTreeMap<String, f64>,
    /// `w^s` when the scene gives neither `w_s` nor a task.
    pub default: f64,
}

impl Default for TaskWeights {
    fn default() -> Self {
        Self {
            tasks: [("taking_orders".to_string(), 0.9), ("serving_drinks".to_string(), 0.1)].into(),
            default: 0.5,
        }
    }
}

/// Observation and held reliability (eqs. 4.1, 4.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReliabilitySettings {
    /// `C^ph` (m): joint confidence attenuated by `1 / (1 + (depth / C^ph)^2)`.
    pub depth_scale: f64,
    /// Joints below this confidence are not used for the position / facing.
    pub min_joint_confidence: f64,
    /// `C^r` (1/s): held reliability decays as `exp(-C^r (t - t_obs))`.
    pub decay_rate: f64,
    /// Held reliability of a person not yet observed.
    pub initial_held: f64,
}

impl Default for ReliabilitySettings {
    fn default() -> Self {
        Self { depth_scale: 2.85, min_joint_confidence: 0.05, decay_rate: 0.4, initial_held: 0.0 }
    }
}

/// The robot's head camera (pinhole) in the robot frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraSettings {
    /// Focal length x (pixels).
    pub fx: f64,
    /// Focal length y (pixels).
    pub fy: f64,
    /// Principal point x (pixels).
    pub cx: f64,
    /// Principal point y (pixels).
    pub cy: f64,
    /// Image width (pixels).
    pub width: f64,
    /// Image height (pixels).
    pub height: f64,
    /// Camera position in the robot frame `[x, y, z]` (m).
    pub position: [f64; 3],
    /// Downward tilt (rad).
    pub pitch: f64,
    /// Largest depth the sensor measures (m).
    pub max_range: f64,
}

impl Default for CameraSettings {
    fn default() -> Self {
        // An Xtion-like RGB-D head camera: 640x480, 58 deg horizontal field of view.
        Self {
            fx: 554.0,
            fy: 554.0,
            cx: 320.0,
            cy: 240.0,
            width: 640.0,
            height: 480.0,
            position: [0.0, 0.0, 1.0],
            pitch: 0.0,
            max_range: 6.0,
        }
    }
}

impl CameraSettings {
    /// The horizontal half field of view (rad).
    pub fn half_fov(&self) -> f64 {
        (0.5 * self.width / self.fx).atan()
    }

    /// The horizontal field of view (rad).
    pub fn fov(&self) -> f64 {
        2.0 * self.half_fov()
    }
}

/// The simulated approaching-people loop (Figs. 4.9-4.11).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ApproachSettings {
    /// Perception rate (Hz).
    pub perception_hz: f64,
    /// Field and path replanning rate (Hz).
    pub planning_hz: f64,
    /// Simulation (control) step (s).
    pub dt: f64,
    /// Translational speed limit (m/s).
    pub max_speed: f64,
    /// Turn-rate limit (rad/s).
    pub max_turn_rate: f64,
    /// Sub-goal distance ahead on the path (m).
    pub lookahead: f64,
    /// Clearance kept beyond the footprint radius by paths and destinations (m).
    pub clearance_margin: f64,
    /// The destination is reached within this distance (m).
    pub goal_tolerance: f64,
    /// Stop when every person's held reliability is at least this fraction
    /// of the expected image reliability at the robot's position.
    pub stop_fraction: f64,
    /// Give up after this long (s).
    pub max_duration: f64,
    /// Standard deviation of the simulated observation noise.
    pub noise_std: f64,
    /// Observations below this reliability are missed detections.
    pub detection_threshold: f64,
    /// Default noise seed.
    pub seed: u64,
    /// The destination is a cell from which the people's bearings span at
    /// most the camera's horizontal field of view less this margin (rad),
    /// so that everyone fits into the view together (`docs/hri.md`,
    /// "Seeing everyone at once"; not in the dissertation).
    pub view_margin: f64,
    /// The destination stays where it is unless the field's minimum is
    /// lower than the field there by more than this per metre between the
    /// two (potential units per m), so that two almost equal minima far
    /// apart do not take turns, and a far move, which costs time in which
    /// the held values decay, needs a larger gain (not in the dissertation).
    pub destination_move_cost: f64,
}

impl Default for ApproachSettings {
    fn default() -> Self {
        Self {
            perception_hz: 5.0,
            planning_hz: 10.0,
            dt: 0.1,
            max_speed: 0.3,
            max_turn_rate: 1.0,
            lookahead: 0.4,
            clearance_margin: 0.05,
            goal_tolerance: 0.08,
            stop_fraction: 0.9,
            max_duration: 60.0,
            noise_std: 0.015,
            detection_threshold: 0.05,
            seed: 1,
            // 5.7 deg: the goal tolerance and the turn still to make at the stop
            view_margin: 0.1,
            // 1.7 m across a table: 0.034, several times what the noise of
            // the held values moves (0.015 x r^I <= 0.007)
            destination_move_cost: 0.02,
        }
    }
}

/// Every constant of Chapter 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct HriKnowledge {
    /// Where the numbers come from.
    pub description: String,
    /// The field's sensor models.
    pub models: Models,
    /// Task weights.
    pub task_weights: TaskWeights,
    /// The obstacle potential.
    pub obstacle: ObstacleSettings,
    /// Observation and held reliability.
    pub reliability: ReliabilitySettings,
    /// The head camera.
    pub camera: CameraSettings,
    /// The approach loop.
    pub approach: ApproachSettings,
    /// Action models (Fig. 4.12): expected reliability of an action as a
    /// model (typically `expression`) by action label.
    pub action_models: BTreeMap<String, ModelSpec>,
}

impl HriKnowledge {
    /// Reads and validates a knowledge file; errors name the file and field.
    pub fn load(path: &Path) -> Result<Self, HriError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| HriError::new(path, "", format!("cannot read the HRI knowledge file: {e}")))?;
        Self::parse(&text, path)
    }

    /// Parses JSON text (errors name `path`).
    pub fn parse(text: &str, path: &Path) -> Result<Self, HriError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let k: Self = serde_path_to_error::deserialize(de).map_err(|e| {
            let field = e.path().to_string();
            HriError::new(path, if field == "." { String::new() } else { field }, e.into_inner().to_string())
        })?;
        k.validate(path)?;
        Ok(k)
    }

    /// Checks every number against its range (`docs/hri.md` lists them).
    fn validate(&self, path: &Path) -> Result<(), HriError> {
        // (0, max]: a positive quantity with a physical ceiling far above
        // any real robot's, so a typo (`1e9`) or a unit slip is caught.
        let pos = |v: f64, f: &str, max: f64| {
            if v.is_finite() && v > 0.0 && v <= max {
                Ok(())
            } else {
                Err(HriError::new(path, f, format!("must be in (0, {max}], got {}", show_number(v))))
            }
        };
        // [0, max].
        let non_neg = |v: f64, f: &str, max: f64| {
            if v.is_finite() && (0.0..=max).contains(&v) {
                Ok(())
            } else {
                Err(HriError::new(path, f, format!("must be in [0, {max}], got {}", show_number(v))))
            }
        };
        let unit = |v: f64, f: &str| non_neg(v, f, 1.0);
        for (t, w) in &self.task_weights.tasks {
            unit(*w, &format!("task_weights.tasks.{t}"))?;
        }
        unit(self.task_weights.default, "task_weights.default")?;
        pos(self.obstacle.decay, "obstacle.decay", MAX_LENGTH)?;
        pos(self.obstacle.cutoff, "obstacle.cutoff", MAX_LENGTH)?;
        pos(self.reliability.depth_scale, "reliability.depth_scale", MAX_LENGTH)?;
        unit(self.reliability.min_joint_confidence, "reliability.min_joint_confidence")?;
        non_neg(self.reliability.decay_rate, "reliability.decay_rate", MAX_RATE)?;
        unit(self.reliability.initial_held, "reliability.initial_held")?;
        let c = &self.camera;
        for (v, f) in
            [(c.fx, "camera.fx"), (c.fy, "camera.fy"), (c.width, "camera.width"), (c.height, "camera.height")]
        {
            pos(v, f, MAX_PIXELS)?;
        }
        for (v, f) in [(c.cx, "camera.cx"), (c.cy, "camera.cy")] {
            non_neg(v, f, MAX_PIXELS)?;
        }
        for (k, v) in c.position.iter().enumerate() {
            let f = format!("camera.position[{k}]");
            if !(v.is_finite() && v.abs() <= MAX_LENGTH) {
                return Err(HriError::new(
                    path,
                    f,
                    format!("must be in [-{MAX_LENGTH}, {MAX_LENGTH}], got {}", show_number(*v)),
                ));
            }
        }
        if !(c.pitch.is_finite() && c.pitch.abs() <= std::f64::consts::FRAC_PI_2) {
            return Err(HriError::new(
                path,
                "camera.pitch",
                format!("must be in [-pi/2, pi/2], got {}", show_number(c.pitch)),
            ));
        }
        pos(c.max_range, "camera.max_range", MAX_LENGTH)?;
        let a = &self.approach;
        pos(a.perception_hz, "approach.perception_hz", MAX_RATE)?;
        pos(a.planning_hz, "approach.planning_hz", MAX_RATE)?;
        pos(a.dt, "approach.dt", 1.0)?;
        pos(a.max_speed, "approach.max_speed", MAX_SPEED)?;
        pos(a.max_turn_rate, "approach.max_turn_rate", MAX_TURN_RATE)?;
        pos(a.lookahead, "approach.lookahead", MAX_LENGTH)?;
        pos(a.goal_tolerance, "approach.goal_tolerance", MAX_LENGTH)?;
        pos(a.max_duration, "approach.max_duration", MAX_DURATION)?;
        if a.max_duration / a.dt > MAX_APPROACH_STEPS {
            return Err(HriError::new(
                path,
                "approach.dt",
                format!(
                    "max_duration / dt = {} steps is more than {MAX_APPROACH_STEPS}: make dt larger or \
                     max_duration shorter",
                    show_number((a.max_duration / a.dt).ceil())
                ),
            ));
        }
        unit(a.stop_fraction, "approach.stop_fraction")?;
        unit(a.detection_threshold, "approach.detection_threshold")?;
        unit(a.noise_std, "approach.noise_std")?;
        non_neg(a.clearance_margin, "approach.clearance_margin", MAX_LENGTH)?;
        non_neg(a.destination_move_cost, "approach.destination_move_cost", 10.0)?;
        let fov = c.fov();
        if !(a.view_margin.is_finite() && a.view_margin >= 0.0 && a.view_margin < fov) {
            return Err(HriError::new(
                path,
                "approach.view_margin",
                format!(
                    "must be in [0, {}) rad, below the camera's field of view, got {}",
                    show_number((fov * 1e4).floor() / 1e4),
                    show_number(a.view_margin)
                ),
            ));
        }
        Ok(())
    }
}

/// The largest length (m) of an HRI setting (decay lengths, ranges,
/// distances, camera position).
pub const MAX_LENGTH: f64 = 100.0;
/// The largest rate (Hz, 1/s) of an HRI setting.
pub const MAX_RATE: f64 = 1000.0;
/// The largest camera size or focal length, pixels.
pub const MAX_PIXELS: f64 = 100_000.0;
/// The largest translational speed limit, m/s.
pub const MAX_SPEED: f64 = 10.0;
/// The largest turn-rate limit, rad/s.
pub const MAX_TURN_RATE: f64 = 100.0;
/// The longest simulated approach, seconds (one hour).
pub const MAX_DURATION: f64 = 3600.0;
/// The most simulation steps of one approach (`max_duration / dt`).
pub const MAX_APPROACH_STEPS: f64 = 1_000_000.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_object_gives_the_defaults() {
        let k = HriKnowledge::parse("{}", Path::new("k.json")).unwrap();
        assert_eq!(k, HriKnowledge::default());
        assert_eq!(k.task_weights.tasks["taking_orders"], 0.9);
        assert_eq!(k.models.image.model, "image");
    }

    #[test]
    fn errors_name_the_field() {
        let e = HriKnowledge::parse(r#"{"obstacle": {"decay": -1}}"#, Path::new("k.json")).unwrap_err();
        assert_eq!(e.field, "obstacle.decay");
        let e = HriKnowledge::parse(r#"{"approach": {"speed": 1}}"#, Path::new("k.json")).unwrap_err();
        assert_eq!(e.field, "approach.speed");
        assert!(e.to_string().starts_with("k.json: approach.speed: unknown field"), "{e}");
        let e =
            HriKnowledge::parse(r#"{"task_weights": {"tasks": {"x": 2}}}"#, Path::new("k.json")).unwrap_err();
        assert_eq!(e.field, "task_weights.tasks.x");
    }

    #[test]
    fn camera_field_of_view_is_about_58_degrees() {
        let h = CameraSettings::default().half_fov().to_degrees();
        assert!((h - 30.0).abs() < 1.0, "{h}");
        assert!((CameraSettings::default().fov() - 2.0 * h.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn view_margin_must_leave_part_of_the_view() {
        for text in [
            r#"{"approach": {"view_margin": -0.1}}"#,
            r#"{"approach": {"view_margin": 1.1}}"#,
            r#"{"camera": {"fx": 5000}, "approach": {"view_margin": 0.2}}"#,
        ] {
            let e = HriKnowledge::parse(text, Path::new("k.json")).unwrap_err();
            assert_eq!(e.field, "approach.view_margin", "{text}: {e}");
            assert!(e.message.contains("below the camera's field of view"), "{e}");
        }
        let k = HriKnowledge::parse(r#"{"approach": {"view_margin": 0}}"#, Path::new("k.json")).unwrap();
        assert_eq!(k.approach.view_margin, 0.0);
    }
}
