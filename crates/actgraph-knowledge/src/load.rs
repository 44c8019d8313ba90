//! The knowledge file: the affordance table and the action records, loaded
//! from a file or an inline object and validated; errors name the file and
//! the field.

use crate::affordance::{Affordance, ObjectSet};
use crate::record::{ActionKnowledge, TARGET};
use actgraph_scene::{KnowledgeSource, SceneError};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A Chapter 2 knowledge file (the affordance table and action records),
/// as written; [`AffordanceKnowledge::lower`] turns it into the one action
/// model ([`crate::Knowledge`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AffordanceKnowledge {
    /// Free text naming the source (dissertation chapter, lab ...).
    #[serde(default)]
    pub description: String,
    /// The subsystem-level affordance table (Table 2.1). Without it every
    /// record is afforded by its own `requires` on objects of its `target` label.
    #[serde(default)]
    pub affordances: Option<Vec<Affordance>>,
    /// Action records (Table 2.2).
    #[serde(default)]
    pub actions: Vec<ActionKnowledge>,
    /// Where it was read from, for messages.
    #[serde(skip)]
    pub origin: Origin,
}

/// The file (and field prefix, for inline knowledge) messages name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Origin {
    /// The knowledge file, or the scene file for inline knowledge.
    pub file: PathBuf,
    /// `knowledge.` for inline knowledge, empty for a file.
    pub prefix: String,
}

impl Origin {
    fn error(&self, field: impl AsRef<str>, message: impl Into<String>) -> SceneError {
        SceneError::new(&self.file, format!("{}{}", self.prefix, field.as_ref()), message)
    }
}

impl AffordanceKnowledge {
    /// The action record with this label.
    pub fn action(&self, label: &str) -> Option<&ActionKnowledge> {
        self.actions.iter().find(|a| a.label == label)
    }

