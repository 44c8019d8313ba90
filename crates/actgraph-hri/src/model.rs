//! Sensor recognition-reliability models as plugins: the
//! [`ReliabilityModel`] trait, the inventory registration record and the
//! registry built from it.
//!
//! A plugin crate registers a model with
//! ```text
//! actgraph_hri::inventory::submit! {
//!     actgraph_hri::ModelRegistration::new("image", "camera (eq. 4.3)", construct)
//! }
//! ```
//! where `construct: fn(&serde_json::Value) -> Result<Box<dyn ReliabilityModel>, ModelError>`
//! reads the model's `params` object. A binary must link the plugin crate
//! (`use actgraph_plugin_image_reliability as _;`), or the linker drops its
//! registration.

use actgraph_scene::registry::{Registration, Registry, RegistryError};
use std::fmt;
use std::ops::Deref;

/// One named constant of a model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Parameter {
    /// Its name in the `params` object.
    pub name: String,
    /// Its value.
    pub value: f64,
}

impl Parameter {
    /// A parameter.
    pub fn new(name: impl Into<String>, value: f64) -> Self {
        Self { name: name.into(), value }
    }
}

/// The expected recognition reliability of a sensor as a function of the
/// planar distance `d` (metres) from the robot to the person and the angle
/// `phi` (radians, in `[0, pi]`) between the person's facing and the
/// direction from the person to the robot.
pub trait ReliabilityModel: Send + Sync + fmt::Debug {
    /// The registered model name (`image`).
    fn name(&self) -> &str;
    /// The expected reliability in `[0, 1]`.
    fn evaluate(&self, d: f64, phi: f64) -> f64;
    /// Whether the value depends on `phi` (a voice model does not).
    fn uses_angle(&self) -> bool {
        true
    }
    /// The constants, in a fixed order (the order of [`Self::with_parameters`]).
    fn parameters(&self) -> Vec<Parameter>;
    /// The same model with other constant values (for fitting).
    fn with_parameters(&self, values: &[f64]) -> Result<Box<dyn ReliabilityModel>, ModelError>;
}

/// A bad model description: the field inside the model's `params` and what
/// is wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct ModelError {
    /// The field below `params` (`expression`), or empty.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl ModelError {
    /// An error for a field of the params object.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { field: field.into(), message: message.into() }
    }
}

/// Reads an optional finite number from a params object (helper for plugins).
pub fn param_f64(params: &serde_json::Value, name: &str, default: f64) -> Result<f64, ModelError> {
    match params.get(name) {
        None | Some(serde_json::Value::Null) => Ok(default),
        Some(v) => match v.as_f64() {
            Some(x) if x.is_finite() => Ok(x),
            _ => Err(ModelError::new(name, format!("expected a finite number, got {v}"))),
        },
    }
}

/// Rejects keys of a params object that a plugin does not know (helper for plugins).
pub fn check_known_params(params: &serde_json::Value, known: &[&str]) -> Result<(), ModelError> {
    match params {
        serde_json::Value::Null => Ok(()),
        serde_json::Value::Object(m) => {
            for k in m.keys() {
                if !known.contains(&k.as_str()) {
                    return Err(ModelError::new(
                        k.as_str(),
                        format!("unknown parameter, known: {}", known.join(", ")),
                    ));
                }
            }
            Ok(())
        }
        other => Err(ModelError::new("", format!("expected an object of parameters, got {other}"))),
    }
}

/// Makes a model from its `params` object.
pub type ModelConstructor = fn(&serde_json::Value) -> Result<Box<dyn ReliabilityModel>, ModelError>;

/// What a plugin submits to inventory: a name and a constructor.
pub struct ModelRegistration {
    /// The name knowledge files use (`models.image.model`).
    pub name: &'static str,
    /// One line about it.
    pub description: &'static str,
    /// Makes an instance from a params object.
    pub construct: ModelConstructor,
}

impl ModelRegistration {
    /// A registration record (const, for `inventory::submit!`).
    pub const fn new(name: &'static str, description: &'static str, construct: ModelConstructor) -> Self {
        Self { name, description, construct }
    }
}

impl fmt::Debug for ModelRegistration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ModelRegistration").field("name", &self.name).finish()
    }
}

inventory::collect!(ModelRegistration);

impl Registration for ModelRegistration {
    type Item = ModelConstructor;
    fn name(&self) -> &'static str {
        self.name
    }
    fn description(&self) -> &'static str {
        self.description
    }
    fn item(&self) -> ModelConstructor {
        self.construct
    }
}

/// The known reliability models by name ([`Registry`] of constructors).
#[derive(Debug, Clone)]
pub struct ModelRegistry(Registry<ModelConstructor>);

