//! Importer of the dissertation's matrix format (Fig. 4.12).
//!
//! A record names `related_objects` (labels) and gives two `n × n`
//! matrices over them. On the diagonal: `"Robot"` = the object is part of
//! or carried by the robot, `1` = it is in the environment, `"free"` = a
//! gripper that holds nothing, `0` = no constraint (and, an extension of
//! this project, `"deleted"` in the effect = the object leaves the world
//! state). Off the diagonal, `[i][j]` is the relation from object `i` to
//! object `j` (`"held"`: `i` is held by `j`), `0` = no constraint. The
//! effect matrix is the scene subgraph after the action; it replaces the
//! precondition's.

use super::action::check_effect_locations;
use super::action::{
    ActionEffect, ActionKind, DEFAULT_ACTION_POSITIONS, MAX_ACTION_POSITIONS, Role, SourceFormat, WdagAction,
};
use super::format::{Ctx, action_model, cost, distance};
use actgraph_scene::SceneError;
use actgraph_scene::scene_graph::{EffectPattern, Location, Pattern, PatternRelation, Predicate, RoleSpec};
use serde::Deserialize;
use serde_json::Value;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MatrixRecord {
    /// Optional explicit marker `"matrix"`.
    #[serde(default)]
    format: Option<String>,
    label: String,
    #[serde(default)]
    description: String,
    cost: f64,
    related_objects: Vec<String>,
    precondition: Vec<Vec<Value>>,
    effect: Vec<Vec<Value>>,
    appropriate_distance: f64,
    #[serde(default)]
    number_of_action_position: Option<u32>,
    #[serde(default)]
    action_model: Option<serde_json::Value>,
    /// Extension: the related object the action is executed at (default:
    /// the first one in the environment before the action).
    #[serde(default)]
    target: Option<String>,
}

/// One matrix entry, read.
#[derive(Debug, Clone, PartialEq)]
enum Cell {
    None,
    Environment,
    Robot,
    Free,
    Deleted,
    Relation(Predicate),
}

fn cell(v: &Value, diagonal: bool, effect: bool) -> Result<Cell, String> {
    let diag_msg = if effect {
        "a diagonal entry is 0, 1, \"Robot\", \"free\" or \"deleted\""
    } else {
        "a diagonal entry is 0, 1, \"Robot\" or \"free\""
    };
    let off_msg = "an off-diagonal entry is 0 or a relation name";
    match v {
        Value::Number(n) if n.as_f64() == Some(0.0) => Ok(Cell::None),
        Value::Number(n) if diagonal && n.as_f64() == Some(1.0) => Ok(Cell::Environment),
        Value::String(s) if diagonal => match s.as_str() {
            "Robot" | "robot" => Ok(Cell::Robot),
            "free" => Ok(Cell::Free),
            "deleted" if effect => Ok(Cell::Deleted),
            other => Err(format!("{diag_msg}, got \"{other}\"")),
        },
        Value::String(s) => match s.as_str() {
            "" => Err(format!("{off_msg}, got an empty string")),
            "Robot" | "robot" => Err(format!("{off_msg}; \"Robot\" belongs on the diagonal")),
            "free" => Err(format!("{off_msg}; \"free\" is a self-relation, it belongs on the diagonal")),
            name => {
                let p = Predicate::parse(name);
                if effect && p.is_geometric() {
                    Err(format!("'{name}' follows the geometry; an effect cannot set it"))
                } else {
                    Ok(Cell::Relation(p))
                }
            }
        },
        other => Err(format!("{}, got {other}", if diagonal { diag_msg } else { off_msg })),
    }
}

/// Reads an `n × n` matrix; errors name `<name>[i][j]`.
fn matrix(
    ctx: &Ctx,
    name: &str,
    m: &[Vec<Value>],
    n: usize,
    effect: bool,
) -> Result<Vec<Vec<Cell>>, SceneError> {
    if m.len() != n {
        return Err(ctx.err(name, format!("must have {n} rows (one per related object), got {}", m.len())));
    }
    m.iter()
        .enumerate()
        .map(|(i, row)| {
            if row.len() != n {
                return Err(
                    ctx.err(&format!("{name}[{i}]"), format!("must have {n} entries, got {}", row.len()))
                );
            }
            row.iter()
                .enumerate()
                .map(|(j, v)| {
                    cell(v, i == j, effect).map_err(|msg| ctx.err(&format!("{name}[{i}][{j}]"), msg))
                })
                .collect()
        })
        .collect()
}

