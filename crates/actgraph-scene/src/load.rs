//! Reading and validating scene files.

use crate::model::{Goal, HriSettings, KnowledgeSource, Object, Relation, Robot, Scene, Task};
use crate::raw::{RawHri, RawScene};
use crate::world::{WorldGeometry, WorldGeometryOptions};
use crate::{SceneError, SubsystemRegistry};
use actgraph_geometry::shape::validate_polygon;
use actgraph_geometry::{Aabb, Footprint, PlacedShape, Point, Pose2, Shape};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// How to load a scene.
#[derive(Debug)]
pub struct LoadOptions<'a> {
    /// Subsystem plugins that `robot.subsystems` may name.
    pub subsystems: &'a SubsystemRegistry,
    /// Check that the start (and the goal position) are collision-free for
    /// the footprint and inside the map.
    pub check_positions: bool,
}

/// Reads, parses and validates a scene file (`.json`, `.yaml`, `.yml`).
pub fn load_scene(path: &Path, options: &LoadOptions<'_>) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::new(path, "", format!("cannot read the file: {e}")))?;
    let yaml = matches!(path.extension().and_then(|e| e.to_str()), Some("yaml" | "yml"));
    parse_scene_str(&text, yaml, path, options)
}

/// Parses and validates scene text. `path` names the file in messages and
/// is the base for relative paths.
pub fn parse_scene_str(
    text: &str,
    yaml: bool,
    path: &Path,
    options: &LoadOptions<'_>,
) -> Result<Scene, SceneError> {
    if text.trim().is_empty() {
        return Err(SceneError::new(path, "", "the file is empty"));
    }
    let raw: RawScene = if yaml { parse_yaml(text, path)? } else { parse_json(text, path)? };
    let scene = validate(raw, path, options)?;
    if options.check_positions {
        check_positions(&scene, path)?;
    }
    Ok(scene)
}

fn parse_json(text: &str, path: &Path) -> Result<RawScene, SceneError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let field = if field == "." || inner.is_syntax() || inner.is_eof() {
            format!("line {} column {}", inner.line(), inner.column())
        } else {
            field
        };
        SceneError::new(path, field, strip_position(&inner.to_string()))
    })
}

fn parse_yaml(text: &str, path: &Path) -> Result<RawScene, SceneError> {
    let de = serde_yaml_ng::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let loc = inner.location().map(|l| format!("line {} column {}", l.line(), l.column()));
        let field = if field == "." { loc.unwrap_or_default() } else { field };
        let msg = strip_position(&inner.to_string());
        // serde_yaml_ng starts its messages with the path too
        let msg = msg.strip_prefix(&format!("{field}: ")).map(str::to_string).unwrap_or(msg);
        SceneError::new(path, field, msg)
    })
}

/// serde's messages end in " at line L column C"; the field already says where.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

fn finite(path: &Path, field: &str, v: &[f64]) -> Result<(), SceneError> {
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(SceneError::new(path, field, format!("must be a finite number, got {x}")));
    }
    Ok(())
}

fn resolve(base: &Path, rel: &str) -> PathBuf {
    let p = Path::new(rel);
    if p.is_absolute() { p.to_path_buf() } else { base.parent().unwrap_or(Path::new(".")).join(p) }
}

