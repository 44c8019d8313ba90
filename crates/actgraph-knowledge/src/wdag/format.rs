//! The project's own WDAG knowledge format (`docs/wdag.md`): roles bound by
//! label, precondition and effect relations over role names.

use super::action::{
    ActionEffect, ActionKind, DEFAULT_ACTION_POSITIONS, MAX_ACTION_POSITIONS, Role, SourceFormat, WdagAction,
    check_effect_locations,
};
use actgraph_scene::SceneError;
use actgraph_scene::scene_graph::{
    EffectPattern, Location, Pattern, PatternRelation, Predicate, RoleSpec, StateRule,
};
use serde::Deserialize;
use serde::de::DeserializeOwned;
use std::collections::BTreeMap;
use std::path::Path;

/// Where a record is, for messages: the file and the field prefix
/// (`knowledge.actions[2].` for inline knowledge).
#[derive(Debug, Clone)]
pub(crate) struct Ctx<'a> {
    pub(crate) file: &'a Path,
    pub(crate) prefix: String,
}

impl Ctx<'_> {
    pub(crate) fn err(&self, field: &str, message: impl Into<String>) -> SceneError {
        let f = if field.is_empty() {
            self.prefix.trim_end_matches('.').to_string()
        } else {
            format!("{}{field}", self.prefix)
        };
        SceneError::new(self.file, f, message)
    }

    /// Deserializes `v`; errors name the field under the prefix.
    pub(crate) fn deserialize<T: DeserializeOwned>(&self, v: &serde_json::Value) -> Result<T, SceneError> {
        serde_path_to_error::deserialize(v.clone()).map_err(|e| {
            let p = e.path().to_string();
            self.err(if p == "." { "" } else { &p }, e.into_inner().to_string())
        })
    }
}

/// `"robot"` / `"environment"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RawAt {
    Robot,
    Environment,
}

