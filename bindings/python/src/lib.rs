//! The native module of the `actgraph` Python package (`actgraph._actgraph`).
//!
//! A thin layer over the facade crate: [`actgraph::Planner`] and
//! [`actgraph::Session`] do the work, [`actgraph::cli::json`] writes the same
//! JSON reports as the command line, and this module turns results into
//! Python objects with numpy arrays. The Python side (`python/actgraph/`)
//! adds the exception classes, the pyrobosim adapter and the type stubs;
//! `docs/python.md` is the user's page.
//!
//! Every call into Rust releases the GIL ([`Python::detach`]), so Python
//! threads plan in parallel; a Python action plugin takes the GIL back for
//! its own calls only.

mod convert;
mod plugin;
mod results;

use actgraph::builder::Method;
use actgraph::scene::{LoadOptions, SceneError, parse_scene_str};
use convert::{py_to_yaml, yaml_to_py};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use results::{PyApproach, PyField, PyGraph, PyPlan, PyStep, PyStrategy};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// The built-in plugins, built once per process (scenes are validated
/// against their subsystems).
fn builtin() -> PyResult<&'static actgraph::Plugins> {
    static PLUGINS: OnceLock<Result<actgraph::Plugins, String>> = OnceLock::new();
    PLUGINS
        .get_or_init(|| actgraph::Plugins::builtin().map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("plugins: {e}")))
}

/// `actgraph.SceneError(file, field, message)`, the Python class from
/// `actgraph/errors.py`.
pub(crate) fn scene_error(py: Python<'_>, e: &SceneError) -> PyErr {
    let made = py
        .import("actgraph.errors")
        .and_then(|m| m.getattr("SceneError"))
        .and_then(|c| c.call1((e.file.display().to_string(), e.field.clone(), e.message.clone())));
    match made {
        Ok(obj) => PyErr::from_value(obj),
        Err(err) => err,
    }
}

/// A facade error as a Python exception.
fn facade_error(py: Python<'_>, e: &actgraph::Error) -> PyErr {
    match e {
        actgraph::Error::BadInput(s) => scene_error(py, s),
        actgraph::Error::Plugins(r) => pyo3::exceptions::PyValueError::new_err(format!("plugins: {r}")),
    }
}

/// `actgraph.NoPlanError(message, plan)`.
fn no_plan_error(py: Python<'_>, message: String, plan: Py<PyPlan>) -> PyErr {
    let made = py
        .import("actgraph.errors")
        .and_then(|m| m.getattr("NoPlanError"))
        .and_then(|c| c.call1((message, plan)));
    match made {
        Ok(obj) => PyErr::from_value(obj),
        Err(err) => err,
    }
}

/// A scene: read and validated once (start and goal checked for
/// collisions), then planned as often as asked.
#[pyclass(module = "actgraph", name = "Scene", frozen)]
pub(crate) struct PyScene {
    scene: actgraph::Scene,
    /// The scene as given (for `to_dict`).
    raw: serde_yaml_ng::Value,
}

impl PyScene {
    fn parse(py: Python<'_>, text: &str, yaml: bool, path: &Path) -> PyResult<Self> {
        let plugins = builtin()?;
        let raw: Result<serde_yaml_ng::Value, String> = if yaml {
            serde_yaml_ng::from_str(text).map_err(|e| e.to_string())
        } else {
            serde_json::from_str(text).map_err(|e| e.to_string())
        };
        let owned = (text.to_string(), path.to_path_buf());
        let scene = py.detach(move || {
            let options = LoadOptions { subsystems: &plugins.subsystems, check_positions: true };
            parse_scene_str(&owned.0, yaml, &owned.1, &options)
        });
        let scene = scene.map_err(|e| scene_error(py, &e))?;
        // the loader accepted the text, so it parses as a value too
        let raw = raw.unwrap_or(serde_yaml_ng::Value::Null);
        Ok(Self { scene, raw })
    }
}

