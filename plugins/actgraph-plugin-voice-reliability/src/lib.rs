//! The `voice` reliability model: expected voice recognition reliability
//! `r^v(d) = 1 / (1 + exp(slope * (d - d_half)))` (eq. 4.4, Fig. 4.4), a
//! decreasing logistic: 0.5 at `d_half`. Defaults `d_half = 2.0 m`,
//! `slope = 1.5 /m` (the Python peer's choice; the dissertation's OCR gives
//! `C^v = 5.80`, see `docs/hri.md`).
//!
//! Registered with inventory under the name `voice`; a binary that wants it
//! must link this crate (`use actgraph_plugin_voice_reliability as _;`).

use actgraph_hri::model::{check_known_params, param_f64};
use actgraph_hri::{ModelError, ModelRegistration, Parameter, ReliabilityModel};

/// The registered name.
pub const NAME: &str = "voice";

/// The voice model's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoiceReliability {
    /// Distance where the reliability is 0.5 (m).
    pub d_half: f64,
    /// Steepness (1/m), positive: falling with distance.
    pub slope: f64,
}

impl Default for VoiceReliability {
    fn default() -> Self {
        Self { d_half: 2.0, slope: 1.5 }
    }
}

impl VoiceReliability {
    fn checked(self) -> Result<Self, ModelError> {
        if self.slope <= 0.0 {
            return Err(ModelError::new("slope", "must be positive (reliability falls with distance)"));
        }
        Ok(self)
    }

    /// From a params object (missing keys: defaults).
    pub fn from_params(p: &serde_json::Value) -> Result<Self, ModelError> {
        check_known_params(p, &["d_half", "slope"])?;
        let d = Self::default();
        Self { d_half: param_f64(p, "d_half", d.d_half)?, slope: param_f64(p, "slope", d.slope)? }.checked()
    }
}

impl ReliabilityModel for VoiceReliability {
    fn name(&self) -> &str {
        NAME
    }
    fn evaluate(&self, d: f64, _phi: f64) -> f64 {
        1.0 / (1.0 + (self.slope * (d - self.d_half)).exp())
    }
    fn uses_angle(&self) -> bool {
        false
    }
    fn parameters(&self) -> Vec<Parameter> {
        vec![Parameter::new("d_half", self.d_half), Parameter::new("slope", self.slope)]
    }
    fn with_parameters(&self, v: &[f64]) -> Result<Box<dyn ReliabilityModel>, ModelError> {
        match v {
            [a, b] => Ok(Box::new(Self { d_half: *a, slope: *b }.checked()?)),
            _ => Err(ModelError::new("", format!("expected 2 parameters, got {}", v.len()))),
        }
    }
}

fn construct(p: &serde_json::Value) -> Result<Box<dyn ReliabilityModel>, ModelError> {
    Ok(Box::new(VoiceReliability::from_params(p)?))
}

actgraph_hri::inventory::submit! {
    ModelRegistration::new(NAME, "microphone: 1 / (1 + exp(slope (d - d_half))) (eq. 4.4)", construct)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falls_with_distance_and_is_half_at_d_half() {
        let m = VoiceReliability::default();
        assert!((m.evaluate(2.0, 0.0) - 0.5).abs() < 1e-12);
        assert!(m.evaluate(0.5, 0.0) > 0.9 && m.evaluate(5.0, 1.0) < 0.02);
        assert!(!m.uses_angle());
        assert_eq!(
            VoiceReliability::from_params(&serde_json::json!({"slope": -1})).unwrap_err().field,
            "slope"
        );
    }
}
