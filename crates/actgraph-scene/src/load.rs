//! Reading and validating scene files.

use crate::limits::{LimitOverrides, Limits};
use crate::model::{
    DeclaredState, Goal, GoalState, HriSettings, KnowledgeSource, Object, Relation, Robot, Scene, Task,
};
use crate::raw::{RawHri, RawScene, RawStates};
use crate::world::{WorldGeometry, WorldGeometrySettings};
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

/// Reads, parses and validates a scene file (`.json`, `.yaml`, `.yml`)
/// under the default limits and the scene's own `limits` block.
pub fn load_scene(path: &Path, options: &LoadOptions<'_>) -> Result<Scene, SceneError> {
    load_scene_with_limits(path, options, &LimitOverrides::default())
}

/// [`load_scene`] with limits given from outside the scene (a command-line
/// option), which win over the scene's `limits` block.
pub fn load_scene_with_limits(
    path: &Path,
    options: &LoadOptions<'_>,
    overrides: &LimitOverrides,
) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::new(path, "", format!("cannot read the file: {e}")))?;
    let yaml = matches!(path.extension().and_then(|e| e.to_str()), Some("yaml" | "yml"));
    parse_scene_str_with_limits(&text, yaml, path, options, overrides)
}

/// Parses and validates scene text. `path` names the file in messages and
/// is the base for relative paths.
pub fn parse_scene_str(
    text: &str,
    yaml: bool,
    path: &Path,
    options: &LoadOptions<'_>,
) -> Result<Scene, SceneError> {
    parse_scene_str_with_limits(text, yaml, path, options, &LimitOverrides::default())
}

/// [`parse_scene_str`] with limits given from outside the scene, which win
/// over the scene's `limits` block.
pub fn parse_scene_str_with_limits(
    text: &str,
    yaml: bool,
    path: &Path,
    options: &LoadOptions<'_>,
    overrides: &LimitOverrides,
) -> Result<Scene, SceneError> {
    if text.trim().is_empty() {
        return Err(SceneError::new(path, "", "the file is empty"));
    }
    let raw: RawScene = if yaml { parse_yaml(text, path)? } else { parse_json(text, path)? };
    let scene = validate(raw, path, options, overrides)?;
    if options.check_positions {
        check_positions(&scene, path)?;
    }
    Ok(scene)
}

fn parse_json(text: &str, path: &Path) -> Result<RawScene, SceneError> {
    // Syntax first: serde reads lazily, so a type error early in the file
    // would hide a later syntax error, and text after the top-level value
    // would go unnoticed.
    match serde_json::from_str::<serde_json::Value>(text) {
        Err(e) => {
            let at = format!("line {} column {}", e.line(), e.column());
            return Err(SceneError::new(path, at, strip_position(&e.to_string())));
        }
        Ok(v) if !v.is_object() => return Err(not_a_map(path)),
        Ok(_) => {}
    }
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let at = format!("line {} column {}", inner.line(), inner.column());
        let msg = strip_position(&inner.to_string());
        // The syntax is fine, so "trailing characters" means an array with
        // more elements than the field takes (`"pose": [1, 2, 3, 4]`).
        let msg = if msg == "trailing characters" { "too many elements".to_string() } else { msg };
        data_error(path, &field, msg, Some(at))
    })
}

/// The deepest `[`/`{` nesting a YAML file may have. serde refuses more
/// than 128 levels anyway, but the YAML parser takes time quadratic in the
/// depth before it gets there (100 000 levels: 44 s), so deeper text is
/// refused before it is parsed.
pub const MAX_YAML_NESTING: usize = 128;

/// Refuses YAML text whose flow collections (`[`, `{`) nest deeper than
/// [`MAX_YAML_NESTING`], naming the line and column where it gets too deep.
/// Brackets in quoted scalars and comments do not count; the scan is linear.
pub(crate) fn check_yaml_nesting(text: &str, path: &Path) -> Result<(), SceneError> {
    let (mut depth, mut line, mut column) = (0usize, 1usize, 0usize);
    let (mut single, mut double, mut escaped, mut comment) = (false, false, false, false);
    let mut prev = '\n';
    for c in text.chars() {
        column += 1;
        if c == '\n' {
            (line, column, comment) = (line + 1, 0, false);
        } else if comment {
        } else if double {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                double = false;
            }
        } else if single {
            single = c != '\'';
        } else {
            match c {
                '#' if prev.is_whitespace() => comment = true,
                '"' => double = true,
                '\'' => single = true,
                '[' | '{' => {
                    depth += 1;
                    if depth > MAX_YAML_NESTING {
                        return Err(SceneError::new(
                            path,
                            format!("line {line} column {column}"),
                            format!("lists and maps nest deeper than {MAX_YAML_NESTING} levels"),
                        ));
                    }
                }
                ']' | '}' => depth = depth.saturating_sub(1),
                _ => {}
            }
        }
        prev = c;
    }
    Ok(())
}