#[pymethods]
impl PyScene {
    /// Reads and validates a scene file (`.json`, `.yaml`, `.yml`).
    /// Raises `SceneError` naming the file and the field when it is wrong.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            scene_error(py, &SceneError::new(&path, "", format!("cannot read the file: {e}")))
        })?;
        let yaml = matches!(path.extension().and_then(|e| e.to_str()), Some("yaml" | "yml"));
        Self::parse(py, &text, yaml, &path)
    }

    /// A scene from a dict of the scene format (`docs/formats.md`).
    /// `path` names the scene in error messages and is the base of its
    /// relative paths (knowledge, occupancy map); by default `<dict>` in
    /// the current directory.
    #[staticmethod]
    #[pyo3(signature = (d, path = None))]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>, path: Option<PathBuf>) -> PyResult<Self> {
        let path = path.unwrap_or_else(|| PathBuf::from("<dict>"));
        let value = py_to_yaml(d).map_err(|m| scene_error(py, &SceneError::new(&path, m.0, m.1)))?;
        let text = serde_yaml_ng::to_string(&value)
            .map_err(|e| scene_error(py, &SceneError::new(&path, "", e.to_string())))?;
        let mut s = Self::parse(py, &text, true, &path)?;
        s.raw = value;
        Ok(s)
    }

    /// The scene as a dict of the scene format (as it was given: relative
    /// paths stay relative to the scene's file).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        yaml_to_py(py, &self.raw)
    }

    /// The scene's name.
    #[getter]
    fn name(&self) -> &str {
        &self.scene.name
    }

    /// The file the scene came from (`<dict>` for `from_dict`).
    #[getter]
    fn path(&self) -> PathBuf {
        self.scene.source.clone()
    }

    /// The robot's footprint radius (the bounding circle of its footprint).
    #[getter]
    fn robot_radius(&self) -> f64 {
        self.scene.robot.footprint.radius()
    }

    /// The object ids, in scene order.
    #[getter]
    fn object_ids(&self) -> Vec<String> {
        self.scene.objects.iter().map(|o| o.id.clone()).collect()
    }

    fn __repr__(&self) -> String {
        format!("Scene(name={:?}, path={:?})", self.scene.name, self.scene.source.display().to_string())
    }
}

/// Plugins and settings: plans scenes.
#[pyclass(module = "actgraph", name = "Planner", frozen)]
pub(crate) struct PyPlanner {
    planner: actgraph::Planner,
    /// The Python action plugins (their first exception is raised after a call).
    python_plugins: Vec<Arc<plugin::PyActionPlugin>>,
}

/// `settings` keys and what they set.
const SETTINGS: &[&str] = &[
    "shorten",
    "relax_rounds",
    "any_angle",
    "taut",
    "corner_margin",
    "sample_spacing",
    "link_k",
    "max_world_states",
    "max_graph_nodes",
];

fn apply_settings(planner: &mut actgraph::Planner, settings: &Bound<'_, PyDict>) -> PyResult<()> {
    for (k, v) in settings.iter() {
        let key: String = k.extract()?;
        match key.as_str() {
            "shorten" => planner.planning.shorten = v.extract()?,
            "relax_rounds" => planner.planning.relax_rounds = v.extract()?,
            "any_angle" => planner.planning.any_angle = v.extract()?,
            "taut" => planner.planning.taut = v.extract()?,
            "corner_margin" => planner.movement.corner_margin = finite(&key, v.extract()?)?,
            "sample_spacing" => {
                let s = finite(&key, v.extract()?)?;
                if s <= 0.0 {
                    return Err(pyo3::exceptions::PyValueError::new_err(
                        "settings['sample_spacing'] must be > 0",
                    ));
                }
                planner.movement.sample_spacing = s;
            }
            "link_k" => planner.movement.link_k = v.extract()?,
            "max_world_states" => planner.states.max_world_states = v.extract()?,
            "max_graph_nodes" => planner.states.max_graph_nodes = v.extract()?,
            _ => {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "settings: unknown key {key:?} (known: {})",
                    SETTINGS.join(", ")
                )));
            }
        }
    }
    Ok(())
}

fn finite(key: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(pyo3::exceptions::PyValueError::new_err(format!("settings[{key:?}] must be a finite number")))
    }
}

fn method_of(name: &str) -> PyResult<Method> {
    Method::ALL.into_iter().find(|m| m.name() == name).ok_or_else(|| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        pyo3::exceptions::PyValueError::new_err(format!("method {name:?}: not one of {}", names.join(", ")))
    })
}

impl PyPlanner {
    /// The first exception a Python plugin raised during the last call.
    fn plugin_error(&self) -> Option<PyErr> {
        self.python_plugins.iter().find_map(|p| p.take_error())
    }

    fn check_plugins<T>(&self, r: PyResult<T>) -> PyResult<T> {
        match self.plugin_error() {
            Some(e) => Err(e),
            None => r,
        }
    }
}