impl Deref for ModelRegistry {
    type Target = Registry<ModelConstructor>;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl ModelRegistry {
    /// An empty registry.
    pub fn empty() -> Self {
        Self(Registry::new("reliability model"))
    }

    /// Collects every linked registration; duplicate names are an error.
    pub fn from_inventory() -> Result<Self, RegistryError> {
        Self::from_registrations(inventory::iter::<ModelRegistration>)
    }

    /// Builds a registry from explicit registrations (used by tests).
    pub fn from_registrations(
        regs: impl IntoIterator<Item = &'static ModelRegistration>,
    ) -> Result<Self, RegistryError> {
        Registry::collect("reliability model", regs).map(Self)
    }

    /// Adds a model constructor under `name`; a name already registered is an error.
    pub fn with(
        mut self,
        name: &'static str,
        description: &'static str,
        construct: ModelConstructor,
    ) -> Result<Self, RegistryError> {
        self.0.insert(name, description, construct)?;
        Ok(self)
    }

    /// A model from its name and params. An unknown name is an error on
    /// field `model` listing the known names; a bad parameter names its field
    /// below `params`.
    pub fn create(
        &self,
        name: &str,
        params: &serde_json::Value,
    ) -> Result<Box<dyn ReliabilityModel>, ModelError> {
        match self.get(name) {
            Ok(construct) => construct(params).map_err(|e| ModelError {
                field: if e.field.is_empty() { "params".into() } else { format!("params.{}", e.field) },
                message: e.message,
            }),
            Err(e) => Err(ModelError::new("model", e.to_string())),
        }
    }
}

#[cfg(test)]
pub(crate) mod testing {
    //! Models for unit tests (the real ones are plugins, which unit tests of
    //! this crate cannot link).
    use super::*;

    /// The peer's image model with fixed constants.
    #[derive(Debug, Clone)]
    pub(crate) struct PeerImage;
    impl ReliabilityModel for PeerImage {
        fn name(&self) -> &str {
            "test-image"
        }
        fn evaluate(&self, d: f64, phi: f64) -> f64 {
            let u = d / 1.1;
            (0.46 * u * (1.0 - u).exp() * (1.0 - 0.0036 * phi.abs().to_degrees())).max(0.0)
        }
        fn parameters(&self) -> Vec<Parameter> {
            Vec::new()
        }
        fn with_parameters(&self, _: &[f64]) -> Result<Box<dyn ReliabilityModel>, ModelError> {
            Ok(Box::new(self.clone()))
        }
    }

    /// The peer's voice model.
    #[derive(Debug, Clone)]
    pub(crate) struct PeerVoice;
    impl ReliabilityModel for PeerVoice {
        fn name(&self) -> &str {
            "test-voice"
        }
        fn evaluate(&self, d: f64, _phi: f64) -> f64 {
            1.0 / (1.0 + (1.5 * (d - 2.0)).exp())
        }
        fn uses_angle(&self) -> bool {
            false
        }
        fn parameters(&self) -> Vec<Parameter> {
            Vec::new()
        }
        fn with_parameters(&self, _: &[f64]) -> Result<Box<dyn ReliabilityModel>, ModelError> {
            Ok(Box::new(self.clone()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::testing::PeerVoice;
    use super::*;

    fn make(_: &serde_json::Value) -> Result<Box<dyn ReliabilityModel>, ModelError> {
        Ok(Box::new(PeerVoice))
    }
    fn bad(_: &serde_json::Value) -> Result<Box<dyn ReliabilityModel>, ModelError> {
        Err(ModelError::new("slope", "must be positive"))
    }
    static A: ModelRegistration = ModelRegistration::new("voice", "a", make);
    static B: ModelRegistration = ModelRegistration::new("voice", "b", make);
    static C: ModelRegistration = ModelRegistration::new("broken", "c", bad);

    #[test]
    fn duplicates_are_rejected() {
        assert_eq!(
            ModelRegistry::from_registrations([&A, &B]).unwrap_err(),
            RegistryError::Duplicate { kind: "reliability model", name: "voice".into() }
        );
    }

    #[test]
    fn unknown_names_list_the_known_ones_and_params_errors_are_nested() {
        let r = ModelRegistry::from_registrations([&A, &C]).unwrap();
        let e = r.create("sonar", &serde_json::Value::Null).unwrap_err();
        assert_eq!(e.field, "model");
        assert!(
            e.message.contains("unknown reliability model 'sonar'") && e.message.contains("broken, voice")
        );
        let e = r.create("broken", &serde_json::Value::Null).unwrap_err();
        assert_eq!(e.field, "params.slope");
        assert!(r.create("voice", &serde_json::json!({})).is_ok());
    }

    #[test]
    fn param_helpers_reject_bad_values() {
        let p = serde_json::json!({"a": 1.5, "b": "x"});
        assert_eq!(param_f64(&p, "a", 0.0).unwrap(), 1.5);
        assert_eq!(param_f64(&p, "c", 2.0).unwrap(), 2.0);
        assert_eq!(param_f64(&p, "b", 0.0).unwrap_err().field, "b");
        assert_eq!(check_known_params(&p, &["a"]).unwrap_err().field, "b");
        assert!(check_known_params(&serde_json::json!(3), &["a"]).is_err());
    }
}