fn parse_yaml(text: &str, path: &Path) -> Result<RawScene, SceneError> {
    check_yaml_nesting(text, path)?;
    // Syntax first (see `parse_json`): `pose: [0, 0, 0` followed by a badly
    // indented line would otherwise read as the string "0 footprint".
    let mut repeated_key = None;
    match serde_yaml_ng::from_str::<serde_yaml_ng::Value>(text) {
        // A repeated field is better named by its path in the typed read
        // below; a repeated key of a free map (`hri.held_reliability`) is
        // reported here if the typed read takes it.
        Err(e) if e.to_string().contains("duplicate entry with key") => {
            repeated_key = Some(yaml_located(path, &e))
        }
        Err(e) => return Err(yaml_located(path, &e)),
        Ok(v) if !v.is_mapping() => return Err(not_a_map(path)),
        Ok(_) => {}
    }
    let de = serde_yaml_ng::Deserializer::from_str(text);
    let raw = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let at = inner.location().map(|l| format!("line {} column {}", l.line(), l.column()));
        let msg = strip_position(&inner.to_string());
        // serde_yaml_ng starts its messages with its own path (the field or
        // the mapping holding it): the field already says where.
        let msg = match msg.split_once(": ") {
            Some((p, rest)) if !p.is_empty() && !p.contains(' ') && field.starts_with(p) => rest.to_string(),
            _ => msg,
        };
        data_error(path, &field, msg, at)
    })?;
    match repeated_key {
        Some(e) => Err(e),
        None => Ok(raw),
    }
}

/// The top level is a list or a plain value (serde would read a list as
/// the fields in order and complain about the first one).
fn not_a_map(path: &Path) -> SceneError {
    SceneError::new(path, "", "a scene must be a map of fields (`name`, `robot`, `objects`, ...)")
}

/// A YAML syntax error at its line and column.
fn yaml_located(path: &Path, e: &serde_yaml_ng::Error) -> SceneError {
    let msg = e.to_string();
    match e.location() {
        Some(l) => {
            let at = format!("line {} column {}", l.line(), l.column());
            // The message usually repeats the place: say it once, in the field.
            let msg = msg.replacen(&format!(" at {at}"), "", 1);
            SceneError::new(path, at, msg)
        }
        None => SceneError::new(path, "", msg),
    }
}

/// A type error of syntactically valid text at `field` (serde_path_to_error's
/// path, `.` for the top level), made to name the field concerned: a missing
/// or repeated field by its own path, an unknown shape key by the shape's
/// field. Falls back to the line and column `at` for the top level.
fn data_error(path: &Path, field: &str, msg: String, at: Option<String>) -> SceneError {
    let top = field.is_empty() || field == ".";
    let join = |key: &str| if top { key.to_string() } else { format!("{field}.{key}") };
    let quoted = |prefix: &str| {
        msg.strip_prefix(prefix).and_then(|rest| rest.split_once('`')).map(|(key, _)| key.to_string())
    };
    if let Some(key) = quoted("missing field `") {
        return SceneError::new(path, join(&key), "missing required field");
    }
    if let Some(key) = quoted("duplicate field `") {
        return SceneError::new(path, join(&key), "the field is given twice");
    }
    if let Some(key) = quoted("unknown field `")
        && let Some(parent) = field.strip_suffix(&format!(".{key}"))
        && (parent.ends_with(".shape") || parent == "robot.footprint")
    {
        let msg = msg.replacen("unknown field", "unknown shape", 1);
        return SceneError::new(path, parent, msg);
    }
    match (top, at) {
        (true, Some(at)) => SceneError::new(path, at, msg),
        (true, None) => SceneError::new(path, "", msg),
        (false, _) => SceneError::new(path, field, msg),
    }
}

/// serde's messages end in " at line L column C"; the field already says where.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

