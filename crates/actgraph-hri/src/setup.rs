//! From a loaded scene to what the field and the approach loop need: the
//! HRI knowledge (`hri.knowledge` or the defaults), the sensor models from
//! the plugin registry, the people, the task weight, the grid and the
//! obstacles.

use crate::field::{FieldGrid, FieldKernel, FieldPerson, ObstaclePotential};
use crate::settings::ModelSpec;
use crate::{HriError, HriKnowledge, ModelRegistry, ReliabilityModel};
use actgraph_geometry::{Aabb, ObstacleSet};
use actgraph_scene::{Scene, WorldGeometry, WorldGeometrySettings};
use std::path::{Path, PathBuf};

/// Everything a field evaluation of one scene needs.
#[derive(Debug)]
pub struct HriSetup {
    /// The constants.
    pub knowledge: HriKnowledge,
    /// Where they came from (`None`: the defaults).
    pub knowledge_file: Option<PathBuf>,
    /// `r^I`.
    pub image: Box<dyn ReliabilityModel>,
    /// `r^v`.
    pub voice: Box<dyn ReliabilityModel>,
    /// People (objects labelled `person`, any case) with their initial held reliability.
    pub people: Vec<FieldPerson>,
    /// The task weight `w^s`.
    pub w_s: f64,
    /// Where `w^s` came from (`hri.w_s`, `hri.task=...`, `default`).
    pub w_s_source: String,
    /// The grid.
    pub grid: FieldGrid,
    /// The obstacles of the initial state.
    pub obstacles: ObstacleSet,
    /// Whether the bounds are a real wall (not virtual).
    pub walls: bool,
    /// The robot footprint's radius.
    pub footprint_radius: f64,
}

/// The field's grid spacing (m) when the scene's `hri.grid_resolution` does
/// not give one.
pub const DEFAULT_GRID_RESOLUTION: f64 = 0.05;

/// The field grid over `area` at `resolution`, or a message when it would
/// have more than `max_cells` cells (the `max_grid_cells` limit). The count
/// is taken in floating point first, so no size overflows whatever the
/// numbers (a non-positive or non-finite resolution is refused too).
pub fn limited_grid(area: &Aabb, resolution: f64, max_cells: usize) -> Result<FieldGrid, String> {
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(format!("the grid resolution must be a positive number, got {resolution}"));
    }
    let n = |len: f64| (len / resolution + 1e-9).floor().max(1.0);
    let (w, h) = (n(area.width()), n(area.height()));
    let cells = w * h;
    if !(cells.is_finite() && cells <= max_cells as f64) {
        let what = format!("grid cells ({w} x {h} at {resolution} m)");
        let count = if cells < usize::MAX as f64 { cells as usize } else { usize::MAX };
        return Err(actgraph_scene::limits::exceeded_message("max_grid_cells", max_cells, count, &what));
    }
    Ok(FieldGrid::over(area, resolution))
}

/// Makes a model from a spec; errors name `file` and `field.*`.
pub fn model_from_spec(
    registry: &ModelRegistry,
    spec: &ModelSpec,
    file: &Path,
    field: &str,
) -> Result<Box<dyn ReliabilityModel>, HriError> {
    registry
        .create(&spec.model, &spec.params)
        .map_err(|e| HriError::new(file, format!("{field}.{}", e.field), e.message))
}