/// Imports one matrix-format record (Fig. 4.12) as a [`WdagAction`].
///
/// Roles are the related objects, named by their label (a repeated label
/// gets `#2`, `#3`, ...). The precondition diagonal gives each role's
/// location (`"Robot"` / `"free"`: at the robot; `1`: in the environment);
/// `"free"` also adds the self-relation `free`. Off-diagonal strings are
/// relations. The effect matrix becomes the effect pattern; its diagonal
/// states the locations afterwards, checked against its relations.
pub(crate) fn import(v: &Value, ctx: &Ctx) -> Result<WdagAction, SceneError> {
    let r: MatrixRecord = ctx.deserialize(v)?;
    if let Some(f) = &r.format
        && f != "matrix"
    {
        return Err(ctx.err("format", format!("a record with related_objects is \"matrix\", got \"{f}\"")));
    }
    if r.label.trim().is_empty() {
        return Err(ctx.err("label", "must not be empty"));
    }
    let n = r.related_objects.len();
    if n == 0 {
        return Err(ctx.err("related_objects", "must name at least one object"));
    }
    let mut roles: Vec<Role> = Vec::with_capacity(n);
    for (i, label) in r.related_objects.iter().enumerate() {
        if label.trim().is_empty() {
            return Err(ctx.err(&format!("related_objects[{i}]"), "must not be empty"));
        }
        let k = r.related_objects[..i].iter().filter(|l| *l == label).count();
        let name = if k == 0 { label.clone() } else { format!("{label}#{}", k + 1) };
        roles.push(Role { name, label: label.clone(), at: None });
    }
    let pre = matrix(ctx, "precondition", &r.precondition, n, false)?;
    let eff = matrix(ctx, "effect", &r.effect, n, true)?;
    let mut pre_rel = Vec::new();
    let mut eff_rel = Vec::new();
    let mut delete = Vec::new();
    let mut eff_at = Vec::new();
    for i in 0..n {
        roles[i].at = match pre[i][i] {
            Cell::Robot | Cell::Free => Some(Location::Robot),
            Cell::Environment => Some(Location::Environment),
            _ => None,
        };
        if pre[i][i] == Cell::Free {
            pre_rel.push(PatternRelation { subject: i, predicate: Predicate::Free, object: i });
        }
        match eff[i][i] {
            Cell::Robot => eff_at.push((i, Location::Robot)),
            Cell::Free => {
                eff_at.push((i, Location::Robot));
                eff_rel.push(PatternRelation { subject: i, predicate: Predicate::Free, object: i });
            }
            Cell::Environment => eff_at.push((i, Location::Environment)),
            Cell::Deleted => {
                if roles[i].at == Some(Location::Robot) {
                    return Err(
                        ctx.err(&format!("effect[{i}][{i}]"), "an object at the robot cannot be deleted")
                    );
                }
                delete.push(i);
            }
            _ => {}
        }
        for j in 0..n {
            if let Cell::Relation(p) = &pre[i][j] {
                pre_rel.push(PatternRelation { subject: i, predicate: p.clone(), object: j });
            }
            if let Cell::Relation(p) = &eff[i][j] {
                eff_rel.push(PatternRelation { subject: i, predicate: p.clone(), object: j });
            }
        }
    }
    let effect = ActionEffect {
        pattern: EffectPattern { relations: eff_rel, delete, ..EffectPattern::default() },
        at: eff_at,
    };
    check_effect_locations(&roles, &pre_rel, &effect)
        .map_err(|(i, m)| ctx.err(&format!("effect[{i}][{i}]"), m))?;
    let target = match &r.target {
        Some(t) => roles.iter().position(|q| &q.name == t).ok_or_else(|| {
            ctx.err("target", format!("'{t}' is not one of the related objects {:?}", r.related_objects))
        })?,
        None => roles.iter().position(|q| q.at == Some(Location::Environment)).ok_or_else(|| {
            ctx.err(
                "related_objects",
                "no related object is in the environment (diagonal 1); name the target",
            )
        })?,
    };
    if roles[target].at == Some(Location::Robot) {
        return Err(ctx.err(
            "target",
            format!("'{}' is at the robot; the target must be in the environment", roles[target].name),
        ));
    }
    let action_positions = r.number_of_action_position.unwrap_or(DEFAULT_ACTION_POSITIONS);
    if !(1..=MAX_ACTION_POSITIONS).contains(&action_positions) {
        return Err(ctx.err("number_of_action_position", format!("must be 1 to {MAX_ACTION_POSITIONS}")));
    }
    let specs = roles.iter().map(|q| RoleSpec::new(q.label.clone(), q.at)).collect();
    let precondition = Pattern::new(specs, pre_rel).map_err(|e| ctx.err("precondition", e.to_string()))?;
    Ok(WdagAction {
        plugin: r.label.clone(),
        label: r.label,
        description: r.description,
        kind: ActionKind::Action,
        roles,
        target: Some(target),
        precondition,
        effect: Some(effect),
        appropriate_distance: Some(distance(ctx, "appropriate_distance", r.appropriate_distance)?),
        action_positions,
        cost: cost(ctx, "cost", r.cost)?,
        keep_out: None,
        action_model: action_model(ctx, r.action_model.as_ref())?,
        format: SourceFormat::Matrix,
    })
}