/// A number for a message: plain when it reads well, else in exponent form
/// (`1e308`, not 309 digits).
pub fn show_number(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-4..1e7).contains(&a) { format!("{x:e}") } else { format!("{x}") }
}

fn finite(path: &Path, field: &str, v: &[f64]) -> Result<(), SceneError> {
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(SceneError::new(path, field, format!("must be a finite number, got {x}")));
    }
    Ok(())
}

/// The largest magnitude of a coordinate or size in a scene, metres. A
/// service robot's world is a building; far larger numbers are typos
/// (`1e30`) and would make the graph builder sample a boundary of
/// astronomical length.
pub const MAX_COORDINATE: f64 = 1.0e4;

/// Finite coordinates within [`MAX_COORDINATE`].
fn coordinates(path: &Path, field: &str, v: &[f64]) -> Result<(), SceneError> {
    finite(path, field, v)?;
    if let Some(x) = v.iter().find(|x| x.abs() > MAX_COORDINATE) {
        return Err(SceneError::new(
            path,
            field,
            format!("{} is out of range: coordinates are limited to +-{MAX_COORDINATE} m", show_number(*x)),
        ));
    }
    Ok(())
}

/// The largest magnitude of a yaw, radians: one turn either way. Larger
/// values are usually degrees written where radians belong.
pub const MAX_YAW: f64 = std::f64::consts::TAU;

/// The smallest circle radius and box side, metres (1 mm): anything smaller
/// is a typo or a unit mistake, and it would be thinner than the map cells
/// and the boundary sampling can see.
pub const MIN_SHAPE_SIZE: f64 = 1.0e-3;

/// The finest `hri.grid_resolution`, metres (1 mm).
pub const MIN_GRID_RESOLUTION: f64 = 1.0e-3;

/// The coarsest `hri.grid_resolution`, metres.
pub const MAX_GRID_RESOLUTION: f64 = 10.0;

/// A pose: finite, position within [`MAX_COORDINATE`], yaw within [`MAX_YAW`].
fn pose(path: &Path, field: &str, p: &Pose2) -> Result<(), SceneError> {
    finite(path, field, &[p.x, p.y, p.yaw])?;
    coordinates(path, field, &[p.x, p.y])?;
    yaw(path, field, p.yaw)
}

/// A yaw within [`MAX_YAW`].
pub(crate) fn yaw(path: &Path, field: &str, yaw: f64) -> Result<(), SceneError> {
    if yaw.abs() > MAX_YAW {
        return Err(SceneError::new(
            path,
            field,
            format!(
                "yaw {} is out of range: it must be radians within +-2 pi (+-{MAX_YAW:.6})",
                show_number(yaw)
            ),
        ));
    }
    Ok(())
}

/// A validated shape no larger than [`MAX_COORDINATE`], whose radius or
/// sides are at least [`MIN_SHAPE_SIZE`].
fn shape_size(path: &Path, field: &str, shape: &Shape) -> Result<(), SceneError> {
    let small = match shape {
        Shape::Circle(r) => (*r < MIN_SHAPE_SIZE).then(|| format!("the circle radius {} m", show_number(*r))),
        Shape::Box([sx, sy]) => {
            (sx.min(*sy) < MIN_SHAPE_SIZE).then(|| format!("the box side {} m", show_number(sx.min(*sy))))
        }
        Shape::Polygon(_) => None,
    };
    if let Some(what) = small {
        return Err(SceneError::new(
            path,
            field,
            format!("{what} is below the smallest size, {MIN_SHAPE_SIZE} m"),
        ));
    }
    let r = shape.circumradius();
    if r.is_nan() || r > MAX_COORDINATE {
        return Err(SceneError::new(
            path,
            field,
            format!(
                "the shape is too large ({} m from its origin; the limit is {MAX_COORDINATE} m)",
                show_number(r)
            ),
        ));
    }
    Ok(())
}

fn resolve(base: &Path, rel: &str) -> PathBuf {
    let p = Path::new(rel);
    if p.is_absolute() { p.to_path_buf() } else { base.parent().unwrap_or(Path::new(".")).join(p) }
}

