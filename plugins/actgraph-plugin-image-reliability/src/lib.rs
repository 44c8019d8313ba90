//! The `image` reliability model: expected image recognition reliability
//! `r^I(d, phi)` (eq. 4.3, Fig. 4.3)
//! `= peak * (d / d_peak) * exp(1 - d / d_peak) * max(0, 1 - angle_coefficient * |phi in degrees|)`:
//! 0 at `d = 0`, the maximum `peak` at `d_peak`, falling with distance.
//! Defaults `peak = 0.46`, `d_peak = 1.1 m`, `angle_coefficient = 0.0036 /deg`
//! (the dissertation's measured facts; the Python peer's model).
//!
//! Registered with inventory under the name `image`; a binary that wants it
//! must link this crate (`use actgraph_plugin_image_reliability as _;`).

use actgraph_hri::model::{check_known_params, param_f64};
use actgraph_hri::{ModelError, ModelRegistration, Parameter, ReliabilityModel};

/// The registered name.
pub const NAME: &str = "image";

/// The image model's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageReliability {
    /// Maximum reliability.
    pub peak: f64,
    /// Distance of the maximum (m).
    pub peak_distance: f64,
    /// Loss per degree of angle between facing and camera.
    pub angle_coefficient: f64,
}

impl Default for ImageReliability {
    fn default() -> Self {
        Self { peak: 0.46, peak_distance: 1.1, angle_coefficient: 0.0036 }
    }
}

impl ImageReliability {
    fn checked(self) -> Result<Self, ModelError> {
        if self.peak_distance <= 0.0 {
            return Err(ModelError::new("peak_distance", "must be positive"));
        }
        if !(0.0..=1.0).contains(&self.peak) {
            return Err(ModelError::new("peak", "must be in [0, 1]"));
        }
        if self.angle_coefficient < 0.0 {
            return Err(ModelError::new("angle_coefficient", "must be >= 0"));
        }
        Ok(self)
    }

    /// From a params object (missing keys: defaults).
    pub fn from_params(p: &serde_json::Value) -> Result<Self, ModelError> {
        check_known_params(p, &["peak", "peak_distance", "angle_coefficient"])?;
        let d = Self::default();
        Self {
            peak: param_f64(p, "peak", d.peak)?,
            peak_distance: param_f64(p, "peak_distance", d.peak_distance)?,
            angle_coefficient: param_f64(p, "angle_coefficient", d.angle_coefficient)?,
        }
        .checked()
    }
}

impl ReliabilityModel for ImageReliability {
    fn name(&self) -> &str {
        NAME
    }
    fn evaluate(&self, d: f64, phi: f64) -> f64 {
        let u = d.max(0.0) / self.peak_distance;
        let angle = (1.0 - self.angle_coefficient * phi.abs().to_degrees()).max(0.0);
        (self.peak * u * (1.0 - u).exp() * angle).clamp(0.0, 1.0)
    }
    fn parameters(&self) -> Vec<Parameter> {
        vec![
            Parameter::new("peak", self.peak),
            Parameter::new("peak_distance", self.peak_distance),
            Parameter::new("angle_coefficient", self.angle_coefficient),
        ]
    }
    fn with_parameters(&self, v: &[f64]) -> Result<Box<dyn ReliabilityModel>, ModelError> {
        match v {
            [a, b, c] => Ok(Box::new(Self { peak: *a, peak_distance: *b, angle_coefficient: *c }.checked()?)),
            _ => Err(ModelError::new("", format!("expected 3 parameters, got {}", v.len()))),
        }
    }
}

fn construct(p: &serde_json::Value) -> Result<Box<dyn ReliabilityModel>, ModelError> {
    Ok(Box::new(ImageReliability::from_params(p)?))
}

actgraph_hri::inventory::submit! {
    ModelRegistration::new(NAME, "camera: peak * u * exp(1 - u) * (1 - c |phi deg|), u = d / d_peak (eq. 4.3)", construct)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_the_measured_facts() {
        let m = ImageReliability::default();
        assert_eq!(m.evaluate(0.0, 0.0), 0.0);
        assert!((m.evaluate(1.1, 0.0) - 0.46).abs() < 1e-12);
        let best = (1..400)
            .map(|i| i as f64 * 0.01)
            .max_by(|a, b| m.evaluate(*a, 0.0).total_cmp(&m.evaluate(*b, 0.0)));
        assert!((best.unwrap() - 1.1).abs() < 0.011);
        assert!(m.evaluate(3.0, 0.0) < m.evaluate(2.0, 0.0));
        let f = m.evaluate(1.1, 90f64.to_radians()) / 0.46;
        assert!((f - (1.0 - 0.0036 * 90.0)).abs() < 1e-12);
    }

    #[test]
    fn params_are_checked() {
        assert_eq!(
            ImageReliability::from_params(&serde_json::json!({"peak_distance": 0})).unwrap_err().field,
            "peak_distance"
        );
        assert_eq!(
            ImageReliability::from_params(&serde_json::json!({"peek": 0.4})).unwrap_err().field,
            "peek"
        );
        let m = ImageReliability::from_params(&serde_json::json!({"peak": 0.5})).unwrap();
        assert_eq!(m.peak, 0.5);
        assert!(m.with_parameters(&[0.4, 1.0]).is_err());
    }
}