    /// The affordance table, or (without one) one row per record: its
    /// `requires` on objects labelled like its target.
    pub fn effective_affordances(&self) -> std::borrow::Cow<'_, [Affordance]> {
        match &self.affordances {
            Some(a) => std::borrow::Cow::Borrowed(a.as_slice()),
            None => std::borrow::Cow::Owned(
                self.actions
                    .iter()
                    .map(|a| Affordance {
                        action: a.label.clone(),
                        requires: a.requires.clone(),
                        unless: Vec::new(),
                        object_set: ObjectSet { label: a.target.clone(), near: None },
                    })
                    .collect(),
            ),
        }
    }

    fn validate(&self) -> Result<(), SceneError> {
        let o = &self.origin;
        for (i, a) in self.actions.iter().enumerate() {
            let f = |name: &str| format!("actions[{i}].{name}");
            if a.label.trim().is_empty() {
                return Err(o.error(f("label"), "must not be empty"));
            }
            if self.actions[..i].iter().any(|b| b.label == a.label) {
                return Err(o.error(f("label"), format!("duplicate action label '{}'", a.label)));
            }
            if a.label == "movement" {
                return Err(o.error(f("label"), "'movement' is built in (edge length in metres)"));
            }
            if a.target.trim().is_empty() {
                return Err(o.error(f("target"), "must not be empty"));
            }
            crate::ranges::distance(a.appropriate_distance)
                .map_err(|m| o.error(f("appropriate_distance"), m))?;
            crate::ranges::cost(a.cost).map_err(|m| o.error(f("cost"), m))?;
            if a.influenced.trim().is_empty() {
                return Err(o.error(f("influenced"), "must be 'target' or an object label"));
            }
            if let Some(v) = &a.action_model {
                crate::ActionModel::from_value(v)
                    .map_err(|(sub, m)| o.error(f(&format!("action_model{sub}")), m))?;
            }
        }
        for (i, aff) in self.affordances.iter().flatten().enumerate() {
            let f = |name: &str| format!("affordances[{i}].{name}");
            let Some(record) = self.action(&aff.action) else {
                let known: Vec<&str> = self.actions.iter().map(|a| a.label.as_str()).collect();
                return Err(o.error(
                    f("action"),
                    format!("unknown action label '{}', known: {}", aff.action, known.join(", ")),
                ));
            };
            if !crate::affordance::label_matches(&aff.object_set.label, &record.target) {
                return Err(o.error(
                    f("object_set.label"),
                    format!(
                        "'{}' is not the target label '{}' of action '{}'",
                        aff.object_set.label, record.target, record.label
                    ),
                ));
            }
            if let Some(near) = &aff.object_set.near {
                let [lo, hi] = near.range;
                let max = crate::ranges::MAX_ACTION_DISTANCE;
                if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo <= hi && hi <= max) {
                    return Err(o.error(
                        f("object_set.near.range"),
                        format!("must be [min, max] with 0 <= min <= max <= {max} m, finite"),
                    ));
                }
            }
            if record.changes_state() && record.influenced != TARGET {
                let names_it = aff
                    .object_set
                    .near
                    .as_ref()
                    .is_some_and(|n| crate::affordance::label_matches(&n.label, &record.influenced));
                if !names_it {
                    return Err(o.error(
                        f("object_set.near"),
                        format!(
                            "action '{}' influences a '{}', so its object set needs a near condition on '{}'",
                            record.label, record.influenced, record.influenced
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Where the knowledge came from, for messages.
fn origin(source: &KnowledgeSource, scene: &Path) -> Origin {
    match source {
        KnowledgeSource::File(p) => Origin { file: p.clone(), prefix: String::new() },
        KnowledgeSource::Inline(_) => Origin { file: scene.to_path_buf(), prefix: "knowledge.".into() },
    }
}

impl AffordanceKnowledge {
    /// Chapter 2 knowledge from a parsed value; `file` and `prefix`
    /// (`knowledge.` for inline knowledge) name the place in errors.
    pub fn from_value(value: &serde_json::Value, file: &Path, prefix: &str) -> Result<Self, SceneError> {
        let origin = Origin { file: file.to_path_buf(), prefix: prefix.to_string() };
        let mut k: AffordanceKnowledge = serde_path_to_error::deserialize(value.clone())
            .map_err(|e| origin.error(e.path().to_string(), e.into_inner().to_string()))?;
        k.origin = origin;
        k.validate()?;
        Ok(k)
    }
}

/// Loads and validates Chapter 2 knowledge. Errors name the knowledge file
/// (or the scene file with field `knowledge.*` for inline knowledge).
pub fn load_affordance_knowledge(
    source: &KnowledgeSource,
    scene: &Path,
) -> Result<AffordanceKnowledge, SceneError> {
    let org = origin(source, scene);
    let mut k: AffordanceKnowledge = match source {
        KnowledgeSource::Inline(v) => serde_path_to_error::deserialize(v.clone())
            .map_err(|e| org.error(e.path().to_string(), e.into_inner().to_string()))?,
        KnowledgeSource::File(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| SceneError::new(p, "", format!("cannot read the knowledge file: {e}")))?;
            if text.trim().is_empty() {
                return Err(SceneError::new(p, "", "the file is empty"));
            }
            if matches!(p.extension().and_then(|e| e.to_str()), Some("yaml" | "yml")) {
                serde_path_to_error::deserialize(serde_yaml_ng::Deserializer::from_str(&text))
                    .map_err(|e| SceneError::new(p, e.path().to_string(), e.into_inner().to_string()))?
            } else {
                let de = &mut serde_json::Deserializer::from_str(&text);
                serde_path_to_error::deserialize(de)
                    .map_err(|e| SceneError::new(p, e.path().to_string(), e.into_inner().to_string()))?
            }
        }
    };
    k.origin = org;
    k.validate()?;
    Ok(k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inline(v: serde_json::Value) -> Result<AffordanceKnowledge, SceneError> {
        load_affordance_knowledge(&KnowledgeSource::Inline(v), Path::new("s.json"))
    }

    #[test]
    fn inline_knowledge_errors_name_the_field() {
        let e = inline(serde_json::json!({"actions": [{"label": "speech1", "target": "person", "appropriate_distance": 0.5, "cost": -1.0}]})).unwrap_err();
        assert_eq!(e.field, "knowledge.actions[0].cost");
        let e = inline(serde_json::json!({"actions": [{"label": "x", "target": "person", "appropriate_distance": 0.5, "cost": 1.0, "effect": "exploded"}]})).unwrap_err();
        assert_eq!(e.field, "knowledge.actions[0].effect");
    }

    #[test]
    fn affordances_must_name_known_actions_and_a_near_condition_for_other_objects() {
        let actions = serde_json::json!([{"label": "speech2", "target": "person", "appropriate_distance": 0.5,
            "influenced": "chair", "effect": "removed", "cost": 0.3}]);
        let e = inline(serde_json::json!({"actions": actions, "affordances": [
            {"action": "speech3", "requires": ["speech"], "object_set": {"label": "person"}}]}))
        .unwrap_err();
        assert_eq!(e.field, "knowledge.affordances[0].action");
        assert!(e.message.contains("speech2"), "{}", e.message);
        let e = inline(serde_json::json!({"actions": actions, "affordances": [
            {"action": "speech2", "requires": ["speech"], "object_set": {"label": "person"}}]}))
        .unwrap_err();
        assert_eq!(e.field, "knowledge.affordances[0].object_set.near");
        let e = inline(serde_json::json!({"actions": actions, "affordances": [
            {"action": "speech2", "object_set": {"label": "person", "near": {"label": "chair", "range": [2.0, 0.5]}}}]}))
        .unwrap_err();
        assert_eq!(e.field, "knowledge.affordances[0].object_set.near.range");
        let k = inline(serde_json::json!({"actions": actions, "affordances": [
            {"action": "speech2", "object_set": {"label": "person", "near": {"label": "chair", "range": [0.5, 2.0]}}}]}))
        .unwrap();
        assert_eq!(k.effective_affordances().len(), 1);
    }

    #[test]
    fn records_without_a_table_afford_themselves() {
        let k = inline(
            serde_json::json!({"actions": [{"label": "manipulation", "requires": ["grasp"], "target": "chair",
            "appropriate_distance": 0.6, "effect": "removed", "cost": 0.3}]}),
        )
        .unwrap();
        let a = k.effective_affordances();
        assert_eq!(a[0].requires, ["grasp"]);
        assert_eq!(a[0].object_set.label, "chair");
    }

    #[test]
    fn chapter_2_records_carry_a_checked_action_model() {
        let record = |model: serde_json::Value| {
            serde_json::json!({"actions": [{"label": "speech1", "target": "person", "appropriate_distance": 0.3,
                "effect": "removed", "cost": 0.3, "action_model": model}]})
        };
        let good = serde_json::json!({"expression": "0.5*exp(0-(d-1)^2)", "range": {"d": [0.3, 3.0], "theta": [-3.0, 3.0]}});
        let k = inline(record(good)).unwrap();
        let lowered = k.lower();
        let m = lowered.actions[0].action_model.as_ref().expect("the model is kept");
        assert!((m.reliability(1.0, 0.0).unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(m.reliability(5.0, 0.0), Some(0.0), "0 outside its range");
        for (model, field) in [
            (
                serde_json::json!({"expression": "1/(d-1)", "range": {"d": [0.3, 3.0], "theta": [-1.0, 1.0]}}),
                "knowledge.actions[0].action_model",
            ),
            (
                serde_json::json!({"expression": "q*d", "range": {"d": [0.3, 3.0], "theta": [-1.0, 1.0]}}),
                "knowledge.actions[0].action_model",
            ),
            (
                serde_json::json!({"expression": "2*d", "range": {"d": [0.3, 3.0], "theta": [-1.0, 1.0]}}),
                "knowledge.actions[0].action_model",
            ),
        ] {
            let e = inline(record(model.clone())).unwrap_err();
            assert!(e.field.starts_with(field), "{model}: {} {}", e.field, e.message);
        }
        let without = inline(serde_json::json!({"actions": [{"label": "speech1", "target": "person",
            "appropriate_distance": 0.3, "cost": 0.3}]}))
        .unwrap();
        assert!(without.lower().actions[0].action_model.is_none());
    }
}
