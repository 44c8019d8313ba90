//! Loading WDAG knowledge in either format, detected by shape.

use super::action::{ActionKind, DEFAULT_KEEP_OUT, WdagAction, WdagKnowledge};
use super::format::{Ctx, distance, parse_action};
use super::matrix;
use actgraph_scene::{KnowledgeSource, SceneError};
use serde::Deserialize;
use serde_json::Value;
use std::path::Path;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    format: Option<String>,
    #[serde(default)]
    description: String,
    #[serde(default)]
    keep_out: Option<f64>,
    #[serde(default)]
    actions: Vec<Value>,
}

/// Whether a knowledge value is WDAG knowledge (this module's formats)
/// rather than the ASTRON records of Chapter 2: it says `"format":
/// "wdag"` or `"matrix"`, is a single matrix record (`related_objects`),
/// or has an action with `roles`, `related_objects` or `kind`.
pub fn is_wdag_knowledge(value: &Value) -> bool {
    let Some(obj) = value.as_object() else { return false };
    if matches!(obj.get("format").and_then(Value::as_str), Some("wdag" | "matrix"))
        || obj.contains_key("related_objects")
    {
        return true;
    }
    obj.get("actions").and_then(Value::as_array).is_some_and(|acts| {
        acts.iter().any(|a| {
            a.as_object()
                .is_some_and(|a| ["roles", "related_objects", "kind"].iter().any(|k| a.contains_key(*k)))
        })
    })
}

/// Parses and validates WDAG knowledge from a JSON value. `file` and
/// `prefix` (e.g. `knowledge.` for inline knowledge) name the place in
/// errors. Accepted shapes:
///
/// * a file `{"format": "wdag", "description", "keep_out", "actions": [...]}`
///   whose records are in the own format, or in the matrix format (a
///   record with `related_objects`); with `"format": "matrix"` every
///   record must be a matrix record;
/// * a single matrix record (Fig. 4.12) at the top level.
pub fn parse_wdag_knowledge(value: &Value, file: &Path, prefix: &str) -> Result<WdagKnowledge, SceneError> {
    let top = Ctx { file, prefix: prefix.to_string() };
    let Some(obj) = value.as_object() else {
        return Err(top.err("", "WDAG knowledge must be an object"));
    };
    if obj.contains_key("related_objects") {
        let a = matrix::import(value, &top)?;
        return Ok(WdagKnowledge {
            description: a.description.clone(),
            keep_out: DEFAULT_KEEP_OUT,
            actions: vec![a],
            file: file.to_path_buf(),
        });
    }
    let raw: RawFile = top.deserialize(value)?;
    let all_matrix = match raw.format.as_deref() {
        None | Some("wdag") => false,
        Some("matrix") => true,
        Some(other) => {
            return Err(top.err("format", format!("must be \"wdag\" or \"matrix\", got \"{other}\"")));
        }
    };
    let keep_out = match raw.keep_out {
        Some(k) => distance(&top, "keep_out", k)?,
        None => DEFAULT_KEEP_OUT,
    };
    let mut actions: Vec<WdagAction> = Vec::with_capacity(raw.actions.len());
    for (i, v) in raw.actions.iter().enumerate() {
        let ctx = Ctx { file, prefix: format!("{prefix}actions[{i}].") };
        let is_matrix = all_matrix || v.as_object().is_some_and(|o| o.contains_key("related_objects"));
        let a = if is_matrix { matrix::import(v, &ctx)? } else { parse_action(v, &ctx)? };
        if actions.iter().any(|b| b.label == a.label) {
            return Err(ctx.err("label", format!("duplicate action label '{}'", a.label)));
        }
        if a.kind == ActionKind::Movement && actions.iter().any(|b| b.kind == ActionKind::Movement) {
            return Err(ctx.err("kind", "there is already a movement record"));
        }
        actions.push(a);
    }
    Ok(WdagKnowledge { description: raw.description, keep_out, actions, file: file.to_path_buf() })
}

/// Reads a WDAG knowledge file (`.json`, or `.yaml` / `.yml`); errors name
/// the file and the field, or the line for syntax errors.
pub fn load_wdag_file(path: &Path) -> Result<WdagKnowledge, SceneError> {
    parse_wdag_knowledge(&read_knowledge_value(path)?, path, "")
}

/// Reads a knowledge file of either format into a JSON value (`.json`, or
/// `.yaml` / `.yml`): the file is read and parsed once. Errors name the
/// file, and the line for syntax errors.
pub fn read_knowledge_value(path: &Path) -> Result<Value, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::new(path, "", format!("cannot read the knowledge file: {e}")))?;
    if text.trim().is_empty() {
        return Err(SceneError::new(path, "", "the file is empty"));
    }
    let value: Value = if matches!(path.extension().and_then(|e| e.to_str()), Some("yaml" | "yml")) {
        serde_yaml_ng::from_str(&text).map_err(|e| {
            let at =
                e.location().map(|l| format!("line {} column {}", l.line(), l.column())).unwrap_or_default();
            SceneError::new(path, at, strip_position(&e.to_string()))
        })?
    } else {
        serde_json::from_str(&text).map_err(|e| {
            SceneError::new(
                path,
                format!("line {} column {}", e.line(), e.column()),
                strip_position(&e.to_string()),
            )
        })?
    };
    Ok(value)
}

/// A parser message without its trailing ` at line L column C` (the field says where).
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

/// Loads the WDAG knowledge a scene names: a file, or an inline object
/// (errors then name the scene file and `knowledge.<field>`).
pub fn load_wdag_knowledge(source: &KnowledgeSource, scene: &Path) -> Result<WdagKnowledge, SceneError> {
    match source {
        KnowledgeSource::File(p) => load_wdag_file(p),
        KnowledgeSource::Inline(v) => parse_wdag_knowledge(v, scene, "knowledge."),
    }
}

/// Whether the knowledge a scene names is WDAG knowledge
/// ([`is_wdag_knowledge`]); a file that cannot be read or parsed is not
/// (the Chapter 2 loader then reports what is wrong with it).
pub fn is_wdag_source(source: &KnowledgeSource) -> bool {
    match source {
        KnowledgeSource::Inline(v) => is_wdag_knowledge(v),
        KnowledgeSource::File(p) => {
            let Ok(text) = std::fs::read_to_string(p) else { return false };
            let value: Option<Value> =
                if matches!(p.extension().and_then(|e| e.to_str()), Some("yaml" | "yml")) {
                    serde_yaml_ng::from_str(&text).ok()
                } else {
                    serde_json::from_str(&text).ok()
                };
            value.is_some_and(|v| is_wdag_knowledge(&v))
        }
    }
}

/// Imports one record of the dissertation's matrix format (Fig. 4.12).
pub fn import_matrix_record(value: &Value, file: &Path) -> Result<WdagAction, SceneError> {
    matrix::import(value, &Ctx { file, prefix: String::new() })
}
