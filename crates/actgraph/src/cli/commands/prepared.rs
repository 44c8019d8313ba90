//! Prepared maps on the command line: `plan --queries FILE.jsonl` (one
//! query a line, one JSON report a line), `plan --graph FILE` (a saved
//! movement graph instead of a build) and `graph --save FILE`.

use super::common::write_file;
use crate::cli::exit::CliError;
use crate::{Change, Error, PreparedMap, Session};
use actgraph_builder::Method;
use actgraph_geometry::{Point, Pose2, Shape};
use serde_json::Value;
use std::path::Path;

/// The session's map prepared under `method`, from the saved graph `graph`
/// when given (checked: version and hash), else built.
pub(crate) fn prepare(
    session: &Session<'_>,
    method: Method,
    graph: Option<&Path>,
) -> Result<PreparedMap, CliError> {
    let Some(file) = graph else { return Ok(session.prepare(method)?) };
    let bytes = std::fs::read(file)
        .map_err(|e| CliError::BadInput(format!("{}: cannot read the saved graph: {e}", file.display())))?;
    Ok(session.prepare_saved(method, &bytes, file)?)
}

/// `graph --save FILE`: writes the prepared map's movement graph; returns
/// the scene's own graph on it (what `graph` describes without `--save`).
pub(crate) fn save(session: &Session<'_>, method: Method, file: &Path) -> Result<crate::Built, CliError> {
    let p = session.prepare(method)?;
    write_file(file, &p.to_saved_bytes())?;
    let s = p.scene();
    let mut built = p.graph(s.robot.pose, s.task.goal.position, &[], false)?;
    built.build_time += p.prepare_time();
    Ok(built)
}

/// One query of a `--queries` file.
pub(crate) struct Query {
    line: usize,
    pub(crate) start: Pose2,
    pub(crate) goal: Point,
    pub(crate) changes: Vec<Change>,
}

/// `plan SCENE --queries FILE`: every line is read and checked first, then
/// planned in order; the reports are printed only when every query could
/// be answered (exit 2 naming the line otherwise), one JSON line each.
/// Exit 3 when some query has no path (its report says why).
pub(crate) fn batch(
    session: &Session<'_>,
    method: Method,
    queries: &Path,
    graph: Option<&Path>,
) -> Result<i32, CliError> {
    let text = std::fs::read_to_string(queries)
        .map_err(|e| CliError::BadInput(format!("{}: cannot read the queries: {e}", queries.display())))?;
    let mut list = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let q = parse_query(line, i + 1, session.scene())
            .map_err(|(field, m)| CliError::BadInput(at(queries, i + 1, &field, &m)))?;
        list.push(q);
    }
    let prepared = prepare(session, method, graph)?;
    let scene = session.scene();
    let mut out = String::new();
    let mut no_path = Vec::new();
    for q in &list {
        let planned =
            prepared.plan(q.start, q.goal, &q.changes).map_err(|e| query_error(e, queries, q.line))?;
        if planned.best.is_none() {
            no_path.push(q.line.to_string());
        }
        out.push_str(&crate::cli::json::query_report(scene, method, &planned));
    }
    crate::cli::output::emit(&out);
    if !no_path.is_empty() {
        eprintln!(
            "actgraph: {}: no path for the queries of line(s) {}",
            queries.display(),
            no_path.join(", ")
        );
        return Ok(3);
    }
    Ok(0)
}

/// Plans the scene's own start and goal on a prepared map (`plan --graph`).
pub(crate) fn plan_scene(prepared: &PreparedMap) -> Result<crate::Planned, CliError> {
    let s = prepared.scene();
    let t = prepared.prepare_time();
    let mut planned = prepared.plan_query(s.robot.pose, s.task.goal.position, &[])?;
    planned.built.build_time += t;
    Ok(planned)
}

fn at(file: &Path, line: usize, field: &str, m: &str) -> String {
    if field.is_empty() {
        format!("{}: line {line}: {m}", file.display())
    } else {
        format!("{}: line {line}: {field}: {m}", file.display())
    }
}

/// A query's bad input names the queries file and the line; other errors
/// stay as they are.
fn query_error(e: Error, file: &Path, line: usize) -> CliError {
    match e {
        Error::BadInput(s) if s.field == "query" || s.field.starts_with("query.") => {
            let field = s.field.strip_prefix("query").unwrap_or("").trim_start_matches('.');
            CliError::BadInput(at(file, line, field, &s.message))
        }
        e => e.into(),
    }
}

type Bad = (String, String);

fn bad(field: impl Into<String>, m: impl Into<String>) -> Bad {
    (field.into(), m.into())
}