fn validate(raw: RawScene, path: &Path, options: &LoadOptions<'_>) -> Result<Scene, SceneError> {
    let name = raw
        .name
        .clone()
        .unwrap_or_else(|| path.file_stem().and_then(|s| s.to_str()).unwrap_or("scene").to_string());

    let bounds = match &raw.bounds {
        None => None,
        Some(b) => {
            finite(path, "bounds.min", &b.min)?;
            finite(path, "bounds.max", &b.max)?;
            if b.min[0] >= b.max[0] || b.min[1] >= b.max[1] {
                return Err(SceneError::new(path, "bounds", "min must be below max in x and y"));
            }
            Some(Aabb::new(Point::new(b.min[0], b.min[1]), Point::new(b.max[0], b.max[1])))
        }
    };

    let occupancy = match &raw.occupancy {
        None => None,
        Some(rel) => {
            let yaml = resolve(path, rel);
            if !yaml.exists() {
                return Err(SceneError::new(
                    path,
                    "occupancy",
                    format!("map file not found: {}", yaml.display()),
                ));
            }
            let grid = crate::ros_map::load_ros_map(&yaml)?;
            Some((yaml, Arc::new(grid)))
        }
    };

    let mut obstacles = Vec::new();
    for (i, o) in raw.obstacles.iter().enumerate() {
        let field = format!("obstacles[{i}].polygon");
        validate_polygon(&o.polygon).map_err(|e| SceneError::new(path, &field, e.to_string()))?;
        match Shape::Polygon(o.polygon.clone()).placed(&Pose2::identity()) {
            PlacedShape::Polygon { vertices } => obstacles.push(vertices),
            PlacedShape::Circle { .. } => unreachable!("a polygon stays a polygon"),
        }
    }

    let mut objects: Vec<Object> = Vec::new();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for (i, o) in raw.objects.iter().enumerate() {
        if o.id.trim().is_empty() {
            return Err(SceneError::new(path, format!("objects[{i}].id"), "must not be empty"));
        }
        if let Some(j) = seen.insert(o.id.clone(), i) {
            return Err(SceneError::new(
                path,
                format!("objects[{i}].id"),
                format!("duplicate id '{}' (also objects[{j}])", o.id),
            ));
        }
        if o.label.trim().is_empty() {
            return Err(SceneError::new(path, format!("objects[{i}].label"), "must not be empty"));
        }
        finite(path, &format!("objects[{i}].pose"), &[o.pose.x, o.pose.y, o.pose.yaw])?;
        o.shape
            .validate()
            .map_err(|e| SceneError::new(path, format!("objects[{i}].shape"), e.to_string()))?;
        objects.push(Object {
            id: o.id.clone(),
            label: o.label.clone(),
            pose: o.pose,
            shape: o.shape.clone(),
        });
    }

    // robot
    let r = &raw.robot;
    finite(path, "robot.pose", &[r.pose.x, r.pose.y, r.pose.yaw])?;
    let footprint = Footprint::new(r.footprint.clone())
        .map_err(|e| SceneError::new(path, "robot.footprint", e.to_string()))?;
    let mut subsystems = Vec::new();
    for (i, s) in r.subsystems.iter().enumerate() {
        options
            .subsystems
            .create(s)
            .map_err(|m| SceneError::new(path, format!("robot.subsystems[{i}]"), m))?;
        if subsystems.contains(s) {
            return Err(SceneError::new(
                path,
                format!("robot.subsystems[{i}]"),
                format!("'{s}' is listed twice"),
            ));
        }
        subsystems.push(s.clone());
    }
    if let Some(h) = &r.holding
        && !seen.contains_key(h)
    {
        return Err(SceneError::new(path, "robot.holding", format!("unknown object id '{h}'")));
    }
    let robot_name = r.name.clone().unwrap_or_else(|| "robot".to_string());
    let robot =
        Robot { name: robot_name.clone(), pose: r.pose, footprint, subsystems, holding: r.holding.clone() };

    let known = |id: &str| {
        seen.contains_key(id) || id == robot_name || robot.subsystems.iter().any(|s| s == id) || id == "robot"
    };
    let relation = |field: String, t: &[String; 3]| -> Result<Relation, SceneError> {
        for (k, id) in [(0, &t[0]), (2, &t[2])] {
            if !known(id) {
                return Err(SceneError::new(
                    path,
                    format!("{field}[{k}]"),
                    format!("unknown object id '{id}'"),
                ));
            }
        }
        if t[1].trim().is_empty() {
            return Err(SceneError::new(path, format!("{field}[1]"), "empty relation name"));
        }
        Ok(Relation { subject: t[0].clone(), predicate: t[1].clone(), object: t[2].clone() })
    };
    let relations = raw
        .relations
        .iter()
        .enumerate()
        .map(|(i, t)| relation(format!("relations[{i}]"), t))
        .collect::<Result<Vec<_>, _>>()?;

    let knowledge = match &raw.knowledge {
        None | Some(serde_json::Value::Null) => None,
        Some(serde_json::Value::String(rel)) => {
            let p = resolve(path, rel);
            if !p.is_file() {
                return Err(SceneError::new(
                    path,
                    "knowledge",
                    format!("knowledge file not found: {}", p.display()),
                ));
            }
            Some(KnowledgeSource::File(p))
        }
        Some(v @ serde_json::Value::Object(_)) => Some(KnowledgeSource::Inline(v.clone())),
        Some(_) => {
            return Err(SceneError::new(path, "knowledge", "must be a file path or an object"));
        }
    };

    let task = match &raw.task {
        None => Task::default(),
        Some(t) => {
            let position = match t.goal.position {
                None => None,
                Some(p) => {
                    finite(path, "task.goal.position", &p)?;
                    Some(Point::new(p[0], p[1]))
                }
            };
            let relations = t
                .goal
                .relations
                .iter()
                .enumerate()
                .map(|(i, r)| relation(format!("task.goal.relations[{i}]"), r))
                .collect::<Result<Vec<_>, _>>()?;
            Task { goal: Goal { position, relations } }
        }
    };

    let hri = raw.hri.as_ref().map(|h| validate_hri(h, path, &seen)).transpose()?;

    Ok(Scene {
        name,
        source: path.to_path_buf(),
        bounds,
        occupancy,
        obstacles,
        objects,
        relations,
        robot,
        knowledge,
        task,
        hri,
    })
}