#[pymethods]
impl PyPlanner {
    /// A planner with the built-in plugins, `plugins` (a dict from action
    /// name to a Python action plugin, see `docs/python.md`) and
    /// `settings` (a dict; keys: shorten, relax_rounds, any_angle,
    /// taut, corner_margin, sample_spacing, link_k, max_world_states,
    /// max_graph_nodes).
    #[new]
    #[pyo3(signature = (plugins = None, settings = None))]
    fn new(plugins: Option<&Bound<'_, PyDict>>, settings: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut all = builtin()?.clone();
        let mut python_plugins = Vec::new();
        if let Some(plugins) = plugins {
            for (k, v) in plugins.iter() {
                let name: String = k.extract()?;
                let p = Arc::new(plugin::PyActionPlugin::new(&name, v)?);
                let leaked: &'static str = Box::leak(name.into_boxed_str());
                let description: &'static str = Box::leak(p.description().into_boxed_str());
                all = all
                    .with_action(leaked, description, plugin::Shared(p.clone()))
                    .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("plugins: {e}")))?;
                python_plugins.push(p);
            }
        }
        let mut planner = actgraph::Planner::new(all);
        if let Some(s) = settings {
            apply_settings(&mut planner, s)?;
        }
        Ok(Self { planner, python_plugins })
    }

    /// The registered action names (built-in and Python).
    #[getter]
    fn actions(&self) -> Vec<&'static str> {
        self.planner.plugins().actions.names()
    }

    /// Builds the action graph and plans every strategy. Returns a `Plan`
    /// (its `best` is None when no strategy reaches the goal); with
    /// `check=True` that case raises `NoPlanError` instead.
    #[pyo3(signature = (scene, method = "full", check = false))]
    fn plan(&self, py: Python<'_>, scene: &PyScene, method: &str, check: bool) -> PyResult<PyPlan> {
        let method = method_of(method)?;
        let s = scene.scene.clone();
        let out = py.detach(|| -> Result<_, actgraph::Error> {
            let session = self.planner.session(s)?;
            let goal = &session.scene().task.goal;
            if goal.is_empty() {
                let m = "plan needs a goal position, goal relations or goal states";
                return Err(SceneError::new(&session.scene().source, "task.goal", m).into());
            }
            let planned = session.plan(method)?;
            let json = actgraph::cli::json::plan_report(&session, &planned, method);
            let reason = actgraph::cli::json::no_plan_reason(&session, &planned);
            Ok((planned, json, reason))
        });
        let (planned, json, reason) = self.check_plugins(out.map_err(|e| facade_error(py, &e)))?;
        let plan = PyPlan::new(py, &planned, json, reason.clone())?;
        if check && let Some(reason) = reason {
            let obj = Py::new(py, plan)?;
            return Err(no_plan_error(
                py,
                format!("{}: no path: {reason}", scene.scene.source.display()),
                obj,
            ));
        }
        Ok(plan)
    }

    /// Prepares the scene's map once (its movement graph; `docs/cli.md`,
    /// "Prepared maps"): each `PreparedMap.plan(start, goal, changes)` then
    /// links its start and goal, patches its changes and searches. A scene
    /// with knowledge prepares only with `method="geometric"`.
    #[pyo3(signature = (scene, method = "full"))]
    fn prepare(&self, py: Python<'_>, scene: &PyScene, method: &str) -> PyResult<PyPreparedMap> {
        let method = method_of(method)?;
        let s = scene.scene.clone();
        let out = py.detach(|| -> Result<_, actgraph::Error> { self.planner.session(s)?.prepare(method) });
        let map = self.check_plugins(out.map_err(|e| facade_error(py, &e)))?;
        Ok(PyPreparedMap { map, method })
    }

    /// Builds the action graph only.
    #[pyo3(signature = (scene, method = "full"))]
    fn graph(&self, py: Python<'_>, scene: &PyScene, method: &str) -> PyResult<Py<PyGraph>> {
        let method = method_of(method)?;
        let s = scene.scene.clone();
        let out = py.detach(|| -> Result<_, actgraph::Error> {
            let session = self.planner.session(s)?;
            let built = session.build(method)?;
            let json = actgraph::cli::json::graph_report(&session, &built, method);
            Ok((built, json))
        });
        let (built, json) = self.check_plugins(out.map_err(|e| facade_error(py, &e)))?;
        PyGraph::new(py, &built.graph, json)
    }

    /// The multimodal potential field (eq. 4.11) of a scene with people.
    fn field(&self, py: Python<'_>, scene: &PyScene) -> PyResult<Py<PyField>> {
        let s = scene.scene.clone();
        let out = py.detach(|| -> Result<_, actgraph::Error> {
            let session = self.planner.session(s)?;
            actgraph::cli::json::field_report(&session)
        });
        let r = out.map_err(|e| facade_error(py, &e))?;
        PyField::new(py, &r)
    }

    /// Runs the approaching-people loop in simulation; `seed` overrides the
    /// knowledge's noise seed.
    #[pyo3(signature = (scene, seed = None))]
    fn approach(&self, py: Python<'_>, scene: &PyScene, seed: Option<u64>) -> PyResult<Py<PyApproach>> {
        let s = scene.scene.clone();
        let out = py.detach(|| -> Result<_, actgraph::Error> {
            let session = self.planner.session(s)?;
            let setup = session.hri()?;
            if setup.people.is_empty() {
                let m = "no object labelled 'person' (the approach needs people)";
                return Err(SceneError::new(&session.scene().source, "objects", m).into());
            }
            let report = session.approach(&setup, seed);
            let json = actgraph::cli::json::approach_report(&report);
            Ok((report, json))
        });
        let (report, json) = out.map_err(|e| facade_error(py, &e))?;
        PyApproach::new(py, &report, json)
    }

    fn __repr__(&self) -> String {
        format!("Planner(actions={})", self.planner.plugins().actions.names().len())
    }
}