pub(crate) fn parse_query(line: &str, n: usize, scene: &actgraph_scene::Scene) -> Result<Query, Bad> {
    let v: Value = serde_json::from_str(line).map_err(|e| bad("", format!("not JSON: {e}")))?;
    let Value::Object(o) = v else { return Err(bad("", "a query is a JSON object")) };
    for k in o.keys() {
        if !matches!(k.as_str(), "start" | "goal" | "changes") {
            return Err(bad(k.clone(), "unknown field (start, goal, changes)"));
        }
    }
    let start = o.get("start").ok_or_else(|| bad("start", "missing: [x, y] or [x, y, yaw]"))?;
    let start = pose(start, None).map_err(|m| bad("start", m))?;
    let goal = o.get("goal").ok_or_else(|| bad("goal", "missing: [x, y]"))?;
    let goal = numbers(goal, 2, 2).map_err(|m| bad("goal", m))?;
    let goal = Point::new(goal[0], goal[1]);
    let mut changes = Vec::new();
    match o.get("changes") {
        None | Some(Value::Null) => {}
        Some(Value::Array(list)) => {
            for (i, c) in list.iter().enumerate() {
                changes.push(change(c, scene).map_err(|(f, m)| {
                    bad(if f.is_empty() { format!("changes[{i}]") } else { format!("changes[{i}].{f}") }, m)
                })?);
            }
        }
        Some(_) => return Err(bad("changes", "a list of changes")),
    }
    Ok(Query { line: n, start, goal, changes })
}

/// `[x, y]` or `[x, y, yaw]` (finite); `[x, y]` takes `yaw` (0 if None).
fn pose(v: &Value, yaw: Option<f64>) -> Result<Pose2, String> {
    let p = numbers(v, 2, 3)?;
    Ok(Pose2::new(p[0], p[1], p.get(2).copied().or(yaw).unwrap_or(0.0)))
}

fn numbers(v: &Value, min: usize, max: usize) -> Result<Vec<f64>, String> {
    let want = if min == max { "[x, y]".to_string() } else { "[x, y] or [x, y, yaw]".to_string() };
    let Value::Array(a) = v else { return Err(format!("expected {want}")) };
    if a.len() < min || a.len() > max {
        return Err(format!("expected {want}, got {} numbers", a.len()));
    }
    a.iter()
        .map(|x| {
            x.as_f64().filter(|f| f.is_finite()).ok_or_else(|| format!("expected {want} of finite numbers"))
        })
        .collect()
}

/// `{"add": {"id", "label", "pose", "shape"}}`, `{"remove": "id"}` or
/// `{"move": {"id", "pose"}}`.
fn change(v: &Value, scene: &actgraph_scene::Scene) -> Result<Change, Bad> {
    let Some((kind, body)) = v.as_object().filter(|o| o.len() == 1).and_then(|o| o.iter().next()) else {
        return Err(bad("", "a change is {\"add\": {...}}, {\"remove\": \"id\"} or {\"move\": {...}}"));
    };
    let text = |o: &serde_json::Map<String, Value>, k: &str| -> Result<String, Bad> {
        let f = format!("{kind}.{k}");
        match o.get(k) {
            Some(Value::String(s)) if !s.is_empty() => Ok(s.clone()),
            Some(_) => Err(bad(f, "a non-empty string")),
            None => Err(bad(f, "missing")),
        }
    };
    match kind.as_str() {
        "remove" => match body {
            Value::String(id) if !id.is_empty() => Ok(Change::Remove { id: id.clone() }),
            _ => Err(bad("remove", "the id of a scene object")),
        },
        "move" => {
            let o = fields(kind, body, &["id", "pose"])?;
            let id = text(o, "id")?;
            let p = o.get("pose").ok_or_else(|| bad("move.pose", "missing"))?;
            // [x, y] keeps the object's yaw (an unknown id is refused when planning)
            let yaw = scene.objects.iter().find(|ob| ob.id == id).map(|ob| ob.pose.yaw);
            let pose = pose(p, yaw).map_err(|m| bad("move.pose", m))?;
            Ok(Change::Move { id, pose })
        }
        "add" => {
            let o = fields(kind, body, &["id", "label", "pose", "shape"])?;
            let id = text(o, "id")?;
            let label = match o.get("label") {
                None => String::new(),
                Some(_) => text(o, "label")?,
            };
            let p = o.get("pose").ok_or_else(|| bad("add.pose", "missing"))?;
            let pose = pose(p, None).map_err(|m| bad("add.pose", m))?;
            let s = o.get("shape").ok_or_else(|| bad("add.shape", "missing"))?;
            let shape: Shape =
                serde_json::from_value(s.clone()).map_err(|e| bad("add.shape", e.to_string()))?;
            shape.validate().map_err(|e| bad("add.shape", e.to_string()))?;
            Ok(Change::Add { id, label, pose, shape })
        }
        k => Err(bad(k, "unknown change (add, remove, move)")),
    }
}

/// The members of a change's body, all among `allowed`.
fn fields<'a>(
    kind: &str,
    body: &'a Value,
    allowed: &[&str],
) -> Result<&'a serde_json::Map<String, Value>, Bad> {
    let o = body.as_object().ok_or_else(|| bad(kind, "an object"))?;
    if let Some(k) = o.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(bad(format!("{kind}.{k}"), format!("unknown field ({})", allowed.join(", "))));
    }
    Ok(o)
}
