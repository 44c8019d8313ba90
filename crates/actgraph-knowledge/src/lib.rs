//! Prior knowledge of actions (Table 2.2 / 3.1): for each action its label,
//! the capabilities it needs from the robot's subsystems, its target
//! object label, appropriate distance, influenced object, effect and cost.
//! Loaded from a file or inline object named by the scene's `knowledge`
//! field; the format is described in `docs/formats.md`.
//!
//! Depends on geometry and scene only; knows nothing of graphs or planners.

use actgraph_scene::{KnowledgeSource, SceneError};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// What an action does to its influenced object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    /// Nothing changes in the world.
    None,
    /// The influenced object leaves the place where it was.
    Removed,
}

/// One action record.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActionKnowledge {
    /// The label used in plans (`speech1`).
    pub label: String,
    /// What the action is, for people.
    #[serde(default)]
    pub description: String,
    /// Subsystem capabilities the robot must have (all of them).
    #[serde(default)]
    pub requires: Vec<String>,
    /// Label of the target object.
    pub target: String,
    /// Appropriate distance from the target, metres.
    pub appropriate_distance: f64,
    /// `"target"` (the target itself) or the label of another object.
    #[serde(default = "default_influenced")]
    pub influenced: String,
    /// The effect on the influenced object.
    #[serde(default = "default_effect")]
    pub effect: Effect,
    /// Cost in metre-equivalents.
    pub cost: f64,
}

fn default_influenced() -> String {
    "target".into()
}

fn default_effect() -> Effect {
    Effect::None
}

/// A knowledge file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Knowledge {
    /// Free text naming the source (dissertation chapter, lab ...).
    #[serde(default)]
    pub description: String,
    /// Action records.
    #[serde(default)]
    pub actions: Vec<ActionKnowledge>,
}

/// Where the knowledge came from, for messages.
fn origin(source: &KnowledgeSource, scene: &Path) -> PathBuf {
    match source {
        KnowledgeSource::File(p) => p.clone(),
        KnowledgeSource::Inline(_) => scene.to_path_buf(),
    }
}

/// Loads and validates knowledge. Errors name the knowledge file (or the
/// scene file with field `knowledge.*` for inline knowledge).
pub fn load_knowledge(source: &KnowledgeSource, scene: &Path) -> Result<Knowledge, SceneError> {
    let file = origin(source, scene);
    let prefix = match source {
        KnowledgeSource::File(_) => String::new(),
        KnowledgeSource::Inline(_) => "knowledge.".to_string(),
    };
    let k: Knowledge = match source {
        KnowledgeSource::Inline(v) => serde_path_to_error::deserialize(v.clone()).map_err(|e| {
            SceneError::new(&file, format!("{prefix}{}", e.path()), e.into_inner().to_string())
        })?,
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
    for (i, a) in k.actions.iter().enumerate() {
        let f = |name: &str| format!("{prefix}actions[{i}].{name}");
        if a.label.trim().is_empty() {
            return Err(SceneError::new(&file, f("label"), "must not be empty"));
        }
        if k.actions[..i].iter().any(|b| b.label == a.label) {
            return Err(SceneError::new(&file, f("label"), format!("duplicate action label '{}'", a.label)));
        }
        if !a.appropriate_distance.is_finite() || a.appropriate_distance < 0.0 {
            return Err(SceneError::new(&file, f("appropriate_distance"), "must be a finite number >= 0"));
        }
        if !a.cost.is_finite() || a.cost < 0.0 {
            return Err(SceneError::new(&file, f("cost"), "must be a finite number >= 0"));
        }
    }
    Ok(k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_knowledge_errors_name_the_field() {
        let v = serde_json::json!({"actions": [{"label": "speech1", "target": "person", "appropriate_distance": 0.5, "cost": -1.0}]});
        let e = load_knowledge(&KnowledgeSource::Inline(v), Path::new("s.json")).unwrap_err();
        assert_eq!(e.field, "knowledge.actions[0].cost");
        let v = serde_json::json!({"actions": [{"label": "x", "target": "person", "appropriate_distance": 0.5, "cost": 1.0, "effect": "exploded"}]});
        let e = load_knowledge(&KnowledgeSource::Inline(v), Path::new("s.json")).unwrap_err();
        assert_eq!(e.field, "knowledge.actions[0].effect");
    }
}