/// A map prepared once by `Planner.prepare`: answers many start/goal
/// queries, each with its own object changes, on the same movement graph.
#[pyclass(module = "actgraph", name = "PreparedMap", frozen)]
pub(crate) struct PyPreparedMap {
    map: actgraph::PreparedMap,
    method: Method,
}

#[pymethods]
impl PyPreparedMap {
    /// Plans one query: `start` is `[x, y]` or `[x, y, yaw]`, `goal`
    /// `[x, y]`, `changes` a list of dicts as in `plan --queries`
    /// (`{"add": {"id", "label", "pose", "shape"}}`, `{"remove": "id"}`,
    /// `{"move": {"id", "pose"}}`). Returns a `Plan` whose `to_json()` is
    /// that query's line of `plan --queries`; with `check=True` no path
    /// raises `NoPlanError`. A bad query raises `SceneError`.
    #[pyo3(signature = (start, goal, changes = None, check = false))]
    fn plan(
        &self,
        py: Python<'_>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        changes: Option<&Bound<'_, PyAny>>,
        check: bool,
    ) -> PyResult<PyPlan> {
        let query = PyDict::new(py);
        query.set_item("start", start)?;
        query.set_item("goal", goal)?;
        if let Some(c) = changes {
            query.set_item("changes", c)?;
        }
        let text: String = py.import("json")?.call_method1("dumps", (query,))?.extract()?;
        let scene = self.map.scene();
        let source = scene.source.clone();
        let method = self.method;
        let out = py.detach(|| -> Result<_, actgraph::Error> {
            let (start, goal, changes) =
                actgraph::cli::json::parse_query(&text, scene).map_err(|(field, m)| {
                    SceneError::new(
                        &source,
                        if field.is_empty() { "query".into() } else { format!("query.{field}") },
                        m,
                    )
                })?;
            let planned = self.map.plan(start, goal, &changes)?;
            let line = actgraph::cli::json::query_report(scene, method, &planned);
            Ok((planned, line))
        });
        let (planned, line) = out.map_err(|e| facade_error(py, &e))?;
        let reason = planned.best.is_none().then(|| "no strategy reaches the goal".to_string());
        let plan = PyPlan::new(py, &planned, line.trim_end().to_string(), reason.clone())?;
        if check && let Some(reason) = reason {
            let obj = Py::new(py, plan)?;
            return Err(no_plan_error(py, format!("{}: no path: {reason}", source.display()), obj));
        }
        Ok(plan)
    }

    /// Seconds the preparation (the movement graph's build) took.
    #[getter]
    fn prepare_time(&self) -> f64 {
        self.map.prepare_time().as_secs_f64()
    }

    fn __repr__(&self) -> String {
        format!("PreparedMap(scene={:?}, method={:?})", self.map.scene().name, self.method.name())
    }
}

/// The methods `Planner.plan` and `Planner.graph` accept.
#[pyfunction]
fn methods() -> Vec<&'static str> {
    Method::ALL.iter().map(|m| m.name()).collect()
}

/// The native module.
#[pymodule]
fn _actgraph(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScene>()?;
    m.add_class::<PyPlanner>()?;
    m.add_class::<PyPreparedMap>()?;
    m.add_class::<PyPlan>()?;
    m.add_class::<PyStrategy>()?;
    m.add_class::<PyStep>()?;
    m.add_class::<PyGraph>()?;
    m.add_class::<PyField>()?;
    m.add_class::<PyApproach>()?;
    m.add_function(wrap_pyfunction!(methods, m)?)?;
    Ok(())
}