impl From<RawAt> for Location {
    fn from(a: RawAt) -> Location {
        match a {
            RawAt::Robot => Location::Robot,
            RawAt::Environment => Location::Environment,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRole {
    name: String,
    label: String,
    #[serde(default)]
    at: Option<RawAt>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEffect {
    #[serde(default)]
    relations: Vec<[String; 3]>,
    #[serde(default)]
    delete: Vec<String>,
    #[serde(default)]
    at: BTreeMap<String, RawAt>,
    #[serde(default)]
    states: BTreeMap<String, String>,
}

/// One state name or a list of them.
#[derive(Debug, Deserialize)]
#[serde(untagged, expecting = "a state name or a list of state names")]
enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

impl OneOrMany {
    fn names(&self) -> Vec<String> {
        match self {
            OneOrMany::One(s) => vec![s.clone()],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAction {
    label: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    plugin: Option<String>,
    #[serde(default)]
    kind: ActionKind,
    #[serde(default)]
    roles: Vec<RawRole>,
    #[serde(default)]
    target: Option<String>,
    #[serde(default)]
    precondition: Vec<[String; 3]>,
    #[serde(default)]
    requires_states: BTreeMap<String, OneOrMany>,
    #[serde(default)]
    forbids_states: BTreeMap<String, OneOrMany>,
    #[serde(default)]
    effect: Option<RawEffect>,
    #[serde(default)]
    appropriate_distance: Option<f64>,
    #[serde(default)]
    action_positions: Option<u32>,
    #[serde(default)]
    cost: Option<f64>,
    #[serde(default)]
    keep_out: Option<f64>,
    #[serde(default)]
    action_model: Option<serde_json::Value>,
}

/// A state name is one word, or an error naming the field.
fn state_name(ctx: &Ctx, field: &str, name: &str) -> Result<(), SceneError> {
    if !actgraph_scene::DeclaredState::is_valid_name(name) {
        return Err(ctx.err(field, format!("'{name}': a state name is one word, not empty")));
    }
    Ok(())
}

/// A distance in [0, [`crate::ranges::MAX_ACTION_DISTANCE`]] metres, or an
/// error naming the field.
pub(crate) fn distance(ctx: &Ctx, field: &str, v: f64) -> Result<f64, SceneError> {
    crate::ranges::distance(v).map_err(|m| ctx.err(field, m))
}

/// The `action_model` of a record, read and checked over its valid range
/// (errors name `action_model` and the key within it).
pub(crate) fn action_model(
    ctx: &Ctx,
    v: Option<&serde_json::Value>,
) -> Result<Option<crate::action_model::ActionModel>, SceneError> {
    match v {
        None | Some(serde_json::Value::Null) => Ok(None),
        Some(v) => crate::action_model::ActionModel::from_value(v)
            .map(Some)
            .map_err(|(f, m)| ctx.err(&format!("action_model{f}"), m)),
    }
}

/// A cost in [0, [`crate::ranges::MAX_ACTION_COST`]], or an error naming the
/// field.
pub(crate) fn cost(ctx: &Ctx, field: &str, v: f64) -> Result<f64, SceneError> {
    crate::ranges::cost(v).map_err(|m| ctx.err(field, m))
}

/// Parses one record of the own format.
pub(crate) fn parse_action(v: &serde_json::Value, ctx: &Ctx) -> Result<WdagAction, SceneError> {
    let raw: RawAction = ctx.deserialize(v)?;
    if raw.label.trim().is_empty() {
        return Err(ctx.err("label", "must not be empty"));
    }
    let mut roles: Vec<Role> = Vec::with_capacity(raw.roles.len());
    for (i, r) in raw.roles.iter().enumerate() {
        if r.name.trim().is_empty() {
            return Err(ctx.err(&format!("roles[{i}].name"), "must not be empty"));
        }
        if roles.iter().any(|q| q.name == r.name) {
            return Err(ctx.err(&format!("roles[{i}].name"), format!("duplicate role name '{}'", r.name)));
        }
        if r.label.trim().is_empty() {
            return Err(ctx.err(&format!("roles[{i}].label"), "must not be empty"));
        }
        roles.push(Role { name: r.name.clone(), label: r.label.clone(), at: r.at.map(Location::from) });
    }
    let role_of = |field: String, name: &str| {
        roles.iter().position(|r| r.name == name).ok_or_else(|| {
            let known: Vec<&str> = roles.iter().map(|r| r.name.as_str()).collect();
            ctx.err(&field, format!("unknown role '{name}', roles: {}", known.join(", ")))
        })
    };
    let relation = |field: String, t: &[String; 3]| -> Result<PatternRelation, SceneError> {
        let subject = role_of(format!("{field}[0]"), &t[0])?;
        let object = role_of(format!("{field}[2]"), &t[2])?;
        if t[1].trim().is_empty() {
            return Err(ctx.err(&format!("{field}[1]"), "empty relation name"));
        }
        Ok(PatternRelation { subject, predicate: Predicate::parse(&t[1]), object })
    };
    let pre: Vec<PatternRelation> = raw
        .precondition
        .iter()
        .enumerate()
        .map(|(j, t)| relation(format!("precondition[{j}]"), t))
        .collect::<Result<_, _>>()?;
    let effect = match &raw.effect {
        None => None,
        Some(e) => {
            let mut rels = Vec::with_capacity(e.relations.len());
            for (j, t) in e.relations.iter().enumerate() {
                let r = relation(format!("effect.relations[{j}]"), t)?;
                if r.predicate.is_geometric() {
                    return Err(ctx.err(
                        &format!("effect.relations[{j}][1]"),
                        format!("'{}' follows the geometry; an effect cannot set it", r.predicate),
                    ));
                }
                rels.push(r);
            }
            let mut delete = Vec::with_capacity(e.delete.len());
            for (j, name) in e.delete.iter().enumerate() {
                let r = role_of(format!("effect.delete[{j}]"), name)?;
                if roles[r].at == Some(Location::Robot) {
                    return Err(ctx.err(
                        &format!("effect.delete[{j}]"),
                        format!("role '{name}' is at the robot; robot parts cannot be deleted"),
                    ));
                }
                delete.push(r);
            }
            let mut at = Vec::with_capacity(e.at.len());
            for (name, l) in &e.at {
                at.push((role_of(format!("effect.at.{name}"), name)?, Location::from(*l)));
            }
            let mut states = Vec::with_capacity(e.states.len());
            for (name, state) in &e.states {
                let field = format!("effect.states.{name}");
                let r = role_of(field.clone(), name)?;
                if roles[r].at == Some(Location::Robot) {
                    return Err(ctx.err(
                        &field,
                        format!("role '{name}' is at the robot; only objects in the environment have states"),
                    ));
                }
                if delete.contains(&r) {
                    return Err(ctx.err(&field, format!("role '{name}' is deleted by the effect")));
                }
                state_name(ctx, &field, state)?;
                states.push((r, state.clone()));
            }
            let effect = ActionEffect { pattern: EffectPattern { relations: rels, delete, states }, at };
            check_effect_locations(&roles, &pre, &effect)
                .map_err(|(i, m)| ctx.err(&format!("effect.at.{}", roles[i].name), m))?;
            Some(effect)
        }
    };
    let target = match &raw.target {
        None => None,
        Some(t) => Some(role_of("target".into(), t)?),
    };
    let kind = raw.kind;
    let mut cost = raw.cost;
    let mut appropriate_distance = raw.appropriate_distance;
    match kind {
        ActionKind::Movement => {
            for (present, field) in [
                (!roles.is_empty(), "roles"),
                (!pre.is_empty(), "precondition"),
                (effect.is_some(), "effect"),
                (target.is_some(), "target"),
                (raw.keep_out.is_some(), "keep_out"),
                (appropriate_distance.is_some(), "appropriate_distance"),
                (raw.action_positions.is_some(), "action_positions"),
                (raw.action_model.is_some(), "action_model"),
            ] {
                if present {
                    return Err(ctx.err(field, "movement is only a label and a cost per metre"));
                }
            }
        }
        ActionKind::Action | ActionKind::Prohibition => {
            if roles.is_empty() {
                return Err(ctx.err("roles", "an action needs at least one role"));
            }
            let Some(t) = target else {
                return Err(ctx.err("target", "missing: name the role the action is executed at"));
            };
            if roles[t].at == Some(Location::Robot) {
                return Err(ctx.err(
                    "target",
                    format!(
                        "role '{}' is at the robot; the target must be in the environment",
                        roles[t].name
                    ),
                ));
            }
        }
    }
    match kind {
        ActionKind::Action => {
            if raw.keep_out.is_some() {
                return Err(ctx.err("keep_out", "only prohibitions have a keep-out distance"));
            }
            let Some(d) = appropriate_distance else {
                return Err(
                    ctx.err("appropriate_distance", "missing: the distance d^a from the target, metres")
                );
            };
            appropriate_distance = Some(distance(ctx, "appropriate_distance", d)?);
        }
        ActionKind::Prohibition => {
            if effect.is_some() {
                return Err(ctx.err("effect", "a prohibition changes nothing; it has no effect"));
            }
            for (present, field) in [
                (appropriate_distance.is_some(), "appropriate_distance"),
                (raw.action_positions.is_some(), "action_positions"),
                (raw.action_model.is_some(), "action_model"),
            ] {
                if present {
                    return Err(ctx.err(field, "a prohibition is never executed; it has no action positions"));
                }
            }
            cost = Some(cost.unwrap_or(0.0));
        }
        ActionKind::Movement => {}
    }
    let Some(cost) = cost else {
        return Err(ctx.err("cost", "missing: the cost in metre-equivalents"));
    };
    let cost = self::cost(ctx, "cost", cost)?;
    if let Some(k) = raw.keep_out {
        distance(ctx, "keep_out", k)?;
    }
    let action_positions = raw.action_positions.unwrap_or(DEFAULT_ACTION_POSITIONS);
    if !(1..=MAX_ACTION_POSITIONS).contains(&action_positions) {
        return Err(ctx.err("action_positions", format!("must be 1 to {MAX_ACTION_POSITIONS}")));
    }
    let mut rules: Vec<StateRule> = vec![StateRule::default(); roles.len()];
    for (key, map) in [("requires_states", &raw.requires_states), ("forbids_states", &raw.forbids_states)] {
        for (name, names) in map {
            let field = format!("{key}.{name}");
            let r = role_of(field.clone(), name)?;
            let names = names.names();
            if names.is_empty() {
                return Err(ctx.err(&field, "name at least one state"));
            }
            for (k, n) in names.iter().enumerate() {
                state_name(ctx, &format!("{field}[{k}]"), n)?;
            }
            if key == "requires_states" { rules[r].any_of = names } else { rules[r].none_of = names }
        }
    }
    if let Some(e) = &effect {
        for (r, n) in &e.pattern.states {
            rules[*r].declares.push(n.clone());
        }
    }
    if matches!(kind, ActionKind::Movement) && rules.iter().any(|r| !r.is_empty()) {
        return Err(ctx.err("requires_states", "movement is only a label and a cost per metre"));
    }
    let specs = roles
        .iter()
        .zip(rules)
        .map(|(r, states)| RoleSpec { label: r.label.clone(), at: r.at, states })
        .collect();
    let precondition = Pattern::new(specs, pre).map_err(|e| ctx.err("precondition", e.to_string()))?;
    if raw.plugin.as_deref().is_some_and(|p| p.trim().is_empty()) {
        return Err(ctx.err("plugin", "must not be empty (leave it out to use the label)"));
    }
    Ok(WdagAction {
        plugin: raw.plugin.unwrap_or_else(|| raw.label.clone()),
        label: raw.label,
        description: raw.description,
        kind,
        roles,
        target,
        precondition,
        effect,
        appropriate_distance,
        action_positions,
        cost,
        keep_out: raw.keep_out,
        action_model: action_model(ctx, raw.action_model.as_ref())?,
        format: SourceFormat::Wdag,
    })
}