impl HriSetup {
    /// Reads the scene's `hri` block (absent: defaults) and builds the models.
    pub fn new(scene: &Scene, registry: &ModelRegistry) -> Result<Self, HriError> {
        let src = &scene.source;
        let hri = scene.hri.clone();
        let (knowledge, knowledge_file) = match hri.as_ref().and_then(|h| h.knowledge.as_ref()) {
            None => (HriKnowledge::default(), None),
            Some(serde_json::Value::String(p)) => {
                let base = src.parent().unwrap_or(Path::new("."));
                let path = base.join(p);
                if !path.is_file() {
                    return Err(HriError::new(
                        src,
                        "hri.knowledge",
                        format!("no such HRI knowledge file '{}'", path.display()),
                    ));
                }
                (HriKnowledge::load(&path)?, Some(path))
            }
            Some(v @ serde_json::Value::Object(_)) => {
                let k = HriKnowledge::parse(&v.to_string(), src).map_err(|e| {
                    HriError::new(src, format!("hri.knowledge.{}", e.field).trim_end_matches('.'), e.message)
                })?;
                (k, None)
            }
            Some(v) => {
                return Err(HriError::new(
                    src,
                    "hri.knowledge",
                    format!("expected a file path or an object, got {v}"),
                ));
            }
        };
        let (kfile, prefix) = match &knowledge_file {
            Some(p) => (p.clone(), "models".to_string()),
            None => (src.clone(), "hri.knowledge.models".to_string()),
        };
        let registry_model = |spec: &ModelSpec, name: &str| {
            model_from_spec(registry, spec, &kfile, &format!("{prefix}.{name}"))
        };
        let image = registry_model(&knowledge.models.image, "image")?;
        let voice = registry_model(&knowledge.models.voice, "voice")?;
        for (label, spec) in &knowledge.action_models {
            let f = if knowledge_file.is_some() { "action_models" } else { "hri.knowledge.action_models" };
            model_from_spec(registry, spec, &kfile, &format!("{f}.{label}"))?;
        }
        let held = hri.as_ref().map(|h| h.held_reliability.clone()).unwrap_or_default();
        let people: Vec<FieldPerson> = scene
            .objects
            .iter()
            .filter(|o| o.label.eq_ignore_ascii_case("person"))
            .map(|o| FieldPerson {
                id: o.id.clone(),
                position: o.pose.position(),
                facing: o.pose.yaw,
                held: held.get(&o.id).copied().unwrap_or(knowledge.reliability.initial_held),
            })
            .collect();
        for id in held.keys() {
            if !people.iter().any(|p| &p.id == id) {
                return Err(HriError::new(
                    src,
                    format!("hri.held_reliability.{id}"),
                    "this object is not labelled 'person'",
                ));
            }
        }
        let (w_s, w_s_source) = match hri.as_ref() {
            Some(h) if h.w_s.is_some() => (h.w_s.expect("checked"), "hri.w_s".to_string()),
            Some(h) if h.task.is_some() => {
                let t = h.task.as_deref().expect("checked");
                match knowledge.task_weights.tasks.get(t) {
                    Some(w) => (*w, format!("hri.task={t}")),
                    None => {
                        return Err(HriError::new(
                            src,
                            "hri.task",
                            format!("no task weight for '{t}' in the HRI knowledge"),
                        ));
                    }
                }
            }
            _ => (knowledge.task_weights.default, "default".to_string()),
        };
        let world = WorldGeometry::new(scene, &WorldGeometrySettings::default());
        let walls = !world.has_virtual_bounds();
        let obstacles = world.initial().clone();
        let area = match (scene.bounds, obstacles.grid()) {
            (Some(b), _) => b,
            (None, Some(g)) => g.grid().extent(),
            (None, None) => obstacles.extent(),
        };
        let res = hri.as_ref().and_then(|h| h.grid_resolution).unwrap_or(DEFAULT_GRID_RESOLUTION);
        let grid = limited_grid(&area, res, scene.limits.max_grid_cells).map_err(|m| {
            let field = if hri.as_ref().is_some_and(|h| h.grid_resolution.is_some()) {
                "hri.grid_resolution"
            } else {
                "hri"
            };
            HriError::new(src, field, m)
        })?;
        Ok(Self {
            knowledge,
            knowledge_file,
            image,
            voice,
            people,
            w_s,
            w_s_source,
            grid,
            obstacles,
            walls,
            footprint_radius: scene.robot.footprint.radius(),
        })
    }

    /// The obstacle potential over the grid (once per map; rows on all
    /// cores for grids of [`crate::field::PARALLEL_MIN_CELLS`] cells or
    /// more, the same result as [`ObstaclePotential::compute`]).
    pub fn obstacle_potential(&self) -> ObstaclePotential {
        ObstaclePotential::compute_parallel(&self.obstacles, self.walls, &self.grid, &self.knowledge.obstacle)
    }

    /// The model tables covering every distance from a person to a cell
    /// centre (the farthest grid corner from any person; the approach loop
    /// keeps the people where they are).
    pub fn kernel(&self) -> FieldKernel {
        let g = &self.grid;
        let (w, h) = (g.width - 1, g.height - 1);
        let corners = [g.center(0, 0), g.center(w, 0), g.center(0, h), g.center(w, h)];
        let far = self
            .people
            .iter()
            .flat_map(|p| corners.iter().map(move |c| (*c - p.position).norm()))
            .fold(0.0, f64::max);
        FieldKernel::new(self.image.as_ref(), self.voice.as_ref(), far)
    }
}