fn validate_hri(h: &RawHri, path: &Path, ids: &BTreeMap<String, usize>) -> Result<HriSettings, SceneError> {
    if let Some(t) = &h.task
        && t != "taking_orders"
        && t != "serving_drinks"
    {
        return Err(SceneError::new(
            path,
            "hri.task",
            format!("unknown task '{t}', known: serving_drinks, taking_orders"),
        ));
    }
    if let Some(w) = h.w_s
        && (!w.is_finite() || !(0.0..=1.0).contains(&w))
    {
        return Err(SceneError::new(path, "hri.w_s", format!("must be in [0, 1], got {w}")));
    }
    for (id, r) in &h.held_reliability {
        let field = format!("hri.held_reliability.{id}");
        if !ids.contains_key(id) {
            return Err(SceneError::new(path, field, format!("unknown object id '{id}'")));
        }
        if !r.is_finite() || !(0.0..=1.0).contains(r) {
            return Err(SceneError::new(path, field, format!("must be in [0, 1], got {r}")));
        }
    }
    if let Some(g) = h.grid_resolution
        && (!g.is_finite() || g <= 0.0)
    {
        return Err(SceneError::new(
            path,
            "hri.grid_resolution",
            format!("must be a positive number, got {g}"),
        ));
    }
    Ok(HriSettings {
        task: h.task.clone(),
        w_s: h.w_s,
        held_reliability: h.held_reliability.clone(),
        grid_resolution: h.grid_resolution,
        extra: h.extra.clone(),
    })
}

fn check_positions(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let world = WorldGeometry::new(scene, &WorldGeometryOptions::default());
    let set = world.initial();
    let fp = &scene.robot.footprint;
    let start = scene.robot.pose.position();
    if let Some(c) = set.footprint_collision(&start, fp) {
        return Err(SceneError::new(
            path,
            "robot.pose",
            format!(
                "the start ({:.3}, {:.3}) is not free for the footprint: it touches {c}",
                start.x, start.y
            ),
        ));
    }
    if let Some(g) = scene.task.goal.position
        && let Some(c) = set.footprint_collision(&g, fp)
    {
        return Err(SceneError::new(
            path,
            "task.goal.position",
            format!("the goal ({:.3}, {:.3}) is not free for the footprint: it touches {c}", g.x, g.y),
        ));
    }
    Ok(())
}