fn validate(
    raw: RawScene,
    path: &Path,
    options: &LoadOptions<'_>,
    overrides: &LimitOverrides,
) -> Result<Scene, SceneError> {
    let scene_limits = raw.limits.unwrap_or_default();
    if let Some(name) = scene_limits.first_zero() {
        return Err(SceneError::new(path, format!("limits.{name}"), "must be at least 1"));
    }
    let limits = Limits::default().overridden(&scene_limits).overridden(overrides);
    for (field, n) in [("objects", raw.objects.len()), ("obstacles", raw.obstacles.len())] {
        limits.check("max_objects", n, field).map_err(|m| SceneError::new(path, field, m))?;
    }

    let name = raw
        .name
        .clone()
        .unwrap_or_else(|| path.file_stem().and_then(|s| s.to_str()).unwrap_or("scene").to_string());

    let bounds = match &raw.bounds {
        None => None,
        Some(b) => {
            coordinates(path, "bounds.min", &b.min)?;
            coordinates(path, "bounds.max", &b.max)?;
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
            let grid = crate::ros_map::load_ros_map_limited(&yaml, limits.max_map_pixels)?;
            Some((yaml, Arc::new(grid)))
        }
    };

    let mut obstacles = Vec::new();
    for (i, o) in raw.obstacles.iter().enumerate() {
        let field = format!("obstacles[{i}].polygon");
        validate_polygon(&o.polygon).map_err(|e| SceneError::new(path, &field, e.to_string()))?;
        for (k, v) in o.polygon.iter().enumerate() {
            coordinates(path, &format!("{field}[{k}]"), v)?;
        }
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
        pose(path, &format!("objects[{i}].pose"), &o.pose)?;
        let shape_field = format!("objects[{i}].shape");
        o.shape.validate().map_err(|e| SceneError::new(path, &shape_field, e.to_string()))?;
        shape_size(path, &shape_field, &o.shape)?;
        objects.push(object_states(path, i, o)?);
    }

    // robot
    let r = &raw.robot;
    pose(path, "robot.pose", &r.pose)?;
    let footprint = Footprint::new(r.footprint.clone())
        .map_err(|e| SceneError::new(path, "robot.footprint", e.to_string()))?;
    shape_size(path, "robot.footprint", &r.footprint)?;
    let mut subsystems = Vec::new();
    for (i, s) in r.subsystems.iter().enumerate() {
        options
            .subsystems
            .create(s)
            .map_err(|e| SceneError::new(path, format!("robot.subsystems[{i}]"), e.to_string()))?;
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
                    coordinates(path, "task.goal.position", &p)?;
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
            let mut states = Vec::with_capacity(t.goal.states.len());
            for (id, state) in &t.goal.states {
                let field = format!("task.goal.states.{id}");
                let Some(o) = seen.get(id).map(|&i| &objects[i]) else {
                    return Err(SceneError::new(path, field, format!("unknown object id '{id}'")));
                };
                check_state_name(path, &field, o, state)?;
                states.push(GoalState { object: id.clone(), state: state.clone() });
            }
            Task { goal: Goal { position, relations, states } }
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
        limits,
    })
}

/// One object with its named states checked: every state's name and
/// shape, the initial state one of them; the object's shape becomes the
/// initial state's.
fn object_states(path: &Path, i: usize, o: &crate::raw::RawObject) -> Result<Object, SceneError> {
    let mut object = Object::new(o.id.clone(), o.label.clone(), o.pose, o.shape.clone());
    for (k, p) in o.execution_poses.iter().enumerate() {
        pose(path, &format!("objects[{i}].execution_poses[{k}]"), p)?;
    }
    object.execution_poses = o.execution_poses.clone();
    let decl = |name: &str, d: &crate::raw::RawStateDecl| DeclaredState {
        name: name.to_string(),
        shape: d.shape.clone().unwrap_or_else(|| o.shape.clone()),
        obstacle: d.obstacle.unwrap_or(true),
        hides_contents: d.hides_contents.unwrap_or_else(|| DeclaredState::hides_by_default(name)),
    };
    let field = format!("objects[{i}].states");
    match &o.states {
        None => {}
        Some(RawStates::Names(names)) => {
            for (k, n) in names.iter().enumerate() {
                state_name_ok(path, &format!("{field}[{k}]"), n)?;
                if object.declared_state(n).is_some() {
                    return Err(SceneError::new(
                        path,
                        format!("{field}[{k}]"),
                        format!("state '{n}' is listed twice"),
                    ));
                }
                object.states.push(decl(n, &crate::raw::RawStateDecl::default()));
            }
        }
        Some(RawStates::Map(map)) => {
            for (n, d) in map {
                state_name_ok(path, &format!("{field}.{n}"), n)?;
                if let Some(s) = &d.shape {
                    let f = format!("{field}.{n}.shape");
                    s.validate().map_err(|e| SceneError::new(path, &f, e.to_string()))?;
                    shape_size(path, &f, s)?;
                }
                object.states.push(decl(n, d));
            }
        }
    }
    if o.states.is_some() && object.states.is_empty() {
        return Err(SceneError::new(path, field, "must name at least one state (or leave states out)"));
    }
    match &o.state {
        None if !object.states.is_empty() => {
            return Err(SceneError::new(
                path,
                format!("objects[{i}].state"),
                format!("missing: the state it starts in, one of {}", state_names(&object)),
            ));
        }
        None => {}
        Some(s) if object.states.is_empty() => {
            return Err(SceneError::new(
                path,
                format!("objects[{i}].state"),
                format!("'{s}': the object declares no states; add \"states\": [\"{s}\", ...]"),
            ));
        }
        Some(s) => {
            check_state_name(path, &format!("objects[{i}].state"), &object, s)?;
            object.shape = object.declared_state(s).expect("checked").shape.clone();
            object.state = Some(s.clone());
        }
    }
    Ok(object)
}

