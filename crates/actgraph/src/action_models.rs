//! Resolves the registered reliability models that action records name
//! (`"action_model": {"model": "image", "params": {...}}`): the knowledge
//! crate must not know hri, so the facade makes each model from its
//! registry when a scene is loaded, and checks it over the record's valid
//! range. Errors name the knowledge file and the field (exit code 2).

use actgraph_hri::{ModelRegistry, ReliabilityModel};
use actgraph_knowledge::action_model::Reliability;
use actgraph_knowledge::{Knowledge, ModelForm};
use actgraph_scene::SceneError;
use std::sync::Arc;

/// A registered model as an action model's function: `theta` is signed,
/// the sensor models take its magnitude.
#[derive(Debug)]
struct Registered(Box<dyn ReliabilityModel>);

impl Reliability for Registered {
    fn reliability(&self, d: f64, theta: f64) -> f64 {
        self.0.evaluate(d, theta.abs())
    }
}

/// Makes every registered action model of `knowledge` from `models` and
/// checks it over its valid range.
pub(crate) fn resolve_action_models(
    knowledge: &mut Knowledge,
    models: &ModelRegistry,
) -> Result<(), SceneError> {
    let (file, prefix) = (knowledge.file.clone(), knowledge.prefix.clone());
    for a in &mut knowledge.actions {
        let Some(m) = a.action_model.as_mut() else { continue };
        let ModelForm::Registered { model, params } = &m.form else { continue };
        let field = |f: &str| format!("{prefix}{}.action_model.{f}", a.field);
        let made =
            models.create(model, params).map_err(|e| SceneError::new(&file, field(&e.field), e.message))?;
        m.resolve(Arc::new(Registered(made)));
        m.check_range().map_err(|e| SceneError::new(&file, field("model"), e))?;
    }
    Ok(())
}