/// A state name is a non-empty word without spaces.
fn state_name_ok(path: &Path, field: &str, name: &str) -> Result<(), SceneError> {
    if !DeclaredState::is_valid_name(name) {
        return Err(SceneError::new(path, field, format!("'{name}': a state name is one word, not empty")));
    }
    Ok(())
}

/// The object's declared state names, for messages.
fn state_names(o: &Object) -> String {
    o.states.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
}

/// `state` is one of the states `o` declares, else an error naming `field`.
fn check_state_name(path: &Path, field: &str, o: &Object, state: &str) -> Result<(), SceneError> {
    if o.declared_state(state).is_some() {
        return Ok(());
    }
    let msg = if o.states.is_empty() {
        format!("unknown state '{state}': '{}' declares no states", o.id)
    } else {
        format!("unknown state '{state}' of '{}'; its states: {}", o.id, state_names(o))
    };
    Err(SceneError::new(path, field, msg))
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
        && !(g.is_finite() && (MIN_GRID_RESOLUTION..=MAX_GRID_RESOLUTION).contains(&g))
    {
        return Err(SceneError::new(
            path,
            "hri.grid_resolution",
            format!("must be in [{MIN_GRID_RESOLUTION}, {MAX_GRID_RESOLUTION}] m, got {}", show_number(g)),
        ));
    }
    match &h.knowledge {
        None | Some(serde_json::Value::String(_) | serde_json::Value::Object(_)) => {}
        Some(v) => {
            return Err(SceneError::new(
                path,
                "hri.knowledge",
                format!("expected a file path or an object, got {v}"),
            ));
        }
    }
    Ok(HriSettings {
        task: h.task.clone(),
        w_s: h.w_s,
        held_reliability: h.held_reliability.clone(),
        grid_resolution: h.grid_resolution,
        knowledge: h.knowledge.clone(),
    })
}

fn check_positions(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let world = WorldGeometry::new(scene, &WorldGeometrySettings::default());
    let set = world.initial();
    let fp = &scene.robot.footprint;
    let check = |field: &str, what: &str, p: Point| -> Result<(), SceneError> {
        let at = format!("the {what} ({:.3}, {:.3})", p.x, p.y);
        let area =
            |b: &Aabb| format!("x {:.3} to {:.3}, y {:.3} to {:.3}", b.min.x, b.max.x, b.min.y, b.max.y);
        if let Some(b) = &scene.bounds
            && !b.contains(&p)
        {
            return Err(SceneError::new(path, field, format!("{at} is outside the bounds ({})", area(b))));
        }
        if let Some((_, grid)) = &scene.occupancy
            && !grid.extent().contains(&p)
        {
            let e = grid.extent();
            return Err(SceneError::new(path, field, format!("{at} is outside the map ({})", area(&e))));
        }
        if let Some(c) = set.footprint_collision(&p, fp) {
            return Err(SceneError::new(
                path,
                field,
                format!("{at} is not free for the footprint: it touches {c}"),
            ));
        }
        Ok(())
    };
    check("robot.pose", "start", scene.robot.pose.position())?;
    if let Some(g) = scene.task.goal.position {
        check("task.goal.position", "goal", g)?;
    }
    Ok(())
}
